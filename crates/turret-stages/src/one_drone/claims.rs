//! The claim of `one-drone`: gamma_max, the root of tan g = g.

use turret_pipeline::prelude::*;

use super::compute::Results;

pub fn claims(r: &Results) -> Claims {
    claims_from([("gamma-max", Reproduced::Value(r.gamma_max))])
}
