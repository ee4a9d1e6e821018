//! Staging directories: where a run writes before it renames into place, and
//! the clean-up of those a dead run left behind.
//!
//! A stage (or the ledger) is written into `results/.tmp-<what>-<pid>-<rand>`
//! and renamed into place only when complete; a stage's previous results are
//! first moved aside to `results/.old-<stage>-<pid>`. A run killed with
//! `kill -9` leaves these behind, so the next run sweeps them at start: a
//! temp dir of a dead run is removed; a moved-aside stage whose place is empty
//! (the run died between the two renames) is put back, since it is the last
//! complete result. Directories of a live process are never touched.

use std::path::{Path, PathBuf};

use anyhow::Context;

const TMP: &str = ".tmp-";
const OLD: &str = ".old-";

/// A fresh staging dir for `what` (a stage name, or `ledger`) under `out`.
/// Dropped without [`tempfile::TempDir::keep`], it removes itself, so a
/// failed stage leaves nothing behind.
pub fn tmp_dir(out: &Path, what: &str) -> anyhow::Result<tempfile::TempDir> {
    tempfile::Builder::new()
        .prefix(&format!("{TMP}{what}-{}-", std::process::id()))
        .tempdir_in(out)
        .with_context(|| format!("creating a staging dir in {}", out.display()))
}

/// Where `dest`'s previous results wait while the new ones are renamed in.
pub fn old_dir(dest: &Path) -> PathBuf {
    let name = dest.file_name().and_then(|s| s.to_str()).unwrap_or("stage");
    dest.with_file_name(format!("{OLD}{name}-{}", std::process::id()))
}

/// What a leftover entry of `out` is, from its name.
#[derive(Debug, PartialEq, Eq)]
enum Leftover {
    /// `.tmp-<what>-<pid>-<rand>`: an unfinished write.
    Tmp { pid: u32 },
    /// `.old-<stage>-<pid>`: a stage's previous results, moved aside.
    Old { stage: String, pid: u32 },
}

fn parse(name: &str) -> Option<Leftover> {
    if let Some(rest) = name.strip_prefix(TMP) {
        // <what> may contain '-': the pid is the second field from the end.
        let mut fields = rest.rsplitn(3, '-');
        let (_rand, pid, _what) = (fields.next()?, fields.next()?, fields.next()?);
        return Some(Leftover::Tmp {
            pid: pid.parse().ok()?,
        });
    }
    let rest = name.strip_prefix(OLD)?;
    let (stage, pid) = rest.rsplit_once('-')?;
    Some(Leftover::Old {
        stage: stage.to_string(),
        pid: pid.parse().ok()?,
    })
}

/// Whether process `pid` is running. Without `/proc` (not Linux) every
/// process counts as alive, so nothing is ever swept by mistake.
fn alive(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.is_dir() || proc.join(pid.to_string()).exists()
}

/// Removes the temp dirs of dead runs under `out` and restores stage results
/// a dead run had moved aside; returns one line per action, for the log.
pub fn sweep_stale(out: &Path) -> anyhow::Result<Vec<String>> {
    let mut done = Vec::new();
    let Ok(entries) = std::fs::read_dir(out) else {
        return Ok(done); // no out dir yet: nothing to sweep
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let path = entry.path();
        match parse(&name) {
            Some(Leftover::Tmp { pid }) if !alive(pid) => {
                std::fs::remove_dir_all(&path)
                    .with_context(|| format!("removing stale {}", path.display()))?;
                done.push(format!(
                    "removed {name}, left by a run (pid {pid}) that died"
                ));
            }
            Some(Leftover::Old { stage, pid }) if !alive(pid) => {
                let dest = out.join(&stage);
                if dest.exists() {
                    std::fs::remove_dir_all(&path)
                        .with_context(|| format!("removing stale {}", path.display()))?;
                    done.push(format!("removed {name}, superseded results of `{stage}`"));
                } else {
                    std::fs::rename(&path, &dest)
                        .with_context(|| format!("restoring {}", dest.display()))?;
                    done.push(format!(
                        "restored `{stage}` from {name}: a run (pid {pid}) died while replacing it"
                    ));
                }
            }
            _ => {}
        }
    }
    done.sort();
    Ok(done)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pid that is not running: the largest pid Linux can hand out, plus one.
    const DEAD: u32 = 4_194_305;

    #[test]
    fn names_parse_with_dashes_in_the_stage_name() {
        assert_eq!(
            parse(".tmp-attack-sim-sensitivity-123-AbC9"),
            Some(Leftover::Tmp { pid: 123 })
        );
        assert_eq!(
            parse(".old-two-drones-77"),
            Some(Leftover::Old {
                stage: "two-drones".into(),
                pid: 77
            })
        );
        assert_eq!(parse("one-drone"), None);
        assert_eq!(parse(".tmp-x-notapid-r"), None);
    }

    #[test]
    fn dead_runs_are_swept_live_ones_kept_and_moved_aside_results_restored() {
        let out = tempfile::tempdir().unwrap();
        let o = out.path();
        let live = std::process::id();
        for d in [
            format!(".tmp-one-drone-{DEAD}-x1"),
            format!(".tmp-ledger-{live}-x2"),
            format!(".old-two-drones-{DEAD}"),
            format!(".old-one-drone-{DEAD}"),
            "one-drone".to_string(),
        ] {
            std::fs::create_dir_all(o.join(d)).unwrap();
        }
        std::fs::write(
            o.join(format!(".old-two-drones-{DEAD}/manifest.json")),
            "{}",
        )
        .unwrap();

        let log = sweep_stale(o).unwrap();
        assert_eq!(log.len(), 3, "{log:?}");
        assert!(!o.join(format!(".tmp-one-drone-{DEAD}-x1")).exists());
        assert!(
            o.join(format!(".tmp-ledger-{live}-x2")).exists(),
            "a live run's dir"
        );
        assert!(o.join("two-drones/manifest.json").exists(), "restored");
        assert!(
            !o.join(format!(".old-one-drone-{DEAD}")).exists(),
            "superseded"
        );
        assert!(o.join("one-drone").exists());
        assert!(
            sweep_stale(o).unwrap().is_empty(),
            "a second sweep finds nothing"
        );
    }

    #[test]
    fn a_dropped_tmp_dir_removes_itself() {
        let out = tempfile::tempdir().unwrap();
        let path = tmp_dir(out.path(), "one-drone")
            .unwrap()
            .path()
            .to_path_buf();
        assert!(!path.exists());
        assert!(matches!(
            parse(path.file_name().unwrap().to_str().unwrap()),
            Some(Leftover::Tmp { pid }) if pid == std::process::id()
        ));
    }
}
