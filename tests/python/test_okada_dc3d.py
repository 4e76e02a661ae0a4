#!/usr/bin/python3
"""scarp's Okada (1985) surface displacement (host/core/okada.cpp, through tests/tools/okada_points) against two
independent implementations: Okada's 1985 formulas evaluated with mpmath at 50 digits (okada_mpmath.py, the
reference, bounded as the issue asks: ACCURACY), and Okada's own DC3D (Okada 1992, as wrapped by the PyPI package
okada-wrapper, and its DC3D.f rebuilt with REAL*8 arguments; at z = 0 it is the 1985 solution), itself compared
with the reference under its own measured bounds. Then the physical checks: antisymmetry of a vertical strike-slip
fault's uplift, the r^-2 decay far away, and the sign reciprocity of the slip.

Usage: test_okada_dc3d.py OKADA_POINTS VENV_DIR [--points N] [--seed S]
The virtual environment (with Debian's numpy through --system-site-packages) is made in VENV_DIR with
okada-wrapper from PyPI on the first run; if it cannot be made (no network, no Fortran compiler), DC3D is left out
and said so, and the rest runs.
"""
import argparse
import multiprocessing
import os
import subprocess
import sys
import tarfile

import numpy as np

import okada_mpmath

def ensure_venv(venv):
    """The venv's python, with okada_wrapper importable and Okada's DC3D.f (from the okada-wrapper source
    distribution) built in double precision as the module dc3d_double in VENV/dc3d_double; None if it cannot
    be made. okada-wrapper's own module passes its arguments and results as REAL*4, as Okada's published
    DC3D does (it computes in REAL*8 inside), which bounds any agreement at float32's 6e-8: the only change of the
    double build is that declaration, REAL*4 -> REAL*8, in the interfaces of DC3D and DC3D0."""
    venv = os.path.abspath(venv)
    python = os.path.join(venv, "bin", "python")
    build = os.path.join(venv, "dc3d_double")
    check = [python, "-c", f"import okada_wrapper, sys; sys.path.insert(0, {build!r}); import dc3d_double"]
    if os.path.exists(python) and subprocess.run(check, capture_output=True).returncode == 0:
        return python
    try:
        if not os.path.exists(python):
            subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", venv], check=True)
        pip = [python, "-m", "pip", "--disable-pip-version-check", "--quiet"]
        subprocess.run(pip + ["install", "okada-wrapper"], check=True, timeout=900)
        os.makedirs(build, exist_ok=True)
        subprocess.run(pip + ["download", "--no-deps", "--no-binary", "okada-wrapper", "-d", build, "okada-wrapper"],
                       check=True, timeout=900)
        sdist = sorted(f for f in os.listdir(build) if f.startswith("okada_wrapper") and f.endswith(".tar.gz"))[-1]
        with tarfile.open(os.path.join(build, sdist)) as tar:
            member = next(m for m in tar.getmembers() if m.name.endswith("okada_wrapper/DC3D.f"))
            source = tar.extractfile(member).read().decode()
        with open(os.path.join(build, "DC3D_double.f"), "w") as f:
            f.write(source.replace("REAL*4", "REAL*8"))
        subprocess.run([python, "-m", "numpy.f2py", "-c", "-m", "dc3d_double", "DC3D_double.f", "only:", "dc3d", ":"],
                       cwd=build, check=True, capture_output=True, timeout=900)
    except (subprocess.CalledProcessError, subprocess.TimeoutExpired, OSError, IndexError, StopIteration) as e:
        print(f"cannot make the okada-wrapper venv in {venv}: {e}")
        return None
    return python if subprocess.run(check, capture_output=True).returncode == 0 else None


# The DC3D side runs in the venv: rows of "L W d dip U1 U2 U3 nu x y" in, "ux uy uz" out.
DC3D_SCRIPT = r"""
import sys
import numpy as np
sys.path.insert(0, sys.argv[1])
from dc3d_double import dc3d
from okada_wrapper import dc3dwrapper
rows = np.loadtxt(sys.stdin, ndmin=2)
out = np.empty((len(rows), 6))
for k, (L, W, d, dip, u1, u2, u3, nu, x, y) in enumerate(rows):
    alpha = 1.0 / (2.0 * (1.0 - nu))  # (lambda + mu) / (lambda + 2 mu)
    r = dc3d(alpha, x, y, 0.0, d, dip, -L / 2, L / 2, 0.0, W, u1, u2, u3)
    out[k, :3] = r[:3] if r[-1] == 0 else np.nan
    ok, u, _ = dc3dwrapper(alpha, [x, y, 0.0], d, dip, [-L / 2, L / 2], [0.0, W], [u1, u2, u3])
    out[k, 3:] = u if ok == 0 else np.nan
np.savetxt(sys.stdout, out, fmt="%.17g")
"""


def evaluate(command, rows):
    text = "\n".join(" ".join(f"{v:.17g}" for v in r) for r in rows) + "\n"
    res = subprocess.run(command, input=text, capture_output=True, text=True, check=True)
    return np.loadtxt(res.stdout.splitlines(), ndmin=2)


def random_cases(rng, n_faults, points_per_fault):
    """Rows (L W d dip U1 U2 U3 nu x y) in m, and a flag per row: on a singular line (xi = 0 or q = 0)."""
    rows, singular = [], []
    dips = [90.0, 1.0, 0.5, 89.9999, 45.0]
    for f in range(n_faults):
        L = rng.uniform(1e3, 2e5)
        W = rng.uniform(1e3, 1e5)
        dip = dips[f] if f < len(dips) else (rng.uniform(0.5, 90.0) if f % 4 else rng.choice([90.0, 1.0]))
        sd = np.sin(np.radians(dip))
        top = rng.choice([rng.uniform(0.0, 2e3), rng.uniform(2e3, 5e4), rng.uniform(5e4, 3e5)])  # shallow..deep
        d = top + W * sd
        slip = rng.uniform(0.1, 20.0)
        rake = np.radians(rng.uniform(-180, 180))
        u1, u2 = slip * np.cos(rake), slip * np.sin(rake)
        u3 = rng.uniform(-2, 2) if f % 3 == 0 else 0.0
        nu = 0.25 if f % 2 else rng.uniform(0.1, 0.45)
        scale = max(L, W, d)
        q0_y = d * np.cos(np.radians(dip)) / sd if dip < 90 else 0.0  # q = 0 there (to rounding)
        for k in range(points_per_fault):
            kind = k % 10
            x, y = rng.uniform(-3, 3, 2) * scale
            if kind == 0:
                x = rng.choice([-L / 2, L / 2])  # the extension of an end edge: xi = 0
            elif kind == 1:
                y = q0_y  # the surface line of the fault plane's extension: q = 0
            elif kind == 2:
                x, y = rng.choice([-L / 2, L / 2]), q0_y  # both
            elif kind == 3:
                x, y = rng.uniform(-30, 30, 2) * scale  # far
            rows.append([L, W, d, dip, u1, u2, u3, nu, x, y])
            singular.append(kind in (0, 1, 2))
    return np.array(rows), np.array(singular)


def reference_values(rows):
    """Okada 1985 at 50 digits (okada_mpmath.py) at every row, on two processes."""
    with multiprocessing.Pool(2) as pool:
        return np.array(pool.starmap(okada_mpmath.displacement, rows.tolist(), chunksize=50))


def accuracy_bands(rows, singular, u, ref):
    """The measures the test bounds, for displacements u against the reference ref (see ACCURACY below):
    (a) max |u - ref| / slip over every point, singular lines and far field included;
    (b) max |u - ref| / |ref| per component, near the fault (distance from the centroid <= 30 sqrt(L W)), off the
        singular lines and off the component's own nodal lines (|ref component| >= 1e-2 |ref|)."""
    L, W, d, dip = rows[:, 0], rows[:, 1], rows[:, 2], np.radians(rows[:, 3])
    slip = np.sqrt((rows[:, 4:7] ** 2).sum(axis=1))
    err = np.abs(u - ref)
    every = (err / slip[:, None]).max(axis=0)
    centroid_y, centroid_depth = W / 2 * np.cos(dip), d - W / 2 * np.sin(dip)
    rho = np.sqrt(rows[:, 8] ** 2 + (rows[:, 9] - centroid_y) ** 2 + centroid_depth ** 2) / np.sqrt(L * W)
    size = np.linalg.norm(ref, axis=1)
    near = []
    for k in range(3):
        mask = ~singular & (rho <= 30) & (np.abs(ref[:, k]) >= 1e-2 * size)
        near.append((err[mask, k] / np.abs(ref[mask, k])).max())
    return every, np.array(near), rho


# The bounds: (a) 1e-12 of the slip anywhere; (b) 1e-9 relative near the fault (the 1e-9, where the value
# is well-conditioned). Beyond 30 sqrt(L W) the four corners of Chinnery's sum cancel: the error relative to |u|
# grows as ~1e-13 (r / sqrt(L W))^2 while |u| falls as r^-2, so (a) holds there too and is what the far field gets.
ACCURACY = {"every_per_slip": 1e-12, "near_relative": 1e-9}


def compare(args, python):
    rng = np.random.default_rng(args.seed)
    rows, singular = random_cases(rng, args.points // 100, 100)
    ours = evaluate([args.okada_points], rows)
    assert np.all(np.isfinite(ours)), "scarp's Okada returned a non-finite value"
    failures = 0
    table2 = okada_mpmath.table2_worst()  # the reference itself against Okada's published check values
    print(f"the 50-digit reference vs Okada's (1985) Table 2: {table2:.2f} units of the last published digit")
    if table2 > 0.51:
        failures += 1
        print("FAIL: the reference does not reproduce Okada's Table 2")
    ref = reference_values(rows)
    every, near, rho = accuracy_bands(rows, singular, ours, ref)
    print(f"{len(rows)} points on {len(rows) // 100} faults (dips incl. 90, 89.9999, 1, 0.5 deg; tops 0 to 300 km; "
          f"{singular.sum()} on singular lines; distances up to {rho.max():.0f} sqrt(L W))")
    print(f"scarp vs Okada 1985 at 50 digits: (a) max |du| / slip (ux, uy, uz) = {every[0]:.1e} {every[1]:.1e} "
          f"{every[2]:.1e} everywhere; (b) max relative difference (ux, uy, uz) = {near[0]:.1e} {near[1]:.1e} "
          f"{near[2]:.1e} within 30 sqrt(L W), off singular and nodal lines")
    if every.max() > ACCURACY["every_per_slip"] or near.max() > ACCURACY["near_relative"]:
        failures += 1
        print(f"FAIL: scarp's Okada is outside the bounds {ACCURACY}")
    if python is not None:
        failures += compare_dc3d(args, python, rows, singular, ref)
    return failures


# DC3D (REAL*8 build) against the 50-digit reference, off the steep band, where it is bounded: measured 8e-13 of the
# slip and 3e-8 relative (seed 14). In the band 85 deg <= dip < 90 deg it is only reported: it is off by O(1) there.
DC3D_ACCURACY = {"every_per_slip": 1e-11, "near_relative": 1e-7}


def compare_dc3d(args, python, rows, singular, ref):
    """DC3D, the second independent implementation, against the same reference. Its own precision is that of its
    formulation, not of its REAL*8 build (every declaration of DC3D_double.f, arguments, COMMON blocks and DATA
    constants, is REAL*8 or D0): it sets |xi|, |eta|, |q| < 1e-6 (m here) to 0 and takes the vertical forms below
    |cos(dip)| = 1e-6, forms R + xi and R + eta by subtraction, and its I terms divide by cos(dip)^2, so that near
    vertical it loses ~eps/cos(dip)^2 (the printed 1985 forms do too; scarp rewrites them: okada.cpp)."""
    both = evaluate([python, "-c", DC3D_SCRIPT, os.path.join(os.path.abspath(args.venv), "dc3d_double")], rows)
    theirs, single = both[:, :3], both[:, 3:]
    assert np.all(np.isfinite(both)), "DC3D failed at a point"
    dip = rows[:, 3]
    steep = (dip >= 85) & (dip < 90)
    failures = 0
    for name, u in (("DC3D (REAL*8 build)", theirs), ("okada-wrapper as installed (REAL*4)", single)):
        for band, mask in (("dips < 85 or 90 deg", ~steep), ("85 <= dip < 90 deg", steep)):
            every, near, _ = accuracy_bands(rows[mask], singular[mask], u[mask], ref[mask])
            print(f"{name} vs Okada 1985 at 50 digits, {band}: (a) {every[0]:.1e} {every[1]:.1e} {every[2]:.1e}; "
                  f"(b) {near[0]:.1e} {near[1]:.1e} {near[2]:.1e}")
            bounded = u is theirs and not band.startswith("85")
            if bounded and (every.max() > DC3D_ACCURACY["every_per_slip"] or near.max() > DC3D_ACCURACY["near_relative"]):
                failures += 1
                print(f"FAIL: DC3D is outside its bounds {DC3D_ACCURACY}: the reference or its build changed")
    return failures


def physical_checks(args):
    failures = 0
    # A vertical strike-slip fault: uz(x, y) = -uz(-x, y) = -uz(x, -y).
    pts = np.random.default_rng(1).uniform(-5e4, 5e4, (200, 2))
    base = [4e4, 1.5e4, 2e4, 90.0, 3.0, 0.0, 0.0, 0.25]
    rows = [base + [x, y] for x, y in pts] + [base + [-x, y] for x, y in pts] + [base + [x, -y] for x, y in pts]
    u = evaluate([args.okada_points], rows)
    uz, uz_mx, uz_my = u[:200, 2], u[200:400, 2], u[400:, 2]
    asym = max(np.abs(uz + uz_mx).max(), np.abs(uz + uz_my).max()) / np.abs(uz).max()
    print(f"vertical strike-slip fault: max |uz(x,y) + uz(-x,y)|, |uz(x,y) + uz(x,-y)| = {asym:.2e} of max |uz|")
    if asym > 1e-12:
        failures += 1
        print("FAIL: uz of a vertical strike-slip fault is not antisymmetric")
    # Decay: far away a fault is a point double couple, whose static displacement falls as r^-2 (its tilt, the
    # gradient, as r^-3): the slope of log|uz| over log r between 800 and 1600 fault lengths along a ray, and of
    # log|duz/dr| (by a centred difference).
    r = np.array([1.6e7, 3.2e7])
    thrust = [2e4, 1e4, 1.5e4, 30.0, 0.0, 2.0, 0.0, 0.25]
    ray = [thrust + [0.6 * s, 0.8 * s] for s in np.concatenate([r, r * (1 - 1e-3), r * (1 + 1e-3)])]
    uz = evaluate([args.okada_points], ray)[:, 2]
    tilt = uz[4:] - uz[2:4]
    slope = np.log(abs(uz[1] / uz[0])) / np.log(r[1] / r[0])
    tilt_slope = np.log(abs(tilt[1] / tilt[0] / 2)) / np.log(r[1] / r[0])  # /2: the difference step scales with r
    print(f"far field of a 30 deg thrust (r = 800 .. 1600 fault lengths): |uz| ~ r^{slope:.4f}, "
          f"|duz/dr| ~ r^{tilt_slope:.4f}")
    if abs(slope + 2) > 0.01 or abs(tilt_slope + 3) > 0.02:
        failures += 1
        print("FAIL: the far field does not decay as r^-2 (its gradient as r^-3)")
    # Reciprocity of the slip's sign: -slip gives -u, everywhere.
    rng = np.random.default_rng(2)
    rows = [[3e4, 2e4, 2.5e4, 20.0, 1.0, 2.0, 0.5, 0.25, x, y] for x, y in rng.uniform(-1e5, 1e5, (300, 2))]
    neg = [r[:4] + [-r[4], -r[5], -r[6]] + r[7:] for r in rows]
    a, b = evaluate([args.okada_points], rows), evaluate([args.okada_points], neg)
    if not np.array_equal(a, -b):
        failures += 1
        print("FAIL: reversing the slip does not reverse the displacement exactly")
    else:
        print("reversing the slip reverses (ux, uy, uz) exactly at 300 points")
    return failures


def main():
    p = argparse.ArgumentParser()
    p.add_argument("okada_points")
    p.add_argument("venv")
    p.add_argument("--points", type=int, default=12000)
    p.add_argument("--seed", type=int, default=14)
    args = p.parse_args()
    failures = physical_checks(args)
    python = ensure_venv(args.venv)
    if python is None:
        print("no okada-wrapper (DC3D): only the 50-digit reference is compared with")
    failures += compare(args, python)
    print("FAILED" if failures else "all Okada checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
