#!/usr/bin/python3
"""BP9's five-grid hierarchy, side by side: the original Cliffs' five stages (OK30 -> OK10 -> OK03 -> AO15m, MB06m,
each a run of its own that reads its parent's feed files) against scarp's one command (`scarp run` of
cases/bp09.toml: the whole tree in one process). Both end at the same model time T (default 600 s).

    perf/bp09_chain.py WORK --cliffs .cliffs-reference/cliffs --scarp build/scarp [--seconds T] [--rounds R]

Prints one CSV line per run: program,round,wall_s (the Cliffs figure is the sum of its five stages, each stage's
time also given), and the medians. Each Cliffs stage runs from its own start (the first feed record above its
still-sea threshold, as Cliffs chooses it) to T: its parameter file is copied with the step count set to that.
The scarp case is cases/bp09.toml with duration_s = T and its paths made absolute. OMP_NUM_THREADS is taken from
the environment, as both programs read it."""
import argparse
import os
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from netCDF4 import Dataset

HERE = Path(__file__).resolve().parent.parent
GRIDS = HERE / "data" / "bp09_okushiri" / "cliffs_grids"
DEFORMATION = HERE / "data" / "bp09_okushiri" / "bottomdefBP9_h.nc"
# (stage title, parent title or None, parameter file) in Cliffs' order
STAGES = [("OK30", None, "paramsOK30s.txt"), ("OK10", "OK30", "paramsOK10s.txt"),
          ("OK03", "OK10", "paramsOK03s.txt"), ("AO15", "OK03", "paramsAO15m.txt"),
          ("MB06", "OK03", "paramsMB06m.txt")]


def param_lines(path):
    """The parameter file's lines and the indices of its time-step and step-count lines (after the nested list)."""
    lines = path.read_text().splitlines(keepends=True)
    nested = int(lines[2].split()[0])
    dt_line = 3 + nested + 5          # grid, master, N, N names, threshold, h_min, friction, topo, wall, dt
    return lines, dt_line, dt_line + 1


def start_time(feed_prefix, threshold):
    """Cliffs' start of a boundary input: the time of the first record whose max |eta| over the four sides reaches
    the threshold (files <prefix>_{west,east,south,north}.nc, vals(tim, uvq, pnt) and time(tim)); None if none."""
    peaks, times = None, None
    for side in ("west", "east", "south", "north"):
        with Dataset(f"{feed_prefix}_{side}.nc") as d:
            peak = np.abs(np.asarray(d.variables["vals"][:], dtype=float)[:, 2, :]).max(axis=1)
            times = np.asarray(d.variables["time"][:], dtype=float)
        peaks = peak if peaks is None else np.maximum(peaks, peak)
    above = np.nonzero(peaks >= threshold)[0]
    return float(times[above[0]]) if len(above) else None


def run_cliffs_chain(cliffs, work, seconds):
    """The five stages; returns {stage: wall s}."""
    work.mkdir(parents=True, exist_ok=True)
    params_dir = work / "params"
    params_dir.mkdir(exist_ok=True)
    for f in GRIDS.glob("*.nc"):
        link = params_dir / f.name
        if not link.exists():
            link.symlink_to(f)
    if not (work / "bottomdefBP9_h.nc").exists():
        (work / "bottomdefBP9_h.nc").symlink_to(DEFORMATION)
    walls = {}
    for title, parent, params in STAGES:
        lines, dt_line, steps_line = param_lines(GRIDS / params)
        dt = float(lines[dt_line].split()[0])
        t0 = 0.0
        if parent:  # the parent wrote <parent>_<grid stem>_<side>.nc
            prefix = work / f"{parent}_{Path(lines[1].split()[0]).stem}"
            threshold = float(lines[3 + int(lines[2].split()[0])].split()[0])
            t0 = start_time(prefix, threshold)
            if t0 is None:
                raise SystemExit(f"{prefix}: the wave never reaches {title} before T")
        steps = max(1, int(round((seconds - t0) / dt)))
        lines[steps_line] = re.sub(r"^\s*\d+", str(steps), lines[steps_line])
        (params_dir / params).write_text("".join(lines))
        cmd = [cliffs, str(work / title), str(work) + "/", parent or "0", "bottomdefBP9", str(params_dir / params)]
        t = time.time()
        res = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, cwd=work)
        walls[title] = time.time() - t
        if res.returncode != 0:
            raise SystemExit(f"{' '.join(cmd)} failed:\n{res.stdout[-2000:]}")
    return walls


def run_scarp(scarp, work, seconds):
    work.mkdir(parents=True, exist_ok=True)
    case = (HERE / "cases" / "bp09.toml").read_text()
    case = re.sub(r"(?m)^duration_s\s*=.*$", f"duration_s = {seconds}", case)
    case = case.replace('"../data/', f'"{HERE}/data/')
    path = work / "bp09_short.toml"
    path.write_text(case)
    cmd = [scarp, "run", "--quiet", "--out", str(work / "out"), str(path)]
    t = time.time()
    res = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.time() - t
    if res.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{res.stdout[-2000:]}")
    return wall


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("work", type=Path)
    ap.add_argument("--cliffs", required=True)
    ap.add_argument("--scarp", required=True)
    ap.add_argument("--seconds", type=float, default=600.0)
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    rows = {"cliffs": [], "scarp": []}
    print("program,round,wall_s,stages")
    for r in range(1, a.rounds + 1):
        stages = run_cliffs_chain(os.path.abspath(a.cliffs), a.work / f"cliffs{r}", a.seconds)
        total = sum(stages.values())
        rows["cliffs"].append(total)
        print(f"cliffs,{r},{total:.2f},{' '.join(f'{k}={v:.2f}' for k, v in stages.items())}", flush=True)
        wall = run_scarp(os.path.abspath(a.scarp), a.work / f"scarp{r}", a.seconds)
        rows["scarp"].append(wall)
        print(f"scarp,{r},{wall:.2f},one command", flush=True)
    mc, ms = statistics.median(rows["cliffs"]), statistics.median(rows["scarp"])
    print(f"# medians: cliffs {mc:.2f} s, scarp {ms:.2f} s, ratio {mc / ms:.2f}")


if __name__ == "__main__":
    sys.exit(main())
