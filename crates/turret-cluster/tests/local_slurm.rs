//! The sweep scripts on a real Slurm: the one-node cluster of
//! `tools/slurm-local.sh`, started when the test runs as root.
//!
//! A stand-in `turret` (a shell script) computes each shard's cells as text,
//! writes the shard the way the crate's shard folders are laid out, and the
//! merge concatenates them. The tests check that four array tasks plus the
//! afterok merge give every cell once and in order, and that a failing task
//! keeps the merge from ever running, after which resubmitting only the
//! shards the verdict names completes the set.
//!
//! Without root the tests say why they skip; with `CI` or
//! `TURRET_REQUIRE_SLURM` set, skipping is a failure (see `turret_cluster::local`).

use std::fs;
use std::os::unix::fs::PermissionsExt;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use turret_cluster::local::{self, LocalSlurm, job_fields, job_state};
use turret_cluster::shard_set::{Expected, verdict};
use turret_cluster::slurm::{Sbatch, Submission, SweepRequest, slurm_dir};
use turret_cluster::{ShardSpec, shard, shard_dir};

const STAGE: &str = "toy-stage";
const N_CELLS: usize = 10;
const TASKS: u32 = 4;
/// Bound on waiting for a job: far above the few seconds it takes here.
const WAIT: Duration = Duration::from_secs(90);

/// One cluster for both tests, used one test at a time.
static CLUSTER: Mutex<()> = Mutex::new(());

/// A stand-in for the `turret` CLI. `reproduce --only S --shard K/N ... --out
/// O` writes shard K's cells, one line `cell i` each (the cells computed here
/// with `seq`, independently of the crate's assignment), stages the folder
/// and renames it into place; it fails when `O/fail-K` exists. `merge S ...
/// --out O` concatenates the shards into `O/S/merged.txt` in cell order.
const FAKE_TURRET: &str = r#"#!/bin/bash
set -euo pipefail
n_cells=@N_CELLS@
cmd=$1; shift
case "$cmd" in
reproduce)
    stage=$2; shard=$4; profile=$6; out=$8
    k=${shard%/*}; n=${shard#*/}
    if [ -e "$out/fail-$k" ]; then echo "shard $shard fails on purpose" >&2; exit 3; fi
    dir="$out/$stage/shards"; mkdir -p "$dir"
    stage_dir=$(mktemp -d "$dir/.staging-XXXX")
    cells=$(seq -s, $((k - 1)) "$n" $((n_cells - 1)) || true)
    for i in ${cells//,/ }; do echo "cell $i"; done > "$stage_dir/cells.txt"
    printf '{"stage":"%s","profile":"%s","params_hash":"h","shard":"%s","n_cells":%d,"cells":[%s],"tool_version":"t","wall_time_s":0.0}\n' \
        "$stage" "$profile" "$shard" "$n_cells" "$cells" > "$stage_dir/shard.json"
    width=${#n}
    final="$dir/shard-$(printf "%0${width}d" "$k")-of-$n"
    rm -rf "$final"; mv "$stage_dir" "$final"
    ;;
merge)
    stage=$1; out=$5
    cat "$out/$stage"/shards/shard-*/cells.txt | sort -k2 -n > "$out/$stage/merged.txt"
    ;;
*) echo "unknown command $cmd" >&2; exit 2 ;;
esac
"#;

struct Sweep {
    _tmp: tempfile::TempDir,
    out: PathBuf,
    workdir: PathBuf,
    turret: PathBuf,
}

impl Sweep {
    fn new() -> Self {
        let tmp = tempfile::tempdir().unwrap();
        let root = tmp.path().canonicalize().unwrap();
        let turret = root.join("turret");
        fs::write(
            &turret,
            FAKE_TURRET.replace("@N_CELLS@", &N_CELLS.to_string()),
        )
        .unwrap();
        fs::set_permissions(&turret, fs::Permissions::from_mode(0o755)).unwrap();
        let out = root.join("results");
        fs::create_dir(&out).unwrap();
        Self {
            out,
            workdir: root.clone(),
            turret,
            _tmp: tmp,
        }
    }

    fn request(&self, only: Option<Vec<ShardSpec>>) -> SweepRequest {
        SweepRequest {
            stage: STAGE.into(),
            tasks: TASKS,
            only,
            profile: "quick".into(),
            out_dir: self.out.clone(),
            workdir: self.workdir.clone(),
            turret: vec![self.turret.to_string_lossy().into_owned()],
            partition: None,
            time: Some("5".into()),
            cpus_per_task: Some(1),
        }
    }

    fn submit(&self, only: Option<Vec<ShardSpec>>) -> Submission {
        let plan = self.request(only).plan().unwrap();
        let sbatch = Sbatch::from_path_env().expect("sbatch on PATH after slurm-local.sh start");
        let submission = plan.submit(&sbatch).unwrap();
        eprintln!("{}", submission.follow_up());
        submission
    }

    fn expected(&self) -> Expected {
        Expected {
            stage: STAGE.into(),
            params_hash: "h".into(),
            count: TASKS,
            n_cells: N_CELLS,
            tool_version: Some("t".into()),
        }
    }

    fn merged(&self) -> Option<String> {
        fs::read_to_string(self.out.join(STAGE).join("merged.txt")).ok()
    }
}

fn wait_for_end(job: &str) -> String {
    local::wait_for_end(job, WAIT)
}

fn all_cells_in_order() -> String {
    (0..N_CELLS).map(|i| format!("cell {i}\n")).collect()
}

/// The cells of a complete shard set, read back through `gather`.
fn gathered_cells(sweep: &Sweep) -> Vec<String> {
    let found = shard_dir::scan(&shard::shards_dir(&sweep.out, STAGE)).unwrap();
    let set = verdict(&sweep.expected(), &found).unwrap_or_else(|e| panic!("{e}"));
    let parts = set.shards.iter().map(|(spec, dir)| {
        let text = fs::read_to_string(dir.join("cells.txt")).unwrap();
        (*spec, text.lines().map(str::to_string).collect())
    });
    shard::gather(N_CELLS, TASKS, parts).unwrap()
}

/// Runs `test` on a fresh sweep folder with the local cluster up, one test
/// at a time; returns without running it when the cluster cannot be had.
fn on_local_slurm(test: impl FnOnce(&Sweep)) {
    let _one_at_a_time = CLUSTER.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(_cluster) = LocalSlurm::up() {
        test(&Sweep::new());
    }
}

#[test]
fn four_array_tasks_and_an_afterok_merge_cover_every_cell_once() {
    on_local_slurm(four_tasks_and_a_merge);
}

fn four_tasks_and_a_merge(sweep: &Sweep) {
    let start = Instant::now();
    let sub = sweep.submit(None);
    assert_eq!(wait_for_end(&sub.merge.id.to_string()), "COMPLETED");
    eprintln!(
        "4 shards + merge done in {:.1} s",
        start.elapsed().as_secs_f64()
    );
    for task in 0..TASKS {
        assert_eq!(
            job_state(&format!("{}_{task}", sub.array.id)).as_deref(),
            Some("COMPLETED")
        );
    }
    assert_eq!(
        sweep.merged().as_deref(),
        Some(all_cells_in_order().as_str())
    );
    let expected: Vec<String> = (0..N_CELLS).map(|i| format!("cell {i}")).collect();
    assert_eq!(gathered_cells(sweep), expected);
    let logs = slurm_dir(&sweep.out, STAGE);
    let log = fs::read_to_string(logs.join(format!("shards-{}_2.out", sub.array.id))).unwrap();
    assert!(log.contains("shard 3/4"), "{log}");
}

#[test]
fn a_failed_shard_keeps_the_merge_from_running_and_a_resubmission_completes_it() {
    on_local_slurm(failed_shard_then_resubmission);
}

fn failed_shard_then_resubmission(sweep: &Sweep) {
    let marker = sweep.out.join("fail-3");
    fs::write(&marker, "").unwrap();
    let sub = sweep.submit(None);

    // The merge never runs: Slurm cancels it once task 2 (shard 3) failed.
    assert_eq!(wait_for_end(&sub.merge.id.to_string()), "CANCELLED");
    let fields = job_fields(&sub.merge.id.to_string());
    assert!(
        fields.contains(&"Reason=DependencyNeverSatisfied".to_string()),
        "{fields:?}"
    );
    assert!(
        fields.contains(&format!("Dependency=afterok:{}_*(failed)", sub.array.id)),
        "{fields:?}"
    );
    assert_eq!(wait_for_end(&format!("{}_2", sub.array.id)), "FAILED");
    assert_eq!(sweep.merged(), None);
    let merge_log = slurm_dir(&sweep.out, STAGE).join(format!("merge-{}.out", sub.merge.id));
    assert!(!merge_log.exists(), "the merge job left a log, so it ran");

    // The verdict names the missing shard; resubmitting it alone completes the set.
    let found = shard_dir::scan(&shard::shards_dir(&sweep.out, STAGE)).unwrap();
    let incomplete = verdict(&sweep.expected(), &found).unwrap_err();
    assert_eq!(incomplete.rerun, vec!["3/4".parse::<ShardSpec>().unwrap()]);
    assert!(
        incomplete.to_string().contains("shard 3/4: missing"),
        "{incomplete}"
    );
    fs::remove_file(&marker).unwrap();
    let again = sweep.submit(Some(incomplete.rerun.clone()));
    assert_eq!(wait_for_end(&again.merge.id.to_string()), "COMPLETED");
    assert_eq!(
        job_state(&format!("{}_2", again.array.id)).as_deref(),
        Some("COMPLETED")
    );
    assert_eq!(
        job_state(&format!("{}_0", again.array.id)),
        None,
        "only shard 3 was resubmitted"
    );
    assert_eq!(
        sweep.merged().as_deref(),
        Some(all_cells_in_order().as_str())
    );
}
