use rand::SeedableRng;
use std::time::Instant;
use turret_shp::lloyd::{LloydOptions, lloyd_relax};
use turret_shp::points::uniform_sphere;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let n: usize = a[1].parse().unwrap();
    let iters: usize = a[2].parse().unwrap();
    let tol: f64 = a[3].parse().unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(n as u64);
    let start = uniform_sphere(n, &mut rng);
    if a.len() > 4 {
        let t = Instant::now();
        let mut pts = start.clone();
        let mut e = 0.0;
        for _ in 0..iters {
            let cells = turret_shp::voronoi::spherical_voronoi(&pts).unwrap();
            e = turret_shp::lloyd::lloyd_energy(&cells);
            pts = cells.iter().map(|c| c.moment().normalize()).collect();
        }
        println!("old: energy {e:.12} sec {:.3}", t.elapsed().as_secs_f64());
    }
    let t = Instant::now();
    let r = lloyd_relax(
        start,
        LloydOptions {
            tolerance: tol,
            max_iterations: iters,
        },
    )
    .unwrap();
    println!(
        "n {n} iterations {} converged {} energy {:.12} sec {:.3}",
        r.max_move.len(),
        r.converged,
        r.energy.last().unwrap(),
        t.elapsed().as_secs_f64()
    );
}
