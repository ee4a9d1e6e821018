//! Point sets on the unit sphere: where radially attacking drones sit on the
//! turret's sphere of directions (paper Sec. III-A, Fig. 7).

use nalgebra::Vector3;
use rand::{Rng, RngExt};

/// The Fibonacci (golden-angle) spiral: `n` points at equal-area latitude
/// bands `z_i = 1 - (2i + 1)/n`, each turned by the golden angle
/// `pi (3 - sqrt 5)` from the previous one (Hardin, Michaels and Saff 2016).
pub fn fibonacci_sphere(n: usize) -> Vec<Vector3<f64>> {
    fibonacci_cap(n, -1.0)
}

/// `n` points spread evenly over the spherical cap `z >= z_min` (`z_min` in
/// `[-1, 1)`; `-1` is the whole sphere): equal-area bands in `z`, each turned
/// by the golden angle from the previous one.
pub fn fibonacci_cap(n: usize, z_min: f64) -> Vec<Vector3<f64>> {
    assert!(
        (-1.0..1.0).contains(&z_min),
        "z_min must lie in [-1, 1), got {z_min}"
    );
    let golden_angle = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let height = 1.0 - z_min;
    (0..n)
        .map(|i| {
            let z = 1.0 - height * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let phi = golden_angle * i as f64;
            Vector3::new(r * phi.cos(), r * phi.sin(), z)
        })
        .collect()
}

/// `n` independent uniform points on the sphere (Archimedes: z uniform in
/// [-1, 1], azimuth uniform), the random start of Lloyd's relaxation.
pub fn uniform_sphere<R: Rng + ?Sized>(n: usize, rng: &mut R) -> Vec<Vector3<f64>> {
    (0..n)
        .map(|_| {
            let z: f64 = 2.0 * rng.random::<f64>() - 1.0;
            let phi: f64 = std::f64::consts::TAU * rng.random::<f64>();
            let r = (1.0 - z * z).max(0.0).sqrt();
            Vector3::new(r * phi.cos(), r * phi.sin(), z)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn fibonacci_points_are_unit_and_balanced() {
        let pts = fibonacci_sphere(500);
        assert!(pts.iter().all(|p| (p.norm() - 1.0).abs() < 1e-12));
        // Equal-area bands: the centroid sits at the origin up to O(1/n).
        let c: Vector3<f64> = pts.iter().sum::<Vector3<f64>>() / 500.0;
        assert!(c.norm() < 1e-2, "centroid {c}");
    }

    #[test]
    fn uniform_points_are_unit_and_seeded() {
        let mut a = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut b = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let pa = uniform_sphere(100, &mut a);
        assert_eq!(pa, uniform_sphere(100, &mut b));
        assert!(pa.iter().all(|p| (p.norm() - 1.0).abs() < 1e-12));
    }
}
