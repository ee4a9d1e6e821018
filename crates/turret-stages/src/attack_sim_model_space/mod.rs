//! Stage `attack-sim-model-space` (issue 14): under which simulators do the
//! paper's Fig. 9 findings hold? Every unstated choice of the attack
//! simulator (thrust policy, top speed, thrust-to-weight, max tilt, kill
//! tolerance, target rule, slew acceleration, over-the-top barrel, drone
//! count and rows, row heights, dive height, repulsion cone) is a factor
//! with a stated range (`[params.factors]`); a seeded space-filling design
//! samples them jointly, every setting reruns the whole attack-sim sweep, and
//! attack-sim's own claim code judges the five findings in each. The stage
//! reports the share of the model space where each finding (and all five)
//! holds, which factors decide it, and the settings nearest the default
//! where all five hold. See `paper/attack-sim-model-space.md`.

mod analysis;
mod claims;
mod compute;
mod design;
mod figures;
mod params;
mod recording;
mod setting_run;
mod tables;
#[cfg(test)]
mod tests;

use turret_pipeline::prelude::*;

use crate::attack_sim::AttackSim;

pub use compute::Results;
pub use params::Params;

#[derive(Default)]
pub struct AttackSimModelSpace;

impl Stage for AttackSimModelSpace {
    type Params = Params;
    type Results = Results;
    const NAME: &'static str = "attack-sim-model-space";
    const TITLE: &'static str = "Attack-sim model space: where in the simulator's unstated choices the Fig. 9 findings hold";
    const BASE_STAGE: Option<&'static str> = Some(AttackSim::NAME);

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

/// The cells are the settings, the default first (see [`compute`]).
impl Cells for AttackSimModelSpace {
    type Cell = compute::SettingCell;

    fn n_cells(&self, p: &Params) -> usize {
        p.design.settings + 1
    }

    fn compute_cell(
        &self,
        p: &Params,
        index: usize,
        ctx: &ComputeContext,
    ) -> anyhow::Result<Self::Cell> {
        compute::setting_cell(p, index, ctx.seed())
    }

    fn reduce(
        &self,
        p: &Params,
        cells: Vec<Self::Cell>,
        _ctx: &ComputeContext,
    ) -> anyhow::Result<Results> {
        compute::reduce(p, cells)
    }
}
