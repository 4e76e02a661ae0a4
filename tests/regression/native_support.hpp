// native_support.hpp — helpers of the native-mode tests (tests/*/native_*.cpp): a scratch directory per test,
// running the scarp binary, and writing small NetCDF inputs.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "host/core/netcdf.hpp"

namespace native_test {

namespace fs = std::filesystem;
using scarp::NcFile;

inline const std::string kBp01Inputs = std::string(SCARP_DATA_DIR) + "/bp01_analytic_beach/cliffs_inputs";

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

inline void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// What a run of the scarp binary did.
struct Outcome {
  int exit_code = -1;  // -1 if it was killed by a signal
  std::string out, err;
};

// Runs `scarp ARGS` in `cwd` (arguments are passed to the shell as written).
inline Outcome run_scarp(const fs::path& cwd, const std::string& args) {
  const fs::path out = cwd / ".stdout.txt", err = cwd / ".stderr.txt";
  const std::string cmd = "cd '" + cwd.string() + "' && '" + SCARP_BINARY + "' " + args + " > '" + out.string() +
                          "' 2> '" + err.string() + "'";
  const int st = std::system(cmd.c_str());
  Outcome o;
  o.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  o.out = slurp(out);
  o.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return o;
}

// A fresh directory per test, removed at the end (kept if SCARP_KEEP_TEST_DIRS is set, to look at it).
class ScratchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("scarp_native_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!std::getenv("SCARP_KEEP_TEST_DIRS")) fs::remove_all(dir_);
  }
  fs::path dir_;
};

// A lattice with depth(y, x) written in Cliffs' layout (dims x, y; variables x, y, depth by position) with CF-ish
// attributes: units "meters" (Cartesian) or degrees_east/north (spherical).
struct GridFile {
  std::vector<double> x, y;    // coordinates
  std::vector<double> depth;   // (y, x), x fastest, m, positive down
  bool spherical = false;
  std::string x_name = "xxx", y_name = "yyy", depth_name = "bathy";
  nc_type depth_type = NC_FLOAT;
  std::string fill_attribute;  // "_FillValue" or "missing_value": declared with the value fill_value
  double fill_value = 0;
  bool stored_x_first = false; // depth(x, y): the wrong order, for the error tests
  void write(const fs::path& path) const {
    NcFile f(path.string(), NcFile::Mode::create_classic);
    const int dx = f.def_dim(x_name, x.size()), dy = f.def_dim(y_name, y.size());
    const int vx = f.def_var(x_name, NC_DOUBLE, {dx}), vy = f.def_var(y_name, NC_DOUBLE, {dy});
    const int vd = f.def_var(depth_name, depth_type, stored_x_first ? std::vector<int>{dx, dy} : std::vector<int>{dy, dx});
    f.put_att(vx, "units", spherical ? "degrees_east" : "meters");
    f.put_att(vy, "units", spherical ? "degrees_north" : "meters");
    f.put_att(vd, "units", "meters");
    if (!fill_attribute.empty()) f.put_att(vd, fill_attribute, depth_type, {fill_value});
    f.enddef();
    f.write_double(vx, {0}, {x.size()}, x.data());
    f.write_double(vy, {0}, {y.size()}, y.data());
    const std::vector<size_t> count = stored_x_first ? std::vector<size_t>{x.size(), y.size()}
                                                     : std::vector<size_t>{y.size(), x.size()};
    f.write_double(vd, {0, 0}, count, depth.data());
  }
};

// Cliffs' slope-beach inputs (grid, IC h and u) copied into `dir`, and a short `scarp run` case on them.
inline void copy_slope_beach_inputs(const fs::path& dir) {
  for (const char* f : {"slpbeach1D.nc", "solitary.0185_h.nc", "solitary.0185_u.nc"})
    fs::copy_file(kBp01Inputs + "/" + f, dir / f);
}
inline std::string slope_beach_case(long steps, const std::string& more) {
  return "[run]\nsteps = " + std::to_string(steps) + R"(

[physics]
min_flow_depth_m = 0.003

[[grid]]
file = "slpbeach1D.nc"
time_step_s = 0.03

[initial]
surface_deformation = { file = "solitary.0185_h.nc" }
u_velocity = { file = "solitary.0185_u.nc" }
)" + more;
}

// A field on a lattice in Cliffs' IC layout: dims x, y, time; variables x, y, time, then the data (time, y, x).
inline void write_cliffs_field(const fs::path& path, const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& times, const std::string& name, bool spherical,
                               const std::function<double(double, double, double)>& value) {
  NcFile f(path.string(), NcFile::Mode::create_classic);
  const char* xn = spherical ? "lon" : "xxx";
  const char* yn = spherical ? "lat" : "yyy";
  const int dx = f.def_dim(xn, x.size()), dy = f.def_dim(yn, y.size()), dt = f.def_dim("time", times.size());
  const int vx = f.def_var(xn, NC_DOUBLE, {dx}), vy = f.def_var(yn, NC_DOUBLE, {dy});
  const int vt = f.def_var("time", NC_DOUBLE, {dt});
  const int vd = f.def_var(name, NC_DOUBLE, {dt, dy, dx});
  f.put_att(vx, "units", spherical ? "degrees_east" : "meters");
  f.put_att(vy, "units", spherical ? "degrees_north" : "meters");
  f.put_att(vt, "units", "seconds");
  f.enddef();
  f.write_double(vx, {0}, {x.size()}, x.data());
  f.write_double(vy, {0}, {y.size()}, y.data());
  f.write_double(vt, {0}, {times.size()}, times.data());
  std::vector<double> d;
  for (double t : times)
    for (double yy : y)
      for (double xx : x) d.push_back(value(t, xx, yy));
  f.write_double(vd, {0, 0, 0}, {times.size(), y.size(), x.size()}, d.data());
}

// One side of Cliffs' boundary input (docs/scheme.md §5.1): vals(tim, uvq, pnt), time(tim).
inline void write_boundary_side(const fs::path& path, int points, const std::vector<double>& times,
                                const std::function<double(double, int, int)>& value /* (t, component, point) */) {
  NcFile f(path.string(), NcFile::Mode::create_classic);
  const int dp = f.def_dim("pnt", static_cast<size_t>(points)), dc = f.def_dim("uvq", 3), dt = f.def_dim("tim", 0);
  const int vv = f.def_var("vals", NC_DOUBLE, {dt, dc, dp});
  const int vt = f.def_var("time", NC_DOUBLE, {dt});
  f.enddef();
  std::vector<double> d;
  for (double t : times)
    for (int c = 0; c < 3; ++c)
      for (int p = 0; p < points; ++p) d.push_back(value(t, c, p));
  f.write_double(vt, {0}, {times.size()}, times.data());
  f.write_double(vv, {0, 0, 0}, {times.size(), 3, static_cast<size_t>(points)}, d.data());
}

inline std::vector<double> read_all(const fs::path& path, const std::string& var) {
  NcFile f(path.string(), NcFile::Mode::read);
  const int id = f.find_var(var);
  EXPECT_GE(id, 0) << path << " has no variable " << var;
  return id < 0 ? std::vector<double>{} : f.read_double(id);
}

// Cliffs' parameter file (docs/scheme.md §2.2) of one grid without nesting.
struct CliffsParams {
  int coord_flag = 1;
  std::string grid = "grid.nc";
  double still_sea_threshold_m = 0, min_flow_depth_m = 0.003, manning_n_squared = 0;
  int itopo = 1;
  double dwall = 0, dt = 1;
  long steps = 10;
  int quake = 0, freeze = 1;
  long seaout = 1, lonsub = 1, latsub = 1, bndout = 1, maxout = 1, gout = 1;
  std::vector<std::pair<int, int>> gauges;
  std::string text() const {
    std::string t = std::to_string(coord_flag) + "\tcoordinate flag\n" + grid + "\n0\tnested grids\n";
    auto num = [](double v) {
      char b[64];
      std::snprintf(b, sizeof b, "%.17g", v);
      return std::string(b);
    };
    t += num(still_sea_threshold_m) + "\n" + num(min_flow_depth_m) + "\n" + num(manning_n_squared) + "\n" + std::to_string(itopo) + "\n" + num(dwall) + "\n" +
         num(dt) + "\n" + std::to_string(steps) + "\n" + std::to_string(quake) + "\n" + std::to_string(freeze) + "\n" +
         std::to_string(seaout) + "\n" + std::to_string(lonsub) + "\n" + std::to_string(latsub) + "\n" +
         std::to_string(bndout) + "\n" + std::to_string(maxout) + "\n" + std::to_string(gauges.size()) + "\n";
    if (!gauges.empty()) {
      t += std::to_string(gout) + "\n";
      for (auto [i, j] : gauges) t += std::to_string(i) + " " + std::to_string(j) + "\n";
    }
    return t;
  }
};

}  // namespace native_test
