//! Bad input, end to end through the `turret` binary: each case exits 2 with
//! one message naming the file, the field and the rule, and leaves previous
//! results untouched.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::common::repo_root;

const STAGE: &str = "one-drone";

/// A scratch copy of the repo's inputs, so a test can break one file.
struct Sandbox {
    dir: tempfile::TempDir,
}

impl Sandbox {
    fn new() -> Self {
        let dir = tempfile::tempdir().unwrap();
        for sub in ["pipelines", "paper", "assets/terrain"] {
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
    set_in(text, "[params]", key, value)
}

/// Replaces the first `key = ...` line under the table `header`.
fn set_in(text: String, header: &str, key: &str, value: &str) -> String {
    let start = text.find(header).expect("table header");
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
    assert!(done, "no `{key}` in {header}");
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
fn a_rule_or_formation_name_off_the_list_names_the_field_and_the_allowed_values() {
    for (key, bad, allowed) in [
        (
            "kill_rule",
            "\"laser\"",
            &["`angular`", "`miss-distance`"][..],
        ),
        (
            "target_rule",
            "\"closest\"",
            &["`pan-tilt-time`", "`geodesic`", "`range`"],
        ),
        (
            "formations",
            "[\"plane\", \"sphere\"]",
            &["`plane`", "`half-cylinder`", "`cylinder`"],
        ),
    ] {
        let sb = Sandbox::new();
        sb.edit_stage("attack-sim", |t| set_param(t, key, bad));
        let out = sb.turret(&["reproduce", "--profile", "quick", "--only", "attack-sim"]);
        let field = format!("params.{key}");
        let mut must: Vec<&str> = vec!["attack-sim.toml", &field, "unknown variant"];
        must.extend(allowed);
        assert_input_error(&out, &must);
        assert!(!sb.root().join("results").join("attack-sim").exists());
        // A member of the family reads the same param as its base's, and
        // says where the base comes from.
        let out = sb.turret(&[
            "reproduce",
            "--profile",
            "quick",
            "--only",
            "attack-sim-sensitivity",
        ]);
        assert_input_error(
            &out,
            &[
                "attack-sim-sensitivity.toml",
                "params.base",
                key,
                "pipelines/attack-sim.toml",
            ],
        );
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
    // The comma form names each stage, as `check --only` does: an unknown
    // one among them is refused before any stage runs.
    assert_input_error(
        &sb.turret(&["reproduce", "--only", &format!("{STAGE},no-such-stage")]),
        &["unknown stage `no-such-stage`"],
    );
    assert!(!sb.root().join("results").join(STAGE).exists());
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
    // The intact results still check; the claims of the stages this sandbox
    // never ran are reported as unreported, which fails check by design.
    let check = sb.turret(&["check"]);
    let said = format!(
        "{}{}",
        String::from_utf8_lossy(&check.stdout),
        String::from_utf8_lossy(&check.stderr)
    );
    assert_eq!(check.status.code(), Some(1), "{said}");
    assert!(said.contains("one-drone/gamma-max"), "{said}");
    assert!(
        said.contains("declared in pipelines/two-drones.toml but no stage reported it"),
        "{said}"
    );
    assert!(!said.contains("one-drone.toml but no stage"), "{said}");
    // Checked as what it is, a results dir of one stage, it passes.
    let only = sb.turret(&["check", "--only", STAGE]);
    let said = String::from_utf8_lossy(&only.stderr);
    assert_eq!(only.status.code(), Some(0), "{said}");
    assert!(!String::from_utf8_lossy(&only.stdout).contains("two-drones/"));
    assert_input_error(
        &sb.turret(&["check", "--only", "one-drone,no-such-stage"]),
        &["unknown stage `no-such-stage`"],
    );
}

#[test]
fn check_without_results_says_what_to_do() {
    let sb = Sandbox::new();
    assert_input_error(&sb.turret(&["check"]), &["turret reproduce"]);
}

/// The ledger's kinds, classes and causes end to end through the binary.
mod ledger {
    use super::*;

    /// `one-drone/gamma-max` turned into a deviation (a test fixture: the
    /// published value is moved off the computed one) with `extra` lines.
    fn deviating_gamma(sb: &Sandbox, extra: &str) {
        sb.edit(|t| {
            t.replacen("published = 4.49", "published = 4.6", 1)
                .replacen(
                    "kind = \"paper-value\"\n",
                    &format!("kind = \"paper-value\"\n{extra}\n"),
                    1,
                )
        });
    }

    fn said(o: &Output) -> String {
        format!(
            "{}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        )
    }

    #[test]
    fn an_unknown_kind_or_class_is_bad_input_naming_the_file_and_field() {
        let sb = Sandbox::new();
        sb.edit(|t| t.replacen("kind = \"paper-value\"", "kind = \"paper-ish\"", 1));
        assert_input_error(
            &sb.reproduce(),
            &[
                "one-drone.toml",
                "claims[0].kind",
                "unknown kind `paper-ish`",
            ],
        );
        let sb = Sandbox::new();
        deviating_gamma(
            &sb,
            "class = \"paper-disagrees\"\ncause = \"x\"\nevidence = [\"summary:value\"]",
        );
        assert_input_error(
            &sb.reproduce(),
            &[
                "one-drone.toml",
                "claims[0].class",
                "unknown class `paper-disagrees`",
            ],
        );
        assert!(!sb.root().join("results").join(STAGE).exists());
    }

    #[test]
    fn a_cause_that_does_not_resolve_or_types_a_result_fails_check_naming_the_claim() {
        let sb = Sandbox::new();
        let evidence = "evidence = [\"summary:value\"]";
        deviating_gamma(
            &sb,
            &format!(
                "class = \"paper-differs\"\ncause = \"the root is {{{{value}}}} ({{{{cell summary value quantity=gamma_max .3}}}})\"\n{evidence}"
            ),
        );
        assert!(sb.reproduce().status.success());
        let ok = sb.turret(&["check", "--only", STAGE]);
        assert_eq!(ok.status.code(), Some(0), "{}", said(&ok));
        assert!(
            said(&ok).contains("the root is 4.4934 (4.493)"),
            "{}",
            said(&ok)
        );

        let sb = Sandbox::new();
        deviating_gamma(
            &sb,
            &format!(
                "class = \"paper-differs\"\ncause = \"the root is {{{{cell summary no_such_column quantity=gamma_max}}}}\"\n{evidence}"
            ),
        );
        assert!(sb.reproduce().status.success());
        let bad = sb.turret(&["check", "--only", STAGE]);
        assert_eq!(bad.status.code(), Some(1), "{}", said(&bad));
        let stderr = String::from_utf8_lossy(&bad.stderr);
        assert!(
            stderr.contains("one-drone/gamma-max: its cause does not resolve")
                && stderr.contains("no column `no_such_column`"),
            "{stderr}"
        );

        let sb = Sandbox::new();
        deviating_gamma(
            &sb,
            &format!("class = \"paper-differs\"\ncause = \"the root is 4.4934\"\n{evidence}"),
        );
        assert!(sb.reproduce().status.success());
        let typed = sb.turret(&["check", "--only", STAGE]);
        assert_eq!(typed.status.code(), Some(1), "{}", said(&typed));
        assert!(
            String::from_utf8_lossy(&typed.stderr).contains(
                "one-drone/gamma-max: pipelines/one-drone.toml `cause` types `4.4934` by hand"
            ),
            "{}",
            said(&typed)
        );
    }

    #[test]
    fn splat_absent_gives_not_run_and_require_all_then_fails() {
        let sb = Sandbox::new();
        sb.edit_stage("terrain-masking", |t| {
            set_param(t, "splat_program", "\"no-such-splat-binary\"")
        });
        let run = sb.turret(&[
            "reproduce",
            "--profile",
            "quick",
            "--only",
            "terrain-masking",
        ]);
        assert!(run.status.success(), "{}", said(&run));
        let check = sb.turret(&["check", "--only", "terrain-masking"]);
        assert_eq!(check.status.code(), Some(0), "{}", said(&check));
        let out = String::from_utf8_lossy(&check.stdout);
        assert!(out.contains("1 not run"), "{out}");
        assert!(
            out.contains("not run (1)\n  terrain-masking/splat-agreement"),
            "{out}"
        );
        assert!(out.contains("tools/splat-install.sh"), "{out}");
        let strict = sb.turret(&["check", "--only", "terrain-masking", "--require-all"]);
        assert_eq!(strict.status.code(), Some(1), "{}", said(&strict));
        assert!(
            String::from_utf8_lossy(&strict.stderr)
                .contains("terrain-masking/splat-agreement was not run"),
            "{}",
            said(&strict)
        );
        let ledger = std::fs::read_to_string(sb.root().join("results/claims.csv")).unwrap();
        let row = ledger
            .lines()
            .find(|l| l.starts_with("terrain-masking/splat-agreement,"))
            .unwrap();
        assert!(row.contains(",not-run,") && !row.contains("fails"), "{row}");
    }
}

/// `terrain-masking` reads its DEM before any stage runs: each broken file,
/// site, height or count exits 2 naming the stage file, the field and (for a
/// file) the DEM, and nothing is run.
mod terrain_masking {
    use super::*;

    const TM: &str = "terrain-masking";

    fn run(sb: &Sandbox) -> Output {
        sb.turret(&["reproduce", "--profile", "quick", "--only", TM])
    }

    /// A sandbox whose `bad.asc` holds the first `rows` rows of the shipped
    /// DEM with `edit` applied, named by the stage's `dem` param.
    fn with_dem(edit: impl FnOnce(Vec<String>) -> Vec<String>) -> Sandbox {
        let sb = Sandbox::new();
        let text =
            std::fs::read_to_string(sb.root().join("assets/terrain/jacksboro_fault_dem.asc"))
                .unwrap();
        let lines = edit(text.lines().map(str::to_owned).collect());
        std::fs::write(sb.root().join("bad.asc"), lines.join("\n") + "\n").unwrap();
        sb.edit_stage(TM, |t| set_param(t, "dem", "\"bad.asc\""));
        sb
    }

    /// Replaces the first value of body row `row` (header is 6 lines).
    fn set_cell(mut lines: Vec<String>, row: usize, value: &str) -> Vec<String> {
        let l = &mut lines[6 + row];
        let rest = l.split_once(' ').unwrap().1.to_owned();
        *l = format!("{value} {rest}");
        lines
    }

    #[test]
    fn truncated_dem_names_the_file() {
        let sb = with_dem(|l| l[..100].to_vec());
        let out = run(&sb);
        assert_input_error(
            &out,
            &["terrain-masking.toml", "params.dem", "bad.asc", "truncated"],
        );
        assert!(
            !sb.root().join("results").join(TM).exists(),
            "nothing written"
        );
    }

    #[test]
    fn dem_row_of_wrong_size_is_refused() {
        let sb = with_dem(|mut l| {
            l[10].push_str(" 500");
            l
        });
        assert_input_error(&run(&sb), &["params.dem", "bad.asc", "wrong size"]);
    }

    #[test]
    fn nan_and_no_data_cells_are_refused() {
        for (value, says) in [("NaN", "not finite"), ("-32768", "no-data")] {
            let sb = with_dem(|l| set_cell(l, 5, value));
            assert_input_error(&run(&sb), &["params.dem", "bad.asc", "row 5", says]);
        }
    }

    #[test]
    fn missing_dem_names_the_path() {
        let sb = Sandbox::new();
        sb.edit_stage(TM, |t| set_param(t, "dem", "\"no/such.asc\""));
        assert_input_error(&run(&sb), &["params.dem", "no/such.asc", "cannot read"]);
    }

    #[test]
    fn site_outside_the_dem_is_refused() {
        let sb = Sandbox::new();
        sb.edit_stage(TM, |t| set_param(t, "site_lon_deg", "-80.0"));
        assert_input_error(&run(&sb), &["params.site_lon_deg", "outside the DEM"]);
    }

    #[test]
    fn negative_heights_are_refused() {
        let sb = Sandbox::new();
        sb.edit_stage(TM, |t| set_param(t, "antenna_height_m", "-9.0"));
        assert_input_error(&run(&sb), &["params.antenna_height_m"]);
        let sb = Sandbox::new();
        sb.edit_stage(TM, |t| {
            set_in(t, "[profiles.quick]", "drone_heights_m", "[10.0, -30.0]")
        });
        assert_input_error(&run(&sb), &["params.drone_heights_m[1]"]);
    }

    #[test]
    fn counts_have_upper_bounds() {
        for (key, value) in [
            ("n_azimuths", "100000000"),
            ("brute_force_cells", "100000000"),
            ("figure_pixels", "1000000"),
        ] {
            let sb = Sandbox::new();
            sb.edit_stage(TM, |t| set_in(t, "[profiles.quick]", key, value));
            assert_input_error(&run(&sb), &[&format!("params.{key}"), "at most"]);
        }
    }
}
