//! The claims of `n-drones-radial`, read off the spacing runs, the Monte
//! Carlo trials and the LP rows.

use std::f64::consts::TAU;

use turret_pipeline::prelude::*;

use super::compute::Results;
use super::compute::{LpRow, SpacingRow};
use super::params::Params;

/// The smallest power of ten at or above `x` (for x > 0).
fn decade_bound(x: f64) -> f64 {
    if x > 0.0 {
        10f64.powf(x.log10().ceil())
    } else {
        0.0
    }
}

/// Largest |formula - run| over the rows of one spacing and (optionally) turret.
pub(super) fn max_error(rows: &[SpacingRow], spacing: &str, turret: Option<&str>) -> f64 {
    rows.iter()
        .filter(|r| r.spacing == spacing && turret.is_none_or(|t| r.turret == t))
        .map(|r| (r.formula_length - r.simulated_length).abs())
        .fold(0.0, f64::max)
}

pub fn claims(p: &Params, r: &Results) -> Claims {
    let spacings = &r.spacings;
    claims_from([
        (
            "greedy-exploit-greedy-length",
            by_tie_rule(p, r, max_error(spacings, "greedy-exploit", Some("greedy"))),
        ),
        (
            "greedy-exploit-optimal-length",
            Reproduced::Value(max_error(spacings, "greedy-exploit", Some("optimal"))),
        ),
        (
            "doubling-length",
            Reproduced::Value(max_error(spacings, "doubling", None)),
        ),
        ("bounded-by-two-pi", bounded_by_two_pi(p, r)),
        ("lp-optimum", lp_optimum(&r.lp)),
        ("doubling-is-best", doubling_is_best(p, &r.lp)),
    ])
}

/// The greedy length under the TOML's tie rule, with the other rules as
/// readings: eq. (8)'s spacing is built from exact ties after the first move
/// (the paper names no rule for them), so the verdict rests on one.
fn by_tie_rule(p: &Params, r: &Results, chosen: f64) -> Reproduced {
    let others = r
        .greedy_exploit_by_rule
        .iter()
        .filter(|(t, _)| *t != p.greedy_tie_rule)
        .map(|(t, e)| (format!("tie rule {}", t.name()), Reproduced::Value(*e)));
    Reproduced::Value(chosen)
        .under_reading(format!("tie rule {}", p.greedy_tie_rule.name()), others)
}

/// No random trial and no spacing run turns the turret more than 2 pi.
fn bounded_by_two_pi(p: &Params, r: &Results) -> Reproduced {
    let (trials, spacings) = (&r.trials, &r.spacings);
    let max_opt = trials.iter().map(|t| t.optimal).fold(0.0, f64::max);
    let max_greedy = trials.iter().map(|t| t.greedy).fold(0.0, f64::max);
    let worst = spacings
        .iter()
        .max_by(|a, b| a.simulated_length.total_cmp(&b.simulated_length));
    let worst_len = worst.map_or(0.0, |w| w.simulated_length);
    let holds = max_opt <= TAU && max_greedy <= TAU && worst_len <= TAU;
    let mut detail = format!(
        "{} random trials (n = 1..{}): max optimal {max_opt:.6}, max greedy {max_greedy:.6} rad",
        trials.len(),
        p.mc_n_max
    );
    if let Some(w) = worst {
        detail += &format!(
            "; spacings: max {:.9} rad ({} turret, {} spacing, n = {}); 2 pi = {TAU:.9}",
            w.simulated_length, w.turret, w.spacing, w.n
        );
    }
    Reproduced::holds(holds, detail)
}

/// Largest |LP optimum - (2 pi - alpha_opt)| over n.
fn lp_optimum(lp: &[LpRow]) -> Reproduced {
    let lp_err = lp
        .iter()
        .map(|r| (r.lp_optimum - r.doubling_length).abs())
        .fold(0.0, f64::max);
    Reproduced::Value(lp_err)
}

/// The LP's best placement is the doubling spacing, and a unique one.
fn doubling_is_best(p: &Params, lp: &[LpRow]) -> Reproduced {
    let max_dev = lp.iter().map(|r| r.max_angle_deviation).fold(0.0, f64::max);
    let max_face = lp.iter().map(|r| r.face_width).fold(0.0, f64::max);
    // Unique: the near-optimal set is narrow and shrinks with the slack
    // (by 10x for a 10x smaller slack around a vertex; allow down to 5x).
    let is_doubling = |r: &LpRow| {
        r.max_angle_deviation <= p.lp_angle_match
            && r.face_width <= p.lp_unique_width
            && r.face_width_tenth_slack <= 0.2 * r.face_width
    };
    let best = lp.iter().all(is_doubling);
    let failing: Vec<String> = lp
        .iter()
        .filter(|r| !is_doubling(r))
        .map(|r| r.n.to_string())
        .collect();
    // Solver-accuracy numbers are shown as a power-of-ten bound, so the
    // ledger does not churn on last-digit noise.
    let mut detail = format!(
        "n = 1..{}: LP angles within {:e} rad of the doubling spacing (match if <= {:e}); widest near-optimal face below {:e} rad at slack {:e} (unique if <= {:e} and shrinking with the slack)",
        p.lp_n_max,
        decade_bound(max_dev),
        p.lp_angle_match,
        decade_bound(max_face),
        p.lp_face_slack,
        p.lp_unique_width
    );
    if !failing.is_empty() {
        detail += &format!("; not the doubling spacing for n = {}", failing.join(", "));
    }
    Reproduced::holds(best, detail)
}
