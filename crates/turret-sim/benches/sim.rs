//! Drone-steps per second of the engagement loop (the sweep's unit of work).
//!
//! * `engagement/*`: `Engagement::step` from the start of a 24-drone
//!   engagement, poses included (the group the speed work was measured by).
//! * `search/*`: whole engagements as the max-start-distance search runs them
//!   (`simulate`, no frames, so no pose bookkeeping), near the default max
//!   distances, with kills, retargeting and the drones' final approach.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use turret_sim::{Engagement, Formation, Setup, SimConfig, Strategy, simulate};

/// Steps a fixed number of times from the start of a 24-drone engagement far
/// enough out that nothing ends early.
fn engagement_steps(c: &mut Criterion) {
    let cfg = SimConfig::default();
    let steps = 200u64;
    let mut group = c.benchmark_group("engagement");
    for strategy in Strategy::ALL {
        let setup = Setup {
            formation: Formation::Cylinder,
            strategy,
            xi: 0.5,
            distance: 200.0,
        };
        group.throughput(Throughput::Elements(steps * cfg.formation.n as u64));
        group.bench_function(format!("cylinder-{}-drone-steps", strategy.name()), |b| {
            b.iter(|| {
                let mut e = Engagement::new(&cfg, setup);
                for _ in 0..steps {
                    e.step();
                }
                e.time
            })
        });
    }
    group.finish();
}

/// Whole engagements of the search, each counted by its own drone-steps.
fn search_engagements(c: &mut Criterion) {
    let cfg = SimConfig::default();
    let mut group = c.benchmark_group("search");
    for (formation, strategy, distance) in [
        (Formation::Cylinder, Strategy::Direct, 45.0),
        (Formation::Cylinder, Strategy::Indirect, 68.0),
        (Formation::Plane, Strategy::Indirect, 18.0),
    ] {
        let setup = Setup {
            formation,
            strategy,
            xi: 0.5,
            distance,
        };
        group.throughput(Throughput::Elements(simulate(&cfg, setup).drone_steps));
        let name = format!("{}-{}-drone-steps", formation.name(), strategy.name());
        group.bench_function(name, |b| b.iter(|| simulate(&cfg, setup).time));
    }
    group.finish();
}

criterion_group!(benches, engagement_steps, search_engagements);
criterion_main!(benches);
