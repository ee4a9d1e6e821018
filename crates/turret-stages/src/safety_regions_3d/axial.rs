//! The Fig. 6 caption's "the cone and cylinder sets extend infinitely in the
//! axial directions", computed: at heights of 3 to 100 safety radii above and
//! below the turret, the per-axis safety region's edge and the tilt-limit
//! cones' edges are searched (`turret_theory::regions_3d::fig6_search`, no
//! closed form), and drones circling just inside and just outside the searched
//! edge are chased by the time-stepped pan-tilt turret.

use turret_pipeline::prelude::*;
use turret_theory::regions_3d::evasion::{TurretKind, run_evasion};
use turret_theory::regions_3d::fig6_search as fs;

use super::compute::evasion_config;
use super::params::Params;

/// The pan angle at which the region's edge is searched (any; not an axis).
const SEARCH_PAN: f64 = 0.7;

/// The sets at one height.
pub struct AxialHeight {
    /// Height above (> 0) or below (< 0) the turret, m.
    pub height: f64,
    /// `height` over v / omega_pan.
    pub factor: f64,
    /// Searched distance from the pan axis of the per-axis region's edge, m.
    pub region_radius: f64,
    /// Searched half-angle of the cone on this side (about +z above, -z below), deg.
    pub cone_half_angle_deg: f64,
    /// `region_radius` over the reference's (the smallest factor on this side), minus 1.
    pub region_radius_rel_change: f64,
    /// `cone_half_angle_deg` minus the reference's, deg.
    pub cone_change_deg: f64,
}

/// One chase at the searched edge of one height.
pub struct AxialChase {
    pub height: f64,
    /// Chase radius over the searched edge there.
    pub radius_factor: f64,
    pub radius: f64,
    pub escaped: bool,
    pub caught_at: f64,
    pub min_miss_distance: f64,
}

pub struct AxialExtent {
    /// Heights in `axial_height_factors` order, above then below at each.
    pub heights: Vec<AxialHeight>,
    pub chases: Vec<AxialChase>,
}

/// The (region radius, cone half-angle) at the smallest factor on the side
/// of `height` among `heights`: what each height is compared with.
fn reference(heights: &[AxialHeight], height: f64) -> (f64, f64) {
    heights
        .iter()
        .filter(|h| h.height.signum() == height.signum())
        .min_by(|a, b| a.factor.total_cmp(&b.factor))
        .map(|h| (h.region_radius, h.cone_half_angle_deg))
        .expect("every side has a height")
}

pub fn axial_extent(p: &Params, ctx: &ComputeContext) -> AxialExtent {
    let v = p.drone_speed_m_s;
    let (w_pan, w_tilt) = (
        p.pan_rate_deg_s.to_radians(),
        p.tilt_rate_deg_s.to_radians(),
    );
    let (e_min, e_max) = (p.tilt_min_deg.to_radians(), p.tilt_max_deg.to_radians());
    let unit = v / w_pan;
    let dirs = turret_shp::points::fibonacci_sphere(p.n_search_directions);
    let factors: Vec<f64> = p
        .axial_height_factors
        .iter()
        .flat_map(|&f| [f, -f])
        .collect();
    let mut heights = ctx.par_map(&factors, "axial extent searches", |&f| {
        let z = f * unit;
        let region_radius =
            fs::per_axis_region_radius_by_search(v, w_pan, w_tilt, SEARCH_PAN, z, &dirs);
        let edge = fs::cone_edge_by_search(e_min, e_max, z);
        AxialHeight {
            height: z,
            factor: f.abs(),
            region_radius,
            cone_half_angle_deg: edge.atan2(z.abs()).to_degrees(),
            region_radius_rel_change: f64::NAN,
            cone_change_deg: f64::NAN,
        }
    });
    for k in 0..heights.len() {
        let (radius, cone) = reference(&heights, heights[k].height);
        let h = &mut heights[k];
        h.region_radius_rel_change = h.region_radius / radius - 1.0;
        h.cone_change_deg = h.cone_half_angle_deg - cone;
    }
    let points: Vec<(f64, f64, f64)> = heights
        .iter()
        .flat_map(|h| {
            p.axial_chase_radius_factors
                .iter()
                .map(move |&k| (h.height, k, k * h.region_radius))
        })
        .collect();
    let chases = ctx.par_map(
        &points,
        "axial chases",
        |&(height, radius_factor, radius)| {
            let cfg = evasion_config(p, TurretKind::PanTilt, radius, height, p.sweep_horizon_s);
            let run = run_evasion(&cfg);
            AxialChase {
                height,
                radius_factor,
                radius,
                escaped: run.caught_at.is_none(),
                caught_at: run.caught_at.unwrap_or(f64::NAN),
                min_miss_distance: run.min_miss_distance,
            }
        },
    );
    AxialExtent { heights, chases }
}
