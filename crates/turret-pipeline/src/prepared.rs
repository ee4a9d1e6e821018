//! A stage prepared for a run ([`PreparedStage`]): its TOML read under a
//! profile (with its base stage's params for a member of a family), typed,
//! validated, its input files loaded and everything hashed, before any stage
//! runs; and [`DynStage`], the object-safe view the registry lists, with
//! [`Sharded`] for a stage that splits into cells.

use std::sync::Arc;

use sha2::{Digest, Sha256};

use crate::cells::{Cells, Sharding};
use crate::compute::ComputeContext;
use crate::config::{Profile, StageConfig, merge};
use crate::error::InputError;
use crate::outputs::Outputs;
use crate::stage::{Claims, Stage};
use crate::validate::Validate;
use serde::de::DeserializeOwned;

/// Runs compute -> claims -> outputs for one stage (what [`PreparedStage`] holds).
type Runner = Box<dyn Fn(&ComputeContext, &mut Outputs) -> anyhow::Result<Claims> + Send + Sync>;

/// A stage with its params parsed, validated and hashed, ready to run.
pub struct PreparedStage {
    pub name: &'static str,
    pub title: &'static str,
    pub profile: Profile,
    pub config: StageConfig,
    /// The typed params as JSON (what the manifest records and the hash covers).
    pub params_json: serde_json::Value,
    pub params_hash: String,
    /// The stage's cells, if it can be split into shards.
    pub sharding: Option<Sharding>,
    runner: Runner,
}

impl PreparedStage {
    /// Computes, reads off the claims, writes the outputs; returns the claims.
    pub fn run(&self, ctx: &ComputeContext, out: &mut Outputs) -> anyhow::Result<Claims> {
        (self.runner)(ctx, out)
    }
}

/// Object-safe view of a [`Stage`], for the registry.
pub trait DynStage: Send + Sync {
    fn name(&self) -> &'static str;
    fn title(&self) -> &'static str;
    /// Whether the stage splits into cells (it is registered as [`Sharded`]).
    fn shardable(&self) -> bool;
    fn prepare(&self, config: StageConfig, profile: Profile) -> Result<PreparedStage, InputError>;
}

impl<S: Stage> DynStage for S {
    fn name(&self) -> &'static str {
        S::NAME
    }
    fn title(&self) -> &'static str {
        S::TITLE
    }
    fn shardable(&self) -> bool {
        false
    }
    fn prepare(&self, config: StageConfig, profile: Profile) -> Result<PreparedStage, InputError> {
        prepare::<S>(config, profile, |_| None)
    }
}

/// A stage split into cells ([`Cells`]), as the registry lists it: it runs
/// as itself, and can also be run shard by shard and merged.
pub struct Sharded<S>(pub S);

impl<S: Cells> DynStage for Sharded<S> {
    fn name(&self) -> &'static str {
        S::NAME
    }
    fn title(&self) -> &'static str {
        S::TITLE
    }
    fn shardable(&self) -> bool {
        true
    }
    fn prepare(&self, config: StageConfig, profile: Profile) -> Result<PreparedStage, InputError> {
        prepare::<S>(config, profile, |p| Some(Sharding::of::<S>(p)))
    }
}

/// `S` prepared from `config` under `profile`, with its cells if `cells` has any.
fn prepare<S: Stage>(
    config: StageConfig,
    profile: Profile,
    cells: impl FnOnce(Arc<S::Params>) -> Option<Sharding>,
) -> Result<PreparedStage, InputError> {
    let mut params: S::Params = typed_params(&config, profile, S::BASE_STAGE)?;
    S::load_inputs(&mut params, &config.root()).map_err(|inv| {
        InputError::in_file(
            &config.path,
            Some(format!("params.{}", inv.field)),
            format!("{} (profile {})", inv.rule, profile.as_str()),
        )
    })?;
    let params_json = serde_json::to_value(&params).map_err(|e| {
        InputError::in_file(&config.path, None, format!("params do not serialise: {e}"))
    })?;
    let params_hash = hash_inputs(S::NAME, profile, &config, &params_json);
    let params = Arc::new(params);
    let sharding = cells(params.clone());
    let runner: Runner = Box::new(move |ctx, out| {
        let stage = S::default();
        let results = stage.compute(&params, ctx)?;
        let claims = S::claims(&params, &results);
        stage.outputs(&params, &results, out)?;
        Ok(claims)
    });
    Ok(PreparedStage {
        name: S::NAME,
        title: S::TITLE,
        profile,
        config,
        params_json,
        params_hash,
        sharding,
        runner,
    })
}

/// The stage's `[params]` under `profile` with, for a stage built on
/// `base_stage` ([`Stage::BASE_STAGE`]), that stage's params (same profile)
/// under `base` and the stage's own `[params.base]` merged over them.
pub fn params_table(
    config: &StageConfig,
    profile: Profile,
    base_stage: Option<&str>,
) -> Result<toml::Table, InputError> {
    let mut params = config.params_for(profile);
    let Some(base_stage) = base_stage else {
        return Ok(params);
    };
    let path = config
        .root()
        .join("pipelines")
        .join(format!("{base_stage}.toml"));
    let mut base = StageConfig::load(&path)?.params_for(profile);
    match params.remove("base") {
        None => {}
        Some(toml::Value::Table(own)) => merge(&mut base, &own),
        Some(_) => {
            return Err(InputError::in_file(
                &config.path,
                Some("params.base".to_string()),
                format!("must be a table of {base_stage} params to change"),
            ));
        }
    }
    params.insert("base".to_string(), toml::Value::Table(base));
    Ok(params)
}

/// Deserialises the merged params into the stage's type and validates them.
fn typed_params<P: DeserializeOwned + Validate>(
    config: &StageConfig,
    profile: Profile,
    base_stage: Option<&str>,
) -> Result<P, InputError> {
    if !config.declares(profile) {
        return Err(InputError::in_file(
            &config.path,
            Some("profiles".to_string()),
            format!(
                "declares no [profiles.{0}] (the {0} profile runs only stages that declare it; use --only)",
                profile.as_str()
            ),
        ));
    }
    let merged = toml::Value::Table(params_table(config, profile, base_stage)?);
    // A broken base param may come from the base stage's own file.
    let rule = |field: &str, rule: String| match base_stage {
        Some(b) if field.starts_with("params.base") => format!(
            "{rule} (profile {}; params.base is pipelines/{b}.toml's params with this file's [params.base] merged over them)",
            profile.as_str()
        ),
        _ => format!("{rule} (profile {})", profile.as_str()),
    };
    let params: P = serde_path_to_error::deserialize(merged).map_err(|e| {
        let path = e.path().to_string();
        let field = if path == "." {
            "params".to_string()
        } else {
            format!("params.{path}")
        };
        let rule = rule(&field, e.inner().to_string());
        InputError::in_file(&config.path, Some(field), rule)
    })?;
    params.validate().map_err(|inv| {
        let field = format!("params.{}", inv.field);
        let rule = rule(&field, inv.rule);
        InputError::in_file(&config.path, Some(field), rule)
    })?;
    Ok(params)
}

/// Everything that determines a stage's outputs, apart from the code itself.
fn hash_inputs(
    name: &str,
    profile: Profile,
    config: &StageConfig,
    params: &serde_json::Value,
) -> String {
    let claims = serde_json::to_string(&config.claims).unwrap_or_default();
    let mut h = Sha256::new();
    for part in [
        name,
        profile.as_str(),
        &config.seed.to_string(),
        &params.to_string(),
        &claims,
    ] {
        h.update(part.as_bytes());
        h.update([0u8]);
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prelude::*;
    use std::path::Path;

    /// A stage that reads the file its params name, recording its length.
    #[derive(Debug, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct P {
        file: String,
        #[serde(skip_deserializing)]
        bytes: usize,
    }
    impl Validate for P {
        fn validate(&self) -> Result<(), Invalid> {
            Ok(())
        }
    }
    #[derive(Default)]
    struct Reads;
    impl Stage for Reads {
        type Params = P;
        type Results = ();
        const NAME: &'static str = "reads";
        const TITLE: &'static str = "reads a file";
        fn load_inputs(p: &mut P, root: &Path) -> Result<(), Invalid> {
            let text = std::fs::read(root.join(&p.file))
                .map_err(|e| Invalid::new("file", format!("{}: {e}", p.file)))?;
            p.bytes = text.len();
            Ok(())
        }
        fn compute(&self, _: &P, _: &ComputeContext) -> anyhow::Result<()> {
            Ok(())
        }
        fn claims(_: &P, _: &()) -> Claims {
            Claims::new()
        }
        fn outputs(&self, _: &P, _: &(), _: &mut Outputs) -> anyhow::Result<()> {
            Ok(())
        }
    }

    fn prepare(root: &Path) -> Result<PreparedStage, InputError> {
        let stage_file = root.join("pipelines").join("reads.toml");
        let cfg =
            StageConfig::parse(&stage_file, "seed = 1\n[params]\nfile = \"data.txt\"\n").unwrap();
        assert_eq!(cfg.root(), root);
        Reads.prepare(cfg, Profile::Quick)
    }

    #[test]
    fn load_inputs_reads_relative_to_the_root_before_anything_runs() {
        let dir = tempfile::tempdir().unwrap();
        let e = prepare(dir.path())
            .err()
            .expect("missing file is bad input");
        assert_eq!(e.field.as_deref(), Some("params.file"));
        assert!(e.file.unwrap().ends_with("pipelines/reads.toml"));
        assert!(e.rule.contains("data.txt"), "{}", e.rule);

        std::fs::write(dir.path().join("data.txt"), "abc").unwrap();
        let a = prepare(dir.path()).unwrap();
        assert_eq!(a.params_json["bytes"], 3);
        // What the file held is part of the hash: new content, new hash.
        std::fs::write(dir.path().join("data.txt"), "abcd").unwrap();
        let b = prepare(dir.path()).unwrap();
        assert_ne!(a.params_hash, b.params_hash);
    }

    /// A member of a family: its `base` is the base stage's params.
    #[derive(Debug, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct MemberParams {
        c: i64,
        base: BaseParams,
    }
    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct BaseParams {
        a: i64,
        b: i64,
    }
    impl Validate for MemberParams {
        fn validate(&self) -> Result<(), Invalid> {
            Ok(())
        }
    }
    #[derive(Default)]
    struct Member;
    impl Stage for Member {
        type Params = MemberParams;
        type Results = ();
        const NAME: &'static str = "member";
        const TITLE: &'static str = "a member of the fam family";
        const BASE_STAGE: Option<&'static str> = Some("fam");
        fn compute(&self, _: &MemberParams, _: &ComputeContext) -> anyhow::Result<()> {
            Ok(())
        }
        fn claims(_: &MemberParams, _: &()) -> Claims {
            Claims::new()
        }
        fn outputs(&self, _: &MemberParams, _: &(), _: &mut Outputs) -> anyhow::Result<()> {
            Ok(())
        }
    }

    fn member(root: &Path, text: &str, profile: Profile) -> Result<PreparedStage, InputError> {
        let cfg = StageConfig::parse(&root.join("pipelines").join("member.toml"), text).unwrap();
        Member.prepare(cfg, profile)
    }

    #[test]
    fn a_member_reads_its_base_stage_under_the_same_profile_with_its_changes() {
        let dir = tempfile::tempdir().unwrap();
        let pipelines = dir.path().join("pipelines");
        std::fs::create_dir(&pipelines).unwrap();
        let own =
            "seed = 1\n[params]\nc = 1\n[params.base]\na = 10\n[profiles.quick.base]\nb = 30\n";
        // No base stage file: bad input naming it.
        let e = member(dir.path(), own, Profile::Full)
            .err()
            .expect("no fam.toml");
        assert!(e.file.unwrap().ends_with("pipelines/fam.toml"));

        let fam = pipelines.join("fam.toml");
        std::fs::write(
            &fam,
            "seed = 1\n[params]\na = 1\nb = 2\n[profiles.quick]\nb = 3\n",
        )
        .unwrap();
        let base = |p: &PreparedStage| -> BaseParams {
            serde_json::from_value(p.params_json["base"].clone()).unwrap()
        };
        let full = member(dir.path(), own, Profile::Full).unwrap();
        assert_eq!(base(&full), BaseParams { a: 10, b: 2 });
        // Quick: the base's quick profile, then the member's own quick changes.
        let quick = member(dir.path(), own, Profile::Quick).unwrap();
        assert_eq!(base(&quick), BaseParams { a: 10, b: 30 });
        let plain = member(dir.path(), "seed = 1\n[params]\nc = 1\n", Profile::Quick).unwrap();
        assert_eq!(base(&plain), BaseParams { a: 1, b: 3 });
        // The base stage's TOML is part of the member's hash.
        std::fs::write(&fam, "seed = 1\n[params]\na = 1\nb = 4\n").unwrap();
        let moved = member(dir.path(), own, Profile::Full).unwrap();
        assert_ne!(moved.params_hash, full.params_hash);
        // A base that is no table, and a change of no base param, are bad input.
        let e = member(
            dir.path(),
            "seed = 1\n[params]\nc = 1\nbase = 3\n",
            Profile::Full,
        )
        .err()
        .expect("base = 3");
        assert_eq!(e.field.as_deref(), Some("params.base"));
        let e = member(
            dir.path(),
            "seed = 1\n[params]\nc = 1\nbase = { z = 1 }\n",
            Profile::Full,
        )
        .err()
        .expect("unknown base param");
        assert!(e.field.unwrap().starts_with("params.base"), "{}", e.rule);
    }
}
