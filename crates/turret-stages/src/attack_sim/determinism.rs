//! "The results are deterministic" (Sec. III-C), checked on this project's
//! simulator: the sweep is run a second time with the same params and
//! seed, in a thread pool of another size, and every cell's max distance
//! and trial count are compared bit for bit with the stage's own sweep.
//! (The paper's simulator cannot be rerun, so the row is a consistency
//! check; it also guards the project's own promise that a thread count
//! never changes a table.)

use anyhow::Context as _;
use turret_pipeline::prelude::*;
use turret_sim::{Case, SearchResult};

use super::params::Params;
use super::sweep;

/// One sweep cell in the stage's run and in the rerun.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    pub case: Case,
    pub max_distance: f64,
    pub rerun_max_distance: f64,
    pub trials: usize,
    pub rerun_trials: usize,
}

impl Cell {
    /// Same bits of the max distance and the same number of trials.
    pub fn identical(&self) -> bool {
        self.max_distance.to_bits() == self.rerun_max_distance.to_bits()
            && self.trials == self.rerun_trials
    }
}

/// The rerun of one policy's sweep, cell by cell in sweep order.
#[derive(Debug, Clone, PartialEq)]
pub struct Rerun {
    pub full_effort: bool,
    pub cells: Vec<Cell>,
}

/// The sweep of `p` again, in a pool of one thread (two if the stage's
/// pool has one), beside `first`, the stage's sweep under `p`.
pub fn rerun(p: &Params, seed: u64, first: &[SearchResult]) -> anyhow::Result<Rerun> {
    let rerun_threads = if rayon::current_num_threads() == 1 {
        2
    } else {
        1
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(rerun_threads)
        .build()
        .context("building the rerun's thread pool")?;
    let again = pool.install(|| sweep::sweep(p, seed));
    Ok(Rerun {
        full_effort: p.full_effort,
        cells: compare(first, &again),
    })
}

/// The cells of two sweeps of the same cases side by side.
pub fn compare(first: &[SearchResult], again: &[SearchResult]) -> Vec<Cell> {
    first
        .iter()
        .zip(again)
        .map(|(a, b)| Cell {
            case: a.case,
            max_distance: a.max_distance,
            rerun_max_distance: b.max_distance,
            trials: a.trials.len(),
            rerun_trials: b.trials.len(),
        })
        .collect()
}

/// Claim `deterministic` on one policy's rerun: holds if every cell is
/// identical (and the rerun has every cell); the value is the number of
/// cells that differ.
pub fn deterministic(r: &Rerun, cells: usize) -> Reproduced {
    let differ: Vec<String> = r
        .cells
        .iter()
        .filter(|c| !c.identical())
        .map(|c| {
            format!(
                "{} {} xi={}: {} vs {} m, {} vs {} trials",
                c.case.formation.name(),
                c.case.strategy.name(),
                c.case.xi,
                c.max_distance,
                c.rerun_max_distance,
                c.trials,
                c.rerun_trials
            )
        })
        .collect();
    let complete = r.cells.len() == cells;
    let detail = if differ.is_empty() && complete {
        format!("all {cells} cells bit-identical in a rerun on another thread count")
    } else {
        format!(
            "{} of {cells} cells differ, {} compared, in a rerun on another thread count: {}",
            differ.len(),
            r.cells.len(),
            differ.join("; ")
        )
    };
    Reproduced::holds_at(differ.is_empty() && complete, differ.len() as f64, detail)
}

/// Table `determinism`: every cell of each policy's rerun (the stage's
/// first). The thread counts stay out of it and out of the claim's detail,
/// which would otherwise differ from machine to machine.
pub fn table(reruns: &[&Rerun]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(&Rerun, &Cell)> = reruns
        .iter()
        .flat_map(|r| r.cells.iter().map(move |c| (*r, c)))
        .collect();
    Ok(df!(
        "full_effort" => rows.iter().map(|(r, _)| r.full_effort).collect::<Vec<_>>(),
        "formation" => rows.iter().map(|(_, c)| c.case.formation.name()).collect::<Vec<_>>(),
        "strategy" => rows.iter().map(|(_, c)| c.case.strategy.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|(_, c)| c.case.xi).collect::<Vec<_>>(),
        "max_distance_m" => rows.iter().map(|(_, c)| c.max_distance).collect::<Vec<_>>(),
        "rerun_max_distance_m" => rows.iter().map(|(_, c)| c.rerun_max_distance).collect::<Vec<_>>(),
        "trials" => rows.iter().map(|(_, c)| c.trials as u32).collect::<Vec<_>>(),
        "rerun_trials" => rows.iter().map(|(_, c)| c.rerun_trials as u32).collect::<Vec<_>>(),
        "identical" => rows.iter().map(|(_, c)| c.identical()).collect::<Vec<_>>(),
    )?)
}

#[cfg(test)]
mod tests {
    use super::super::tests::sweep as synthetic;
    use super::*;

    fn rerun_of(first: &[SearchResult], again: &[SearchResult]) -> Rerun {
        Rerun {
            full_effort: true,
            cells: compare(first, again),
        }
    }

    fn holds(v: &Reproduced) -> bool {
        matches!(v, Reproduced::HoldsAt { holds: true, .. })
    }

    #[test]
    fn one_ulp_or_one_trial_of_difference_fails() {
        let first = synthetic(|_, _, xi| 30.0 - 10.0 * xi);
        let n = first.len();
        assert!(holds(&deterministic(&rerun_of(&first, &first), n)));
        let mut off = first.clone();
        off[7].max_distance = f64::from_bits(off[7].max_distance.to_bits() + 1);
        let v = deterministic(&rerun_of(&first, &off), n);
        assert!(!holds(&v));
        assert!(matches!(v, Reproduced::HoldsAt { value, .. } if value == 1.0));
        let mut more = first.clone();
        more[3]
            .trials
            .push(first[0].trials.first().cloned().unwrap_or_else(|| {
                turret_sim::simulate(
                    &super::super::tests::params().sim_config(1),
                    turret_sim::Setup {
                        formation: turret_sim::Formation::Plane,
                        strategy: turret_sim::Strategy::Direct,
                        xi: 0.0,
                        distance: 10.0,
                    },
                )
            }));
        assert!(!holds(&deterministic(&rerun_of(&first, &more), n)));
        // A rerun missing a cell fails too.
        assert!(!holds(&deterministic(&rerun_of(&first, &first[1..]), n)));
    }
}
