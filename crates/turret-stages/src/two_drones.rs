//! Stage `two-drones`: two mobile drones against the turret (paper Sec. II-C,
//! Fig. 5).
//!
//! Glue only: the math is `turret_theory::two_drones`. The stage tabulates
//! r_max(alpha1) for every strategy family and the general optimiser, solves
//! the hybrid's switch point and the transition maximum, replays the optimal
//! engagements of Fig. 5 (bottom) in the time-stepped simulation and checks
//! that their outcome flips at r_max. Outputs: tables `r_max`, `paths`,
//! `replays`, `stay_alive`; figures `fig-r-max`, `fig-optimal-paths`; the
//! recording under `fig5_r_max/` and `fig5_paths/`.

mod figure;
mod recording;

use std::f64::consts::{FRAC_PI_2, PI};

use rayon::prelude::*;
use turret_theory::two_drones::{
    engagement::{FirstTarget, Leg},
    escape::{SurvivorTest, wrap},
    optimiser::{Reaction, general_optimum},
    replay::{Replay, replay},
    strategies::{Family, Readings, behind_radius, hybrid_limit, transition_peak},
};

use turret_pipeline::prelude::*;

/// The turret's rule for its first turn (see paper/two-drones.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FirstTargetParam {
    Nearest,
    Drone1,
    BestResponse,
}

/// The test for the survivor of the first kill.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SurvivorParam {
    Involute,
    InvoluteOneWay,
}

/// Whether the general optimiser's drones pick their legs after the first turn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReactionParam {
    Fixed,
    SeeTurn,
}

/// Parameters of `pipelines/two-drones.toml` (see the comments there).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    pub v: f64,
    pub first_target: FirstTargetParam,
    pub survivor: SurvivorParam,
    pub general_reaction: ReactionParam,
    /// Upper end of the bracket for r, in units of v.
    pub r_hi: f64,
    /// alpha1 grid step on [0, pi].
    pub alpha_step: f64,
    /// Extra `[from, to, step]` alpha1 samples.
    pub refine: Vec<[f64; 3]>,
    /// General optimiser on every k-th grid point.
    pub general_every: usize,
    /// alpha1 of the replayed engagements (Fig. 5 bottom).
    pub path_alphas: Vec<f64>,
    pub replay_dt: f64,
    pub replay_rel: f64,
    pub record_every: usize,
}

impl Validate for Params {
    fn validate(&self) -> Result<(), Invalid> {
        ensure_positive("v", self.v)?;
        ensure_positive("r_hi", self.r_hi)?;
        if self.r_hi <= 2.0 {
            return Err(Invalid::new(
                "r_hi",
                format!("must exceed 2 (in units of v), got {}", self.r_hi),
            ));
        }
        ensure_range("alpha_step", self.alpha_step, 1e-6, PI)?;
        for (i, w) in self.refine.iter().enumerate() {
            ensure_range(&format!("refine[{i}][0]"), w[0], 0.0, PI)?;
            ensure_range(&format!("refine[{i}][1]"), w[1], w[0], PI)?;
            ensure_range(&format!("refine[{i}][2]"), w[2], 1e-6, PI)?;
        }
        ensure_at_least("general_every", self.general_every, 1)?;
        ensure_nonempty("path_alphas", &self.path_alphas)?;
        for (i, a) in self.path_alphas.iter().enumerate() {
            ensure_range(&format!("path_alphas[{i}]"), *a, -PI, PI)?;
        }
        ensure_range("replay_dt", self.replay_dt, 1e-6, 0.01)?;
        ensure_range("replay_rel", self.replay_rel, 1e-5, 0.1)?;
        ensure_at_least("record_every", self.record_every, 1)?;
        Ok(())
    }
}

impl Params {
    fn readings(&self) -> Readings {
        Readings {
            v: self.v,
            first_target: match self.first_target {
                FirstTargetParam::Nearest => FirstTarget::Nearest,
                FirstTargetParam::Drone1 => FirstTarget::Drone1,
                FirstTargetParam::BestResponse => FirstTarget::BestResponse,
            },
            survivor: match self.survivor {
                SurvivorParam::Involute => SurvivorTest::Involute,
                SurvivorParam::InvoluteOneWay => SurvivorTest::InvoluteOneWay,
            },
            r_hi: self.r_hi * self.v,
        }
    }
    fn reaction(&self) -> Reaction {
        match self.general_reaction {
            ReactionParam::Fixed => Reaction::Fixed,
            ReactionParam::SeeTurn => Reaction::SeeTurn,
        }
    }
}

#[derive(Default)]
pub struct TwoDrones;

impl Stage for TwoDrones {
    type Params = Params;
    const NAME: &'static str = "two-drones";
    const TITLE: &'static str =
        "Two drones: radial, tangent, hybrid and transition strategies, r_max(alpha1)";

    fn run(&self, p: &Params, ctx: &mut StageContext) -> anyhow::Result<()> {
        let rd = p.readings();
        let rows = r_max_rows(p, &rd, ctx);
        ctx.write_table("r_max", &mut r_max_table(&rows)?)?;
        ctx.write_table("stay_alive", &mut stay_alive_table(p, &rd)?)?;

        let radial = Family::Radial.optimum(&rd, FRAC_PI_2).r_max / p.v;
        let r_perp = Family::TangentFreeLeg.optimum(&rd, FRAC_PI_2).r_max / p.v;
        let limit = hybrid_limit(p.v, behind_radius(p.v, rd.survivor));
        let peak = transition_peak(&rd, limit - 0.05, FRAC_PI_2);
        ctx.report("radial-r-max", Reproduced::Value(radial));
        ctx.report("r-perp", Reproduced::Value(r_perp));
        ctx.report("hybrid-limit", Reproduced::Value(limit));
        ctx.report("transition-r-max", Reproduced::Value(peak.r_max / p.v));
        ctx.report("transition-alpha1", Reproduced::Value(peak.alpha1));
        ctx.report("transition-heading", Reproduced::Value(peak.drone1_heading));

        let engagements = optimal_engagements(p, &rd);
        ctx.write_table("paths", &mut paths_table(&engagements)?)?;
        ctx.write_table("replays", &mut replays_table(&engagements)?)?;
        if let Some(bad) = engagements.iter().find(|e| !e.flips()) {
            anyhow::bail!(
                "replay of the {} engagement at alpha1 = {} does not flip at r_max = {}",
                bad.family.name(),
                bad.alpha1,
                bad.r_max
            );
        }
        ctx.figure(
            "fig-r-max",
            (1000, 650),
            &figure::RMaxFigure::new(p, &rows, limit, &peak),
        )?;
        ctx.figure(
            "fig-optimal-paths",
            (1000, 1000),
            &figure::PathsFigure::new(p, &rd, &engagements),
        )?;
        recording::record(p, &rd, &rows, &engagements, ctx)?;
        Ok(())
    }
}

/// One alpha1 sample of the `r_max` table.
pub(crate) struct RMaxRow {
    pub alpha1: f64,
    /// r_max / v per family, in `Family::ALL` order.
    pub family: Vec<f64>,
    pub transition_heading: f64,
    pub general: Option<(f64, Vec<f64>)>,
}

fn alpha_samples(p: &Params) -> Vec<(f64, bool)> {
    let n = (PI / p.alpha_step).floor() as usize;
    let mut out: Vec<(f64, bool)> = (0..=n)
        .map(|i| (i as f64 * p.alpha_step, i % p.general_every == 0))
        .collect();
    if (out[n].0 - PI).abs() > 1e-12 {
        out.push((PI, false));
    }
    for w in &p.refine {
        let m = ((w[1] - w[0]) / w[2]).floor() as usize;
        out.extend((0..=m).map(|i| (w[0] + i as f64 * w[2], false)));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12);
    out
}

fn r_max_rows(p: &Params, rd: &Readings, ctx: &StageContext) -> Vec<RMaxRow> {
    let samples = alpha_samples(p);
    let pb = ctx.progress(samples.len() as u64, "alpha1 samples");
    let rows = samples
        .par_iter()
        .map(|&(a, with_general)| {
            let opts: Vec<_> = Family::ALL.iter().map(|f| f.optimum(rd, a)).collect();
            let tr = &opts[Family::ALL
                .iter()
                .position(|f| *f == Family::Transition)
                .unwrap()];
            let general = with_general.then(|| {
                let (r, x) = general_optimum(rd, a, p.reaction());
                (r / p.v, x)
            });
            pb.inc(1);
            RMaxRow {
                alpha1: a,
                family: opts.iter().map(|o| o.r_max / p.v).collect(),
                transition_heading: tr.drone1_heading,
                general,
            }
        })
        .collect();
    pb.finish_and_clear();
    rows
}

fn r_max_table(rows: &[RMaxRow]) -> anyhow::Result<DataFrame> {
    let mut cols = vec![Column::new(
        "alpha1".into(),
        rows.iter().map(|r| r.alpha1).collect::<Vec<_>>(),
    )];
    for (k, f) in Family::ALL.iter().enumerate() {
        cols.push(Column::new(
            f.name().into(),
            rows.iter().map(|r| r.family[k]).collect::<Vec<_>>(),
        ));
    }
    let best: Vec<f64> = rows
        .iter()
        .map(|r| r.family.iter().copied().fold(f64::MIN, f64::max))
        .collect();
    cols.push(Column::new("best_family".into(), best));
    cols.push(Column::new(
        "transition_drone1_heading".into(),
        rows.iter()
            .map(|r| r.transition_heading)
            .collect::<Vec<_>>(),
    ));
    let g = |k: Option<usize>| -> Vec<Option<f64>> {
        rows.iter()
            .map(|r| r.general.as_ref().map(|(v, x)| k.map_or(*v, |i| x[i])))
            .collect()
    };
    cols.push(Column::new("general".into(), g(None)));
    cols.push(Column::new(
        "general_drone1_heading_offset".into(),
        g(Some(0)),
    ));
    cols.push(Column::new("general_drone2_start".into(), g(Some(1))));
    cols.push(Column::new(
        "general_drone2_heading_offset".into(),
        g(Some(2)),
    ));
    Ok(DataFrame::new_infer_height(cols)?)
}

/// The switch point for each candidate radius in the stay-alive equation.
fn stay_alive_table(p: &Params, rd: &Readings) -> anyhow::Result<DataFrame> {
    let v = p.v;
    let r_perp = Family::TangentFreeLeg.optimum(rd, FRAC_PI_2).r_max;
    let cands = [
        (
            "R_behind = sqrt(1 + gamma_max^2) v",
            behind_radius(v, SurvivorTest::Involute),
        ),
        (
            "radial behind (1 + pi) v",
            behind_radius(v, SurvivorTest::Radial),
        ),
        ("r_perp (tangent r_max(pi/2))", r_perp),
    ];
    let names: Vec<&str> = cands.iter().map(|c| c.0).collect();
    let radius: Vec<f64> = cands.iter().map(|c| c.1 / v).collect();
    let limit: Vec<f64> = cands.iter().map(|c| hybrid_limit(v, c.1)).collect();
    Ok(df!("radius_candidate" => names, "radius" => radius, "hybrid_limit" => limit)?)
}

/// An optimal engagement of Fig. 5 (bottom), replayed on both sides of r_max.
pub(crate) struct Engagement {
    pub alpha1: f64,
    pub family: Family,
    pub r_max: f64,
    pub legs: [Leg; 2],
    pub at: Replay,
    pub below: bool,
    pub above: bool,
}

impl Engagement {
    fn flips(&self) -> bool {
        self.below && !self.above
    }
}

fn optimal_engagements(p: &Params, rd: &Readings) -> Vec<Engagement> {
    p.path_alphas
        .par_iter()
        .map(|&a| {
            // The family the paper draws: the best one at this alpha1 (ties to
            // the earlier in this preference list).
            let prefs = [
                Family::Hybrid,
                Family::TangentFreeLeg,
                Family::Transition,
                Family::Tangent,
                Family::Radial,
            ];
            let (family, o) = prefs
                .iter()
                .map(|f| (*f, f.optimum(rd, a)))
                .reduce(|b, c| if c.1.r_max > b.1.r_max + 1e-9 { c } else { b })
                .unwrap();
            let test = if family == Family::Radial {
                SurvivorTest::Radial
            } else {
                rd.survivor
            };
            let play = |r: f64, every: usize| {
                replay(
                    &family.legs(rd, a, r, &o.x),
                    rd.v,
                    rd.first_target,
                    test,
                    p.replay_dt,
                    every,
                )
            };
            let at = play(o.r_max * (1.0 - p.replay_rel), p.record_every);
            let above = play(o.r_max * (1.0 + p.replay_rel), usize::MAX).drones_win;
            Engagement {
                alpha1: a,
                family,
                r_max: o.r_max,
                legs: family.legs(rd, a, o.r_max, &o.x),
                below: at.drones_win,
                at,
                above,
            }
        })
        .collect()
}

fn paths_table(es: &[Engagement]) -> anyhow::Result<DataFrame> {
    let (mut a, mut fam, mut t, mut aim, mut drone, mut x, mut y) =
        (vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
    for e in es {
        for f in &e.at.frames {
            for (i, d) in f.drones.iter().enumerate() {
                if let Some(q) = d {
                    a.push(e.alpha1);
                    fam.push(e.family.name());
                    t.push(f.t);
                    aim.push(f.aim);
                    drone.push(i as u32 + 1);
                    x.push(q.x);
                    y.push(q.y);
                }
            }
        }
    }
    Ok(
        df!("alpha1" => a, "strategy" => fam, "t" => t, "aim" => aim, "drone" => drone, "x" => x, "y" => y)?,
    )
}

fn replays_table(es: &[Engagement]) -> anyhow::Result<DataFrame> {
    Ok(df!(
        "alpha1" => es.iter().map(|e| e.alpha1).collect::<Vec<_>>(),
        "strategy" => es.iter().map(|e| e.family.name()).collect::<Vec<_>>(),
        "r_max" => es.iter().map(|e| e.r_max).collect::<Vec<_>>(),
        "drone1_heading" => es.iter().map(|e| wrap(e.legs[0].heading)).collect::<Vec<_>>(),
        "drone2_start" => es.iter().map(|e| e.legs[1].start.y.atan2(e.legs[1].start.x)).collect::<Vec<_>>(),
        "drone2_heading" => es.iter().map(|e| wrap(e.legs[1].heading)).collect::<Vec<_>>(),
        "win_below" => es.iter().map(|e| e.below).collect::<Vec<_>>(),
        "win_above" => es.iter().map(|e| e.above).collect::<Vec<_>>(),
        "flips" => es.iter().map(|e| e.flips()).collect::<Vec<_>>()
    )?)
}

#[cfg(test)]
mod tests;
