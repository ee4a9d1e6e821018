//! The two-drone engagement model shared by every strategy.
//!
//! Normalised time: the turret turns at 1 rad/s from aim 0 (the x axis).
//! Each drone flies one straight leg at speed `v` until the first kill.
//! The turret turns one way (`turn` = +1 CCW or -1 CW) and kills whatever
//! bearing its aim sweeps first ("sweep kills": it cannot pass a drone without
//! killing it). A drone that reaches the safety circle (|p| <= v) before the
//! first kill has won. Otherwise the survivor of the first kill is judged by
//! the single-drone test relative to the aim at that moment.
//!
//! Two readings the paper leaves open are explicit parameters:
//! [`FirstTarget`] (how the turret picks its initial turn) and, in the
//! optimiser, whether the drones may choose their legs after seeing it.

use super::escape::{SurvivorTest, survivable_radius, wrap};
use super::search::find_root;
use nalgebra::Vector2;
use std::f64::consts::PI;

/// Relative size of the discriminant below which a leg still touches the
/// safety circle (see [`Leg::safe_time`]): a thousand times the rounding of
/// an exactly tangent leg, far below any distance the stage reports.
const GRAZE: f64 = 1e-12;

/// A straight leg: start point and heading (angle of the velocity from the x axis).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    pub start: Vector2<f64>,
    pub heading: f64,
}

impl Leg {
    /// Leg starting at polar position (r, angle).
    pub fn from_polar(r: f64, angle: f64, heading: f64) -> Self {
        Self {
            start: Vector2::new(r * angle.cos(), r * angle.sin()),
            heading,
        }
    }

    pub fn position(&self, v: f64, t: f64) -> Vector2<f64> {
        self.start + v * t * Vector2::new(self.heading.cos(), self.heading.sin())
    }

    /// Bearing at time t, continuous in t (a straight line sweeps less than pi).
    pub fn bearing(&self, v: f64, t: f64) -> f64 {
        let p0 = self.start;
        let p = self.position(v, t);
        let swept = (p0.x * p.y - p0.y * p.x).atan2(p0.dot(&p));
        p0.y.atan2(p0.x) + swept
    }

    /// First time the leg enters (or touches) the safety circle, if it ever does.
    ///
    /// A tangent leg only touches the circle: its discriminant is zero in
    /// exact arithmetic, but `b^2` and `c` are each rounded at about
    /// `1e-16 |p0|^2`, so in floating point it comes out as a tiny number of
    /// either sign, and a plain `disc < 0` test would let the same leg reach
    /// safety at one radius and miss it at the next. A leg whose discriminant
    /// is within `GRAZE |p0|^2` of zero (a closest approach within about
    /// `GRAZE |p0|^2 / (2 v)` of the circle) counts as touching it.
    pub fn safe_time(&self, v: f64) -> Option<f64> {
        let u = Vector2::new(self.heading.cos(), self.heading.sin());
        // |p0 + v t u|^2 = v^2  ->  (v t)^2 + 2 (p0.u)(v t) + |p0|^2 - v^2 = 0
        let b = self.start.dot(&u);
        let c = self.start.norm_squared() - v * v;
        if c <= 0.0 {
            return Some(0.0);
        }
        let disc = b * b - c;
        if disc < -GRAZE * self.start.norm_squared() || b >= 0.0 {
            return None;
        }
        Some((-b - disc.max(0.0).sqrt()) / v)
    }

    /// Time at which an aim starting at 0 and turning `turn` sweeps over this
    /// drone, or None if the drone reaches the safety circle first.
    ///
    /// The gap from aim to drone, measured in the turn direction, decreases
    /// strictly while the drone is outside the safety circle (its angular
    /// speed is below v/|p| < 1), so the root is unique.
    pub fn kill_time(&self, v: f64, turn: f64) -> Option<f64> {
        let theta0 = self.bearing(v, 0.0);
        let gap0 = (turn * theta0).rem_euclid(2.0 * PI);
        let gap = |t: f64| gap0 + turn * (self.bearing(v, t) - theta0) - t;
        if gap0 == 0.0 {
            return Some(0.0);
        }
        // A straight line sweeps < pi, so the gap is negative by t = 3 pi.
        let t_end = self.safe_time(v).unwrap_or(3.0 * PI + 1.0);
        if gap(t_end) >= 0.0 {
            return None;
        }
        find_root(&gap, 0.0, t_end, 1e-13)
    }
}

/// How the turret picks its initial turn direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FirstTarget {
    /// Turn the short way towards drone 1 (the paper's strategies are built
    /// against this turret).
    Drone1,
    /// Turn the short way towards the drone with the smaller initial bearing
    /// gap (ties, within 1e-9 rad, go to drone 1: the transition family starts
    /// the drones at +-alpha1 and must not depend on rounding).
    Nearest,
    /// Try both directions; the drones win only if they win against both.
    BestResponse,
}

/// The turn directions the turret considers under a first-target rule.
pub fn turret_options(rule: FirstTarget, legs: &[Leg; 2], v: f64) -> Vec<f64> {
    let toward = |leg: &Leg| {
        if wrap(leg.bearing(v, 0.0)) >= 0.0 {
            1.0
        } else {
            -1.0
        }
    };
    match rule {
        FirstTarget::Drone1 => vec![toward(&legs[0])],
        FirstTarget::Nearest => {
            let a1 = wrap(legs[0].bearing(v, 0.0)).abs();
            let a2 = wrap(legs[1].bearing(v, 0.0)).abs();
            vec![if a2 < a1 - 1e-9 {
                toward(&legs[1])
            } else {
                toward(&legs[0])
            }]
        }
        FirstTarget::BestResponse => vec![1.0, -1.0],
    }
}

/// The turret's first turn as the drones can foresee it from their start
/// points: the rule's one choice, and for [`FirstTarget::BestResponse`]
/// (whose turn is a reply to the legs) the short way towards drone 1. Only
/// the legs' start points matter.
pub fn expected_first_turn(rule: FirstTarget, legs: &[Leg; 2], v: f64) -> f64 {
    let rule = match rule {
        FirstTarget::BestResponse => FirstTarget::Drone1,
        other => other,
    };
    turret_options(rule, legs, v)[0]
}

/// What happened in an engagement against one turn direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    pub turn: f64,
    /// (drone index, time) of the first kill, if any.
    pub first_kill: Option<(usize, f64)>,
    /// Survivor's distance and bearing relative to the aim at the first kill.
    pub survivor: Option<(f64, f64)>,
    /// Positive iff the drones win; a distance (times are scaled by v).
    pub margin: f64,
}

/// Play the engagement against a turret turning `turn` first.
pub fn engage(legs: &[Leg; 2], v: f64, turn: f64, test: SurvivorTest) -> Outcome {
    let kills = [legs[0].kill_time(v, turn), legs[1].kill_time(v, turn)];
    let first = match (kills[0], kills[1]) {
        (None, None) => None,
        (Some(a), None) => Some((0, a)),
        (None, Some(b)) => Some((1, b)),
        (Some(a), Some(b)) => Some(if a <= b { (0, a) } else { (1, b) }),
    };
    let Some((dead, t1)) = first else {
        return Outcome {
            turn,
            first_kill: None,
            survivor: None,
            margin: v,
        };
    };
    let other = 1 - dead;
    // A drone that is inside the safety circle before the first kill has won.
    if let Some(ts) = legs[other].safe_time(v)
        && ts < t1
    {
        return Outcome {
            turn,
            first_kill: Some((dead, t1)),
            survivor: None,
            margin: v * (t1 - ts),
        };
    }
    // The same sweep kills both (they share a bearing, up to root tolerance).
    if kills[other].is_some_and(|t| t - t1 < 1e-9) {
        return Outcome {
            turn,
            first_kill: Some((dead, t1)),
            survivor: None,
            margin: -v,
        };
    }
    let p = legs[other].position(v, t1);
    let d = p.norm();
    let alpha = wrap(p.y.atan2(p.x) - turn * t1);
    let margin = survivable_radius(test, v, alpha, turn) - d;
    Outcome {
        turn,
        first_kill: Some((dead, t1)),
        survivor: Some((d, alpha)),
        margin,
    }
}

/// The drones' margin against the turret's best reply allowed by `rule`.
pub fn drones_margin(legs: &[Leg; 2], v: f64, rule: FirstTarget, test: SurvivorTest) -> f64 {
    turret_options(rule, legs, v)
        .into_iter()
        .map(|turn| engage(legs, v, turn, test).margin)
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radial_drone_is_killed_after_its_bearing_gap() {
        let leg = Leg::from_polar(10.0, 1.0, 1.0 + PI);
        assert!((leg.kill_time(1.0, 1.0).unwrap() - 1.0).abs() < 1e-10);
        assert!((leg.kill_time(1.0, -1.0).unwrap() - (2.0 * PI - 1.0)).abs() < 1e-10);
        assert!((leg.safe_time(1.0).unwrap() - 9.0).abs() < 1e-12);
        // Close enough to dive in before the aim arrives.
        assert!(
            Leg::from_polar(1.5, 1.0, 1.0 + PI)
                .kill_time(1.0, 1.0)
                .is_none()
        );
    }

    /// A leg to a tangent point touches the safety circle after the tangent
    /// length sqrt(r^2 - v^2) / v, whatever the rounding of its heading: the
    /// graze test must not let it miss the circle at some radii.
    #[test]
    fn a_tangent_leg_touches_the_safety_circle_at_every_radius() {
        use crate::two_drones::strategies::tangent_heading;
        let v = 1.0;
        for i in 0..400 {
            let r = 1.5 + 0.0173 * i as f64;
            for (bearing, side) in [(-3.09, 1.0), (0.7, -1.0), (2.2, 1.0), (PI, -1.0)] {
                let leg = Leg::from_polar(r, bearing, tangent_heading(v, r, bearing, side));
                let t = leg
                    .safe_time(v)
                    .unwrap_or_else(|| panic!("r {r} bearing {bearing}"));
                assert!((t - (r * r - v * v).sqrt() / v).abs() < 1e-5, "r {r}: {t}");
            }
        }
        // A leg that passes 1e-6 v outside the circle still misses it.
        let r: f64 = 5.0;
        let heading = PI - ((v * (1.0 + 1e-6)) / r).asin();
        assert!(Leg::from_polar(r, 0.0, heading).safe_time(v).is_none());
    }

    #[test]
    fn sweep_kills_the_drone_in_the_way() {
        // Drone 2 sits between the aim and drone 1: the sweep kills it first.
        let legs = [
            Leg::from_polar(10.0, 1.0, 1.0 + PI),
            Leg::from_polar(10.0, 0.5, 0.5 + PI),
        ];
        let o = engage(&legs, 1.0, 1.0, SurvivorTest::Radial);
        assert_eq!(o.first_kill.map(|k| k.0), Some(1));
    }

    #[test]
    fn two_radial_drones_at_right_angles() {
        // +-pi/2, radial: the turret kills one after pi/2, the other is then
        // directly behind, at distance r - pi/2, and needs r - pi/2 <= 1 + pi.
        let r_star = 1.0 + 1.5 * PI;
        for (r, win) in [(r_star - 1e-3, true), (r_star + 1e-3, false)] {
            let legs = [
                Leg::from_polar(r, PI / 2.0, -PI / 2.0),
                Leg::from_polar(r, -PI / 2.0, PI / 2.0),
            ];
            let m = drones_margin(&legs, 1.0, FirstTarget::BestResponse, SurvivorTest::Radial);
            assert_eq!(m > 0.0, win, "r = {r}, margin {m}");
        }
    }
}
