//! Attack strategies: where each drone's goal force points (paper Sec. III-C, III-D).
//!
//! * Direct: the goal is the turret.
//! * Indirect: fly level toward the pan axis until inside the safety cylinder
//!   of radius `v / omega` (where the turret cannot pan fast enough to follow a
//!   drone circling the axis), then spiral down toward
//!   `[-k1 g_x, -k1 g_y, p_z - k2]`, a point behind the gun and below the drone;
//!   once below `dive_height` the spiral goal would lie under the turret's
//!   base, so the drone dives at the turret.

use nalgebra::Vector3;

use crate::config::IndirectConfig;
use crate::prefilter::Radius;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Strategy {
    Direct,
    Indirect,
}

impl Strategy {
    pub const ALL: [Strategy; 2] = [Strategy::Direct, Strategy::Indirect];

    pub fn name(&self) -> &'static str {
        match self {
            Strategy::Direct => "direct",
            Strategy::Indirect => "indirect",
        }
    }
}

/// Which leg of its strategy a drone is on (derived from its position, so the
/// strategy is stateless and a drone pushed out of the cylinder re-enters it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Direct attack, or the final dive of the indirect one.
    Dive,
    /// Level flight toward the safety cylinder.
    Approach,
    /// Spiral inside the safety cylinder.
    Spiral,
}

/// The phase of a drone at `p` (turret at the origin).
#[inline]
pub fn phase(
    strategy: Strategy,
    p: &Vector3<f64>,
    cfg: &IndirectConfig,
    safety_radius: f64,
) -> Phase {
    phase_within(strategy, p, cfg, &entry_radius(cfg, safety_radius))
}

/// The radius of the pan axis's cylinder inside which the spiral begins.
pub fn entry_radius(cfg: &IndirectConfig, safety_radius: f64) -> Radius {
    Radius::new(cfg.entry_fraction * safety_radius)
}

/// [`phase`] with the entry radius ([`entry_radius`]) computed once.
#[inline]
pub fn phase_within(
    strategy: Strategy,
    p: &Vector3<f64>,
    cfg: &IndirectConfig,
    entry: &Radius,
) -> Phase {
    match strategy {
        Strategy::Direct => Phase::Dive,
        Strategy::Indirect if outside(p, entry) => Phase::Approach,
        Strategy::Indirect if p.z > cfg.dive_height => Phase::Spiral,
        Strategy::Indirect => Phase::Dive,
    }
}

/// `hypot(p.x, p.y) > radius`: farther from the pan axis than `radius`.
#[inline]
fn outside(p: &Vector3<f64>, radius: &Radius) -> bool {
    radius
        .longer(p.x * p.x + p.y * p.y)
        .unwrap_or_else(|| p.x.hypot(p.y) > radius.r)
}

/// The goal point of a drone at `p` on `phase`, the gun pointing along unit `gun`.
pub fn goal(
    phase: Phase,
    p: &Vector3<f64>,
    gun: &Vector3<f64>,
    cfg: &IndirectConfig,
) -> Vector3<f64> {
    match phase {
        Phase::Dive => Vector3::zeros(),
        Phase::Approach => Vector3::new(0.0, 0.0, p.z),
        Phase::Spiral => {
            let mut behind = Vector3::new(gun.x, gun.y, 0.0);
            if cfg.horizontal_unit_offset {
                behind = behind.try_normalize(1e-12).unwrap_or_else(Vector3::zeros);
            }
            Vector3::new(-cfg.k1 * behind.x, -cfg.k1 * behind.y, p.z - cfg.k2)
        }
    }
}

/// Unit vector from `p` toward its goal (zero at the goal).
#[inline]
pub fn goal_direction(
    strategy: Strategy,
    p: &Vector3<f64>,
    gun: &Vector3<f64>,
    cfg: &IndirectConfig,
    safety_radius: f64,
) -> Vector3<f64> {
    goal_direction_within(strategy, p, gun, cfg, &entry_radius(cfg, safety_radius))
}

/// [`goal_direction`] with the entry radius ([`entry_radius`]) computed once.
#[inline]
pub fn goal_direction_within(
    strategy: Strategy,
    p: &Vector3<f64>,
    gun: &Vector3<f64>,
    cfg: &IndirectConfig,
    entry: &Radius,
) -> Vector3<f64> {
    let target = goal(phase_within(strategy, p, cfg, entry), p, gun, cfg);
    (target - p)
        .try_normalize(1e-12)
        .unwrap_or_else(Vector3::zeros)
}

/// The direct attack's goal direction from the drone's unit bearing
/// `b = p / |p|` (when that is already known): `0 - b`. It equals
/// [`goal_direction`]'s `(0 - p) / |p|` bit for bit, because negation commutes
/// with the division and the norm of `-p` is the norm of `p`; only where a
/// quotient is zero could the signs of zero differ (an underflow), so those
/// bearings return `None` and take the long way.
pub fn direct_goal_from_bearing(bearing: &Vector3<f64>) -> Option<Vector3<f64>> {
    bearing
        .iter()
        .all(|&c| c != 0.0)
        .then(|| Vector3::zeros() - bearing)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn direct_goal_from_the_bearing_is_the_goal_direction_bit_for_bit() {
        let cfg = IndirectConfig::default();
        let gun = Vector3::x();
        let mut checked = 0;
        for k in 0..5000 {
            let t = k as f64;
            let scale = 10f64.powf((k % 13) as f64 - 4.0);
            let p =
                Vector3::new((t * 0.37).sin(), (t * 0.91).cos(), (t * 0.13).sin() * 0.7) * scale;
            let b = p.normalize();
            let slow = goal_direction(Strategy::Direct, &p, &gun, &cfg, 6.0);
            if let Some(fast) = direct_goal_from_bearing(&b) {
                assert_eq!(fast.map(f64::to_bits), slow.map(f64::to_bits), "p = {p:?}");
                checked += 1;
            }
        }
        assert!(checked >= 4990, "answered {checked} of 5000");
        assert_eq!(direct_goal_from_bearing(&Vector3::new(0.0, 0.6, 0.8)), None);
    }

    #[test]
    fn dive_height_ends_the_spiral() {
        // Inside the safety cylinder the indirect attacker spirals while above
        // the dive height and dives below it; outside it approaches.
        let radius = 6.0;
        let inside = |z| Vector3::new(2.0, 1.0, z);
        for dive_height in [3.0, 5.0, 8.0] {
            let cfg = IndirectConfig {
                dive_height,
                ..IndirectConfig::default()
            };
            let at = |p: Vector3<f64>| phase(Strategy::Indirect, &p, &cfg, radius);
            assert_eq!(at(inside(dive_height + 0.1)), Phase::Spiral);
            assert_eq!(at(inside(dive_height - 0.1)), Phase::Dive);
            assert_eq!(at(Vector3::new(7.0, 0.0, 1.0)), Phase::Approach);
            // A diving drone heads for the turret itself.
            let dir = goal_direction(
                Strategy::Indirect,
                &inside(dive_height - 0.1),
                &Vector3::x(),
                &cfg,
                radius,
            );
            let p = inside(dive_height - 0.1);
            assert!((dir + p.normalize()).norm() < 1e-12);
        }
    }
}
