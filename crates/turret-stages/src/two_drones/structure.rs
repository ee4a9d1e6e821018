//! The structure of the optimal plans that Sec. II-C describes in words:
//! where drone 1's transition heading lies between its two ends, whether the
//! transition is the best family on all of [hybrid limit, pi/2] (with a
//! brute-force grid of its headings as the cross-check), and where drone 2
//! is, in the time-stepped replay, when the hybrid's drone 1 dies.

use std::f64::consts::{FRAC_PI_2, PI};

use turret_numeric::angle::wrap_angle_atan2 as wrap;
use turret_pipeline::prelude::*;
use turret_theory::two_drones::{
    replay::replay,
    strategies::{
        Family, Optimum, Readings, stay_alive_offset, tangent_offset, transition_at_heading,
        transition_drone1_heading,
    },
};

use super::params::Params;

/// Drone 1's heading at the transition maximum against its two ends, for one
/// radius read into eq. (betaToStayAlive). Offsets are from drone 1's inward
/// radial, positive away from the aim (the transition family's `x[0]`).
pub struct HeadingBetween {
    /// The candidate for R (the `stay_alive` row's key).
    pub reading: &'static str,
    pub radius: f64,
    pub stay_offset: f64,
    pub optimum_offset: f64,
    pub tangent_offset: f64,
    /// The plan with drone 1 held at each end heading, drone 2 re-optimised.
    pub at_stay: Optimum,
    pub at_tangent: Optimum,
}

impl HeadingBetween {
    /// Whether the optimum's offset lies strictly between the two ends.
    pub fn ordered(&self) -> bool {
        let (lo, hi) = if self.stay_offset < self.tangent_offset {
            (self.stay_offset, self.tangent_offset)
        } else {
            (self.tangent_offset, self.stay_offset)
        };
        lo < self.optimum_offset && self.optimum_offset < hi
    }
    /// How far below the optimum each end heading gets (r_max, in r's units).
    pub fn drops(&self, peak: &Optimum) -> (f64, f64) {
        (
            peak.r_max - self.at_stay.r_max,
            peak.r_max - self.at_tangent.r_max,
        )
    }
}

/// The transition maximum's heading against the stay-alive heading for each
/// `(reading, R)` and the tangent heading at its r_max; parallel over R.
pub fn heading_between(
    rd: &Readings,
    peak: &Optimum,
    radii: &[(&'static str, f64)],
    ctx: &ComputeContext,
) -> Vec<HeadingBetween> {
    let a = peak.alpha1;
    let tangent = tangent_offset(rd.v, peak.r_max);
    let at_tangent = transition_at_heading(rd, a, transition_drone1_heading(a, tangent));
    ctx.par_map(radii, "transition heading ends", |&(reading, radius)| {
        let stay = stay_alive_offset(a, rd.v, radius);
        HeadingBetween {
            reading,
            radius,
            stay_offset: stay,
            optimum_offset: peak.x[0],
            tangent_offset: tangent,
            at_stay: transition_at_heading(rd, a, transition_drone1_heading(a, stay)),
            at_tangent: at_tangent.clone(),
        }
    })
}

/// The transition's Nelder-Mead optimum at one alpha1 against a brute-force
/// grid of both heading offsets on (-pi, pi] (r_max in v).
pub struct BruteCheck {
    pub alpha1: f64,
    pub nelder_mead: f64,
    pub grid_best: f64,
    /// The grid's best offsets (drone 1, drone 2).
    pub grid_x: [f64; 2],
}

impl BruteCheck {
    /// How far the grid gets above the optimiser (it must not, beyond ties).
    pub fn excess(&self) -> f64 {
        self.grid_best - self.nelder_mead
    }
}

/// The families' r_max at pi/2 (the interval's end, which the r_max grid
/// does not hit) and the brute-force grids.
pub struct TransitionCheck {
    /// r_max / v per family at pi/2, in `Family::ALL` order.
    pub at_pi_2: Vec<f64>,
    pub brute: Vec<BruteCheck>,
}

/// The families at pi/2 and the brute-force grid at every
/// `transition_check_alphas` entry; parallel over alpha1.
pub fn transition_check(p: &Params, ctx: &ComputeContext) -> TransitionCheck {
    let rd = p.readings();
    let n = p.transition_check_headings;
    let brute = ctx.par_map(&p.transition_check_alphas, "transition brute force", |&a| {
        let step = 2.0 * PI / n as f64;
        let offset = |k: usize| -PI + step * (k + 1) as f64;
        let (grid_best, grid_x) = (0..n * n)
            .map(|k| {
                let x = [offset(k / n), offset(k % n)];
                (Family::Transition.r_max_at(&rd, a, &x), x)
            })
            .fold(
                (f64::NEG_INFINITY, [0.0; 2]),
                |m, y| {
                    if y.0 > m.0 { y } else { m }
                },
            );
        BruteCheck {
            alpha1: a,
            nelder_mead: Family::Transition.optimum(&rd, a).r_max / p.v,
            grid_best: grid_best / p.v,
            grid_x,
        }
    });
    let at_pi_2 = ctx.par_map(&Family::ALL, "families at pi/2", |f| {
        f.optimum(&rd, FRAC_PI_2).r_max / p.v
    });
    TransitionCheck { at_pi_2, brute }
}

/// The hybrid replayed at its r_max at one alpha1: the instant drone 1 dies.
pub struct Behind {
    pub alpha1: f64,
    pub r_max: f64,
    /// The drone killed first (1 or 2) and when.
    pub first_dead: usize,
    pub death_time: f64,
    pub aim: f64,
    pub drone2_bearing: f64,
    /// pi - |angle between the aim and drone 2's bearing| (rad, >= 0).
    pub off_pi: f64,
}

/// The hybrid at every `behind_alphas` entry, replayed time-stepped at its
/// r_max (`replay_dt`): nothing but its legs comes from the closed form.
pub fn behind(p: &Params, ctx: &ComputeContext) -> anyhow::Result<Vec<Behind>> {
    let rd = p.readings();
    ctx.par_map(&p.behind_alphas, "hybrid replays at r_max", |&a| {
        let o = Family::Hybrid.optimum(&rd, a);
        let legs = Family::Hybrid.legs(&rd, a, o.r_max, &o.x);
        let play = replay(
            &legs,
            rd.v,
            rd.first_target,
            rd.survivor,
            p.replay_dt,
            usize::MAX,
        );
        let (Some(kill), Some(&(dead, t))) = (play.first_kill, play.deaths.first()) else {
            anyhow::bail!("the hybrid replay at alpha1 = {a} ends without a kill");
        };
        let q = kill.drones[1].expect("both drones are placed at the first kill");
        let bearing = q.y.atan2(q.x);
        Ok(Behind {
            alpha1: a,
            r_max: o.r_max / p.v,
            first_dead: dead + 1,
            death_time: t,
            aim: wrap(kill.aim),
            drone2_bearing: bearing,
            off_pi: PI - wrap(bearing - kill.aim).abs(),
        })
    })
    .into_iter()
    .collect()
}
