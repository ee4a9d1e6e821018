//! Time-stepped kinematic engagement: turret at full rate vs a tangent escape.
//!
//! The independent check of [`super::tangent`] and [`super::involute`]. Nothing
//! here uses the closed forms: each step the turret turns `dt` radians toward
//! the drone the shortest way round, and the drone (speed `v`) heads for the
//! tangent point of the safety circle seen from where it currently is, on the
//! side chosen at the start (away from the aim), computed as a vector
//! construction rather than from beta. On reaching the circle it flies along
//! it at 1 rad/s. The aim kills by sweeping: if the signed angle from aim to
//! drone changes sign within a step, the drone is shot, at the time found by
//! linear interpolation of that angle over the step (error O(dt^2)).

use super::geometry::unit;
use nalgebra::Vector2;
use std::f64::consts::PI;

/// How long a drone that reached the safety circle is kept circling before it
/// is declared a survivor (on the circle the gap is constant, this only
/// confirms it).
const ORBIT_HOLD: f64 = 1.0;

/// Result of one simulated engagement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOutcome {
    pub survived: bool,
    pub kill_time: Option<f64>,
    pub kill_point: Option<Vector2<f64>>,
}

/// One recorded instant of an engagement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimFrame {
    pub t: f64,
    pub drone: Vector2<f64>,
    pub aim: f64,
}

/// Simulate the engagement from start `p0`, turret aimed at `aim`, step `dt`.
pub fn simulate_tangent_escape(v: f64, p0: Vector2<f64>, aim: f64, dt: f64) -> SimOutcome {
    run(v, p0, aim, dt, None)
}

/// As [`simulate_tangent_escape`], also returning every `every`-th frame (and
/// the first and last), e.g. for animating an engagement.
pub fn simulate_tangent_escape_traced(
    v: f64,
    p0: Vector2<f64>,
    aim: f64,
    dt: f64,
    every: usize,
) -> (SimOutcome, Vec<SimFrame>) {
    let mut frames = Vec::new();
    let out = run(v, p0, aim, dt, Some((&mut frames, every.max(1))));
    (out, frames)
}

/// Signed angle from the aim direction to the drone, in (-pi, pi].
fn gap(p: Vector2<f64>, aim: f64) -> f64 {
    let a = unit(aim);
    (a.x * p.y - a.y * p.x).atan2(a.dot(&p))
}

/// Tangent point of the circle of radius `v` seen from `p` (outside it), on
/// side `s` (+1: counter-clockwise of p): `(v^2 p + s v L J p) / |p|^2` with
/// `J` the quarter turn and `L` the tangent length.
fn tangent_point_vec(p: Vector2<f64>, v: f64, s: f64) -> Vector2<f64> {
    let r2 = p.norm_squared();
    let leg = (r2 - v * v).sqrt();
    let jp = Vector2::new(-p.y, p.x);
    (v * v * p + s * v * leg * jp) / r2
}

fn rotate(p: Vector2<f64>, a: f64) -> Vector2<f64> {
    let (s, c) = a.sin_cos();
    Vector2::new(c * p.x - s * p.y, s * p.x + c * p.y)
}

/// Advance the drone by `dt`: along the tangent leg, then round the circle at
/// 1 rad/s (inside the circle: round its current radius at 1 rad/s).
fn drone_step(p: Vector2<f64>, v: f64, s: f64, dt: f64) -> Vector2<f64> {
    if p.norm() <= v * (1.0 + 1e-12) {
        return rotate(p, s * dt);
    }
    let tp = tangent_point_vec(p, v, s);
    let to_tp = tp - p;
    let dist = to_tp.norm();
    if dist <= v * dt {
        rotate(tp, s * (dt - dist / v))
    } else {
        p + to_tp * (v * dt / dist)
    }
}

fn run(
    v: f64,
    p0: Vector2<f64>,
    aim0: f64,
    dt: f64,
    mut trace: Option<(&mut Vec<SimFrame>, usize)>,
) -> SimOutcome {
    let killed = |t: f64, p: Vector2<f64>| SimOutcome {
        survived: false,
        kill_time: Some(t),
        kill_point: Some(p),
    };
    let every = trace.as_ref().map_or(usize::MAX, |(_, e)| *e);
    let mut record = |t: f64, drone: Vector2<f64>, aim: f64| {
        if let Some((frames, _)) = trace.as_mut() {
            frames.push(SimFrame { t, drone, aim });
        }
    };
    let (mut p, mut aim, mut t) = (p0, aim0, 0.0);
    record(t, p, aim);
    let d0 = gap(p, aim);
    if d0 == 0.0 {
        return killed(0.0, p0);
    }
    let s = d0.signum();
    // The leg is shorter than |p0|, so the circle is reached by |p0| / v.
    let t_end = p0.norm() / v + ORBIT_HOLD;
    let mut step = 0usize;
    while t < t_end {
        let before = gap(p, aim);
        let aim_next = aim + before.signum() * dt;
        let p_next = drone_step(p, v, s, dt);
        let after = gap(p_next, aim_next);
        // A sign change without wrapping through +-pi means the aim swept
        // across the drone during this step.
        if before * after <= 0.0 && (before - after).abs() < PI {
            let f = before / (before - after);
            let (tk, pk) = (t + f * dt, p + f * (p_next - p));
            record(tk, pk, aim + f * (aim_next - aim));
            return killed(tk, pk);
        }
        (p, aim, t) = (p_next, aim_next, t + dt);
        step += 1;
        if step.is_multiple_of(every) {
            record(t, p, aim);
        }
    }
    record(t, p, aim);
    SimOutcome {
        survived: true,
        kill_time: None,
        kill_point: None,
    }
}

#[cfg(test)]
mod tests {
    use super::super::tangent::tangent_escape;
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A random start outside the safety circle, with its analytic escape
    /// margin `|alpha| + |beta| - L/v` (positive: survives).
    fn random_start(rng: &mut ChaCha8Rng) -> (f64, Vector2<f64>, f64) {
        let v = rng.random_range(0.3..3.0);
        let r0 = v * rng.random_range(1.01..9.0);
        let theta = rng.random_range(-PI..PI);
        let aim = rng.random_range(-PI..PI);
        (v, r0 * unit(theta), aim)
    }

    fn margin(v: f64, p0: Vector2<f64>, aim: f64) -> f64 {
        let e = tangent_escape(v, p0, aim);
        e.alpha.abs() + e.beta.abs() - e.leg_length / v
    }

    #[test]
    fn one_drone_simulation_agrees_with_analytic_escape() {
        let dt = 1e-3;
        let mut rng = ChaCha8Rng::seed_from_u64(2026);
        let (mut compared, mut skipped, mut kills) = (0, 0, 0);
        let (mut worst_t, mut worst_p) = (0.0f64, 0.0f64);
        for _ in 0..300 {
            let (v, p0, aim) = random_start(&mut rng);
            // Within a few steps of the boundary the discrete outcome is
            // legitimately undecided.
            if margin(v, p0, aim).abs() < 3.0 * dt {
                skipped += 1;
                continue;
            }
            compared += 1;
            let a = tangent_escape(v, p0, aim);
            let s = simulate_tangent_escape(v, p0, aim, dt);
            assert_eq!(s.survived, a.reaches_tangent, "v {v} p0 {p0:?} aim {aim}");
            if let (Some(ta), Some(ts)) = (a.kill_time, s.kill_time) {
                kills += 1;
                worst_t = worst_t.max((ta - ts).abs());
                let dp = (a.kill_point.unwrap() - s.kill_point.unwrap()).norm() / v;
                worst_p = worst_p.max(dp);
            }
        }
        assert!(skipped < 10, "too many boundary starts skipped: {skipped}");
        assert!(
            kills > 50 && compared - kills > 50,
            "{kills} kills of {compared}"
        );
        // Linear interpolation of a smooth gap: the error is far below dt.
        assert!(worst_t < 0.1 * dt, "worst kill-time error {worst_t}");
        assert!(worst_p < 0.1 * dt, "worst kill-point error / v {worst_p}");
    }

    #[test]
    fn one_drone_simulation_error_shrinks_with_dt() {
        let (v, aim) = (1.0, 0.0);
        let p0 = 7.0 * unit(1.3);
        let ta = tangent_escape(v, p0, aim).kill_time.unwrap();
        let err = |dt: f64| (simulate_tangent_escape(v, p0, aim, dt).kill_time.unwrap() - ta).abs();
        let (coarse, fine) = (err(0.05), err(0.0125));
        assert!(coarse < 0.05 && fine < coarse, "{coarse} -> {fine}");
    }

    #[test]
    fn one_drone_simulated_turret_never_reverses() {
        // A turret turning the shortest way keeps its direction, even from
        // almost behind it (the gap never grows).
        let v = 1.0;
        let p0 = 12.0 * unit(PI - 0.01);
        let (out, frames) = simulate_tangent_escape_traced(v, p0, 0.0, 1e-3, 1);
        assert!(!out.survived);
        assert!(frames.windows(2).all(|w| w[1].aim >= w[0].aim));
        assert!(frames.len() > 100);
    }

    #[test]
    fn one_drone_simulated_survivor_holds_its_gap() {
        let v = 1.0;
        let p0 = 2.0 * unit(2.0);
        let (out, frames) = simulate_tangent_escape_traced(v, p0, 0.0, 1e-3, 10);
        assert!(out.survived);
        let last = frames.last().unwrap();
        assert!((last.drone.norm() - v).abs() < 1e-9);
        assert!(gap(last.drone, last.aim) > 0.5);
    }

    #[test]
    fn one_drone_vector_tangent_point() {
        let (v, p) = (1.5, Vector2::new(3.0, -1.0));
        for s in [-1.0, 1.0] {
            let tp = tangent_point_vec(p, v, s);
            assert!((tp.norm() - v).abs() < 1e-12);
            assert!(tp.dot(&(p - tp)).abs() < 1e-12);
            assert!(s * (p.x * tp.y - p.y * tp.x) > 0.0);
        }
    }
}
