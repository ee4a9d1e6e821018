//! Submitting a sweep: `sbatch --parsable`, its job ids, the follow-up
//! commands, and what can go wrong on the way.

use std::ffi::OsStr;
use std::fmt;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::process::Command;

use super::{ARRAY_SCRIPT, MERGE_SCRIPT, SlurmInputError, SweepPlan};

impl SweepPlan {
    /// Writes both scripts and submits them: the array first, then the merge
    /// job depending on it.
    pub fn submit(&self, sbatch: &Sbatch) -> Result<Submission, SlurmError> {
        let dir = self.dir();
        fs::create_dir_all(&dir).map_err(|source| SlurmError::Write {
            path: dir.clone(),
            source,
        })?;
        let array_path = dir.join(ARRAY_SCRIPT);
        write_atomically(&array_path, &self.array_script())?;
        let array = sbatch.submit(&array_path)?;
        let merge_path = dir.join(MERGE_SCRIPT);
        let merge = write_atomically(&merge_path, &self.merge_script(&array.id.to_string()))
            .and_then(|()| sbatch.submit(&merge_path))
            .map_err(|source| SlurmError::MergeNotSubmitted {
                array: array.clone(),
                stage: self.request.stage.clone(),
                source: Box::new(source),
            })?;
        Ok(Submission {
            plan: self.clone(),
            array,
            merge,
        })
    }
}

fn write_atomically(path: &Path, text: &str) -> Result<(), SlurmError> {
    let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
    fs::write(&tmp, text)
        .and_then(|()| fs::rename(&tmp, path))
        .map_err(|source| {
            let _ = fs::remove_file(&tmp);
            SlurmError::Write {
                path: path.to_path_buf(),
                source,
            }
        })
}

/// A Slurm job id as `sbatch --parsable` prints it: `id` or `id;cluster`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JobId {
    pub id: u64,
    pub cluster: Option<String>,
}

impl fmt::Display for JobId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.cluster {
            Some(c) => write!(f, "{} (cluster {c})", self.id),
            None => write!(f, "{}", self.id),
        }
    }
}

/// The job id in `sbatch --parsable` output: its last non-empty line.
pub fn parse_job_id(stdout: &str) -> Result<JobId, SlurmError> {
    let unparsable = || SlurmError::UnparsableJobId {
        output: stdout.trim().to_string(),
    };
    let line = stdout
        .lines()
        .map(str::trim)
        .rfind(|l| !l.is_empty())
        .ok_or_else(unparsable)?;
    let (id, cluster) = match line.split_once(';') {
        Some((id, cluster)) if !cluster.trim().is_empty() => (id, Some(cluster.trim().to_string())),
        Some(_) => return Err(unparsable()),
        None => (line, None),
    };
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        return Err(unparsable());
    }
    let id = id.parse().map_err(|_| unparsable())?;
    Ok(JobId { id, cluster })
}

/// The `sbatch` program that submits the jobs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Sbatch {
    program: PathBuf,
}

impl Sbatch {
    /// `sbatch` from `PATH`.
    pub fn from_path_env() -> Result<Self, SlurmError> {
        Self::find_in(std::env::var_os("PATH").as_deref())
    }

    /// `sbatch` from the search path `path` (as `PATH` spells it).
    pub fn find_in(path: Option<&OsStr>) -> Result<Self, SlurmError> {
        path.into_iter()
            .flat_map(std::env::split_paths)
            .map(|dir| dir.join("sbatch"))
            .find(|candidate| is_executable(candidate))
            .map(|program| Self { program })
            .ok_or(SlurmError::SbatchNotFound)
    }

    /// A given sbatch program.
    pub fn at(program: impl Into<PathBuf>) -> Self {
        Self {
            program: program.into(),
        }
    }

    pub fn program(&self) -> &Path {
        &self.program
    }

    /// `sbatch --parsable <script>`: the submitted job's id.
    pub fn submit(&self, script: &Path) -> Result<JobId, SlurmError> {
        let output = Command::new(&self.program)
            .arg("--parsable")
            .arg(script)
            .output()
            .map_err(|source| SlurmError::Spawn {
                program: self.program.clone(),
                source,
            })?;
        if !output.status.success() {
            return Err(SlurmError::Rejected {
                script: script.to_path_buf(),
                status: output.status.to_string(),
                stderr: String::from_utf8_lossy(&output.stderr).trim().to_string(),
            });
        }
        parse_job_id(&String::from_utf8_lossy(&output.stdout))
    }
}

fn is_executable(path: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    fs::metadata(path).is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
}

/// A submitted sweep: the two job ids and how to follow them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Submission {
    pub plan: SweepPlan,
    pub array: JobId,
    pub merge: JobId,
}

impl Submission {
    /// What `turret slurm` prints after submitting.
    pub fn follow_up(&self) -> String {
        let p = &self.plan;
        let r = p.request();
        let (a, m) = (self.array.id, self.merge.id);
        let shards: Vec<String> = p.shards().iter().map(ToString::to_string).collect();
        format!(
            "submitted stage `{stage}`: shards {shards} as array job {array}, \
             merge as job {merge} (starts once every shard succeeded)\n\
             follow:   squeue --states=all -j {a},{m}\n\
             details:  scontrol show job {m}    (sacct -j {a},{m} where Slurm accounting is on)\n\
             logs:     {logs}/shards-{a}_*.out and {logs}/merge-{m}.out\n\
             results:  {out}/{stage}/ once the merge job completed\n\
             if a shard fails, Slurm cancels the merge (reason DependencyNeverSatisfied);\n\
             then run only the shards still missing with:\n          {resubmit}",
            stage = r.stage,
            shards = shards.join(", "),
            array = self.array,
            merge = self.merge,
            logs = p.dir().display(),
            out = r.out_dir.display(),
            resubmit = p.resubmit_command(),
        )
    }
}

/// Why a sweep could not be submitted.
#[derive(Debug, thiserror::Error)]
pub enum SlurmError {
    #[error(transparent)]
    Input(#[from] SlurmInputError),
    #[error(
        "sbatch is not on PATH: install Slurm's client commands (Debian: apt-get install slurm-client, \
         with a slurm.conf for your cluster), or for a one-node test cluster run tools/slurm-local.sh start"
    )]
    SbatchNotFound,
    #[error("cannot run {}: {source}", program.display())]
    Spawn { program: PathBuf, source: io::Error },
    #[error("sbatch refused {} ({status}): {stderr}", script.display())]
    Rejected {
        script: PathBuf,
        status: String,
        stderr: String,
    },
    #[error("sbatch --parsable printed no job id: `{output}`")]
    UnparsableJobId { output: String },
    #[error("cannot write {}: {source}", path.display())]
    Write { path: PathBuf, source: io::Error },
    #[error(
        "array job {array} was submitted but its merge job was not: {source}; \
         once the array finished run `turret merge {stage}`, or cancel it with `scancel {}`",
        array.id
    )]
    MergeNotSubmitted {
        array: JobId,
        stage: String,
        source: Box<SlurmError>,
    },
}

impl SlurmError {
    /// 2 for what the user must fix (an option, a missing Slurm), else 1.
    pub fn exit_code(&self) -> i32 {
        match self {
            SlurmError::Input(_) | SlurmError::SbatchNotFound => 2,
            _ => 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use std::os::unix::fs::PermissionsExt;

    use super::*;
    use crate::slurm::SweepRequest;
    use crate::slurm::tests::request;

    /// An executable shell script `name` in `dir` with body `body`.
    fn script(dir: &Path, name: &str, body: &str) -> PathBuf {
        let path = dir.join(name);
        fs::write(&path, format!("#!/bin/bash\n{body}\n")).unwrap();
        fs::set_permissions(&path, fs::Permissions::from_mode(0o755)).unwrap();
        path
    }

    /// A two-shard sweep submitted to a stand-in sbatch running `body`, with
    /// results in a fresh temp dir (returned to keep it alive).
    fn submit_to(body: &str) -> (tempfile::TempDir, Result<Submission, SlurmError>) {
        let tmp = tempfile::tempdir().unwrap();
        let sbatch = script(tmp.path(), "sbatch", body);
        let plan = SweepRequest {
            out_dir: tmp.path().join("results"),
            ..request(2)
        }
        .plan()
        .unwrap();
        let result = plan.submit(&Sbatch::at(sbatch));
        (tmp, result)
    }

    #[test]
    fn job_ids_parse_in_both_parsable_forms() {
        assert_eq!(
            parse_job_id("123\n").unwrap(),
            JobId {
                id: 123,
                cluster: None
            }
        );
        let on = parse_job_id("77;big-cluster\n").unwrap();
        assert_eq!((on.id, on.cluster.as_deref()), (77, Some("big-cluster")));
        assert_eq!(on.to_string(), "77 (cluster big-cluster)");
        // A stray line before the id (some sites print a banner) is skipped.
        assert_eq!(parse_job_id("note: queue busy\n456\n\n").unwrap().id, 456);
        for bad in [
            "",
            "\n",
            "Submitted batch job 12",
            "12;",
            ";c",
            "x12",
            "-3",
            "99999999999999999999999",
        ] {
            assert!(
                matches!(parse_job_id(bad), Err(SlurmError::UnparsableJobId { .. })),
                "{bad:?}"
            );
        }
    }

    #[test]
    fn missing_sbatch_says_how_to_get_slurm_and_exits_2() {
        let empty = tempfile::tempdir().unwrap();
        let not_executable = empty.path().join("sbatch");
        fs::write(&not_executable, "").unwrap();
        for path in [None, Some(empty.path().as_os_str())] {
            let err = Sbatch::find_in(path).unwrap_err();
            assert!(matches!(err, SlurmError::SbatchNotFound));
            assert_eq!(err.exit_code(), 2);
            let text = err.to_string();
            assert!(text.contains("sbatch is not on PATH"), "{text}");
            assert!(text.contains("tools/slurm-local.sh start"), "{text}");
        }
    }

    #[test]
    fn sbatch_is_found_on_the_search_path() {
        let a = tempfile::tempdir().unwrap();
        let b = tempfile::tempdir().unwrap();
        let sbatch = script(b.path(), "sbatch", "echo 1");
        let path = std::env::join_paths([a.path(), b.path()]).unwrap();
        assert_eq!(Sbatch::find_in(Some(&path)).unwrap().program(), sbatch);
    }

    /// With a stand-in sbatch that records what it was given, a submission
    /// writes both scripts, submits the array first and makes the merge job
    /// depend on the id the array got.
    #[test]
    fn submit_chains_the_merge_job_to_the_array_id() {
        let tmp = tempfile::tempdir().unwrap();
        let calls = tmp.path().join("calls");
        let sbatch = script(
            tmp.path(),
            "fake-sbatch",
            &format!(
                "echo \"$@\" >> {calls}\nn=$(wc -l < {calls})\necho \"$((100 + n));testcluster\"",
                calls = calls.display()
            ),
        );
        let plan = SweepRequest {
            out_dir: tmp.path().join("results"),
            ..request(4)
        }
        .plan()
        .unwrap();
        let sub = plan.submit(&Sbatch::at(&sbatch)).unwrap();
        assert_eq!((sub.array.id, sub.merge.id), (101, 102));
        let dir = tmp.path().join("results/sphere-shp/slurm");
        let recorded = fs::read_to_string(&calls).unwrap();
        assert_eq!(
            recorded,
            format!(
                "--parsable {}\n--parsable {}\n",
                dir.join(ARRAY_SCRIPT).display(),
                dir.join(MERGE_SCRIPT).display()
            )
        );
        let merge = fs::read_to_string(dir.join(MERGE_SCRIPT)).unwrap();
        assert!(
            merge.contains("#SBATCH --dependency=afterok:101\n"),
            "{merge}"
        );
        assert_eq!(
            fs::read_to_string(dir.join(ARRAY_SCRIPT)).unwrap(),
            plan.array_script()
        );
        let follow = sub.follow_up();
        assert!(
            follow.contains("squeue --states=all -j 101,102"),
            "{follow}"
        );
        assert!(follow.contains("scontrol show job 102"), "{follow}");
        assert!(follow.contains("--resubmit-failed"), "{follow}");
    }

    #[test]
    fn a_refusal_is_reported_with_sbatch_s_own_words() {
        let (_tmp, result) =
            submit_to("echo 'sbatch: error: invalid partition specified: nope' >&2; exit 1");
        let err = result.unwrap_err();
        assert_eq!(err.exit_code(), 1);
        let text = err.to_string();
        assert!(text.contains("sbatch refused"), "{text}");
        assert!(text.contains("invalid partition specified: nope"), "{text}");
    }

    #[test]
    fn a_lost_merge_job_names_the_array_that_did_go_out() {
        let (_tmp, result) = submit_to(
            "case \"$2\" in *merge*) echo 'sbatch: error: QOSMaxSubmitJobPerUserLimit' >&2; exit 1;; esac; echo 55",
        );
        let err = result.unwrap_err();
        assert!(
            matches!(&err, SlurmError::MergeNotSubmitted { array, .. } if array.id == 55),
            "{err:?}"
        );
        let text = err.to_string();
        assert!(text.contains("turret merge sphere-shp"), "{text}");
        assert!(text.contains("scancel 55"), "{text}");
    }

    /// The rendered array script, run by bash as Slurm would run task 2 (with
    /// a stand-in turret that records its arguments, one per line): it asks
    /// for shard 3 of 4, and the quoting survives a program path with a space.
    #[test]
    fn the_array_script_hands_turret_the_right_shard() {
        let tmp = tempfile::tempdir().unwrap();
        let bin = tmp.path().join("my bin");
        fs::create_dir(&bin).unwrap();
        let args = tmp.path().join("args");
        let turret = script(
            &bin,
            "turret",
            &format!("printf '%s\\n' \"$@\" > '{}'", args.display()),
        );
        let plan = SweepRequest {
            turret: vec![turret.to_string_lossy().into_owned()],
            out_dir: tmp.path().join("results"),
            cpus_per_task: Some(3),
            ..request(4)
        }
        .plan()
        .unwrap();
        let status = Command::new("bash")
            .arg("-c")
            .arg(plan.array_script())
            .env("SLURM_ARRAY_TASK_ID", "2")
            .env("SLURM_ARRAY_JOB_ID", "9")
            .status()
            .unwrap();
        assert!(status.success());
        let out = tmp.path().join("results");
        assert_eq!(
            fs::read_to_string(&args).unwrap(),
            format!(
                "reproduce\n--only\nsphere-shp\n--shard\n3/4\n--profile\nquick\n--out\n{}\n",
                out.display()
            )
        );
    }
}
