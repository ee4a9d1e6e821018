//! Lloyd's relaxation on the sphere (Lloyd 1982; the constrained centroidal
//! Voronoi tessellation of Du, Gunzburger and Ju 2003): move every generator
//! to the projection of its exact Voronoi cell's centroid, repeat.
//!
//! The energy `E = sum_i int_{V_i} |x - z_i|^2 dA` cannot increase: for fixed
//! cells the best unit generator maximises `z.M_i` and is `M_i / |M_i|`; for
//! fixed generators the Voronoi partition is the best one. It is recorded per
//! iteration so that this monotonicity is visible (and tested).

use crate::flip;
use crate::hull::{Hull, HullError, sphere_hull};
use crate::metric::geodesic;
use crate::voronoi::{Cell, cell_moments};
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

/// The energy from the cell moments alone: the cells tile the sphere, so
/// `sum_i 2 A_i = 8 pi` and `E = 8 pi - 2 sum_i z_i . M_i`.
fn energy_from_moments(pts: &[Vector3<f64>], moments: &[Vector3<f64>]) -> f64 {
    8.0 * std::f64::consts::PI - 2.0 * pts.iter().zip(moments).map(|(z, m)| z.dot(m)).sum::<f64>()
}

/// One Lloyd step on the Delaunay triangulation `hull` of `pts`: the energy
/// and the new generators (the cells' centroids projected on the sphere).
fn lloyd_step(pts: &[Vector3<f64>], hull: &Hull) -> (f64, Vec<Vector3<f64>>) {
    let moments = cell_moments(pts, hull);
    let e = energy_from_moments(pts, &moments);
    (e, moments.iter().map(|m| m.normalize()).collect())
}

/// The Delaunay triangulation of `pts`, repaired from the previous one by
/// edge flips when it can be, else built afresh.
fn triangulate(pts: &[Vector3<f64>], previous: Option<Hull>) -> Result<Hull, HullError> {
    match previous.and_then(|h| flip::repair(pts, h)) {
        Some(h) => Ok(h),
        None => sphere_hull(pts),
    }
}

/// Relaxes `start` until the largest move is below `opts.tolerance`.
pub fn lloyd_relax(start: Vec<Vector3<f64>>, opts: LloydOptions) -> Result<LloydResult, HullError> {
    let mut pts = start;
    let mut energy = vec![];
    let mut max_move = vec![];
    let mut converged = false;
    let mut hull = triangulate(&pts, None)?;
    for _ in 0..opts.max_iterations {
        let (e, next) = lloyd_step(&pts, &hull);
        let step = pts
            .iter()
            .zip(&next)
            .map(|(a, b)| geodesic(a, b))
            .fold(0.0, f64::max);
        energy.push(e);
        max_move.push(step);
        pts = next;
        hull = triangulate(&pts, Some(hull))?;
        if step < opts.tolerance {
            converged = true;
            break;
        }
    }
    energy.push(lloyd_step(&pts, &hull).0);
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
    use crate::voronoi::spherical_voronoi;
    use rand::SeedableRng;

    #[test]
    fn flipped_triangulations_relax_like_fresh_hulls() {
        // Independent path: every step from a fresh hull and the cells'
        // own area and moment formulas.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        let start = uniform_sphere(300, &mut rng);
        let opts = LloydOptions {
            tolerance: 0.0,
            max_iterations: 40,
        };
        let fast = lloyd_relax(start.clone(), opts).unwrap();
        let mut pts = start;
        for k in 0..40 {
            let cells = spherical_voronoi(&pts).unwrap();
            let e = lloyd_energy(&cells);
            assert!(
                (e - fast.energy[k]).abs() < 1e-11,
                "iteration {k}: {e} vs {}",
                fast.energy[k]
            );
            pts = cells.iter().map(|c| c.moment().normalize()).collect();
        }
        let worst = pts
            .iter()
            .zip(&fast.points)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max);
        assert!(worst < 1e-10, "points differ by {worst}");
    }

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
