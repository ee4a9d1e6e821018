//! Two mobile drones versus the turret: strategy families and r_max(alpha1)
//! (paper Sec. II-C, Fig. 5).
//!
//! Drone 1 starts at radius r and bearing alpha1 from the turret's initial aim
//! (the x axis); drone 2 at the same radius. `r_max(alpha1)` is the largest r
//! from which one of them still reaches the safety circle. Submodules:
//! - [`escape`]: the single-drone survivability test for the survivor;
//! - [`engagement`]: straight legs, sweep kills, the turret's reply;
//! - [`strategies`]: radial, tangent, hybrid and transition families;
//! - [`optimiser`]: the general optimiser (independent check);
//! - [`replay`]: a time-stepped replay of an engagement (independent check);
//! - [`search`]: argmin wrappers (root, 1-D and Nelder-Mead).
//! - [`comparison`]: across families: peaks over alpha1, drone 2's start,
//!   drone 2 further out, the ranking at one alpha1.
//!
//! Angles: bearings and headings are measured CCW from the turret's initial
//! aim. Units: the turret turns at 1 rad/s, the drones fly at v (length per
//! rad of turret travel); r_max scales with v, and tables report r_max / v.

pub mod comparison;
pub mod engagement;
pub mod escape;
pub mod optimiser;
pub mod replay;
pub mod search;
pub mod strategies;
