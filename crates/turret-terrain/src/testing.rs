//! Shared helpers of the unit tests.

use crate::geodesy::Earth;

/// Three arc-seconds in degrees: the Jacksboro DEM's and SPLAT!'s posting.
pub const ARCSEC3: f64 = 1.0 / 1200.0;

/// The standard 4/3 earth.
pub fn earth() -> Earth {
    Earth::new(Earth::STANDARD_K).unwrap()
}
