//! Lloyd's relaxation on the sphere (Lloyd 1982; the constrained centroidal
//! Voronoi tessellation of Du, Gunzburger and Ju 2003): move every generator
//! to the projection of its exact Voronoi cell's centroid, repeat.
//!
//! The energy `E = sum_i int_{V_i} |x - z_i|^2 dA` cannot increase: for fixed
//! cells the best unit generator maximises `z.M_i` and is `M_i / |M_i|`; for
//! fixed generators the Voronoi partition is the best one. It is recorded per
//! iteration so that this monotonicity is visible (and tested).

use crate::hull::HullError;
use crate::metric::geodesic;
use crate::voronoi::{Cell, spherical_voronoi};
use nalgebra::Vector3;

/// When to stop relaxing.
#[derive(Debug, Clone, Copy)]
pub struct LloydOptions {
    /// Stop once the largest generator move (radians) falls below this.
    pub tolerance: f64,
    /// Hard cap on iterations.
    pub max_iterations: usize,
}

/// Relaxed points and the convergence history.
#[derive(Debug, Clone)]
pub struct LloydResult {
    pub points: Vec<Vector3<f64>>,
    /// `energy[k]` is the energy of the configuration before step k (the last
    /// entry is the final configuration's).
    pub energy: Vec<f64>,
    /// `max_move[k]`: largest geodesic move of step k.
    pub max_move: Vec<f64>,
    pub converged: bool,
}

/// Total Lloyd energy of a configuration's cells.
pub fn lloyd_energy(cells: &[Cell]) -> f64 {
    cells.iter().map(Cell::energy).sum()
}

/// One Lloyd step: cells of `pts`, their energy, and the new generators.
fn lloyd_step(pts: &[Vector3<f64>]) -> Result<(f64, Vec<Vector3<f64>>), HullError> {
    let cells = spherical_voronoi(pts)?;
    let next = cells.iter().map(|c| c.moment().normalize()).collect();
    Ok((lloyd_energy(&cells), next))
}

/// Relaxes `start` until the largest move is below `opts.tolerance`.
pub fn lloyd_relax(start: Vec<Vector3<f64>>, opts: LloydOptions) -> Result<LloydResult, HullError> {
    let mut pts = start;
    let mut energy = vec![];
    let mut max_move = vec![];
    let mut converged = false;
    for _ in 0..opts.max_iterations {
        let (e, next) = lloyd_step(&pts)?;
        let step = pts
            .iter()
            .zip(&next)
            .map(|(a, b)| geodesic(a, b))
            .fold(0.0, f64::max);
        energy.push(e);
        max_move.push(step);
        pts = next;
        if step < opts.tolerance {
            converged = true;
            break;
        }
    }
    energy.push(lloyd_energy(&spherical_voronoi(&pts)?));
    Ok(LloydResult {
        points: pts,
        energy,
        max_move,
        converged,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::points::uniform_sphere;
    use rand::SeedableRng;

    #[test]
    fn lloyd_energy_is_non_increasing_and_converges() {
        for seed in 0..3 {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let start = uniform_sphere(150, &mut rng);
            let opts = LloydOptions {
                tolerance: 1e-4,
                max_iterations: 2000,
            };
            let r = lloyd_relax(start, opts).unwrap();
            assert!(r.converged, "seed {seed}: {} iterations", r.max_move.len());
            for w in r.energy.windows(2) {
                assert!(
                    w[1] <= w[0] + 1e-12 * w[0].abs().max(1.0),
                    "energy rose: {} -> {}",
                    w[0],
                    w[1]
                );
            }
            assert!(r.energy.last().unwrap() < &r.energy[0]);
        }
    }

    #[test]
    fn relaxed_cells_are_more_uniform_than_random() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let start = uniform_sphere(100, &mut rng);
        let spread = |p: &[Vector3<f64>]| {
            let a: Vec<f64> = spherical_voronoi(p)
                .unwrap()
                .iter()
                .map(Cell::area)
                .collect();
            let m = a.iter().sum::<f64>() / a.len() as f64;
            (a.iter().map(|x| (x - m).powi(2)).sum::<f64>() / a.len() as f64).sqrt() / m
        };
        let before = spread(&start);
        let r = lloyd_relax(
            start,
            LloydOptions {
                tolerance: 1e-5,
                max_iterations: 500,
            },
        )
        .unwrap();
        let after = spread(&r.points);
        assert!(after < 0.2 * before, "cell-area CV {before} -> {after}");
    }
}
