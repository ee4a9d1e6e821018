//! Convex hull of points on the unit sphere (Quickhull, Barber, Dobkin and
//! Huhdanpaa 1996). For points on a sphere the hull's triangles are exactly
//! the spherical Delaunay triangulation, whose dual is the spherical Voronoi
//! diagram used by Lloyd's relaxation ([`crate::voronoi`]).
//!
//! No hull crate is in the workspace lock file, so this is a small
//! self-contained incremental hull: faces carry outside sets, the farthest
//! outside point is added next, the visible cap is replaced by a cone of new
//! faces over its horizon, and orphaned outside points are re-filed against
//! the new faces only (Quickhull's lemma: a point above a removed face and
//! below every new face is inside the new hull).

use nalgebra::Vector3;
use std::collections::HashMap;

/// Triangulated hull: every triangle is counter-clockwise seen from outside,
/// and `neighbours[f][e]` is the triangle across edge `e` (from vertex `e` to
/// vertex `e + 1` of triangle `f`).
#[derive(Debug, Clone)]
pub struct Hull {
    pub triangles: Vec<[usize; 3]>,
    pub neighbours: Vec<[usize; 3]>,
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum HullError {
    #[error("need at least 4 points, got {0}")]
    TooFewPoints(usize),
    #[error("points are (numerically) coplanar")]
    Degenerate,
    #[error("horizon is not a simple cycle (numerical trouble)")]
    BrokenHorizon,
    #[error("{0} points are not hull vertices (duplicates or not on the sphere)")]
    MissingVertices(usize),
}

/// Points closer than this to a face's plane count as on it, not above it.
const PLANE_EPS: f64 = 1e-13;

struct Face {
    v: [usize; 3],
    normal: Vector3<f64>,
    offset: f64,
    nb: [usize; 3],
    alive: bool,
    outside: Vec<usize>,
}

impl Face {
    fn new(pts: &[Vector3<f64>], v: [usize; 3]) -> Face {
        let n = (pts[v[1]] - pts[v[0]]).cross(&(pts[v[2]] - pts[v[0]]));
        let normal = n / n.norm();
        Face {
            v,
            normal,
            offset: normal.dot(&pts[v[0]]),
            nb: [usize::MAX; 3],
            alive: true,
            outside: vec![],
        }
    }
    fn height(&self, p: &Vector3<f64>) -> f64 {
        self.normal.dot(p) - self.offset
    }
}

/// Hull of `pts`; requires every point to be a hull vertex (true for distinct
/// points on a sphere) so that the triangulation can serve as a Delaunay one.
pub fn sphere_hull(pts: &[Vector3<f64>]) -> Result<Hull, HullError> {
    let hull = convex_hull(pts)?;
    let mut seen = vec![false; pts.len()];
    hull.triangles
        .iter()
        .flatten()
        .for_each(|&v| seen[v] = true);
    let missing = seen.iter().filter(|s| !**s).count();
    if missing > 0 {
        return Err(HullError::MissingVertices(missing));
    }
    Ok(hull)
}

/// Convex hull of a 3D point set (interior points are dropped).
pub fn convex_hull(pts: &[Vector3<f64>]) -> Result<Hull, HullError> {
    if pts.len() < 4 {
        return Err(HullError::TooFewPoints(pts.len()));
    }
    let mut faces = initial_tetrahedron(pts)?;
    let tet: Vec<usize> = faces.iter().flat_map(|f| f.v).collect();
    let rest = (0..pts.len()).filter(|i| !tet.contains(i));
    file_points(pts, &mut faces, &[0, 1, 2, 3], rest);
    let mut pending: Vec<usize> = (0..4).collect();
    while let Some(f) = pending.pop() {
        if !faces[f].alive || faces[f].outside.is_empty() {
            continue;
        }
        let apex = farthest_outside(pts, &faces[f]);
        let new_faces = add_point(pts, &mut faces, f, apex)?;
        pending.extend(
            new_faces
                .iter()
                .copied()
                .filter(|&g| !faces[g].outside.is_empty()),
        );
    }
    Ok(compact(faces))
}

fn initial_tetrahedron(pts: &[Vector3<f64>]) -> Result<Vec<Face>, HullError> {
    let a = 0;
    let b = argmax(pts.len(), |i| (pts[i] - pts[a]).norm_squared());
    let ab = pts[b] - pts[a];
    let c = argmax(pts.len(), |i| ab.cross(&(pts[i] - pts[a])).norm_squared());
    let n = ab.cross(&(pts[c] - pts[a]));
    let d = argmax(pts.len(), |i| n.dot(&(pts[i] - pts[a])).abs());
    let vol = n.dot(&(pts[d] - pts[a]));
    if n.norm() < 1e-12 || vol.abs() < 1e-12 {
        return Err(HullError::Degenerate);
    }
    // Orient so that d is below face (a, b, c).
    let (b, c) = if vol > 0.0 { (c, b) } else { (b, c) };
    let tris = [[a, b, c], [a, d, b], [b, d, c], [c, d, a]];
    let mut faces: Vec<Face> = tris.iter().map(|&t| Face::new(pts, t)).collect();
    link_all(&mut faces);
    Ok(faces)
}

fn argmax(n: usize, key: impl Fn(usize) -> f64) -> usize {
    (0..n)
        .max_by(|&i, &j| key(i).total_cmp(&key(j)))
        .unwrap_or(0)
}

/// Neighbour links by matching reversed edges (used for the tetrahedron only).
fn link_all(faces: &mut [Face]) {
    let mut by_edge = HashMap::new();
    for (f, face) in faces.iter().enumerate() {
        for e in 0..3 {
            by_edge.insert((face.v[e], face.v[(e + 1) % 3]), f);
        }
    }
    for face in faces.iter_mut() {
        for e in 0..3 {
            face.nb[e] = by_edge[&(face.v[(e + 1) % 3], face.v[e])];
        }
    }
}

/// Gives each point to the first of `targets` it lies strictly above.
fn file_points(
    pts: &[Vector3<f64>],
    faces: &mut [Face],
    targets: &[usize],
    points: impl Iterator<Item = usize>,
) {
    for p in points {
        if let Some(&f) = targets
            .iter()
            .find(|&&f| faces[f].height(&pts[p]) > PLANE_EPS)
        {
            faces[f].outside.push(p);
        }
    }
}

fn farthest_outside(pts: &[Vector3<f64>], face: &Face) -> usize {
    *face
        .outside
        .iter()
        .max_by(|&&i, &&j| face.height(&pts[i]).total_cmp(&face.height(&pts[j])))
        .expect("non-empty outside set")
}

/// Replaces the cap visible from `apex` by a cone of new faces; returns them.
fn add_point(
    pts: &[Vector3<f64>],
    faces: &mut Vec<Face>,
    start: usize,
    apex: usize,
) -> Result<Vec<usize>, HullError> {
    let p = pts[apex];
    let visible = visible_cap(faces, start, &p);
    // Horizon edges (a -> b) of visible faces whose neighbour is not visible.
    let mut horizon = vec![];
    for &f in &visible {
        for e in 0..3 {
            let g = faces[f].nb[e];
            if !visible.contains(&g) {
                horizon.push((faces[f].v[e], faces[f].v[(e + 1) % 3], g, f));
            }
        }
    }
    let mut by_start = HashMap::with_capacity(horizon.len());
    let mut new_ids = Vec::with_capacity(horizon.len());
    for &(a, b, outer, old) in &horizon {
        let id = faces.len();
        let mut face = Face::new(pts, [a, b, apex]);
        face.nb[0] = outer;
        let slot = faces[outer]
            .nb
            .iter()
            .position(|&x| x == old)
            .ok_or(HullError::BrokenHorizon)?;
        faces[outer].nb[slot] = id;
        faces.push(face);
        if by_start.insert(a, id).is_some() {
            return Err(HullError::BrokenHorizon);
        }
        new_ids.push(id);
    }
    // Face (a, b, apex): edge b -> apex borders the new face starting at b,
    // edge apex -> a borders the new face ending at a.
    let mut by_end = HashMap::with_capacity(horizon.len());
    for &id in &new_ids {
        by_end.insert(faces[id].v[1], id);
    }
    for &id in &new_ids {
        let [a, b, _] = faces[id].v;
        faces[id].nb[1] = *by_start.get(&b).ok_or(HullError::BrokenHorizon)?;
        faces[id].nb[2] = *by_end.get(&a).ok_or(HullError::BrokenHorizon)?;
    }
    let mut orphans = vec![];
    for &f in &visible {
        faces[f].alive = false;
        orphans.append(&mut faces[f].outside);
    }
    file_points(
        pts,
        faces,
        &new_ids,
        orphans.into_iter().filter(|&q| q != apex),
    );
    Ok(new_ids)
}

/// Faces visible from `p`, found by flooding from one known visible face.
fn visible_cap(faces: &[Face], start: usize, p: &Vector3<f64>) -> Vec<usize> {
    let mut visible = vec![start];
    let mut stack = vec![start];
    while let Some(f) = stack.pop() {
        for &g in &faces[f].nb {
            if !visible.contains(&g) && faces[g].height(p) > PLANE_EPS {
                visible.push(g);
                stack.push(g);
            }
        }
    }
    visible
}

/// Drops dead faces and renumbers the neighbour links.
fn compact(faces: Vec<Face>) -> Hull {
    let mut new_id = vec![usize::MAX; faces.len()];
    let mut k = 0;
    for (f, face) in faces.iter().enumerate() {
        if face.alive {
            new_id[f] = k;
            k += 1;
        }
    }
    let alive = faces.iter().filter(|f| f.alive);
    Hull {
        triangles: alive.clone().map(|f| f.v).collect(),
        neighbours: alive.map(|f| f.nb.map(|g| new_id[g])).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::points::{fibonacci_sphere, uniform_sphere};
    use rand::SeedableRng;

    fn check_closed_manifold(h: &Hull, n_vertices: usize) {
        // Euler: a triangulated sphere with V vertices has 2V - 4 faces.
        assert_eq!(h.triangles.len(), 2 * n_vertices - 4);
        for (f, nb) in h.neighbours.iter().enumerate() {
            for (e, &g) in nb.iter().enumerate() {
                let (a, b) = (h.triangles[f][e], h.triangles[f][(e + 1) % 3]);
                let t = h.triangles[g];
                let has_reverse = (0..3).any(|k| t[k] == b && t[(k + 1) % 3] == a);
                assert!(has_reverse, "face {f} edge {e} not matched by {g}");
            }
        }
    }

    #[test]
    fn hull_of_cube_corners_plus_centre() {
        let mut pts = vec![];
        for i in 0..8 {
            pts.push(Vector3::new(
                (i & 1) as f64,
                ((i >> 1) & 1) as f64,
                ((i >> 2) & 1) as f64,
            ));
        }
        pts.push(Vector3::new(0.5, 0.5, 0.5));
        let h = convex_hull(&pts).unwrap();
        assert!(
            h.triangles.iter().flatten().all(|&v| v != 8),
            "centre is interior"
        );
    }

    #[test]
    fn sphere_hulls_are_closed_delaunay_triangulations() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for pts in [
            fibonacci_sphere(300),
            uniform_sphere(300, &mut rng),
            fibonacci_sphere(7),
        ] {
            let h = sphere_hull(&pts).unwrap();
            check_closed_manifold(&h, pts.len());
            // Empty-circumcircle property: no point lies above any face plane.
            for t in &h.triangles {
                let f = Face::new(&pts, *t);
                assert!(f.normal.dot(&pts[t[0]]) > 0.0, "outward orientation");
                assert!(pts.iter().all(|p| f.height(p) < 1e-12));
            }
        }
    }
}
