//! The one-at-a-time settings: the base `attack-sim` params with exactly one
//! unstated modelling choice changed. A choice is any `attack-sim` param
//! named in `[params.choices]` with the values it takes; each value is an
//! override of the base, merged the way a profile is, so adding a choice is
//! one line of TOML.

use turret_pipeline::config::merge;
use turret_pipeline::validate::Invalid;
use turret_sim::{Case, SearchResult};

use crate::attack_sim::Params as BaseParams;

/// One run of the whole attack-sim sweep.
#[derive(Debug, Clone)]
pub struct Setting {
    /// The attack-sim param that differs from the base; `None` for the base.
    pub choice: Option<String>,
    /// Its value here, as the typed params hold it.
    pub value: toml::Value,
    pub params: BaseParams,
}

impl Setting {
    /// `default`, or `<param>=<value>`.
    pub fn label(&self) -> String {
        match &self.choice {
            None => "default".to_string(),
            Some(c) => format!("{c}={}", self.value_text()),
        }
    }

    /// The changed param, or `default`.
    pub fn choice_name(&self) -> &str {
        self.choice.as_deref().unwrap_or("default")
    }

    /// The value as the tables show it: numbers in their shortest form
    /// (`9`, `11.25`), names as they are.
    pub fn value_text(&self) -> String {
        value_text(&self.value)
    }
}

/// A param value as the tables show it: numbers in their shortest form
/// (`9`, `11.25`), names as they are.
pub fn value_text(value: &toml::Value) -> String {
    match value {
        toml::Value::Float(x) => x.to_string(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// One max-start-distance search of a setting's sweep: what the tables and
/// claims read of it (the engagements themselves are not kept).
#[derive(Debug, Clone, PartialEq)]
pub struct Search {
    pub case: Case,
    pub max_distance: f64,
    /// How many engagements the search ran.
    pub trials: usize,
}

impl Search {
    /// The search as attack-sim's claims take it; they read only the case
    /// and the max distance, so the engagement list stays empty.
    pub fn for_claims(&self) -> SearchResult {
        SearchResult {
            case: self.case,
            max_distance: self.max_distance,
            trials: Vec::new(),
        }
    }
}

/// One attack-sim claim under one setting: (claim id, holds, detail).
pub type Verdict = (&'static str, bool, String);

/// One reading of a reading-dependent claim under one setting: (claim id,
/// reading, holds).
pub type ReadingVerdict = (&'static str, String, bool);

/// The attack-sim sweep of one setting, with its claim verdicts.
pub struct SettingRun {
    pub setting: Setting,
    pub results: Vec<Search>,
    /// In attack-sim's order; a claim judged under readings holds as its
    /// chosen reading does.
    pub verdicts: Vec<Verdict>,
    /// Every reading of the claims judged under readings, chosen first.
    pub readings: Vec<ReadingVerdict>,
}

/// The base params as a TOML table (the form overrides merge into).
pub fn base_table(base: &BaseParams) -> Result<toml::Table, Invalid> {
    match toml::Value::try_from(base) {
        Ok(toml::Value::Table(t)) => Ok(t),
        _ => Err(Invalid::new("base", "does not serialise to a table")),
    }
}

/// The base (as a table) with `overrides` merged in as a profile merges,
/// typed; the error is the deserialiser's.
pub fn override_params(base: &toml::Table, overrides: &toml::Table) -> Result<BaseParams, String> {
    let mut t = base.clone();
    merge(&mut t, overrides);
    toml::Value::Table(t)
        .try_into()
        .map_err(|e: toml::de::Error| e.to_string())
}

/// The base with `param = value`, and that value as the typed params hold it.
fn with(
    base: &toml::Table,
    param: &str,
    value: &toml::Value,
) -> Result<(BaseParams, toml::Value), String> {
    let params = override_params(
        base,
        &toml::Table::from_iter([(param.to_string(), value.clone())]),
    )?;
    let typed = base_table(&params)
        .map_err(|e| e.rule)?
        .remove(param)
        .ok_or("is not an attack-sim param")?;
    Ok((params, typed))
}

/// The base first, then every non-base value of every choice, in the order
/// of `choices` (the base value of a choice is the base run, so it is not
/// repeated). Each choice must name an attack-sim param and list at least
/// three distinct values of its type, the base value among them.
pub fn settings(base: &BaseParams, choices: &toml::Table) -> Result<Vec<Setting>, Invalid> {
    let table = base_table(base)?;
    let mut out = vec![Setting {
        choice: None,
        value: toml::Value::String("default".into()),
        params: base.clone(),
    }];
    for (param, values) in choices {
        let field = format!("choices.{param}");
        let Some(base_value) = table.get(param) else {
            return Err(Invalid::new(field, "is not an attack-sim param"));
        };
        let Some(values) = values.as_array() else {
            return Err(Invalid::new(field, "must be a list of values"));
        };
        if values.len() < 3 {
            return Err(Invalid::new(field, "needs at least 3 values"));
        }
        let mut typed = Vec::with_capacity(values.len());
        for v in values {
            let (params, value) = with(&table, param, v)
                .map_err(|e| Invalid::new(&field, format!("value {v}: {e}")))?;
            if typed.iter().any(|(_, seen)| *seen == value) {
                return Err(Invalid::new(&field, format!("duplicate value {v}")));
            }
            typed.push((params, value));
        }
        if !typed.iter().any(|(_, v)| v == base_value) {
            return Err(Invalid::new(
                field,
                format!("must contain the base value {base_value}"),
            ));
        }
        out.extend(
            typed
                .into_iter()
                .filter(|(_, v)| v != base_value)
                .map(|(params, value)| Setting {
                    choice: Some(param.clone()),
                    value,
                    params,
                }),
        );
    }
    Ok(out)
}
