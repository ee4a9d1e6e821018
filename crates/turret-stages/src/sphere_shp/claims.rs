//! The claims of `sphere-shp`: the sqrt(n) law of the Fibonacci SHP and NN
//! lengths (judged by the bootstrap interval of the log-log slope), the NN
//! excess band, the two halves of "the sphere is an upper limit", the
//! Conclusions' sqrt(n) law in 3D under the pan-tilt metric, and the proven
//! optima: for which n they are proven, NN never optimal above small n, and
//! the paper's phantom-point reading of the optimal tour.

use turret_numeric::stats::Quartiles;
use turret_pipeline::prelude::*;
use turret_shp::Metric;

use super::compute::Results;
use super::compute::Row;
use super::growth::Fit;
use super::params::{Params, PointSet};
use super::proof::{PhantomRow, Proof};
use super::state_space::{CapRow, OffSphereRow};

pub fn claims(p: &Params, r: &Results) -> Claims {
    let fib = |path: &str| {
        r.fits
            .iter()
            .find(|f| f.point_set == PointSet::Fibonacci && f.path == path)
            .expect("Fibonacci is always swept")
    };
    let (shp, nn) = (fib("shp"), fib("nn"));
    claims_from([
        ("sqrt-fit", growth_law(shp)),
        ("nn-sqrt-fit", growth_law(nn)),
        ("nn-excess", nn_excess(p, &r.rows)),
        (
            "off-sphere-same-path",
            Reproduced::Value(max_off_sphere_change(&r.off_sphere)),
        ),
        ("confined-shorter", confined_shorter(&r.caps, &r.off_sphere)),
        ("sqrt-3d-pan-tilt", sqrt_3d(&r.pan_tilt_fit, shp)),
        (
            "shp-proven-optimal",
            proven_optimal(p, &r.rows, r.proven_up_to),
        ),
        ("nn-not-optimal", nn_not_optimal(p, &r.rows)),
        (
            "phantom-point-rule",
            Reproduced::Value(phantom_rule_difference(&r.phantom_rule)),
        ),
    ])
}

/// The slope interval, judged on both ends (the chosen reading) and on the
/// upper end only (the literal "O(sqrt n)").
pub(super) fn growth_law(fit: &Fit) -> Reproduced {
    slope_interval(fit, Ends::Both).under_reading(
        "Theta(sqrt n): the length grows as the square root (both ends of the interval)",
        [(
            "literal: O(sqrt n), an upper bound (upper end only)",
            slope_interval(fit, Ends::Upper),
        )],
    )
}

fn slope_interval(fit: &Fit, ends: Ends) -> Reproduced {
    let iv = fit.slope_interval;
    Reproduced::Interval {
        estimate: fit.loglog_slope,
        lo: iv.lo,
        hi: iv.hi,
        ends,
        detail: format!(
            "{:.0} % bootstrap percentile interval of the log-log slope over {} sizes n = {}..{}, {} resamples ({} undefined)",
            100.0 * iv.level,
            fit.count,
            fit.n_from,
            fit.n_to,
            iv.used,
            iv.skipped
        ),
    }
}

/// Conclusions: the time to clear n radial drones in 3D is the SHP under the
/// 3D turret's own metric (pan-tilt, Sec. III); the sweep's metric (the
/// geodesic of Sec. III-A, i.e. `sqrt-fit`) is the literal reading.
fn sqrt_3d(pan_tilt: &Fit, sweep: &Fit) -> Reproduced {
    let label = match sweep.metric {
        Metric::Geodesic => "literal: the geodesic metric of the Sec. III-A sweep (= sqrt-fit)",
        Metric::PanTilt => "the stage's metric, pan-tilt here (= sqrt-fit)",
    };
    slope_interval(pan_tilt, Ends::Both).under_reading(
        "pan-tilt metric: the 3D turret's independent axis rate limits",
        [(label, slope_interval(sweep, Ends::Both))],
    )
}

/// Largest change of a path's length when its drones leave the sphere.
fn max_off_sphere_change(rows: &[OffSphereRow]) -> f64 {
    rows.iter()
        .map(|r| r.difference().abs())
        .fold(0.0, f64::max)
}

/// Floating-point allowance when comparing a path on and off the sphere:
/// each step's atan2 is good to a few ulps of pi, so a sum over at most
/// 1e5 steps errs by far less (the off-sphere claim's own tolerance is set
/// in the TOML).
const ROUNDING_RAD: f64 = 1e-9;

/// Every cap's SHP is shorter than the whole sphere's at the same n (the
/// chosen reading); the literal reading, "drones off the sphere", is that
/// moving them along their rays makes no path longer.
fn confined_shorter(caps: &[CapRow], off: &[OffSphereRow]) -> Reproduced {
    let longest = caps
        .iter()
        .map(CapRow::ratio)
        .fold(f64::NEG_INFINITY, f64::max);
    let cases: Vec<String> = caps
        .iter()
        .map(|c| {
            format!(
                "n {} f {}: {:.3} (sqrt f {:.3})",
                c.n,
                c.fraction,
                c.ratio(),
                c.spacing_ratio()
            )
        })
        .collect();
    let detail = format!(
        "SHP through a cap / through the whole sphere, {} cases, largest {longest:.4}: {}",
        caps.len(),
        cases.join("; ")
    );
    let shorter = Reproduced::holds_at(!caps.is_empty() && longest < 1.0, longest, detail);
    let most_longer = off
        .iter()
        .map(OffSphereRow::difference)
        .fold(f64::NEG_INFINITY, f64::max);
    let literal = Reproduced::holds_at(
        !off.is_empty() && most_longer <= ROUNDING_RAD,
        most_longer,
        format!(
            "{} NN and SHP paths re-measured through drones at random distances: longest by {most_longer:.3e} rad",
            off.len()
        ),
    );
    shorter.under_reading(
        "the sphere of directions is the largest state space: drones confined to a cap of it have a shorter SHP",
        [("literal: drones off the sphere (at other distances) make the path no longer", literal)],
    )
}

/// The NN excess over the SHP on Fibonacci sets lies in the paper's band
/// (its interquartile range does, above `nn_excess_min_n`): over the proven
/// optimum where there is one, else over the best path found (the chosen
/// reading); the other reading keeps only the proven sizes.
fn nn_excess(p: &Params, rows: &[Row]) -> Reproduced {
    let all = nn_excess_over(p, rows, false);
    all.under_reading(
        "over the optimum where proven, over the best path found elsewhere (every size n >= nn_excess_min_n)",
        [(
            "only the sizes n >= nn_excess_min_n with a proven optimum",
            nn_excess_over(p, rows, true),
        )],
    )
}

fn nn_excess_over(p: &Params, rows: &[Row], proven_only: bool) -> Reproduced {
    let band = p.nn_excess_band;
    let summary = |set: PointSet| {
        let kept: Vec<&Row> = rows
            .iter()
            .filter(|r| r.point_set == set && r.n >= p.nn_excess_min_n)
            .filter(|r| !proven_only || r.exact())
            .collect();
        let mut x: Vec<f64> = kept.iter().map(|r| r.nn_excess_percent()).collect();
        x.sort_by(f64::total_cmp);
        let proven = kept.iter().filter(|r| r.exact()).count();
        (!x.is_empty()).then(|| (Quartiles::of(&x), x.len(), proven))
    };
    let Some((fib, count, proven)) = summary(PointSet::Fibonacci) else {
        return Reproduced::holds(
            false,
            format!(
                "no Fibonacci size n >= {} with a proven optimum",
                p.nn_excess_min_n
            ),
        );
    };
    let holds = fib.q1 >= band[0] && fib.q3 <= band[1];
    let mut detail = format!(
        "Fibonacci, n >= {}, {count} sizes ({proven} over a proven optimum): NN excess median {:.2} %, interquartile range [{:.2}, {:.2}] %, full range [{:.2}, {:.2}] % (band [{}, {}] %)",
        p.nn_excess_min_n, fib.median, fib.q1, fib.q3, fib.min, fib.max, band[0], band[1]
    );
    if let Some((l, count, proven)) = summary(PointSet::Lloyd) {
        detail += &format!(
            "; Lloyd, {count} sizes ({proven} proven): median {:.2} %, IQR [{:.2}, {:.2}] %, range [{:.2}, {:.2}] %",
            l.median, l.q1, l.q3, l.min, l.max
        );
    }
    Reproduced::holds(holds, detail)
}

/// Every Fibonacci sweep size up to `proven_up_to` is proven optimal; the
/// value is the largest n up to which every swept size is.
pub(super) fn proven_optimal(p: &Params, rows: &[Row], up_to: usize) -> Reproduced {
    let fib: Vec<&Row> = rows
        .iter()
        .filter(|r| r.point_set == PointSet::Fibonacci)
        .collect();
    let unproven: Vec<usize> = fib
        .iter()
        .filter(|r| r.n <= p.proven_up_to && !r.exact())
        .map(|r| r.n)
        .collect();
    let dp = fib.iter().filter(|r| r.proof == Proof::Dp).count();
    let hk = fib.iter().filter(|r| r.proof == Proof::HeldKarp).count();
    let bc: Vec<&&Row> = fib
        .iter()
        .filter(|r| matches!(r.proof, Proof::BranchCut { .. }))
        .collect();
    let most = bc
        .iter()
        .max_by_key(|r| (r.proof.nodes(), r.n))
        .map_or(String::new(), |r| {
            format!(", at most {} LP relaxations (n = {})", r.proof.nodes(), r.n)
        });
    let failed: Vec<String> = fib
        .iter()
        .filter(|r| !r.exact() && r.proof != Proof::Untried)
        .map(|r| format!("{} ({})", r.n, r.proof.as_str()))
        .collect();
    let untried = fib.iter().filter(|r| r.proof == Proof::Untried).count();
    let detail = format!(
        "Fibonacci: proven at every swept n up to {up_to} ({dp} sizes by the DP, {hk} by the Held-Karp bound meeting the heuristic, {} by branch and cut, within a relative {:e}{most}); required up to {}{}; searched but not proven: {}; {untried} larger sizes not searched (above branch_cut_max_n = {})",
        bc.len(),
        p.branch_cut_tolerance,
        p.proven_up_to,
        if unproven.is_empty() {
            String::new()
        } else {
            format!(", MISSING at n = {unproven:?}")
        },
        if failed.is_empty() {
            "none".to_string()
        } else {
            failed.join(", ")
        },
        p.branch_cut_max_n
    );
    Reproduced::holds_at(unproven.is_empty(), up_to as f64, detail)
}

/// NN is longer than the proven optimum at every proven Fibonacci size from
/// `nn_excess_min_n` on; the value is the smallest such excess (percent).
pub(super) fn nn_not_optimal(p: &Params, rows: &[Row]) -> Reproduced {
    let proven: Vec<&Row> = rows
        .iter()
        .filter(|r| r.point_set == PointSet::Fibonacci && r.exact())
        .collect();
    let optimal_at = |r: &&&Row| r.nn.length <= r.shp.length * (1.0 + p.branch_cut_tolerance);
    let large: Vec<&&Row> = proven.iter().filter(|r| r.n >= p.nn_excess_min_n).collect();
    let least = large
        .iter()
        .min_by(|a, b| a.nn_excess_percent().total_cmp(&b.nn_excess_percent()));
    let nn_optimal: Vec<usize> = proven.iter().filter(optimal_at).map(|r| r.n).collect();
    let holds = !large.is_empty() && !large.iter().any(optimal_at);
    let detail = format!(
        "{} proven Fibonacci sizes n >= {}: NN longer at {} of them{}; NN optimal at n = {:?} (all proven sizes)",
        large.len(),
        p.nn_excess_min_n,
        large.iter().filter(|r| !optimal_at(r)).count(),
        least.map_or(String::new(), |r| format!(
            ", least by {:.2} % (n = {})",
            r.nn_excess_percent(),
            r.n
        )),
        nn_optimal
    );
    Reproduced::holds_at(
        holds,
        least.map_or(f64::NAN, |r| r.nn_excess_percent()),
        detail,
    )
}

/// Largest difference between the rule's reading and the optimum.
fn phantom_rule_difference(rows: &[PhantomRow]) -> f64 {
    if rows.is_empty() {
        return f64::NAN;
    }
    rows.iter().map(|r| r.difference).fold(0.0, f64::max)
}
