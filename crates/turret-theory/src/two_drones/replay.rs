//! A time-stepped replay of an engagement: the independent check of the
//! analytic model (kill roots, involute test) and the source of animations.
//!
//! Phase 1: both drones fly their first legs, the turret turns one way at
//! 1 rad/s; a drone dies when the aim-to-drone gap in the turn direction
//! (tracked by summing small bearing increments) reaches zero. Phase 2: the
//! survivor actually flies its escape (radially, or straight to the tangent
//! point away from the turret) while the turret chases it; for the reacting
//! survivor both chase directions are played. Nothing here calls the
//! analytic kill-time or involute functions.

use super::engagement::{FirstTarget, Leg, turret_options};
use super::escape::{SurvivorTest, wrap};
use nalgebra::Vector2;
use std::f64::consts::PI;

/// One recorded instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub t: f64,
    pub aim: f64,
    /// Drone positions; None once dead.
    pub drones: [Option<Vector2<f64>>; 2],
}

/// Result of one replayed engagement (one turret choice, one survivor chase).
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    pub drones_win: bool,
    /// (drone, time) of each death.
    pub deaths: Vec<(usize, f64)>,
    /// The step of the first kill: the aim and both drones' positions at
    /// that instant (the dead drone's where it died). None if no kill.
    pub first_kill: Option<Frame>,
    pub frames: Vec<Frame>,
}

struct Tracker {
    gap: f64,
    bearing: f64,
}

impl Tracker {
    fn new(p: Vector2<f64>, aim: f64, turn: f64) -> Self {
        let bearing = p.y.atan2(p.x);
        Self {
            gap: (turn * (bearing - aim)).rem_euclid(2.0 * PI),
            bearing,
        }
    }
    /// Advance by one step in which the aim turned `dt` in direction `turn`.
    fn step(&mut self, p: Vector2<f64>, turn: f64, dt: f64) -> bool {
        let b = p.y.atan2(p.x);
        self.gap += turn * wrap(b - self.bearing) - dt;
        self.bearing = b;
        self.gap <= 0.0
    }
}

/// Heading from p to the safety-circle tangent point on side `side`.
fn escape_heading(p: Vector2<f64>, v: f64, side: f64, test: SurvivorTest) -> f64 {
    let theta = p.y.atan2(p.x);
    match test {
        SurvivorTest::Radial => theta + PI,
        _ => theta + PI - side * (v / p.norm()).min(1.0).asin(),
    }
}

/// Replay against a turret whose first turn is `turn`; `chase` picks the
/// survivor-phase direction (+1 / -1 relative to the short way, see `replay`).
fn replay_one(
    legs: &[Leg; 2],
    v: f64,
    turn: f64,
    test: SurvivorTest,
    dt: f64,
    long_way: bool,
    every: usize,
) -> Replay {
    let mut frames = vec![];
    let mut deaths = vec![];
    let mut first_kill = None;
    let mut alive = [true, true];
    let mut trackers = [
        Tracker::new(legs[0].start, 0.0, turn),
        Tracker::new(legs[1].start, 0.0, turn),
    ];
    let (mut t, mut aim, mut k) = (0.0, 0.0, 0usize);
    let record = |frames: &mut Vec<Frame>, t: f64, aim: f64, pos: [Option<Vector2<f64>>; 2]| {
        frames.push(Frame {
            t,
            aim,
            drones: pos,
        });
    };
    let t_max = 6.0 * PI;
    // A tangent leg only grazes the safety circle; sampled every v dt its
    // closest point is within (v dt)^2 / (8 v) of it, far below this slack.
    let safe = v * (1.0 + 1e-7);
    // Phase 1.
    let mut survivor = None;
    while t < t_max {
        let pos = [legs[0].position(v, t), legs[1].position(v, t)];
        if k % every == 0 {
            record(
                &mut frames,
                t,
                aim,
                [
                    Some(pos[0]).filter(|_| alive[0]),
                    Some(pos[1]).filter(|_| alive[1]),
                ],
            );
        }
        if (0..2).any(|i| alive[i] && pos[i].norm() <= safe) {
            return Replay {
                drones_win: true,
                deaths,
                first_kill,
                frames,
            };
        }
        t += dt;
        aim += turn * dt;
        k += 1;
        for i in 0..2 {
            if alive[i] && trackers[i].step(legs[i].position(v, t), turn, dt) {
                alive[i] = false;
                deaths.push((i, t));
                first_kill.get_or_insert_with(|| Frame {
                    t,
                    aim,
                    drones: [0, 1].map(|j| Some(legs[j].position(v, t))),
                });
            }
        }
        if !alive[0] && !alive[1] {
            return Replay {
                drones_win: false,
                deaths,
                first_kill,
                frames,
            };
        }
        if let Some(i) = (0..2).find(|&i| alive[i] && !(alive[0] && alive[1])) {
            survivor = Some((i, legs[i].position(v, t)));
            break;
        }
    }
    let Some((i, mut p)) = survivor else {
        return Replay {
            drones_win: false,
            deaths,
            first_kill,
            frames,
        };
    };
    // Phase 2: the turret picks its chase direction, the survivor flees.
    let alpha = wrap(p.y.atan2(p.x) - aim);
    let short = if alpha >= 0.0 { 1.0 } else { -1.0 };
    let chase = match test {
        SurvivorTest::InvoluteOneWay => turn,
        _ if long_way => -short,
        _ => short,
    };
    let heading = escape_heading(p, v, chase, test);
    let step = v * dt * Vector2::new(heading.cos(), heading.sin());
    let mut tracker = Tracker::new(p, aim, chase);
    while t < t_max {
        if k % every == 0 {
            let mut pos = [None, None];
            pos[i] = Some(p);
            record(&mut frames, t, aim, pos);
        }
        if p.norm() <= safe {
            return Replay {
                drones_win: true,
                deaths,
                first_kill,
                frames,
            };
        }
        p += step;
        t += dt;
        aim += chase * dt;
        k += 1;
        if tracker.step(p, chase, dt) {
            deaths.push((i, t));
            return Replay {
                drones_win: false,
                deaths,
                first_kill,
                frames,
            };
        }
    }
    Replay {
        drones_win: false,
        deaths,
        first_kill,
        frames,
    }
}

/// Replay every turret choice allowed by `rule` (and, for the reacting
/// survivor, both chase directions); the drones win only if they win all.
/// Returns the first losing replay, or the last winning one.
pub fn replay(
    legs: &[Leg; 2],
    v: f64,
    rule: FirstTarget,
    test: SurvivorTest,
    dt: f64,
    every: usize,
) -> Replay {
    let chases: &[bool] = if test == SurvivorTest::InvoluteOneWay {
        &[false]
    } else {
        &[false, true]
    };
    let mut last = None;
    for turn in turret_options(rule, legs, v) {
        for &long_way in chases {
            let r = replay_one(legs, v, turn, test, dt, long_way, every.max(1));
            if !r.drones_win {
                return r;
            }
            last = Some(r);
        }
    }
    last.expect("at least one turret option")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::two_drones::strategies::{Family, Readings, TangentSide};

    /// The outcome of the replay flips from win to loss across each family's
    /// r_max, with the optimal parameters held fixed.
    fn flips(fam: Family, rd: &Readings, alpha1: f64) {
        let o = fam.optimum(rd, alpha1);
        let test = if fam == Family::Radial {
            SurvivorTest::Radial
        } else {
            rd.survivor
        };
        for (scale, win) in [(1.0 - 2e-3, true), (1.0 + 2e-3, false)] {
            let legs = fam.legs(rd, alpha1, o.r_max * scale, &o.x);
            let r = replay(&legs, rd.v, rd.first_target, test, 2e-4, usize::MAX);
            assert_eq!(
                r.drones_win,
                win,
                "{fam:?} alpha1 {alpha1} r {} deaths {:?}",
                o.r_max * scale,
                r.deaths
            );
        }
    }

    #[test]
    fn replay_flips_at_r_max_radial_and_hybrid() {
        let rd = Readings {
            first_target: FirstTarget::Nearest,
            ..Readings::default()
        };
        flips(Family::Radial, &rd, 1.0);
        flips(Family::Radial, &rd, 2.0);
        flips(Family::Hybrid, &rd, 1.0);
    }

    #[test]
    fn replay_flips_at_r_max_tangent_and_transition() {
        let rd = Readings {
            first_target: FirstTarget::Nearest,
            ..Readings::default()
        };
        let turret_side = Family::Tangent(TangentSide::TurretTurn);
        flips(turret_side, &rd, std::f64::consts::FRAC_PI_2);
        flips(turret_side, &rd, 2.0);
        flips(Family::Tangent(TangentSide::OwnBearing), &rd, 2.0);
        flips(Family::Transition, &rd, 1.45);
        flips(Family::Transition, &rd, 1.5);
    }

    /// The replay's first-kill frame: in the hybrid drone 2 is directly
    /// behind the aim when drone 1 dies (the closed form's pi, to about one
    /// step); radial drones at alpha1 = 2 (drone 2 at -alpha1, drone 1 killed
    /// on its start bearing) are 2 pi - 2 alpha1 off it, so the check can fail.
    #[test]
    fn first_kill_frame_puts_the_hybrid_drone2_behind_the_aim() {
        let rd = Readings {
            first_target: FirstTarget::Nearest,
            ..Readings::default()
        };
        let off_pi = |fam: Family, a: f64| {
            let o = fam.optimum(&rd, a);
            let legs = fam.legs(&rd, a, o.r_max, &o.x);
            let r = replay(&legs, rd.v, rd.first_target, rd.survivor, 2e-4, usize::MAX);
            let kill = r.first_kill.expect("a kill");
            assert_eq!(r.deaths[0].0, 0, "drone 1 dies first");
            assert_eq!(kill.t, r.deaths[0].1);
            let q = kill.drones[1].unwrap();
            PI - wrap(q.y.atan2(q.x) - kill.aim).abs()
        };
        for a in [0.3, 1.0, 1.4] {
            let d = off_pi(Family::Hybrid, a);
            assert!((0.0..=4e-4).contains(&d), "alpha1 {a}: {d}");
        }
        let radial = off_pi(Family::Radial, 2.0);
        assert!(
            (radial - (2.0 * PI - 4.0 - PI).abs()).abs() < 1e-3,
            "{radial}"
        );
    }
}
