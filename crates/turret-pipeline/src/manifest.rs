//! `manifest.json`: what produced a stage's results, and what they claim.

use std::path::Path;

use anyhow::Context;
use serde::{Deserialize, Serialize};

use crate::claims::ClaimResult;

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Manifest {
    pub stage: String,
    pub title: String,
    pub profile: String,
    pub params_hash: String,
    pub params: serde_json::Value,
    pub git_commit: String,
    pub tool_version: String,
    pub seed: u64,
    pub wall_time_s: f64,
    pub files: Vec<String>,
    pub claims: Vec<ClaimResult>,
    /// N when these results were merged from N shards (absent for a run in one go).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub merged_from_shards: Option<u32>,
}

pub const FILE_NAME: &str = "manifest.json";

impl Manifest {
    pub fn read(stage_dir: &Path) -> anyhow::Result<Self> {
        let p = stage_dir.join(FILE_NAME);
        let text =
            std::fs::read_to_string(&p).with_context(|| format!("reading {}", p.display()))?;
        serde_json::from_str(&text).with_context(|| format!("parsing {}", p.display()))
    }

    pub fn write(&self, stage_dir: &Path) -> anyhow::Result<()> {
        let p = stage_dir.join(FILE_NAME);
        std::fs::write(&p, serde_json::to_string_pretty(self)?)
            .with_context(|| format!("writing {}", p.display()))
    }
}

/// The version string a manifest must match for its stage to be skipped: the
/// crate version plus a fingerprint of the source it was built from.
pub fn tool_version() -> String {
    format!(
        "{}+src.{}",
        env!("CARGO_PKG_VERSION"),
        env!("TURRET_SOURCE_HASH")
    )
}

/// `git rev-parse HEAD` of the repo at `root`, with `-dirty` for uncommitted
/// changes, or `unknown` outside a git checkout.
pub fn git_commit(root: &Path) -> String {
    let run = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .current_dir(root)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    match run(&["rev-parse", "HEAD"]) {
        Some(head) => {
            let dirty = run(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            if dirty { format!("{head}-dirty") } else { head }
        }
        None => "unknown".to_string(),
    }
}
