//! attack-sim's params as the stages of its family hold them: [`Base`] is
//! the typed params together with the TOML table they were read from
//! (`pipelines/attack-sim.toml` under the run's profile, with the member's
//! own `[params.base]` merged over it; see `Stage::BASE_STAGE`). A *setting*
//! of the family, the base with some params changed by name (a choice of
//! the sensitivity stage, a factor of the model-space stage), is that table
//! with the changes merged in the way a profile is, read once into typed
//! params. Code that changes a param it knows changes it directly instead
//! (`Params { full_effort: false, ..base.params().clone() }`). The table is
//! the base's source, so the typed params are read-only: a different base
//! is [`Base::changed`].

use serde::de::Error as _;
use turret_pipeline::config::merge;
use turret_pipeline::prelude::*;

use super::params::Params;

#[derive(Debug, Clone)]
pub struct Base {
    params: Params,
    /// What `params` were read from.
    table: toml::Table,
}

impl Base {
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// This base with `overrides` merged in, as a base of further settings.
    pub fn changed(&self, overrides: &toml::Table) -> Result<Self, String> {
        let mut table = self.table.clone();
        merge(&mut table, overrides);
        Ok(Self {
            params: typed(table.clone())?,
            table,
        })
    }

    /// The base with `overrides` merged in, typed (the error is the
    /// deserialiser's); not validated: the caller decides what a broken
    /// setting means.
    pub fn with(&self, overrides: &toml::Table) -> Result<Params, String> {
        let mut table = self.table.clone();
        merge(&mut table, overrides);
        typed(table)
    }

    /// The base with the one param `param` set to `value`.
    pub fn with_param(&self, param: &str, value: &toml::Value) -> Result<Params, String> {
        self.with(&toml::Table::from_iter([(
            param.to_string(),
            value.clone(),
        )]))
    }

    /// The base's value of `param` as the typed params hold it (as the
    /// manifest records it), if attack-sim has such a param.
    pub fn value(&self, param: &str) -> Option<serde_json::Value> {
        match serde_json::to_value(&self.params) {
            Ok(serde_json::Value::Object(mut fields)) => fields.remove(param),
            _ => None,
        }
    }
}

/// `table` as typed params; the error names the offending param.
fn typed(table: toml::Table) -> Result<Params, String> {
    serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
        let path = e.path().to_string();
        if path == "." {
            e.inner().to_string()
        } else {
            format!("{path}: {}", e.inner())
        }
    })
}

/// The typed params alone: the hash and the manifest see what a run uses.
impl Serialize for Base {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.params.serialize(s)
    }
}

impl<'de> Deserialize<'de> for Base {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let table = toml::Table::deserialize(d)?;
        let params = typed(table.clone()).map_err(D::Error::custom)?;
        Ok(Self { params, table })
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
