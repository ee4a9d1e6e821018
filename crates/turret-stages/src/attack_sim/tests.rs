use turret_sim::distance_grid::SuccessProfile;
use turret_sim::{Case, EngagementResult, Formation, Outcome, SearchResult, Setup, Strategy};

use super::claims::{evaluate, evaluate_benefits, more_discontinuities};
use super::*;
use turret_pipeline::testing::pipeline_file;

pub(super) fn params() -> Params {
    let text = std::fs::read_to_string(pipeline_file("attack-sim")).unwrap();
    let doc: toml::Table = text.parse().unwrap();
    doc["params"].clone().try_into().unwrap()
}

/// A synthetic sweep where `d(formation, strategy, xi)` is given.
pub(super) fn sweep(d: impl Fn(Formation, Strategy, f64) -> f64) -> Vec<SearchResult> {
    let xis: Vec<f64> = (0..=10).map(|k| k as f64 / 10.0).collect();
    let mut out = Vec::new();
    for f in Formation::ALL {
        for s in Strategy::ALL {
            for &xi in &xis {
                out.push(SearchResult {
                    case: Case {
                        formation: f,
                        strategy: s,
                        xi,
                    },
                    max_distance: d(f, s, xi),
                    trials: vec![],
                });
            }
        }
    }
    out
}

fn verdicts(r: &[SearchResult]) -> Vec<bool> {
    evaluate(&params(), r)
        .into_iter()
        .map(|(_, v)| matches!(v, Reproduced::Holds { holds: true, .. }))
        .collect()
}

#[test]
fn the_papers_picture_passes_every_claim() {
    // Direct: flat cylinder, plane and half-cylinder falling with xi;
    // indirect: above direct, cylinder rising with xi.
    let r = sweep(|f, s, xi| match (s, f) {
        (Strategy::Direct, Formation::Cylinder) => 40.0 + if xi > 0.0 { 3.0 } else { 0.0 },
        (Strategy::Direct, _) => 30.0 - 15.0 * xi,
        (Strategy::Indirect, Formation::Cylinder) => 60.0 + 30.0 * xi,
        (Strategy::Indirect, _) => 50.0 - 10.0 * xi,
    });
    assert_eq!(verdicts(&r), vec![true; 5]);
}

#[test]
fn a_flat_world_fails_the_sensitive_claims() {
    let r = sweep(|_, _, _| 40.0);
    assert_eq!(verdicts(&r), vec![true, false, false, false, false]);
}

#[test]
fn the_shipped_params_validate() {
    assert!(params().validate().is_ok());
    let mut p = params();
    p.record_xi = 0.55;
    assert_eq!(p.validate().unwrap_err().field, "record_xi");
    let mut p = params();
    p.formations.pop();
    assert_eq!(p.validate().unwrap_err().field, "formations");
}

#[test]
fn bad_discontinuity_params_name_the_field() {
    let mut p = params();
    p.claim_small_xi = vec![0.3, 0.1];
    assert_eq!(p.validate().unwrap_err().field, "claim_small_xi");
    let mut p = params();
    p.claim_small_xi = vec![0.31, 0.39];
    assert_eq!(p.validate().unwrap_err().field, "claim_small_xi");
    let mut p = params();
    p.discontinuity_xis = vec![0.0, 0.55];
    let err = p.validate().unwrap_err();
    assert_eq!(err.field, "discontinuity_xis");
    assert!(err.rule.contains("not one of xis"), "{}", err.rule);
    let mut p = params();
    p.discontinuity_xis.clear();
    assert_eq!(p.validate().unwrap_err().field, "discontinuity_xis");
    let mut p = params();
    p.discontinuity_step_m = 0.0;
    assert_eq!(p.validate().unwrap_err().field, "discontinuity_step_m");
    let mut p = params();
    p.discontinuity_step_m = 1e-3;
    assert!(p.validate().unwrap_err().rule.contains("too fine"));
    let mut p = params();
    p.discontinuity_extent = 0.5;
    assert_eq!(p.validate().unwrap_err().field, "discontinuity_extent");
}

/// A claim's verdict under its chosen reading, then under each other
/// reading in order: whether each holds.
pub(super) fn holds_per_reading(v: &Reproduced) -> Vec<bool> {
    let Reproduced::Read(r) = v else {
        panic!("{v:?}")
    };
    std::iter::once(&r.result)
        .chain(r.others.iter().map(|o| &o.1))
        .map(|x| matches!(x, Reproduced::HoldsAt { holds: true, .. }))
        .collect()
}

fn holds(v: &Reproduced) -> bool {
    match v {
        Reproduced::Holds { holds, .. } | Reproduced::HoldsAt { holds, .. } => *holds,
        Reproduced::Read(r) => holds(&r.result),
        Reproduced::Value(_)
        | Reproduced::Interval { .. }
        | Reproduced::NotRun { .. }
        | Reproduced::Unresolved { .. } => panic!("judged qualitative claims only"),
    }
}

fn benefit_verdicts(r: &[SearchResult]) -> Vec<bool> {
    evaluate_benefits(&params(), r)
        .iter()
        .map(|(_, v)| holds(v))
        .collect()
}

#[test]
fn the_benefit_claims_need_more_than_the_material_share_of_d0() {
    // The shipped share is 5 % of d(0). The paper's picture: the direct
    // cylinder gains 3 m (of 40) at small xi, nobody loses at low xi, the
    // half-cylinder gains 3 m at high xi, the indirect plane and
    // half-cylinder rise with xi.
    let r = sweep(|f, s, xi| match (s, f) {
        (Strategy::Direct, Formation::Cylinder) => 40.0 + if xi > 0.0 { 3.0 } else { 0.0 },
        (Strategy::Direct, Formation::HalfCylinder) => 30.0 + if xi > 0.6 { 3.0 } else { 0.0 },
        (Strategy::Direct, _) => 20.0,
        (Strategy::Indirect, _) => 30.0 + 10.0 * xi,
    });
    assert_eq!(benefit_verdicts(&r), vec![true; 4]);
    // Gains within 5 % of d(0) are not gains; a low-xi loss of 0.4 m of 20
    // is no harm, one of 1.5 m is.
    let r = sweep(|f, s, xi| match (s, f) {
        (Strategy::Direct, Formation::Plane) => 20.0 - if xi > 0.0 { 0.4 } else { 0.0 },
        _ => 30.0 + if xi > 0.0 { 0.5 } else { 0.0 },
    });
    assert_eq!(benefit_verdicts(&r), vec![false, true, false, false]);
    let r = sweep(|f, _, xi| match f {
        Formation::Plane => 20.0 - if xi > 0.0 { 1.5 } else { 0.0 },
        _ => 30.0,
    });
    assert!(!benefit_verdicts(&r)[1]);
}

fn profile(strategy: Strategy, bits: &[bool]) -> SuccessProfile {
    SuccessProfile {
        case: Case {
            formation: Formation::Plane,
            strategy,
            xi: 0.0,
        },
        outcomes: bits
            .iter()
            .enumerate()
            .map(|(k, &b)| (5.0 + k as f64, b))
            .collect(),
    }
}

#[test]
fn discontinuities_are_judged_on_the_grid_with_the_curves_as_the_literal_reading() {
    let p = params();
    // Direct curves smooth, indirect ones with a 20 m jump: the literal
    // reading holds. Grids: direct monotone, indirect with a pocket.
    let r = sweep(|_, s, xi| match s {
        Strategy::Direct => 30.0,
        Strategy::Indirect => 50.0 + if xi > 0.45 { 20.0 } else { 0.0 },
    });
    let grids = [
        profile(Strategy::Direct, &[true, true, false]),
        profile(Strategy::Indirect, &[true, false, true, false]),
    ];
    let Reproduced::Read(got) = more_discontinuities(&p, &r, &grids) else {
        panic!("the claim has readings")
    };
    assert!(holds(&got.result));
    assert!(holds(&got.others[0].1));
    // Swap the grids: the chosen reading fails, the literal one still holds.
    let grids = [
        profile(Strategy::Direct, &[true, false, true, false]),
        profile(Strategy::Indirect, &[true, true, false]),
    ];
    let Reproduced::Read(got) = more_discontinuities(&p, &r, &grids) else {
        panic!("the claim has readings")
    };
    assert!(!holds(&got.result));
    assert!(holds(&got.others[0].1));
    // The drop to 0 at xi = 1 (no goal force) is not counted as a jump.
    let flat = sweep(|_, _, xi| if xi > 0.95 { 0.0 } else { 40.0 });
    let Reproduced::Read(got) = more_discontinuities(&p, &flat, &[]) else {
        panic!("the claim has readings")
    };
    assert!(!holds(&got.others[0].1));
    assert!(format!("{:?}", got.others[0].1).contains("direct 0, indirect 0"));
}

#[test]
fn slew_acceleration_and_over_the_top_are_validated_and_mapped() {
    // The defaults keep the paper's turret: rate limits only, elevation in [-90, 90].
    let cfg = params().sim_config(1);
    assert_eq!(cfg.turret.slew_acceleration, None);
    assert_eq!(cfg.turret.tilt_limits, None);
    let mut p = params();
    p.slew_acceleration_deg_s2 = vec![600.0, 300.0];
    p.tilt_limits_deg = vec![-90.0, 180.0];
    assert!(p.validate().is_ok());
    let cfg = p.sim_config(1);
    let (pan, tilt) = cfg.turret.slew_acceleration.unwrap();
    assert!(
        (pan - 600f64.to_radians()).abs() < 1e-12 && (tilt - 300f64.to_radians()).abs() < 1e-12
    );
    assert_eq!(
        cfg.turret.tilt_limits,
        Some((-std::f64::consts::FRAC_PI_2, std::f64::consts::PI))
    );
    for bad in [
        vec![600.0],
        vec![600.0, f64::NAN],
        vec![0.0, 100.0],
        vec![1.0, 2.0, 3.0],
    ] {
        let mut p = params();
        p.slew_acceleration_deg_s2 = bad.clone();
        assert_eq!(
            p.validate().unwrap_err().field,
            "slew_acceleration_deg_s2",
            "{bad:?}"
        );
    }
    let mut p = params();
    p.tilt_limits_deg = vec![-90.0, 181.0];
    assert_eq!(p.validate().unwrap_err().field, "tilt_limits_deg");
}

#[test]
fn bad_scaling_params_name_the_field() {
    let with = |f: fn(&mut Params)| {
        let mut p = params();
        f(&mut p);
        p.validate().unwrap_err()
    };
    let e = with(|p| p.scaling_drones.truncate(2));
    assert_eq!(e.field, "scaling_drones");
    assert!(e.rule.contains("at least 3"), "{}", e.rule);
    let e = with(|p| p.scaling_drones[1] = [18, 19]);
    assert!(e.rule.contains("rows must be 1..=n"), "{}", e.rule);
    let e = with(|p| p.scaling_drones.swap(0, 1));
    assert!(e.rule.contains("strictly increasing"), "{}", e.rule);
    assert_eq!(
        with(|p| p.scaling_drones[0] = [0, 0]).field,
        "scaling_drones"
    );
    assert_eq!(with(|p| p.scaling_xi = f64::NAN).field, "scaling_xi");
    assert_eq!(
        with(|p| p.claim_scaling_max_slope = -1.0).field,
        "claim_scaling_max_slope"
    );
    for (field, bad) in [
        (
            "claim_entry_min_difference",
            with(|p| p.claim_entry_min_difference = f64::NAN),
        ),
        (
            "claim_entry_min_difference",
            with(|p| p.claim_entry_min_difference = 1.5),
        ),
        (
            "claim_entry_min_count",
            with(|p| p.claim_entry_min_count = 0),
        ),
    ] {
        assert_eq!(bad.field, field);
    }
    // Empty turns the searches off (the sensitivity and model-space bases).
    let mut p = params();
    p.scaling_drones.clear();
    p.claim_scaling_max_slope = 0.0;
    assert!(p.validate().is_ok());
}

/// Synthetic scaling searches with max distance `d(n)` in every cell.
fn scaling(p: &Params, d: impl Fn(usize) -> f64) -> Vec<compute::ScalingRun> {
    let mut out = Vec::new();
    for &[n, rows] in &p.scaling_drones {
        for f in p.formation_list() {
            for s in Strategy::ALL {
                out.push(compute::ScalingRun {
                    n,
                    rows,
                    search: SearchResult {
                        case: Case {
                            formation: f,
                            strategy: s,
                            xi: p.scaling_xi,
                        },
                        max_distance: d(n),
                        trials: vec![],
                    },
                    tour_s: 0.0,
                    clear_s: None,
                });
            }
        }
    }
    out
}

/// The number a `HoldsAt` verdict carries.
fn slope_of(v: &Reproduced) -> f64 {
    match v {
        Reproduced::HoldsAt { value, .. } => *value,
        _ => panic!("a verdict with its slope"),
    }
}

#[test]
fn survivability_growing_as_sqrt_n_holds_and_faster_fails() {
    use super::claims::sqrt_n_survivability;
    let p = params();
    let at = |d: &dyn Fn(usize) -> f64| sqrt_n_survivability(&p, &scaling(&p, d));
    let sqrt = at(&|n| 7.0 * (n as f64).sqrt());
    assert!(holds(&sqrt));
    assert!((slope_of(&sqrt) - 0.5).abs() < 1e-12);
    // Slower growth holds ("only" bounds it from above); n^0.7 does not.
    assert!(holds(&at(&|n| 20.0 + (n as f64).ln())));
    let fast = at(&|n| 3.0 * (n as f64).powf(0.7));
    assert!(!holds(&fast));
    assert!((slope_of(&fast) - 0.7).abs() < 1e-12);
    // A size with no success at any distance fails the claim.
    assert!(!holds(&at(&|n| if n == 8 {
        0.0
    } else {
        (n as f64).sqrt()
    })));
    assert!(!holds(&sqrt_n_survivability(&p, &[])));
}

/// A search trial with only its distance, outcome and end time set.
fn trial(distance: f64, outcome: Outcome, time: f64) -> EngagementResult {
    EngagementResult {
        setup: Setup {
            formation: Formation::Plane,
            strategy: Strategy::Direct,
            xi: 0.0,
            distance,
        },
        outcome,
        time,
        kills: 0,
        aim_path: 0.0,
        pan_travel: 0.0,
        drone_steps: 0,
        entered_safety_region: vec![],
        events: vec![],
        frames: vec![],
    }
}

#[test]
fn clear_time_is_the_closest_all_killed_trial_beyond_the_max_distance() {
    let hit = Outcome::TurretHit { drone: 0 };
    let search = |trials| SearchResult {
        case: Case {
            formation: Formation::Plane,
            strategy: Strategy::Direct,
            xi: 0.0,
        },
        max_distance: 10.0,
        trials,
    };
    let s = search(vec![
        trial(10.0, hit, 1.0),
        trial(14.0, Outcome::AllKilled, 3.0),
        trial(8.0, Outcome::AllKilled, 9.0),
        trial(12.0, Outcome::AllKilled, 2.5),
        trial(11.0, Outcome::Timeout, 7.0),
    ]);
    assert_eq!(compute::clear_time(&s), Some(2.5));
    assert_eq!(
        compute::clear_time(&search(vec![trial(10.0, hit, 1.0)])),
        None
    );
}

#[test]
fn the_exposure_summary_reads_only_the_shot_drones() {
    use turret_sim::exposure::Exposure;
    let drone = |k, first_in_cone, time_in_cone, shot| Exposure {
        drone: k,
        first_in_cone,
        time_in_cone,
        shot,
    };
    let drones = [
        // in the cone from the start, shot at t = 2 s, 10 m out (entered 40 m out)
        drone(0, Some((0.0, 40.0)), 1.5, Some((2.0, 10.0))),
        // shot without ever entering the cone: counts for time in cone only
        drone(1, None, 0.0, Some((3.0, 12.0))),
        // entered at 1 s, 30 m out, shot at 5 s, 15 m out
        drone(2, Some((1.0, 30.0)), 3.5, Some((5.0, 15.0))),
        // never shot: ignored by every statistic but counted at the start
        drone(3, Some((0.0, 50.0)), 9.0, None),
    ];
    let s = compute::ExposureSummary::of(&drones);
    assert_eq!((s.shot, s.in_cone_at_start), (3, 2));
    assert_eq!(s.median_time_in_cone_s, 1.5); // of 1.5, 0.0, 3.5
    assert_eq!(s.max_time_in_cone_s, 3.5);
    assert_eq!(s.median_warning_s, 3.0); // of 2 and 4
    assert_eq!(s.max_warning_s, 4.0);
    assert_eq!(s.median_entry_over_kill_range, 3.0); // of 4 and 2
    let none = compute::ExposureSummary::of(&drones[3..]);
    assert_eq!((none.shot, none.in_cone_at_start), (0, 1));
    assert!(none.median_time_in_cone_s.is_nan() && none.max_warning_s.is_nan());
}

#[test]
fn the_fig9_findings_are_declared_claims_judged_in_their_order() {
    let cfg = turret_pipeline::config::StageConfig::load(&pipeline_file("attack-sim")).unwrap();
    let declared: Vec<&str> = cfg.claims.iter().map(|c| c.id.as_str()).collect();
    for id in claims::FINDINGS {
        assert!(
            declared.contains(&id),
            "{id} is not a claim of attack-sim.toml"
        );
    }
    let p = params();
    let judged: Vec<&str> = evaluate(&p, &sweep(|_, _, _| 10.0))
        .into_iter()
        .map(|(id, _)| id)
        .collect();
    assert_eq!(judged, claims::FINDINGS);
}

#[test]
fn two_thrust_policies_make_one_flat_set_of_readings_with_the_default_chosen() {
    use super::claims::by_policy;
    let plain = by_policy(
        ("full effort", Reproduced::holds(true, "a")),
        ("force balance", Reproduced::holds(false, "b")),
    );
    let Reproduced::Read(r) = plain else {
        panic!("not read: {plain:?}")
    };
    assert_eq!(r.chosen, "full effort");
    assert_eq!(r.result, Reproduced::holds(true, "a"));
    assert_eq!(
        r.others,
        vec![("force balance".to_string(), Reproduced::holds(false, "b"))]
    );

    // A claim with readings of its own keeps them under each policy.
    let own = |h: bool| {
        Reproduced::holds(h, "grid").under_reading("grid", [("curves", Reproduced::holds(!h, "c"))])
    };
    let Reproduced::Read(r) = by_policy(("full effort", own(true)), ("force balance", own(false)))
    else {
        panic!("not read")
    };
    let names: Vec<&str> = r.others.iter().map(|o| o.0.as_str()).collect();
    assert_eq!(r.chosen, "full effort; grid");
    assert_eq!(
        names,
        [
            "full effort; curves",
            "force balance; grid",
            "force balance; curves"
        ]
    );
    assert_eq!(r.result, Reproduced::holds(true, "grid"));
}

#[test]
fn every_claim_is_judged_under_both_thrust_policies_on_their_own_sweeps() {
    // The same synthetic world under the default, and one where the plane
    // and half-cylinder are hurt by high xi under the other policy: the
    // hurt claims then hold only under the other reading.
    let p = params();
    let flat = sweep(|f, s, _| match (f, s) {
        (_, Strategy::Indirect) => 60.0,
        _ => 40.0,
    });
    let hurt = sweep(|f, s, xi| match (f, s) {
        (_, Strategy::Indirect) => 60.0,
        (Formation::Cylinder, _) => 40.0,
        _ if xi >= 0.7 => 10.0,
        _ => 40.0,
    });
    let other = compute::PolicyRun {
        params: Params {
            full_effort: !p.full_effort,
            ..p.clone()
        },
        sweep: hurt,
        profiles: vec![],
        scaling: vec![],
        first_failures: vec![],
        paths: vec![],
        spread: vec![],
        entry: vec![],
        high_latitude: vec![],
        rerun: super::determinism::Rerun {
            full_effort: !p.full_effort,
            cells: vec![],
        },
    };
    let chosen = super::claims::policy_name(p.full_effort);
    let judged = |sw: &[SearchResult], q: &Params| evaluate(q, sw);
    let mine = judged(&flat, &p);
    let theirs = judged(&other.sweep, &other.params);
    for ((id, a), (_, b)) in mine.into_iter().zip(theirs) {
        let read = super::claims::by_policy(
            (chosen, a.clone()),
            (
                super::claims::policy_name(other.params.full_effort),
                b.clone(),
            ),
        );
        let Reproduced::Read(r) = read else {
            panic!("{id}")
        };
        assert_eq!((r.chosen.as_str(), &r.result), (chosen, &a), "{id}");
        assert_eq!(r.others, vec![("force balance".to_string(), b)], "{id}");
    }
    let hurt_under = |sw: &[SearchResult], q: &Params| holds(&evaluate(q, sw)[1].1);
    assert!(!hurt_under(&flat, &p));
    assert!(hurt_under(&other.sweep, &other.params));
}

#[test]
fn a_comparison_within_one_search_step_of_its_threshold_is_unresolved() {
    use super::claims::{Margin, resolved};
    let v = |d: f64| Reproduced::holds_at(d > 2.0, d, "x");
    let m = |d: f64| Margin {
        difference: d,
        threshold: 2.0,
    };
    let unresolved = |r: &Reproduced| matches!(r, Reproduced::Unresolved { .. });
    // A fine search (0.125 m, 16x finer than 2 m) decides all but the band.
    assert!(!unresolved(&resolved(v(2.2), m(2.2), 0.125)));
    assert!(!unresolved(&resolved(v(0.0), m(0.0), 0.125)));
    assert!(unresolved(&resolved(v(2.1), m(2.1), 0.125)));
    assert!(unresolved(&resolved(v(1.9), m(1.9), 0.125)));
    // A coarse one (2 m, not 4x finer): a difference within one step of
    // none is unresolved too, a large one is decided.
    assert!(unresolved(&resolved(v(0.0), m(0.0), 2.0)));
    assert!(unresolved(&resolved(v(3.9), m(3.9), 2.0)));
    assert!(!unresolved(&resolved(v(4.5), m(4.5), 2.0)));
    assert!(!unresolved(&resolved(v(-2.5), m(-2.5), 2.0)));
}

#[test]
fn the_search_resolution_is_its_last_step() {
    let p = params();
    let at = |step_min_m: f64| {
        Params {
            step_min_m,
            ..p.clone()
        }
        .search_resolution()
    };
    assert_eq!(at(0.125), 0.125);
    assert_eq!(at(0.5), 0.5);
    assert_eq!(at(0.3), 0.5);
    assert_eq!(at(2.0), 2.0);
}

/// An indirect trial at `d` with per-drone entry flags and an outcome.
fn entry_trial(d: f64, entered: &[bool], outcome: Outcome) -> EngagementResult {
    EngagementResult {
        setup: Setup {
            formation: Formation::Plane,
            strategy: Strategy::Indirect,
            xi: 0.0,
            distance: d,
        },
        entered_safety_region: entered.to_vec(),
        ..trial(d, outcome, 1.0)
    }
}

#[test]
fn entry_cells_count_each_distance_once_and_the_hitters_entry() {
    use super::safety_entry::entry_cells;
    let p = params();
    let hit = |drone| Outcome::TurretHit { drone };
    let trials = vec![
        entry_trial(30.0, &[false, true], hit(1)),
        entry_trial(46.0, &[false, false], Outcome::AllKilled),
        entry_trial(38.0, &[true, false], hit(0)),
        entry_trial(46.0, &[false, false], Outcome::AllKilled), // a return
        entry_trial(42.0, &[true, false], hit(1)),
    ];
    let indirect = |xi: f64, trials: Vec<EngagementResult>| SearchResult {
        case: Case {
            formation: Formation::Plane,
            strategy: Strategy::Indirect,
            xi,
        },
        max_distance: 42.0,
        trials,
    };
    let mut direct = indirect(0.0, trials.clone());
    direct.case.strategy = Strategy::Direct;
    let cells = entry_cells(
        &p,
        &[indirect(0.0, trials.clone()), direct, indirect(1.0, trials)],
    );
    // the direct search and xi = 1 are left out
    assert_eq!(cells.len(), 1);
    let c = &cells[0];
    assert_eq!(
        (
            c.engagements,
            c.entered,
            c.entered_succeeded,
            c.not_entered_succeeded
        ),
        (4, 3, 3, 0)
    );
    // drone 1 hit at 42 m without having entered
    assert_eq!(c.hits_by_entered_drone, 2);
}

#[test]
fn entry_claim_compares_success_shares_and_needs_enough_of_each_group() {
    use super::safety_entry::{EntryCell, entry_defeats};
    let p = params();
    let cell = |entered, won_in, not_entered, won_out| EntryCell {
        formation: "plane",
        xi: 0.0,
        engagements: entered + not_entered,
        entered,
        entered_succeeded: won_in,
        not_entered_succeeded: won_out,
        hits_by_entered_drone: won_in,
    };
    let value = |v: &Reproduced| match v {
        Reproduced::HoldsAt { value, .. } => *value,
        Reproduced::Unresolved { value, .. } => value.unwrap(),
        other => panic!("{other:?}"),
    };
    // 60 % against 10 %: holds by 0.5
    let v = entry_defeats(&p, &[cell(10, 6, 10, 1), cell(10, 6, 10, 1)]);
    assert!(holds(&v), "{v:?}");
    assert!((value(&v) - 0.5).abs() < 1e-12);
    // 30 % against 20 %: a difference below claim_entry_min_difference fails
    let v = entry_defeats(&p, &[cell(20, 6, 20, 4)]);
    assert!(
        !holds(&v) && matches!(v, Reproduced::HoldsAt { .. }),
        "{v:?}"
    );
    // too few engagements without entry: unresolved, whatever the shares
    let few = p.claim_entry_min_count - 1;
    let v = entry_defeats(&p, &[cell(40, 30, few, 0)]);
    assert!(matches!(v, Reproduced::Unresolved { .. }), "{v:?}");
}

#[test]
fn high_latitude_claim_needs_every_formation_shorter_by_the_material_share() {
    use super::high_latitude::{HighLatitudeCell, Hitter, counters};
    let p = params();
    let none = Hitter {
        start_elevation_deg: f64::NAN,
        entered: None,
    };
    let cells = |high: &dyn Fn(Formation) -> f64| -> Vec<HighLatitudeCell> {
        Formation::ALL
            .into_iter()
            .flat_map(|f| {
                [0.0, 0.5, 1.0].map(|xi| HighLatitudeCell {
                    formation: f,
                    xi,
                    stage_rule_max: if xi < 1.0 { 40.0 } else { 0.0 },
                    // xi = 1 is outside the claim's range: a large value there must not count
                    high_latitude_max: if xi < 1.0 { high(f) } else { 500.0 },
                    stage_rule_hitter: none,
                    high_latitude_hitter: none,
                })
            })
            .collect()
    };
    // 40 -> 20 m everywhere: holds, shorter by 20 m
    let v = counters(&p, &cells(&|_| 20.0));
    assert!(holds(&v), "{v:?}");
    // one formation longer: fails, the value is that formation's (negative) shortening
    let v = counters(
        &p,
        &cells(&|f| if f == Formation::Cylinder { 60.0 } else { 20.0 }),
    );
    assert!(!holds(&v), "{v:?}");
    assert!(matches!(v, Reproduced::HoldsAt { value, .. } if (value + 20.0).abs() < 1e-12));
    // shorter by exactly the threshold (5 % of 40 m = 2 m) is within a search
    // step of it: unresolved
    let v = counters(&p, &cells(&|_| 38.0));
    assert!(matches!(v, Reproduced::Unresolved { .. }), "{v:?}");
}

#[test]
fn indirect_must_lead_direct_by_the_material_share_in_every_cell() {
    use super::claims::{beats_margin, evaluate_resolved};
    // Direct 40 m everywhere, so the material lead is 0.05 x 40 = 2 m.
    // Indirect 43 m leads by 3 m (holds); one plane cell at 41.5 m leads
    // by 1.5 m, ahead but not significantly (fails, and that cell is the
    // margin's); the same world at a 1 m step leaves 1.5 m within one step
    // of the 2 m threshold (unresolved).
    let p = params();
    let lead = |short: f64| {
        sweep(move |f, s, xi| match s {
            Strategy::Direct => 40.0,
            _ if f == Formation::Plane && (xi - 0.4).abs() < 1e-9 => 40.0 + short,
            _ => 43.0,
        })
    };
    let (v, m) = beats_margin(&p, &lead(3.0));
    assert!(holds(&v), "{v:?}");
    assert!((m.difference - 3.0).abs() < 1e-9 && (m.threshold - 2.0).abs() < 1e-9);
    let (v, m) = beats_margin(&p, &lead(1.5));
    assert!(!holds(&v), "{v:?}");
    assert!((m.difference - 1.5).abs() < 1e-9);
    // The family's Fig. 9 verdict is the same, as a plain verdict.
    assert!(!verdicts(&lead(1.5))[3]);
    assert!(verdicts(&lead(3.0))[3]);
    let coarse = Params {
        step_min_m: 1.0,
        ..params()
    };
    let judged = evaluate_resolved(&coarse, &lead(1.5));
    assert!(
        matches!(judged[3].1, Reproduced::Unresolved { .. }),
        "{:?}",
        judged[3]
    );
}

#[test]
fn a_ratio_within_one_steps_reach_of_its_threshold_is_unresolved() {
    use super::claims::{evaluate_resolved, ratio_step_bound};
    // Brute force: every mean of A and B moved by -s, 0 or +s; A / B never
    // moves by more than the bound, and the corner attains it.
    let (a, b, s): (f64, f64, f64) = (16.0, 14.0, 2.0);
    let mut largest: f64 = 0.0;
    for da in [-s, 0.0, s] {
        for db in [-s, 0.0, s] {
            largest = largest.max(((a + da) / (b + db) - a / b).abs());
        }
    }
    let bound = ratio_step_bound(a, b, s);
    assert!(largest <= bound + 1e-12 && (largest - bound).abs() < 1e-12);
    // The plane at 14 m for low xi and 16 m for high xi: ratio 1.14 against
    // the limit 0.9, decided at a fine step, unresolved at 2 m.
    let world = sweep(|f, _, xi| match f {
        Formation::Plane if xi >= 0.65 => 16.0,
        Formation::Plane => 14.0,
        _ => 40.0,
    });
    let at = |step_min_m: f64| {
        let p = Params {
            step_min_m,
            ..params()
        };
        evaluate_resolved(&p, &world)[1].1.clone()
    };
    assert!(!holds(&at(0.125)));
    assert!(
        matches!(at(2.0), Reproduced::Unresolved { .. }),
        "{:?}",
        at(2.0)
    );
}
