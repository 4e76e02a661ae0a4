#!/usr/bin/python3
"""Writes coast.nc, the synthetic coast of cases/okada_thrust.toml: a Cartesian grid 400 km x 300 km at 2 km
spacing, 4000 m of ocean to x = 150 km, a continental slope and shelf (100 m at x = 320 km) and a coastal plain
rising 2 m per km from the shoreline at x = 350 km. A bay cuts 20 km into the coast at y = 150 km.
Usage: make_coast.py [OUT.nc]  (default: coast.nc beside this script)"""
import os
import sys

import netCDF4
import numpy as np

x = np.arange(0.0, 400e3 + 1, 2e3)
y = np.arange(0.0, 300e3 + 1, 2e3)
X, Y = np.meshgrid(x, y)
shore = 350e3 - 20e3 * np.exp(-(((Y - 150e3) / 25e3) ** 2))  # the bay
depth = np.interp(X - shore, [-350e3, -200e3, -30e3, 0.0, 50e3], [4000.0, 4000.0, 100.0, 0.0, -100.0])
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "coast.nc")
with netCDF4.Dataset(out, "w") as f:
    f.title = "synthetic coast for the Okada example (cases/okada_thrust.toml)"
    f.createDimension("x", len(x))
    f.createDimension("y", len(y))
    vx = f.createVariable("x", "f8", ("x",))
    vx.units = "m"
    vx[:] = x
    vy = f.createVariable("y", "f8", ("y",))
    vy.units = "m"
    vy[:] = y
    d = f.createVariable("depth", "f4", ("y", "x"), zlib=True)
    d.standard_name = "sea_floor_depth_below_geoid"
    d.units = "m"
    d[:] = depth
