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
