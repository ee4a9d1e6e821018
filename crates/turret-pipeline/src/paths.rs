//! Where the project's inputs (`pipelines/`, `paper/`) live and where results go.

use std::path::{Path, PathBuf};

/// Where the project's inputs (`pipelines/`, `paper/`) live and results go.
#[derive(Debug, Clone)]
pub struct Paths {
    pub root: PathBuf,
    pub out: PathBuf,
}

impl Paths {
    pub fn pipelines(&self) -> PathBuf {
        self.root.join("pipelines")
    }
    pub fn paper(&self) -> PathBuf {
        self.root.join("paper")
    }
    pub fn stage_file(&self, stage: &str) -> PathBuf {
        self.pipelines().join(format!("{stage}.toml"))
    }
    pub fn stage_dir(&self, stage: &str) -> PathBuf {
        self.out.join(stage)
    }
}

/// Finds the repo root: `$TURRET_ROOT`, else the nearest ancestor of the
/// current dir holding `pipelines/`, else the checkout this binary was built from.
pub fn find_root() -> PathBuf {
    if let Some(r) = std::env::var_os("TURRET_ROOT") {
        return PathBuf::from(r);
    }
    if let Ok(cwd) = std::env::current_dir()
        && let Some(found) = cwd.ancestors().find(|d| d.join("pipelines").is_dir())
    {
        return found.to_path_buf();
    }
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}
