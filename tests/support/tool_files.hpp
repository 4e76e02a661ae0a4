// tool_files.hpp — helpers of the companion-tool tests: small synthetic NetCDF files written with NcFile (Cliffs
// grids, sea-state records), a per-test temporary directory, and running the scarp executable with its exit
// status and output captured.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "host/core/netcdf.hpp"

namespace scarp_test {

namespace fs = std::filesystem;

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

// A fresh directory under the system temp dir, named after the running test; removed by the destructor.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path = fs::temp_directory_path() /
           ("scarp_" + tag + "_" + std::to_string(::getpid()) + "_" + (info ? info->name() : "suite"));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& rel) const { return (path / rel).string(); }
};

struct Outcome {
  int exit_code = -1;  // -1 if killed by a signal
  std::string stdout_text, stderr_text;
};

// Runs `scarp ARGS` (ARGS already quoted as needed) in `dir`, capturing stdout and stderr.
inline Outcome run_scarp(const fs::path& dir, const std::string& args) {
  const fs::path out = dir / ".stdout.txt", err = dir / ".stderr.txt";
  const std::string cmd = "cd '" + dir.string() + "' && '" + SCARP_BINARY + "' " + args + " > '" + out.string() +
                          "' 2> '" + err.string() + "'";
  const int st = std::system(cmd.c_str());
  Outcome o;
  o.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  o.stdout_text = slurp(out);
  o.stderr_text = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return o;
}

inline std::string quoted(const std::string& s) { return "'" + s + "'"; }

// One error line "scarp: error: ..." naming `what`, exit status 1.
inline void expect_clean_error(const Outcome& o, const std::string& what) {
  EXPECT_EQ(o.exit_code, 1) << o.stderr_text;
  EXPECT_EQ(o.stderr_text.rfind("scarp: error: ", 0), 0u) << o.stderr_text;
  EXPECT_NE(o.stderr_text.find(what), std::string::npos) << "error should name '" << what << "': " << o.stderr_text;
  EXPECT_EQ(std::count(o.stderr_text.begin(), o.stderr_text.end(), '\n'), 1) << o.stderr_text;
}

// A Cliffs grid file: dims (x_name = nx, y_name = ny), vars x(x), y(y), depth(y, x) of the given types; depth
// index j*nx + i, m. Optional attributes: units on every variable and a global "author".
struct GridSpec {
  std::vector<double> x, y, depth;
  nc_type x_type = NC_DOUBLE, y_type = NC_DOUBLE, depth_type = NC_DOUBLE;
  std::string x_name = "xxx", y_name = "yyy", depth_name = "bathy";
  bool attributes = true;
};

inline void write_grid(const std::string& path, const GridSpec& g) {
  using scarp::NcFile;
  NcFile f(path, NcFile::Mode::create_classic);
  const int dx = f.def_dim(g.x_name, g.x.size()), dy = f.def_dim(g.y_name, g.y.size());
  const int vx = f.def_var(g.x_name, g.x_type, {dx}), vy = f.def_var(g.y_name, g.y_type, {dy});
  const int vd = f.def_var(g.depth_name, g.depth_type, {dy, dx});
  if (g.attributes) {
    f.put_att(vx, "units", "meters");
    f.put_att(vy, "units", "meters");
    f.put_att(vd, "units", "meters");
    f.put_att(NC_GLOBAL, "author", "scarp test");
    f.put_att(vd, "valid_range", NC_FLOAT, {-1000.0, 11000.0});
  }
  f.enddef();
  f.write_double(vx, {0}, {g.x.size()}, g.x.data());
  f.write_double(vy, {0}, {g.y.size()}, g.y.data());
  f.write_double(vd, {0, 0}, {g.y.size(), g.x.size()}, g.depth.data());
}

// A sea-state (or IC) file in the screenshot layout of docs/scheme.md §9.1: dims x_name, y_name, time (unlimited);
// vars x, y, time (double) and a float data variable (time, y, x). values: [record][j*nx + i].
inline void write_sea_state(const std::string& path, const std::vector<double>& x, const std::vector<double>& y,
                            const std::vector<double>& t, const std::string& var,
                            const std::vector<std::vector<float>>& values, const std::string& x_name = "xxx",
                            const std::string& y_name = "yyy") {
  using scarp::NcFile;
  NcFile f(path, NcFile::Mode::create_classic);
  const int dx = f.def_dim(x_name, x.size()), dy = f.def_dim(y_name, y.size()), dt = f.def_dim("time", 0);
  const int vx = f.def_var(x_name, NC_DOUBLE, {dx}), vy = f.def_var(y_name, NC_DOUBLE, {dy});
  const int vt = f.def_var("time", NC_DOUBLE, {dt});
  const int vd = f.def_var(var, NC_FLOAT, {dt, dy, dx});
  f.enddef();
  f.write_double(vx, {0}, {x.size()}, x.data());
  f.write_double(vy, {0}, {y.size()}, y.data());
  for (size_t r = 0; r < t.size(); ++r) {
    f.write_double(vt, {r}, {1}, &t[r]);
    f.write_float(vd, {r, 0, 0}, {1, y.size(), x.size()}, values[r].data());
  }
}

inline std::vector<double> linspace(double first, double step, int n) {
  std::vector<double> v(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) v[static_cast<size_t>(k)] = first + step * k;
  return v;
}

}  // namespace scarp_test
