//! Loading `pipelines/<stage>.toml`: seed, params, profiles and claims.
//!
//! The file's `[params]` table is the full parameter set; `[profiles.quick]`
//! and `[profiles.full]` override keys of it. Typed deserialisation happens in
//! [`crate::stage`], where the stage's params type is known; here we only
//! parse, merge and check the claim declarations.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::claims::{ClaimSpec, Published};
use crate::error::InputError;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Profile {
    Quick,
    Full,
    /// A stage's large design, meant for a cluster: run only when named, and
    /// only by a stage that declares `[profiles.study]`.
    Study,
}

impl Profile {
    pub fn as_str(self) -> &'static str {
        match self {
            Profile::Quick => "quick",
            Profile::Full => "full",
            Profile::Study => "study",
        }
    }
}

impl std::str::FromStr for Profile {
    type Err = InputError;
    fn from_str(s: &str) -> Result<Self, InputError> {
        match s {
            "quick" => Ok(Profile::Quick),
            "full" => Ok(Profile::Full),
            "study" => Ok(Profile::Study),
            other => Err(InputError::new(format!(
                "unknown profile `{other}` (expected `quick`, `full` or `study`)"
            ))),
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStageFile {
    seed: u64,
    params: toml::Table,
    #[serde(default)]
    profiles: RawProfiles,
    #[serde(default)]
    claims: Vec<ClaimSpec>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProfiles {
    #[serde(default)]
    quick: toml::Table,
    #[serde(default)]
    full: toml::Table,
    #[serde(default)]
    study: Option<toml::Table>,
}

/// A parsed stage file, not yet typed.
#[derive(Debug, Clone)]
pub struct StageConfig {
    pub path: PathBuf,
    pub seed: u64,
    params: toml::Table,
    quick: toml::Table,
    full: toml::Table,
    /// `None` when the stage declares no study profile.
    study: Option<toml::Table>,
    pub claims: Vec<ClaimSpec>,
}

impl StageConfig {
    pub fn load(path: &Path) -> Result<Self, InputError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| InputError::in_file(path, None, format!("cannot read stage file: {e}")))?;
        Self::parse(path, &text)
    }

    pub fn parse(path: &Path, text: &str) -> Result<Self, InputError> {
        let raw: RawStageFile = toml::from_str(text).map_err(|e| toml_error(path, &e))?;
        let cfg = StageConfig {
            path: path.to_path_buf(),
            seed: raw.seed,
            params: raw.params,
            quick: raw.profiles.quick,
            full: raw.profiles.full,
            study: raw.profiles.study,
            claims: raw.claims,
        };
        cfg.check_claims()?;
        Ok(cfg)
    }

    /// The repo root this stage file belongs to (the parent of its
    /// `pipelines/` dir): file paths in params are relative to it.
    pub fn root(&self) -> PathBuf {
        self.path
            .parent()
            .and_then(Path::parent)
            .map(Path::to_path_buf)
            .unwrap_or_default()
    }

    /// Whether the stage file declares `profile` (quick and full always
    /// exist, empty by default; study only where `[profiles.study]` is given).
    pub fn declares(&self, profile: Profile) -> bool {
        profile != Profile::Study || self.study.is_some()
    }

    /// `[params]` with the profile's overrides merged in (nested tables merge
    /// key by key). The study profile starts from the full one.
    pub fn params_for(&self, profile: Profile) -> toml::Table {
        let mut merged = self.params.clone();
        merge(&mut merged, &self.full);
        match profile {
            Profile::Quick => {
                merged = self.params.clone();
                merge(&mut merged, &self.quick);
            }
            Profile::Full => {}
            Profile::Study => merge(
                &mut merged,
                self.study.as_ref().unwrap_or(&toml::Table::new()),
            ),
        }
        merged
    }

    fn check_claims(&self) -> Result<(), InputError> {
        let mut seen = BTreeSet::new();
        for (i, c) in self.claims.iter().enumerate() {
            let field = |f: &str| Some(format!("claims[{i}].{f}"));
            if c.id.is_empty()
                || !c
                    .id
                    .chars()
                    .all(|ch| ch.is_ascii_lowercase() || ch.is_ascii_digit() || ch == '-')
            {
                return Err(InputError::in_file(
                    &self.path,
                    field("id"),
                    "must be non-empty kebab-case (a-z, 0-9, -)",
                ));
            }
            if !seen.insert(c.id.as_str()) {
                return Err(InputError::in_file(
                    &self.path,
                    field("id"),
                    format!("duplicate claim id `{}`", c.id),
                ));
            }
            match (&c.published, c.tolerance) {
                (Published::Number(p), Some(t)) => {
                    if !p.is_finite() {
                        return Err(InputError::in_file(
                            &self.path,
                            field("published"),
                            "must be a finite number",
                        ));
                    }
                    if !(t.is_finite() && t >= 0.0) {
                        return Err(InputError::in_file(
                            &self.path,
                            field("tolerance"),
                            "must be a finite number >= 0",
                        ));
                    }
                }
                (Published::Number(_), None) => {
                    return Err(InputError::in_file(
                        &self.path,
                        field("tolerance"),
                        "a numeric claim needs a tolerance",
                    ));
                }
                (Published::Text(_), Some(_)) => {
                    return Err(InputError::in_file(
                        &self.path,
                        field("tolerance"),
                        "a qualitative claim (published is text) takes no tolerance",
                    ));
                }
                (Published::Text(_), None) => {}
            }
            let empty = c.known_deviation.as_ref().is_some_and(|k| {
                let texts = k.texts();
                texts.is_empty() || texts.iter().any(|t| t.trim().is_empty())
            });
            if empty {
                return Err(InputError::in_file(
                    &self.path,
                    field("known_deviation"),
                    "must give a reason (a text, or `{ quick = \"...\", full = \"...\" }` naming at least one profile)",
                ));
            }
        }
        Ok(())
    }
}

/// Merges `overrides` into `base` as a profile does: nested tables merge key
/// by key, any other value replaces the base's.
pub fn merge(base: &mut toml::Table, overrides: &toml::Table) {
    for (k, v) in overrides {
        match (base.get_mut(k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            _ => {
                base.insert(k.clone(), v.clone());
            }
        }
    }
}

/// A TOML syntax or schema error, with the offending key where toml names it.
fn toml_error(path: &Path, e: &toml::de::Error) -> InputError {
    let msg = e.message().to_string();
    let line = e.span().map(|s| line_of(path, s.start)).unwrap_or_default();
    InputError::in_file(path, None, format!("{msg}{line}"))
}

fn line_of(path: &Path, offset: usize) -> String {
    std::fs::read_to_string(path)
        .ok()
        .map(|t| {
            format!(
                " (line {})",
                t[..offset.min(t.len())].matches('\n').count() + 1
            )
        })
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
seed = 7
[params]
v = 1.0
grid = { n = 10, lo = 0.0 }
[profiles.quick]
grid = { n = 3 }
[[claims]]
id = "gamma-max"
statement = "s"
published = 4.49
unit = "rad"
tolerance = 0.005
paper_ref = "II-A"
"#;

    #[test]
    fn profiles_merge_nested_keys() {
        let cfg = StageConfig::parse(Path::new("x.toml"), GOOD).unwrap();
        let q = cfg.params_for(Profile::Quick);
        assert_eq!(q["grid"]["n"].as_integer(), Some(3));
        assert_eq!(q["grid"]["lo"].as_float(), Some(0.0));
        assert_eq!(
            cfg.params_for(Profile::Full)["grid"]["n"].as_integer(),
            Some(10)
        );
    }

    #[test]
    fn the_study_profile_builds_on_full_and_exists_only_where_declared() {
        let cfg = StageConfig::parse(Path::new("x.toml"), GOOD).unwrap();
        assert!(cfg.declares(Profile::Quick) && cfg.declares(Profile::Full));
        assert!(!cfg.declares(Profile::Study));
        let with_study = GOOD.replace(
            "[[claims]]",
            "[profiles.full]\nv = 2.0\n[profiles.study]\ngrid = { n = 1000 }\n[[claims]]",
        );
        let cfg = StageConfig::parse(Path::new("x.toml"), &with_study).unwrap();
        assert!(cfg.declares(Profile::Study));
        let s = cfg.params_for(Profile::Study);
        assert_eq!(s["grid"]["n"].as_integer(), Some(1000));
        assert_eq!(s["grid"]["lo"].as_float(), Some(0.0));
        // Full's overrides carry into study, not into quick.
        assert_eq!(s["v"].as_float(), Some(2.0));
        assert_eq!(cfg.params_for(Profile::Quick)["v"].as_float(), Some(1.0));
        assert_eq!("study".parse::<Profile>().unwrap(), Profile::Study);
        assert!("huge".parse::<Profile>().is_err());
    }

    #[test]
    fn unknown_top_level_key_is_rejected_with_file_name() {
        let err =
            StageConfig::parse(Path::new("x.toml"), &format!("{GOOD}\nbogus = 1\n")).unwrap_err();
        assert!(err.to_string().contains("x.toml"), "{err}");
        assert!(err.to_string().contains("bogus"), "{err}");
    }

    #[test]
    fn known_deviation_per_profile_parses_and_needs_a_reason() {
        let scoped = GOOD.replace(
            "paper_ref = \"II-A\"",
            "paper_ref = \"II-A\"\nknown_deviation = { quick = \"short sample\" }",
        );
        let cfg = StageConfig::parse(Path::new("x.toml"), &scoped).unwrap();
        let k = cfg.claims[0].known_deviation.as_ref().unwrap();
        assert_eq!(k.for_profile(Profile::Quick), Some("short sample"));
        assert_eq!(k.for_profile(Profile::Full), None);
        let empty = GOOD.replace(
            "paper_ref = \"II-A\"",
            "paper_ref = \"II-A\"\nknown_deviation = {}",
        );
        let err = StageConfig::parse(Path::new("x.toml"), &empty).unwrap_err();
        assert_eq!(err.field.as_deref(), Some("claims[0].known_deviation"));
    }

    #[test]
    fn numeric_claim_without_tolerance_is_rejected() {
        let bad = GOOD.replace("tolerance = 0.005\n", "");
        let err = StageConfig::parse(Path::new("x.toml"), &bad).unwrap_err();
        assert_eq!(err.field.as_deref(), Some("claims[0].tolerance"));
    }
}
