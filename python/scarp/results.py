"""The outputs of a run as xarray datasets, per grid: Result and open_outputs."""
import os
import re

import xarray as xr

# The files of one grid: <grid>_frames.nc, <grid>_maxima.nc, <grid>_gauges.nc (README, `scarp run`).
KINDS = ("frames", "maxima", "gauges")


class Result:
    """What a run wrote. frames, maxima, gauges: dicts grid name -> xarray.Dataset (a grid without gauges has no
    gauges entry), in the case's grid order (the root first); summary: a dict (wall_seconds,
    node_steps_per_second, max_runup_m, t_end_s, interrupted, grids: per grid its steps, runup and water volumes
    at the start and the end, ...); log: the text of log.txt; directory: where the files are (None: in memory)."""

    def __init__(self, frames, maxima, gauges, summary, log, directory):
        self.frames, self.maxima, self.gauges = frames, maxima, gauges
        self.summary, self.log, self.directory = summary, log, directory

    @property
    def grids(self):
        """The grid names, the root first."""
        return list(self.maxima)

    @property
    def interrupted(self):
        return bool(self.summary.get("interrupted"))

    def datasets(self):
        for kind in KINDS:
            yield from getattr(self, kind).values()

    def load(self):
        """Reads every dataset into memory and closes its file."""
        for kind in KINDS:
            table = getattr(self, kind)
            for name, ds in table.items():
                table[name] = ds.load()
                ds.close()
        return self

    def close(self):
        for ds in self.datasets():
            ds.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        s = self.summary
        lines = [f"scarp Result: {s.get('case', '')}" + (f": {s['title']}" if s.get("title") else "")]
        for g in s.get("grids", []):
            line = f"  grid '{g['name']}': {g['nx']} x {g['ny']} nodes"
            if "steps" in g:
                line += f", {g['steps']} steps, max runup {g['max_runup_m']:.4f} m"
            if g.get("volume_start"):
                line += f", water volume change {(g['volume_end'] - g['volume_start']) / g['volume_start']:.2e}"
            lines.append(line)
        if "wall_seconds" in s:
            lines.append(f"  {s['wall_seconds']:.2f} s in the time loop, {s['node_steps_per_second']:.3g} node-steps/s"
                         + (" (interrupted)" if self.interrupted else ""))
        lines.append(f"  outputs: {self.directory or 'in memory'}")
        return "\n".join(lines)


def grid_names(directory):
    """The grids of an output directory, in the log's order (the root first), else by name."""
    found = sorted(f[: -len("_maxima.nc")] for f in os.listdir(directory) if f.endswith("_maxima.nc"))
    log = os.path.join(directory, "log.txt")
    if os.path.exists(log):
        with open(log) as f:
            ordered = re.findall(r"^grid '(.+?)': ", f.read(), re.M)
        return [g for g in dict.fromkeys(ordered) if g in found] + [g for g in found if g not in ordered]
    return found


def summary_from_log(log):
    """The figures of a summary that a command-line run's log holds (log.txt, written by `scarp run`)."""
    summary = {"grids": []}
    end = re.search(r"^end at t = (\S+) s after (\d+) steps; (\S+) s in the time loop, (\S+) node-steps/s", log, re.M)
    if end:
        summary.update(t_end_s=float(end[1]), steps=int(end[2]), wall_seconds=float(end[3]),
                       node_steps_per_second=float(end[4]))
    summary["interrupted"] = bool(re.search(r"^interrupted \(", log, re.M))
    case = re.search(r"^case (.+?)(?:: (.*))?$", log, re.M)
    if case:
        summary.update(case=case[1], title=case[2] or "")
    for m in re.finditer(r"^grid '(.+?)': \S+ \((\d+) x (\d+) nodes", log, re.M):
        summary["grids"].append({"name": m[1], "nx": int(m[2]), "ny": int(m[3])})
    grid = {g["name"]: g for g in summary["grids"]}
    only = summary["grids"][0]["name"] if len(grid) == 1 else None
    for m in re.finditer(r"^(?:grid '(.+?)': )?max runup (\S+) m", log, re.M):
        if m[1] or only:
            grid[m[1] or only]["max_runup_m"] = float(m[2])
    for m in re.finditer(r"^(?:grid '(.+?)': )?water volume (\S+) at start, (\S+) at end", log, re.M):
        if m[1] or only:
            grid[m[1] or only].update(volume_start=float(m[2]), volume_end=float(m[3]))
    runups = [g["max_runup_m"] for g in summary["grids"] if "max_runup_m" in g]
    if runups:
        summary["max_runup_m"] = max(runups)
    return summary


def open_outputs(directory, summary=None):
    """The outputs of a run in `directory` (scarp.run's, or a `scarp run` on the command line) as a Result of
    lazily opened xarray datasets. Without `summary`, the summary is read from its log."""
    directory = os.fspath(directory)
    if not os.path.isdir(directory):
        raise FileNotFoundError(f"{directory}: no such output directory")
    tables = {kind: {} for kind in KINDS}
    for name in grid_names(directory):
        for kind in KINDS:
            path = os.path.join(directory, f"{name}_{kind}.nc")
            if os.path.exists(path):
                tables[kind][name] = xr.open_dataset(path)
    log_path = os.path.join(directory, "log.txt")
    log = ""
    if os.path.exists(log_path):
        with open(log_path) as f:
            log = f.read()
    if summary is None:
        summary = summary_from_log(log)
    return Result(tables["frames"], tables["maxima"], tables["gauges"], summary, log, directory)
