//! Turret paths on the circle and the sweep simulator.
//!
//! A path is a polyline of unwrapped aim angles (radians, CCW positive)
//! starting at 0; the turret moves between waypoints at 1 rad/s, so the time
//! at which it reaches a point equals the angle travelled so far. The sweep
//! simulator [`sweep_kills`] knows nothing about how a path was planned: it
//! walks the segments and records the first time the aim passes over each
//! drone's bearing (modulo 2 pi). Both turrets are checked against it.

use std::f64::consts::TAU;

/// A turning direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Turn {
    /// Counter-clockwise: the aim angle increases.
    Ccw,
    /// Clockwise: the aim angle decreases.
    Cw,
}

/// The moment a drone is destroyed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kill {
    /// Index of the drone in the caller's angle slice.
    pub drone: usize,
    /// Path length travelled (= time at 1 rad/s) when the aim reached it.
    pub time: f64,
}

/// A turret path: unwrapped aim waypoints (the first is 0) and the kills in
/// the order they happen.
#[derive(Debug, Clone, PartialEq)]
pub struct TurretPath {
    pub waypoints: Vec<f64>,
    pub kills: Vec<Kill>,
}

impl TurretPath {
    /// Total angle turned.
    pub fn length(&self) -> f64 {
        self.waypoints.windows(2).map(|w| (w[1] - w[0]).abs()).sum()
    }

    /// Unwrapped aim angle at time `t` (clamped to the path's ends).
    pub fn aim_at(&self, t: f64) -> f64 {
        let mut elapsed = 0.0;
        for w in self.waypoints.windows(2) {
            let leg = (w[1] - w[0]).abs();
            if t <= elapsed + leg {
                return w[0] + (w[1] - w[0]).signum() * (t - elapsed).max(0.0);
            }
            elapsed += leg;
        }
        *self.waypoints.last().unwrap_or(&0.0)
    }
}

/// A bearing reduced to `[0, 2 pi)` relative to the start aim.
pub(crate) fn offset(angle: f64) -> f64 {
    let r = angle.rem_euclid(TAU);
    // rem_euclid of a tiny negative number can round up to exactly 2 pi.
    if r >= TAU { 0.0 } else { r }
}

/// How close (radians) the aim must come to a bearing to count as passing
/// over it: waypoints are computed from the bearings, so a leg can end one
/// rounding error short of the drone it was aimed at.
pub const SWEEP_TOLERANCE: f64 = 1e-9;

/// Simulates the sweep of `waypoints` over drones at `angles` and returns,
/// per drone, the first time the aim passes over it (None if never).
pub fn sweep_kills(waypoints: &[f64], angles: &[f64]) -> Vec<Option<f64>> {
    let mut killed: Vec<Option<f64>> = vec![None; angles.len()];
    let mut elapsed = 0.0;
    if let Some(&start) = waypoints.first() {
        for (d, &a) in angles.iter().enumerate() {
            let o = offset(a - start);
            if o <= SWEEP_TOLERANCE || TAU - o <= SWEEP_TOLERANCE {
                killed[d] = Some(0.0);
            }
        }
    }
    for w in waypoints.windows(2) {
        let (from, to) = (w[0], w[1]);
        let leg = (to - from).abs();
        for (d, &a) in angles.iter().enumerate() {
            if killed[d].is_some() {
                continue;
            }
            // Distance along the direction of travel to the first lift of `a`.
            let ahead = if to >= from {
                offset(a - from)
            } else {
                offset(from - a)
            };
            if ahead <= leg + SWEEP_TOLERANCE {
                killed[d] = Some(elapsed + ahead.min(leg));
            } else if TAU - ahead <= SWEEP_TOLERANCE {
                // Just behind the leg's start (rounding): it was under the aim.
                killed[d] = Some(elapsed);
            }
        }
        elapsed += leg;
    }
    killed
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn n_drones_sweep_kills_on_both_directions() {
        // CCW to 1, then CW to -1: drone at 0.5 dies at 0.5, drone at -0.5
        // (= 2pi - 0.5) at 1 + 1.5, drone at 3 never.
        let k = sweep_kills(&[0.0, 1.0, -1.0], &[0.5, -0.5, 3.0]);
        assert!((k[0].unwrap() - 0.5).abs() < 1e-12);
        assert!((k[1].unwrap() - 2.5).abs() < 1e-12);
        assert!(k[2].is_none());
        let path = TurretPath {
            waypoints: vec![0.0, 1.0, -1.0],
            kills: vec![],
        };
        assert!((path.length() - 3.0).abs() < 1e-12);
        assert!((path.aim_at(2.0) - 0.0).abs() < 1e-12);
        assert!((offset(-1e-18) - 0.0).abs() < 1e-12 && offset(-PI) > 0.0);
    }
}
