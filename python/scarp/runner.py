"""scarp.run: a case run by the engine in this process (the module scarp._engine, the same code as `scarp run`)."""
import os
import shutil
import tempfile
import warnings

import sys

# The engine of an MPI build links netCDF-C's MPI build and parallel HDF5; netCDF4 (imported by xarray) loads the
# serial ones, whose functions have the same names. RTLD_DEEPBIND makes the engine and its libraries find their
# own first, whichever was imported before.
_flags = sys.getdlopenflags()
sys.setdlopenflags(_flags | getattr(os, "RTLD_DEEPBIND", 0))
try:
    from . import _engine
finally:
    sys.setdlopenflags(_flags)
from .results import open_outputs  # noqa: E402

Error = _engine.Error
Error.__doc__ = ("Bad input or a failed run: the message is the command line's error line without 'scarp: error: ' "
                 "(the file, the line where there is one, the key, what is wrong).")

# How a case given as a dict is named in error messages (its relative paths are relative to the current directory).
DICT_CASE_NAME = "<case dict>"


def run(case, out=None, backend="openmp", progress=True, device="", **overrides):
    """Runs a case and returns its Result (frames, maxima, gauges, summary, log).

    case: a case file (docs/case-file.md), or a dict with its structure. out: the output directory; None keeps
    the outputs in memory only (written to a temporary directory, loaded, removed). backend: openmp, kokkos or
    opencl; device: the OpenCL device. progress: a progress bar (tqdm if installed, else the command line's line
    on stderr). overrides: case keys put over the case's, validated as the case file is (steps=200,
    physics={"manning_n_squared": 0}, output={"frames": {"every_steps": 10}}); the keys of [run] may be given at
    the top level, and a key replaces its alternative (steps / duration_s, every_steps / every_s).

    Ctrl-C stops the run after the current step, as on the command line: the outputs written so far are returned
    (summary["interrupted"] is True) and a warning says so. Bad input raises scarp.Error before any file exists."""
    if isinstance(case, dict):
        case_path, table = DICT_CASE_NAME, case
    elif isinstance(case, (str, os.PathLike)):
        case_path, table = os.fspath(case), None
    else:
        raise TypeError(f"case must be a case file or a dict, not {type(case).__name__}")
    directory = tempfile.mkdtemp(prefix="scarp-run-") if out is None else os.fspath(out)
    bar, callback = _progress_bar() if progress else (None, None)
    try:
        summary = _engine.run(case_path, table, overrides, directory, backend, device,
                              quiet=not progress or bar is not None, progress=callback)
        result = open_outputs(directory, summary=summary)
        if out is None:
            result.load()
            result.directory = None
    finally:
        if bar is not None:
            bar.close()
        if out is None:
            shutil.rmtree(directory, ignore_errors=True)
    if summary["interrupted"]:
        warnings.warn(f"scarp.run: interrupted at t = {summary['t_end_s']:g} s after {summary['steps']} steps: the "
                      "outputs hold the run so far", RuntimeWarning, stacklevel=2)
    return result


def _progress_bar():
    """A tqdm bar and the engine's callback that moves it; (None, None) without tqdm (the engine's line then).
    The bar appears at the first call, once the case has been read."""
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None, None

    class Bar:
        bar = None

        def __call__(self, step, steps, t):
            if self.bar is None:
                self.bar = tqdm(total=steps, desc="scarp run", unit="step", dynamic_ncols=True)
            self.bar.n = step
            self.bar.set_postfix_str(f"t = {t:.6g} s", refresh=False)
            self.bar.refresh()

        def close(self):
            if self.bar is not None:
                self.bar.close()

    bar = Bar()
    return bar, bar
