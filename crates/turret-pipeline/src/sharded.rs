//! Sharded runs of a shardable stage: computing shard K of N into
//! `results/<stage>/shards/`, checking the shards found there into one
//! complete, current set, and merging that set into the stage's results
//! through the very reduction an unsharded run uses.
//!
//! The shard bookkeeping (specs, folders, verdicts) is `turret-cluster`'s;
//! this module ties it to prepared stages and the runner.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, anyhow};
use indicatif::MultiProgress;
use turret_cluster::shard::{gather, shards_dir};
use turret_cluster::shard_dir::{StagedShard, scan};
use turret_cluster::shard_set::{FoundShard, verdict};
use turret_cluster::{CompleteSet, Expected, IncompleteSet, ShardManifest, ShardSpec};

use crate::cells::{EncodedCell, Sharding};
use crate::compute::ComputeContext;
use crate::error::{InputError, PipelineError};
use crate::manifest::tool_version;
use crate::paths::Paths;
use crate::prepared::DynStage;
use crate::prepared::PreparedStage;
use crate::runner::{self, Outcome, Work, run_prepared, run_prepared_with};

/// The file of a shard folder that holds its cells, in the shard's order.
pub const CELLS_FILE: &str = "cells.json";

/// The stage's cells, or an input error saying it cannot be sharded.
pub fn sharding(p: &PreparedStage) -> Result<&Sharding, InputError> {
    p.sharding.as_ref().ok_or_else(|| {
        InputError::new(format!(
            "stage `{}` is not shardable: it does not split into cells",
            p.name
        ))
    })
}

/// `turret reproduce --only STAGE --shard K/N`: computes the cells of shard
/// K of N and commits them as one shard folder. Writes nothing else.
pub fn run_shard(
    paths: &Paths,
    p: &PreparedStage,
    spec: ShardSpec,
    multi: &MultiProgress,
) -> Result<PathBuf, PipelineError> {
    let s = sharding(p)?;
    let cells: Vec<usize> = spec.cells(s.n_cells).collect();
    let ctx = ComputeContext::new(p.name, p.profile, p.config.seed, multi.clone());
    let start = Instant::now();
    let computed = s
        .compute(&cells, &ctx)
        .with_context(|| format!("stage `{}` shard {spec} failed", p.name))?;
    let dir = shards_dir(&paths.out, p.name);
    let staged = StagedShard::create(&dir, spec)
        .with_context(|| format!("staging shard {spec} in {}", dir.display()))?;
    let text = serde_json::to_string(&computed).context("encoding the cells")?;
    std::fs::write(staged.dir().join(CELLS_FILE), text)
        .with_context(|| format!("writing the cells of shard {spec}"))?;
    let manifest = ShardManifest {
        stage: p.name.to_string(),
        profile: p.profile.as_str().to_string(),
        params_hash: p.params_hash.clone(),
        shard: spec,
        n_cells: s.n_cells,
        cells,
        tool_version: tool_version(),
        wall_time_s: start.elapsed().as_secs_f64(),
    };
    let done = staged
        .commit(&manifest)
        .with_context(|| format!("committing shard {spec}"))?;
    Ok(done)
}

/// What the shards folder of a stage holds, for the current params.
pub enum ShardState {
    /// No shard at all.
    None,
    Complete(CompleteSet),
    Incomplete(IncompleteSet),
}

/// The shards of `p` found on disk, judged against its current params. The
/// split N is the one most shard manifests name (ties: the smaller N), so a
/// stray shard of another split is named as stale rather than deciding N.
pub fn shard_state(paths: &Paths, p: &PreparedStage) -> Result<ShardState, PipelineError> {
    let s = sharding(p)?;
    let found = found_shards(paths, p)?;
    if found.is_empty() {
        return Ok(ShardState::None);
    }
    // With no readable manifest at all, any N shows the unreadable folders.
    let count = common_count(&found).unwrap_or(1);
    Ok(match judge(p, s, count, &found) {
        Ok(set) => ShardState::Complete(set),
        Err(set) => ShardState::Incomplete(set),
    })
}

fn found_shards(paths: &Paths, p: &PreparedStage) -> Result<Vec<FoundShard>, PipelineError> {
    let dir = shards_dir(&paths.out, p.name);
    if !dir.exists() {
        return Ok(Vec::new());
    }
    scan(&dir).map_err(|e| anyhow!("reading {}: {e}", dir.display()).into())
}

/// The verdict on `found` for a split into `count` under `p`'s current params.
pub fn judge(
    p: &PreparedStage,
    s: &Sharding,
    count: u32,
    found: &[FoundShard],
) -> Result<CompleteSet, IncompleteSet> {
    let expected = Expected {
        stage: p.name.to_string(),
        params_hash: p.params_hash.clone(),
        count,
        n_cells: s.n_cells,
        tool_version: Some(tool_version()),
    };
    verdict(&expected, found)
}

/// The shard count most readable manifests agree on.
fn common_count(found: &[FoundShard]) -> Option<u32> {
    let mut votes: BTreeMap<u32, usize> = BTreeMap::new();
    for m in found.iter().filter_map(|f| f.manifest.as_ref().ok()) {
        *votes.entry(m.shard.count()).or_default() += 1;
    }
    let best = votes.values().copied().max()?;
    votes.into_iter().find(|(_, v)| *v == best).map(|(n, _)| n)
}

/// `turret merge STAGE`: the complete, current shard set reduced into the
/// stage's results, ledger and report aside (the caller writes those). An
/// incomplete set is an input error naming every problem; nothing is written.
pub fn merge(
    paths: &Paths,
    p: &PreparedStage,
    commit: &str,
    multi: &MultiProgress,
) -> Result<Outcome, PipelineError> {
    match shard_state(paths, p)? {
        ShardState::None => Err(InputError::new(format!(
            "no shards of `{}` in {}: run `turret reproduce --only {} --shard K/N` for every K first",
            p.name,
            shards_dir(&paths.out, p.name).display(),
            p.name
        ))
        .into()),
        ShardState::Incomplete(set) => Err(InputError::new(format!(
            "cannot merge: {set}\nnothing was written"
        ))
        .into()),
        ShardState::Complete(set) => merge_set(paths, p, &set, commit, multi),
    }
}

/// Reads and gathers the cells of a complete set, then runs the stage's
/// reduction into its results like an unsharded run.
pub fn merge_set(
    paths: &Paths,
    p: &PreparedStage,
    set: &CompleteSet,
    commit: &str,
    multi: &MultiProgress,
) -> Result<Outcome, PipelineError> {
    let s = sharding(p)?;
    let count = set.shards.len() as u32;
    let parts = set
        .shards
        .iter()
        .map(|(spec, dir)| Ok((*spec, read_cells(dir, *spec)?)))
        .collect::<Result<Vec<_>, InputError>>()?;
    let cells = gather(s.n_cells, count, parts)
        .map_err(|e| InputError::new(format!("cannot merge `{}`: {e}", p.name)))?;
    run_prepared_with(paths, p, commit, multi, Work::Merge { count, cells })
}

fn read_cells(dir: &Path, spec: ShardSpec) -> Result<Vec<EncodedCell>, InputError> {
    let path = dir.join(CELLS_FILE);
    let bad = |rule: String| {
        InputError::in_file(
            &path,
            None,
            format!("shard {spec}: {rule}; rerun that shard"),
        )
    };
    let text = std::fs::read_to_string(&path).map_err(|e| bad(format!("unreadable: {e}")))?;
    serde_json::from_str(&text).map_err(|e| bad(format!("not a JSON list of cells: {e}")))
}

/// A run of `p` in the plain `reproduce`: a shardable stage whose shards
/// folder holds a complete, current set is merged from it; an incomplete set
/// is ignored (and said so, with the verdict); anything else is computed.
pub fn run_or_merge(
    paths: &Paths,
    p: &PreparedStage,
    commit: &str,
    multi: &MultiProgress,
) -> Result<Outcome, PipelineError> {
    if p.sharding.is_none() {
        return run_prepared(paths, p, commit, multi);
    }
    match shard_state(paths, p)? {
        ShardState::None => run_prepared(paths, p, commit, multi),
        ShardState::Complete(set) => {
            say(
                multi,
                &format!("{:<18} merging its {} shards", p.name, set.shards.len()),
            );
            merge_set(paths, p, &set, commit, multi)
        }
        ShardState::Incomplete(set) => {
            say(
                multi,
                &format!("{:<18} shards ignored, computing in one go: {set}", p.name),
            );
            run_prepared(paths, p, commit, multi)
        }
    }
}

fn say(multi: &MultiProgress, line: &str) {
    multi.suspend(|| eprintln!("{line}"));
}

/// The one stage named, prepared (its TOML loaded and validated) and shardable.
pub fn prepare_shardable(
    paths: &Paths,
    registry: &[&'static dyn DynStage],
    name: &str,
    profile: crate::config::Profile,
) -> Result<PreparedStage, PipelineError> {
    let selected = runner::resolve(registry, &[name.to_string()])?;
    if let Some(s) = selected.iter().find(|s| !s.shardable()) {
        let shardable: Vec<&str> = registry
            .iter()
            .filter(|s| s.shardable())
            .map(|s| s.name())
            .collect();
        return Err(InputError::new(format!(
            "stage `{}` is not shardable: it does not split into cells (shardable stages: {})",
            s.name(),
            shardable.join(", ")
        ))
        .into());
    }
    let mut prepared = runner::prepare(paths, &selected, profile)?;
    let p = prepared.pop().expect("one stage resolved");
    runner::ensure_writable(&paths.out)?;
    Ok(p)
}

/// `turret merge STAGE`: merge, then the ledger and report over every stage.
pub fn merge_stage(
    paths: &Paths,
    registry: &[&'static dyn DynStage],
    name: &str,
    profile: crate::config::Profile,
) -> Result<Outcome, PipelineError> {
    let p = prepare_shardable(paths, registry, name, profile)?;
    let commit = crate::manifest::git_commit(&paths.root);
    // A merge writes results like a run, so it clears a dead run's leftovers
    // first, as `turret reproduce` does.
    for line in crate::staging::sweep_stale(&paths.out).map_err(PipelineError::Failed)? {
        eprintln!("{line}");
    }
    let outcome = merge(paths, &p, &commit, &MultiProgress::new())?;
    runner::write_ledger_and_report(paths, registry)?;
    Ok(outcome)
}
