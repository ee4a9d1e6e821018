//! The [`Stage`] trait: what a stage is (its type-erased form, prepared
//! from its TOML, is [`crate::prepared`]).
//!
//! A stage has one shape: [`Stage::compute`] turns validated params into
//! results (the only place that calls the math crates), [`Stage::claims`]
//! reads the reproduced value of each claim off those results (pure, so other
//! stages and tests can reuse it), and [`Stage::outputs`] writes tables,
//! figures and the recording from the results alone. The runner calls them in
//! that order. The framework turns the TOML into the params type (rejecting
//! unknown fields and broken rules) before any stage runs, so bad input never
//! leaves half-written results.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::claims::Reproduced;
use crate::compute::ComputeContext;
use crate::outputs::Outputs;
use crate::validate::{Invalid, Validate};

/// The reproduced value of each claim a stage checks, by the claim's short id
/// (the `id` of its `[[claims]]` entry in the TOML).
pub type Claims = BTreeMap<String, Reproduced>;

/// Builds [`Claims`] from `(id, value)` pairs.
pub fn claims_from<'a>(pairs: impl IntoIterator<Item = (&'a str, Reproduced)>) -> Claims {
    pairs
        .into_iter()
        .map(|(id, v)| (id.to_string(), v))
        .collect()
}

/// One group of paper claims, recomputed.
pub trait Stage: Default + Send + Sync + 'static {
    type Params: DeserializeOwned + Serialize + Validate + Send + Sync + 'static;
    type Results: Send + Sync;
    /// Fixed kebab-case name: `pipelines/<NAME>.toml`, `results/<NAME>/`.
    const NAME: &'static str;
    /// One line for `turret list` and the report.
    const TITLE: &'static str;
    /// A stage built on another stage's params (a member of the family whose
    /// library that stage is) names it: the params then get that stage's own
    /// `[params]` under `base`, read from `pipelines/<BASE_STAGE>.toml` under
    /// the same profile, with this stage's `[params.base]` merged over them as
    /// a profile merges. A member states only how its base differs, and a
    /// change to the base stage's TOML reaches it (and its params hash).
    const BASE_STAGE: Option<&'static str> = None;
    /// Reads and checks the files the params name (paths relative to the
    /// repo root `root`) and keeps what they hold in the params, before any
    /// stage runs: a bad file is then bad input (exit 2), never a half-run
    /// stage. Whatever it records in the serialised params (a checksum, a
    /// tool version) goes into the hash and the manifest. Most stages read
    /// no files.
    fn load_inputs(_p: &mut Self::Params, _root: &Path) -> Result<(), Invalid> {
        Ok(())
    }
    /// The only place that calls the math crates.
    fn compute(&self, p: &Self::Params, ctx: &ComputeContext) -> anyhow::Result<Self::Results>;
    /// Pure (no I/O): the reproduced value of each declared claim, by short id.
    fn claims(p: &Self::Params, r: &Self::Results) -> Claims;
    /// Tables, figures, recording (and other artifacts) from `r` alone; no recomputation.
    fn outputs(&self, p: &Self::Params, r: &Self::Results, out: &mut Outputs)
    -> anyhow::Result<()>;
}
