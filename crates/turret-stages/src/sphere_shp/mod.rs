//! Stage `sphere-shp` (paper Sec. III-A, Figs. 7-8): drones flying radially
//! at the turret are fixed points on its sphere of directions, so the time to
//! defeat them is a shortest Hamiltonian path (SHP) with a fixed start (point
//! 0, the first target) and a free end. Sweeps n on Fibonacci and Lloyd point
//! sets, compares the nearest-neighbour (NN) path with the SHP (exact DP for
//! small n, branch and cut on the subtour LP proving the optimum up to
//! `branch_cut_max_n`, iterated local search with a certified Held-Karp gap
//! above),
//! fits L = a sqrt(n) + b and the log-log slope, and checks the paper's
//! sqrt(n) law and its "NN is 7-10 % longer" finding. The math lives in
//! `turret-shp`.

mod cell;
mod claims;
mod compute;
mod figures;
mod growth;
mod moves;
mod params;
mod proof;
mod recording;
mod state_space;
mod tables;
#[cfg(test)]
mod tests;

use turret_pipeline::prelude::*;

pub use compute::Results;
pub use params::{MetricName, Params, PointSet};

#[derive(Default)]
pub struct SphereShp;

impl Stage for SphereShp {
    type Params = Params;
    type Results = Results;
    const NAME: &'static str = "sphere-shp";
    const TITLE: &'static str =
        "Drones on the sphere: nearest neighbour vs shortest Hamiltonian path, the sqrt(n) law";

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

/// The cells are the sweep's instances, one (point set, n) each, then the
/// claims' extra solves (pan-tilt sweep, caps), one point set each.
impl Cells for SphereShp {
    type Cell = cell::RowCell;

    fn n_cells(&self, p: &Params) -> usize {
        compute::instances(p).len()
    }

    fn compute_cell(
        &self,
        p: &Params,
        index: usize,
        ctx: &ComputeContext,
    ) -> anyhow::Result<Self::Cell> {
        compute::solve_instance(p, index, ctx).map(cell::RowCell::from)
    }

    /// Larger instances take longer (the sweep ran largest first before it had cells).
    fn weight(&self, p: &Params, index: usize) -> usize {
        compute::instances(p).get(index).map_or(0, |job| job.n())
    }

    fn reduce(
        &self,
        p: &Params,
        cells: Vec<Self::Cell>,
        ctx: &ComputeContext,
    ) -> anyhow::Result<Results> {
        let jobs = compute::instances(p);
        let solved = paired(jobs, cells, "instances")?
            .into_iter()
            .map(|(job, c)| (job, c.into_row(job.point_set(), job.n())))
            .collect();
        compute::reduce(p, solved, ctx)
    }
}
