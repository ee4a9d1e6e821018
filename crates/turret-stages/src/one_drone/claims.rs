//! The claims of `one-drone` (Sec. II-A): gamma_max, and each closed form of
//! the section against a direct search or the time-stepped simulation.

use turret_pipeline::prelude::*;

use super::compute::{HeadingRow, Results};
use super::params::Params;

pub fn claims(p: &Params, r: &Results) -> Claims {
    let s = &r.searches;
    let rows = &s.headings;
    let sim = s
        .sim_boundary
        .iter()
        .map(|(_, sim, inv)| (sim - inv).abs() / p.v);
    claims_from([
        ("gamma-max", Reproduced::Value(r.gamma_max)),
        (
            "safety-circle-radius",
            Reproduced::Value(s.safety_radius / p.v),
        ),
        (
            "radial-region",
            Reproduced::Value(worst(rows, |h| {
                h.rho_radial_search.map(|x| (x - h.rho_radial).abs() / p.v)
            })),
        ),
        (
            "radial-kill-point",
            Reproduced::Value(s.max_radial_kill_point_error),
        ),
        (
            "tangent-meet-angle",
            Reproduced::Value(worst(rows, |h| {
                Some((h.meet_search? - h.beta_formula?).abs())
            })),
        ),
        ("kill-time", Reproduced::Value(r.check.max_kill_time_error)),
        (
            "kill-point",
            Reproduced::Value(r.check.max_kill_point_error / p.v),
        ),
        ("involute-boundary", Reproduced::Value(max_of(sim))),
        (
            "tangent-maximises-region",
            Reproduced::Value(worst(rows, |h| {
                h.r_search.map(|x| (x - h.rho_involute).abs() / p.v)
            })),
        ),
    ])
}

/// The largest error over the searched bearings; a search that found
/// nothing (None) makes it NaN, which deviates.
fn worst(rows: &[HeadingRow], err: impl Fn(&HeadingRow) -> Option<f64>) -> f64 {
    max_of(rows.iter().map(|h| err(h).unwrap_or(f64::NAN)))
}

/// Maximum that propagates NaN (f64::max would drop it).
fn max_of(xs: impl Iterator<Item = f64>) -> f64 {
    xs.fold(0.0, |m, x| {
        if x.is_nan() || m.is_nan() {
            f64::NAN
        } else {
            m.max(x)
        }
    })
}
