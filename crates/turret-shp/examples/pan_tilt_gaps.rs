//! How far the pan-tilt search lands from the best known paths of
//! `tests/fixtures/best_known.csv`, over several seeds: the measurement
//! behind issue 27's goal (0.1 % at every sweep size). `cargo run -p
//! turret-shp --example pan_tilt_gaps -- 147 248 618` (no sizes: every
//! pan-tilt size of the fixture). Environment: `QUICK=1` the quick
//! profile's budget (max(200, n) kicks) instead of the full one's
//! (max(500, 4 n)); `MUL` scales it; `KICK_WINDOW`, or `WINDOW_PER_SQRT_N`
//! for a window of that many sqrt(n); `RESTART_KICKS`: as many independent
//! searches (seeds s, s + 1000, ...) as the budget fits into this many kicks,
//! the shortest kept; `SEEDS` (default "1 2 3 4"); `DUMP=1` prints each
//! path to stderr. Prints each size's excess per seed, then how many runs
//! are above 0.1 % and the worst.

use std::time::Instant;
use turret_shp::heuristic::{HeuristicOptions, heuristic_shp};
use turret_shp::points::fibonacci_sphere;
use turret_shp::{Instance, Metric};

/// The fixture's pan-tilt rows as (n, best known length).
fn best_known() -> Vec<(usize, f64)> {
    include_str!("../tests/fixtures/best_known.csv")
        .lines()
        .filter(|l| l.starts_with("pan-tilt,"))
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[1].parse().expect("n"), f[2].parse().expect("length"))
        })
        .collect()
}

fn env<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .map(|v| v.parse().unwrap_or_else(|_| panic!("{name}: not a number")))
        .unwrap_or(default)
}

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("size"))
        .collect();
    let quick = std::env::var("QUICK").is_ok();
    let mul: f64 = env("MUL", 1.0);
    let window: usize = env("KICK_WINDOW", HeuristicOptions::default().kick_window);
    let window_per_sqrt_n: f64 = env("WINDOW_PER_SQRT_N", 0.0);
    let restart_kicks: usize = env("RESTART_KICKS", 0);
    let seeds: Vec<u64> = std::env::var("SEEDS")
        .unwrap_or_else(|_| "1 2 3 4".into())
        .split_whitespace()
        .map(|s| s.parse().expect("seed"))
        .collect();
    let (mut above, mut runs, mut worst) = (0, 0, 0.0f64);
    let t = Instant::now();
    for (n, best) in best_known() {
        if !sizes.is_empty() && !sizes.contains(&n) {
            continue;
        }
        let inst = Instance::new(fibonacci_sphere(n), Metric::PanTilt);
        let kicks = if quick { n.max(200) } else { (4 * n).max(500) };
        let kicks = (kicks as f64 * mul).round() as usize;
        let mut line = format!("n={n} kicks={kicks}:");
        let kick_window = if window_per_sqrt_n > 0.0 {
            ((window_per_sqrt_n * (n as f64).sqrt()).round() as usize).max(3)
        } else {
            window
        };
        let restarts = (restart_kicks / kicks).max(1) as u64;
        for &seed in &seeds {
            let length = (0..restarts)
                .map(|k| {
                    let opts = HeuristicOptions {
                        kicks,
                        kick_window,
                        seed: seed + 1000 * k,
                        ..Default::default()
                    };
                    let h = heuristic_shp(&inst, 0, &opts);
                    if std::env::var("DUMP").is_ok() {
                        let o: Vec<String> = h.order.iter().map(|v| v.to_string()).collect();
                        eprintln!("ORDER {n} {seed} {}", o.join(" "));
                    }
                    h.length
                })
                .fold(f64::INFINITY, f64::min);
            let excess = 100.0 * (length / best - 1.0);
            above += usize::from(excess > 0.1);
            runs += 1;
            worst = worst.max(excess);
            line += &format!(" {excess:.3}");
        }
        println!("{line}");
    }
    println!(
        "above 0.1 %: {above} of {runs} runs; worst {worst:.3} %; {:.1} s wall",
        t.elapsed().as_secs_f64()
    );
}
