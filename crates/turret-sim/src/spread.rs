//! How spread out the drones are as the turret sees them: their directions
//! from the turret as points on the unit sphere, measured two ways (the
//! Conclusions' "repulsion spreads the drones to fill in gaps"). The
//! *nearest-neighbour spread* is the mean angle from each direction to its
//! nearest other one; the *largest empty gap* is the angular radius of the
//! largest cap of directions that holds none of them, found exactly from
//! the caps' candidate centres (see [`largest_gap`]).

use nalgebra::Vector3;

/// The unit directions from the turret (at the origin) to `positions`; a
/// position at the origin has no direction and is left out.
pub fn directions<'a>(positions: impl IntoIterator<Item = &'a Vector3<f64>>) -> Vec<Vector3<f64>> {
    positions
        .into_iter()
        .filter_map(|p| p.try_normalize(1e-12))
        .collect()
}

/// The angle between two unit vectors, rad (robust near 0 and pi).
pub fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

/// The mean over `dirs` of the angle to the nearest other direction, rad
/// (NaN for fewer than two).
pub fn nearest_neighbour_spread(dirs: &[Vector3<f64>]) -> f64 {
    if dirs.len() < 2 {
        return f64::NAN;
    }
    let total: f64 = dirs
        .iter()
        .enumerate()
        .map(|(i, a)| {
            dirs.iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, b)| angle(a, b))
                .fold(f64::INFINITY, f64::min)
        })
        .sum();
    total / dirs.len() as f64
}

/// The angular radius of the largest spherical cap that holds none of
/// `dirs` in its interior, rad: max over u of min_i angle(u, dirs_i) (pi for
/// one direction, NaN for none).
///
/// The maximum sits where the nearest directions surround u: equidistant
/// from three of them (a circumcentre of a triple, either sign), or from
/// two on opposite sides of u (a midpoint of the pair, either sign), or
/// opposite a lone one. Those candidates are tried exhaustively, O(n^4)
/// for n directions (n is a formation's drone count, a few dozen).
pub fn largest_gap(dirs: &[Vector3<f64>]) -> f64 {
    match dirs.len() {
        0 => return f64::NAN,
        1 => return std::f64::consts::PI,
        _ => {}
    }
    // Compare cosines: the gap at u is acos of u's largest cosine to a
    // direction, and the best candidate has the least such cosine.
    let mut best_cos = f64::INFINITY;
    let mut try_centre = |u: Vector3<f64>| {
        let mut nearest = f64::NEG_INFINITY;
        for d in dirs {
            nearest = nearest.max(u.dot(d));
            if nearest >= best_cos {
                return;
            }
        }
        best_cos = nearest;
    };
    let n = dirs.len();
    for i in 0..n {
        try_centre(-dirs[i]);
        for j in i + 1..n {
            if let Some(m) = (dirs[i] + dirs[j]).try_normalize(1e-12) {
                try_centre(m);
                try_centre(-m);
            }
            for k in j + 1..n {
                let normal = (dirs[j] - dirs[i]).cross(&(dirs[k] - dirs[i]));
                if let Some(c) = normal.try_normalize(1e-12) {
                    try_centre(c);
                    try_centre(-c);
                }
            }
        }
    }
    best_cos.clamp(-1.0, 1.0).acos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn unit(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z).normalize()
    }

    /// An independent estimate of the largest gap: the best of `m` points
    /// spread evenly over the sphere (a Fibonacci lattice), each scored by
    /// its angle to the nearest direction. It can only undershoot the true
    /// gap, by at most the lattice's covering radius.
    fn gap_on_lattice(dirs: &[Vector3<f64>], m: usize) -> f64 {
        let golden = PI * (3.0 - 5f64.sqrt());
        (0..m)
            .map(|k| {
                let z = 1.0 - (2.0 * k as f64 + 1.0) / m as f64;
                let r = (1.0 - z * z).sqrt();
                let phi = golden * k as f64;
                let u = Vector3::new(r * phi.cos(), r * phi.sin(), z);
                dirs.iter()
                    .map(|d| angle(&u, d))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    }

    /// A small deterministic generator (no dependency for a test).
    fn scattered(n: usize, seed: u64, hemisphere: bool) -> Vec<Vector3<f64>> {
        let mut s = seed;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| {
                let z: f64 = if hemisphere {
                    next()
                } else {
                    2.0 * next() - 1.0
                };
                let phi = 2.0 * PI * next();
                let r = (1.0 - z * z).sqrt();
                Vector3::new(r * phi.cos(), r * phi.sin(), z)
            })
            .collect()
    }

    #[test]
    fn the_octahedron_leaves_caps_to_its_face_centres() {
        let oct: Vec<Vector3<f64>> = [
            (1.0, 0.0, 0.0),
            (-1.0, 0.0, 0.0),
            (0.0, 1.0, 0.0),
            (0.0, -1.0, 0.0),
            (0.0, 0.0, 1.0),
            (0.0, 0.0, -1.0),
        ]
        .iter()
        .map(|&(x, y, z)| unit(x, y, z))
        .collect();
        // A face centre (1, 1, 1)/sqrt 3 is acos(1/sqrt 3) from its vertices.
        let expected = (1.0 / 3f64.sqrt()).acos();
        assert!((largest_gap(&oct) - expected).abs() < 1e-12);
        assert!((nearest_neighbour_spread(&oct) - PI / 2.0).abs() < 1e-12);
    }

    #[test]
    fn a_ring_on_the_equator_leaves_the_poles_and_spreads_by_its_spacing() {
        for k in [3usize, 8, 24] {
            let ring: Vec<Vector3<f64>> = (0..k)
                .map(|i| {
                    let a = 2.0 * PI * i as f64 / k as f64;
                    unit(a.cos(), a.sin(), 0.0)
                })
                .collect();
            assert!((largest_gap(&ring) - PI / 2.0).abs() < 1e-12, "k = {k}");
            assert!((nearest_neighbour_spread(&ring) - 2.0 * PI / k as f64).abs() < 1e-12);
        }
    }

    #[test]
    fn small_sets_have_the_gaps_of_their_geometry() {
        // Two directions 60 deg apart: the largest gap is centred on the
        // far midpoint, 180 - 30 deg from each.
        let pair = [unit(1.0, 0.0, 0.0), unit(0.5, 3f64.sqrt() / 2.0, 0.0)];
        assert!((largest_gap(&pair) - 5.0 * PI / 6.0).abs() < 1e-12);
        assert_eq!(largest_gap(&pair[..1]), PI);
        assert!(largest_gap(&[]).is_nan());
        assert!(nearest_neighbour_spread(&pair[..1]).is_nan());
    }

    #[test]
    fn the_exact_gap_matches_a_dense_lattice_search() {
        // The lattice's 40 000 points lie within about 1.2 deg of every
        // direction, so its best can fall short by that much and never
        // exceed the exact gap. Sets spread over the sphere and sets in
        // one hemisphere (whose gap is centred behind them, as a plane
        // formation's is).
        let tolerance = 1.5f64.to_radians();
        for (seed, n, hemisphere) in [
            (1, 5, false),
            (2, 12, false),
            (3, 24, false),
            (4, 6, true),
            (5, 24, true),
        ] {
            let dirs = scattered(n, seed, hemisphere);
            let exact = largest_gap(&dirs);
            let lattice = gap_on_lattice(&dirs, 40_000);
            assert!(
                lattice <= exact + 1e-9 && exact - lattice < tolerance,
                "seed {seed}, n {n}: exact {exact}, lattice {lattice}"
            );
        }
    }

    #[test]
    fn directions_skip_the_origin() {
        let ps = [
            Vector3::new(2.0, 0.0, 0.0),
            Vector3::zeros(),
            Vector3::new(0.0, 0.0, -3.0),
        ];
        let d = directions(&ps);
        assert_eq!(d.len(), 2);
        assert!((d[1] - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-15);
    }
}
