//! What the verdicts say about the model space: the share of settings where
//! each finding (and all of them jointly) holds, with a bootstrap 95 %
//! interval; which factors decide each finding; and the settings nearest
//! the default where all of them hold.
//!
//! Only counted settings enter (design settings that are not degenerate;
//! the default is reported beside them). Factor effects are read off bins: a
//! range factor is cut into `bins` equal-width bins of its (log) span, a
//! level factor has one bin per level. The *main effect* of a factor is the
//! spread (largest minus smallest) of the share over its bins: 0 when the
//! finding ignores the factor, 1 when one bin decides it alone. The
//! *interaction* of two factors is the root-mean-square, weighted by bin
//! counts, of the two-way shares minus their additive prediction
//! (share_ab - share_a - share_b + share): what one factor does that
//! depends on the other. Both are plain, bounded and cheap, and unlike a
//! fitted tree they need no tuning; with ~200 settings a bin of a
//! three-bin factor holds ~70 settings, a two-way cell ~20, so the
//! interactions are coarse and the tables print the counts.

use std::collections::BTreeMap;

use turret_numeric::bootstrap::{Interval, percentile_interval};

use super::design::{Factor, Value};
use super::params::Analysis;
use super::setting_run::SettingRun;

/// A finding's (or the joint) share of the counted settings.
#[derive(Debug, Clone)]
pub struct Share {
    /// A finding id, or `all` for the joint verdict.
    pub finding: String,
    pub holds: usize,
    pub counted: usize,
    /// Percentile interval of the share (`None` without counted settings).
    pub interval: Option<Interval>,
}

impl Share {
    pub fn fraction(&self) -> f64 {
        if self.counted == 0 {
            f64::NAN
        } else {
            self.holds as f64 / self.counted as f64
        }
    }
}

/// The id of the joint verdict.
pub const JOINT: &str = "all";

/// Each finding's verdict in each counted setting, and the joint one last.
pub fn outcomes(runs: &[SettingRun], findings: &[String]) -> Vec<(String, Vec<bool>)> {
    let counted: Vec<&SettingRun> = runs.iter().filter(|r| r.counted()).collect();
    let mut out: Vec<(String, Vec<bool>)> = findings
        .iter()
        .enumerate()
        .map(|(k, f)| (f.clone(), counted.iter().map(|r| r.holds(k)).collect()))
        .collect();
    out.push((
        JOINT.to_string(),
        counted.iter().map(|r| r.all_hold()).collect(),
    ));
    out
}

/// The share of each finding and of the joint verdict, with its interval.
pub fn shares(runs: &[SettingRun], findings: &[String], a: &Analysis) -> Vec<Share> {
    outcomes(runs, findings)
        .into_iter()
        .enumerate()
        .map(|(k, (finding, holds))| {
            let share = |idx: &[usize]| {
                Some(idx.iter().filter(|&&i| holds[i]).count() as f64 / idx.len() as f64)
            };
            let interval = (!holds.is_empty()).then(|| {
                percentile_interval(
                    holds.len(),
                    share,
                    a.bootstrap_resamples,
                    0.95,
                    a.bootstrap_seed.wrapping_add(k as u64),
                )
            });
            Share {
                finding,
                holds: holds.iter().filter(|&&h| h).count(),
                counted: holds.len(),
                interval: interval.flatten(),
            }
        })
        .collect()
}

/// The bin of `value` (see the module doc).
pub fn bin(f: &Factor, value: Value, bins: usize) -> usize {
    match value {
        Value::Level(k) => k,
        Value::Number(_) => ((f.unit(value) * bins as f64).floor() as usize).min(bins - 1),
    }
}

/// A bin's name: its level, or its span of the range.
pub fn bin_label(f: &Factor, b: usize, bins: usize) -> String {
    match f {
        Factor::Levels { labels, .. } => labels[b].clone(),
        Factor::Range { lo, hi, log, .. } => {
            let at = |u: f64| {
                if *log {
                    (lo.ln() + u * (hi.ln() - lo.ln())).exp()
                } else {
                    lo + u * (hi - lo)
                }
            };
            format!(
                "{:.3}..{:.3}",
                at(b as f64 / bins as f64),
                at((b + 1) as f64 / bins as f64)
            )
        }
    }
}

fn n_bins(f: &Factor, bins: usize) -> usize {
    match f {
        Factor::Levels { levels, .. } => levels.len(),
        Factor::Range { .. } => bins,
    }
}

/// One main effect or interaction of one finding.
#[derive(Debug, Clone)]
pub struct Effect {
    pub finding: String,
    pub factor: String,
    /// The second factor of an interaction.
    pub factor2: Option<String>,
    pub strength: f64,
    /// Rank among the finding's main effects (or its interactions), 1 = strongest.
    pub rank: usize,
    /// The share in each bin (main effect) or the largest cell residual (interaction).
    pub detail: String,
}

/// Every counted setting's bin of every factor: `bins_of[setting][factor]`.
fn binned(runs: &[SettingRun], factors: &[Factor], bins: usize) -> Vec<Vec<usize>> {
    runs.iter()
        .filter(|r| r.counted())
        .map(|r| {
            factors
                .iter()
                .zip(&r.setting.values)
                .map(|(f, v)| v.map_or(0, |v| bin(f, v, bins)))
                .collect()
        })
        .collect()
}

/// (count, holds) per bin.
fn tally(keys: impl Iterator<Item = usize>, holds: &[bool], n: usize) -> Vec<(usize, usize)> {
    let mut t = vec![(0, 0); n];
    for (k, &h) in keys.zip(holds) {
        t[k].0 += 1;
        t[k].1 += usize::from(h);
    }
    t
}

fn rate((n, h): (usize, usize)) -> Option<f64> {
    (n > 0).then(|| h as f64 / n as f64)
}

/// Main effects of every factor on every finding (joint included), ranked
/// per finding, then the strongest `top_interactions` pairs per finding.
pub fn effects(
    runs: &[SettingRun],
    factors: &[Factor],
    findings: &[String],
    a: &Analysis,
) -> Vec<Effect> {
    let bins_of = binned(runs, factors, a.bins);
    let mut out = Vec::new();
    for (finding, holds) in outcomes(runs, findings) {
        let mut mains: Vec<Effect> = factors
            .iter()
            .enumerate()
            .map(|(j, f)| main_effect(&finding, f, j, &bins_of, &holds, a.bins))
            .collect();
        rank(&mut mains);
        out.extend(mains);
        let mut pairs = Vec::new();
        for j in 0..factors.len() {
            for k in j + 1..factors.len() {
                pairs.push(interaction(
                    &finding,
                    factors,
                    (j, k),
                    &bins_of,
                    &holds,
                    a.bins,
                ));
            }
        }
        rank(&mut pairs);
        pairs.truncate(a.top_interactions);
        out.extend(pairs);
    }
    out
}

fn rank(effects: &mut [Effect]) {
    // Strongest first; ties keep the TOML's factor order (a stable sort).
    effects.sort_by(|x, y| y.strength.total_cmp(&x.strength));
    for (i, e) in effects.iter_mut().enumerate() {
        e.rank = i + 1;
    }
}

fn main_effect(
    finding: &str,
    f: &Factor,
    j: usize,
    bins_of: &[Vec<usize>],
    holds: &[bool],
    bins: usize,
) -> Effect {
    let t = tally(bins_of.iter().map(|b| b[j]), holds, n_bins(f, bins));
    let rates: Vec<f64> = t.iter().filter_map(|&c| rate(c)).collect();
    let strength = if rates.is_empty() {
        0.0
    } else {
        rates.iter().copied().fold(f64::MIN, f64::max)
            - rates.iter().copied().fold(f64::MAX, f64::min)
    };
    let detail = t
        .iter()
        .enumerate()
        .map(|(b, &(n, h))| {
            let r = rate((n, h)).map_or("-".to_string(), |r| format!("{r:.2}"));
            format!("{}: {r} (n={n})", bin_label(f, b, bins))
        })
        .collect::<Vec<_>>()
        .join("; ");
    Effect {
        finding: finding.to_string(),
        factor: f.name().to_string(),
        factor2: None,
        strength,
        rank: 0,
        detail,
    }
}

fn interaction(
    finding: &str,
    factors: &[Factor],
    (j, k): (usize, usize),
    bins_of: &[Vec<usize>],
    holds: &[bool],
    bins: usize,
) -> Effect {
    let (nj, nk) = (n_bins(&factors[j], bins), n_bins(&factors[k], bins));
    let tj = tally(bins_of.iter().map(|b| b[j]), holds, nj);
    let tk = tally(bins_of.iter().map(|b| b[k]), holds, nk);
    let all = tally(bins_of.iter().map(|_| 0), holds, 1)[0];
    let p = rate(all).unwrap_or(0.0);
    let mut cells: BTreeMap<(usize, usize), (usize, usize)> = BTreeMap::new();
    for (b, &h) in bins_of.iter().zip(holds) {
        let c = cells.entry((b[j], b[k])).or_default();
        c.0 += 1;
        c.1 += usize::from(h);
    }
    let (mut sum, mut weight, mut worst) = (0.0, 0usize, (0.0f64, (0, 0), 0));
    for (&(bj, bk), &c) in &cells {
        let (Some(pc), Some(pj), Some(pk)) = (rate(c), rate(tj[bj]), rate(tk[bk])) else {
            continue;
        };
        let residual = pc - pj - pk + p;
        sum += c.0 as f64 * residual * residual;
        weight += c.0;
        if residual.abs() > worst.0.abs() {
            worst = (residual, (bj, bk), c.0);
        }
    }
    let strength = if weight == 0 {
        0.0
    } else {
        (sum / weight as f64).sqrt()
    };
    let ((bj, bk), n) = (worst.1, worst.2);
    let detail = format!(
        "largest residual {:+.2} at {} = {} and {} = {} (n={n})",
        worst.0,
        factors[j].name(),
        bin_label(&factors[j], bj, bins),
        factors[k].name(),
        bin_label(&factors[k], bk, bins)
    );
    Effect {
        finding: finding.to_string(),
        factor: factors[j].name().to_string(),
        factor2: Some(factors[k].name().to_string()),
        strength,
        rank: 0,
        detail,
    }
}

/// The two factors with the strongest main effect on `finding`.
pub fn decisive<'a>(effects: &'a [Effect], finding: &str) -> Vec<&'a str> {
    effects
        .iter()
        .filter(|e| e.finding == finding && e.factor2.is_none())
        .take(2)
        .map(|e| e.factor.as_str())
        .collect()
}

/// The strongest main effects on `finding` in words: "f1 (0.62) and f2
/// (0.40)", or that no factor moves it (it holds everywhere or nowhere).
pub fn decided_by(effects: &[Effect], finding: &str) -> String {
    let top: Vec<&Effect> = effects
        .iter()
        .filter(|e| e.finding == finding && e.factor2.is_none() && e.strength > 0.0)
        .take(2)
        .collect();
    if top.is_empty() {
        return "no factor moves it".to_string();
    }
    let names: Vec<String> = top
        .iter()
        .map(|e| format!("{} ({:.2})", e.factor, e.strength))
        .collect();
    format!("decided most by {}", names.join(" and "))
}

/// A setting's distance to the default: the root-mean-square over factors of
/// the per-factor distance ([`Factor::distance`]; 1 where the default has no
/// level of the factor). 0 is the default, 1 differs in everything.
pub fn distance_to_default(
    factors: &[Factor],
    default: &[Option<Value>],
    values: &[Option<Value>],
) -> f64 {
    let sum: f64 = factors
        .iter()
        .zip(default.iter().zip(values))
        .map(|(f, (d, v))| match (d, v) {
            (Some(d), Some(v)) => f.distance(*d, *v).powi(2),
            _ => 1.0,
        })
        .sum();
    (sum / factors.len().max(1) as f64).sqrt()
}

/// The counted settings where every finding holds, nearest the default first
/// (at most `n`), with their distance.
pub fn nearest_all_hold(runs: &[SettingRun], factors: &[Factor], n: usize) -> Vec<(usize, f64)> {
    let default = &runs[0].setting.values;
    let mut hits: Vec<(usize, f64)> = runs
        .iter()
        .filter(|r| r.counted() && r.all_hold())
        .map(|r| {
            (
                r.setting.index,
                distance_to_default(factors, default, &r.setting.values),
            )
        })
        .collect();
    hits.sort_by(|a, b| a.1.total_cmp(&b.1));
    hits.truncate(n);
    hits
}
