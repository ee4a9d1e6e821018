use turret_sim::{Case, Formation, Strategy};

use super::monotonicity::{GridCell, distances};
use super::settings::{Choice, settings};
use super::*;

fn root() -> String {
    std::env::var("TURRET_ROOT")
        .unwrap_or_else(|_| concat!(env!("CARGO_MANIFEST_DIR"), "/../..").to_string())
}

fn params_table(stage: &str) -> toml::Table {
    let text = std::fs::read_to_string(format!("{}/pipelines/{stage}.toml", root())).unwrap();
    let doc: toml::Table = text.parse().unwrap();
    doc["params"].as_table().unwrap().clone()
}

fn params() -> Params {
    toml::Value::Table(params_table("attack-sim-sensitivity"))
        .try_into()
        .unwrap()
}

#[test]
fn the_base_is_the_attack_sim_default() {
    let mut ours = params_table("attack-sim-sensitivity")["base"]
        .as_table()
        .unwrap()
        .clone();
    let mut theirs = params_table("attack-sim");
    // The alternative-cone table of attack-sim is replaced by the cone choice.
    ours.remove("alt_repulsion_cone_deg");
    theirs.remove("alt_repulsion_cone_deg");
    assert_eq!(ours, theirs);
}

#[test]
fn every_setting_changes_exactly_one_choice() {
    let p = params();
    p.validate().unwrap();
    let all = settings(&p);
    let json = |x: &crate::attack_sim::Params| serde_json::to_value(x).unwrap();
    let base = json(&p.base);
    assert_eq!(all[0].label(), "default");
    assert_eq!(json(&all[0].params), base);
    for s in &all[1..] {
        let v = json(&s.params);
        let changed: Vec<&String> = v
            .as_object()
            .unwrap()
            .iter()
            .filter(|(k, x)| base[k.as_str()] != **x)
            .map(|(k, _)| k)
            .collect();
        assert_eq!(changed, vec![s.choice.unwrap().field()], "{}", s.label());
    }
    // Each choice contributes (its values - 1) settings.
    let c = &p.choices;
    let n = 1 + [
        c.top_speed_m_s.len(),
        c.thrust_to_weight.len(),
        c.max_tilt_deg.len(),
        c.kill_tolerance_deg.len(),
        c.target_rule.len(),
        c.height_ratio.len(),
        c.dive_height_m.len(),
        c.repulsion_cone_deg.len(),
    ]
    .iter()
    .map(|k| k - 1)
    .sum::<usize>();
    assert_eq!(all.len(), n);
    assert_eq!(Choice::ALL.len(), 8);
}

#[test]
fn bad_choices_are_rejected_by_name() {
    let mut p = params();
    p.choices.kill_tolerance_deg = vec![1.0, 2.0];
    assert_eq!(
        p.validate().unwrap_err().field,
        "choices.kill_tolerance_deg"
    );
    let mut p = params();
    p.choices.height_ratio = vec![0.5, 1.5, 2.0];
    assert_eq!(p.validate().unwrap_err().field, "choices.height_ratio");
    // TWR 2 cannot hold the drone's height at 65 deg of tilt.
    let mut p = params();
    p.choices.thrust_to_weight = vec![2.0, 3.0, 4.0];
    assert_eq!(p.validate().unwrap_err().field, "choices.thrust_to_weight");
    let mut p = params();
    p.monotonicity.settings = vec!["kill_tolerance_deg=3".into()];
    assert_eq!(p.validate().unwrap_err().field, "monotonicity.settings");
    let mut p = params();
    p.base.dt_s = 0.0;
    assert_eq!(p.validate().unwrap_err().field, "base.dt_s");
}

fn cell(outcomes: &[bool]) -> GridCell {
    GridCell {
        setting: "default".into(),
        case: Case {
            formation: Formation::Plane,
            strategy: Strategy::Direct,
            xi: 0.0,
        },
        search_max: 0.0,
        outcomes: outcomes
            .iter()
            .enumerate()
            .map(|(k, &s)| (5.0 + k as f64, s))
            .collect(),
    }
}

#[test]
fn flips_and_the_two_maxima() {
    let c = cell(&[true, true, false, true, false, false]);
    assert_eq!(c.flips(), 3);
    assert!(!c.monotone());
    assert_eq!(c.first_failure(), Some(7.0));
    assert_eq!(c.last_success(), Some(8.0));
    assert_eq!(c.initial_run_end(), 6.0);
    assert_eq!(cell(&[false, true]).initial_run_end(), 0.0);
    let m = cell(&[true, true, false, false]);
    assert!(m.monotone() && m.flips() == 1);
    assert_eq!(m.last_success().map(|d| d + 1.0), m.first_failure());
    assert!(!cell(&[false, true]).monotone());
    assert!(cell(&[false, false]).monotone());
}

#[test]
fn the_grid_covers_the_search_answer() {
    let p = params();
    let g = distances(&p, 60.0);
    assert_eq!(g[0], p.base.d_min_m);
    assert!(*g.last().unwrap() >= 60.0 * p.monotonicity.extent - p.monotonicity.step_m);
    let short = distances(&p, 0.0);
    assert!(
        *short.last().unwrap()
            >= p.base.d_min_m + p.monotonicity.min_span_m - p.monotonicity.step_m
    );
}

fn run_with(label_holds: &[bool]) -> Vec<SettingRun> {
    let p = params();
    settings(&p)
        .into_iter()
        .zip(label_holds)
        .map(|(setting, &h)| SettingRun {
            setting,
            results: vec![],
            verdicts: vec![("c", h, String::new())],
        })
        .collect()
}

#[test]
fn robustness_classification() {
    let verdict = |hs: &[bool]| match robustness_verdict(&run_with(hs), "c") {
        Reproduced::Holds { holds, detail } => (holds, detail),
        Reproduced::Value(_) => unreachable!(),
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
    let mut p = params();
    p.base.formations = vec!["plane".into()];
    p.base.xis = vec![0.0, 0.8];
    p.base.n_drones = 4;
    p.base.rows = 2;
    p.base.step_min_m = 8.0;
    p.base.max_trials = 4;
    let all: Vec<Setting> = settings(&p).into_iter().take(3).collect();
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| sweep_settings(all.clone(), 1, &|| ()))
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.len(), 3);
    for (a, b) in one.iter().zip(&two) {
        assert_eq!(a.setting.label(), b.setting.label());
        assert_eq!(a.results, b.results);
        assert_eq!(a.verdicts, b.verdicts);
        assert_eq!(a.results.len(), 4);
    }
    // The settings really differ (top speed 9 vs 12 m/s changes the engagements).
    assert_ne!(one[0].results, one[1].results);
}
