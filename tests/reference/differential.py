#!/usr/bin/python3
"""Differential tests of scarp against the original Cliffs program, on randomly generated cases.

Every case is a Cliffs run made from scratch: a master grid with random bathymetry (beaches, islands, cliffs,
channels, noise), Cartesian or geographic, 1-D or 2-D, uniform or variable spacing; walls or inundation;
friction on or off; initial conditions (surface or bottom deformation, velocities; 1 to 3 time records, on
their own lattice) and/or boundary input on every open side; screenshots, gauges anywhere (corners too), the
maxwave file; and, on 2-D grids, often a nested child that runs from the feed files its parent wrote, with a
time step that may not divide the parent's. Each case runs twice, with the original program and with
`scarp cliffs`, each in its own directory, and every NetCDF file either run writes (screenshots, maxwave,
gauges, feed files) must be identical: same variables, shapes, types and bits. A case the original rejects
must be rejected by scarp too. Two kinds of input scarp refuses by design where the original runs on are not
compared (and are counted): a Courant number above 1 at the start, and a boundary feed holding NaN (from a
parent that became unstable).

With --tools the same generator also drives the companion tools: the original depth_ssl against
`scarp smooth-depth`, and the original cmpboundary (ComputeBoundaryInput) against `scarp boundary-from-sea`,
on the parent's screenshots.

    differential.py --cliffs DIR --scarp PATH [--cases N] [--seed S] [--tools] [--backend B] [--work DIR] [--keep]

DIR holds the original programs `cliffs`, `depth_ssl` and `cmpboundary` (built by
../shared/anchors/cliffs/build.sh, which scripts/setup runs). A case is reproducible from (seed, index):
`--seed S --only K` reruns case K alone and keeps its directory. Exit status 0 if every case agrees.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time

from collections import Counter

import numpy as np
import netCDF4

G = 9.80000019073486328  # float32(9.8), Cliffs' g
STATS = Counter()        # what the run compared (printed at the end: evidence that the cases are not empty)


# ------------------------------------------------------------------------------------------------ files

def write_grid(path, x, y, dep, spherical, dtype="f8", zeta=None):
    """Master grid: dims x, y; variables x, y, depth(y, x) in Cliffs' ID order; an optional 4th variable
    (a 1-D channel's zeta override)."""
    xn, yn = ("lon", "lat") if spherical else ("xxx", "yyy")
    with netCDF4.Dataset(path, "w", format="NETCDF3_CLASSIC") as nc:
        nc.createDimension(xn, x.size)
        nc.createDimension(yn, y.size)
        nc.createVariable(xn, "f8", (xn,))[:] = x
        nc.createVariable(yn, "f8", (yn,))[:] = y
        nc.createVariable("bathy", dtype, (yn, xn))[:] = dep
        if zeta is not None:
            nc.createVariable("zeta", "f8", (yn,))[:] = zeta


def write_initial(path, var, xs, ys, times, field, spherical):
    """Initial-condition file: dims time, x, y; the data is the last variable, (time, y, x), float32."""
    xn, yn = ("lon", "lat") if spherical else ("xxx", "yyy")
    with netCDF4.Dataset(path, "w", format="NETCDF3_CLASSIC") as nc:
        nc.createDimension(xn, xs.size)
        nc.createDimension(yn, ys.size)
        nc.createDimension("time", times.size)
        nc.createVariable(xn, "f8", (xn,))[:] = xs
        nc.createVariable(yn, "f8", (yn,))[:] = ys
        nc.createVariable("time", "f8", ("time",))[:] = times
        nc.createVariable(var, "f4", ("time", yn, xn))[:] = field


def write_boundary(path, times, vals):
    """Boundary-input file: vals(tim, uvq, pnt) with uvq = (u, v, eta), and time(tim)."""
    with netCDF4.Dataset(path, "w", format="NETCDF3_CLASSIC") as nc:
        nc.createDimension("pnt", vals.shape[2])
        nc.createDimension("uvq", 3)
        nc.createDimension("tim", None)
        v = nc.createVariable("vals", "f8", ("tim", "uvq", "pnt"))
        nc.createVariable("time", "f8", ("tim",))[:] = times
        v[:] = vals


def write_params(path, p):
    lines = [str(p["coord"]), p["grid"], str(len(p["children"]))] + list(p["children"])
    lines += [repr(p["cuke"]), repr(p["ground"]), repr(p["crough"]), str(p["itopo"]), repr(p["dwall"]),
              repr(p["dt"]), str(p["steps"]), str(p["quake"]), str(p["freeze"]), str(p["seaout"]),
              str(p["lonsub"]), str(p["latsub"]), str(p["bndout"]), str(p["maxout"]), str(len(p["gauges"]))]
    if p["gauges"]:
        lines.append(str(p["gout"]))
        lines += [f"{i} {j}" for i, j in p["gauges"]]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


# ------------------------------------------------------------------------------------------------ generator

def axis(rng, n, start, step, variable):
    """n strictly increasing coordinates from start, spacing step (jittered by up to +-40% if variable)."""
    if n == 1:
        return np.array([start])
    d = np.full(n - 1, step)
    if variable:
        d *= rng.uniform(0.6, 1.4, n - 1)
    return start + np.concatenate([[0.0], np.cumsum(d)])


class Bathymetry:
    """A random still-water depth function (m, positive down) of normalised coordinates (0..1 over the root
    grid), so that a nested grid samples the same seabed as its parent."""

    def __init__(self, rng, scale):
        self.base = rng.uniform(2.0, 1.0 * scale)
        self.features = []
        for _ in range(rng.integers(1, 5)):
            kind = rng.choice(["beach", "island", "cliff", "channel", "bump"])
            angle = rng.uniform(0, 2 * np.pi)
            self.features.append(dict(kind=kind, c=rng.uniform(0.1, 0.9, 2), dir=(np.cos(angle), np.sin(angle)),
                                      h=rng.uniform(0.5, 1.5) * self.base, w=rng.uniform(0.03, 0.3)))
        self.noise = rng.uniform(0, 0.15) if rng.random() < 0.4 else 0.0
        self.land_height = rng.uniform(0.05, 4.0)   # m: land rises smoothly to about this, so waves can flood it
        self.seed = int(rng.integers(1 << 30))

    def __call__(self, X, Y):
        d = np.full(X.shape, self.base)
        for f in self.features:
            s = (X - f["c"][0]) * f["dir"][0] + (Y - f["c"][1]) * f["dir"][1]   # distance along the direction
            r2 = (X - f["c"][0]) ** 2 + (Y - f["c"][1]) ** 2
            if f["kind"] == "beach":     # a plane slope that crosses the shoreline
                d = np.minimum(d, self.base * s / f["w"])
            elif f["kind"] == "island":  # a mound that breaks the surface
                d = d - (self.base + f["h"] * 0.5) * np.exp(-r2 / f["w"] ** 2)
            elif f["kind"] == "cliff":   # a vertical step to dry land
                d = np.where(s > 0, -np.abs(f["h"]) * 0.2, d)
            elif f["kind"] == "channel":  # a trench
                d = d + f["h"] * np.exp(-(s / (0.3 * f["w"])) ** 2)
            else:                        # a submerged bump
                d = d - 0.6 * self.base * np.exp(-r2 / f["w"] ** 2)
        if self.noise:
            n = np.random.default_rng(self.seed).uniform(-1, 1, X.shape)
            d = d + self.noise * self.base * n
        return np.where(d < 0, -self.land_height * (1.0 - np.exp(np.minimum(d, 0) / self.land_height)), d)


def choose_shape(rng):
    """(nX, nY): mostly 2-D, some 1-D along x or y, a few 2-node lines (a direction never swept)."""
    r = rng.random()
    if r < 0.62:
        return int(rng.integers(3, 48)), int(rng.integers(3, 48))
    if r < 0.80:
        return int(rng.integers(3, 199)), 1
    if r < 0.92:
        return 1, int(rng.integers(3, 199))
    return (2, int(rng.integers(3, 30))) if rng.random() < 0.5 else (int(rng.integers(3, 30)), 2)


class Lattice:
    """Coordinates of a grid and its spacing in metres (for the time step)."""

    def __init__(self, x, y, spherical):
        self.x, self.y, self.spherical = x, y, spherical
        m_per = 111195.0 if spherical else 1.0
        dx = np.diff(x) * m_per * (np.cos(np.radians(y.max())) if spherical else 1.0) if x.size > 1 else [np.inf]
        dy = np.diff(y) * m_per if y.size > 1 else [np.inf]
        self.min_spacing = min(np.min(dx), np.min(dy))


def root_lattice(rng, nx, ny, spherical):
    variable = rng.random() < 0.5
    if spherical:
        step = rng.uniform(0.0005, 0.01)
        lat0 = rng.uniform(-70, 70)
        return Lattice(axis(rng, nx, rng.uniform(-180, 180), step, variable),
                       axis(rng, ny, lat0, step * rng.uniform(0.5, 1.5), variable), True)
    step = rng.uniform(5.0, 500.0)
    return Lattice(axis(rng, nx, rng.uniform(-1e4, 1e4), step, variable),
                   axis(rng, ny, rng.uniform(-1e4, 1e4), step * rng.uniform(0.5, 1.5), variable), False)


def normalised(lat, root):
    """The lattice's nodes in the root grid's unit square (0..1; a 1-node axis sits at 0.5)."""
    def unit(v, r):
        return (v - r[0]) / (r[-1] - r[0]) if r.size > 1 else np.full(v.shape, 0.5)
    X, Y = np.meshgrid(unit(lat.x, root.x), unit(lat.y, root.y))
    return X, Y


def initial_conditions(rng, case, root, dep, bathy, bathy_scale, times):
    """Random IC files: a surface (or bottom) hump and velocities on their own lattice, the hump often on the
    shoreline (a dam break onto land: flooding from the first step). Returns (max |u|, hump on land)."""
    nfiles = [k for k, chance in zip("huv", (0.85, 0.5, 0.5)) if rng.random() < chance] or ["h"]
    spherical = root.spherical
    # the source lattice: covers part of the grid or more; 2-D, or 1-D along the grid's long axis
    def src_axis(c, n):
        if c.size == 1:
            return np.array([c[0]]) if rng.random() < 0.5 else axis(rng, n, c[0] - 1.0, 2.0 / (n - 1), False)
        lo, hi = c[0], c[-1]
        span = hi - lo
        a = lo + span * rng.uniform(-0.2, 0.3)
        b = hi - span * rng.uniform(-0.2, 0.3)
        if b <= a:
            a, b = lo, hi
        return np.linspace(a, b, n)
    xs = src_axis(root.x, int(rng.integers(3, 30)))
    ys = src_axis(root.y, int(rng.integers(3, 30)))
    if root.y.size == 1 and rng.random() < 0.5:
        ys = np.array([root.y[0]])
    if root.x.size == 1 and rng.random() < 0.5:
        xs = np.array([root.x[0]])
    span_x, span_y = max(np.ptp(root.x), 1e-12), max(np.ptp(root.y), 1e-12)
    on_land = False
    land = np.argwhere(dep <= 0)
    if land.size and rng.random() < 0.7:     # centred on a land node
        j, i = land[int(rng.integers(len(land)))]
        cx, cy = root.x[i], root.y[j]
        amp = rng.uniform(0.5, 2.5) * bathy.land_height
        on_land = True
    else:
        cx = root.x[0] + span_x * rng.uniform(0.2, 0.8)
        cy = root.y[0] + span_y * rng.uniform(0.2, 0.8)
        amp = rng.uniform(0.01, 0.3) * min(bathy_scale, 20.0)
    X, Y = np.meshgrid((xs - cx) / span_x, (ys - cy) / span_y)
    w = rng.uniform(0.05, 0.4)
    hump = np.exp(-(X ** 2 + Y ** 2) / w ** 2)
    umax = 0.0
    for k in nfiles:
        recs = []
        for r in range(times.size):
            f = hump * (1.0 + 0.3 * r)
            if k == "h":
                f = amp * f * (1 if rng.random() < 0.8 else -1)
            else:
                f = rng.uniform(-1.5, 1.5) * f
                umax = max(umax, float(np.max(np.abs(f))))
            if rng.random() < 0.1:   # missing values (below -1e10) read as 0
                f = np.where(hump < 0.05, -1e20, f)
            recs.append(f)
        write_initial(os.path.join(case.inputs, f"ic_{k}.nc"), f"{k}a", xs, ys, times, np.array(recs), spherical)
    return umax, on_land and "h" in nfiles


def boundary_input(rng, case, root, p, bathy):
    """Boundary files on the open sides: a wave entering from a random side (u and eta of a simple wave)."""
    nx, ny = root.x.size, root.y.size
    xrun, yrun = nx > 2, ny > 2
    nT = int(rng.integers(2, 30))
    t0 = float(rng.choice([0.0, rng.uniform(-50, 200)]))
    spacing = p["dt"] * (rng.integers(1, 6) if rng.random() < 0.5 else rng.uniform(0.7, 5.3))
    times = t0 + spacing * np.arange(nT)
    amp = rng.uniform(4 * p["cuke"], 0.5)                   # above the still-sea threshold
    period = spacing * rng.uniform(2, 12)
    start = int(rng.integers(0, max(1, nT - 2)))            # records before this one are below the threshold
    env = np.where(np.arange(nT) >= start, 1.0, 0.0)
    if rng.random() < 0.05:
        env[:] = 0.0                                        # never above the threshold: the case is rejected
    sides = {}
    for side, npt, coord in (("west", ny, root.y), ("east", ny, root.y), ("south", nx, root.x), ("north", nx, root.x)):
        if (side in ("west", "east") and not xrun) or (side in ("south", "north") and not yrun):
            continue
        phase = rng.uniform(0, 2 * np.pi) + np.linspace(0, rng.uniform(0, 3), npt)
        eta = amp * rng.uniform(0.5, 1) * env[:, None] * np.sin(2 * np.pi * times[:, None] / period + phase[None, :])
        if rng.random() < 0.2:
            eta[:] = 0.0                                    # a silent side
        d = np.maximum(rng.uniform(1, 50), 0.1)
        u = 2.0 * (np.sqrt(G * np.maximum(d + eta, 0)) - np.sqrt(G * d)) * (1 if side in ("west", "south") else -1)
        v = rng.uniform(-0.2, 0.2) * eta
        vals = np.zeros((nT, 3, npt))
        along = (u, v) if side in ("west", "east") else (v, u)
        vals[:, 0, :], vals[:, 1, :], vals[:, 2, :] = along[0], along[1], eta
        write_boundary(os.path.join(case.inputs, f"bnd_{case.stem}_{side}.nc"), times, vals)
        sides[side] = vals
    return times, amp


class Case:
    def __init__(self, work, index):
        self.dir = os.path.join(work, f"case{index:05d}")
        self.inputs = os.path.join(self.dir, "inputs")
        shutil.rmtree(self.dir, ignore_errors=True)   # a kept case of an earlier run
        os.makedirs(self.inputs)
        self.stem = "grid"
        self.runs = []        # (title, bprefix, aprefix, params file) in order
        self.notes = []       # what the case exercises


def random_physics(rng):
    return dict(cuke=float(rng.choice([0.0005, 0.001, 0.005, 0.02])), ground=float(rng.choice([0.01, 0.05, 0.1, 0.3])),
                crough=0.0 if rng.random() < 0.35 else float(rng.uniform(1e-4, 4e-3)),
                itopo=0 if rng.random() < 0.25 else 1, dwall=float(rng.uniform(-2, 5)))


def time_step(rng, lat, depth_max, speed):
    cmax = np.sqrt(G * max(depth_max, 0.1)) + speed + 0.5
    return float(rng.uniform(0.15, 0.85) * lat.min_spacing / cmax)


def generate(rng, work, index):
    case = Case(work, index)
    spherical = rng.random() < 0.4
    nx, ny = choose_shape(rng)
    if nx * ny > 250 and (nx > 1 and ny > 1):
        nx, ny = min(nx, 48), min(ny, 48)
    root = root_lattice(rng, nx, ny, spherical)
    scale = float(rng.choice([3.0, 20.0, 100.0, 400.0]))
    bathy = Bathymetry(rng, scale)
    dep = bathy(*normalised(root, root))
    zeta = None
    if nx == 1 and ny > 2 and rng.random() < 0.3:
        zeta = rng.uniform(-1e-4, 1e-4, ny)   # a channel of varying width (the 4th variable)
        case.notes.append("zeta override")
    write_grid(os.path.join(case.inputs, "grid.nc"), root.x, root.y, dep, spherical,
               dtype="f4" if rng.random() < 0.3 else "f8", zeta=zeta)

    ph = random_physics(rng)
    with_ic = rng.random() < 0.75
    with_bnd = (not with_ic) or rng.random() < 0.4
    ic_times = np.array([0.0])
    if with_bnd and rng.random() < 0.4:
        ic_times = np.sort(rng.uniform(-20, 300, int(rng.integers(2, 4))))
    umax, on_land = initial_conditions(rng, case, root, dep, bathy, scale, ic_times) if with_ic else (0.0, False)
    dt = time_step(rng, root, float(np.max(dep)) + 0.5 * scale, umax + 2.0)
    steps = int(rng.integers(5, 250))
    p = dict(coord=0 if spherical else 1, grid="grid.nc", children=[], dt=dt, steps=steps,
             quake=int(rng.random() < (0.15 if on_land else 0.5)),  # a surface hump on land floods it
             freeze=int(rng.random() < 0.6), seaout=int(rng.integers(1, 40)),
             lonsub=int(rng.integers(1, 4)), latsub=int(rng.integers(1, 4)), bndout=1,
             maxout=int(rng.integers(1, 200)), gauges=[], gout=int(rng.integers(1, 10)), **ph)
    if with_bnd:
        boundary_input(rng, case, root, p, bathy)
    ng = int(rng.integers(0, 6))
    corners = [(1, 1), (nx, 1), (1, ny), (nx, ny)]
    p["gauges"] = [corners[int(rng.integers(4))] if rng.random() < 0.3 else
                   (int(rng.integers(1, nx + 1)), int(rng.integers(1, ny + 1))) for _ in range(ng)]
    if nx >= 8 and ny >= 8 and rng.random() < 0.55:
        nest_child(rng, case, root, bathy, p)
    write_params(os.path.join(case.inputs, "params_P.txt"), p)
    case.runs.insert(0, ("P", "bnd" if with_bnd else "0", "ic" if with_ic else "0", "params_P.txt"))
    case.notes += ["spherical" if spherical else "cartesian", f"{nx}x{ny}", "ic" if with_ic else "",
                   "boundary" if with_bnd else "", "walls" if ph["itopo"] == 0 else "inundation",
                   "friction" if ph["crough"] else "no friction"]
    return case


def nest_child(rng, case, root, bathy, p):
    """A child grid inside the parent, finer and not aligned with its nodes, run from the parent's feeds."""
    nx, ny = root.x.size, root.y.size
    i0 = int(rng.integers(0, nx - 4)); i1 = int(rng.integers(i0 + 3, nx))
    j0 = int(rng.integers(0, ny - 4)); j1 = int(rng.integers(j0 + 3, ny))
    refine = float(rng.choice([1.0, 2.0, 3.0, 2.5]))
    def sub(c, a, b):
        lo, hi = c[a], c[b]
        n = int(min(60, max(3, round((b - a) * refine)) + 1))
        inset = (hi - lo) * rng.uniform(0, 0.1)
        return np.linspace(lo + inset, hi - inset * rng.uniform(0, 1), n)
    child = Lattice(sub(root.x, i0, i1), sub(root.y, j0, j1), root.spherical)
    dep = bathy(*normalised(child, root))
    write_grid(os.path.join(case.inputs, "child.nc"), child.x, child.y, dep, root.spherical)
    p["children"] = ["child.nc"]
    p["bndout"] = int(rng.choice([1, 1, 1, 2, 3]))
    ratio = float(rng.choice([1.0, 2.0, 3.0, 1.5, 2.7]))   # the child's steps need not divide the parent's
    cp = dict(p, **random_physics(rng))
    cp.update(grid="child.nc", children=[], dt=min(p["dt"] / ratio, time_step(rng, child, float(np.max(dep)) + 20, 3.0)),
              gauges=[], seaout=int(rng.integers(1, 40)), maxout=int(rng.integers(1, 200)))
    cp["steps"] = int(p["steps"] * p["dt"] / cp["dt"]) + int(rng.integers(-3, 10))
    cnx, cny = child.x.size, child.y.size
    cp["gauges"] = [(int(rng.integers(1, cnx + 1)), int(rng.integers(1, cny + 1))) for _ in range(int(rng.integers(0, 4)))]
    write_params(os.path.join(case.inputs, "params_C.txt"), cp)
    case.runs.append(("C", "P", case.runs[0][2] if case.runs else "ic", "params_C.txt"))
    case.notes.append(f"child {cnx}x{cny} dt ratio {p['dt'] / cp['dt']:.3g} feed every {p['bndout']}")


# ------------------------------------------------------------------------------------------------ running

def run_program(cmd, cwd, stdin_text=None, timeout=120):
    try:
        r = subprocess.run(cmd, cwd=cwd, input=stdin_text, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True, timeout=timeout)
        return r.returncode, r.stdout
    except subprocess.TimeoutExpired:
        return -1, "timeout"


def original_finished(d, title):
    try:
        with open(os.path.join(d, f"{title}_log.txt"), errors="replace") as f:
            return "Run finished" in f.read()
    except OSError:
        return False


def stage_input_not_finite(d, bprefix):
    """True if a boundary file the stage reads (prefix bprefix) holds NaN or Inf: scarp refuses such input with
    an error, where the original runs on (from a parent that became unstable)."""
    if bprefix == "0":
        return False
    for f in os.listdir(d):
        if f.startswith(bprefix + "_") and f.endswith(".nc") and any(f.endswith(f"_{s}.nc") for s in SIDES):
            with netCDF4.Dataset(os.path.join(d, f)) as nc:
                if not np.all(np.isfinite(np.asarray(nc["vals"][:]))):
                    return True
    return False


SIDES = ("west", "east", "south", "north")


def flooded(d):
    """1 if the root run's maxwave shows water on a node that was land at the start (inundation happened)."""
    try:
        with netCDF4.Dataset(os.path.join(d, "P_maxwave.nc")) as m, netCDF4.Dataset(os.path.join(d, "grid.nc")) as g:
            dep = np.asarray(g.variables[list(g.variables)[2]][:], dtype=np.float64)
            wet = np.asarray(m["MaxE"][:]) > -1e30
            return int(bool(np.any(wet & (dep <= 0))))
    except (OSError, KeyError):
        return 0


def output_files(d):
    return sorted(f for f in os.listdir(d) if f.endswith(".nc"))


def compare_nc(a, b):
    """'' if the two NetCDF files hold the same dimensions and variables, bit for bit; else the first difference."""
    with netCDF4.Dataset(a) as A, netCDF4.Dataset(b) as B:
        for n, dim in A.dimensions.items():
            if n not in B.dimensions or len(B.dimensions[n]) != len(dim):
                return f"dimension {n}: {len(dim)} vs {len(B.dimensions[n]) if n in B.dimensions else 'missing'}"
        if set(A.variables) != set(B.variables):
            return f"variables {sorted(A.variables)} vs {sorted(B.variables)}"
        for n, va in A.variables.items():
            vb = B.variables[n]
            if va.dtype != vb.dtype or va.shape != vb.shape or va.dimensions != vb.dimensions:
                return f"{n}: {va.dtype}{va.shape}{va.dimensions} vs {vb.dtype}{vb.shape}{vb.dimensions}"
            va.set_auto_mask(False)
            vb.set_auto_mask(False)
            x, y = np.asarray(va[...]), np.asarray(vb[...])
            if x.dtype.kind == "f":
                bits = np.dtype(f"u{x.dtype.itemsize}")
                diff = x.view(bits) != y.view(bits)
                if diff.any():
                    k = tuple(int(i) for i in np.argwhere(diff)[0])
                    return f"{n}: {int(diff.sum())} values differ, first at {k}: {x[k]!r} vs {y[k]!r}"
            elif not np.array_equal(x, y):
                return f"{n}: values differ"
    return ""


def run_case(case, cliffs_dir, scarp, backend):
    """Runs every stage with both programs; returns a list of mismatch descriptions ('' list = agree)."""
    dirs = {}
    for who in ("ref", "scarp"):
        d = os.path.join(case.dir, who)
        shutil.copytree(case.inputs, d)
        dirs[who] = d
    problems = []
    for title, bprefix, aprefix, params in case.runs:
        rc_r, out_r = run_program([os.path.join(cliffs_dir, "cliffs"), f"./{title}", "./", bprefix, aprefix,
                                   f"./{params}"], dirs["ref"])
        rc_s, out_s = run_program([scarp, "cliffs", "--quiet", "--backend", backend, f"./{title}", "./", bprefix,
                                   aprefix, f"./{params}"], dirs["scarp"])
        ok_r = rc_r == 0 and original_finished(dirs["ref"], title)
        if not ok_r:
            if rc_s == 0:
                problems.append(f"run {title}: the original rejects the case, scarp runs it")
            break                                     # the later stages need this one's outputs
        if rc_s != 0:
            by_design = ("non-finite" in out_s and stage_input_not_finite(dirs["ref"], bprefix)) or \
                "gives Courant number" in out_s   # scarp refuses an unstable start (docs: errors), Cliffs runs
            if by_design:
                case.notes.append(f"{title}: {out_s.strip()[-120:]}: refused by scarp by design")
                for f in output_files(dirs["ref"]):
                    if f.startswith(title + "_"):
                        os.remove(os.path.join(dirs["ref"], f))   # the original's run of it is not compared
                break
            problems.append(f"run {title}: scarp fails ({rc_s}): {out_s.strip()[-300:]}")
            break
    files = sorted(set(output_files(dirs["ref"])) | set(output_files(dirs["scarp"])) - set(os.listdir(case.inputs)))
    for f in files:
        a, b = os.path.join(dirs["ref"], f), os.path.join(dirs["scarp"], f)
        if not os.path.exists(a) or not os.path.exists(b):
            problems.append(f"{f}: written by {'scarp' if os.path.exists(b) else 'the original'} only")
            continue
        d = compare_nc(a, b)
        STATS["output files compared"] += 1
        if d:
            problems.append(f"{f}: {d}")
    return problems, dirs


def run_tools(rng, case, dirs, cliffs_dir, scarp):
    """depth_ssl vs smooth-depth on the case's grids; cmpboundary vs boundary-from-sea on the parent's
    screenshots (when it has h, u and v ones and a child grid to target)."""
    problems = []
    for grid in [f for f in ("grid.nc", "child.nc") if os.path.exists(os.path.join(case.inputs, f))]:
        with netCDF4.Dataset(os.path.join(case.inputs, grid)) as g:
            if min(len(d) for d in g.dimensions.values()) < 3:
                continue
        interactive = rng.random() < 0.6
        alpha, dmin = float(rng.uniform(1.3, 2.7)), float(rng.choice([0.05, 0.1, 0.5, 2.0]))
        for who in ("ref", "scarp"):
            os.makedirs(os.path.join(dirs[who], "ssl"), exist_ok=True)
        if interactive:
            rc_r, _ = run_program([os.path.join(cliffs_dir, "depth_ssl"), grid, "ssl/", "1"], dirs["ref"],
                                  stdin_text=f"{alpha!r}\n{dmin!r}\n")
            a = min(max(alpha, 1.5), 2.5)   # the original clamps the ratio; scarp refuses one outside
            rc_s, out_s = run_program([scarp, "smooth-depth", grid, "ssl/", "--ratio", repr(a), "--min-depth",
                                       repr(dmin), "--quiet"], dirs["scarp"])
        else:
            rc_r, _ = run_program([os.path.join(cliffs_dir, "depth_ssl"), grid, "ssl/", "0"], dirs["ref"])
            rc_s, out_s = run_program([scarp, "smooth-depth", grid, "ssl/", "--quiet"], dirs["scarp"])
        out = "ssl/" + grid.replace(".nc", "_ssl.nc")
        if rc_s != 0:
            problems.append(f"smooth-depth {grid}: scarp fails: {out_s.strip()[-200:]}")
            continue
        d = compare_nc(os.path.join(dirs["ref"], out), os.path.join(dirs["scarp"], out))
        STATS["smooth-depth grids compared"] += 1
        if d:
            problems.append(f"smooth-depth {grid} ({'ratio %r min %r' % (alpha, dmin) if interactive else 'defaults'}): {d}")
    sea = [f"P_sea_{k}.nc" for k in "huv"]
    if os.path.exists(os.path.join(case.inputs, "child.nc")) and all(
            os.path.exists(os.path.join(dirs["ref"], f)) for f in sea):
        threshold = float(rng.choice([0.0, 0.0001, 0.001, 0.01]))
        units = "m" if rng.random() < 0.7 else "cm"
        for who in ("ref", "scarp"):
            os.makedirs(os.path.join(dirs[who], "cmp"), exist_ok=True)
        run_program([os.path.join(cliffs_dir, "cmpboundary"), "P_sea_h.nc", "child.nc", "cmp/S", units], dirs["ref"],
                    stdin_text=f"{threshold!r}\n")
        rc_s, out_s = run_program([scarp, "boundary-from-sea", "../ref/P_sea_h.nc", "child.nc", "cmp/S", "--units", units,
                                   "--threshold", repr(threshold), "--quiet"], dirs["scarp"])
        ref_files = sorted(os.listdir(os.path.join(dirs["ref"], "cmp")))
        if not ref_files:
            if rc_s == 0:
                problems.append("boundary-from-sea: the original writes nothing, scarp succeeds")
        elif rc_s != 0:
            problems.append(f"boundary-from-sea: scarp fails: {out_s.strip()[-200:]}")
        else:
            for f in ref_files:
                b = os.path.join(dirs["scarp"], "cmp", f)
                d = compare_nc(os.path.join(dirs["ref"], "cmp", f), b) if os.path.exists(b) else "not written by scarp"
                STATS["boundary-from-sea files compared"] += 1
                if d:
                    problems.append(f"boundary-from-sea cmp/{f} (threshold {threshold}, {units}): {d}")
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cliffs", required=True, help="directory of the original programs (cliffs, depth_ssl, cmpboundary)")
    ap.add_argument("--scarp", required=True, help="the scarp program")
    ap.add_argument("--cases", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--first", type=int, default=0, help="index of the first case (to split a long run)")
    ap.add_argument("--only", type=int, help="run only this case index (its directory is kept)")
    ap.add_argument("--tools", action="store_true", help="also compare the companion tools")
    ap.add_argument("--backend", default="openmp", help="scarp's backend: openmp, kokkos or opencl")
    ap.add_argument("--work", help="where the cases are written (default: a temporary directory)")
    ap.add_argument("--keep", action="store_true", help="keep every case directory (failing ones are always kept)")
    a = ap.parse_args()
    a.scarp, a.cliffs = os.path.abspath(a.scarp), os.path.abspath(a.cliffs)
    for prog in ("cliffs", "depth_ssl", "cmpboundary"):
        if not os.access(os.path.join(a.cliffs, prog), os.X_OK):
            sys.exit(f"differential.py: the original program {a.cliffs}/{prog} is missing "
                     "(scripts/setup builds it from ../shared/anchors/cliffs)")
    work = a.work or tempfile.mkdtemp(prefix="scarp-differential-")
    os.makedirs(work, exist_ok=True)
    indices = [a.only] if a.only is not None else range(a.first, a.first + a.cases)
    t0 = time.time()
    failed, rejected, runs = [], 0, 0
    for k in indices:
        rng = np.random.default_rng([a.seed, k])
        case = generate(rng, work, k)
        problems, dirs = run_case(case, a.cliffs, a.scarp, a.backend)
        if a.tools:
            problems += run_tools(rng, case, dirs, a.cliffs, a.scarp)
        runs += len(case.runs)
        for note in case.notes:
            for key in ("spherical", "cartesian", "walls", "inundation", "friction", "zeta override"):
                if note == key:
                    STATS[f"cases {key}"] += 1
            if note.startswith("child"):
                STATS["cases with a nested child"] += 1
            if note.endswith("by design"):
                STATS["stages refused by scarp by design (non-finite feed, Courant > 1 at the start)"] += 1
        if any(original_finished(dirs["ref"], t) for t, *_ in case.runs):
            STATS["cases with land flooded"] += flooded(dirs["ref"])
        if not any(original_finished(dirs["ref"], t) for t, *_ in case.runs):
            rejected += 1
        if problems:
            failed.append(k)
            print(f"case {k} (seed {a.seed}; {', '.join(n for n in case.notes if n)}): MISMATCH in {case.dir}")
            for p in problems[:8]:
                print("   ", p)
            sys.stdout.flush()
        elif not (a.keep or a.only is not None):
            shutil.rmtree(case.dir)
        if len(indices) >= 1000 and (k + 1 - a.first) % 500 == 0:
            print(f"  {k + 1 - a.first} cases, {len(failed)} failing, {time.time() - t0:.0f} s", flush=True)
    n = len(indices)
    print(f"differential: {n} cases ({runs} runs, {rejected} rejected by both), seed {a.seed}, backend {a.backend}, "
          f"{time.time() - t0:.0f} s{', tools compared' if a.tools else ''}")
    print(f"{n - len(failed)} passed, {len(failed)} failed")
    print("compared: " + ", ".join(f"{k} {v}" for k, v in sorted(STATS.items())))
    if failed:
        print("failing cases:", " ".join(map(str, failed)), f"(rerun one: --seed {a.seed} --only K)")
    if not failed and not (a.keep or a.only is not None or a.work):
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
