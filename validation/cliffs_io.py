"""Cliffs input/output files for the validation suite (docs/scheme.md §§2, 4, 5, 9, 10).

Writers for the Cartesian master grids, the boundary-input files and the parameter file that
`scarp cliffs` (and the original Cliffs program) read, a runner for `scarp cliffs`, and readers for
its outputs. Everything here is plain data: a prepared case directory (grids, boundary series,
parameter files) can be fed to `scarp cliffs` or converted for `scarp run`.
"""
import os
import subprocess
import time as _time

import numpy as np
import netCDF4

GRAV = 9.80000019073486328      # float32(9.8), docs/scheme.md §1.2
NAN_FILL = -1.0e32               # Cliffs' "dry / never wet" fill (float32 -1e32)


# ---------------------------------------------------------------- writers

def write_cartesian_grid(path, x, y, depth):
    """Master bathymetry file (docs/scheme.md §2.3): dims/vars in Cliffs' ID order.

    dim 1 = xxx (nX), dim 2 = yyy (nY); var 1 = xxx(xxx), var 2 = yyy(yyy), var 3 = bathy(yyy, xxx),
    still-water depth in m, positive down (land negative)."""
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    depth = np.asarray(depth, dtype=np.float64)
    assert depth.shape == (y.size, x.size)
    assert np.all(np.diff(x) > 0) and np.all(np.diff(y) > 0)
    with netCDF4.Dataset(path, "w", format="NETCDF3_CLASSIC") as nc:
        nc.createDimension("xxx", x.size)
        nc.createDimension("yyy", y.size)
        vx = nc.createVariable("xxx", "f8", ("xxx",))
        vy = nc.createVariable("yyy", "f8", ("yyy",))
        vd = nc.createVariable("bathy", "f8", ("yyy", "xxx"))
        vx.units = "meters"
        vy.units = "meters"
        vd.units = "meters"
        vd.long_name = "still-water depth, positive down (land negative)"
        vx[:] = x
        vy[:] = y
        vd[:, :] = depth


def write_boundary_file(path, time, vals):
    """Boundary-input / feed file (docs/scheme.md §5.1): vals(tim, uvq, pnt) with uvq = (u, v, eta)."""
    time = np.asarray(time, dtype=np.float64)
    vals = np.asarray(vals, dtype=np.float64)
    assert vals.ndim == 3 and vals.shape[0] == time.size and vals.shape[1] == 3
    with netCDF4.Dataset(path, "w", format="NETCDF3_CLASSIC") as nc:
        nc.createDimension("pnt", vals.shape[2])
        nc.createDimension("uvq", 3)
        nc.createDimension("tim", None)
        v = nc.createVariable("vals", "f8", ("tim", "uvq", "pnt"))
        t = nc.createVariable("time", "f8", ("tim",))
        t[:] = time
        v[:, :, :] = vals


def write_boundary_set(srcdir, bprefix, stem, time, west, east, south, north):
    """The four files `<srcdir><bprefix>_<stem>_{west,east,south,north}.nc`."""
    for side, vals in (("west", west), ("east", east), ("south", south), ("north", north)):
        write_boundary_file(os.path.join(srcdir, f"{bprefix}_{stem}_{side}.nc"), time, vals)


def simple_wave_u(eta, depth):
    """x-velocity of a right-going simple wave of the shallow-water equations (Q = u - 2c constant):
    u = 2 (sqrt(g (d + eta)) - sqrt(g d)). Zero where the depth is not positive."""
    eta = np.asarray(eta, dtype=np.float64)
    depth = np.asarray(depth, dtype=np.float64)
    d = np.maximum(depth, 0.0)
    u = 2.0 * (np.sqrt(GRAV * np.maximum(d + eta, 0.0)) - np.sqrt(GRAV * d))
    return np.where(depth > 0.0, u, 0.0)


def write_params(path, *, cartesian, grid, children=(), cuke, ground, crough, itopo, dwall, dt, steps,
                 quake, freeze, seaout, lonsub=1, latsub=1, bndout=1, maxout, gauges=(), gout=1):
    """Cliffs parameter file (docs/scheme.md §2.2). File-name lines carry no comment."""
    lines = [f"{1 if cartesian else 0}\t(1 - cartesian, otherwise-spherical)", grid,
             f"{len(children)}\tNumber of grids enclosed in Master"]
    lines += list(children)
    lines += [f"{cuke!r}\tStill sea threshold on the boundary (m)",
              f"{ground!r}\tMinimal flow depth (m)",
              f"{crough!r}\tfriction coefficient (Manning n**2)",
              f"{itopo}\ttopo flag: 0-wall, otherwise - land inundation",
              f"{dwall!r}\tVertical wall, if any, at depth (m)",
              f"{dt!r}\ttime step (sec)",
              f"{steps}\ttotal amount of steps",
              f"{quake}\t1 - to deform bottom",
              f"{freeze}\t0 - to stop when boundary forcing stops",
              f"{seaout}\tsteps between screenshots",
              f"{lonsub}\tsubsample screenshots in x",
              f"{latsub}\tsubsample screenshots in y",
              f"{bndout}\tsave feed into nested grids every n steps",
              f"{maxout}\tsteps between maxwave updates",
              f"{len(gauges)}\tN gages"]
    if gauges:
        lines.append(f"{gout}\tsteps between gage records")
        lines += [f"{i} {j}" for (i, j) in gauges]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


# ---------------------------------------------------------------- running

def run_cliffs(scarp, out_case, srcdir, bprefix, aprefix, params, log=None, threads=None):
    """`scarp cliffs OUT/CASE SRCDIR/ BPREFIX|0 APREFIX|0 PARAMDIR/PARAMS`; returns the wall time (s)."""
    os.makedirs(os.path.dirname(out_case), exist_ok=True)
    srcdir = srcdir if srcdir.endswith("/") else srcdir + "/"
    cmd = [scarp, "cliffs", "--quiet", out_case, srcdir, bprefix or "0", aprefix or "0", params]
    env = dict(os.environ)
    if threads:
        env["OMP_NUM_THREADS"] = str(threads)
    t0 = _time.time()
    res = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    wall = _time.time() - t0
    if log:
        last = ""
        try:
            with open(out_case + "_log.txt") as f:
                ends = [ln.strip() for ln in f if ln.startswith("end at")]
            last = ends[-1] if ends else ""
        except OSError:
            pass
        log(f"  $ {' '.join(cmd)}\n    {last}  [wall {wall:.1f} s]")
    if res.returncode != 0:
        raise RuntimeError(f"scarp cliffs failed ({res.returncode}) for {out_case}:\n{res.stdout}")
    return wall


# ---------------------------------------------------------------- readers

def _masked(a):
    a = np.array(a, dtype=np.float64)
    a[a < -1e30] = np.nan
    return a


def read_grid(path):
    """(x, y, depth) of a master grid, located by ID as Cliffs does."""
    with netCDF4.Dataset(path) as nc:
        vs = list(nc.variables.values())
        return np.array(vs[0][:], np.float64), np.array(vs[1][:], np.float64), np.array(vs[2][:], np.float64)


def read_gauges(path):
    """(x, y, time, eta(time, point)) with dry = NaN, plus u, v if present."""
    with netCDF4.Dataset(path) as nc:
        vs = list(nc.variables.values())
        out = dict(x=np.array(vs[0][:]), y=np.array(vs[1][:]), time=np.array(nc["time"][:]),
                   eta=_masked(nc["gage"][:]))
        for k in ("u", "v"):
            if k in nc.variables:
                out[k] = np.array(nc[k][:])
        return out


def read_maxwave(path):
    """(x, y, MaxE, MaxV) with never-wet = NaN."""
    with netCDF4.Dataset(path) as nc:
        vs = list(nc.variables.values())
        return (np.array(vs[0][:]), np.array(vs[1][:]), _masked(nc["MaxE"][:]), _masked(nc["MaxV"][:]))


class Screens:
    """Lazy access to `<case>_sea_h.nc` frames."""

    def __init__(self, path):
        self.nc = netCDF4.Dataset(path)
        vs = list(self.nc.variables.values())
        self.x = np.array(vs[0][:])
        self.y = np.array(vs[1][:])
        self.time = np.array(self.nc["time"][:])
        self.var = vs[3]

    def frame(self, k):
        return _masked(self.var[k, :, :])

    def series(self, jj, ii):
        """eta(time) at screenshot nodes (jj, ii) (0-based arrays); NaN where dry."""
        return _masked(self.var[:, jj, ii])

    def close(self):
        self.nc.close()


def bilinear_nodes(xg, yg, x, y):
    """The four grid nodes around (x, y) as [(I, J, weight)], 1-based I, J (Cliffs gauge indices)."""
    i = int(np.clip(np.searchsorted(xg, x, side="right") - 1, 0, xg.size - 2))
    j = int(np.clip(np.searchsorted(yg, y, side="right") - 1, 0, yg.size - 2))
    a = (x - xg[i]) / (xg[i + 1] - xg[i])
    b = (y - yg[j]) / (yg[j + 1] - yg[j])
    out = []
    for di, dj, w in ((0, 0, (1 - a) * (1 - b)), (1, 0, a * (1 - b)), (0, 1, (1 - a) * b), (1, 1, a * b)):
        if w > 1e-9:
            out.append((i + di + 1, j + dj + 1, float(w)))
    return out


def combine_wet(series, weights):
    """Weighted sum of node series (each a 1-D array, NaN = dry); dry nodes' weights are dropped and
    the rest renormalised; NaN where every node is dry."""
    num = np.zeros(series[0].size)
    den = np.zeros(series[0].size)
    for s, w in zip(series, weights):
        ok = np.isfinite(s)
        num[ok] += w * s[ok]
        den[ok] += w
    out = np.full(num.size, np.nan)
    good = den > 1e-9
    out[good] = num[good] / den[good]
    return out
