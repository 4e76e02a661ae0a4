"""The observed series a case names for its gauges ([[gauge]] observations, docs/case-file.md), for the gauge plots.

    [[gauge]]
    name = "Iwanai"
    observations = { file = "../data/bp09_okushiri/FieldData_Iwanai.csv", time_scale_s = 60 }

The file is text: lines of numbers separated by commas, tabs or blanks (lines that do not start with a number,
such as headers, are skipped); time_column and value_column (1-based, default 1 and 2) hold the time and the
water level, multiplied by time_scale_s (to seconds after the event start) and value_scale_m (to metres)."""
import os
import re
import warnings

import numpy as np

try:
    import tomllib
except ImportError:  # Python < 3.11: no observations drawn
    tomllib = None

_NUMBER = re.compile(r"^\s*[-+]?(\d|\.\d)")


def read_series(path, time_column=1, value_column=2, time_scale_s=1.0, value_scale_m=1.0):
    """(t in s, eta in m) of an observations file; NaN where a value is not a number."""
    times, values = [], []
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            if not _NUMBER.match(line):
                continue
            fields = [x for x in re.split(r"[,\s]+", line.strip()) if x]
            if len(fields) < max(time_column, value_column):
                continue
            times.append(_number(fields[time_column - 1]))
            values.append(_number(fields[value_column - 1]))
    return np.array(times) * time_scale_s, np.array(values) * value_scale_m


def _number(text):
    try:
        return float(text)
    except ValueError:
        return np.nan


def case_observations(case_file, grid, directory):
    """{gauge name: (t_s, eta_m)} of the gauges of `grid` whose [[gauge]] table names observations, in the case
    file `case_file` (as the run was given it: relative to the directory the run started in). {} when the case
    names none; a warning when the case file cannot be found or read."""
    if not case_file or tomllib is None or case_file.startswith("<"):
        return {}
    if not os.path.exists(case_file):
        warnings.warn(f"{directory}: the case file {case_file} is not found from here: the gauge plots show no "
                      "observations (run scarp plot from where the run started)")
        return {}
    with open(case_file, "rb") as f:
        case = tomllib.load(f)
    root = case.get("grid", [{}])[0].get("name") or os.path.splitext(os.path.basename(case["grid"][0]["file"]))[0]
    found = {}
    for k, gauge in enumerate(case.get("gauge", []), 1):
        spec = gauge.get("observations")
        if not spec or gauge.get("grid", root) != grid:
            continue
        options = {key: spec[key] for key in ("time_column", "value_column", "time_scale_s", "value_scale_m")
                   if key in spec}
        path = os.path.join(os.path.dirname(case_file), spec["file"])
        found[gauge.get("name", f"gauge{k}")] = read_series(path, **options)
    return found
