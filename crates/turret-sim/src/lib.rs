//! 3D dynamic engagement simulation (paper Sec. III-B to III-D). No I/O.
//!
//! The paper ran its drone attacks in a Unity game; this is a small,
//! deterministic replacement with every parameter in [`SimConfig`]:
//!
//! * [`drone`]: quadrotor point mass (bounded thrust, tilt and tilt rate, yaw
//!   rate, gravity, linear + quadratic drag that sets the top speed) and the
//!   controller that turns a desired net-force direction into thrust and
//!   attitude, plus drone-drone separation.
//! * [`turret`]: pan/tilt gun with rate limits, optional tilt limits, the kill
//!   test on the aim line, and target selection rules.
//! * [`repulsion`]: the gun-line repulsion `F_r` and its blend with the goal
//!   force by the weight `xi`.
//! * [`strategy`]: direct attack and the indirect (safety-cylinder spiral) attack.
//! * [`formation`]: plane, half-cylinder and cylinder start formations.
//! * [`engagement`]: the fixed-step loop, outcomes, events and frames.
//! * [`search`]: the max-start-distance search and the parallel sweep.
//! * [`distance_grid`]: outcomes on a grid of start distances, their flips,
//!   and the jumps of a max-distance curve (the paper's discontinuities).
//! * [`exposure`]: how long each drone is inside the repulsion cone before it
//!   is shot (what repulsion has time to do).

pub mod config;
pub mod distance_grid;
pub mod drone;
pub mod engagement;
pub mod exposure;
pub mod formation;
pub mod repulsion;
pub mod search;
pub mod strategy;
pub mod turret;

pub use config::SimConfig;
pub use engagement::{Engagement, EngagementResult, Outcome, Setup, simulate};
pub use formation::Formation;
pub use search::{Case, SearchResult, grid, max_start_distance, sweep};
pub use strategy::Strategy;
