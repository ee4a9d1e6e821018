//! `turret`: the command line of turret-repro.
//!
//! `reproduce` runs stages and writes the ledger and report; `check` re-reads
//! the ledger, shows it by kind and class, and fails on a deviation without a
//! class or a cause the run cannot fill; `list`, `stage`,
//! `report` and `view` are the small conveniences around them; `serve`
//! (module [`serve`]) shows the report's site and recordings in a browser;
//! `merge` and `slurm` (module [`cluster`]) run a stage split into shards. Exit codes:
//! 0 success, 1 a failed stage or check, 2 bad input.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use turret_cluster::ShardSpec;
use turret_pipeline::check;
use turret_pipeline::config::StageConfig;
use turret_pipeline::error::{InputError, PipelineError};
use turret_pipeline::paths::{self, Paths};
use turret_pipeline::reproduce::{self, Options};
use turret_pipeline::runner::{self, Outcome};
use turret_pipeline::site;
use turret_stages::registry;

mod cluster;
mod serve;

#[derive(Parser)]
#[command(
    name = "turret",
    version,
    about = "Reproduce the claims of the drones-vs-turret paper, stage by stage"
)]
struct Cli {
    /// Repo root holding pipelines/ and paper/ (default: found from the current dir).
    #[arg(long, global = true)]
    root: Option<PathBuf>,
    /// Results directory (default: <root>/results).
    #[arg(long, global = true)]
    out: Option<PathBuf>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run every stage (or those named with --only), skipping up-to-date ones.
    Reproduce {
        #[arg(long, default_value = "full")]
        profile: String,
        /// Run only these stages (repeatable or comma-separated, as for `check`).
        #[arg(long, value_delimiter = ',')]
        only: Vec<String>,
        /// Rerun stages even when their results are current.
        #[arg(long)]
        force: bool,
        /// Compute only shard K of N of the one `--only` stage, into
        /// results/<stage>/shards/ (merge them with `turret merge`).
        #[arg(long, value_name = "K/N", value_parser = clap::value_parser!(ShardSpec))]
        shard: Option<ShardSpec>,
    },
    /// Merge a shardable stage's N shards into its results, ledger and report.
    Merge {
        stage: String,
        #[arg(long, default_value = "full")]
        profile: String,
    },
    /// Submit a shardable stage to Slurm: an N-task job array of shards and a merge job.
    Slurm {
        stage: String,
        /// N, the number of shards (array tasks).
        #[arg(long)]
        tasks: u32,
        #[arg(long, default_value = "full")]
        profile: String,
        #[arg(long)]
        partition: Option<String>,
        /// Time limit per job, in Slurm's format (e.g. 1:00:00).
        #[arg(long)]
        time: Option<String>,
        /// CPUs per array task.
        #[arg(long)]
        cpus: Option<u32>,
        /// Print the two sbatch scripts instead of submitting them.
        #[arg(long)]
        dry_run: bool,
        /// Submit only the shards that are missing or stale.
        #[arg(long)]
        resubmit_failed: bool,
    },
    /// Run one stage, always (same as `reproduce --only NAME --force`).
    Stage {
        name: String,
        #[arg(long, default_value = "full")]
        profile: String,
    },
    /// List the stages and the claims each checks.
    List,
    /// Print the claim ledger by kind and class; exit 1 on a failure without
    /// a class, a stale class, or a cause that does not fill from the run.
    Check {
        /// Check only these stages (repeatable or comma-separated), e.g. a
        /// results dir that holds one stage's study run.
        #[arg(long, value_delimiter = ',')]
        only: Vec<String>,
        /// Also fail on any row that was not run (a missing external tool).
        #[arg(long)]
        require_all: bool,
        /// Print the whole ledger as one table, every column in full
        /// (default: grouped rows fitting 100 columns).
        #[arg(long)]
        wide: bool,
    },
    /// Re-render results/REPORT.md and the site results/site/ from paper/*.md
    /// and the existing results.
    Report,
    /// Serve the site (results/site/) and the rerun web viewer on localhost,
    /// so a stage page opens its recording in the browser; Ctrl-C stops.
    Serve {
        /// The site's port (default: a free one).
        #[arg(long, default_value_t = 0)]
        port: u16,
        /// Serve the site without starting the rerun web viewer.
        #[arg(long)]
        no_viewer: bool,
    },
    /// Open a stage's recording in the rerun viewer.
    View { name: String },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let root = cli.root.clone().unwrap_or_else(paths::find_root);
    let out = cli.out.clone().unwrap_or_else(|| root.join("results"));
    let paths = Paths { root, out };
    match run(cli.command, &paths) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

fn run(command: Command, paths: &Paths) -> Result<ExitCode, PipelineError> {
    match command {
        Command::Reproduce {
            profile,
            only,
            force,
            shard,
        } => {
            let profile = profile.parse()?;
            if let Some(spec) = shard {
                return cluster::shard(paths, &only, profile, spec);
            }
            let opts = Options {
                profile,
                only,
                force,
            };
            reproduce(paths, &opts)
        }
        Command::Merge { stage, profile } => cluster::merge(paths, &stage, profile.parse()?),
        Command::Slurm {
            stage,
            tasks,
            profile,
            partition,
            time,
            cpus,
            dry_run,
            resubmit_failed,
        } => cluster::slurm(
            paths,
            cluster::SlurmArgs {
                stage,
                tasks,
                profile: profile.parse()?,
                partition,
                time,
                cpus,
                dry_run,
                resubmit_failed,
            },
        ),
        Command::Stage { name, profile } => {
            let opts = Options {
                profile: profile.parse()?,
                only: vec![name],
                force: true,
            };
            reproduce(paths, &opts)
        }
        Command::List => list(paths),
        Command::Check {
            only,
            require_all,
            wide,
        } => check_cmd(paths, &only, check::Strictness { require_all }, wide),
        Command::Report => {
            runner::write_ledger_and_report(paths, &registry())?;
            println!(
                "wrote {} and {}",
                paths.out.join("REPORT.md").display(),
                paths.out.join(site::DIR).join("index.html").display()
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::Serve { port, no_viewer } => {
            serve::serve(paths, &serve::ServeArgs { port, no_viewer })
        }
        Command::View { name } => view(paths, &name),
    }
}

fn reproduce(paths: &Paths, opts: &Options) -> Result<ExitCode, PipelineError> {
    let outcomes = reproduce::reproduce(paths, &registry(), opts)?;
    let ran = outcomes
        .iter()
        .filter(|(_, o)| matches!(o, Outcome::Ran { .. }))
        .count();
    println!(
        "{ran} stage(s) ran, {} skipped; ledger {}, report {} and site {}",
        outcomes.len() - ran,
        paths.out.join("claims.csv").display(),
        paths.out.join("REPORT.md").display(),
        paths.out.join(site::DIR).join("index.html").display()
    );
    Ok(ExitCode::SUCCESS)
}

fn list(paths: &Paths) -> Result<ExitCode, PipelineError> {
    for s in runner::resolve(&registry(), &[])? {
        println!("{:<18} {}", s.name(), s.title());
        match StageConfig::load(&paths.stage_file(s.name())) {
            Ok(cfg) => cfg
                .claims
                .iter()
                .for_each(|c| println!("{:<18}   {}/{}: {}", "", s.name(), c.id, c.statement)),
            Err(e) => println!("{:<18}   (cannot read its TOML: {e})", ""),
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn check_cmd(
    paths: &Paths,
    only: &[String],
    strict: check::Strictness,
    wide: bool,
) -> Result<ExitCode, PipelineError> {
    let stages = runner::resolve(&registry(), only)?;
    if !paths.out.join("claims.parquet").exists() {
        return Err(InputError::new(format!(
            "no ledger at {}: run `turret reproduce` first",
            paths.out.join("claims.parquet").display()
        ))
        .into());
    }
    let mut claims = check::read_ledger(&paths.out)?;
    let mut declared = check::Declared::load(paths, &registry())?;
    let sources = check::run_sources(&paths.out)?;
    if !only.is_empty() {
        let names: Vec<&str> = stages.iter().map(|s| s.name()).collect();
        claims.retain(|c| names.contains(&c.stage.as_str()));
        declared.require_only(&names);
    }
    if wide {
        println!("{}", check::format_table(&claims));
    } else {
        println!("{}", check::format_grouped(&claims, check::WIDTH));
    }
    let problems = check::problems(&claims, &declared, &sources, strict);
    if problems.is_empty() {
        println!(
            "\ncheck passed: every row passes or declares its class, and every cause fills from this run."
        );
        Ok(ExitCode::SUCCESS)
    } else {
        for p in &problems {
            eprintln!("check: {p}");
        }
        eprintln!(
            "check failed: {} problem(s) in {} claims",
            problems.len(),
            claims.len()
        );
        Ok(ExitCode::from(1))
    }
}

fn view(paths: &Paths, name: &str) -> Result<ExitCode, PipelineError> {
    runner::resolve(&registry(), &[name.to_string()])?;
    let rrd = paths.stage_dir(name).join(format!("{name}.rrd"));
    if !rrd.exists() {
        return Err(InputError::new(format!(
            "no recording at {}: run `turret stage {name}` first",
            rrd.display()
        ))
        .into());
    }
    match std::process::Command::new("rerun").arg(&rrd).status() {
        Ok(s) => Ok(if s.success() {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        }),
        Err(_) => {
            eprintln!(
                "the rerun viewer is not on PATH; install it with `pip install rerun-sdk==0.36.3`, then run:\n  rerun {}",
                rrd.display()
            );
            Ok(ExitCode::from(1))
        }
    }
}
