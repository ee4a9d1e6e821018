//! Sweeps beyond one machine: a stage's independent cells split into shards,
//! the shards checked into one complete set, and Slurm job arrays that run
//! them.
//!
//! A stage declares `n_cells` independent work units. A [`ShardSpec`] `K/N`
//! picks the cells of shard K of N ([`shard`]); each shard lands in its own
//! directory under `results/<stage>/shards/` with a [`ShardManifest`],
//! committed atomically ([`shard_dir`]). Before a merge, [`shard_set`] decides
//! from the manifests alone whether the N shards are complete and current,
//! and if not names every missing, stale or duplicate shard and the shards to
//! rerun. [`slurm`] renders the sbatch scripts (a job array of shard runs and
//! a merge job that waits for all of them with `afterok`) and submits them.
//!
//! The crate knows no stage and does no numerics: a stage's cells are opaque
//! values to it, which is what lets the unsharded run and the merged shards
//! go through the same per-cell code.

pub mod local;
pub mod shard;
pub mod shard_dir;
pub mod shard_set;
pub mod slurm;

pub use shard::{ShardManifest, ShardSpec, ShardSpecError};
pub use shard_set::{CompleteSet, Expected, IncompleteSet};
