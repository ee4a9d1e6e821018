//! Cost of a stage-like sweep on one core (for sizing the pipeline profiles):
//! `cargo run -p turret-shp --example sweep_cost -- N_DENSE N_MAX N_LOG KICKS_PER_POINT MIN_KICKS LLOYD_TOL LLOYD_MAX`.

use rand::SeedableRng;
use std::time::Instant;
use turret_shp::bound::{BoundOptions, held_karp_bound};
use turret_shp::heuristic::{HeuristicOptions, heuristic_shp};
use turret_shp::lloyd::{LloydOptions, lloyd_relax};
use turret_shp::nn::nearest_neighbour;
use turret_shp::points::{fibonacci_sphere, uniform_sphere};
use turret_shp::{Instance, Metric};

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize, d: f64| a.get(i).map(|s| s.parse::<f64>().unwrap()).unwrap_or(d);
    let (dense, n_max, n_log) = (num(0, 20.0) as usize, num(1, 200.0), num(2, 10.0) as usize);
    let (kpp, min_k) = (num(3, 5.0) as usize, num(4, 200.0) as usize);
    let (tol, max_it) = (num(5, 1e-4), num(6, 1000.0) as usize);
    let mut ns: Vec<usize> = (2..=dense).collect();
    for k in 1..=n_log {
        ns.push(
            (dense as f64 * (n_max / dense as f64).powf(k as f64 / n_log as f64)).round() as usize,
        );
    }
    ns.dedup();
    let (mut t_lloyd, mut t_solve) = (0.0, 0.0);
    for &n in &ns {
        for lloyd in [false, true] {
            if lloyd && n < 4 {
                continue;
            }
            let t = Instant::now();
            let (pts, it) = if lloyd {
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(n as u64);
                let r = lloyd_relax(
                    uniform_sphere(n, &mut rng),
                    LloydOptions {
                        tolerance: tol,
                        max_iterations: max_it,
                    },
                )
                .unwrap();
                let it = r.max_move.len();
                (r.points, it)
            } else {
                (fibonacci_sphere(n), 0)
            };
            t_lloyd += t.elapsed().as_secs_f64();
            let t = Instant::now();
            let inst = Instance::new(pts, Metric::Geodesic);
            let nn = nearest_neighbour(&inst, 0);
            let h = heuristic_shp(
                &inst,
                0,
                &HeuristicOptions {
                    kicks: min_k.max(kpp * n),
                    ..Default::default()
                },
            );
            let lb = if n > 12 {
                held_karp_bound(&inst, 0, h.length, &BoundOptions::default()).value
            } else {
                h.length
            };
            t_solve += t.elapsed().as_secs_f64();
            if n >= 50 {
                println!(
                    "{} n={n} it={it} nn={:.3} shp={:.3} gap={:.3}% ex={:.2}%",
                    if lloyd { "lloyd" } else { "fib" },
                    nn.length,
                    h.length,
                    100.0 * (h.length - lb) / lb,
                    100.0 * (nn.length / h.length - 1.0)
                );
            }
        }
    }
    println!("lloyd {t_lloyd:.2}s solve {t_solve:.2}s");
}
