//! Start formations (paper Sec. III-C): `n` drones in staggered rows at start
//! distance `d` in front of (or around) the turret.
//!
//! * Plane: a vertical rectangle at `x = d`, `|y| <= d tan(plane_half_angle)`
//!   (pan -pi/4..pi/4), heights `0..height_ratio d` (tilt 0 to about pi/4).
//! * Half-cylinder: radius `d`, pan -pi/2..pi/2, the same heights.
//! * Cylinder: radius `d`, all pans, the same heights.
//!
//! Rows are evenly spread in height (cell centres); within a row drones are
//! evenly spread across the lateral extent, odd rows shifted by half a spacing.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::config::FormationConfig;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Formation {
    Plane,
    HalfCylinder,
    Cylinder,
}

impl Formation {
    pub const ALL: [Formation; 3] = [
        Formation::Plane,
        Formation::HalfCylinder,
        Formation::Cylinder,
    ];

    pub fn name(&self) -> &'static str {
        match self {
            Formation::Plane => "plane",
            Formation::HalfCylinder => "half-cylinder",
            Formation::Cylinder => "cylinder",
        }
    }
}

/// Start positions of the formation at distance `d`.
pub fn start_positions(formation: Formation, d: f64, cfg: &FormationConfig) -> Vec<Vector3<f64>> {
    let rows = cfg.rows.clamp(1, cfg.n.max(1));
    let mut positions = Vec::with_capacity(cfg.n);
    for row in 0..rows {
        // Spread n over the rows, the first rows taking the remainder.
        let count = cfg.n / rows + usize::from(row < cfg.n % rows);
        let z = cfg.height_ratio * d * (row as f64 + 0.5) / rows as f64;
        let stagger = if row % 2 == 0 { 0.25 } else { 0.75 };
        for j in 0..count {
            let u = (j as f64 + stagger) / count as f64;
            positions.push(lattice_point(formation, d, u, z, cfg));
        }
    }
    jitter(&mut positions, cfg);
    positions
}

/// The point at lateral fraction `u` in [0, 1) and height `z`.
fn lattice_point(
    formation: Formation,
    d: f64,
    u: f64,
    z: f64,
    cfg: &FormationConfig,
) -> Vector3<f64> {
    match formation {
        Formation::Plane => {
            let half_width = d * cfg.plane_half_angle.tan();
            Vector3::new(d, -half_width + 2.0 * half_width * u, z)
        }
        Formation::HalfCylinder => on_circle(d, -FRAC_PI_2 + PI * u, z),
        Formation::Cylinder => on_circle(d, TAU * u, z),
    }
}

fn on_circle(radius: f64, pan: f64, z: f64) -> Vector3<f64> {
    Vector3::new(radius * pan.cos(), radius * pan.sin(), z)
}

/// Seeded uniform offsets; the same seed gives the same offsets at every `d`.
fn jitter(positions: &mut [Vector3<f64>], cfg: &FormationConfig) {
    if cfg.jitter <= 0.0 {
        return;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    for p in positions {
        for k in 0..3 {
            p[k] += rng.random_range(-cfg.jitter..cfg.jitter);
        }
        p.z = p.z.max(0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::turret::pan_tilt_of;

    #[test]
    fn formations_have_n_drones_within_their_extents() {
        let cfg = FormationConfig {
            n: 23,
            rows: 4,
            ..FormationConfig::default()
        };
        let d = 40.0;
        for f in Formation::ALL {
            let p = start_positions(f, d, &cfg);
            assert_eq!(p.len(), 23);
            for q in &p {
                let (pan, _) = pan_tilt_of(q);
                assert!(q.z > 0.0 && q.z < d);
                match f {
                    Formation::Plane => {
                        assert!((q.x - d).abs() < 1e-9 && pan.abs() <= std::f64::consts::FRAC_PI_4)
                    }
                    Formation::HalfCylinder => {
                        assert!((q.x.hypot(q.y) - d).abs() < 1e-9 && pan.abs() <= FRAC_PI_2)
                    }
                    Formation::Cylinder => assert!((q.x.hypot(q.y) - d).abs() < 1e-9),
                }
            }
            // Distinct points (staggered lattice, no overlaps).
            for i in 0..p.len() {
                for j in 0..i {
                    assert!((p[i] - p[j]).norm() > 1.0);
                }
            }
        }
    }

    #[test]
    fn jitter_is_seeded() {
        let cfg = FormationConfig {
            jitter: 0.5,
            ..FormationConfig::default()
        };
        let a = start_positions(Formation::Plane, 30.0, &cfg);
        assert_eq!(a, start_positions(Formation::Plane, 30.0, &cfg));
        assert_ne!(
            a,
            start_positions(
                Formation::Plane,
                30.0,
                &FormationConfig {
                    seed: 2,
                    ..cfg.clone()
                }
            )
        );
    }

    #[test]
    fn drone_count_rows_and_row_heights_are_as_configured() {
        // Rows sit at the cell centres height_ratio d (r + 1/2) / rows, and the
        // n drones are spread over them with at most one more in the first ones.
        let d = 40.0;
        for (n, rows, ratio) in [(12, 3, 1.0), (24, 4, 1.0), (48, 6, 0.5), (25, 4, 2.0)] {
            let cfg = FormationConfig {
                n,
                rows,
                height_ratio: ratio,
                ..FormationConfig::default()
            };
            for f in Formation::ALL {
                let p = start_positions(f, d, &cfg);
                assert_eq!(p.len(), n);
                for r in 0..rows {
                    let z = ratio * d * (r as f64 + 0.5) / rows as f64;
                    let in_row = p.iter().filter(|q| (q.z - z).abs() < 1e-9).count();
                    let expected = n / rows + usize::from(r < n % rows);
                    assert_eq!(in_row, expected, "{n} drones, row {r} at {z} m");
                }
            }
        }
    }
}
