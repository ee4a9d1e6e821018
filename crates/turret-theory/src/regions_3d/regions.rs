//! Membership tests for the 3D safety regions of Fig. 6.
//!
//! The turret sits at the origin with its pan axis along +z. A point is "in" a
//! region when a drone there, flying at its top speed `v`, can make the
//! turret's aim fall behind (A, B) or can never be aimed at (C).
//!
//! Why the per-axis limit gives a cylinder (B): with the barrel tracking a
//! drone at `p`, the joint rates are `q_dot = J^-1 p_dot`. The Jacobian's
//! columns are orthogonal with lengths `rho = d sin(phi)` (pan), `d` (tilt) and
//! 1 (range), so the pan rate is the tangential speed about the z-axis over
//! `rho` and the tilt rate is the meridional speed over `r = |p|`. A drone
//! flying around the pan axis therefore demands a pan rate of `v / rho`,
//! independent of its height; it out-runs a pan rate `omega_pan` whenever
//! `rho < v / omega_pan`: an infinite cylinder about the pan axis. Tilt alone
//! gives the sphere `r < v / omega_tilt`, which lies inside the cylinder when
//! the two rates are equal. A geodesic-rate turret (A) only has to match the
//! drone's angular speed `v / r` seen from the origin: a sphere.

use nalgebra::{Rotation3, Unit, Vector3};

/// Fig. 6A: the turret's barrel direction may move at `omega` rad/s along any
/// great circle; drones closer than `radius = v / omega` out-turn it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeodesicSphere {
    pub radius: f64,
}

impl GeodesicSphere {
    /// The sphere for drone speed `v` (m/s) and geodesic rate `omega` (rad/s).
    pub fn from_rates(v: f64, omega: f64) -> Self {
        Self { radius: v / omega }
    }
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        p.norm() < self.radius
    }
}

/// Fig. 6B: a turret limited separately in pan and tilt. The union of the pan
/// cylinder `rho < v / omega_pan` and the tilt sphere `r < v / omega_tilt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PanTiltCylinder {
    /// Radius of the infinite cylinder about the pan axis (m).
    pub pan_radius: f64,
    /// Radius of the tilt-rate sphere (m).
    pub tilt_radius: f64,
}

impl PanTiltCylinder {
    pub fn from_rates(v: f64, omega_pan: f64, omega_tilt: f64) -> Self {
        Self {
            pan_radius: v / omega_pan,
            tilt_radius: v / omega_tilt,
        }
    }
    /// Distance from the pan axis.
    pub fn axial_distance(p: &Vector3<f64>) -> f64 {
        p.x.hypot(p.y)
    }
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        Self::axial_distance(p) < self.pan_radius || p.norm() < self.tilt_radius
    }
}

/// Fig. 6C: tilt limits as elevations above the horizontal plane (the paper's
/// -25 deg .. +85 deg). The barrel cannot reach the cone about +z above the
/// upper limit nor the cone about -z below the lower limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltLimitCones {
    /// Lowest reachable elevation (rad), e.g. -25 deg.
    pub min_elevation: f64,
    /// Highest reachable elevation (rad), e.g. +85 deg.
    pub max_elevation: f64,
}

impl TiltLimitCones {
    pub fn from_degrees(min_deg: f64, max_deg: f64) -> Self {
        Self {
            min_elevation: min_deg.to_radians(),
            max_elevation: max_deg.to_radians(),
        }
    }
    /// Elevation of `p` above the horizontal plane through the turret.
    pub fn elevation(p: &Vector3<f64>) -> f64 {
        p.z.atan2(p.x.hypot(p.y))
    }
    /// Half-angle of the unreachable cone about +z (90 deg - max elevation).
    pub fn upper_half_angle(&self) -> f64 {
        std::f64::consts::FRAC_PI_2 - self.max_elevation
    }
    /// Half-angle of the unreachable cone about -z (90 deg + min elevation).
    pub fn lower_half_angle(&self) -> f64 {
        std::f64::consts::FRAC_PI_2 + self.min_elevation
    }
    pub fn in_upper_cone(&self, p: &Vector3<f64>) -> bool {
        Self::elevation(p) > self.max_elevation
    }
    pub fn in_lower_cone(&self, p: &Vector3<f64>) -> bool {
        Self::elevation(p) < self.min_elevation
    }
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        self.in_upper_cone(p) || self.in_lower_cone(p)
    }
}

/// Fig. 6D: the turret base rotated by `rotation`; the pan axis, and with it
/// the singular axis and the cylinder, turn with the base.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TiltedMount {
    pub rotation: Rotation3<f64>,
}

impl TiltedMount {
    /// Base tilted by `angle` (rad) about the world axis `axis`.
    pub fn tilted(axis: &Unit<Vector3<f64>>, angle: f64) -> Self {
        Self {
            rotation: Rotation3::from_axis_angle(axis, angle),
        }
    }
    /// World direction of the pan (= singular) axis.
    pub fn pan_axis(&self) -> Unit<Vector3<f64>> {
        Unit::new_unchecked(self.rotation * Vector3::z())
    }
    /// World point expressed in the mount's own frame (pan axis = local z).
    pub fn to_mount(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.inverse() * p
    }
    pub fn to_world(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p
    }
    /// Membership in the mount's pan-tilt region, for a world point.
    pub fn cylinder_contains(&self, cyl: &PanTiltCylinder, p: &Vector3<f64>) -> bool {
        cyl.contains(&self.to_mount(p))
    }
    /// Membership in the mount's tilt-limit cones, for a world point.
    pub fn cones_contain(&self, cones: &TiltLimitCones, p: &Vector3<f64>) -> bool {
        cones.contains(&self.to_mount(p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::regions_3d::kinematics::{JointState, forward, jacobian, joint_rate_demand};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::PI;

    const V: f64 = 5.0;
    fn omega() -> f64 {
        115f64.to_radians()
    }

    fn random_point(rng: &mut ChaCha8Rng, scale: f64) -> Vector3<f64> {
        Vector3::new(
            rng.random_range(-scale..scale),
            rng.random_range(-scale..scale),
            rng.random_range(-scale..scale),
        )
    }

    /// Roughly uniform unit vectors (Fibonacci lattice) for brute-force maxima.
    fn directions(n: usize) -> Vec<Vector3<f64>> {
        let golden = PI * (3.0 - 5f64.sqrt());
        (0..n)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let r = (1.0 - z * z).sqrt();
                let a = golden * i as f64;
                Vector3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect()
    }

    /// Brute force: fly the drone from `p` in many directions for a short time
    /// and measure, by finite differences, the fastest geodesic, pan and tilt
    /// rates it forces on a perfectly tracking turret.
    fn brute_force_rates(p: &Vector3<f64>, dirs: &[Vector3<f64>]) -> (f64, f64, f64) {
        let h = 1e-6;
        let q0 = JointState::reaching(p);
        let (mut geo, mut pan, mut tilt) = (0.0f64, 0.0f64, 0.0f64);
        for u in dirs {
            let p1 = p + u * (V * h);
            let q1 = JointState::reaching(&p1);
            geo = geo.max(p.normalize().angle(&p1.normalize()) / h);
            let dpan = (q1.pan - q0.pan + PI).rem_euclid(2.0 * PI) - PI;
            pan = pan.max(dpan.abs() / h);
            tilt = tilt.max((q1.tilt - q0.tilt).abs() / h);
        }
        (geo, pan, tilt)
    }

    #[test]
    fn regions_3d_sphere_and_cylinder_match_brute_force_rates() {
        let sphere = GeodesicSphere::from_rates(V, omega());
        let cyl = PanTiltCylinder::from_rates(V, omega(), omega());
        let dirs = directions(4000);
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (mut n_cyl_only, mut checked) = (0, 0);
        for _ in 0..400 {
            let p = random_point(&mut rng, 8.0);
            let (geo, pan, tilt) = brute_force_rates(&p, &dirs);
            // stay clear of the boundaries, where sampling resolution decides
            let margin = 0.01 * omega();
            if (geo - omega()).abs() > margin && (pan.max(tilt) - omega()).abs() > margin {
                assert_eq!(sphere.contains(&p), geo > omega(), "sphere at {p:?}");
                assert_eq!(
                    cyl.contains(&p),
                    pan > omega() || tilt > omega(),
                    "cylinder at {p:?}"
                );
                checked += 1;
                n_cyl_only += (cyl.contains(&p) && !sphere.contains(&p)) as usize;
            }
        }
        assert!(checked > 300 && n_cyl_only > 5, "{checked} {n_cyl_only}");
    }

    #[test]
    fn regions_3d_cylinder_matches_jacobian_rate_demand() {
        let cyl = PanTiltCylinder::from_rates(V, omega(), 0.5 * omega());
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        for _ in 0..500 {
            let p = random_point(&mut rng, 20.0);
            let (pan, tilt) = joint_rate_demand(&p, V).unwrap();
            assert_eq!(
                cyl.contains(&p),
                pan > omega() || tilt > 0.5 * omega(),
                "{p:?}"
            );
        }
    }

    #[test]
    fn regions_3d_cylinder_is_infinite_along_pan_axis() {
        let cyl = PanTiltCylinder::from_rates(V, omega(), omega());
        let sphere = GeodesicSphere::from_rates(V, omega());
        for z in [-1e4, -50.0, 0.0, 3.0, 1e4] {
            let inside = Vector3::new(0.99 * cyl.pan_radius, 0.0, z);
            let outside = Vector3::new(0.0, 1.01 * cyl.pan_radius, z);
            assert!(cyl.contains(&inside));
            assert!(!cyl.contains(&outside));
            if z.abs() > sphere.radius {
                assert!(!sphere.contains(&inside));
            }
        }
    }

    /// Brute force for the cones: search the reachable joint range for the
    /// barrel direction closest to the point.
    #[test]
    fn regions_3d_cones_match_reachable_barrel_search() {
        let cones = TiltLimitCones::from_degrees(-25.0, 85.0);
        assert!((cones.upper_half_angle().to_degrees() - 5.0).abs() < 1e-12);
        assert!((cones.lower_half_angle().to_degrees() - 65.0).abs() < 1e-12);
        let n_el = 221; // 0.5 deg steps over the 110 deg range
        let barrels: Vec<Vector3<f64>> = (0..n_el)
            .flat_map(|i| {
                let el = cones.min_elevation
                    + (cones.max_elevation - cones.min_elevation) * i as f64 / (n_el - 1) as f64;
                (0..720).map(move |k| {
                    let pan = k as f64 * PI / 360.0;
                    forward(&JointState::new(pan, std::f64::consts::FRAC_PI_2 - el, 1.0))
                })
            })
            .collect();
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        for _ in 0..150 {
            let u = random_point(&mut rng, 1.0).normalize();
            let miss = barrels
                .iter()
                .map(|b| b.angle(&u))
                .fold(f64::INFINITY, f64::min);
            let grid_res = 0.6f64.to_radians();
            if miss > grid_res {
                assert!(cones.contains(&(u * 7.0)), "{u:?} miss {miss}");
            } else {
                // reachable up to the grid resolution: not deep inside a cone
                let el = TiltLimitCones::elevation(&u);
                assert!(el < cones.max_elevation + grid_res && el > cones.min_elevation - grid_res);
            }
        }
    }

    #[test]
    fn regions_3d_tilted_mount_moves_the_singular_axis() {
        let mount = TiltedMount::tilted(&Vector3::x_axis(), 30f64.to_radians());
        let axis = mount.pan_axis();
        assert!((axis.angle(&Vector3::z()) - 30f64.to_radians()).abs() < 1e-12);
        // The mounted robot reaches R * forward(q); its singular configurations
        // (tilt 0 or pi) now point along the rotated axis, not world z.
        for pan in [0.0, 1.0, 2.5] {
            let p = mount.to_world(&forward(&JointState::new(pan, 0.0, 4.0)));
            assert!((p - axis.into_inner() * 4.0).norm() < 1e-12);
            let world_jac = mount.rotation.matrix() * jacobian(&JointState::new(pan, 0.0, 4.0));
            assert!(world_jac.determinant().abs() < 1e-12);
        }
        // A point near the world z-axis high up is safe for an upright turret,
        // but not for the tilted one; one on the tilted axis is safe for it.
        let cyl = PanTiltCylinder::from_rates(V, omega(), omega());
        let high = Vector3::new(0.5, 0.0, 30.0);
        assert!(cyl.contains(&high));
        assert!(!mount.cylinder_contains(&cyl, &high));
        let on_axis = axis.into_inner() * 30.0 + Vector3::new(0.5, 0.0, 0.0);
        assert!(mount.cylinder_contains(&cyl, &on_axis));
        let mut rng = ChaCha8Rng::seed_from_u64(14);
        for _ in 0..200 {
            let p = random_point(&mut rng, 10.0);
            assert_eq!(
                mount.cylinder_contains(&cyl, &mount.to_world(&p)),
                cyl.contains(&p)
            );
        }
    }
}
