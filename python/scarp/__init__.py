"""scarp from Python: run a case in-process and get its outputs as xarray datasets; draw the usual pictures.

    import scarp
    r = scarp.run("cases/bp01.toml", steps=200)     # frames, maxima, gauges: dicts of xarray.Dataset per grid
    r.summary["max_runup_m"], r.maxima["beach"].max_elevation
    scarp.open_outputs("bp01-output")               # the outputs of a `scarp run` on the command line
    scarp.plot.plot_outputs("bp01-output")          # maps, gauge plots and an animation (also: scarp plot OUTDIR)

docs/python.md is the walkthrough."""
from .results import Result, open_outputs
from .runner import Error, run

__all__ = ["Error", "Result", "open_outputs", "run"]
