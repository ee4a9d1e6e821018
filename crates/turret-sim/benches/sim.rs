//! Drone-steps per second of the engagement loop (the sweep's unit of work).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use turret_sim::{Engagement, Formation, Setup, SimConfig, Strategy};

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

criterion_group!(benches, engagement_steps);
criterion_main!(benches);
