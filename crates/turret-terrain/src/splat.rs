//! SPLAT! (KD2BD's RF and terrain tool, Debian package `splat`) as an
//! independent check of the viewshed: its file formats and its
//! line-of-sight coverage mode.
//!
//! **SDF tiles** (SPLAT Data Files, one degree square, plain text). The name
//! is `min_north:max_north:min_west:max_west.sdf` with longitudes in degrees
//! *west* (positive in the western hemisphere); `-hd` before `.sdf` for
//! 3600-post tiles. The first four lines are `max_west`, `min_north`,
//! `min_west`, `max_north`; then `ppd * ppd` integer elevations in metres, one
//! per line, latitude index `x` outer (from the south edge), longitude index
//! `y` inner (from the east edge). Post `(x, y)` stands at latitude
//! `min_north + x / ppd` and longitude `min_west + (y + 1) / ppd` west: a tile
//! holds its south and west edges, not its north and east ones. SPLAT! reads
//! a post by rounding (`rint`) a position to the nearest one.
//!
//! **Outside the DEM** a tile is filled with [`SdfTiles::fill_m`] (default
//! 0 m, what SPLAT! itself assumes for a missing tile). The fill never lies
//! on a path between the site and a DEM cell (both are inside the DEM's
//! rectangle), so it cannot change the visibility of any cell compared.
//!
//! **QTH** files: name, latitude, longitude west, antenna height (`m` suffix
//! for metres), one per line.
//!
//! **Map**: with `-c H -metric -ngs -geo -o map` SPLAT! writes `map.ppm`
//! (binary P6) over all loaded tiles, north up, and `map.geo` with its
//! corners. Pixel column `i` is longitude `max_west - i / ppd` west and row
//! `j` latitude `max_north - (j + 1) / ppd`. Line of sight from the first
//! transmitter is pure green (0, 255, 0); with `-ngs` all other terrain is
//! white; the site marker and labels are red (255, 0, 0).
//!
//! **The site label.** SPLAT! draws each transmitter's marker and its name
//! in red over the map, hiding the verdict of the posts beneath: 142 cells
//! of the Jacksboro DEM for the name `site`, 71 for `s`. With `-kml` (meant
//! for a Google Earth overlay) SPLAT! 1.4.2 leaves marker and name off the
//! map, which is otherwise the same, pixel for pixel: the label's pixels
//! turn green or white, no other pixel changes, and the map no longer
//! depends on the site's name. It then writes no `.geo` (and, in this mode,
//! no KML either), so the georeference comes from a topographic map of the
//! same radius. A [`SplatJob`] asks for the unlabelled map unless
//! [`SplatJob::draw_site_label`] is set; the test
//! `splat_map_does_not_depend_on_the_site_label` checks all of this against
//! the installed SPLAT!. A red pixel that still appears is read as
//! [`Pixel::Marker`], a cell without a verdict.

use crate::dem::Dem;
use crate::geodesy::LonLat;
use crate::los::{Lookup, Site, line_of_sight_with};
use crate::viewshed::on_edge;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Why SPLAT! input could not be written or its output read.
#[derive(Debug, thiserror::Error)]
pub enum SplatError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("DEM grid does not fall on SPLAT! posts: {0}")]
    GridMismatch(String),
    #[error("{path}: not a SPLAT! file: {rule}")]
    Format { path: PathBuf, rule: String },
    #[error("`{program}` failed: {detail}")]
    Run { program: String, detail: String },
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> SplatError + '_ {
    move |source| SplatError::Io {
        path: path.to_owned(),
        source,
    }
}

/// Posts per degree of a SPLAT! tile: 1200 (3") for `splat`, 3600 (1") for `splat-hd`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resolution {
    Standard,
    Hd,
}

impl Resolution {
    pub fn ppd(self) -> i64 {
        match self {
            Self::Standard => 1200,
            Self::Hd => 3600,
        }
    }
}

/// Integer degrees of one tile (west-positive longitudes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct TileId {
    pub min_north: i64,
    pub min_west: i64,
}

impl TileId {
    pub fn file_name(&self, res: Resolution) -> String {
        let hd = if res == Resolution::Hd { "-hd" } else { "" };
        format!(
            "{}:{}:{}:{}{hd}.sdf",
            self.min_north,
            self.min_north + 1,
            self.min_west,
            self.min_west + 1
        )
    }
}

/// A tile's post indices `(x, y)` and global post numbers of a position.
fn post_of(lat_deg: f64, lon_west_deg: f64, ppd: i64) -> (TileId, usize, usize) {
    let gx = (lat_deg * ppd as f64).round() as i64;
    let gy = (lon_west_deg * ppd as f64).round() as i64 - 1;
    let tile = TileId {
        min_north: gx.div_euclid(ppd),
        min_west: gy.div_euclid(ppd),
    };
    (
        tile,
        gx.rem_euclid(ppd) as usize,
        gy.rem_euclid(ppd) as usize,
    )
}

/// The DEM cut into SPLAT! tiles.
#[derive(Debug, Clone, PartialEq)]
pub struct SdfTiles {
    pub resolution: Resolution,
    pub fill_m: i32,
    /// Per tile, `ppd * ppd` posts in file order (`x` outer, `y` inner).
    pub tiles: BTreeMap<TileId, Vec<i32>>,
}

impl SdfTiles {
    /// Tiles covering every DEM post; refuses a DEM whose posts are not
    /// SPLAT! posts (cell size must be `1 / ppd`, centres on whole posts).
    pub fn from_dem(dem: &Dem, resolution: Resolution, fill_m: i32) -> Result<Self, SplatError> {
        let ppd = resolution.ppd();
        let cells_per_post = dem.cellsize_deg() * ppd as f64;
        if (cells_per_post - 1.0).abs() > 1e-9 {
            return Err(SplatError::GridMismatch(format!(
                "cell size {} deg is not 1/{ppd} deg",
                dem.cellsize_deg()
            )));
        }
        let nw = dem.cell_centre(0, 0);
        for v in [nw.lat_deg, nw.lon_deg] {
            if ((v * ppd as f64) - (v * ppd as f64).round()).abs() > 1e-6 {
                return Err(SplatError::GridMismatch(format!(
                    "cell centre {v} deg is not on the 1/{ppd} deg lattice"
                )));
            }
        }
        let n = (ppd * ppd) as usize;
        let mut tiles: BTreeMap<TileId, Vec<i32>> = BTreeMap::new();
        for row in 0..dem.nrows() {
            for col in 0..dem.ncols() {
                let p = dem.cell_centre(row, col);
                let (id, x, y) = post_of(p.lat_deg, -p.lon_deg, ppd);
                let tile = tiles.entry(id).or_insert_with(|| vec![fill_m; n]);
                tile[x * ppd as usize + y] = dem.at(row, col).round() as i32;
            }
        }
        Ok(Self {
            resolution,
            fill_m,
            tiles,
        })
    }

    /// Writes every tile into `dir`; returns the paths.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>, SplatError> {
        self.tiles
            .iter()
            .map(|(id, posts)| {
                let path = dir.join(id.file_name(self.resolution));
                let mut s = String::with_capacity(posts.len() * 5 + 32);
                let _ = write!(
                    s,
                    "{}\n{}\n{}\n{}\n",
                    id.min_west + 1,
                    id.min_north,
                    id.min_west,
                    id.min_north + 1
                );
                for z in posts {
                    let _ = writeln!(s, "{z}");
                }
                std::fs::write(&path, s).map_err(io_err(&path))?;
                Ok(path)
            })
            .collect()
    }

    /// Elevation SPLAT! would read at a position (nearest post, as its
    /// `GetElevation`), `None` outside the tiles.
    pub fn elevation(&self, p: LonLat) -> Option<i32> {
        let ppd = self.resolution.ppd();
        let (id, x, y) = post_of(p.lat_deg, -p.lon_deg, ppd);
        self.tiles.get(&id).map(|t| t[x * ppd as usize + y])
    }
}

/// Reads one SDF tile back: its id (from the header) and posts.
pub fn read_sdf(path: &Path, resolution: Resolution) -> Result<(TileId, Vec<i32>), SplatError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    let bad = |rule: String| SplatError::Format {
        path: path.to_owned(),
        rule,
    };
    let values: Vec<i64> = text
        .lines()
        .map(|l| {
            l.trim()
                .parse::<i64>()
                .map_err(|_| bad(format!("line {l:?} is not an integer")))
        })
        .collect::<Result<_, _>>()?;
    let n = (resolution.ppd() * resolution.ppd()) as usize;
    if values.len() != 4 + n {
        return Err(bad(format!("{} lines, want 4 + {n}", values.len())));
    }
    let (max_west, min_north, min_west, max_north) = (values[0], values[1], values[2], values[3]);
    if max_west != min_west + 1 || max_north != min_north + 1 {
        return Err(bad("header does not span one degree".into()));
    }
    let posts = values[4..].iter().map(|&v| v as i32).collect();
    Ok((
        TileId {
            min_north,
            min_west,
        },
        posts,
    ))
}

/// Text of a QTH file for `site` (antenna height in metres).
pub fn qth_text(name: &str, site: &Site) -> String {
    format!(
        "{name}\n{:.8}\n{:.8}\n{:.3}m\n",
        site.position.lat_deg, -site.position.lon_deg, site.antenna_height_m
    )
}

/// A binary PPM (P6, maxval 255) image.
#[derive(Debug, Clone, PartialEq)]
pub struct Ppm {
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<u8>,
}

impl Ppm {
    pub fn read(path: &Path) -> Result<Self, SplatError> {
        let bytes = std::fs::read(path).map_err(io_err(path))?;
        Self::parse(&bytes, path)
    }

    /// Parses P6 bytes; `path` only names them in errors.
    pub fn parse(bytes: &[u8], path: &Path) -> Result<Self, SplatError> {
        let bad = |rule: &str| SplatError::Format {
            path: path.to_owned(),
            rule: rule.to_owned(),
        };
        let mut fields = Vec::new();
        let mut i = 0;
        while fields.len() < 4 {
            while i < bytes.len() && bytes[i].is_ascii_whitespace() {
                i += 1;
            }
            if i < bytes.len() && bytes[i] == b'#' {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            let start = i;
            while i < bytes.len() && !bytes[i].is_ascii_whitespace() {
                i += 1;
            }
            if start == i {
                return Err(bad("header ends early"));
            }
            fields.push(String::from_utf8_lossy(&bytes[start..i]).into_owned());
        }
        i += 1; // the single whitespace byte before the raster
        if fields[0] != "P6" {
            return Err(bad("magic is not P6"));
        }
        let num = |s: &str| {
            s.parse::<usize>()
                .map_err(|_| bad("width, height or maxval is not a number"))
        };
        let (width, height, maxval) = (num(&fields[1])?, num(&fields[2])?, num(&fields[3])?);
        if maxval != 255 {
            return Err(bad("maxval is not 255"));
        }
        let rgb = bytes
            .get(i..i + 3 * width * height)
            .ok_or_else(|| bad("raster is truncated"))?;
        Ok(Self {
            width,
            height,
            rgb: rgb.to_vec(),
        })
    }

    pub fn pixel(&self, col: usize, row: usize) -> [u8; 3] {
        let k = 3 * (row * self.width + col);
        [self.rgb[k], self.rgb[k + 1], self.rgb[k + 2]]
    }
}

/// The map's extent in whole degrees and its posts per degree, read from
/// SPLAT!'s `.geo` file (tie points printed to 0.001 deg).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeoRef {
    pub max_north: i64,
    pub max_west: i64,
    pub ppd: i64,
    pub width: usize,
    pub height: usize,
}

impl GeoRef {
    pub fn read(path: &Path) -> Result<Self, SplatError> {
        let text = std::fs::read_to_string(path).map_err(io_err(path))?;
        let bad = |rule: &str| SplatError::Format {
            path: path.to_owned(),
            rule: rule.to_owned(),
        };
        let rows: Vec<Vec<&str>> = text
            .lines()
            .filter(|l| !l.starts_with('#'))
            .map(|l| l.split_whitespace().collect())
            .collect();
        let ties: Vec<&Vec<&str>> = rows
            .iter()
            .filter(|r| r.first() == Some(&"TIEPOINT"))
            .collect();
        let size = rows
            .iter()
            .find(|r| r.first() == Some(&"IMAGESIZE"))
            .ok_or_else(|| bad("no IMAGESIZE"))?;
        let f = |s: &str| {
            s.parse::<f64>()
                .map_err(|_| bad("tie point is not a number"))
        };
        if ties.len() != 2 || ties.iter().any(|t| t.len() != 5) || size.len() != 3 {
            return Err(bad("want two TIEPOINT lines and one IMAGESIZE"));
        }
        let (west, north) = (f(ties[0][3])?, f(ties[0][4])?);
        let east = f(ties[1][3])?;
        let (width, height) = (f(size[1])? as usize, f(size[2])? as usize);
        // Tie points are pixel corners: north = max_north - 1/ppd, east =
        // -(min_west + 1/ppd); west longitudes print as negative east ones.
        let max_west = (-west).round() as i64;
        let min_west = (-east).round() as i64;
        let degrees = max_west - min_west;
        if degrees <= 0 || width % degrees as usize != 0 {
            return Err(bad("extent is not a whole number of tiles"));
        }
        let ppd = (width / degrees as usize) as i64;
        Ok(Self {
            max_north: (north + 1.0 / ppd as f64).round() as i64,
            max_west,
            ppd,
            width,
            height,
        })
    }

    /// Pixel `(col, row)` holding the post nearest to `p`, if on the map.
    pub fn pixel_of(&self, p: LonLat) -> Option<(usize, usize)> {
        let ppd = self.ppd as f64;
        let col = ((self.max_west as f64 + p.lon_deg) * ppd).round() as i64;
        let row = ((self.max_north as f64 - p.lat_deg) * ppd).round() as i64 - 1;
        ((0..self.width as i64).contains(&col) && (0..self.height as i64).contains(&row))
            .then_some((col as usize, row as usize))
    }
}

/// What a map pixel says about line of sight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pixel {
    LineOfSight,
    NoSight,
    /// Site marker or label (red): hides what is below.
    Marker,
    Unknown,
}

pub fn classify(rgb: [u8; 3]) -> Pixel {
    match rgb {
        [0, 255, 0] => Pixel::LineOfSight,
        [255, 0, 0] => Pixel::Marker,
        // White (-ngs), grey terrain, sea-level blue: no line of sight.
        [r, g, b] if r == g && g == b => Pixel::NoSight,
        [0, 0, 170] => Pixel::NoSight,
        _ => Pixel::Unknown,
    }
}

/// The map pixel of every DEM cell (row-major), `None` off the map.
pub fn pixels_on_dem(dem: &Dem, map: &Ppm, geo: &GeoRef) -> Vec<Option<Pixel>> {
    (0..dem.nrows())
        .flat_map(|r| (0..dem.ncols()).map(move |c| (r, c)))
        .map(|(r, c)| {
            let (col, row) = geo.pixel_of(dem.cell_centre(r, c))?;
            Some(classify(map.pixel(col, row)))
        })
        .collect()
}

/// SPLAT!'s verdict for every DEM cell (row-major), `None` where the pixel
/// is a marker, unknown or off the map.
pub fn visibility_on_dem(dem: &Dem, map: &Ppm, geo: &GeoRef) -> Vec<Option<bool>> {
    pixels_on_dem(dem, map, geo)
        .into_iter()
        .map(|p| match p? {
            Pixel::LineOfSight => Some(true),
            Pixel::NoSight => Some(false),
            Pixel::Marker | Pixel::Unknown => None,
        })
        .collect()
}

/// Disagreements off our visibility edges, and how many of them SPLAT!'s
/// own terrain lookup explains: our brute-force line of sight, reading the
/// terrain at the nearest post as SPLAT! does ([`Lookup::NearestPost`]),
/// reaches SPLAT!'s verdict there.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OffEdge {
    pub cells: usize,
    pub explained_by_nearest_post: usize,
}

impl OffEdge {
    pub fn explained_fraction(&self) -> f64 {
        if self.cells == 0 {
            1.0
        } else {
            self.explained_by_nearest_post as f64 / self.cells as f64
        }
    }
}

/// Counts [`OffEdge`] for one drone height (`ours` is our mask at it).
pub fn explain_off_edge(
    dem: &Dem,
    earth: &crate::geodesy::Earth,
    site: &crate::los::PlacedSite,
    height_m: f64,
    ours: &[bool],
    splat: &[Option<bool>],
) -> OffEdge {
    let (nrows, ncols) = (dem.nrows(), dem.ncols());
    let mut out = OffEdge::default();
    for (i, (&o, s)) in ours.iter().zip(splat).enumerate() {
        let (r, c) = (i / ncols, i % ncols);
        let Some(s) = *s else { continue };
        if o == s || on_edge(ours, nrows, ncols, r, c) {
            continue;
        }
        out.cells += 1;
        let near = line_of_sight_with(
            dem,
            earth,
            site,
            dem.cell_centre(r, c),
            height_m,
            10.0,
            Lookup::NearestPost,
        );
        if near.visible == s {
            out.explained_by_nearest_post += 1;
        }
    }
    out
}

/// Cell-by-cell agreement of our viewshed with SPLAT!'s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Agreement {
    pub cells: usize,
    /// Cells SPLAT! gave a verdict for.
    pub compared: usize,
    pub agree: usize,
    /// Visible in ours only.
    pub ours_only: usize,
    /// Visible in SPLAT!'s only.
    pub splat_only: usize,
    /// Disagreeing cells on a visibility edge of our viewshed.
    pub disagree_on_edge: usize,
}

impl Agreement {
    pub fn fraction(&self) -> f64 {
        self.agree as f64 / self.compared as f64
    }
    /// Share of the disagreeing cells that lie on one of our visibility edges.
    pub fn edge_fraction(&self) -> f64 {
        let d = self.compared - self.agree;
        if d == 0 {
            1.0
        } else {
            self.disagree_on_edge as f64 / d as f64
        }
    }
    pub fn unclassified(&self) -> usize {
        self.cells - self.compared
    }
}

/// Compares a row-major mask of ours with SPLAT!'s verdicts.
pub fn compare(ours: &[bool], splat: &[Option<bool>], nrows: usize, ncols: usize) -> Agreement {
    let mut a = Agreement {
        cells: ours.len(),
        ..Agreement::default()
    };
    for (i, (&o, s)) in ours.iter().zip(splat).enumerate() {
        let Some(s) = *s else { continue };
        a.compared += 1;
        if o == s {
            a.agree += 1;
            continue;
        }
        if o {
            a.ours_only += 1;
        } else {
            a.splat_only += 1;
        }
        if on_edge(ours, nrows, ncols, i / ncols, i % ncols) {
            a.disagree_on_edge += 1;
        }
    }
    a
}

/// Whether `splat` is on PATH, first running the install script `script`
/// (Debian's `splat` by `apt-get`, as CI does) when it is missing and this is
/// root. `Ok(false)`: missing, and not root to install it. An install that
/// runs and fails is an error, so a broken CI set-up is not read as "absent".
pub fn ensure_installed(script: &std::path::Path) -> Result<bool, SplatError> {
    let found = || Command::new("splat").output().is_ok();
    if found() {
        return Ok(true);
    }
    let root = Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
    if !root {
        return Ok(false);
    }
    let fail = |detail: String| SplatError::Run {
        program: script.display().to_string(),
        detail,
    };
    let status = Command::new("bash")
        .arg(script)
        .status()
        .map_err(|e| fail(e.to_string()))?;
    if !status.success() {
        return Err(fail(format!("exited with {status}")));
    }
    Ok(found())
}

/// The version SPLAT! prints in its banner (`splat` with no arguments).
pub fn version(program: &str) -> Result<String, SplatError> {
    let out = Command::new(program)
        .output()
        .map_err(|e| SplatError::Run {
            program: program.to_owned(),
            detail: e.to_string(),
        })?;
    let text = String::from_utf8_lossy(&out.stdout);
    text.split_whitespace()
        .skip_while(|w| *w != "SPLAT!" && *w != "SPLAT!-HD")
        .nth(1)
        .and_then(|v| v.strip_prefix('v'))
        .map(str::to_owned)
        .ok_or_else(|| SplatError::Run {
            program: program.to_owned(),
            detail: "no `SPLAT! vX.Y.Z` banner".into(),
        })
}

/// One SPLAT! line-of-sight run's inputs, written into a work directory.
#[derive(Debug, Clone)]
pub struct SplatJob {
    pub program: String,
    pub dir: PathBuf,
    pub site: Site,
    /// The QTH file's name and the site's name on the map.
    pub site_name: String,
    pub k: f64,
    /// `-R`: SPLAT! loads tiles for this radius around the site.
    pub range_km: f64,
    /// Draw the site's marker and name on the map (SPLAT!'s default); off,
    /// the run passes `-kml` and the map shows every post's verdict.
    pub draw_site_label: bool,
}

impl SplatJob {
    /// Writes the DEM's tiles and the site's QTH file into `dir`.
    pub fn prepare(
        program: &str,
        dir: &Path,
        dem: &Dem,
        site: &Site,
        k: f64,
        fill_m: i32,
    ) -> Result<Self, SplatError> {
        SdfTiles::from_dem(dem, Resolution::Standard, fill_m)?.write(dir)?;
        // Far enough to load every tile holding a DEM cell.
        let corners = [
            LonLat::new(dem.west_deg(), dem.south_deg()),
            LonLat::new(dem.west_deg(), dem.north_deg()),
            LonLat::new(dem.east_deg(), dem.south_deg()),
            LonLat::new(dem.east_deg(), dem.north_deg()),
        ];
        let range_km = corners
            .iter()
            .map(|&c| crate::geodesy::great_circle_distance_m(site.position, c) / 1000.0)
            .fold(0.0, f64::max);
        Self {
            program: program.to_owned(),
            dir: dir.to_owned(),
            site: *site,
            site_name: String::new(),
            k,
            range_km,
            draw_site_label: false,
        }
        .named("site")
    }

    /// The same job with the site called `name` (its QTH file written).
    pub fn named(&self, name: &str) -> Result<Self, SplatError> {
        let qth = self.dir.join(format!("{name}.qth"));
        std::fs::write(&qth, qth_text(name, &self.site)).map_err(io_err(&qth))?;
        Ok(Self {
            site_name: name.to_owned(),
            ..self.clone()
        })
    }

    /// Runs `splat -c` for a receiver `height_m` above ground; returns the
    /// map and its georeference. Without the site label (`-kml`) SPLAT!
    /// writes no `.geo`, so the georeference comes from a topographic map
    /// over the same radius (no coverage computed: a fraction of a second),
    /// whose extent is the coverage map's; the two sizes are checked equal.
    pub fn line_of_sight_map(&self, height_m: f64) -> Result<(Ppm, GeoRef), SplatError> {
        let stem = format!("los-{height_m}m-{}", self.site_name);
        let mut coverage = vec!["-c".to_owned(), format!("{height_m}")];
        coverage.push(if self.draw_site_label { "-geo" } else { "-kml" }.to_owned());
        let map = Ppm::read(&self.run(&coverage, &stem)?)?;
        let geo = if self.draw_site_label {
            GeoRef::read(&self.dir.join(format!("{stem}.geo")))?
        } else {
            let topo = format!("{stem}-topo");
            self.run(&["-geo".to_owned()], &topo)?;
            GeoRef::read(&self.dir.join(format!("{topo}.geo")))?
        };
        if (map.width, map.height) != (geo.width, geo.height) {
            return Err(SplatError::Run {
                program: self.program.clone(),
                detail: format!(
                    "the {}x{} map does not match its {}x{} georeference",
                    map.width, map.height, geo.width, geo.height
                ),
            });
        }
        Ok((map, geo))
    }

    /// Runs SPLAT! for this job's site, radius and earth with `extra`
    /// arguments, writing `<stem>.ppm`; returns that file's path.
    fn run(&self, extra: &[String], stem: &str) -> Result<PathBuf, SplatError> {
        let mut args = vec![
            "-t".to_owned(),
            format!("{}.qth", self.site_name),
            "-metric".to_owned(),
            "-m".to_owned(),
            format!("{}", self.k),
            "-R".to_owned(),
            format!("{:.3}", self.range_km),
            "-d".to_owned(),
            format!("{}/", self.dir.display()),
            "-ngs".to_owned(),
            "-N".to_owned(),
            "-o".to_owned(),
            format!("{stem}.ppm"),
        ];
        args.extend_from_slice(extra);
        let out = Command::new(&self.program)
            .args(&args)
            .current_dir(&self.dir)
            .output()
            .map_err(|e| SplatError::Run {
                program: self.program.clone(),
                detail: e.to_string(),
            })?;
        let ppm = self.dir.join(format!("{stem}.ppm"));
        if !ppm.exists() {
            return Err(SplatError::Run {
                program: self.program.clone(),
                detail: format!(
                    "no map written (status {}): {}",
                    out.status,
                    String::from_utf8_lossy(&out.stderr)
                ),
            });
        }
        Ok(ppm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::testing::ARCSEC3;

    /// 3 x 4 posts, north-west centre at 36.7325 N, 84.4133333 W (the
    /// Jacksboro grid's corner), elevations 100 * row + col.
    fn tiny() -> Dem {
        Dem::from_fn(
            3,
            4,
            -84.41375,
            36.7325 + 0.5 * ARCSEC3 - 3.0 * ARCSEC3,
            ARCSEC3,
            |r, c| (100 * r + c) as f64,
        )
    }

    #[test]
    fn tile_name_and_header_use_west_longitudes() {
        let t = SdfTiles::from_dem(&tiny(), Resolution::Standard, 0).unwrap();
        let id = *t.tiles.keys().next().unwrap();
        assert_eq!(id.file_name(Resolution::Standard), "36:37:84:85.sdf");
        assert_eq!(id.file_name(Resolution::Hd), "36:37:84:85-hd.sdf");
        let dir = tempfile::tempdir().unwrap();
        let path = &t.write(dir.path()).unwrap()[0];
        let text = std::fs::read_to_string(path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(&lines[..4], &["85", "36", "84", "37"]);
        assert_eq!(lines.len(), 4 + 1200 * 1200);
    }

    #[test]
    fn posts_sit_where_splat_reads_them() {
        // Hand-computed from SPLAT!'s layout: the north-west post (36.7325 N,
        // 84.4133333 W) has x = 0.7325 * 1200 = 879 and
        // y = 0.4133333 * 1200 - 1 = 495, so it is value number
        // 879 * 1200 + 495 of the tile: file line 4 + 1_055_295 (0-based).
        // One post east is y - 1, one post south is x - 1.
        let t = SdfTiles::from_dem(&tiny(), Resolution::Standard, -7).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = &t.write(dir.path()).unwrap()[0];
        let text = std::fs::read_to_string(path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let at = |x: usize, y: usize| lines[4 + x * 1200 + y];
        assert_eq!(at(879, 495), "0"); // row 0, col 0
        assert_eq!(at(879, 494), "1"); // one east
        assert_eq!(at(878, 495), "100"); // one south
        assert_eq!(at(877, 492), "203"); // row 2, col 3
        assert_eq!(at(880, 495), "-7"); // north of the DEM: fill
        assert_eq!(at(879, 496), "-7"); // west of the DEM: fill
        // The nearest-post lookup agrees, and the reader round-trips.
        assert_eq!(t.elevation(tiny().cell_centre(2, 3)), Some(203));
        let (id, posts) = read_sdf(path, Resolution::Standard).unwrap();
        assert_eq!(t.tiles[&id], posts);
    }

    #[test]
    fn posts_on_a_tile_edge_go_to_the_tile_that_holds_that_edge() {
        // 85 W belongs to tile 84:85 (its west edge, y = 1199); 84 W to 83:84.
        assert_eq!(
            post_of(36.5, 85.0, 1200),
            (
                TileId {
                    min_north: 36,
                    min_west: 84
                },
                600,
                1199
            )
        );
        assert_eq!(
            post_of(36.5, 84.0, 1200),
            (
                TileId {
                    min_north: 36,
                    min_west: 83
                },
                600,
                1199
            )
        );
        // 37 N is the south edge of tile 37:38.
        assert_eq!(post_of(37.0, 84.5, 1200).0.min_north, 37);
    }

    #[test]
    fn grid_off_the_splat_posts_is_refused() {
        let half = Dem::from_fn(3, 3, -84.4, 36.5, ARCSEC3, |_, _| 0.0);
        assert!(matches!(
            SdfTiles::from_dem(&half, Resolution::Standard, 0),
            Err(SplatError::GridMismatch(_))
        ));
        assert!(SdfTiles::from_dem(&tiny(), Resolution::Hd, 0).is_err());
    }

    #[test]
    fn qth_names_west_longitude_and_metres() {
        let s = Site::new(LonLat::new(-84.2458333, 36.5891667), 9.0);
        assert_eq!(
            qth_text("site", &s),
            "site\n36.58916670\n84.24583330\n9.000m\n"
        );
    }

    #[test]
    fn ppm_with_comments_parses() {
        let mut bytes = b"P6\n# made by hand\n2 1\n255\n".to_vec();
        bytes.extend_from_slice(&[0, 255, 0, 255, 255, 255]);
        let p = Ppm::parse(&bytes, Path::new("x.ppm")).unwrap();
        assert_eq!((p.width, p.height), (2, 1));
        assert_eq!(classify(p.pixel(0, 0)), Pixel::LineOfSight);
        assert_eq!(classify(p.pixel(1, 0)), Pixel::NoSight);
        let e = Ppm::parse(&bytes[..bytes.len() - 1], Path::new("x.ppm")).unwrap_err();
        assert!(e.to_string().contains("truncated"));
    }

    #[test]
    fn georeference_maps_posts_to_pixels() {
        // What SPLAT! writes for the single tile 36:37:84:85 at 1200 ppd.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.geo");
        std::fs::write(
            &path,
            "FILENAME\tm.ppm\n#\t\tX\tY\tLong\t\tLat\nTIEPOINT\t0\t0\t-85.000\t\t36.999\n\
             TIEPOINT\t1199\t1199\t-84.001\t\t36.000\nIMAGESIZE\t1200\t1200\n#\n",
        )
        .unwrap();
        let g = GeoRef::read(&path).unwrap();
        assert_eq!((g.max_north, g.max_west, g.ppd), (37, 85, 1200));
        // Column i is 85 - i/1200 W, row j is 37 - (j+1)/1200 N.
        assert_eq!(
            g.pixel_of(LonLat::new(-85.0, 36.0 + 1199.0 / 1200.0)),
            Some((0, 0))
        );
        assert_eq!(
            g.pixel_of(LonLat::new(-84.0 - 1.0 / 1200.0, 36.0)),
            Some((1199, 1199))
        );
        assert_eq!(g.pixel_of(LonLat::new(-84.0, 36.5)), None);
    }

    #[test]
    fn agreement_counts_edges() {
        // 3 x 3: ours sees the left column; SPLAT! also the centre.
        let ours = [true, false, false, true, false, false, true, false, false];
        let mut splat: Vec<Option<bool>> = ours.iter().map(|&v| Some(v)).collect();
        splat[4] = Some(true);
        splat[8] = None;
        let a = compare(&ours, &splat, 3, 3);
        assert_eq!(
            (a.cells, a.compared, a.agree, a.splat_only, a.ours_only),
            (9, 8, 7, 1, 0)
        );
        assert_eq!(a.disagree_on_edge, 1);
        assert_eq!(a.unclassified(), 1);
    }
}
