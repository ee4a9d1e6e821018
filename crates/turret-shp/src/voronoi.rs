//! Exact spherical Voronoi cells, as the dual of the hull triangulation: the
//! Voronoi vertices are the circumcentres of the Delaunay triangles (the
//! outward face normals, normalised onto the sphere) and each cell's vertices
//! are the triangles around its generator, taken counter-clockwise.
//!
//! Cell area and first moment are exact for polygons bounded by great-circle
//! arcs: the area from the spherical excess of a triangle fan, the moment
//! `M = int_cell x dA = 1/2 sum_edges theta_e n_e` (theta_e the arc angle,
//! n_e the unit normal of its great circle pointing into the cell), which
//! follows from `Laplace_S (e.x) = -2 e.x` and the divergence theorem.

use crate::hull::{Hull, HullError, sphere_hull};
use nalgebra::Vector3;

/// One cell: its generator and its vertices, counter-clockwise seen from outside.
#[derive(Debug, Clone)]
pub struct Cell {
    pub generator: Vector3<f64>,
    pub vertices: Vec<Vector3<f64>>,
}

impl Cell {
    /// Area of the cell (sum of the excesses of the fan from the generator).
    pub fn area(&self) -> f64 {
        let g = &self.generator;
        self.edges()
            .map(|(a, b)| {
                let num = g.dot(&a.cross(b));
                let den = 1.0 + g.dot(a) + a.dot(b) + b.dot(g);
                2.0 * num.atan2(den)
            })
            .sum()
    }

    /// First moment `int_cell x dA`; its direction is the cell's centroid on the sphere.
    pub fn moment(&self) -> Vector3<f64> {
        self.edges()
            .map(|(a, b)| {
                let n = a.cross(b);
                let theta = n.norm().atan2(a.dot(b));
                n.normalize() * (0.5 * theta)
            })
            .sum()
    }

    /// Lloyd energy of the cell, `int_cell |x - z|^2 dA = 2 A - 2 z.M`.
    pub fn energy(&self) -> f64 {
        2.0 * self.area() - 2.0 * self.generator.dot(&self.moment())
    }

    fn edges(&self) -> impl Iterator<Item = (&Vector3<f64>, &Vector3<f64>)> {
        let m = self.vertices.len();
        (0..m).map(move |k| (&self.vertices[k], &self.vertices[(k + 1) % m]))
    }
}

/// The circumcentre on the sphere of each Delaunay triangle of `hull`: the
/// Voronoi vertices.
fn circumcentres(pts: &[Vector3<f64>], hull: &Hull) -> Vec<Vector3<f64>> {
    hull.triangles
        .iter()
        .map(|t| {
            (pts[t[1]] - pts[t[0]])
                .cross(&(pts[t[2]] - pts[t[0]]))
                .normalize()
        })
        .collect()
}

/// Voronoi cells of distinct unit vectors (at least 4), one per point, in order.
pub fn spherical_voronoi(pts: &[Vector3<f64>]) -> Result<Vec<Cell>, HullError> {
    let hull = sphere_hull(pts)?;
    let centres = circumcentres(pts, &hull);
    let rings = vertex_rings(&hull, pts.len());
    Ok(rings
        .into_iter()
        .enumerate()
        .map(|(i, ring)| Cell {
            generator: pts[i],
            vertices: ring.iter().map(|&f| centres[f]).collect(),
        })
        .collect())
}

/// First moment `M_i = int_{V_i} x dA` of every Voronoi cell, straight from
/// the Delaunay triangulation `hull` of `pts` (no cells built): each Voronoi
/// edge, between the circumcentres of the two triangles on a Delaunay edge
/// (a, b), adds `theta n / 2` to the cell on one side and subtracts it from
/// the other (see [`Cell::moment`]); so each edge costs one `atan2`.
pub fn cell_moments(pts: &[Vector3<f64>], hull: &Hull) -> Vec<Vector3<f64>> {
    let centres = circumcentres(pts, hull);
    let mut m = vec![Vector3::zeros(); pts.len()];
    for (f, t) in hull.triangles.iter().enumerate() {
        for e in 0..3 {
            let g = hull.neighbours[f][e];
            if g < f {
                continue;
            }
            // Around t[e] the ring runs from g to f, around t[e + 1] back.
            let n = centres[g].cross(&centres[f]);
            let norm = n.norm();
            if norm == 0.0 {
                continue;
            }
            let theta = norm.atan2(centres[g].dot(&centres[f]));
            let half = n * (0.5 * theta / norm);
            m[t[e]] += half;
            m[t[(e + 1) % 3]] -= half;
        }
    }
    m
}

/// For each vertex, its incident triangles in counter-clockwise order.
fn vertex_rings(hull: &Hull, n: usize) -> Vec<Vec<usize>> {
    let mut first = vec![usize::MAX; n];
    for (f, t) in hull.triangles.iter().enumerate() {
        t.iter().for_each(|&v| first[v] = f);
    }
    (0..n)
        .map(|v| {
            let mut ring = vec![first[v]];
            loop {
                let f = *ring.last().unwrap();
                let k = hull.triangles[f].iter().position(|&x| x == v).unwrap();
                // In a CCW triangle (v, x, y) the next triangle CCW about v is
                // across the edge y -> v, which is edge (k + 2) mod 3.
                let next = hull.neighbours[f][(k + 2) % 3];
                if next == ring[0] {
                    break ring;
                }
                ring.push(next);
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::points::{fibonacci_sphere, uniform_sphere};
    use rand::SeedableRng;

    #[test]
    fn cells_tile_the_sphere_and_moments_cancel() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for pts in [fibonacci_sphere(200), uniform_sphere(200, &mut rng)] {
            let cells = spherical_voronoi(&pts).unwrap();
            let area: f64 = cells.iter().map(Cell::area).sum();
            assert!(
                (area - 4.0 * std::f64::consts::PI).abs() < 1e-9,
                "area {area}"
            );
            // int_S x dA = 0 over the whole sphere.
            let m: Vector3<f64> = cells.iter().map(Cell::moment).sum();
            assert!(m.norm() < 1e-9, "moment {m}");
            assert!(cells.iter().all(|c| c.area() > 0.0));
        }
    }

    #[test]
    fn moments_from_the_triangulation_match_the_cells() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for pts in [fibonacci_sphere(150), uniform_sphere(150, &mut rng)] {
            let cells = spherical_voronoi(&pts).unwrap();
            let fast = cell_moments(&pts, &sphere_hull(&pts).unwrap());
            for (c, m) in cells.iter().zip(&fast) {
                assert!((c.moment() - m).norm() < 1e-13, "{} vs {m}", c.moment());
            }
        }
    }

    #[test]
    fn cell_moment_matches_monte_carlo() {
        // Independent check of the closed-form moment: sample the sphere and
        // assign samples to their nearest generator.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let pts = uniform_sphere(12, &mut rng);
        let cells = spherical_voronoi(&pts).unwrap();
        let samples = uniform_sphere(200_000, &mut rng);
        let mut mc = vec![Vector3::zeros(); pts.len()];
        let mut count = vec![0usize; pts.len()];
        for s in &samples {
            let i = (0..pts.len())
                .max_by(|&a, &b| pts[a].dot(s).total_cmp(&pts[b].dot(s)))
                .unwrap();
            mc[i] += s;
            count[i] += 1;
        }
        let w = 4.0 * std::f64::consts::PI / samples.len() as f64;
        for i in 0..pts.len() {
            let exact = cells[i].moment();
            assert!(
                (mc[i] * w - exact).norm() < 0.02,
                "cell {i}: {} vs {}",
                mc[i] * w,
                exact
            );
            let area_mc = count[i] as f64 * w;
            assert!((area_mc - cells[i].area()).abs() < 0.02);
        }
    }
}
