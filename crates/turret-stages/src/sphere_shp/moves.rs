//! The turret's move from one drone's direction to the next, sampled as
//! points on the unit sphere so a figure or the recording can draw a tour:
//! under the geodesic metric the gun swings along the great-circle arc;
//! under the pan-tilt metric it is drawn with both axes turning so that they
//! arrive together, a straight line in (pan, tilt) (pan the shorter way
//! round). That line takes exactly the time the metric charges (the axis
//! with the larger turn at full rate, the other slower), so it is one of the
//! fastest moves, not the only one.

use nalgebra::Vector3;
use turret_shp::Metric;
use turret_shp::metric::pan_tilt_angles;

/// Points along the minor great-circle arc from `a` to `b`.
pub fn arc(a: &Vector3<f64>, b: &Vector3<f64>, steps: usize) -> Vec<Vector3<f64>> {
    let theta = a.cross(b).norm().atan2(a.dot(b));
    if theta < 1e-12 {
        return vec![*a, *b];
    }
    (0..=steps)
        .map(|k| {
            let t = k as f64 / steps as f64;
            (a * ((1.0 - t) * theta).sin() + b * (t * theta).sin()) / theta.sin()
        })
        .collect()
}

/// Points along a pan-tilt move from `a` to `b`: pan and tilt interpolated
/// linearly, pan across the shorter side (through +-pi when that is shorter).
pub fn pan_tilt_move(a: &Vector3<f64>, b: &Vector3<f64>, steps: usize) -> Vec<Vector3<f64>> {
    let (pan_a, tilt_a) = pan_tilt_angles(a);
    let (pan_b, tilt_b) = pan_tilt_angles(b);
    let d_pan = (pan_b - pan_a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
        - std::f64::consts::PI;
    (0..=steps)
        .map(|k| {
            let t = k as f64 / steps as f64;
            let (pan, tilt) = (pan_a + t * d_pan, tilt_a + t * (tilt_b - tilt_a));
            Vector3::new(tilt.cos() * pan.cos(), tilt.cos() * pan.sin(), tilt.sin())
        })
        .collect()
}

/// The move under `metric`.
pub fn turret_move(
    metric: Metric,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    steps: usize,
) -> Vec<Vector3<f64>> {
    match metric {
        Metric::Geodesic => arc(a, b, steps),
        Metric::PanTilt => pan_tilt_move(a, b, steps),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use turret_shp::points::fibonacci_sphere;

    /// Sum of the metric's steps between consecutive samples.
    fn sampled_length(metric: Metric, pts: &[Vector3<f64>]) -> f64 {
        pts.windows(2).map(|w| metric.distance(&w[0], &w[1])).sum()
    }

    #[test]
    fn each_move_runs_from_a_to_b_on_the_sphere_at_the_metrics_length() {
        // A drawn move must be the move the metric charges: it ends on the
        // two drones, stays on the sphere, and its samples add up to the
        // metric's distance (a detour, e.g. pan the long way round, would not).
        let pts = fibonacci_sphere(40);
        for metric in [Metric::Geodesic, Metric::PanTilt] {
            for (i, a) in pts.iter().enumerate() {
                for b in pts.iter().skip(i + 1) {
                    let m = turret_move(metric, a, b, 64);
                    assert!((m[0] - a).norm() < 1e-12 && (m[m.len() - 1] - b).norm() < 1e-12);
                    assert!(m.iter().all(|v| (v.norm() - 1.0).abs() < 1e-12));
                    let (drawn, charged) = (sampled_length(metric, &m), metric.distance(a, b));
                    assert!(
                        (drawn - charged).abs() < 1e-9 * charged.max(1.0),
                        "{metric:?}: drawn {drawn}, charged {charged}"
                    );
                }
            }
        }
    }
}
