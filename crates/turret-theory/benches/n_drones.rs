//! Speed of the n-drone turret solvers on 1,000,000 uniformly random bearings
//! (issue 3 asks for the exact optimum in well under a second).

use criterion::{Criterion, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;
use std::hint::black_box;
use turret_theory::n_drones::{
    TieRule, best_spacing_lp, greedy_path, optimal_length, optimal_plan_sorted, sorted_offsets,
};

fn bearings(n: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    (0..n).map(|_| rng.random_range(0.0..TAU)).collect()
}

fn bench_n_drones(c: &mut Criterion) {
    let angles = bearings(1_000_000);
    let mut group = c.benchmark_group("n_drones_1e6");
    group.sample_size(20);
    group.bench_function("optimal_length (normalise + sort + scan)", |b| {
        b.iter(|| optimal_length(black_box(&angles)))
    });
    let sorted = sorted_offsets(&angles);
    group.bench_function("optimal_plan_sorted (scan only)", |b| {
        b.iter(|| optimal_plan_sorted(black_box(&sorted)))
    });
    group.bench_function("greedy_path (keep-direction)", |b| {
        b.iter(|| greedy_path(black_box(&angles), TieRule::KeepDirection, 1e-12).length())
    });
    group.finish();
    c.bench_function("best_spacing_lp n=12", |b| {
        b.iter(|| best_spacing_lp(black_box(12), 1e-7).unwrap().value)
    });
}

criterion_group!(benches, bench_n_drones);
criterion_main!(benches);
