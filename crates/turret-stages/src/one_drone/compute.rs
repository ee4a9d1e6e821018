//! Everything `one-drone` computes: boundary samples, gamma_max, areas and
//! behind radii, the random-start cross-check of the analytic tangent escape
//! against the time-stepped simulation, and the curves and engagements that
//! the figure and the recording draw.

use std::f64::consts::PI;

use nalgebra::Vector2;
use rand::RngExt;
use turret_pipeline::prelude::*;
use turret_theory::one_drone as od;

use super::params::Params;

pub struct Results {
    pub gamma_max: f64,
    pub boundaries: Boundaries,
    pub escapes: Vec<EscapeRow>,
    pub check: CrossCheck,
    pub summary: Summary,
    pub curves: Curves,
    /// The example escape of the figure.
    pub figure_escape: RecordedStart,
    /// The animated engagements of the recording, in `recorded_starts` order.
    pub engagements: Vec<Engagement>,
    /// The direct searches behind the Sec. II-A rows (no closed form inside).
    pub searches: DirectSearches,
}

/// Sec. II-A recomputed by direct search and simulation, beside the closed forms.
pub struct DirectSearches {
    /// Safety radius where the fastest bearing rate equals the turret's.
    pub safety_radius: f64,
    /// One row per searched bearing (+-k pi / n_heading_search).
    pub headings: Vec<HeadingRow>,
    /// `(alpha, simulated boundary, involute)` at bearings k pi / 24.
    pub sim_boundary: Vec<(f64, f64, f64)>,
    /// Largest distance (in v) between the radial dive's kill root and
    /// `(|p0| - v |alpha|)` on its bearing, over the escapes outside rho.
    pub max_radial_kill_point_error: f64,
}

/// One searched bearing: closed forms and searches side by side.
pub struct HeadingRow {
    pub alpha: f64,
    pub rho_radial: f64,
    pub rho_radial_search: Option<f64>,
    pub rho_involute: f64,
    pub r_search: Option<f64>,
    pub heading_search: Option<f64>,
    /// Heading towards the tangent point from the searched r_max.
    pub heading_tangent: Option<f64>,
    pub meet_search: Option<f64>,
    /// eq. (3) at the searched r_max.
    pub beta_formula: Option<f64>,
}

/// The searches (parallel over bearings; each is a few ms).
pub fn direct_searches(p: &Params, escapes: &[EscapeRow], ctx: &ComputeContext) -> DirectSearches {
    let v = p.v;
    let n = p.n_heading_search;
    let alphas: Vec<f64> = (1..=n)
        .flat_map(|k| {
            let a = k as f64 * PI / n as f64;
            [a, -a]
        })
        .collect();
    let headings = ctx.par_map(&alphas, "heading searches", |&a| heading_row(v, a));
    let sim_alphas: Vec<f64> = (1..=24).map(|k| k as f64 * PI / 24.0).collect();
    let sim_boundary = ctx.par_map(&sim_alphas, "simulated boundaries", |&a| {
        let r = od::heading_search::simulated_boundary(v, a, p.dt, p.boundary_sim_tolerance);
        (a, r, od::tangent_boundary(v, a))
    });
    DirectSearches {
        safety_radius: od::heading_search::safety_radius_by_search(v),
        headings,
        sim_boundary,
        max_radial_kill_point_error: radial_kill_point_error(v, escapes),
    }
}

fn heading_row(v: f64, a: f64) -> HeadingRow {
    let hs = od::heading_search::search_boundary(v, a);
    let tangent_heading = |r: f64| {
        let p0 = r * Vector2::new(a.cos(), a.sin());
        let d = od::tangent_point(v, p0, 0.0) - p0;
        d.y.atan2(d.x)
    };
    HeadingRow {
        alpha: a,
        rho_radial: od::radial_boundary(v, a),
        rho_radial_search: od::heading_search::radial_search_boundary(v, a),
        rho_involute: od::tangent_boundary(v, a),
        r_search: hs.as_ref().map(|h| h.r_max),
        heading_search: hs.as_ref().map(|h| h.heading),
        heading_tangent: hs.as_ref().map(|h| tangent_heading(h.r_max)),
        meet_search: hs.as_ref().map(|h| h.meet_angle),
        beta_formula: hs.as_ref().map(|h| od::tangent_meet_angle(v, h.r_max, a)),
    }
}

/// The radial dive's own kill root against the closed form, for the random
/// starts outside rho(alpha) (a missing root counts as infinitely wrong).
fn radial_kill_point_error(v: f64, escapes: &[EscapeRow]) -> f64 {
    escapes
        .iter()
        .filter(|e| e.r0 > od::radial_boundary(v, e.alpha))
        .map(|e| {
            let p0 = e.r0 * Vector2::new(e.alpha.cos(), e.alpha.sin());
            match (
                od::heading_search::radial_kill_point_by_flight(v, e.r0, e.alpha),
                od::radial_kill_point(v, p0, 0.0),
            ) {
                (Some(a), Some(b)) => (a - b).norm() / v,
                _ => f64::INFINITY,
            }
        })
        .fold(0.0, f64::max)
}

/// Both boundaries sampled at `n_boundary` bearings on [-pi, pi].
pub struct Boundaries {
    pub alpha: Vec<f64>,
    pub rho_radial: Vec<f64>,
    pub rho_involute: Vec<f64>,
}

/// The computed-but-unpublished constants of the `summary` table.
pub struct Summary {
    pub safety_radius: f64,
    pub area_radial_region: f64,
    pub area_tangent_region: f64,
    pub behind_radius_radial: f64,
    pub behind_radius_tangent: f64,
}

/// The region outlines as points in the plane (aim along +x).
pub struct Curves {
    pub circle: Vec<Vector2<f64>>,
    pub radial: Vec<Vector2<f64>>,
    pub involute: Vec<Vector2<f64>>,
}

/// A start point and its analytic tangent escape.
pub struct RecordedStart {
    pub p0: Vector2<f64>,
    pub escape: od::TangentEscape,
}

/// One recorded engagement: the start, its escape, and the simulated frames.
pub struct Engagement {
    pub start: RecordedStart,
    pub outcome: od::SimOutcome,
    pub frames: Vec<od::SimFrame>,
}

/// One random start: the analytic escape and the simulated one.
pub struct EscapeRow {
    pub r0: f64,
    pub alpha: f64,
    pub beta: f64,
    pub margin: f64,
    pub on_boundary: bool,
    pub analytic: od::TangentEscape,
    pub simulated: od::SimOutcome,
}

/// Agreement of the analytic and simulated escapes.
pub struct CrossCheck {
    pub compared: usize,
    pub on_boundary: usize,
    pub disagreements: usize,
    pub kills_compared: usize,
    pub max_kill_time_error: f64,
    pub max_kill_point_error: f64,
}

pub fn compute(p: &Params, ctx: &ComputeContext) -> anyhow::Result<Results> {
    let starts = random_starts(p, ctx);
    let escapes = run_escapes(p, &starts, ctx);
    let check = CrossCheck::of(&escapes);
    // The simulation is the independent check of the closed forms: off the
    // boundary, a disagreement or a kill-time error beyond the step is a
    // defect, not a result.
    anyhow::ensure!(
        check.disagreements == 0 && check.max_kill_time_error <= p.dt,
        "one-drone cross-check failed: {} of {} starts disagree off the boundary, worst kill-time error {:e} (dt {})",
        check.disagreements,
        check.compared,
        check.max_kill_time_error,
        p.dt
    );
    let boundaries = boundaries(p);
    let summary = summary(p);
    let curves = Curves {
        circle: polar_curve(&linspace(-PI, PI, 361), &vec![summary.safety_radius; 361]),
        radial: polar_curve(&boundaries.alpha, &boundaries.rho_radial),
        involute: od::involute_boundary(p.v, 0.0, p.n_involute),
    };
    let searches = direct_searches(p, &escapes, ctx);
    Ok(Results {
        searches,
        gamma_max: od::gamma_max(),
        boundaries,
        escapes,
        check,
        summary,
        curves,
        figure_escape: recorded_start(p.v, p.figure_start),
        engagements: p
            .recorded_starts
            .iter()
            .map(|s| engagement(p, recorded_start(p.v, *s)))
            .collect(),
    })
}

/// Evenly spaced values from `lo` to `hi` inclusive.
fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

/// The points `r[i] (cos alpha[i], sin alpha[i])`.
fn polar_curve(alpha: &[f64], r: &[f64]) -> Vec<Vector2<f64>> {
    alpha
        .iter()
        .zip(r)
        .map(|(&a, &r)| r * Vector2::new(a.cos(), a.sin()))
        .collect()
}

fn boundaries(p: &Params) -> Boundaries {
    let alpha = linspace(-PI, PI, p.n_boundary);
    Boundaries {
        rho_radial: alpha.iter().map(|&a| od::radial_boundary(p.v, a)).collect(),
        rho_involute: alpha
            .iter()
            .map(|&a| od::tangent_boundary(p.v, a))
            .collect(),
        alpha,
    }
}

fn summary(p: &Params) -> Summary {
    let v = p.v;
    Summary {
        safety_radius: od::safety_radius(v),
        area_radial_region: od::region_area(|a| od::radial_boundary(v, a), p.area_panels),
        area_tangent_region: od::region_area(|a| od::tangent_boundary(v, a), p.area_panels),
        behind_radius_radial: od::radial_behind_radius(v),
        behind_radius_tangent: od::tangent_behind_radius(v),
    }
}

/// Random starts `(|p0|, alpha)`, aim along +x (the problem is rotation
/// invariant). Drawn sequentially so the table does not depend on threads.
fn random_starts(p: &Params, ctx: &ComputeContext) -> Vec<(f64, f64)> {
    let mut rng = ctx.rng(0);
    (0..p.n_starts)
        .map(|_| {
            // 1 - u is in (0, 1], so |p0| is in (v, start_radius_max v].
            let u: f64 = rng.random_range(0.0..1.0);
            let r0 = p.v * (1.0 + (p.start_radius_max - 1.0) * (1.0 - u));
            (r0, rng.random_range(-PI..PI))
        })
        .collect()
}

fn run_escapes(p: &Params, starts: &[(f64, f64)], ctx: &ComputeContext) -> Vec<EscapeRow> {
    ctx.par_map(starts, "escapes", |&(r0, alpha)| {
        let p0 = r0 * Vector2::new(alpha.cos(), alpha.sin());
        let analytic = od::tangent_escape(p.v, p0, 0.0);
        let simulated = od::simulate_tangent_escape(p.v, p0, 0.0, p.dt);
        // Positive margin: time to spare at the tangent point.
        let margin = analytic.alpha.abs() + analytic.beta.abs() - analytic.leg_length / p.v;
        EscapeRow {
            r0,
            alpha: analytic.alpha,
            beta: analytic.beta,
            margin,
            on_boundary: margin.abs() < p.boundary_margin_steps * p.dt,
            analytic,
            simulated,
        }
    })
}

impl CrossCheck {
    fn of(rows: &[EscapeRow]) -> Self {
        let mut c = CrossCheck {
            compared: 0,
            on_boundary: 0,
            disagreements: 0,
            kills_compared: 0,
            max_kill_time_error: 0.0,
            max_kill_point_error: 0.0,
        };
        for r in rows {
            if r.on_boundary {
                c.on_boundary += 1;
                continue;
            }
            c.compared += 1;
            if r.analytic.reaches_tangent != r.simulated.survived {
                c.disagreements += 1;
            }
            if let (Some(ta), Some(ts), Some(pa), Some(ps)) = (
                r.analytic.kill_time,
                r.simulated.kill_time,
                r.analytic.kill_point,
                r.simulated.kill_point,
            ) {
                c.kills_compared += 1;
                c.max_kill_time_error = c.max_kill_time_error.max((ta - ts).abs());
                c.max_kill_point_error = c.max_kill_point_error.max((pa - ps).norm());
            }
        }
        c
    }
}

/// Start point of `[|p0| / v, alpha]` with the aim along +x, and its escape.
fn recorded_start(v: f64, s: [f64; 2]) -> RecordedStart {
    let p0 = s[0] * v * Vector2::new(s[1].cos(), s[1].sin());
    RecordedStart {
        p0,
        escape: od::tangent_escape(v, p0, 0.0),
    }
}

fn engagement(p: &Params, start: RecordedStart) -> Engagement {
    let (outcome, frames) =
        od::simulate_tangent_escape_traced(p.v, start.p0, 0.0, p.dt, p.record_every);
    Engagement {
        start,
        outcome,
        frames,
    }
}
