//! The stage end to end on the quick profile of the real TOML, and its
//! parameter validation.

use super::*;
use turret_pipeline::testing::{quick_params as quick, run_quick};

fn quick_params() -> Params {
    quick::<SafetyRegions3d>()
}

#[test]
fn safety_regions_3d_stage_runs_on_quick_profile() {
    let run = run_quick::<SafetyRegions3d>();
    let reports = &run.claims;
    let Some(Reproduced::Value(r)) = reports.get("safety-radius-ciws") else {
        panic!("radius not reported: {reports:?}")
    };
    // one lap of the drone at r lasts one full turn of the turret
    assert!((2.0 * std::f64::consts::PI * r / 5.0 - 360.0 / 115.0).abs() < 1e-12);
    for id in [
        "jacobian",
        "singularities",
        "cylinder",
        "evasion",
        "tilted-mount",
    ] {
        assert!(
            matches!(reports.get(id), Some(Reproduced::Holds { .. })),
            "{id}: {reports:?}"
        );
    }
    assert!(
        matches!(
            reports.get("fig6-axially-infinite"),
            Some(Reproduced::HoldsAt { holds: true, .. })
        ),
        "{reports:?}"
    );
    run.assert_wrote(&[
        "axial_extent.csv",
        "axial_chase.csv",
        "regions.parquet",
        "jacobian.csv",
        "singular_minima.csv",
        "evasion.parquet",
        "evasion_sweep.csv",
        "fig-safety-regions-3d.png",
        "fig-safety-regions-3d.svg",
    ]);
}

#[test]
fn safety_regions_3d_toml_params_validate() {
    quick_params().validate().expect("quick profile is valid");
}

#[test]
fn safety_regions_3d_rejects_bad_params_naming_the_field() {
    let base = quick_params();
    let cases: &[turret_pipeline::testing::BrokenRule<Params>] = &[
        ("drone_speed_m_s", |p| p.drone_speed_m_s = -5.0),
        ("n_search_directions", |p| p.n_search_directions = 10),
        ("n_search_directions", |p| {
            p.n_search_directions = 10_000_000
        }),
        ("traverse_rate_deg_s", |p| p.traverse_rate_deg_s = f64::NAN),
        ("pan_rate_deg_s", |p| p.pan_rate_deg_s = 0.0),
        ("tilt_min_deg", |p| p.tilt_min_deg = 90.0),
        ("tilt_max_deg", |p| p.tilt_max_deg = 120.0),
        ("n_tilt", |p| p.n_tilt = 3),
        ("n_extension", |p| p.n_extension = 1),
        ("dt_s", |p| p.dt_s = 2.0 * p.horizon_s),
        ("catch_distance_m", |p| p.catch_distance_m = f64::INFINITY),
        ("sweep_radius_factors", |p| p.sweep_radius_factors.clear()),
        ("sweep_radius_factors", |p| {
            p.sweep_radius_factors.push(-1.0)
        }),
        ("record_every", |p| p.record_every = 0),
        ("axial_height_factors", |p| p.axial_height_factors.clear()),
        ("axial_height_factors", |p| {
            p.axial_height_factors.push(f64::NAN)
        }),
        ("axial_height_factors", |p| p.axial_height_factors.push(1e9)),
        ("axial_radius_tolerance", |p| {
            p.axial_radius_tolerance = -1.0
        }),
        ("axial_cone_tolerance_deg", |p| {
            p.axial_cone_tolerance_deg = 0.0
        }),
        ("axial_chase_radius_factors", |p| {
            p.axial_chase_radius_factors = vec![0.0]
        }),
    ];
    turret_pipeline::testing::assert_rejects_each(&base, cases);
}
