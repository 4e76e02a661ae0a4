#!/usr/bin/python3
"""Checkpoints and `scarp run --resume` (docs/reliability.md, "Checkpoints and resume").

Each case runs a case once without checkpoints (the reference), then with checkpoints, killed with SIGKILL at a
random moment after its first checkpoint (or stopped by SIGTERM), then resumed with `scarp run --resume OUTDIR`:
every variable of every output file must equal the reference's bit for bit (perf/compare_outputs.py), and the
output directory must hold the final files only (no checkpoint, no .part or .resume file). Cases:

  single    Cliffs' slope beach (1-D): frames, gauges every step, maxima and arrival times; SIGKILL, resume.
  sigterm   the same with checkpoints by wall time, stopped by SIGTERM (exit status 143, outputs committed, the
            checkpoint kept), then resumed.
  nested    a three-grid nest (time steps 1, 0.3, 0.2 s: the children's steps do not divide their parents'), killed
            twice (the second time while resumed), resumed twice.
  killed    SIGKILL without checkpoints: the .part outputs open, with every frame of the last sync readable.
  errors    --resume of a directory without a checkpoint, of a damaged checkpoint, with a changed input file (the
            initial velocity) and with a changed case file: one error line naming the file, exit 1, the outputs
            untouched.

Usage: checkpoint_resume.py SCARP_BINARY DATA_DIR [CASE...]   (SCARP_TEST_SEED=N repeats a run's kill times)
"""
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import netCDF4
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "perf"))
from compare_outputs import compare  # noqa: E402  (the bitwise comparison of two NetCDF files)

SCARP = DATA = None
SEED = int(os.environ.get("SCARP_TEST_SEED", random.SystemRandom().randrange(1 << 30)))
RNG = random.Random(SEED)

BEACH_CASE = """[run]
steps = {steps}
{checkpoints}
[physics]
min_flow_depth_m = 0.003

[[grid]]
name = "beach"
file = "slpbeach1D.nc"
time_step_s = 0.03

[initial]
surface_deformation = {{ file = "solitary.0185_h.nc" }}
u_velocity = {{ file = "solitary.0185_u.nc" }}

[output.frames]
every_steps = 7

[output.maxima]
every_steps = 500
arrival_threshold_m = 0.001

[output.gauges]
every_steps = 1

[[gauge]]
x = 0.25

[[gauge]]
x = 9.95
"""

NEST_CASE = """[run]
steps = {steps}
{checkpoints}
[physics]
min_flow_depth_m = 0.1
manning_n_squared = 0.0004
still_sea_threshold_m = 0.001

[initial]
surface_deformation = {{ file = "hump_h.nc" }}

[[grid]]
name = "parent"
file = "parent.nc"
time_step_s = 1.0

[[grid]]
name = "child"
parent = "parent"
file = "child.nc"
time_step_s = 0.3

[[grid]]
name = "island"
parent = "child"
file = "island.nc"
time_step_s = 0.2

[output.frames]
every_s = 20

[output.maxima]
every_s = 300

[output.gauges]
every_steps = 1

[[gauge]]
x = 4000
y = 2000

[[gauge]]
grid = "island"
x = 1700
y = 1700
"""


def scarp(*args, cwd):
    return subprocess.run([SCARP, *args], cwd=cwd, capture_output=True, text=True, timeout=300)


def write_beach_inputs(d):
    src = Path(DATA) / "bp01_analytic_beach" / "cliffs_inputs"
    for f in ("slpbeach1D.nc", "solitary.0185_h.nc", "solitary.0185_u.nc"):
        shutil.copy(src / f, d / f)


def basin_depth(x, y):
    """The basin of tests/regression/native_nesting.cpp: a beach rising to the west, an island."""
    d = -6.0 + 30.0 * x / 6000.0
    r = np.hypot(x - 2000.0, y - 1700.0)
    return np.where(r < 500, d - 10.0 * (1.0 - r / 500.0), d)


def write_grid(path, x, y):
    with netCDF4.Dataset(path, "w", format="NETCDF3_CLASSIC") as f:
        f.createDimension("xxx", len(x))
        f.createDimension("yyy", len(y))
        for name, values in (("xxx", x), ("yyy", y)):
            v = f.createVariable(name, "f8", (name,))
            v.units = "meters"
            v[:] = values
        b = f.createVariable("bathy", "f4", ("yyy", "xxx"))
        b.units = "meters"
        xx, yy = np.meshgrid(x, y)
        b[:] = basin_depth(xx, yy)


def write_nest_inputs(d):
    x, y = np.arange(61) * 100.0, np.arange(51) * 100.0
    write_grid(d / "parent.nc", x, y)
    write_grid(d / "child.nc", 1050 + 50.0 * np.arange(31), 1030 + 50.0 * np.arange(25))
    write_grid(d / "island.nc", 1212.5 + 25.0 * np.arange(41), 1112.5 + 25.0 * np.arange(33))
    with netCDF4.Dataset(d / "hump_h.nc", "w", format="NETCDF3_CLASSIC") as f:
        for name, values in (("xxx", x), ("yyy", y), ("time", [0.0])):
            f.createDimension(name, len(values))
            f.createVariable(name, "f8", (name,))[:] = values
        xx, yy = np.meshgrid(x, y)
        f.createVariable("ha", "f8", ("time", "yyy", "xxx"))[0] = np.exp(-((xx - 3500) ** 2 + (yy - 2000) ** 2) / 2e5)


def write_cases(d, template, steps, checkpoint_every, key="checkpoint_every_steps"):
    (d / "reference.toml").write_text(template.format(steps=steps, checkpoints=""))
    (d / "case.toml").write_text(template.format(steps=steps, checkpoints=f"{key} = {checkpoint_every}\n"))


def reference_run(d):
    start = time.monotonic()
    r = scarp("run", "--quiet", "--out", "reference", "reference.toml", cwd=d)
    assert r.returncode == 0, r.stderr
    return time.monotonic() - start


def start_run(d, args):
    return subprocess.Popen([SCARP, *args], cwd=d, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def stop_after_checkpoint(d, args, out, sig, within_s):
    """Starts `scarp ARGS`, waits for a checkpoint newer than any before, sleeps a random part of within_s, sends
    sig. Returns the process's exit status."""
    ckpt = d / out / "checkpoint.nc"
    before = ckpt.stat().st_mtime_ns if ckpt.exists() else None
    p = start_run(d, args)
    while p.poll() is None and (not ckpt.exists() or ckpt.stat().st_mtime_ns == before):
        time.sleep(0.005)
    delay = RNG.uniform(0, within_s)
    time.sleep(delay)
    if p.poll() is not None:
        raise AssertionError(f"the run ended before it was stopped ({delay:.3f} s after a checkpoint): "
                             f"exit {p.returncode} {p.stderr.read()}")
    p.send_signal(sig)
    p.wait(timeout=120)
    return p.returncode


def resume(d, out):
    r = scarp("run", "--quiet", "--resume", out, cwd=d)
    assert r.returncode == 0, f"resume failed: {r.returncode} {r.stderr}"
    assert "resumed at root step" in r.stdout, r.stdout


def assert_same_outputs(d, out):
    ref, got = d / "reference", d / out
    names = sorted(p.name for p in ref.glob("*.nc"))
    assert names, "the reference wrote no .nc file"
    left = sorted(p.name for p in got.iterdir() if p.name not in names and p.name != "log.txt")
    assert not left, f"{out}: files left besides the outputs: {left}"
    for n in names:
        problems = compare(ref / n, got / n)
        assert not problems, f"{out}/{n}: {'; '.join(problems)}"
    return len(names)


def assert_synced_records(out):
    """After a SIGKILL: every grid's frames file opens under its .part name and holds the frames the checkpoint
    counts (they were synced before it was written), every value readable."""
    with netCDF4.Dataset(out / "checkpoint.nc") as ck:
        for g in range(int(ck.grids)):
            meta = ck[f"grid{g}"]
            name, counted = meta.getncattr("name"), int(meta.getncattr("frames"))
            with netCDF4.Dataset(out / f"{name}_frames.nc.part") as f:
                for v in f.variables.values():
                    v[...]
                n = len(f.dimensions["time"])
                assert n >= counted, f"{name}: {n} frames after SIGKILL, the checkpoint counts {counted}"


def run_case(d, template, steps, checkpoint_every, kills):
    """The reference, then the checkpointed run stopped `kills` times (SIGKILL) and resumed each time."""
    write_cases(d, template, steps, checkpoint_every)
    wall = reference_run(d)
    args = ["run", "--quiet", "--out", "out", "case.toml"]
    for k in range(kills):
        status = stop_after_checkpoint(d, args, "out", signal.SIGKILL, wall / 4)
        assert status == -signal.SIGKILL, f"killed run {k + 1}: exit status {status}"
        assert_synced_records(d / "out")
        args = ["run", "--quiet", "--resume", "out"]
    resume(d, "out")
    n = assert_same_outputs(d, "out")
    log = (d / "out" / "log.txt").read_text()
    assert log.count("resumed at step") == kills, log
    return f"{n} files identical to the reference after {kills} kill(s) (reference run {wall:.1f} s)"


def case_single(d):
    write_beach_inputs(d)
    return run_case(d, BEACH_CASE, 30000, 997, kills=1)


def case_sigterm(d):
    write_beach_inputs(d)
    write_cases(d, BEACH_CASE, 30000, 0.3, key="checkpoint_every_s")  # by wall time, this one
    wall = reference_run(d)
    status = stop_after_checkpoint(d, ["run", "--quiet", "--out", "out", "case.toml"], "out", signal.SIGTERM,
                                   wall / 4)
    assert status == 143, f"exit status {status}"
    assert (d / "out" / "checkpoint.nc").exists(), "SIGTERM left no checkpoint"
    assert not list((d / "out").glob("*.part")), "SIGTERM left .part files"
    resume(d, "out")
    return f"{assert_same_outputs(d, 'out')} files identical after SIGTERM and resume"


def case_nested(d):
    write_nest_inputs(d)
    return run_case(d, NEST_CASE, 3000, 211, kills=2)


def case_killed(d):
    """SIGKILL without checkpoints: every output opens under its .part name, frames synced so far readable."""
    write_beach_inputs(d)
    write_cases(d, BEACH_CASE, 10 ** 8, 1)
    p = start_run(d, ["run", "--quiet", "--out", "out", "reference.toml"])
    frames = d / "out" / "beach_frames.nc.part"
    while p.poll() is None and not frames.exists():
        time.sleep(0.01)
    time.sleep(RNG.uniform(0.5, 2.0))
    p.kill()
    p.wait()
    assert p.returncode == -signal.SIGKILL, p.returncode
    opened = []
    for f in sorted((d / "out").glob("*.nc.part")):
        with netCDF4.Dataset(f) as nc:
            for v in nc.variables.values():
                v[...]  # every value of every variable reads
            if "time" in nc.dimensions:
                t = nc["time"][:]
                assert len(t) >= 1 and np.all(np.diff(t) > 0), f"{f.name}: time {t}"
                opened.append(f"{f.name} ({len(t)} records)")
            else:
                opened.append(f.name)
    assert len(opened) == 3, opened
    return "opened " + ", ".join(opened)


def case_errors(d):
    write_beach_inputs(d)
    write_cases(d, BEACH_CASE, 100000, 100)
    r = scarp("run", "--quiet", "--resume", "nowhere", cwd=d)
    assert r.returncode == 1 and r.stderr.count("\n") == 1 and "nowhere/checkpoint.nc: no checkpoint" in r.stderr, r
    (d / "bogus").mkdir()
    (d / "bogus" / "checkpoint.nc").write_bytes(b"CDF\x01 not a checkpoint")
    r = scarp("run", "--quiet", "--resume", "bogus", cwd=d)
    assert r.returncode == 1 and r.stderr.count("\n") == 1 and "bogus/checkpoint.nc" in r.stderr, r
    # A run stopped by SIGTERM keeps its checkpoint; the case then changes.
    status = stop_after_checkpoint(d, ["run", "--quiet", "--out", "out", "case.toml"], "out", signal.SIGTERM, 0)
    if status == 0:
        return "skipped the changed-case check: the run ended before SIGTERM"
    # An input file other than the case changes (the initial velocity: the depths stay, so only its hash tells).
    refused = [refused_resume(d, ["run", "--quiet", "--resume", "out"], "solitary.0185_u.nc: changed since",
                              lambda: change_value(d / "solitary.0185_u.nc", "ua"))]
    case = d / "case.toml"
    refused.append(refused_resume(
        d, ["run", "--quiet", "--resume", "out"], "case.toml: differs from the case file",
        lambda: case.write_text(case.read_text().replace("steps = 100000", "steps = 100001"))))
    return "refused: " + " | ".join(refused)


def listing(directory):
    """Every file of a directory with its size and modification time: what a refused resume must leave alone."""
    return sorted((p.name, p.stat().st_size, p.stat().st_mtime_ns) for p in directory.iterdir())


def change_value(path, variable):
    """Adds 1e-3 to the first value of a variable of a NetCDF file, in place."""
    with netCDF4.Dataset(path, "a") as f:
        v = f[variable]
        first = (0,) * v.ndim
        v[first] = v[first] + 1e-3


def refused_resume(d, args, expected, change, run=None):
    """change() an input, then `scarp ARGS` (or run(ARGS)) must fail with one error line holding `expected`, exit
    status 1 (mpiexec: not 0), the outputs untouched (listing()); the files of d are then put back. Returns the
    error line."""
    saved = {p: p.read_bytes() for p in d.iterdir() if p.is_file()}
    change()
    before = listing(d / args[-1])
    r = run(args) if run else scarp(*args, cwd=d)
    for p, data in saved.items():
        if p.read_bytes() != data:
            p.write_bytes(data)
    errors = [line for line in r.stderr.splitlines() if line.startswith("scarp: error")]
    assert r.returncode == 1 or (run and r.returncode != 0), f"exit status {r.returncode}: {r.stderr[-1500:]}"
    assert len(errors) == 1 and expected in errors[0], f"{len(errors)} error lines: {r.stderr[-1500:]}"
    assert run or r.stderr.count("\n") == 1, r.stderr
    assert listing(d / args[-1]) == before, "a refused resume changed the outputs"
    return errors[0]


CASES = {"single": case_single, "sigterm": case_sigterm, "nested": case_nested, "killed": case_killed,
         "errors": case_errors}


def main():
    global SCARP, DATA
    SCARP, DATA = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    names = sys.argv[3:] or list(CASES)
    print(f"seed {SEED} (SCARP_TEST_SEED={SEED} repeats the kill times)")
    failed = 0
    for name in names:
        with tempfile.TemporaryDirectory(prefix=f"scarp-ckpt-{name}-") as tmp:
            try:
                print(f"{name}: ok: {CASES[name](Path(tmp))}")
            except AssertionError as e:
                failed += 1
                print(f"{name}: FAILED: {e}")
                if os.environ.get("SCARP_KEEP_TEST_DIRS"):
                    kept = shutil.copytree(tmp, tmp + "-kept")
                    print(f"  kept in {kept}")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
