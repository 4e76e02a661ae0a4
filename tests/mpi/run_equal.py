#!/usr/bin/python3
"""MPI runs give the same files as one process (docs/mpi.md): `mpiexec -n N scarp run CASE` and `scarp cliffs`
for N = 2, 3, 4 and explicit --decomposition layouts, every variable of every output file compared bit for bit
with the one-process run (perf/compare_outputs.py), and the logs line for line (wall-clock lines aside).

  bp01     BP1 solitary wave on a 1:19.85 beach (1-D, split along its line), 400 steps
  beach2d  a 2-D basin with beaches, an island, friction, gauges: moving wet/dry fronts cross the cuts; also with
           each rank's block on the kokkos and the opencl backend (one OpenCL device per rank by local rank)
  bp06c    BP6 case C, the nested conical island (inputs from validation/prepare_bp06.py), 320 outer steps
  bp09     BP9 Okushiri, five nested grids, the first 180 s (a CF bottom deformation read per block by every grid)
  fault    cases/okada_thrust (Okada's deformation with the horizontal term and Kajiura's filter, computed per block
           from a margin of the depth as wide as the filter's reach) plus a kinematic subfault (the bottom moving
           during the run, per block), the first 300 s
  cliffs   `scarp cliffs` on BP9's OK30 with Cliffs' parameter file (120 steps; screenshots, max wave, gauge and
           the child's feed files)
  errors   a layout of the wrong size, of a 1-D grid across its line, of bad text, and a missing grid file: one
           error line (from rank 0), exit 1, no output directory; bad values in inputs read per block (a depth,
           and a NaN in an initial field in one rank's block only): the one-process error line, exit 1, no hang

Usage: run_equal.py SCARP_BINARY REPO_DIR CASE
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "perf"))
from compare_outputs import compare  # noqa: E402

SCARP, REPO = str(Path(sys.argv[1]).resolve()), Path(sys.argv[2]).resolve()
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
MPIEXEC = shutil.which("mpiexec") or shutil.which("mpirun")
TIMING = re.compile(r"wall|node-steps|started|finished|seconds|\d\d:\d\d:\d\d| s in |steps/s|MPI: |^backend ")
failures = []
# The backends of this binary (`scarp info`), for the runs that put each rank's block on kokkos or opencl.
BACKENDS = subprocess.run([SCARP, "info"], capture_output=True, text=True, env=ENV).stdout


def mpirun(n, args, cwd, check=True, timeout=900):
    cmd = [MPIEXEC, "--oversubscribe", "-n", str(n), SCARP] + args
    p = subprocess.run(cmd, cwd=cwd, env=ENV, capture_output=True, text=True, timeout=timeout)
    if check and p.returncode != 0:
        raise SystemExit(f"FAIL: {' '.join(cmd)} exited {p.returncode}:\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")
    return p


def same_logs(a, b):
    la = [l for l in Path(a).read_text().splitlines() if not TIMING.search(l)]
    lb = [l for l in Path(b).read_text().splitlines() if not TIMING.search(l)]
    return la == lb


def check_same(ref, got, what):
    files = sorted(p.relative_to(ref) for p in Path(ref).rglob("*.nc"))
    if not files:
        failures.append(f"{what}: the reference wrote no NetCDF file")
    for f in files:
        if not (Path(got) / f).exists():
            failures.append(f"{what}: {f} missing")
            continue
        problems = compare(str(Path(ref) / f), str(Path(got) / f))
        if problems:
            failures.append(f"{what}: {f}: {'; '.join(problems)}")
    for log in sorted(Path(ref).rglob("*log.txt")):
        other = Path(got) / log.relative_to(ref)
        if not other.exists() or not same_logs(log, other):
            failures.append(f"{what}: {log.name} differs")
    print(f"{'ok  ' if not any(x.startswith(what + ':') for x in failures) else 'FAIL'} {what}: {len(files)} files")


def native(case_text, name, runs, tmp):
    """runs: (ranks, layout or None[, backend]) against the one-process openmp run."""
    case = Path(tmp) / f"{name}.toml"
    case.write_text(case_text)
    mpirun(1, ["run", str(case), "--quiet", "--out", str(Path(tmp) / "np1")], tmp)
    for n, layout, *backend in runs:
        out = Path(tmp) / f"np{n}-{layout or 'auto'}-{'-'.join(backend) or 'openmp'}"
        args = ["run", str(case), "--quiet", "--out", str(out)] + (["--decomposition", layout] if layout else [])
        mpirun(n, args + (["--backend", backend[0]] if backend else []), tmp)
        check_same(Path(tmp) / "np1", out,
                   f"{name} on {n} ranks ({layout or 'automatic layout'}, {backend[0] if backend else 'openmp'})")


def absolute_data(text):
    return text.replace('"../data/', f'"{REPO}/data/')


def case_bp01(tmp):
    text = absolute_data((REPO / "cases/bp01.toml").read_text())
    text = re.sub(r"(?m)^steps = 2000.*$", "steps = 400", text)
    native(text, "bp01", [(2, None), (3, None), (4, "4x1")], tmp)


def beach2d_case(tmp, steps=150):
    """Writes the basin's grid file into tmp and returns its case text (tests/mpi/checkpoint_resume.py uses it too)."""
    import numpy as np
    import netCDF4
    nx, ny = 64, 48
    x, y = np.arange(nx) * 500.0, np.arange(ny) * 500.0
    X, Y = np.meshgrid(x / x[-1], y / y[-1])
    dep = 40.0 - 60.0 * np.clip((X - 0.65) / 0.35, 0, None) - 50.0 * np.clip((Y - 0.7) / 0.3, 0, None)
    dep -= 55.0 * np.exp(-((X - 0.45) ** 2 + (Y - 0.45) ** 2) / 0.006)
    with netCDF4.Dataset(Path(tmp) / "basin.nc", "w") as nc:
        nc.createDimension("x", nx)
        nc.createDimension("y", ny)
        nc.createVariable("x", "f8", ("x",))[:] = x
        nc.createVariable("y", "f8", ("y",))[:] = y
        nc.createVariable("depth", "f8", ("y", "x"))[:] = dep
        nc.createVariable("eta0", "f8", ("y", "x"))[:] = 4.0 * np.exp(-((X - 0.3) ** 2 + (Y - 0.5) ** 2) / 0.01)
    text = f'''title = "MPI test basin"
[run]
steps = {steps}
{{checkpoints}}
[physics]
min_flow_depth_m = 0.01
manning_n_squared = 0.000625
[[grid]]
name = "basin"
file = "{tmp}/basin.nc"
time_step_s = 4.0
coordinates = "cartesian"
x_variable = "x"
y_variable = "y"
depth_variable = "depth"
[initial]
surface_deformation = {{ file = "{tmp}/basin.nc", variable = "eta0" }}
[output.frames]
every_steps = 25
[output.maxima]
every_steps = 50
arrival_threshold_m = 0.05
[output.gauges]
every_steps = 1
[[gauge]]
name = "shore"
x = 28000.0
y = 12000.0
[[gauge]]
name = "island"
x = 14500.0
y = 10500.0
'''
    return text


def case_beach2d(tmp):
    text = beach2d_case(tmp).replace("{checkpoints}", "")
    runs = [(2, "2x1"), (2, "1x2"), (3, None), (4, "2x2"), (4, "4x1"), (4, "1x4"), (2, "2x1", "kokkos"),
            (3, "1x3", "kokkos")]
    if BACKENDS and "opencl" in BACKENDS:
        runs += [(2, "1x2", "opencl"), (4, "2x2", "opencl")]
    native(text, "beach2d", runs, tmp)


def case_bp06c(tmp):
    subprocess.run(["/usr/bin/python3", str(REPO / "validation/prepare_bp06.py"), "C", str(Path(tmp) / "bp06c-inputs")],
                   check=True, capture_output=True)
    text = (REPO / "cases/bp06c.toml").read_text().replace('"bp06c-inputs/', f'"{tmp}/bp06c-inputs/')
    text = re.sub(r"(?m)^steps = 610.*$", "steps = 320", text)
    native(text, "bp06c", [(2, None), (3, None), (4, "2x2")], tmp)


def case_bp09(tmp):
    text = absolute_data((REPO / "cases/bp09.toml").read_text())
    text = re.sub(r"(?m)^duration_s = 3600.*$", "duration_s = 180", text)
    native(text, "bp09", [(2, None), (3, None)], tmp)


def case_fault(tmp):
    text = (REPO / "cases/okada_thrust.toml").read_text().replace('"okada_thrust/', f'"{REPO}/cases/okada_thrust/')
    text = re.sub(r"(?m)^duration_s = 2400.*$", "duration_s = 300", text)
    text = text.replace("[output.frames]\nevery_s = 120", "[output.frames]\nevery_s = 60")
    text += """
[[source.fault]]           # a second patch slipping during the run: the bottom moves per block
strike_deg = 0
dip_deg = 15
rake_deg = 90
slip_m = 2
length_km = 60
width_km = 40
depth_km = 5
reference = "top-center"
x_m = 200000
y_m = 240000
rupture_time_s = 20
rise_time_s = 40
"""
    native(text, "fault", [(2, None), (2, "1x2"), (3, None), (4, "2x2"), (4, "4x1")], tmp)


def case_cliffs(tmp):
    g = REPO / "data/bp09_okushiri/cliffs_grids"
    params = Path(tmp) / "params"
    params.mkdir()
    for f in g.glob("*.nc"):
        (params / f.name).symlink_to(f)
    lines = (g / "paramsOK30s.txt").read_text().splitlines(keepends=True)
    lines[10] = re.sub(r"^\d+", "120", lines[10])  # steps
    lines[13] = re.sub(r"^\d+", "50", lines[13])   # a screenshot every 50 steps, subsampled 1 x 2
    lines[15] = re.sub(r"^\d+", "2", lines[15])
    lines[17] = re.sub(r"^\d+", "40", lines[17])   # max wave every 40 steps
    (params / "paramsOK30s.txt").write_text("".join(lines))
    for n in (1, 2, 4):
        run = Path(tmp) / f"np{n}"
        run.mkdir()
        shutil.copy(REPO / "data/bp09_okushiri/bottomdefBP9_h.nc", run)
        mpirun(n, ["cliffs", "--quiet", "./OK30", "./", "0", "bottomdefBP9", str(params / "paramsOK30s.txt")], run)
        if n > 1:
            check_same(Path(tmp) / "np1", run, f"cliffs OK30 on {n} ranks")


def case_errors(tmp):
    text = absolute_data((REPO / "cases/bp01.toml").read_text())
    case = Path(tmp) / "bp01.toml"
    case.write_text(text)
    missing = Path(tmp) / "missing.toml"
    missing.write_text(text.replace("slpbeach1D.nc", "no_such_grid.nc"))
    for n, layout, expect in [(3, "2x2", "PX * PY must equal"), (2, "1x2", "no y-sweep to split"),
                              (4, "2by2", "expected PXxPY"), (3, None, "no_such_grid.nc")]:
        out = Path(tmp) / f"out{n}"
        args = ["run", str(case if layout else missing), "--quiet", "--out", str(out)]
        p = mpirun(n, args + (["--decomposition", layout] if layout else []), tmp, check=False)
        errors = [l for l in p.stderr.splitlines() if l.startswith("scarp: error")]
        ok = p.returncode != 0 and len(errors) == 1 and expect in errors[0] and not out.exists()
        if not ok:
            failures.append(f"errors: -n {n} --decomposition {layout}: exit {p.returncode}, stderr {p.stderr[-600:]!r}")
        print(f"{'ok  ' if ok else 'FAIL'} -n {n} --decomposition {layout}: {errors[0] if errors else p.stderr[-200:]}")
    # Checks of an input read per block (each rank reads its block of the depth): a non-finite depth and a fill
    # value at two nodes of different blocks give the one-process error, naming the first node, on 1, 2 and 4 ranks.
    import netCDF4
    import numpy as np
    basin = Path(tmp) / "basin"
    subprocess.run(["/usr/bin/python3", str(REPO / "perf/basin_case.py"), str(basin), "--n", "64", "--steps", "2"],
                   check=True, capture_output=True)
    params = (basin / "params.txt").read_text().splitlines(keepends=True)
    for name, value, expect in [("nan", np.nan, "has a non-finite value at node (51, 4)"),
                                ("fill", -1e32, "has a fill value (-1e+32) at node (51, 4)")]:
        grid = basin / f"grid_{name}.nc"
        shutil.copy(basin / "grid.nc", grid)
        with netCDF4.Dataset(grid, "a") as f:
            v = f.variables[list(f.variables)[2]]
            v.set_auto_mask(False)
            d = v[:]
            d[3, 50] = value   # node (51, 4): the east blocks
            d[40, 5] = value   # node (6, 41): the west and north blocks, later in memory order
            v[:] = d
        (basin / f"params_{name}.txt").write_text("".join([params[0], f"grid_{name}.nc\n"] + params[2:]))
        for n in (1, 2, 4):
            p = mpirun(n, ["cliffs", "--quiet", "./B", "./", "0", "ic", f"params_{name}.txt"], basin, check=False)
            errors = [l for l in p.stderr.splitlines() if l.startswith("scarp: error")]
            ok = p.returncode != 0 and len(errors) == 1 and f"grid_{name}.nc: depth variable" in errors[0] and \
                expect in errors[0]
            if not ok:
                failures.append(f"errors: {name} depth on {n} ranks: exit {p.returncode}, stderr {p.stderr[-600:]!r}")
            print(f"{'ok  ' if ok else 'FAIL'} {name} depth on {n} ranks: {errors[0] if errors else p.stderr[-200:]}")
    native_bad_inputs(tmp)


def native_bad_inputs(tmp):
    """A NaN in the depth and in an initial field, each at a node of one block (and a later one in another block):
    on 2 and 4 ranks, the one-process error line (the first bad node over the ranks), exit 1, no output, no hang."""
    import netCDF4
    import numpy as np
    work = Path(tmp) / "native-bad"
    work.mkdir()
    text = beach2d_case(str(work)).replace("{checkpoints}", "")
    for name, variable in [("depth", "depth"), ("eta", "eta0")]:
        grid = work / f"basin_{name}.nc"
        shutil.copy(work / "basin.nc", grid)
        with netCDF4.Dataset(grid, "a") as f:
            v = f.variables[variable]
            v.set_auto_mask(False)
            d = v[:]
            d[3, 50] = np.nan   # node (51, 4): the east blocks (2x1, 2x2)
            d[40, 5] = np.nan   # node (6, 41): the west blocks, later in memory order
            v[:] = d
        case = work / f"bad_{name}.toml"
        case.write_text(text.replace(f'"{work}/basin.nc"', f'"{grid}"'))
        lines = {}
        for n in (1, 2, 4):
            out = work / f"out-{name}-{n}"
            try:
                p = mpirun(n, ["run", str(case), "--quiet", "--out", str(out)], work, check=False, timeout=120)
            except subprocess.TimeoutExpired:
                failures.append(f"errors: NaN in {variable} on {n} ranks: no end within 120 s (a hang)")
                continue
            errors = [l for l in p.stderr.splitlines() if l.startswith("scarp: error")]
            lines[n] = errors[0] if len(errors) == 1 else None
            ok = p.returncode == 1 and len(errors) == 1 and "(51, 4)" in errors[0] and f"'{variable}'" in errors[0] \
                and grid.name in errors[0] and not out.exists() and lines[n] == lines.get(1)
            if not ok:
                failures.append(f"errors: NaN in {variable} on {n} ranks: exit {p.returncode}, stderr {p.stderr[-600:]!r}")
            print(f"{'ok  ' if ok else 'FAIL'} NaN in {variable} on {n} ranks: {errors[0] if errors else p.stderr[-200:]}")


def main():
    name = sys.argv[3]
    with tempfile.TemporaryDirectory(prefix=f"scarp-mpi-{name}-") as tmp:
        globals()[f"case_{name}"](tmp)
    if failures:
        print("\n".join(failures))
        sys.exit(1)


if __name__ == "__main__":
    main()
