//! The earth model: positions, great-circle distance and bearing, a local
//! metric frame, and curvature with an effective earth radius.
//!
//! Model (stated once, used everywhere):
//! * The earth is a sphere of radius [`EARTH_RADIUS_M`] (the mean radius,
//!   6371.0 km; SPLAT!'s built-in 20 902 230.97 ft is the same length).
//!   Distances are great-circle distances on it (haversine).
//! * Atmospheric refraction bends radar rays; the standard correction
//!   replaces the radius by `k R` (k = 4/3 for a standard atmosphere, k = 1 for
//!   straight rays) and keeps rays straight. A point at distance `d` along the
//!   ground then lies `d^2 / (2 k R)` below the tangent plane at the observer
//!   ([`Earth::curvature_drop_m`]), the parabolic form of the spherical drop
//!   `kR (1/cos(d/kR) - 1)`; the two differ by less than 1 mm at 30 km.
//! * Local metres around a point are azimuthal equidistant ([`LocalFrame`]):
//!   distance and bearing from the origin are exact, so a ray from the site
//!   is a straight line through the origin of the frame.

/// Mean earth radius (m).
pub const EARTH_RADIUS_M: f64 = 6_371_000.0;

/// A geographic position in degrees (longitude east-positive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LonLat {
    pub lon_deg: f64,
    pub lat_deg: f64,
}

impl LonLat {
    pub fn new(lon_deg: f64, lat_deg: f64) -> Self {
        Self { lon_deg, lat_deg }
    }

    /// Unit vector from the earth's centre.
    fn unit(self) -> [f64; 3] {
        let (lat, lon) = (self.lat_deg.to_radians(), self.lon_deg.to_radians());
        [lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin()]
    }

    fn from_unit(u: [f64; 3]) -> Self {
        let lat = u[2].atan2(u[0].hypot(u[1]));
        Self::new(u[1].atan2(u[0]).to_degrees(), lat.to_degrees())
    }
}

/// Great-circle distance (m) on the sphere of radius [`EARTH_RADIUS_M`].
pub fn great_circle_distance_m(a: LonLat, b: LonLat) -> f64 {
    central_angle(a, b) * EARTH_RADIUS_M
}

/// Central angle (rad) between two positions (haversine, accurate at short range).
fn central_angle(a: LonLat, b: LonLat) -> f64 {
    let (p1, p2) = (a.lat_deg.to_radians(), b.lat_deg.to_radians());
    let dp = p2 - p1;
    let dl = (b.lon_deg - a.lon_deg).to_radians();
    let h = (dp / 2.0).sin().powi(2) + p1.cos() * p2.cos() * (dl / 2.0).sin().powi(2);
    2.0 * h.sqrt().min(1.0).asin()
}

/// Initial compass bearing (degrees clockwise from north, in [0, 360)) of the
/// great circle from `a` to `b`.
pub fn initial_bearing_deg(a: LonLat, b: LonLat) -> f64 {
    let (p1, p2) = (a.lat_deg.to_radians(), b.lat_deg.to_radians());
    let dl = (b.lon_deg - a.lon_deg).to_radians();
    let y = dl.sin() * p2.cos();
    let x = p1.cos() * p2.sin() - p1.sin() * p2.cos() * dl.cos();
    y.atan2(x).to_degrees().rem_euclid(360.0)
}

/// The point `distance_m` from `a` along the great circle leaving at
/// compass bearing `bearing_deg`.
pub fn destination(a: LonLat, bearing_deg: f64, distance_m: f64) -> LonLat {
    let (p1, l1) = (a.lat_deg.to_radians(), a.lon_deg.to_radians());
    let (th, dl) = (bearing_deg.to_radians(), distance_m / EARTH_RADIUS_M);
    let p2 = (p1.sin() * dl.cos() + p1.cos() * dl.sin() * th.cos()).asin();
    let l2 = l1 + (th.sin() * dl.sin() * p1.cos()).atan2(dl.cos() - p1.sin() * p2.sin());
    LonLat::new(l2.to_degrees(), p2.to_degrees())
}

/// The point a fraction `t` of the way from `a` to `b` along their great
/// circle (spherical linear interpolation).
pub fn intermediate(a: LonLat, b: LonLat, t: f64) -> LonLat {
    let w = central_angle(a, b);
    if w < 1e-15 {
        return a;
    }
    let (ua, ub) = (a.unit(), b.unit());
    let (sa, sb) = (((1.0 - t) * w).sin() / w.sin(), (t * w).sin() / w.sin());
    LonLat::from_unit([0, 1, 2].map(|i| sa * ua[i] + sb * ub[i]))
}

/// Azimuthal equidistant coordinates (east, north) in metres about an origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFrame {
    pub origin: LonLat,
}

impl LocalFrame {
    pub fn new(origin: LonLat) -> Self {
        Self { origin }
    }

    /// `[east, north]` of `p`: exact great-circle distance, initial bearing.
    pub fn to_local(&self, p: LonLat) -> [f64; 2] {
        let d = great_circle_distance_m(self.origin, p);
        let b = initial_bearing_deg(self.origin, p).to_radians();
        [d * b.sin(), d * b.cos()]
    }

    /// Inverse of [`LocalFrame::to_local`].
    pub fn to_lonlat(&self, en: [f64; 2]) -> LonLat {
        let d = en[0].hypot(en[1]);
        destination(self.origin, en[0].atan2(en[1]).to_degrees(), d)
    }
}

/// Why an earth model was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EarthError {
    #[error("effective earth radius factor k must be finite and > 0, got {0}")]
    BadK(f64),
}

/// Sphere with an effective-radius factor for refraction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Earth {
    radius_m: f64,
    k: f64,
}

impl Earth {
    /// The usual radar earth: k = 4/3.
    pub const STANDARD_K: f64 = 4.0 / 3.0;

    pub fn new(k: f64) -> Result<Self, EarthError> {
        if !(k.is_finite() && k > 0.0) {
            return Err(EarthError::BadK(k));
        }
        Ok(Self {
            radius_m: EARTH_RADIUS_M,
            k,
        })
    }

    pub fn k(&self) -> f64 {
        self.k
    }

    /// `k R` (m).
    pub fn effective_radius_m(&self) -> f64 {
        self.k * self.radius_m
    }

    /// Drop of the ground below the observer's tangent plane at distance `d`.
    pub fn curvature_drop_m(&self, d: f64) -> f64 {
        d * d / (2.0 * self.effective_radius_m())
    }

    /// Free-space radar horizon between an antenna at `h1` and a target at
    /// `h2` above a smooth earth: `sqrt(2 k R h1) + sqrt(2 k R h2)`.
    pub fn radar_horizon_m(&self, h1: f64, h2: f64) -> f64 {
        let two_kr = 2.0 * self.effective_radius_m();
        (two_kr * h1.max(0.0)).sqrt() + (two_kr * h2.max(0.0)).sqrt()
    }

    /// Elevation "slope" of a point at distance `d` and height `dz` relative
    /// to the observer: `dz / d - d / (2 k R)`, the tangent of its elevation
    /// angle to first order. Comparing slopes along one ray decides line of
    /// sight: a point is visible iff its slope is at least that of every
    /// terrain point nearer along the ray.
    pub fn slope(&self, d: f64, dz: f64) -> f64 {
        dz / d - d / (2.0 * self.effective_radius_m())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_degree_of_latitude_is_r_pi_over_180() {
        let d = great_circle_distance_m(LonLat::new(-84.0, 36.0), LonLat::new(-84.0, 37.0));
        assert!((d - EARTH_RADIUS_M * std::f64::consts::PI / 180.0).abs() < 1e-6);
        // Along a parallel the distance shrinks with cos(lat) (small arcs).
        let e = great_circle_distance_m(LonLat::new(0.0, 60.0), LonLat::new(0.001, 60.0));
        assert!((e / (EARTH_RADIUS_M * 0.001f64.to_radians() * 0.5) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn bearings_of_the_cardinal_directions() {
        let o = LonLat::new(-84.25, 36.6);
        for (p, want) in [
            (LonLat::new(-84.25, 36.7), 0.0),
            (LonLat::new(-84.0, 36.6), 90.0),
            (LonLat::new(-84.25, 36.5), 180.0),
            (LonLat::new(-84.5, 36.6), 270.0),
        ] {
            assert!((initial_bearing_deg(o, p) - want).abs() < 0.1, "{p:?}");
        }
    }

    #[test]
    fn destination_inverts_distance_and_bearing() {
        let o = LonLat::new(-84.25, 36.6);
        for (b, d) in [
            (0.0, 1000.0),
            (37.0, 15_000.0),
            (200.0, 8_000.0),
            (315.0, 40_000.0),
        ] {
            let p = destination(o, b, d);
            assert!((great_circle_distance_m(o, p) - d).abs() < 1e-6);
            assert!((initial_bearing_deg(o, p) - b).abs() < 1e-9);
        }
    }

    #[test]
    fn intermediate_points_split_the_great_circle() {
        let (a, b) = (LonLat::new(-84.4, 36.45), LonLat::new(-84.08, 36.73));
        let d = great_circle_distance_m(a, b);
        for t in [0.0, 0.25, 0.5, 0.9, 1.0] {
            let p = intermediate(a, b, t);
            assert!((great_circle_distance_m(a, p) - t * d).abs() < 1e-6);
            assert!((great_circle_distance_m(p, b) - (1.0 - t) * d).abs() < 1e-6);
        }
    }

    #[test]
    fn local_frame_round_trips_and_keeps_distance() {
        let f = LocalFrame::new(LonLat::new(-84.25, 36.6));
        let p = LonLat::new(-84.1, 36.7);
        let en = f.to_local(p);
        assert!((en[0].hypot(en[1]) - great_circle_distance_m(f.origin, p)).abs() < 1e-9);
        let q = f.to_lonlat(en);
        assert!((q.lon_deg - p.lon_deg).abs() < 1e-12 && (q.lat_deg - p.lat_deg).abs() < 1e-12);
        assert!(en[0] > 0.0 && en[1] > 0.0);
    }

    #[test]
    fn radar_horizon_of_a_9m_tower() {
        let e = Earth::new(Earth::STANDARD_K).unwrap();
        // sqrt(2 * 4/3 * 6371 km * 9 m) = 12.365 km to a ground target
        // (computed by hand), plus 13.034 km for a drone at 10 m.
        assert!((e.radar_horizon_m(9.0, 0.0) - 12_365.44).abs() < 0.01);
        let h = e.radar_horizon_m(9.0, 10.0);
        assert!((h - (12_365.44 + 13_034.31)).abs() < 0.02, "{h}");
        // At the horizon distance the drop equals the height.
        let d1 = e.radar_horizon_m(9.0, 0.0);
        assert!((e.curvature_drop_m(d1) - 9.0).abs() < 1e-9);
    }

    #[test]
    fn drop_matches_the_spherical_drop_to_a_millimetre() {
        let e = Earth::new(Earth::STANDARD_K).unwrap();
        let re = e.effective_radius_m();
        let d: f64 = 30_000.0;
        let exact = re * (1.0 / (d / re).cos() - 1.0);
        assert!((exact - e.curvature_drop_m(d)).abs() < 1e-3);
    }

    #[test]
    fn k_must_be_positive() {
        assert_eq!(Earth::new(0.0), Err(EarthError::BadK(0.0)));
        assert!(Earth::new(f64::NAN).is_err());
    }
}
