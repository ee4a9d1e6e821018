use std::time::Instant;
use turret_shp::heuristic::{HeuristicOptions, heuristic_shp};
use turret_shp::points::fibonacci_sphere;
use turret_shp::{Instance, Metric};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let metric = if a[1] == "geodesic" { Metric::Geodesic } else { Metric::PanTilt };
    let ns: Vec<usize> = a[2].split(',').map(|x| x.parse().unwrap()).collect();
    let kpp: usize = a[3].parse().unwrap();
    let seeds: u64 = a[4].parse().unwrap();
    let quad: usize = a[5].parse().unwrap();
    let three: bool = a[6] == "3";
    let nb: usize = a.get(7).map_or(10, |x| x.parse().unwrap());
    let window: usize = a.get(8).map_or(50, |x| x.parse().unwrap());
    for n in ns {
        let inst = Instance::new(fibonacci_sphere(n), metric);
        let mut tot = 0.0;
        let mut best = f64::INFINITY;
        let mut sum = 0.0;
        for seed in 0..seeds {
            let opts = HeuristicOptions { neighbours: nb, kicks: (kpp * n).max(500), seed, quadrant_neighbours: quad, three_opt: three, kick_window: window };
            let t = Instant::now();
            let p = heuristic_shp(&inst, 0, &opts);
            tot += t.elapsed().as_secs_f64();
            if p.length < best {
                if let Ok(f) = std::env::var("XDUMP") {
                    std::fs::write(format!("{f}.{n}"), format!("{:?}", p.order)).unwrap();
                }
            }
            best = best.min(p.length);
            sum += p.length;
            assert!(p.is_hamiltonian_from(0, n));
            assert!((p.length - inst.path_length(&p.order)).abs() < 1e-9);
        }
        println!("{n} mean {:.8} best {:.8} sec/run {:.3}", sum / seeds as f64, best, tot / seeds as f64);
    }
}
