//! Stage `one-drone`: a single drone against a rate-limited turret (paper
//! Sec. II-A, Fig. 2).
//!
//! Glue only: the math is `turret_theory::one_drone`. The stage samples the
//! radial and tangent (involute) boundaries, computes gamma_max, the region
//! areas and the start radii behind the turret, and cross-checks the analytic
//! tangent escape against the time-stepped simulation over random starts.
//! Outputs: tables `boundaries`, `escapes`, `summary`; figure
//! `fig-safety-regions`; the recording under `fig2/`.

mod figure;
mod recording;

use std::f64::consts::PI;

use nalgebra::Vector2;
use rand::RngExt;
use rayon::prelude::*;
use turret_theory::one_drone as od;

use turret_pipeline::prelude::*;

/// Parameters of `pipelines/one-drone.toml` (see the comments there).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Drone speed over turret rate.
    pub v: f64,
    /// Bearings sampled on [-pi, pi] for the `boundaries` table.
    pub n_boundary: usize,
    /// Involute samples on [-gamma_max, gamma_max] for the recording/figure.
    pub n_involute: usize,
    /// Simpson panels per half for the areas.
    pub area_panels: usize,
    /// Random starts of the cross-check.
    pub n_starts: usize,
    /// Starts have |p0| uniform in (v, start_radius_max * v].
    pub start_radius_max: f64,
    /// Simulation step (s).
    pub dt: f64,
    /// Escape margins below this many `dt` count as "on the boundary".
    pub boundary_margin_steps: f64,
    /// Animated engagements, `[|p0| / v, alpha]`, aim along +x.
    pub recorded_starts: Vec<[f64; 2]>,
    /// Simulation steps between recorded frames.
    pub record_every: usize,
    /// The example escape of the figure, `[|p0| / v, alpha]`.
    pub figure_start: [f64; 2],
}

/// `[|p0| / v, alpha]` must be a real start: a positive radius and a bearing
/// in [-pi, pi].
fn ensure_start(field: &str, s: [f64; 2]) -> Result<(), Invalid> {
    ensure_positive(&format!("{field}[0]"), s[0])?;
    ensure_range(&format!("{field}[1]"), s[1], -PI, PI)
}

impl Validate for Params {
    fn validate(&self) -> Result<(), Invalid> {
        ensure_positive("v", self.v)?;
        ensure_at_least("n_boundary", self.n_boundary, 2)?;
        ensure_at_least("n_involute", self.n_involute, 2)?;
        ensure_at_least("area_panels", self.area_panels, 2)?;
        ensure_at_least("n_starts", self.n_starts, 1)?;
        ensure_positive("start_radius_max", self.start_radius_max)?;
        if self.start_radius_max <= 1.0 {
            return Err(Invalid::new(
                "start_radius_max",
                format!(
                    "must exceed 1 (starts lie outside the safety circle), got {}",
                    self.start_radius_max
                ),
            ));
        }
        ensure_positive("dt", self.dt)?;
        ensure_nonnegative("boundary_margin_steps", self.boundary_margin_steps)?;
        ensure_nonempty("recorded_starts", &self.recorded_starts)?;
        for (i, s) in self.recorded_starts.iter().enumerate() {
            ensure_start(&format!("recorded_starts[{i}]"), *s)?;
        }
        ensure_at_least("record_every", self.record_every, 1)?;
        ensure_start("figure_start", self.figure_start)?;
        if self.figure_start[0] <= 1.0 {
            return Err(Invalid::new(
                "figure_start[0]",
                format!(
                    "must exceed 1 (the example starts outside the safety circle), got {}",
                    self.figure_start[0]
                ),
            ));
        }
        Ok(())
    }
}

#[derive(Default)]
pub struct OneDrone;

impl Stage for OneDrone {
    type Params = Params;
    const NAME: &'static str = "one-drone";
    const TITLE: &'static str =
        "Single drone: safety circle, radial and tangent regions, gamma_max";

    fn run(&self, p: &Params, ctx: &mut StageContext) -> anyhow::Result<()> {
        let gamma_max = od::gamma_max();
        ctx.write_table("boundaries", &mut boundaries_table(p)?)?;

        let starts = random_starts(p, ctx);
        let rows = run_escapes(p, &starts, ctx);
        let check = CrossCheck::of(&rows);
        ctx.write_table("escapes", &mut escapes_table(&rows)?)?;
        ctx.write_table("summary", &mut summary_table(p, gamma_max, &check)?)?;

        recording::record_fig2(p, ctx)?;
        ctx.figure(
            "fig-safety-regions",
            (800, 800),
            &figure::SafetyRegions::new(p),
        )?;
        ctx.report("gamma-max", Reproduced::Value(gamma_max));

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
        Ok(())
    }
}

/// Evenly spaced values from `lo` to `hi` inclusive.
fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

fn boundaries_table(p: &Params) -> anyhow::Result<DataFrame> {
    let alpha = linspace(-PI, PI, p.n_boundary);
    let radial: Vec<f64> = alpha.iter().map(|&a| od::radial_boundary(p.v, a)).collect();
    let involute: Vec<f64> = alpha
        .iter()
        .map(|&a| od::tangent_boundary(p.v, a))
        .collect();
    Ok(df!("alpha" => alpha, "rho_radial" => radial, "rho_involute" => involute)?)
}

/// Random starts `(|p0|, alpha)`, aim along +x (the problem is rotation
/// invariant). Drawn sequentially so the table does not depend on threads.
fn random_starts(p: &Params, ctx: &StageContext) -> Vec<(f64, f64)> {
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

/// One random start: the analytic escape and the simulated one.
struct EscapeRow {
    r0: f64,
    alpha: f64,
    beta: f64,
    margin: f64,
    on_boundary: bool,
    analytic: od::TangentEscape,
    simulated: od::SimOutcome,
}

fn run_escapes(p: &Params, starts: &[(f64, f64)], ctx: &StageContext) -> Vec<EscapeRow> {
    let pb = ctx.progress(starts.len() as u64, "escapes");
    let rows = starts
        .par_iter()
        .map(|&(r0, alpha)| {
            let p0 = r0 * Vector2::new(alpha.cos(), alpha.sin());
            let analytic = od::tangent_escape(p.v, p0, 0.0);
            let simulated = od::simulate_tangent_escape(p.v, p0, 0.0, p.dt);
            // Positive margin: time to spare at the tangent point.
            let margin = analytic.alpha.abs() + analytic.beta.abs() - analytic.leg_length / p.v;
            pb.inc(1);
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
        .collect();
    pb.finish_and_clear();
    rows
}

/// Agreement of the analytic and simulated escapes.
struct CrossCheck {
    compared: usize,
    on_boundary: usize,
    disagreements: usize,
    kills_compared: usize,
    max_kill_time_error: f64,
    max_kill_point_error: f64,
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

fn escapes_table(rows: &[EscapeRow]) -> anyhow::Result<DataFrame> {
    let col = |f: &dyn Fn(&EscapeRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    let opt =
        |f: &dyn Fn(&EscapeRow) -> Option<f64>| rows.iter().map(f).collect::<Vec<Option<f64>>>();
    let flag = |f: &dyn Fn(&EscapeRow) -> bool| rows.iter().map(f).collect::<Vec<bool>>();
    Ok(df!(
        "r0" => col(&|r| r.r0),
        "alpha" => col(&|r| r.alpha),
        "beta" => col(&|r| r.beta),
        "margin" => col(&|r| r.margin),
        "on_boundary" => flag(&|r| r.on_boundary),
        "survives" => flag(&|r| r.analytic.reaches_tangent),
        "survives_simulated" => flag(&|r| r.simulated.survived),
        "t_d_analytic" => opt(&|r| r.analytic.kill_time),
        "t_d_simulated" => opt(&|r| r.simulated.kill_time),
        "p_d_x" => opt(&|r| r.analytic.kill_point.map(|q| q.x)),
        "p_d_y" => opt(&|r| r.analytic.kill_point.map(|q| q.y)),
        "p_d_sim_x" => opt(&|r| r.simulated.kill_point.map(|q| q.x)),
        "p_d_sim_y" => opt(&|r| r.simulated.kill_point.map(|q| q.y)),
    )?)
}

/// The computed-but-unpublished numbers, one per row.
fn summary_table(p: &Params, gamma_max: f64, c: &CrossCheck) -> anyhow::Result<DataFrame> {
    let v = p.v;
    let rows: Vec<(&str, f64, &str)> = vec![
        ("v", v, "length/rad"),
        ("gamma_max", gamma_max, "rad"),
        ("safety_radius", od::safety_radius(v), "length"),
        ("area_safety_circle", PI * v * v, "length^2"),
        (
            "area_radial_region",
            od::region_area(|a| od::radial_boundary(v, a), p.area_panels),
            "length^2",
        ),
        (
            "area_tangent_region",
            od::region_area(|a| od::tangent_boundary(v, a), p.area_panels),
            "length^2",
        ),
        (
            "behind_radius_radial",
            od::radial_behind_radius(v),
            "length",
        ),
        (
            "behind_radius_tangent",
            od::tangent_behind_radius(v),
            "length",
        ),
        ("crosscheck_dt", p.dt, "s"),
        ("crosscheck_starts_compared", c.compared as f64, "count"),
        (
            "crosscheck_starts_on_boundary",
            c.on_boundary as f64,
            "count",
        ),
        ("crosscheck_disagreements", c.disagreements as f64, "count"),
        (
            "crosscheck_kills_compared",
            c.kills_compared as f64,
            "count",
        ),
        ("crosscheck_max_kill_time_error", c.max_kill_time_error, "s"),
        (
            "crosscheck_max_kill_point_error",
            c.max_kill_point_error,
            "length",
        ),
    ];
    Ok(df!(
        "quantity" => rows.iter().map(|r| r.0).collect::<Vec<_>>(),
        "value" => rows.iter().map(|r| r.1).collect::<Vec<_>>(),
        "unit" => rows.iter().map(|r| r.2).collect::<Vec<_>>(),
    )?)
}

/// Start point of `[|p0| / v, alpha]` with the aim along +x.
fn start_point(v: f64, s: [f64; 2]) -> Vector2<f64> {
    s[0] * v * Vector2::new(s[1].cos(), s[1].sin())
}

#[cfg(test)]
mod tests;
