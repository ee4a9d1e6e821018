//! Stage `one-drone`: a single drone against a rate-limited turret (paper
//! Sec. II-A, Fig. 2).
//!
//! Glue only: the math is `turret_theory::one_drone`. The stage samples the
//! radial and tangent (involute) boundaries, computes gamma_max, the region
//! areas and the start radii behind the turret, and cross-checks the analytic
//! tangent escape against the time-stepped simulation over random starts.
//! Outputs: tables `boundaries`, `escapes`, `summary`; figure
//! `fig-safety-regions`; the recording under `fig2/`.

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
pub use params::Params;

#[derive(Default)]
pub struct OneDrone;

impl Stage for OneDrone {
    type Params = Params;
    type Results = Results;
    const NAME: &'static str = "one-drone";
    const TITLE: &'static str =
        "Single drone: safety circle, radial and tangent regions, gamma_max";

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
