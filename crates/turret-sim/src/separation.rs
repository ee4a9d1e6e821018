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
pub fn separation_among(
    i: usize,
    positions: &[Vector3<f64>],
    others: impl IntoIterator<Item = usize>,
    radius: f64,
) -> Vector3<f64> {
    let mut force = Vector3::zeros();
    for j in others {
        if j == i {
            continue;
        }
        let away = positions[i] - positions[j];
        if prefilter::longer_than(away.norm_squared(), radius) == Some(true) {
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
#[derive(Debug, Clone, Default)]
pub struct CloseDrones {
    xs: Vec<f64>,
    ys: Vec<f64>,
    zs: Vec<f64>,
    gaps: Vec<f64>,
    pairs: Vec<(usize, usize)>,
    /// `neighbours[offsets[a]..offsets[a + 1]]` are the close ranks of rank `a`.
    offsets: Vec<usize>,
    neighbours: Vec<usize>,
    fill: Vec<usize>,
}

impl CloseDrones {
    /// Finds the close pairs among `positions[live[..]]`.
    pub fn find(&mut self, positions: &[Vector3<f64>], live: &[usize], radius: f64) {
        self.load(positions, live);
        self.pair_up(radius);
        self.index(live.len());
    }

    /// The close ranks of the drone at live rank `a`, ascending.
    pub fn of(&self, a: usize) -> &[usize] {
        &self.neighbours[self.offsets[a]..self.offsets[a + 1]]
    }

    fn load(&mut self, positions: &[Vector3<f64>], live: &[usize]) {
        let coord = |k: usize| live.iter().map(move |&i| positions[i][k]);
        self.xs.clear();
        self.xs.extend(coord(0));
        self.ys.clear();
        self.ys.extend(coord(1));
        self.zs.clear();
        self.zs.extend(coord(2));
    }

    /// Every pair `(a, b)`, `a < b`, not certainly beyond `radius`, in
    /// lexicographic order.
    fn pair_up(&mut self, radius: f64) {
        self.pairs.clear();
        let n = self.xs.len();
        for a in 0..n {
            let (x, y, z) = (self.xs[a], self.ys[a], self.zs[a]);
            // Squared gaps to every later drone, in a loop the compiler vectorises.
            self.gaps.clear();
            self.gaps.extend((a + 1..n).map(|b| {
                (x - self.xs[b]).powi(2) + (y - self.ys[b]).powi(2) + (z - self.zs[b]).powi(2)
            }));
            for (k, &gap) in self.gaps.iter().enumerate() {
                if prefilter::longer_than(gap, radius) != Some(true) {
                    self.pairs.push((a, a + 1 + k));
                }
            }
        }
    }

    /// Per-rank neighbour lists from the pairs. Filling in pair order puts
    /// the lower partners (from earlier rows) before the higher ones (from the
    /// rank's own row), both ascending, so each list is ascending.
    fn index(&mut self, n: usize) {
        self.offsets.clear();
        self.offsets.resize(n + 1, 0);
        for &(a, b) in &self.pairs {
            self.offsets[a + 1] += 1;
            self.offsets[b + 1] += 1;
        }
        for k in 0..n {
            self.offsets[k + 1] += self.offsets[k];
        }
        self.neighbours.clear();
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
}
