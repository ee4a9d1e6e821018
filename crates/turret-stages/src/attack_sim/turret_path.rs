//! The turret's path through the drones as repulsion rises (Sec. III-C:
//! "this causes a difference in path the turret takes through the drones").
//! Each formation's direct engagement is run from one fixed start distance,
//! its d(0), at every swept xi; the turret's path is the order in which it
//! shoots the drones (it keeps a target until it is shot, so this is the
//! order it engages them), and beside it the barrel's angular path per
//! kill. Claim `turret-path-changes` compares each xi with xi = 0.

use turret_pipeline::prelude::*;
use turret_sim::engagement::EventKind;
use turret_sim::{Formation, Outcome, SearchResult, Setup, SimConfig, Strategy, simulate};

use super::claims::{least_or_nan, within};
use super::params::Params;

/// One engagement from a formation's d(0) at one xi, and how its path
/// differs from the one at xi = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct PathRun {
    pub setup: Setup,
    pub outcome: Outcome,
    /// The drones in the order they were shot.
    pub kill_order: Vec<usize>,
    /// Angle swept by the barrel, rad.
    pub aim_path: f64,
    /// Share of the first m kills in which the turret shot another drone
    /// than at xi = 0 (m the shorter kill list; NaN if either is empty).
    pub order_change: f64,
    /// |A(xi) / A(0) - 1| of the barrel's angular path per kill A.
    pub aim_change: f64,
}

impl PathRun {
    /// The barrel's angular path per kill, rad (NaN without a kill).
    pub fn aim_per_kill(&self) -> f64 {
        if self.kill_order.is_empty() {
            f64::NAN
        } else {
            self.aim_path / self.kill_order.len() as f64
        }
    }
}

/// The share of the first m positions in which two kill lists name
/// different drones, m the shorter length (NaN if either is empty).
pub fn order_change(a: &[usize], b: &[usize]) -> f64 {
    let m = a.len().min(b.len());
    if m == 0 {
        return f64::NAN;
    }
    let differ = a.iter().zip(b).filter(|(x, y)| x != y).count();
    differ as f64 / m as f64
}

/// The engagement of every formation (direct) from its d(0) at every swept
/// xi, formation by formation in `Formation::ALL` order, xi ascending, each
/// with its change against xi = 0. `map` runs the engagements (in
/// parallel, in order).
pub fn path_runs(
    p: &Params,
    cfg: &SimConfig,
    sweep: &[SearchResult],
    map: impl Fn(&[Setup]) -> Vec<(Outcome, Vec<usize>, f64)>,
) -> Vec<PathRun> {
    let setups = start_setups(p, cfg, sweep, &[Strategy::Direct]);
    let ran = map(&setups);
    let mut runs: Vec<PathRun> = setups
        .into_iter()
        .zip(ran)
        .map(|(setup, (outcome, kill_order, aim_path))| PathRun {
            setup,
            outcome,
            kill_order,
            aim_path,
            order_change: f64::NAN,
            aim_change: f64::NAN,
        })
        .collect();
    for f in Formation::ALL {
        let Some(zero) = runs
            .iter()
            .find(|r| r.setup.formation == f && r.setup.xi == 0.0)
            .cloned()
        else {
            continue;
        };
        for r in runs.iter_mut().filter(|r| r.setup.formation == f) {
            r.order_change = order_change(&zero.kill_order, &r.kill_order);
            r.aim_change = (r.aim_per_kill() / zero.aim_per_kill() - 1.0).abs();
        }
    }
    runs
}

/// Every formation under each of `strategies` from its d(0), at every swept
/// xi: formation, then strategy, then xi ascending.
pub(super) fn start_setups(
    p: &Params,
    cfg: &SimConfig,
    sweep: &[SearchResult],
    strategies: &[Strategy],
) -> Vec<Setup> {
    Formation::ALL
        .into_iter()
        .flat_map(|f| strategies.iter().map(move |&s| (f, s)))
        .flat_map(|(f, s)| {
            let d0 = start_distance(cfg, sweep, f, s);
            p.xis.iter().map(move |&xi| Setup {
                formation: f,
                strategy: s,
                xi,
                distance: d0,
            })
        })
        .collect()
}

/// A formation's d(0) under `strategy`: its max distance at xi = 0 (d_min
/// if no start distance succeeded).
pub(super) fn start_distance(
    cfg: &SimConfig,
    sweep: &[SearchResult],
    f: Formation,
    strategy: Strategy,
) -> f64 {
    sweep
        .iter()
        .find(|r| r.case.formation == f && r.case.strategy == strategy && r.case.xi == 0.0)
        .map(|r| r.max_distance)
        .filter(|&d| d > 0.0)
        .unwrap_or(cfg.search.d_min)
}

/// One engagement's outcome, kill order and barrel path.
pub fn engage(cfg: &SimConfig, setup: Setup) -> (Outcome, Vec<usize>, f64) {
    let e = simulate(cfg, setup);
    let order = e
        .events
        .iter()
        .filter(|ev| ev.kind == EventKind::Kill)
        .map(|ev| ev.drone)
        .collect();
    (e.outcome, order, e.aim_path)
}

/// The claim under one reading: the mean of `change` over the runs at the
/// swept xis in `claim_high_xi`, per formation; holds if every formation's
/// exceeds `claim_path_min_change`. The value is the least formation's.
fn judged(p: &Params, runs: &[PathRun], change: fn(&PathRun) -> f64, what: &str) -> Reproduced {
    let mut least = f64::INFINITY;
    let mut parts = Vec::new();
    for f in Formation::ALL {
        let cs: Vec<f64> = runs
            .iter()
            .filter(|r| r.setup.formation == f && within(r.setup.xi, &p.claim_high_xi))
            .map(change)
            .collect();
        let m = turret_numeric::stats::mean(&cs);
        // NaN (no kill to compare) is the least: it fails the claim.
        least = least_or_nan(least, m);
        let d0 = runs
            .iter()
            .find(|r| r.setup.formation == f)
            .map_or(f64::NAN, |r| r.setup.distance);
        parts.push(format!("{} (d = {d0:.1} m) {m:.2}", f.name()));
    }
    Reproduced::holds_at(
        least > p.claim_path_min_change,
        least,
        format!(
            "direct, {what} against xi = 0, mean over the swept xis in {:?}: {} (each needs > {})",
            p.claim_high_xi,
            parts.join(", "),
            p.claim_path_min_change
        ),
    )
}

/// Claim `turret-path-changes` on one policy's runs: the kill order
/// (chosen) and the barrel's angular path per kill (other reading).
pub fn path_changes(p: &Params, runs: &[PathRun]) -> Reproduced {
    let order = judged(
        p,
        runs,
        |r| r.order_change,
        "share of the first kills shot in another order",
    );
    let aim = judged(
        p,
        runs,
        |r| r.aim_change,
        "relative change of the barrel's angular path per kill",
    );
    order.under_reading("kill order", [("barrel's angular path per kill", aim)])
}

/// Table `turret_path`: every policy's runs (the stage's first).
pub fn table(runs: &[(bool, &[PathRun])]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(bool, &PathRun)> = runs
        .iter()
        .flat_map(|&(policy, rs)| rs.iter().map(move |r| (policy, r)))
        .collect();
    let order = |r: &PathRun| {
        r.kill_order
            .iter()
            .map(|k| k.to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    Ok(df!(
        "full_effort" => rows.iter().map(|r| r.0).collect::<Vec<_>>(),
        "formation" => rows.iter().map(|r| r.1.setup.formation.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|r| r.1.setup.xi).collect::<Vec<_>>(),
        "d_m" => rows.iter().map(|r| r.1.setup.distance).collect::<Vec<_>>(),
        "outcome" => rows.iter().map(|r| r.1.outcome.name()).collect::<Vec<_>>(),
        "kills" => rows.iter().map(|r| r.1.kill_order.len() as u32).collect::<Vec<_>>(),
        "kill_order" => rows.iter().map(|r| order(r.1)).collect::<Vec<_>>(),
        "order_change" => rows.iter().map(|r| r.1.order_change).collect::<Vec<_>>(),
        "aim_path_rad" => rows.iter().map(|r| r.1.aim_path).collect::<Vec<_>>(),
        "aim_path_per_kill_rad" => rows.iter().map(|r| r.1.aim_per_kill()).collect::<Vec<_>>(),
        "aim_change" => rows.iter().map(|r| r.1.aim_change).collect::<Vec<_>>(),
    )?)
}

#[cfg(test)]
mod tests {
    use super::super::tests::{holds_per_reading as holds, params};
    use super::*;
    use turret_sim::exposure::repulsion_exposure;

    #[test]
    fn order_change_counts_the_positions_that_differ() {
        assert_eq!(order_change(&[1, 2, 3, 4], &[1, 2, 3, 4]), 0.0);
        assert_eq!(order_change(&[1, 2, 3, 4], &[2, 1, 3, 4]), 0.5);
        // Only the shorter list's length is compared.
        assert_eq!(order_change(&[1, 2, 3, 4], &[1, 5]), 0.5);
        assert!(order_change(&[], &[1]).is_nan());
    }

    #[test]
    fn kill_order_matches_the_shot_times_measured_apart() {
        // The exposure module steps the engagement itself and notes when
        // each drone stops being alive; sorted by that time, the drones
        // must come in the order of the kill events.
        let p = params();
        let cfg = p.sim_config(1);
        for xi in [0.0, 0.5] {
            let setup = Setup {
                formation: Formation::Plane,
                strategy: Strategy::Direct,
                xi,
                distance: 14.0,
            };
            let (_, order, _) = engage(&cfg, setup);
            let (_, drones) = repulsion_exposure(&cfg, setup);
            let mut shot: Vec<(f64, usize)> = drones
                .iter()
                .filter_map(|x| x.shot.map(|(t, _)| (t, x.drone)))
                .collect();
            shot.sort_by(|a, b| a.0.total_cmp(&b.0));
            assert!(order.len() >= 5, "xi {xi}: only {} kills", order.len());
            assert_eq!(order, shot.iter().map(|s| s.1).collect::<Vec<_>>());
        }
    }

    fn run(formation: Formation, xi: f64, order_change: f64, aim_change: f64) -> PathRun {
        PathRun {
            setup: Setup {
                formation,
                strategy: Strategy::Direct,
                xi,
                distance: 20.0,
            },
            outcome: Outcome::AllKilled,
            kill_order: vec![0],
            aim_path: 1.0,
            order_change,
            aim_change,
        }
    }

    #[test]
    fn every_formation_must_change_its_path_at_high_xi() {
        let p = params();
        // Order changes by half at high xi everywhere; the barrel path only
        // in two formations.
        let mut runs = Vec::new();
        for f in Formation::ALL {
            for &xi in &p.xis {
                let high = within(xi, &p.claim_high_xi);
                let aim = if f == Formation::Cylinder { 0.1 } else { 0.5 };
                runs.push(run(f, xi, if high { 0.5 } else { 0.0 }, aim));
            }
        }
        assert_eq!(holds(&path_changes(&p, &runs)), vec![true, false]);
        // One formation that keeps its order fails the chosen reading.
        for r in runs
            .iter_mut()
            .filter(|r| r.setup.formation == Formation::Plane)
        {
            r.order_change = 0.0;
        }
        assert_eq!(holds(&path_changes(&p, &runs)), vec![false, false]);
    }
}
