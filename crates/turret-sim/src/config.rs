//! Every parameter of the simulation in one plain struct ([`SimConfig`]).
//!
//! The pipeline stage maps its TOML params onto this; the simulator itself
//! never does I/O. Defaults are the values argued for in `paper/attack-sim.md`.
//!
//! This module depends on no other module of the crate: the choice enums
//! ([`KillRule`], [`TargetRule`]) are plain data and live here, and `turret`
//! re-exports them. Keeping the configuration at the bottom of the module
//! graph is what keeps `config`, `turret` and `drone` free of import cycles.

use std::f64::consts::PI;

/// Gravitational acceleration, m/s^2.
pub const GRAVITY: f64 = 9.81;

/// When a drone counts as hit by the gun.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KillRule {
    /// The angle between the aim line and the drone's direction is below
    /// `tolerance` (rad). The paper's instant-kill model.
    Angular { tolerance: f64 },
    /// The drone is in front of the gun and within `radius` (m) of the aim line.
    MissDistance { radius: f64 },
}

/// How the turret picks its next target among live drones.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetRule {
    /// Least time to slew onto it, both axes moving at once (our default: the
    /// paper says only "nearest neighbour"; its Sec. III-A metric is geodesic).
    PanTiltTime,
    /// Least angle between the aim and the drone's direction.
    Geodesic,
    /// Closest drone to the turret.
    Range,
    /// Highest elevation seen from the turret first (the paper's "targets in
    /// high latitudes", Sec. III-D): elevations within `HIGH_LATITUDE_TIE`
    /// of the highest tie, and a tie goes to the least pan-tilt time.
    HighLatitude,
}

/// Elevations (rad) this close to the highest are a tie under
/// [`TargetRule::HighLatitude`] (drones of one formation row start at one
/// elevation up to rounding).
pub const HIGH_LATITUDE_TIE: f64 = 1e-9;

/// Quadrotor point-mass parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct DroneConfig {
    /// Mass, kg (only scales forces; the motion depends on ratios).
    pub mass: f64,
    /// Maximum thrust over weight.
    pub thrust_to_weight: f64,
    /// Maximum angle of the thrust axis from vertical, rad.
    pub max_tilt: f64,
    /// Maximum angular rate of the thrust axis, rad/s.
    pub max_tilt_rate: f64,
    /// Maximum yaw rate, rad/s.
    pub max_yaw_rate: f64,
    /// Level-flight top speed, m/s; the drag coefficients are derived from it.
    pub top_speed: f64,
    /// Share of the drag at top speed that is linear in speed (rest quadratic).
    pub drag_linear_share: f64,
    /// Drones closer than this push each other apart, m.
    pub separation_radius: f64,
    /// Weight of the drone-drone repulsion relative to the unit goal force.
    pub separation_weight: f64,
}

/// Pan-tilt turret parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct TurretConfig {
    /// Maximum pan rate (rate of traverse), rad/s.
    pub pan_rate: f64,
    /// Maximum tilt rate, rad/s.
    pub tilt_rate: f64,
    /// Optional elevation limits (min, max), rad; `None` means [-pi/2, pi/2]
    /// (the paper's analysis assumes no joint limits). A maximum above pi/2
    /// lets the barrel swing over the top, up to pi (the rear horizon).
    pub tilt_limits: Option<(f64, f64)>,
    /// Optional slew acceleration limits (pan, tilt), rad/s^2; `None` is the
    /// paper's rate-of-traverse model, in which each axis reaches its rate at
    /// once.
    pub slew_acceleration: Option<(f64, f64)>,
    /// Initial pan angle, rad (0 = +x, facing the plane formation).
    pub initial_pan: f64,
    /// Initial elevation, rad.
    pub initial_tilt: f64,
    pub kill_rule: KillRule,
    pub target_rule: TargetRule,
    /// Re-pick the target every step instead of only after a kill.
    pub retarget_every_step: bool,
}

/// Gun-line repulsion (paper eq. for F_r).
#[derive(Debug, Clone, PartialEq)]
pub struct RepulsionConfig {
    /// Half-angle of the repulsion cone, rad. The equation uses pi/8, the
    /// text says pi/4; the equation is the default.
    pub cone: f64,
    /// Drones always use full available force along the combined direction
    /// (true) or scale it by the combined vector's length (false).
    pub full_effort: bool,
}

/// Indirect (safety-cylinder) attack parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct IndirectConfig {
    /// Horizontal offset of the spiral goal behind the gun, m (paper k1).
    pub k1: f64,
    /// Depth of the spiral goal below the drone, m (paper k2).
    pub k2: f64,
    /// Level flight ends when the horizontal distance to the pan axis is below
    /// this fraction of the safety-cylinder radius v/omega.
    pub entry_fraction: f64,
    /// Below this height the drone stops spiralling and dives at the turret, m.
    pub dive_height: f64,
    /// Use the unit horizontal gun direction for the goal offset instead of
    /// the literal (g_x, g_y) components (which shrink as the gun tilts up).
    pub horizontal_unit_offset: bool,
}

/// How formations are laid out.
#[derive(Debug, Clone, PartialEq)]
pub struct FormationConfig {
    /// Number of drones.
    pub n: usize,
    /// Number of staggered rows.
    pub rows: usize,
    /// Top row height over start distance d (the plane spans 0..~pi/4 tilt).
    pub height_ratio: f64,
    /// Half-width of the plane formation in pan, rad (pi/4 in the paper).
    pub plane_half_angle: f64,
    /// Uniform random offset per drone and axis, m (0 = exact lattice).
    pub jitter: f64,
    /// Seed of the jitter.
    pub seed: u64,
}

/// Time stepping and win conditions of one engagement.
#[derive(Debug, Clone, PartialEq)]
pub struct EngagementConfig {
    /// Fixed time step, s.
    pub dt: f64,
    /// A drone this close to the turret destroys it, m.
    pub hit_radius: f64,
    /// Horizon = horizon_min + horizon_transits * d / top_speed, s.
    pub horizon_min: f64,
    pub horizon_transits: f64,
}

/// The max-start-distance search.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchConfig {
    pub d_start: f64,
    pub step_start: f64,
    /// Stop when the step has shrunk below this, m.
    pub step_min: f64,
    pub d_min: f64,
    pub d_max: f64,
    pub max_trials: usize,
}

/// All simulation parameters.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SimConfig {
    pub drone: DroneConfig,
    pub turret: TurretConfig,
    pub repulsion: RepulsionConfig,
    pub indirect: IndirectConfig,
    pub formation: FormationConfig,
    pub engagement: EngagementConfig,
    pub search: SearchConfig,
}

impl SimConfig {
    /// Radius of the pan-tilt safety cylinder, v / omega_pan (paper Sec. III).
    pub fn safety_radius(&self) -> f64 {
        self.drone.top_speed / self.turret.pan_rate
    }
}

impl Default for DroneConfig {
    fn default() -> Self {
        Self {
            mass: 1.5,
            thrust_to_weight: 3.0,
            // tan(65 deg) g = 21 m/s^2 of level acceleration: enough to hold a
            // circle of radius k1 = 4 m at the turret's pan rate (omega^2 k1 = 16 m/s^2).
            max_tilt: 65f64.to_radians(),
            max_tilt_rate: 360f64.to_radians(),
            max_yaw_rate: 180f64.to_radians(),
            // v / omega = 12 / 2.007 = 5.98 m > k1 = 4 m: see paper/attack-sim.md.
            top_speed: 12.0,
            drag_linear_share: 0.2,
            separation_radius: 2.0,
            separation_weight: 1.0,
        }
    }
}

impl Default for TurretConfig {
    fn default() -> Self {
        Self {
            pan_rate: 115f64.to_radians(),
            tilt_rate: 115f64.to_radians(),
            tilt_limits: None,
            slew_acceleration: None,
            initial_pan: 0.0,
            initial_tilt: 0.0,
            kill_rule: KillRule::Angular {
                tolerance: 1f64.to_radians(),
            },
            target_rule: TargetRule::PanTiltTime,
            retarget_every_step: false,
        }
    }
}

impl Default for RepulsionConfig {
    fn default() -> Self {
        Self {
            cone: PI / 8.0,
            full_effort: true,
        }
    }
}

impl Default for IndirectConfig {
    fn default() -> Self {
        Self {
            k1: 4.0,
            k2: 5.0,
            entry_fraction: 1.0,
            dive_height: 5.0,
            horizontal_unit_offset: false,
        }
    }
}

impl Default for FormationConfig {
    fn default() -> Self {
        Self {
            n: 24,
            rows: 4,
            height_ratio: 1.0,
            plane_half_angle: PI / 4.0,
            jitter: 0.0,
            seed: 1,
        }
    }
}

impl Default for EngagementConfig {
    fn default() -> Self {
        Self {
            dt: 0.01,
            hit_radius: 1.0,
            horizon_min: 30.0,
            horizon_transits: 3.0,
        }
    }
}

impl Default for SearchConfig {
    fn default() -> Self {
        Self {
            d_start: 30.0,
            step_start: 16.0,
            step_min: 0.5,
            d_min: 5.0,
            d_max: 1000.0,
            max_trials: 40,
        }
    }
}
