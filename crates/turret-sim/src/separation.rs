//! Drone-drone separation (the paper mentions a repulsion between drones
//! that prevents collisions, without defining it): the push on each drone
//! from its neighbours within the separation radius, and the search for close
//! pairs that keeps this from costing n^2 distance tests per drone.

use nalgebra::Vector3;

use crate::prefilter;

/// Drone-drone repulsion on drone `i`: away from each neighbour within
/// `radius`, growing linearly from 0 at the radius to 1 at contact.
pub fn separation_force(
    i: usize,
    positions: &[Vector3<f64>],
    alive: &[bool],
    radius: f64,
) -> Vector3<f64> {
    let live = (0..positions.len()).filter(|&j| alive[j]);
    separation_among(i, positions, live, radius)
}

/// [`separation_force`] over the neighbours `others` (ascending indices into
/// `positions`; `i` itself is skipped). Neighbours are added in index order,
/// so the sum is the same whichever of them are listed beyond the radius.
#[inline]
pub fn separation_among(
    i: usize,
    positions: &[Vector3<f64>],
    others: impl IntoIterator<Item = usize>,
    radius: f64,
) -> Vector3<f64> {
    let mut force = Vector3::zeros();
    let reach = prefilter::Radius::new(radius);
    for j in others {
        if j == i {
            continue;
        }
        let away = positions[i] - positions[j];
        if reach.longer(away.norm_squared()) == Some(true) {
            continue;
        }
        let dist = away.norm();
        if dist < radius && dist > 1e-9 {
            force += away * ((1.0 - dist / radius) / dist);
        }
    }
    force
}

/// Close pairs of one step: for each live drone (by rank in the live list),
/// the ranks of the drones that may lie within the radius, ascending. A pair
/// is left out only when it is certainly farther apart than the radius, so
/// [`separation_among`] over these lists equals it over all drones.
///
/// The pairs are found by sort and sweep along the axis in which the drones
/// spread widest: two drones farther apart than the radius along one axis are
/// farther apart in space, so only neighbours in that order need a distance
/// test (a few per drone, instead of every other drone).
#[derive(Debug, Clone, Default)]
pub struct CloseDrones {
    /// `(coordinate along axis, live rank)`, sorted by coordinate.
    sorted: Vec<(f64, usize)>,
    axis: usize,
    steps_on_axis: usize,
    pairs: Vec<(usize, usize)>,
    /// `neighbours[offsets[a]..offsets[a + 1]]` are the close ranks of rank `a`.
    offsets: Vec<usize>,
    neighbours: Vec<usize>,
    fill: Vec<usize>,
    apart: Option<Apart>,
}

/// A certificate that no live pair can be within the radius: at the last
/// full search every pair was at least `clearance` farther apart than the
/// radius. By the triangle inequality that holds as long as no drone has moved
/// more than half the clearance from where it was (`anchor`), so the search
/// can be skipped until then.
#[derive(Debug, Clone, Default)]
struct Apart {
    clearance: f64,
    anchor: Vec<Vector3<f64>>,
}

/// How far beyond the radius the full search measures gaps (m): the larger,
/// the longer a certificate lasts and the more pairs each search tests.
const SEARCH_MARGIN: f64 = 4.0;

impl CloseDrones {
    /// Finds the close pairs among `positions[live[..]]`.
    pub fn find(&mut self, positions: &[Vector3<f64>], live: &[usize], radius: f64) {
        if self.still_apart(positions, live) {
            self.pairs.clear();
            self.neighbours.clear();
            return;
        }
        self.sort(positions, live);
        let nearest = self.pair_up(positions, live, radius);
        self.index(live.len());
        self.certify(positions, radius, nearest);
    }

    /// Drops the certificate (when the set of live drones changed other than
    /// by losing drones).
    pub fn forget(&mut self) {
        self.apart = None;
    }

    /// Whether the certificate still covers every live drone at `positions`.
    fn still_apart(&self, positions: &[Vector3<f64>], live: &[usize]) -> bool {
        let Some(apart) = &self.apart else {
            return false;
        };
        if apart.anchor.len() != positions.len() {
            return false;
        }
        // The 1-norm bounds each drone's move from above; a NaN anywhere
        // voids the certificate (`f64::max` would drop it).
        let mut moved = 0.0;
        for &i in live {
            let d = (positions[i] - apart.anchor[i]).abs().sum();
            if d > moved || d.is_nan() {
                moved = d;
            }
        }
        2.0 * moved * (1.0 + prefilter::MARGIN) < apart.clearance
    }

    /// Records a certificate from a full search whose closest pair (or the
    /// search reach) was `nearest` apart.
    fn certify(&mut self, positions: &[Vector3<f64>], radius: f64, nearest: f64) {
        let clearance = nearest * (1.0 - prefilter::MARGIN) - radius * (1.0 + prefilter::MARGIN);
        if clearance.is_nan() || clearance <= 0.0 {
            self.apart = None;
            return;
        }
        let mut apart = self.apart.take().unwrap_or_default();
        apart.clearance = clearance;
        apart.anchor.clear();
        apart.anchor.extend_from_slice(positions);
        self.apart = Some(apart);
    }

    /// The close ranks of the drone at live rank `a`, ascending.
    #[inline]
    pub fn of(&self, a: usize) -> &[usize] {
        if self.neighbours.is_empty() {
            return &[];
        }
        &self.neighbours[self.offsets[a]..self.offsets[a + 1]]
    }

    /// Orders the live ranks along the sweep axis. The drones move little per
    /// step, so last step's order (while the number of live drones stays) is
    /// nearly sorted and an insertion sort puts it right in about n
    /// comparisons. The axis is re-chosen now and then; it only affects the
    /// speed, never the pairs.
    fn sort(&mut self, positions: &[Vector3<f64>], live: &[usize]) {
        let n = live.len();
        if self.sorted.len() != n || self.steps_on_axis >= 16 {
            let axis = widest_axis(live.iter().map(|&i| &positions[i]));
            if self.sorted.len() != n || axis != self.axis {
                self.sorted.clear();
                self.sorted.extend((0..n).map(|a| (0.0, a)));
            }
            self.axis = axis;
            self.steps_on_axis = 0;
        }
        self.steps_on_axis += 1;
        let axis = self.axis;
        for entry in &mut self.sorted {
            entry.0 = positions[live[entry.1]][axis];
        }
        insertion_sort(&mut self.sorted);
    }

    /// Every pair `(a, b)`, `a < b`, not certainly beyond `radius`, in
    /// lexicographic order. Returns the distance of the closest pair, or the
    /// search reach `radius + SEARCH_MARGIN` if no pair is that close.
    fn pair_up(&mut self, positions: &[Vector3<f64>], live: &[usize], radius: f64) -> f64 {
        self.pairs.clear();
        // Farther apart than this along the axis means farther apart in space.
        let reach = radius + SEARCH_MARGIN;
        let mut nearest_sq = reach * reach;
        let within = prefilter::Radius::new(radius);
        let sorted = &self.sorted;
        for (u, &(key, a)) in sorted.iter().enumerate() {
            for &(other, b) in &sorted[u + 1..] {
                // Also stops on NaN: such a pair never pushes (its distance is NaN).
                if other - key > reach || (other - key).is_nan() {
                    break;
                }
                let gap = (positions[live[a]] - positions[live[b]]).norm_squared();
                nearest_sq = nearest_sq.min(gap);
                if within.longer(gap) != Some(true) {
                    self.pairs.push((a.min(b), a.max(b)));
                }
            }
        }
        self.pairs.sort_unstable();
        nearest_sq.sqrt()
    }

    /// Per-rank neighbour lists from the pairs. Filling in pair order puts
    /// the lower partners (from earlier rows) before the higher ones (from the
    /// rank's own row), both ascending, so each list is ascending.
    fn index(&mut self, n: usize) {
        self.offsets.clear();
        self.offsets.resize(n + 1, 0);
        self.neighbours.clear();
        if self.pairs.is_empty() {
            return;
        }
        for &(a, b) in &self.pairs {
            self.offsets[a + 1] += 1;
            self.offsets[b + 1] += 1;
        }
        for k in 0..n {
            self.offsets[k + 1] += self.offsets[k];
        }
        self.neighbours.resize(self.offsets[n], 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.offsets[..n]);
        for &(a, b) in &self.pairs {
            self.neighbours[self.fill[a]] = b;
            self.fill[a] += 1;
            self.neighbours[self.fill[b]] = a;
            self.fill[b] += 1;
        }
    }
}

/// Sorts `(key, rank)` entries by key (total order on f64), fast when
/// nearly sorted.
fn insertion_sort(items: &mut [(f64, usize)]) {
    for k in 1..items.len() {
        let item = items[k];
        let mut j = k;
        while j > 0 && items[j - 1].0.total_cmp(&item.0).is_gt() {
            items[j] = items[j - 1];
            j -= 1;
        }
        items[j] = item;
    }
}

/// The coordinate axis with the largest extent (max - min) over `points`.
fn widest_axis<'p>(points: impl Iterator<Item = &'p Vector3<f64>>) -> usize {
    let (lo, hi) = points.fold(
        (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    );
    let (x, y, z) = (hi.x - lo.x, hi.y - lo.y, hi.z - lo.z);
    if x >= y && x >= z {
        0
    } else if y >= z {
        1
    } else {
        2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separation_pushes_apart_and_ignores_dead_or_far() {
        let p = [
            Vector3::zeros(),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 5.0, 0.0),
        ];
        let f = separation_force(0, &p, &[true, true, true], 2.0);
        assert!((f - Vector3::new(-0.5, 0.0, 0.0)).norm() < 1e-12);
        assert_eq!(
            separation_force(0, &p, &[true, false, true], 2.0),
            Vector3::zeros()
        );
    }

    #[test]
    fn close_pairs_give_the_same_push_as_all_pairs() {
        // A tight cluster plus stragglers, some dead: the push on every live
        // drone from its close list must equal the push from all drones, bit
        // for bit.
        let mut positions = Vec::new();
        for k in 0..30 {
            let t = k as f64;
            let spread = if k % 3 == 0 { 9.0 } else { 1.3 };
            positions.push(Vector3::new(
                spread * (t * 1.7).sin(),
                spread * (t * 2.3).cos(),
                0.5 * spread * (t * 0.9).sin(),
            ));
        }
        // Two drones exactly on the radius and one pair on top of each other.
        positions.push(Vector3::new(20.0, 0.0, 0.0));
        positions.push(Vector3::new(22.0, 0.0, 0.0));
        positions.push(Vector3::new(30.0, 1.0, 1.0));
        positions.push(Vector3::new(30.0, 1.0, 1.0));
        let alive: Vec<bool> = (0..positions.len()).map(|k| k % 7 != 3).collect();
        let live: Vec<usize> = (0..positions.len()).filter(|&k| alive[k]).collect();
        let radius = 2.0;
        let mut close = CloseDrones::default();
        close.find(&positions, &live, radius);
        let mut pushed = 0;
        for (a, &i) in live.iter().enumerate() {
            let others = close.of(a).iter().map(|&b| live[b]);
            assert!(close.of(a).windows(2).all(|w| w[0] < w[1]), "ascending");
            let fast = separation_among(i, &positions, others, radius);
            let full = separation_force(i, &positions, &alive, radius);
            assert_eq!(fast.map(f64::to_bits), full.map(f64::to_bits), "drone {i}");
            pushed += usize::from(full != Vector3::zeros());
        }
        assert!(pushed > 10, "the cluster is close enough to push: {pushed}");
    }

    #[test]
    fn a_kept_certificate_never_hides_a_close_pair() {
        // Drones on converging straight lines: the search that may skip work
        // on a certificate must give the same lists, step by step, as a
        // fresh search every step.
        let n = 12;
        let start: Vec<Vector3<f64>> = (0..n)
            .map(|k| {
                let a = k as f64 * 0.52;
                Vector3::new(30.0 * a.cos(), 30.0 * a.sin(), k as f64)
            })
            .collect();
        let live: Vec<usize> = (0..n).collect();
        let mut kept = CloseDrones::default();
        let mut skipped = 0;
        let mut close_seen = 0;
        for step in 0..400 {
            let f = step as f64 / 400.0;
            let positions: Vec<Vector3<f64>> = start
                .iter()
                .map(|p| p * (1.0 - 0.97 * f) + Vector3::new(0.0, 0.0, 5.0 * f))
                .collect();
            skipped += usize::from(kept.still_apart(&positions, &live));
            kept.find(&positions, &live, 2.0);
            let mut fresh = CloseDrones::default();
            fresh.find(&positions, &live, 2.0);
            for a in 0..n {
                assert_eq!(kept.of(a), fresh.of(a), "step {step}, drone {a}");
            }
            close_seen += usize::from(!fresh.pairs.is_empty());
        }
        assert!(skipped > 50, "the certificate is used: {skipped}");
        assert!(close_seen > 10, "pairs do come close: {close_seen}");
    }
}
