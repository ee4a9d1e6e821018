//! Loading `pipelines/<stage>.toml`: seed, params, profiles and claims.
//!
//! The file's `[params]` table is the full parameter set; `[profiles.quick]`
//! and `[profiles.full]` override keys of it. Typed deserialisation happens in
//! [`crate::stage`], where the stage's params type is known; here we only
//! parse, merge and check the claim declarations.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::claims::{
    ClaimSpec, Class, Deviation, Explanation, Kind, Published, PublishedSource, ReadingFrom,
};
use crate::error::InputError;
pub use crate::profile::Profile;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStageFile {
    seed: u64,
    params: toml::Table,
    #[serde(default)]
    profiles: RawProfiles,
    #[serde(default)]
    claims: Vec<RawClaim>,
}

/// A `[[claims]]` entry as written; [`StageConfig::parse`] turns it into a
/// [`ClaimSpec`], naming the field of any bad value.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawClaim {
    id: String,
    statement: String,
    published: Published,
    #[serde(default)]
    unit: String,
    #[serde(default)]
    tolerance: Option<f64>,
    paper_ref: String,
    kind: Option<String>,
    published_source: Option<String>,
    class: Option<String>,
    cause: Option<String>,
    #[serde(default)]
    evidence: Vec<String>,
    quick_unresolved: Option<RawExplanation>,
    #[serde(default)]
    readings_from: Vec<RawReadingFrom>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawReadingFrom {
    claim: String,
    reading: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawExplanation {
    cause: String,
    #[serde(default)]
    evidence: Vec<String>,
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
        let claims = raw
            .claims
            .into_iter()
            .enumerate()
            .map(|(i, c)| claim_spec(path, i, c))
            .collect::<Result<Vec<_>, _>>()?;
        let cfg = StageConfig {
            path: path.to_path_buf(),
            seed: raw.seed,
            params: raw.params,
            quick: raw.profiles.quick,
            full: raw.profiles.full,
            study: raw.profiles.study,
            claims,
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
        }
        Ok(())
    }
}

/// Checks one raw claim's kind, published source, class, cause and evidence.
fn claim_spec(path: &Path, i: usize, c: RawClaim) -> Result<ClaimSpec, InputError> {
    let err =
        |f: &str, rule: String| InputError::in_file(path, Some(format!("claims[{i}].{f}")), rule);
    let kind = match c.kind.as_deref() {
        None => {
            return Err(err(
                "kind",
                format!("missing (one of {})", Kind::expected()),
            ));
        }
        Some(k) => Kind::parse(k).ok_or_else(|| {
            err(
                "kind",
                format!("unknown kind `{k}` (expected {})", Kind::expected()),
            )
        })?,
    };
    let published_source = match c.published_source.as_deref() {
        None => PublishedSource::Paper,
        Some(p) => PublishedSource::parse(p).ok_or_else(|| {
            err(
                "published_source",
                format!(
                    "unknown source `{p}` (expected {})",
                    PublishedSource::expected()
                ),
            )
        })?,
    };
    let explanation = |field: &str, cause: String, evidence: Vec<String>, need_evidence: bool| {
        if cause.trim().is_empty() {
            return Err(err(field, "must give a cause".into()));
        }
        crate::cause::parse(&cause).map_err(|e| err(field, e))?;
        let ev_field = field.replace("cause", "evidence");
        if need_evidence && evidence.is_empty() {
            return Err(err(
                &ev_field,
                "must name the evidence (`TABLE:COLUMN` or `readings:STAGE/CLAIM`)".into(),
            ));
        }
        for e in &evidence {
            crate::cause::parse_evidence(e).map_err(|m| err(&ev_field, m))?;
        }
        Ok(Explanation { cause, evidence })
    };
    let deviation = match (c.class, c.cause) {
        (None, None) if c.evidence.is_empty() => None,
        (None, _) => {
            return Err(err("class", "a cause or evidence needs a class".into()));
        }
        (Some(_), None) => return Err(err("cause", "a class needs a cause".into())),
        (Some(class), Some(cause)) => {
            let declarable: Vec<Class> = Class::ALL
                .iter()
                .copied()
                .filter(|c| c.declarable())
                .collect();
            let expected = declarable
                .iter()
                .map(|c| format!("`{}`", c.as_str()))
                .collect::<Vec<_>>()
                .join(", ");
            let class = Class::parse(&class).ok_or_else(|| {
                err(
                    "class",
                    format!("unknown class `{class}` (expected {expected})"),
                )
            })?;
            if !class.declarable() {
                return Err(err(
                    "class",
                    format!(
                        "`not-run` is set by the run when a tool is missing, not declared (expected {expected})"
                    ),
                ));
            }
            let why = explanation("cause", cause, c.evidence, class != Class::Unexplained)?;
            Some(Deviation { class, why })
        }
    };
    let quick_unresolved = c
        .quick_unresolved
        .map(|q| explanation("quick_unresolved.cause", q.cause, q.evidence, false))
        .transpose()?;
    let own = c.id.clone();
    let readings_from = c
        .readings_from
        .into_iter()
        .map(|r| {
            let (stage, id) = r.claim.split_once('/').unwrap_or(("", ""));
            if stage.is_empty() || id.is_empty() || id.contains('/') {
                return Err(err(
                    "readings_from.claim",
                    format!("`{}` must be `stage/id`", r.claim),
                ));
            }
            if id == own {
                return Err(err(
                    "readings_from.claim",
                    "a claim is not a reading of itself".into(),
                ));
            }
            if r.reading.trim().is_empty() {
                return Err(err("readings_from.reading", "must name the reading".into()));
            }
            Ok(ReadingFrom {
                claim: r.claim,
                reading: r.reading,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(ClaimSpec {
        readings_from,
        id: c.id,
        statement: c.statement,
        published: c.published,
        unit: c.unit,
        tolerance: c.tolerance,
        paper_ref: c.paper_ref,
        kind,
        published_source,
        deviation,
        quick_unresolved,
    })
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
kind = "paper-value"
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

    fn with(extra: &str) -> Result<StageConfig, InputError> {
        let text = GOOD.replace(
            "kind = \"paper-value\"",
            &format!("kind = \"paper-value\"\n{extra}"),
        );
        StageConfig::parse(Path::new("x.toml"), &text)
    }

    fn field_of(extra: &str) -> String {
        let e = with(extra).unwrap_err();
        assert!(e.to_string().contains("x.toml"), "{e}");
        e.field.unwrap_or_default()
    }

    #[test]
    fn a_deviation_parses_with_class_cause_and_evidence() {
        let cfg = with(
            "class = \"model-dependent\"\ncause = \"the thrust policy decides ({{value}})\"\n\
             evidence = [\"sweep:xi\", \"readings:x/y\"]\npublished_source = \"derived\"\n\
             quick_unresolved = { cause = \"seven sizes\" }",
        )
        .unwrap();
        let c = &cfg.claims[0];
        assert_eq!(c.kind, Kind::PaperValue);
        assert_eq!(c.published_source, PublishedSource::Derived);
        let d = c.deviation.as_ref().unwrap();
        assert_eq!((d.class, d.why.evidence.len()), (Class::ModelDependent, 2));
        assert_eq!(c.quick_unresolved.as_ref().unwrap().cause, "seven sizes");
        // An unexplained row need not name evidence.
        assert!(with("class = \"unexplained\"\ncause = \"not shown\"").is_ok());
    }

    #[test]
    fn unknown_or_missing_kinds_and_classes_name_the_field() {
        assert_eq!(
            field_of("class = \"bogus\"\ncause = \"x\"\nevidence = [\"t:c\"]"),
            "claims[0].class"
        );
        assert_eq!(
            field_of("class = \"not-run\"\ncause = \"x\"\nevidence = [\"t:c\"]"),
            "claims[0].class"
        );
        assert_eq!(
            field_of("published_source = \"folklore\""),
            "claims[0].published_source"
        );
        assert_eq!(field_of("class = \"paper-differs\""), "claims[0].cause");
        assert_eq!(field_of("cause = \"why\""), "claims[0].class");
        assert_eq!(
            field_of("class = \"paper-differs\"\ncause = \"x\""),
            "claims[0].evidence"
        );
        assert_eq!(
            field_of("class = \"paper-differs\"\ncause = \" \"\nevidence = [\"t:c\"]"),
            "claims[0].cause"
        );
        assert_eq!(
            field_of("class = \"paper-differs\"\ncause = \"{{cell t}}\"\nevidence = [\"t:c\"]"),
            "claims[0].cause"
        );
        assert_eq!(
            field_of("class = \"paper-differs\"\ncause = \"x\"\nevidence = [\"no-colon\"]"),
            "claims[0].evidence"
        );
        assert_eq!(
            field_of("quick_unresolved = { cause = \"{{value\" }"),
            "claims[0].quick_unresolved.cause"
        );
        let bad_kind = GOOD.replace("kind = \"paper-value\"", "kind = \"paper-ish\"");
        let e = StageConfig::parse(Path::new("x.toml"), &bad_kind).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("claims[0].kind"));
        assert!(e.rule.contains("unknown kind `paper-ish`"), "{e}");
        let no_kind = GOOD.replace("kind = \"paper-value\"\n", "");
        let e = StageConfig::parse(Path::new("x.toml"), &no_kind).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("claims[0].kind"));
        // The old free-text field is gone.
        let old = GOOD.replace(
            "paper_ref = \"II-A\"",
            "paper_ref = \"II-A\"\nknown_deviation = \"x\"",
        );
        let e = StageConfig::parse(Path::new("x.toml"), &old).unwrap_err();
        assert!(e.to_string().contains("known_deviation"), "{e}");
    }

    #[test]
    fn numeric_claim_without_tolerance_is_rejected() {
        let bad = GOOD.replace("tolerance = 0.005\n", "");
        let err = StageConfig::parse(Path::new("x.toml"), &bad).unwrap_err();
        assert_eq!(err.field.as_deref(), Some("claims[0].tolerance"));
    }

    #[test]
    fn readings_from_parse_and_bad_ones_name_the_field() {
        let claim = |extra: &str| {
            format!(
                "seed = 1\n[params]\n[[claims]]\nid = \"a\"\nstatement = \"s\"\npublished = \"p\"\npaper_ref = \"r\"\nkind = \"paper-finding\"\n{extra}"
            )
        };
        let ok = StageConfig::parse(
            Path::new("x.toml"),
            &claim("readings_from = [{ claim = \"other/b\", reading = \"path\" }]"),
        )
        .unwrap();
        assert_eq!(
            ok.claims[0].readings_from,
            [ReadingFrom {
                claim: "other/b".into(),
                reading: "path".into()
            }]
        );
        for (extra, field) in [
            (
                "readings_from = [{ claim = \"b\", reading = \"r\" }]",
                "readings_from.claim",
            ),
            (
                "readings_from = [{ claim = \"x/a\", reading = \"r\" }]",
                "readings_from.claim",
            ),
            (
                "readings_from = [{ claim = \"x/b\", reading = \" \" }]",
                "readings_from.reading",
            ),
        ] {
            let e = StageConfig::parse(Path::new("x.toml"), &claim(extra)).unwrap_err();
            assert!(e.to_string().contains(field), "{extra}: {e}");
        }
        let unknown = claim("readings_from = [{ claim = \"x/b\", reading = \"r\", why = 1 }]");
        assert!(StageConfig::parse(Path::new("x.toml"), &unknown).is_err());
    }
}
