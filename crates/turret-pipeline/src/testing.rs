//! Test support for stage modules: the stage's own TOML, loaded and run on
//! the quick profile, without going through the CLI.

use std::collections::BTreeMap;
use std::path::PathBuf;

use indicatif::{MultiProgress, ProgressDrawTarget};

use crate::claims::Reproduced;
use crate::config::{Profile, StageConfig};
use crate::context::StageContext;
use crate::stage::{DynStage, Stage};
use crate::validate::Validate;

/// The repo's `pipelines/<stage>.toml`.
pub fn stage_file<S: Stage>() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../pipelines/{}.toml", S::NAME))
}

/// The quick-profile params of the shipped TOML (not yet validated).
pub fn quick_params<S: Stage>() -> S::Params {
    let cfg = StageConfig::load(&stage_file::<S>()).expect("stage TOML loads");
    toml::Value::Table(cfg.params_for(Profile::Quick))
        .try_into()
        .expect("quick params deserialise")
}

/// What a quick run left behind: its reports, its files, and the dir holding them.
pub struct QuickRun {
    pub reports: BTreeMap<String, Reproduced>,
    pub files: Vec<String>,
    pub dir: tempfile::TempDir,
}

/// Runs the stage on the quick profile of its shipped TOML into a temp dir.
pub fn run_quick<S: Stage>() -> QuickRun {
    let cfg = StageConfig::load(&stage_file::<S>()).expect("stage TOML loads");
    let seed = cfg.seed;
    let prepared = S::default()
        .prepare(cfg, Profile::Quick)
        .expect("params validate");
    let dir = tempfile::tempdir().expect("temp dir");
    let multi = MultiProgress::with_draw_target(ProgressDrawTarget::hidden());
    let mut ctx = StageContext::new(
        S::NAME,
        S::TITLE,
        Profile::Quick,
        seed,
        dir.path().to_path_buf(),
        multi,
    );
    prepared.run(&mut ctx).expect("stage runs");
    let (reports, files) = ctx.finish().expect("stage finishes");
    QuickRun {
        reports,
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
