//! Sharding without Slurm, end to end through the `turret` binary: for each
//! shardable stage (quick profile), every shard of a split into N = 1, 3 and
//! more shards than cells, then `turret merge`, must give the unsharded run's
//! tables, claims and ledger byte for byte. A broken shard set (a shard
//! missing, stale or copied) is refused with exit 2, naming the shard, and
//! nothing of the stage's results is written.

mod common;

use std::path::Path;

use common::*;

fn shard_all(out: &Path, stage: &str, n: usize) {
    for k in 1..=n {
        let spec = format!("{k}/{n}");
        turret_ok(
            out,
            &[
                "reproduce",
                "--profile",
                "quick",
                "--only",
                stage,
                "--shard",
                &spec,
            ],
        );
    }
}

fn merge(out: &Path, stage: &str) -> std::process::Output {
    turret(out, &["merge", stage, "--profile", "quick"])
}

#[test]
fn every_split_merges_to_the_unsharded_run() {
    for stage in SHARDABLE {
        let base = tempfile::tempdir().unwrap();
        unsharded(base.path(), stage);
        let one = tempfile::tempdir().unwrap();
        shard_all(one.path(), stage, 1);
        let cells = n_cells(one.path(), stage);
        assert!(cells >= 3, "{stage}: only {cells} cells");
        for n in [1, 3, cells + 2] {
            let split = tempfile::tempdir().unwrap();
            let dir = if n == 1 {
                one.path()
            } else {
                shard_all(split.path(), stage, n);
                split.path()
            };
            // Nothing but the shards before the merge, and a staging dir a
            // dead run (pid above Linux's maximum) left, which the merge sweeps.
            assert!(!dir.join(stage).join("manifest.json").exists());
            let stale = dir.join(".tmp-ledger-4194305-zz9");
            std::fs::create_dir_all(&stale).unwrap();
            let o = merge(dir, stage);
            assert!(o.status.success(), "{stage} merge of {n}: {}", stderr(&o));
            assert!(!stale.exists(), "{stage}: merge left a dead run's dir");
            assert_same_outputs(base.path(), dir, stage);
            // The merged results keep their shards, and a plain reproduce
            // merges them again to the same tables.
            assert!(dir.join(stage).join("shards").is_dir());
            turret_ok(
                dir,
                &[
                    "reproduce",
                    "--profile",
                    "quick",
                    "--only",
                    stage,
                    "--force",
                ],
            );
            assert_same_outputs(base.path(), dir, stage);
        }
    }
}

/// Copies `from` into a fresh dir.
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let dest = to.join(e.file_name());
        if e.path().is_dir() {
            copy_tree(&e.path(), &dest);
        } else {
            std::fs::copy(e.path(), dest).unwrap();
        }
    }
}

/// The stage folder holds nothing but its shards.
fn assert_nothing_merged(out: &Path, stage: &str) {
    let names: Vec<String> = std::fs::read_dir(out.join(stage))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["shards"], "a refused merge wrote {names:?}");
    assert!(
        !out.join("claims.csv").exists(),
        "a refused merge wrote the ledger"
    );
}

#[test]
fn a_broken_shard_set_is_refused_naming_the_shard() {
    let stage = SHARDABLE[0];
    let good = tempfile::tempdir().unwrap();
    shard_all(good.path(), stage, 3);
    let shards = |out: &Path| out.join(stage).join("shards");
    let case = |name: &str, spoil: &dyn Fn(&Path)| {
        let out = tempfile::tempdir().unwrap();
        copy_tree(&shards(good.path()), &shards(out.path()));
        spoil(&shards(out.path()));
        let o = merge(out.path(), stage);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        assert_nothing_merged(out.path(), stage);
        stderr(&o)
    };

    let e = case("missing", &|s| {
        std::fs::remove_dir_all(s.join("shard-2-of-3")).unwrap()
    });
    assert!(e.contains("shard 2/3: missing"), "{e}");

    let e = case("stale", &|s| {
        let m = s.join("shard-3-of-3").join("shard.json");
        let text = std::fs::read_to_string(&m).unwrap();
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["params_hash"] = "made-by-other-params".into();
        std::fs::write(&m, v.to_string()).unwrap();
    });
    assert!(
        e.contains("shard 3/3") && e.contains("stale") && e.contains("made-by-other-params"),
        "{e}"
    );

    let e = case("duplicate", &|s| {
        copy_tree(&s.join("shard-1-of-3"), &s.join("shard-1-of-3-copy"))
    });
    assert!(
        e.contains("shard 1/3") && e.contains("shard-1-of-3-copy"),
        "{e}"
    );

    let e = case("corrupt cells", &|s| {
        std::fs::write(s.join("shard-2-of-3").join("cells.json"), "[1, 2").unwrap()
    });
    assert!(e.contains("shard 2/3") && e.contains("cells.json"), "{e}");
}

#[test]
fn bad_shard_options_exit_2_with_a_message() {
    let out = tempfile::tempdir().unwrap();
    let stage = SHARDABLE[0];
    for (spec, says) in [
        ("0/4", "0/4"),
        ("5/4", "5/4"),
        ("1/0", "1/0"),
        ("a/4", "a/4"),
        ("3", "3"),
    ] {
        let o = turret(out.path(), &["reproduce", "--only", stage, "--shard", spec]);
        assert_eq!(o.status.code(), Some(2), "--shard {spec}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "--shard {spec}: {}", stderr(&o));
    }
    let o = turret(out.path(), &["reproduce", "--shard", "1/2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("exactly one stage"), "{}", stderr(&o));
    for args in [
        &["reproduce", "--only", "one-drone", "--shard", "1/2"][..],
        &["merge", "one-drone"],
        &["slurm", "one-drone", "--tasks", "2", "--dry-run"],
    ] {
        let o = turret(out.path(), args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        // The message lists the registry's shardable stages.
        let e = stderr(&o);
        let listed = format!("(shardable stages: {})", sorted_as_registered().join(", "));
        assert!(
            e.contains("not shardable") && e.contains(&listed),
            "{args:?}: {e}"
        );
    }
    let o = turret(out.path(), &["merge", stage, "--profile", "quick"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no shards"), "{}", stderr(&o));
    let o = turret(out.path(), &["slurm", stage, "--tasks", "0", "--dry-run"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--tasks"), "{}", stderr(&o));
    assert!(
        !out.path().join(stage).exists(),
        "bad options wrote results"
    );
}

#[test]
fn slurm_without_sbatch_says_how_to_get_it() {
    let out = tempfile::tempdir().unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_turret"))
        .env("PATH", "/nonexistent")
        .args(["--root"])
        .arg(repo_root())
        .arg("--out")
        .arg(out.path())
        .args(["slurm", SHARDABLE[0], "--tasks", "4", "--profile", "quick"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("sbatch") && stderr(&o).contains("slurm-local.sh"),
        "{}",
        stderr(&o)
    );
    // The dry run needs no Slurm and prints both scripts.
    let o = turret_ok(
        out.path(),
        &[
            "slurm",
            SHARDABLE[0],
            "--tasks",
            "4",
            "--profile",
            "quick",
            "--dry-run",
        ],
    );
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("#SBATCH --array=0-3") && text.contains("--dependency=afterok"),
        "{text}"
    );
}

#[test]
fn the_study_profile_runs_only_a_stage_that_declares_it() {
    let out = tempfile::tempdir().unwrap();
    let o = turret(
        out.path(),
        &["reproduce", "--only", "one-drone", "--profile", "study"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("one-drone.toml") && e.contains("[profiles.study]"),
        "{e}"
    );
    assert!(!out.path().join("one-drone").exists());
    // The model-space stage declares it: one shard of its 2001 cells runs.
    turret_ok(
        out.path(),
        &[
            "reproduce",
            "--only",
            "attack-sim-model-space",
            "--profile",
            "study",
            "--shard",
            "2000/2001",
        ],
    );
    let shards = out.path().join("attack-sim-model-space").join("shards");
    assert_eq!(std::fs::read_dir(shards).unwrap().count(), 1);
}
