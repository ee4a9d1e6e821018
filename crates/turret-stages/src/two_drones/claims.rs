//! The claims of `two-drones`: the published r_max values, the hybrid limit
//! and the transition maximum with its alpha1 and heading, each with the
//! readings its verdict rests on (the turret's first target, drone 2's first
//! leg, the radius in the stay-alive equation).

use turret_pipeline::prelude::*;

use super::compute::{FirstTargetReading, Results};
use super::params::Params;

pub fn claims(p: &Params, r: &Results) -> Claims {
    let peak = &r.transition_peak;
    let by_target = |f: fn(&FirstTargetReading) -> f64| first_target_readings(r, f);
    let chosen = format!("first_target = {}", p.first_target.name());
    let free_leg = format!("{chosen}, drone 2's first leg free");
    let mut r_perp_others = vec![(
        "literal: drone 2 flies to its own tangent point from the start".to_string(),
        Reproduced::Value(r.readings.r_perp_tangent_from_start),
    )];
    r_perp_others.extend(by_target(|t| t.r_perp));
    claims_from([
        (
            "radial-r-max",
            Reproduced::Value(r.radial_r_max).under_reading(&chosen, by_target(|t| t.radial_r_max)),
        ),
        (
            "r-perp",
            Reproduced::Value(r.r_perp).under_reading(free_leg, r_perp_others),
        ),
        ("hybrid-limit", hybrid_limit(r)),
        (
            "transition-r-max",
            Reproduced::Value(r.transition_r_max)
                .under_reading(&chosen, by_target(|t| t.transition_r_max)),
        ),
        (
            "transition-alpha1",
            Reproduced::Value(peak.alpha1)
                .under_reading(&chosen, by_target(|t| t.transition_peak.alpha1)),
        ),
        (
            "transition-heading",
            Reproduced::Value(peak.drone1_heading)
                .under_reading(&chosen, by_target(|t| t.transition_peak.drone1_heading)),
        ),
    ])
}

/// One claim's value under each other first-target rule.
fn first_target_readings(
    r: &Results,
    value: fn(&FirstTargetReading) -> f64,
) -> Vec<(String, Reproduced)> {
    r.readings
        .by_first_target
        .iter()
        .map(|t| {
            (
                format!("first_target = {}", t.first_target.name()),
                Reproduced::Value(value(t)),
            )
        })
        .collect()
}

/// The switch point with R = R_behind (chosen: the survivor must be behind
/// the turret), against the printed r_perp and the radial behind radius.
fn hybrid_limit(r: &Results) -> Reproduced {
    let row = |i: usize| r.stay_alive[i].hybrid_limit;
    Reproduced::Value(r.hybrid_limit).under_reading(
        "R = R_behind = sqrt(1 + gamma_max^2) v in the stay-alive equation",
        [
            ("literal: R = the printed r_perp", Reproduced::Value(row(2))),
            (
                "R = the radial behind radius (1 + pi) v",
                Reproduced::Value(row(1)),
            ),
        ],
    )
}
