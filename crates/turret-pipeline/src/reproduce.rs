//! `turret reproduce`: run (or skip) the selected stages, then the ledger and
//! the report. A stage whose manifest matches its params and this build is
//! skipped; a shardable stage with a complete, current set of shards is
//! merged from it ([`crate::sharded::run_or_merge`]); the rest are run
//! ([`crate::runner`]).

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};

use crate::config::Profile;
use crate::error::PipelineError;
use crate::manifest::{self, Manifest};
use crate::paths::Paths;
use crate::prepared::{DynStage, PreparedStage};
use crate::runner::{Outcome, ensure_writable, prepare, resolve, write_ledger_and_report};
use crate::staging;

#[derive(Debug, Clone)]
pub struct Options {
    pub profile: Profile,
    pub only: Vec<String>,
    pub force: bool,
}

/// `turret reproduce`: run (or skip) the selected stages, then the ledger and report.
pub fn reproduce(
    paths: &Paths,
    registry: &[&'static dyn DynStage],
    opts: &Options,
) -> Result<Vec<(String, Outcome)>, PipelineError> {
    let selected = resolve(registry, &opts.only)?;
    let prepared = prepare(paths, &selected, opts.profile)?;
    ensure_writable(&paths.out)?;
    let commit = manifest::git_commit(&paths.root);
    for line in staging::sweep_stale(&paths.out).map_err(PipelineError::Failed)? {
        eprintln!("{line}");
    }

    let multi = MultiProgress::new();
    let overall = multi.add(ProgressBar::new(prepared.len() as u64));
    overall.set_style(
        ProgressStyle::with_template("{prefix:>18} [{bar:30}] {pos}/{len} stages {msg}")
            .expect("static template")
            .progress_chars("=> "),
    );
    overall.set_prefix("reproduce");
    let mut outcomes = Vec::new();
    for p in &prepared {
        overall.set_message(p.name);
        let outcome = match current_manifest(paths, p) {
            Some(m) if !opts.force => {
                say(
                    &multi,
                    &format!(
                        "{:<18} up to date (params and tool unchanged), skipped; --force reruns it",
                        p.name
                    ),
                );
                Outcome::Skipped { claims: m.claims }
            }
            _ => {
                say(
                    &multi,
                    &format!("{:<18} running ({} profile)", p.name, p.profile.as_str()),
                );
                let o = crate::sharded::run_or_merge(paths, p, &commit, &multi)?;
                if let Outcome::Ran {
                    wall_time_s,
                    claims,
                } = &o
                {
                    let ok = claims.iter().filter(|c| c.status.is_success()).count();
                    say(
                        &multi,
                        &format!(
                            "{:<18} done in {wall_time_s:.1} s, {ok}/{} claims reproduce or hold",
                            p.name,
                            claims.len()
                        ),
                    );
                }
                o
            }
        };
        outcomes.push((p.name.to_string(), outcome));
        overall.inc(1);
    }
    overall.finish_and_clear();
    write_ledger_and_report(paths, registry)?;
    Ok(outcomes)
}

fn say(multi: &MultiProgress, line: &str) {
    multi.suspend(|| eprintln!("{line}"));
}

/// The stage's manifest, if it was made from these params by this build.
fn current_manifest(paths: &Paths, p: &PreparedStage) -> Option<Manifest> {
    let m = Manifest::read(&paths.stage_dir(p.name)).ok()?;
    (m.params_hash == p.params_hash && m.tool_version == manifest::tool_version()).then_some(m)
}
