#!/usr/bin/python3
"""Checkpoints and --resume in MPI runs (docs/reliability.md "Checkpoints and resume", docs/mpi.md): a run on N ranks
killed with SIGKILL (every rank) at a random moment after a checkpoint, or stopped by SIGTERM (to mpiexec, which
passes it on), is resumed with `mpiexec -n M scarp run --resume OUTDIR`, M the same as N or not; every variable of
every output file must then equal an uninterrupted one-process run's bit for bit (perf/compare_outputs.py), with no
file left besides the outputs. The first checkpoint of a run on 2 ranks must be the one-process run's file: the
same variables with the same values, the same attributes (wall-clock figures and the log's length aside).

  beach2d  the 2-D basin of tests/mpi/run_equal.py (moving wet/dry fronts across the cuts, gauges), 16000 steps of 1/32 s
           (64000 of 1/128 s for the SIGTERM runs):
           1 process killed -> resumed on 2 ranks; the first checkpoint files of 1 process and of 2 ranks compared;
           2 ranks killed -> 3 ranks; 2 ranks stopped by SIGTERM -> 1 process; 3 ranks stopped by SIGTERM -> 2
  errors   a run stopped on 2 ranks, resumed on 3 with a changed input file (the initial surface), a changed case,
           a damaged checkpoint: one error line each, the job failed, the outputs untouched; then
           resumed with all put back
  nested   the three-grid nest of tests/regression/checkpoint_resume.py (time steps 1, 0.3, 0.2 s): 2 ranks
           killed -> resumed on 3 ranks, killed again -> resumed on 1 process

Usage: checkpoint_resume.py SCARP_BINARY REPO_DIR CASE   (SCARP_TEST_SEED=N repeats the kill times)
"""
import importlib.util
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import netCDF4

from run_equal import beach2d_case  # noqa: E402  (this directory is the script's)

# The one-process test (tests/regression/checkpoint_resume.py, of the same file name): its nest, comparison and seed.
_spec = importlib.util.spec_from_file_location(
    "single_checkpoint_resume", Path(__file__).resolve().parents[1] / "regression" / "checkpoint_resume.py")
single = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(single)

SCARP, REPO = str(Path(sys.argv[1]).resolve()), Path(sys.argv[2]).resolve()
single.SCARP, single.DATA = SCARP, str(REPO / "data")
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
MPIEXEC = shutil.which("mpiexec") or shutil.which("mpirun")
# The only attributes a checkpoint on N ranks may hold differently: wall-clock seconds, and the log's length (an MPI
# run's log has a line per grid with its block layout).
WALL_CLOCK = {"loop_seconds", "feed_seconds", "step_seconds", "log_bytes"}


def command(n, args):
    """scarp ARGS on n ranks (n = 1: the program alone, without mpiexec)."""
    return ([MPIEXEC, "--oversubscribe", "-n", str(n)] if n > 1 else []) + [SCARP] + args


def children(pid):
    try:
        return [int(c) for c in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]
    except OSError:
        return []


def kill_job(p, n):
    """SIGKILL to every rank of the job this test started (mpiexec's children), then to mpiexec itself."""
    for pid in children(p.pid) if n > 1 else []:
        os.kill(pid, signal.SIGKILL)
    p.kill()
    p.wait(timeout=60)


def stop_after_checkpoint(d, n, args, out, how, keep_first=None):
    """Starts ARGS on n ranks, waits for a checkpoint newer than any before (hard-linked to keep_first if given: the
    run replaces it later), then for 1 or 2 more (these runs take a second or two: a random wait measured in wall
    time could outlast them), sleeps a random part of the last interval between two, then SIGKILLs every rank or
    sends SIGTERM to the job. Returns the exit status."""
    ckpt = d / out / "checkpoint.nc"
    p = subprocess.Popen(command(n, args), cwd=d, env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         text=True)

    def newer(than):
        while p.poll() is None and (not ckpt.exists() or ckpt.stat().st_mtime_ns == than):
            time.sleep(0.001)
        return ckpt.stat().st_mtime_ns if ckpt.exists() else None

    seen = newer(ckpt.stat().st_mtime_ns if ckpt.exists() else None)
    if keep_first and seen:
        os.link(ckpt, keep_first)
    interval = 0.0
    for _ in range(single.RNG.randint(1, 2)):
        start = time.monotonic()
        seen = newer(seen)
        interval = time.monotonic() - start
    delay = single.RNG.uniform(0, interval / 2)
    time.sleep(delay)
    if p.poll() is not None:
        if p.returncode == 0:
            raise EndedFirst(f"{n} ranks: the run ended before it was stopped ({delay:.3f} s after a checkpoint)")
        raise AssertionError(f"{n} ranks: the run failed: exit {p.returncode} {p.stderr.read()[-1500:]}")
    if how == "kill":
        kill_job(p, n)
    else:
        p.send_signal(signal.SIGTERM)
        p.wait(timeout=120)
        if "interrupted (SIGTERM)" not in (d / out / "log.txt").read_text():  # it ended as the signal came
            raise EndedFirst(f"{n} ranks: the run ended before SIGTERM reached it")
    return p.returncode


class EndedFirst(Exception):
    """The run ended before it could be stopped (a slow moment of a shared machine): the chain is run again."""


def resume(d, n, out):
    r = subprocess.run(command(n, ["run", "--quiet", "--resume", out]), cwd=d, env=ENV, capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, f"resume on {n} ranks failed: {r.returncode} {r.stderr[-1500:]}"
    assert "resumed at root step" in r.stdout, r.stdout


def chain(d, runs, out, first_checkpoint=None):
    """runs: (ranks, "kill" | "term") for each stopped run, the first with case.toml, the next ones resuming, and
    last (ranks, None), the resume that ends. Returns its description. Run again (up to 3 times in all) if a run ended
    before it was stopped."""
    for attempt in range(3):
        try:
            return chain_once(d, runs, out, first_checkpoint)
        except EndedFirst as e:
            print(f"  again: {e}")
            shutil.rmtree(d / out, ignore_errors=True)
            if first_checkpoint:
                first_checkpoint.unlink(missing_ok=True)
    raise AssertionError(f"{out}: every run ended before it was stopped")


def chain_once(d, runs, out, first_checkpoint):
    args = ["run", "--quiet", "--out", out, "case.toml"]
    for k, (n, how) in enumerate(runs[:-1]):
        status = stop_after_checkpoint(d, n, args, out, how, first_checkpoint if k == 0 else None)
        if how == "kill":
            assert status == -signal.SIGKILL, f"{n} ranks, SIGKILL: exit status {status}"
        else:  # SIGTERM: the ranks write the checkpoint and commit their outputs
            assert status != 0, f"{n} ranks, SIGTERM: exit status 0"
            assert (d / out / "checkpoint.nc").exists(), f"{n} ranks: SIGTERM left no checkpoint (exit status {status})"
            assert not list((d / out).glob("*.part")), "SIGTERM left .part files"
        args = ["run", "--quiet", "--resume", out]
    resume(d, runs[-1][0], out)
    files = single.assert_same_outputs(d, out)
    log = (d / out / "log.txt").read_text()
    assert log.count("resumed at step") == len(runs) - 1, log
    steps = " -> ".join(f"{n} rank{'s' if n > 1 else ''}" + (f" ({how})" if how else "") for n, how in runs)
    return f"{steps}: {files} files identical to the one-process run"


def same_checkpoints(a, b):
    """Two checkpoint files: the same variables (bit for bit) and attributes, wall-clock seconds aside."""
    problems = single.compare(a, b)
    with netCDF4.Dataset(a) as A, netCDF4.Dataset(b) as B:
        for va, vb in [(A, B)] + [(A[v], B[v]) for v in A.variables if v in B.variables]:
            name = getattr(va, "name", "global")
            na, nb = set(va.ncattrs()) - WALL_CLOCK, set(vb.ncattrs()) - WALL_CLOCK
            if na != nb:
                problems.append(f"{name}: attributes {sorted(na ^ nb)} in one file only")
            for att in sorted(na & nb):
                x, y = va.getncattr(att), vb.getncattr(att)
                if str(x) != str(y):
                    problems.append(f"{name}:{att} = {x} and {y}")
    assert not problems, f"{a.name} and {b.name}: {'; '.join(problems)}"
    with netCDF4.Dataset(a) as A:
        return f"steps {int(A['grid0'].steps)}, {len(A.variables)} variables"


# The basin's run: 500 s of model time (run_equal runs 600 s in 4 s steps; its island blows up later) in steps of
# 1/32 s (16000 steps), 10 checkpoints, frames and maxima as often as before in model time. The runs stopped by
# SIGTERM take steps of 1/128 s (64000 steps, 4 times as long): OpenMPI's mpiexec (4.1) passes a SIGTERM on only
# after a second (SIGCONT to the ranks, 1 s, SIGTERM, 1 s, SIGKILL: `odls_base_sigkill_timeout`), and the
# 16000-step run takes about a second on an idle Zen 3 (every SIGTERM came after its end there).
BASIN_STEPS_PER_S = {"kill": 32, "term": 128}


def basin_case(d, steps_per_s):
    """The basin's files in d: the grid, reference.toml (no checkpoints) and case.toml (10 checkpoints)."""
    steps = 500 * steps_per_s
    text = beach2d_case(d, steps).replace("time_step_s = 4.0", f"time_step_s = {1 / steps_per_s}")
    text = text.replace("every_steps = 25", f"every_steps = {100 * steps_per_s}")
    text = text.replace("every_steps = 50", f"every_steps = {200 * steps_per_s}")
    (d / "reference.toml").write_text(text.replace("{checkpoints}", ""))
    checkpoints = steps // 10 - 3  # not a divisor of the frame and maxima periods
    (d / "case.toml").write_text(text.replace("{checkpoints}", f"checkpoint_every_steps = {checkpoints}"))
    single.reference_run(d)
    return text


def case_beach2d(d):
    basin_case(d, BASIN_STEPS_PER_S["kill"])
    done = [chain(d, [(1, "kill"), (2, None)], "out12", d / "first_np1.nc")]
    try:  # only its first checkpoint is wanted
        stop_after_checkpoint(d, 2, ["run", "--quiet", "--out", "first2", "case.toml"], "first2", "kill",
                              d / "first_np2.nc")
    except EndedFirst:
        pass
    done.append("first checkpoints of 1 process and 2 ranks the same: " +
                same_checkpoints(d / "first_np1.nc", d / "first_np2.nc"))
    done.append(chain(d, [(2, "kill"), (3, None)], "out23"))
    # SIGTERM: a checkpoint at the stop, later in the run than a kill's (the maxima of every block then matter)
    term = d / "term"
    term.mkdir()
    basin_case(term, BASIN_STEPS_PER_S["term"])
    done += [chain(term, [(2, "term"), (1, None)], "out21"), chain(term, [(3, "term"), (2, None)], "out32")]
    return "; ".join(done)


def case_errors(d):
    """Refused resumes on 3 ranks of a run stopped on 2: one error line (rank 0's), a failed job, the outputs
    untouched; then the resume with everything put back, the one-process run's bits."""
    text = basin_case(d, BASIN_STEPS_PER_S["term"])
    for attempt in range(3):
        try:
            status = stop_after_checkpoint(d, 2, ["run", "--quiet", "--out", "out", "case.toml"], "out", "term")
            break
        except EndedFirst as e:
            print(f"  again: {e}")
            shutil.rmtree(d / "out")
    else:
        raise AssertionError("every run ended before SIGTERM")
    assert status != 0 and (d / "out" / "checkpoint.nc").exists(), f"SIGTERM: exit status {status}, no checkpoint?"
    on3 = lambda args: subprocess.run(command(3, args), cwd=d, env=ENV, capture_output=True, text=True, timeout=300)
    args = ["run", "--quiet", "--resume", "out"]
    ckpt = d / "out" / "checkpoint.nc"
    refused = [
        # the initial surface (the grid file's eta0: the depths stay, only the file's hash tells)
        single.refused_resume(d, args, "basin.nc: changed since", lambda: single.change_value(d / "basin.nc", "eta0"),
                              on3),
        single.refused_resume(d, args, "case.toml: differs from the case file",
                              lambda: (d / "case.toml").write_text(text.replace("{checkpoints}", "")), on3)]
    saved = ckpt.read_bytes()
    try:  # a checkpoint cut short (refused_resume puts back the files of d only)
        refused.append(single.refused_resume(d, args, "checkpoint.nc", lambda: ckpt.write_bytes(saved[:4000]),
                                             on3))
    finally:
        ckpt.write_bytes(saved)
    resume(d, 3, "out")
    return f"refused: {' | '.join(refused)}; then resumed: {single.assert_same_outputs(d, 'out')} files identical"


def case_nested(d):
    single.write_nest_inputs(d)
    single.write_cases(d, single.NEST_CASE, 3000, 211)
    single.reference_run(d)
    return chain(d, [(2, "kill"), (3, "kill"), (1, None)], "out")


def main():
    name = sys.argv[3]
    print(f"seed {single.SEED} (SCARP_TEST_SEED={single.SEED} repeats the kill times)")
    with tempfile.TemporaryDirectory(prefix=f"scarp-mpi-ckpt-{name}-") as tmp:
        try:
            print(f"{name}: ok: {globals()[f'case_{name}'](Path(tmp))}")
        except AssertionError as e:
            print(f"{name}: FAILED: {e}")
            if os.environ.get("SCARP_KEEP_TEST_DIRS"):
                print(f"  kept in {shutil.copytree(tmp, tmp + '-kept')}")
            sys.exit(1)


if __name__ == "__main__":
    main()
