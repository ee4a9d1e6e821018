//! Physical units: the safety radius from a traverse rate in deg/s and a drone
//! speed in m/s.
//!
//! Sec. II normalises the turret rate to 1 rad/s, so the safety circle's radius
//! is the speed ratio `v = v_D / omega`. Undoing the normalisation, the radius
//! is the distance at which a drone flying tangentially at its top speed sweeps
//! exactly `omega` rad/s as seen from the turret: `r = v_D / omega` with
//! `omega` in rad/s (the radian is what makes arc length = radius x angle).

/// Converts an angular rate from degrees per second to radians per second.
pub fn deg_per_s_to_rad_per_s(rate_deg_s: f64) -> f64 {
    rate_deg_s.to_radians()
}

/// Radius (m) inside which a drone of top speed `drone_speed_m_s` out-turns a
/// turret that traverses at `traverse_rate_deg_s`.
pub fn safety_radius(drone_speed_m_s: f64, traverse_rate_deg_s: f64) -> f64 {
    drone_speed_m_s / deg_per_s_to_rad_per_s(traverse_rate_deg_s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Independent of the radian conversion: at the safety radius one lap of
    /// the drone around the turret takes exactly as long as one full turn of
    /// the turret (360 deg at the rate in deg/s).
    #[test]
    fn regions_3d_lap_time_matches_turret_turn_time() {
        for (rate, v) in [(115.0, 5.0), (60.0, 12.0), (300.0, 1.0)] {
            let r = safety_radius(v, rate);
            let drone_lap = 2.0 * std::f64::consts::PI * r / v;
            let turret_turn = 360.0 / rate;
            assert!((drone_lap - turret_turn).abs() < 1e-12, "{rate} {v}");
        }
    }

    #[test]
    fn regions_3d_safety_radius_scales() {
        let r = safety_radius(5.0, 115.0);
        assert!((safety_radius(10.0, 115.0) - 2.0 * r).abs() < 1e-12);
        assert!((safety_radius(5.0, 230.0) - 0.5 * r).abs() < 1e-12);
        // The CIWS example lands near, but not exactly on, 2.5 m.
        assert!((r - 2.4912).abs() < 1e-4, "{r}");
    }
}
