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

criterion_group!(benches, bench_solvers);
criterion_main!(benches);
