//! Digital elevation models on a regular longitude/latitude grid, and their
//! ESRI ASCII grid (`.asc`) reader and writer.
//!
//! A [`Dem`] stores one elevation per cell, taken as a *post* at the cell
//! centre (the convention of USGS and SRTM 3-arc-second grids). Row 0 is the
//! northern row, column 0 the western one. Between posts the terrain is the
//! bilinear interpolant ([`Dem::bilinear`]), so it is defined on the hull of
//! the posts, half a cell inside the outer edges.
//!
//! Positions inside the grid are [`GridPoint`]s: fractional `(row, col)` in
//! post units, so post `(i, j)` sits at `(i as f64, j as f64)`.
//!
//! The reader accepts any ESRI ASCII grid with geographic coordinates and
//! refuses, with a [`DemError`] naming the file and the broken rule, a bad
//! header, a truncated body, rows of the wrong length, unparsable values, NaN
//! or no-data cells.

use crate::geodesy::LonLat;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Why a DEM file was refused. Every variant names the file and the rule.
#[derive(Debug, thiserror::Error)]
pub enum DemError {
    #[error("{path}: cannot read: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: header line {line}: {rule}")]
    BadHeader {
        path: PathBuf,
        line: usize,
        rule: String,
    },
    #[error("{path}: truncated: {found} of {expected} elevation values (nrows x ncols) present")]
    Truncated {
        path: PathBuf,
        expected: usize,
        found: usize,
    },
    #[error("{path}: line {line}: wrong size: {rule}")]
    WrongSize {
        path: PathBuf,
        line: usize,
        rule: String,
    },
    #[error("{path}: line {line}: value {token:?} at row {row}, column {col} is not a number")]
    BadValue {
        path: PathBuf,
        line: usize,
        row: usize,
        col: usize,
        token: String,
    },
    #[error("{path}: row {row}, column {col}: {what}; every cell must hold a finite elevation")]
    NoData {
        path: PathBuf,
        row: usize,
        col: usize,
        what: String,
    },
}

/// A fractional position in post units: post `(i, j)` is at `(i, j)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPoint {
    pub row: f64,
    pub col: f64,
}

/// Elevations in metres on a regular lon/lat grid (row 0 north).
#[derive(Debug, Clone, PartialEq)]
pub struct Dem {
    nrows: usize,
    ncols: usize,
    west_deg: f64,
    south_deg: f64,
    cellsize_deg: f64,
    elevation_m: Vec<f64>,
}

/// Tolerance (post units) for positions on the outer posts.
const GRID_EPS: f64 = 1e-9;

/// Plausible range of land and sea-floor elevations; beyond it a value is
/// corrupt, not terrain.
const ELEVATION_RANGE_M: (f64, f64) = (-11_000.0, 9_000.0);

impl Dem {
    /// A DEM from its outer south-west corner, cell size and row-major
    /// elevations (row 0 north). Panics on inconsistent sizes: callers build
    /// synthetic grids; files go through [`Dem::read_asc`].
    pub fn new(
        nrows: usize,
        ncols: usize,
        west_deg: f64,
        south_deg: f64,
        cellsize_deg: f64,
        elevation_m: Vec<f64>,
    ) -> Self {
        assert!(nrows >= 2 && ncols >= 2, "a DEM needs at least 2 x 2 posts");
        assert_eq!(
            elevation_m.len(),
            nrows * ncols,
            "elevations must be nrows x ncols"
        );
        assert!(cellsize_deg > 0.0 && cellsize_deg.is_finite());
        assert!(elevation_m.iter().all(|z| z.is_finite()));
        Self {
            nrows,
            ncols,
            west_deg,
            south_deg,
            cellsize_deg,
            elevation_m,
        }
    }

    /// A DEM whose post `(row, col)` has elevation `f(row, col)`.
    pub fn from_fn(
        nrows: usize,
        ncols: usize,
        west_deg: f64,
        south_deg: f64,
        cellsize_deg: f64,
        f: impl Fn(usize, usize) -> f64,
    ) -> Self {
        let z = (0..nrows)
            .flat_map(|r| (0..ncols).map(move |c| (r, c)))
            .map(|(r, c)| f(r, c))
            .collect();
        Self::new(nrows, ncols, west_deg, south_deg, cellsize_deg, z)
    }

    pub fn nrows(&self) -> usize {
        self.nrows
    }
    pub fn ncols(&self) -> usize {
        self.ncols
    }
    pub fn cellsize_deg(&self) -> f64 {
        self.cellsize_deg
    }
    /// Outer west edge (degrees east).
    pub fn west_deg(&self) -> f64 {
        self.west_deg
    }
    /// Outer south edge (degrees north).
    pub fn south_deg(&self) -> f64 {
        self.south_deg
    }
    /// Outer east edge.
    pub fn east_deg(&self) -> f64 {
        self.west_deg + self.ncols as f64 * self.cellsize_deg
    }
    /// Outer north edge.
    pub fn north_deg(&self) -> f64 {
        self.south_deg + self.nrows as f64 * self.cellsize_deg
    }
    /// Row-major elevations, row 0 north.
    pub fn elevations(&self) -> &[f64] {
        &self.elevation_m
    }

    /// Elevation of post `(row, col)`.
    pub fn at(&self, row: usize, col: usize) -> f64 {
        self.elevation_m[row * self.ncols + col]
    }

    /// Longitude/latitude of the centre of cell `(row, col)`.
    pub fn cell_centre(&self, row: usize, col: usize) -> LonLat {
        self.to_lonlat(GridPoint {
            row: row as f64,
            col: col as f64,
        })
    }

    /// Grid position of a longitude/latitude (not checked against the grid).
    pub fn to_grid(&self, p: LonLat) -> GridPoint {
        GridPoint {
            row: (self.north_deg() - p.lat_deg) / self.cellsize_deg - 0.5,
            col: (p.lon_deg - self.west_deg) / self.cellsize_deg - 0.5,
        }
    }

    /// Longitude/latitude of a grid position.
    pub fn to_lonlat(&self, g: GridPoint) -> LonLat {
        LonLat {
            lon_deg: self.west_deg + (g.col + 0.5) * self.cellsize_deg,
            lat_deg: self.north_deg() - (g.row + 0.5) * self.cellsize_deg,
        }
    }

    /// Whether `g` lies in the hull of the posts, where terrain is defined.
    pub fn contains(&self, g: GridPoint) -> bool {
        // A point on the outer posts may come back from a lon/lat round trip
        // a rounding error outside; it is still on them.
        let inside = |x: f64, n: usize| (-GRID_EPS..=(n - 1) as f64 + GRID_EPS).contains(&x);
        inside(g.row, self.nrows) && inside(g.col, self.ncols)
    }

    /// Bilinear terrain at `g`, `None` outside the hull of the posts.
    pub fn bilinear(&self, g: GridPoint) -> Option<f64> {
        if !self.contains(g) {
            return None;
        }
        let (row, col) = (
            g.row.clamp(0.0, (self.nrows - 1) as f64),
            g.col.clamp(0.0, (self.ncols - 1) as f64),
        );
        let r0 = (row.floor() as usize).min(self.nrows - 2);
        let c0 = (col.floor() as usize).min(self.ncols - 2);
        let (u, v) = (row - r0 as f64, col - c0 as f64);
        let top = self.at(r0, c0) * (1.0 - v) + self.at(r0, c0 + 1) * v;
        let bottom = self.at(r0 + 1, c0) * (1.0 - v) + self.at(r0 + 1, c0 + 1) * v;
        Some(top * (1.0 - u) + bottom * u)
    }

    /// Reads an ESRI ASCII grid (see the module doc for the rules).
    pub fn read_asc(path: &Path) -> Result<Self, DemError> {
        let text = std::fs::read_to_string(path).map_err(|source| DemError::Io {
            path: path.to_owned(),
            source,
        })?;
        Self::parse_asc(&text, path)
    }

    /// Parses the text of an ESRI ASCII grid; `path` only names it in errors.
    pub fn parse_asc(text: &str, path: &Path) -> Result<Self, DemError> {
        let mut lines = text.lines().enumerate().peekable();
        let header = AscHeader::parse(&mut lines, path)?;
        let expected = header.nrows * header.ncols;
        let mut z = Vec::with_capacity(expected);
        let data: Vec<(usize, &str)> = lines.filter(|(_, l)| !l.trim().is_empty()).collect();
        for (k, &(i, line)) in data.iter().enumerate() {
            let row = k;
            let tokens: Vec<&str> = line.split_whitespace().collect();
            if row >= header.nrows {
                return Err(DemError::WrongSize {
                    path: path.to_owned(),
                    line: i + 1,
                    rule: format!("data beyond the {} rows the header declares", header.nrows),
                });
            }
            let last = k + 1 == data.len();
            if tokens.len() != header.ncols {
                if last && tokens.len() < header.ncols {
                    break; // a file cut short mid-row: reported as truncated below
                }
                return Err(DemError::WrongSize {
                    path: path.to_owned(),
                    line: i + 1,
                    rule: format!(
                        "row {row} has {} values, the header declares ncols {}",
                        tokens.len(),
                        header.ncols
                    ),
                });
            }
            for (col, tok) in tokens.iter().enumerate() {
                z.push(header.value(tok, path, i + 1, row, col)?);
            }
        }
        if z.len() < expected {
            return Err(DemError::Truncated {
                path: path.to_owned(),
                expected,
                found: z.len() + partial_row_len(&data, header.ncols),
            });
        }
        Ok(Self::new(
            header.nrows,
            header.ncols,
            header.west_deg,
            header.south_deg,
            header.cellsize_deg,
            z,
        ))
    }

    /// The grid as ESRI ASCII text (corner convention, integers printed
    /// without a fractional part).
    pub fn to_asc(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "ncols {}", self.ncols);
        let _ = writeln!(s, "nrows {}", self.nrows);
        let _ = writeln!(s, "xllcorner {:?}", self.west_deg);
        let _ = writeln!(s, "yllcorner {:?}", self.south_deg);
        let _ = writeln!(s, "cellsize {:?}", self.cellsize_deg);
        let _ = writeln!(s, "NODATA_value -32768");
        for r in 0..self.nrows {
            let row: Vec<String> = (0..self.ncols)
                .map(|c| format!("{}", self.at(r, c)))
                .collect();
            let _ = writeln!(s, "{}", row.join(" "));
        }
        s
    }
}

/// Values on a last, incomplete row (counted for the truncation message).
fn partial_row_len(data: &[(usize, &str)], ncols: usize) -> usize {
    data.last()
        .map(|(_, l)| l.split_whitespace().count())
        .filter(|&n| n < ncols)
        .unwrap_or(0)
}

/// Header keys of an ESRI ASCII grid (lower case).
const KNOWN_KEYS: [&str; 8] = [
    "ncols",
    "nrows",
    "xllcorner",
    "xllcenter",
    "yllcorner",
    "yllcenter",
    "cellsize",
    "nodata_value",
];

/// The six-line header of an ESRI ASCII grid.
struct AscHeader {
    nrows: usize,
    ncols: usize,
    west_deg: f64,
    south_deg: f64,
    cellsize_deg: f64,
    nodata: Option<f64>,
}

impl AscHeader {
    fn parse<'a>(
        lines: &mut std::iter::Peekable<impl Iterator<Item = (usize, &'a str)>>,
        path: &Path,
    ) -> Result<Self, DemError> {
        let bad = |line: usize, rule: String| DemError::BadHeader {
            path: path.to_owned(),
            line,
            rule,
        };
        let mut fields: Vec<(String, f64, usize)> = Vec::new();
        while let Some(&(i, line)) = lines.peek() {
            let mut parts = line.split_whitespace();
            let Some(key) = parts.next() else {
                lines.next();
                continue;
            };
            if key.parse::<f64>().is_ok() {
                break; // first data row (a leading `NaN` included)
            }
            let key = key.to_ascii_lowercase();
            if !KNOWN_KEYS.contains(&key.as_str()) {
                return Err(bad(i + 1, format!("unknown header key `{key}`")));
            }
            let value = parts
                .next()
                .ok_or_else(|| bad(i + 1, format!("`{key}` has no value")))?;
            let value: f64 = value
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| {
                    bad(
                        i + 1,
                        format!("`{key}` value {value:?} is not a finite number"),
                    )
                })?;
            if fields.iter().any(|(k, _, _)| *k == key) {
                return Err(bad(i + 1, format!("`{key}` given twice")));
            }
            fields.push((key, value, i + 1));
            lines.next();
        }
        let get = |names: &[&str]| fields.iter().find(|(k, _, _)| names.contains(&k.as_str()));
        let first = fields.first().map_or(1, |f| f.2);
        let count = |name: &str| -> Result<usize, DemError> {
            let (_, v, line) =
                get(&[name]).ok_or_else(|| bad(first, format!("missing `{name}`")))?;
            if v.fract() != 0.0 || *v < 2.0 {
                return Err(bad(
                    *line,
                    format!("`{name}` must be an integer >= 2, got {v}"),
                ));
            }
            Ok(*v as usize)
        };
        let (ncols, nrows) = (count("ncols")?, count("nrows")?);
        let (_, cellsize, cs_line) =
            get(&["cellsize"]).ok_or_else(|| bad(first, "missing `cellsize`".into()))?;
        if *cellsize <= 0.0 {
            return Err(bad(
                *cs_line,
                format!("`cellsize` must be positive, got {cellsize}"),
            ));
        }
        let corner = |corner: &str, centre: &str| -> Result<f64, DemError> {
            match (get(&[corner]), get(&[centre])) {
                (Some((_, v, _)), None) => Ok(*v),
                (None, Some((_, v, _))) => Ok(v - 0.5 * cellsize),
                (Some(_), Some((_, _, line))) => Err(bad(
                    *line,
                    format!("give `{corner}` or `{centre}`, not both"),
                )),
                (None, None) => Err(bad(first, format!("missing `{corner}` (or `{centre}`)"))),
            }
        };
        let (west_deg, south_deg) = (
            corner("xllcorner", "xllcenter")?,
            corner("yllcorner", "yllcenter")?,
        );
        let north = south_deg + nrows as f64 * cellsize;
        let east = west_deg + ncols as f64 * cellsize;
        if south_deg < -90.0 || north > 90.0 || west_deg < -180.0 || east > 360.0 {
            return Err(bad(
                first,
                format!(
                    "grid {west_deg}..{east} E, {south_deg}..{north} N is not in geographic degrees"
                ),
            ));
        }
        Ok(Self {
            nrows,
            ncols,
            west_deg,
            south_deg,
            cellsize_deg: *cellsize,
            nodata: get(&["nodata_value"]).map(|f| f.1),
        })
    }

    /// One elevation token, checked against NaN, no-data and plausibility.
    fn value(
        &self,
        tok: &str,
        path: &Path,
        line: usize,
        row: usize,
        col: usize,
    ) -> Result<f64, DemError> {
        let v: f64 = tok.parse().map_err(|_| DemError::BadValue {
            path: path.to_owned(),
            line,
            row,
            col,
            token: tok.to_owned(),
        })?;
        let no_data = |what: String| DemError::NoData {
            path: path.to_owned(),
            row,
            col,
            what,
        };
        if !v.is_finite() {
            return Err(no_data(format!("value {tok:?} is not finite")));
        }
        if self.nodata == Some(v) {
            return Err(no_data(format!("no-data value {v}")));
        }
        if !(ELEVATION_RANGE_M.0..=ELEVATION_RANGE_M.1).contains(&v) {
            return Err(no_data(format!(
                "elevation {v} m outside the plausible {:?} m",
                ELEVATION_RANGE_M
            )));
        }
        Ok(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: &str = "test.asc";

    const HEADER: &str =
        "ncols 3\nnrows 2\nxllcorner -84.5\nyllcorner 36.5\ncellsize 0.5\nNODATA_value -9999\n";

    fn small() -> String {
        format!("{HEADER}1 2 3\n4 5 6\n")
    }

    /// `small()` with one data token replaced (the header is left alone).
    fn small_with(from: &str, to: &str) -> String {
        format!("{HEADER}{}", "1 2 3\n4 5 6\n".replacen(from, to, 1))
    }

    fn parse(s: &str) -> Result<Dem, DemError> {
        Dem::parse_asc(s, Path::new(P))
    }

    #[test]
    fn reads_header_and_rows_north_first() {
        let d = parse(&small()).unwrap();
        assert_eq!((d.nrows(), d.ncols()), (2, 3));
        assert_eq!(d.at(0, 0), 1.0);
        assert_eq!(d.at(1, 2), 6.0);
        assert_eq!(d.north_deg(), 37.5);
        assert_eq!(d.east_deg(), -83.0);
        // North-west cell centre: half a cell in from both outer edges.
        let nw = d.cell_centre(0, 0);
        assert_eq!((nw.lon_deg, nw.lat_deg), (-84.25, 37.25));
    }

    #[test]
    fn centre_convention_shifts_corner_by_half_a_cell() {
        let s = small().replace("xllcorner -84.5", "xllcenter -84.25");
        assert_eq!(parse(&s).unwrap().west_deg(), -84.5);
    }

    #[test]
    fn round_trips_through_asc_text() {
        let d = parse(&small()).unwrap();
        assert_eq!(parse(&d.to_asc()).unwrap(), d);
    }

    #[test]
    fn grid_and_lonlat_are_inverse() {
        let d = parse(&small()).unwrap();
        let g = GridPoint { row: 0.3, col: 1.7 };
        let back = d.to_grid(d.to_lonlat(g));
        assert!((back.row - g.row).abs() < 1e-12 && (back.col - g.col).abs() < 1e-12);
    }

    #[test]
    fn bilinear_hits_posts_and_interpolates_between() {
        let d = parse(&small()).unwrap();
        assert_eq!(d.bilinear(GridPoint { row: 1.0, col: 2.0 }), Some(6.0));
        // Centre of the four posts 1, 2, 4, 5.
        assert_eq!(d.bilinear(GridPoint { row: 0.5, col: 0.5 }), Some(3.0));
        assert_eq!(
            d.bilinear(GridPoint {
                row: -0.1,
                col: 0.5
            }),
            None
        );
    }

    fn err(s: &str) -> String {
        let e = parse(s).unwrap_err().to_string();
        assert!(e.starts_with(P), "error must name the file: {e}");
        e
    }

    #[test]
    fn truncated_file_is_refused() {
        let e = err("ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n4 5");
        assert!(e.contains("truncated: 5 of 6"), "{e}");
        let e = err("ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2 3\n");
        assert!(e.contains("truncated: 3 of 6"), "{e}");
    }

    #[test]
    fn wrong_sizes_are_refused() {
        let e = err(&small_with("1 2 3", "1 2 3 7"));
        assert!(e.contains("line 7: wrong size: row 0 has 4 values"), "{e}");
        let e = err(&small_with("1 2 3", "1 2"));
        assert!(e.contains("wrong size: row 0 has 2 values"), "{e}");
        let e = err(&format!("{}7 8 9\n", small()));
        assert!(e.contains("data beyond the 2 rows"), "{e}");
    }

    #[test]
    fn nan_and_no_data_cells_are_refused() {
        let e = err(&small_with("4", "NaN"));
        assert!(
            e.contains("row 1, column 0") && e.contains("not finite"),
            "{e}"
        );
        let e = err(&small_with("5", "NaN"));
        assert!(
            e.contains("row 1, column 1") && e.contains("not finite"),
            "{e}"
        );
        let e = err(&small_with("5", "-9999"));
        assert!(e.contains("no-data value -9999"), "{e}");
        let e = err(&small_with("5", "x5"));
        assert!(e.contains("\"x5\"") && e.contains("not a number"), "{e}");
        let e = err(&small_with("5", "-32768"));
        assert!(e.contains("outside the plausible"), "{e}");
    }

    #[test]
    fn bad_headers_are_refused() {
        for (from, to, msg) in [
            ("ncols 3\n", "", "missing `ncols`"),
            ("ncols 3", "ncols 3.5", "`ncols` must be an integer"),
            (
                "cellsize 0.5",
                "cellsize -0.5",
                "`cellsize` must be positive",
            ),
            ("cellsize 0.5", "cellsize abc", "not a finite number"),
            (
                "cellsize 0.5",
                "cellsize 0.5\ncolour red",
                "unknown header key `colour`",
            ),
            (
                "yllcorner 36.5",
                "yllcorner 3650000",
                "not in geographic degrees",
            ),
            ("nrows 2\n", "nrows 2\nnrows 2\n", "given twice"),
        ] {
            let e = err(&small().replacen(from, to, 1));
            assert!(e.contains(msg), "{from:?} -> {to:?}: {e}");
        }
    }

    #[test]
    fn missing_file_names_the_path() {
        let e = Dem::read_asc(Path::new("/nonexistent/dem.asc"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("/nonexistent/dem.asc: cannot read"), "{e}");
    }
}
