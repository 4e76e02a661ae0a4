#!/usr/bin/python3
"""Regression: Cliffs' latitude tangents (host/cliffs_tan.hpp), pinned by the original program's numbers.

The original computes the curvature factor zeta(j) = (0.125/R) tan((pi/180) y(j)) in a loop that gfortran
vectorises through glibc's libmvec: rows in pairs through the two-lane vector tan, the last row of an odd count
through the scalar tan. The two tans differ in the last bit on about a quarter of the latitudes. That was the
cause of BP9's Monai grid (MB06m) parting from the original after 3309 steps. This is the smallest case found
where it shows: a 1-D channel along y of 5 nodes at 88 N (large tan), a surface hump, and a northward flow held
by the boundary input. With the scalar tan, scarp's gauges first differ from the original's at step 22 (node 2).

Expected values: the original Cliffs (../shared/anchors/cliffs, built by its build.sh: gfortran 12 -O3, Debian 12
glibc 2.36) ran this case (`cliffs R/R ./ b i ./p.txt`); the gauge records of steps 22..24 are written
below as hex doubles. (The channel is strongly forced: the scalar tan's difference dies out again after
step 24, so the records of steps 22..24 are pinned.) Usage: test_cliffs_latitude_tangent.py SCARP
"""
import os
import subprocess
import sys
import tempfile

import numpy as np
import netCDF4

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "reference"))
import differential as D  # noqa: E402  (the Cliffs file writers of the differential tests)

NY, LAT0, DLAT, STEPS = 5, 88.0, 0.005, 24
DEPTH, V0 = 100.0, 5.0
# gauge records of steps 22..24 (eta and v at the 5 nodes), where the scalar tan departs from the original
EXPECTED = {
    22: (["-0x1.81e2b7c80d600p-2", "0x1.79b833d81bd00p-2", "0x1.02fbfb2fb1e00p-1", "0x1.633d47497f000p-5",
          "0x1.28340ea93fe00p-3"],
         ["0x1.47c1ef1bfca3cp+2", "0x1.3998e0cac0818p+2", "0x1.358619f6a9c9cp+2", "0x1.4044b89e2b28cp+2",
          "0x1.42b240f5c8334p+2"]),
    23: (["-0x1.afa4da21c1400p-4", "0x1.048b6ffc80800p-1", "0x1.b418753cdfb00p-2", "-0x1.c2d6cf8a86000p-6",
          "0x1.903dcc87f4000p-4"],
         ["0x1.424fef59246e4p+2", "0x1.370302de7661cp+2", "0x1.37c55108378e0p+2", "0x1.40eb831e674d8p+2",
          "0x1.41c1c5385aca4p+2"]),
    24: (["0x1.e068994334c00p-4", "0x1.24fd1c4707e80p-1", "0x1.52dfb1af07a00p-2", "-0x1.04f2d510db800p-4",
          "0x1.08e1e09493c00p-4"],
         ["0x1.3dd9e5f8b13a4p+2", "0x1.35d296159abf4p+2", "0x1.3a55cbdfff0fcp+2", "0x1.418c1a3366d04p+2",
          "0x1.411857c1266ccp+2"]),
}


def write_case(d):
    y = LAT0 + DLAT * np.arange(NY)
    x = np.array([140.0])
    D.write_grid(os.path.join(d, "g.nc"), x, y, np.full((NY, 1), DEPTH), spherical=True)
    hump = 20.0 * np.exp(-(((y - y.mean()) / np.ptp(y)) / 0.1) ** 2)
    D.write_initial(os.path.join(d, "i_v.nc"), "va", x, y, np.array([0.0]), np.full((1, NY, 1), V0, np.float32), True)
    D.write_initial(os.path.join(d, "i_h.nc"), "ha", x, y, np.array([0.0]), hump[None, :, None].astype(np.float32), True)
    for side in ("south", "north"):       # v = 5 m/s held on both ends (eta 0.01 m: above the threshold)
        vals = np.zeros((2, 3, 1))
        vals[:, 1, :], vals[:, 2, :] = V0, 0.01
        D.write_boundary(os.path.join(d, f"b_g_{side}.nc"), np.array([0.0, 1e7]), vals)
    dt = float(np.float32(0.5 * DLAT * 111195 / (np.sqrt(9.8 * DEPTH) + V0)))   # 7.657013416290283 s
    D.write_params(os.path.join(d, "p.txt"), dict(
        coord=0, grid="g.nc", children=[], cuke=0.001, ground=0.1, crough=0.0, itopo=1, dwall=0.0, dt=dt,
        steps=STEPS, quake=0, freeze=1, seaout=10 ** 6, lonsub=1, latsub=1, bndout=1, maxout=10 ** 6,
        gauges=[(1, j) for j in range(1, NY + 1)], gout=1))


def main():
    scarp = os.path.abspath(sys.argv[1])
    with tempfile.TemporaryDirectory() as d:
        write_case(d)
        os.makedirs(os.path.join(d, "R"))
        r = subprocess.run([scarp, "cliffs", "--quiet", "R/R", "./", "b", "i", "./p.txt"], cwd=d,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if r.returncode != 0:
            print(r.stdout)
            return 1
        with netCDF4.Dataset(os.path.join(d, "R", "R_gages.nc")) as f:
            gage, v = np.array(f["gage"][:]), np.array(f["v"][:])
    ok = True
    for step, (want_gage, want_v) in EXPECTED.items():
        got = ([float(a).hex() for a in gage[step]], [float(a).hex() for a in v[step]])
        if got != (want_gage, want_v):
            ok = False
            print(f"step {step}: the gauges differ from the original Cliffs':")
            print("  gage", got[0], "\n  expected", want_gage)
            print("  v   ", got[1], "\n  expected", want_v)
    print("1 passed, 0 failed" if ok else "0 passed, 1 failed")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
