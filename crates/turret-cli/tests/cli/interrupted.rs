//! A run killed with SIGKILL mid-stage: the previous results stay intact, and
//! the next run removes the staging dir the dead run left behind.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use crate::common::repo_root;

fn turret(out: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_turret"));
    c.arg("--root").arg(repo_root()).arg("--out").arg(out);
    c
}

fn staging_dirs(out: &Path) -> Vec<String> {
    std::fs::read_dir(out)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".tmp-"))
        .collect()
}

#[test]
fn killed_run_leaves_results_intact_and_its_temp_dir_is_swept_next_time() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    let stage = "sphere-shp"; // a few seconds even in quick: time to kill it mid-stage
    let ok = turret(&out)
        .args(["reproduce", "--profile", "quick", "--only", stage])
        .output()
        .unwrap();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let manifest = out.join(stage).join("manifest.json");
    let before = std::fs::read(&manifest).unwrap();

    let mut child = turret(&out)
        .args([
            "reproduce",
            "--profile",
            "quick",
            "--force",
            "--only",
            stage,
        ])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while staging_dirs(&out).is_empty() {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "no staging dir appeared"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL: no destructor runs
    child.wait().unwrap();
    assert_eq!(
        staging_dirs(&out).len(),
        1,
        "the dead run's staging dir stays"
    );
    assert_eq!(
        std::fs::read(&manifest).unwrap(),
        before,
        "previous results intact"
    );

    let next = turret(&out)
        .args(["reproduce", "--profile", "quick", "--only", "one-drone"])
        .output()
        .unwrap();
    let log = String::from_utf8_lossy(&next.stderr);
    assert!(next.status.success(), "{log}");
    assert!(
        log.contains("died"),
        "the sweep says what it removed: {log}"
    );
    assert!(staging_dirs(&out).is_empty(), "{:?}", staging_dirs(&out));
    assert_eq!(std::fs::read(&manifest).unwrap(), before);
}
