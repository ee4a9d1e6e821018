//! n radially moving drones on a circle against a rate-limited turret (paper
//! Sec. II-B, Figs. 3 and 4).
//!
//! The drones fly straight at the turret, so each one stays at a fixed bearing;
//! the turret turns at 1 rad/s and kills a drone the moment its aim passes over
//! that bearing. Time is irrelevant apart from the order of kills, so the only
//! question is how far the turret must turn. All angles are measured from the
//! turret's initial aim, counter-clockwise (CCW) positive; a turret *path* is a
//! sequence of unwrapped aim angles starting at 0.
//!
//! * [`exact`]: the optimal turret. The killed set is always an arc containing
//!   the start, so the optimum turns at most once and is a minimum over the
//!   `n + 1` gaps of a closed form: O(n log n) with the sort, O(n) after it.
//! * [`greedy`]: the nearest-surviving-drone turret with an explicit tie rule.
//! * [`path`]: turret paths, their lengths, and a sweep simulator that finds
//!   when each drone is first passed over (the independent check of both
//!   turrets).
//! * [`spacings`]: the paper's greedy-exploit spacing (eq. 8) and doubling
//!   spacing `alpha_opt` (eq. 10) with their published path-length formulas.
//! * [`lp`]: the drones' best spacing, found as a linear programme (clarabel)
//!   over the finite family of turn-at-most-once turret plans.
//! * [`ellipse`]: the 95% confidence ellipse of a 2D sample (chi-square, with
//!   the covariance's rank as degrees of freedom).
//! * [`coverage`]: the share of a sample inside its ellipse, and the ellipse
//!   of the mean (the other reading of Fig. 3's caption).
//! * [`exploit_steps`]: the greedy turret's decisions on eq. (8)'s spacing,
//!   step by step (the ties behind "never turns clockwise").

pub mod coverage;
pub mod ellipse;
pub mod exact;
pub mod exploit_steps;
pub mod greedy;
pub mod lp;
pub mod path;
pub mod spacings;

pub use ellipse::{
    ConfidenceEllipse, chi_square_1dof_quantile, chi_square_2dof_quantile, chi_square_quantile,
    covariance_rank,
};
pub use exact::{OptimalPlan, optimal_length, optimal_plan, optimal_plan_sorted, sorted_offsets};
pub use greedy::{TieRule, greedy_path};
pub use lp::{LpSpacing, best_spacing_lp};
pub use path::{Kill, Turn, TurretPath, sweep_kills};
pub use spacings::{
    alpha_opt, doubling_length_formula, doubling_spacing, greedy_exploit_greedy_length_formula,
    greedy_exploit_optimal_length_derived, greedy_exploit_optimal_length_formula,
    greedy_exploit_spacing,
};
