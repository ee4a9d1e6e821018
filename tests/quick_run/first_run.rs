//! The first quick run of each stage, made once per test process by
//! whichever test needs it first, in its own results dir under the target
//! dir's test scratch space (cleared at the start of the run, kept after it
//! for a look).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use turret_pipeline::claims::ClaimResult;
use turret_pipeline::config::Profile;
use turret_pipeline::paths::Paths;
use turret_pipeline::reproduce::{self, Options};
use turret_pipeline::runner::Outcome;

/// The stages, in the registry's order.
pub const STAGES: [&str; 9] = [
    "one-drone",
    "terrain-masking",
    "n-drones-radial",
    "two-drones",
    "safety-regions-3d",
    "sphere-shp",
    "attack-sim",
    "attack-sim-sensitivity",
    "attack-sim-model-space",
];

/// A stage's quick run: its results dir and its claims.
pub struct StageRun {
    pub out: PathBuf,
    pub claims: Vec<ClaimResult>,
}

/// The first quick run of `stage`, made on first use.
pub fn of(stage: &str) -> &'static StageRun {
    static RUNS: [OnceLock<StageRun>; STAGES.len()] = [const { OnceLock::new() }; STAGES.len()];
    let i = STAGES
        .iter()
        .position(|s| *s == stage)
        .unwrap_or_else(|| panic!("{stage} is not in STAGES"));
    RUNS[i].get_or_init(|| {
        if stage == "terrain-masking" {
            splat_available();
        }
        let out = scratch(stage, "first");
        let claims = run_quick(stage, &out);
        StageRun { out, claims }
    })
}

/// An empty results dir `<target tmp>/quick_run/<stage>/<name>`.
pub fn scratch(stage: &str, name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("quick_run")
        .join(stage)
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `stage` alone in the quick profile into `out`; its claims.
pub fn run_quick(stage: &str, out: &Path) -> Vec<ClaimResult> {
    let paths = Paths {
        root: Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf(),
        out: out.to_path_buf(),
    };
    let opts = Options {
        profile: Profile::Quick,
        only: vec![stage.to_string()],
        force: true,
    };
    let outcomes = reproduce::reproduce(&paths, &turret_stages::registry(), &opts)
        .unwrap_or_else(|e| panic!("stage {stage}: {e}"));
    let [(_, Outcome::Ran { claims, .. })] = outcomes.as_slice() else {
        panic!("{stage} did not run")
    };
    claims.clone()
}

/// Whether SPLAT! is on PATH, installing it (Debian's `splat`, as root, as
/// CI does) when it is not. Asked once, before terrain-masking's first run.
pub fn splat_available() -> bool {
    static FOUND: OnceLock<bool> = OnceLock::new();
    *FOUND.get_or_init(|| {
        let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tools/splat-install.sh");
        turret_terrain::splat::ensure_installed(&script).expect("tools/splat-install.sh")
    })
}
