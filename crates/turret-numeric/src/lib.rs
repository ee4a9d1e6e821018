//! The small numerics shared by the math crates and the stages: folding
//! angles ([`angle`]) and the summary statistics of a sample ([`stats`]).
//! No dependencies, so every crate can use it.
//!
//! The operation order of each function is part of its contract: the tables
//! of the pipeline are compared byte for byte across refactorings, so a
//! "simplification" that changes the last bit of a result is a change of
//! behaviour.

pub mod angle;
pub mod stats;
