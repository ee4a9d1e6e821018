//! The stage end to end on the quick profile of the real TOML, and its
//! parameter validation.

use std::path::PathBuf;

use indicatif::{MultiProgress, ProgressDrawTarget};

use super::*;
use crate::config::{Profile, StageConfig};
use crate::stage::DynStage;

fn toml_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../pipelines/one-drone.toml")
}

fn quick_params() -> Params {
    let cfg = StageConfig::load(&toml_path()).expect("pipelines/one-drone.toml loads");
    let merged = toml::Value::Table(cfg.params_for(Profile::Quick));
    merged.try_into().expect("quick params deserialise")
}

#[test]
fn one_drone_stage_runs_on_quick_profile() {
    let cfg = StageConfig::load(&toml_path()).unwrap();
    let prepared = OneDrone
        .prepare(cfg, Profile::Quick)
        .expect("params validate");
    let dir = tempfile::tempdir().unwrap();
    let multi = MultiProgress::with_draw_target(ProgressDrawTarget::hidden());
    let mut ctx = StageContext::new(
        OneDrone::NAME,
        OneDrone::TITLE,
        Profile::Quick,
        1,
        dir.path().to_path_buf(),
        multi,
    );
    prepared.run(&mut ctx).expect("stage runs");
    let (reports, files) = ctx.finish().unwrap();
    let Some(Reproduced::Value(g)) = reports.get("gamma-max") else {
        panic!("gamma-max not reported: {reports:?}")
    };
    assert!((g.tan() - g).abs() < 1e-8 * g.tan().abs());
    for f in [
        "boundaries.parquet",
        "escapes.csv",
        "summary.csv",
        "fig-safety-regions.png",
        "fig-safety-regions.svg",
        "one-drone.rrd",
    ] {
        assert!(files.iter().any(|x| x == f), "{f} missing from {files:?}");
        assert!(dir.path().join(f).exists(), "{f} not written");
    }
}

#[test]
fn one_drone_toml_params_validate() {
    let p = quick_params();
    p.validate().expect("quick profile is valid");
}

#[test]
fn one_drone_rejects_bad_params_naming_the_field() {
    let base = quick_params();
    let cases: Vec<(&str, Box<dyn Fn(&mut Params)>)> = vec![
        ("v", Box::new(|p| p.v = -1.0)),
        ("v", Box::new(|p| p.v = f64::NAN)),
        ("v", Box::new(|p| p.v = f64::INFINITY)),
        ("n_starts", Box::new(|p| p.n_starts = 0)),
        ("n_boundary", Box::new(|p| p.n_boundary = 1)),
        ("dt", Box::new(|p| p.dt = 0.0)),
        ("start_radius_max", Box::new(|p| p.start_radius_max = 0.5)),
        ("record_every", Box::new(|p| p.record_every = 0)),
        (
            "recorded_starts[0][1]",
            Box::new(|p| p.recorded_starts[0][1] = 4.0),
        ),
        ("figure_start[0]", Box::new(|p| p.figure_start[0] = 0.9)),
    ];
    for (field, break_it) in cases {
        let mut p = base.clone();
        break_it(&mut p);
        let err = p.validate().expect_err(field);
        assert_eq!(err.field, field);
    }
}

#[test]
fn one_drone_rejects_unknown_fields() {
    let mut t = StageConfig::load(&toml_path())
        .unwrap()
        .params_for(Profile::Quick);
    t.insert("speed".into(), toml::Value::Float(1.0));
    let r: Result<Params, _> = toml::Value::Table(t).try_into();
    assert!(r.unwrap_err().to_string().contains("speed"));
}
