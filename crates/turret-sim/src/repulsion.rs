//! Repulsion from the gun line and the blend with the goal force (paper
//! Sec. III-C).
//!
//! The direction `(g x p) x p` equals `(g.p) p - g`: the part of `-g`
//! perpendicular to the drone's bearing, i.e. sideways away from the aim
//! line. Its magnitude falls linearly from 1 on the aim line to 0 at the cone
//! edge `psi = cone`. The paper's equation uses a pi/8 cone, its text a pi/4
//! one; the cone is a parameter ([`crate::config::RepulsionConfig::cone`]).

use nalgebra::Vector3;

use crate::prefilter;

/// Gun-line repulsion `F_r` on a drone at `p` (turret at the origin) when the
/// gun points along unit `gun`.
pub fn gun_repulsion(gun: &Vector3<f64>, p: &Vector3<f64>, cone: f64) -> Vector3<f64> {
    GunRepulsion::new(cone).force(gun, p)
}

/// The repulsion of one cone, with the cosine that rules out most drones
/// without an `acos` computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GunRepulsion {
    cone: f64,
    /// Below this cosine of the angle to the gun a drone is certainly outside.
    cos_outside: f64,
}

impl GunRepulsion {
    pub fn new(cone: f64) -> Self {
        Self {
            cone,
            cos_outside: prefilter::cos_certainly_at_least(cone),
        }
    }

    /// [`gun_repulsion`] for this cone.
    pub fn force(&self, gun: &Vector3<f64>, p: &Vector3<f64>) -> Vector3<f64> {
        self.on_bearing(gun, p.try_normalize(1e-12).as_ref())
    }

    /// [`GunRepulsion::force`] from the drone's unit bearing
    /// (`p.try_normalize(1e-12)`, `None` at the turret).
    #[inline]
    pub fn on_bearing(&self, gun: &Vector3<f64>, bearing: Option<&Vector3<f64>>) -> Vector3<f64> {
        let Some(bearing) = bearing else {
            return Vector3::zeros();
        };
        let cos = gun.dot(bearing);
        if cos <= self.cos_outside {
            return Vector3::zeros();
        }
        let psi = cos.clamp(-1.0, 1.0).acos();
        if psi >= self.cone {
            return Vector3::zeros();
        }
        // On the aim line itself the sideways direction is undefined.
        match gun.cross(bearing).cross(bearing).try_normalize(1e-12) {
            Some(dir) => dir * (1.0 - psi / self.cone),
            None => Vector3::zeros(),
        }
    }
}

/// The desired net force `F_n = (1 - xi) F_g + xi F_r` with a unit goal force.
pub fn desired_net_force(
    goal_dir: &Vector3<f64>,
    repulsion: &Vector3<f64>,
    xi: f64,
) -> Vector3<f64> {
    goal_dir * (1.0 - xi) + repulsion * xi
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn pushes_sideways_away_from_the_aim_line_and_fades_at_the_cone() {
        let gun = Vector3::x();
        let cone = PI / 8.0;
        for psi in [0.05f64, 0.2, 0.35] {
            let p = Vector3::new(psi.cos(), psi.sin() * 0.6, psi.sin() * 0.8) * 30.0;
            let f = gun_repulsion(&gun, &p, cone);
            // Independent construction: minus the part of g perpendicular to the bearing.
            let b = p.normalize();
            let expected = -(gun - b * gun.dot(&b)).normalize() * (1.0 - psi / cone);
            assert!((f - expected).norm() < 1e-9, "psi {psi}");
            assert!(f.dot(&b).abs() < 1e-12 && f.dot(&gun) < 0.0);
        }
        assert_eq!(
            gun_repulsion(&gun, &Vector3::new(1.0, 1.0, 0.0), cone),
            Vector3::zeros()
        );
        assert_eq!(
            gun_repulsion(&gun, &Vector3::new(7.0, 0.0, 0.0), cone),
            Vector3::zeros()
        );
    }

    #[test]
    fn blend_endpoints() {
        let g = Vector3::x();
        let r = Vector3::y();
        assert_eq!(desired_net_force(&g, &r, 0.0), g);
        assert_eq!(desired_net_force(&g, &r, 1.0), r);
    }

    #[test]
    fn the_cone_sets_where_and_how_hard_drones_are_pushed() {
        // The weight is 1 - psi / cone inside the cone and 0 outside: at
        // psi = 0.3 rad it is 0.618 under the text's pi/4 cone and 0.236 under
        // the equation's pi/8; at 0.5 rad only the pi/4 cone pushes (0.363).
        let gun = Vector3::x();
        let at = |psi: f64| Vector3::new(psi.cos(), psi.sin(), 0.0) * 20.0;
        for (psi, cone, weight) in [
            (0.3, PI / 4.0, 1.0 - 0.3 / (PI / 4.0)),
            (0.3, PI / 8.0, 1.0 - 0.3 / (PI / 8.0)),
            (0.2, PI / 4.0, 1.0 - 0.2 / (PI / 4.0)),
            (0.2, PI / 8.0, 1.0 - 0.2 / (PI / 8.0)),
            (0.5, PI / 8.0, 0.0),
            (0.5, PI / 4.0, 1.0 - 0.5 / (PI / 4.0)),
        ] {
            let f = gun_repulsion(&gun, &at(psi), cone);
            assert!(
                (f.norm() - weight).abs() < 1e-12,
                "psi {psi} cone {cone}: {}",
                f.norm()
            );
        }
    }
}
