#!/usr/bin/python3
"""The outputs of `scarp run` open in xarray with no options and follow CF-1.8, and their values are those of
the Cliffs-mode outputs of the same run.

The run: Cliffs' slope-beach example (data/bp01_analytic_beach/cliffs_inputs) with the four gauges of
docs/scheme.md §13.1, once through `scarp cliffs` and once converted by `scarp convert-cliffs` and run by
`scarp run`. Checked: NetCDF-4 with zlib, Conventions CF-1.8, units and standard names, NaN as _FillValue where
Cliffs writes -1e32, time decoded as datetimes from "seconds since <event start>", frames, maxima and gauges
equal to Cliffs' values to the last bit, the mass balance water_volume(time).

Usage: test_native_outputs.py SCARP_BINARY DATA_DIR   (registered with CTest in tests/CMakeLists.txt)
"""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import netCDF4
import numpy as np
import xarray as xr

SCARP = DATA = None
CLIFFS_FILL = np.float32(-1e32)


def masked(values):
    """Cliffs' -1e32 markers as NaN."""
    values = np.asarray(values, dtype=np.float64)
    return np.where(values == np.float64(CLIFFS_FILL), np.nan, values)


# The float build (CMake SCARP_REAL=float; ctest sets SCARP_REAL) cannot reproduce Cliffs' exact numbers.
FLOAT_BUILD = os.environ.get("SCARP_REAL") == "float"


class NativeOutputs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="scarp_py_native_")
        inputs = os.path.join(DATA, "bp01_analytic_beach", "cliffs_inputs")
        with open(os.path.join(inputs, "slpbeach_params.txt")) as f:
            params = f.read()
        params = params[: params.rfind("0\tN gages")] + "4\tN gages\n500\n287 1\n296 1\n304 1\n384 1\n"
        with open(os.path.join(cls.tmp, "params.txt"), "w") as f:
            f.write(params)
        shutil.copy(os.path.join(inputs, "slpbeach1D.nc"), cls.tmp)
        os.makedirs(os.path.join(cls.tmp, "out"))
        args = [os.path.join(cls.tmp, "out", "slp"), "./", "0", "solitary.0185", os.path.join(cls.tmp, "params.txt")]
        case = os.path.join(cls.tmp, "slp.toml")
        for command in ([SCARP, "cliffs", "--quiet"] + args, [SCARP, "convert-cliffs", "-o", case] + args,
                        [SCARP, "run", "--quiet", case]):
            subprocess.run(command, cwd=inputs, check=True, stdout=subprocess.DEVNULL)
        out = os.path.join(cls.tmp, "out")
        native = os.path.join(out, "slp")
        # xarray with no options at all, as a user would open them.
        cls.frames = xr.open_dataset(os.path.join(native, "slpbeach1D_frames.nc"))
        cls.maxima = xr.open_dataset(os.path.join(native, "slpbeach1D_maxima.nc"))
        cls.gauges = xr.open_dataset(os.path.join(native, "slpbeach1D_gauges.nc"))
        cls.native = native
        cliffs = lambda name: xr.open_dataset(os.path.join(out, "slp_" + name + ".nc"), decode_times=False)
        cls.sea_h, cls.sea_u, cls.maxwave, cls.gages = cliffs("sea_h"), cliffs("sea_u"), cliffs("maxwave"), cliffs("gages")

    @classmethod
    def tearDownClass(cls):
        for ds in (cls.frames, cls.maxima, cls.gauges, cls.sea_h, cls.sea_u, cls.maxwave, cls.gages):
            ds.close()
        shutil.rmtree(cls.tmp)

    def test_files_are_cf_netcdf4_with_compression(self):
        for name in ("frames", "maxima", "gauges"):
            path = os.path.join(self.native, "slpbeach1D_%s.nc" % name)
            with netCDF4.Dataset(path) as nc:
                self.assertEqual(nc.data_model, "NETCDF4", path)
                self.assertEqual(nc.Conventions, "CF-1.8", path)
        self.assertTrue(self.frames.eta.encoding["zlib"])
        self.assertEqual(self.frames.eta.encoding["complevel"], 4)
        self.assertTrue(self.maxima.max_elevation.encoding["zlib"])

    def test_time_is_a_coordinate_in_seconds_since_the_event_start(self):
        time = self.frames.time
        self.assertIn("time", self.frames.coords)
        self.assertEqual(time.dtype, np.dtype("datetime64[ns]"))
        self.assertEqual(time.encoding["units"], "seconds since 1970-01-01 00:00:00")
        self.assertEqual(time.attrs["standard_name"], "time")
        seconds = (time.values - np.datetime64("1970-01-01T00:00:00")) / np.timedelta64(1, "s")
        np.testing.assert_allclose(seconds, self.sea_h.time.values, rtol=0, atol=1e-6)  # ns resolution of datetime64
        # Undecoded, the numbers are Cliffs' accumulated model times to the last bit.
        with xr.open_dataset(os.path.join(self.native, "slpbeach1D_frames.nc"), decode_times=False) as raw:
            np.testing.assert_array_equal(raw.time.values, self.sea_h.time.values)
            self.assertEqual(raw.time.values[-1], 59.940000000001511)

    def test_units_standard_names_and_nan_fill(self):
        expect = [
            (self.frames, "eta", "m", "sea_surface_height_above_geoid"),
            (self.frames, "u", "m s-1", "sea_water_x_velocity"),
            (self.frames, "x", "m", "projection_x_coordinate"),
            (self.maxima, "max_elevation", "m", "sea_surface_height_above_geoid"),
            (self.maxima, "max_inundation_depth", "m", "sea_floor_depth_below_sea_surface"),
            (self.maxima, "max_speed", "m s-1", "sea_water_speed"),
            (self.maxima, "depth", "m", "sea_floor_depth_below_geoid"),
            (self.gauges, "eta", "m", "sea_surface_height_above_geoid"),
        ]
        for ds, name, units, standard_name in expect:
            self.assertEqual(ds[name].attrs["units"], units, name)
            self.assertEqual(ds[name].attrs["standard_name"], standard_name, name)
        for ds, name in ((self.frames, "eta"), (self.frames, "u"), (self.maxima, "max_elevation"),
                         (self.maxima, "arrival_time"), (self.gauges, "eta")):
            self.assertTrue(np.isnan(ds[name].encoding["_FillValue"]), name)
        self.assertEqual(self.maxima.max_elevation.attrs["cell_methods"], "time: maximum")
        self.assertEqual(self.maxima.arrival_time.attrs["units"], "s")
        self.assertNotIn("v", self.frames)  # a grid of one row has no y-sweep

    def test_frames_equal_cliffs_screenshots(self):
        self.assertEqual(self.frames.eta.dims, ("time", "y", "x"))
        np.testing.assert_array_equal(self.frames.x.values, self.sea_h.xxx.values)
        np.testing.assert_array_equal(self.frames.eta.values, masked(self.sea_h.ha.values))
        np.testing.assert_array_equal(self.frames.u.values, masked(self.sea_u.ua.values))
        # Frame 1: 81 wet nodes (304..384), max eta 0.01843788 at node 357 (docs/scheme.md §13.1).
        first = self.frames.eta.isel(time=0, y=0)
        self.assertEqual(int(first.notnull().sum()), 81)
        self.assertEqual(int(np.nanargmax(first.values)), 356)

    @unittest.skipIf(FLOAT_BUILD, "float build: asserts the original program's exact numbers")
    def test_maxima_equal_cliffs_maxwave(self):
        np.testing.assert_array_equal(self.maxima.max_elevation.values, masked(self.maxwave.MaxE.values))
        np.testing.assert_array_equal(self.maxima.max_speed.values, masked(self.maxwave.MaxV.values))
        self.assertEqual(float(self.maxima.max_elevation.max()), float(np.float32(0.0851290524)))
        # Inundation depth: the flow depth hmax^2/g on land only, = max elevation + depth there.
        depth = self.maxima.depth.values
        inundation = self.maxima.max_inundation_depth.values
        self.assertTrue(np.all(np.isnan(inundation[depth > 0])))
        land = (depth <= 0) & np.isfinite(self.maxima.max_elevation.values)
        self.assertGreater(land.sum(), 10)
        np.testing.assert_allclose(inundation[land], (self.maxima.max_elevation.values + depth)[land], atol=1e-6)
        # Arrival: finite where the wave came, NaN where it never did.
        arrival = self.maxima.arrival_time.values[0]
        self.assertTrue(np.isnan(arrival[:280]).all())
        self.assertTrue(np.isfinite(arrival[300:]).all())

    @unittest.skipIf(FLOAT_BUILD, "float build: asserts the original program's exact numbers")
    def test_gauges_equal_cliffs_gages(self):
        g = self.gauges
        self.assertEqual(g.attrs["featureType"], "timeSeries")
        self.assertEqual(g.station_name.attrs["cf_role"], "timeseries_id")
        self.assertEqual(list(g.station_name.values), ["node_287_1", "node_296_1", "node_304_1", "node_384_1"])
        self.assertEqual(g.eta.dims, ("station", "time"))
        np.testing.assert_array_equal(g.node_i.values, [287, 296, 304, 384])
        np.testing.assert_array_equal(g.x.values, self.gages.xxx.values)
        np.testing.assert_array_equal(g.eta.values, masked(self.gages.gage.values).T)
        wet = np.isfinite(g.u.values)
        np.testing.assert_array_equal(g.u.values[wet], self.gages.u.values.T[wet])
        self.assertEqual(g.eta.values[1, 1], 0.041489409755802301)  # gauge 296 at t = 15 s (docs/scheme.md §13.1)

    def test_mass_balance_per_frame(self):
        volume = self.frames.water_volume
        self.assertEqual(volume.dims, ("time",))
        self.assertEqual(volume.attrs["units"], "m2")
        self.assertTrue(np.isfinite(volume.values).all())
        self.assertAlmostEqual(float(volume[0]), 55.23825535, places=7)
        # Waves leave through the open sea boundary: the volume changes by 0.54% over the run.
        self.assertAlmostEqual(float(volume[-1] / volume[0] - 1), -5.39e-3, places=4)


if __name__ == "__main__":
    SCARP, DATA = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    unittest.main(argv=[sys.argv[0], "-v"])
