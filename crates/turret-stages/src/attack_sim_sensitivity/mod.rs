//! Stage `attack-sim-sensitivity` (issue 8): how the `attack-sim` findings
//! depend on the modelling choices the paper leaves unstated. Each choice
//! (any attack-sim param listed in `[params.choices]`: drone top speed,
//! thrust-to-weight, tilt, kill tolerance, target rule, formation height,
//! indirect end phase, repulsion cone) is varied one at a time around the
//! `attack-sim` defaults (its own TOML: this stage is a member of its
//! family); the whole max-start-distance sweep is rerun per setting and
//! every `attack-sim` claim is judged again with the same code and
//! thresholds (`attack_sim::claims::judge`). A grid of start distances
//! checks whether success is monotone in d. See
//! `paper/attack-sim-sensitivity.md`.

mod claims;
mod compute;
mod figures;
mod monotonicity;
mod params;
mod recording;
mod settings;
mod tables;
#[cfg(test)]
mod tests;

use turret_pipeline::prelude::*;

use crate::attack_sim::AttackSim;

pub use compute::Results;
pub use params::Params;

#[derive(Default)]
pub struct AttackSimSensitivity;

impl Stage for AttackSimSensitivity {
    type Params = Params;
    type Results = Results;
    const NAME: &'static str = "attack-sim-sensitivity";
    const TITLE: &'static str = "Attack-sim robustness: one-at-a-time sweep of the unstated modelling choices, monotonicity in d";
    const BASE_STAGE: Option<&'static str> = Some(AttackSim::NAME);

    fn compute(&self, p: &Params, ctx: &ComputeContext) -> anyhow::Result<Results> {
        compute_all(self, p, ctx)
    }

    fn claims(_p: &Params, r: &Results) -> Claims {
        claims::claims(r)
    }

    fn outputs(&self, p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
        tables::write(p, r, out)?;
        figures::draw(p, r, out)?;
        recording::record(p, r, out)
    }
}

/// The cells are the settings (see [`compute`]).
impl Cells for AttackSimSensitivity {
    type Cell = compute::SettingCell;

    fn n_cells(&self, p: &Params) -> usize {
        p.settings().map_or(0, |s| s.len())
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
