//! The one-node Slurm of `tools/slurm-local.sh`, for tests and for trying a
//! sweep on one machine: bring it up (when root), read a job's state through
//! `scontrol`, and wait, bounded, for a job to end.
//!
//! Without root the cluster cannot be started and [`LocalSlurm::up`] says
//! why and returns `None`; with `CI` or `TURRET_REQUIRE_SLURM` set that is a
//! panic instead, so CI never skips a Slurm test silently.

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

/// `tools/slurm-local.sh` of this checkout. A test run gets its crate's
/// folder from cargo at run time (every crate sits in `crates/<name>`); the
/// path baked in at compile time is only the fallback, because a target dir
/// shared by two checkouts may hold this crate compiled in the other one.
pub fn script() -> PathBuf {
    let crate_dir = std::env::var_os("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")));
    crate_dir.join("../../tools/slurm-local.sh")
}

fn is_root() -> bool {
    std::fs::read_to_string("/proc/self/status").is_ok_and(|s| {
        s.lines()
            .find(|l| l.starts_with("Uid:"))
            .and_then(|l| l.split_whitespace().nth(2))
            == Some("0")
    })
}

/// The local cluster, started by [`LocalSlurm::up`] (and stopped on drop)
/// unless it already ran.
pub struct LocalSlurm {
    started_here: bool,
}

impl LocalSlurm {
    /// The running local cluster, started if needed; `None` when the caller
    /// must skip (not root, and neither `CI` nor `TURRET_REQUIRE_SLURM` set).
    pub fn up() -> Option<Self> {
        if !is_root() {
            let why = "skipped: starting the local Slurm (tools/slurm-local.sh) needs root";
            if std::env::var_os("CI").is_some()
                || std::env::var_os("TURRET_REQUIRE_SLURM").is_some()
            {
                panic!("{why}, and CI / TURRET_REQUIRE_SLURM requires this test to run");
            }
            eprintln!("{why}");
            return None;
        }
        let running = Command::new(script())
            .arg("status")
            .output()
            .expect("run tools/slurm-local.sh status")
            .status
            .success();
        if !running {
            let out = Command::new(script())
                .arg("start")
                .output()
                .expect("run tools/slurm-local.sh start");
            assert!(
                out.status.success(),
                "tools/slurm-local.sh start failed:\n{}{}",
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            );
        }
        Some(Self {
            started_here: !running,
        })
    }
}

impl Drop for LocalSlurm {
    fn drop(&mut self) {
        if self.started_here {
            let _ = Command::new(script()).arg("stop").status();
        }
    }
}

/// `scontrol show job` of `job` (an id, or `array_task`) as `Key=Value` words.
pub fn job_fields(job: &str) -> Vec<String> {
    let out = Command::new("scontrol")
        .args(["show", "job", "--oneliner", job])
        .output()
        .expect("run scontrol");
    String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .map(str::to_string)
        .collect()
}

/// The `JobState` of `job`, if Slurm still knows it.
pub fn job_state(job: &str) -> Option<String> {
    job_fields(job)
        .into_iter()
        .find_map(|w| w.strip_prefix("JobState=").map(str::to_string))
}

/// Waits until `job` has ended and returns its final state; panics after `wait`.
pub fn wait_for_end(job: &str, wait: Duration) -> String {
    let start = Instant::now();
    loop {
        let state = job_state(job).unwrap_or_default();
        if !["", "PENDING", "CONFIGURING", "RUNNING", "COMPLETING"].contains(&state.as_str()) {
            return state;
        }
        assert!(
            start.elapsed() < wait,
            "job {job} still {state:?} after {wait:?}: {:?}",
            job_fields(job)
        );
        std::thread::sleep(Duration::from_millis(250));
    }
}
