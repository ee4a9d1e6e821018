//! Shards on disk: each shard is one folder `shards/shard-K-of-N/` holding
//! its `shard.json` manifest and whatever cell files the stage writes.
//!
//! A shard is built in a hidden staging folder next to its final place and
//! renamed into place only when complete, so a folder named `shard-*` is
//! always a finished shard. Replacing an older copy takes two renames (old
//! copy aside, new copy in); an interruption between them leaves the shard
//! *missing*, which the shard-set verdict reports, never half-written.

use std::ffi::OsStr;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use crate::shard::{MANIFEST_FILE, ShardManifest, ShardSpec};
use crate::shard_set::FoundShard;

/// Staging and cast-off folders start with this, so scans skip them.
const HIDDEN_PREFIX: &str = ".";
/// Shard folders start with this.
const SHARD_PREFIX: &str = "shard-";

/// Every `shard-*` entry of `shards_dir` with its manifest (or why it could
/// not be read), sorted by name. A folder that does not exist holds no shards.
pub fn scan(shards_dir: &Path) -> io::Result<Vec<FoundShard>> {
    let entries = match fs::read_dir(shards_dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(e),
    };
    let mut found = Vec::new();
    for entry in entries {
        let entry = entry?;
        let dir_name = entry.file_name().to_string_lossy().into_owned();
        if !dir_name.starts_with(SHARD_PREFIX) {
            continue;
        }
        let location = entry.path();
        let manifest = read_manifest(&location);
        found.push(FoundShard {
            location,
            dir_name,
            manifest,
        });
    }
    found.sort_by(|a, b| a.dir_name.cmp(&b.dir_name));
    Ok(found)
}

/// The manifest of the shard folder `location`, or a message saying why not.
pub fn read_manifest(location: &Path) -> Result<ShardManifest, String> {
    if !location.is_dir() {
        return Err("not a folder".to_string());
    }
    let path = location.join(MANIFEST_FILE);
    let text = fs::read_to_string(&path).map_err(|e| format!("{MANIFEST_FILE}: {e}"))?;
    serde_json::from_str(&text).map_err(|e| format!("{MANIFEST_FILE}: {e}"))
}

/// A shard being written: a hidden folder that becomes `shard-K-of-N` on
/// [`StagedShard::commit`] and disappears if dropped uncommitted.
#[derive(Debug)]
pub struct StagedShard {
    staging: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl StagedShard {
    /// A fresh staging folder for `shard` inside `shards_dir` (created if
    /// needed). Staging on the same filesystem keeps the final rename atomic.
    pub fn create(shards_dir: &Path, shard: ShardSpec) -> io::Result<Self> {
        fs::create_dir_all(shards_dir)?;
        let name = shard.dir_name();
        let staging = unique_sibling(shards_dir, &format!("{HIDDEN_PREFIX}staging-{name}"))?;
        Ok(Self {
            staging,
            target: shards_dir.join(name),
            committed: false,
        })
    }

    /// Where the stage writes this shard's cell files.
    pub fn dir(&self) -> &Path {
        &self.staging
    }

    /// Writes the manifest and moves the shard into place, replacing an
    /// older copy. Returns the shard's final folder.
    pub fn commit(mut self, manifest: &ShardManifest) -> io::Result<PathBuf> {
        let name = manifest.shard.dir_name();
        if self.target.file_name() != Some(OsStr::new(&name)) {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "manifest of shard {} committed to {}",
                    manifest.shard,
                    self.target.display()
                ),
            ));
        }
        let json = serde_json::to_string_pretty(manifest).map_err(io::Error::other)?;
        fs::write(self.staging.join(MANIFEST_FILE), json)?;
        let parent = self.target.parent().expect("shard folder has a parent");
        let old = if self.target.exists() {
            let aside = unique_sibling(parent, &format!("{HIDDEN_PREFIX}replaced-{name}"))?;
            // `unique_sibling` made an empty folder to claim the name; the
            // rename needs the name free.
            fs::remove_dir(&aside)?;
            fs::rename(&self.target, &aside)?;
            Some(aside)
        } else {
            None
        };
        fs::rename(&self.staging, &self.target)?;
        self.committed = true;
        if let Some(old) = old {
            fs::remove_dir_all(old)?;
        }
        Ok(self.target.clone())
    }
}

impl Drop for StagedShard {
    fn drop(&mut self) {
        if !self.committed {
            // Best effort: a leftover hidden folder is ignored by scans.
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

/// Creates and returns a new empty folder `<dir>/<stem>-<pid>-<n>`, the first
/// such name free (pid and counter keep concurrent writers apart).
fn unique_sibling(dir: &Path, stem: &str) -> io::Result<PathBuf> {
    let pid = std::process::id();
    for n in 0u32.. {
        let candidate = dir.join(format!("{stem}-{pid}-{n}"));
        match fs::create_dir(&candidate) {
            Ok(()) => return Ok(candidate),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    unreachable!("u32 names exhausted")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shard_set::{Expected, verdict};

    fn manifest(shard: &str, hash: &str) -> ShardManifest {
        let shard: ShardSpec = shard.parse().unwrap();
        ShardManifest {
            stage: "two-drones".into(),
            profile: "quick".into(),
            params_hash: hash.into(),
            shard,
            n_cells: 5,
            cells: shard.cells(5).collect(),
            tool_version: "v1".into(),
            wall_time_s: 0.0,
        }
    }

    fn write_shard(shards: &Path, m: &ShardManifest, payload: &str) -> PathBuf {
        let staged = StagedShard::create(shards, m.shard).unwrap();
        fs::write(staged.dir().join("cells.txt"), payload).unwrap();
        staged.commit(m).unwrap()
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn committed_shards_scan_back_and_make_a_complete_set() {
        let tmp = tempfile::tempdir().unwrap();
        let shards = tmp.path().join("two-drones/shards");
        for k in ["2/2", "1/2"] {
            write_shard(&shards, &manifest(k, "h"), k);
        }
        assert_eq!(names(&shards), vec!["shard-1-of-2", "shard-2-of-2"]);
        let found = scan(&shards).unwrap();
        assert_eq!(found.len(), 2);
        assert_eq!(found[0].manifest.as_ref().unwrap(), &manifest("1/2", "h"));
        let expected = Expected {
            stage: "two-drones".into(),
            params_hash: "h".into(),
            count: 2,
            n_cells: 5,
            tool_version: Some("v1".into()),
        };
        let set = verdict(&expected, &found).unwrap();
        assert_eq!(
            fs::read_to_string(set.shards[1].1.join("cells.txt")).unwrap(),
            "2/2"
        );
    }

    #[test]
    fn a_rerun_replaces_the_old_copy_and_leaves_nothing_behind() {
        let tmp = tempfile::tempdir().unwrap();
        write_shard(tmp.path(), &manifest("1/1", "old"), "old cells");
        let place = write_shard(tmp.path(), &manifest("1/1", "new"), "new cells");
        assert_eq!(names(tmp.path()), vec!["shard-1-of-1"]);
        assert_eq!(
            fs::read_to_string(place.join("cells.txt")).unwrap(),
            "new cells"
        );
        assert_eq!(read_manifest(&place).unwrap().params_hash, "new");
    }

    #[test]
    fn an_uncommitted_shard_leaves_no_trace() {
        let tmp = tempfile::tempdir().unwrap();
        {
            let staged = StagedShard::create(tmp.path(), "1/3".parse().unwrap()).unwrap();
            fs::write(staged.dir().join("cells.txt"), "partial").unwrap();
            // While it is being written, a scan sees no shard.
            assert!(scan(tmp.path()).unwrap().is_empty());
        }
        assert!(names(tmp.path()).is_empty());
    }

    #[test]
    fn a_manifest_for_another_shard_is_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let staged = StagedShard::create(tmp.path(), "1/3".parse().unwrap()).unwrap();
        let err = staged.commit(&manifest("2/3", "h")).unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
        assert!(names(tmp.path()).is_empty());
    }

    #[test]
    fn scan_reports_unreadable_entries_and_skips_others() {
        let tmp = tempfile::tempdir().unwrap();
        assert!(scan(&tmp.path().join("absent")).unwrap().is_empty());
        fs::create_dir(tmp.path().join("shard-1-of-2")).unwrap();
        fs::create_dir(tmp.path().join("shard-2-of-2")).unwrap();
        fs::write(
            tmp.path().join("shard-2-of-2").join(MANIFEST_FILE),
            "{ not json",
        )
        .unwrap();
        fs::write(tmp.path().join("shard-notes.txt"), "").unwrap();
        fs::create_dir(tmp.path().join(".staging-shard-1-of-2-1-0")).unwrap();
        fs::write(tmp.path().join("README"), "").unwrap();
        let found = scan(tmp.path()).unwrap();
        let summary: Vec<(String, String)> = found
            .iter()
            .map(|f| (f.dir_name.clone(), f.manifest.clone().unwrap_err()))
            .collect();
        assert_eq!(summary.len(), 3, "{summary:?}");
        assert_eq!(summary[0].0, "shard-1-of-2");
        assert!(summary[0].1.starts_with("shard.json: "), "{summary:?}");
        assert!(summary[1].1.contains("key must be a string"), "{summary:?}");
        assert_eq!(
            summary[2],
            ("shard-notes.txt".into(), "not a folder".into())
        );
    }
}
