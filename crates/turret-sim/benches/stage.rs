//! The simulator path the attack stages run: max-start-distance searches
//! without poses (`max_start_distance`, and `sweep` with the events dropped),
//! with the stages' own parameters.
//!
//! * `stage-search/*`: one search as `attack-sim` runs it, with the params of
//!   `pipelines/attack-sim.toml` (full profile), on two cells of its sweep.
//! * `stage-cell/*`: one cell of `attack-sim-model-space` (full profile): the
//!   whole sweep of one setting, every formation x strategy x xi. Setting 0
//!   is the attack-sim default (the same sweep `attack-sim` and the
//!   sensitivity stage's default run); setting 154 is the design's median
//!   setting by cost (n = 24, force balance, geodesic target rule, a slew
//!   acceleration limit, the barrel over the top).
//!
//! Throughput is counted in drone-steps (live drones summed over steps),
//! the unit of work the engagement loop is measured by elsewhere.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use turret_sim::config::{
    DroneConfig, EngagementConfig, FormationConfig, IndirectConfig, KillRule, RepulsionConfig,
    SearchConfig, TargetRule, TurretConfig,
};
use turret_sim::search::Job;
use turret_sim::{Case, Formation, SimConfig, Strategy, grid, max_start_distance, sweep};

/// `pipelines/attack-sim.toml`'s `[params]` (full profile), mapped as the
/// stage maps them (degrees to radians, the stage seed 1).
fn attack_sim_full() -> SimConfig {
    SimConfig {
        drone: DroneConfig {
            mass: 1.5,
            thrust_to_weight: 3.0,
            max_tilt: 65f64.to_radians(),
            max_tilt_rate: 360f64.to_radians(),
            max_yaw_rate: 180f64.to_radians(),
            top_speed: 12.0,
            drag_linear_share: 0.2,
            separation_radius: 2.0,
            separation_weight: 1.0,
        },
        turret: TurretConfig {
            pan_rate: 115f64.to_radians(),
            tilt_rate: 115f64.to_radians(),
            tilt_limits: None,
            slew_acceleration: None,
            initial_pan: 0.0,
            initial_tilt: 0.0,
            kill_rule: KillRule::Angular {
                tolerance: 1f64.to_radians(),
            },
            target_rule: TargetRule::PanTiltTime,
            retarget_every_step: false,
        },
        repulsion: RepulsionConfig {
            cone: 22.5f64.to_radians(),
            full_effort: true,
        },
        indirect: IndirectConfig {
            k1: 4.0,
            k2: 5.0,
            entry_fraction: 1.0,
            dive_height: 5.0,
            horizontal_unit_offset: false,
        },
        formation: FormationConfig {
            n: 24,
            rows: 4,
            height_ratio: 1.0,
            plane_half_angle: 45f64.to_radians(),
            jitter: 0.0,
            seed: 1,
        },
        engagement: EngagementConfig {
            dt: 0.01,
            hit_radius: 1.0,
            horizon_min: 30.0,
            horizon_transits: 3.0,
        },
        search: SearchConfig {
            d_start: 30.0,
            step_start: 16.0,
            step_min: 0.5,
            d_min: 5.0,
            d_max: 1000.0,
            max_trials: 40,
        },
    }
}

/// Setting 154 of the model-space design (full profile): the attack-sim
/// params with the factor values of that row of its `settings` table.
fn model_space_setting_154() -> SimConfig {
    let mut cfg = attack_sim_full();
    cfg.repulsion.full_effort = false;
    cfg.drone.top_speed = 9.23593465432181;
    cfg.drone.thrust_to_weight = 3.543533834971138;
    cfg.drone.max_tilt = 50.41532345429393f64.to_radians();
    cfg.turret.kill_rule = KillRule::Angular {
        tolerance: 0.45421529902889785f64.to_radians(),
    };
    cfg.turret.target_rule = TargetRule::Geodesic;
    cfg.turret.slew_acceleration = Some((600f64.to_radians(), 600f64.to_radians()));
    cfg.turret.tilt_limits = Some(((-90f64).to_radians(), 180f64.to_radians()));
    cfg.formation.n = 24;
    cfg.formation.rows = 4;
    cfg.formation.height_ratio = 1.2105123924456054;
    cfg.indirect.dive_height = 3.5148083939788477;
    cfg.repulsion.cone = 42.27481865871918f64.to_radians();
    cfg
}

/// The attack-sim sweep's xis (full profile).
fn xis() -> Vec<f64> {
    (0..=10).map(|k| f64::from(k) / 10.0).collect()
}

fn drone_steps(results: &[turret_sim::SearchResult]) -> u64 {
    results
        .iter()
        .flat_map(|r| &r.trials)
        .map(|t| t.drone_steps)
        .sum()
}

/// One max-distance search, as `attack-sim` runs each cell of its sweep.
fn stage_searches(c: &mut Criterion) {
    let cfg = attack_sim_full();
    let mut group = c.benchmark_group("stage-search");
    group.sample_size(10);
    for (formation, strategy) in [
        (Formation::Cylinder, Strategy::Direct),
        (Formation::Cylinder, Strategy::Indirect),
    ] {
        let case = Case {
            formation,
            strategy,
            xi: 0.5,
        };
        let work = drone_steps(&[max_start_distance(&cfg, case)]);
        group.throughput(Throughput::Elements(work));
        let name = format!("attack-sim-{}-{}-xi0.5", formation.name(), strategy.name());
        group.bench_function(name, |b| {
            b.iter(|| max_start_distance(&cfg, case).max_distance)
        });
    }
    group.finish();
}

/// One model-space cell: a setting's whole sweep, events dropped, as the
/// stage runs it (searches in parallel on the global rayon pool).
fn stage_cells(c: &mut Criterion) {
    let mut group = c.benchmark_group("stage-cell");
    group.sample_size(10);
    for (name, cfg) in [
        ("model-space-setting-0", attack_sim_full()),
        ("model-space-setting-154", model_space_setting_154()),
    ] {
        let jobs: Vec<Job> = grid(&Formation::ALL, &xis())
            .into_iter()
            .map(|case| (&cfg, case))
            .collect();
        let work = drone_steps(&sweep(&jobs, true, &|| ()));
        group.throughput(Throughput::Elements(work));
        group.bench_function(name, |b| b.iter(|| sweep(&jobs, false, &|| ()).len()));
    }
    group.finish();
}

criterion_group!(benches, stage_searches, stage_cells);
criterion_main!(benches);
