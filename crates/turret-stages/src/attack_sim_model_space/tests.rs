use super::analysis::{self, JOINT};
use super::compute::{SettingCell, reduce, setting_cell};
use super::design::{self, Factor, Setting, Value};
use super::setting_run::SettingRun;
use super::*;
use crate::attack_sim::AttackSim;
use turret_pipeline::config::{Profile, StageConfig};
use turret_pipeline::testing::{params_for, stage_file};

/// The params table of the shipped TOML under `profile` (the base included).
fn params_table(profile: Profile) -> toml::Table {
    let cfg = StageConfig::load(&stage_file::<AttackSimModelSpace>()).unwrap();
    turret_pipeline::prepared::params_table(&cfg, profile, AttackSimModelSpace::BASE_STAGE).unwrap()
}

fn params() -> Params {
    params_for::<AttackSimModelSpace>(Profile::Full)
}

/// The shipped params with `key = value` (TOML) merged in.
fn params_with(text: &str) -> Params {
    let mut t = params_table(Profile::Full);
    let o: toml::Table = text.parse().unwrap();
    turret_pipeline::config::merge(&mut t, &o);
    toml::Value::Table(t).try_into().unwrap()
}

#[test]
fn the_base_is_attack_sims_own_params() {
    // Full (and study): attack-sim's params as they are; quick: attack-sim's
    // quick ones on a coarser sweep (fewer xis, a coarser search).
    let theirs = params_for::<AttackSim>(Profile::Full);
    assert_eq!(params().base.params(), &theirs);
    let study = params_for::<AttackSimModelSpace>(Profile::Study);
    assert_eq!(study.base.params(), &theirs);
    let quick = params_for::<AttackSimModelSpace>(Profile::Quick);
    assert_eq!(
        quick.base.params(),
        &crate::attack_sim::Params {
            xis: vec![0.0, 0.2, 0.8],
            step_min_m: 4.0,
            record_xi: 0.2,
            discontinuity_xis: vec![0.0, 0.8],
            ..params_for::<AttackSim>(Profile::Quick)
        }
    );
}

#[test]
fn the_shipped_params_and_every_profile_validate() {
    for (profile, n) in [
        (Profile::Quick, 20),
        (Profile::Full, 200),
        (Profile::Study, 2000),
    ] {
        let p: Params = params_for::<AttackSimModelSpace>(profile);
        p.validate().unwrap();
        assert_eq!(p.design.settings, n, "{profile:?}");
    }
}

#[test]
fn the_latin_hypercube_uses_every_stratum_once_and_levels_are_balanced() {
    let p = params();
    let factors = p.factor_list().unwrap();
    assert_eq!(factors.len(), 13);
    let n = 60;
    let values = design::sample(&factors, n, 11);
    assert_eq!(values.len(), n);
    for (j, f) in factors.iter().enumerate() {
        match f {
            Factor::Range { lo, hi, .. } => {
                // Each of the n strata of the (log) span holds exactly one point.
                let mut strata: Vec<usize> = values
                    .iter()
                    .map(|row| {
                        let Value::Number(x) = row[j] else { panic!() };
                        assert!(x >= *lo && x <= *hi, "{} = {x}", f.name());
                        (f.unit(row[j]) * n as f64).floor() as usize
                    })
                    .collect();
                strata.sort();
                assert_eq!(strata, (0..n).collect::<Vec<_>>(), "{}", f.name());
            }
            Factor::Levels { levels, .. } => {
                let mut counts = vec![0; levels.len()];
                for row in &values {
                    let Value::Level(k) = row[j] else { panic!() };
                    counts[k] += 1;
                }
                let (lo, hi) = (counts.iter().min().unwrap(), counts.iter().max().unwrap());
                assert!(hi - lo <= 1, "{}: {counts:?}", f.name());
            }
        }
    }
    // Seeded: the same seed gives the same design, another seed another.
    assert_eq!(design::sample(&factors, n, 11), values);
    assert_ne!(design::sample(&factors, n, 12), values);
}

#[test]
fn a_log_range_is_uniform_in_log() {
    let f = Factor::Range {
        name: "kill_tolerance_deg".into(),
        lo: 0.25,
        hi: 4.0,
        log: true,
    };
    let xs = design::sample(std::slice::from_ref(&f), 400, 3);
    // Half the points below the geometric midpoint 1.0 (stratified, so exactly).
    let below = xs
        .iter()
        .filter(|r| matches!(r[0], Value::Number(x) if x < 1.0))
        .count();
    assert_eq!(below, 200);
}

/// Each design setting is the base with exactly the factors' params changed,
/// to the values the design gave them.
#[test]
fn a_setting_is_the_base_with_its_factor_values() {
    let mut p = params();
    p.design.settings = 30;
    let all = p.settings().unwrap();
    assert_eq!(all.len(), 31);
    assert!(all[0].is_default());
    let json = |x: &crate::attack_sim::Params| serde_json::to_value(x).unwrap();
    let base = json(p.base.params());
    assert_eq!(json(&all[0].params), base);
    let factor_params: Vec<String> = [
        "full_effort",
        "top_speed_m_s",
        "thrust_to_weight",
        "max_tilt_deg",
        "kill_tolerance_deg",
        "target_rule",
        "slew_acceleration_deg_s2",
        "tilt_limits_deg",
        "n_drones",
        "rows",
        "height_ratio",
        "dive_height_m",
        "repulsion_cone_deg",
    ]
    .map(String::from)
    .to_vec();
    for s in &all[1..] {
        let v = json(&s.params);
        for (k, x) in v.as_object().unwrap() {
            if !factor_params.contains(k) {
                assert_eq!(base[k.as_str()], *x, "setting {} changed {k}", s.index);
            }
        }
        let Some(Value::Number(speed)) = s.values[1] else {
            panic!()
        };
        assert_eq!(s.params.top_speed_m_s, speed);
        let Some(Value::Level(k)) = s.values[8] else {
            panic!()
        };
        assert_eq!(s.params.n_drones, [12, 24, 48][k]);
    }
    // Setting i alone is the same as setting i of the whole list.
    let one = p.setting(17).unwrap();
    assert_eq!(json(&one.params), json(&all[17].params));
}

#[test]
fn the_default_sits_on_its_levels_at_distance_zero() {
    let p = params();
    let factors = p.factor_list().unwrap();
    let d = p.setting(0).unwrap();
    assert!(d.values.iter().all(Option::is_some), "{:?}", d.values);
    assert_eq!(d.values[0], Some(Value::Level(0))); // full_effort = true
    assert_eq!(d.values[8], Some(Value::Level(1))); // 24 drones
    assert_eq!(
        analysis::distance_to_default(&factors, &d.values, &d.values),
        0.0
    );
    let s = p.setting(1).unwrap();
    let dist = analysis::distance_to_default(&factors, &d.values, &s.values);
    assert!(dist > 0.0 && dist <= 1.0, "{dist}");
}

#[test]
fn a_drone_that_cannot_hold_height_is_degenerate_and_not_run() {
    // TWR 2 at up to 70 deg of tilt: 2 cos(70 deg) = 0.68 < 1.
    let mut p = params();
    p.factors =
        "thrust_to_weight = { levels = [2.0, 2.5] }\nmax_tilt_deg = { levels = [40.0, 70.0] }"
            .parse()
            .unwrap();
    p.design.settings = 8;
    let all = p.settings().unwrap();
    let flagged: Vec<&Setting> = all.iter().filter(|s| s.degenerate.is_some()).collect();
    assert!(!flagged.is_empty());
    for s in &all {
        let tilt = s.params.max_tilt_deg.to_radians();
        assert_eq!(
            s.degenerate.is_some(),
            s.params.thrust_to_weight * tilt.cos() < 1.0,
            "setting {}",
            s.index
        );
    }
    let k = flagged[0].index;
    let cell = setting_cell(&p, k, 1).unwrap();
    assert!(cell.searches.is_empty());
    // Reduced with fake searches for the others: the degenerate one is not counted.
    let cells = all
        .iter()
        .map(|s| {
            if s.degenerate.is_some() {
                SettingCell { searches: vec![] }
            } else {
                SettingCell {
                    searches: crate::attack_sim::sweep::cases(&s.params)
                        .iter()
                        .map(|_| (20.0, 3))
                        .collect(),
                }
            }
        })
        .collect();
    let r = reduce(&p, cells).unwrap();
    let counted = r.runs.iter().filter(|x| x.counted()).count();
    assert_eq!(
        counted,
        8 - flagged.iter().filter(|s| !s.is_default()).count()
    );
    assert!(r.shares.iter().all(|s| s.counted == counted));
    assert!(r.runs[k].verdicts.is_empty() && !r.runs[k].all_hold());
}

#[test]
fn bad_factors_and_design_are_rejected_by_name() {
    let err = |text: &str| {
        let p = params_with(text);
        p.validate().unwrap_err()
    };
    let e = err("factors = { warp_speed = { range = [1.0, 2.0] } }");
    assert_eq!(e.field, "factors.warp_speed");
    assert!(e.rule.contains("unknown factor"), "{}", e.rule);
    let e = err("factors = { warp = { levels = [1, 2] } }");
    assert_eq!(e.field, "factors.warp");
    assert!(e.rule.contains("unknown factor"), "{}", e.rule);
    let e = err("factors = { swarm = { levels = [{ n_drones = 12 }, { n_ships = 3 }] } }");
    assert!(e.rule.contains("n_ships"), "{}", e.rule);
    assert_eq!(
        err("factors = { top_speed_m_s = { range = [9.0, 5.0] } }").field,
        "factors.top_speed_m_s"
    );
    assert_eq!(
        err("factors = { top_speed_m_s = { range = [5.0, nan] } }").field,
        "factors.top_speed_m_s"
    );
    assert_eq!(
        err("factors = { top_speed_m_s = { range = [5.0] } }").field,
        "factors.top_speed_m_s"
    );
    // A value that is no valid attack-sim run, named with the factor.
    let e = err("factors = { top_speed_m_s = { range = [-1.0, 5.0] } }");
    assert!(
        e.field == "factors.top_speed_m_s" && e.rule.contains("top_speed_m_s"),
        "{e:?}"
    );
    assert_eq!(
        err("factors = { dive_height_m = { range = [0.0, 5.0], scale = \"log\" } }").field,
        "factors.dive_height_m"
    );
    assert_eq!(
        err("factors = { dive_height_m = { range = [1.0, 5.0], scale = \"cubic\" } }").field,
        "factors.dive_height_m"
    );
    assert_eq!(
        err("factors = { dive_height_m = { range = [1.0, 5.0], step = 1 } }").field,
        "factors.dive_height_m"
    );
    assert_eq!(
        err("factors = { target_rule = { levels = [\"range\"] } }").field,
        "factors.target_rule"
    );
    assert!(
        err("factors = { target_rule = { levels = [\"range\", \"range\"] } }")
            .rule
            .contains("duplicate")
    );
    assert_eq!(
        err("factors = { target_rule = { levels = [\"range\", \"closest\"] } }").field,
        "factors.target_rule"
    );
    assert_eq!(
        err("factors = { n_drones = { levels = [12, 24.5] } }").field,
        "factors.n_drones"
    );
    let mut p = params();
    p.factors = "n_drones = { range = [12.0, 24.0] }".parse().unwrap();
    let e = p.validate().unwrap_err();
    assert!(
        e.field == "factors.n_drones" && e.rule.contains("real-valued"),
        "{e:?}"
    );
    // Two factors may not set the same param.
    let e = err("factors = { swarm = { levels = [{ n_drones = 12 }, { n_drones = 48 }] } }");
    assert_eq!(e.field, "factors.swarm");
    assert!(e.rule.contains("n_drones"), "{}", e.rule);
    assert_eq!(
        err("design = { seed = 1, settings = 0 }").field,
        "design.settings"
    );
    assert_eq!(
        err("design = { seed = 1, settings = 1000000000 }").field,
        "design.settings"
    );
    let e = err("findings = [\"direct-plane-hurt\", \"indirect-wins\"]");
    assert!(
        e.field == "findings" && e.rule.contains("indirect-wins"),
        "{e:?}"
    );
    assert_eq!(
        err("analysis = { min_share = 1.5 }").field,
        "analysis.min_share"
    );
    assert_eq!(
        err("analysis = { min_share = nan }").field,
        "analysis.min_share"
    );
    assert_eq!(err("analysis = { bins = 1 }").field, "analysis.bins");
    assert_eq!(err("base = { dt_s = 0.0 }").field, "base.dt_s");
}

/// Synthetic runs: `holds(values)` gives each finding's verdict.
fn synthetic(p: &Params, holds: impl Fn(&[Option<Value>]) -> Vec<bool>) -> Vec<SettingRun> {
    p.settings()
        .unwrap()
        .into_iter()
        .map(|setting| {
            let h = holds(&setting.values);
            SettingRun {
                verdicts: p
                    .findings
                    .iter()
                    .zip(h)
                    .map(|(f, h)| (f.clone(), h, String::new()))
                    .collect(),
                results: vec![],
                setting,
            }
        })
        .collect()
}

#[test]
fn shares_effects_and_interactions_recover_a_known_structure() {
    let mut p = params();
    p.design.settings = 300;
    let factors = p.factor_list().unwrap();
    let num = |v: &Option<Value>| match v {
        Some(Value::Number(x)) => *x,
        _ => panic!(),
    };
    let lvl = |v: &Option<Value>| match v {
        Some(Value::Level(k)) => *k,
        _ => panic!(),
    };
    // Finding 0: fast drones; 1: always; 2: never; 3: full effort XOR
    // over-the-top (pure interaction); 4: range target rule.
    let runs = synthetic(&p, |v| {
        vec![
            num(&v[1]) > 11.5,
            true,
            false,
            (lvl(&v[0]) == 0) != (lvl(&v[7]) == 0),
            lvl(&v[5]) == 2,
        ]
    });
    let counted: Vec<&SettingRun> = runs.iter().filter(|r| r.counted()).collect();
    let shares = analysis::shares(&runs, &p.findings, &p.analysis);
    for (k, s) in shares.iter().enumerate().take(5) {
        // The share is the plain count (brute force) ...
        let brute = counted.iter().filter(|r| r.verdicts[k].1).count();
        assert_eq!(s.holds, brute);
        assert_eq!(s.counted, counted.len());
        let iv = s.interval.unwrap();
        assert!(iv.lo <= s.fraction() && s.fraction() <= iv.hi);
        // ... and its interval is about the normal one, +-1.96 sqrt(p(1-p)/n).
        let f = s.fraction();
        let half = 1.96 * (f * (1.0 - f) / s.counted as f64).sqrt();
        assert!(
            (iv.half_width() - half).abs() <= 0.2 * half + 1e-9,
            "{k}: {iv:?} vs {half}"
        );
    }
    assert_eq!(shares[5].finding, JOINT);
    assert_eq!(shares[5].holds, 0);
    let effects = analysis::effects(&runs, &factors, &p.findings, &p.analysis);
    assert_eq!(
        analysis::decisive(&effects, &p.findings[0])[0],
        "top_speed_m_s"
    );
    assert_eq!(
        analysis::decisive(&effects, &p.findings[4])[0],
        "target_rule"
    );
    let main = |k: usize, name: &str| {
        effects
            .iter()
            .find(|e| e.finding == p.findings[k] && e.factor == name && e.factor2.is_none())
            .unwrap()
            .strength
    };
    // target_rule decides finding 4 alone: share 1 in one level, 0 in the others.
    assert_eq!(main(4, "target_rule"), 1.0);
    assert_eq!(main(1, "top_speed_m_s"), 0.0);
    // The XOR finding: weak main effects, the pair is the strongest interaction.
    assert!(main(3, "full_effort") < 0.2 && main(3, "tilt_limits_deg") < 0.2);
    let top = effects
        .iter()
        .find(|e| e.finding == p.findings[3] && e.factor2.is_some() && e.rank == 1)
        .unwrap();
    assert_eq!(
        (top.factor.as_str(), top.factor2.as_deref()),
        ("full_effort", Some("tilt_limits_deg"))
    );
    assert!(top.strength > 0.4, "{top:?}");
    assert_eq!(
        effects
            .iter()
            .filter(|e| e.finding == p.findings[3] && e.factor2.is_some())
            .count(),
        p.analysis.top_interactions
    );
}

#[test]
fn the_nearest_all_five_setting_is_the_closest_by_brute_force() {
    let mut p = params();
    p.design.settings = 50;
    let factors = p.factor_list().unwrap();
    let runs = synthetic(&p, |v| {
        let fast = matches!(v[1], Some(Value::Number(x)) if x > 14.0);
        vec![fast; 5]
    });
    let near = analysis::nearest_all_hold(&runs, &factors, 3);
    assert!(!near.is_empty() && near.len() <= 3);
    let default = &runs[0].setting.values;
    let best = runs
        .iter()
        .filter(|r| r.counted() && r.all_hold())
        .map(|r| analysis::distance_to_default(&factors, default, &r.setting.values))
        .fold(f64::INFINITY, f64::min);
    assert_eq!(near[0].1, best);
    assert!(near.windows(2).all(|w| w[0].1 <= w[1].1));
}

#[test]
fn the_stage_claims_follow_the_declared_criterion() {
    let mut p = params();
    p.design.settings = 100;
    let runs = synthetic(&p, |v| {
        let x = match v[1] {
            Some(Value::Number(x)) => x,
            _ => 12.0,
        };
        // Finding 0 in ~8 % of the span (a sliver), the others in about half.
        vec![x > 17.0, x > 11.5, x > 11.5, x > 11.5, x > 11.5]
    });
    let factors = p.factor_list().unwrap();
    let r = compute::analysed(&p, runs, factors);
    let c = AttackSimModelSpace::claims(&p, &r);
    let verdict = |id: &str| match &c[id] {
        Reproduced::HoldsAt { holds, value, .. } => (*holds, *value),
        other => panic!("{other:?}"),
    };
    assert_eq!(c.len(), 7);
    let (sliver, share) = verdict("direct-cylinder-flat-share");
    assert!(!sliver && share < 0.15, "{share}");
    let (ok, share) = verdict("direct-plane-hurt-share");
    assert!(ok && (share - 0.5).abs() < 0.15, "{share}");
    let (somewhere, n) = verdict("fig9-somewhere");
    assert!(somewhere && n >= 1.0);
    let (joint, share) = verdict("fig9-joint-share");
    assert_eq!(
        joint,
        share >= 0.0 && r.shares[5].interval.unwrap().lo >= p.analysis.min_share
    );
}
