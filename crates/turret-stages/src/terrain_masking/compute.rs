//! Everything `terrain-masking` computes: the viewshed from the tower, the
//! summary and radar horizon per drone height, the per-azimuth detection
//! ranges and their one-drone verdicts, a brute-force line-of-sight check of
//! the viewshed on random cells, and the SPLAT! comparison; plus the
//! hillshade and mesh the figure and recording draw.

use rand::RngExt;
use turret_pipeline::prelude::*;
use turret_terrain::display::{TerrainMesh, hillshade, terrain_mesh};
use turret_terrain::engagement::{AzimuthEngagement, TurretDrone, engage};
use turret_terrain::los::line_of_sight;
use turret_terrain::ranges::{AzimuthProfile, DetectionRanges, azimuth_profile, azimuths};
use turret_terrain::splat::{
    Agreement, OffEdge, Pixel, SplatJob, compare, explain_off_edge, pixels_on_dem,
    visibility_on_dem,
};
use turret_terrain::viewshed::{Viewshed, ViewshedSummary};
use turret_terrain::{Dem, Earth, LocalFrame, PlacedSite};

use super::params::{Params, SplatAvailability};

/// Light for the hillshade: the cartographers' north-west, 45 degrees up.
const LIGHT_AZIMUTH_DEG: f64 = 315.0;
const LIGHT_ALTITUDE_DEG: f64 = 45.0;
/// Great-circle sampling step of the brute-force check (m).
const BRUTE_STEP_M: f64 = 5.0;
/// SPLAT! map pixels within this many cells of the site may be its marker.
const MARKER_RADIUS_CELLS: usize = 30;

pub struct Results {
    pub site: PlacedSite,
    pub earth: Earth,
    pub turret: TurretDrone,
    /// DEM cell size in arc-seconds (the resolution the verdicts are about).
    pub cell_arcsec: f64,
    pub viewshed: Viewshed,
    pub heights: Vec<HeightResult>,
    pub brute: BruteCheck,
    pub splat: SplatOutcome,
    /// Hillshade in [0, 1] per cell, row-major (the figure's base map).
    pub hillshade: Vec<f64>,
    /// Terrain around the site in local metres (east, north, elevation).
    pub mesh: TerrainMesh,
}

/// What one drone height sees.
pub struct HeightResult {
    pub height_m: f64,
    pub summary: ViewshedSummary,
    /// Smooth-earth radar horizon between antenna and drone (no DEM cap).
    pub radar_horizon_m: f64,
    pub ranges: Vec<DetectionRanges>,
    pub engagements: Vec<AzimuthEngagement>,
}

/// The viewshed against brute-force great-circle line of sight on random cells.
pub struct BruteCheck {
    pub cells: usize,
    pub step_m: f64,
    /// Per drone height: cells whose verdict differs.
    pub disagreements: Vec<usize>,
    /// Largest |threshold difference| over the sample (m), ignoring cells
    /// with no terrain in between (both `-inf`).
    pub max_threshold_diff_m: f64,
}

pub enum SplatOutcome {
    NotRun(String),
    Ran {
        version: String,
        heights: Vec<SplatHeight>,
    },
}

/// The SPLAT! comparison for one receiver height.
pub struct SplatHeight {
    pub height_m: f64,
    pub agreement: Agreement,
    pub off_edge: OffEdge,
    /// Cells without a verdict because SPLAT!'s red site marker or label covers them.
    pub no_verdict_marker: usize,
    /// Cells without a verdict anywhere else (a colour we cannot read, off the map).
    pub no_verdict_other: usize,
}

impl SplatHeight {
    /// The criterion declared in the TOML before the first comparison.
    pub fn meets_criterion(&self) -> [bool; 3] {
        let a = &self.agreement;
        [
            a.fraction() >= 0.95,
            a.edge_fraction() >= 0.90,
            a.unclassified() as f64 <= 0.001 * a.cells as f64,
        ]
    }
}

pub fn compute(p: &Params, ctx: &ComputeContext) -> anyhow::Result<Results> {
    let dem = p.grid()?;
    let earth = Earth::new(p.k)?;
    let site = PlacedSite::new(dem, p.site())?;
    let turret = TurretDrone {
        turret_rate_deg_s: p.turret_rate_deg_s,
        drone_speed_m_s: p.drone_speed_m_s,
    };
    let viewshed = Viewshed::compute(dem, &earth, &site);
    let profiles: Vec<AzimuthProfile> = ctx.par_map(&azimuths(p.n_azimuths), "azimuths", |&az| {
        azimuth_profile(dem, &earth, &site, az)
    });
    let heights = p
        .drone_heights_m
        .iter()
        .map(|&h| height_result(p, &earth, &turret, &viewshed, &profiles, h))
        .collect();
    let brute = brute_check(p, dem, &earth, &site, &viewshed, ctx);
    // The brute-force rays are the independent check of the exact horizon:
    // more than 1 % of sampled cells disagreeing is a defect, not a result
    // (the bound of the crate's own synthetic-terrain test).
    for (h, &n) in p.drone_heights_m.iter().zip(&brute.disagreements) {
        anyhow::ensure!(
            n as f64 <= 0.01 * brute.cells as f64,
            "terrain-masking cross-check failed: at {h} m, {n} of {} sampled cells disagree with brute-force line of sight",
            brute.cells
        );
    }
    let splat = run_splat(p, dem, &earth, &site, &viewshed, ctx)?;
    let frame = LocalFrame::new(site.site.position);
    Ok(Results {
        hillshade: hillshade(dem, LIGHT_AZIMUTH_DEG, LIGHT_ALTITUDE_DEG),
        mesh: terrain_mesh(dem, &frame, p.mesh_stride),
        cell_arcsec: dem.cellsize_deg() * 3600.0,
        site,
        earth,
        turret,
        viewshed,
        heights,
        brute,
        splat,
    })
}

fn height_result(
    p: &Params,
    earth: &Earth,
    turret: &TurretDrone,
    viewshed: &Viewshed,
    profiles: &[AzimuthProfile],
    h: f64,
) -> HeightResult {
    let ranges: Vec<DetectionRanges> = profiles.iter().map(|pr| pr.ranges(h)).collect();
    HeightResult {
        height_m: h,
        summary: viewshed.summary(h),
        radar_horizon_m: earth.radar_horizon_m(p.antenna_height_m, h),
        engagements: engage(&ranges, p.aim_deg, turret, earth, p.antenna_height_m),
        ranges,
    }
}

/// Brute-force line of sight (the great circle sampled every
/// [`BRUTE_STEP_M`]) to `n` seeded random cells, against the viewshed.
fn brute_check(
    p: &Params,
    dem: &Dem,
    earth: &Earth,
    site: &PlacedSite,
    viewshed: &Viewshed,
    ctx: &ComputeContext,
) -> BruteCheck {
    let mut rng = ctx.rng(0);
    let n = p.brute_force_cells;
    let cells: Vec<(usize, usize)> = (0..n)
        .map(|_| {
            (
                rng.random_range(0..dem.nrows()),
                rng.random_range(0..dem.ncols()),
            )
        })
        .collect();
    let thresholds = ctx.par_map(&cells, "brute-force rays", |&(r, c)| {
        let s = line_of_sight(dem, earth, site, dem.cell_centre(r, c), 0.0, BRUTE_STEP_M);
        (viewshed.min_height_m(r, c), s.min_visible_height_m)
    });
    let disagreements = p
        .drone_heights_m
        .iter()
        .map(|&h| {
            thresholds
                .iter()
                .filter(|&&(ours, brute)| (h >= ours) != (h >= brute))
                .count()
        })
        .collect();
    let max_threshold_diff_m = thresholds
        .iter()
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    BruteCheck {
        cells: n,
        step_m: BRUTE_STEP_M,
        disagreements,
        max_threshold_diff_m,
    }
}

/// Runs SPLAT! in line-of-sight mode for every drone height (when it is
/// available) and compares its map with our viewshed cell by cell.
fn run_splat(
    p: &Params,
    dem: &Dem,
    earth: &Earth,
    site: &PlacedSite,
    viewshed: &Viewshed,
    ctx: &ComputeContext,
) -> anyhow::Result<SplatOutcome> {
    let version = match &p.inputs.splat {
        SplatAvailability::NotRun(why) => return Ok(SplatOutcome::NotRun(why.clone())),
        SplatAvailability::Version(v) => v.clone(),
    };
    let dir = tempfile::tempdir().context("SPLAT! work dir")?;
    let job = SplatJob::prepare(
        &p.splat_program,
        dir.path(),
        dem,
        &site.site,
        earth.k(),
        p.splat_fill_m,
    )?;
    let heights = ctx.par_map(&p.drone_heights_m, "SPLAT! maps", |&h| {
        splat_height(&job, dem, earth, site, viewshed, h)
    });
    Ok(SplatOutcome::Ran {
        version,
        heights: heights.into_iter().collect::<anyhow::Result<_>>()?,
    })
}

fn splat_height(
    job: &SplatJob,
    dem: &Dem,
    earth: &Earth,
    site: &PlacedSite,
    viewshed: &Viewshed,
    h: f64,
) -> anyhow::Result<SplatHeight> {
    let (map, geo) = job.line_of_sight_map(h)?;
    let theirs = visibility_on_dem(dem, &map, &geo);
    let ours = viewshed.mask(h);
    let (nr, nc) = (dem.nrows(), dem.ncols());
    let (sr, sc) = (
        site.grid.row.round() as usize,
        site.grid.col.round() as usize,
    );
    let (mut marker, mut other) = (0, 0);
    for (i, px) in pixels_on_dem(dem, &map, &geo).iter().enumerate() {
        let near_site = (i / nc).abs_diff(sr) <= MARKER_RADIUS_CELLS
            && (i % nc).abs_diff(sc) <= MARKER_RADIUS_CELLS;
        match px {
            Some(Pixel::LineOfSight | Pixel::NoSight) => {}
            Some(Pixel::Marker) if near_site => marker += 1,
            _ => other += 1,
        }
    }
    Ok(SplatHeight {
        height_m: h,
        agreement: compare(&ours, &theirs, nr, nc),
        off_edge: explain_off_edge(dem, earth, site, h, &ours, &theirs),
        no_verdict_marker: marker,
        no_verdict_other: other,
    })
}
