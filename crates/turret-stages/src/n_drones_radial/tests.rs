use std::f64::consts::{PI, TAU};

use super::claims::max_error;
use super::compute;
use super::*;

fn params() -> Params {
    Params {
        mc_n_max: 6,
        mc_trials: 20,
        confidence_level: 0.95,
        ellipse_coverage_sigmas: 3.0,
        ellipse_rank_tolerance: 1e-12,
        spacing_n_max: 15,
        epsilon: 1e-6,
        greedy_tie_rule: TieRuleName::KeepDirection,
        tie_tolerance: 1e-12,
        lp_n_max: 8,
        lp_face_slack: 1e-7,
        lp_unique_width: 1e-3,
        lp_angle_match: 1e-6,
        record_n: vec![4],
        record_frames_per_rad: 10.0,
    }
}

#[test]
fn n_drones_radial_validate_names_the_field() {
    assert!(params().validate().is_ok());
    let bad = |f: &dyn Fn(&mut Params), field: &str| {
        let mut p = params();
        f(&mut p);
        assert_eq!(p.validate().unwrap_err().field, field);
    };
    bad(&|p| p.epsilon = 1e-3, "epsilon");
    bad(&|p| p.epsilon = f64::NAN, "epsilon");
    bad(&|p| p.tie_tolerance = 1e-5, "tie_tolerance");
    bad(&|p| p.mc_trials = 1, "mc_trials");
    bad(&|p| p.confidence_level = 1.0, "confidence_level");
    bad(&|p| p.record_n = vec![0], "record_n");
    bad(&|p| p.record_n = vec![9], "record_n");
    bad(&|p| p.lp_face_slack = 0.0, "lp_face_slack");
    bad(
        &|p| p.ellipse_rank_tolerance = -1e-12,
        "ellipse_rank_tolerance",
    );
    bad(
        &|p| p.ellipse_rank_tolerance = 0.01,
        "ellipse_rank_tolerance",
    );
    bad(
        &|p| p.ellipse_rank_tolerance = f64::NAN,
        "ellipse_rank_tolerance",
    );
    bad(
        &|p| p.ellipse_coverage_sigmas = 0.0,
        "ellipse_coverage_sigmas",
    );
    bad(
        &|p| p.ellipse_coverage_sigmas = 1e6,
        "ellipse_coverage_sigmas",
    );
}

#[test]
fn n_drones_radial_spacing_rows_meet_their_formulas() {
    let p = params();
    let lp = compute::lp_spacings(&p).unwrap();
    let rows = compute::spacing_runs(&p, &lp);
    assert!(max_error(&rows, "greedy-exploit", Some("greedy")) < 1e-9);
    assert!(max_error(&rows, "doubling", None) < 1e-9);
    assert!(max_error(&rows, "lp", Some("optimal")) < 1e-7);
    // The printed optimal-turret formula is off by pi at n = 1.
    assert!((max_error(&rows, "greedy-exploit", Some("optimal")) - PI).abs() < 1e-9);
    assert!(rows.iter().all(|r| r.simulated_length <= TAU));
}

/// The never-CW and coverage rows can fail: prefer-cw turns clockwise on
/// eq. (8)'s spacing, and a coverage far from the level is outside the band.
#[test]
fn n_drones_radial_new_rows_can_fail() {
    use turret_pipeline::claims::Reproduced;
    let mut p = params();
    p.greedy_tie_rule = TieRuleName::PreferCw;
    p.mc_trials = 500; // the full profile's count: the band is +-0.029
    p.lp_n_max = 2;
    let ctx = turret_pipeline::testing::quick_context::<NDronesRadial>();
    let mut r = compute::compute(&p, &ctx).unwrap();
    let passes = |c: &Reproduced| match c {
        Reproduced::Read(rd) => matches!(rd.result, Reproduced::HoldsAt { holds: true, .. }),
        _ => panic!("expected readings: {c:?}"),
    };
    let c = super::claims::claims(&p, &r);
    assert!(!passes(&c["greedy-exploit-never-cw"]));
    for s in &mut r.summary {
        s.coverage = 0.85; // what a chi-square 1-dof ellipse would cover
    }
    let c = super::claims::claims(&p, &r);
    assert!(!passes(&c["fig3-ellipse-coverage"]));
}

/// n = 2: greedy is optimal on every trial, so the (optimal, greedy) cloud
/// lies on the diagonal and its covariance has rank 1. Judged at 2 dof (the
/// rule before `ellipse_rank_tolerance`) its ellipse holds every trial, far
/// outside the band at the full profile's 500 trials, and the claim failed;
/// judged by rank, n = 1 and 2 are 1-dof segments, reported and not judged,
/// and n = 3, 4 decide.
#[test]
fn n_drones_radial_rank_one_n_is_not_judged_at_two_dof() {
    use turret_pipeline::claims::Reproduced;
    use turret_theory::n_drones::chi_square_2dof_quantile;
    use turret_theory::n_drones::coverage::{coverage_standard_error, mahalanobis_squared};
    let mut p = params();
    (p.mc_n_max, p.mc_trials, p.lp_n_max) = (4, 500, 2);
    let ctx = turret_pipeline::testing::quick_context::<NDronesRadial>();
    let r = compute::compute(&p, &ctx).unwrap();
    let ranks: Vec<usize> = r.summary.iter().map(|s| s.ellipse.rank).collect();
    assert_eq!(ranks, [1, 1, 2, 2]);
    for s in &r.summary[..2] {
        assert!(s.max_abs_greedy_minus_optimal < 1e-12, "n = {}", s.n);
        assert!(s.eigenvalue_ratio <= p.ellipse_rank_tolerance);
    }
    assert!(r.summary[2].eigenvalue_ratio > 1e-3);
    // What the 2-dof judgement saw at n = 2.
    let two = &r.summary[1];
    let q2 = chi_square_2dof_quantile(p.confidence_level);
    let inside = r
        .trials
        .iter()
        .filter(|t| t.n == 2 && mahalanobis_squared(&two.ellipse, [t.optimal, t.greedy]) <= q2)
        .count();
    let band = p.ellipse_coverage_sigmas * coverage_standard_error(p.confidence_level, 500);
    assert!(
        (inside as f64 / 500.0 - p.confidence_level).abs() > band,
        "2-dof coverage at n = 2: {inside} of 500"
    );
    let c = super::claims::claims(&p, &r);
    let Reproduced::Read(rd) = &c["fig3-ellipse-coverage"] else {
        panic!("expected readings")
    };
    let Reproduced::HoldsAt { holds, detail, .. } = &rd.result else {
        panic!("expected holds_at: {:?}", rd.result)
    };
    assert!(*holds, "{detail}");
    assert!(detail.contains("rank-2 n = 3, 4"), "{detail}");
    assert!(
        detail.contains("not judged): n = 1 (1.000), 2 ("),
        "{detail}"
    );
}
