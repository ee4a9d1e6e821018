//! The CLI's integration tests, one test binary: every binary links the
//! whole stack (polars, rerun), so one file per binary cost each `cargo test`
//! build four more such links. Each module is one concern, as the files were.

mod common;
mod errors;
mod interrupted;
mod shards;
mod site;
mod slurm;
