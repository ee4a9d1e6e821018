//! Analytic results of the paper, as pure functions with no I/O.
//!
//! One module per paper section: the single drone against a rate-limited
//! turret (II-A), n radially moving drones on a circle (II-B), two mobile
//! drones (II-C) and the 3D safety regions with the pan-tilt Jacobian (III).
//! Normalised units throughout the 2D modules: the turret turns at 1 rad/s, so
//! turret path length equals time, and a drone's speed is the ratio `v`.

pub mod n_drones;
pub mod numeric;
pub mod one_drone;
pub mod regions_3d;
pub mod two_drones;
