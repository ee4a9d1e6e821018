//! Speed record of the SHP solvers on Fibonacci point sets (issue 6 target:
//! n = 1000 within 1% of its lower bound in under 2 s on one core).
//! `CARGO_TARGET_DIR=/work/target-math cargo bench -p turret-shp`
//!
//! Recorded 2026-12-13 on the shared 2-core build machine (under load from
//! other builds, so upper estimates), bench profile, one thread:
//! NN 1.9 ms (n = 1000) / 70 ms (n = 5000); heuristic with 10 kicks per point
//! 69 ms (n = 1000, certified gap 0.087 %) / 1.27 s (n = 5000, gap 0.131 %);
//! Held-Karp bound 136 ms (n = 1000).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;
use turret_shp::bound::{BoundOptions, held_karp_bound};
use turret_shp::heuristic::{HeuristicOptions, heuristic_shp};
use turret_shp::nn::nearest_neighbour;
use turret_shp::points::fibonacci_sphere;
use turret_shp::{Instance, Metric};

fn bench_solvers(c: &mut Criterion) {
    let mut group = c.benchmark_group("shp");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    for n in [1000usize, 5000] {
        let inst = Instance::new(fibonacci_sphere(n), Metric::Geodesic);
        // Ten double-bridge kicks per point (the stage's full profile uses 20).
        let opts = HeuristicOptions {
            kicks: 10 * n,
            ..Default::default()
        };
        group.bench_function(format!("nn/fibonacci/{n}"), |b| {
            b.iter(|| nearest_neighbour(black_box(&inst), 0))
        });
        group.bench_function(format!("heuristic/fibonacci/{n}"), |b| {
            b.iter(|| heuristic_shp(black_box(&inst), 0, &opts))
        });
        let shp = heuristic_shp(&inst, 0, &opts);
        let lb = held_karp_bound(&inst, 0, shp.length, &BoundOptions::default());
        eprintln!(
            "fibonacci n={n}: heuristic {:.5}, bound {:.5}, certified gap {:.3}%",
            shp.length,
            lb.value,
            100.0 * (shp.length - lb.value) / lb.value
        );
        if n <= 1000 {
            group.bench_function(format!("bound/fibonacci/{n}"), |b| {
                b.iter(|| {
                    held_karp_bound(black_box(&inst), 0, shp.length, &BoundOptions::default())
                })
            });
        }
    }
    group.finish();
}

/// The searches sphere-shp runs, with the full profile's knobs
/// (pipelines/sphere-shp.toml): the geodesic Fibonacci search with Or-opt
/// and 3 kicks per point, and the pan-tilt sweep's two half-budget searches
/// with 4 kicks per point. The Held-Karp bound the stage runs after each is
/// `bound/fibonacci/1000` above.
fn bench_stage_searches(c: &mut Criterion) {
    let mut group = c.benchmark_group("stage");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8));
    let n = 1000;
    let stage = |metric, kicks, or_opt| {
        (
            Instance::new(fibonacci_sphere(n), metric),
            HeuristicOptions {
                kicks,
                or_opt,
                seed: 1,
                ..Default::default()
            },
        )
    };
    for (name, (inst, opts)) in [
        ("geodesic-or-opt", stage(Metric::Geodesic, 3 * n, true)),
        ("geodesic-plain", stage(Metric::Geodesic, 4 * n, false)),
        ("pan-tilt", stage(Metric::PanTilt, 4 * n, false)),
    ] {
        group.bench_function(format!("heuristic/{name}/{n}"), |b| {
            b.iter(|| heuristic_shp(black_box(&inst), 0, &opts))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_solvers, bench_stage_searches);
criterion_main!(benches);
