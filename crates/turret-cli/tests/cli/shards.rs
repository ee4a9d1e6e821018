//! Sharding without Slurm, end to end through the `turret` binary: for each
//! shardable stage (quick profile), every shard of a split into N = 1, 3 and
//! more shards than cells, then `turret merge`, must give the unsharded run's
//! tables, claims and ledger byte for byte. A broken shard set (a shard
//! missing, stale or copied) is refused with exit 2, naming the shard, and
//! nothing of the stage's results is written. The split tests run on
//! test-sized inputs (`common::TEST_SIZED`: two-drones' merge-time checks
//! shrunk, its cells the quick ones); both sides of each comparison use them.

use std::path::Path;
use std::process::Stdio;

use crate::common::*;

/// Runs every shard of a split into `n` into `out`, at most
/// [`SHARDS_AT_ONCE`] processes at a time, the way array tasks run side by
/// side on a cluster; each must succeed.
fn shard_all(root: &Path, out: &Path, stage: &str, n: usize) {
    let specs: Vec<String> = (1..=n).map(|k| format!("{k}/{n}")).collect();
    for batch in specs.chunks(SHARDS_AT_ONCE) {
        let running: Vec<_> = batch
            .iter()
            .map(|spec| {
                let child = turret_command_at(
                    root,
                    out,
                    &[
                        "reproduce",
                        "--profile",
                        "quick",
                        "--only",
                        stage,
                        "--shard",
                        spec,
                    ],
                )
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .expect("start the turret binary");
                (spec, child)
            })
            .collect();
        for (spec, child) in running {
            let o = child.wait_with_output().unwrap();
            assert!(
                o.status.success(),
                "{stage} shard {spec} failed ({}):\n{}",
                o.status,
                stderr(&o)
            );
        }
    }
}

/// Shard processes of one split that run at once: enough to overlap one
/// process's start-up and output with another's compute on two cores.
const SHARDS_AT_ONCE: usize = 3;

fn merge(root: &Path, out: &Path, stage: &str) -> std::process::Output {
    turret_command_at(root, out, &["merge", stage, "--profile", "quick"])
        .output()
        .expect("run the turret binary")
}

/// For `stage`: every split into N = 1, 3 and more shards than cells, merged,
/// gives the unsharded run's tables, claims and ledger byte for byte, and so
/// does a plain reproduce afterwards (which merges the kept shards again).
/// One unsharded run serves all three splits; the splits are independent
/// (a results dir each) and run side by side.
fn every_split_merges(stage: &str) {
    let root = test_sized_root();
    let base = tempfile::tempdir().unwrap();
    let one = tempfile::tempdir().unwrap();
    std::thread::scope(|s| {
        s.spawn(|| {
            turret_ok_at(
                root,
                base.path(),
                &["reproduce", "--profile", "quick", "--only", stage],
            )
        });
        shard_all(root, one.path(), stage, 1);
    });
    let cells = n_cells(one.path(), stage);
    assert!(cells >= 3, "{stage}: only {cells} cells");
    let (base, one) = (base.path(), one.path());
    std::thread::scope(|s| {
        for n in [1, 3, cells + 2] {
            s.spawn(move || {
                let split = tempfile::tempdir().unwrap();
                let dir = if n == 1 {
                    one
                } else {
                    shard_all(root, split.path(), stage, n);
                    split.path()
                };
                merge_split(root, base, dir, stage, n);
            });
        }
    });
}

/// Merges the complete split into `n` shards in `dir` and compares it with
/// the unsharded run in `base`, then reproduces over it and compares again.
fn merge_split(root: &Path, base: &Path, dir: &Path, stage: &str, n: usize) {
    // Nothing but the shards before the merge, and a staging dir a
    // dead run (pid above Linux's maximum) left, which the merge sweeps.
    assert!(!dir.join(stage).join("manifest.json").exists());
    let stale = dir.join(".tmp-ledger-4194305-zz9");
    std::fs::create_dir_all(&stale).unwrap();
    let o = merge(root, dir, stage);
    assert!(o.status.success(), "{stage} merge of {n}: {}", stderr(&o));
    assert!(!stale.exists(), "{stage}: merge left a dead run's dir");
    assert_same_outputs(base, dir, stage);
    // The merged results keep their shards, and a plain reproduce
    // merges them again to the same tables.
    assert!(dir.join(stage).join("shards").is_dir());
    turret_ok_at(
        root,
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
    assert_same_outputs(base, dir, stage);
}

/// One test per shardable stage, so that the test harness runs two stages
/// at once; each checks every split of its stage ([`every_split_merges`]).
mod every_split_merges_to_the_unsharded_run {
    /// The stages tested here, in `common::SHARDABLE`'s order.
    pub const TESTED: [&str; 4] = [
        "attack-sim-sensitivity",
        "sphere-shp",
        "two-drones",
        "attack-sim-model-space",
    ];

    #[test]
    fn attack_sim_sensitivity() {
        super::every_split_merges(TESTED[0]);
    }

    #[test]
    fn sphere_shp() {
        super::every_split_merges(TESTED[1]);
    }

    #[test]
    fn two_drones() {
        super::every_split_merges(TESTED[2]);
    }

    #[test]
    fn attack_sim_model_space() {
        super::every_split_merges(TESTED[3]);
    }
}

#[test]
fn every_shardable_stage_has_its_split_test() {
    assert_eq!(every_split_merges_to_the_unsharded_run::TESTED, SHARDABLE);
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
    shard_all(&repo_root(), good.path(), stage, 3);
    let shards = |out: &Path| out.join(stage).join("shards");
    let case = |name: &str, spoil: &dyn Fn(&Path)| {
        let out = tempfile::tempdir().unwrap();
        copy_tree(&shards(good.path()), &shards(out.path()));
        spoil(&shards(out.path()));
        let o = merge(&repo_root(), out.path(), stage);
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

/// The test-sized inputs replace a key the quick profile sets and add one it
/// does not, leaving one line per key (a duplicate key is a TOML error).
#[test]
fn test_sized_overrides_replace_or_join_the_quick_table() {
    let toml = "[params]\nn_max = 1\n\n[profiles.quick]\n# n_max = 7 (a comment)\nn_max = 2000\nk = 1\n\n[profiles.full]\nn_max = 3\n";
    let got = with_quick_overrides(toml, "n_max = 400\nnew_key = [1]\n");
    assert_eq!(
        got,
        "[params]\nn_max = 1\n\n[profiles.quick]\nnew_key = [1]\n# n_max = 7 (a comment)\nn_max = 400\nk = 1\n\n[profiles.full]\nn_max = 3\n"
    );
    // Every test-sized TOML still loads (`turret list` reads each one).
    let out = tempfile::tempdir().unwrap();
    let listed = turret_command_at(test_sized_root(), out.path(), &["list"])
        .output()
        .unwrap();
    assert!(listed.status.success(), "{}", stderr(&listed));
}
