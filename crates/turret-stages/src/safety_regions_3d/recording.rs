//! The rerun recording: one top-level entity per Fig. 6 panel (meshes and
//! wireframes around a schematic turret) and the evasion runs on `time`.

use super::compute::Results;
use super::params::Params;
use nalgebra::{Rotation3, Vector3};
use rerun::blueprint::{Grid, Spatial3DView, Tabs, TimeSeriesView};
use turret_pipeline::prelude::*;
use turret_theory::regions_3d::mesh::{
    TriMesh, Wireframe, cone_mesh, cone_wireframe, cylinder_mesh, cylinder_wireframe,
    rotate_wireframe, sphere_mesh, sphere_wireframe, turret_model,
};

const RED: [u8; 4] = [220, 50, 40, 90];
const BLUE: [u8; 4] = [40, 90, 220, 90];

fn f32s(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

fn strips(w: &Wireframe) -> Vec<Vec<[f32; 3]>> {
    w.iter().map(|l| l.iter().map(f32s).collect()).collect()
}

fn log_mesh(
    rec: &rerun::RecordingStream,
    path: &str,
    m: &TriMesh,
    rgba: [u8; 4],
) -> anyhow::Result<()> {
    let tris: Vec<[u32; 3]> = m.triangles.clone();
    let color = rerun::Rgba32::from_unmultiplied_rgba(rgba[0], rgba[1], rgba[2], rgba[3]);
    rec.log_static(
        path,
        &rerun::Mesh3D::new(m.vertices_f32())
            .with_triangle_indices(tris)
            .with_albedo_factor(color),
    )?;
    Ok(())
}

fn log_wire(
    rec: &rerun::RecordingStream,
    path: &str,
    w: &Wireframe,
    rgb: [u8; 3],
    radius: f32,
) -> anyhow::Result<()> {
    rec.log_static(
        path,
        &rerun::LineStrips3D::new(strips(w))
            .with_colors([rerun::Color::from_rgb(rgb[0], rgb[1], rgb[2])])
            .with_radii([radius]),
    )?;
    Ok(())
}

fn log_turret(
    rec: &rerun::RecordingStream,
    panel: &str,
    rot: &Rotation3<f64>,
    tilt: f64,
) -> anyhow::Result<()> {
    let model = rotate_wireframe(&turret_model(0.0, tilt, 1.5), rot);
    log_wire(rec, &format!("{panel}/turret"), &model, [30, 30, 30], 0.05)
}

pub(super) fn record(p: &Params, res: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    let (r, runs) = (&res.regions, &res.runs);
    let rec = out.recording()?;
    let len = p.display_half_length_m;
    let id = Rotation3::identity();
    let elevated = std::f64::consts::FRAC_PI_2 - 30f64.to_radians(); // barrel 30 deg above horizontal

    // A: geodesic sphere
    log_mesh(
        rec,
        "fig6a_sphere/sphere",
        &sphere_mesh(r.sphere.radius, 24, 48),
        RED,
    )?;
    log_wire(
        rec,
        "fig6a_sphere/sphere_wire",
        &sphere_wireframe(r.sphere.radius, 8, 12),
        [160, 30, 30],
        0.01,
    )?;
    log_turret(rec, "fig6a_sphere", &id, elevated)?;

    // B: pan-tilt cylinder (and the tilt sphere inside it)
    let cyl = cylinder_mesh(r.cylinder.pan_radius, len, 8, 48);
    let cyl_wire = cylinder_wireframe(r.cylinder.pan_radius, len, 10, 12);
    log_mesh(rec, "fig6b_cylinder/cylinder", &cyl, RED)?;
    log_wire(
        rec,
        "fig6b_cylinder/cylinder_wire",
        &cyl_wire,
        [160, 30, 30],
        0.01,
    )?;
    log_wire(
        rec,
        "fig6b_cylinder/tilt_sphere",
        &sphere_wireframe(r.cylinder.tilt_radius, 6, 8),
        [120, 60, 60],
        0.008,
    )?;
    log_turret(rec, "fig6b_cylinder", &id, elevated)?;

    // C: tilt-limit cones, with the cylinder for reference
    let up = cone_mesh(r.cones.upper_half_angle(), len, true, 4, 48);
    let down = cone_mesh(r.cones.lower_half_angle(), len, false, 4, 48);
    log_mesh(rec, "fig6c_cones/upper_cone", &up, BLUE)?;
    log_mesh(rec, "fig6c_cones/lower_cone", &down, BLUE)?;
    log_wire(
        rec,
        "fig6c_cones/cone_wire",
        &cone_wireframe(r.cones.lower_half_angle(), len, false, 6, 12),
        [30, 60, 160],
        0.01,
    )?;
    log_wire(
        rec,
        "fig6c_cones/cylinder_wire",
        &cyl_wire,
        [160, 30, 30],
        0.008,
    )?;
    log_turret(rec, "fig6c_cones", &id, elevated)?;

    // D: the same turret, cylinder and cones on a tilted mount
    let rot = r.mount.rotation;
    log_mesh(rec, "fig6d_tilted_mount/cylinder", &cyl.rotated(&rot), RED)?;
    log_mesh(
        rec,
        "fig6d_tilted_mount/upper_cone",
        &up.rotated(&rot),
        BLUE,
    )?;
    log_mesh(
        rec,
        "fig6d_tilted_mount/lower_cone",
        &down.rotated(&rot),
        BLUE,
    )?;
    let axis = r.mount.pan_axis().into_inner() * len;
    log_wire(
        rec,
        "fig6d_tilted_mount/singular_axis",
        &vec![vec![-axis, axis]],
        [0, 0, 0],
        0.02,
    )?;
    log_wire(
        rec,
        "fig6d_tilted_mount/world_z",
        &vec![vec![Vector3::z() * -len, Vector3::z() * len]],
        [150, 150, 150],
        0.01,
    )?;
    log_turret(rec, "fig6d_tilted_mount", &rot, elevated)?;

    // Evasion: the cylinder for context, then each run on the time timeline.
    log_wire(
        rec,
        "evasion/cylinder",
        &cylinder_wireframe(r.cylinder.pan_radius, p.drone_height_m * 1.2, 6, 12),
        [160, 30, 30],
        0.01,
    )?;
    for nr in runs {
        let base = format!("evasion/{}", nr.name);
        let circle: Vec<[f32; 3]> = (0..=96)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 96.0;
                [
                    (nr.cfg.drone_radius * a.cos()) as f32,
                    (nr.cfg.drone_radius * a.sin()) as f32,
                    nr.cfg.drone_height as f32,
                ]
            })
            .collect();
        rec.log_static(
            format!("{base}/drone_circle"),
            &rerun::LineStrips3D::new([circle]).with_radii([0.01f32]),
        )?;
        for s in &nr.run.trace {
            rec.set_duration_secs("time", s.t);
            let range = s.drone.norm() * 1.1;
            rec.log(
                format!("{base}/drone"),
                &rerun::Points3D::new([f32s(&s.drone)]).with_radii([0.15f32]),
            )?;
            rec.log(
                format!("{base}/barrel"),
                &rerun::LineStrips3D::new([vec![[0.0f32; 3], f32s(&(s.aim * range))]])
                    .with_radii([0.03f32]),
            )?;
            rec.log(
                format!("evasion_miss_distance/{}", nr.name),
                &rerun::Scalars::single(s.miss_distance),
            )?;
        }
    }
    rec.reset_time();
    // One view per Fig. 6 panel, then the evasion run with its miss distance.
    let panels = [
        ("fig6a_sphere", "Fig. 6A: geodesic rate, sphere"),
        ("fig6b_cylinder", "Fig. 6B: pan/tilt rates, cylinder"),
        ("fig6c_cones", "Fig. 6C: tilt-limit cones"),
        ("fig6d_tilted_mount", "Fig. 6D: tilted mount"),
    ];
    let fig6 =
        Grid::new(panels.map(|(origin, name)| Spatial3DView::new(name).with_origin(origin).into()))
            .with_grid_columns(2)
            .with_name("Fig. 6");
    let evasion = Grid::new([
        Spatial3DView::new("Evasion: drones circling the pan axis")
            .with_origin("evasion")
            .into(),
        TimeSeriesView::new("Miss distance (m)")
            .with_origin("evasion_miss_distance")
            .into(),
    ])
    .with_name("Evasion");
    out.blueprint(Tabs::new([fig6.into(), evasion.into()]))?;
    Ok(())
}
