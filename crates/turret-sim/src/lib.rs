//! 3D dynamic engagement simulation (paper Sec. III-B to III-D). No I/O.
//!
//! The paper ran its drone attacks in a Unity game; this is a small,
//! deterministic replacement with every parameter in [`SimConfig`]:
//!
//! * [`drone`]: quadrotor point mass (bounded thrust, tilt and tilt rate, yaw
//!   rate, gravity, linear + quadratic drag that sets the top speed) and the
//!   controller that turns a desired net-force direction into thrust and
//!   attitude.
//! * [`separation`]: drone-drone repulsion and the close-pair search behind it.
//! * [`turret`]: pan/tilt gun with rate (and optional acceleration) limits,
//!   optional tilt limits, the kill test on the aim line, and target selection.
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
//! * [`config`], [`angles`], [`prefilter`]: the parameters, angle helpers, and
//!   the conservative shortcuts that keep the loop fast and its results exact.
//!
//! # The simulator's choices
//!
//! The paper leaves most of its simulator unstated. Each such choice is an
//! option of [`SimConfig`]; the defaults are the values argued for in
//! `paper/attack-sim.md` (and are what the regression fingerprint in
//! `tests/fingerprint.rs` pins).
//!
//! | choice | option | default | note |
//! |---|---|---|---|
//! | thrust policy | `repulsion.full_effort` | `true`: full thrust along the blended direction | `false` is the paper's force balance (Sec. III-B): the blend `(1 - xi) F_g + xi F_r` sets the commanded net force, so a shrinking blend slows the drone (drag balances `F_n` at a lower speed) |
//! | top speed | `drone.top_speed` | 12 m/s | the paper quotes 5 m/s for its safety-region figure (Sec. III); 12 m/s keeps the safety radius `v / omega` above `k1` |
//! | thrust-to-weight | `drone.thrust_to_weight` | 3 | a racing quadrotor; must hold the height at full tilt |
//! | max tilt | `drone.max_tilt` | 65 deg | enough level acceleration to circle at `k1` at the pan rate |
//! | tilt rate, yaw rate | `drone.max_tilt_rate`, `drone.max_yaw_rate` | 360, 180 deg/s | the model's inertia; yaw only orients the pose |
//! | drag shape | `drone.drag_linear_share` | 0.2 | share of the top-speed drag that is linear |
//! | drone-drone repulsion | `drone.separation_radius`, `drone.separation_weight` | 2 m, 1 | the paper mentions it without defining it |
//! | rate of traverse | `turret.pan_rate`, `turret.tilt_rate` | 115 deg/s | the paper's CIWS value (Sec. III) |
//! | slew acceleration limit | `turret.slew_acceleration` | `None` (rate limits only, as in the paper) | `Some((pan, tilt))` in rad/s^2 |
//! | tilt limits | `turret.tilt_limits` | `None`: elevation in [-90, 90] deg | the paper's CIWS example is -25..85 deg; its analysis assumes none |
//! | barrel over the top | `turret.tilt_limits` with a maximum above 90 deg | no | e.g. `Some((-pi/2, pi))`: the barrel may swing past the zenith, so a drone behind and above can be reached by tilting instead of panning round |
//! | kill rule and tolerance | `turret.kill_rule` | angular, 1 deg | the paper's instant kill on the aim line; miss distance is the alternative |
//! | target rule | `turret.target_rule` | pan-tilt time | the paper's nearest-neighbour rule; geodesic angle and range are alternatives |
//! | re-targeting | `turret.retarget_every_step` | `false`: keep a target until it is shot | |
//! | repulsion cone | `repulsion.cone` | pi/8 | the paper's equation; its text says pi/4 |
//! | spiral goal | `indirect.k1`, `indirect.k2` | 4 m, 5 m | the paper's values (Sec. III-D) |
//! | spiral entry | `indirect.entry_fraction` | 1 (at the safety radius) | |
//! | dive height | `indirect.dive_height` | 5 m (= `k2`) | below it the spiral goal is under the turret, so the drone dives |
//! | goal offset | `indirect.horizontal_unit_offset` | `false`: the literal `(g_x, g_y)` | |
//! | drone count and rows | `formation.n`, `formation.rows` | 24 drones, 4 rows | the paper gives neither (12 / 24 / 48 are natural levels) |
//! | row heights | `formation.height_ratio` | 1: rows spread over heights 0..d | the plane then spans the paper's tilt 0 to about pi/4 |
//! | plane width | `formation.plane_half_angle` | pi/4 | the paper's pan -pi/4..pi/4 |
//! | start jitter | `formation.jitter`, `formation.seed` | 0 m (exact lattice) | |
//! | time step, hit radius, horizon | `engagement.*` | 0.01 s, 1 m, 30 s + 3 d / v | |
//! | max-distance search | `search.*` | from 30 m, step 16 m down to 0.5 m | the paper's procedure (Sec. III-C) |

pub mod angles;
pub mod config;
pub mod distance_grid;
pub mod drone;
pub mod engagement;
pub mod exposure;
pub mod formation;
pub mod prefilter;
pub mod repulsion;
pub mod search;
pub mod separation;
pub mod spread;
pub mod strategy;
pub mod turret;

pub use config::SimConfig;
pub use engagement::{Engagement, EngagementResult, Outcome, Setup, simulate};
pub use formation::Formation;
pub use search::{Case, SearchResult, grid, max_start_distance, sweep};
pub use strategy::Strategy;
