//! Test support for stages: the stage's own TOML, loaded and run on the
//! quick profile, without going through the CLI; and a checker for params
//! validation.

use std::path::PathBuf;

use indicatif::{MultiProgress, ProgressDrawTarget};

use crate::compute::ComputeContext;
use crate::config::{Profile, StageConfig};
use crate::outputs::Outputs;
use crate::prepared::{DynStage, params_table};
use crate::stage::{Claims, Stage};
use crate::validate::Validate;

/// The checkout the tests run in: `TURRET_ROOT` if set, else found from the
/// test's crate folder, which cargo gives at run time (a target dir shared
/// by two checkouts may hold this crate compiled in the other one, with the
/// other path baked in).
pub fn repo_root() -> PathBuf {
    std::env::var_os("TURRET_ROOT")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            std::env::var_os("CARGO_MANIFEST_DIR")
                .map(PathBuf::from)
                .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")))
                .join("../..")
        })
}

/// The repo's `pipelines/<name>.toml` (see [`repo_root`]).
pub fn pipeline_file(name: &str) -> PathBuf {
    repo_root().join(format!("pipelines/{name}.toml"))
}

/// The stage's own `pipelines/<stage>.toml` (see [`pipeline_file`]).
pub fn stage_file<S: Stage>() -> PathBuf {
    pipeline_file(S::NAME)
}

/// The quick-profile params of the shipped TOML (not yet validated).
pub fn quick_params<S: Stage>() -> S::Params {
    params_for::<S>(Profile::Quick)
}

/// The params of the shipped TOML under `profile` (not yet validated), with
/// the base stage's params for a stage built on one ([`Stage::BASE_STAGE`]).
pub fn params_for<S: Stage>(profile: Profile) -> S::Params {
    let cfg = StageConfig::load(&stage_file::<S>()).expect("stage TOML loads");
    let table = params_table(&cfg, profile, S::BASE_STAGE).expect("base stage TOML loads");
    toml::Value::Table(table)
        .try_into()
        .expect("params deserialise")
}

/// A quiet compute context for the shipped TOML's seed and the quick profile.
pub fn quick_context<S: Stage>() -> ComputeContext {
    let cfg = StageConfig::load(&stage_file::<S>()).expect("stage TOML loads");
    let multi = MultiProgress::with_draw_target(ProgressDrawTarget::hidden());
    ComputeContext::new(S::NAME, Profile::Quick, cfg.seed, multi)
}

/// What a quick run left behind: its claims, its files, and the dir holding them.
pub struct QuickRun {
    pub stage: &'static str,
    pub claims: Claims,
    pub files: Vec<String>,
    pub dir: tempfile::TempDir,
}

impl QuickRun {
    /// Every file of `expected`, and the stage's recording, was written and listed.
    pub fn assert_wrote(&self, expected: &[&str]) {
        let rrd = format!("{}.rrd", self.stage);
        for f in expected.iter().copied().chain([rrd.as_str()]) {
            assert!(
                self.files.iter().any(|x| x == f),
                "{f} missing from {:?}",
                self.files
            );
            assert!(self.dir.path().join(f).exists(), "{f} not written");
        }
    }
}

/// Runs the stage (compute, claims, outputs) on the quick profile of its
/// shipped TOML into a temp dir.
pub fn run_quick<S: Stage>() -> QuickRun {
    let cfg = StageConfig::load(&stage_file::<S>()).expect("stage TOML loads");
    let seed = cfg.seed;
    let prepared = S::default()
        .prepare(cfg, Profile::Quick)
        .expect("params validate");
    let dir = tempfile::tempdir().expect("temp dir");
    let ctx = quick_context::<S>();
    let mut out = Outputs::new(
        S::NAME,
        S::TITLE,
        Profile::Quick,
        seed,
        dir.path().to_path_buf(),
    );
    let claims = prepared.run(&ctx, &mut out).expect("stage runs");
    let files = out.finish().expect("stage finishes");
    QuickRun {
        stage: S::NAME,
        claims,
        files,
        dir,
    }
}

/// A test case: the field a mutation breaks, and the mutation.
pub type BrokenRule<P> = (&'static str, fn(&mut P));

/// Test helper for stages: each case breaks one rule of the valid `base`,
/// and validation must reject it naming exactly that field.
pub fn assert_rejects_each<P: Validate + Clone>(base: &P, cases: &[BrokenRule<P>]) {
    for (field, spoil) in cases {
        let mut p = base.clone();
        spoil(&mut p);
        let err = p.validate().expect_err(field);
        assert_eq!(err.field, *field, "{}", err.rule);
    }
}
