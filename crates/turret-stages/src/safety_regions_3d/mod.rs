//! Stage `safety-regions-3d` (paper Sec. III, Fig. 6): the CIWS safety radius,
//! the geodesic sphere, pan-tilt cylinder, tilt-limit cones and tilted mount,
//! the spherical-robot Jacobian with its singular set, and the time-stepped
//! evasion check. The math is `turret_theory::regions_3d`.

mod axial;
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
pub struct SafetyRegions3d;

impl Stage for SafetyRegions3d {
    type Params = Params;
    type Results = Results;
    const NAME: &'static str = "safety-regions-3d";
    const TITLE: &'static str = "3D safety regions (sphere, pan-tilt cylinder, tilt cones, tilted mount), Jacobian singularities, evasion";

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
