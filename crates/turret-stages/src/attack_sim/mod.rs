//! Stage `attack-sim` (paper Sec. III-B..III-D, Figs. 9-11): the 3D dynamic
//! simulation of drone swarms attacking a pan-tilt turret, swept over
//! formation x strategy x repulsion weight xi, with the max start distance of
//! each cell found by the paper's out-after-success / in-after-failure search.
//! The model lives in `turret-sim`; see `paper/attack-sim.md`.

pub(crate) mod claims;
mod compute;
mod figures;
mod mcap_log;
mod params;
mod recording;
mod scaling_figure;
mod tables;
#[cfg(test)]
mod tests;

use turret_pipeline::prelude::*;

pub use compute::{Results, cases, discontinuity_grids};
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
