#!/usr/bin/python3
"""Classes of bad input, each built here from Cliffs' slope-beach example, end in one clear error.

For every case the program must exit with status 1 within a time limit (no signal, no hang), print exactly one
line on stderr, "scarp: error: ...", holding every expected piece (the file and the line, key, variable or
dimension), and leave no file behind in the working directory (the set of files is the same before and after).
The classes (docs/reliability.md): zero-length dimensions, sizes too large for memory, step counts that do not
fit, NaN/Inf numbers, NUL bytes in file names, truncated classic NetCDF files, fill depths, non-finite sea
states, output names escaping their directory, dates past year 9999, FIFOs and devices as inputs, unusable
outputs found before the run, misleading messages. Then signals: SIGTERM and two quick SIGINTs leave readable
outputs whose frame count is the log's.

Usage: bad_inputs.py SCARP_BINARY DATA_DIR [NAME...]   (registered with CTest in tests/CMakeLists.txt; names
select cases)
"""
import os
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time

import netCDF4
import numpy as np

SCARP = DATA = None
TIME_LIMIT_S = 60
GOOD_CASE = """[run]
steps = 20

[physics]
min_flow_depth_m = 0.003

[[grid]]
file = "slpbeach1D.nc"
time_step_s = 0.03

[initial]
surface_deformation = { file = "solitary.0185_h.nc" }
u_velocity = { file = "solitary.0185_u.nc" }

[output]
directory = "out"
"""
CLIFFS_ARGS = ["cliffs", "--quiet", "out/case", "./", "0", "solitary.0185", "./slpbeach_params.txt"]
RUN_ARGS = ["run", "--quiet", "case.toml"]
CASES = []


def case(function):
    CASES.append(function)
    return function


# ---- Building inputs -----------------------------------------------------------------------------------------

def write_case(d, text=GOOD_CASE, edits=()):
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new, 1)
    with open(os.path.join(d, "case.toml"), "w") as f:
        f.write(text)


def edit_params(d, line_no, text):
    path = os.path.join(d, "slpbeach_params.txt")
    with open(path, "rb") as f:
        lines = f.read().split(b"\n")
    lines[line_no - 1] = text if isinstance(text, bytes) else text.encode()
    with open(path, "wb") as f:
        f.write(b"\n".join(lines))


def cliffs_grid(path, nx, ny, fmt="NETCDF3_CLASSIC", unlimited=None, depth=None, write=True, fill=None):
    """A grid in Cliffs' layout: xxx(xxx), yyy(yyy), bathy(yyy, xxx); `unlimited` names a dimension of 0 records."""
    fmt = "NETCDF4" if unlimited else fmt  # classic files allow only a first unlimited dimension
    with netCDF4.Dataset(path, "w", format=fmt) as f:
        f.createDimension("xxx", None if unlimited == "xxx" else nx)
        f.createDimension("yyy", None if unlimited == "yyy" else ny)
        x = f.createVariable("xxx", "f8", ("xxx",))
        y = f.createVariable("yyy", "f8", ("yyy",))
        x.units = y.units = "meters"
        kwargs = {"fill_value": fill} if fill is not None else {}
        b = f.createVariable("bathy", "f4", ("yyy", "xxx"), **kwargs)
        b.units = "meters"
        if write:
            if unlimited != "xxx":
                x[:] = np.arange(nx, dtype="f8")
            if unlimited != "yyy":
                y[:] = np.arange(ny, dtype="f8")
            if depth is not None:
                b[:] = depth


def sea_state(d, values):
    """h, u, v sea-state files (time, yyy, xxx) on a 6 x 6 lattice with 3 records, and a 4 x 4 target grid."""
    for name in ("sea_h.nc", "sea_u.nc", "sea_v.nc"):
        with netCDF4.Dataset(os.path.join(d, name), "w", format="NETCDF3_CLASSIC") as f:
            for dim, n in (("xxx", 6), ("yyy", 6), ("time", 3)):
                f.createDimension(dim, n)
                f.createVariable(dim, "f8", (dim,))[:] = np.arange(n, dtype="f8") * (10.0 if dim == "time" else 1.0)
            f.createVariable("val", "f4", ("time", "yyy", "xxx"))[:] = values if name == "sea_h.nc" else 0.0
    with netCDF4.Dataset(os.path.join(d, "target.nc"), "w", format="NETCDF3_CLASSIC") as f:
        for dim in ("xxx", "yyy"):
            f.createDimension(dim, 4)
            f.createVariable(dim, "f8", (dim,))[:] = 1.0 + np.arange(4.0)
        f.createVariable("bathy", "f4", ("yyy", "xxx"))[:] = 10.0


def truncate(path, remove_bytes):
    size = os.path.getsize(path)
    os.truncate(path, size - remove_bytes)


# ---- The cases: each returns (arguments, pieces the one error line must hold) --------------------------------

@case
def zero_length_x_in_run(d):
    cliffs_grid(os.path.join(d, "slpbeach1D.nc"), 0, 1, unlimited="xxx")
    return RUN_ARGS, ["slpbeach1D.nc", "'xxx'", "no values"]


@case
def zero_length_y_in_run(d):
    cliffs_grid(os.path.join(d, "slpbeach1D.nc"), 384, 0, unlimited="yyy")
    return RUN_ARGS, ["slpbeach1D.nc", "'yyy'", "no values"]


@case
def zero_length_x_in_cliffs(d):
    cliffs_grid(os.path.join(d, "slpbeach1D.nc"), 0, 1, unlimited="xxx")
    return CLIFFS_ARGS, ["slpbeach1D.nc", "'xxx'", "no values"]


@case
def zero_length_ic_in_cliffs(d):
    with netCDF4.Dataset(os.path.join(d, "solitary.0185_h.nc"), "w", format="NETCDF4") as f:
        for dim, n in (("xxx", None), ("yyy", 1), ("time", 1)):
            f.createDimension(dim, n)
            f.createVariable(dim, "f8", (dim,))
        f.createVariable("ha", "f8", ("time", "yyy", "xxx"))
    return CLIFFS_ARGS, ["solitary.0185_h.nc", "'xxx'", "no values"]


@case
def huge_grid_in_run(d):
    cliffs_grid(os.path.join(d, "slpbeach1D.nc"), 100000, 100000, fmt="NETCDF4")
    return RUN_ARGS, ["slpbeach1D.nc", "'bathy'", "bytes", "memory"]


@case
def huge_grid_in_cliffs(d):
    cliffs_grid(os.path.join(d, "slpbeach1D.nc"), 1000000, 1000000, fmt="NETCDF4")
    return CLIFFS_ARGS, ["slpbeach1D.nc", "'bathy'", "bytes", "memory"]


@case
def duration_overflows_step_count(d):
    write_case(d, edits=[("steps = 20", "duration_s = 1e300")])
    return RUN_ARGS, ["case.toml:2:", "'run.duration_s'", "steps"]


@case
def duration_3e17_overflows_step_count(d):
    write_case(d, edits=[("steps = 20", "duration_s = 3e17")])
    return RUN_ARGS, ["case.toml:2:", "'run.duration_s'", "steps"]


@case
def tiny_time_step_overflows_step_count(d):
    write_case(d, edits=[("steps = 20", "duration_s = 60"), ("time_step_s = 0.03", "time_step_s = 1e-300")])
    return RUN_ARGS, ["case.toml:2:", "'run.duration_s'", "steps"]


@case
def cadence_overflows_step_count(d):
    write_case(d, GOOD_CASE + "\n[output.frames]\nevery_s = 1e300\n")
    return RUN_ARGS, ["case.toml:", "'output.frames.every_s'", "steps"]


@case
def step_count_too_large_in_run(d):
    write_case(d, edits=[("steps = 20", "steps = 9223372036854775807")])
    return RUN_ARGS, ["case.toml:2:", "'run.steps'", "at most"]


@case
def step_count_too_large_in_cliffs(d):
    edit_params(d, 10, "9223372036854775807\ttotal amount of steps")
    return CLIFFS_ARGS, ["slpbeach_params.txt:10", "'total number of steps'", "at most"]


@case
def nan_friction_in_parameter_file(d):
    edit_params(d, 6, "nan\tfriction coefficient")
    return CLIFFS_ARGS, ["slpbeach_params.txt:6", "'friction coefficient'", "finite"]


@case
def nan_wall_depth_in_parameter_file(d):
    edit_params(d, 8, "NaN\tVertical wall")
    return CLIFFS_ARGS, ["slpbeach_params.txt:8", "'wall depth'", "finite"]


@case
def infinite_time_step_in_parameter_file(d):
    edit_params(d, 9, "inf\ttime step")
    return CLIFFS_ARGS, ["slpbeach_params.txt:9", "'time step'", "finite"]


@case
def nan_in_parameter_file_through_convert_cliffs(d):
    edit_params(d, 5, "-nan\tMinimal flow depth")
    return ["convert-cliffs", "-o", "case2.toml"] + CLIFFS_ARGS[2:], ["slpbeach_params.txt:5", "'minimal flow depth'"]


@case
def nul_byte_inside_a_number_in_parameter_file(d):
    edit_params(d, 9, b"0.03\x00junk\ttime step")
    return CLIFFS_ARGS, ["slpbeach_params.txt:9", "'time step'"]


@case
def nan_in_case_file(d):
    write_case(d, GOOD_CASE.replace("min_flow_depth_m = 0.003", "min_flow_depth_m = 0.003\nmanning_n_squared = nan"))
    return RUN_ARGS, ["case.toml:6:", "'physics.manning_n_squared'", "finite"]


@case
def nul_byte_in_case_file_name(d):
    write_case(d, edits=[('file = "slpbeach1D.nc"', 'file = "slpbeach1D.nc\\u0000.txt"')])
    return RUN_ARGS, ["case.toml:8:", "'grid[1].file'", "NUL"]


@case
def nul_byte_in_parameter_file_name(d):
    edit_params(d, 2, b"slpbeach1D.nc\x00.txt")
    return CLIFFS_ARGS, ["slpbeach1D.nc", "NUL"]


@case
def truncated_classic_grid_in_run(d):
    truncate(os.path.join(d, "slpbeach1D.nc"), 100)
    return RUN_ARGS, ["slpbeach1D.nc", "truncated", "bytes"]


@case
def truncated_classic_grid_in_cliffs(d):
    truncate(os.path.join(d, "slpbeach1D.nc"), 4)
    return CLIFFS_ARGS, ["slpbeach1D.nc", "truncated"]


@case
def truncated_classic_initial_field(d):
    truncate(os.path.join(d, "solitary.0185_h.nc"), 300)
    return RUN_ARGS, ["solitary.0185_h.nc", "truncated"]


@case
def damaged_classic_header(d):
    path = os.path.join(d, "slpbeach1D.nc")
    with open(path, "r+b") as f:
        f.seek(16)  # the length of the first dimension's name (after magic, numrecs, tag, count)
        f.write(b"\x7f\xff\xff\xff")
    return CLIFFS_ARGS, ["slpbeach1D.nc", "header is damaged"]


@case
def name_longer_than_nc_max_name(d):
    """netCDF-C opens it and copies the 300-character name into a 257-byte buffer (found by fuzz_cliffs_netcdf)."""
    path = os.path.join(d, "slpbeach1D.nc")
    with open(path, "rb") as f:
        data = f.read()
    assert data[16:20] == b"\x00\x00\x00\x03" and data[20:23] == b"xxx"  # the first name: "xxx", padded to 4
    with open(path, "wb") as f:
        f.write(data[:16] + (300).to_bytes(4, "big") + b"x" * 300 + data[24:])
    return CLIFFS_ARGS, ["slpbeach1D.nc", "header is damaged"]


@case
def fuzz_finding_long_dimension_name(d):
    """A name past NC_MAX_NAME that netCDF-C opened and nc_inq_dimname copied past the buffer (a stack overflow)."""
    shutil.copy(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fuzz", "regressions",
                             "long_dimension_name.nc"), os.path.join(d, "solitary.0185_h.nc"))
    return CLIFFS_ARGS, ["solitary.0185_h.nc", "header is damaged"]


@case
def truncated_record_variable(d):
    sea_state(d, 1.0)
    truncate(os.path.join(d, "sea_h.nc"), 8)
    return ["boundary-from-sea", "sea_h.nc", "target.nc", "bnd"], ["sea_h.nc", "truncated"]


@case
def smooth_depth_refuses_fill_depths(d):
    depth = np.full((4, 5), 10.0, dtype="f4")
    depth[2, 3] = -999.0
    cliffs_grid(os.path.join(d, "filled.nc"), 5, 4, depth=depth, fill=-999.0)
    os.mkdir(os.path.join(d, "sm"))
    return ["smooth-depth", "--quiet", "filled.nc", "sm"], ["filled.nc", "'bathy'", "fill value", "(4, 3)"]


@case
def smooth_depth_refuses_unwritten_depths(d):
    cliffs_grid(os.path.join(d, "unwritten.nc"), 5, 4)  # bathy never written: netCDF's default fill
    os.mkdir(os.path.join(d, "sm"))
    return ["smooth-depth", "--quiet", "unwritten.nc", "sm"], ["unwritten.nc", "'bathy'", "fill value"]


@case
def smooth_depth_name_escaping_outdir(d):
    os.mkdir(os.path.join(d, "sm"))
    return ["smooth-depth", "--quiet", "slpbeach1D.nc", "sm", "--name", "../x.nc"], ["--name", "../x.nc"]


@case
def boundary_from_sea_refuses_inf(d):
    values = np.zeros((3, 6, 6), dtype="f4")
    values[1:, :, :] = 1.0
    values[2, 2, 2] = np.inf
    sea_state(d, values)
    return ["boundary-from-sea", "--quiet", "sea_h.nc", "target.nc", "bnd"], ["sea_h.nc", "'val'", "non-finite"]


@case
def event_start_past_year_9999(d):
    write_case(d, edits=[("steps = 20", "steps = 20\nevent_start = 9999-12-31T23:00:00-05:00")])
    return RUN_ARGS, ["case.toml:3:", "'run.event_start'", "9999"]


def fifo(d, name):
    path = os.path.join(d, name)
    os.remove(path) if os.path.exists(path) else None
    os.mkfifo(path)


@case
def fifo_as_grid_in_run(d):
    fifo(d, "slpbeach1D.nc")
    return RUN_ARGS, ["slpbeach1D.nc", "not a regular file"]


@case
def fifo_as_grid_in_cliffs(d):
    fifo(d, "slpbeach1D.nc")
    return CLIFFS_ARGS, ["slpbeach1D.nc", "not a regular file"]


@case
def fifo_as_parameter_file(d):
    fifo(d, "slpbeach_params.txt")
    return CLIFFS_ARGS, ["slpbeach_params.txt", "not a regular file"]


@case
def fifo_as_case_file(d):
    fifo(d, "case.toml")
    return RUN_ARGS, ["case.toml", "not a regular file"]


@case
def fifo_as_initial_condition_in_cliffs(d):
    fifo(d, "solitary.0185_u.nc")
    return CLIFFS_ARGS, ["solitary.0185_u.nc", "not a regular file"]


@case
def device_as_grid_in_run(d):
    write_case(d, edits=[('file = "slpbeach1D.nc"', 'file = "/dev/zero"')])
    return RUN_ARGS, ["/dev/zero", "not a regular file"]


@case
def output_name_is_a_directory_in_run(d):
    os.makedirs(os.path.join(d, "out", "slpbeach1D_maxima.nc"))
    return RUN_ARGS, ["slpbeach1D_maxima.nc", "directory"]


@case
def output_directory_is_a_file_in_run(d):
    os.rmdir(os.path.join(d, "out"))
    open(os.path.join(d, "out"), "w").close()
    return RUN_ARGS, ["out", "is a file"]


@case
def output_name_is_a_directory_in_cliffs(d):
    os.makedirs(os.path.join(d, "out", "case_maxwave.nc"))
    return CLIFFS_ARGS, ["case_maxwave.nc", "directory"]


@case
def output_directory_missing_in_cliffs(d):
    return CLIFFS_ARGS[:2] + ["nodir/case"] + CLIFFS_ARGS[3:], ["nodir/", "does not exist"]


@case
def read_only_output_directory_in_cliffs(d):
    if os.geteuid() == 0:
        return None  # root writes anywhere: nothing to test
    os.chmod(os.path.join(d, "out"), 0o555)
    return CLIFFS_ARGS, ["out/", "not writable"]


@case
def infinite_time_step_message(d):
    edit_params(d, 9, "1e308\ttime step")
    return CLIFFS_ARGS, ["slpbeach_params.txt: 'time step'", "Courant number", "use a time step <= "]


# ---- Running and checking ------------------------------------------------------------------------------------

def files_under(d):
    out = set()
    for root, dirs, files in os.walk(d):
        for n in dirs + files:
            out.add(os.path.relpath(os.path.join(root, n), d))
    return out


def fresh_inputs(tmp, name):
    d = os.path.join(tmp, name)
    os.makedirs(os.path.join(d, "out"))
    inputs = os.path.join(DATA, "bp01_analytic_beach", "cliffs_inputs")
    for f in ("slpbeach1D.nc", "solitary.0185_h.nc", "solitary.0185_u.nc", "slpbeach_params.txt"):
        shutil.copy(os.path.join(inputs, f), d)
    write_case(d)
    return d


def check_case(tmp, function):
    """'' if the case ends in one clean error; else what went wrong."""
    d = fresh_inputs(tmp, function.__name__)
    made = function(d)
    if made is None:
        return None
    args, pieces = made
    before = files_under(d)
    try:
        p = subprocess.run([SCARP] + args, cwd=d, capture_output=True, timeout=TIME_LIMIT_S)
    except subprocess.TimeoutExpired:
        return f"no answer within {TIME_LIMIT_S} s (a hang)"
    err = p.stderr.decode(errors="replace")
    problems = []
    if p.returncode != 1:
        problems.append(f"exit status {p.returncode}" + (" (a signal)" if p.returncode < 0 else ""))
    if not err.startswith("scarp: error: ") or err.count("\n") != 1:
        problems.append("not one line 'scarp: error: ...'")
    problems += [f"no '{w}' in the message" for w in pieces if w not in err]
    left = sorted(files_under(d) - before)
    if left:
        problems.append(f"left behind: {', '.join(left)}")
    return "; ".join(problems) + (f"\n    stderr: {err.strip()}" if problems else "")


def interrupted_run(tmp, name, signals, gap_s):
    """A long run sent `signals` (gap_s apart) once it has written frames: '' if it ends as an interrupted run."""
    d = fresh_inputs(tmp, name)
    write_case(d, edits=[("steps = 20", "steps = 100000000")])
    with open(os.path.join(d, "case.toml"), "a") as f:
        f.write("\n[output.frames]\nevery_steps = 50\n")
    p = subprocess.Popen([SCARP] + RUN_ARGS, cwd=d, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    time.sleep(3)
    for k, s in enumerate(signals):
        if k:
            time.sleep(gap_s)
        p.send_signal(s)
    try:
        _, err = p.communicate(timeout=TIME_LIMIT_S)
    except subprocess.TimeoutExpired:
        p.kill()
        return "no end after the signal"
    expected = 128 + signals[0]
    if p.returncode != expected:
        return f"exit status {p.returncode}, expected {expected}: {err.decode(errors='replace').strip()}"
    out = os.path.join(d, "out")
    if any(n.endswith(".part") for n in os.listdir(out)):
        return f"temporary files left: {os.listdir(out)}"
    with open(os.path.join(out, "log.txt")) as f:
        frames = sum(1 for line in f if line.startswith("frame "))
    with netCDF4.Dataset(os.path.join(out, "slpbeach1D_frames.nc")) as f:
        records = len(f.dimensions["time"])
    if frames < 2 or records != frames:
        return f"the frames file has {records} records, the log {frames} frames"
    return ""


def main():
    global SCARP, DATA
    SCARP, DATA = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    chosen = set(sys.argv[3:])
    tmp = tempfile.mkdtemp(prefix="scarp_bad_inputs_")
    failures = checked = 0
    try:
        for function in CASES:
            if chosen and function.__name__ not in chosen:
                continue
            problem = check_case(tmp, function)
            if problem is None:
                print(f"skip {function.__name__}")
                continue
            checked += 1
            print(("ok   " if not problem else "FAIL ") + function.__name__ + ("" if not problem else ": " + problem))
            failures += bool(problem)
        for name, signals, gap in (("sigterm", [signal.SIGTERM], 0), ("two_quick_sigints", [signal.SIGINT] * 2, 0.01)):
            if chosen and name not in chosen:
                continue
            problem = interrupted_run(tmp, name, signals, gap)
            checked += 1
            print(("ok   " if not problem else "FAIL ") + name + ("" if not problem else ": " + problem))
            failures += bool(problem)
    finally:
        for root, dirs, _ in os.walk(tmp):
            for n in dirs:
                os.chmod(os.path.join(root, n), stat.S_IRWXU)
        shutil.rmtree(tmp)
    print(f"{checked - failures} of {checked} cases end cleanly")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
