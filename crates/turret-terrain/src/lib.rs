//! Terrain masking of radar detection (paper Sec. II, the Fig. 2 inset).
//!
//! A radar on a tower sees a drone only while the straight (refraction-
//! corrected) line between them clears the terrain. This crate computes that
//! on a real elevation model and ties it to the one-drone result:
//!
//! * [`dem`]: the elevation grid and its ESRI ASCII reader (clear errors for
//!   bad files).
//! * [`geodesy`]: the spherical earth, great-circle distance, the local
//!   metric frame, curvature with the effective radius factor k, the radar
//!   horizon.
//! * [`los`]: brute-force line of sight to one target, the reference.
//! * [`viewshed`]: the lowest visible drone height for every DEM cell, hence
//!   a viewshed per drone height.
//! * [`ranges`]: per-azimuth profiles: first-detection range (the drone stays
//!   visible from there all the way in) and farthest visible point.
//! * [`engagement`]: where along each azimuth a drone first detected there
//!   still reaches the turret (radial and tangent regions of Sec. II-A).
//! * [`display`]: hillshade and terrain mesh for the figure and recording.
//! * [`splat`]: SPLAT! file formats (SDF tiles, QTH site, PPM map) and a
//!   runner for its line-of-sight mode, the independent cross-check.
//!
//! Pure computation except [`dem::Dem::read_asc`] and [`splat`].

pub mod dem;
pub mod display;
pub mod engagement;
pub mod geodesy;
pub mod los;
pub mod ranges;
pub mod splat;
#[cfg(test)]
mod testing;
pub mod viewshed;

pub use dem::{Dem, DemError, GridPoint};
pub use geodesy::{Earth, LocalFrame, LonLat};
pub use los::{PlacedSite, Site, TerrainError};
