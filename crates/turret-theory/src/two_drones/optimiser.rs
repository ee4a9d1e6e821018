//! The general optimiser: an independent check on the strategy families.
//!
//! Free: drone 1's heading, drone 2's start bearing and heading (3 numbers);
//! the turret replies per [`FirstTarget`]; r_max for fixed parameters is the
//! BrentRoot of the engagement margin and the parameters are maximised by
//! multi-start Nelder-Mead (argmin), seeded at every family's optimum and at
//! a few placements of drone 2. Because the families are special cases, its
//! curve must lie on or above theirs.
//!
//! [`Reaction`] states whether the drones may choose their legs after seeing
//! the turret's initial turn (their start points are fixed before it).

use super::engagement::{FirstTarget, Leg, drones_margin, engage, turret_options};
use super::escape::wrap;
use super::search::{largest_winning_radius, nelder_mead};
use super::strategies::{Family, Readings};
use std::f64::consts::PI;

/// Whether the drones see the turret's first turn before choosing their legs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reaction {
    /// Legs are fixed at the start: the turret replies to them.
    Fixed,
    /// Legs are chosen after the turn direction is known (start points are not).
    SeeTurn,
}

/// Parameters: x = [drone 1 heading offset from inward radial, drone 2
/// start bearing, drone 2 heading offset], mirrored by sign(alpha1).
pub fn general_legs(alpha1: f64, r: f64, x: &[f64]) -> [Leg; 2] {
    let s = if alpha1 < 0.0 { -1.0 } else { 1.0 };
    let a2 = s * x[1];
    [
        Leg::from_polar(r, alpha1, alpha1 + PI + s * x[0]),
        Leg::from_polar(r, a2, a2 + PI + s * x[2]),
    ]
}

/// The general parameters that reproduce a family optimum's legs.
pub fn params_of(alpha1: f64, legs: &[Leg; 2], v: f64) -> Vec<f64> {
    let s = if alpha1 < 0.0 { -1.0 } else { 1.0 };
    let a2 = legs[1].bearing(v, 0.0);
    vec![
        s * wrap(legs[0].heading - alpha1 - PI),
        s * wrap(a2),
        s * wrap(legs[1].heading - a2 - PI),
    ]
}

fn r_max_for(rd: &Readings, alpha1: f64, x: &[f64], turns: Option<f64>) -> f64 {
    let margin = |r: f64| {
        let legs = general_legs(alpha1, r, x);
        match turns {
            Some(t) => engage(&legs, rd.v, t, rd.survivor).margin,
            None => drones_margin(&legs, rd.v, rd.first_target, rd.survivor),
        }
    };
    largest_winning_radius(&margin, rd.v, rd.r_hi).unwrap_or(rd.v)
}

/// The general optimum at alpha1: (r_max, parameters).
pub fn general_optimum(rd: &Readings, alpha1: f64, reaction: Reaction) -> (f64, Vec<f64>) {
    let starts = seeds(rd, alpha1);
    let best_of = |f: &dyn Fn(&[f64]) -> f64| {
        starts
            .iter()
            .map(|x0| nelder_mead(f, x0, 0.1, 300, 1e-12))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap()
    };
    match reaction {
        Reaction::Fixed => {
            let (x, f) = best_of(&|x| -r_max_for(rd, alpha1, x, None));
            (-f, x)
        }
        Reaction::SeeTurn => {
            // Drone 2's start serves every turn; the headings may differ per
            // turn. Nelder-Mead over [a2, (h1, h2) for each turn] maximises
            // the worst turn's r_max.
            let n = if rd.first_target == FirstTarget::BestResponse {
                2
            } else {
                1
            };
            let unpack = |y: &[f64], k: usize| [y[1 + 2 * k], y[0], y[2 + 2 * k]];
            let f = |y: &[f64]| {
                let turns = see_turn_options(rd, alpha1, y[0]);
                -(0..n)
                    .map(|k| r_max_for(rd, alpha1, &unpack(y, k), Some(turns[k])))
                    .fold(f64::INFINITY, f64::min)
            };
            // Seeds: each start's headings for every turn, and for the other
            // turn also the mirror-swapped headings (drone 2 taking drone 1's
            // role), which is exact when drone 2 starts at -alpha1.
            let mut seeds_y = vec![];
            for x0 in &starts {
                for swap in [false, true] {
                    let mut y0 = vec![x0[1]];
                    for k in 0..n {
                        if swap && k > 0 {
                            y0.extend([-x0[2], -x0[0]]);
                        } else {
                            y0.extend([x0[0], x0[2]]);
                        }
                    }
                    seeds_y.push(y0);
                }
            }
            let best = seeds_y
                .iter()
                .map(|y0| nelder_mead(&f, y0, 0.1, 600, 1e-12))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            (-best.1, unpack(&best.0, 0).to_vec())
        }
    }
}

/// The first turns the turret may take; with `SeeTurn` the drones face each
/// of them with their own headings. Only the start bearings matter to the
/// rule, so any radius and headings will do for the probe legs.
fn see_turn_options(rd: &Readings, alpha1: f64, drone2_start: f64) -> Vec<f64> {
    match rd.first_target {
        FirstTarget::BestResponse => vec![1.0, -1.0],
        rule => turret_options(
            rule,
            &general_legs(alpha1, rd.r_hi, &[0.0, drone2_start, 0.0]),
            rd.v,
        ),
    }
}

/// Nelder-Mead seeds: every family's optimum plus drone 2 opposite, mirrored
/// and behind, flying radially.
fn seeds(rd: &Readings, alpha1: f64) -> Vec<Vec<f64>> {
    let a = alpha1.abs();
    let mut out: Vec<Vec<f64>> = Family::ALL
        .iter()
        .map(|f| {
            let o = f.optimum(rd, alpha1);
            params_of(alpha1, &f.legs(rd, alpha1, o.r_max, &o.x), rd.v)
        })
        .collect();
    for a2 in [wrap(a + PI), -a, PI] {
        out.push(vec![-0.5, a2, 0.0]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_round_trip_family_legs() {
        let rd = Readings::default();
        for &a in &[0.9, -0.9, 2.0] {
            let o = Family::Transition.optimum(&rd, a);
            let legs = Family::Transition.legs(&rd, a, o.r_max, &o.x);
            let back = general_legs(a, o.r_max, &params_of(a, &legs, 1.0));
            for k in 0..2 {
                assert!((back[k].start - legs[k].start).norm() < 1e-9);
                assert!(wrap(back[k].heading - legs[k].heading).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn general_optimum_dominates_the_families() {
        let rd = Readings {
            first_target: FirstTarget::Nearest,
            ..Readings::default()
        };
        for &a in &[1.0, 2.0] {
            let (g, _) = general_optimum(&rd, a, Reaction::Fixed);
            for f in Family::ALL {
                let r = f.optimum(&rd, a).r_max;
                assert!(g >= r - 1e-6, "{f:?} at {a}: family {r} above general {g}");
            }
        }
    }

    /// Drones that see the turret's first turn do at least as well as with
    /// fixed legs, and against a best-responding turret they recover the
    /// nearest-first value (they mirror their plan to the turn).
    #[test]
    fn seeing_the_turn_recovers_the_nearest_first_value() {
        let br = Readings {
            first_target: FirstTarget::BestResponse,
            ..Readings::default()
        };
        let near = Readings {
            first_target: FirstTarget::Nearest,
            ..Readings::default()
        };
        let a = 1.0;
        let (fixed, _) = general_optimum(&br, a, Reaction::Fixed);
        let (see, _) = general_optimum(&br, a, Reaction::SeeTurn);
        let hybrid = Family::Hybrid.optimum(&near, a).r_max;
        assert!(see >= fixed - 1e-9, "{see} < {fixed}");
        assert!((see - hybrid).abs() < 1e-5, "{see} vs hybrid {hybrid}");
    }
}
