//! The small numerics shared by the math crates and the stages: folding
//! angles ([`angle`]), the summary statistics of a sample ([`stats`]) and a
//! seeded case-resampling bootstrap with its percentile interval
//! ([`bootstrap`], the uncertainty of a fitted slope over the swept n).
//!
//! The operation order of each function is part of its contract: the tables
//! of the pipeline are compared byte for byte across refactorings, so a
//! "simplification" that changes the last bit of a result is a change of
//! behaviour.

pub mod angle;
pub mod bootstrap;
pub mod stats;
