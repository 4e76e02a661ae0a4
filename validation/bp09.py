"""BP9 Okushiri 1993: the five-level Cliffs hierarchy OK30 -> OK10 -> OK03 -> {AO15m, MB06m}.

Cliffs' own grids, parameter files and seafloor deformation (data/bp09_okushiri/cliffs_grids/,
bottomdefBP9_h.nc) are used unchanged, with Cliffs' two-stage nesting: each parent writes
`<case>_<child>_{west,east,south,north}.nc`; each child runs with BPREFIX = the parent's case title
and SRCDIR = the parent's output directory (which also holds the deformation file, APREFIX
bottomdefBP9, quake = 1). Every child stops when its feed ends (freeze flag 0).
"""
import csv
import json
import math
import os
import shutil

import numpy as np
import netCDF4

import cliffs_io as cio
import metrics as M
import plotting as P

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data", "bp09_okushiri")
GRIDS = os.path.join(DATA, "cliffs_grids")
EARTH_R = 6371009.0
# (case title, BPREFIX, parameter file, grid file)
CHAIN = [("OK30", "0", "paramsOK30s.txt", "OK30s_SSL2.1.nc"),
         ("OK10", "OK30", "paramsOK10s.txt", "OK10s_SSL2.1.nc"),
         ("OK03", "OK10", "paramsOK03s.txt", "OK03s_ssl.nc"),
         ("AO15", "OK03", "paramsAO15m.txt", "AO15m_SSL2.1.nc"),
         ("MB06", "OK03", "paramsMB06m.txt", "MB06m_SSL2.1.nc")]
# Registration offsets (deg lon, deg lat) that SWALS adds to the survey coordinates (README)
OFFSETS = {"Tohoku": (0.001819, -0.011240), "UJNR": (0.000225, -0.011496), "Tsuji": (0.005152, -0.013185)}
SEARCH_RADIUS = {"MB06": 20.0, "AO15": 50.0, "OK03": 150.0}   # m, about 1.5-5 cells
MAX_SHORE_DISTANCE = 300.0                                    # m (SWALS: points farther are dropped)
RUNUP_THRESHOLD = 0.20
AONAE_PENINSULA = dict(lat_max=42.055, lon=(139.445, 139.465))   # grid coordinates (AO15m)
CLIFFS = dict(runup=0.15, hamatsumae=13.0, aonae=12.5, monai=21.0)


def run(scarp, workdir, log=print, threads=None, only=None):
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

class Grid:
    def __init__(self, workdir, title, gridfile):
        self.title = title
        self.lon, self.lat, dep0 = cio.read_grid(os.path.join(GRIDS, gridfile))
        _, _, self.maxe, _ = cio.read_maxwave(os.path.join(workdir, f"{title}_maxwave.nc"))
        self.dep = dep0 - deformation(self.lon, self.lat)    # quake = 1: final depth (numerics.md 4.2)
        self.flooded = np.isfinite(self.maxe) & (self.dep < 0)
        self.ground = -self.dep
        self.shore = shoreline(self.lon, self.lat, self.dep)

    def contains(self, lon, lat):
        return self.lon[0] <= lon <= self.lon[-1] and self.lat[0] <= lat <= self.lat[-1]

    def dist(self, lon, lat):
        """Distance (m) of every node from (lon, lat)."""
        dx = np.radians(self.lon - lon)[None, :] * EARTH_R * math.cos(math.radians(lat))
        dy = np.radians(self.lat - lat)[:, None] * EARTH_R
        return np.hypot(dx, dy)

    def shore_dist(self, lon, lat):
        """Distance (m) from (lon, lat) to the nearest point of the still-water shoreline (depth = 0)."""
        dx = np.radians(self.shore[:, 0] - lon) * EARTH_R * math.cos(math.radians(lat))
        dy = np.radians(self.shore[:, 1] - lat) * EARTH_R
        return float(np.hypot(dx, dy).min()) if self.shore.size else np.inf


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


def aonae_timing(workdir, figdir, tag, ao):
    """Water level west and east of the Aonae peninsula (AO15m screenshots) and an arrival-time map."""
    sh = cio.Screens(os.path.join(workdir, "AO15_sea_h.nc"))
    data = np.array(sh.var[:, :, :], dtype=np.float64)
    data[data < -1e30] = np.nan
    t = sh.time / 60.0
    lon, lat = sh.x, sh.y
    sh.close()
    dep = ao.dep
    # probes: the water nodes of 5-15 m still depth nearest to the Aonae survey point on the west and on
    # the east side of the peninsula, within +-0.003 deg latitude of it
    pa = ao_point = ao.aonae_point
    LON, LAT = np.meshgrid(lon, lat)
    cand = (dep >= 5.0) & (dep <= 15.0) & (np.abs(LAT - pa[1]) <= 0.003)
    dist = np.hypot((LON - pa[0]) * math.cos(math.radians(pa[1])), LAT - pa[1])
    jw, iw = np.unravel_index(np.argmin(np.where(cand & (LON < pa[0]), dist, np.inf)), dep.shape)
    je, ie = np.unravel_index(np.argmin(np.where(cand & (LON > pa[0]), dist, np.inf)), dep.shape)
    base = lambda s: s - s[0]                       # noqa: E731  (initial level incl. the deformation)
    west = base(data[:, jw, iw])
    east = base(data[:, je, ie])

    def first(s):
        k = np.where(s > 0.5)[0]
        return float(t[k[0]]) if k.size else None

    arr_w, arr_e = first(west), first(east)
    # second major peak at the east probe after the first west arrival
    # crest of the first major wave at each probe: the highest water within 8 min after its arrival
    peaks = {}
    for name, s, a in (("west", west, arr_w), ("east", east, arr_e)):
        if a is None:
            peaks[name] = (None, None)
            continue
        sel = (t >= a) & (t <= a + 8.0) & np.isfinite(s)
        k = int(np.argmax(np.where(sel, s, -np.inf)))
        peaks[name] = (float(t[k]), float(s[k]))
    rise = data - np.nan_to_num(data[0])[None, :, :]
    hit = rise > 0.5
    any_hit = hit.any(axis=0)
    arrival = np.where(any_hit, t[np.argmax(hit, axis=0)], np.nan)
    fig = P.bp09_aonae_arrival(figdir, tag, t, west, east, arr_w, arr_e, lon, lat, dep, arrival,
                               (float(lon[iw]), float(lat[jw])), (float(lon[ie]), float(lat[je])))
    # order of wetting along the peninsula's west and east shores (land nodes next to water)
    lw = dep < 0
    west_shore = lw & ~np.roll(lw, 1, axis=1)
    east_shore = lw & ~np.roll(lw, -1, axis=1)
    box = (np.abs(lat[:, None] - pa[1]) < 0.01) & (np.abs(lon[None, :] - pa[0]) < 0.01)
    wet = np.isfinite(data[1:])
    first_wet = np.where(wet.any(axis=0), t[1:][np.argmax(wet, axis=0)], np.nan)
    fw = first_wet[west_shore & box]
    fe = first_wet[east_shore & box]
    return dict(arrival_west_min=arr_w, arrival_east_min=arr_e, peak_west=peaks["west"], peak_east=peaks["east"],
                probe_west=(float(lon[iw]), float(lat[jw])), probe_east=(float(lon[ie]), float(lat[je])),
                probe_depth=(float(dep[jw, iw]), float(dep[je, ie])),
                first_wet_west_shore_min=float(np.nanmedian(fw)) if np.isfinite(fw).any() else None,
                first_wet_east_shore_min=float(np.nanmedian(fe)) if np.isfinite(fe).any() else None,
                figure=fig, ao_point=ao_point)


def _first_crest(t, s, level):
    """Time of the first local maximum above level (None if none)."""
    s = np.nan_to_num(np.asarray(s, np.float64), nan=-np.inf)
    for k in range(1, s.size - 1):
        if s[k] > level and s[k] >= s[k - 1] and s[k] >= s[k + 1]:
            return float(t[k])
    return None


def analyze(workdir, figdir):
    res = dict(figures=[])
    tag = "bp09"
    mb = Grid(workdir, "MB06", "MB06m_SSL2.1.nc")
    ao = Grid(workdir, "AO15", "AO15m_SSL2.1.nc")
    ok = Grid(workdir, "OK03", "OK03s_ssl.nc")
    grids = [mb, ao, ok]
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
        stats[ds] = dict(n=len(sel), used=len(used), dropped=len(sel) - len(used),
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
    # timing at Aonae
    res["aonae"] = aonae_timing(workdir, figdir, tag, ao)
    res["figures"].append(res["aonae"]["figure"])
    # tide gauges
    for title, name in (("OK30", "Iwanai"), ("OK10", "Esashi")):
        G = cio.read_gauges(os.path.join(workdir, f"{title}_gages.nc"))
        obs = np.loadtxt(os.path.join(DATA, f"FieldData_{name}.csv"), delimiter=",", skiprows=1)
        res["figures"].append(P.bp09_tide(figdir, tag, name, G["time"] / 60.0, G["eta"][:, 0], obs[:, 0], obs[:, 1]))
        sel = G["time"] <= 3600
        res[name.lower()] = dict(node=(float(G["x"][0]), float(G["y"][0])),
                                 model_max_60=float(np.nanmax(G["eta"][sel, 0])),
                                 model_min_60=float(np.nanmin(G["eta"][sel, 0])),
                                 obs_max=float(obs[:, 1].max()), obs_min=float(obs[:, 1].min()),
                                 first_crest_model=_first_crest(G["time"] / 60.0, G["eta"][:, 0], 0.5),
                                 first_crest_obs=_first_crest(obs[:, 0], obs[:, 1], 0.5))
    # maps and profiles
    for g, fname, title, vmax in ((ao, f"{tag}_map_aonae.png", "BP9 Aonae (AO15m): flooded land and survey points", 15),
                                  (mb, f"{tag}_map_monai.png", "BP9 Monai valley (MB06m): flooded land and survey points", 32),
                                  (ok, f"{tag}_map_okushiri.png", "BP9 Okushiri (OK03): flooded land and survey points", 30)):
        ptsg = [(q["lon_reg"], q["lat_reg"], q["hi"]) for q in per if g.contains(q["lon_reg"], q["lat_reg"])]
        res["figures"].append(P.bp09_map(figdir, fname, g.lon, g.lat, g.dep, g.maxe, ptsg, title, vmax=vmax))
    used = [q for q in per if q["model"] is not None]
    res["figures"].append(P.bp09_scatter(figdir, tag, [0.5 * (q["lo"] + q["hi"]) for q in used],
                                         [q["model"] for q in used], [q["set"] for q in used]))
    lon_mid = 139.47
    for coast, sel in (("west", lambda q: q["lon_reg"] < lon_mid), ("east", lambda q: q["lon_reg"] >= lon_mid)):
        qs = [q for q in used if sel(q)]
        res["figures"].append(P.bp09_runup_profile(figdir, tag, [q["lat_reg"] for q in qs],
                                                   [0.5 * (q["lo"] + q["hi"]) for q in qs],
                                                   [q["lat_reg"] for q in qs], [q["model"] for q in qs], coast))
    with open(os.path.join(figdir, "bp09_runup_points.csv"), "w", newline="") as f:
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


def _m(v):
    return "—" if v is None else f"{v:.1f}"


def rows(res):
    pc = lambda v: f"{100 * v:+.1f}%"          # noqa: E731
    pa = lambda v: f"{100 * v:.1f}%"           # noqa: E731
    out = []
    s = res["stats"]
    a = s["all"]
    out.append(("BP9", f"field runup, all sets: mean |e_k| ({a['used']} points incl. {a['not_flooded']} not flooded "
                f"(e_k = -100%); {a['dropped']} dropped: {a['far']} > 300 m from the shoreline, "
                f"{a['outside']} outside OK03; {a['no_coords']} rows without coordinates or height not counted)",
                pa(a["mean_abs"]), "<= 20%", "PASS" if a["mean_abs"] <= RUNUP_THRESHOLD else "FAIL",
                pa(CLIFFS["runup"])))
    for ds in ("Tohoku", "UJNR", "Tsuji"):
        d = s[ds]
        out.append(("BP9", f"field runup, {ds}: mean |e_k|, mean e_k, share |e_k| <= 20% ({d['used']}/{d['n']} points)",
                    f"{pa(d['mean_abs'])}, {pc(d['mean_signed'])}, {pa(d['within20'])}", "reported", "—", "—"))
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
                    f"{_m(g['first_crest_model'])} vs {_m(g['first_crest_obs'])} min", "qualitative", "—", "—"))
    return out
