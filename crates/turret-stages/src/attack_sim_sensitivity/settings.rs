//! The one-at-a-time settings: the base `attack-sim` params with exactly one
//! unstated modelling choice changed. A choice is any `attack-sim` param
//! named in `[params.choices]` with the values it takes; each value is a
//! change of the base ([`Base::with_param`]), so adding a choice is one line
//! of TOML.

use turret_pipeline::validate::Invalid;

use crate::attack_sim::Params as BaseParams;
use crate::attack_sim::base::{Base, value_text};
use crate::attack_sim::sweep::SearchSummary;
use crate::attack_sim::verdicts::{ReadingVerdict, Verdict};

/// One run of the whole attack-sim sweep.
#[derive(Debug, Clone)]
pub struct Setting {
    /// The attack-sim param that differs from the base; `None` for the base.
    pub choice: Option<String>,
    /// Its value here, as the TOML gives it.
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

/// The attack-sim sweep of one setting, with its claim verdicts.
pub struct SettingRun {
    pub setting: Setting,
    pub results: Vec<SearchSummary>,
    /// In attack-sim's order; a claim judged under readings holds as its
    /// chosen reading does.
    pub verdicts: Vec<Verdict>,
    /// Every reading of the claims judged under readings, chosen first.
    pub readings: Vec<ReadingVerdict>,
}

/// The base first, then every non-base value of every choice, in the order
/// of `choices` (the base value of a choice is the base run, so it is not
/// repeated). Each choice must name an attack-sim param and list at least
/// three distinct values of its type, the base value among them (values
/// are compared as the typed params hold them: `9` and `9.0` are one).
pub fn settings(base: &Base, choices: &toml::Table) -> Result<Vec<Setting>, Invalid> {
    let mut out = vec![Setting {
        choice: None,
        value: toml::Value::String("default".into()),
        params: base.params().clone(),
    }];
    for (param, values) in choices {
        let field = format!("choices.{param}");
        if base.value(param).is_none() {
            return Err(Invalid::new(field, "is not an attack-sim param"));
        }
        let Some(values) = values.as_array() else {
            return Err(Invalid::new(field, "must be a list of values"));
        };
        if values.len() < 3 {
            return Err(Invalid::new(field, "needs at least 3 values"));
        }
        let mut typed: Vec<(BaseParams, &toml::Value)> = Vec::with_capacity(values.len());
        for v in values {
            let params = base
                .with_param(param, v)
                .map_err(|e| Invalid::new(&field, format!("value {v}: {e}")))?;
            if typed.iter().any(|(seen, _)| *seen == params) {
                return Err(Invalid::new(&field, format!("duplicate value {v}")));
            }
            typed.push((params, v));
        }
        if !typed.iter().any(|(p, _)| p == base.params()) {
            let base_value = base.value(param).unwrap_or_default();
            return Err(Invalid::new(
                field,
                format!("must contain the base value {base_value}"),
            ));
        }
        out.extend(
            typed
                .into_iter()
                .filter(|(p, _)| p != base.params())
                .map(|(params, value)| Setting {
                    choice: Some(param.clone()),
                    value: value.clone(),
                    params,
                }),
        );
    }
    Ok(out)
}
