use turret_sim::{Case, Formation, SearchResult, Strategy};

use super::claims::evaluate;
use super::*;

fn params() -> Params {
    let root = std::env::var("TURRET_ROOT")
        .unwrap_or_else(|_| concat!(env!("CARGO_MANIFEST_DIR"), "/../..").to_string());
    let text = std::fs::read_to_string(format!("{root}/pipelines/attack-sim.toml")).unwrap();
    let doc: toml::Table = text.parse().unwrap();
    doc["params"].clone().try_into().unwrap()
}

/// A synthetic sweep where `d(formation, strategy, xi)` is given.
fn sweep(d: impl Fn(Formation, Strategy, f64) -> f64) -> Vec<SearchResult> {
    let xis: Vec<f64> = (0..=10).map(|k| k as f64 / 10.0).collect();
    let mut out = Vec::new();
    for f in Formation::ALL {
        for s in Strategy::ALL {
            for &xi in &xis {
                out.push(SearchResult {
                    case: Case {
                        formation: f,
                        strategy: s,
                        xi,
                    },
                    max_distance: d(f, s, xi),
                    trials: vec![],
                });
            }
        }
    }
    out
}

fn verdicts(r: &[SearchResult]) -> Vec<bool> {
    evaluate(&params(), r)
        .into_iter()
        .map(|(_, v)| matches!(v, Reproduced::Holds { holds: true, .. }))
        .collect()
}

#[test]
fn the_papers_picture_passes_every_claim() {
    // Direct: flat cylinder, plane and half-cylinder falling with xi;
    // indirect: above direct, cylinder rising with xi.
    let r = sweep(|f, s, xi| match (s, f) {
        (Strategy::Direct, Formation::Cylinder) => 40.0 + if xi > 0.0 { 2.0 } else { 0.0 },
        (Strategy::Direct, _) => 30.0 - 15.0 * xi,
        (Strategy::Indirect, Formation::Cylinder) => 60.0 + 30.0 * xi,
        (Strategy::Indirect, _) => 50.0 - 10.0 * xi,
    });
    assert_eq!(verdicts(&r), vec![true; 5]);
}

#[test]
fn a_flat_world_fails_the_sensitive_claims() {
    let r = sweep(|_, _, _| 40.0);
    assert_eq!(verdicts(&r), vec![true, false, false, false, false]);
}

#[test]
fn the_shipped_params_validate() {
    assert!(params().validate().is_ok());
    let mut p = params();
    p.record_xi = 0.55;
    assert_eq!(p.validate().unwrap_err().field, "record_xi");
    let mut p = params();
    p.formations.push("sphere".into());
    assert_eq!(p.validate().unwrap_err().field, "formations");
}

#[test]
fn slew_acceleration_and_over_the_top_are_validated_and_mapped() {
    // The defaults keep the paper's turret: rate limits only, elevation in [-90, 90].
    let cfg = params().sim_config(1);
    assert_eq!(cfg.turret.slew_acceleration, None);
    assert_eq!(cfg.turret.tilt_limits, None);
    let mut p = params();
    p.slew_acceleration_deg_s2 = vec![600.0, 300.0];
    p.tilt_limits_deg = vec![-90.0, 180.0];
    assert!(p.validate().is_ok());
    let cfg = p.sim_config(1);
    let (pan, tilt) = cfg.turret.slew_acceleration.unwrap();
    assert!(
        (pan - 600f64.to_radians()).abs() < 1e-12 && (tilt - 300f64.to_radians()).abs() < 1e-12
    );
    assert_eq!(
        cfg.turret.tilt_limits,
        Some((-std::f64::consts::FRAC_PI_2, std::f64::consts::PI))
    );
    for bad in [
        vec![600.0],
        vec![600.0, f64::NAN],
        vec![0.0, 100.0],
        vec![1.0, 2.0, 3.0],
    ] {
        let mut p = params();
        p.slew_acceleration_deg_s2 = bad.clone();
        assert_eq!(
            p.validate().unwrap_err().field,
            "slew_acceleration_deg_s2",
            "{bad:?}"
        );
    }
    let mut p = params();
    p.tilt_limits_deg = vec![-90.0, 181.0];
    assert_eq!(p.validate().unwrap_err().field, "tilt_limits_deg");
}
