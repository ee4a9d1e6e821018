//! The two halves of "the sphere is an upper limit" (Sec. III-A), from the
//! solved rows: drones moved off the sphere along their rays ask for the same
//! turret path (a model check: the metric sees directions only), and drones
//! confined to a cap of the sphere of directions have a shorter SHP than
//! drones spread over all of it. The math is in `turret_shp::state_space`.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use turret_numeric::stats;
use turret_shp::state_space::{path_length_through, radially_moved};

use super::params::{Params, PointSet};
use super::row::Row;

/// One path through a swept Fibonacci set, on the sphere and off it.
#[derive(Debug, Clone)]
pub struct OffSphereRow {
    pub n: usize,
    pub path: &'static str,
    /// Turret path length through the unit vectors.
    pub on_sphere: f64,
    /// The same order through the points moved to random distances.
    pub off_sphere: f64,
}

impl OffSphereRow {
    pub fn difference(&self) -> f64 {
        self.off_sphere - self.on_sphere
    }
}

/// For each swept Fibonacci set with n <= `record_max_n`: its points moved
/// along their rays to distances drawn uniformly from `off_sphere_radii`,
/// and the NN and SHP orders re-measured through them with the
/// position-based turn (`atan2`, independent of the metric's `acos`).
pub fn off_sphere(p: &Params, rows: &[Row], rng: &mut ChaCha8Rng) -> Vec<OffSphereRow> {
    let metric = p.metric.metric();
    let [r_lo, r_hi] = p.off_sphere_radii;
    let mut out = vec![];
    for r in rows
        .iter()
        .filter(|r| r.point_set == PointSet::Fibonacci && r.n <= p.record_max_n)
    {
        let radii: Vec<f64> = (0..r.n).map(|_| rng.random_range(r_lo..r_hi)).collect();
        let moved = radially_moved(&r.points, &radii);
        for (path, order) in [("nn", &r.nn.order), ("shp", &r.shp.order)] {
            out.push(OffSphereRow {
                n: r.n,
                path,
                on_sphere: path_length_through(metric, &r.points, order),
                off_sphere: path_length_through(metric, &moved, order),
            });
        }
    }
    out
}

/// SHP through n Fibonacci points on a cap vs on the whole sphere.
#[derive(Debug, Clone)]
pub struct CapRow {
    pub n: usize,
    /// Solid-angle fraction of the cap.
    pub fraction: f64,
    pub cap_length: f64,
    pub cap_gap: f64,
    pub sphere_length: f64,
    pub sphere_gap: f64,
}

impl CapRow {
    pub fn ratio(&self) -> f64 {
        self.cap_length / self.sphere_length
    }
    /// Evenly spread points are sqrt(area / n) apart, so the expected ratio.
    pub fn spacing_ratio(&self) -> f64 {
        self.fraction.sqrt()
    }
    /// How far the ratio lies above the even-spacing expectation, relative.
    pub fn excess(&self) -> f64 {
        self.ratio() / self.spacing_ratio() - 1.0
    }
}

/// The finite-size law of one cap fraction's excess over sqrt(f): the
/// least-squares fit `excess = limit + slope / sqrt(n)` over `upper_limit_n`.
/// A rim effect decays as 1/sqrt(n) (the rim's share of the points), so a
/// limit near 0 says the excess is a finite-size effect.
#[derive(Debug, Clone)]
pub struct CapFit {
    pub fraction: f64,
    pub count: usize,
    pub limit: f64,
    pub slope: f64,
    pub r2: f64,
}

/// One fit per cap fraction (in the order the fractions first appear), for
/// fractions with at least 3 sizes.
pub fn cap_fits(caps: &[CapRow]) -> Vec<CapFit> {
    let mut fractions: Vec<f64> = vec![];
    for c in caps {
        if !fractions.contains(&c.fraction) {
            fractions.push(c.fraction);
        }
    }
    fractions
        .into_iter()
        .filter_map(|f| {
            let rows: Vec<&CapRow> = caps.iter().filter(|c| c.fraction == f).collect();
            (rows.len() >= 3).then(|| {
                let x: Vec<f64> = rows.iter().map(|c| 1.0 / (c.n as f64).sqrt()).collect();
                let y: Vec<f64> = rows.iter().map(|c| c.excess()).collect();
                let (slope, limit, r2) = stats::least_squares(&x, &y);
                CapFit {
                    fraction: f,
                    count: rows.len(),
                    limit,
                    slope,
                    r2,
                }
            })
        })
        .collect()
}

/// The cap solves (per n: the whole sphere, fraction 1, then each cap) paired
/// with their whole sphere.
pub fn caps(solved: &[(f64, Row)]) -> anyhow::Result<Vec<CapRow>> {
    let mut out = vec![];
    let mut sphere: Option<&Row> = None;
    for (fraction, row) in solved {
        if *fraction == 1.0 {
            sphere = Some(row);
            continue;
        }
        let s = sphere
            .filter(|s| s.n == row.n)
            .ok_or_else(|| anyhow::anyhow!("cap at n = {} has no whole-sphere solve", row.n))?;
        out.push(CapRow {
            n: row.n,
            fraction: *fraction,
            cap_length: row.shp.length,
            cap_gap: row.gap(),
            sphere_length: s.shp.length,
            sphere_gap: s.gap(),
        });
    }
    Ok(out)
}
