#!/usr/bin/python3
"""BP7, Monai valley (1:400 tank model): Cliffs inputs.

Setup (data/bp07_monai/README.md; Cliffs: 1.4 cm grid, n = 0.012, h_min = 1 mm):
* Grid: `Benchmark_2_Bathymetry.txt` as is (393 x 244 nodes, 0.014 m; z is still-water depth, positive
  down, which is Cliffs' sign). The tank walls at y = 0, y = 3.402 and x = 5.488 reflect fully: one
  extra row of land (depth -1 m, never flooded) is added at y = -0.014 and y = 3.416 and one extra
  column at x = 5.502, so that Cliffs' mirror condition at a dry node makes them walls. The data nodes
  keep their exact values.
* Forcing: west side (x = 0) only. eta(t) from `Benchmark_2_input.txt` (0 ... 22.5 s, 0.05 s), the
  same at every wet node of the side; u from the shallow-water simple-wave relation
  u = 2 (sqrt(g (d + eta)) - sqrt(g d)) with the local depth d (0.13535 m), v = 0. Cliffs' west
  edge takes the incoming invariant u + 2 sqrt(g (d + eta)) from these, so the wave enters as an
  incident wave and reflected waves leave. The other three sides get zeros (they are land anyway).
  Freeze flag 1: after 22.5 s the run continues with still-water forcing (the non-reflecting open
  boundary the benchmark asks for).
* dt = 0.005 s (Courant (|u| + c) dt / dx <= 0.54 for |u| + c <= 1.5 m/s), to t = 30 s.
* Gauges 5, 7, 9 at x = 4.521 m: the nodes around each (bilinear over wet nodes), every 0.05 s.

Usage: prepare_bp07.py OUTDIR [--reduced]
"""
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cliffs_io as cio  # noqa: E402

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "bp07_monai")
GAUGES = {5: (4.521, 1.196), 7: (4.521, 1.696), 9: (4.521, 2.196)}
MANNING_N = 0.012
HMIN = 0.001
R_OBS = 0.0896          # mean of the six runs at (5.1575, 1.88) m
VALLEY = dict(x=(5.10, 5.20), y=(1.80, 2.00))


def read_bathymetry():
    a = np.loadtxt(os.path.join(DATA, "Benchmark_2_Bathymetry.txt"), skiprows=1)
    x = np.unique(a[:, 0])
    y = np.unique(a[:, 1])
    assert x.size * y.size == a.shape[0]
    z = a[:, 2].reshape(x.size, y.size).T        # x outer loop, y fastest -> depth(y, x)
    return x, y, z


def read_input():
    a = np.loadtxt(os.path.join(DATA, "Benchmark_2_input.txt"), skiprows=1)
    return a[:, 0], a[:, 1]


def read_lab_gauges():
    """t (s), {5,7,9: eta (m)} raw, and offsets (mean over t < 10 s, before the wave)."""
    a = np.loadtxt(os.path.join(DATA, "output_ch5-7-9.csv"), delimiter=",", skiprows=1)
    t = a[:, 0]
    g = {5: a[:, 1] / 100.0, 7: a[:, 2] / 100.0, 9: a[:, 3] / 100.0}
    off = {k: float(v[t < 10.0].mean()) for k, v in g.items()}
    return t, g, off


def read_obs_runup():
    pts = []
    with open(os.path.join(DATA, "OBS_RUNUP.txt"), encoding="latin-1") as f:
        for line in f:
            p = line.split()
            if len(p) == 8:
                try:
                    v = [float(s) for s in p]
                except ValueError:
                    continue
                pts.append((v[0], v[1], float(np.mean(v[2:])), min(v[2:]), max(v[2:])))
    return pts


def prepare(outdir, reduced=False, t_end=None, gauges=(5, 7, 9)):
    os.makedirs(outdir, exist_ok=True)
    x, y, z = read_bathymetry()
    dx = 0.014
    xw = np.append(x, x[-1] + dx)
    yw = np.concatenate([[y[0] - dx], y, [y[-1] + dx]])
    dep = np.full((yw.size, xw.size), -1.0)
    dep[1:-1, :-1] = z
    cio.write_cartesian_grid(os.path.join(outdir, "monai.nc"), xw, yw, dep)

    tb, eb = read_input()
    d_w = dep[:, 0]
    eta = np.where(d_w[None, :] > 0, eb[:, None], 0.0)
    u = cio.simple_wave_u(eta, d_w[None, :])
    west = np.stack([u, np.zeros_like(u), eta], axis=1)
    zeros_y = np.zeros((tb.size, 3, yw.size))
    zeros_x = np.zeros((tb.size, 3, xw.size))
    cio.write_boundary_set(outdir, "incident", "monai", tb, west, zeros_y, zeros_x, zeros_x)

    dt = 0.005
    t_end = t_end if t_end is not None else (25.0 if reduced else 30.0)
    steps = int(round(t_end / dt))
    nodes, gdef = [], {}
    for g in gauges:
        gx, gy = GAUGES[g]
        entries = []
        for (I, J, w) in cio.bilinear_nodes(xw, yw, gx, gy):
            if (I, J) not in nodes:
                nodes.append((I, J))
            entries.append([nodes.index((I, J)), w])
        gdef[g] = entries
    cuke = 1.0e-5
    cio.write_params(os.path.join(outdir, "monai_params.txt"), cartesian=True, grid="monai.nc",
                     cuke=cuke, ground=HMIN, crough=MANNING_N * MANNING_N, itopo=1, dwall=0.0, dt=dt,
                     steps=steps, quake=0, freeze=1, seaout=50, bndout=1, maxout=steps, gauges=nodes,
                     gout=10)
    desc = dict(benchmark="bp07", reduced=reduced, t_end=t_end, dt=dt, dx=dx, nodes=[int(xw.size), int(yw.size)],
                manning_n=MANNING_N, hmin=HMIN, cuke=cuke, gauges={str(g): v for g, v in gdef.items()},
                runs=[dict(name="monai", srcdir=".", bprefix="incident", aprefix="0", params="monai_params.txt")])
    with open(os.path.join(outdir, "case.json"), "w") as f:
        json.dump(desc, f, indent=1)
    return desc


if __name__ == "__main__":
    if len(sys.argv) < 2:
        print(__doc__)
        sys.exit(2)
    print(json.dumps(prepare(sys.argv[1], reduced="--reduced" in sys.argv)["nodes"]))
