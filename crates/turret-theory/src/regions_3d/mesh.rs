//! Triangle meshes and wireframes of the Fig. 6 regions, for 3D viewers.
//!
//! The cylinder and cones are infinite; meshes truncate them at a display
//! half-length along the pan axis. All shapes are built about +z through the
//! origin and can be moved with [`TriMesh::rotated`] (the tilted mount).

use nalgebra::{Rotation3, Vector3};
use std::f64::consts::{PI, TAU};

/// An indexed triangle mesh.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriMesh {
    pub vertices: Vec<Vector3<f64>>,
    pub triangles: Vec<[u32; 3]>,
}

/// A set of polylines.
pub type Wireframe = Vec<Vec<Vector3<f64>>>;

impl TriMesh {
    pub fn rotated(&self, r: &Rotation3<f64>) -> Self {
        Self {
            vertices: self.vertices.iter().map(|v| r * v).collect(),
            triangles: self.triangles.clone(),
        }
    }
    /// Outward-facing (for the region) unit normal of triangle `t`.
    pub fn normal(&self, t: usize) -> Vector3<f64> {
        let [a, b, c] = self.triangles[t].map(|i| self.vertices[i as usize]);
        (b - a).cross(&(c - a)).normalize()
    }
    pub fn centroid(&self, t: usize) -> Vector3<f64> {
        let [a, b, c] = self.triangles[t].map(|i| self.vertices[i as usize]);
        (a + b + c) / 3.0
    }
    /// Vertices as `f32` triples (what viewers want).
    pub fn vertices_f32(&self) -> Vec<[f32; 3]> {
        self.vertices
            .iter()
            .map(|v| [v.x as f32, v.y as f32, v.z as f32])
            .collect()
    }
}

/// Rings x segments grid of a surface of revolution about z given by a
/// profile `(radius, z)` at parameter `s` in [0, 1]; quads split in two, wound
/// so that normals point away from the axis.
fn revolve(profile: impl Fn(f64) -> (f64, f64), n_rings: usize, n_around: usize) -> TriMesh {
    let mut mesh = TriMesh::default();
    for i in 0..=n_rings {
        let (r, z) = profile(i as f64 / n_rings as f64);
        for k in 0..n_around {
            let a = TAU * k as f64 / n_around as f64;
            mesh.vertices
                .push(Vector3::new(r * a.cos(), r * a.sin(), z));
        }
    }
    let idx = |i: usize, k: usize| (i * n_around + k % n_around) as u32;
    for i in 0..n_rings {
        for k in 0..n_around {
            let (a, b, c, d) = (idx(i, k), idx(i, k + 1), idx(i + 1, k + 1), idx(i + 1, k));
            mesh.triangles.push([a, b, c]);
            mesh.triangles.push([a, c, d]);
        }
    }
    mesh
}

/// Sphere of `radius` about the origin (Fig. 6A). Poles are degenerate rings.
pub fn sphere_mesh(radius: f64, n_rings: usize, n_around: usize) -> TriMesh {
    // profile from the south pole up, so that the winding faces outward
    revolve(
        |s| {
            let polar = PI * (1.0 - s);
            (radius * polar.sin(), radius * polar.cos())
        },
        n_rings,
        n_around,
    )
}

/// Cylinder about z of `radius`, truncated to `|z| <= half_length` (Fig. 6B).
pub fn cylinder_mesh(radius: f64, half_length: f64, n_rings: usize, n_around: usize) -> TriMesh {
    revolve(
        |s| (radius, -half_length + 2.0 * half_length * s),
        n_rings,
        n_around,
    )
}

/// Cone with apex at the origin about `+z` (`upward`) or `-z`, with the given
/// half-angle from that axis, truncated at axial height `height` (Fig. 6C).
pub fn cone_mesh(
    half_angle: f64,
    height: f64,
    upward: bool,
    n_rings: usize,
    n_around: usize,
) -> TriMesh {
    let t = half_angle.tan();
    if upward {
        revolve(|s| (t * height * s, height * s), n_rings, n_around)
    } else {
        revolve(
            |s| (t * height * (1.0 - s), -height * (1.0 - s)),
            n_rings,
            n_around,
        )
    }
}

/// Rings of a surface of revolution (for wireframes): `n_rings` circles
/// plus `n_meridians` profile lines.
fn revolve_wire(
    profile: impl Fn(f64) -> (f64, f64),
    n_rings: usize,
    n_meridians: usize,
    n_pts: usize,
) -> Wireframe {
    let at = |s: f64, a: f64| {
        let (r, z) = profile(s);
        Vector3::new(r * a.cos(), r * a.sin(), z)
    };
    let mut lines: Wireframe = (0..=n_rings)
        .map(|i| {
            (0..=n_pts)
                .map(|k| at(i as f64 / n_rings as f64, TAU * k as f64 / n_pts as f64))
                .collect()
        })
        .collect();
    lines.extend((0..n_meridians).map(|m| {
        let a = TAU * m as f64 / n_meridians as f64;
        (0..=n_pts)
            .map(|k| at(k as f64 / n_pts as f64, a))
            .collect()
    }));
    lines
}

pub fn sphere_wireframe(radius: f64, n_rings: usize, n_meridians: usize) -> Wireframe {
    revolve_wire(
        |s| {
            let polar = PI * (1.0 - s);
            (radius * polar.sin(), radius * polar.cos())
        },
        n_rings,
        n_meridians,
        48,
    )
}

pub fn cylinder_wireframe(
    radius: f64,
    half_length: f64,
    n_rings: usize,
    n_meridians: usize,
) -> Wireframe {
    revolve_wire(
        |s| (radius, -half_length + 2.0 * half_length * s),
        n_rings,
        n_meridians,
        48,
    )
}

pub fn cone_wireframe(
    half_angle: f64,
    height: f64,
    upward: bool,
    n_rings: usize,
    n_meridians: usize,
) -> Wireframe {
    let t = half_angle.tan();
    let sign = if upward { 1.0 } else { -1.0 };
    revolve_wire(
        |s| (t * height * s, sign * height * s),
        n_rings,
        n_meridians,
        48,
    )
}

/// Rotates every polyline of a wireframe.
pub fn rotate_wireframe(w: &Wireframe, r: &Rotation3<f64>) -> Wireframe {
    w.iter()
        .map(|l| l.iter().map(|v| r * v).collect())
        .collect()
}

/// A schematic pan-tilt turret: a base post along the pan axis and a barrel of
/// `barrel_length` at joint angles (pan, polar tilt). Returned as polylines in
/// the mount frame.
pub fn turret_model(pan: f64, tilt: f64, barrel_length: f64) -> Wireframe {
    let post = vec![
        Vector3::new(0.0, 0.0, -0.5 * barrel_length),
        Vector3::zeros(),
    ];
    let barrel = crate::regions_3d::kinematics::forward(
        &crate::regions_3d::kinematics::JointState::new(pan, tilt, barrel_length),
    );
    let base: Vec<Vector3<f64>> = (0..=24)
        .map(|k| {
            let a = TAU * k as f64 / 24.0;
            Vector3::new(
                0.3 * barrel_length * a.cos(),
                0.3 * barrel_length * a.sin(),
                -0.5 * barrel_length,
            )
        })
        .collect();
    vec![post, vec![Vector3::zeros(), barrel], base]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::regions_3d::regions::{PanTiltCylinder, TiltLimitCones, TiltedMount};

    fn check_indices(m: &TriMesh) {
        assert!(
            m.triangles
                .iter()
                .flatten()
                .all(|&i| (i as usize) < m.vertices.len())
        );
    }

    #[test]
    fn regions_3d_sphere_mesh_on_surface_and_outward() {
        let m = sphere_mesh(2.5, 16, 24);
        check_indices(&m);
        assert!(m.vertices.iter().all(|v| (v.norm() - 2.5).abs() < 1e-12));
        for t in 0..m.triangles.len() {
            let [a, b, c] = m.triangles[t].map(|i| m.vertices[i as usize]);
            if (b - a).cross(&(c - a)).norm() > 1e-12 {
                assert!(m.normal(t).dot(&m.centroid(t)) > 0.0, "triangle {t}");
            }
        }
    }

    #[test]
    fn regions_3d_cylinder_and_cone_meshes_on_boundaries() {
        let cyl = cylinder_mesh(2.49, 10.0, 4, 32);
        check_indices(&cyl);
        assert!(
            cyl.vertices.iter().all(
                |v| (PanTiltCylinder::axial_distance(v) - 2.49).abs() < 1e-12
                    && v.z.abs() <= 10.0 + 1e-12
            )
        );
        for t in 0..cyl.triangles.len() {
            let c = cyl.centroid(t);
            assert!(cyl.normal(t).dot(&Vector3::new(c.x, c.y, 0.0)) > 0.0);
        }
        let cones = TiltLimitCones::from_degrees(-25.0, 85.0);
        let up = cone_mesh(cones.upper_half_angle(), 10.0, true, 4, 32);
        let down = cone_mesh(cones.lower_half_angle(), 10.0, false, 4, 32);
        for v in up.vertices.iter().filter(|v| v.norm() > 1e-9) {
            assert!((TiltLimitCones::elevation(v) - cones.max_elevation).abs() < 1e-12);
        }
        for v in down.vertices.iter().filter(|v| v.norm() > 1e-9) {
            assert!((TiltLimitCones::elevation(v) - cones.min_elevation).abs() < 1e-12);
        }
        // wireframes lie on the same surfaces
        for l in cone_wireframe(cones.lower_half_angle(), 5.0, false, 3, 6) {
            for v in l.iter().filter(|v| v.norm() > 1e-9) {
                assert!((TiltLimitCones::elevation(v) - cones.min_elevation).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn regions_3d_rotated_cylinder_wraps_tilted_axis() {
        let mount = TiltedMount::tilted(&Vector3::y_axis(), 0.6);
        let m = cylinder_mesh(2.0, 8.0, 3, 20).rotated(&mount.rotation);
        let axis = mount.pan_axis().into_inner();
        for v in &m.vertices {
            let off_axis = v - axis * v.dot(&axis);
            assert!((off_axis.norm() - 2.0).abs() < 1e-12);
        }
        let w = rotate_wireframe(&cylinder_wireframe(2.0, 8.0, 2, 4), &mount.rotation);
        assert!(
            w.iter()
                .flatten()
                .all(|v| ((v - axis * v.dot(&axis)).norm() - 2.0).abs() < 1e-12)
        );
    }
}
