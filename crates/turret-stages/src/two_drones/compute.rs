//! Everything `two-drones` computes: r_max(alpha1) for every strategy family
//! and the general optimiser, the published constants (radial and tangent
//! r_max at pi/2, the hybrid limit, the transition maximum), the stay-alive
//! switch points, and the optimal engagements of Fig. 5 (bottom) replayed on
//! both sides of r_max; drone 2's start bearing scanned against the paper's
//! placement, and r_max with drone 2 starting further out.

use std::f64::consts::{FRAC_PI_2, PI};

use turret_pipeline::prelude::*;
use turret_theory::two_drones::{
    comparison::{
        Search, StartScan, drone2_start_scan, family_peak, further_seeds, legs_with_start,
        r_max_with_drone2_further, rank_families, survivor_test,
    },
    engagement::Leg,
    escape::SurvivorTest,
    optimiser::general_optimum,
    replay::{Replay, replay},
    strategies::{
        Family, Optimum, Readings, TangentSide, behind_radius, hybrid_limit, transition_at_heading,
        transition_peak,
    },
};

use super::params::{FirstTargetParam, Params};
use super::structure::{self, Behind, HeadingBetween, TransitionCheck};

pub struct Results {
    pub rows: Vec<RMaxRow>,
    pub stay_alive: Vec<StayAliveRow>,
    /// r_max / v of the radial strategy at alpha1 = pi/2.
    pub radial_r_max: f64,
    /// r_max / v of the tangent strategy at alpha1 = pi/2, drone 2 on the
    /// side of the turret's first turn.
    pub r_perp: f64,
    pub hybrid_limit: f64,
    pub transition_peak: Optimum,
    /// The transition plan at the peak's alpha1 with drone 1 held at
    /// `printed_transition_heading` (drone 2 re-optimised).
    pub printed_heading: Optimum,
    /// r_max / v at the transition maximum.
    pub transition_r_max: f64,
    pub engagements: Vec<Engagement>,
    /// The published constants under the other readings of the strategies.
    pub readings: OtherReadings,
    /// The optimal alpha1 of each family and the Fig. 5 panel rankings.
    pub comparisons: Comparisons,
    /// Drone 2's start bearing scanned, per (family, alpha1).
    pub placements: Vec<Placement>,
    /// r_max with drone 2 starting further out, per `path_alphas` entry.
    pub further: Vec<Further>,
    /// Drone 1's heading at the transition maximum against its two ends,
    /// one per `stay_alive` radius (same order).
    pub heading_between: Vec<HeadingBetween>,
    /// The families at pi/2 and the brute-force grids of the transition.
    pub transition_check: TransitionCheck,
    /// The hybrid replayed at r_max: drone 2 when drone 1 dies.
    pub behind: Vec<Behind>,
}

/// One scan of drone 2's start bearing (r in the TOML's units).
pub struct Placement {
    pub family: Family,
    pub scan: StartScan,
    /// Where the best start beats the paper's by more than 1e-6 v: the
    /// time-stepped replay with drone 2 at the best start at r_max (1 -+
    /// replay_rel), (drones win below, drones win above). An independent
    /// check that the better start is real.
    pub best_replay: Option<(bool, bool)>,
}

impl Placement {
    pub fn shortfall(&self, v: f64) -> f64 {
        (self.scan.best_r_max - self.scan.paper_r_max) / v
    }
}

/// Margin (in v) beyond which a start beats the paper's (as the claims' TIE).
const PLACEMENT_TIE: f64 = 1e-6;

/// The general optimum at one alpha1 with drone 2 starting at k r, for
/// k = 1 and every `further_factors` entry (in that order).
pub struct Further {
    pub alpha1: f64,
    pub same_radius: FurtherPoint,
    pub by_factor: Vec<FurtherPoint>,
}

/// The families whose drone-2 start is scanned: radial, and the tangent
/// family under each reading of drone 2's side.
pub const PLACEMENT_FAMILIES: [Family; 3] = [
    Family::Radial,
    Family::Tangent(TangentSide::TurretTurn),
    Family::Tangent(TangentSide::OwnBearing),
];

/// Drone 2's start scanned for the [`PLACEMENT_FAMILIES`] at every
/// `placement_alphas` entry; parallel over (family, alpha1).
pub fn placements(p: &Params, ctx: &ComputeContext) -> Vec<Placement> {
    let rd = p.readings();
    let jobs: Vec<(Family, f64)> = PLACEMENT_FAMILIES
        .into_iter()
        .flat_map(|f| p.placement_alphas.iter().map(move |&a| (f, a)))
        .collect();
    ctx.par_map(&jobs, "drone 2 start scans", |&(family, a)| {
        let scan = drone2_start_scan(family, &rd, a, p.placement_scan_points);
        let beaten = (scan.best_r_max - scan.paper_r_max) / p.v > PLACEMENT_TIE;
        let best_replay = beaten.then(|| {
            let wins = |r: f64| {
                let legs = legs_with_start(family, &rd, a, scan.best_start, r);
                let test = survivor_test(family, &rd);
                replay(&legs, rd.v, rd.first_target, test, p.replay_dt, usize::MAX).drones_win
            };
            (
                wins(scan.best_r_max * (1.0 - p.replay_rel)),
                wins(scan.best_r_max * (1.0 + p.replay_rel)),
            )
        });
        Placement {
            family,
            scan,
            best_replay,
        }
    })
}

/// One k of [`Further`]: r_max / v and the plan's decoy (the drone the
/// turret kills first, 1 or 2).
pub struct FurtherPoint {
    pub k: f64,
    pub r_max: f64,
    pub decoy: Option<usize>,
    /// The search's convergence: distinct seeds reaching the best within
    /// 1e-6 v, of how many, and what the restart from the best gained (v).
    pub agreeing: usize,
    pub seeds: usize,
    pub restart_gain: f64,
}

impl Further {
    /// Whether r_max never rises with k (within `tie`): a search that missed
    /// an optimum at some k would show as a rise at the next.
    pub fn monotone(&self, tie: f64) -> bool {
        std::iter::once(&self.same_radius)
            .chain(&self.by_factor)
            .collect::<Vec<_>>()
            .windows(2)
            .all(|w| w[1].r_max <= w[0].r_max + tie)
    }
}

/// The general optimiser with drone 2 further out under the readings `rd`,
/// seeded once per alpha1 (at the same-radius optimum and every family's, in
/// both role orders); parallel over alpha1.
pub fn further(p: &Params, rd: &Readings, search: Search, ctx: &ComputeContext) -> Vec<Further> {
    ctx.par_map(&p.path_alphas, "drone 2 further out", |&a| {
        let seeds = further_seeds(rd, a);
        let r = |k: f64| {
            let o = r_max_with_drone2_further(rd, a, k, &seeds, search);
            FurtherPoint {
                k,
                r_max: o.r_max / p.v,
                decoy: o.decoy,
                agreeing: o.agreeing,
                seeds: o.seeds,
                restart_gain: o.restart_gain / p.v,
            }
        };
        Further {
            alpha1: a,
            same_radius: r(1.0),
            by_factor: p.further_factors.iter().map(|&k| r(k)).collect(),
        }
    })
}

/// Where each family's r_max peaks over alpha1, and the ranking of the
/// families at each replayed alpha1 (Fig. 5's panels).
pub struct Comparisons {
    /// The radial family's peak over alpha1 in [0, pi] (r_max in v).
    pub radial_peak: Optimum,
    /// The tangent family's peak, drone 2 on the turret's first-turn side.
    pub tangent_turret_side_peak: Optimum,
    /// The tangent family's peak, drone 2 on its own bearing's side.
    pub tangent_own_side_peak: Optimum,
    /// `(alpha1, families best first with r_max in v)` for each `path_alphas`.
    pub panels: Vec<(f64, Vec<(Family, f64)>)>,
}

/// Peaks over alpha1 (a 36-cell grid refined by Brent, so a kink is found
/// to ~1e-8) and the panel rankings; parallel over the five jobs.
pub fn comparisons(p: &Params, ctx: &ComputeContext) -> Comparisons {
    let rd = p.readings();
    let peak_of = [
        Family::Radial,
        Family::Tangent(TangentSide::TurretTurn),
        Family::Tangent(TangentSide::OwnBearing),
    ];
    let peaks = ctx.par_map(&peak_of, "family peaks over alpha1", |&f| {
        family_peak(f, &rd, 0.0, PI, 36)
    });
    let panels = ctx.par_map(&p.path_alphas, "Fig. 5 panel rankings", |&a| {
        let ranked = rank_families(&rd, a);
        (a, ranked.into_iter().map(|(f, r)| (f, r / p.v)).collect())
    });
    let [radial_peak, tangent_turret_side_peak, tangent_own_side_peak] =
        <[Optimum; 3]>::try_from(peaks).unwrap_or_else(|_| unreachable!("three peaks"));
    Comparisons {
        radial_peak,
        tangent_turret_side_peak,
        tangent_own_side_peak,
        panels,
    }
}

/// The published constants recomputed under readings other than the TOML's.
pub struct OtherReadings {
    /// r_max / v at pi/2 when drone 2 flies to the tangent point on the side
    /// of its own bearing (eq. (tangentPoint) read literally).
    pub r_perp_own_side: f64,
    /// The free-leg search at pi/2 (the check of `r_perp`).
    pub r_perp_free_leg: f64,
    /// Per other first-target rule (`reading_first_targets`).
    pub by_first_target: Vec<FirstTargetReading>,
}

/// The claims' values under another first-target rule.
pub struct FirstTargetReading {
    pub first_target: FirstTargetParam,
    /// The radial family's peak over alpha1 (in v).
    pub radial_r_max: f64,
    /// Where the radial family peaks (alpha1).
    pub radial_alpha1: f64,
    /// Where the tangent family (drone 2 on the turret's side) peaks.
    pub tangent_alpha1: f64,
    /// The hybrid's lead over its rivals on the r_max table's alpha1
    /// samples in [0, the hybrid limit).
    pub hybrid_leads: Vec<HybridLead>,
    pub r_perp: f64,
    pub transition_r_max: f64,
    pub transition_peak: Optimum,
    /// The general optimum with drone 2 further out (as `Results::further`,
    /// by the screened search: a third of the cost, its restarts show
    /// whether it converged).
    pub further: Vec<Further>,
}

/// The other readings: the literal tangent strategy, and every other
/// first-target rule (parallel over the rules; each costs a transition peak).
pub fn other_readings(p: &Params, ctx: &ComputeContext) -> OtherReadings {
    let rd = p.readings();
    let by_first_target = ctx.par_map(&p.reading_first_targets, "first-target readings", |&t| {
        let rd = p.readings_with(t);
        let limit = hybrid_limit(p.v, behind_radius(p.v, rd.survivor));
        let peak = transition_peak(&rd, limit - 0.05, FRAC_PI_2);
        let radial = family_peak(Family::Radial, &rd, 0.0, PI, 36);
        let tangent = family_peak(Family::Tangent(TangentSide::TurretTurn), &rd, 0.0, PI, 36);
        FirstTargetReading {
            first_target: t,
            radial_r_max: radial.r_max / p.v,
            radial_alpha1: radial.alpha1,
            tangent_alpha1: tangent.alpha1,
            hybrid_leads: alpha_samples(p)
                .into_iter()
                .filter(|&(a, _)| a < limit)
                .map(|(a, _)| hybrid_lead(&rd, p.v, a))
                .collect(),
            r_perp: Family::Tangent(TangentSide::TurretTurn)
                .optimum(&rd, FRAC_PI_2)
                .r_max
                / p.v,
            transition_r_max: peak.r_max / p.v,
            transition_peak: peak,
            further: further(p, &rd, Search::Screened, ctx),
        }
    });
    OtherReadings {
        r_perp_own_side: Family::Tangent(TangentSide::OwnBearing)
            .optimum(&rd, FRAC_PI_2)
            .r_max
            / p.v,
        r_perp_free_leg: Family::TangentFreeLeg.optimum(&rd, FRAC_PI_2).r_max / p.v,
        by_first_target,
    }
}

/// Cell `index` of the stage: the `r_max` row of alpha1 sample `index`.
pub fn r_max_cell(p: &Params, index: usize) -> anyhow::Result<RMaxRow> {
    let &(a, with_general) = alpha_samples(p)
        .get(index)
        .ok_or_else(|| anyhow::anyhow!("no alpha1 sample {index}"))?;
    Ok(r_max_row(p, &p.readings(), a, with_general))
}

/// The `r_max` rows of every alpha1 sample, in sample order, into the
/// results (the constants and the replayed engagements are computed here).
pub fn reduce(p: &Params, rows: Vec<RMaxRow>, ctx: &ComputeContext) -> anyhow::Result<Results> {
    let samples = alpha_samples(p).len();
    anyhow::ensure!(
        rows.len() == samples,
        "{} cells for {samples} alpha1 samples",
        rows.len()
    );
    let rd = p.readings();
    let limit = hybrid_limit(p.v, behind_radius(p.v, rd.survivor));
    // The transition peak is one serial Brent search over alpha1; the parts
    // that do not need it are parallel maps over few, uneven items. Run side
    // by side they keep both cores busy, and as each depends on the params
    // alone, every number is the one a serial run gives.
    let (peak, (engagements, readings, comparisons, placements, further)) = rayon::join(
        || transition_peak(&rd, limit - 0.05, FRAC_PI_2),
        || {
            (
                optimal_engagements(p, &rd, ctx),
                other_readings(p, ctx),
                comparisons(p, ctx),
                placements(p, ctx),
                further(p, &rd, Search::Full, ctx),
            )
        },
    );
    if let Some(bad) = engagements.iter().find(|e| !e.flips()) {
        anyhow::bail!(
            "replay of the {} engagement at alpha1 = {} does not flip at r_max = {}",
            bad.family.name(),
            bad.alpha1,
            bad.r_max
        );
    }
    let stay_alive = stay_alive_rows(p, &rd);
    let radii: Vec<(&'static str, f64)> =
        stay_alive.iter().map(|x| (x.key, x.radius * p.v)).collect();
    Ok(Results {
        rows,
        heading_between: structure::heading_between(&rd, &peak, &radii, ctx),
        transition_check: structure::transition_check(p, ctx),
        behind: structure::behind(p, ctx)?,
        stay_alive,
        radial_r_max: Family::Radial.optimum(&rd, FRAC_PI_2).r_max / p.v,
        r_perp: Family::Tangent(TangentSide::TurretTurn)
            .optimum(&rd, FRAC_PI_2)
            .r_max
            / p.v,
        hybrid_limit: limit,
        transition_r_max: peak.r_max / p.v,
        printed_heading: transition_at_heading(&rd, peak.alpha1, p.printed_transition_heading),
        transition_peak: peak,
        engagements,
        readings,
        comparisons,
        placements,
        further,
    })
}

/// The families the hybrid is claimed to beat (Sec. II-C): radial, and the
/// tangent family with drone 2 on either side.
pub const HYBRID_RIVALS: [Family; 3] = [
    Family::Radial,
    Family::Tangent(TangentSide::TurretTurn),
    Family::Tangent(TangentSide::OwnBearing),
];

/// The hybrid's r_max minus the best of [`HYBRID_RIVALS`] at one alpha1 (v).
pub struct HybridLead {
    pub alpha1: f64,
    pub lead: f64,
}

impl HybridLead {
    /// From r_max / v per family, in `Family::ALL` order.
    pub fn of_row(alpha1: f64, family: &[f64]) -> HybridLead {
        let col = |f: Family| Family::ALL.iter().position(|x| *x == f).expect("in ALL");
        let best = HYBRID_RIVALS
            .iter()
            .map(|f| family[col(*f)])
            .fold(f64::NEG_INFINITY, f64::max);
        HybridLead {
            alpha1,
            lead: family[col(Family::Hybrid)] - best,
        }
    }
}

fn hybrid_lead(rd: &Readings, v: f64, a: f64) -> HybridLead {
    let family: Vec<f64> = Family::ALL
        .iter()
        .map(|f| {
            if *f == Family::Hybrid || HYBRID_RIVALS.contains(f) {
                f.optimum(rd, a).r_max / v
            } else {
                f64::NAN
            }
        })
        .collect();
    HybridLead::of_row(a, &family)
}

/// One alpha1 sample of the `r_max` table (the stage's cell).
#[derive(Debug, Serialize, Deserialize)]
pub struct RMaxRow {
    pub alpha1: f64,
    /// r_max / v per family, in `Family::ALL` order.
    pub family: Vec<f64>,
    pub transition_heading: f64,
    /// The independent checks, on every `general_every`-th grid sample: the
    /// general optimum (r_max / v and its parameters) and the free-leg
    /// search's r_max / v.
    pub general: Option<(f64, Vec<f64>)>,
    pub free_leg: Option<f64>,
}

pub(super) fn alpha_samples(p: &Params) -> Vec<(f64, bool)> {
    let n = (PI / p.alpha_step).floor() as usize;
    let mut out: Vec<(f64, bool)> = (0..=n)
        .map(|i| (i as f64 * p.alpha_step, i % p.general_every == 0))
        .collect();
    if (out[n].0 - PI).abs() > 1e-12 {
        out.push((PI, false));
    }
    for w in &p.refine {
        let m = ((w[1] - w[0]) / w[2]).floor() as usize;
        out.extend((0..=m).map(|i| (w[0] + i as f64 * w[2], false)));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12);
    out
}

fn r_max_row(p: &Params, rd: &Readings, a: f64, with_general: bool) -> RMaxRow {
    let opts: Vec<_> = Family::ALL.iter().map(|f| f.optimum(rd, a)).collect();
    let tr = &opts[Family::ALL
        .iter()
        .position(|f| *f == Family::Transition)
        .unwrap()];
    let general = with_general.then(|| {
        let (r, x) = general_optimum(rd, a, p.reaction());
        (r / p.v, x)
    });
    let free_leg = with_general.then(|| Family::TangentFreeLeg.optimum(rd, a).r_max / p.v);
    RMaxRow {
        alpha1: a,
        family: opts.iter().map(|o| o.r_max / p.v).collect(),
        transition_heading: tr.drone1_heading,
        general,
        free_leg,
    }
}

/// A candidate radius in the stay-alive equation and its switch point.
pub struct StayAliveRow {
    pub candidate: &'static str,
    /// A short name of the candidate (table `transition_between`).
    pub key: &'static str,
    /// In units of v.
    pub radius: f64,
    pub hybrid_limit: f64,
}

/// The switch point for each candidate radius in the stay-alive equation.
fn stay_alive_rows(p: &Params, rd: &Readings) -> Vec<StayAliveRow> {
    let v = p.v;
    let r_perp = Family::Tangent(TangentSide::TurretTurn)
        .optimum(rd, FRAC_PI_2)
        .r_max;
    let cands = [
        (
            "R_behind = sqrt(1 + gamma_max^2) v",
            "r_behind",
            behind_radius(v, SurvivorTest::Involute),
        ),
        (
            "radial behind (1 + pi) v",
            "radial_behind",
            behind_radius(v, SurvivorTest::Radial),
        ),
        ("r_perp (tangent r_max(pi/2))", "r_perp", r_perp),
    ];
    cands
        .iter()
        .map(|&(candidate, key, r)| StayAliveRow {
            candidate,
            key,
            radius: r / v,
            hybrid_limit: hybrid_limit(v, r),
        })
        .collect()
}

/// An optimal engagement of Fig. 5 (bottom), replayed on both sides of r_max.
pub struct Engagement {
    pub alpha1: f64,
    pub family: Family,
    pub r_max: f64,
    pub legs: [Leg; 2],
    pub at: Replay,
    pub below: bool,
    pub above: bool,
}

impl Engagement {
    pub fn flips(&self) -> bool {
        self.below && !self.above
    }
}

fn optimal_engagements(p: &Params, rd: &Readings, ctx: &ComputeContext) -> Vec<Engagement> {
    ctx.par_map(&p.path_alphas, "replayed engagements", |&a| {
        // The family the paper draws: the best one at this alpha1 (ties to
        // the earlier in this preference list).
        let prefs = [
            Family::Hybrid,
            Family::Tangent(TangentSide::TurretTurn),
            Family::Transition,
            Family::Tangent(TangentSide::OwnBearing),
            Family::Radial,
        ];
        let (family, o) = prefs
            .iter()
            .map(|f| (*f, f.optimum(rd, a)))
            .reduce(|b, c| if c.1.r_max > b.1.r_max + 1e-9 { c } else { b })
            .unwrap();
        let test = if family == Family::Radial {
            SurvivorTest::Radial
        } else {
            rd.survivor
        };
        let play = |r: f64, every: usize| {
            replay(
                &family.legs(rd, a, r, &o.x),
                rd.v,
                rd.first_target,
                test,
                p.replay_dt,
                every,
            )
        };
        let at = play(o.r_max * (1.0 - p.replay_rel), p.record_every);
        let above = play(o.r_max * (1.0 + p.replay_rel), usize::MAX).drones_win;
        Engagement {
            alpha1: a,
            family,
            r_max: o.r_max,
            legs: family.legs(rd, a, o.r_max, &o.x),
            below: at.drones_win,
            at,
            above,
        }
    })
}
