//! The stage framework of turret-repro.
//!
//! A *stage* recomputes one group of the paper's claims from first principles.
//! This crate owns everything around the math: loading and validating
//! `pipelines/<stage>.toml`, running stages with progress, writing their
//! outputs atomically (polars tables, rerun recordings, plotters figures, a
//! manifest), comparing reproduced values against the published ones in the
//! claim ledger, and rendering `results/REPORT.md` from `paper/*.md`.
//!
//! The math lives in `turret-theory`, `turret-shp` and `turret-sim`; the
//! stages in [`stages`] are thin glue from parameters to those crates and from
//! their results to tables, figures and recordings.

pub mod check;
pub mod claims;
pub mod config;
pub mod context;
pub mod error;
pub mod figure;
pub mod manifest;
pub mod paths;
pub mod report;
pub mod runner;
pub mod stage;
pub mod tables;
pub mod testing;
pub mod validate;

/// What a stage module needs, in one import.
pub mod prelude {
    pub use crate::claims::Reproduced;
    pub use crate::context::StageContext;
    pub use crate::figure::Figure;
    pub use crate::stage::Stage;
    pub use crate::validate::{
        Invalid, Validate, ensure_at_least, ensure_finite, ensure_nonempty, ensure_nonnegative,
        ensure_positive, ensure_range,
    };
    pub use anyhow::Context as _;
    pub use polars::prelude::{Column, DataFrame, NamedFrom, Series, df};
    pub use serde::{Deserialize, Serialize};
}
