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

mod claims;
mod compute;
mod figures;
mod params;
mod recording;
mod structure;
mod tables;
#[cfg(test)]
mod tests;

use turret_pipeline::prelude::*;

pub use compute::Results;
pub use params::Params;

#[derive(Default)]
pub struct TwoDrones;

impl Stage for TwoDrones {
    type Params = Params;
    type Results = Results;
    const NAME: &'static str = "two-drones";
    const TITLE: &'static str =
        "Two drones: radial, tangent, hybrid and transition strategies, r_max(alpha1)";

    fn compute(&self, p: &Params, ctx: &ComputeContext) -> anyhow::Result<Results> {
        compute_all(self, p, ctx)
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

/// The cells are the alpha1 samples of the `r_max` table.
impl Cells for TwoDrones {
    type Cell = compute::RMaxRow;

    fn n_cells(&self, p: &Params) -> usize {
        compute::alpha_samples(p).len()
    }

    fn compute_cell(
        &self,
        p: &Params,
        index: usize,
        _ctx: &ComputeContext,
    ) -> anyhow::Result<Self::Cell> {
        compute::r_max_cell(p, index)
    }

    fn reduce(
        &self,
        p: &Params,
        cells: Vec<Self::Cell>,
        ctx: &ComputeContext,
    ) -> anyhow::Result<Results> {
        compute::reduce(p, cells, ctx)
    }
}
