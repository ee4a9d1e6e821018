//! The stage end to end on the quick profile of the real TOML, and its
//! parameter validation.

use super::*;
use turret_pipeline::testing::{quick_context, quick_params as quick, run_quick};

fn quick_params() -> Params {
    quick::<OneDrone>()
}

#[test]
fn one_drone_stage_runs_on_quick_profile() {
    let run = run_quick::<OneDrone>();
    let reports = &run.claims;
    let Some(Reproduced::Value(g)) = reports.get("gamma-max") else {
        panic!("gamma-max not reported: {reports:?}")
    };
    assert!((g.tan() - g).abs() < 1e-8 * g.tan().abs());
    run.assert_wrote(&[
        "boundaries.parquet",
        "escapes.csv",
        "summary.csv",
        "heading_search.parquet",
        "simulated_boundary.csv",
        "fig-safety-regions.png",
        "fig-safety-regions.svg",
    ]);
}

#[test]
fn one_drone_toml_params_validate() {
    let p = quick_params();
    p.validate().expect("quick profile is valid");
}

#[test]
fn one_drone_rejects_bad_params_naming_the_field() {
    let base = quick_params();
    let cases: &[turret_pipeline::testing::BrokenRule<Params>] = &[
        ("v", |p| p.v = -1.0),
        ("v", |p| p.v = f64::NAN),
        ("v", |p| p.v = f64::INFINITY),
        ("n_starts", |p| p.n_starts = 0),
        ("n_boundary", |p| p.n_boundary = 1),
        ("dt", |p| p.dt = 0.0),
        ("start_radius_max", |p| p.start_radius_max = 0.5),
        ("record_every", |p| p.record_every = 0),
        ("recorded_starts[0][1]", |p| p.recorded_starts[0][1] = 4.0),
        ("figure_start[0]", |p| p.figure_start[0] = 0.9),
        ("n_heading_search", |p| p.n_heading_search = 0),
        ("n_heading_search", |p| p.n_heading_search = 100_000),
        ("boundary_sim_tolerance", |p| p.boundary_sim_tolerance = 0.0),
        ("boundary_sim_tolerance", |p| p.boundary_sim_tolerance = 0.5),
    ];
    turret_pipeline::testing::assert_rejects_each(&base, cases);
}

#[test]
fn one_drone_rejects_unknown_fields() {
    let mut t = turret_pipeline::config::StageConfig::load(
        &turret_pipeline::testing::stage_file::<OneDrone>(),
    )
    .unwrap()
    .params_for(turret_pipeline::config::Profile::Quick);
    t.insert("speed".into(), toml::Value::Float(1.0));
    let r: Result<Params, _> = toml::Value::Table(t).try_into();
    assert!(r.unwrap_err().to_string().contains("speed"));
}

#[test]
fn one_drone_curves_are_the_tabulated_boundaries() {
    // The figure and the recording draw what the table holds, not a second
    // sampling of the boundary.
    let p = quick_params();
    let r = OneDrone.compute(&p, &quick_context::<OneDrone>()).unwrap();
    let b = &r.boundaries;
    assert_eq!(r.curves.radial.len(), b.alpha.len());
    for ((q, &a), &rho) in r.curves.radial.iter().zip(&b.alpha).zip(&b.rho_radial) {
        assert!(
            (rho - p.v * (1.0 + a.abs())).abs() < 1e-12,
            "rho(alpha) = v (1 + |alpha|)"
        );
        let on_ray = rho * nalgebra::Vector2::new(a.cos(), a.sin());
        assert!((q - on_ray).norm() < 1e-12);
    }
    assert_eq!(r.engagements.len(), p.recorded_starts.len());
    assert!(
        r.curves
            .circle
            .iter()
            .all(|q| (q.norm() - p.v).abs() < 1e-12)
    );
}

/// The search rows can fail: a boundary moved by 0.1 v (a wrong formula's
/// smallest error) breaks `tangent-maximises-region` and `radial-region`.
#[test]
fn one_drone_search_claims_catch_a_wrong_boundary() {
    use turret_pipeline::prelude::Stage;
    let p = quick_params();
    let ctx = turret_pipeline::testing::quick_context::<OneDrone>();
    let mut r = OneDrone.compute(&p, &ctx).unwrap();
    for h in &mut r.searches.headings {
        h.rho_involute += 0.1 * p.v;
        h.rho_radial *= 1.0 + 0.1 / (1.0 + h.alpha.abs());
    }
    let c = OneDrone::claims(&p, &r);
    for id in ["tangent-maximises-region", "radial-region"] {
        let Some(Reproduced::Value(x)) = c.get(id) else {
            panic!("{id} missing")
        };
        assert!(*x >= 0.09, "{id}: {x}");
    }
}
