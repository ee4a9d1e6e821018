//! The claims of `two-drones`: the published r_max values, the hybrid limit
//! and the transition maximum with its alpha1 and heading.

use turret_pipeline::prelude::*;

use super::compute::Results;

pub fn claims(r: &Results) -> Claims {
    let peak = &r.transition_peak;
    claims_from([
        ("radial-r-max", Reproduced::Value(r.radial_r_max)),
        ("r-perp", Reproduced::Value(r.r_perp)),
        ("hybrid-limit", Reproduced::Value(r.hybrid_limit)),
        ("transition-r-max", Reproduced::Value(r.transition_r_max)),
        ("transition-alpha1", Reproduced::Value(peak.alpha1)),
        ("transition-heading", Reproduced::Value(peak.drone1_heading)),
    ])
}
