//! Whether repulsion spreads the drones (the Conclusions' "repulsion
//! spreads the drones to fill in gaps or to move to empty regions", said of
//! the indirect attack). Each formation and strategy is engaged from its
//! d(0) at every swept xi, and the live drones' directions from the turret
//! are measured ([`turret_sim::spread`]) at matched live counts: for each L
//! from n - 1 down to 2, at the first step after which at most L drones
//! live, so that an engagement with fewer kills is not counted as more
//! spread. Claim `repulsion-spreads-drones` compares each xi with xi = 0
//! under indirect attack; the direct runs are the table's, for the
//! herding rows.

use turret_numeric::stats::mean;
use turret_pipeline::prelude::*;
use turret_sim::spread::{directions, largest_gap, nearest_neighbour_spread};
use turret_sim::{Engagement, Formation, Outcome, SearchResult, Setup, SimConfig, Strategy};

use super::claims::{least_or_nan, within};
use super::params::Params;
use super::turret_path::start_setups;

/// The live drones' spread when at most `live` of them live.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpreadSample {
    pub live: usize,
    /// Time of the step, s.
    pub time: f64,
    /// Mean nearest-neighbour angle between live directions, rad.
    pub spread: f64,
    /// Largest empty cap of directions, rad.
    pub gap: f64,
}

/// One engagement from a formation's d(0) at one xi, and how its spread
/// compares with the one at xi = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct SpreadRun {
    pub setup: Setup,
    pub outcome: Outcome,
    /// One sample per live count reached, n - 1 first.
    pub samples: Vec<SpreadSample>,
    /// Live counts sampled both here and at xi = 0.
    pub matched: usize,
    /// Mean over the matched live counts of S(xi) / S(0) - 1.
    pub spread_change: f64,
    /// Mean over the matched live counts of 1 - G(xi) / G(0).
    pub gap_change: f64,
}

/// Runs one engagement step by step and samples the spread at every live
/// count from n - 1 down to 2.
pub fn engage(cfg: &SimConfig, setup: Setup) -> (Outcome, Vec<SpreadSample>) {
    let mut e = Engagement::new(cfg, setup);
    let n = e.drones.len();
    let mut next = n.saturating_sub(1);
    let mut samples = Vec::new();
    loop {
        let done = e.step();
        let live = e.alive.iter().filter(|&&a| a).count();
        if next >= 2 && live <= next {
            let dirs = directions(
                e.drones
                    .iter()
                    .zip(&e.alive)
                    .filter(|(_, a)| **a)
                    .map(|(d, _)| &d.position),
            );
            let sample = |l| SpreadSample {
                live: l,
                time: e.time,
                spread: nearest_neighbour_spread(&dirs),
                gap: largest_gap(&dirs),
            };
            // A step that kills two drones at once serves both counts.
            while next >= 2 && live <= next {
                samples.push(sample(next));
                next -= 1;
            }
        }
        if let Some(o) = done {
            return (o, samples);
        }
    }
}

/// The engagement of every formation and strategy from its d(0) at every
/// swept xi (formation, then strategy, then xi ascending), each with its
/// change against xi = 0. `map` runs the engagements (in parallel, in order).
pub fn spread_runs(
    p: &Params,
    cfg: &SimConfig,
    sweep: &[SearchResult],
    map: impl Fn(&[Setup]) -> Vec<(Outcome, Vec<SpreadSample>)>,
) -> Vec<SpreadRun> {
    let setups = start_setups(p, cfg, sweep, &Strategy::ALL);
    let ran = map(&setups);
    let mut runs: Vec<SpreadRun> = setups
        .into_iter()
        .zip(ran)
        .map(|(setup, (outcome, samples))| SpreadRun {
            setup,
            outcome,
            samples,
            matched: 0,
            spread_change: f64::NAN,
            gap_change: f64::NAN,
        })
        .collect();
    let zeros: Vec<SpreadRun> = runs.iter().filter(|r| r.setup.xi == 0.0).cloned().collect();
    for r in &mut runs {
        let same = |z: &&SpreadRun| {
            z.setup.formation == r.setup.formation && z.setup.strategy == r.setup.strategy
        };
        if let Some(zero) = zeros.iter().find(same) {
            (r.matched, r.spread_change, r.gap_change) = changes(&zero.samples, &r.samples);
        }
    }
    runs
}

/// (matched live counts, mean S / S0 - 1, mean 1 - G / G0) of `samples`
/// against `zero`'s at the live counts both reach (NaN for none).
pub fn changes(zero: &[SpreadSample], samples: &[SpreadSample]) -> (usize, f64, f64) {
    let pairs: Vec<(&SpreadSample, &SpreadSample)> = samples
        .iter()
        .filter_map(|s| zero.iter().find(|z| z.live == s.live).map(|z| (z, s)))
        .collect();
    if pairs.is_empty() {
        return (0, f64::NAN, f64::NAN);
    }
    let spread: Vec<f64> = pairs
        .iter()
        .map(|(z, s)| s.spread / z.spread - 1.0)
        .collect();
    let gap: Vec<f64> = pairs.iter().map(|(z, s)| 1.0 - s.gap / z.gap).collect();
    (pairs.len(), mean(&spread), mean(&gap))
}

/// The claim under one reading: per formation, the mean of `change` over
/// the indirect runs at the swept xis in `claim_gain_xi` (xi > 0); holds if
/// every formation's exceeds `claim_spread_min_change`. The value is the
/// least formation's (NaN, which fails, if one has nothing to compare).
fn judged(p: &Params, runs: &[SpreadRun], change: fn(&SpreadRun) -> f64, what: &str) -> Reproduced {
    let mut least = f64::INFINITY;
    let mut parts = Vec::new();
    for f in Formation::ALL {
        let cs: Vec<f64> = runs
            .iter()
            .filter(|r| {
                r.setup.formation == f
                    && r.setup.strategy == Strategy::Indirect
                    && r.setup.xi > 0.0
                    && within(r.setup.xi, &p.claim_gain_xi)
            })
            .map(change)
            .collect();
        let m = if cs.is_empty() { f64::NAN } else { mean(&cs) };
        least = least_or_nan(least, m);
        parts.push(format!("{} {m:+.3}", f.name()));
    }
    Reproduced::holds_at(
        least > p.claim_spread_min_change,
        least,
        format!(
            "indirect, {what} against xi = 0 at matched live counts, mean over the swept xis in {:?}: {} (each needs > {})",
            p.claim_gain_xi,
            parts.join(", "),
            p.claim_spread_min_change
        ),
    )
}

/// Claim `repulsion-spreads-drones` on one policy's runs: the
/// nearest-neighbour spread (chosen) and the largest empty gap (other).
pub fn spreads(p: &Params, runs: &[SpreadRun]) -> Reproduced {
    let nn = judged(
        p,
        runs,
        |r| r.spread_change,
        "relative rise of the mean nearest-neighbour angle",
    );
    let gap = judged(
        p,
        runs,
        |r| r.gap_change,
        "relative shrinking of the largest empty gap",
    );
    nn.under_reading("nearest-neighbour spread", [("largest empty gap", gap)])
}

/// Table `spread`: every policy's runs (the stage's first), one row per
/// engagement, with its spread and gap averaged over its samples.
pub fn table(runs: &[(bool, &[SpreadRun])]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(bool, &SpreadRun)> = runs
        .iter()
        .flat_map(|&(policy, rs)| rs.iter().map(move |r| (policy, r)))
        .collect();
    let over = |r: &SpreadRun, f: fn(&SpreadSample) -> f64| {
        let xs: Vec<f64> = r.samples.iter().map(f).collect();
        if xs.is_empty() {
            f64::NAN
        } else {
            mean(&xs).to_degrees()
        }
    };
    Ok(df!(
        "full_effort" => rows.iter().map(|r| r.0).collect::<Vec<_>>(),
        "formation" => rows.iter().map(|r| r.1.setup.formation.name()).collect::<Vec<_>>(),
        "strategy" => rows.iter().map(|r| r.1.setup.strategy.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|r| r.1.setup.xi).collect::<Vec<_>>(),
        "d_m" => rows.iter().map(|r| r.1.setup.distance).collect::<Vec<_>>(),
        "outcome" => rows.iter().map(|r| r.1.outcome.name()).collect::<Vec<_>>(),
        "live_counts" => rows.iter().map(|r| r.1.samples.len() as u32).collect::<Vec<_>>(),
        "matched" => rows.iter().map(|r| r.1.matched as u32).collect::<Vec<_>>(),
        "mean_spread_deg" => rows.iter().map(|r| over(r.1, |s| s.spread)).collect::<Vec<_>>(),
        "mean_gap_deg" => rows.iter().map(|r| over(r.1, |s| s.gap)).collect::<Vec<_>>(),
        "spread_change" => rows.iter().map(|r| r.1.spread_change).collect::<Vec<_>>(),
        "gap_change" => rows.iter().map(|r| r.1.gap_change).collect::<Vec<_>>(),
    )?)
}

/// Table `spread_samples`: every sample of every run (the stage's policy
/// first), the curves behind table `spread`.
pub fn samples_table(runs: &[(bool, &[SpreadRun])]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(bool, &SpreadRun, &SpreadSample)> = runs
        .iter()
        .flat_map(|&(policy, rs)| {
            rs.iter()
                .flat_map(move |r| r.samples.iter().map(move |s| (policy, r, s)))
        })
        .collect();
    Ok(df!(
        "full_effort" => rows.iter().map(|r| r.0).collect::<Vec<_>>(),
        "formation" => rows.iter().map(|r| r.1.setup.formation.name()).collect::<Vec<_>>(),
        "strategy" => rows.iter().map(|r| r.1.setup.strategy.name()).collect::<Vec<_>>(),
        "xi" => rows.iter().map(|r| r.1.setup.xi).collect::<Vec<_>>(),
        "live" => rows.iter().map(|r| r.2.live as u32).collect::<Vec<_>>(),
        "time_s" => rows.iter().map(|r| r.2.time).collect::<Vec<_>>(),
        "spread_deg" => rows.iter().map(|r| r.2.spread.to_degrees()).collect::<Vec<_>>(),
        "gap_deg" => rows.iter().map(|r| r.2.gap.to_degrees()).collect::<Vec<_>>(),
    )?)
}

#[cfg(test)]
mod tests {
    use super::super::tests::{holds_per_reading as holds, params};
    use super::*;
    use turret_sim::engagement::EventKind;
    use turret_sim::simulate;

    fn sample(live: usize, spread: f64, gap: f64) -> SpreadSample {
        SpreadSample {
            live,
            time: 0.0,
            spread,
            gap,
        }
    }

    #[test]
    fn changes_compare_matched_live_counts_only() {
        let zero = [sample(23, 0.10, 1.0), sample(22, 0.20, 1.0)];
        // Live count 21 has no partner; 23 and 22 rise by 50 % and 0 %.
        let with = [
            sample(23, 0.15, 0.5),
            sample(22, 0.20, 1.0),
            sample(21, 9.0, 0.0),
        ];
        let (m, s, g) = changes(&zero, &with);
        assert_eq!(m, 2);
        assert!((s - 0.25).abs() < 1e-12 && (g - 0.25).abs() < 1e-12);
        assert!(changes(&zero, &[]).1.is_nan());
    }

    #[test]
    fn samples_follow_the_kills_of_an_engagement_run_apart() {
        // The stepped engagement must be the one `simulate` runs: same
        // outcome, and a sample at every live count the kill events reach,
        // taken at the time of the kill that reached it.
        let p = params();
        let cfg = p.sim_config(1);
        let setup = Setup {
            formation: Formation::HalfCylinder,
            strategy: Strategy::Indirect,
            xi: 0.5,
            distance: 30.0,
        };
        let (outcome, samples) = engage(&cfg, setup);
        let run = simulate(&cfg, setup);
        assert_eq!(outcome, run.outcome);
        let kills: Vec<f64> = run
            .events
            .iter()
            .filter(|e| e.kind == EventKind::Kill)
            .map(|e| e.time)
            .collect();
        let n = p.n_drones;
        let reached = kills.len().min(n - 2);
        assert!(reached >= 3, "only {} kills", kills.len());
        assert_eq!(samples.len(), reached);
        for (k, s) in samples.iter().enumerate() {
            assert_eq!(s.live, n - 1 - k);
            assert!(
                (s.time - kills[k]).abs() < 1e-9,
                "{} vs {}",
                s.time,
                kills[k]
            );
            assert!(s.spread > 0.0 && s.gap > s.spread);
        }
    }

    fn run(formation: Formation, xi: f64, spread_change: f64, gap_change: f64) -> SpreadRun {
        SpreadRun {
            setup: Setup {
                formation,
                strategy: Strategy::Indirect,
                xi,
                distance: 20.0,
            },
            outcome: Outcome::TurretHit { drone: 0 },
            samples: Vec::new(),
            matched: 1,
            spread_change,
            gap_change,
        }
    }

    #[test]
    fn every_formation_must_spread_under_some_repulsion() {
        let p = params();
        // Spread rises by 10 % at every xi > 0; the gap shrinks only in two
        // formations.
        let mut runs = Vec::new();
        for f in Formation::ALL {
            for &xi in &p.xis {
                let on = xi > 0.0;
                let gap = if f == Formation::Cylinder { 0.0 } else { 0.1 };
                runs.push(run(
                    f,
                    xi,
                    if on { 0.1 } else { 0.0 },
                    if on { gap } else { 0.0 },
                ));
            }
        }
        assert_eq!(holds(&spreads(&p, &runs)), vec![true, false]);
        // One formation that keeps its spread fails the chosen reading.
        for r in runs
            .iter_mut()
            .filter(|r| r.setup.formation == Formation::Plane)
        {
            r.spread_change = 0.02;
        }
        assert_eq!(holds(&spreads(&p, &runs)), vec![false, false]);
        // Direct runs do not count.
        for r in &mut runs {
            r.setup.strategy = Strategy::Direct;
        }
        assert_eq!(holds(&spreads(&p, &runs)), vec![false, false]);
    }
}
