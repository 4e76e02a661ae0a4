"""BP9 field runup scored with boxes around reference points (the scoring of the Cliffs benchmarking paper).

The survey heights are compared not point by point but as sets: around each reference point a box, and in it
the minimum, maximum and mean of the observed and of the modelled runup. NTHMP's reference points are not in
our data, so they are made by a rule that looks only at the survey (docs/validation/bp09_box_score.md):

1. Each survey point (registered with the SWALS offsets, or not, see `score`) belongs to the finest grid that
   holds it: MB06m or AO15m (box side 120 m) or OK03 (box side 1.5 km); points outside OK03 are left out.
2. Per grid, the points are grouped by complete linkage in the Chebyshev (max of east, north) distance:
   two groups merge while every pair of their points is at most half a box side apart, so every point of a
   group lies inside the box of side L centred on the group's centroid. One reference point per group: the
   centroid (mean east / north of its points). Each box therefore holds at least one measurement.
3. Observed set of a box: the heights of that grid's survey points inside the box (a Tsuji range a-b gives a
   as its low, b as its high and (a + b) / 2 as its value for the mean).
4. Modelled set of a box: the ground height (after the deformation) of every node in the box on the limit of
   inundation, i.e. flooded land (initially dry, maximum water level defined: the runup definition of the
   per-point score) next to land that was never flooded (4 neighbours). A box with land but no such node: the
   highest flooded ground if some land is flooded (the limit lies outside the box), else 0 (the shoreline
   never rose there). A box without land nodes is left out (counted).
5. Box error e_b = |mean_model - mean_obs| / mean_obs; the combined error E_box = mean over boxes of e_b; the
   overlap share = share of boxes with [min_model, max_model] and [min_obs, max_obs] intersecting.
"""
import numpy as np

import bp09

# Box side (m) per grid (Cliffs benchmarking paper: 1.5 km in the 3" Okushiri grid, 120 m in Aonae and Monai)
BOX_SIDE = {"MB06": 120.0, "AO15": 120.0, "OK03": 1500.0}
BOX_SCALES = (0.5, 1.0, 2.0)      # the sensitivity of the report
THRESHOLD = 0.20                  # PMEL-135 field level (METRICS.md 6)
CLIFFS_FIGURE = 0.15              # Cliffs' reported BP9 runup error (the same box scoring)


def complete_linkage(east, north, limit):
    """Groups of point indices: agglomerative clustering with complete linkage in the Chebyshev distance
    max(|d east|, |d north|) (m), merging the closest pair of groups while their linkage is <= limit.
    Ties go to the lowest indices, so the result does not depend on anything but the coordinates' order.
    Every pair of points in a group is then at most `limit` apart in east and in north."""
    n = len(east)
    e, nn = np.asarray(east, np.float64), np.asarray(north, np.float64)
    d = np.maximum(np.abs(e[:, None] - e[None, :]), np.abs(nn[:, None] - nn[None, :]))
    np.fill_diagonal(d, np.inf)
    groups = {k: [k] for k in range(n)}
    while len(groups) > 1:
        k = int(np.argmin(d))
        a, b = divmod(k, n)
        if d[a, b] > limit:
            break
        a, b = min(a, b), max(a, b)
        groups[a] += groups.pop(b)
        # complete linkage: the distance of the merged group is the larger of its parts' distances
        d[a, :] = np.maximum(d[a, :], d[b, :])
        d[:, a] = d[a, :]
        d[a, a] = np.inf
        d[b, :] = np.inf
        d[:, b] = np.inf
    return [sorted(g) for _, g in sorted(groups.items())]


def inundation_limit(g):
    """Mask (j, i) of the flooded land nodes of grid g that have a never-flooded land node among their 4
    neighbours."""
    dry_land = (g.dep < 0) & ~g.flooded
    nb = np.zeros_like(dry_land)
    nb[1:, :] |= dry_land[:-1, :]
    nb[:-1, :] |= dry_land[1:, :]
    nb[:, 1:] |= dry_land[:, :-1]
    nb[:, :-1] |= dry_land[:, 1:]
    return g.flooded & nb


def _model_set(g, limit, inside, what="ground"):
    """Modelled runup values (m) on the nodes `inside` (mask (j, i) of the box) and how they were found
    ("limit", "flooded, limit outside", "not flooded", or "no land" with no values). what = "ground" (the
    runup definition of the per-point score) or "water level" (the maximum water level on the same nodes)."""
    val = g.ground if what == "ground" else g.maxe
    if (inside & limit).any():
        return val[inside & limit], "limit"
    if (inside & g.flooded).any():
        k = np.argmax(np.where(inside & g.flooded, g.ground, -np.inf))
        return np.array([val.flat[k]]), "flooded, limit outside"
    if (inside & (g.dep < 0)).any():
        return np.array([0.0]), "not flooded"
    return np.array([]), "no land"


def _at_points(grids, obs, offsets):
    """The per-point score's R_model (bp09.model_runup) at the survey points `obs`; points it drops (farther
    than 300 m from the shoreline) give no value."""
    vals = [bp09.model_runup(grids, *_registered(p, offsets))[0] for p in obs]
    vals = np.array([v for v in vals if v is not None])
    return vals, "at the points" if vals.size else "no land"


def _registered(p, offsets):
    ox, oy = offsets.get(p["set"], (0.0, 0.0)) if offsets else (0.0, 0.0)
    return p["lon"] + ox, p["lat"] + oy


def make_boxes(grids, pts, scale=1.0, offsets=bp09.OFFSETS, max_shore=None, what="ground"):
    """The boxes of rule 1-4 (module docstring) for survey points `pts` (bp09.read_field) on `grids` (finest
    first: MB06, AO15, OK03), box sides BOX_SIDE * scale, the survey coordinates shifted by `offsets` (None:
    as surveyed). max_shore (m): also leave out points farther than that from their grid's still-water
    shoreline (the per-point score's rule; None: keep them). what: the modelled set, "ground" (rule 4),
    "water level" (rule 4 with the maximum water level instead of the ground height) or "points" (the
    per-point score's R_model at the box's survey points). Returns a list of dicts."""
    boxes = []
    for g in grids:
        side = BOX_SIDE[g.title] * scale
        mine = []
        for p in pts:
            lon, lat = _registered(p, offsets)
            if next((h for h in grids if h.contains(lon, lat)), None) is not g:
                continue
            if max_shore is not None and g.shore_dist(lon, lat) > max_shore:
                continue
            mine.append((p, lon, lat))
        if not mine:
            continue
        # one local projection per grid, at its centre: points, centroids and nodes in the same metres
        lon_ref, lat_ref = float(np.mean(g.lon)), float(np.mean(g.lat))
        east, north = bp09.east_north([q[1] for q in mine], [q[2] for q in mine], lon_ref, lat_ref)
        node_e, node_n = bp09.east_north(g.lon, g.lat, lon_ref, lat_ref)
        limit = inundation_limit(g)
        half = side / 2
        for members in complete_linkage(east, north, half):
            ce, cn = float(east[members].mean()), float(north[members].mean())
            inbox = np.nonzero((np.abs(east - ce) <= half) & (np.abs(north - cn) <= half))[0]
            obs = [mine[k][0] for k in inbox]
            inside = (np.abs(node_e - ce) <= half)[None, :] & (np.abs(node_n - cn) <= half)[:, None]
            model, how = _at_points(grids, obs, offsets) if what == "points" else _model_set(g, limit, inside, what)
            lon0 = lon_ref + float(np.degrees(ce / (bp09.EARTH_R * np.cos(np.radians(lat_ref)))))
            lat0 = lat_ref + float(np.degrees(cn / bp09.EARTH_R))
            boxes.append(dict(grid=g.title, side_m=side, lon=lon0, lat=lat0,
                              half_lon=float(np.degrees(half / (bp09.EARTH_R * np.cos(np.radians(lat_ref))))),
                              half_lat=float(np.degrees(half / bp09.EARTH_R)), n_members=len(members),
                              n_obs=len(obs), sets=sorted({p["set"] for p in obs}),
                              obs_min=min(p["lo"] for p in obs), obs_max=max(p["hi"] for p in obs),
                              obs_mean=float(np.mean([0.5 * (p["lo"] + p["hi"]) for p in obs])),
                              model_n=int(model.size), model_how=how,
                              model_min=float(model.min()) if model.size else None,
                              model_max=float(model.max()) if model.size else None,
                              model_mean=float(model.mean()) if model.size else None))
    for b in boxes:
        b["error"] = None if b["model_mean"] is None else abs(b["model_mean"] - b["obs_mean"]) / b["obs_mean"]
        b["overlap"] = None if b["model_mean"] is None else \
            bool(b["model_min"] <= b["obs_max"] and b["obs_min"] <= b["model_max"])
    return boxes


def combine(boxes):
    """E_box (mean of the box errors), the overlap share, and counts, over the boxes with a model set."""
    used = [b for b in boxes if b["error"] is not None]
    out = dict(n_boxes=len(used), n_no_land=len(boxes) - len(used), n_points=sum(b["n_members"] for b in used),
               error=float(np.mean([b["error"] for b in used])) if used else float("nan"),
               overlap=float(np.mean([b["overlap"] for b in used])) if used else float("nan"),
               n_not_flooded=sum(b["model_how"] == "not flooded" for b in used),
               n_limit_outside=sum(b["model_how"] == "flooded, limit outside" for b in used))
    for title in BOX_SIDE:
        sel = [b["error"] for b in used if b["grid"] == title]
        out[f"error_{title}"] = float(np.mean(sel)) if sel else float("nan")
        out[f"n_{title}"] = len(sel)
    return out


def score(grids, pts):
    """The box score of the report and its variants: {"boxes": the 1x boxes with the SWALS offsets,
    "main": their combine(), "scales": {scale: combine()}, and combine() of the 1x boxes with one choice
    changed: "no_offsets" (survey coordinates as surveyed), "shore300" (only the points the per-point score
    keeps, within 300 m of the shoreline), "water_level" and "points" (the modelled set, see make_boxes)}."""
    boxes = make_boxes(grids, pts)
    return dict(boxes=boxes, main=combine(boxes),
                scales={s: combine(boxes if s == 1.0 else make_boxes(grids, pts, scale=s)) for s in BOX_SCALES},
                no_offsets=combine(make_boxes(grids, pts, offsets=None)),
                shore300=combine(make_boxes(grids, pts, max_shore=bp09.MAX_SHORE_DISTANCE)),
                water_level=combine(make_boxes(grids, pts, what="water level")),
                points=combine(make_boxes(grids, pts, what="points")))
