use turret_sim::distance_grid::SuccessProfile;
use turret_sim::{Case, Formation, Strategy};

use super::claims::{robustness_verdict, robustness_verdicts};
use super::compute::discontinuity_outcomes;
use super::monotonicity::{GridCell, distances};
use super::settings::{Setting, SettingRun};
use super::tables::degenerate;
use super::*;
use crate::attack_sim::AttackSim;
use crate::attack_sim::sweep::sweep;
use turret_pipeline::config::Profile;
use turret_pipeline::testing::params_for;

/// The full-profile params of the shipped TOML.
fn params() -> Params {
    params_for::<AttackSimSensitivity>(Profile::Full)
}

/// `p` with its base changed by `overrides` (TOML).
fn rebased(mut p: Params, overrides: &str) -> Params {
    p.base = p.base.changed(&overrides.parse().unwrap()).unwrap();
    p
}

#[test]
fn the_base_is_attack_sims_own_params() {
    // Full: attack-sim's params with the search step the study was designed
    // with (0.5 m; attack-sim's own full step is finer); quick: attack-sim's
    // quick ones with the one change the TOML lists (a coarser search).
    assert_eq!(
        params().base.params(),
        &crate::attack_sim::Params {
            step_min_m: 0.5,
            ..params_for::<AttackSim>(Profile::Full)
        }
    );
    let quick = params_for::<AttackSimSensitivity>(Profile::Quick);
    let theirs = params_for::<AttackSim>(Profile::Quick);
    assert_eq!(quick.base.params().step_min_m, 4.0);
    assert_eq!(
        quick.base.params(),
        &crate::attack_sim::Params {
            step_min_m: 4.0,
            ..theirs
        }
    );
}

/// Each setting differs from the base in exactly its own choice.
fn assert_one_change_each(p: &Params, all: &[Setting]) {
    let json = |x: &crate::attack_sim::Params| serde_json::to_value(x).unwrap();
    let base = json(p.base.params());
    assert_eq!(all[0].label(), "default");
    assert_eq!(json(&all[0].params), base);
    for s in &all[1..] {
        let v = json(&s.params);
        let changed: Vec<&str> = v
            .as_object()
            .unwrap()
            .iter()
            .filter(|(k, x)| base[k.as_str()] != **x)
            .map(|(k, _)| k.as_str())
            .collect();
        assert_eq!(changed, vec![s.choice.as_deref().unwrap()], "{}", s.label());
    }
}

/// The values of one choice in the TOML.
fn values_of(p: &Params, choice: &str) -> usize {
    p.choices[choice].as_array().unwrap().len()
}

#[test]
fn every_setting_changes_exactly_one_choice() {
    let p = params();
    p.validate().unwrap();
    let all = p.settings().unwrap();
    assert_one_change_each(&p, &all);
    // Each choice contributes (its values - 1) settings, in the TOML's order.
    let n = 1 + p
        .choices
        .keys()
        .map(|k| values_of(&p, k) - 1)
        .sum::<usize>();
    assert_eq!(all.len(), n);
    assert_eq!(p.choices.len(), 8);
    let order: Vec<&str> = all[1..].iter().map(Setting::choice_name).collect();
    let mut firsts: Vec<&str> = order.clone();
    firsts.dedup();
    assert_eq!(
        firsts,
        p.choices.keys().map(String::as_str).collect::<Vec<_>>()
    );
    assert_eq!(all[1].label(), "top_speed_m_s=9");
    assert!(all.iter().any(|s| s.label() == "target_rule=range"));
}

#[test]
fn a_new_choice_is_one_line_of_toml() {
    // Any attack-sim param can be varied: add it with its values, and the
    // sweep gains one setting per non-base value.
    let mut p = params();
    let line: toml::Table = "separation_weight = [0.0, 1.0, 2.5]".parse().unwrap();
    p.choices.extend(line);
    p.validate().unwrap();
    let all = p.settings().unwrap();
    assert_eq!(all.len(), params().settings().unwrap().len() + 2);
    let added: Vec<String> = all[all.len() - 2..].iter().map(Setting::label).collect();
    assert_eq!(added, ["separation_weight=0", "separation_weight=2.5"]);
    assert_one_change_each(&p, &all);
}

#[test]
fn bad_choices_are_rejected_by_name() {
    let with = |choice: &str, values: &str| {
        let mut p = params();
        let v: toml::Table = format!("x = {values}").parse().unwrap();
        p.choices.insert(choice.into(), v["x"].clone());
        p.validate().unwrap_err()
    };
    let err = with("kill_tolerance_deg", "[1.0, 2.0]");
    assert_eq!(err.field, "choices.kill_tolerance_deg");
    assert!(err.rule.contains("at least 3"), "{}", err.rule);
    let err = with("height_ratio", "[0.5, 1.5, 2.0]");
    assert_eq!(err.field, "choices.height_ratio");
    assert!(err.rule.contains("base value"), "{}", err.rule);
    assert!(
        with("height_ratio", "[0.5, 1.0, 1.0]")
            .rule
            .contains("duplicate")
    );
    // TWR 2 cannot hold the drone's height at 65 deg of tilt.
    assert_eq!(
        with("thrust_to_weight", "[2.0, 3.0, 4.0]").field,
        "choices.thrust_to_weight"
    );
    // Not an attack-sim param, and a value of the wrong type.
    let err = with("warp_speed", "[1.0, 2.0, 3.0]");
    assert_eq!(err.field, "choices.warp_speed");
    assert!(err.rule.contains("not an attack-sim param"), "{}", err.rule);
    let err = with("target_rule", "[\"pan-tilt-time\", 3, \"range\"]");
    assert_eq!(err.field, "choices.target_rule");
    let mut p = params();
    p.monotonicity.settings = vec!["kill_tolerance_deg=3".into()];
    assert_eq!(p.validate().unwrap_err().field, "monotonicity.settings");
    let p = rebased(params(), "dt_s = 0.0");
    assert_eq!(p.validate().unwrap_err().field, "base.dt_s");
}

fn cell(outcomes: &[bool]) -> GridCell {
    GridCell {
        setting: "default".into(),
        search_max: 0.0,
        profile: SuccessProfile {
            case: Case {
                formation: Formation::Plane,
                strategy: Strategy::Direct,
                xi: 0.0,
            },
            outcomes: outcomes
                .iter()
                .enumerate()
                .map(|(k, &s)| (5.0 + k as f64, s))
                .collect(),
        },
    }
}

#[test]
fn flips_and_the_two_maxima() {
    let c = cell(&[true, true, false, true, false, false]);
    assert_eq!(c.profile.flips(), 3);
    assert!(!c.profile.is_monotone());
    assert_eq!(c.first_failure(), Some(7.0));
    assert_eq!(c.last_success(), Some(8.0));
    assert_eq!(c.initial_run_end(), 6.0);
    assert_eq!(cell(&[false, true]).initial_run_end(), 0.0);
    let m = cell(&[true, true, false, false]);
    assert!(m.profile.is_monotone() && m.profile.flips() == 1);
    assert_eq!(m.last_success().map(|d| d + 1.0), m.first_failure());
    assert!(!cell(&[false, true]).profile.is_monotone());
    assert!(cell(&[false, false]).profile.is_monotone());
}

#[test]
fn the_grid_covers_the_search_answer() {
    let p = params();
    let g = distances(&p, 60.0);
    assert_eq!(g[0], p.base.params().d_min_m);
    assert!(*g.last().unwrap() >= 60.0 * p.monotonicity.extent - p.monotonicity.step_m);
    let short = distances(&p, 0.0);
    assert!(
        *short.last().unwrap()
            >= p.base.params().d_min_m + p.monotonicity.min_span_m - p.monotonicity.step_m
    );
}

fn run_with(label_holds: &[bool]) -> Vec<SettingRun> {
    let p = params();
    p.settings()
        .unwrap()
        .into_iter()
        .zip(label_holds)
        .map(|(setting, &h)| SettingRun {
            setting,
            results: vec![],
            verdicts: vec![("c", h, String::new())],
            readings: vec![],
        })
        .collect()
}

#[test]
fn robustness_classification() {
    let verdict = |hs: &[bool]| match robustness_verdict(&run_with(hs), "c") {
        Reproduced::Holds { holds, detail } => (holds, detail),
        other => unreachable!("{other:?}"),
    };
    let (ok, d) = verdict(&[true, true, true]);
    assert!(ok && d.starts_with("robust"), "{d}");
    let (ok, d) = verdict(&[false, false, false]);
    assert!(!ok && d.starts_with("not reproduced"), "{d}");
    let (ok, d) = verdict(&[true, false, true]);
    assert!(
        !ok && d.starts_with("conditional") && d.contains("fails under top_speed_m_s=9"),
        "{d}"
    );
    let (ok, d) = verdict(&[false, true, false, false]);
    assert!(
        !ok && d.contains("default fails") && d.contains("only under top_speed_m_s=9"),
        "{d}"
    );
    assert!(degenerate(1.0) && !degenerate(0.9));
}

#[test]
fn the_sweep_is_identical_for_one_and_two_threads() {
    let p = small_params();
    let all: Vec<Setting> = p.settings().unwrap().into_iter().take(3).collect();
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| all.iter().map(|s| sweep(&s.params, 1)).collect::<Vec<_>>())
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.len(), 3);
    for (a, b) in one.iter().zip(&two) {
        assert_eq!(a, b);
        assert_eq!(a.len(), 4);
    }
    // The settings really differ (top speed 9 vs 12 m/s changes the engagements).
    assert_ne!(one[0], one[1]);
}

/// A small sweep for the tests that simulate: the plane at two xis, four
/// drones, a coarse search and coarse discontinuity grids.
fn small_params() -> Params {
    rebased(
        params(),
        r#"
        formations = ["plane"]
        xis = [0.0, 0.8]
        n_drones = 4
        rows = 2
        step_min_m = 8.0
        max_trials = 4
        record_xi = 0.0
        discontinuity_xis = [0.0, 0.8]
        discontinuity_step_m = 4.0
        scaling_drones = []
        "#,
    )
}

#[test]
fn discontinuity_grids_read_off_a_longer_grid_equal_fresh_ones() {
    let p = small_params();
    let base = p.base.params();
    let sweep = sweep(base, 1);
    let fresh = discontinuity_outcomes(base, &sweep, &[], 1);
    assert_eq!(fresh.len(), 4, "plane x 2 strategies x 2 xis");
    // A known grid of the same cases that reaches 12 m further, simulated
    // independently; reading the prefix must give the fresh outcomes.
    let cfg = base.sim_config(1);
    let longer: Vec<(Case, Vec<(f64, bool)>)> =
        crate::attack_sim::discontinuity_grids(base, &sweep)
            .into_iter()
            .map(|(case, grid)| {
                let end = grid.last().unwrap() + 12.0;
                let d = turret_sim::distance_grid::distances(base.d_min_m, end, 4.0);
                (
                    case,
                    turret_sim::distance_grid::success_profile(&cfg, case, &d).outcomes,
                )
            })
            .collect();
    let known: Vec<(Case, &[(f64, bool)])> =
        longer.iter().map(|(c, o)| (*c, o.as_slice())).collect();
    assert_eq!(discontinuity_outcomes(base, &sweep, &known, 1), fresh);
    // It is really read: a known grid with every outcome inverted inverts them.
    let inverted: Vec<(Case, Vec<(f64, bool)>)> = longer
        .iter()
        .map(|(c, o)| (*c, o.iter().map(|&(d, s)| (d, !s)).collect()))
        .collect();
    let known: Vec<(Case, &[(f64, bool)])> =
        inverted.iter().map(|(c, o)| (*c, o.as_slice())).collect();
    let read = discontinuity_outcomes(base, &sweep, &known, 1);
    for (r, f) in read.iter().zip(&fresh) {
        assert!(r.iter().zip(f).all(|(a, b)| a.0 == b.0 && a.1 != b.1));
    }
    // A known grid on other distances (offset by half a step) is not used.
    let shifted: Vec<(Case, Vec<(f64, bool)>)> = longer
        .iter()
        .map(|(c, o)| (*c, o.iter().map(|&(d, _)| (d + 2.0, false)).collect()))
        .collect();
    let known: Vec<(Case, &[(f64, bool)])> =
        shifted.iter().map(|(c, o)| (*c, o.as_slice())).collect();
    assert_eq!(discontinuity_outcomes(base, &sweep, &known, 1), fresh);
}

#[test]
fn a_claim_under_readings_is_robust_per_reading() {
    // Three settings; the chosen reading holds everywhere, the literal one
    // only under the default.
    let mut runs = run_with(&[true, true, true]);
    for (k, r) in runs.iter_mut().enumerate() {
        r.readings = vec![
            ("c", "chosen".into(), true),
            ("c", "literal".into(), k == 0),
        ];
    }
    let (_, v) = robustness_verdicts(&runs).remove(0);
    let Reproduced::Read(r) = v else {
        unreachable!("{v:?}")
    };
    assert_eq!(r.chosen, "chosen");
    assert!(
        matches!(&r.result, Reproduced::Holds { holds: true, detail } if detail.starts_with("robust"))
    );
    assert_eq!(r.others.len(), 1);
    assert_eq!(r.others[0].0, "literal");
    assert!(
        matches!(&r.others[0].1, Reproduced::Holds { holds: false, detail } if detail.contains("only under default")),
        "{:?}",
        r.others[0].1
    );
}
