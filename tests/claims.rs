//! Claim snapshots: each stage runs in the quick profile and its ledger is
//! pinned by insta (in `snapshots/`), so CI fails when a reproduced value or a
//! status drifts. Values are the ledger's own strings: quantitative ones are
//! rounded to one decimal place finer than the claim's tolerance.

use std::path::Path;

use turret_pipeline::config::Profile;
use turret_pipeline::paths::Paths;
use turret_pipeline::runner::{self, Options, Outcome};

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
    let outcomes = runner::reproduce(&paths, &turret_stages::registry(), &opts)
        .unwrap_or_else(|e| panic!("stage {stage}: {e}"));
    let [(_, Outcome::Ran { claims, .. })] = outcomes.as_slice() else {
        panic!("{stage} did not run")
    };
    claims
        .iter()
        .map(|c| {
            format!(
                "{} | published {} | reproduced {} | {}",
                c.claim_id,
                c.published,
                c.reproduced,
                c.status.as_str()
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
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
