#!/usr/bin/env python3
"""Convert Matplotlib's Jacksboro fault sample DEM (.npz) into an ESRI ASCII grid.

Run once by hand; the pipeline only ever reads the .asc it writes (see
assets/terrain/PROVENANCE.md). Standard library only: an .npz is a zip of
.npy arrays, whose format is a short header followed by raw little-endian data.

    python3 tools/convert-jacksboro-dem.py SRC.npz assets/terrain/jacksboro_fault_dem.asc

The bounds stored beside the elevations are not taken on trust; the script
checks them and stops if any check fails:
  * dx == dy == 3 arc-seconds;
  * xmax - xmin == ncols * dx and |ymax - ymin| == nrows * dy, so the bounds are
    outer cell edges, not cell centres;
  * the stored "ymin" is the larger latitude: the names are swapped, and the
    script uses max/min instead of the names;
  * cell centres then fall on whole multiples of 3", the posting of USGS
    3-arc-second DEMs (and of SPLAT!'s SDF tiles);
  * orientation: row 0 is north and column 0 is west. Two facts of the
    region decide it. (1) Pine Mountain, a straight ridge striking about N60E,
    ends against the Jacksboro fault; its escarpment, traced as the steepest
    north-to-south drop in each column east of the fault, must climb towards
    row 0 as the column grows. That holds for the north-up, west-left reading
    and for its 180-degree rotation, and fails for either single mirror.
    (2) Jellico, TN (36.5873 N, 84.1277 W) lies in a valley at about 300 m;
    of the four readings, north-up puts it lowest and below 400 m, while the
    180-degree rotation puts it on the ~650 m plateau west of the fault.
"""
import ast
import hashlib
import struct
import sys
import zipfile

ARCSEC3 = 1.0 / 1200.0


def read_npy(blob):
    """Return (header dict, payload bytes) of one .npy member."""
    if blob[:6] != b"\x93NUMPY":
        raise ValueError("not an .npy member")
    if blob[6] == 1:
        (hlen,) = struct.unpack("<H", blob[8:10])
        start = 10
    else:
        (hlen,) = struct.unpack("<I", blob[8:12])
        start = 12
    header = ast.literal_eval(blob[start:start + hlen].decode("latin1"))
    return header, blob[start + hlen:]


def scalar(z, name):
    header, payload = read_npy(z.read(name + ".npy"))
    assert header["descr"] == "<f8" and header["shape"] == (), (name, header)
    return struct.unpack("<d", payload[:8])[0]


def close(a, b, tol=1e-9):
    return abs(a - b) <= tol


def escarpment_slope(elev, ncols):
    """Least-squares slope d(row)/d(col) of Pine Mountain's escarpment.

    For each column 250..402 (east of the fault), smoothed over 5 columns, the
    escarpment is the row in 6..199 with the largest drop over 12 rows.
    """
    pts = []
    for c in range(250, ncols):
        cols = range(max(0, c - 2), min(ncols, c + 3))
        col = [sum(elev[r * ncols + cc] for cc in cols) / len(cols) for r in range(212)]
        pts.append((c, max(range(6, 200), key=lambda r: col[r - 6] - col[r + 6])))
    n = len(pts)
    mc = sum(c for c, _ in pts) / n
    mr = sum(r for _, r in pts) / n
    num = sum((c - mc) * (r - mr) for c, r in pts)
    den = sum((c - mc) ** 2 for c, _ in pts)
    return num / den


def jellico_medians(elev, nrows, ncols, north, west):
    """Median elevation of the 7x7 cells around Jellico under each reading."""
    lat, lon = 36.5873, -84.1277
    r = int((north - lat) * 1200)
    c = int((lon - west) * 1200)
    out = {}
    for name, rr, cc in (("north-up", r, c), ("row-flip", nrows - 1 - r, c),
                         ("col-flip", r, ncols - 1 - c), ("rot180", nrows - 1 - r, ncols - 1 - c)):
        vals = sorted(elev[i * ncols + j] for i in range(rr - 3, rr + 4) for j in range(cc - 3, cc + 4))
        out[name] = vals[len(vals) // 2]
    return out


def main(src, dst):
    raw = open(src, "rb").read()
    z = zipfile.ZipFile(src)
    header, payload = read_npy(z.read("elevation.npy"))
    assert header["descr"] == "<i2" and not header["fortran_order"], header
    nrows, ncols = header["shape"]
    elev = struct.unpack("<%dh" % (nrows * ncols), payload[: 2 * nrows * ncols])

    dx, dy = scalar(z, "dx"), scalar(z, "dy")
    xmin, xmax = scalar(z, "xmin"), scalar(z, "xmax")
    ymin, ymax = scalar(z, "ymin"), scalar(z, "ymax")
    print("stored: shape %dx%d dx=%r dy=%r xmin=%r xmax=%r ymin=%r ymax=%r"
          % (nrows, ncols, dx, dy, xmin, xmax, ymin, ymax))

    assert close(dx, ARCSEC3, 1e-15) and close(dy, ARCSEC3, 1e-15), "not 3 arc-seconds"
    west, east = min(xmin, xmax), max(xmin, xmax)
    south, north = min(ymin, ymax), max(ymin, ymax)
    if ymin > ymax:
        print("note: stored ymin > ymax; the latitude names are swapped")
    assert close(east - west, ncols * dx), "lon extent is not ncols * dx: bounds are not edges"
    assert close(north - south, nrows * dy), "lat extent is not nrows * dy: bounds are not edges"
    for edge in (west, south):
        # An edge half a post from the 3" lattice puts the centres on it.
        frac = (edge / ARCSEC3) % 1.0
        assert close(frac, 0.5, 1e-6), "cell centres are not on the 3-arc-second lattice"
    slope = escarpment_slope(elev, ncols)
    print("Pine Mountain escarpment: d(row)/d(col) = %.3f" % slope)
    assert slope < -0.3, "escarpment does not climb to row 0 going east: a single mirror"
    jellico = jellico_medians(elev, nrows, ncols, north, west)
    print("Jellico 7x7 median elevation by reading: %s" % jellico)
    assert min(jellico, key=jellico.get) == "north-up" and jellico["north-up"] < 400, jellico
    assert min(elev) > -1000 and max(elev) < 2100, "implausible elevations"

    # ESRI ASCII grid: corner = outer south-west edge, rows north to south.
    lines = [
        "ncols %d" % ncols,
        "nrows %d" % nrows,
        "xllcorner %r" % west,
        "yllcorner %r" % south,
        "cellsize %r" % dx,
        "NODATA_value -32768",
    ]
    for r in range(nrows):
        lines.append(" ".join(str(v) for v in elev[r * ncols:(r + 1) * ncols]))
    out = ("\n".join(lines) + "\n").encode("ascii")
    with open(dst, "wb") as f:
        f.write(out)
    print("bounds (edges): west %.6f east %.6f south %.6f north %.6f" % (west, east, south, north))
    print("elevation: min %d max %d m" % (min(elev), max(elev)))
    print("sha256 source %s" % hashlib.sha256(raw).hexdigest())
    print("sha256 result %s" % hashlib.sha256(out).hexdigest())


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
