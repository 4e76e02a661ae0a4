"""BP9 Okushiri 1993: the five-level hierarchy OK30 -> OK10 -> OK03 -> {AO15m, MB06m}.

Two runs of the same benchmark, both from Cliffs' own grids, physics and seafloor deformation
(data/bp09_okushiri/cliffs_grids/, bottomdefBP9_h.nc):

* the one-command run (`run_native`, the benchmark's result): `scarp run cases/bp09.toml`, the whole tree
  in one process with in-memory feeds, for the first hour; Cliffs' time steps 4 / 1.5 / 0.6 / 0.5 / 0.2 s
  (a nested grid's need not divide its parent's); outputs `<grid>_maxima.nc`, `<grid>_frames.nc`,
  `<grid>_gauges.nc` (CF-1.8);
* the two-stage Cliffs workflow (`run_cliffs`, the cross-check): `scarp cliffs` per grid with Cliffs'
  parameter files unchanged; each parent writes `<case>_<child>_{west,east,south,north}.nc`, each child
  runs with BPREFIX = the parent's case title and SRCDIR = the parent's output directory (which also holds
  the deformation file, APREFIX bottomdefBP9, quake = 1) and stops when its feed ends (freeze flag 0).

`analyze(source, ...)` computes the same measures from either (`NativeOutputs`, `CliffsOutputs`).
"""
import csv
import json
import math
import os
import shutil
import subprocess
import time as _time

import numpy as np
import netCDF4

import cliffs_io as cio
import metrics as M
import plotting as P

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data", "bp09_okushiri")
GRIDS = os.path.join(DATA, "cliffs_grids")
NATIVE_CASE = os.path.join(HERE, "..", "cases", "bp09.toml")
EARTH_R = 6371009.0
# (case title, BPREFIX, parameter file, grid file) of the two-stage Cliffs chain
CHAIN = [("OK30", "0", "paramsOK30s.txt", "OK30s_SSL2.1.nc"),
         ("OK10", "OK30", "paramsOK10s.txt", "OK10s_SSL2.1.nc"),
         ("OK03", "OK10", "paramsOK03s.txt", "OK03s_ssl.nc"),
         ("AO15", "OK03", "paramsAO15m.txt", "AO15m_SSL2.1.nc"),
         ("MB06", "OK03", "paramsMB06m.txt", "MB06m_SSL2.1.nc")]
GRID_FILES = {title: gridfile for title, _, _, gridfile in CHAIN}
NATIVE_NAMES = {"OK30": "OK30s", "OK10": "OK10s", "OK03": "OK03s", "AO15": "AO15m", "MB06": "MB06m"}
# Registration offsets (deg lon, deg lat) that SWALS adds to the survey coordinates (README)
OFFSETS = {"Tohoku": (0.001819, -0.011240), "UJNR": (0.000225, -0.011496), "Tsuji": (0.005152, -0.013185)}
SEARCH_RADIUS = {"MB06": 20.0, "AO15": 50.0, "OK03": 150.0}   # m, about 1.5-5 cells
MAX_SHORE_DISTANCE = 300.0                                    # m (SWALS: points farther are dropped)
RUNUP_THRESHOLD = 0.20
AONAE_PENINSULA = dict(lat_max=42.055, lon=(139.445, 139.465))   # grid coordinates (AO15m)
# Aonae timing probes (also the Aonae-west / Aonae-east gauges of cases/bp09.toml): the AO15m water nodes of
# 5-15 m still depth nearest to Tsuji's (registered) Aonae point on the west and on the east side of the
# peninsula, within 0.003 deg of its latitude
AONAE_PROBES = {"west": (139.4450617, 42.0467407), "east": (139.4596296, 42.0479259)}
# the tide gauges: (grid, gauge name in cases/bp09.toml); the nodes are those of Cliffs' parameter files
TIDE_GAUGES = {"Iwanai": "OK30", "Esashi": "OK10"}
CLIFFS = dict(runup=0.15, hamatsumae=13.0, aonae=12.5, monai=21.0)


def _env(threads):
    env = dict(os.environ)
    if threads:
        env["OMP_NUM_THREADS"] = str(threads)
    return env


def run_native(scarp, workdir, log=print, threads=None):
    """The benchmark's run: `scarp run cases/bp09.toml --out WORKDIR`. Returns {label: wall time (s)}."""
    os.makedirs(workdir, exist_ok=True)
    cmd = [scarp, "run", os.path.abspath(NATIVE_CASE), "--out", workdir, "--quiet"]
    t0 = _time.time()
    res = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=_env(threads))
    wall = _time.time() - t0
    log(f"  $ {' '.join(cmd)}  [wall {wall:.1f} s]")
    if res.returncode != 0:
        raise RuntimeError(f"scarp run failed ({res.returncode}) for {NATIVE_CASE}:\n{res.stdout}")
    walls = {"one command, 5 grids, 1 h": wall}
    with open(os.path.join(workdir, "timing.json"), "w") as f:
        json.dump(walls, f)
    return walls


def run_cliffs(scarp, workdir, log=print, threads=None, only=None):
    """The cross-check: Cliffs' two-stage chain through `scarp cliffs`. Returns {grid: wall time (s)}."""
    os.makedirs(workdir, exist_ok=True)
    defo = os.path.join(workdir, "bottomdefBP9_h.nc")
    if not os.path.exists(defo):
        shutil.copyfile(os.path.join(DATA, "bottomdefBP9_h.nc"), defo)
    walls = {}
    for title, bprefix, params, _ in CHAIN:
        if only and title not in only:
            continue
        walls[title] = cio.run_cliffs(scarp, os.path.join(workdir, title), workdir, bprefix, "bottomdefBP9",
                                      os.path.join(GRIDS, params), log=log, threads=threads)
    with open(os.path.join(workdir, "timing.json"), "w") as f:
        json.dump(walls, f)
    return walls


# ------------------------------------------------------------------ field data

def _dms(d, m, s):
    return float(d) + float(m) / 60.0 + float(s) / 3600.0


def _num(s):
    try:
        v = float(s)
    except (TypeError, ValueError):
        return None
    return None if v >= 99999 else v


def read_field():
    """List of dicts: set, name, lon, lat (as surveyed), lo, hi (m)."""
    pts = []
    with open(os.path.join(DATA, "FieldData_Tohoku.csv"), encoding="utf-8") as f:
        for k, r in enumerate(csv.reader(f)):
            if k == 0:
                continue
            z = _num(r[3])
            vals = [_num(v) for v in r[4:10]]
            if z is None or z <= 0 or any(v is None for v in vals):
                continue
            pts.append(dict(set="Tohoku", name=f"Tohoku {k} (q{r[0]})", lat=_dms(*vals[0:3]),
                            lon=_dms(*vals[3:6]), lo=z / 100.0, hi=z / 100.0))
    with open(os.path.join(DATA, "FieldData_UJNR.csv"), encoding="utf-8") as f:
        for k, r in enumerate(csv.reader(f)):
            if k == 0:
                continue
            z = _num(r[8])
            la = [_num(v) for v in r[3:7]]
            if z is None or any(v is None for v in la):
                continue
            pts.append(dict(set="UJNR", name=f"UJNR {r[0]} {r[11][:30]}", lat=la[0] + la[1] / 60.0,
                            lon=la[2] + la[3] / 60.0, lo=z, hi=z))
    with open(os.path.join(DATA, "FieldData_Tsuji.csv"), encoding="utf-8") as f:
        for k, r in enumerate(csv.reader(f)):
            if k == 0:
                continue
            h = r[2].strip()
            if "-" in h:
                a, b = (float(v) for v in h.split("-"))
            else:
                a = b = float(h)
            ll = [_num(v) for v in r[3:9]]
            if any(v is None for v in ll):
                continue
            pts.append(dict(set="Tsuji", name=r[0], lat=_dms(*ll[0:3]), lon=_dms(*ll[3:6]), lo=min(a, b),
                            hi=max(a, b)))
    return pts


def read_field_all_rows():
    """One dict per data row of the three survey files (for counting the rows read_field leaves out)."""
    out = []
    for ds in ("Tohoku", "UJNR", "Tsuji"):
        with open(os.path.join(DATA, f"FieldData_{ds}.csv"), encoding="utf-8") as f:
            out += [dict(set=ds) for k, r in enumerate(csv.reader(f)) if k > 0 and any(c.strip() for c in r)]
    return out


# ------------------------------------------------------------------ model fields

def east_north(lon, lat, lon0, lat0):
    """(east, north) offsets (m) of the points (lon, lat) (deg, arrays of any shape) from (lon0, lat0): the
    local equirectangular projection at lat0, good to 0.1% over the few km of one grid."""
    return (np.radians(np.asarray(lon, np.float64) - lon0) * EARTH_R * math.cos(math.radians(lat0)),
            np.radians(np.asarray(lat, np.float64) - lat0) * EARTH_R)


class Grid:
    """One grid's maxima: lon (deg E, index i), lat (deg N, index j), dep(j, i) still-water depth after the
    deformation (m, negative on land), maxe(j, i) maximum water level (m; on land ground + flow depth;
    NaN where the node was never wet, i.e. never deeper than h_min)."""

    def __init__(self, title, lon, lat, dep, maxe):
        self.title = title
        self.lon, self.lat = np.asarray(lon, np.float64), np.asarray(lat, np.float64)
        self.dep = np.asarray(dep, np.float64)
        self.maxe = np.asarray(maxe, np.float64)
        self.flooded = np.isfinite(self.maxe) & (self.dep < 0)
        self.ground = -self.dep
        self.shore = shoreline(self.lon, self.lat, self.dep)

    @classmethod
    def from_cliffs(cls, workdir, title):
        """From `<title>_maxwave.nc` of the two-stage run; the depth is the grid file's minus the deformation
        (quake = 1: the final depth, docs/scheme.md §4.2)."""
        lon, lat, dep0 = cio.read_grid(os.path.join(GRIDS, GRID_FILES[title]))
        _, _, maxe, _ = cio.read_maxwave(os.path.join(workdir, f"{title}_maxwave.nc"))
        return cls(title, lon, lat, dep0 - deformation(lon, lat), maxe)

    @classmethod
    def from_native(cls, workdir, title):
        """From `<grid>_maxima.nc` of the one-command run (its `depth` has the deformation applied)."""
        with netCDF4.Dataset(os.path.join(workdir, f"{NATIVE_NAMES[title]}_maxima.nc")) as nc:
            nc.set_auto_mask(False)
            return cls(title, nc["lon"][:], nc["lat"][:], np.array(nc["depth"][:], np.float64),
                       np.array(nc["max_elevation"][:], np.float64))

    def contains(self, lon, lat):
        return self.lon[0] <= lon <= self.lon[-1] and self.lat[0] <= lat <= self.lat[-1]

    def dist(self, lon, lat):
        """Distance (m) of every node from (lon, lat)."""
        dx, dy = east_north(self.lon, self.lat, lon, lat)
        return np.hypot(dx[None, :], dy[:, None])

    def shore_dist(self, lon, lat):
        """Distance (m) from (lon, lat) to the nearest point of the still-water shoreline (depth = 0)."""
        dx, dy = east_north(self.shore[:, 0], self.shore[:, 1], lon, lat)
        return float(np.hypot(dx, dy).min()) if self.shore.size else np.inf

    def node(self, lon, lat):
        """(j, i) of the node nearest to (lon, lat)."""
        return int(np.argmin(np.abs(self.lat - lat))), int(np.argmin(np.abs(self.lon - lon)))


class NativeOutputs:
    """The one-command run's CF outputs in `workdir` (`scarp run cases/bp09.toml`)."""
    label = "one command (`scarp run cases/bp09.toml`)"

    def __init__(self, workdir):
        self.dir = workdir

    def grids(self):
        return [Grid.from_native(self.dir, t) for t in ("MB06", "AO15", "OK03")]

    def _gauges(self, title):
        with netCDF4.Dataset(os.path.join(self.dir, f"{NATIVE_NAMES[title]}_gauges.nc")) as nc:
            nc.set_auto_mask(False)
            names = [str(s) for s in nc["station_name"][:]]
            return dict(names=names, time=np.array(nc["time"][:]), eta=np.array(nc["eta"][:], np.float64),
                        lon=np.array(nc["lon"][:]), lat=np.array(nc["lat"][:]), depth=np.array(nc["depth"][:]))

    def probes(self):
        """t (min), {side: eta(t)} at the Aonae probes, {side: (lon, lat, depth)} of the recorded nodes."""
        g = self._gauges("AO15")
        series, where = {}, {}
        for side in ("west", "east"):
            k = g["names"].index(f"Aonae-{side}")
            series[side] = g["eta"][k]
            where[side] = (float(g["lon"][k]), float(g["lat"][k]), float(g["depth"][k]))
        return g["time"] / 60.0, series, where

    def aonae_frames(self):
        """t (min), lon, lat, eta(t, lat, lon) of AO15m (NaN where dry)."""
        with netCDF4.Dataset(os.path.join(self.dir, "AO15m_frames.nc")) as nc:
            nc.set_auto_mask(False)
            return (np.array(nc["time"][:]) / 60.0, np.array(nc["lon"][:]), np.array(nc["lat"][:]),
                    np.array(nc["eta"][:], np.float64))

    def flood_time(self, ao):
        """Minutes at which each AO15m node first got wet (maxima `arrival_time` is the flooding time on
        land; NaN never), checked at every step."""
        with netCDF4.Dataset(os.path.join(self.dir, "AO15m_maxima.nc")) as nc:
            nc.set_auto_mask(False)
            return np.array(nc["arrival_time"][:], np.float64) / 60.0

    def tide(self, name):
        g = self._gauges(TIDE_GAUGES[name])
        k = g["names"].index(name)
        return g["time"] / 60.0, g["eta"][k], (float(g["lon"][k]), float(g["lat"][k]))


class CliffsOutputs:
    """The two-stage Cliffs workflow's outputs in `workdir` (`scarp cliffs` per grid)."""
    label = "two-stage Cliffs workflow (`scarp cliffs`, Cliffs' parameter files and time steps)"

    def __init__(self, workdir):
        self.dir = workdir
        self._frames = None

    def grids(self):
        return [Grid.from_cliffs(self.dir, t) for t in ("MB06", "AO15", "OK03")]

    def aonae_frames(self):
        """t (min), lon, lat, eta(t, lat, lon) of the AO15m screenshots (every 15 s; NaN where dry)."""
        if self._frames is None:
            sh = cio.Screens(os.path.join(self.dir, "AO15_sea_h.nc"))
            data = np.array(sh.var[:, :, :], dtype=np.float64)
            data[data < -1e30] = np.nan
            self._frames = (sh.time / 60.0, np.array(sh.x), np.array(sh.y), data)
            sh.close()
        return self._frames

    def probes(self):
        t, lon, lat, data = self.aonae_frames()
        series, where = {}, {}
        for side, (x, y) in AONAE_PROBES.items():
            j, i = int(np.argmin(np.abs(lat - y))), int(np.argmin(np.abs(lon - x)))
            series[side] = data[:, j, i]
            where[side] = (float(lon[i]), float(lat[j]), None)
        return t, series, where

    def flood_time(self, ao):
        t, _, _, data = self.aonae_frames()
        wet = np.isfinite(data[1:])
        return np.where(wet.any(axis=0), t[1:][np.argmax(wet, axis=0)], np.nan)

    def tide(self, name):
        G = cio.read_gauges(os.path.join(self.dir, f"{TIDE_GAUGES[name]}_gages.nc"))
        return G["time"] / 60.0, G["eta"][:, 0], (float(G["x"][0]), float(G["y"][0]))


def shoreline(lon, lat, dep):
    """(lon, lat) of the points where the depth crosses 0 between neighbouring nodes (linear
    interpolation along rows and columns; no wrap-around at the grid edges)."""
    land = dep < 0
    out = []
    m = land[:, 1:] != land[:, :-1]
    jj, ii = np.nonzero(m)
    a, b = dep[jj, ii], dep[jj, ii + 1]
    f = a / (a - b)
    out.append(np.c_[lon[ii] * (1 - f) + lon[ii + 1] * f, lat[jj]])
    m = land[1:, :] != land[:-1, :]
    jj, ii = np.nonzero(m)
    a, b = dep[jj, ii], dep[jj + 1, ii]
    f = a / (a - b)
    out.append(np.c_[lon[ii], lat[jj] * (1 - f) + lat[jj + 1] * f])
    return np.vstack(out)


_DEF = None


def deformation(lon, lat):
    """Bilinear interpolation of bottomdefBP9 (uplift, m) onto a lon x lat lattice (zero outside)."""
    global _DEF
    if _DEF is None:
        with netCDF4.Dataset(os.path.join(DATA, "bottomdefBP9_h.nc")) as nc:
            _DEF = (np.array(nc["lon"][:]), np.array(nc["lat"][:]), np.array(nc["ha"][0], np.float64))
    xs, ys, h = _DEF

    def w(xx, q):
        i = np.clip(np.searchsorted(xx, q, side="right") - 1, 0, xx.size - 2)
        a = (q - xx[i]) / (xx[i + 1] - xx[i])
        return i, np.clip(a, 0.0, 1.0), (q >= xx[0]) & (q <= xx[-1])

    i, a, okx = w(xs, lon)
    j, b, oky = w(ys, lat)
    v = ((h[np.ix_(j, i)] * (1 - a)[None, :] + h[np.ix_(j, i + 1)] * a[None, :]) * (1 - b)[:, None]
         + (h[np.ix_(j + 1, i)] * (1 - a)[None, :] + h[np.ix_(j + 1, i + 1)] * a[None, :]) * b[:, None])
    return np.where(oky[:, None] & okx[None, :], v, 0.0)


def model_runup(grids, lon, lat):
    """Highest flooded ground near (lon, lat) in the finest grid that holds the point:
    within SEARCH_RADIUS, widened to twice that and then to MAX_SHORE_DISTANCE if nothing is flooded there.
    Points farther than MAX_SHORE_DISTANCE from the grid's still-water shoreline (depth = 0) are dropped
    (registration failures; the test does not look at the model result). A point near the shoreline with
    no flooded land within MAX_SHORE_DISTANCE gets R = 0 (the moving shoreline never rose above still
    water there).
    Returns (R, highest MaxE on the same nodes, grid title, radius used, distance to shore, status) with
    status "ok", "not flooded" (R = 0) or "far from shore" / "outside grids" (R is None)."""
    for g in grids:
        if g.contains(lon, lat):
            ds = g.shore_dist(lon, lat)
            if ds > MAX_SHORE_DISTANCE:
                return None, None, g.title, None, ds, "far from shore"
            d = g.dist(lon, lat)
            for r in (SEARCH_RADIUS[g.title], 2 * SEARCH_RADIUS[g.title], MAX_SHORE_DISTANCE):
                s = (d <= r) & g.flooded
                if s.any():
                    return float(g.ground[s].max()), float(g.maxe[s].max()), g.title, r, ds, "ok"
            return 0.0, 0.0, g.title, None, ds, "not flooded"
    return None, None, None, None, None, "outside grids"


def _finest(grids, lon, lat):
    return next((g for g in grids if g.contains(lon, lat)), None)


def registration_check(grids, pts):
    """Per data set, without offset, with the SWALS offset, and with the translation that minimises the
    median distance on these grids: share of points on land (nearest node), median distance (m) to the
    still-water shoreline (depth crossing 0) of the finest grid holding the point."""
    out = {}

    def measure(sel, ox, oy):
        on_land, dists = 0, []
        for p in sel:
            lon, lat = p["lon"] + ox, p["lat"] + oy
            g = _finest(grids, lon, lat)
            if g is None:
                continue
            jj = int(np.argmin(np.abs(g.lat - lat)))
            ii = int(np.argmin(np.abs(g.lon - lon)))
            on_land += int(g.dep[jj, ii] < 0)
            dists.append(g.shore_dist(lon, lat))
        n = len(dists)
        return dict(n=n, on_land=on_land / max(n, 1), median_shore_m=float(np.median(dists)) if n else np.nan)

    for ds in ("Tohoku", "UJNR", "Tsuji"):
        sel = [p for p in pts if p["set"] == ds]
        ox0, oy0 = OFFSETS[ds]
        row = dict(raw=measure(sel, 0.0, 0.0), offset=measure(sel, ox0, oy0))
        n_off = row["offset"]["n"]
        best = None
        steps = np.arange(-8, 9) * 0.0005          # +-0.004 deg around the SWALS offset
        for dx in steps:
            for dy in steps:
                m = measure(sel, ox0 + dx, oy0 + dy)
                if m["n"] < n_off:
                    continue
                if best is None or m["median_shore_m"] < best[0]["median_shore_m"]:
                    best = (m, ox0 + dx, oy0 + dy)
        row["best"] = dict(best[0], lon=float(best[1]), lat=float(best[2]))
        out[ds] = row
    return out


def _region_max(g, lon, lat, radius):
    d = g.dist(lon, lat)
    s = (d <= radius) & g.flooded
    if not s.any():
        return 0.0, (lon, lat)
    k = np.argmax(np.where(s, g.ground, -np.inf))
    jj, ii = np.unravel_index(k, g.dep.shape)
    return float(g.ground[jj, ii]), (float(g.lon[ii]), float(g.lat[jj]))


def _find(pts, ds, key):
    for p in pts:
        if p["set"] == ds and p["name"].startswith(key):
            return p
    raise KeyError(key)


def runup_sensitivity(grids, pts):
    """Mean |e_k|, mean e_k and NRMSD over the same points (those kept by model_runup) for other choices the
    benchmark leaves open: one fixed search radius for every grid (no widening; nothing flooded -> 0) and
    the highest ground or the highest water level (MaxE) on the flooded nodes found. Returns a list of
    dicts (radius None = the default per-grid radii with widening)."""
    kept = []
    for p in pts:
        lon, lat = p["lon"] + OFFSETS[p["set"]][0], p["lat"] + OFFSETS[p["set"]][1]
        g = _finest(grids, lon, lat)
        if g is None or g.shore_dist(lon, lat) > MAX_SHORE_DISTANCE:
            continue
        kept.append((p, g, g.dist(lon, lat)))
    out = []
    for radius in (None, 50.0, 100.0, 150.0, 200.0, 300.0):
        for what in ("ground", "water level"):
            errs, vals = [], []
            for p, g, d in kept:
                radii = (SEARCH_RADIUS[g.title], 2 * SEARCH_RADIUS[g.title], MAX_SHORE_DISTANCE) \
                    if radius is None else (radius,)
                val = 0.0
                for r in radii:
                    s = (d <= r) & g.flooded
                    if s.any():
                        val = float((g.ground if what == "ground" else g.maxe)[s].max())
                        break
                errs.append(M.field_runup_error(val, p["lo"], p["hi"]))
                vals.append(val)
            e = np.array(errs)
            nr, _ = M.field_nrmsd(vals, [p["lo"] for p, _, _ in kept], [p["hi"] for p, _, _ in kept])
            out.append(dict(radius=radius, what=what, n=int(e.size), mean_abs=float(np.abs(e).mean()), nrmsd=nr,
                            mean_signed=float(e.mean()), within20=float(np.mean(np.abs(e) <= RUNUP_THRESHOLD))))
    return out


def survey_scatter(pts, within=200.0):
    """How much the survey itself varies locally: over the pairs of (registered) points less than `within` m
    apart, the ratio of the larger to the smaller height (the middle of a Tsuji range). A model that matched
    one point of a pair exactly would be off by 1 - 1/ratio or ratio - 1 at the other."""
    xy = [(p["lon"] + OFFSETS[p["set"]][0], p["lat"] + OFFSETS[p["set"]][1], 0.5 * (p["lo"] + p["hi"])) for p in pts]
    ratios = []
    for a in range(len(xy)):
        for b in range(a + 1, len(xy)):
            (x1, y1, h1), (x2, y2, h2) = xy[a], xy[b]
            d = EARTH_R * math.hypot(math.radians(x1 - x2) * math.cos(math.radians(0.5 * (y1 + y2))),
                                     math.radians(y1 - y2))
            if 0.0 < d <= within:          # points at the same coordinates are repeated readings
                ratios.append(max(h1, h2) / min(h1, h2))
    r = np.array(ratios)
    return dict(within_m=within, pairs=int(r.size), median_ratio=float(np.median(r)),
                share_over_1_5=float(np.mean(r > 1.5)), share_over_2=float(np.mean(r > 2.0)))


def aida(per):
    """Aida's (1978) geometric mean ratio K = exp(mean ln(O/M)) and spread kappa = exp(std ln(O/M)) over the
    points with a flooded model value (O: observed, the middle of a Tsuji range). K = 1 is no bias; the
    Japan Society of Civil Engineers (2002) guideline asks 0.95 < K < 1.05 and kappa < 1.45."""
    r = [math.log(0.5 * (q["lo"] + q["hi"]) / q["model"]) for q in per if q["model"]]
    r = np.array(r)
    return dict(n=int(r.size), K=float(math.exp(r.mean())), kappa=float(math.exp(r.std())))


def aonae_timing(src, ao, figdir, tag, figures=True):
    """Water level west and east of the Aonae peninsula, the order in which its shores flood, and a map of
    the first 0.5 m rise over AO15m (METRICS.md 5)."""
    t, series, where = src.probes()
    base = lambda s: s - s[0]                       # noqa: E731  (initial level incl. the deformation)
    west, east = base(series["west"]), base(series["east"])

    def first(s):
        k = np.where(s > 0.5)[0]
        return float(t[k[0]]) if k.size else None

    arr_w, arr_e = first(west), first(east)
    # crest of the first major wave at each probe: the highest water within 8 min after its arrival
    peaks = {}
    for name, s, a in (("west", west, arr_w), ("east", east, arr_e)):
        if a is None:
            peaks[name] = (None, None)
            continue
        sel = (t >= a) & (t <= a + 8.0) & np.isfinite(s)
        k = int(np.argmax(np.where(sel, s, -np.inf)))
        peaks[name] = (float(t[k]), float(s[k]))
    # order of flooding along the peninsula's west and east shores (land nodes next to water) near Aonae
    pa = ao.aonae_point
    dep = ao.dep
    lw = dep < 0
    west_shore = lw & ~np.roll(lw, 1, axis=1)
    east_shore = lw & ~np.roll(lw, -1, axis=1)
    box = (np.abs(ao.lat[:, None] - pa[1]) < 0.01) & (np.abs(ao.lon[None, :] - pa[0]) < 0.01)
    first_wet = src.flood_time(ao)
    fw, fe = first_wet[west_shore & box], first_wet[east_shore & box]
    out = dict(arrival_west_min=arr_w, arrival_east_min=arr_e, peak_west=peaks["west"], peak_east=peaks["east"],
               probe_west=where["west"][:2], probe_east=where["east"][:2],
               probe_depth=tuple(float(ao.dep[ao.node(*where[s][:2])]) for s in ("west", "east")),
               first_wet_west_shore_min=float(np.nanmedian(fw)) if np.isfinite(fw).any() else None,
               first_wet_east_shore_min=float(np.nanmedian(fe)) if np.isfinite(fe).any() else None,
               ao_point=pa, figure=None)
    if figures:
        tf, lon, lat, data = src.aonae_frames()
        hit = (data - np.nan_to_num(data[0])[None, :, :]) > 0.5
        arrival = np.where(hit.any(axis=0), tf[np.argmax(hit, axis=0)], np.nan)
        out["frame_step_min"] = float(tf[1] - tf[0])
        out["figure"] = P.bp09_aonae_arrival(figdir, tag, t, west, east, arr_w, arr_e, lon, lat, dep, arrival,
                                             where["west"][:2], where["east"][:2])
    return out


def _first_crest(t, s, level):
    """Time of the first local maximum above level (None if none)."""
    s = np.nan_to_num(np.asarray(s, np.float64), nan=-np.inf)
    for k in range(1, s.size - 1):
        if s[k] > level and s[k] >= s[k - 1] and s[k] >= s[k + 1]:
            return float(t[k])
    return None


def tide_gauge(src, name, figdir, tag, figures=True):
    """Model series at Cliffs' gauge node against the digitised record: extremes and first crest over the
    first 60 min, and the NRMSD of the model interpolated to the record's times (qualitative)."""
    t, eta, node = src.tide(name)
    obs = np.loadtxt(os.path.join(DATA, f"FieldData_{name}.csv"), delimiter=",", skiprows=1)
    sel = t <= 60.0
    on_obs = M.interp_no_extrap(t, eta, obs[:, 0])
    out = dict(node=node, model_max_60=float(np.nanmax(eta[sel])), model_min_60=float(np.nanmin(eta[sel])),
               obs_max=float(obs[obs[:, 0] <= 60.0, 1].max()), obs_min=float(obs[obs[:, 0] <= 60.0, 1].min()),
               first_crest_model=_first_crest(t, eta, 0.5), first_crest_obs=_first_crest(obs[:, 0], obs[:, 1], 0.5),
               nrmsd=M.nrmsd(on_obs, obs[:, 1]), n_obs=int(np.isfinite(on_obs).sum()), figure=None)
    if figures:
        out["figure"] = P.bp09_tide(figdir, tag, name, t, eta, obs[:, 0], obs[:, 1])
    return out


def analyze(src, figdir, tag="bp09", figures=True):
    """All BP9 measures from one run's outputs (src: NativeOutputs or CliffsOutputs). figures=False
    (the cross-check) writes no file."""
    res = dict(figures=[], label=src.label)
    mb, ao, ok = grids = src.grids()
    pts = read_field()
    pts_all = read_field_all_rows()
    res["registration"] = registration_check(grids, pts)
    per = []
    for p in pts:
        lon = p["lon"] + OFFSETS[p["set"]][0]
        lat = p["lat"] + OFFSETS[p["set"]][1]
        r, rm, gname, rad, dshore, status = model_runup(grids, lon, lat)
        e = None if r is None else M.field_runup_error(r, p["lo"], p["hi"])
        em = None if rm is None else M.field_runup_error(rm, p["lo"], p["hi"])
        per.append(dict(p, lon_reg=lon, lat_reg=lat, model=r, model_maxe=rm, grid=gname, radius=rad, err=e,
                        err_maxe=em, shore_m=dshore, status=status))
    res["points"] = per
    stats = {}
    for ds in ("Tohoku", "UJNR", "Tsuji", "all"):
        sel = [q for q in per if (ds == "all" or q["set"] == ds)]
        used = [q for q in sel if q["err"] is not None]
        ae = np.array([abs(q["err"]) for q in used])
        aem = np.array([q["err_maxe"] for q in used])
        flooded = [abs(q["err"]) for q in used if q["status"] == "ok"]
        lo, hi = [q["lo"] for q in used], [q["hi"] for q in used]
        nr, nr_max = M.field_nrmsd([q["model"] for q in used], lo, hi)
        nr_maxe, _ = M.field_nrmsd([q["model_maxe"] for q in used], lo, hi)
        # the same measure for a "model" that predicts the observations' mean everywhere (a baseline)
        mean_obs = float(np.mean([0.5 * (a + b) for a, b in zip(lo, hi)])) if used else np.nan
        nr_const, _ = M.field_nrmsd([mean_obs] * len(used), lo, hi)
        stats[ds] = dict(nrmsd=nr, nrmsd_max=nr_max, nrmsd_maxe=nr_maxe, nrmsd_constant=nr_const, mean_obs=mean_obs,n=len(sel), used=len(used), dropped=len(sel) - len(used),
                         no_coords=sum(1 for p in pts_all if p["set"] == ds or ds == "all") - len(sel),
                         outside=sum(q["status"] == "outside grids" for q in sel),
                         far=sum(q["status"] == "far from shore" for q in sel),
                         not_flooded=sum(q["status"] == "not flooded" for q in sel),
                         mean_abs_flooded_only=float(np.mean(flooded)) if flooded else np.nan,
                         n_flooded_only=len(flooded),
                         mean_abs=float(ae.mean()) if ae.size else np.nan,
                         mean_abs_maxe=float(np.abs(aem).mean()) if aem.size else np.nan,
                         mean_signed_maxe=float(aem.mean()) if aem.size else np.nan,
                         mean_signed=float(np.mean([q["err"] for q in used])) if used else np.nan,
                         within20=float(np.mean(ae <= 0.2)) if ae.size else np.nan)
    res["stats"] = stats
    res["by_grid"] = {g.title: dict(n=len(e), mean_abs=float(np.mean(np.abs(e))), mean_signed=float(np.mean(e)))
                      for g in grids for e in [[q["err"] for q in per if q["grid"] == g.title and q["err"] is not None]]
                      if e}
    res["by_height"] = []       # mean |e_k| by observed height (m; the middle of a Tsuji range)
    for lo, hi in ((0.0, 5.0), (5.0, 8.0), (8.0, 12.0), (12.0, 40.0)):
        e = [abs(q["err"]) for q in per if q["err"] is not None and lo <= 0.5 * (q["lo"] + q["hi"]) < hi]
        res["by_height"].append(dict(lo=lo, hi=hi, n=len(e), mean_abs=float(np.mean(e)) if e else np.nan))
    res["aida"] = aida([q for q in per if q["err"] is not None])
    res["sensitivity"] = runup_sensitivity(grids, pts)
    import bp09_boxes           # here, not at the top: bp09_boxes builds on this module
    res["boxes"] = bp09_boxes.score(grids, pts)
    res["survey_scatter"] = survey_scatter(pts)
    # named sites
    ts_aonae = _find(pts, "Tsuji", "Aonae")
    ts_cliff = _find(pts, "Tsuji", "Hind cliff")
    ts_hama = _find(pts, "Tsuji", "Hatsumatsumae")
    ts_monai = _find(pts, "Tsuji", "Monai Camping")
    off = OFFSETS["Tsuji"]
    reg = lambda p: (p["lon"] + off[0], p["lat"] + off[1])        # noqa: E731
    ao.aonae_point = reg(ts_aonae)
    sites = {}
    pen = (ao.lat[:, None] <= AONAE_PENINSULA["lat_max"]) & (ao.lon[None, :] >= AONAE_PENINSULA["lon"][0]) \
        & (ao.lon[None, :] <= AONAE_PENINSULA["lon"][1]) & ao.flooded
    k = np.argmax(np.where(pen, ao.ground, -np.inf))
    jj, ii = np.unravel_index(k, ao.dep.shape)
    sites["Aonae"] = dict(model=(float(ao.ground[jj, ii]), (float(ao.lon[ii]), float(ao.lat[jj]))),
                          obs="3.2-10.2 m (Tsuji); hind cliff 12.4 m", cliffs=CLIFFS["aonae"],
                          region="highest flooded ground on the Aonae peninsula, AO15m nodes at lat <= 42.055, "
                                 "lon 139.445-139.465")
    sites["Hamatsumae"] = dict(model=_region_max(ao, *reg(ts_hama), 500.0), obs="8.3-13.2 m (Tsuji)",
                               cliffs=CLIFFS["hamatsumae"],
                               region="flooded land within 500 m of Tsuji's Hatsumatsumae point (AO15m)")
    k = np.argmax(np.where(mb.flooded, mb.ground, -np.inf))
    jj, ii = np.unravel_index(k, mb.dep.shape)
    sites["Monai"] = dict(model=(float(mb.ground[jj, ii]), (float(mb.lon[ii]), float(mb.lat[jj]))),
                          obs="30.6 m (Tsuji), 31.5 m (UJNR 14), 31.7 m (Tohoku max)", cliffs=CLIFFS["monai"],
                          region="highest flooded ground in the MB06m grid")
    for name, p in (("Aonae (Tsuji point)", ts_aonae), ("Hind cliff of Aonae (Tsuji)", ts_cliff),
                    ("Hamatsumae (Tsuji point)", ts_hama), ("Monai camping site (Tsuji)", ts_monai)):
        q = next(q for q in per if q["set"] == "Tsuji" and q["name"] == p["name"])
        sites[name] = dict(point=q)
    u14 = next(q for q in per if q["set"] == "UJNR" and q["name"].startswith("UJNR 14 "))
    sites["Monai valley head (UJNR 14)"] = dict(point=u14)
    res["sites"] = sites
    res["aonae"] = aonae_timing(src, ao, figdir, tag, figures)
    for name in TIDE_GAUGES:
        res[name.lower()] = tide_gauge(src, name, figdir, tag, figures)
    if not figures:
        return res
    res["figures"] += [res["aonae"]["figure"], res["iwanai"]["figure"], res["esashi"]["figure"]]
    # maps and profiles
    for g, fname, title, vmax in ((ao, f"{tag}_map_aonae.png", "BP9 Aonae (AO15m): flooded land and survey points", 15),
                                  (mb, f"{tag}_map_monai.png", "BP9 Monai valley (MB06m): flooded land and survey points", 32),
                                  (ok, f"{tag}_map_okushiri.png", "BP9 Okushiri (OK03): flooded land and survey points", 30)):
        ptsg = [(q["lon_reg"], q["lat_reg"], q["hi"]) for q in per if g.contains(q["lon_reg"], q["lat_reg"])]
        res["figures"].append(P.bp09_map(figdir, fname, g.lon, g.lat, g.dep, g.maxe, ptsg, title, vmax=vmax))
    res["figures"].append(P.bp09_boxes(figdir, f"{tag}_boxes.png", grids, res["boxes"]["boxes"],
                                       [(q["lon_reg"], q["lat_reg"]) for q in per]))
    write_boxes_csv(os.path.join(figdir, f"{tag}_runup_boxes.csv"), res["boxes"]["boxes"])
    used = [q for q in per if q["model"] is not None]
    res["figures"].append(P.bp09_scatter(figdir, tag, [0.5 * (q["lo"] + q["hi"]) for q in used],
                                         [q["model"] for q in used], [q["set"] for q in used]))
    lon_mid = 139.47
    for coast, sel in (("west", lambda q: q["lon_reg"] < lon_mid), ("east", lambda q: q["lon_reg"] >= lon_mid)):
        qs = [q for q in used if sel(q)]
        res["figures"].append(P.bp09_runup_profile(figdir, tag, [q["lat_reg"] for q in qs],
                                                   [0.5 * (q["lo"] + q["hi"]) for q in qs],
                                                   [q["lat_reg"] for q in qs], [q["model"] for q in qs], coast))
    with open(os.path.join(figdir, f"{tag}_runup_points.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["set", "name", "lon_surveyed", "lat_surveyed", "lon_registered", "lat_registered",
                    "obs_lo_m", "obs_hi_m", "model_m", "grid", "search_radius_m", "error", "model_maxe_m",
                    "error_maxe", "shore_distance_m", "status"])
        for q in per:
            w.writerow([q["set"], q["name"], f"{q['lon']:.6f}", f"{q['lat']:.6f}", f"{q['lon_reg']:.6f}",
                        f"{q['lat_reg']:.6f}", q["lo"], q["hi"],
                        "" if q["model"] is None else f"{q['model']:.2f}", q["grid"] or "",
                        q["radius"] or "", "" if q["err"] is None else f"{q['err']:.3f}",
                        "" if q["model_maxe"] is None else f"{q['model_maxe']:.2f}",
                        "" if q["err_maxe"] is None else f"{q['err_maxe']:.3f}",
                        "" if q["shore_m"] is None else f"{q['shore_m']:.0f}", q["status"]])
    return res


def write_boxes_csv(path, boxes):
    """One row per box of the box score (bp09_boxes.py): where, what it holds, the box error."""
    keys = ["grid", "side_m", "lon", "lat", "n_members", "n_obs", "sets", "obs_min", "obs_max", "obs_mean",
            "model_how", "model_n", "model_min", "model_max", "model_mean", "error", "overlap"]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for b in boxes:
            w.writerow([" ".join(b[k]) if k == "sets" else "" if b[k] is None else
                        f"{b[k]:.6f}" if k in ("lon", "lat") else f"{b[k]:.3f}" if isinstance(b[k], float) else b[k]
                        for k in keys])


def _m(v):
    return "—" if v is None else f"{v:.1f}"


def rows(res):
    pc = lambda v: f"{100 * v:+.1f}%"          # noqa: E731
    pa = lambda v: f"{100 * v:.1f}%"           # noqa: E731
    out = []
    s = res["stats"]
    a = s["all"]
    bx = res["boxes"]["main"]
    out.append(("BP9", f"field runup, box score (docs/validation/bp09_box_score.md): E_box = mean over {bx['n_boxes']} "
                f"boxes of |mean model - mean obs| / mean obs ({bx['n_points']} survey points in OK03, SWALS "
                f"offsets; 1.5 km boxes on OK03, 120 m on AO15m and MB06m; {bx['n_not_flooded']} boxes not flooded; "
                f"{bx['n_no_land']} boxes without land left out); share of boxes whose ranges overlap "
                f"{pa(bx['overlap'])}", pa(bx["error"]), "<= 20%",
                "PASS" if bx["error"] <= RUNUP_THRESHOLD else "FAIL", f"{pa(CLIFFS['runup'])} (box scoring)"))
    out.append(("BP9", f"field runup, all sets: per-point mean |e_k| ({a['used']} points incl. {a['not_flooded']} not "
                f"flooded (e_k = -100%); {a['dropped']} dropped: {a['far']} > 300 m from the shoreline, "
                f"{a['outside']} outside OK03; {a['no_coords']} rows without coordinates or height not counted)",
                pa(a["mean_abs"]), "reported (the 20% level is for the box score)", "—", "—"))
    out.append(("BP9", f"field runup, all sets: NRMSD over the same {a['used']} points (METRICS.md 2, Cliffs' "
                "N.St.D.: RMS of the e_k numerators / range of the observations), in brackets NRMSD_max; baseline: "
                f"the NRMSD of a constant {a['mean_obs']:.1f} m (the observations' mean) at every point",
                f"{pa(a['nrmsd'])} ({pa(a['nrmsd_max'])}); baseline {pa(a['nrmsd_constant'])}",
                "reported (no better than the baseline: not a test)", "—", "—"))
    for ds in ("Tohoku", "UJNR", "Tsuji"):
        d = s[ds]
        out.append(("BP9", f"field runup, {ds}: mean |e_k|, mean e_k, share |e_k| <= 20%, NRMSD ({d['used']}/{d['n']} "
                    "points)", f"{pa(d['mean_abs'])}, {pc(d['mean_signed'])}, {pa(d['within20'])}, {pa(d['nrmsd'])}",
                    "reported", "—", "—"))
    k = res["aida"]
    out.append(("BP9", f"field runup, all sets: Aida's K (geometric mean of observed/model) and kappa (its spread), "
                f"{k['n']} points with flooded land",
                f"K = {k['K']:.2f}, kappa = {k['kappa']:.2f}", "reported (JSCE 2002: 0.95-1.05, < 1.45)", "—", "—"))
    for name in ("Hamatsumae", "Aonae", "Monai"):
        st = res["sites"][name]
        out.append(("BP9", f"max runup at {name} ({st['region']}); observed {st['obs']}",
                    f"{st['model'][0]:.1f} m", "reported", "—", f"{st['cliffs']:.1f} m"))
    for name in ("Aonae (Tsuji point)", "Hind cliff of Aonae (Tsuji)", "Hamatsumae (Tsuji point)",
                 "Monai camping site (Tsuji)", "Monai valley head (UJNR 14)"):
        q = res["sites"][name]["point"]
        obs = f"{q['lo']:.1f}" if q["lo"] == q["hi"] else f"{q['lo']:.1f}-{q['hi']:.1f}"
        ok = q["err"] is not None and abs(q["err"]) <= RUNUP_THRESHOLD
        mod = "—" if q["model"] is None else f"{q['model']:.1f}"
        out.append(("BP9", f"runup at {name}: model {mod} m, observed {obs} m",
                    "—" if q["err"] is None else pc(q["err"]), "|e_k| <= 20%", "PASS" if ok else "FAIL", "—"))
    t = res["aonae"]
    aw, ae = t["arrival_west_min"], t["arrival_east_min"]
    ok_first = aw is not None and 3.0 <= aw <= 7.0 and (ae is None or aw < ae)   # convention of METRICS.md 5
    out.append(("BP9", "Aonae: first wave (rise > 0.5 m) west / east of the peninsula",
                f"{'—' if aw is None else f'{aw:.1f}'} / {'—' if ae is None else f'{ae:.1f}'} min",
                "west first, about 5 min", "PASS" if ok_first else "FAIL", "about 5 min, from the west"))
    pw, pe = t["peak_west"], t["peak_east"]
    ok_second = pw[0] is not None and pe[0] is not None and pe[0] > pw[0]
    out.append(("BP9", "Aonae: crest of the first major wave (highest water within 8 min of the arrival) west / east",
                f"{pw[1]:.1f} m at {pw[0]:.1f} min / {pe[1]:.1f} m at {pe[0]:.1f} min" if ok_second else "—",
                "east crest after the west crest", "PASS" if ok_second else "FAIL",
                "second wave from the east a few min later (GeoClaw: about 10 min)"))
    for name in ("iwanai", "esashi"):
        g = res[name]
        out.append(("BP9", f"{name.capitalize()} tide gauge, first 60 min: model max / min vs record; "
                    "first crest above 0.5 m, model vs record",
                    f"{g['model_max_60']:.2f} / {g['model_min_60']:.2f} m vs {g['obs_max']:.2f} / {g['obs_min']:.2f} m; "
                    f"{_m(g['first_crest_model'])} vs {_m(g['first_crest_obs'])} min; NRMSD at the record's "
                    f"{g['n_obs']} times {pa(g['nrmsd'])}", "qualitative", "—", "—"))
    return out


def cross_check_rows(a, b):
    """The headline figures of the one-command run (a) next to the two-stage Cliffs workflow's (b):
    (quantity, a, b)."""
    pa = lambda v: f"{100 * v:.1f}%"           # noqa: E731
    out = []
    for key, what in (("main", "1x"), ("no_offsets", "1x, survey coordinates as surveyed")):
        x, y = a["boxes"][key], b["boxes"][key]
        out.append((f"field runup box score E_box / overlap share ({what}; {x['n_boxes']} / {y['n_boxes']} boxes)",
                    f"{pa(x['error'])} / {pa(x['overlap'])}", f"{pa(y['error'])} / {pa(y['overlap'])}"))
    for ds in ("all", "Tohoku", "UJNR", "Tsuji"):
        x, y = a["stats"][ds], b["stats"][ds]
        out.append((f"field runup mean \|e_k\|, {ds} ({x['used']} / {y['used']} points)", pa(x["mean_abs"]),
                    pa(y["mean_abs"])))
    out.append(("field runup mean e_k, all", f"{100 * a['stats']['all']['mean_signed']:+.1f}%",
                f"{100 * b['stats']['all']['mean_signed']:+.1f}%"))
    out.append(("field runup NRMSD, all (water-level estimate)",
                f"{pa(a['stats']['all']['nrmsd'])} ({pa(a['stats']['all']['nrmsd_maxe'])})",
                f"{pa(b['stats']['all']['nrmsd'])} ({pa(b['stats']['all']['nrmsd_maxe'])})"))
    for name in ("Hamatsumae", "Aonae", "Monai"):
        out.append((f"max runup at {name}", f"{a['sites'][name]['model'][0]:.2f} m", f"{b['sites'][name]['model'][0]:.2f} m"))
    for side in ("west", "east"):
        out.append((f"Aonae {side}: first rise of 0.5 m / crest", 
                    f"{_m(a['aonae'][f'arrival_{side}_min'])} min / {_m(a['aonae'][f'peak_{side}'][1])} m at "
                    f"{_m(a['aonae'][f'peak_{side}'][0])} min",
                    f"{_m(b['aonae'][f'arrival_{side}_min'])} min / {_m(b['aonae'][f'peak_{side}'][1])} m at "
                    f"{_m(b['aonae'][f'peak_{side}'][0])} min"))
    for name in ("iwanai", "esashi"):
        x, y = a[name], b[name]
        out.append((f"{name.capitalize()}: max / min in 60 min", f"{x['model_max_60']:.2f} / {x['model_min_60']:.2f} m",
                    f"{y['model_max_60']:.2f} / {y['model_min_60']:.2f} m"))
    return out
