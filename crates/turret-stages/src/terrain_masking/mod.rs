//! Stage `terrain-masking`: line-of-sight detection of a drone over real
//! terrain from a radar on a 9 m tower (paper Sec. II, the inset of Fig. 2),
//! checked against SPLAT! itself and tied to the one-drone regions.
//!
//! Glue only: the math is `turret_terrain` (viewshed, per-azimuth ranges,
//! engagement, SPLAT! files and runner). The DEM is read, and SPLAT! looked
//! for, when the stage is prepared ([`Stage::load_inputs`]), so a bad file is
//! bad input. Outputs: tables `viewshed`, `ranges`, `splat_agreement`,
//! `summary`; figure `fig-terrain-masking`; the recording under `inset/`.

mod claims;
mod compute;
mod figures;
mod params;
mod recording;
mod tables;
#[cfg(test)]
mod tests;

use std::path::Path;

use turret_pipeline::prelude::*;

pub use compute::Results;
pub use params::{Params, SplatMode};

#[derive(Default)]
pub struct TerrainMasking;

impl Stage for TerrainMasking {
    type Params = Params;
    type Results = Results;
    const NAME: &'static str = "terrain-masking";
    const TITLE: &'static str =
        "Terrain masking: viewshed from a 9 m radar tower on real terrain, checked against SPLAT!";

    fn load_inputs(p: &mut Params, root: &Path) -> Result<(), Invalid> {
        params::load_inputs(p, root)
    }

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
