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

/// `turret --root <root> --out <out> ARGS`, not yet started.
pub fn turret_command_at(root: &Path, out: &Path, args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_turret"));
    c.arg("--root").arg(root).arg("--out").arg(out).args(args);
    c
}

/// Runs `turret --root <repo> --out <out> ARGS`.
pub fn turret(out: &Path, args: &[&str]) -> Output {
    turret_command_at(&repo_root(), out, args)
        .output()
        .expect("run the turret binary")
}

/// `turret --root <root> --out <out> ARGS`, which must succeed.
pub fn turret_ok_at(root: &Path, out: &Path, args: &[&str]) -> Output {
    let o = turret_command_at(root, out, args)
        .output()
        .expect("run the turret binary");
    assert!(
        o.status.success(),
        "turret {args:?} failed ({}):\n{}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// `turret ARGS` on the repo's inputs, which must succeed.
pub fn turret_ok(out: &Path, args: &[&str]) -> Output {
    turret_ok_at(&repo_root(), out, args)
}

/// Quick-profile overrides that make a stage's inputs test-sized, by stage,
/// as `key = value` lines for its `[profiles.quick]` table (each replaces the
/// quick profile's line of that key, or joins the table). Only what does not
/// change the sharding path shrinks:
/// - two-drones: its cells (the r_max table) are the quick ones, while its
///   merge recomputes one other first-target reading instead of two, two
///   Fig. 5 alphas instead of four and a 3-alpha, 12-point drone-2 scan;
///   that reduction was two thirds of the stage's quick run, and the shard
///   test runs it seven times;
/// - sphere-shp: the log-spaced sizes end at n = 400 instead of 2000 (the
///   same count of sizes, so as many cells); the sizes above 1000 were about
///   60 % of the stage's quick solver time.
pub const TEST_SIZED: [(&str, &str); 2] = [
    (
        "two-drones",
        "reading_first_targets = [\"drone1\"]\n\
         path_alphas = [1.45, 2.0]\n\
         panel_families = [\"transition\", \"tangent\"]\n\
         placement_alphas = [0.5, 1.5, 2.5]\n\
         placement_scan_points = 12\n\
         further_factors = [1.5]\n",
    ),
    ("sphere-shp", "n_max = 400\n"),
];

/// `toml` with `lines` set in its `[profiles.quick]` table: a key the table
/// has is replaced in place, a new one joins the table at its top.
pub fn with_quick_overrides(toml: &str, lines: &str) -> String {
    let header = "[profiles.quick]";
    let mut out: Vec<String> = toml.lines().map(str::to_string).collect();
    let start = out
        .iter()
        .position(|l| l.trim() == header)
        .unwrap_or_else(|| panic!("no {header} table"));
    let end = out[start + 1..]
        .iter()
        .position(|l| l.trim_start().starts_with('['))
        .map_or(out.len(), |i| start + 1 + i);
    let key_of = |l: &str| l.split('=').next().unwrap_or_default().trim().to_string();
    let mut added = Vec::new();
    for line in lines.lines().filter(|l| !l.trim().is_empty()) {
        let key = key_of(line);
        match (start + 1..end)
            .find(|&i| !out[i].trim_start().starts_with('#') && key_of(&out[i]) == key)
        {
            Some(i) => out[i] = line.to_string(),
            None => added.push(line.to_string()),
        }
    }
    out.splice(start + 1..start + 1, added);
    out.join("\n") + "\n"
}

/// A copy of the repo's inputs (pipelines, paper, terrain assets) with the
/// [`TEST_SIZED`] overrides, in cargo's scratch dir for integration tests;
/// made once per test process.
pub fn test_sized_root() -> &'static Path {
    static ROOT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    ROOT.get_or_init(|| {
        let scratch = Path::new(env!("CARGO_TARGET_TMPDIR"));
        // Copies left by earlier test processes that are gone.
        for e in std::fs::read_dir(scratch).into_iter().flatten().flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if let Some(pid) = name.strip_prefix("test-sized-inputs-")
                && !Path::new("/proc").join(pid).exists()
            {
                let _ = std::fs::remove_dir_all(e.path());
            }
        }
        let root = scratch.join(format!("test-sized-inputs-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        for sub in ["pipelines", "paper", "assets/terrain"] {
            std::fs::create_dir_all(root.join(sub)).unwrap();
            for e in std::fs::read_dir(repo_root().join(sub)).unwrap().flatten() {
                std::fs::copy(e.path(), root.join(sub).join(e.file_name())).unwrap();
            }
        }
        for (stage, lines) in TEST_SIZED {
            let file = root.join("pipelines").join(format!("{stage}.toml"));
            let text = std::fs::read_to_string(&file).unwrap();
            std::fs::write(&file, with_quick_overrides(&text, lines)).unwrap();
        }
        root
    })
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
