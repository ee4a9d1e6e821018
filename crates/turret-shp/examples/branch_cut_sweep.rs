//! Proves the SHP optimal on Fibonacci point sets by branch and cut and
//! prints what it took: `cargo run -p turret-shp --example branch_cut_sweep
//! -- 52 100 218` (the heuristic with the stage's kick count is the
//! incumbent, the Held-Karp ascent gives the penalties; `NODES=...` sets the
//! node limit, `PAN_TILT=1` the metric). A quick look; the stage's timings
//! table is the record.

use std::time::Instant;
use turret_shp::bound::{BoundOptions, held_karp_bound};
use turret_shp::branch_cut::{BranchCutOptions, branch_and_cut};
use turret_shp::heuristic::{HeuristicOptions, heuristic_shp};
use turret_shp::points::fibonacci_sphere;
use turret_shp::{Instance, Metric};

fn main() {
    let ns: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("integer"))
        .collect();
    let env = |k: &str| {
        std::env::var(k)
            .ok()
            .map(|v| v.parse::<usize>().expect("integer"))
    };
    let metric = if env("PAN_TILT").is_some() {
        Metric::PanTilt
    } else {
        Metric::Geodesic
    };
    let opts = BranchCutOptions {
        node_limit: env("NODES").unwrap_or(BranchCutOptions::default().node_limit),
        ..Default::default()
    };
    for n in ns {
        let inst = Instance::new(fibonacci_sphere(n), metric);
        let h = heuristic_shp(
            &inst,
            0,
            &HeuristicOptions {
                kicks: 500.max(20 * n),
                ..Default::default()
            },
        );
        let t = Instant::now();
        let lb = held_karp_bound(&inst, 0, h.length, &BoundOptions::default());
        let t_lb = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let bc = branch_and_cut(&inst, 0, &h, &lb, &opts).expect("LP");
        let t_bc = t.elapsed().as_secs_f64();
        println!(
            "n={n} heur={:.6} opt={:.6} hk={:.6} lb={:.6} proven={} nodes={} cuts={} columns={} root={:.6} excess={:.4}% bound_gap={:.4}% t_lb={t_lb:.3}s t_bc={t_bc:.3}s",
            h.length,
            bc.path.length,
            lb.value,
            bc.lower_bound,
            bc.proven,
            bc.nodes,
            bc.cuts,
            bc.columns,
            bc.root_bound,
            100.0 * (h.length / bc.path.length - 1.0),
            100.0 * (bc.path.length / lb.value - 1.0),
        );
    }
}
