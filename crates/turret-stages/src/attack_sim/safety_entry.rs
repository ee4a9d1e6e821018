//! Sec. III-D's "if drones can reach and enter the safety region they are
//! more likely to defeat the turret", counted over the sweep's indirect
//! engagements: per cell, how many engagements had a drone in the safety
//! region above the turret (`EngagementResult::entered_safety_region`) and
//! how many of those, and of the others, destroyed the turret.

use turret_sim::{Outcome, SearchResult, Strategy};

use super::params::Params;
use turret_pipeline::prelude::*;

/// One indirect cell's engagements split by entry.
#[derive(Debug, Clone, PartialEq)]
pub struct EntryCell {
    pub formation: &'static str,
    pub xi: f64,
    /// Distinct start distances the search simulated.
    pub engagements: usize,
    pub entered: usize,
    pub entered_succeeded: usize,
    pub not_entered_succeeded: usize,
    /// Successes whose hitting drone had itself entered.
    pub hits_by_entered_drone: usize,
}

impl EntryCell {
    pub fn not_entered(&self) -> usize {
        self.engagements - self.entered
    }
}

/// The cells of the indirect searches with xi below `claim_beats_xi_below`
/// (xi = 1 has no goal force: no drone moves in), in sweep order; a distance
/// the walk returned to counts once.
pub fn entry_cells(p: &Params, sweep: &[SearchResult]) -> Vec<EntryCell> {
    sweep
        .iter()
        .filter(|r| r.case.strategy == Strategy::Indirect && r.case.xi < p.claim_beats_xi_below)
        .map(|r| {
            let mut cell = EntryCell {
                formation: r.case.formation.name(),
                xi: r.case.xi,
                engagements: 0,
                entered: 0,
                entered_succeeded: 0,
                not_entered_succeeded: 0,
                hits_by_entered_drone: 0,
            };
            for (k, t) in r.trials.iter().enumerate() {
                let d = t.setup.distance.to_bits();
                if r.trials[..k]
                    .iter()
                    .any(|u| u.setup.distance.to_bits() == d)
                {
                    continue;
                }
                let entered = t.entered_safety_region.iter().any(|&e| e);
                let success = t.outcome.attack_succeeded();
                cell.engagements += 1;
                cell.entered += usize::from(entered);
                cell.entered_succeeded += usize::from(entered && success);
                cell.not_entered_succeeded += usize::from(!entered && success);
                if let Outcome::TurretHit { drone } = t.outcome {
                    cell.hits_by_entered_drone +=
                        usize::from(t.entered_safety_region.get(drone) == Some(&true));
                }
            }
            cell
        })
        .collect()
}

/// The claim on one policy's cells: success share with entry minus without,
/// pooled over the cells, against `claim_entry_min_difference`; unresolved
/// when either group has fewer than `claim_entry_min_count` engagements.
pub fn entry_defeats(p: &Params, cells: &[EntryCell]) -> Reproduced {
    let sum = |f: &dyn Fn(&EntryCell) -> usize| cells.iter().map(f).sum::<usize>();
    let (entered, not_entered) = (sum(&|c| c.entered), sum(&|c| c.not_entered()));
    let (won_in, won_out) = (
        sum(&|c| c.entered_succeeded),
        sum(&|c| c.not_entered_succeeded),
    );
    let hits_by_entered = sum(&|c| c.hits_by_entered_drone);
    let share = |k: usize, n: usize| {
        if n == 0 {
            f64::NAN
        } else {
            k as f64 / n as f64
        }
    };
    let (s_in, s_out) = (share(won_in, entered), share(won_out, not_entered));
    let difference = s_in - s_out;
    let detail = format!(
        "{} indirect engagements over {} cells (xi < {}): with a drone in the safety region {won_in} of {entered} succeeded ({:.0} %), without {won_out} of {not_entered} ({:.0} %); difference {difference:+.2} (needs >= {}); {hits_by_entered} of the {} successes were by a drone that had entered",
        entered + not_entered,
        cells.len(),
        p.claim_beats_xi_below,
        100.0 * s_in,
        100.0 * s_out,
        p.claim_entry_min_difference,
        won_in + won_out,
    );
    if entered.min(not_entered) < p.claim_entry_min_count {
        return Reproduced::Unresolved {
            value: difference.is_finite().then_some(difference),
            detail: format!(
                "{detail}; unresolved: fewer than {} engagements in a group",
                p.claim_entry_min_count
            ),
        };
    }
    Reproduced::holds_at(
        difference >= p.claim_entry_min_difference,
        difference,
        detail,
    )
}
