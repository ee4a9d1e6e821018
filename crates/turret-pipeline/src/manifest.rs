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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::{ClaimSpec, Published, Reproduced, judge};
    use crate::config::Profile;

    /// A skipped stage's claims come from manifest.json: they must equal the
    /// freshly computed ones bit for bit (serde_json's float_roundtrip).
    #[test]
    fn claims_read_back_from_the_manifest_are_bit_identical() {
        let spec = ClaimSpec::new(
            "x",
            Published::Number(5.712_388_980_384_69),
            Some(1e-6),
            crate::claims::Kind::PaperValue,
        );
        // Values whose shortest decimal form is long, where a float parser
        // without exact rounding is off by an ulp.
        let values = [
            0.1 + 0.2,
            1.0 + 3.0 * std::f64::consts::FRAC_PI_2,
            6.202_362_188_429_877,
            2.225_073_858_507_201e-308,
            1.0 / 3.0,
            1e23 / 3.0,
        ];
        let claims: Vec<_> = values
            .iter()
            .map(|&x| {
                judge(
                    "st",
                    &spec,
                    Profile::Quick,
                    &Reproduced::Value(x).under_reading("a", [("b", Reproduced::Value(x * 0.7))]),
                )
                .unwrap()
            })
            .collect();
        let m = Manifest {
            stage: "st".into(),
            title: "t".into(),
            profile: "quick".into(),
            params_hash: "h".into(),
            params: serde_json::json!({ "v": 0.1 + 0.2 }),
            git_commit: "c".into(),
            tool_version: tool_version(),
            seed: 1,
            wall_time_s: 0.123_456_789_012_345_67,
            files: vec![],
            claims: claims.clone(),
            merged_from_shards: None,
        };
        let dir = tempfile::tempdir().unwrap();
        m.write(dir.path()).unwrap();
        let back = Manifest::read(dir.path()).unwrap();
        for (fresh, read) in claims.iter().zip(&back.claims) {
            let bits = |c: &ClaimResult| {
                (
                    c.reproduced_value.map(f64::to_bits),
                    c.published_value.map(f64::to_bits),
                    c.readings
                        .iter()
                        .map(|r| r.reproduced_value.map(f64::to_bits))
                        .collect::<Vec<_>>(),
                )
            };
            assert_eq!(bits(fresh), bits(read));
            assert_eq!(fresh, read);
        }
    }
}
