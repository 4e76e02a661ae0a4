#!/usr/bin/python3
"""BP6, solitary waves on a conical island: Cliffs inputs for one case (A, B or C).

Setup (data/bp06_conical_island/README.md; Cliffs: outer grid 30 cm, inner 10 m x 10 m at 5 cm,
n = 0.015, h_min = 5 mm, d = 32 cm):
* Ideal cone: centre (12.96, 13.80) m, z = 0.625 m for r <= 1.1, 0.625 - (r - 1.1)/4 to r = 3.6,
  depth = 0.32 - z (positive down).
* Outer grid, dx = 30 cm: x from two cells west of the incident gauge row (gauges 1-4) to >= 25 m,
  y = -0.15 ... 27.75 m (28.2 m working basin centred on the island); gauges 1-4 fall on nodes.
  All four sides are open (the lab basin is lined with absorbing horsehair, reflection ~12%).
* Forcing: the incident wave is a KdV solitary wave eta = H sech^2(k (x - x_g - C (t - t_g))),
  k = sqrt(3H / 4d^3), C = sqrt(g (d + H)), with H and t_g fitted to the lab record at gauges 1-4
  (mean of the four, offset-corrected peak height and its time), imposed on all four sides of the
  outer grid as the incident field (u from the shallow-water simple-wave relation
  u = 2 (sqrt(g (d + eta)) - sqrt(g d)), v = 0). Cliffs' characteristic open boundary lets the
  scattered waves leave. The paddle record (fdbk2abc.txt) is not used.
* Inner grid, dx = 5 cm, 201 x 201 nodes, x = 7.96 ... 17.96, y = 8.80 ... 18.80 m, nested in the
  outer grid (Cliffs' two-stage workflow: the outer run writes `outer_inner_*.nc`, the inner run
  reads them with BPREFIX = outer).
* Both runs stop when their boundary input ends (freeze flag 0) at t_end.

With --reduced (the CI smoke test) the runs end at t = 40 s instead of 50 s.

Usage: prepare_bp06.py CASE OUTDIR [--reduced]   (writes grids, boundary files, parameters, case.json)
"""
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cliffs_io as cio  # noqa: E402

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "bp06_conical_island")
D0 = 0.32
XC, YC = 12.96, 13.80
GAUGE_ROW_X = {"A": 5.76, "B": 6.82, "C": 7.56}
GAUGE_Y = {1: 16.05, 2: 14.55, 3: 13.05, 4: 11.55}
INNER_GAUGES = {6: (9.36, 13.80), 9: (10.36, 13.80), 16: (12.96, 11.22), 22: (15.56, 13.80)}
TS_FILES = {"A": "ts2a.txt", "B": "ts2b.txt", "C": "ts2cnew1.txt"}
RUN_FILES = {"A": "run2a.txt", "B": "run2b.txt", "C": "run2c.txt"}
TS_COLUMNS = ["g1", "g2", "g3", "g4", "g6", "g9", "g16", "g22"]
OFFSET_WINDOW = (20.0, 24.0)    # before the wave reaches any gauge in all three cases
MANNING_N = 0.015
HMIN = 0.005


def read_ts(case):
    """Lab gauges: (t, {name: eta}) in m, raw, and the pre-arrival offsets."""
    rows = []
    with open(os.path.join(DATA, TS_FILES[case]), encoding="latin-1") as f:
        for line in f:
            p = line.split()
            if len(p) == 9:
                try:
                    rows.append([float(v) for v in p])
                except ValueError:
                    pass
    a = np.array(rows)
    t = a[:, 0]
    pre = (t >= OFFSET_WINDOW[0]) & (t < OFFSET_WINDOW[1])
    series = {n: a[:, k + 1] for k, n in enumerate(TS_COLUMNS)}
    offsets = {n: float(series[n][pre].mean()) for n in TS_COLUMNS}
    return t, series, offsets


def read_runup(case):
    """Measured runup around the island: (angle_deg, runup_m)."""
    ang, run = [], []
    with open(os.path.join(DATA, RUN_FILES[case]), encoding="latin-1") as f:
        for line in f:
            p = line.split()
            if len(p) == 4:
                try:
                    vals = [float(v) for v in p]
                except ValueError:
                    continue
                ang.append(vals[1])
                run.append(vals[2] / 100.0)
    return np.array(ang), np.array(run)


def incident_fit(case):
    """(H, t_g): offset-corrected peak height of the mean of gauges 1-4 and its time."""
    t, s, off = read_ts(case)
    m = np.mean([s[g] - off[g] for g in ("g1", "g2", "g3", "g4")], axis=0)
    k = int(np.argmax(m))
    # parabolic refinement of the peak
    if 0 < k < m.size - 1:
        y0, y1, y2 = m[k - 1], m[k], m[k + 1]
        den = y0 - 2 * y1 + y2
        dk = 0.5 * (y0 - y2) / den if den != 0 else 0.0
        H = y1 - 0.25 * (y0 - y2) * dk
        tg = t[k] + dk * (t[1] - t[0])
    else:
        H, tg = m[k], t[k]
    return float(H), float(tg)


def depth_cone(x, y):
    X, Y = np.meshgrid(x, y)
    r = np.hypot(X - XC, Y - YC)
    z = np.where(r <= 1.1, 0.625, np.where(r <= 3.6, 0.625 - (r - 1.1) / 4.0, 0.0))
    return D0 - z


def solitary(x, t, H, xg, tg):
    k = math.sqrt(3.0 * H / (4.0 * D0 ** 3))
    C = math.sqrt(cio.GRAV * (D0 + H))
    arg = k * (np.asarray(x)[None, :] - xg - C * (np.asarray(t)[:, None] - tg))
    return H / np.cosh(np.clip(arg, -300, 300)) ** 2


def prepare(case, outdir, reduced=False, t_end=None, dx_inner=None):
    """Write the case into outdir; return the case description (also saved as case.json)."""
    os.makedirs(outdir, exist_ok=True)
    H, tg = incident_fit(case)
    xg = GAUGE_ROW_X[case]
    t_end = t_end if t_end is not None else (40.0 if reduced else 50.0)
    dx_out = 0.30
    dx_in = dx_inner if dx_inner is not None else 0.05
    dt_out = 0.05
    dt_in = 0.25 * dx_in            # 0.0125 s at 5 cm: Courant (|u| + c) dt / dx <= 0.6 for |u| + c <= 2.4 m/s
    t_start = 20.0

    # outer grid
    x0 = xg - 2 * dx_out
    nxo = int(math.ceil((25.0 - x0) / dx_out - 1e-9)) + 1
    xo = x0 + dx_out * np.arange(nxo)
    yo = 11.55 + dx_out * np.arange(-39, 55)
    do = depth_cone(xo, yo)
    cio.write_cartesian_grid(os.path.join(outdir, "outer.nc"), xo, yo, do)
    # inner grid
    nin = int(round(10.0 / dx_in)) + 1
    xi = 7.96 + dx_in * np.arange(nin)
    yi = 8.80 + dx_in * np.arange(nin)
    di = depth_cone(xi, yi)
    cio.write_cartesian_grid(os.path.join(outdir, "inner.nc"), xi, yi, di)

    # incident-field forcing on the four sides of the outer grid
    dtb = 0.02
    T = t_start + dtb * np.arange(int(round((t_end - t_start) / dtb)) + 1)

    def side(xs, depth_line):
        eta = solitary(xs, T, H, xg, tg)
        eta = np.where(depth_line[None, :] > 0, eta, 0.0)
        u = cio.simple_wave_u(eta, depth_line[None, :])
        return np.stack([u, np.zeros_like(u), eta], axis=1)

    west = side(np.full(yo.size, xo[0]), do[:, 0])
    east = side(np.full(yo.size, xo[-1]), do[:, -1])
    south = side(xo, do[0, :])
    north = side(xo, do[-1, :])
    cio.write_boundary_set(outdir, "solitary", "outer", T, west, east, south, north)

    cuke = 1.0e-5
    crough = MANNING_N * MANNING_N
    steps_out = int(math.ceil((t_end - t_start) / dt_out)) + 10
    gi_out = {g: (int(round((xg - xo[0]) / dx_out)) + 1, int(round((GAUGE_Y[g] - yo[0]) / dx_out)) + 1)
              for g in GAUGE_Y}
    for g, (i, j) in gi_out.items():
        assert abs(xo[i - 1] - xg) < 1e-9 and abs(yo[j - 1] - GAUGE_Y[g]) < 1e-9
    cio.write_params(os.path.join(outdir, "outer_params.txt"), cartesian=True, grid="outer.nc",
                     children=["inner.nc"], cuke=cuke, ground=HMIN, crough=crough, itopo=1, dwall=0.0,
                     dt=dt_out, steps=steps_out, quake=0, freeze=0, seaout=10, bndout=1,
                     maxout=steps_out, gauges=[gi_out[g] for g in (1, 2, 3, 4)], gout=1)
    # inner gauges: the (up to four) nodes around each gauge, combined bilinearly over wet nodes
    nodes, gdef = [], {}
    for g, (gx, gy) in INNER_GAUGES.items():
        entries = []
        for (I, J, w) in cio.bilinear_nodes(xi, yi, gx, gy):
            if (I, J) not in nodes:
                nodes.append((I, J))
            entries.append([nodes.index((I, J)), w])
        gdef[g] = entries
    steps_in = int(math.ceil((t_end - t_start) / dt_in)) + 10
    gout_in = max(1, int(round(0.04 / dt_in)))
    seaout_in = max(1, int(round(0.5 / dt_in)))
    cio.write_params(os.path.join(outdir, "inner_params.txt"), cartesian=True, grid="inner.nc",
                     cuke=cuke, ground=HMIN, crough=crough, itopo=1, dwall=0.0, dt=dt_in, steps=steps_in,
                     quake=0, freeze=0, seaout=seaout_in, bndout=1, maxout=steps_in, gauges=nodes,
                     gout=gout_in)
    desc = dict(benchmark="bp06", case=case, reduced=reduced, H=H, H_over_d=H / D0, t_g=tg, x_g=xg,
                t_start=t_start, t_end=t_end, dx_outer=dx_out, dx_inner=dx_in, dt_outer=dt_out,
                dt_inner=dt_in, outer_nodes=[int(xo.size), int(yo.size)], inner_nodes=[nin, nin],
                manning_n=MANNING_N, hmin=HMIN, cuke=cuke, outer_gauges={str(g): i for i, g in
                                                                          enumerate((1, 2, 3, 4))},
                inner_gauges={str(g): v for g, v in gdef.items()},
                runs=[dict(name="outer", srcdir=".", bprefix="solitary", aprefix="0", params="outer_params.txt"),
                      dict(name="inner", srcdir="@run", bprefix="outer", aprefix="0",
                           params="inner_params.txt")])
    with open(os.path.join(outdir, "case.json"), "w") as f:
        json.dump(desc, f, indent=1)
    return desc


if __name__ == "__main__":
    if len(sys.argv) < 3:
        print(__doc__)
        sys.exit(2)
    d = prepare(sys.argv[1], sys.argv[2], reduced="--reduced" in sys.argv)
    print(json.dumps({k: d[k] for k in ("case", "H", "H_over_d", "t_g", "outer_nodes", "inner_nodes")}))
