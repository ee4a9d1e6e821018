//! Every stage in the quick profile, run once and shared: the claim
//! snapshots ([`claims`]) read the ledger of that first run, and the
//! recordings check ([`recordings`]) compares its recordings with a second
//! run's. One binary, so each stage runs twice in all rather than three
//! times (once for the snapshots and twice for the recordings, as when they
//! were two test binaries).

mod claims;
mod first_run;
mod recordings;

/// One test function per stage in each module (`claims::one_drone`,
/// `recordings::one_drone`, ...), so that the harness runs two stages at a
/// time and `cargo test --test quick_run two_drones` runs one stage's tests.
macro_rules! per_stage {
    ($check:path) => {
        #[test]
        fn one_drone() {
            $check("one-drone");
        }
        #[test]
        fn terrain_masking() {
            $check("terrain-masking");
        }
        #[test]
        fn n_drones_radial() {
            $check("n-drones-radial");
        }
        #[test]
        fn two_drones() {
            $check("two-drones");
        }
        #[test]
        fn safety_regions_3d() {
            $check("safety-regions-3d");
        }
        #[test]
        fn sphere_shp() {
            $check("sphere-shp");
        }
        #[test]
        fn attack_sim() {
            $check("attack-sim");
        }
        #[test]
        fn attack_sim_sensitivity() {
            $check("attack-sim-sensitivity");
        }
        #[test]
        fn attack_sim_model_space() {
            $check("attack-sim-model-space");
        }
    };
}
pub(crate) use per_stage;

/// Every registered stage has its tests here.
#[test]
fn every_stage_is_tested() {
    let registered: Vec<&str> = turret_stages::registry().iter().map(|s| s.name()).collect();
    assert_eq!(
        registered,
        first_run::STAGES,
        "add the new stage to per_stage! and STAGES"
    );
}
