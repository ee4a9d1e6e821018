//! The claims of `n-drones-radial`, read off the spacing runs, the Monte
//! Carlo trials and the LP rows.

use std::f64::consts::TAU;

use turret_pipeline::prelude::*;

use super::compute::Results;
use super::compute::{LpRow, SpacingRow, Summary};
use super::params::{Params, TieRuleName};
use turret_theory::n_drones::coverage::coverage_standard_error;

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
        .map(|r| r.abs_error)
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
        ("fig3-ellipse-coverage", ellipse_coverage(p, &r.summary)),
        ("greedy-exploit-never-cw", never_cw(p, r)),
        ("doubling-slightly-less", doubling_less(p, spacings)),
    ])
}

/// Fig. 3: the in-sample coverage of every n whose (optimal, greedy)
/// covariance has rank 2 within the binomial band around the level, under
/// the data-ellipse reading (what is drawn); the confidence region of the
/// mean (the caption's literal words) too. A rank-1 n (its trials on a line:
/// greedy = optimal, n = 1 and 2) has a 1-dof segment, not a 2-D ellipse:
/// its coverage is reported, not judged.
fn ellipse_coverage(p: &Params, summary: &[Summary]) -> Reproduced {
    let (judged, lines): (Vec<&Summary>, Vec<&Summary>) =
        summary.iter().partition(|s| s.ellipse.rank == 2);
    let judge = |cov: fn(&Summary) -> f64| {
        let band = |s: &Summary| {
            p.ellipse_coverage_sigmas * coverage_standard_error(p.confidence_level, s.trials)
        };
        let off = |s: &Summary| (cov(s) - p.confidence_level).abs();
        let worst = judged
            .iter()
            .max_by(|a, b| (off(a) / band(a)).total_cmp(&(off(b) / band(b))))
            .copied();
        let max_dev = judged.iter().map(|s| off(s)).fold(0.0, f64::max);
        let outside: Vec<String> = judged
            .iter()
            .filter(|s| off(s) > band(s))
            .map(|s| format!("{} ({:.3})", s.n, cov(s)))
            .collect();
        let mut detail = if judged.is_empty() {
            "no n has a rank-2 covariance: nothing judged".to_string()
        } else {
            format!(
                "coverage over the rank-2 n = {}: {:.3}-{:.3}, max |coverage - {}| = {max_dev:.3} (band +-{:.3} = {} SE)",
                n_list(&judged),
                judged.iter().map(|s| cov(s)).fold(f64::INFINITY, f64::min),
                judged.iter().map(|s| cov(s)).fold(0.0, f64::max),
                p.confidence_level,
                worst.map_or(0.0, band),
                p.ellipse_coverage_sigmas
            )
        };
        if !outside.is_empty() {
            detail += &format!("; outside the band at n = {}", outside.join(", "));
        }
        if !lines.is_empty() {
            let shown: Vec<String> = lines
                .iter()
                .map(|s| format!("{} ({:.3})", s.n, cov(s)))
                .collect();
            let gap = lines
                .iter()
                .map(|s| s.max_abs_greedy_minus_optimal)
                .fold(0.0, f64::max);
            detail += &format!(
                "; rank 1 (on a line, max |greedy - optimal| = {gap:.0e} rad; 1-dof segment, not judged): n = {}",
                shown.join(", ")
            );
        }
        Reproduced::holds_at(!judged.is_empty() && outside.is_empty(), max_dev, detail)
    };
    judge(|s| s.coverage).under_reading(
        "the data ellipse (sample covariance, drawn in Fig. 3)",
        [(
            "literal: confidence region of the mean (covariance / trials)",
            judge(|s| s.mean_coverage),
        )],
    )
}

/// The n of `rows` as `a..b` when they run without a gap, else listed.
fn n_list(rows: &[&Summary]) -> String {
    let ns: Vec<usize> = rows.iter().map(|s| s.n).collect();
    match (ns.first(), ns.last()) {
        (Some(a), Some(b)) if ns.len() > 2 && b - a + 1 == ns.len() => format!("{a}..{b}"),
        _ => ns
            .iter()
            .map(|n| n.to_string())
            .collect::<Vec<_>>()
            .join(", "),
    }
}

/// eq. (8): no clockwise leg under the TOML's tie rule; the literal
/// "strictly closer" (every decision after the first with a positive
/// margin) and the other tie rules as readings.
fn never_cw(p: &Params, r: &Results) -> Reproduced {
    let under = |rule: TieRuleName| {
        let rows: Vec<_> = r.exploit_steps.iter().filter(|e| e.rule == rule).collect();
        let cw: Vec<String> = rows
            .iter()
            .filter(|e| e.cw_legs > 0)
            .map(|e| format!("{} ({})", e.n, e.cw_legs))
            .collect();
        let total: usize = rows.iter().map(|e| e.cw_legs).sum();
        let detail = if cw.is_empty() {
            format!("0 clockwise legs for n = 1..{}", p.spacing_n_max)
        } else {
            format!("clockwise legs at n (count) = {}", cw.join(", "))
        };
        Reproduced::holds_at(cw.is_empty(), total as f64, detail)
    };
    let chosen = p.greedy_tie_rule;
    let min_margin = r
        .exploit_steps
        .iter()
        .filter(|e| e.rule == chosen)
        .map(|e| e.min_margin_after_first)
        .fold(f64::INFINITY, f64::min);
    let strict = Reproduced::holds_at(
        min_margin > 0.0,
        min_margin,
        format!(
            "smallest (CW - CCW distance) over the decisions after the first move: {min_margin:.1e} rad (0 = an exact tie)"
        ),
    );
    let mut others = vec![(
        "literal: the CCW drone is strictly closer at every decision".to_string(),
        strict,
    )];
    others.extend(
        TieRuleName::ALL
            .into_iter()
            .filter(|t| *t != chosen)
            .map(|t| (format!("tie rule {}", t.name()), under(t))),
    );
    under(chosen).under_reading(format!("tie rule {}", chosen.name()), others)
}

/// The doubling spacing's forced length (optimal turret) below the greedy
/// run on eq. (8)'s spacing for n >= 3; the shortfall is reported.
fn doubling_less(p: &Params, rows: &[SpacingRow]) -> Reproduced {
    let run = |spacing: &str, turret: &str, n: usize| {
        rows.iter()
            .find(|r| r.spacing == spacing && r.turret == turret && r.n == n)
            .map(|r| r.simulated_length)
    };
    let mut worst = (0.0_f64, 0_usize);
    let mut not_less = Vec::new();
    for n in 3..=p.spacing_n_max {
        let (Some(d), Some(g)) = (
            run("doubling", "optimal", n),
            run("greedy-exploit", "greedy", n),
        ) else {
            continue;
        };
        if d >= g {
            not_less.push(n.to_string());
        }
        let shortfall = (g - d) / g;
        if shortfall > worst.0 {
            worst = (shortfall, n);
        }
    }
    let mut detail = format!(
        "n = 3..{}: largest relative shortfall {:.2} % at n = {} ('slightly' not judged)",
        p.spacing_n_max,
        100.0 * worst.0,
        worst.1
    );
    if !not_less.is_empty() {
        detail += &format!("; not less at n = {}", not_less.join(", "));
    }
    Reproduced::holds_at(not_less.is_empty() && p.spacing_n_max >= 3, worst.0, detail)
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
    let lp_err = lp.iter().map(|r| r.difference.abs()).fold(0.0, f64::max);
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
