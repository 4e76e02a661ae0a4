#!/usr/bin/python3
"""The figure of docs/case-file.md ([source]): the sea-surface uplift of cases/okada_thrust.toml (scarp deform) and
its maximum wave (scarp run). Usage: plot.py DEFORMATION.nc MAXIMA.nc OUT.png"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import netCDF4

deformation, maxima, out = sys.argv[1:4]
with netCDF4.Dataset(deformation) as d, netCDF4.Dataset(maxima) as m:
    x, y = d["x"][:] / 1e3, d["y"][:] / 1e3
    uplift, depth, emax = d["surface_uplift"][:], m["depth"][:], m["max_elevation"][:]
fig, axes = plt.subplots(1, 2, figsize=(9, 3.4), constrained_layout=True)
for ax, field, title, cmap, lim in ((axes[0], uplift, "initial sea surface (m)", "RdBu_r", 2.2),
                                    (axes[1], emax, "maximum elevation (m)", "viridis", None)):
    im = ax.pcolormesh(x, y, field, cmap=cmap, vmin=-lim if lim else 0, vmax=lim if lim else 3, shading="auto")
    ax.contour(x, y, depth, levels=[0], colors="k", linewidths=0.8)
    ax.set_title(title)
    ax.set_xlabel("x (km)")
    ax.set_aspect("equal")
    fig.colorbar(im, ax=ax, shrink=0.85)
axes[0].set_ylabel("y (km)")
fig.savefig(out, dpi=70)
