//! The tangent escape: fly straight to the tangent point of the safety circle.
//!
//! From a start `p0` outside the safety circle the drone flies, at full speed,
//! along the tangent from `p0` to the circle on the side *away* from the
//! approaching aim (the side of `sign(alpha)`). The right triangle
//! (origin, tangent point, p0) gives the meet angle
//! `beta = sign(alpha) acos(v / |p0|)` and the leg length
//! `L = sqrt(|p0|^2 - v^2)`.
//!
//! Kill condition (derived here, it agrees with the paper's printed equation).
//! The turret turns at rate 1 toward the drone, in the direction `sign(alpha)`;
//! after `t` seconds it has turned `t`. The drone, `s = L - v t` short of the
//! tangent point, sees that point under the angle `atan(s / v)` from the
//! origin (same right triangle, legs `v` and `s`), so the drone's bearing has
//! advanced by `|beta| - atan(s / v)` in the same direction. The aim catches it
//! when the turret's turn equals the initial gap plus that advance:
//!
//! `t_d = |alpha| + |beta| - atan((L - t_d v) / v)`.
//!
//! The gap `g(t) = |alpha| + |beta| - atan((L - v t)/v) - t` starts at
//! `g(0) = |alpha|` (because `atan(L/v) = |beta|`) and has `g' = v^2/|p|^2 - 1
//! <= 0`: the drone's angular rate `v^2/|p|^2` never exceeds the turret's.
//! So the gap never exceeds its initial value (a turret taking the shortest
//! way never reverses) and there is at most one root. The drone is shot on the
//! leg iff `g(L/v) < 0`, i.e. `L / v > |alpha| + |beta|`, the paper's
//! condition; otherwise it reaches the circle and circles at 1 rad/s.

use super::geometry::{bearing, relative_bearing, side, unit};
use crate::numeric::brent_root;
use nalgebra::Vector2;

/// Outcome of the tangent escape from one start point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentEscape {
    /// Relative bearing of the start, in (-pi, pi].
    pub alpha: f64,
    /// Meet angle: bearing of the tangent point minus bearing of the start.
    pub beta: f64,
    /// Point where the drone's straight leg touches the safety circle
    /// (the start itself when it already is inside the circle).
    pub tangent_point: Vector2<f64>,
    /// Length of the straight leg, `sqrt(|p0|^2 - v^2)` (0 inside the circle).
    pub leg_length: f64,
    /// Whether the drone reaches the tangent point before the aim catches it.
    pub reaches_tangent: bool,
    /// Time the aim catches the drone (`None` if it escapes).
    pub kill_time: Option<f64>,
    /// Where the drone is shot (`None` if it escapes).
    pub kill_point: Option<Vector2<f64>>,
}

/// Meet angle `beta = sign(alpha) acos(v / r0)` (0 inside the safety circle).
/// At `alpha = 0` both tangents are equivalent; the `+` side is taken.
pub fn tangent_meet_angle(v: f64, r0: f64, alpha: f64) -> f64 {
    side(alpha) * (v / r0).min(1.0).acos()
}

/// Tangent point `v [cos(theta + beta), sin(theta + beta)]` for a drone at `p0`.
pub fn tangent_point(v: f64, p0: Vector2<f64>, aim: f64) -> Vector2<f64> {
    let r0 = p0.norm();
    if r0 <= v {
        return p0;
    }
    let beta = tangent_meet_angle(v, r0, relative_bearing(p0, aim));
    v * unit(bearing(p0) + beta)
}

/// Kill time of the tangent escape from radius `r0` at relative bearing
/// `alpha`, solving the implicit equation with Brent's method; `None` when the
/// drone reaches the safety circle first.
pub fn kill_time(v: f64, r0: f64, alpha: f64) -> Option<f64> {
    // On the aim line (outside or inside the circle) it is shot at once; the
    // paper's safety circle excludes the aim ray.
    if alpha == 0.0 {
        return Some(0.0);
    }
    if r0 <= v {
        return None;
    }
    let leg = (r0 * r0 - v * v).sqrt();
    let budget = alpha.abs() + tangent_meet_angle(v, r0, alpha).abs();
    let leg_time = leg / v;
    if leg_time <= budget {
        return None;
    }
    let gap = |t: f64| budget - ((leg - v * t) / v).atan() - t;
    Some(brent_root(gap, 0.0, leg_time))
}

/// The tangent escape of a drone starting at `p0` against a turret aimed at
/// `aim`: meet angle, tangent point, and kill time/point if it is shot.
pub fn tangent_escape(v: f64, p0: Vector2<f64>, aim: f64) -> TangentEscape {
    let r0 = p0.norm();
    let alpha = relative_bearing(p0, aim);
    let beta = tangent_meet_angle(v, r0, alpha);
    let tangent_point = tangent_point(v, p0, aim);
    let leg_length = (p0 - tangent_point).norm();
    let kill_time = kill_time(v, r0, alpha);
    let kill_point = kill_time.map(|t| {
        if leg_length == 0.0 {
            p0
        } else {
            p0 - t * v * (p0 - tangent_point) / leg_length
        }
    });
    TangentEscape {
        alpha,
        beta,
        tangent_point,
        leg_length,
        reaches_tangent: kill_time.is_none(),
        kill_time,
        kill_point,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn one_drone_tangent_point_is_a_tangent() {
        let v = 1.3;
        for (r0, th, aim) in [(3.0, 0.4, 0.0), (5.0, -2.0, 1.0), (1.4, 3.0, -3.0)] {
            let p0 = r0 * unit(th);
            let tp = tangent_point(v, p0, aim);
            assert!((tp.norm() - v).abs() < 1e-12);
            // Radius at the touching point is perpendicular to the leg.
            assert!(tp.dot(&(p0 - tp)).abs() < 1e-12);
            let e = tangent_escape(v, p0, aim);
            assert!((e.leg_length - (r0 * r0 - v * v).sqrt()).abs() < 1e-12);
            // beta is on the side of alpha (flying away from the aim).
            assert!(e.beta * e.alpha > 0.0);
            assert!((relative_bearing(tp, aim) - wrap(e.alpha + e.beta)).abs() < 1e-12);
        }
    }

    fn wrap(x: f64) -> f64 {
        turret_numeric::angle::wrap_angle_atan2(x)
    }

    #[test]
    fn one_drone_meet_angle_formula() {
        assert!((tangent_meet_angle(1.0, 2.0, 0.5) - PI / 3.0).abs() < 1e-15);
        assert!((tangent_meet_angle(1.0, 2.0, -0.5) + PI / 3.0).abs() < 1e-15);
        assert_eq!(tangent_meet_angle(1.0, 0.5, 1.0), 0.0);
    }

    #[test]
    fn one_drone_tangent_is_the_best_straight_heading() {
        // Brute force over every straight heading from p0 that hits the
        // safety circle: the drone arrives at the first hit after s / v while
        // the aim needs |alpha| + psi (psi: bearing gained, towards the escape
        // side), so it survives iff s / v - psi <= |alpha|. The smallest value
        // of s / v - psi is at the tangent heading.
        let (v, r0) = (1.0, 4.0);
        let p0 = Vector2::new(r0, 0.0);
        let n = 400_000;
        let mut best = (f64::INFINITY, Vector2::zeros());
        for i in 0..n {
            let u = unit(2.0 * PI * i as f64 / n as f64);
            let b = p0.dot(&u);
            let disc = b * b - (r0 * r0 - v * v);
            if disc < 0.0 || b > 0.0 {
                continue;
            }
            let s = -b - disc.sqrt();
            let hit = p0 + s * u;
            let h = s / v - bearing(hit);
            if h < best.0 {
                best = (h, hit);
            }
        }
        let tp = tangent_point(v, p0, -0.5);
        assert!((best.1 - tp).norm() < 1e-2, "{:?} vs {tp:?}", best.1);
        let leg = (r0 * r0 - v * v).sqrt();
        assert!(best.0 >= leg / v - tangent_meet_angle(v, r0, 1.0) - 1e-12);
    }

    #[test]
    fn one_drone_kill_time_solves_equation_and_aim_meets_drone() {
        let v = 1.0;
        let aim = 0.2;
        for (r0, alpha) in [(8.0, 0.5), (6.0, -1.0), (10.0, 3.0), (5.0, -0.05)] {
            let p0 = r0 * unit(aim + alpha);
            let e = tangent_escape(v, p0, aim);
            let t = e.kill_time.expect("far start is shot");
            assert!(!e.reaches_tangent);
            let l = e.leg_length;
            let rhs = alpha.abs() + e.beta.abs() - ((l - t * v) / v).atan();
            assert!((t - rhs).abs() < 1e-12, "equation residual {}", t - rhs);
            // Geometric check: at t_d the aim, turned by t in the direction
            // of alpha, points exactly at the kill point.
            let pd = e.kill_point.unwrap();
            let turret = aim + alpha.signum() * t;
            assert!(wrap(bearing(pd) - turret).abs() < 1e-10);
            // ... which lies on the leg, v t from the start.
            assert!(((p0 - pd).norm() - v * t).abs() < 1e-12);
            assert!(t <= l / v);
        }
    }

    #[test]
    fn one_drone_kill_time_finite_difference_of_gap() {
        // g'(t) = v^2 / |p(t)|^2 - 1: check the closed form against a central
        // difference of the gap along the leg.
        let (v, r0, alpha): (f64, f64, f64) = (0.7, 5.0, 1.2);
        let leg = (r0 * r0 - v * v).sqrt();
        let budget = alpha + tangent_meet_angle(v, r0, alpha);
        let g = |t: f64| budget - ((leg - v * t) / v).atan() - t;
        for t in [0.1, 1.0, 3.0, 6.0] {
            let h = 1e-5;
            let fd = (g(t + h) - g(t - h)) / (2.0 * h);
            let s = leg - v * t;
            let r2 = v * v + s * s;
            assert!((fd - (v * v / r2 - 1.0)).abs() < 1e-8);
        }
    }

    #[test]
    fn one_drone_escape_edge_cases() {
        let v = 1.0;
        let on_aim = tangent_escape(v, Vector2::new(3.0, 0.0), 0.0);
        assert_eq!(on_aim.kill_time, Some(0.0));
        assert_eq!(on_aim.kill_point, Some(Vector2::new(3.0, 0.0)));
        let inside = tangent_escape(v, Vector2::new(0.0, 0.5), 0.0);
        assert!(inside.reaches_tangent && inside.kill_time.is_none());
        let near = tangent_escape(v, 1.5 * unit(2.0), 0.0);
        assert!(near.reaches_tangent);
    }
}
