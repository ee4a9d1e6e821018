//! The stages of turret-repro, one module per group of the paper's claims,
//! and the registry that lists them.
//!
//! Each stage is glue: params from `pipelines/<stage>.toml` into the math
//! crates (`turret-theory`, `turret-shp`, `turret-sim`, `turret-terrain`), and their results
//! into claims, tables, figures and a recording through the framework in
//! `turret-pipeline`. The registry below and the CLI are the only places that
//! name the stages.

use turret_pipeline::prepared::{DynStage, Sharded};

pub mod attack_sim;
pub mod attack_sim_model_space;
pub mod attack_sim_sensitivity;
pub mod n_drones_radial;
pub mod one_drone;
pub mod safety_regions_3d;
pub mod sphere_shp;
pub mod terrain_masking;
pub mod two_drones;

/// All stages, in paper order (the report follows this order); a stage that
/// splits into cells is registered as [`Sharded`], which makes it shardable.
pub fn registry() -> Vec<&'static dyn DynStage> {
    vec![
        &one_drone::OneDrone,
        // Sec. II's opening and the inset of Fig. 2; after one-drone (II-A)
        // because it judges real terrain by the one-drone regions.
        &terrain_masking::TerrainMasking,
        &n_drones_radial::NDronesRadial,
        &Sharded(two_drones::TwoDrones),
        &safety_regions_3d::SafetyRegions3d,
        &Sharded(sphere_shp::SphereShp),
        &attack_sim::AttackSim,
        &Sharded(attack_sim_sensitivity::AttackSimSensitivity),
        &Sharded(attack_sim_model_space::AttackSimModelSpace),
    ]
}
