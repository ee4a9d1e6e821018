//! Shared by the sharding tests: the `turret` binary on the repo's inputs
//! with a scratch results folder, and the comparison of a stage's outputs.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The shardable stages, each tested with the quick profile (the registry's
/// shardable stages, in another order: see [`sorted_as_registered`]).
pub const SHARDABLE: [&str; 4] = [
    "attack-sim-sensitivity",
    "sphere-shp",
    "two-drones",
    "attack-sim-model-space",
];

/// [`SHARDABLE`] in the registry's order; a test fails if the registry's
/// shardable stages are other ones.
pub fn sorted_as_registered() -> Vec<&'static str> {
    let registered: Vec<&'static str> = turret_stages::registry()
        .iter()
        .filter(|s| s.shardable())
        .map(|s| s.name())
        .collect();
    let mut ours = SHARDABLE.to_vec();
    ours.sort_by_key(|n| registered.iter().position(|r| r == n));
    assert_eq!(ours, registered, "the registry's shardable stages");
    ours
}

/// The columns of a stage's CSVs that hold wall-clock times and so differ
/// between any two runs, by file: compared by shape only (same rows).
pub const TIMING_COLUMNS: [(&str, &[&str]); 1] = [(
    "sphere-shp/timings.csv",
    &[
        "nn_seconds",
        "heuristic_seconds",
        "bound_or_dp_seconds",
        "branch_cut_seconds",
    ],
)];

pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `turret --root <repo> --out <out> ARGS`.
pub fn turret(out: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_turret"))
        .arg("--root")
        .arg(repo_root())
        .arg("--out")
        .arg(out)
        .args(args)
        .output()
        .expect("run the turret binary")
}

/// `turret ARGS`, which must succeed.
pub fn turret_ok(out: &Path, args: &[&str]) -> Output {
    let o = turret(out, args);
    assert!(
        o.status.success(),
        "turret {args:?} failed ({}):\n{}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// The unsharded quick run of `stage` into `out`.
pub fn unsharded(out: &Path, stage: &str) {
    turret_ok(out, &["reproduce", "--profile", "quick", "--only", stage]);
}

/// The CSV files of `stage` in `out` (sorted), plus the ledger `claims.csv`.
pub fn csv_files(out: &Path, stage: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(out.join(stage))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .map(|p| p.strip_prefix(out).unwrap().to_path_buf())
        .collect();
    files.sort();
    files.push(PathBuf::from("claims.csv"));
    files
}

/// Every CSV of `stage` (and the ledger) in `got` equals the one in
/// `expected`, byte for byte; the stage wrote at least one table.
pub fn assert_same_outputs(expected: &Path, got: &Path, stage: &str) {
    let want = csv_files(expected, stage);
    assert!(
        want.len() > 1,
        "{stage} wrote no tables in {}",
        expected.display()
    );
    assert_eq!(want, csv_files(got, stage), "{stage}: other set of tables");
    for f in &want {
        let (a, b) = (
            std::fs::read(expected.join(f)).unwrap(),
            std::fs::read(got.join(f)).unwrap(),
        );
        let (a, b) = match TIMING_COLUMNS.iter().find(|(file, _)| Path::new(file) == f) {
            Some((_, timing)) => (without(&a, timing), without(&b, timing)),
            None => (a, b),
        };
        assert!(
            a == b,
            "{stage}: {} differs from the unsharded run",
            f.display()
        );
    }
    let manifest = |dir: &Path| {
        let text = std::fs::read_to_string(dir.join(stage).join("manifest.json")).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["claims"].clone()
    };
    assert_eq!(manifest(expected), manifest(got), "{stage}: claims differ");
}

/// `csv` without the columns `drop` (a plain CSV: no quoted fields).
fn without(csv: &[u8], drop: &[&str]) -> Vec<u8> {
    let text = std::str::from_utf8(csv).unwrap();
    assert!(!text.contains('"'), "a timing table with quoted fields");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert!(
        drop.iter().all(|d| header.contains(d)),
        "timing columns {drop:?} not in {header:?}"
    );
    let keep: Vec<bool> = header.iter().map(|h| !drop.contains(h)).collect();
    let row = |l: &str| {
        l.split(',')
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(v, _)| v)
            .collect::<Vec<_>>()
            .join(",")
    };
    let mut out = row(&header.join(","));
    for l in lines {
        out.push('\n');
        out += &row(l);
    }
    out.into_bytes()
}

/// How many cells `stage` has: read from the manifest of a 1-shard run.
pub fn n_cells(out: &Path, stage: &str) -> usize {
    let text = std::fs::read_to_string(
        out.join(stage)
            .join("shards")
            .join("shard-1-of-1")
            .join("shard.json"),
    )
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["n_cells"].as_u64().unwrap() as usize
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}
