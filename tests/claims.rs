//! Claim snapshots: each stage runs in the quick profile and its ledger is
//! pinned by insta (in `snapshots/`), so CI fails when a reproduced value or a
//! status drifts. Each row shows the ledger's display strings (quantitative
//! ones rounded to one decimal place finer than the claim's tolerance) and the
//! typed values at 12 significant digits (below 1e-12, as that bound): far below any tolerance, so a drift
//! shows, yet above the last-ulp differences a libm or a thread count can make.
//! Each row shows the claim's kind, and a non-passing row its class (quick
//! rows the TOML declares quick cannot resolve are pinned as `unresolved`).
//! A claim with readings lists each reading under it.

use std::path::Path;

use turret_pipeline::config::Profile;
use turret_pipeline::paths::Paths;
use turret_pipeline::reproduce::{Options, reproduce};
use turret_pipeline::runner::Outcome;

fn ledger_of(stage: &str) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = tempfile::tempdir().unwrap();
    let paths = Paths {
        root: root.to_path_buf(),
        out: out.path().to_path_buf(),
    };
    let opts = Options {
        profile: Profile::Quick,
        only: vec![stage.to_string()],
        force: true,
    };
    let outcomes = reproduce(&paths, &turret_stages::registry(), &opts)
        .unwrap_or_else(|e| panic!("stage {stage}: {e}"));
    let [(_, Outcome::Ran { claims, .. })] = outcomes.as_slice() else {
        panic!("{stage} did not run")
    };
    claims.iter().map(row).collect::<Vec<_>>().join("\n")
}

/// A typed value at 12 significant digits; below 1e-12 in magnitude a value
/// is floating-point noise around zero and is pinned as that bound.
fn typed(v: Option<f64>) -> String {
    match v {
        None => "null".to_string(),
        Some(0.0) => "0".to_string(),
        Some(x) if x.abs() < 1e-12 => "|x| < 1e-12".to_string(),
        Some(x) => format!("{x:.11e}"),
    }
}

fn row(c: &turret_pipeline::claims::ClaimResult) -> String {
    let class = c
        .class
        .map(|k| format!(", {}", k.as_str()))
        .unwrap_or_default();
    let mut s = format!(
        "{} | {} | published {} | reproduced {} | {}{class} | typed {} -> {}",
        c.claim_id,
        c.kind.as_str(),
        c.published,
        c.reproduced,
        c.status.as_str(),
        typed(c.published_value),
        typed(c.reproduced_value)
    );
    for r in &c.readings {
        s.push_str(&format!(
            "\n    reading{} {} | {} | {} | {}",
            if r.chosen { " (chosen)" } else { "" },
            r.reading,
            r.reproduced,
            typed(r.reproduced_value),
            r.status.as_str()
        ));
    }
    s
}

fn snapshot(stage: &str) {
    let ledger = ledger_of(stage);
    insta::with_settings!({ snapshot_path => "../snapshots", prepend_module_to_snapshot => false }, {
        insta::assert_snapshot!(stage, ledger);
    });
}

#[test]
fn one_drone() {
    snapshot("one-drone");
}

/// Whether SPLAT! is on PATH, installing it (Debian's `splat`, as root, as
/// CI does) when it is not.
fn splat_available() -> bool {
    let found = || std::process::Command::new("splat").output().is_ok();
    if found() {
        return true;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let _ = std::process::Command::new("bash")
        .arg(root.join("tools/splat-install.sh"))
        .status();
    found()
}

#[test]
fn terrain_masking() {
    // The agreement claim compares against SPLAT! itself: without it the
    // claim reads "not run" and the snapshot cannot hold. CI installs it.
    if !splat_available() {
        eprintln!("SKIPPED: splat is not installed (tools/splat-install.sh, as root)");
        return;
    }
    snapshot("terrain-masking");
}

#[test]
fn n_drones_radial() {
    snapshot("n-drones-radial");
}

#[test]
fn two_drones() {
    snapshot("two-drones");
}

#[test]
fn safety_regions_3d() {
    snapshot("safety-regions-3d");
}

#[test]
fn sphere_shp() {
    snapshot("sphere-shp");
}

#[test]
fn attack_sim() {
    snapshot("attack-sim");
}

#[test]
fn attack_sim_sensitivity() {
    snapshot("attack-sim-sensitivity");
}

#[test]
fn attack_sim_model_space() {
    snapshot("attack-sim-model-space");
}
