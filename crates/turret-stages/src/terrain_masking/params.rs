//! Params of `pipelines/terrain-masking.toml`, the rules they must satisfy,
//! and the files they name (the DEM, the SPLAT! program), read before any
//! stage runs.

use std::path::Path;
use std::sync::Arc;

use sha2::{Digest, Sha256};
use turret_pipeline::prelude::*;
use turret_terrain::{Dem, LonLat, PlacedSite, Site};

/// Upper bounds on the counts: beyond them a run is a typo, not a study.
const MAX_HEIGHTS: usize = 16;
const MAX_AZIMUTHS: usize = 3600;
const MAX_FIGURE_PIXELS: usize = 4000;
const MAX_BRUTE_CELLS: usize = 100_000;
/// A drone or antenna higher than this is not flying nap-of-the-earth.
const MAX_HEIGHT_M: f64 = 10_000.0;

/// Whether to run the SPLAT! cross-check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SplatMode {
    /// Run it when `splat_program` is on PATH; otherwise record "not run".
    Auto,
    /// Run it; a missing program is bad input.
    Required,
    /// Do not run it (the agreement claim is recorded as not run).
    Off,
}

/// Parameters of `pipelines/terrain-masking.toml` (see the comments there).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// ESRI ASCII grid, relative to the repo root.
    pub dem: String,
    pub site_lon_deg: f64,
    pub site_lat_deg: f64,
    /// Antenna above the ground at the site (the paper's 9 m tower).
    pub antenna_height_m: f64,
    /// Drone heights above the ground beneath it, one viewshed each.
    pub drone_heights_m: Vec<f64>,
    /// The drone height the masking claim is judged at (one of `drone_heights_m`).
    pub claim_height_m: f64,
    /// Effective earth radius factor (4/3: standard refraction).
    pub k: f64,
    /// Azimuths, evenly spaced from north, of the per-azimuth ranges.
    pub n_azimuths: usize,
    /// Random cells of the brute-force line-of-sight check of the viewshed.
    pub brute_force_cells: usize,
    pub turret_rate_deg_s: f64,
    pub drone_speed_m_s: f64,
    /// Compass direction the turret aims at.
    pub aim_deg: f64,
    pub splat: SplatMode,
    pub splat_program: String,
    /// Elevation of SDF posts outside the DEM.
    pub splat_fill_m: i32,
    /// Width of the figure's map in pixels.
    pub figure_pixels: usize,
    /// Every `mesh_stride`-th post becomes a vertex of the recording's mesh.
    pub mesh_stride: usize,
    /// What the named files held; filled by [`load_inputs`], not in the TOML.
    #[serde(skip_deserializing)]
    pub inputs: Inputs,
}

/// The DEM and the SPLAT! program as found when the stage was prepared.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Inputs {
    /// SHA-256 of the DEM file, so the hash and manifest follow its content.
    pub dem_sha256: String,
    /// `Some(version)` when the cross-check runs, else why it does not.
    pub splat: SplatAvailability,
    #[serde(skip)]
    pub grid: Option<Arc<Dem>>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SplatAvailability {
    Version(String),
    NotRun(String),
}

impl Default for SplatAvailability {
    fn default() -> Self {
        SplatAvailability::NotRun("inputs not loaded".into())
    }
}

impl Params {
    pub fn site(&self) -> Site {
        Site::new(
            LonLat::new(self.site_lon_deg, self.site_lat_deg),
            self.antenna_height_m,
        )
    }

    /// The DEM read by [`load_inputs`].
    pub fn grid(&self) -> anyhow::Result<&Dem> {
        self.inputs
            .grid
            .as_deref()
            .ok_or_else(|| anyhow::anyhow!("the DEM was not loaded (load_inputs not called)"))
    }
}

fn ensure_height(field: &str, h: f64) -> Result<(), Invalid> {
    ensure_range(field, h, 0.0, MAX_HEIGHT_M)
}

fn ensure_at_most(field: &str, n: usize, max: usize) -> Result<(), Invalid> {
    if n <= max {
        Ok(())
    } else {
        Err(Invalid::new(
            field,
            format!("must be at most {max}, got {n}"),
        ))
    }
}

impl Validate for Params {
    fn validate(&self) -> Result<(), Invalid> {
        if self.dem.trim().is_empty() {
            return Err(Invalid::new("dem", "must name a DEM file"));
        }
        ensure_range("site_lon_deg", self.site_lon_deg, -180.0, 180.0)?;
        ensure_range("site_lat_deg", self.site_lat_deg, -90.0, 90.0)?;
        ensure_height("antenna_height_m", self.antenna_height_m)?;
        ensure_nonempty("drone_heights_m", &self.drone_heights_m)?;
        ensure_at_most("drone_heights_m", self.drone_heights_m.len(), MAX_HEIGHTS)?;
        for (i, &h) in self.drone_heights_m.iter().enumerate() {
            ensure_height(&format!("drone_heights_m[{i}]"), h)?;
        }
        if !self.drone_heights_m.contains(&self.claim_height_m) {
            return Err(Invalid::new(
                "claim_height_m",
                format!(
                    "must be one of drone_heights_m {:?}, got {}",
                    self.drone_heights_m, self.claim_height_m
                ),
            ));
        }
        ensure_range("k", self.k, 0.5, 10.0)?;
        ensure_at_least("n_azimuths", self.n_azimuths, 4)?;
        ensure_at_most("n_azimuths", self.n_azimuths, MAX_AZIMUTHS)?;
        ensure_at_least("brute_force_cells", self.brute_force_cells, 1)?;
        ensure_at_most("brute_force_cells", self.brute_force_cells, MAX_BRUTE_CELLS)?;
        ensure_positive("turret_rate_deg_s", self.turret_rate_deg_s)?;
        ensure_positive("drone_speed_m_s", self.drone_speed_m_s)?;
        ensure_range("aim_deg", self.aim_deg, 0.0, 360.0)?;
        if self.splat_program.trim().is_empty() {
            return Err(Invalid::new("splat_program", "must name a program"));
        }
        ensure_at_least("figure_pixels", self.figure_pixels, 200)?;
        ensure_at_most("figure_pixels", self.figure_pixels, MAX_FIGURE_PIXELS)?;
        ensure_at_least("mesh_stride", self.mesh_stride, 1)?;
        ensure_at_most("mesh_stride", self.mesh_stride, 64)
    }
}

/// Reads the DEM (relative to `root`), places the site on it, and finds
/// SPLAT! as the `splat` mode asks. Each failure names its field.
pub fn load_inputs(p: &mut Params, root: &Path) -> Result<(), Invalid> {
    let path = root.join(&p.dem);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| Invalid::new("dem", format!("{}: cannot read: {e}", path.display())))?;
    let dem = Dem::parse_asc(&text, &path).map_err(|e| Invalid::new("dem", e.to_string()))?;
    PlacedSite::new(&dem, p.site()).map_err(|e| {
        Invalid::new(
            "site_lon_deg",
            format!("{e} (site_lon_deg, site_lat_deg; DEM {})", path.display()),
        )
    })?;
    let digest = Sha256::digest(text.as_bytes());
    p.inputs = Inputs {
        dem_sha256: digest.iter().map(|b| format!("{b:02x}")).collect(),
        splat: splat_availability(p)?,
        grid: Some(Arc::new(dem)),
    };
    Ok(())
}

fn splat_availability(p: &Params) -> Result<SplatAvailability, Invalid> {
    if p.splat == SplatMode::Off {
        return Ok(SplatAvailability::NotRun("not run: splat = \"off\"".into()));
    }
    match turret_terrain::splat::version(&p.splat_program) {
        Ok(v) => Ok(SplatAvailability::Version(v)),
        Err(e) if p.splat == SplatMode::Required => Err(Invalid::new(
            "splat",
            format!("is \"required\" but {e} (tools/splat-install.sh installs it)"),
        )),
        Err(_) => Ok(SplatAvailability::NotRun(format!(
            "not run: {} not installed",
            p.splat_program
        ))),
    }
}
