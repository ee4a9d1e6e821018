//! What high repulsion does to direct attack, formation against formation
//! (Sec. III-C's "the plane suffers the most from the herding effect"): each
//! formation's *harm* from high repulsion, 1 - H/L with H and L its mean max
//! start distance over `claim_high_xi` and over `claim_low_xi`, and the
//! ranking claim built on it (table `herding` keeps the harms). Like the other sweep-only claims it reads the
//! sweep alone and says when the search's resolution cannot decide it.

use turret_numeric::stats::mean;
use turret_sim::{Formation, SearchResult, Strategy};

use super::claims::{Margin, compared, curve, resolved_as, values_in};
use super::params::Params;
use turret_pipeline::prelude::*;

/// One formation's harm from high repulsion under direct attack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harm {
    pub formation: Formation,
    /// Mean max distance over `claim_low_xi`, m.
    pub low: f64,
    /// Mean max distance over `claim_high_xi`, m.
    pub high: f64,
}

impl Harm {
    pub fn of(p: &Params, r: &[SearchResult], formation: Formation) -> Self {
        let c = curve(r, formation, Strategy::Direct);
        Self {
            formation,
            low: mean(&values_in(&c, &p.claim_low_xi)),
            high: mean(&values_in(&c, &p.claim_high_xi)),
        }
    }

    /// 1 - H/L: the share of the low-xi distance that high repulsion costs
    /// (negative when repulsion helps).
    pub fn harm(&self) -> f64 {
        1.0 - self.high / self.low
    }

    /// How far the harm can move when each max distance is known to within
    /// `step`: the means H and L each move by at most `step`, and 1 - H/L
    /// moves the most when H rises and L falls, by (H + s)/(L - s) - H/L =
    /// s (L + H) / (L (L - s)) (infinite when L <= s).
    pub fn uncertainty(&self, step: f64) -> f64 {
        if self.low <= step {
            return f64::INFINITY;
        }
        step * (self.low + self.high) / (self.low * (self.low - step))
    }
}

/// Every formation's harm on `r`, in `Formation::ALL` order.
pub fn harms(p: &Params, r: &[SearchResult]) -> Vec<Harm> {
    Formation::ALL
        .into_iter()
        .map(|f| Harm::of(p, r, f))
        .collect()
}

/// One policy's harms, as compute keeps them for table `herding`.
pub struct PolicyHarms {
    pub full_effort: bool,
    /// What one search step moves a max distance by, m.
    pub step: f64,
    pub harms: Vec<Harm>,
}

/// Table `herding`: each policy's harm of every formation, with the
/// means it compares and how far one search step moves it.
pub fn table(runs: &[PolicyHarms]) -> anyhow::Result<DataFrame> {
    let rows: Vec<(&PolicyHarms, &Harm)> = runs
        .iter()
        .flat_map(|r| r.harms.iter().map(move |h| (r, h)))
        .collect();
    Ok(df!(
        "full_effort" => rows.iter().map(|(r, _)| r.full_effort).collect::<Vec<_>>(),
        "formation" => rows.iter().map(|(_, h)| h.formation.name()).collect::<Vec<_>>(),
        "low_xi_mean_m" => rows.iter().map(|(_, h)| h.low).collect::<Vec<_>>(),
        "high_xi_mean_m" => rows.iter().map(|(_, h)| h.high).collect::<Vec<_>>(),
        "harm" => rows.iter().map(|(_, h)| h.harm()).collect::<Vec<_>>(),
        "harm_uncertainty" => rows.iter().map(|(r, h)| h.uncertainty(r.step)).collect::<Vec<_>>(),
    )?)
}

/// "The plane suffers the most": the plane's harm exceeds every other
/// formation's by more than `claim_rank_margin`. The value is the plane's
/// lead over the most harmed other formation. A lead that one search step
/// (the sum of the two harms' uncertainties) can move across the margin, or
/// in a coarse profile to nothing, is unresolved, as `resolved` decides
/// for the distance comparisons (`resolved_as`).
pub fn plane_suffers_most(p: &Params, r: &[SearchResult]) -> Reproduced {
    let harms = harms(p, r);
    let plane = harms
        .iter()
        .find(|h| h.formation == Formation::Plane)
        .expect("every formation is swept");
    let rival = harms
        .iter()
        .filter(|h| h.formation != Formation::Plane)
        .max_by(|a, b| a.harm().total_cmp(&b.harm()))
        .expect("three formations");
    let step = p.search_resolution();
    let resolution = plane.uncertainty(step) + rival.uncertainty(step);
    let parts: Vec<String> = harms
        .iter()
        .map(|h| {
            format!(
                "{} {:.1} -> {:.1} m, harm {:+.3}",
                h.formation.name(),
                h.low,
                h.high,
                h.harm()
            )
        })
        .collect();
    let margin = Margin {
        difference: plane.harm() - rival.harm(),
        threshold: p.claim_rank_margin,
    };
    let (v, margin) = compared(
        margin,
        false,
        format!(
            "direct, mean max distance over xi {:?} -> over xi {:?}: {}; plane's lead over the {} {:+.3} (needs > {})",
            p.claim_low_xi,
            p.claim_high_xi,
            parts.join(", "),
            rival.formation.name(),
            margin.difference,
            p.claim_rank_margin
        ),
    );
    resolved_as(
        v,
        margin,
        resolution,
        &format!("what one search step ({step} m) moves the two harms ({resolution:.3})"),
        |x| format!("{x:+.3}"),
    )
}

#[cfg(test)]
mod tests {
    use super::super::tests::{params, sweep};
    use super::*;

    fn judged(d: impl Fn(Formation, f64) -> f64, step_min: f64) -> Reproduced {
        let p = Params {
            step_min_m: step_min,
            ..params()
        };
        plane_suffers_most(&p, &sweep(|f, _, xi| d(f, xi)))
    }

    fn holds(v: &Reproduced) -> Option<bool> {
        match v {
            Reproduced::HoldsAt { holds, .. } => Some(*holds),
            _ => None,
        }
    }

    #[test]
    fn harm_is_the_share_high_repulsion_costs() {
        // d = 30 - 15 xi: L over xi 0..0.3 is 27.75 m, H over 0.7..0.9 is 18 m.
        let p = params();
        let h = Harm::of(&p, &sweep(|_, _, xi| 30.0 - 15.0 * xi), Formation::Plane);
        assert!((h.low - 27.75).abs() < 1e-9 && (h.high - 18.0).abs() < 1e-9);
        assert!((h.harm() - (1.0 - 18.0 / 27.75)).abs() < 1e-12);
    }

    #[test]
    fn uncertainty_bounds_every_perturbation_by_one_step() {
        // Brute force: every max distance moved by -s, 0 or +s; the harm
        // never moves by more than the bound, and the corner attains it.
        let (low, high, s) = ([20.0, 19.0, 18.5, 18.0], [12.0, 11.0, 10.5], 0.5);
        let harm = |l: &[f64], h: &[f64]| 1.0 - mean(h) / mean(l);
        let base = harm(&low, &high);
        let bound = Harm {
            formation: Formation::Plane,
            low: mean(&low),
            high: mean(&high),
        }
        .uncertainty(s);
        let mut largest: f64 = 0.0;
        for code in 0..3usize.pow(7) {
            let shift = |k: usize| ((code / 3usize.pow(k as u32)) % 3) as f64 - 1.0;
            let l: Vec<f64> = (0..4).map(|k| low[k] + s * shift(k)).collect();
            let h: Vec<f64> = (0..3).map(|k| high[k] + s * shift(k + 4)).collect();
            largest = largest.max((harm(&l, &h) - base).abs());
        }
        assert!(largest <= bound + 1e-12, "{largest} > {bound}");
        assert!((largest - bound).abs() < 1e-12, "the corner attains it");
    }

    #[test]
    fn the_plane_suffering_most_holds_and_the_reverse_fails() {
        // Plane halves at high xi, half-cylinder loses a fifth, cylinder flat.
        let papers = |f: Formation, xi: f64| match f {
            Formation::Plane => 20.0 - 12.0 * xi,
            Formation::HalfCylinder => 40.0 - 10.0 * xi,
            Formation::Cylinder => 45.0,
        };
        assert_eq!(holds(&judged(papers, 0.125)), Some(true));
        let reversed = |f: Formation, xi: f64| match f {
            Formation::Plane => 40.0 - 10.0 * xi,
            _ => 20.0 - 12.0 * xi,
        };
        assert_eq!(holds(&judged(reversed, 0.125)), Some(false));
    }

    #[test]
    fn a_lead_within_one_step_of_the_margin_is_unresolved() {
        // Harms 0.30 (plane) and 0.26 (half-cylinder): a lead of 0.04
        // against the margin 0.05, decided at a fine step, not at 2 m.
        let close = |f: Formation, xi: f64| {
            let harm = match f {
                Formation::Plane => 0.30,
                Formation::HalfCylinder => 0.26,
                Formation::Cylinder => 0.0,
            };
            if xi >= 0.5 { 40.0 * (1.0 - harm) } else { 40.0 }
        };
        assert_eq!(holds(&judged(close, 0.001)), Some(false));
        assert!(matches!(
            judged(close, 2.0),
            Reproduced::Unresolved { value: Some(v), .. } if (v - 0.04).abs() < 1e-9
        ));
    }
}
