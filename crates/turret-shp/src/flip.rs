//! Keeping a spherical Delaunay triangulation up to date while its points
//! move a little (each step of Lloyd's relaxation): Lawson's edge flips
//! (Lawson 1977) instead of a new hull.
//!
//! An edge `(a, b)` between triangles `(a, b, c)` and `(b, a, d)` is locally
//! Delaunay on the sphere iff `d` is not above the plane of `(a, b, c)`,
//! i.e. the surface is locally convex there; otherwise it is flipped to
//! `(c, d)`. While every triangle keeps its counter-clockwise orientation
//! the triangulation covers the sphere once, and flipping until every edge
//! is locally convex ends at the boundary of a convex polytope with all the
//! points as vertices: the convex hull, which is the Delaunay triangulation
//! ([`crate::hull`]). A triangle that turned over, or a flip count past a
//! cap, means the points moved too far for this repair: the caller then
//! builds the hull afresh.

use crate::hull::Hull;
use nalgebra::Vector3;

/// Flips per point before giving up (a repair after a small move needs few).
const FLIPS_PER_POINT: usize = 20;

/// The triangulation of `pts` obtained from `hull` (a triangulation of the
/// same points before they moved) by Lawson flips, or `None` when it cannot
/// be repaired this way.
pub fn repair(pts: &[Vector3<f64>], mut hull: Hull) -> Option<Hull> {
    if !hull.triangles.iter().all(|&t| orientation(pts, t) > 0.0) {
        return None;
    }
    let mut stack: Vec<(usize, usize)> = (0..hull.triangles.len())
        .flat_map(|f| (0..3).map(move |e| (f, e)))
        .collect();
    let mut flips = 0;
    while let Some((f, e)) = stack.pop() {
        if !needs_flip(pts, &hull, f, e) {
            continue;
        }
        flips += 1;
        if flips > FLIPS_PER_POINT * pts.len() {
            return None;
        }
        let g = flip(&mut hull, f, e);
        // The four outer edges of the new pair of triangles.
        stack.extend([(f, 0), (f, 2), (g, 0), (g, 2)]);
    }
    hull.triangles
        .iter()
        .all(|&t| orientation(pts, t) > 0.0)
        .then_some(hull)
}

/// det[a, b, c]: positive for a triangle counter-clockwise seen from outside.
fn orientation(pts: &[Vector3<f64>], [a, b, c]: [usize; 3]) -> f64 {
    pts[a].dot(&pts[b].cross(&pts[c]))
}

/// True when the vertex opposite edge `e` of triangle `f` lies above the
/// plane of `f` (the edge is not locally convex).
fn needs_flip(pts: &[Vector3<f64>], hull: &Hull, f: usize, e: usize) -> bool {
    let [a, b, c] = rotated(hull.triangles[f], e);
    let g = hull.neighbours[f][e];
    let d = opposite(hull, g, f);
    let (pa, pb, pc, pd) = (pts[a], pts[b], pts[c], pts[d]);
    let normal = (pb - pa).cross(&(pc - pa));
    // Relative slack: a near-cocircular quadruple is left as it is, so two
    // equally good diagonals cannot flip back and forth.
    normal.dot(&(pd - pa)) > 1e-14 * normal.norm() * (pd - pa).norm()
}

/// Triangle `t` read from its vertex `e`: `[t[e], t[e + 1], t[e + 2]]`.
fn rotated(t: [usize; 3], e: usize) -> [usize; 3] {
    [t[e], t[(e + 1) % 3], t[(e + 2) % 3]]
}

/// The vertex of triangle `g` that is not on its edge shared with `f`.
fn opposite(hull: &Hull, g: usize, f: usize) -> usize {
    let k = edge_towards(hull, g, f);
    hull.triangles[g][(k + 2) % 3]
}

/// The edge index of `g` whose neighbour is `f`.
fn edge_towards(hull: &Hull, g: usize, f: usize) -> usize {
    (0..3)
        .find(|&k| hull.neighbours[g][k] == f)
        .expect("neighbour relation is symmetric")
}

/// Flips edge `e` of triangle `f`: `(a, b, c)` and `(b, a, d)` become
/// `f = (a, d, c)` and `g = (b, c, d)`; returns `g`. Both new triangles
/// start at a vertex whose edges 0 and 2 are the quadrilateral's sides.
fn flip(hull: &mut Hull, f: usize, e: usize) -> usize {
    let [a, b, c] = rotated(hull.triangles[f], e);
    let g = hull.neighbours[f][e];
    let k = edge_towards(hull, g, f);
    let d = hull.triangles[g][(k + 2) % 3];
    // Outer neighbours: across (b, c), (c, a) of f and (a, d), (d, b) of g.
    let n_bc = hull.neighbours[f][(e + 1) % 3];
    let n_ca = hull.neighbours[f][(e + 2) % 3];
    let n_ad = hull.neighbours[g][(k + 1) % 3];
    let n_db = hull.neighbours[g][(k + 2) % 3];
    hull.triangles[f] = [a, d, c];
    hull.neighbours[f] = [n_ad, g, n_ca];
    hull.triangles[g] = [b, c, d];
    hull.neighbours[g] = [n_bc, f, n_db];
    retarget(hull, n_ad, g, f);
    retarget(hull, n_bc, f, g);
    g
}

/// In triangle `t`, the neighbour `from` becomes `to`.
fn retarget(hull: &mut Hull, t: usize, from: usize, to: usize) {
    let k = edge_towards(hull, t, from);
    hull.neighbours[t][k] = to;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hull::sphere_hull;
    use crate::points::uniform_sphere;
    use rand::{RngExt, SeedableRng};

    /// The set of triangles, each rotated to start at its smallest vertex.
    fn canonical(h: &Hull) -> Vec<[usize; 3]> {
        let mut t: Vec<[usize; 3]> = h
            .triangles
            .iter()
            .map(|&t| {
                let k = (0..3).min_by_key(|&k| t[k]).unwrap();
                rotated(t, k)
            })
            .collect();
        t.sort_unstable();
        t
    }

    #[test]
    fn flips_after_a_small_move_give_the_new_hull() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
        let mut repaired_count = 0;
        for step in [1e-4, 1e-3, 3e-3, 1e-2, 3e-2] {
            let pts = uniform_sphere(400, &mut rng);
            let hull = sphere_hull(&pts).unwrap();
            let moved: Vec<Vector3<f64>> = pts
                .iter()
                .map(|p| {
                    let jitter = Vector3::new(
                        rng.random::<f64>() - 0.5,
                        rng.random::<f64>() - 0.5,
                        rng.random::<f64>() - 0.5,
                    );
                    (p + step * jitter).normalize()
                })
                .collect();
            // Random points have slivers that a larger jitter turns over.
            let Some(repaired) = repair(&moved, hull) else {
                assert!(step > 1e-3, "a move of {step} must be repairable");
                continue;
            };
            repaired_count += 1;
            let fresh = sphere_hull(&moved).unwrap();
            assert_eq!(canonical(&repaired), canonical(&fresh), "step {step}");
            // The neighbour relation stays consistent.
            for (f, nb) in repaired.neighbours.iter().enumerate() {
                for (e, &g) in nb.iter().enumerate() {
                    let (a, b) = (repaired.triangles[f][e], repaired.triangles[f][(e + 1) % 3]);
                    let t = repaired.triangles[g];
                    assert!((0..3).any(|k| t[k] == b && t[(k + 1) % 3] == a));
                }
            }
        }
        assert!(repaired_count >= 3, "{repaired_count} repairs");
    }

    #[test]
    fn a_turned_over_triangle_is_refused() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let pts = uniform_sphere(50, &mut rng);
        let hull = sphere_hull(&pts).unwrap();
        // Swap two vertices of one triangle: it turns over.
        let [a, b, _] = hull.triangles[0];
        let mut moved = pts.clone();
        moved.swap(a, b);
        assert!(repair(&moved, hull).is_none());
    }
}
