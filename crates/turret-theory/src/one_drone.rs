//! Single drone versus a rate-limited turret (paper Sec. II-A, Fig. 2).
//!
//! Normalised units: the turret turns at 1 rad/s (so the angle it sweeps
//! equals the time it takes) and the drone flies at the speed ratio `v`. The
//! turret sits at the origin with aim angle `aim` (the paper's phi); a drone
//! at bearing theta has relative bearing `alpha = wrap(theta - aim)` in
//! [-pi, pi].
//!
//! * [`regions`]: the safety circle (radius `v`) and the radial region
//!   `rho(alpha) = v (1 + |alpha|)`.
//! * [`tangent`]: the tangent escape from a start point: meet angle beta,
//!   tangent point, the implicit kill time t_d and the kill point p_d.
//! * [`involute`]: the boundary of the tangent-survivable region (an involute
//!   of the safety circle), gamma_max (tan g = g), the boundary radius at a
//!   bearing and the start radius directly behind the turret.
//! * [`area`]: areas of both survivable regions by quadrature.
//! * [`sim`]: a time-stepped kinematic engagement, the independent check of
//!   the closed forms.
//! * [`heading_search`]: direct searches over straight headings, radii and
//!   time steps that recompute the closed forms without them (the ledger's checks).

pub mod area;
pub mod geometry;
pub mod heading_search;
pub mod involute;
pub mod regions;
pub mod sim;
pub mod tangent;

pub use area::{radial_region_area, region_area, tangent_region_area};
pub use geometry::{bearing, relative_bearing};
pub use involute::{
    gamma_max, involute_boundary, involute_parameter, involute_start, survives_tangent,
    tangent_behind_radius, tangent_boundary,
};
pub use regions::{radial_behind_radius, radial_boundary, radial_kill_point, safety_radius};
pub use sim::{SimFrame, SimOutcome, simulate_tangent_escape, simulate_tangent_escape_traced};
pub use tangent::{TangentEscape, kill_time, tangent_escape, tangent_meet_angle, tangent_point};
