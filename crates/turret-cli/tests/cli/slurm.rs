//! The real `turret` binary on the local one-node Slurm: `turret slurm STAGE
//! --tasks 4 --profile quick` submits four array tasks and the afterok merge;
//! once the merge job completed, every table and the ledger must equal the
//! unsharded run byte for byte. Needs root to start the cluster
//! (`tools/slurm-local.sh`); skips otherwise, unless `CI` is set.

use std::time::{Duration, Instant};

use crate::common::*;
use turret_cluster::local::{LocalSlurm, job_state, wait_for_end};

/// The stage the model-space study builds on; about 10 s unsharded here.
const STAGE: &str = "attack-sim-sensitivity";
/// Bound on the whole sweep: far above what it takes on two busy cores.
const WAIT: Duration = Duration::from_secs(150);

/// The job id after `marker` in the follow-up text `turret slurm` prints.
fn job_after(text: &str, marker: &str) -> String {
    let rest = &text[text
        .find(marker)
        .unwrap_or_else(|| panic!("no `{marker}` in {text}"))
        + marker.len()..];
    rest.chars().take_while(char::is_ascii_digit).collect()
}

/// `turret slurm STAGE --tasks 4 --profile quick OPTION` into `out`.
fn slurm(out: &std::path::Path, option: &str) -> std::process::Output {
    turret_ok(
        out,
        &["slurm", STAGE, "--tasks", "4", "--profile", "quick", option],
    )
}

#[test]
fn four_slurm_tasks_and_the_merge_equal_the_unsharded_run() {
    let Some(_cluster) = LocalSlurm::up() else {
        return;
    };
    let base = tempfile::tempdir().unwrap();
    let t = Instant::now();
    unsharded(base.path(), STAGE);
    let t_one = t.elapsed().as_secs_f64();

    let swept = tempfile::tempdir().unwrap();
    let out = swept.path().canonicalize().unwrap();
    let t = Instant::now();
    let o = slurm(&out, "--cpus=1");
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let (array, merge) = (
        job_after(&text, "array job "),
        job_after(&text, "merge as job "),
    );
    let state = wait_for_end(&merge, WAIT);
    let t_four = t.elapsed().as_secs_f64();
    let log = |name: String| {
        std::fs::read_to_string(out.join(STAGE).join("slurm").join(name)).unwrap_or_default()
    };
    assert_eq!(
        state,
        "COMPLETED",
        "merge job {merge}:\n{}",
        log(format!("merge-{merge}.out"))
    );
    for task in 0..4 {
        assert_eq!(
            job_state(&format!("{array}_{task}")).as_deref(),
            Some("COMPLETED"),
            "task {task}"
        );
    }
    assert!(log(format!("shards-{array}_2.out")).contains("shard 3/4"));
    assert_same_outputs(base.path(), &out, STAGE);
    eprintln!(
        "{STAGE} quick: unsharded {t_one:.1} s; 4 Slurm tasks + merge {t_four:.1} s (submit to merge end)"
    );

    // Nothing left to run: a resubmission says so and submits nothing.
    let o = slurm(&out, "--resubmit-failed");
    assert!(String::from_utf8_lossy(&o.stdout).contains("nothing to resubmit"));
}
