//! The [`Stage`] trait and its type-erased form used by the registry.
//!
//! A stage is a unit struct with a params type; the framework turns the TOML
//! into that type (rejecting unknown fields and broken rules) before any stage
//! runs, so bad input never leaves half-written results.

use serde::Serialize;
use serde::de::DeserializeOwned;
use sha2::{Digest, Sha256};

use crate::config::{Profile, StageConfig};
use crate::context::StageContext;
use crate::error::InputError;
use crate::validate::Validate;

/// One group of paper claims, recomputed.
pub trait Stage: Default + Send + Sync + 'static {
    type Params: DeserializeOwned + Serialize + Validate + Send + Sync + 'static;
    /// Fixed kebab-case name: `pipelines/<NAME>.toml`, `results/<NAME>/`.
    const NAME: &'static str;
    /// One line for `turret list` and the report.
    const TITLE: &'static str;
    fn run(&self, params: &Self::Params, ctx: &mut StageContext) -> anyhow::Result<()>;
}

type Runner = Box<dyn Fn(&mut StageContext) -> anyhow::Result<()> + Send + Sync>;

/// A stage with its params parsed, validated and hashed, ready to run.
pub struct PreparedStage {
    pub name: &'static str,
    pub title: &'static str,
    pub profile: Profile,
    pub config: StageConfig,
    /// The typed params as JSON (what the manifest records and the hash covers).
    pub params_json: serde_json::Value,
    pub params_hash: String,
    runner: Runner,
}

impl PreparedStage {
    pub fn run(&self, ctx: &mut StageContext) -> anyhow::Result<()> {
        (self.runner)(ctx)
    }
}

/// Object-safe view of a [`Stage`], for the registry.
pub trait DynStage: Send + Sync {
    fn name(&self) -> &'static str;
    fn title(&self) -> &'static str;
    fn prepare(&self, config: StageConfig, profile: Profile) -> Result<PreparedStage, InputError>;
}

impl<S: Stage> DynStage for S {
    fn name(&self) -> &'static str {
        S::NAME
    }
    fn title(&self) -> &'static str {
        S::TITLE
    }
    fn prepare(&self, config: StageConfig, profile: Profile) -> Result<PreparedStage, InputError> {
        let params: S::Params = typed_params(&config, profile)?;
        let params_json = serde_json::to_value(&params).map_err(|e| {
            InputError::in_file(&config.path, None, format!("params do not serialise: {e}"))
        })?;
        let params_hash = hash_inputs(S::NAME, profile, &config, &params_json);
        let runner: Runner = Box::new(move |ctx| S::default().run(&params, ctx));
        Ok(PreparedStage {
            name: S::NAME,
            title: S::TITLE,
            profile,
            config,
            params_json,
            params_hash,
            runner,
        })
    }
}

/// Deserialises the merged params into the stage's type and validates them.
fn typed_params<P: DeserializeOwned + Validate>(
    config: &StageConfig,
    profile: Profile,
) -> Result<P, InputError> {
    let merged = toml::Value::Table(config.params_for(profile));
    let params: P = serde_path_to_error::deserialize(merged).map_err(|e| {
        let path = e.path().to_string();
        let field = if path == "." {
            "params".to_string()
        } else {
            format!("params.{path}")
        };
        let rule = format!("{} (profile {})", e.inner(), profile.as_str());
        InputError::in_file(&config.path, Some(field), rule)
    })?;
    params.validate().map_err(|inv| {
        InputError::in_file(
            &config.path,
            Some(format!("params.{}", inv.field)),
            format!("{} (profile {})", inv.rule, profile.as_str()),
        )
    })?;
    Ok(params)
}

/// Everything that determines a stage's outputs, apart from the code itself.
fn hash_inputs(
    name: &str,
    profile: Profile,
    config: &StageConfig,
    params: &serde_json::Value,
) -> String {
    let claims = serde_json::to_string(&config.claims).unwrap_or_default();
    let mut h = Sha256::new();
    for part in [
        name,
        profile.as_str(),
        &config.seed.to_string(),
        &params.to_string(),
        &claims,
    ] {
        h.update(part.as_bytes());
        h.update([0u8]);
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}
