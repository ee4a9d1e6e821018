//! The model space and its seeded design.
//!
//! A *factor* is one unstated choice of the simulator: a continuous range of
//! one attack-sim param (`{ range = [lo, hi] }`, optionally `scale = "log"`),
//! or a list of levels (`{ levels = [...] }`), each either a value of the
//! attack-sim param the factor is named after, or, for a factor that is no
//! param (e.g. `swarm`), a table of params set together. A *setting* is the
//! attack-sim base with every factor at one value ([`Base::with`]: the
//! changes merged into the base the way a profile is).
//!
//! The design is a Latin hypercube over the continuous factors (each range
//! cut into `n` equal strata, every stratum used once, a uniform point inside
//! it) and balanced levels for the discrete ones (each level `n / L` times,
//! the remainder going to the first levels, in a shuffled order), all drawn
//! from one ChaCha8 stream seeded by `design.seed`, factor by factor in the
//! TOML's order. Setting 0 is the attack-sim default itself, for reference;
//! settings 1..=n are the design.

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand::{Rng, RngExt};
use rand_chacha::ChaCha8Rng;
use turret_pipeline::validate::{Invalid, Validate};

use crate::attack_sim::Params as BaseParams;
use crate::attack_sim::base::{Base, value_text};

/// One unstated choice and the values it may take.
#[derive(Debug, Clone, PartialEq)]
pub enum Factor {
    Range {
        name: String,
        lo: f64,
        hi: f64,
        /// Sampled uniformly in log(x) (for choices spanning decades).
        log: bool,
    },
    Levels {
        name: String,
        /// Each level as the override table it applies.
        levels: Vec<toml::Table>,
        /// How the tables show each level.
        labels: Vec<String>,
    },
}

/// A factor's value in one setting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Number(f64),
    Level(usize),
}

impl Factor {
    pub fn name(&self) -> &str {
        match self {
            Factor::Range { name, .. } | Factor::Levels { name, .. } => name,
        }
    }

    /// The override this factor applies at `value`.
    fn overrides(&self, value: Value) -> toml::Table {
        match (self, value) {
            (Factor::Range { name, .. }, Value::Number(x)) => {
                toml::Table::from_iter([(name.clone(), toml::Value::Float(x))])
            }
            (Factor::Levels { levels, .. }, Value::Level(k)) => levels[k].clone(),
            _ => unreachable!("a value of the other kind of factor"),
        }
    }

    /// The value as the tables show it.
    pub fn text(&self, value: Value) -> String {
        match (self, value) {
            (_, Value::Number(x)) => format!("{x:.4}"),
            (Factor::Levels { labels, .. }, Value::Level(k)) => labels[k].clone(),
            (Factor::Range { .. }, Value::Level(_)) => unreachable!(),
        }
    }

    /// Where `value` sits in the factor's span, in [0, 1] (log scale for a
    /// log factor; the level index over the level count for levels).
    pub fn unit(&self, value: Value) -> f64 {
        match (self, value) {
            (Factor::Range { lo, hi, log, .. }, Value::Number(x)) => {
                if *log {
                    (x.ln() - lo.ln()) / (hi.ln() - lo.ln())
                } else {
                    (x - lo) / (hi - lo)
                }
            }
            (Factor::Levels { levels, .. }, Value::Level(k)) => {
                k as f64 / (levels.len().max(2) - 1) as f64
            }
            _ => unreachable!(),
        }
    }

    /// A distance between two values of this factor in [0, 1]: the share of
    /// the span for a range, 0 or 1 for levels (they are unordered).
    pub fn distance(&self, a: Value, b: Value) -> f64 {
        match (a, b) {
            (Value::Level(i), Value::Level(j)) => f64::from(u8::from(i != j)),
            _ => (self.unit(a) - self.unit(b)).abs(),
        }
    }
}

/// Reads `[factors]`: every entry is `{ range = [lo, hi], scale = ... }` or
/// `{ levels = [...] }`, checked against the base's params.
pub fn factors(base: &Base, table: &toml::Table) -> Result<Vec<Factor>, Invalid> {
    let mut out = Vec::with_capacity(table.len());
    for (name, spec) in table {
        let field = format!("factors.{name}");
        let Some(spec) = spec.as_table() else {
            return Err(Invalid::new(
                field,
                "must be { range = [lo, hi] } or { levels = [...] }",
            ));
        };
        if let Some(bad) = spec
            .keys()
            .find(|k| !["range", "scale", "levels"].contains(&k.as_str()))
        {
            return Err(Invalid::new(
                field,
                format!("unknown key {bad:?} (range, scale, levels)"),
            ));
        }
        let factor = match (spec.get("range"), spec.get("levels")) {
            (Some(range), None) => range_factor(base, name, range, spec.get("scale"))?,
            (None, Some(levels)) => levels_factor(base, name, levels)?,
            _ => return Err(Invalid::new(field, "needs exactly one of range or levels")),
        };
        // Every value of the factor must give a valid attack-sim run on the
        // base (a setting that breaks only the hold-height rule in
        // combination is degenerate, see `degenerate`).
        for value in probe_values(&factor) {
            let p = base
                .with(&factor.overrides(value))
                .map_err(|e| Invalid::new(&field, format!("value {}: {e}", factor.text(value))))?;
            if degenerate(&p).is_none() {
                p.validate().map_err(|e| {
                    Invalid::new(
                        &field,
                        format!("value {}: {} ({})", factor.text(value), e.rule, e.field),
                    )
                })?;
            }
        }
        if let Some((other, param)) = shared_param(&out, &factor) {
            return Err(Invalid::new(
                field,
                format!("sets {param}, which factor {other} sets too"),
            ));
        }
        out.push(factor);
    }
    Ok(out)
}

/// The params a factor sets.
fn params_set(f: &Factor) -> Vec<String> {
    match f {
        Factor::Range { name, .. } => vec![name.clone()],
        Factor::Levels { levels, .. } => {
            let mut keys: Vec<String> = levels.iter().flat_map(|l| l.keys().cloned()).collect();
            keys.sort();
            keys.dedup();
            keys
        }
    }
}

/// A param `f` sets that an earlier factor sets too (overrides would collide).
fn shared_param(earlier: &[Factor], f: &Factor) -> Option<(String, String)> {
    let mine = params_set(f);
    earlier.iter().find_map(|e| {
        params_set(e)
            .into_iter()
            .find(|k| mine.contains(k))
            .map(|k| (e.name().to_string(), k))
    })
}

fn probe_values(f: &Factor) -> Vec<Value> {
    match f {
        Factor::Range { lo, hi, .. } => vec![Value::Number(*lo), Value::Number(*hi)],
        Factor::Levels { levels, .. } => (0..levels.len()).map(Value::Level).collect(),
    }
}

fn range_factor(
    base: &Base,
    name: &str,
    range: &toml::Value,
    scale: Option<&toml::Value>,
) -> Result<Factor, Invalid> {
    let field = format!("factors.{name}");
    if !matches!(base.value(name), Some(serde_json::Value::Number(x)) if x.is_f64()) {
        return Err(Invalid::new(
            field,
            "a range needs a real-valued attack-sim param of that name (unknown factor)",
        ));
    }
    let xs: Vec<f64> = range
        .as_array()
        .map(|a| a.iter().filter_map(toml_f64).collect())
        .unwrap_or_default();
    if xs.len() != 2 || !xs.iter().all(|x| x.is_finite()) || xs[0] >= xs[1] {
        return Err(Invalid::new(
            field,
            "range must be [lo, hi] with finite lo < hi",
        ));
    }
    let log = match scale.map(|s| s.as_str()) {
        None | Some(Some("linear")) => false,
        Some(Some("log")) => true,
        _ => return Err(Invalid::new(field, "scale must be \"linear\" or \"log\"")),
    };
    if log && xs[0] <= 0.0 {
        return Err(Invalid::new(field, "a log range needs lo > 0"));
    }
    Ok(Factor::Range {
        name: name.to_string(),
        lo: xs[0],
        hi: xs[1],
        log,
    })
}

fn toml_f64(v: &toml::Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

fn levels_factor(base: &Base, name: &str, levels: &toml::Value) -> Result<Factor, Invalid> {
    let field = format!("factors.{name}");
    let Some(levels) = levels.as_array() else {
        return Err(Invalid::new(field, "levels must be a list"));
    };
    if levels.len() < 2 {
        return Err(Invalid::new(field, "needs at least 2 levels"));
    }
    let is_param = base.value(name).is_some();
    let mut tables = Vec::with_capacity(levels.len());
    let mut labels = Vec::with_capacity(levels.len());
    for v in levels {
        let t = match (is_param, v) {
            (true, _) => toml::Table::from_iter([(name.to_string(), v.clone())]),
            (false, toml::Value::Table(t)) => {
                if let Some(bad) = t.keys().find(|k| base.value(k).is_none()) {
                    return Err(Invalid::new(
                        &field,
                        format!("level sets {bad:?}, not an attack-sim param"),
                    ));
                }
                if t.is_empty() {
                    return Err(Invalid::new(
                        &field,
                        "a level table must set at least one param",
                    ));
                }
                t.clone()
            }
            (false, _) => {
                return Err(Invalid::new(
                    field,
                    "not an attack-sim param (unknown factor): its levels must be tables of params",
                ));
            }
        };
        let label = if is_param {
            value_text(v)
        } else {
            t.iter()
                .map(|(k, v)| format!("{k}={}", value_text(v)))
                .collect::<Vec<_>>()
                .join(" ")
        };
        if labels.contains(&label) {
            return Err(Invalid::new(field, format!("duplicate level {label}")));
        }
        tables.push(t);
        labels.push(label);
    }
    Ok(Factor::Levels {
        name: name.to_string(),
        levels: tables,
        labels,
    })
}

/// Why a setting cannot be judged, if it cannot: a drone that cannot hold
/// its height at full tilt (thrust-to-weight times cos(max tilt) below 1)
/// sinks whenever it flies flat out, so it cannot climb to the formation.
pub fn degenerate(p: &BaseParams) -> Option<String> {
    let vertical = p.thrust_to_weight * p.max_tilt_deg.to_radians().cos();
    (vertical < 1.0).then(|| {
        format!(
            "cannot hold height at full tilt: thrust_to_weight {:.3} x cos({:.1} deg) = {vertical:.3} < 1",
            p.thrust_to_weight, p.max_tilt_deg
        )
    })
}

/// Each factor's value in every design setting (index 0 is setting 1):
/// `values[setting - 1][factor]`.
pub fn sample(factors: &[Factor], n: usize, seed: u64) -> Vec<Vec<Value>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let columns: Vec<Vec<Value>> = factors.iter().map(|f| column(f, n, &mut rng)).collect();
    (0..n)
        .map(|i| columns.iter().map(|c| c[i]).collect())
        .collect()
}

/// One factor's column of the design.
fn column(f: &Factor, n: usize, rng: &mut impl Rng) -> Vec<Value> {
    match f {
        Factor::Range { lo, hi, log, .. } => {
            let mut strata: Vec<usize> = (0..n).collect();
            strata.shuffle(rng);
            strata
                .into_iter()
                .map(|s| {
                    let u = (s as f64 + rng.random_range(0.0..1.0)) / n as f64;
                    Value::Number(if *log {
                        (lo.ln() + u * (hi.ln() - lo.ln())).exp()
                    } else {
                        lo + u * (hi - lo)
                    })
                })
                .collect()
        }
        Factor::Levels { levels, .. } => {
            let mut ks: Vec<usize> = (0..n).map(|i| i % levels.len()).collect();
            ks.shuffle(rng);
            ks.into_iter().map(Value::Level).collect()
        }
    }
}

/// One point of the model space.
#[derive(Debug, Clone)]
pub struct Setting {
    /// 0 for the attack-sim default, 1..=n for the design.
    pub index: usize,
    /// Each factor's value (for the default: the base's, where a level
    /// matches it; `None` where no level does).
    pub values: Vec<Option<Value>>,
    pub params: BaseParams,
    /// Why it is not judged, if it is not.
    pub degenerate: Option<String>,
}

impl Setting {
    pub fn is_default(&self) -> bool {
        self.index == 0
    }
}

/// Each factor's value in the base: the param's own value for a range, the
/// level that leaves the base as it is for levels (if one does).
pub fn base_values(base: &Base, factors: &[Factor]) -> Vec<Option<Value>> {
    factors
        .iter()
        .map(|f| match f {
            Factor::Range { name, .. } => {
                base.value(name).and_then(|x| x.as_f64()).map(Value::Number)
            }
            Factor::Levels { levels, .. } => levels
                .iter()
                .position(|l| base.with(l).is_ok_and(|p| &p == base.params()))
                .map(Value::Level),
        })
        .collect()
}

/// Setting `index` (0 = the default) of the design `values` (from [`sample`]).
pub fn setting(
    base: &Base,
    factors: &[Factor],
    values: &[Vec<Value>],
    index: usize,
) -> Result<Setting, Invalid> {
    if index == 0 {
        return Ok(Setting {
            index,
            values: base_values(base, factors),
            params: base.params().clone(),
            degenerate: degenerate(base.params()),
        });
    }
    let row = values
        .get(index - 1)
        .ok_or_else(|| Invalid::new("design.settings", format!("no setting {index}")))?;
    let mut overrides = toml::Table::new();
    for (f, &v) in factors.iter().zip(row) {
        overrides.extend(f.overrides(v));
    }
    let params = base
        .with(&overrides)
        .map_err(|e| Invalid::new("factors", format!("setting {index}: {e}")))?;
    let degenerate = degenerate(&params);
    if degenerate.is_none() {
        params.validate().map_err(|e| {
            Invalid::new(
                "factors",
                format!("setting {index}: {} ({})", e.rule, e.field),
            )
        })?;
    }
    Ok(Setting {
        index,
        values: row.iter().copied().map(Some).collect(),
        params,
        degenerate,
    })
}
