//! The sharded commands of `turret`: one shard of a stage, the merge of its
//! shards, and the Slurm sweep (job array of shards plus an afterok merge).
//! The shard bookkeeping is `turret-cluster`'s, the runs `turret-pipeline`'s;
//! this module turns command-line options into those calls.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use turret_cluster::shard::shards_dir;
use turret_cluster::shard_dir::scan;
use turret_cluster::slurm::{Sbatch, SlurmError, SweepRequest};
use turret_cluster::{IncompleteSet, ShardSpec};
use turret_pipeline::config::Profile;
use turret_pipeline::error::{InputError, PipelineError};
use turret_pipeline::paths::Paths;
use turret_pipeline::runner::Outcome;
use turret_pipeline::sharded::{self, judge, sharding};
use turret_stages::registry;

/// `turret reproduce --only STAGE --shard K/N`.
pub fn shard(
    paths: &Paths,
    only: &[String],
    profile: Profile,
    spec: ShardSpec,
) -> Result<ExitCode, PipelineError> {
    let [name] = only else {
        return Err(InputError::new(format!(
            "--shard {spec} needs exactly one stage: `--only STAGE` (got {})",
            only.len()
        ))
        .into());
    };
    let p = sharded::prepare_shardable(paths, &registry(), name, profile)?;
    let dir = sharded::run_shard(paths, &p, spec, &indicatif::MultiProgress::new())?;
    println!("shard {spec} of `{name}` written to {}", dir.display());
    Ok(ExitCode::SUCCESS)
}

/// `turret merge STAGE`.
pub fn merge(paths: &Paths, name: &str, profile: Profile) -> Result<ExitCode, PipelineError> {
    let outcome = sharded::merge_stage(paths, &registry(), name, profile)?;
    if let Outcome::Ran { claims, .. } = outcome {
        let ok = claims.iter().filter(|c| c.status.is_success()).count();
        println!(
            "merged `{name}` into {}: {ok}/{} claims reproduce or hold",
            paths.stage_dir(name).display(),
            claims.len()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The options of `turret slurm`.
pub struct SlurmArgs {
    pub stage: String,
    pub tasks: u32,
    pub profile: Profile,
    pub partition: Option<String>,
    pub time: Option<String>,
    pub cpus: Option<u32>,
    pub dry_run: bool,
    pub resubmit_failed: bool,
}

/// `turret slurm STAGE --tasks N ...`.
pub fn slurm(paths: &Paths, a: SlurmArgs) -> Result<ExitCode, PipelineError> {
    let p = sharded::prepare_shardable(paths, &registry(), &a.stage, a.profile)?;
    let s = sharding(&p)?;
    let found = scan(&shards_dir(&paths.out, &a.stage))
        .map_err(|e| anyhow::anyhow!("reading the shards of `{}`: {e}", a.stage))?;
    let verdict = judge(&p, s, a.tasks.max(1), &found);
    let only = if a.resubmit_failed {
        match verdict {
            Ok(_) => {
                println!(
                    "all {} shards of `{}` are present and current: nothing to resubmit; run `turret merge {}`",
                    a.tasks, a.stage, a.stage
                );
                return Ok(ExitCode::SUCCESS);
            }
            Err(set) if !set.rerun_suffices() => {
                return Err(InputError::new(format!("cannot resubmit: {set}")).into());
            }
            Err(set) => Some(set.rerun),
        }
    } else {
        warn_about_leftovers(&verdict.err());
        None
    };
    let request = SweepRequest {
        stage: a.stage.clone(),
        tasks: a.tasks,
        only,
        profile: a.profile.as_str().to_string(),
        out_dir: absolute(&paths.out)?,
        workdir: absolute(&paths.root)?,
        turret: vec![current_exe()?],
        partition: a.partition,
        time: a.time,
        cpus_per_task: a.cpus,
    };
    let plan = request.plan().map_err(|e| InputError::new(e.to_string()))?;
    if a.dry_run {
        println!("{}", plan.dry_run());
        return Ok(ExitCode::SUCCESS);
    }
    let submission = Sbatch::from_path_env()
        .and_then(|sbatch| plan.submit(&sbatch))
        .map_err(slurm_error)?;
    println!("{}", submission.follow_up());
    Ok(ExitCode::SUCCESS)
}

/// A fresh sweep over shards that the new set will not replace (another
/// split, another stage, a duplicate) would block its merge: say so now.
fn warn_about_leftovers(verdict: &Option<IncompleteSet>) {
    if let Some(set) = verdict
        && !set.rerun_suffices()
    {
        eprintln!(
            "warning: the shards folder holds shards this sweep does not replace; its merge will refuse them:\n{set}"
        );
    }
}

fn slurm_error(e: SlurmError) -> PipelineError {
    if e.exit_code() == 2 {
        InputError::new(e.to_string()).into()
    } else {
        anyhow::Error::new(e).into()
    }
}

/// `p` absolute and without `..` (the scripts name it on other nodes).
fn absolute(p: &Path) -> Result<PathBuf, PipelineError> {
    std::fs::canonicalize(p)
        .or_else(|_| std::path::absolute(p))
        .map_err(|e| InputError::new(format!("cannot make {} absolute: {e}", p.display())).into())
}

/// This binary, so the jobs run the very build that submitted them.
fn current_exe() -> Result<String, PipelineError> {
    let exe = std::env::current_exe()
        .map_err(|e| anyhow::anyhow!("cannot find the running turret binary: {e}"))?;
    Ok(exe.to_string_lossy().into_owned())
}
