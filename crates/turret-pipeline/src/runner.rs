//! Running stages, the executor under `turret reproduce` and `turret merge`:
//! resolve names, prepare all (so bad input fails before any write), run
//! one prepared stage into a temp dir (its own compute, or the reduction of
//! cells merged from shards), rename it into place, and rebuild the ledger
//! and the report over every stage that has results.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, anyhow};
use indicatif::MultiProgress;
use turret_cluster::shard::SHARDS_DIR;
use turret_cluster::slurm::SLURM_DIR;

use crate::claims::{ClaimResult, judge};
use crate::compute::ComputeContext;
use crate::config::{Profile, StageConfig};
use crate::error::{InputError, PipelineError};
use crate::manifest::{self, Manifest};
use crate::outputs::Outputs;
use crate::paths::Paths;
use crate::prepared::{DynStage, PreparedStage};
use crate::report;
use crate::staging;

/// What happened to one stage in a run.
#[derive(Debug, Clone)]
pub enum Outcome {
    Ran {
        wall_time_s: f64,
        claims: Vec<ClaimResult>,
    },
    Skipped {
        claims: Vec<ClaimResult>,
    },
}

/// Looks up stage names; an unknown one is an input error listing the known.
pub fn resolve(
    registry: &[&'static dyn DynStage],
    names: &[String],
) -> Result<Vec<&'static dyn DynStage>, InputError> {
    let all = registry;
    if names.is_empty() {
        return Ok(all.to_vec());
    }
    names
        .iter()
        .map(|n| {
            all.iter().copied().find(|s| s.name() == n).ok_or_else(|| {
                let known: Vec<_> = all.iter().map(|s| s.name()).collect();
                InputError::new(format!(
                    "unknown stage `{n}` (known stages: {})",
                    known.join(", ")
                ))
            })
        })
        .collect()
}

/// Loads and validates every selected stage's TOML, before anything runs.
pub fn prepare(
    paths: &Paths,
    stages: &[&'static dyn DynStage],
    profile: Profile,
) -> Result<Vec<PreparedStage>, InputError> {
    stages
        .iter()
        .map(|s| {
            let cfg = StageConfig::load(&paths.stage_file(s.name()))?;
            s.prepare(cfg, profile)
        })
        .collect()
}

/// Makes sure the out dir exists and takes files, before any stage runs.
pub fn ensure_writable(out: &Path) -> Result<(), InputError> {
    let fail = |e: std::io::Error| {
        InputError::new(format!("out dir {} is not writable: {e}", out.display()))
    };
    std::fs::create_dir_all(out).map_err(fail)?;
    let probe = out.join(format!(".write-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(fail)?;
    std::fs::remove_file(&probe).map_err(fail)?;
    Ok(())
}

/// Runs one prepared stage into a temp dir and renames it into place.
pub fn run_prepared(
    paths: &Paths,
    p: &PreparedStage,
    commit: &str,
    multi: &MultiProgress,
) -> Result<Outcome, PipelineError> {
    run_prepared_with(paths, p, commit, multi, Work::Compute)
}

/// What fills a stage's temp dir: its own compute, or the reduction of
/// cells merged from shards.
pub enum Work {
    Compute,
    Merge {
        count: u32,
        cells: Vec<crate::cells::EncodedCell>,
    },
}

impl Work {
    fn run(
        self,
        p: &PreparedStage,
        ctx: &ComputeContext,
        out: &mut Outputs,
    ) -> anyhow::Result<crate::stage::Claims> {
        match self {
            Work::Compute => p.run(ctx, out),
            Work::Merge { cells, .. } => {
                let sharding = p
                    .sharding
                    .as_ref()
                    .ok_or_else(|| anyhow!("stage `{}` has no cells to merge", p.name))?;
                sharding.reduce(cells, ctx, out)
            }
        }
    }

    fn merged_from(&self) -> Option<u32> {
        match self {
            Work::Compute => None,
            Work::Merge { count, .. } => Some(*count),
        }
    }
}

/// [`run_prepared`] with the temp dir filled by `work`.
pub fn run_prepared_with(
    paths: &Paths,
    p: &PreparedStage,
    commit: &str,
    multi: &MultiProgress,
    work: Work,
) -> Result<Outcome, PipelineError> {
    let tmp =
        staging::tmp_dir(&paths.out, p.name).map_err(|e| InputError::new(format!("{e:#}")))?;
    match run_into(p, tmp.path(), commit, multi, work) {
        Ok((manifest, wall_time_s)) => {
            install(&tmp.keep(), &paths.stage_dir(p.name)).map_err(PipelineError::Failed)?;
            Ok(Outcome::Ran {
                wall_time_s,
                claims: manifest.claims,
            })
        }
        // Dropping `tmp` removes the partial output.
        Err(e) => Err(PipelineError::Failed(e.context(format!(
            "stage `{}` failed; previous results left untouched",
            p.name
        )))),
    }
}

fn run_into(
    p: &PreparedStage,
    dir: &Path,
    commit: &str,
    multi: &MultiProgress,
    work: Work,
) -> anyhow::Result<(Manifest, f64)> {
    let title = p.title;
    let ctx = ComputeContext::new(p.name, p.profile, p.config.seed, multi.clone());
    let mut out = Outputs::new(p.name, title, p.profile, p.config.seed, dir.to_path_buf());
    out.identify(&p.params_hash);
    let start = Instant::now();
    let merged_from_shards = work.merged_from();
    let reports = work.run(p, &ctx, &mut out)?;
    let files = out.finish()?;
    let wall_time_s = start.elapsed().as_secs_f64();

    for id in reports.keys() {
        if !p.config.claims.iter().any(|c| &c.id == id) {
            return Err(anyhow!(
                "reported claim `{id}` is not declared in {}",
                p.config.path.display()
            ));
        }
    }
    let claims = p
        .config
        .claims
        .iter()
        .map(|spec| {
            let got = reports.get(&spec.id).ok_or_else(|| {
                anyhow!(
                    "claim `{}` declared in {} was never reported by the stage",
                    spec.id,
                    p.config.path.display()
                )
            })?;
            judge(p.name, spec, p.profile, got).map_err(|e| anyhow!(e))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let manifest = Manifest {
        stage: p.name.to_string(),
        title: title.to_string(),
        profile: p.profile.as_str().to_string(),
        params_hash: p.params_hash.clone(),
        params: p.params_json.clone(),
        git_commit: commit.to_string(),
        tool_version: manifest::tool_version(),
        seed: p.config.seed,
        wall_time_s,
        files,
        claims,
        merged_from_shards,
    };
    // Written last: a stage dir with a manifest is a complete one.
    manifest.write(dir)?;
    Ok((manifest, wall_time_s))
}

/// Swaps `tmp` into `dest`, moving any previous results aside first.
fn install(tmp: &Path, dest: &Path) -> anyhow::Result<()> {
    let old = staging::old_dir(dest);
    if dest.exists() {
        std::fs::rename(dest, &old).with_context(|| format!("moving aside {}", dest.display()))?;
    }
    std::fs::rename(tmp, dest).with_context(|| format!("installing {}", dest.display()))?;
    carry_over(&old, dest)?;
    if old.exists() {
        std::fs::remove_dir_all(&old).with_context(|| format!("removing {}", old.display()))?;
    }
    Ok(())
}

/// Folders of a stage dir that belong to its sharded runs, not to one set of
/// results: a new install keeps them.
const KEPT: [&str; 2] = [SHARDS_DIR, SLURM_DIR];

/// Moves the shard and Slurm folders of the previous results `old` into the
/// freshly installed `dest` (an open job log keeps its file across the rename).
fn carry_over(old: &Path, dest: &Path) -> anyhow::Result<()> {
    for name in KEPT {
        let (from, to) = (old.join(name), dest.join(name));
        if from.is_dir() && !to.exists() {
            std::fs::rename(&from, &to).with_context(|| format!("keeping {}", from.display()))?;
        }
    }
    Ok(())
}

/// The ledger over every stage that has results in the out dir, in registry order.
pub fn collect_ledger(
    paths: &Paths,
    registry: &[&'static dyn DynStage],
) -> Vec<(Manifest, PathBuf)> {
    registry
        .iter()
        .filter_map(|s| {
            let dir = paths.stage_dir(s.name());
            Manifest::read(&dir).ok().map(|m| (m, dir))
        })
        .collect()
}

/// Writes `claims.parquet`/`.csv`, `readings.parquet`/`.csv`, `REPORT.md` and
/// the site (each via temp + rename, all only once every one is rendered).
pub fn write_ledger_and_report(
    paths: &Paths,
    registry: &[&'static dyn DynStage],
) -> Result<(), PipelineError> {
    let manifests = collect_ledger(paths, registry);
    // Every stage's rows, and the ledger: the same with each claim that is
    // another's reading folded into it (see `claims::fold_readings_from`).
    let every: Vec<ClaimResult> = manifests
        .iter()
        .flat_map(|(m, _)| m.claims.clone())
        .collect();
    let mut claims = crate::claims::fold_readings_from(every.clone());
    let staged = staging::tmp_dir(&paths.out, "ledger")?;
    let tmp = staged.path();
    let mut readings = crate::check::readings_frame(&claims)?;
    // Causes fill from the stage tables on disk and from every stage's rows
    // (a cause may still cite a folded claim by its id).
    let sources = crate::cause::RunSources::new(
        paths.out.clone(),
        crate::check::ledger_frame(&every)?,
        readings.clone(),
    );
    crate::check::fill_causes(&mut claims, &sources);
    let mut df = crate::check::ledger_frame(&claims)?;
    crate::tables::write_table(tmp, "claims", &mut df)?;
    crate::tables::write_table(tmp, "readings", &mut readings)?;
    // Each write-up is read and filled once, for the report and the site.
    let writeups = crate::writeup::read_all(paths, registry.iter().map(|s| s.name()), &sources);
    let text = report::render(paths, registry, &manifests, &claims, &every, &writeups)?;
    std::fs::write(tmp.join("REPORT.md"), text).map_err(|e| anyhow!("writing report: {e}"))?;
    let stages = crate::site::stage_names(registry);
    crate::site::render(
        paths,
        &stages,
        &manifests,
        &df,
        &writeups,
        &tmp.join(crate::site::DIR),
    )?;
    for f in [
        "claims.parquet",
        "claims.csv",
        "readings.parquet",
        "readings.csv",
        "REPORT.md",
    ] {
        std::fs::rename(tmp.join(f), paths.out.join(f))
            .map_err(|e| anyhow!("installing {f}: {e}"))?;
    }
    install(
        &tmp.join(crate::site::DIR),
        &paths.out.join(crate::site::DIR),
    )?;
    Ok(()) // dropping `staged` removes the emptied dir
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::{Reproduced, Status};
    use crate::prelude::*;

    #[derive(Debug, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct P {
        v: f64,
        report_second: bool,
    }
    impl Validate for P {
        fn validate(&self) -> Result<(), Invalid> {
            ensure_positive("v", self.v)
        }
    }
    #[derive(Default)]
    struct Dummy;
    impl Stage for Dummy {
        type Params = P;
        type Results = f64;
        const NAME: &'static str = "dummy";
        const TITLE: &'static str = "test stage";
        fn compute(&self, p: &P, _ctx: &ComputeContext) -> anyhow::Result<f64> {
            Ok(2.0 * p.v)
        }
        fn claims(p: &P, twice: &f64) -> Claims {
            let mut c = claims_from([("first", Reproduced::Value(*twice))]);
            if p.report_second {
                c.insert("second".into(), Reproduced::holds(true, "ok"));
            }
            c
        }
        fn outputs(&self, p: &P, _: &f64, out: &mut Outputs) -> anyhow::Result<()> {
            out.write_table("t", &mut df!("v" => [p.v])?)
        }
    }

    const TOML: &str = r#"
seed = 3
[params]
v = 1.0
report_second = true
[profiles.quick]
report_second = false
[[claims]]
id = "first"
statement = "twice v"
published = 2.0
tolerance = 0.01
paper_ref = "none"
kind = "paper-value"
[[claims]]
id = "second"
statement = "it holds"
published = "holds"
paper_ref = "none"
kind = "paper-finding"
"#;

    fn setup(profile: Profile) -> (tempfile::TempDir, Paths, PreparedStage) {
        let dir = tempfile::tempdir().unwrap();
        let paths = Paths {
            root: dir.path().to_path_buf(),
            out: dir.path().join("results"),
        };
        std::fs::create_dir_all(&paths.out).unwrap();
        let cfg = StageConfig::parse(Path::new("dummy.toml"), TOML).unwrap();
        let prepared = Dummy.prepare(cfg, profile).unwrap();
        (dir, paths, prepared)
    }

    #[test]
    fn complete_stage_is_installed_with_manifest_and_tables() {
        let (_d, paths, p) = setup(Profile::Full);
        let out = run_prepared(&paths, &p, "abc", &MultiProgress::new()).unwrap();
        let Outcome::Ran { claims, .. } = out else {
            panic!("expected a run")
        };
        assert_eq!(
            claims.iter().map(|c| c.status).collect::<Vec<_>>(),
            [Status::Reproduced, Status::Holds]
        );
        let dir = paths.stage_dir("dummy");
        for f in ["manifest.json", "t.parquet", "t.csv", "dummy.rrd"] {
            assert!(dir.join(f).exists(), "{f} missing");
        }
        assert_eq!(Manifest::read(&dir).unwrap().params_hash, p.params_hash);
    }

    #[test]
    fn unreported_claim_is_an_error_and_leaves_previous_results() {
        let (_d, paths, full) = setup(Profile::Full);
        run_prepared(&paths, &full, "abc", &MultiProgress::new()).unwrap();
        let before =
            std::fs::read_to_string(paths.stage_dir("dummy").join("manifest.json")).unwrap();
        let cfg = StageConfig::parse(Path::new("dummy.toml"), TOML).unwrap();
        let quick = Dummy.prepare(cfg, Profile::Quick).unwrap();
        let err = run_prepared(&paths, &quick, "abc", &MultiProgress::new()).unwrap_err();
        assert!(format!("{err}").contains("never reported"), "{err}");
        let after =
            std::fs::read_to_string(paths.stage_dir("dummy").join("manifest.json")).unwrap();
        assert_eq!(before, after);
        let leftovers: Vec<_> = std::fs::read_dir(&paths.out)
            .unwrap()
            .flatten()
            .map(|e| e.file_name())
            .collect();
        assert_eq!(leftovers.len(), 1, "temp dirs left behind: {leftovers:?}");
    }

    #[test]
    fn invalid_params_name_file_field_and_rule() {
        let bad = TOML.replace("v = 1.0", "v = -2.0");
        let cfg = StageConfig::parse(Path::new("dummy.toml"), &bad).unwrap();
        let err = Dummy.prepare(cfg, Profile::Full).err().unwrap();
        assert_eq!(err.field.as_deref(), Some("params.v"));
        assert!(
            err.to_string().contains("dummy.toml") && err.to_string().contains("positive"),
            "{err}"
        );

        let unknown = TOML.replace("v = 1.0", "v = 1.0\nspeed = 3");
        let cfg = StageConfig::parse(Path::new("dummy.toml"), &unknown).unwrap();
        let err = Dummy.prepare(cfg, Profile::Full).err().unwrap();
        assert!(err.to_string().contains("unknown field `speed`"), "{err}");

        let wrong = TOML.replace("v = 1.0", "v = \"fast\"");
        let cfg = StageConfig::parse(Path::new("dummy.toml"), &wrong).unwrap();
        let err = Dummy.prepare(cfg, Profile::Full).err().unwrap();
        assert_eq!(err.field.as_deref(), Some("params.v"), "{err}");
    }

    static DUMMY: Dummy = Dummy;

    #[test]
    fn check_fails_on_an_unknown_placeholder_and_an_unreported_claim() {
        use crate::check::{Declared, problems, read_ledger};
        let (_d, paths, p) = setup(Profile::Full);
        std::fs::create_dir_all(paths.pipelines()).unwrap();
        std::fs::create_dir_all(paths.paper()).unwrap();
        std::fs::write(paths.stage_file("dummy"), TOML).unwrap();
        std::fs::write(paths.paper().join("dummy.md"), "v = {{dummy/first}}").unwrap();
        run_prepared(&paths, &p, "abc", &MultiProgress::new()).unwrap();
        let registry: [&'static dyn DynStage; 1] = [&DUMMY];
        write_ledger_and_report(&paths, &registry).unwrap();
        let ledger = read_ledger(&paths.out).unwrap();
        let src = crate::check::run_sources(&paths.out).unwrap();
        let problems = |l: &[ClaimResult], d: &Declared| problems(l, d, &src, Default::default());
        let clean = Declared::load(&paths, &registry).unwrap();
        assert_eq!(problems(&ledger, &clean), Vec::<String>::new());
        // The report opens with the verdicts, each claim linked to where the
        // write-up discusses it (its first placeholder), else to its stage.
        let report = std::fs::read_to_string(paths.out.join("REPORT.md")).unwrap();
        let verdicts = report.find("## Verdicts").unwrap();
        assert!(verdicts < report.find("<a id=\"stage-dummy\">").unwrap());
        assert!(
            report.contains("v = <a id=\"claim-dummy-first\"></a>**2.000"),
            "{report}"
        );
        assert!(
            report.contains("[`dummy/first`](#claim-dummy-first)"),
            "{report}"
        );
        assert!(
            report.contains("[`dummy/second`](#stage-dummy)"),
            "{report}"
        );
        assert!(
            report.contains("| paper-finding | 1 | 0 | 0 | 0 | 0 | 0 | 0 | 1 |"),
            "{report}"
        );

        std::fs::write(
            paths.paper().join("dummy.md"),
            "v = {{dummy/first}}, {{dummy/no-such-claim}}",
        )
        .unwrap();
        let typo = Declared::load(&paths, &registry).unwrap();
        let found = problems(&ledger, &typo);
        assert_eq!(found.len(), 1, "{found:?}");
        assert!(
            found[0].contains("{{dummy/no-such-claim}} names no declared claim"),
            "{found:?}"
        );

        std::fs::write(paths.paper().join("dummy.md"), "v = {{dummy/first}}").unwrap();
        let third = format!(
            "{TOML}[[claims]]\nid = \"third\"\nstatement = \"s\"\npublished = \"x\"\npaper_ref = \"none\"\nkind = \"consistency\"\n"
        );
        std::fs::write(paths.stage_file("dummy"), third).unwrap();
        let unreported = Declared::load(&paths, &registry).unwrap();
        let found = problems(&ledger, &unreported);
        assert_eq!(found.len(), 1, "{found:?}");
        assert!(
            found[0].contains("dummy/third is declared")
                && found[0].contains("no stage reported it"),
            "{found:?}"
        );
    }

    #[test]
    fn a_cause_fills_from_the_run_and_one_that_does_not_resolve_fails_check_naming_the_claim() {
        use crate::check::{Declared, problems, read_ledger, run_sources};
        let (_d, paths, _) = setup(Profile::Full);
        std::fs::create_dir_all(paths.pipelines()).unwrap();
        let deviating = |cause: &str| {
            TOML.replace("published = 2.0", "published = 3.0").replace(
                "kind = \"paper-value\"",
                &format!(
                    "kind = \"paper-value\"\nclass = \"paper-differs\"\ncause = \"{cause}\"\nevidence = [\"t:v\"]"
                ),
            )
        };
        let registry: [&'static dyn DynStage; 1] = [&DUMMY];
        let run = |toml: &str| {
            std::fs::write(paths.stage_file("dummy"), toml).unwrap();
            let cfg = StageConfig::load(&paths.stage_file("dummy")).unwrap();
            let p = Dummy.prepare(cfg, Profile::Full).unwrap();
            run_prepared(&paths, &p, "abc", &MultiProgress::new()).unwrap();
            write_ledger_and_report(&paths, &registry).unwrap();
            let ledger = read_ledger(&paths.out).unwrap();
            let src = run_sources(&paths.out).unwrap();
            let declared = Declared::load(&paths, &registry).unwrap();
            let found = problems(&ledger, &declared, &src, Default::default());
            (ledger, found)
        };
        let (ledger, found) = run(&deviating(
            "twice v is {{value}}, v is {{cell t v}} ({{param v}} declared)",
        ));
        assert_eq!(found, Vec::<String>::new());
        assert_eq!(ledger[0].cause, "twice v is 2.000, v is 1 (1.0 declared)");
        assert_eq!(ledger[0].evidence, ["dummy/t:v"]);
        let report = std::fs::read_to_string(paths.out.join("REPORT.md")).unwrap();
        assert!(report.contains("twice v is 2.000"), "{report}");
        assert!(
            report.contains("| paper-value | 0 | 0 | 1 | 0 | 0 | 0 | 0 | 1 |"),
            "{report}"
        );

        let (ledger, found) = run(&deviating("v is {{cell t no_such_column}}"));
        assert_eq!(found.len(), 1, "{found:?}");
        assert!(
            found[0].starts_with("dummy/first: its cause does not resolve")
                && found[0].contains("no column `no_such_column`"),
            "{found:?}"
        );
        assert!(
            ledger[0].cause.starts_with("[does not resolve"),
            "{}",
            ledger[0].cause
        );
    }

    #[test]
    fn a_writeup_quotes_the_run_and_a_placeholder_that_does_not_resolve_fails_check() {
        use crate::check::{Declared, problems, read_ledger, run_sources};
        let (_d, paths, p) = setup(Profile::Full);
        std::fs::create_dir_all(paths.paper()).unwrap();
        std::fs::create_dir_all(paths.pipelines()).unwrap();
        std::fs::write(paths.stage_file("dummy"), TOML).unwrap();
        let registry: [&'static dyn DynStage; 1] = [&DUMMY];
        run_prepared(&paths, &p, "abc", &MultiProgress::new()).unwrap();
        let check = |writeup: &str| {
            std::fs::write(paths.paper().join("dummy.md"), writeup).unwrap();
            write_ledger_and_report(&paths, &registry).unwrap();
            let ledger = read_ledger(&paths.out).unwrap();
            let src = run_sources(&paths.out).unwrap();
            let declared = Declared::load(&paths, &registry).unwrap();
            problems(&ledger, &declared, &src, Default::default())
        };
        let found = check("# Dummy\n\nThe table says v = {{cell t v}} at v = {{param v}}.\n");
        assert_eq!(found, Vec::<String>::new());
        let report = std::fs::read_to_string(paths.out.join("REPORT.md")).unwrap();
        assert!(
            report.contains("The table says v = 1 at v = 1.0."),
            "{report}"
        );
        let page = std::fs::read_to_string(paths.out.join("site/dummy.html")).unwrap();
        assert!(page.contains("The table says v = 1 at v = 1.0."), "{page}");

        let found = check("v = {{cell t no_such_column}}\n");
        assert_eq!(found.len(), 1, "{found:?}");
        assert!(
            found[0].starts_with("paper/dummy.md: {{cell t no_such_column}}")
                && found[0].contains("no column `no_such_column`"),
            "{found:?}"
        );
    }

    #[test]
    fn ledger_keeps_full_precision_and_readings_table_is_written() {
        let (_d, paths, p) = setup(Profile::Full);
        run_prepared(&paths, &p, "abc", &MultiProgress::new()).unwrap();
        let registry: [&'static dyn DynStage; 1] = [&DUMMY];
        write_ledger_and_report(&paths, &registry).unwrap();
        let ledger = crate::check::read_ledger(&paths.out).unwrap();
        assert_eq!(ledger[0].published_value, Some(2.0));
        assert_eq!(ledger[0].reproduced_value, Some(2.0));
        assert_eq!(ledger[1].reproduced_value, None);
        assert!(paths.out.join("readings.parquet").exists());
        assert!(paths.out.join("readings.csv").exists());
    }

    #[test]
    fn params_hash_depends_on_profile_and_values() {
        let (_d, _p, full) = setup(Profile::Full);
        let (_d2, _p2, quick) = setup(Profile::Quick);
        assert_ne!(full.params_hash, quick.params_hash);
        let (_d3, _p3, full2) = setup(Profile::Full);
        assert_eq!(full.params_hash, full2.params_hash);
    }
}
