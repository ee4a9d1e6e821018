//! The claims of `two-drones`: the published r_max values, the hybrid limit
//! and the transition maximum with its alpha1 and heading, each with the
//! readings its verdict rests on (the turret's first target, the side of
//! drone 2's tangent point, the radius in the stay-alive equation), and the
//! free-leg search that checks the tangent plan.

use turret_pipeline::prelude::*;

use std::f64::consts::FRAC_PI_2;

use turret_theory::two_drones::strategies::{Family, TangentSide};

use super::compute::{FirstTargetReading, HybridLead, Placement, Results};
use super::params::Params;

/// The reading of drone 2's tangent side the verdicts rest on.
const TURRET_SIDE: &str =
    "tangent side = the turret's first turn (drone 2 flies ahead of the turret)";
/// Eq. (tangentPoint) read literally for drone 2.
const OWN_SIDE: &str = "literal: tangent side = drone 2's own bearing (eq. tangentPoint)";

/// The tangent family under a reading of drone 2's side.
fn tangent(side: TangentSide) -> Family {
    Family::Tangent(side)
}

pub fn claims(p: &Params, r: &Results) -> Claims {
    let peak = &r.transition_peak;
    let by_target = |f: fn(&FirstTargetReading) -> f64| first_target_readings(r, f);
    let chosen = format!("first_target = {}", p.first_target.name());
    let chosen_side = format!("{chosen}, {TURRET_SIDE}");
    let mut r_perp_others = vec![(
        OWN_SIDE.to_string(),
        Reproduced::Value(r.readings.r_perp_own_side),
    )];
    r_perp_others.extend(by_target(|t| t.r_perp));
    let cmp = &r.comparisons;
    claims_from([
        (
            "radial-r-max",
            Reproduced::Value(cmp.radial_peak.r_max / p.v)
                .under_reading(&chosen, by_target(|t| t.radial_r_max)),
        ),
        (
            "radial-alpha1",
            Reproduced::Value(cmp.radial_peak.alpha1)
                .under_reading(&chosen, by_target(|t| t.radial_alpha1)),
        ),
        (
            "tangent-alpha1",
            Reproduced::Value(cmp.tangent_turret_side_peak.alpha1).under_reading(
                &chosen_side,
                std::iter::once((
                    OWN_SIDE.to_string(),
                    Reproduced::Value(cmp.tangent_own_side_peak.alpha1),
                ))
                .chain(by_target(|t| t.tangent_alpha1)),
            ),
        ),
        ("tangent-above-pi-2", tangent_above_pi_2(r)),
        ("hybrid-beats-radial-tangent", hybrid_beats(p, r)),
        ("fig5-panels", fig5_panels(p, r)),
        ("drone2-placement", drone2_placement(p, r)),
        ("same-start-radius", same_start_radius(r)),
        ("tangent-free-leg-check", free_leg_check(p, r)),
        ("transition-heading-between", heading_between(p, r)),
        (
            "transition-optimal-interval",
            transition_optimal_interval(p, r),
        ),
        ("hybrid-drone2-behind", drone2_behind(p, r)),
        (
            "r-perp",
            Reproduced::Value(r.r_perp).under_reading(chosen_side, r_perp_others),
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

/// The readings of the radius R in eq. (betaToStayAlive), one per
/// `stay_alive` row (same order); the first is the chosen one.
const STAY_ALIVE_READINGS: [&str; 3] = [
    "R = R_behind = sqrt(1 + gamma_max^2) v in the stay-alive equation",
    "R = the radial behind radius (1 + pi) v",
    "literal: R = the printed r_perp",
];

/// A claim judged under each radius in eq. (betaToStayAlive): `judged(i)`
/// for `stay_alive` row i, the chosen reading first, then the literal r_perp
/// and the radial behind radius.
fn under_stay_alive_readings(judged: impl Fn(usize) -> Reproduced) -> Reproduced {
    judged(0).under_reading(
        STAY_ALIVE_READINGS[0],
        [2, 1].map(|i| (STAY_ALIVE_READINGS[i], judged(i))),
    )
}

/// The switch point with R = R_behind (chosen: the survivor must be behind
/// the turret), against the printed r_perp and the radial behind radius.
fn hybrid_limit(r: &Results) -> Reproduced {
    under_stay_alive_readings(|i| Reproduced::Value(r.stay_alive[i].hybrid_limit))
}

/// "Drone 1 moves at an angle intermediate between (betaToStayAlive) and the
/// tangent meet point", at the transition maximum, under each R.
fn heading_between(p: &Params, r: &Results) -> Reproduced {
    let peak = &r.transition_peak;
    under_stay_alive_readings(|i| {
        let h = &r.heading_between[i];
        let (stay, tangent) = h.drops(peak);
        let (stay, tangent) = (stay / p.v, tangent / p.v);
        let least = stay.min(tangent);
        Reproduced::holds_at(
            h.ordered() && least > TIE,
            least,
            format!(
                "at alpha1 = {:.5}, drone 1's heading offset from its inward radial: stay-alive {:.5} rad (R = {:.4} v), optimum {:.5}, tangent meet point {:.5} ({}); held at the stay-alive heading r_max drops by {stay:.2e} v, at the tangent heading by {tangent:.2e} v",
                peak.alpha1,
                h.stay_offset,
                h.radius / p.v,
                h.optimum_offset,
                h.tangent_offset,
                if h.ordered() {
                    "between"
                } else {
                    "not between"
                },
            ),
        )
    })
}

/// "For 1.434 <= alpha1 <= pi/2 the transition strategy is optimal": its
/// lead over the best rival on every r_max row of the interval and at pi/2,
/// and the brute-force grids against its optimiser.
fn transition_optimal_interval(p: &Params, r: &Results) -> Reproduced {
    let transition = col(Family::Transition);
    let rivals = |family: &[f64], general: Option<f64>| {
        Family::ALL
            .iter()
            .filter(|f| **f != Family::Transition)
            .map(|f| (f.name(), family[col(*f)]))
            .chain(general.map(|g| ("general", g)))
            .fold(
                ("", f64::NEG_INFINITY),
                |m, x| if x.1 > m.1 { x } else { m },
            )
    };
    let mut leads: Vec<(f64, f64, &str)> = r
        .rows
        .iter()
        .filter(|x| x.alpha1 >= r.hybrid_limit && x.alpha1 <= FRAC_PI_2)
        .map(|x| {
            let (name, best) = rivals(&x.family, x.general.as_ref().map(|g| g.0));
            (x.family[transition] - best, x.alpha1, name)
        })
        .collect();
    let at_pi_2 = &r.transition_check.at_pi_2;
    let (name, best) = rivals(at_pi_2, None);
    leads.push((at_pi_2[transition] - best, FRAC_PI_2, name));
    let (lead, at, rival) =
        leads.iter().copied().fold(
            (f64::INFINITY, 0.0, ""),
            |m, x| if x.0 < m.0 { x } else { m },
        );
    let brute = &r.transition_check.brute;
    let excess = brute
        .iter()
        .map(|b| b.excess())
        .fold(f64::NEG_INFINITY, f64::max);
    let shortfall = brute
        .iter()
        .map(|b| -b.excess())
        .fold(f64::NEG_INFINITY, f64::max);
    let general_rows = r
        .rows
        .iter()
        .filter(|x| x.alpha1 >= r.hybrid_limit && x.alpha1 <= FRAC_PI_2 && x.general.is_some())
        .count();
    Reproduced::holds_at(
        lead >= -TIE && excess <= TIE,
        lead,
        format!(
            "{} alpha1 in [{:.5}, pi/2] ({} rows with the general optimiser, and pi/2): smallest lead of the transition over its best rival {lead:.2e} v ({rival} at alpha1 = {at:.5}); brute-force grid of {n}x{n} headings at alpha1 = {}: at most {excess:.2e} v above the Nelder-Mead optimum, at most {shortfall:.2e} v below it (the grid's resolution)",
            leads.len(),
            r.hybrid_limit,
            general_rows,
            brute
                .iter()
                .map(|b| format!("{:.4}", b.alpha1))
                .collect::<Vec<_>>()
                .join(", "),
            n = p.transition_check_headings,
        ),
    )
}

/// "When drone 1 dies, drone 2 is directly behind the turret", in the
/// time-stepped replay of the hybrid at its r_max.
fn drone2_behind(p: &Params, r: &Results) -> Reproduced {
    let tol = 2.0 * p.replay_dt;
    let worst = r
        .behind
        .iter()
        .max_by(|a, b| a.off_pi.total_cmp(&b.off_pi))
        .expect("behind_alphas is not empty");
    let drone1_first = r.behind.iter().filter(|x| x.first_dead == 1).count();
    Reproduced::holds_at(
        drone1_first == r.behind.len() && worst.off_pi <= tol,
        worst.off_pi,
        format!(
            "{} hybrid replays at r_max (time step {} s): drone 1 dies first in {drone1_first}; at its death the aim and drone 2's bearing are pi apart to within {:.2e} rad (alpha1 = {}, death at t = {:.4} s; allowed {tol:.1e})",
            r.behind.len(),
            p.replay_dt,
            worst.off_pi,
            worst.alpha1,
            worst.death_time,
        ),
    )
}

/// Column of a family in the `r_max` rows.
fn col(f: Family) -> usize {
    Family::ALL
        .iter()
        .position(|x| *x == f)
        .expect("every family is in ALL")
}

/// Margin within which two r_max values tie (the optimisers reach family
/// optima to ~1e-9 v; a better strategy would show by >= 1e-3 v).
const TIE: f64 = 1e-6;

/// On alpha1 in [pi/2, pi]: how far the best rival (every other family, the
/// general optimum and the free-leg search where they ran) gets above
/// `tangent`, where, and how many rows tie.
fn lead_over(r: &Results, tangent: Family) -> (f64, f64, &'static str, usize) {
    let mut worst = (f64::NEG_INFINITY, 0.0, "");
    let mut ties = 0;
    for row in r.rows.iter().filter(|x| x.alpha1 >= FRAC_PI_2 - 1e-12) {
        let t = row.family[col(tangent)];
        let (rival_name, rival) = Family::ALL
            .iter()
            .filter(|f| **f != tangent)
            .map(|f| (f.name(), row.family[col(*f)]))
            .chain(row.general.as_ref().map(|g| ("general", g.0)))
            .chain(row.free_leg.map(|x| (Family::TangentFreeLeg.name(), x)))
            .fold(
                ("", f64::NEG_INFINITY),
                |m, x| if x.1 > m.1 { x } else { m },
            );
        if (rival - t).abs() <= TIE {
            ties += 1;
        }
        if rival - t > worst.0 {
            worst = (rival - t, row.alpha1, rival_name);
        }
    }
    (worst.0, worst.1, worst.2, ties)
}

fn tangent_above_pi_2(r: &Results) -> Reproduced {
    let judged = |tangent: Family| {
        let (lead, at, rival, ties) = lead_over(r, tangent);
        Reproduced::holds_at(
            lead <= TIE,
            lead,
            format!(
                "alpha1 in [pi/2, pi]: best rival minus {} at most {lead:.2e} v ({rival} at alpha1 = {at:.4}); {ties} rows tie within 1e-6 v",
                tangent.name()
            ),
        )
    };
    judged(tangent(TangentSide::TurretTurn)).under_reading(
        TURRET_SIDE,
        [(OWN_SIDE, judged(tangent(TangentSide::OwnBearing)))],
    )
}

fn hybrid_beats(p: &Params, r: &Results) -> Reproduced {
    let chosen: Vec<HybridLead> = r
        .rows
        .iter()
        .filter(|x| x.alpha1 < r.hybrid_limit)
        .map(|x| HybridLead::of_row(x.alpha1, &x.family))
        .collect();
    let others = r.readings.by_first_target.iter().map(|t| {
        (
            format!("first_target = {}", t.first_target.name()),
            hybrid_verdict(&t.hybrid_leads, r.hybrid_limit),
        )
    });
    hybrid_verdict(&chosen, r.hybrid_limit)
        .under_reading(format!("first_target = {}", p.first_target.name()), others)
}

/// "For 0 <= alpha1 < the limit the hybrid beats radial and tangent": the
/// smallest lead on 0 < alpha1 < limit must exceed TIE; alpha1 = 0 (a tie)
/// is reported, not judged.
fn hybrid_verdict(leads: &[HybridLead], limit: f64) -> Reproduced {
    let inside: Vec<&HybridLead> = leads
        .iter()
        .filter(|x| x.alpha1 > 0.0 && x.alpha1 < limit)
        .collect();
    let (min, at) = inside
        .iter()
        .map(|x| (x.lead, x.alpha1))
        .fold((f64::INFINITY, 0.0), |m, x| if x.0 < m.0 { x } else { m });
    let at_zero = leads.iter().find(|x| x.alpha1 == 0.0).map(|x| x.lead);
    let mut detail = format!(
        "{} rows with 0 < alpha1 < {limit:.4}: smallest lead of the hybrid over radial and the tangent family (drone 2 on either side) {min:.4} v (at alpha1 = {at:.4})",
        inside.len(),
    );
    if let Some(z) = at_zero {
        detail += &format!("; at alpha1 = 0 (a tie the paper's 0 <= includes): {z:.2e} v");
    }
    Reproduced::holds_at(!inside.is_empty() && min > TIE, min, detail)
}

fn fig5_panels(p: &Params, r: &Results) -> Reproduced {
    let judged = |tangent: Family| {
        let mut ok = true;
        let mut parts = Vec::new();
        for ((a, ranked), label) in r.comparisons.panels.iter().zip(&p.panel_families) {
            let want = match label.as_str() {
                "radial" => Family::Radial,
                "tangent" => tangent,
                "hybrid" => Family::Hybrid,
                _ => Family::Transition,
            };
            let best = ranked[0].1;
            let got = ranked
                .iter()
                .find(|(f, _)| *f == want)
                .map_or(f64::NAN, |x| x.1);
            let tied: Vec<&str> = ranked
                .iter()
                .filter(|(_, x)| best - x <= TIE)
                .map(|(f, _)| f.name())
                .collect();
            let holds = best - got <= TIE;
            ok &= holds;
            parts.push(format!(
                "alpha1 = {a}: {label} {got:.4} v, best {} ({})",
                tied.join(" = "),
                if holds { "ok" } else { "not best" }
            ));
        }
        Reproduced::holds(ok, parts.join("; "))
    };
    judged(tangent(TangentSide::TurretTurn)).under_reading(
        TURRET_SIDE,
        [(OWN_SIDE, judged(tangent(TangentSide::OwnBearing)))],
    )
}

/// Median of the optimal widths (rad, within TIE) of the scans of `family`
/// on one side of pi/2, and how many scans that is.
fn median_width(p: &Params, scans: &[&Placement], below: bool) -> (f64, usize) {
    let w: Vec<f64> = scans
        .iter()
        .filter(|x| (x.scan.alpha1 < FRAC_PI_2) == below)
        .map(|x| x.scan.optimal_width(TIE * p.v))
        .collect();
    (turret_numeric::stats::median(&w), w.len())
}

/// "Drone 2 should start at pi + alpha1 below pi/2 and at -alpha1 from pi/2
/// on": the paper's start is an optimal one (no scanned start beats it by
/// more than TIE) for the radial family and the tangent family with drone
/// 2's side as read, at every `placement_alphas` entry. The detail says
/// where the optimum is flat.
fn drone2_placement(p: &Params, r: &Results) -> Reproduced {
    let judged = |side: TangentSide| {
        let families = [Family::Radial, tangent(side)];
        let scans: Vec<&Placement> = r
            .placements
            .iter()
            .filter(|x| families.contains(&x.family))
            .collect();
        placement_verdict(p, &scans, &families)
    };
    judged(TangentSide::TurretTurn)
        .under_reading(TURRET_SIDE, [(OWN_SIDE, judged(TangentSide::OwnBearing))])
}

/// The placement verdict over the scans of `families`.
fn placement_verdict(p: &Params, scans: &[&Placement], families: &[Family]) -> Reproduced {
    let shortfall = |x: &Placement| x.shortfall(p.v);
    let worst = scans
        .iter()
        .max_by(|a, b| shortfall(a).total_cmp(&shortfall(b)))
        .expect("placement_alphas is not empty");
    let losing = scans.iter().filter(|x| shortfall(x) > TIE).count();
    let confirmed = scans
        .iter()
        .filter_map(|x| x.best_replay)
        .filter(|&(below, above)| below && !above)
        .count();
    let widths: Vec<String> = families
        .iter()
        .map(|f| {
            let mine: Vec<&Placement> = scans.iter().copied().filter(|x| x.family == *f).collect();
            let (lo, n_lo) = median_width(p, &mine, true);
            let (hi, n_hi) = median_width(p, &mine, false);
            format!(
                "{}: median optimal width {lo:.3} rad below pi/2 ({n_lo} alpha1), {hi:.3} rad from pi/2 on ({n_hi})",
                f.name()
            )
        })
        .collect();
    let names: Vec<&str> = families.iter().map(|f| f.name()).collect();
    Reproduced::holds_at(
        losing == 0,
        shortfall(worst),
        format!(
            "{} scans of {} start bearings ({}): the best start beats the paper's by more than 1e-6 v in {losing} (the time-stepped replay confirms {confirmed} of them: a win just below the better r_max, a loss just above); largest shortfall {:.2e} v ({} at alpha1 = {}, best start {:.4} vs the paper's {:.4}); {}",
            scans.len(),
            p.placement_scan_points,
            names.join(", "),
            shortfall(worst),
            worst.family.name(),
            worst.scan.alpha1,
            worst.scan.best_start,
            worst.scan.paper_start,
            widths.join("; ")
        ),
    )
}

/// The free-leg search against the closed-form turret-side tangent: at every
/// row where it ran, and at pi/2, how far it gets above the closed form (it
/// must not by more than TIE) and how far below (how closely it finds it).
fn free_leg_check(p: &Params, r: &Results) -> Reproduced {
    let turret = col(tangent(TangentSide::TurretTurn));
    let mut pairs: Vec<(f64, f64, f64)> = r
        .rows
        .iter()
        .filter_map(|x| x.free_leg.map(|f| (x.alpha1, f, x.family[turret])))
        .collect();
    pairs.push((FRAC_PI_2, r.readings.r_perp_free_leg, r.r_perp));
    let (above, at) =
        pairs
            .iter()
            .map(|&(a, f, c)| (f - c, a))
            .fold(
                (f64::NEG_INFINITY, 0.0),
                |m, x| if x.0 > m.0 { x } else { m },
            );
    let (below, at_below) =
        pairs
            .iter()
            .map(|&(a, f, c)| (c - f, a))
            .fold(
                (f64::NEG_INFINITY, 0.0),
                |m, x| if x.0 > m.0 { x } else { m },
            );
    let reached = pairs
        .iter()
        .filter(|&&(_, f, c)| (f - c).abs() <= TIE)
        .count();
    Reproduced::holds_at(
        above <= TIE,
        above,
        format!(
            "{} alpha1 ({} headings each): the search exceeds the turret-side tangent by at most {above:.2e} v (alpha1 = {at:.4}) and falls short of it by at most {below:.2e} v (alpha1 = {at_below:.4}); it reaches it within 1e-6 v at {reached}",
            pairs.len(),
            p.free_leg_headings,
        ),
    )
}

/// "Both drones should start at the same radius": starting drone 2 k times
/// as far out never raises the general optimum by more than TIE.
fn same_start_radius(r: &Results) -> Reproduced {
    let mut rise = f64::NEG_INFINITY;
    let mut parts = Vec::new();
    for x in &r.further {
        let changes: Vec<String> = x
            .by_factor
            .iter()
            .map(|pt| {
                rise = rise.max(pt.r_max - x.same_radius.r_max);
                format!(
                    "k {}: {:+.4}{}",
                    pt.k,
                    pt.r_max - x.same_radius.r_max,
                    decoy_note(pt.decoy)
                )
            })
            .collect();
        parts.push(format!(
            "alpha1 = {}: {:.4} v at k = 1{}, {}",
            x.alpha1,
            x.same_radius.r_max,
            decoy_note(x.same_radius.decoy),
            changes.join(", ")
        ));
    }
    let monotone = r.further.iter().filter(|x| x.monotone(TIE)).count();
    Reproduced::holds_at(
        rise <= TIE,
        rise,
        format!(
            "general optimum with drone 2 starting k times as far out (seeded in both role orders), change of r_max (v): {}; largest rise {rise:.2e} v (allowed 1e-6); r_max non-increasing in k at {monotone} of {} alpha1",
            parts.join("; "),
            r.further.len()
        ),
    )
}

/// " (drone 2 decoy)" where the further drone dies first.
fn decoy_note(decoy: Option<usize>) -> &'static str {
    match decoy {
        Some(2) => " (drone 2 decoy)",
        _ => "",
    }
}
