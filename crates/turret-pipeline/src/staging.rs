//! Staging directories: where a run writes before it renames into place, and
//! the clean-up of those a dead run left behind.
//!
//! A stage (or the ledger) is written into `results/.tmp-<what>-<run>-<rand>`
//! and renamed into place only when complete; a stage's previous results are
//! first moved aside to `results/.old-<stage>-<run>`, where `<run>` is
//! `<pid>@<host>`. A run killed with `kill -9` leaves these behind, so the
//! next run (and `turret merge`) sweeps them at start: a temp dir of a dead
//! run is removed; a moved-aside stage whose place is empty (the run died
//! between the two renames) is put back, since it is the last complete
//! result. Directories of a live process are never touched, and neither are
//! those of another host: on a cluster's shared filesystem a pid says nothing
//! about a process on another node, so only that node's runs sweep them.

use std::path::{Path, PathBuf};

use anyhow::Context;

const TMP: &str = ".tmp-";
const OLD: &str = ".old-";

/// A fresh staging dir for `what` (a stage name, or `ledger`) under `out`.
/// Dropped without [`tempfile::TempDir::keep`], it removes itself, so a
/// failed stage leaves nothing behind.
pub fn tmp_dir(out: &Path, what: &str) -> anyhow::Result<tempfile::TempDir> {
    tempfile::Builder::new()
        .prefix(&format!("{TMP}{what}-{}-", Run::this()))
        .tempdir_in(out)
        .with_context(|| format!("creating a staging dir in {}", out.display()))
}

/// Where `dest`'s previous results wait while the new ones are renamed in.
pub fn old_dir(dest: &Path) -> PathBuf {
    let name = dest.file_name().and_then(|s| s.to_str()).unwrap_or("stage");
    dest.with_file_name(format!("{OLD}{name}-{}", Run::this()))
}

/// The process that wrote a staging dir: its pid and its host. The host has
/// its `-` and `@` replaced, so the name still splits at `-`.
#[derive(Debug, PartialEq, Eq)]
struct Run {
    pid: u32,
    /// `None` in names written before hosts were recorded (taken as local).
    host: Option<String>,
}

impl Run {
    fn this() -> Self {
        Run {
            pid: std::process::id(),
            host: Some(this_host()),
        }
    }

    fn parse(token: &str) -> Option<Self> {
        let (pid, host) = match token.split_once('@') {
            Some((pid, host)) => (pid, Some(host.to_string())),
            None => (token, None),
        };
        Some(Run {
            pid: pid.parse().ok()?,
            host,
        })
    }

    /// Whether this run can tell that the writer is gone: it ran on this
    /// host and its pid is no longer running.
    fn known_dead(&self) -> bool {
        self.host.as_ref().is_none_or(|h| *h == this_host()) && !alive(self.pid)
    }
}

impl std::fmt::Display for Run {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.host {
            Some(h) => write!(f, "{}@{h}", self.pid),
            None => write!(f, "{}", self.pid),
        }
    }
}

/// This machine's host name, with `-` and `@` replaced by `_`.
fn this_host() -> String {
    let raw = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| std::fs::read_to_string("/etc/hostname"))
        .unwrap_or_else(|_| "localhost".into());
    raw.trim()
        .chars()
        .map(|c| if c == '-' || c == '@' { '_' } else { c })
        .collect()
}

/// What a leftover entry of `out` is, from its name.
#[derive(Debug, PartialEq, Eq)]
enum Leftover {
    /// `.tmp-<what>-<run>-<rand>`: an unfinished write.
    Tmp { run: Run },
    /// `.old-<stage>-<run>`: a stage's previous results, moved aside.
    Old { stage: String, run: Run },
}

fn parse(name: &str) -> Option<Leftover> {
    if let Some(rest) = name.strip_prefix(TMP) {
        // <what> may contain '-': the run is the second field from the end.
        let mut fields = rest.rsplitn(3, '-');
        let (_rand, run, _what) = (fields.next()?, fields.next()?, fields.next()?);
        return Some(Leftover::Tmp {
            run: Run::parse(run)?,
        });
    }
    let rest = name.strip_prefix(OLD)?;
    let (stage, run) = rest.rsplit_once('-')?;
    Some(Leftover::Old {
        stage: stage.to_string(),
        run: Run::parse(run)?,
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
            Some(Leftover::Tmp { run }) if run.known_dead() => {
                std::fs::remove_dir_all(&path)
                    .with_context(|| format!("removing stale {}", path.display()))?;
                done.push(format!("removed {name}, left by a run ({run}) that died"));
            }
            Some(Leftover::Old { stage, run }) if run.known_dead() => {
                let dest = out.join(&stage);
                if dest.exists() {
                    std::fs::remove_dir_all(&path)
                        .with_context(|| format!("removing stale {}", path.display()))?;
                    done.push(format!("removed {name}, superseded results of `{stage}`"));
                } else {
                    std::fs::rename(&path, &dest)
                        .with_context(|| format!("restoring {}", dest.display()))?;
                    done.push(format!(
                        "restored `{stage}` from {name}: a run ({run}) died while replacing it"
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
            parse(".tmp-attack-sim-sensitivity-123@node_7-AbC9"),
            Some(Leftover::Tmp {
                run: Run {
                    pid: 123,
                    host: Some("node_7".into())
                }
            })
        );
        assert_eq!(
            parse(".old-two-drones-77"),
            Some(Leftover::Old {
                stage: "two-drones".into(),
                run: Run {
                    pid: 77,
                    host: None
                }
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
        let host = this_host();
        for d in [
            format!(".tmp-one-drone-{DEAD}@{host}-x1"),
            format!(".tmp-sphere-shp-{DEAD}@another_node-x3"),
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
        assert!(!o.join(format!(".tmp-one-drone-{DEAD}@{host}-x1")).exists());
        assert!(
            o.join(format!(".tmp-sphere-shp-{DEAD}@another_node-x3"))
                .exists(),
            "another host's dir: its pid says nothing here"
        );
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
            Some(Leftover::Tmp { run }) if run == Run::this()
        ));
    }
}
