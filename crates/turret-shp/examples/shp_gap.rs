//! Prints NN, heuristic and lower-bound lengths, the certified gap and wall
//! times for Fibonacci point sets: `cargo run --release -p turret-shp
//! --example shp_gap -- 1000 5000`, `KICKS=...` overrides the kick count (a quick look; the benches are the
//! timing record).

use std::time::Instant;
use turret_shp::bound::{BoundOptions, held_karp_bound};
use turret_shp::heuristic::{HeuristicOptions, heuristic_shp};
use turret_shp::nn::nearest_neighbour;
use turret_shp::points::fibonacci_sphere;
use turret_shp::{Instance, Metric};

fn main() {
    let mut ns: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("integer"))
        .collect();
    if ns.is_empty() {
        ns.push(1000);
    }
    let kicks: Option<usize> = std::env::var("KICKS")
        .ok()
        .map(|k| k.parse().expect("KICKS integer"));
    for n in ns {
        let t = Instant::now();
        let inst = Instance::new(fibonacci_sphere(n), Metric::Geodesic);
        let t_inst = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let nn = nearest_neighbour(&inst, 0);
        let t_nn = t.elapsed().as_secs_f64();
        let opts = HeuristicOptions {
            kicks: kicks.unwrap_or(HeuristicOptions::default().kicks),
            ..Default::default()
        };
        let t = Instant::now();
        let h = heuristic_shp(&inst, 0, &opts);
        let t_h = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let lb = held_karp_bound(&inst, 0, h.length, &BoundOptions::default());
        let t_lb = t.elapsed().as_secs_f64();
        println!(
            "n={n} kicks={} nn={:.4} shp={:.4} lb={:.4} (mst {:.4}, {} it) gap={:.3}% nn_excess={:.2}% | t_inst={t_inst:.3}s t_nn={t_nn:.3}s t_heur={t_h:.3}s t_lb={t_lb:.3}s",
            opts.kicks,
            nn.length,
            h.length,
            lb.value,
            lb.mst,
            lb.iterations,
            100.0 * (h.length - lb.value) / lb.value,
            100.0 * (nn.length / h.length - 1.0),
        );
    }
}
