//! The stage framework of turret-repro.
//!
//! A *stage* recomputes one group of the paper's claims from first principles
//! in one shape ([`stage::Stage`]: compute, then claims, then outputs). This
//! crate owns everything around the math: loading and validating
//! `pipelines/<stage>.toml`, running stages with progress, writing their
//! outputs atomically (polars tables, rerun recordings, plotters figures, a
//! manifest), comparing reproduced values against the published ones in the
//! claim ledger (each claim's kind, each non-passing row's class and its
//! cause, filled from the run: [`verdict`], [`cause`]), and rendering
//! `results/REPORT.md` and the website `results/site/` ([`site`]) from
//! `paper/*.md`.
//!
//! It knows no stage by name: the stages live in `turret-stages`, whose
//! registry the CLI hands to [`runner`], [`report`] and [`site`]. The math lives in
//! `turret-theory`, `turret-shp`, `turret-sim` and `turret-terrain`.

pub mod cause;
pub mod cells;
pub mod check;
pub mod claims;
pub mod compute;
pub mod config;
pub mod error;
pub mod figure;
pub mod manifest;
pub mod outputs;
pub mod paths;
pub mod prepared;
pub mod profile;
pub mod recording_content;
pub mod report;
pub mod reproduce;
pub mod runner;
pub mod sharded;
pub mod site;
pub mod stage;
pub mod staging;
pub mod tables;
pub mod testing;
pub mod validate;
pub mod verdict;
pub mod writeup;

/// What a stage module needs, in one import.
pub mod prelude {
    pub use crate::cells::{Cells, compute_all, paired};
    pub use crate::claims::{Ends, Reproduced};
    pub use crate::compute::ComputeContext;
    pub use crate::figure::Figure;
    pub use crate::outputs::Outputs;
    pub use crate::stage::{Claims, Stage, claims_from};
    pub use crate::validate::{
        Invalid, Validate, ensure_at_least, ensure_count, ensure_finite, ensure_len,
        ensure_nonempty, ensure_nonnegative, ensure_positive, ensure_range,
    };
    pub use anyhow::Context as _;
    pub use polars::prelude::{Column, DataFrame, NamedFrom, Series, df};
    pub use serde::{Deserialize, Serialize};
}
