//! Stage `n-drones-radial` (paper Sec. II-B, Figs. 3-4): n drones flying
//! radially at the turret are fixed bearings on its circle of directions.
//! Compares the greedy and the optimal turret on uniform random placements
//! (Monte Carlo with 95% ellipses), runs both turrets on the paper's
//! greedy-exploit and doubling spacings against the printed length formulas,
//! and finds the drones' best spacing independently with an LP. The math is in
//! `turret_theory::n_drones`.

mod claims;
mod compute;
mod figures;
mod params;
mod recording;
mod tables;
#[cfg(test)]
mod tests;

use turret_pipeline::prelude::*;

pub use compute::Results;
pub use params::{Params, TieRuleName};

#[derive(Default)]
pub struct NDronesRadial;

impl Stage for NDronesRadial {
    type Params = Params;
    type Results = Results;
    const NAME: &'static str = "n-drones-radial";
    const TITLE: &'static str =
        "n radial drones on a circle: greedy vs optimal turret, spacings, best spacing by LP";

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
