//! The paper's four strategy families, each as r_max(alpha1).
//!
//! A family maps (alpha1, r, free parameters x) to the two drones' first legs;
//! r_max for fixed x is the root in r of the engagement margin (argmin
//! BrentRoot), and free parameters are maximised with argmin (BrentOpt in
//! 1-D, Nelder-Mead in 2-D). Geometry is mirrored by sigma = sign(alpha1), so
//! alpha1 -> -alpha1 gives the mirror-image engagement.
//!
//! Headings of free legs are parameterised as offsets from the drone's
//! inward radial direction, positive towards the side drone 1 flees to
//! (sigma side); reported headings are absolute (CCW from the initial aim).

use super::engagement::{FirstTarget, Leg, drones_margin, expected_first_turn};
use super::escape::{SurvivorTest, involute_radius, wrap};
use super::search::{find_root, largest_winning_radius, minimise_1d, nelder_mead};
use std::f64::consts::{FRAC_PI_2, PI};

/// Which safety-circle tangent point drone 2 flies to in the tangent family
/// (drone 1 always takes its own side, away from the aim). The paper names
/// eq. (tangentPoint) for both drones but does not say which side drone 2's
/// point is on; each reading is a closed-form plan, no search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TangentSide {
    /// The side of drone 2's own start bearing: eq. (tangentPoint) read
    /// literally, `beta = sign(alpha) acos(v / |p0|)`.
    OwnBearing,
    /// The side toward which the turret turns first, so drone 2 flies ahead
    /// of the turret (as Sec. II-C's hybrid text has drone 2 move "away from
    /// the turret's direction of motion"). For a best-responding turret,
    /// whose first turn is its reply to the legs, the side of the turn
    /// toward drone 1.
    TurretTurn,
}

impl TangentSide {
    /// Name of the reading, as in table columns.
    pub fn name(self) -> &'static str {
        match self {
            TangentSide::OwnBearing => "own_side",
            TangentSide::TurretTurn => "turret_side",
        }
    }
}

/// A strategy family of Sec. II-C.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// Both drones fly radially in; the survivor keeps flying radially.
    Radial,
    /// Both drones fly to a safety-circle tangent point, drone 2 on the
    /// given side (closed-form legs).
    Tangent(TangentSide),
    /// Drone 1 flies to its tangent point; drone 2's leg until the first kill
    /// is free (1 parameter, a heading grid refined by Brent): the
    /// independent check that no drone-2 leg beats the closed-form tangent.
    /// Not one of [`Family::ALL`], which every `r_max` row evaluates.
    TangentFreeLeg,
    /// Drone 1 on the stay-alive line (death angle from eq. (betaToStayAlive)),
    /// drone 2 starts opposite the death point and flies radially.
    Hybrid,
    /// Drone 2 at -alpha1; both headings free (2 parameters).
    Transition,
}

/// The readings under which a family is evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Readings {
    pub v: f64,
    pub first_target: FirstTarget,
    /// Test for the survivor of the first kill (the radial family always uses
    /// `SurvivorTest::Radial`, by definition).
    pub survivor: SurvivorTest,
    /// Upper end of the search bracket in r (must be a loss).
    pub r_hi: f64,
    /// Drone 2 headings on the free-leg family's grid over `[-pi/2, pi/2]`
    /// (inward radial +- pi/2) before Brent refines the best one. Near
    /// alpha1 = pi the basin of the best heading is narrow (about 0.018 rad
    /// wide at alpha1 = 3.14: the drones start 2 (pi - alpha1) apart and the
    /// decoy dies just before drone 2 reaches the circle), so the grid must
    /// be finer than the narrowest basin it is meant to find.
    pub free_leg_headings: usize,
}

impl Default for Readings {
    fn default() -> Self {
        Self {
            v: 1.0,
            first_target: FirstTarget::Drone1,
            survivor: SurvivorTest::Involute,
            r_hi: 12.0,
            free_leg_headings: 360,
        }
    }
}

/// A family's optimum at one alpha1.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    pub alpha1: f64,
    pub r_max: f64,
    /// Free parameters at the optimum (see [`Family`]).
    pub x: Vec<f64>,
    /// Absolute headings of the two first legs at r_max, and drone 2's start bearing.
    pub drone1_heading: f64,
    pub drone2_start: f64,
    pub drone2_heading: f64,
}

fn sigma(alpha1: f64) -> f64 {
    if alpha1 < 0.0 { -1.0 } else { 1.0 }
}

/// Drone 2's start bearing in the radial and tangent families: opposite drone
/// 1 below pi/2, its mirror image -alpha1 from pi/2 on (paper Sec. II-C).
pub fn paper_drone2_start(alpha1: f64) -> f64 {
    let s = sigma(alpha1);
    if alpha1.abs() < FRAC_PI_2 {
        wrap(alpha1 + s * PI)
    } else {
        -alpha1
    }
}

/// Heading from a start bearing to the tangent point on side `side` (+1 CCW).
pub fn tangent_heading(v: f64, r: f64, bearing: f64, side: f64) -> f64 {
    bearing + PI - side * (v / r).min(1.0).asin()
}

fn side_of(bearing: f64) -> f64 {
    if wrap(bearing) >= 0.0 { 1.0 } else { -1.0 }
}

/// The tangent family's legs with drone 2 starting at bearing `a2`: drone 1
/// to its own tangent point, drone 2 to the tangent point on `side`.
pub fn tangent_legs(rd: &Readings, alpha1: f64, a2: f64, r: f64, side: TangentSide) -> [Leg; 2] {
    let v = rd.v;
    let drone1 = Leg::from_polar(r, alpha1, tangent_heading(v, r, alpha1, sigma(alpha1)));
    let start2 = Leg::from_polar(r, a2, a2 + PI);
    let side2 = match side {
        TangentSide::OwnBearing => side_of(a2),
        TangentSide::TurretTurn => expected_first_turn(rd.first_target, &[drone1, start2], v),
    };
    [
        drone1,
        Leg::from_polar(r, a2, tangent_heading(v, r, a2, side2)),
    ]
}

/// The distance from the turret at which the second drone must be, directly
/// behind the aim when drone 1 dies, for the hybrid to be tight: the
/// single-drone escape radius at relative bearing pi under the survivor test.
pub fn behind_radius(v: f64, survivor: SurvivorTest) -> f64 {
    match survivor {
        SurvivorTest::Radial => v * (1.0 + PI),
        SurvivorTest::Involute | SurvivorTest::InvoluteOneWay => involute_radius(v, PI),
    }
}

/// Drone 1's death angle beta (from the initial aim, on its own side) on the
/// stay-alive line, from alpha1 = beta - asin(1 / (R / (v beta) + 1)), where R
/// is the radius that stands in the paper's equation for r_perp.
pub fn stay_alive_beta(alpha1: f64, v: f64, radius: f64) -> f64 {
    let a = alpha1.abs();
    if a == 0.0 {
        // Drone 1 starts on the aim ray and dies at once.
        return 0.0;
    }
    // f(a) < 0 < f(a + pi/2): the root is bracketed for every a > 0.
    let f = |b: f64| b - (1.0 / (radius / (v * b) + 1.0)).asin() - a;
    find_root(&f, a, a + FRAC_PI_2, 1e-14).expect("stay-alive equation is bracketed")
}

/// The hybrid's r_max in closed form: drone 1 dies at time beta, drone 2 has
/// then flown v beta inwards and sits behind the aim at R.
pub fn hybrid_r_max_closed_form(alpha1: f64, v: f64, radius: f64) -> f64 {
    v * stay_alive_beta(alpha1, v, radius) + radius
}

/// alpha1 at which the hybrid's drone 2 start (pi + beta) is as close to the
/// aim as drone 1 (beta + pi = 2 pi - alpha1).
pub fn hybrid_limit(v: f64, radius: f64) -> f64 {
    let f = |a: f64| stay_alive_beta(a, v, radius) + a - PI;
    find_root(&f, 1e-6, FRAC_PI_2, 1e-14).expect("hybrid limit is bracketed")
}

/// Drone 2's escape radius when it starts `2 pi - |alpha1|` ahead of a
/// turret that keeps turning towards drone 1, and flees ahead of it on its
/// tangent: the one-drone involute continued past `gamma_max` to that gap,
/// `v sqrt(1 + g^2)` with `g - atan g = 2 pi - |alpha1|`. Drone 1 only has to
/// keep the turret turning that way long enough. For alpha1 >= ~1.46 this is
/// the tangent and transition families' r_max (at pi/2 it is r_perp).
pub fn continued_involute_r_max(v: f64, alpha1: f64) -> f64 {
    involute_radius(v, 2.0 * PI - alpha1.abs())
}

impl Family {
    /// The families every `r_max` row evaluates (the free-leg check is run
    /// where the stage asks for it).
    pub const ALL: [Family; 5] = [
        Family::Radial,
        Family::Tangent(TangentSide::OwnBearing),
        Family::Tangent(TangentSide::TurretTurn),
        Family::Hybrid,
        Family::Transition,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Family::Radial => "radial",
            Family::Tangent(TangentSide::OwnBearing) => "tangent_own_side",
            Family::Tangent(TangentSide::TurretTurn) => "tangent_turret_side",
            Family::TangentFreeLeg => "tangent_free_leg",
            Family::Hybrid => "hybrid",
            Family::Transition => "transition",
        }
    }

    fn survivor(self, rd: &Readings) -> SurvivorTest {
        if self == Family::Radial {
            SurvivorTest::Radial
        } else {
            rd.survivor
        }
    }

    /// The two first legs for start radius r and free parameters x.
    pub fn legs(self, rd: &Readings, alpha1: f64, r: f64, x: &[f64]) -> [Leg; 2] {
        let (v, s) = (rd.v, sigma(alpha1));
        let inward = |b: f64| b + PI;
        match self {
            Family::Radial => {
                let a2 = paper_drone2_start(alpha1);
                [
                    Leg::from_polar(r, alpha1, inward(alpha1)),
                    Leg::from_polar(r, a2, inward(a2)),
                ]
            }
            Family::Tangent(side) => tangent_legs(rd, alpha1, paper_drone2_start(alpha1), r, side),
            Family::TangentFreeLeg => {
                let a2 = paper_drone2_start(alpha1);
                [
                    Leg::from_polar(r, alpha1, tangent_heading(v, r, alpha1, s)),
                    Leg::from_polar(r, a2, inward(a2) + s * x[0]),
                ]
            }
            Family::Hybrid => {
                let beta = s * stay_alive_beta(alpha1, v, behind_radius(v, rd.survivor));
                [
                    Leg::from_polar(r, alpha1, beta + s * FRAC_PI_2),
                    Leg::from_polar(r, beta + PI, inward(beta + PI)),
                ]
            }
            Family::Transition => [
                Leg::from_polar(r, alpha1, inward(alpha1) + s * x[0]),
                Leg::from_polar(r, -alpha1, inward(-alpha1) + s * x[1]),
            ],
        }
    }

    /// r_max for fixed free parameters (v if the drones lose everywhere).
    pub fn r_max_at(self, rd: &Readings, alpha1: f64, x: &[f64]) -> f64 {
        let test = self.survivor(rd);
        let margin =
            |r: f64| drones_margin(&self.legs(rd, alpha1, r, x), rd.v, rd.first_target, test);
        largest_winning_radius(&margin, rd.v, rd.r_hi).unwrap_or(rd.v)
    }

    /// The family's best r_max at alpha1 over its free parameters.
    pub fn optimum(self, rd: &Readings, alpha1: f64) -> Optimum {
        let x = match self {
            Family::Radial | Family::Tangent(_) | Family::Hybrid => vec![],
            Family::TangentFreeLeg => {
                // A grid finer than the narrowest basin (see
                // `Readings::free_leg_headings`), then Brent's minimiser
                // within one step of the best grid heading.
                let neg = |o: f64| -self.r_max_at(rd, alpha1, &[o]);
                let n = rd.free_leg_headings.max(2);
                let h = PI / n as f64;
                let (k, best) = (0..=n)
                    .map(|k| (k, neg(-FRAC_PI_2 + h * k as f64)))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .unwrap();
                let centre = -FRAC_PI_2 + h * k as f64;
                let (o, f) = minimise_1d(&neg, centre - h, centre + h, 1e-9);
                vec![if f <= best { o } else { centre }]
            }
            Family::Transition => {
                let neg = |p: &[f64]| -self.r_max_at(rd, alpha1, p);
                self.transition_starts(rd, alpha1)
                    .into_iter()
                    .map(|x0| nelder_mead(&neg, &x0, 0.15, 400, 1e-12))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .map(|(x, _)| x)
                    .unwrap()
            }
        };
        self.optimum_at(rd, alpha1, x)
    }

    /// The family's plan at alpha1 with parameters `x`, as an [`Optimum`].
    pub fn optimum_at(self, rd: &Readings, alpha1: f64, x: Vec<f64>) -> Optimum {
        let r_max = self.r_max_at(rd, alpha1, &x);
        let legs = self.legs(rd, alpha1, r_max, &x);
        Optimum {
            alpha1,
            r_max,
            x,
            drone1_heading: wrap(legs[0].heading),
            drone2_start: wrap(legs[1].bearing(rd.v, 0.0)),
            drone2_heading: wrap(legs[1].heading),
        }
    }

    /// Starting points for the transition search: the stay-alive heading and
    /// the tangent heading for drone 1, drone 2 radial or towards its side.
    fn transition_starts(self, rd: &Readings, alpha1: f64) -> Vec<Vec<f64>> {
        let stay = stay_alive_offset(alpha1, rd.v, behind_radius(rd.v, rd.survivor));
        let tangent = tangent_offset(rd.v, 6.0 * rd.v); // at a typical r
        let mut starts = vec![];
        for o1 in [stay, 0.5 * (stay + tangent), tangent] {
            for o2 in [-0.3, 0.0, 0.3] {
                starts.push(vec![o1, o2]);
            }
        }
        starts
    }
}

/// Drone 1's heading on the stay-alive line (eq. (betaToStayAlive) with
/// `radius` for R), as the transition family's offset from its inward
/// radial: `beta - |alpha1| - pi/2`.
pub fn stay_alive_offset(alpha1: f64, v: f64, radius: f64) -> f64 {
    stay_alive_beta(alpha1, v, radius) - alpha1.abs() - FRAC_PI_2
}

/// Drone 1's heading to its own tangent meet point from radius `r`, as the
/// transition family's offset from its inward radial: `-asin(v / r)`.
pub fn tangent_offset(v: f64, r: f64) -> f64 {
    -(v / r).min(1.0).asin()
}

/// Drone 1's absolute heading for a transition offset `x0` at `alpha1`.
pub fn transition_drone1_heading(alpha1: f64, x0: f64) -> f64 {
    wrap(alpha1 + PI + sigma(alpha1) * x0)
}

/// The transition family at alpha1 with drone 1's absolute heading fixed at
/// `heading` (as the paper prints one): drone 2's heading offset maximised,
/// a grid of `HEADING_GRID` offsets on (-pi, pi] refined by Brent around
/// the best.
pub fn transition_at_heading(rd: &Readings, alpha1: f64, heading: f64) -> Optimum {
    let s = sigma(alpha1);
    let x0 = s * wrap(heading - alpha1 - PI);
    let neg = |x1: f64| -Family::Transition.r_max_at(rd, alpha1, &[x0, x1]);
    let h = 2.0 * PI / HEADING_GRID as f64;
    let centre = (1..=HEADING_GRID)
        .map(|k| -PI + h * k as f64)
        .min_by(|a, b| neg(*a).total_cmp(&neg(*b)))
        .expect("a non-empty grid");
    let (x1, f) = minimise_1d(&neg, centre - h, centre + h, 1e-9);
    let x1 = if f <= neg(centre) { x1 } else { centre };
    Family::Transition.optimum_at(rd, alpha1, vec![x0, x1])
}

/// Drone 2 heading offsets on the grid of [`transition_at_heading`].
const HEADING_GRID: usize = 72;

/// The transition family's best point over alpha1 in [lo, hi] (BrentOpt on
/// alpha1 of the 2-D optimum).
pub fn transition_peak(rd: &Readings, lo: f64, hi: f64) -> Optimum {
    let neg = |a: f64| -Family::Transition.optimum(rd, a).r_max;
    let (a, _) = minimise_1d(&neg, lo, hi, 1e-6);
    Family::Transition.optimum(rd, a)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rd() -> Readings {
        Readings::default()
    }

    #[test]
    fn radial_family_matches_its_closed_form() {
        // Opposite placement below pi/2: the turret covers alpha1 + pi;
        // mirror placement above: 2 pi - alpha1. r_max = v (1 + cover).
        for &a in &[0.3, 1.0, FRAC_PI_2, 2.0, 2.8, PI] {
            let cover = if a < FRAC_PI_2 { PI + a } else { 2.0 * PI - a };
            let o = Family::Radial.optimum(&rd(), a);
            assert!(
                (o.r_max - (1.0 + cover)).abs() < 1e-7,
                "alpha1 {a}: {}",
                o.r_max
            );
        }
        let best = Family::Radial.optimum(&rd(), FRAC_PI_2).r_max;
        assert!((best - (1.0 + 1.5 * PI)).abs() < 1e-7);
    }

    #[test]
    fn families_are_mirror_symmetric() {
        for fam in [
            Family::Radial,
            Family::Tangent(TangentSide::OwnBearing),
            Family::Tangent(TangentSide::TurretTurn),
            Family::Hybrid,
            Family::TangentFreeLeg,
        ] {
            for &a in &[0.7, 1.3, 2.2] {
                let p = fam.optimum(&rd(), a).r_max;
                let m = fam.optimum(&rd(), -a).r_max;
                assert!((p - m).abs() < 1e-6, "{fam:?} at {a}: {p} vs {m}");
            }
        }
    }

    #[test]
    fn hybrid_engagement_root_equals_closed_form() {
        let r = behind_radius(1.0, SurvivorTest::Involute);
        for &a in &[0.2, 0.8, 1.2, 1.4] {
            let closed = hybrid_r_max_closed_form(a, 1.0, r);
            let o = Family::Hybrid.optimum(&rd(), a);
            assert!(
                (o.r_max - closed).abs() < 1e-6,
                "alpha1 {a}: {} vs {closed}",
                o.r_max
            );
        }
    }

    #[test]
    fn hybrid_limit_depends_on_the_radius_in_the_stay_alive_equation() {
        let l_inv = hybrid_limit(1.0, behind_radius(1.0, SurvivorTest::Involute));
        let l_rad = hybrid_limit(1.0, behind_radius(1.0, SurvivorTest::Radial));
        assert!(l_inv > l_rad);
        // At the limit the two drones start equally far (in angle) from the aim.
        let beta = stay_alive_beta(l_inv, 1.0, behind_radius(1.0, SurvivorTest::Involute));
        assert!((beta + PI - (2.0 * PI - l_inv)).abs() < 1e-9);
    }

    /// At the transition optimum drone 2 ends exactly behind the aim at the
    /// one-drone escape radius: the structure the paper describes.
    #[test]
    fn transition_optimum_puts_drone2_behind_the_aim() {
        use crate::two_drones::engagement::engage;
        let rd = Readings {
            first_target: FirstTarget::Nearest,
            ..Readings::default()
        };
        let o = Family::Transition.optimum(&rd, 1.45);
        let legs = Family::Transition.legs(&rd, 1.45, o.r_max, &o.x);
        let out = engage(&legs, 1.0, 1.0, SurvivorTest::Involute);
        let (d, alpha) = out.survivor.expect("drone 1 dies first");
        assert_eq!(out.first_kill.map(|k| k.0), Some(0));
        assert!((alpha.abs() - PI).abs() < 1e-4, "alpha' = {alpha}");
        assert!((d - behind_radius(1.0, SurvivorTest::Involute)).abs() < 1e-6);
    }

    /// Drone 2 flying to the tangent point on its own side does worse at
    /// pi/2 than on the side of the turret's first turn.
    #[test]
    fn the_turret_side_beats_the_own_side_at_pi_over_2() {
        let own = Family::Tangent(TangentSide::OwnBearing).optimum(&rd(), FRAC_PI_2);
        let turret = Family::Tangent(TangentSide::TurretTurn).optimum(&rd(), FRAC_PI_2);
        assert!(
            turret.r_max > own.r_max + 0.05,
            "{} vs {}",
            turret.r_max,
            own.r_max
        );
        // Drone 2 starts at -pi/2: its own side is clockwise, the turret's
        // first turn (towards drone 1) counter-clockwise.
        let inward = wrap(-FRAC_PI_2 + PI);
        assert!(wrap(own.drone2_heading - inward) > 0.0);
        assert!(wrap(turret.drone2_heading - inward) < 0.0);
    }

    /// Fixing drone 1's heading at the transition optimum's own heading and
    /// re-optimising drone 2 gives the optimum back; a heading 0.25 rad off
    /// gives less.
    #[test]
    fn transition_at_its_own_heading_is_the_optimum() {
        let rd = Readings {
            first_target: FirstTarget::Nearest,
            ..Readings::default()
        };
        let a = 1.4487;
        let o = Family::Transition.optimum(&rd, a);
        let at = transition_at_heading(&rd, a, o.drone1_heading);
        assert!(
            (at.r_max - o.r_max).abs() < 1e-7,
            "{} vs {}",
            at.r_max,
            o.r_max
        );
        assert!(wrap(at.drone1_heading - o.drone1_heading).abs() < 1e-9);
        let off = transition_at_heading(&rd, a, o.drone1_heading + 0.25);
        assert!(off.r_max < o.r_max - 1e-4, "{} vs {}", off.r_max, o.r_max);
    }

    /// The free-leg search is the independent check of the turret-side
    /// tangent (a closed-form plan): at every alpha1 it finds nothing better
    /// and reaches it, at the heading of the turret-side tangent leg.
    #[test]
    fn free_leg_search_finds_the_turret_side_tangent() {
        let rd = Readings {
            first_target: FirstTarget::Nearest,
            r_hi: 8.0,
            ..Readings::default()
        };
        for &a in &[0.5, 1.0, 1.5, FRAC_PI_2, 2.0, 2.5, 2.6] {
            let free = Family::TangentFreeLeg.optimum(&rd, a);
            let closed = Family::Tangent(TangentSide::TurretTurn).optimum(&rd, a);
            assert!(
                free.r_max <= closed.r_max + 1e-9,
                "alpha1 {a}: {} > {}",
                free.r_max,
                closed.r_max
            );
            assert!(
                free.r_max >= closed.r_max - 1e-7,
                "alpha1 {a}: {} < {}",
                free.r_max,
                closed.r_max
            );
            assert!(
                wrap(free.drone2_heading - closed.drone2_heading).abs() < 1e-4,
                "alpha1 {a}"
            );
        }
    }

    /// The free-leg search against the closed form on all of [pi/2, pi],
    /// including the samples next to pi where its basin is narrowest (3.09,
    /// 3.10, 3.14). Near pi the drones start almost together and the decoy
    /// dies just before drone 2 touches the circle: a tangent leg that the
    /// floating-point circle test let miss, or a heading grid coarser than
    /// the basin, made the search fall back to drone 1's lone escape radius.
    #[test]
    #[allow(clippy::approx_constant)] // 3.14 is a sample just below pi, not pi
    fn free_leg_search_reaches_the_continued_involute_up_to_pi() {
        let rd = Readings {
            first_target: FirstTarget::Nearest,
            r_hi: 8.0,
            ..Readings::default()
        };
        let grid = (0..=15).map(|i| FRAC_PI_2 + (PI - FRAC_PI_2) * i as f64 / 15.0);
        for a in grid.chain([3.09, 3.10, 3.14]) {
            let closed = continued_involute_r_max(1.0, a);
            for fam in [
                Family::TangentFreeLeg,
                Family::Tangent(TangentSide::TurretTurn),
            ] {
                let r = fam.optimum(&rd, a).r_max;
                assert!(
                    (r - closed).abs() < 1e-6,
                    "{fam:?} alpha1 {a}: {r} vs {closed}"
                );
            }
        }
    }

    /// Closed-form check of the tangent family: from pi/2 on, its r_max is
    /// the continued-involute radius of drone 2 (r_perp at pi/2); the
    /// transition family reaches it from alpha1 ~ 1.46 on.
    #[test]
    fn tangent_family_equals_the_continued_involute() {
        let rd = Readings {
            first_target: FirstTarget::Nearest,
            ..Readings::default()
        };
        for &(fam, a) in &[
            (Family::Transition, 1.5),
            (Family::Tangent(TangentSide::TurretTurn), FRAC_PI_2),
            (Family::Tangent(TangentSide::TurretTurn), 2.0),
            (Family::Tangent(TangentSide::TurretTurn), 2.7),
        ] {
            let r = fam.optimum(&rd, a).r_max;
            let closed = continued_involute_r_max(1.0, a);
            assert!((r - closed).abs() < 1e-6, "alpha1 {a}: {r} vs {closed}");
        }
        // Below ~1.46 drone 1 cannot keep the turret busy long enough.
        let t = Family::Transition.optimum(&rd, 1.45).r_max;
        assert!(t < continued_involute_r_max(1.0, 1.45) - 1e-3);
    }

    /// The ends of the transition heading as offsets: the stay-alive offset
    /// is the hybrid's drone-1 heading, the tangent offset the tangent
    /// family's, each turned back into an absolute heading.
    #[test]
    fn transition_offsets_are_the_hybrid_and_tangent_headings() {
        let rd = rd();
        for a in [0.6, 1.2, 1.45] {
            let r = 6.0;
            let stay = stay_alive_offset(a, 1.0, behind_radius(1.0, rd.survivor));
            let hybrid = Family::Hybrid.legs(&rd, a, r, &[])[0].heading;
            assert!(wrap(transition_drone1_heading(a, stay) - hybrid).abs() < 1e-12);
            let tangent = tangent_heading(1.0, r, a, 1.0);
            let x0 = tangent_offset(1.0, r);
            assert!(wrap(transition_drone1_heading(a, x0) - tangent).abs() < 1e-12);
            // Mirrored geometry: the same offsets give the mirrored headings.
            assert!(wrap(transition_drone1_heading(-a, x0) + tangent).abs() < 1e-12);
        }
    }
}
