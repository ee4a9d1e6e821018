//! Bad input, end to end through the `turret` binary: each case exits 2 with
//! one message naming the file, the field and the rule, and leaves previous
//! results untouched.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const STAGE: &str = "one-drone";

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A scratch copy of the repo's inputs, so a test can break one file.
struct Sandbox {
    dir: tempfile::TempDir,
}

impl Sandbox {
    fn new() -> Self {
        let dir = tempfile::tempdir().unwrap();
        for sub in ["pipelines", "paper"] {
            std::fs::create_dir_all(dir.path().join(sub)).unwrap();
            for e in std::fs::read_dir(repo_root().join(sub)).unwrap().flatten() {
                std::fs::copy(e.path(), dir.path().join(sub).join(e.file_name())).unwrap();
            }
        }
        Sandbox { dir }
    }
    fn root(&self) -> &Path {
        self.dir.path()
    }
    fn stage_file(&self) -> PathBuf {
        self.root().join("pipelines").join(format!("{STAGE}.toml"))
    }
    fn edit(&self, f: impl FnOnce(String) -> String) {
        self.edit_stage(STAGE, f)
    }
    fn edit_stage(&self, stage: &str, f: impl FnOnce(String) -> String) {
        let p = self.root().join("pipelines").join(format!("{stage}.toml"));
        let text = std::fs::read_to_string(&p).unwrap();
        std::fs::write(&p, f(text)).unwrap();
    }
    fn turret(&self, args: &[&str]) -> Output {
        Command::new(env!("CARGO_BIN_EXE_turret"))
            .arg("--root")
            .arg(self.root())
            .args(args)
            .output()
            .unwrap()
    }
    fn reproduce(&self) -> Output {
        self.turret(&["reproduce", "--profile", "quick", "--only", STAGE])
    }
}

/// Replaces the first `key = ...` line under `[params]`.
fn set_param(text: String, key: &str, value: &str) -> String {
    let start = text.find("[params]").expect("[params] table");
    let mut out = text[..start].to_string();
    let mut done = false;
    for line in text[start..].split_inclusive('\n') {
        if !done && line.trim_start().starts_with(&format!("{key} ")) {
            out.push_str(&format!("{key} = {value}\n"));
            done = true;
        } else {
            out.push_str(line);
        }
    }
    assert!(done, "no `{key}` in [params]");
    out
}

fn assert_input_error(out: &Output, must_mention: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "exit code; stderr: {stderr}");
    for m in must_mention {
        assert!(stderr.contains(m), "stderr should mention {m:?}: {stderr}");
    }
}

#[test]
fn malformed_toml_names_the_file() {
    let sb = Sandbox::new();
    sb.edit(|t| format!("{t}\n[[[ not toml\n"));
    assert_input_error(&sb.reproduce(), &["one-drone.toml"]);
}

#[test]
fn unknown_field_is_rejected() {
    let sb = Sandbox::new();
    sb.edit(|t| t.replacen("[params]\n", "[params]\nturret_speed = 3.0\n", 1));
    assert_input_error(
        &sb.reproduce(),
        &["one-drone.toml", "unknown field `turret_speed`"],
    );
}

#[test]
fn wrong_type_names_the_field() {
    let sb = Sandbox::new();
    sb.edit(|t| set_param(t, "v", "\"fast\""));
    assert_input_error(&sb.reproduce(), &["one-drone.toml", "params.v"]);
}

#[test]
fn negative_and_nan_speed_are_rejected() {
    for (bad, rule) in [
        ("-1.0", "must be positive"),
        ("nan", "must be a finite number"),
    ] {
        let sb = Sandbox::new();
        sb.edit(|t| set_param(t, "v", bad));
        assert_input_error(&sb.reproduce(), &["one-drone.toml", "params.v", rule]);
    }
}

#[test]
fn empty_grid_is_rejected() {
    let sb = Sandbox::new();
    sb.edit(|t| set_param(t, "recorded_starts", "[]"));
    assert_input_error(
        &sb.reproduce(),
        &["one-drone.toml", "params.recorded_starts", "empty"],
    );
}

#[test]
fn absurdly_large_count_is_rejected_before_allocating() {
    let sb = Sandbox::new();
    sb.edit_stage("n-drones-radial", |t| {
        set_param(t, "mc_trials", "1000000000000")
    });
    let out = sb.turret(&[
        "reproduce",
        "--profile",
        "full", // full keeps the [params] value (quick overrides mc_trials)
        "--only",
        "n-drones-radial",
    ]);
    assert_input_error(
        &out,
        &["n-drones-radial.toml", "params.mc_trials", "at most"],
    );
    assert!(!sb.root().join("results/n-drones-radial").exists());
}

#[test]
fn unknown_stage_lists_the_known_ones() {
    let sb = Sandbox::new();
    assert_input_error(
        &sb.turret(&["reproduce", "--only", "no-such-stage"]),
        &["unknown stage `no-such-stage`", STAGE],
    );
}

#[test]
fn unwritable_out_dir_is_an_input_error() {
    let sb = Sandbox::new();
    let file = sb.root().join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let out = sb.turret(&[
        "--out",
        file.join("results").to_str().unwrap(),
        "reproduce",
        "--only",
        STAGE,
    ]);
    assert_input_error(&out, &["not writable"]);
}

#[test]
fn bad_input_leaves_previous_results_untouched() {
    let sb = Sandbox::new();
    let ok = sb.reproduce();
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let manifest = sb.root().join("results").join(STAGE).join("manifest.json");
    let before = std::fs::read_to_string(&manifest).unwrap();
    let ledger_before = std::fs::read(sb.root().join("results/claims.parquet")).unwrap();

    sb.edit(|t| set_param(t, "v", "-1.0"));
    assert_input_error(
        &sb.turret(&["reproduce", "--profile", "quick", "--force"]),
        &["params.v"],
    );
    assert_eq!(std::fs::read_to_string(&manifest).unwrap(), before);
    assert_eq!(
        std::fs::read(sb.root().join("results/claims.parquet")).unwrap(),
        ledger_before
    );

    // Restored input: the run is skipped as current and the intact results still check.
    std::fs::copy(
        repo_root().join("pipelines").join(format!("{STAGE}.toml")),
        sb.stage_file(),
    )
    .unwrap();
    let again = sb.reproduce();
    assert!(
        String::from_utf8_lossy(&again.stderr).contains("up to date"),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    assert_eq!(std::fs::read_to_string(&manifest).unwrap(), before);
    let check = sb.turret(&["check"]);
    assert_eq!(
        check.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&check.stdout)
    );
    assert!(String::from_utf8_lossy(&check.stdout).contains("one-drone/gamma-max"));
}

#[test]
fn check_without_results_says_what_to_do() {
    let sb = Sandbox::new();
    assert_input_error(&sb.turret(&["check"]), &["turret reproduce"]);
}
