#!/usr/bin/python3
"""Unit test of the BP9 box scoring (validation/bp09_boxes.py) on a synthetic coast with a known answer.

The grid ("OK03", 1.5 km boxes): 41 x 41 nodes 100 m apart around (139.5 E, 42.1 N); sea west of the centre
line (depth 10 m), land east of it rising 1 m per 100 m. The water reached 4 m of ground in the north half
(east <= 400 m) and 8 m in the south half (east <= 800 m). Survey points (east, north in m from the centre):

  A: (300, 1000) 5 m and (500, 1500) Tsuji range 3-5 m -> one box (500 m apart), observed min 3, max 5,
     mean (5 + 4) / 2 = 4.5; model: every limit node in the box is at 4 m -> error 0.5 / 4.5, ranges overlap;
  B: (700, -1000) 10 m and (600, -1200) 12 m -> one box, observed 10 / 12 / 11; model 8 -> error 3 / 11, no overlap;
  C: (1900, 1900) 2 m, inland of the flooding -> model 0 (not flooded) -> error 1, no overlap;
  D: (-1900, 0) 3 m in the sea -> a box with no land, left out.

E_box = (1/9 + 3/11 + 1) / 3, overlap share 1/3. Also: complete linkage does not chain (0, 500, 1000 m with
a 750 m limit give two groups, where single linkage would give one), and half boxes split group A.
Usage: test_bp09_boxes.py (exit status 1 on a failure).
"""
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "validation"))
import bp09  # noqa: E402
import bp09_boxes as B  # noqa: E402

LON0, LAT0, STEP = 139.5, 42.1, 100.0
failures = []


def check(name, ok):
    print(f"{'ok  ' if ok else 'FAIL'} {name}")
    if not ok:
        failures.append(name)


def synthetic_grid():
    k = np.arange(-20, 21)
    lon = LON0 + np.degrees(k * STEP / (bp09.EARTH_R * math.cos(math.radians(LAT0))))
    lat = LAT0 + np.degrees(k * STEP / bp09.EARTH_R)
    east = (k * STEP)[None, :] * np.ones((k.size, 1))
    north = (k * STEP)[:, None] * np.ones((1, k.size))
    dep = np.where(east > 0, -east / 100.0, 10.0)
    reach = np.where(north >= 0, 400.0, 800.0)            # east limit of the flooding (m)
    maxe = np.where(east <= reach, np.maximum(-dep, 0.0) + 0.5, np.nan)
    return bp09.Grid("OK03", lon, lat, dep, maxe)


def point(name, e, n, lo, hi=None):
    return dict(set="Tohoku", name=name, lon=LON0 + math.degrees(e / (bp09.EARTH_R * math.cos(math.radians(LAT0)))),
                lat=LAT0 + math.degrees(n / bp09.EARTH_R), lo=lo, hi=lo if hi is None else hi)


def main():
    groups = B.complete_linkage([0.0, 500.0, 1000.0], [0.0, 0.0, 0.0], 750.0)
    check("complete linkage does not chain: [[0, 1], [2]]", groups == [[0, 1], [2]])
    check("complete linkage uses the Chebyshev distance", B.complete_linkage([0.0, 700.0], [0.0, 700.0], 750.0) == [[0, 1]])

    g = synthetic_grid()
    lim = B.inundation_limit(g)
    check("inundation limit: the last flooded node of each row", lim[30].sum() == 1 and g.ground[30][lim[30]][0] == 4.0
          and g.ground[5][lim[5]][0] == 8.0)
    pts = [point("A1", 300, 1000, 5.0), point("A2", 500, 1500, 3.0, 5.0), point("B1", 700, -1000, 10.0),
           point("B2", 600, -1200, 12.0), point("C", 1900, 1900, 2.0), point("D", -1900, 0, 3.0)]
    boxes = B.make_boxes([g], pts, offsets=None)
    check("four boxes", len(boxes) == 4)
    by = {round(b["obs_mean"], 6): b for b in boxes}
    a, b_, c = by.get(4.5), by.get(11.0), by.get(2.0)
    check("boxes A, B, C found", None not in (a, b_, c))
    if None in (a, b_, c):
        return
    check("box A: observed 3 / 5 / 4.5 from 2 points", (a["obs_min"], a["obs_max"], a["n_obs"]) == (3.0, 5.0, 2))
    check("box A: model 4 / 4 / 4 on the limit", (a["model_min"], a["model_max"], a["model_mean"], a["model_how"])
          == (4.0, 4.0, 4.0, "limit"))
    check("box A: centroid at (400, 1250) m", abs(a["lon"] - point("", 400, 1250, 1)["lon"]) < 1e-9
          and abs(a["lat"] - point("", 400, 1250, 1)["lat"]) < 1e-9)
    check("box A: error 1/9, overlap", abs(a["error"] - 1 / 9) < 1e-12 and a["overlap"])
    check("box B: model 8, error 3/11, no overlap", b_["model_mean"] == 8.0 and abs(b_["error"] - 3 / 11) < 1e-12
          and not b_["overlap"])
    check("box C: not flooded, model 0, error 1", c["model_how"] == "not flooded" and c["model_mean"] == 0.0
          and c["error"] == 1.0)
    d = [x for x in boxes if x["model_how"] == "no land"]
    check("box D: no land, no error", len(d) == 1 and d[0]["error"] is None)
    s = B.combine(boxes)
    check(f"E_box = (1/9 + 3/11 + 1) / 3 (got {s['error']})", abs(s["error"] - (1 / 9 + 3 / 11 + 1) / 3) < 1e-12)
    check(f"overlap share 1/3 (got {s['overlap']})", abs(s["overlap"] - 1 / 3) < 1e-12)
    check("counts: 3 boxes, 1 without land, 5 points", (s["n_boxes"], s["n_no_land"], s["n_points"]) == (3, 1, 5))
    wl = {round(x["obs_mean"], 6): x for x in B.make_boxes([g], pts, offsets=None, what="water level")}
    check("water-level variant: box A model 4.5 (ground + 0.5), error 0", wl[4.5]["model_mean"] == 4.5
          and wl[4.5]["error"] == 0.0)
    half = B.make_boxes([g], pts, scale=0.5, offsets=None)
    check("half boxes split A (500 m apart > 375 m), keep B (200 m)", len(half) == 5)


if __name__ == "__main__":
    main()
    print(f"{len(failures)} failed" if failures else "all passed")
    sys.exit(1 if failures else 0)
