//! A sharded stage on Slurm: the sbatch scripts and their submission.
//!
//! A sweep is two jobs. A job array whose task `t` runs shard `t + 1` of N
//! (`turret reproduce --only STAGE --shard K/N`), and a merge job
//! (`turret merge STAGE`) submitted with `--dependency=afterok:<array>`, so it
//! starts only when every array task exited 0. The merge job also carries
//! `--kill-on-invalid-dep=yes`: when a shard fails, Slurm cancels the merge
//! (state CANCELLED, reason DependencyNeverSatisfied) instead of leaving it
//! pending forever, whatever the site's default. Which shards to run again is
//! read from the shards on disk (see [`crate::shard_set`]), not from Slurm's
//! job records, which a cluster without accounting forgets.
//!
//! Scripts and job logs go to `<out>/<stage>/slurm/`; the out folder must be
//! on a filesystem every node sees, as on any cluster.

mod submit;

use std::fmt;
use std::path::{Path, PathBuf};

use crate::shard::ShardSpec;

pub use submit::{JobId, Sbatch, SlurmError, Submission, parse_job_id};

/// The folder of a stage's sbatch scripts and job logs, under its results.
pub const SLURM_DIR: &str = "slurm";
/// The job array script's file name.
pub const ARRAY_SCRIPT: &str = "shards.sbatch";
/// The merge job script's file name.
pub const MERGE_SCRIPT: &str = "merge.sbatch";
/// What a dry run shows in place of the array's job id, unknown until submitted.
pub const ARRAY_ID_PLACEHOLDER: &str = "<array-job-id>";
/// The most CPUs a task may ask for; more is surely a typo.
pub const MAX_CPUS_PER_TASK: u32 = 4096;

/// `<out>/<stage>/slurm`.
pub fn slurm_dir(out_dir: &Path, stage: &str) -> PathBuf {
    out_dir.join(stage).join(SLURM_DIR)
}

/// What `turret slurm` is asked to submit, before it is checked.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SweepRequest {
    pub stage: String,
    /// N, the number of shards of the split.
    pub tasks: u32,
    /// The shards to run: all of them for a sweep, the rerun set of
    /// [`crate::IncompleteSet`] for a resubmission. `None` means all.
    pub only: Option<Vec<ShardSpec>>,
    pub profile: String,
    /// Results folder (absolute): shards, merged outputs and job logs.
    pub out_dir: PathBuf,
    /// Folder (absolute) the jobs start in: the checkout with `pipelines/`.
    pub workdir: PathBuf,
    /// The program, and any leading arguments, that runs the `turret` CLI.
    pub turret: Vec<String>,
    pub partition: Option<String>,
    /// Slurm time limit: `M`, `M:S`, `H:M:S`, `D-H`, `D-H:M` or `D-H:M:S`.
    pub time: Option<String>,
    pub cpus_per_task: Option<u32>,
}

/// A bad option of a sweep: which one, its value and the rule it breaks.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{option} `{value}`: {rule}")]
pub struct SlurmInputError {
    pub option: &'static str,
    pub value: String,
    pub rule: String,
}

fn invalid(
    option: &'static str,
    value: impl fmt::Display,
    rule: impl Into<String>,
) -> SlurmInputError {
    SlurmInputError {
        option,
        value: value.to_string(),
        rule: rule.into(),
    }
}

/// A checked sweep, ready to render and submit.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SweepPlan {
    request: SweepRequest,
    shards: Vec<ShardSpec>,
    out_dir: String,
    workdir: String,
}

impl SweepRequest {
    /// Checks every option; the first one broken is the error.
    pub fn plan(self) -> Result<SweepPlan, SlurmInputError> {
        check_name(
            "stage",
            &self.stage,
            "a stage name is lower-case letters, digits and '-'",
        )?;
        check_name(
            "--profile",
            &self.profile,
            "a profile name is lower-case letters, digits, '-' and '_'",
        )?;
        let all = ShardSpec::all(self.tasks)
            .map_err(|e| invalid("--tasks", self.tasks, e.to_string()))?;
        let shards = match &self.only {
            None => all,
            Some(only) => check_subset(self.tasks, only)?,
        };
        let out_dir = sbatch_path("--out", &self.out_dir)?;
        let workdir = sbatch_path("workdir", &self.workdir)?;
        if self.turret.first().is_none_or(String::is_empty) {
            return Err(invalid(
                "turret command",
                "",
                "needs the program that runs the turret CLI",
            ));
        }
        if let Some(p) = &self.partition {
            check_partition(p)?;
        }
        if let Some(t) = &self.time {
            check_time(t)?;
        }
        if let Some(c) = self.cpus_per_task
            && !(1..=MAX_CPUS_PER_TASK).contains(&c)
        {
            return Err(invalid(
                "--cpus",
                c,
                format!("CPUs per task must be 1 to {MAX_CPUS_PER_TASK}"),
            ));
        }
        Ok(SweepPlan {
            request: self,
            shards,
            out_dir,
            workdir,
        })
    }
}

fn check_name(option: &'static str, value: &str, rule: &str) -> Result<(), SlurmInputError> {
    let ok = !value.is_empty()
        && !value.starts_with('-')
        && value
            .bytes()
            .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-' || b == b'_');
    if ok {
        Ok(())
    } else {
        Err(invalid(option, value, rule))
    }
}

fn check_subset(tasks: u32, only: &[ShardSpec]) -> Result<Vec<ShardSpec>, SlurmInputError> {
    let listed = || {
        only.iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(",")
    };
    if only.is_empty() {
        return Err(invalid(
            "shards to run",
            "",
            "no shard to run: nothing to resubmit",
        ));
    }
    if let Some(other) = only.iter().find(|s| s.count() != tasks) {
        return Err(invalid(
            "shards to run",
            listed(),
            format!("shard {other} is not of a split into {tasks} (--tasks)"),
        ));
    }
    let mut shards = only.to_vec();
    shards.sort();
    shards.dedup();
    Ok(shards)
}

/// A path for an `#SBATCH` line: absolute (jobs start on other nodes) and
/// free of what sbatch or the shell would reinterpret: whitespace, quotes,
/// `$`, backquotes, backslashes, `#`, and `%`, which sbatch expands in file
/// names.
fn sbatch_path(option: &'static str, path: &Path) -> Result<String, SlurmInputError> {
    let text = path
        .to_str()
        .ok_or_else(|| invalid(option, path.display(), "must be valid UTF-8"))?;
    if !path.is_absolute() {
        return Err(invalid(
            option,
            text,
            "must be an absolute path (the jobs run on other nodes)",
        ));
    }
    if let Some(c) = text
        .chars()
        .find(|c| c.is_whitespace() || c.is_control() || "%'\"$`\\#".contains(*c))
    {
        return Err(invalid(
            option,
            text,
            format!("{c:?} cannot appear in an sbatch script's paths"),
        ));
    }
    Ok(text.to_string())
}

fn check_partition(p: &str) -> Result<(), SlurmInputError> {
    let ok = !p.is_empty()
        && p.split(',').all(|name| {
            !name.is_empty()
                && name
                    .bytes()
                    .all(|b| b.is_ascii_alphanumeric() || b"-_.".contains(&b))
        });
    if ok {
        Ok(())
    } else {
        Err(invalid(
            "--partition",
            p,
            "a partition is letters, digits, '-', '_' and '.', several joined by commas",
        ))
    }
}

/// Slurm's time formats: `M`, `M:S`, `H:M:S`, `D-H`, `D-H:M`, `D-H:M:S`.
fn check_time(t: &str) -> Result<(), SlurmInputError> {
    let rule = "a time limit is M, M:S, H:M:S, D-H, D-H:M or D-H:M:S in whole numbers, not zero";
    let digits = |s: &str| !s.is_empty() && s.len() <= 9 && s.bytes().all(|b| b.is_ascii_digit());
    let (days, clock) = match t.split_once('-') {
        Some((d, rest)) => (Some(d), rest),
        None => (None, t),
    };
    let fields: Vec<&str> = clock.split(':').collect();
    let shape_ok = match days {
        Some(d) => digits(d) && (1..=3).contains(&fields.len()),
        None => (1..=3).contains(&fields.len()),
    };
    let nonzero = t.bytes().any(|b| (b'1'..=b'9').contains(&b));
    if shape_ok && fields.iter().all(|f| digits(f)) && nonzero {
        Ok(())
    } else {
        Err(invalid("--time", t, rule))
    }
}

/// Slurm's `--array` list for these shards: their task ids (K - 1), runs of
/// consecutive ids as ranges, e.g. `0-3` or `1,4-6`.
pub fn array_spec(shards: &[ShardSpec]) -> String {
    let mut ids: Vec<u32> = shards.iter().map(ShardSpec::array_task_id).collect();
    ids.sort_unstable();
    ids.dedup();
    let mut parts = Vec::new();
    let mut i = 0;
    while i < ids.len() {
        let start = ids[i];
        while i + 1 < ids.len() && ids[i + 1] == ids[i] + 1 {
            i += 1;
        }
        parts.push(if ids[i] == start {
            start.to_string()
        } else {
            format!("{start}-{}", ids[i])
        });
        i += 1;
    }
    parts.join(",")
}

/// `s` as one shell word: unquoted when it is plainly safe, else in single
/// quotes.
fn sh_word(s: &str) -> String {
    let plain = !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"-_./=:,+@".contains(&b));
    if plain {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

fn sh_words(words: &[&str]) -> String {
    words
        .iter()
        .map(|w| sh_word(w))
        .collect::<Vec<_>>()
        .join(" ")
}

impl SweepPlan {
    pub fn request(&self) -> &SweepRequest {
        &self.request
    }

    /// The shards this plan runs, ascending.
    pub fn shards(&self) -> &[ShardSpec] {
        &self.shards
    }

    /// `<out>/<stage>/slurm`.
    pub fn dir(&self) -> PathBuf {
        slurm_dir(&self.request.out_dir, &self.request.stage)
    }

    /// The `#SBATCH` lines both jobs share: where they start, where they run.
    fn common_directives(&self) -> String {
        let r = &self.request;
        let mut lines = format!("#SBATCH --chdir={}\n", self.workdir);
        if let Some(p) = &r.partition {
            lines += &format!("#SBATCH --partition={p}\n");
        }
        if let Some(t) = &r.time {
            lines += &format!("#SBATCH --time={t}\n");
        }
        if let Some(c) = r.cpus_per_task {
            lines += &format!("#SBATCH --cpus-per-task={c}\n");
        }
        lines
    }

    /// The turret command line with `args` appended, as shell words.
    fn turret_command(&self, args: &[&str]) -> String {
        let program: Vec<&str> = self.request.turret.iter().map(String::as_str).collect();
        format!("{} {}", sh_words(&program), sh_words(args))
    }

    /// The job array script: task t runs shard t + 1 of N.
    pub fn array_script(&self) -> String {
        let r = &self.request;
        let log_dir = format!("{}/{}/{SLURM_DIR}", self.out_dir, r.stage);
        // The shard is the one word the shell must expand, so it stays unquoted.
        let command = format!(
            "{} --shard \"$shard\" {}",
            self.turret_command(&["reproduce", "--only", &r.stage]),
            sh_words(&["--profile", &r.profile, "--out", &self.out_dir]),
        );
        format!(
            "#!/bin/bash\n\
             # Shards of stage `{stage}`, split into {n}: array task t runs shard t+1.\n\
             # Written by `turret slurm`; the merge job waits for all of them.\n\
             #SBATCH --job-name=turret-{stage}\n\
             #SBATCH --array={array}\n\
             #SBATCH --output={log_dir}/shards-%A_%a.out\n\
             {common}\
             set -euo pipefail\n\
             shard=\"$((SLURM_ARRAY_TASK_ID + 1))/{n}\"\n\
             echo \"turret: stage {stage} shard $shard (job ${{SLURM_ARRAY_JOB_ID}}_${{SLURM_ARRAY_TASK_ID}}) on $(hostname)\"\n\
             # One worker thread per CPU Slurm gave this task.\n\
             export RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-1}}\"\n\
             exec {command}\n",
            stage = r.stage,
            n = r.tasks,
            array = array_spec(&self.shards),
            common = self.common_directives(),
        )
    }

    /// The merge job script, to run once array job `array_job` succeeded.
    pub fn merge_script(&self, array_job: &str) -> String {
        let r = &self.request;
        let log_dir = format!("{}/{}/{SLURM_DIR}", self.out_dir, r.stage);
        let command = self.turret_command(&[
            "merge",
            &r.stage,
            "--profile",
            &r.profile,
            "--out",
            &self.out_dir,
        ]);
        format!(
            "#!/bin/bash\n\
             # Merge of the {n} shards of stage `{stage}` once every array task succeeded.\n\
             # Written by `turret slurm`. If a shard fails, Slurm cancels this job.\n\
             #SBATCH --job-name=turret-merge-{stage}\n\
             #SBATCH --dependency=afterok:{array_job}\n\
             #SBATCH --kill-on-invalid-dep=yes\n\
             #SBATCH --output={log_dir}/merge-%j.out\n\
             {common}\
             set -euo pipefail\n\
             echo \"turret: merge of stage {stage} (job $SLURM_JOB_ID) on $(hostname)\"\n\
             export RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-1}}\"\n\
             exec {command}\n",
            stage = r.stage,
            n = r.tasks,
            common = self.common_directives(),
        )
    }

    /// The command that resubmits the shards a failed sweep left to run.
    pub fn resubmit_command(&self) -> String {
        let r = &self.request;
        let mut words = vec![
            "turret".to_string(),
            "slurm".into(),
            r.stage.clone(),
            "--tasks".into(),
            r.tasks.to_string(),
            "--profile".into(),
            r.profile.clone(),
            "--out".into(),
            self.out_dir.clone(),
        ];
        for (flag, value) in [
            ("--partition", r.partition.clone()),
            ("--time", r.time.clone()),
            ("--cpus", r.cpus_per_task.map(|c| c.to_string())),
        ] {
            if let Some(v) = value {
                words.push(flag.into());
                words.push(v);
            }
        }
        words.push("--resubmit-failed".into());
        let words: Vec<&str> = words.iter().map(String::as_str).collect();
        sh_words(&words)
    }

    /// What `--dry-run` prints: both scripts and how they would be submitted.
    pub fn dry_run(&self) -> String {
        let dir = self.dir();
        format!(
            "# would write {array_path} and submit it with: sbatch --parsable {array_path}\n\
             {array}\n\
             # then write {merge_path} with the array's job id and submit it the same way\n\
             {merge}",
            array_path = dir.join(ARRAY_SCRIPT).display(),
            merge_path = dir.join(MERGE_SCRIPT).display(),
            array = self.array_script(),
            merge = self.merge_script(ARRAY_ID_PLACEHOLDER),
        )
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A valid request over `tasks` shards, jobs starting in `/work/repo`.
    pub(crate) fn request(tasks: u32) -> SweepRequest {
        SweepRequest {
            stage: "sphere-shp".into(),
            tasks,
            only: None,
            profile: "quick".into(),
            out_dir: "/shared/results".into(),
            workdir: "/work/repo".into(),
            turret: vec!["/opt/turret/bin/turret".into()],
            partition: None,
            time: None,
            cpus_per_task: None,
        }
    }

    fn spec(s: &str) -> ShardSpec {
        s.parse().unwrap()
    }

    fn refused(r: SweepRequest) -> SlurmInputError {
        r.plan().unwrap_err()
    }

    #[test]
    fn array_spec_compresses_runs_of_task_ids() {
        let all = ShardSpec::all(4).unwrap();
        assert_eq!(array_spec(&all), "0-3");
        assert_eq!(array_spec(&[spec("3/8")]), "2");
        assert_eq!(
            array_spec(&[
                spec("6/8"),
                spec("2/8"),
                spec("5/8"),
                spec("7/8"),
                spec("2/8")
            ]),
            "1,4-6"
        );
        assert_eq!(
            array_spec(&[spec("1/8"), spec("3/8"), spec("8/8")]),
            "0,2,7"
        );
        assert_eq!(array_spec(&[]), "");
    }

    #[test]
    fn the_array_script_runs_shard_t_plus_1_of_n() {
        let plan = SweepRequest {
            partition: Some("short".into()),
            time: Some("0-02:00:00".into()),
            cpus_per_task: Some(4),
            ..request(4)
        }
        .plan()
        .unwrap();
        let script = plan.array_script();
        for line in [
            "#!/bin/bash\n",
            "\n#SBATCH --job-name=turret-sphere-shp\n",
            "\n#SBATCH --array=0-3\n",
            "\n#SBATCH --output=/shared/results/sphere-shp/slurm/shards-%A_%a.out\n",
            "\n#SBATCH --chdir=/work/repo\n",
            "\n#SBATCH --partition=short\n",
            "\n#SBATCH --time=0-02:00:00\n",
            "\n#SBATCH --cpus-per-task=4\n",
            "\nshard=\"$((SLURM_ARRAY_TASK_ID + 1))/4\"\n",
            "\nexec /opt/turret/bin/turret reproduce --only sphere-shp --shard \"$shard\" \
             --profile quick --out /shared/results\n",
        ] {
            assert!(script.contains(line), "missing {line:?} in\n{script}");
        }
        // sbatch reads #SBATCH lines only before the first command.
        let first_command = script.find("\nset -euo").unwrap();
        assert!(script.rfind("#SBATCH").unwrap() < first_command);
    }

    #[test]
    fn unset_options_leave_slurm_defaults() {
        let script = request(2).plan().unwrap().array_script();
        for absent in ["--partition", "--time", "--cpus-per-task"] {
            assert!(!script.contains(absent), "{absent} in\n{script}");
        }
    }

    #[test]
    fn a_resubmission_runs_only_the_listed_shards() {
        let plan = SweepRequest {
            only: Some(vec![spec("4/4"), spec("2/4"), spec("4/4")]),
            ..request(4)
        }
        .plan()
        .unwrap();
        assert_eq!(plan.shards(), &[spec("2/4"), spec("4/4")]);
        assert!(plan.array_script().contains("\n#SBATCH --array=1,3\n"));
        // Still shard t+1 of the full split, so the cells are the same ones.
        assert!(plan.array_script().contains("+ 1))/4\""));
    }

    #[test]
    fn the_merge_script_waits_for_every_shard_and_is_cancelled_if_one_fails() {
        let script = request(4).plan().unwrap().merge_script("1234");
        for line in [
            "\n#SBATCH --job-name=turret-merge-sphere-shp\n",
            "\n#SBATCH --dependency=afterok:1234\n",
            "\n#SBATCH --kill-on-invalid-dep=yes\n",
            "\n#SBATCH --output=/shared/results/sphere-shp/slurm/merge-%j.out\n",
            "\nexec /opt/turret/bin/turret merge sphere-shp --profile quick --out /shared/results\n",
        ] {
            assert!(script.contains(line), "missing {line:?} in\n{script}");
        }
    }

    #[test]
    fn the_dry_run_shows_both_scripts_with_a_placeholder_id() {
        let text = request(3).plan().unwrap().dry_run();
        assert!(text.contains("#SBATCH --array=0-2"));
        assert!(text.contains("--dependency=afterok:<array-job-id>"));
        assert!(text.contains("/shared/results/sphere-shp/slurm/shards.sbatch"));
    }

    #[test]
    fn the_resubmit_command_repeats_the_options() {
        let plan = SweepRequest {
            partition: Some("short".into()),
            cpus_per_task: Some(2),
            ..request(8)
        }
        .plan()
        .unwrap();
        assert_eq!(
            plan.resubmit_command(),
            "turret slurm sphere-shp --tasks 8 --profile quick --out /shared/results \
             --partition short --cpus 2 --resubmit-failed"
        );
    }

    #[test]
    fn shell_words_quote_what_the_shell_would_split() {
        assert_eq!(sh_word("/opt/turret"), "/opt/turret");
        assert_eq!(sh_word("my turret"), "'my turret'");
        assert_eq!(sh_word("it's"), r"'it'\''s'");
        assert_eq!(sh_word("$HOME"), "'$HOME'");
        assert_eq!(sh_word(""), "''");
    }

    #[test]
    fn bad_counts_and_subsets_are_refused() {
        assert!(refused(request(0)).to_string().starts_with("--tasks `0`: "));
        assert!(refused(request(10_001)).rule.contains("at most 10000"));
        let e = refused(SweepRequest {
            only: Some(vec![spec("1/4")]),
            ..request(8)
        });
        assert_eq!(e.option, "shards to run");
        assert!(e.rule.contains("shard 1/4 is not of a split into 8"), "{e}");
        let e = refused(SweepRequest {
            only: Some(vec![]),
            ..request(8)
        });
        assert!(e.rule.contains("nothing to resubmit"), "{e}");
    }

    #[test]
    fn paths_must_be_absolute_and_plain() {
        let with_out = |p: &str| SweepRequest {
            out_dir: p.into(),
            ..request(2)
        };
        assert!(refused(with_out("results")).rule.contains("absolute"));
        for bad in [
            "/a b", "/a%b", "/a'b", "/a\"b", "/a$b", "/a`b", "/a\\b", "/a#b", "/a\nb",
        ] {
            let e = refused(with_out(bad));
            assert_eq!(e.option, "--out", "{bad:?}");
            assert!(e.rule.contains("cannot appear"), "{bad:?}: {e}");
        }
        let e = refused(SweepRequest {
            workdir: "repo".into(),
            ..request(2)
        });
        assert_eq!(e.option, "workdir");
        assert!(with_out("/scratch/me/turret-results_2").plan().is_ok());
    }

    #[test]
    fn names_partitions_times_and_cpus_are_checked() {
        for stage in ["", "Sphere", "sphere shp", "-x", "a;b"] {
            let e = refused(SweepRequest {
                stage: stage.into(),
                ..request(2)
            });
            assert_eq!(e.option, "stage", "{stage:?}");
        }
        let e = refused(SweepRequest {
            profile: "full profile".into(),
            ..request(2)
        });
        assert_eq!(e.option, "--profile");
        let e = refused(SweepRequest {
            turret: vec![],
            ..request(2)
        });
        assert_eq!(e.option, "turret command");

        let partition = |p: &str| SweepRequest {
            partition: Some(p.into()),
            ..request(2)
        };
        for ok in ["short", "gpu-a100", "long,short", "p_1.x"] {
            assert!(partition(ok).plan().is_ok(), "{ok}");
        }
        for bad in ["", "a b", "short,", "a;b", "a=b"] {
            assert_eq!(refused(partition(bad)).option, "--partition", "{bad:?}");
        }

        let time = |t: &str| SweepRequest {
            time: Some(t.into()),
            ..request(2)
        };
        for ok in ["30", "30:00", "2:00:00", "1-0", "1-12:30", "1-12:30:15"] {
            assert!(time(ok).plan().is_ok(), "{ok}");
        }
        for bad in [
            "",
            "0",
            "00:00",
            "1h",
            "1:2:3:4",
            "1-",
            "-1",
            "1-2-3",
            "a:b",
            " 30",
            "1-1:2:3:4",
        ] {
            assert_eq!(refused(time(bad)).option, "--time", "{bad:?}");
        }

        let cpus = |c| SweepRequest {
            cpus_per_task: Some(c),
            ..request(2)
        };
        assert_eq!(refused(cpus(0)).option, "--cpus");
        assert_eq!(refused(cpus(MAX_CPUS_PER_TASK + 1)).option, "--cpus");
        assert!(cpus(MAX_CPUS_PER_TASK).plan().is_ok());
    }
}
