#!/usr/bin/env python3
"""Writes the side-by-side benchmark case (c) of perf/RESULTS.md: an N x N Cartesian basin (10 m spacing) with
a beach along the west side, an island, Manning friction (n^2 = 0.000625) and a 1 m surface hump, as a Cliffs
stage that both programs run with the same arguments:

    perf/basin_case.py DIR [--n 2048] [--steps 60]
    cd DIR && /path/to/cliffs ./B ./ 0 ic params.txt          # the original
    cd DIR && scarp cliffs --quiet ./B ./ 0 ic params.txt      # scarp

No frames are written during the run (the frame and maxima cadences exceed the step count)."""
import argparse
import os

import numpy as np
import netCDF4

G = 9.80000019073486328


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--n", type=int, default=2048)
    ap.add_argument("--steps", type=int, default=60)
    a = ap.parse_args()
    n, dx = a.n, 10.0
    os.makedirs(a.dir, exist_ok=True)
    x = np.arange(n) * dx
    y = np.arange(n) * dx
    X, Y = np.meshgrid(x / x[-1], y / y[-1])
    dep = np.minimum(50.0, 200.0 * (X - 0.1))                    # beach: land (negative) west of x = 0.1
    dep -= 60.0 * np.exp(-((X - 0.6) ** 2 + (Y - 0.5) ** 2) / 0.08 ** 2)  # island rising 10 m above datum
    with netCDF4.Dataset(os.path.join(a.dir, "grid.nc"), "w", format="NETCDF3_CLASSIC") as nc:
        nc.createDimension("xxx", n)
        nc.createDimension("yyy", n)
        nc.createVariable("xxx", "f8", ("xxx",))[:] = x
        nc.createVariable("yyy", "f8", ("yyy",))[:] = y
        nc.createVariable("bathy", "f8", ("yyy", "xxx"))[:] = dep
    hump = 1.0 * np.exp(-((X - 0.35) ** 2 + (Y - 0.5) ** 2) / 0.05 ** 2)
    with netCDF4.Dataset(os.path.join(a.dir, "ic_h.nc"), "w", format="NETCDF3_CLASSIC") as nc:
        nc.createDimension("xxx", n)
        nc.createDimension("yyy", n)
        nc.createDimension("time", 1)
        nc.createVariable("xxx", "f8", ("xxx",))[:] = x
        nc.createVariable("yyy", "f8", ("yyy",))[:] = y
        nc.createVariable("time", "f8", ("time",))[:] = [0.0]
        nc.createVariable("ha", "f4", ("time", "yyy", "xxx"))[:] = hump[None]
    dt = 0.5 * dx / (np.sqrt(G * 51.0) + 1.0)
    big = a.steps + 1
    lines = ["1", "grid.nc", "0", "0.001", "0.05", "0.000625", "1", "5.0", repr(round(dt, 3)), str(a.steps),
             "1", "0", str(big), "1", "1", str(big), str(big), "0"]
    with open(os.path.join(a.dir, "params.txt"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
