// `scarp boundary-from-sea` (Cliffs' ComputeBoundaryInput, docs/scheme.md §11.2) on a synthetic sea-state record:
// the boundary files have the §5.1 layout and names, start at the first record whose |h| strictly exceeds the
// threshold around the target (missing values do not count), hold the bilinear interpolation of h, u and v at the
// target's boundary nodes (exact for linear fields, to float32 precision of the source), are read by scarp
// cliffs' BoundaryInput, scale by 0.01 for cm; bad input gives one clear error line and leaves no file behind.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "host/core/boundary_input.hpp"
#include "host/core/grid.hpp"
#include "host/core/netcdf.hpp"
#include "host/tools/sea_boundary.hpp"
#include "../support/tool_files.hpp"

using scarp::NcFile;
using namespace scarp_test;

namespace {

// Source lattice: 11 x 9 nodes, unevenly spaced (m); 7 records 10 s apart.
std::vector<double> source_x() {
  std::vector<double> x;
  for (int k = 0; k < 11; ++k) x.push_back(100.0 * k + 7.0 * std::sin(1.0 * k));
  return x;
}
std::vector<double> source_y() {
  std::vector<double> y;
  for (int k = 0; k < 9; ++k) y.push_back(100.0 * k + 5.0 * std::cos(2.0 * k));
  return y;
}
const std::vector<double> kTimes = {0, 10, 20, 30, 40, 50, 60};  // s
constexpr int kFirstWet = 3;    // records 0..2 are still water (threshold not exceeded), 3.. carry a wave
constexpr double kThreshold = 0.005;

// Target lattice (m x l = 13 x 15), inside the source block and not aligned with it.
const std::vector<double> kTargetX = linspace(150.0, 50.0, 13);  // 150 .. 750
const std::vector<double> kTargetY = linspace(120.0, 40.0, 15);  // 120 .. 680

// The wave of records >= kFirstWet: fields linear in x and y (so bilinear interpolation is exact), record r.
// Over the source block around the target (x ~ 100..810, y ~ 100..700), max |h| grows with r: about 0.036 m at
// record 3, 0.056 m at record 5 and 0.066 m at record 6 (the last).
double wave_h(int r, double x, double y) { return 0.01 * r + 1e-5 * x - 2e-5 * y; }
double wave_u(int r, double x, double y) { return -0.2 + 0.03 * r + 3e-4 * x + 1e-4 * y; }
double wave_v(int r, double x, double y) { return 0.1 - 0.02 * r - 1e-4 * x + 4e-4 * y; }

// Writes sea_h.nc, sea_u.nc, sea_v.nc in dir. Records before kFirstWet: h is 0 except a -1e32 fill value (dry node)
// inside the block and a 0.004 m ripple (< threshold) in record 2; u = v = 0. Optionally in cm (values x 100).
void write_sea_state_files(const TempDir& dir, double scale = 1.0, const std::string& stem = "sea") {
  const auto xs = source_x(), ys = source_y();
  const size_t nx = xs.size(), ny = ys.size();
  std::vector<std::vector<float>> h, u, v;
  for (int r = 0; r < static_cast<int>(kTimes.size()); ++r) {
    std::vector<float> hr(nx * ny), ur(nx * ny), vr(nx * ny);
    for (size_t j = 0; j < ny; ++j)
      for (size_t i = 0; i < nx; ++i) {
        const size_t n = j * nx + i;
        if (r >= kFirstWet) {
          hr[n] = static_cast<float>(scale * wave_h(r, xs[i], ys[j]));
          ur[n] = static_cast<float>(scale * wave_u(r, xs[i], ys[j]));
          vr[n] = static_cast<float>(scale * wave_v(r, xs[i], ys[j]));
        }
      }
    if (r < kFirstWet) hr[4 * nx + 5] = -1e32f;  // a dry node inside the block: missing, counts as 0
    if (r == 2) hr[3 * nx + 3] = static_cast<float>(scale * 0.004);
    h.push_back(hr);
    u.push_back(ur);
    v.push_back(vr);
  }
  write_sea_state(dir / (stem + "_h.nc"), xs, ys, kTimes, "ha", h);
  write_sea_state(dir / (stem + "_u.nc"), xs, ys, kTimes, "ua", u);
  write_sea_state(dir / (stem + "_v.nc"), xs, ys, kTimes, "va", v);
}

void write_target(const TempDir& dir, const std::string& name = "target.nc") {
  GridSpec g;
  g.x = kTargetX;
  g.y = kTargetY;
  g.depth.assign(g.x.size() * g.y.size(), 10.0);
  write_grid(dir / name, g);
}

std::string fmt_exact(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

struct SideFile {
  std::vector<double> time;  // s
  std::vector<double> vals;  // [record][component][point]
  size_t points = 0;
  double at(size_t rec, int c, size_t p) const { return vals[(rec * 3 + static_cast<size_t>(c)) * points + p]; }
};

SideFile read_side(const std::string& path) {
  NcFile f(path, NcFile::Mode::read);
  EXPECT_EQ(f.ndims(), 3);
  EXPECT_EQ(f.dim_name(0), "pnt");
  EXPECT_EQ(f.dim_name(1), "uvq");
  EXPECT_EQ(f.dim_len(1), 3u);
  EXPECT_EQ(f.dim_name(2), "tim");
  EXPECT_EQ(f.var_name(0), "vals");
  EXPECT_EQ(f.var_type(0), NC_DOUBLE);
  EXPECT_EQ(f.var_name(1), "time");
  SideFile s;
  s.points = f.dim_len(0);
  s.vals = f.read_double(0);
  s.time = f.read_double(1);
  return s;
}

std::vector<std::string> outputs_in(const TempDir& dir) {
  std::vector<std::string> names;
  for (auto& e : fs::directory_iterator(dir.path))
    if (e.path().filename().string().rfind("case_", 0) == 0) names.push_back(e.path().filename().string());
  return names;
}

}  // namespace

TEST(BoundaryFromSea, InterpolatesTheSeaStateOntoTheTargetBoundary) {
  TempDir dir("bsea");
  write_sea_state_files(dir);
  write_target(dir);
  Outcome o = run_scarp(dir.path, "boundary-from-sea sea_h.nc target.nc ./case --threshold 0.005 < /dev/null");
  ASSERT_EQ(o.exit_code, 0) << o.stderr_text;
  EXPECT_NE(o.stdout_text.find("records 4..7"), std::string::npos) << o.stdout_text;

  // Side, its points' coordinates.
  struct Side {
    const char* name;
    std::vector<double> px, py;
  };
  const size_t m = kTargetX.size(), l = kTargetY.size();
  std::vector<Side> sides = {{"west", std::vector<double>(l, kTargetX.front()), kTargetY},
                             {"east", std::vector<double>(l, kTargetX.back()), kTargetY},
                             {"south", kTargetX, std::vector<double>(m, kTargetY.front())},
                             {"north", kTargetX, std::vector<double>(m, kTargetY.back())}};
  for (const Side& side : sides) {
    SCOPED_TRACE(side.name);
    SideFile f = read_side(dir / (std::string("case_target_") + side.name + ".nc"));
    ASSERT_EQ(f.points, side.px.size());
    // Records from the first one whose |h| > threshold: the -1e32 fill and the 0.004 m ripple do not start it.
    ASSERT_EQ(f.time, std::vector<double>(kTimes.begin() + kFirstWet, kTimes.end()));
    for (size_t rec = 0; rec < f.time.size(); ++rec) {
      const int r = kFirstWet + static_cast<int>(rec);
      for (size_t p = 0; p < f.points; ++p) {
        // Linear fields: bilinear interpolation is exact up to the float32 rounding of the source values.
        const double x = side.px[p], y = side.py[p];
        EXPECT_NEAR(f.at(rec, 0, p), wave_u(r, x, y), 2e-7) << "u, record " << r << " point " << p;
        EXPECT_NEAR(f.at(rec, 1, p), wave_v(r, x, y), 2e-7) << "v, record " << r << " point " << p;
        EXPECT_NEAR(f.at(rec, 2, p), wave_h(r, x, y), 2e-7) << "eta, record " << r << " point " << p;
      }
    }
  }

  // scarp cliffs reads them as the boundary input of the target grid (BPREFIX = case).
  scarp::Grid target = scarp::read_cliffs_grid(dir / "target.nc", false);
  scarp::BoundaryInput input(dir / "case", "target", target, 1e-3);
  EXPECT_EQ(input.records(), static_cast<int>(kTimes.size()) - kFirstWet);
  EXPECT_EQ(input.start_time(), kTimes[kFirstWet]);
}

TEST(BoundaryFromSea, ThresholdIsStrictAndInTheDataSetsUnits) {
  TempDir dir("bsea");
  write_sea_state_files(dir);
  write_target(dir);
  // Record 2's ripple is the float 0.004f: a threshold of exactly that value does not start the files there ...
  const double ripple = static_cast<double>(static_cast<float>(0.004));
  Outcome o = run_scarp(dir.path, "boundary-from-sea --quiet sea_h.nc target.nc case --threshold " +
                                      fmt_exact(ripple));
  ASSERT_EQ(o.exit_code, 0) << o.stderr_text;
  EXPECT_EQ(read_side(dir / "case_target_west.nc").time.front(), kTimes[kFirstWet]);
  // ... a slightly lower one does; and the default threshold 0 starts at that record too.
  o = run_scarp(dir.path, "boundary-from-sea --quiet sea_h.nc target.nc case --threshold 0.0039");
  ASSERT_EQ(o.exit_code, 0) << o.stderr_text;
  EXPECT_EQ(read_side(dir / "case_target_west.nc").time.front(), kTimes[2]);
  o = run_scarp(dir.path, "boundary-from-sea --quiet sea_h.nc target.nc case");
  ASSERT_EQ(o.exit_code, 0) << o.stderr_text;
  EXPECT_EQ(read_side(dir / "case_target_west.nc").time.front(), kTimes[2]);
}

TEST(BoundaryFromSea, CentimetreDataAreScaledToMetres) {
  TempDir dir("bsea");
  write_sea_state_files(dir, 100.0, "cm");  // the same wave in cm
  write_sea_state_files(dir, 1.0, "m");
  write_target(dir);
  // The threshold is in the data set's units: 0.5 cm = 0.005 m.
  Outcome o = run_scarp(dir.path, "boundary-from-sea --quiet cm_h.nc target.nc case_cm --units cm --threshold 0.5");
  ASSERT_EQ(o.exit_code, 0) << o.stderr_text;
  o = run_scarp(dir.path, "boundary-from-sea --quiet m_h.nc target.nc case_m --units m --threshold 0.005");
  ASSERT_EQ(o.exit_code, 0) << o.stderr_text;
  for (const char* side : {"west", "east", "south", "north"}) {
    SideFile cm = read_side(dir / (std::string("case_cm_target_") + side + ".nc"));
    SideFile m = read_side(dir / (std::string("case_m_target_") + side + ".nc"));
    ASSERT_EQ(cm.time, m.time);
    ASSERT_EQ(cm.vals.size(), m.vals.size());
    for (size_t k = 0; k < m.vals.size(); ++k) EXPECT_NEAR(cm.vals[k], m.vals[k], 3e-7) << side << " value " << k;
  }
}

TEST(BoundaryFromSea, CompanionFileNamesReplaceTheLastH) {
  EXPECT_EQ(scarp::sea_companion_file("run/OK30_sea_h.nc", 'u'), "run/OK30_sea_u.nc");
  EXPECT_EQ(scarp::sea_companion_file("/home/h/parent_sea_h.nc", 'v'), "/home/h/parent_sea_v.nc");
  EXPECT_EQ(scarp::sea_companion_file("heights.nc", 'u'), "heiguts.nc");  // the last 'h', literally
  EXPECT_THROW(scarp::sea_companion_file("/tmp/h/sea.nc", 'u'), scarp::Error);
}

TEST(BoundaryFromSea, BadInputsAreClearErrors) {
  TempDir dir("bsea");
  write_sea_state_files(dir);
  write_target(dir);
  auto error = [&](const std::string& args, const std::string& what) {
    SCOPED_TRACE(args);
    expect_clean_error(run_scarp(dir.path, "boundary-from-sea " + args), what);
    EXPECT_TRUE(outputs_in(dir).empty()) << "partial output left behind";
  };
  error("sea_h.nc target.nc case --units km", "--units must be m or cm, not 'km'");
  error("sea_h.nc target.nc case --threshold -1", "--threshold -1 must be a non-negative elevation");
  error("nothere_h.nc target.nc case", "nothere_h.nc");
  error("sea_h.nc nothere.nc case", "nothere.nc");
  error("sea_h.nc target.nc nodir/case", "output directory 'nodir/' does not exist");
  error("sea_h.nc target.nc nodir/", "the case title after the last '/' is empty");
  error("sea_h.nc target.nc case --threshold 5", "|h| never exceeds the threshold 5 around the target grid");
  error("sea_h.nc target.nc case --threshold 0.065", "at the last record (7); a boundary input needs at least 2 records");

  fs::remove(dir / "sea_v.nc");
  error("sea_h.nc target.nc case", "sea_v.nc");
  write_sea_state_files(dir);

  // A target reaching outside the source.
  GridSpec wide;
  wide.x = linspace(-50.0, 50.0, 5);
  wide.y = kTargetY;
  wide.depth.assign(wide.x.size() * wide.y.size(), 10.0);
  write_grid(dir / "wide.nc", wide);
  error("sea_h.nc wide.nc case", "wide.nc: the target grid (x -50 .. 150, y 120 .. 680) is not inside the sea-state lattice");

  // u on other times than h.
  {
    const auto xs = source_x(), ys = source_y();
    std::vector<double> t = kTimes;
    t.back() += 1.0;
    write_sea_state(dir / "sea_u.nc", xs, ys, t, "ua",
                    std::vector<std::vector<float>>(t.size(), std::vector<float>(xs.size() * ys.size(), 0.0f)));
  }
  error("sea_h.nc target.nc case", "sea_u.nc: its record times differ from those of sea_h.nc");
  write_sea_state_files(dir);

  // Data stored (time, x, y), and a file without 'h' in its name.
  {
    NcFile f(dir / "bad_h.nc", NcFile::Mode::create_classic);
    int dx = f.def_dim("lon", 3), dy = f.def_dim("lat", 3), dt = f.def_dim("time", 0);
    f.def_var("lon", NC_DOUBLE, {dx});
    f.def_var("lat", NC_DOUBLE, {dy});
    f.def_var("time", NC_DOUBLE, {dt});
    f.def_var("ha", NC_FLOAT, {dt, dx, dy});
    f.enddef();
    double c[3] = {0, 1, 2}, t0 = 0;
    f.write_double(0, {0}, {3}, c);
    f.write_double(1, {0}, {3}, c);
    f.write_double(2, {0}, {1}, &t0);
  }
  error("bad_h.nc target.nc case", "bad_h.nc: data variable 'ha' must be stored as (time, lat, lon)");
  fs::copy_file(dir / "sea_h.nc", dir / "elev.nc");
  error("elev.nc target.nc case", "elev.nc: the u and v file names are formed by replacing the last 'h'");
}
