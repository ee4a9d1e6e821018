//! Figures, one module each: the two 200-point sets with their Voronoi cells
//! (like Fig. 7), path length vs n with the sqrt(n) fit and the NN excess
//! (like Fig. 8), and the figures of the claims added since: the growth law
//! on log-log axes with each slope's bootstrap interval (`sqrt-fit`,
//! `nn-sqrt-fit`, `sqrt-3d-pan-tilt`), and the SHP through caps of the sphere
//! against the whole sphere (`confined-shorter`). All of them draw the
//! stage's results as computed; none solves anything.

mod confined;
pub(super) mod growth_law;
mod lengths;
mod point_sets;

use plotters::prelude::*;
use turret_pipeline::prelude::*;

use super::compute::Results;
use super::params::{Params, PointSet};

pub fn draw(p: &Params, r: &Results, out: &mut Outputs) -> anyhow::Result<()> {
    let panels: Vec<point_sets::SpherePanel> = r
        .figure_sets
        .iter()
        .map(|f| point_sets::SpherePanel {
            title: format!("{} points, {}", p.figure_n, set_label(f.set)),
            points: &f.points,
            cells: &f.cells,
        })
        .collect();
    out.figure(
        "fig-point-sets",
        (700 * panels.len() as u32, 720),
        &point_sets::PointSetsFigure { panels },
    )?;
    out.figure(
        "fig-nn-vs-shp",
        (1000, 1000),
        &lengths::LengthsFigure {
            rows: &r.rows,
            fits: &r.fits,
            proven_up_to: r.proven_up_to,
            p,
        },
    )?;
    out.figure(
        "fig-growth-law",
        (1000, 1000),
        &growth_law::GrowthLawFigure::of(r),
    )?;
    out.figure(
        "fig-confined-shorter",
        (1000, 900),
        &confined::ConfinedFigure { caps: &r.caps },
    )
}

fn set_label(set: PointSet) -> &'static str {
    match set {
        PointSet::Fibonacci => "Fibonacci spiral",
        PointSet::Lloyd => "random + Lloyd",
    }
}

/// The colour of the whole sphere's SHP and of the k-th cap's (cap
/// fractions in params order), shared by `fig-confined-shorter` and the
/// recording so the two read alike.
pub(super) const SPHERE_RGB: [u8; 3] = [30, 80, 220];
pub(super) fn cap_rgb(k: usize) -> [u8; 3] {
    const PALETTE: [[u8; 3]; 4] = [
        [200, 60, 140],
        [220, 120, 20],
        [40, 150, 90],
        [110, 80, 190],
    ];
    PALETTE[k % PALETTE.len()]
}

/// The colour of a path family, shared by the figures that show it.
fn colour(set: PointSet, path: &str) -> RGBColor {
    match (set, path) {
        (PointSet::Fibonacci, "shp") => RGBColor(30, 80, 220),
        (PointSet::Fibonacci, _) => RGBColor(20, 160, 60),
        (PointSet::Lloyd, "shp") => RGBColor(140, 170, 240),
        (PointSet::Lloyd, _) => RGBColor(140, 210, 150),
    }
}
