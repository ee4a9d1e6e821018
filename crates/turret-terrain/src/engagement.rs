//! The paper's one-drone result (Sec. II-A) on real terrain: along each
//! azimuth, does a drone first detected there still reach the turret?
//!
//! A turret turning at `omega` against a drone flying at `v` has the safety
//! radius `r = v / omega`. In the paper's normalised units (turret at 1 rad/s)
//! the drone speed *is* `r` in metres, so the regions of
//! [`turret_theory::one_drone`] scale to metres by calling them with `r`:
//! a drone starting at relative bearing `alpha` from the aim reaches the
//! safety circle by flying straight in iff it starts within
//! `r (1 + |alpha|)` (radial region), and by the tangent escape iff within the
//! involute boundary (tangent region), which is the larger of the two.
//!
//! A drone that hides behind terrain is first seen for good at the
//! first-detection range `D` of its azimuth ([`crate::ranges`]). It still
//! reaches the turret iff `D` is inside the region at its `alpha`. Two honest
//! companions of that yes/no:
//! * the **critical safety radius** `D / B(alpha)` (`B` = the region's radius
//!   at `r = 1`): the `v / omega` at which the drone would just reach, i.e. how
//!   much faster the drone (or slower the turret) must be for masking along
//!   this azimuth to matter;
//! * **resolvability**: along a ray the first target is the first grid-line
//!   crossing, one cell out (74-119 m on the Jacksboro 3" grid, depending on
//!   the azimuth), so a region smaller than that is below the DEM's
//!   resolution, whatever the yes/no says.

use crate::geodesy::Earth;
use crate::ranges::{DetectionRanges, flat_first_detection_m};
use turret_numeric::angle::wrap_angle_atan2 as wrap_angle;
use turret_theory::one_drone::{radial_boundary, tangent_boundary};

/// Turret traverse rate and drone speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurretDrone {
    pub turret_rate_deg_s: f64,
    pub drone_speed_m_s: f64,
}

impl TurretDrone {
    /// The CIWS-like example of Sec. III (stage `safety-regions-3d`).
    pub const CIWS: Self = Self {
        turret_rate_deg_s: 115.0,
        drone_speed_m_s: 5.0,
    };

    pub fn omega_rad_s(&self) -> f64 {
        self.turret_rate_deg_s.to_radians()
    }

    /// `v / omega` (m): the paper's `v` in metres.
    pub fn safety_radius_m(&self) -> f64 {
        self.drone_speed_m_s / self.omega_rad_s()
    }
}

/// One azimuth's verdict for one drone height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AzimuthEngagement {
    pub azimuth_deg: f64,
    pub height_m: f64,
    /// Relative bearing of the azimuth from the turret's aim, in (-pi, pi].
    pub alpha_rad: f64,
    pub first_detection_m: f64,
    /// The same on a smooth earth (radar horizon, capped by the DEM).
    pub flat_first_detection_m: f64,
    /// How much nearer terrain lets the drone come unseen.
    pub masking_gain_m: f64,
    pub radial_limit_m: f64,
    pub tangent_limit_m: f64,
    pub reaches_radial: bool,
    pub reaches_tangent: bool,
    pub flat_reaches_tangent: bool,
    /// `v / omega` at which a drone popping up at `first_detection_m` would
    /// just reach the turret by the better (tangent) escape.
    pub critical_safety_radius_m: f64,
    /// The drone speed that means, at this turret rate.
    pub critical_drone_speed_m_s: f64,
    /// Whether the tangent region is at least the DEM's nearest terrain
    /// sample, i.e. whether the DEM can say anything about masking inside it.
    pub resolvable: bool,
}

/// Combines the detection ranges along each azimuth with the one-drone
/// regions, for a turret aimed at compass `aim_deg`.
pub fn engage(
    ranges: &[DetectionRanges],
    aim_deg: f64,
    turret: &TurretDrone,
    earth: &Earth,
    antenna_height_m: f64,
) -> Vec<AzimuthEngagement> {
    let r = turret.safety_radius_m();
    ranges
        .iter()
        .map(|dr| {
            let alpha = wrap_angle((dr.azimuth_deg - aim_deg).to_radians());
            let radial = radial_boundary(r, alpha);
            let tangent = tangent_boundary(r, alpha);
            let flat = flat_first_detection_m(earth, antenna_height_m, dr.height_m, dr.end_m);
            let critical = dr.first_detection_m / tangent_boundary(1.0, alpha);
            AzimuthEngagement {
                azimuth_deg: dr.azimuth_deg,
                height_m: dr.height_m,
                alpha_rad: alpha,
                first_detection_m: dr.first_detection_m,
                flat_first_detection_m: flat,
                masking_gain_m: flat - dr.first_detection_m,
                radial_limit_m: radial,
                tangent_limit_m: tangent,
                reaches_radial: dr.first_detection_m <= radial,
                reaches_tangent: dr.first_detection_m <= tangent,
                flat_reaches_tangent: flat <= tangent,
                critical_safety_radius_m: critical,
                critical_drone_speed_m_s: critical * turret.omega_rad_s(),
                resolvable: tangent >= dr.nearest_sample_m,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn ranges(az: f64, d: f64) -> DetectionRanges {
        DetectionRanges {
            azimuth_deg: az,
            height_m: 10.0,
            first_detection_m: d,
            farthest_visible_m: d,
            visible_to_edge: false,
            end_m: 15_000.0,
            nearest_sample_m: 40.0,
        }
    }

    #[test]
    fn ciws_safety_radius_is_about_2_5_m() {
        // 5 / (115 pi / 180) = 2.491 m, computed by hand.
        assert!((TurretDrone::CIWS.safety_radius_m() - 2.4911).abs() < 1e-4);
    }

    #[test]
    fn regions_scale_with_the_safety_radius() {
        let e = Earth::new(Earth::STANDARD_K).unwrap();
        let r = TurretDrone::CIWS.safety_radius_m();
        // Directly behind the aim: radial r (1 + pi); tangent larger.
        let out = engage(
            &[ranges(180.0, 5.0), ranges(0.0, 5.0)],
            0.0,
            &TurretDrone::CIWS,
            &e,
            9.0,
        );
        assert!((out[0].alpha_rad.abs() - PI).abs() < 1e-12);
        assert!((out[0].radial_limit_m - r * (1.0 + PI)).abs() < 1e-12);
        assert!(out[0].tangent_limit_m > out[0].radial_limit_m);
        // 5 m from the turret, behind it: inside both regions; on the aim
        // line (alpha = 0, both limits r = 2.49 m) it is not.
        assert!(out[0].reaches_radial && out[0].reaches_tangent);
        assert!(!out[1].reaches_radial && !out[1].reaches_tangent);
        // The critical radius makes the detection range the boundary.
        let c = out[1].critical_safety_radius_m;
        assert!((tangent_boundary(c, 0.0) - 5.0).abs() < 1e-9);
    }

    #[test]
    fn flat_ground_and_resolution_flags() {
        let e = Earth::new(Earth::STANDARD_K).unwrap();
        let out = engage(&[ranges(90.0, 600.0)], 0.0, &TurretDrone::CIWS, &e, 9.0);
        let a = out[0];
        // On flat ground a 10 m drone is seen from 25.4 km, capped at the 15 km ray.
        assert_eq!(a.flat_first_detection_m, 15_000.0);
        assert_eq!(a.masking_gain_m, 14_400.0);
        assert!(!a.flat_reaches_tangent && !a.reaches_tangent);
        // A ~10 m region is below a 40 m first sample: not resolvable.
        assert!(!a.resolvable);
        // 600 m at alpha = pi/2 needs v / omega = 600 / B(pi/2).
        assert!(
            (a.critical_drone_speed_m_s - a.critical_safety_radius_m * 115f64.to_radians()).abs()
                < 1e-9
        );
        let fast = TurretDrone {
            turret_rate_deg_s: 115.0,
            drone_speed_m_s: a.critical_drone_speed_m_s * 1.01,
        };
        assert!(engage(&[ranges(90.0, 600.0)], 0.0, &fast, &e, 9.0)[0].reaches_tangent);
    }
}
