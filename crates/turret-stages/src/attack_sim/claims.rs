//! The qualitative claims, judged on the sweep with the thresholds declared
//! in the TOML (`claim_*` params) before any sweep was run. [`evaluate`] is
//! pure and takes the sweep alone, so the family's other stages judge each
//! of their settings with the same code ([`super::verdicts`]);
//! [`evaluate_benefits`] does the same for the findings added later.

use std::collections::BTreeMap;

use turret_numeric::stats::{log_log_least_squares, mean, median};
use turret_sim::distance_grid::{SuccessProfile, curve_jumps};
use turret_sim::search::FirstFailure;
use turret_sim::{Formation, SearchResult, Strategy};

use super::compute::{Results, ScalingRun};
use super::cone;
use super::determinism::{self, Rerun};
use super::herding;
use super::high_latitude::{HighLatitudeCell, counters};
use super::params::Params;
use super::safety_entry::{EntryCell, entry_defeats};
use super::spread::{self, SpreadRun};
use super::turret_path::{self, PathRun};
use turret_pipeline::prelude::*;

/// The (xi, max distance) curve of one formation and strategy.
pub fn curve(
    results: &[SearchResult],
    formation: Formation,
    strategy: Strategy,
) -> Vec<(f64, f64)> {
    results
        .iter()
        .filter(|r| r.case.formation == formation && r.case.strategy == strategy)
        .map(|r| (r.case.xi, r.max_distance))
        .collect()
}

pub(super) fn within(xi: f64, range: &[f64]) -> bool {
    xi >= range[0] - 1e-9 && xi <= range[1] + 1e-9
}

/// The smaller of a running least and `m`, where NaN (nothing to compare)
/// wins: a claim judged on its least formation fails when one has no value.
pub(super) fn least_or_nan(least: f64, m: f64) -> f64 {
    if m.is_nan() || least.is_nan() {
        f64::NAN
    } else {
        least.min(m)
    }
}

pub(super) fn values_in(c: &[(f64, f64)], range: &[f64]) -> Vec<f64> {
    c.iter()
        .filter(|(xi, _)| within(*xi, range))
        .map(|&(_, d)| d)
        .collect()
}

/// The direct cylinder's least, largest and median max distance over
/// `claim_flat_xi`.
fn flat_range(p: &Params, r: &[SearchResult]) -> (f64, f64, f64) {
    let v = values_in(
        &curve(r, Formation::Cylinder, Strategy::Direct),
        &p.claim_flat_xi,
    );
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    (lo, hi, median(&v))
}

fn flat(p: &Params, r: &[SearchResult]) -> Reproduced {
    let (lo, hi, m) = flat_range(p, r);
    let spread = (hi - lo) / m;
    Reproduced::holds(
        spread <= p.claim_flat_max_spread,
        format!(
            "direct cylinder over xi {:?}: {lo:.1}..{hi:.1} m, spread {:.1}% of the median (limit {:.0}%)",
            p.claim_flat_xi,
            100.0 * spread,
            100.0 * p.claim_flat_max_spread
        ),
    )
}

fn hurt(p: &Params, r: &[SearchResult], formation: Formation) -> Reproduced {
    let c = curve(r, formation, Strategy::Direct);
    let (low, high) = (
        mean(&values_in(&c, &p.claim_low_xi)),
        mean(&values_in(&c, &p.claim_high_xi)),
    );
    let ratio = high / low;
    Reproduced::holds(
        ratio <= p.claim_hurt_max_ratio,
        format!(
            "direct {}: mean {high:.1} m at high xi vs {low:.1} m at low xi, ratio {ratio:.3} (limit {})",
            formation.name(),
            p.claim_hurt_max_ratio
        ),
    )
}

/// One cell of the indirect-beats-direct comparison: formation, xi,
/// direct and indirect max distance, and the lead that counts (the
/// material share of the formation's direct d(0)).
struct LeadCell {
    formation: Formation,
    xi: f64,
    direct: f64,
    indirect: f64,
    material: f64,
}

impl LeadCell {
    fn lead(&self) -> f64 {
        self.indirect - self.direct
    }

    /// How far the lead exceeds its threshold (NaN without a value).
    fn over(&self) -> f64 {
        self.lead() - self.material
    }

    /// Indirect is significantly ahead here (false for NaN).
    fn ahead(&self) -> bool {
        self.over() > 0.0
    }
}

/// Every formation's cells at the swept xi below `claim_beats_xi_below`.
fn lead_cells(p: &Params, r: &[SearchResult]) -> Vec<LeadCell> {
    let mut cells = Vec::new();
    for f in Formation::ALL {
        let dir = curve(r, f, Strategy::Direct);
        let material = p.claim_material_share * d_at_zero(&dir);
        let ind = curve(r, f, Strategy::Indirect);
        for ((xi, direct), (_, indirect)) in dir.into_iter().zip(ind) {
            if xi < p.claim_beats_xi_below {
                cells.push(LeadCell {
                    formation: f,
                    xi,
                    direct,
                    indirect,
                    material,
                });
            }
        }
    }
    cells
}

/// The share of the cells of [`beats_margin`] in which indirect attack is
/// significantly ahead (NaN for none): how far a setting is from the claim,
/// which needs all of them.
pub fn indirect_ahead_share(p: &Params, r: &[SearchResult]) -> f64 {
    let cells = lead_cells(p, r);
    if cells.is_empty() {
        return f64::NAN;
    }
    cells.iter().filter(|c| c.ahead()).count() as f64 / cells.len() as f64
}

/// "Indirect attack performs significantly better across all weights": in
/// every formation and swept xi below `claim_beats_xi_below`, indirect's max
/// distance leads direct's by more than `claim_material_share` of the
/// formation's direct d(0). The value and the margin are the worst cell's
/// (the one with the least lead over its threshold; NaN is the worst).
pub fn beats_margin(p: &Params, r: &[SearchResult]) -> (Reproduced, Margin) {
    let cells = lead_cells(p, r);
    let worst = cells.iter().reduce(|w, c| {
        if c.over().is_nan() || c.over() < w.over() {
            c
        } else {
            w
        }
    });
    let short: Vec<String> = cells
        .iter()
        .filter(|c| !c.ahead())
        .map(|c| {
            format!(
                "{} xi={:.1}: {:.1} vs {:.1} m (lead {:+.2} m, needs > {:.2} m)",
                c.formation.name(),
                c.xi,
                c.indirect,
                c.direct,
                c.lead(),
                c.material
            )
        })
        .collect();
    let (lead, material) = worst.map_or((f64::NAN, f64::NAN), |w| (w.lead(), w.material));
    let detail = if short.is_empty() {
        format!(
            "indirect ahead by more than {} of the direct d(0) in all {} cells; least lead {lead:+.2} m (needs > {material:.2} m)",
            p.claim_material_share,
            cells.len()
        )
    } else {
        format!(
            "indirect not ahead by more than {} of the direct d(0) in {} of {} cells: {}",
            p.claim_material_share,
            short.len(),
            cells.len(),
            short.join("; ")
        )
    };
    compared(
        Margin {
            difference: lead,
            threshold: material,
        },
        false,
        detail,
    )
}

/// [`beats_margin`]'s verdict without its value, as the family's tables
/// keep the Fig. 9 findings (holds or not, and the detail).
fn beats(p: &Params, r: &[SearchResult]) -> Reproduced {
    match beats_margin(p, r).0 {
        Reproduced::HoldsAt { holds, detail, .. } => Reproduced::holds(holds, detail),
        other => other,
    }
}

/// The Fig. 9 findings on `results` ([`evaluate`]), with
/// indirect-beats-direct as this search resolves it ([`resolved`]): the
/// stage's own verdicts (the family's settings keep [`evaluate`]'s).
pub fn evaluate_resolved(p: &Params, results: &[SearchResult]) -> Vec<(&'static str, Reproduced)> {
    let mut all = evaluate(p, results);
    let ratios = ratio_margins(p, results);
    for (id, v) in &mut all {
        if *id == "indirect-beats-direct" {
            let (with_value, margin) = beats_margin(p, results);
            *v = resolved(with_value, margin, p.search_resolution());
        } else if let Some(r) = ratios.iter().find(|r| r.id == *id) {
            *v = r.resolve(v.clone());
        }
    }
    all
}

/// A ratio claim's ratio, its threshold and how far one search step can
/// move the ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatioMargin {
    pub id: &'static str,
    pub ratio: f64,
    pub threshold: f64,
    pub step_bound: f64,
}

impl RatioMargin {
    /// `v` unresolved when the threshold lies within `step_bound` of the
    /// ratio (the step could carry it across), else `v`.
    pub fn resolve(&self, v: Reproduced) -> Reproduced {
        let near = (self.ratio - self.threshold).abs() < self.step_bound;
        if !near {
            return v;
        }
        let detail = match &v {
            Reproduced::Holds { detail, .. } | Reproduced::HoldsAt { detail, .. } => detail.clone(),
            other => format!("{other:?}"),
        };
        Reproduced::Unresolved {
            value: Some(self.ratio),
            detail: format!(
                "{detail}; unresolved: the ratio {:.3} is within what one search step moves it ({:.3}) of its threshold {}",
                self.ratio, self.step_bound, self.threshold
            ),
        }
    }
}

/// How far one search step `s` moves A / B, A and B means of max distances
/// each known to `s` (infinite when B <= s).
pub fn ratio_step_bound(a: f64, b: f64, s: f64) -> f64 {
    if b <= s {
        return f64::INFINITY;
    }
    s * (a + b) / (b * (b - s))
}

/// The four ratio claims of [`evaluate`] with their margins, at this
/// search's resolution.
pub fn ratio_margins(p: &Params, r: &[SearchResult]) -> Vec<RatioMargin> {
    let s = p.search_resolution();
    let flat = {
        let (lo, hi, m) = flat_range(p, r);
        let spread = (hi - lo) / m;
        let bound = if m <= s {
            f64::INFINITY
        } else {
            (hi - lo + 2.0 * s) / (m - s) - spread
        };
        RatioMargin {
            id: "direct-cylinder-flat",
            ratio: spread,
            threshold: p.claim_flat_max_spread,
            step_bound: bound,
        }
    };
    let hurt = |id, f| {
        let h = herding::Harm::of(p, r, f);
        RatioMargin {
            id,
            ratio: h.high / h.low,
            threshold: p.claim_hurt_max_ratio,
            step_bound: ratio_step_bound(h.high, h.low, s),
        }
    };
    let gains = {
        let c = curve(r, Formation::Cylinder, Strategy::Indirect);
        let (with, d0) = (mean(&values_in(&c, &p.claim_gain_xi)), d_at_zero(&c));
        RatioMargin {
            id: "indirect-cylinder-gains",
            ratio: with / d0,
            threshold: p.claim_gain_min_ratio,
            step_bound: ratio_step_bound(with, d0, s),
        }
    };
    vec![
        flat,
        hurt("direct-plane-hurt", Formation::Plane),
        hurt("direct-half-cylinder-hurt", Formation::HalfCylinder),
        gains,
    ]
}

fn gains(p: &Params, r: &[SearchResult]) -> Reproduced {
    let c = curve(r, Formation::Cylinder, Strategy::Indirect);
    let at_zero = c
        .iter()
        .find(|(xi, _)| *xi == 0.0)
        .map_or(f64::NAN, |&(_, d)| d);
    let with = mean(&values_in(&c, &p.claim_gain_xi));
    let ratio = with / at_zero;
    Reproduced::holds(
        ratio >= p.claim_gain_min_ratio,
        format!(
            "indirect cylinder: mean {with:.1} m over xi {:?} vs {at_zero:.1} m at xi = 0, ratio {ratio:.3} (needs >= {})",
            p.claim_gain_xi, p.claim_gain_min_ratio
        ),
    )
}

/// Every claim of the TOML, by id, on the stage's own sweep, each under
/// both thrust policies: the verdict rests on the default's (`full_effort`),
/// and the readings table has the other's, and, for the claims the cone can
/// move, the other cone's under the default policy ([`cone`]).
pub fn claims(p: &Params, r: &Results) -> Claims {
    let other = &r.other_policy;
    let chosen = every_claim(
        p,
        Inputs {
            sweep: &r.sweep,
            profiles: &r.profiles,
            scaling: &r.scaling,
            first_failures: &r.first_failures,
            paths: &r.paths,
            spread: &r.spread,
            entry: &r.entry,
            high_latitude: &r.high_latitude,
            rerun: &r.rerun,
        },
    );
    let others = every_claim(
        &other.params,
        Inputs {
            sweep: &other.sweep,
            profiles: &other.profiles,
            scaling: &other.scaling,
            first_failures: &other.first_failures,
            paths: &other.paths,
            spread: &other.spread,
            entry: &other.entry,
            high_latitude: &other.high_latitude,
            rerun: &other.rerun,
        },
    );
    // The other cone's readings of the claims it can move, by id.
    let mut cone: BTreeMap<&str, Vec<(String, Reproduced)>> = r
        .alt_cone
        .iter()
        .flat_map(|run| {
            let name = cone::reading_name(run, policy_name(p.full_effort));
            cone::claims(run)
                .into_iter()
                .map(move |(id, v)| (id, flat_readings(&name, v)))
        })
        .collect();
    let all: Vec<(&str, Reproduced)> = chosen
        .into_iter()
        .zip(others)
        .map(|((id, mine), (_, theirs))| {
            let read = by_readings(
                (policy_name(p.full_effort), mine),
                (policy_name(other.params.full_effort), theirs),
                cone.remove(id).unwrap_or_default(),
            );
            (id, read)
        })
        .collect();
    claims_from(all)
}

/// Every claim on one policy's inputs, in the TOML's order: the Fig. 9
/// findings, the four comparisons as this search resolves them (with
/// direct-low-xi-no-harm also read on the first failing distances), the
/// discontinuities and the drone counts.
fn every_claim(p: &Params, run: Inputs<'_>) -> Vec<(&'static str, Reproduced)> {
    let resolution = p.search_resolution();
    let mut all = evaluate_resolved(p, run.sweep);
    let first = first_failure_sweep(run.sweep, run.first_failures);
    for (id, v, margin) in benefits_with_margins(p, run.sweep) {
        let v = resolved(v, margin, resolution);
        let v = if id == "direct-low-xi-no-harm" {
            let (f, fm) = direct_low_xi_no_harm(p, &first);
            v.under_reading(
                "largest succeeding distance",
                [("first failing distance", resolved(f, fm, resolution))],
            )
        } else {
            v
        };
        all.push((id, v));
    }
    all.push((
        "more-discontinuities-indirect",
        more_discontinuities(p, run.sweep, run.profiles),
    ));
    // Named, because another stage computes a second reading of the same
    // sentence (the turret's path; `readings_from` in the TOML).
    all.push((
        "sqrt-n-survivability",
        sqrt_n_survivability(p, run.scaling)
            .under_reading("max start distance", Vec::<(String, Reproduced)>::new()),
    ));
    all.push((
        "direct-plane-suffers-most",
        herding::plane_suffers_most(p, run.sweep),
    ));
    all.push((
        "turret-path-changes",
        turret_path::path_changes(p, run.paths),
    ));
    all.push(("indirect-entry-defeats", entry_defeats(p, run.entry)));
    all.push((
        "indirect-high-latitude-counters",
        counters(p, run.high_latitude),
    ));
    all.push((
        "deterministic",
        determinism::deterministic(run.rerun, run.sweep.len()),
    ));
    all.push((
        "direct-performance-decreases",
        herding::performance_decreases(p, run.sweep),
    ));
    all.push(("repulsion-spreads-drones", spread::spreads(p, run.spread)));
    all
}

/// What the claims read of one policy's run.
#[derive(Clone, Copy)]
struct Inputs<'a> {
    sweep: &'a [SearchResult],
    profiles: &'a [SuccessProfile],
    scaling: &'a [ScalingRun],
    first_failures: &'a [FirstFailure],
    paths: &'a [PathRun],
    spread: &'a [SpreadRun],
    entry: &'a [EntryCell],
    high_latitude: &'a [HighLatitudeCell],
    rerun: &'a Rerun,
}

/// The sweep with each cell's distance its first failing one (the claims'
/// other reading of "max start distance").
fn first_failure_sweep(sweep: &[SearchResult], first: &[FirstFailure]) -> Vec<SearchResult> {
    sweep
        .iter()
        .zip(first)
        .map(|(r, f)| SearchResult {
            case: r.case,
            max_distance: f.first_failure,
            trials: Vec::new(),
        })
        .collect()
}

/// The thrust policy as the readings table names it (Sec. III-B): full
/// thrust along the blended direction, or the blend as the commanded force
/// that drag balances at top speed.
pub fn policy_name(full_effort: bool) -> &'static str {
    if full_effort {
        "full effort"
    } else {
        "force balance"
    }
}

/// One claim under two thrust policies as one flat set of readings, the
/// first policy's chosen: a claim already judged under readings of its own
/// keeps them, each named `policy; reading` (readings do not nest).
#[cfg(test)]
pub fn by_policy(chosen: (&str, Reproduced), other: (&str, Reproduced)) -> Reproduced {
    by_readings(chosen, other, Vec::new())
}

/// [`by_policy`] with the flat readings `extra` (the other cone's) last.
pub(super) fn by_readings(
    chosen: (&str, Reproduced),
    other: (&str, Reproduced),
    extra: Vec<(String, Reproduced)>,
) -> Reproduced {
    let mut all = flat_readings(chosen.0, chosen.1);
    all.extend(flat_readings(other.0, other.1));
    all.extend(extra);
    let (name, first) = all.remove(0);
    first.under_reading(name, all)
}

/// `r`'s readings, chosen first, each name prefixed with `policy`; a plain
/// result is the one reading `policy`.
fn flat_readings(policy: &str, r: Reproduced) -> Vec<(String, Reproduced)> {
    match r {
        Reproduced::Read(r) => std::iter::once((r.chosen, r.result))
            .chain(r.others)
            .map(|(name, x)| (format!("{policy}; {name}"), x))
            .collect(),
        plain => vec![(policy.to_string(), plain)],
    }
}

/// The Conclusions' "only an O(sqrt n) increase in survivability", read in
/// the simulator: for every formation and strategy, the least-squares slope
/// of ln(max distance) on ln(n) over the scaling sizes is at most
/// `claim_scaling_max_slope`. The value is the largest slope; a size at
/// which no start distance succeeds has no logarithm and fails the claim.
pub fn sqrt_n_survivability(p: &Params, runs: &[ScalingRun]) -> Reproduced {
    if runs.is_empty() {
        return Reproduced::holds(false, "not run: scaling_drones is empty");
    }
    let mut parts = Vec::new();
    let (mut largest, mut failed) = (f64::NEG_INFINITY, false);
    for f in p.formation_list() {
        for s in Strategy::ALL {
            let cell: Vec<&ScalingRun> = runs
                .iter()
                .filter(|r| r.search.case.formation == f && r.search.case.strategy == s)
                .collect();
            let name = format!("{} {}", f.name(), s.name());
            if let Some(zero) = cell.iter().find(|r| r.search.max_distance <= 0.0) {
                failed = true;
                parts.push(format!("{name}: no success at n = {}", zero.n));
                continue;
            }
            let slope = log_log_slope(&cell);
            largest = largest.max(slope);
            // NaN (a degenerate fit) fails too.
            failed |= slope.is_nan() || slope > p.claim_scaling_max_slope;
            let ends = (cell[0], cell[cell.len() - 1]);
            parts.push(format!(
                "{name} {:.1} -> {:.1} m, slope {slope:.3}",
                ends.0.search.max_distance, ends.1.search.max_distance
            ));
        }
    }
    let sizes: Vec<String> = p
        .scaling_drones
        .iter()
        .map(|[n, rows]| format!("{n}/{rows}"))
        .collect();
    Reproduced::holds_at(
        !failed,
        largest,
        format!(
            "max start distance at xi = {} against n (n/rows {}), ln-ln slope: {}; largest {largest:.3} (limit {})",
            p.scaling_xi,
            sizes.join(", "),
            parts.join("; "),
            p.claim_scaling_max_slope
        ),
    )
}

/// Least-squares slope of ln(max distance) on ln(n).
fn log_log_slope(cell: &[&ScalingRun]) -> f64 {
    let n: Vec<f64> = cell.iter().map(|r| r.n as f64).collect();
    let d: Vec<f64> = cell.iter().map(|r| r.search.max_distance).collect();
    log_log_least_squares(&n, &d).0
}

/// Every claim of the TOML on a sweep and its discontinuity grids (the
/// profiles of `discontinuity_grids`), by id, in the TOML's order. Pure, so
/// the sensitivity stage judges each of its settings with it.
pub fn judge(
    p: &Params,
    sweep: &[SearchResult],
    profiles: &[SuccessProfile],
) -> Vec<(&'static str, Reproduced)> {
    let mut all = evaluate(p, sweep);
    all.extend(evaluate_benefits(p, sweep));
    all.push((
        "more-discontinuities-indirect",
        more_discontinuities(p, sweep, profiles),
    ));
    all
}

/// A claim judged on a sweep alone.
type SweepClaim = fn(&Params, &[SearchResult]) -> Reproduced;

/// The Fig. 9 findings, judged on a sweep alone: (claim id, its judge), in
/// the TOML's order. The ids are the model-space stage's findings.
const FIG9: [(&str, SweepClaim); 5] = [
    ("direct-cylinder-flat", flat),
    ("direct-plane-hurt", |p, r| hurt(p, r, Formation::Plane)),
    ("direct-half-cylinder-hurt", |p, r| {
        hurt(p, r, Formation::HalfCylinder)
    }),
    ("indirect-beats-direct", beats),
    ("indirect-cylinder-gains", gains),
];

/// The ids of the Fig. 9 findings [`evaluate`] judges, in its order.
pub const FINDINGS: [&str; 5] = [FIG9[0].0, FIG9[1].0, FIG9[2].0, FIG9[3].0, FIG9[4].0];

/// The Fig. 9 findings on `results`, by id, in the TOML's order.
pub fn evaluate(p: &Params, results: &[SearchResult]) -> Vec<(&'static str, Reproduced)> {
    FIG9.iter()
        .map(|(id, judge)| (*id, judge(p, results)))
        .collect()
}

// --- Sec. III-C/D findings added for the ledger (issue 12) -----------------
//
// Each compares max start distances against a materiality threshold,
// `claim_material_share` of the curve's d(0) (issue 24): "benefits" needs a
// gain beyond it and "does not hurt" allows a loss up to it. Like
// `evaluate`, [`evaluate_benefits`] takes the sweep alone, so other stages
// judge a sweep of theirs with it; attack-sim's own ledger also asks whether
// its search resolves each verdict ([`resolved`]).
// [`more_discontinuities`] also needs the grids.

/// The max distance at xi = 0 of a curve (NaN if the sweep has none).
fn d_at_zero(c: &[(f64, f64)]) -> f64 {
    c.iter()
        .find(|(xi, _)| *xi == 0.0)
        .map_or(f64::NAN, |&(_, d)| d)
}

/// The largest change d(xi) - d(0) over the xis that `keep` selects, and
/// where it is (NaN if none is selected).
fn best_change(c: &[(f64, f64)], keep: impl Fn(f64) -> bool) -> (f64, f64) {
    let d0 = d_at_zero(c);
    c.iter()
        .filter(|(xi, _)| keep(*xi))
        .map(|&(xi, d)| (d - d0, xi))
        .fold((f64::NAN, f64::NAN), |m, x| {
            if m.0.is_nan() || x.0 > m.0 { x } else { m }
        })
}

fn xis_where(c: &[(f64, f64)], keep: impl Fn(f64) -> bool) -> Vec<f64> {
    c.iter().map(|x| x.0).filter(|&xi| keep(xi)).collect()
}

/// What a comparison of max distances decided on: the measured difference
/// and the threshold it was held against (holds if `difference >
/// threshold`; a "no harm" claim holds down to its negative threshold, so it
/// compares `difference > -material` as `difference` vs `threshold`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Margin {
    pub difference: f64,
    pub threshold: f64,
}

/// A comparison that holds if the difference exceeds the threshold (a
/// threshold equal to a "no harm" limit passes at equality too).
pub(super) fn compared(margin: Margin, inclusive: bool, detail: String) -> (Reproduced, Margin) {
    let holds = if inclusive {
        margin.difference >= margin.threshold
    } else {
        margin.difference > margin.threshold
    };
    (
        Reproduced::holds_at(holds, margin.difference, detail),
        margin,
    )
}

/// The best gain of curve `c` over the xis `keep` accepts, against the
/// material share of its d(0): (that margin, the xi of the best gain, d(0)).
fn best_gain_margin(
    p: &Params,
    c: &[(f64, f64)],
    keep: impl Fn(f64) -> bool,
) -> (Margin, f64, f64) {
    let (gain, at) = best_change(c, keep);
    let d0 = d_at_zero(c);
    let margin = Margin {
        difference: gain,
        threshold: p.claim_material_share * d0,
    };
    (margin, at, d0)
}

/// "Some initial benefit" of the direct cylinder: its best gain over xi in
/// `claim_small_xi` exceeds the material share of d(0).
fn direct_cylinder_initial_benefit(p: &Params, r: &[SearchResult]) -> (Reproduced, Margin) {
    let c = curve(r, Formation::Cylinder, Strategy::Direct);
    let small = |xi: f64| within(xi, &p.claim_small_xi) && xi > 0.0;
    let (margin, at, d0) = best_gain_margin(p, &c, small);
    let (gain, material) = (margin.difference, margin.threshold);
    compared(
        margin,
        false,
        format!(
            "direct cylinder: d(0) = {d0:.1} m; best gain over the swept xis {:?} in {:?}: {gain:.1} m at xi = {at:.1} (needs > {material:.2} m, {} of d(0))",
            xis_where(&c, small),
            p.claim_small_xi,
            p.claim_material_share
        ),
    )
}

/// "Low repulsion weights do not hurt": for every formation (direct), no xi
/// in (0, claim_low_xi[1]] loses more than the material share of its d(0).
/// The margin is the worst loss relative to its formation's limit.
fn direct_low_xi_no_harm(p: &Params, r: &[SearchResult]) -> (Reproduced, Margin) {
    let low = |xi: f64| xi > 0.0 && xi <= p.claim_low_xi[1] + 1e-9;
    // (change + limit, change, formation, xi, limit): the worst is the least.
    let mut worst = (f64::INFINITY, f64::NAN, "", f64::NAN, f64::NAN);
    let mut parts = Vec::new();
    for f in Formation::ALL {
        let c = curve(r, f, Strategy::Direct);
        let d0 = d_at_zero(&c);
        let limit = p.claim_material_share * d0;
        let (change, at) = c
            .iter()
            .filter(|(xi, _)| low(*xi))
            .map(|&(xi, d)| (d - d0, xi))
            .fold(
                (f64::INFINITY, f64::NAN),
                |m, x| if x.0 < m.0 { x } else { m },
            );
        parts.push(format!(
            "{} {change:+.1} m (xi = {at:.1}; limit -{limit:.2} m)",
            f.name()
        ));
        if change + limit < worst.0 {
            worst = (change + limit, change, f.name(), at, limit);
        }
    }
    compared(
        Margin {
            difference: worst.1,
            threshold: -worst.4,
        },
        true,
        format!(
            "direct, worst change d(xi) - d(0) over 0 < xi <= {}: {} (each allowed down to -{} of its d(0))",
            p.claim_low_xi[1],
            parts.join(", "),
            p.claim_material_share
        ),
    )
}

/// "The half-cylinder can benefit somewhat": its best direct gain over
/// 0 < xi < claim_beats_xi_below exceeds the material share of d(0).
fn direct_half_cylinder_benefits(p: &Params, r: &[SearchResult]) -> (Reproduced, Margin) {
    let c = curve(r, Formation::HalfCylinder, Strategy::Direct);
    let (margin, at, d0) = best_gain_margin(p, &c, |xi| xi > 0.0 && xi < p.claim_beats_xi_below);
    let (gain, material) = (margin.difference, margin.threshold);
    compared(
        margin,
        false,
        format!(
            "direct half-cylinder: d(0) = {d0:.1} m; best gain over 0 < xi < {}: {gain:.1} m at xi = {at:.1} (needs > {material:.2} m, {} of d(0))",
            p.claim_beats_xi_below, p.claim_material_share
        ),
    )
}

/// Under indirect attack "the plane and half-cylinder also benefit": each
/// one's mean over `claim_gain_xi` exceeds its xi = 0 value by more than the
/// material share of it. The value is the gain of the one with the smaller
/// margin over its threshold.
fn indirect_plane_half_cylinder_benefit(p: &Params, r: &[SearchResult]) -> (Reproduced, Margin) {
    let gains: Vec<(Formation, f64, f64, f64)> = [Formation::Plane, Formation::HalfCylinder]
        .into_iter()
        .map(|f| {
            let c = curve(r, f, Strategy::Indirect);
            let d0 = d_at_zero(&c);
            let gain = mean(&values_in(&c, &p.claim_gain_xi)) - d0;
            (f, d0, gain, p.claim_material_share * d0)
        })
        .collect();
    let least = gains
        .iter()
        .copied()
        .min_by(|a, b| (a.2 - a.3).total_cmp(&(b.2 - b.3)))
        .expect("two formations");
    let parts: Vec<String> = gains
        .iter()
        .map(|(f, d0, g, m)| {
            format!(
                "{} {d0:.1} m at xi = 0, mean gain {g:+.1} m (needs > {m:.2} m)",
                f.name()
            )
        })
        .collect();
    compared(
        Margin {
            difference: least.2,
            threshold: least.3,
        },
        false,
        format!(
            "indirect, mean over xi {:?} minus d(0): {} (each {} of its d(0))",
            p.claim_gain_xi,
            parts.join("; "),
            p.claim_material_share
        ),
    )
}

/// The four sweep-only findings above with what each decided on, by id, in
/// the TOML's order.
pub fn benefits_with_margins(
    p: &Params,
    r: &[SearchResult],
) -> Vec<(&'static str, Reproduced, Margin)> {
    let judged: [(&'static str, SweepMargin); 4] = [
        (
            "direct-cylinder-initial-benefit",
            direct_cylinder_initial_benefit,
        ),
        ("direct-low-xi-no-harm", direct_low_xi_no_harm),
        (
            "direct-half-cylinder-benefits",
            direct_half_cylinder_benefits,
        ),
        (
            "indirect-plane-half-cylinder-benefit",
            indirect_plane_half_cylinder_benefit,
        ),
    ];
    judged
        .into_iter()
        .map(|(id, f)| {
            let (v, m) = f(p, r);
            (id, v, m)
        })
        .collect()
}

type SweepMargin = fn(&Params, &[SearchResult]) -> (Reproduced, Margin);

/// The four sweep-only findings above, by id, in the TOML's order.
pub fn evaluate_benefits(p: &Params, r: &[SearchResult]) -> Vec<(&'static str, Reproduced)> {
    benefits_with_margins(p, r)
        .into_iter()
        .map(|(id, v, _)| (id, v))
        .collect()
}

/// `v` as this search resolution `resolution` decides it: unresolved when
/// the threshold lies within one step of the difference (the true
/// difference is within one step of the measured one), or, where the
/// search is not at least 4x finer than the threshold, when the difference
/// itself is within one step (it cannot be told from none).
pub fn resolved(v: Reproduced, margin: Margin, resolution: f64) -> Reproduced {
    resolved_as(
        v,
        margin,
        resolution,
        &format!("one search step ({resolution} m)"),
        |x| format!("{x:.2} m"),
    )
}

/// [`resolved`] for a difference in other units than metres: `resolution`
/// is how far one search step moves it, `step` says so in words, and
/// `show` writes a difference or threshold with its unit.
pub fn resolved_as(
    v: Reproduced,
    margin: Margin,
    resolution: f64,
    step: &str,
    show: impl Fn(f64) -> String,
) -> Reproduced {
    let Margin {
        difference,
        threshold,
    } = margin;
    let near_threshold = (difference - threshold).abs() < resolution;
    let coarse = 4.0 * resolution > threshold.abs();
    let near_zero = coarse && difference.abs() <= resolution;
    if !(near_threshold || near_zero) {
        return v;
    }
    let detail = match &v {
        Reproduced::HoldsAt { detail, .. } => detail.clone(),
        other => format!("{other:?}"),
    };
    let (d, t) = (show(difference), show(threshold));
    let why = if near_threshold {
        format!("the difference {d} is within {step} of its threshold {t}")
    } else {
        format!(
            "the difference {d} is within {step}, and the step is not 4x finer than the threshold {t}"
        )
    };
    Reproduced::Unresolved {
        value: Some(difference),
        detail: format!(
            "{detail}; unresolved: {why}; a search at least 4x finer than the threshold decides it"
        ),
    }
}

/// Holds if indirect attack counts more than direct attack (the value is
/// the difference); `what` describes the count.
fn more_under_indirect(count: impl Fn(Strategy) -> usize, what: String) -> Reproduced {
    let (d, i) = (count(Strategy::Direct), count(Strategy::Indirect));
    Reproduced::holds_at(
        i > d,
        i as f64 - d as f64,
        format!("{what}: direct {d}, indirect {i}"),
    )
}

/// "More discontinuities under indirect attack". Chosen reading (the
/// mechanism): extra flips of success on the distance grids, summed over
/// formations and `discontinuity_xis`. Literal reading (the paper's plots):
/// jumps of the max-distance-vs-xi curves, a jump being a step larger than
/// max(2 resolutions, 10 % of the curve's median), over the xis below
/// `claim_beats_xi_below` (at xi = 1 every curve drops to 0 by construction).
pub fn more_discontinuities(
    p: &Params,
    r: &[SearchResult],
    profiles: &[SuccessProfile],
) -> Reproduced {
    let chosen = more_under_indirect(
        |s| {
            profiles
                .iter()
                .filter(|g| g.case.strategy == s)
                .map(SuccessProfile::extra_flips)
                .sum()
        },
        format!(
            "extra flips of success on {} m distance grids (xi {:?}, all formations)",
            p.discontinuity_step_m, p.discontinuity_xis
        ),
    );
    let literal = more_under_indirect(
        |s| {
            Formation::ALL
                .into_iter()
                .map(|f| {
                    let c: Vec<(f64, f64)> = curve(r, f, s)
                        .into_iter()
                        .filter(|(xi, _)| *xi < p.claim_beats_xi_below)
                        .collect();
                    let ds: Vec<f64> = c.iter().map(|x| x.1).collect();
                    let threshold = (2.0 * p.step_min_m).max(0.1 * median(&ds));
                    curve_jumps(&c, threshold)
                })
                .sum()
        },
        format!(
            "jumps of the max-distance curves over xi < {} (step > max(2 x {} m, 10 % of the median))",
            p.claim_beats_xi_below, p.step_min_m
        ),
    );
    chosen.under_reading(
        "extra flips of success on a grid of start distances",
        [("literal: jumps of the max-distance-vs-xi curves", literal)],
    )
}
