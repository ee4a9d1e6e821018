//! The turret's state space is its sphere of directions: the check of "a
//! sphere has the largest state space, so it is an upper limit on the path
//! length" (paper Sec. III-A).
//!
//! Two parts, because the statement has two halves:
//!
//! * *Distance does not enter.* A drone anywhere on the ray through a unit
//!   vector asks the turret for the same aim, so drones off the sphere (at
//!   other distances) give exactly the path of their directions.
//!   [`turn_between`] computes the turret's turn between two *positions*
//!   (any lengths) from `atan2(|p x q|, p . q)` and from pan/tilt angles via
//!   `atan2`, without normalising, so it is an independent implementation of
//!   both metrics; [`path_length_through`] sums it along a visiting order.
//! * *Less of the sphere, shorter paths.* Drones confined to part of the
//!   sphere of directions (a cap, as when they all approach from above a
//!   given elevation) are closer together than drones spread over all of it.
//!   [`fibonacci_cap`] spreads `n` points evenly over the cap `z >= z_min`
//!   (solid-angle fraction `(1 - z_min) / 2`) with the golden-angle
//!   construction of [`crate::points::fibonacci_sphere`] (which is the cap
//!   `z_min = -1`); evenly spread points
//!   are `sqrt(area / n)` apart, so a path through them should shrink like the
//!   square root of the fraction.

use crate::metric::{Metric, angle_between};
use nalgebra::Vector3;

pub use crate::points::fibonacci_cap;

/// The turret's turn between aims at positions `p` and `q` (turret at the
/// origin, neither at it) under `metric`, from the positions themselves.
pub fn turn_between(metric: Metric, p: &Vector3<f64>, q: &Vector3<f64>) -> f64 {
    match metric {
        Metric::Geodesic => p.cross(q).norm().atan2(p.dot(q)),
        Metric::PanTilt => {
            let pan = |u: &Vector3<f64>| u.y.atan2(u.x);
            let tilt = |u: &Vector3<f64>| u.z.atan2(u.x.hypot(u.y));
            angle_between(pan(p), pan(q)).max((tilt(p) - tilt(q)).abs())
        }
    }
}

/// Length of the turret path visiting `positions` in `order`.
pub fn path_length_through(metric: Metric, positions: &[Vector3<f64>], order: &[usize]) -> f64 {
    order
        .windows(2)
        .map(|w| turn_between(metric, &positions[w[0]], &positions[w[1]]))
        .sum()
}

/// Each point moved along its own ray to distance `radii[i]`.
pub fn radially_moved(points: &[Vector3<f64>], radii: &[f64]) -> Vec<Vector3<f64>> {
    points
        .iter()
        .zip(radii)
        .map(|(p, &r)| p.normalize() * r)
        .collect()
}

/// Solid-angle fraction of the cap `z >= z_min`.
pub fn cap_fraction(z_min: f64) -> f64 {
    (1.0 - z_min) / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heuristic::{HeuristicOptions, heuristic_shp};
    use crate::metric::Instance;
    use crate::nn::nearest_neighbour;
    use crate::points::fibonacci_sphere;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn turn_between_agrees_with_the_metrics_on_unit_vectors() {
        let pts = fibonacci_sphere(60);
        for metric in [Metric::Geodesic, Metric::PanTilt] {
            for i in 0..pts.len() {
                for j in 0..pts.len() {
                    let a = metric.distance(&pts[i], &pts[j]);
                    let b = turn_between(metric, &pts[i], &pts[j]);
                    // acos loses precision near 0 (the metric's own note).
                    assert!((a - b).abs() < 1e-7, "{metric:?} {i} {j}: {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn drones_off_the_sphere_give_the_same_path() {
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let pts = fibonacci_sphere(150);
        let radii: Vec<f64> = (0..pts.len())
            .map(|_| rng.random_range(0.2..50.0))
            .collect();
        let moved = radially_moved(&pts, &radii);
        for metric in [Metric::Geodesic, Metric::PanTilt] {
            let inst = Instance::new(pts.clone(), metric);
            for order in [
                nearest_neighbour(&inst, 0).order,
                heuristic_shp(&inst, 0, &HeuristicOptions::default()).order,
            ] {
                let on = path_length_through(metric, &pts, &order);
                let off = path_length_through(metric, &moved, &order);
                assert!((on - off).abs() < 1e-9, "{metric:?}: {on} vs {off}");
                assert!((on - inst.path_length(&order)).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn fibonacci_cap_stays_in_its_cap_and_covers_the_sphere_at_minus_one() {
        // The whole sphere is the cap z_min = -1: its bands sit at the
        // spiral's z_i = 1 - (2i + 1)/n, bit for bit.
        for n in [1, 7, 100, 2000] {
            let z: Vec<f64> = fibonacci_sphere(n).iter().map(|p| p.z).collect();
            let want: Vec<f64> = (0..n)
                .map(|i| 1.0 - (2 * i + 1) as f64 / n as f64)
                .collect();
            assert_eq!(z, want, "n = {n}");
        }
        let cap = fibonacci_cap(200, 0.0);
        assert!(
            cap.iter()
                .all(|p| p.z >= 0.0 && (p.norm() - 1.0).abs() < 1e-12)
        );
        assert!((cap_fraction(0.0) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn confined_drones_have_shorter_paths_by_about_the_root_of_the_fraction() {
        let n = 300;
        let opts = HeuristicOptions::default();
        let full = {
            let inst = Instance::new(fibonacci_sphere(n), Metric::Geodesic);
            heuristic_shp(&inst, 0, &opts).length
        };
        for z_min in [0.0, 0.5] {
            let inst = Instance::new(fibonacci_cap(n, z_min), Metric::Geodesic);
            let cap = heuristic_shp(&inst, 0, &opts).length;
            let ratio = cap / full;
            let predicted = cap_fraction(z_min).sqrt();
            assert!(ratio < 1.0, "z_min {z_min}: {cap} vs {full}");
            assert!(
                (ratio / predicted - 1.0).abs() < 0.15,
                "z_min {z_min}: {ratio} vs {predicted}"
            );
        }
    }
}
