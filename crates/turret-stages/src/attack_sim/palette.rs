//! The formation colours every attack-sim figure shares (the Fig. 9
//! analogues and `fig-scaling`).

use plotters::style::{BLACK, RGBColor};
use turret_sim::Formation;

/// The colour of a formation in every attack-sim figure: the paper draws
/// the cylinder black; the others get distinct colours.
pub fn formation_colour(f: Formation) -> RGBColor {
    match f {
        Formation::Cylinder => BLACK,
        Formation::HalfCylinder => RGBColor(31, 119, 180),
        Formation::Plane => RGBColor(214, 39, 40),
    }
}
