//! Reference tours for the Fibonacci sets: a long multi-start of the
//! heuristic (many seeds, many more kicks than the stage spends), best
//! length per size. The independent side of the check is in
//! `paper/sphere-shp.md` (LKH-3 runs on the same instances).
//!
//! `cargo run -p turret-shp --example best_known -- pan-tilt 52,100 200 8 [LK_DEPTH [NEIGHBOURS [WINDOW [QUADRANT]]]]`
//! prints, per n: the best length over the seeds, the seed that found it,
//! the mean and the worst of the runs (the other knobs as the defaults of
//! `HeuristicOptions` unless given).

use turret_shp::heuristic::{HeuristicOptions, heuristic_shp};
use turret_shp::points::fibonacci_sphere;
use turret_shp::{Instance, Metric};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 5 {
        eprintln!("usage: best_known geodesic|pan-tilt N1,N2,... KICKS_PER_POINT SEEDS");
        std::process::exit(2);
    }
    let metric = match args[1].as_str() {
        "geodesic" => Metric::Geodesic,
        "pan-tilt" => Metric::PanTilt,
        other => {
            eprintln!("metric must be geodesic or pan-tilt, got {other}");
            std::process::exit(2);
        }
    };
    let parse = |s: &str, what: &str| -> usize {
        s.parse().unwrap_or_else(|_| {
            eprintln!("{what}: not a count: {s}");
            std::process::exit(2)
        })
    };
    let sizes: Vec<usize> = args[2].split(',').map(|x| parse(x, "sizes")).collect();
    let per_point = parse(&args[3], "kicks per point");
    let seeds = parse(&args[4], "seeds") as u64;
    let defaults = HeuristicOptions::default();
    let knob =
        |i: usize, what: &str, default: usize| args.get(i).map_or(default, |s| parse(s, what));
    let lk_depth = knob(5, "LK depth", defaults.lk_depth);
    let neighbours = knob(6, "neighbours", defaults.neighbours);
    let kick_window = knob(7, "kick window", defaults.kick_window);
    let quadrant_neighbours = knob(8, "quadrant neighbours", defaults.quadrant_neighbours);
    println!("n,best_length,best_seed,mean_length,worst_length,runs,kicks,lengths");
    for n in sizes {
        let inst = Instance::new(fibonacci_sphere(n), metric);
        let kicks = (per_point * n).max(500);
        let mut tours: Vec<Vec<usize>> = vec![];
        let lengths: Vec<f64> = (0..seeds)
            .map(|seed| {
                let opts = HeuristicOptions {
                    kicks,
                    seed: 1000 + seed,
                    lk_depth,
                    neighbours,
                    kick_window,
                    quadrant_neighbours,
                    or_opt: std::env::var("OR_OPT").is_ok(),
                };
                let p = heuristic_shp(&inst, 0, &opts);
                assert!(p.is_hamiltonian_from(0, n));
                tours.push(p.order);
                p.length
            })
            .collect();
        let (best_seed, best) = lengths
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .expect("at least one seed");
        let mean = lengths.iter().sum::<f64>() / lengths.len() as f64;
        let worst = lengths.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        // With TOURS_DIR set, the best and the worst tour of each size go there.
        if let Ok(dir) = std::env::var("TOURS_DIR") {
            let worst_seed = lengths
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .map_or(0, |w| w.0);
            for (tag, k) in [("best", best_seed), ("worst", worst_seed)] {
                let file = format!("{dir}/{}-{n}-{tag}.txt", args[1]);
                std::fs::write(&file, format!("{:?}", tours[k])).expect("TOURS_DIR is writable");
            }
        }
        let all: Vec<String> = lengths.iter().map(|l| format!("{l:.12}")).collect();
        println!(
            "{n},{best:.12},{},{mean:.12},{worst:.12},{seeds},{kicks},{}",
            1000 + best_seed as u64,
            all.join(";")
        );
    }
}
