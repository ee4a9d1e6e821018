//! Stage `attack-sim` (paper Sec. III-B..III-D, Figs. 9-11): the 3D dynamic
//! simulation of drone swarms attacking a pan-tilt turret, swept over
//! formation x strategy x repulsion weight xi, with the max start distance of
//! each cell found by the paper's out-after-success / in-after-failure search.
//! The model lives in `turret-sim`; see `paper/attack-sim.md`.
//!
//! The stage is also the library of its family (`attack-sim-sensitivity`,
//! `attack-sim-model-space`), which rerun its sweep under other settings of
//! its params and judge its claims there: [`base`] (the params as a member
//! reads them, and settings as changes of them), [`sweep`] (the sweep of a
//! setting and its summaries), [`claims`] (the claims and the ids of the
//! Fig. 9 findings) and [`verdicts`] (claims under a setting, as the tables
//! keep them).

pub(crate) mod base;
pub(crate) mod claims;
mod compute;
mod cone;
mod determinism;
mod figures;
mod herding;
mod high_latitude;
mod mcap_log;
mod palette;
mod params;
mod recording;
mod safety_entry;
mod scaling_figure;
mod slowdown;
mod spread;
pub(crate) mod sweep;
mod tables;
#[cfg(test)]
mod tests;
mod turret_path;
pub(crate) mod verdicts;

use turret_pipeline::prelude::*;

pub use compute::{Results, discontinuity_grids};
pub use params::Params;

#[derive(Default)]
pub struct AttackSim;

impl Stage for AttackSim {
    type Params = Params;
    type Results = Results;
    const NAME: &'static str = "attack-sim";
    const TITLE: &'static str =
        "3D dynamic attack simulation: direct vs indirect attack, formations, repulsion sweep";

    fn compute(&self, p: &Params, ctx: &ComputeContext) -> anyhow::Result<Results> {
        compute::compute(p, ctx)
    }

    fn claims(p: &Params, r: &Results) -> Claims {
        claims::claims(p, r)
    }

    fn outputs(&self, p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
        tables::write(p, r, out)?;
        figures::draw(p, r, out)?;
        recording::record(p, r, out)
    }
}
