//! The qualitative claims, judged on the sweep with the thresholds declared
//! in the TOML (`claim_*` params) before any sweep was run. [`evaluate`] is
//! pure and takes the sweep alone, so the sensitivity stage judges each of
//! its settings with the same code.

use turret_numeric::stats::{mean, median};
use turret_sim::{Formation, SearchResult, Strategy};

use super::compute::Results;
use super::params::Params;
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

fn within(xi: f64, range: &[f64]) -> bool {
    xi >= range[0] - 1e-9 && xi <= range[1] + 1e-9
}

fn values_in(c: &[(f64, f64)], range: &[f64]) -> Vec<f64> {
    c.iter()
        .filter(|(xi, _)| within(*xi, range))
        .map(|&(_, d)| d)
        .collect()
}

fn flat(p: &Params, r: &[SearchResult]) -> Reproduced {
    let v = values_in(
        &curve(r, Formation::Cylinder, Strategy::Direct),
        &p.claim_flat_xi,
    );
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let spread = (hi - lo) / median(&v);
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

fn beats(p: &Params, r: &[SearchResult]) -> Reproduced {
    let mut losses = Vec::new();
    let mut cells = 0;
    for f in Formation::ALL {
        let ind = curve(r, f, Strategy::Indirect);
        for ((xi, d_dir), (_, d_ind)) in curve(r, f, Strategy::Direct).into_iter().zip(ind) {
            if xi < p.claim_beats_xi_below {
                cells += 1;
                if d_ind <= d_dir {
                    losses.push(format!(
                        "{} xi={xi:.1}: {d_ind:.1} vs {d_dir:.1} m",
                        f.name()
                    ));
                }
            }
        }
    }
    let detail = if losses.is_empty() {
        format!("indirect ahead in all {cells} cells")
    } else {
        format!(
            "indirect not ahead in {} of {cells} cells: {}",
            losses.len(),
            losses.join("; ")
        )
    };
    Reproduced::holds(losses.is_empty(), detail)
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

/// Every claim of the TOML, by id, on the stage's own sweep.
pub fn claims(p: &Params, r: &Results) -> Claims {
    claims_from(evaluate(p, &r.sweep))
}

/// Every claim of the TOML on `results`, by id, in the TOML's order.
pub fn evaluate(p: &Params, results: &[SearchResult]) -> Vec<(&'static str, Reproduced)> {
    vec![
        ("direct-cylinder-flat", flat(p, results)),
        ("direct-plane-hurt", hurt(p, results, Formation::Plane)),
        (
            "direct-half-cylinder-hurt",
            hurt(p, results, Formation::HalfCylinder),
        ),
        ("indirect-beats-direct", beats(p, results)),
        ("indirect-cylinder-gains", gains(p, results)),
    ]
}
