#!/usr/bin/python3
"""Writes the inputs of cases/flume_wall.toml: flume.nc, a 1-D flume 19.05 m long at 5 cm spacing, 0.4 m deep to
x = 10 m, then a 1:30 slope to 0.1 m at x = 19 m, closed by a vertical wall (the case's east = "wall"); and
gauge.csv, a synthetic gauge record at x = 0 of a solitary wave of height H = 0.04 m (H/d = 0.1) in d = 0.4 m,
eta(t) = H sech^2(k c (t - t0)) with k = sqrt(3 H / (4 d^3)), c = sqrt(g (d + H)), t0 = 3 s, every 0.05 s for 40 s.
The case's boundary file is made from the record by scarp (docs/case-file.md, A flume forced by a gauge record):
    scarp boundary-from-gauge gauge.csv west.nc --side west --depth 0.4
Usage: make_flume.py [OUTDIR]  (default: this script's directory)"""
import os
import sys

import netCDF4
import numpy as np

out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
x = np.round(np.arange(0, 382) * 0.05, 10)
depth = np.interp(x, [0.0, 10.0, 19.0], [0.4, 0.4, 0.1])
with netCDF4.Dataset(os.path.join(out, "flume.nc"), "w", format="NETCDF3_CLASSIC") as f:
    f.title = "1-D flume ending at a vertical wall (cases/flume_wall.toml)"
    f.createDimension("x", len(x))
    f.createDimension("y", 1)
    vx = f.createVariable("x", "f8", ("x",))
    vx.units = "m"
    vx[:] = x
    vy = f.createVariable("y", "f8", ("y",))
    vy.units = "m"
    vy[:] = [0.0]
    d = f.createVariable("depth", "f8", ("y", "x"))
    d.standard_name = "sea_floor_depth_below_geoid"
    d.units = "m"
    d[:] = depth[np.newaxis, :]

g, d0, H, t0 = 9.8, 0.4, 0.04, 3.0
k, c = np.sqrt(3 * H / (4 * d0**3)), np.sqrt(g * (d0 + H))
t = np.round(np.arange(0, 801) * 0.05, 10)
eta = H / np.cosh(k * c * (t - t0)) ** 2
with open(os.path.join(out, "gauge.csv"), "w") as f:
    f.write("# synthetic gauge record at x = 0 m: a solitary wave H = 0.04 m in 0.4 m of water (make_flume.py)\n")
    f.write("time_s,eta_m\n")
    for ti, ei in zip(t, eta):
        f.write(f"{ti:.2f},{ei:.9f}\n")
