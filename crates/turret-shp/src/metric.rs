//! Turret metrics on the sphere of directions: how far the gun must turn
//! between two aim directions.
//!
//! * [`Metric::Geodesic`]: a freely rotating turret limited by its angular
//!   speed, the distance is the great-circle angle `acos(u.v)` (paper eq. for
//!   free rotation, Sec. III-A).
//! * [`Metric::PanTilt`]: a pan-tilt turret with independent, equal per-axis
//!   rate limits; the slew time is set by the slower axis, so the distance is
//!   `max(|d pan|, |d tilt|)` with the pan difference wrapped to `[-pi, pi]`.
//!   Pan is the azimuth about +z, tilt the elevation above the xy plane in
//!   `[-pi/2, pi/2]`; the over-the-top move (tilt past 90 degrees with the
//!   pan flipped) is not used, which keeps this a metric on (pan, tilt).

use nalgebra::Vector3;

/// Upper bound of every metric's value; the phantom-node reduction in
/// [`crate::heuristic`] relies on it.
pub const MAX_DISTANCE: f64 = std::f64::consts::PI;

/// Which distance the turret pays between two aim directions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Metric {
    /// Great-circle angle, acos(u.v) (the paper's metric).
    #[default]
    Geodesic,
    /// max(|d pan| wrapped, |d tilt|), independent axis rate limits.
    PanTilt,
}

/// Great-circle angle between unit vectors, the paper's `acos(u.v)`; the dot
/// product is clamped so rounding never produces NaN for (anti)parallel
/// vectors. (acos resolves angles near 0 only to ~1e-8 rad, far below any
/// spacing used here.)
pub fn geodesic(u: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
    u.dot(v).clamp(-1.0, 1.0).acos()
}

/// Pan (azimuth about +z) and tilt (elevation) of a unit vector.
pub fn pan_tilt_angles(u: &Vector3<f64>) -> (f64, f64) {
    (u.y.atan2(u.x), u.z.clamp(-1.0, 1.0).asin())
}

/// Size of the shorter turn between two angles, in `[0, pi]`; written with
/// `|a - b|` so that it is exactly symmetric in floating point.
#[inline]
pub fn angle_between(a: f64, b: f64) -> f64 {
    use std::f64::consts::TAU;
    let d = (a - b).abs();
    // `d % TAU` is `d` itself below TAU (always so for angles in [-pi, pi]).
    let d = if d < TAU { d } else { d % TAU };
    d.min(TAU - d)
}

/// Slew distance of a pan-tilt turret whose axes move independently at equal rate.
pub fn pan_tilt(u: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
    let (pu, tu) = pan_tilt_angles(u);
    let (pv, tv) = pan_tilt_angles(v);
    angle_between(pu, pv).max((tv - tu).abs())
}

impl Metric {
    /// Distance between two unit vectors under this metric.
    pub fn distance(self, u: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
        match self {
            Metric::Geodesic => geodesic(u, v),
            Metric::PanTilt => pan_tilt(u, v),
        }
    }
}

/// A point set together with its metric: the vertex set of an SHP instance.
/// Geodesic distances are cached in a dense matrix below [`DENSE_LIMIT`]
/// points (an `acos` costs more than a lookup) and computed on the fly
/// above it (5,000 points would need 200 MB); pan-tilt distances are
/// computed on the fly from each point's cached (pan, tilt), which is as
/// cheap as a lookup in a matrix that does not fit in the cache, and gives
/// the same bits as [`pan_tilt`].
#[derive(Debug, Clone)]
pub struct Instance {
    pub points: Vec<Vector3<f64>>,
    pub metric: Metric,
    store: Store,
}

#[derive(Debug, Clone)]
enum Store {
    Dense(Vec<f64>),
    Angles(Vec<(f64, f64)>),
    Points,
}

/// Largest point count whose distance matrix is cached.
pub const DENSE_LIMIT: usize = 2500;

impl Instance {
    pub fn new(points: Vec<Vector3<f64>>, metric: Metric) -> Self {
        let n = points.len();
        let store = match metric {
            Metric::PanTilt => Store::Angles(points.iter().map(pan_tilt_angles).collect()),
            Metric::Geodesic if n <= DENSE_LIMIT => {
                let mut m = vec![0.0; n * n];
                for i in 0..n {
                    for j in (i + 1)..n {
                        let d = metric.distance(&points[i], &points[j]);
                        m[i * n + j] = d;
                        m[j * n + i] = d;
                    }
                }
                Store::Dense(m)
            }
            Metric::Geodesic => Store::Points,
        };
        Instance {
            points,
            metric,
            store,
        }
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    #[inline]
    pub fn dist(&self, i: usize, j: usize) -> f64 {
        match &self.store {
            Store::Dense(m) => m[i * self.points.len() + j],
            Store::Angles(a) => {
                let ((pi, ti), (pj, tj)) = (a[i], a[j]);
                angle_between(pi, pj).max((tj - ti).abs())
            }
            Store::Points => self.metric.distance(&self.points[i], &self.points[j]),
        }
    }

    /// Length of a path visiting `order` in sequence (open, no return).
    pub fn path_length(&self, order: &[usize]) -> f64 {
        order.windows(2).map(|w| self.dist(w[0], w[1])).sum()
    }

    /// The `k` nearest other points of every point, closest first (ties by index).
    ///
    /// Both metrics are at least the difference in elevation (tilt), so a
    /// sweep outwards from each point in elevation order can stop once that
    /// difference exceeds the k-th best distance found: O(n sqrt(k n)) for
    /// spread-out points instead of O(n^2).
    pub fn neighbour_lists(&self, k: usize) -> Vec<Vec<usize>> {
        let n = self.len();
        let k = k.min(n.saturating_sub(1));
        let tilt: Vec<f64> = self
            .points
            .iter()
            .map(|p| p.z.clamp(-1.0, 1.0).asin())
            .collect();
        let mut by_tilt: Vec<usize> = (0..n).collect();
        by_tilt.sort_by(|&a, &b| tilt[a].total_cmp(&tilt[b]).then(a.cmp(&b)));
        let mut rank = vec![0; n];
        by_tilt.iter().enumerate().for_each(|(r, &i)| rank[i] = r);
        (0..n)
            .map(|i| {
                let mut best: Vec<(f64, usize)> = Vec::with_capacity(k + 1);
                let kth = |best: &Vec<(f64, usize)>| {
                    if best.len() < k {
                        f64::INFINITY
                    } else {
                        best[k - 1].0
                    }
                };
                for dir in [1isize, -1] {
                    let mut r = rank[i] as isize + dir;
                    while (0..n as isize).contains(&r) {
                        let j = by_tilt[r as usize];
                        // Slack: the tilt bound holds exactly, the distance has rounding.
                        if (tilt[j] - tilt[i]).abs() > kth(&best) + 1e-12 {
                            break;
                        }
                        let cand = (self.dist(i, j), j);
                        let at = best
                            .partition_point(|b| b.0 < cand.0 || (b.0 == cand.0 && b.1 < cand.1));
                        if at < k {
                            best.insert(at, cand);
                            best.truncate(k);
                        }
                        r += dir;
                    }
                }
                best.into_iter().map(|(_, j)| j).collect()
            })
            .collect()
    }

    /// A key that orders `j` by distance from `i` (cheaper than the distance).
    #[inline]
    pub(crate) fn rank_key(&self, i: usize, j: usize) -> f64 {
        match self.store {
            Store::Points => -self.points[i].dot(&self.points[j]),
            _ => self.dist(i, j),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::points::uniform_sphere;
    use rand::SeedableRng;

    #[test]
    fn metrics_are_symmetric_and_satisfy_the_triangle_inequality() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let pts = uniform_sphere(600, &mut rng);
        for metric in [Metric::Geodesic, Metric::PanTilt] {
            for t in pts.chunks(3) {
                let (a, b, c) = (&t[0], &t[1], &t[2]);
                let d = |u, v| metric.distance(u, v);
                assert_eq!(d(a, b), d(b, a), "{metric:?} symmetry");
                // acos loses precision next to 1: d(a, a) is ~1e-8, not 0.
                assert!(d(a, a) < 1e-7);
                assert!(d(a, b) > 0.0 && d(a, b) <= MAX_DISTANCE);
                assert!(d(a, c) <= d(a, b) + d(b, c) + 1e-12, "{metric:?} triangle");
            }
        }
    }

    #[test]
    fn geodesic_is_clamped_and_pan_wraps() {
        let u = Vector3::new(1.0, 0.0, 0.0);
        assert_eq!(geodesic(&u, &(u * (1.0 + 1e-15))), 0.0);
        assert!((geodesic(&u, &-u) - std::f64::consts::PI).abs() < 1e-15);
        // Pan from +170 to -170 degrees is a 20 degree turn, not 340.
        let deg = std::f64::consts::PI / 180.0;
        let a = Vector3::new((170.0 * deg).cos(), (170.0 * deg).sin(), 0.0);
        let b = Vector3::new((-170.0 * deg).cos(), (-170.0 * deg).sin(), 0.0);
        assert!((pan_tilt(&a, &b) - 20.0 * deg).abs() < 1e-12);
        // A pure tilt move costs its tilt angle; a diagonal costs the larger axis.
        let up = Vector3::new((30.0 * deg).cos(), 0.0, (30.0 * deg).sin());
        assert!((pan_tilt(&u, &up) - 30.0 * deg).abs() < 1e-12);
    }

    #[test]
    fn cached_and_direct_distances_agree() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let pts = uniform_sphere(30, &mut rng);
        let inst = Instance::new(pts.clone(), Metric::PanTilt);
        for i in 0..30 {
            for j in 0..30 {
                assert_eq!(inst.dist(i, j), Metric::PanTilt.distance(&pts[i], &pts[j]));
            }
        }
        let nb = inst.neighbour_lists(5);
        assert!(
            nb.iter()
                .enumerate()
                .all(|(i, l)| l.len() == 5 && !l.contains(&i))
        );
    }

    #[test]
    fn pruned_neighbour_lists_match_a_full_sort() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
        for metric in [Metric::Geodesic, Metric::PanTilt] {
            let inst = Instance::new(uniform_sphere(300, &mut rng), metric);
            let fast = inst.neighbour_lists(8);
            for (i, fast_i) in fast.iter().enumerate() {
                let mut all: Vec<(f64, usize)> = (0..300)
                    .filter(|&j| j != i)
                    .map(|j| (inst.dist(i, j), j))
                    .collect();
                all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                let slow: Vec<usize> = all[..8].iter().map(|x| x.1).collect();
                assert_eq!(fast_i, &slow, "{metric:?} point {i}");
            }
        }
    }
}
