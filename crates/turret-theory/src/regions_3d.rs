//! 3D safety regions and the pan-tilt (spherical robot) Jacobian (paper Sec. III, Fig. 6).
//!
//! The 2D safety circle of Sec. II has three 3D counterparts, depending on how
//! the turret's speed is limited:
//!
//! * [`regions::GeodesicSphere`] (Fig. 6A): a turret whose barrel direction may
//!   move along any great circle at `omega` rad/s is beaten only by drones
//!   closer than `v / omega`: a sphere.
//! * [`regions::PanTiltCylinder`] (Fig. 6B): a turret limited separately in pan
//!   and tilt must match the drone's *azimuth* rate, which is `v / rho` for a
//!   drone at distance `rho` from the pan axis, so the region is an infinite
//!   cylinder about that axis (plus the tilt sphere, which lies inside it when
//!   both rates are equal).
//! * [`regions::TiltLimitCones`] (Fig. 6C): mechanical tilt limits leave two
//!   cones about the pan axis that the barrel can never reach.
//! * [`regions::TiltedMount`] (Fig. 6D): mounting the turret at an angle turns
//!   the singular (pan) axis, and everything attached to it, with the base.
//!
//! [`kinematics`] holds the spherical-robot forward kinematics, its analytic
//! Jacobian, the determinant and the numerical search for the singular set;
//! [`evasion`] is an independent time-stepped check that a drone inside the
//! cylinder evades a per-axis rate-limited turret indefinitely; [`mesh`] builds
//! the triangle meshes and wireframes the figures show; [`units`] turns the
//! physical rates (deg/s, m/s) into the safety radius.
//! [`fig6_search`] finds the sphere's and cylinder's radii and the cones'
//! half-angles by search (finite differences, forward kinematics), not formula.

pub mod evasion;
pub mod fig6_search;
pub mod kinematics;
pub mod mesh;
pub mod regions;
pub mod units;

pub use kinematics::{JointState, forward, jacobian, jacobian_det, smallest_singular_value};
pub use regions::{GeodesicSphere, PanTiltCylinder, TiltLimitCones, TiltedMount};
pub use units::{deg_per_s_to_rad_per_s, safety_radius};
