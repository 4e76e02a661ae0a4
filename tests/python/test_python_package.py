#!/usr/bin/python3
"""The Python package scarp (python/, docs/python.md): scarp.run in-process gives the same bits as `scarp run`,
its overrides are checked by the case-file reader with the same messages, Ctrl-C leaves readable outputs, and
`scarp plot` draws real pictures whose colours are the data's.

Cases: BP1 (cases/bp01.toml, one row of 384 nodes) and a small 2-D basin made here (40 x 30 nodes of 200 m, a
beach on the east side that floods, an island, a Gaussian hump of water, two gauges).

Usage: test_python_package.py SCARP_BINARY PYTHON_DIR PROJECT_DIR   (CTest, tests/CMakeLists.txt: label python)
"""
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import textwrap
import time
import unittest
import warnings

import netCDF4
import numpy as np

SCARP = PYTHON_DIR = PROJECT = None
scarp = plot = None


def compare_dirs(a, b):
    """perf/compare_outputs.py's bitwise comparison of every .nc file of two directories: the problems found."""
    sys.path.insert(0, os.path.join(PROJECT, "perf"))
    import compare_outputs
    problems = []
    names = sorted(f for f in os.listdir(a) if f.endswith(".nc"))
    if names != sorted(f for f in os.listdir(b) if f.endswith(".nc")):
        return [f"different files: {names} / {sorted(os.listdir(b))}"]
    for name in names:
        problems += [f"{name}: {p}" for p in compare_outputs.compare(os.path.join(a, name), os.path.join(b, name))]
    return problems


def cli(*args, cwd=None):
    return subprocess.run([SCARP, *args], cwd=cwd, capture_output=True, text=True)


def make_basin(directory):
    """The 2-D case: basin.nc (depth), hump.nc (initial surface), basin.toml. Returns the case path."""
    x = np.arange(40) * 200.0
    y = np.arange(30) * 200.0
    X, Y = np.meshgrid(x, y)
    depth = 40.0 - 40.0 * np.clip((X - 4000.0) / 3000.0, 0, None)  # flat, then a beach: land from x = 7000 m
    depth -= 45.0 * np.exp(-((X - 3000.0) ** 2 + (Y - 4200.0) ** 2) / (2 * 500.0 ** 2))  # an island
    hump = 2.0 * np.exp(-((X - 2000.0) ** 2 + (Y - 2500.0) ** 2) / (2 * 500.0 ** 2))
    for name, var, values, attrs in (("basin.nc", "depth", depth, {"standard_name": "sea_floor_depth_below_geoid"}),
                                     ("hump.nc", "eta", hump, {"standard_name": "sea_surface_height_above_geoid"})):
        with netCDF4.Dataset(os.path.join(directory, name), "w") as nc:
            nc.createDimension("x", x.size)
            nc.createDimension("y", y.size)
            for c, v in (("x", x), ("y", y)):
                nc.createVariable(c, "f8", (c,))[:] = v
                nc[c].units = "m"
            nc.createVariable(var, "f8", ("y", "x"))[:] = values
            nc[var].units = "m"
            nc[var].setncatts(attrs)
    case = os.path.join(directory, "basin.toml")
    with open(case, "w") as f:
        f.write(textwrap.dedent("""\
            title = "a basin with a beach and an island"
            [run]
            steps = 400
            [physics]
            min_flow_depth_m = 0.01
            manning_n_squared = 0.0004
            [[grid]]
            name = "basin"
            file = "basin.nc"
            time_step_s = 1.5
            [initial]
            surface_deformation = { file = "hump.nc", variable = "eta" }
            [output.frames]
            every_steps = 20
            [output.maxima]
            arrival_threshold_m = 0.02
            [[gauge]]
            name = "offshore"
            x = 2500
            y = 2000
            [[gauge]]
            name = "beach"
            x = 7000
            y = 2500
            """))
    return case


class Run(unittest.TestCase):
    """scarp.run against `scarp run`, overrides, errors, Ctrl-C, open_outputs."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="scarp_py_package_")
        cls.bp01 = os.path.join(PROJECT, "cases", "bp01.toml")
        cls.basin = make_basin(cls.tmp)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def dir(self, name):
        return os.path.join(self.tmp, name)

    def test_run_is_bitwise_the_command_line(self):
        for case in (self.bp01, self.basin):
            stem = os.path.basename(case)
            r = cli("run", "--quiet", "--out", self.dir(stem + "-cli"), case)
            self.assertEqual(r.returncode, 0, r.stderr)
            result = scarp.run(case, out=self.dir(stem + "-py"), progress=False)
            self.assertEqual(compare_dirs(self.dir(stem + "-cli"), self.dir(stem + "-py")), [], case)
            result.close()

    def test_overrides_are_the_case_file_edited(self):
        # steps=300 replaces [run] steps; output.frames.every_steps replaces the case's every_s.
        with open(self.bp01) as f:
            text = f.read()
        text = text.replace("steps = 2000", "steps = 300").replace("every_s = 0.09", "every_steps = 7")
        text = text.replace('"../data/', '"' + os.path.join(PROJECT, "data") + "/")
        edited = self.dir("bp01-edited.toml")
        with open(edited, "w") as f:
            f.write(text)
        self.assertEqual(cli("run", "--quiet", "--out", self.dir("edited-cli"), edited).returncode, 0)
        r = scarp.run(self.bp01, out=self.dir("edited-py"), progress=False, steps=300,
                      output={"frames": {"every_steps": 7}})
        self.assertEqual(r.summary["steps"], 300)
        self.assertEqual(r.frames["beach"].sizes["time"], 300 // 7 + 1)
        self.assertEqual(compare_dirs(self.dir("edited-cli"), self.dir("edited-py")), [])
        r.close()
        # duration_s replaces the case's steps (its alternative); [run] keys may be given in their table too
        r = scarp.run(self.bp01, progress=False, duration_s=3.0, output={"frames": {"every_s": 0.3}})
        self.assertEqual((r.summary["steps"], r.frames["beach"].sizes["time"]), (100, 11))
        r = scarp.run(self.bp01, progress=False, run={"steps": 10})
        self.assertEqual(r.summary["steps"], 10)

    def test_result_in_memory(self):
        r = scarp.run(self.basin, progress=False, steps=60, physics={"manning_n_squared": 0})
        self.assertIsNone(r.directory)
        self.assertEqual(list(r.maxima), ["basin"])
        self.assertEqual(list(r.gauges), ["basin"])
        self.assertEqual(r.frames["basin"].eta.shape, (4, 30, 40))  # frames at steps 0, 20, 40, 60
        self.assertEqual(list(r.gauges["basin"].station_name.values), ["offshore", "beach"])
        s = r.summary
        self.assertEqual(s["steps"], 60)
        self.assertGreater(s["wall_seconds"], 0)
        self.assertGreater(s["node_steps_per_second"], 0)
        g = s["grids"][0]
        # the mass balance of the summary is the frames' water_volume at the start and at the end
        self.assertEqual(g["volume_start"], float(r.frames["basin"].water_volume[0]))
        self.assertEqual(g["volume_end"], float(r.frames["basin"].water_volume[-1]))
        # the runup is the highest maximum elevation on flooded land
        # the runup is the highest maximum elevation on flooded land, else the highest water level
        flooded = r.maxima["basin"].max_inundation_depth.notnull() & (r.maxima["basin"].depth <= 0)
        self.assertEqual(g["land_flooded"], bool(flooded.any()))
        highest = r.maxima["basin"].max_elevation.where(flooded if g["land_flooded"] else True).max()
        self.assertAlmostEqual(s["max_runup_m"], float(highest), 6)
        self.assertIn("manning_n_squared 0", r.log)
        self.assertIn("grid 'basin'", repr(r))

    def test_case_as_a_dict(self):
        case = {"run": {"steps": 30}, "physics": {"min_flow_depth_m": 0.01},
                "grid": [{"name": "basin", "file": os.path.join(self.tmp, "basin.nc"), "time_step_s": 1.5}],
                "initial": {"surface_deformation": {"file": os.path.join(self.tmp, "hump.nc"), "variable": "eta"}},
                "gauge": [{"name": "offshore", "x": 2500, "y": 2000}]}
        r = scarp.run(case, out=self.dir("dict-py"), progress=False)
        text = "[run]\nsteps = 30\n[physics]\nmin_flow_depth_m = 0.01\n[[grid]]\nname = \"basin\"\nfile = \"basin.nc\"\n" \
               "time_step_s = 1.5\n[initial]\nsurface_deformation = { file = \"hump.nc\", variable = \"eta\" }\n" \
               "[[gauge]]\nname = \"offshore\"\nx = 2500\ny = 2000\n"
        with open(self.dir("dict.toml"), "w") as f:
            f.write(text)
        self.assertEqual(cli("run", "--quiet", "--out", self.dir("dict-cli"), self.dir("dict.toml")).returncode, 0)
        self.assertEqual(compare_dirs(self.dir("dict-cli"), self.dir("dict-py")), [])
        r.close()

    def test_errors_are_the_case_files(self):
        # (override, the same key written into the case file): the messages are equal but for the line number.
        cases = [({"steps": "many"}, ("steps = 2000", 'steps = "many"')),
                 ({"physics": {"manning_n_squared": -1}}, ("manning_n_squared = 0 ", "manning_n_squared = -1 ")),
                 ({"physics": {"manning_n": 0.03}}, ("manning_n_squared = 0 ", "manning_n = 0.03 ")),
                 ({"output": {"frames": {"every_s": 0.1}}}, ("every_s = 0.09", "every_s = 0.1")),
                 ({"steps": -5}, ("steps = 2000", "steps = -5"))]
        with open(self.bp01) as f:
            text = f.read().replace('"../data/', '"' + os.path.join(PROJECT, "data") + "/")
        for n, (override, (old, new)) in enumerate(cases):
            self.assertIn(old, text)
            bad = self.dir(f"bad{n}.toml")
            with open(bad, "w") as f:
                f.write(text.replace(old, new, 1))
            r = cli("run", "--quiet", "--out", self.dir(f"bad{n}"), bad)
            self.assertEqual(r.returncode, 1)
            expected = re.sub(r"^scarp: error: (\S+?):\d+: ", r"\1: ", r.stderr.strip()).replace(bad, self.bp01)
            with self.assertRaises(scarp.Error) as e:
                scarp.run(self.bp01, out=self.dir(f"bad{n}-py"), progress=False, **override)
            self.assertEqual(str(e.exception), expected, override)
            self.assertFalse(os.path.exists(self.dir(f"bad{n}-py")) and os.listdir(self.dir(f"bad{n}-py")))
        with self.assertRaises(scarp.Error) as e:
            scarp.run({"run": {"steps": 1}}, progress=False)
        self.assertEqual(str(e.exception), "<case dict>: no [[grid]] table: a case needs a grid (docs/case-file.md)")
        with self.assertRaises(TypeError) as e:
            scarp.run(self.bp01, progress=False, physics={"manning_n_squared": object()})
        self.assertIn("physics.manning_n_squared", str(e.exception))

    def test_interrupt_leaves_readable_outputs(self):
        # Ctrl-C (SIGINT) in the process that runs scarp.run: the run stops after its step and returns.
        out = self.dir("interrupted")
        code = (f"import sys, warnings; sys.path.insert(0, {PYTHON_DIR!r}); import scarp\n"
                f"r = scarp.run({self.bp01!r}, out={out!r}, progress=False, steps=10**9,"
                " output={'frames': {'every_steps': 100}, 'maxima': {'every_steps': 1000}})\n"
                "print('interrupted', r.summary['interrupted'], r.summary['steps'], flush=True)\n")
        p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 60
        while not os.path.exists(os.path.join(out, "beach_frames.nc.part")) and time.time() < deadline:
            time.sleep(0.1)
        time.sleep(1.0)
        p.send_signal(signal.SIGINT)
        stdout, stderr = p.communicate(timeout=60)
        self.assertEqual(p.returncode, 0, stderr)
        self.assertIn("interrupted", stderr)  # the warning
        steps = int(re.search(r"interrupted True (\d+)", stdout)[1])
        self.assertGreater(steps, 0)
        r = scarp.open_outputs(out)
        self.assertTrue(r.summary["interrupted"])
        self.assertEqual(r.summary["steps"], steps)
        self.assertEqual(r.frames["beach"].sizes["time"], steps // 100 + 1)
        self.assertTrue(np.isfinite(r.maxima["beach"].max_elevation).any())
        r.close()

    def test_progress_bar(self):
        code = (f"import sys; sys.path.insert(0, {PYTHON_DIR!r}); import scarp\n"
                f"scarp.run({self.basin!r}, steps=120)\n")
        p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertRegex(p.stderr, r"scarp run: 100%.*120/120")  # tqdm's bar, at its end

    def test_open_outputs_of_the_command_line(self):
        out = self.dir("bp01-open")
        r = cli("run", "--out", out, self.bp01)
        self.assertEqual(r.returncode, 0, r.stderr)
        o = scarp.open_outputs(out)
        self.assertEqual(o.grids, ["beach"])
        self.assertEqual(o.summary["steps"], 2000)
        runup = float(re.search(r"max runup (\S+) m", r.stdout)[1])
        self.assertAlmostEqual(o.summary["max_runup_m"], runup, 4)
        self.assertAlmostEqual(o.summary["grids"][0]["max_runup_m"], float(o.maxima["beach"].max_elevation.max()), 5)
        self.assertEqual(o.gauges["beach"].eta.shape, (2, 2001))
        o.close()


def png(path):
    from PIL import Image
    with Image.open(path) as im:
        return np.asarray(im.convert("RGB")).astype(int)


class Pictures(unittest.TestCase):
    """scarp plot's pictures: sizes, data pixels, and the colours of the data's extremes where they are."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="scarp_py_plot_")
        case = make_basin(cls.tmp)
        cls.out = os.path.join(cls.tmp, "out")
        r = cli("run", "--quiet", "--out", cls.out, case)
        assert r.returncode == 0, r.stderr
        cls.pictures = os.path.join(cls.tmp, "pictures")
        cls.plot = cli("plot", cls.out, "--out", cls.pictures, "--frames", "3:12", "--fps", "4")  # the binary's
        cls.bp01 = os.path.join(cls.tmp, "bp01")
        r = cli("run", "--quiet", "--out", cls.bp01, os.path.join(PROJECT, "cases", "bp01.toml"), cwd=PROJECT)
        assert r.returncode == 0, r.stderr
        cls.bp01_plot = subprocess.run([sys.executable, "-m", "scarp", "plot", cls.bp01, "--frames", ":20"],
                                       cwd=PROJECT, capture_output=True, text=True,
                                       env=dict(os.environ, PYTHONPATH=PYTHON_DIR))
        cls.grid = plot.Grid(cls.out, "basin")

    @classmethod
    def tearDownClass(cls):
        cls.grid.close()
        shutil.rmtree(cls.tmp)

    def test_every_picture_is_written(self):
        self.assertEqual(self.plot.returncode, 0, self.plot.stderr)
        names = sorted(os.listdir(self.pictures))
        self.assertEqual(names, ["basin_animation." + ("mp4" if "mp4" in " ".join(names) else "gif"),
                                 "basin_arrival.png", "basin_gauges.png", "basin_maxima.png"])
        self.assertEqual(self.bp01_plot.returncode, 0, self.bp01_plot.stderr)
        for kind in ("maxima.png", "arrival.png", "gauges.png"):
            image = png(os.path.join(self.bp01, "beach_" + kind))
            self.assertEqual(image.shape, (720, 960, 3), kind)
            self.assertGreater(coloured(image), 1000, kind)

    def check_map(self, name, figure_and_ranges, field, key):
        """The PNG's pixels at the nodes of the field's minimum and maximum have the colour map's two ends."""
        from matplotlib import colormaps
        image = png(os.path.join(self.pictures, name))
        self.assertEqual(image.shape, (720, 960, 3))
        fig, ranges = figure_and_ranges
        cmap, vmin, vmax = ranges[key] if isinstance(ranges, dict) else ranges
        values = np.where(np.isfinite(field), field, np.nan)
        self.assertEqual((vmin, vmax), (float(np.nanmin(values)), float(np.nanmax(values))))  # the data's range
        ax = fig.axes[0]
        fig.canvas.draw()
        x, y = self.grid.x, self.grid.y
        for k, end in ((np.nanargmin(values), 0.0), (np.nanargmax(values), 1.0)):
            j, i = np.unravel_index(k, values.shape)
            # the pixels of the node's cell inside the grid, less 2 px at each side: one of them has the colour (a
            # contour may cross the others)
            half = lambda c, n: 0.5 * abs(c[min(n + 1, c.size - 1)] - c[max(n - 1, 0)]) / (2 if 0 < n < c.size - 1 else 1)
            lo = ax.transData.transform((max(x[i] - half(x, i), x[0]), max(y[j] - half(y, j), y[0])))
            hi = ax.transData.transform((min(x[i] + half(x, i), x[-1]), min(y[j] + half(y, j), y[-1])))
            cell = image[int(720 - hi[1]) + 2:int(720 - lo[1]) - 1, int(lo[0]) + 2:int(hi[0]) - 1]
            want = np.array(colormaps[cmap](end)[:3]) * 255
            nearest = np.abs(cell - want).max(axis=2).min()
            self.assertLess(nearest, 12, f"{name}: no pixel of node ({i}, {j}) has {want} ({cell.shape[:2]} px)")
        self.assertGreater(coloured(image), 50000, name)

    def test_maxima_map(self):
        g = self.grid
        sea = np.where(g.depth > 0, g.maxima.max_elevation.values, np.nan)
        self.check_map("basin_maxima.png", plot.maxima_figure(g), sea, "sea")
        self.check_map("basin_maxima.png", plot.maxima_figure(g), g.maxima.max_inundation_depth.values, "land")

    def test_arrival_map(self):
        g = self.grid
        self.check_map("basin_arrival.png", plot.arrival_figure(g), g.maxima.arrival_time.values / 60, None)

    def test_gauges_plot(self):
        image = png(os.path.join(self.pictures, "basin_gauges.png"))
        self.assertEqual(image.shape, (720, 960, 3))
        blue = (np.abs(image - np.array([31, 119, 180])).max(axis=2) < 30).sum()  # tab:blue, the series
        self.assertGreater(blue, 1000)
        # BP1 names its analytic series as observations: they are drawn in black
        image = png(os.path.join(self.bp01, "beach_gauges.png"))
        self.assertGreater((image.max(axis=2) < 40).sum(), 3000)

    def test_animation(self):
        from PIL import Image, ImageChops
        path = os.path.join(self.pictures, [f for f in os.listdir(self.pictures) if "animation" in f][0])
        if path.endswith(".mp4"):
            self.skipTest("an MP4 (ffmpeg): not opened here")
        with Image.open(path) as im:
            self.assertEqual(im.size, (640, 480))
            self.assertEqual(im.n_frames, 10)  # frames 3 to 12
            im.seek(0)
            first = im.convert("RGB")
            self.assertGreater(coloured(np.asarray(first).astype(int)), 20000)
            im.seek(9)
            last = im.convert("RGB")
        self.assertIsNotNone(ImageChops.difference(first, last).getbbox())

    def test_frame_ranges(self):
        self.assertEqual(list(plot.frame_indices(13, "3:12")), list(range(2, 12)))
        self.assertEqual(list(plot.frame_indices(13, ":2")), [0, 1])
        self.assertEqual(len(plot.frame_indices(1000)), plot.MAX_ANIMATION_FRAMES)
        for bad in ("0:3", "5:2", "3", "1:14"):
            self.assertRaises(ValueError, plot.frame_indices, 13, bad)
        self.assertEqual(plot._time_text(754.0), "t = 754.0 s (12:34.0 after the event start)")


def coloured(image):
    """Pixels that are neither white nor grey: data, colour bars, lines in colour."""
    return int((image.max(axis=2) - image.min(axis=2) > 40).sum())


if __name__ == "__main__":
    SCARP, PYTHON_DIR, PROJECT = sys.argv[1], sys.argv[2], sys.argv[3]
    del sys.argv[1:4]
    sys.path.insert(0, PYTHON_DIR)
    import scarp
    import scarp.plot as plot
    warnings.simplefilter("ignore", RuntimeWarning)
    unittest.main(verbosity=2)
