// Boundary files built by `scarp boundary-from-sea` from a parent run's screenshots drive a child run that agrees
// with the same child driven by the parent's own feed files (docs/scheme.md §10, §11.2), to the precision of the
// float32 screenshots.
//
// Case: a 2-D Cartesian basin (61 x 41 nodes, 100 m spacing, depth 15 m + 0.002 x) with a Gaussian hump of
// the surface (0.5 m, 250 m radius) in its west part; one nested grid of 39 x 39 nodes at 50 m spacing, not
// aligned with the parent's nodes, 2 km east of the hump, whose feed files the parent run writes. The parent
// writes a screenshot at every feed (seaout = bndout), so both boundary inputs have records at the same times.
// Everything around the child is always wet, so the feed's static land mask and the screenshots' wet mask agree.
// The two inputs then differ only by the float32 rounding of the screenshot values: each boundary value differs
// by at most eps32 * (max |field| over the parent), eps32 = 2^-24, and so, after the child's time stepping,
// does its solution: the test asserts |difference| <= eps32 x peak for the child's gauges (eta, u, v) and
// <= eps32 x peak + 2 eps32 x |value| for its float32 max-wave fields.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "host/core/netcdf.hpp"
#include "../support/tool_files.hpp"
#include "support/precision.hpp"

using scarp::NcFile;
using namespace scarp_test;

namespace {

constexpr double kEps32 = 1.0 / (1 << 24);  // unit roundoff of float32 (half an ulp at 1)

// Parent: x = 0..6000 m, y = 0..4000 m; child: x = 3050..4950 m, y = 1050..2950 m.
const std::vector<double> kParentX = linspace(0.0, 100.0, 61), kParentY = linspace(0.0, 100.0, 41);
const std::vector<double> kChildX = linspace(3050.0, 50.0, 39), kChildY = linspace(1050.0, 50.0, 39);
double depth_at(double x) { return 15.0 + 0.002 * x; }  // m

void write_grid_file(const std::string& path, const std::vector<double>& x, const std::vector<double>& y) {
  GridSpec g;
  g.x = x;
  g.y = y;
  for (size_t j = 0; j < y.size(); ++j)
    for (size_t i = 0; i < x.size(); ++i) g.depth.push_back(depth_at(x[i]));
  write_grid(path, g);
}

// The surface hump: 0.5 m * exp(-r^2 / 250^2) around (1000, 2000) m, as an IC file (one record at t = 0).
void write_hump(const std::string& path) {
  std::vector<float> eta;
  for (double y : kParentY)
    for (double x : kParentX) {
      const double r2 = (x - 1000.0) * (x - 1000.0) + (y - 2000.0) * (y - 2000.0);
      eta.push_back(static_cast<float>(0.5 * std::exp(-r2 / (250.0 * 250.0))));
    }
  write_sea_state(path, kParentX, kParentY, {0.0}, "ha", {eta});
}

// Parameter files (docs/scheme.md §2.2).
void write_parent_params(const std::string& path) {
  std::ofstream(path) << "1\tCartesian\nparent.nc\n1\tnested grids\nchild.nc\n"
                         "0.0001\tstill sea threshold (m)\n0.01\tminimal flow depth (m)\n0\tfriction\n"
                         "1\tinundation\n0\twall depth\n2.0\ttime step (s)\n150\tsteps\n0\tsurface deformation\n"
                         "1\tcontinue after the input\n2\tsteps between screenshots\n1\tlonsub\n1\tlatsub\n"
                         "2\tsteps between feeds\n150\tsteps between maxwave updates\n0\tgauges\n";
}
// Child gauges, 1-based (I, J): centre, near the west side, south-east, north-west.
const std::vector<std::pair<int, int>> kGauges = {{20, 20}, {3, 20}, {37, 5}, {10, 35}};
void write_child_params(const std::string& path) {
  std::ofstream f(path);
  f << "1\tCartesian\nchild.nc\n0\tnested grids\n"
       "0.0001\tstill sea threshold (m)\n0.01\tminimal flow depth (m)\n0\tfriction\n"
       "1\tinundation\n0\twall depth\n1.0\ttime step (s)\n400\tsteps\n0\tsurface deformation\n"
       "0\tstop when the input ends\n1000\tno screenshots\n1\tlonsub\n1\tlatsub\n"
       "1\tbndout\n1000\tmaxout\n"
    << kGauges.size() << "\tgauges\n1\tsteps between gauge records\n";
  for (auto [I, J] : kGauges) f << I << " " << J << "\n";
}

struct Gauges {
  std::vector<double> time;     // s
  std::vector<double> eta;      // [record][gauge], m
  std::vector<double> u, v;     // [record][gauge], m/s
};
Gauges read_gauges(const std::string& path) {
  NcFile f(path, NcFile::Mode::read);
  Gauges g;
  g.time = f.read_double(f.find_var("time"));
  g.eta = f.read_double(f.find_var("gage"));
  g.u = f.read_double(f.find_var("u"));
  g.v = f.read_double(f.find_var("v"));
  return g;
}

double max_abs(const std::vector<double>& a) {
  double m = 0;
  for (double v : a) m = std::max(m, std::fabs(v));
  return m;
}
double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double m = 0;
  for (size_t k = 0; k < std::min(a.size(), b.size()); ++k) m = std::max(m, std::fabs(a[k] - b[k]));
  return m;
}

class SeaBoundaryChild : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("seachild");
    fs::create_directories(dir_->path / "in");
    fs::create_directories(dir_->path / "out");
    write_grid_file(*dir_ / "in/parent.nc", kParentX, kParentY);
    write_grid_file(*dir_ / "in/child.nc", kChildX, kChildY);
    write_hump(*dir_ / "in/hump_h.nc");
    write_parent_params(*dir_ / "in/parent_params.txt");
    write_child_params(*dir_ / "in/child_params.txt");
    const fs::path in = dir_->path / "in";
    steps_.push_back(run_scarp(in, "cliffs --quiet ../out/parent ./ 0 hump ./parent_params.txt"));
    steps_.push_back(run_scarp(in, "boundary-from-sea --quiet ../out/parent_sea_h.nc child.nc ../out/sea"));
    steps_.push_back(run_scarp(in, "cliffs --quiet ../out/child_feed ../out/ parent 0 ./child_params.txt"));
    steps_.push_back(run_scarp(in, "cliffs --quiet ../out/child_sea ../out/ sea 0 ./child_params.txt"));
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
    steps_.clear();
  }
  void SetUp() override {
    for (const Outcome& o : steps_) ASSERT_EQ(o.exit_code, 0) << o.stdout_text << o.stderr_text;
  }
  static std::string out(const std::string& name) { return *dir_ / ("out/" + name); }

  static TempDir* dir_;
  static std::vector<Outcome> steps_;  // parent run, boundary-from-sea, child on feed files, child on sea files
};
TempDir* SeaBoundaryChild::dir_ = nullptr;
std::vector<Outcome> SeaBoundaryChild::steps_;

}  // namespace

// The boundary files themselves: same times as the feed files (from the arrival on), and every value within
// float32 rounding of the parent's fields.
TEST_F(SeaBoundaryChild, BoundaryValuesMatchTheFeedToFloat32Rounding) {
  // Largest |u|, |v|, |eta| in the parent's screenshots: the scale of each component's rounding.
  double scale[3] = {0, 0, 0};
  const char* shots[3] = {"parent_sea_u.nc", "parent_sea_v.nc", "parent_sea_h.nc"};
  for (int c = 0; c < 3; ++c) {
    NcFile f(out(shots[c]), NcFile::Mode::read);
    for (float a : f.read_float(f.nvars() - 1)) scale[c] = std::max(scale[c], std::fabs(static_cast<double>(a)));
  }
  ASSERT_GT(scale[2], 0.01);  // there is a wave
  for (const char* side : {"west", "east", "south", "north"}) {
    SCOPED_TRACE(side);
    NcFile feed(out(std::string("parent_child_") + side + ".nc"), NcFile::Mode::read);
    NcFile sea(out(std::string("sea_child_") + side + ".nc"), NcFile::Mode::read);
    const auto tf = feed.read_double(1), ts = sea.read_double(1);
    const auto vf = feed.read_double(0), vs = sea.read_double(0);
    const size_t points = feed.dim_len(0);
    ASSERT_EQ(sea.dim_len(0), points);
    ASSERT_GE(tf.size(), 10u);
    // The sea files start at the first screenshot with |h| > 0 around the child (t0: still water is not exactly
    // 0, §9.1); the feed files at the wave's arrival. From there on the record times are the same.
    const auto first = std::find(ts.begin(), ts.end(), tf.front());
    ASSERT_NE(first, ts.end());
    const size_t offset = static_cast<size_t>(first - ts.begin());
    ASSERT_EQ(std::vector<double>(first, ts.end()), tf);
    double worst[3] = {0, 0, 0};  // largest |difference| / (eps32 * scale) per component
    for (size_t r = 0; r < tf.size(); ++r)
      for (int c = 0; c < 3; ++c)
        for (size_t p = 0; p < points; ++p) {
          const double a = vf[(r * 3 + c) * points + p], b = vs[((r + offset) * 3 + c) * points + p];
          worst[c] = std::max(worst[c], std::fabs(a - b) / (kEps32 * scale[c]));
        }
    // A weighted mean (weights >= 0, sum 1) of values each rounded to float32 moves by at most eps32 * max |value|.
    for (int c = 0; c < 3; ++c) EXPECT_LE(worst[c], 1.0) << "component " << c;
    std::printf("[ measured ] %s side: max |feed - sea| = %.3f, %.3f, %.3f x eps32 x max|u|, |v|, |eta|\n", side,
                worst[0], worst[1], worst[2]);
  }
}

// The child runs: same start and end, and gauges and max wave that agree to float32 precision.
TEST_F(SeaBoundaryChild, ChildRunsAgreeToFloat32Precision) {
  SCARP_SKIP_IN_FLOAT_BUILD("measures the float32 rounding of a boundary file against a double run, which the float build already has");
  const Gauges a = read_gauges(out("child_feed_gages.nc")), b = read_gauges(out("child_sea_gages.nc"));
  ASSERT_EQ(a.time, b.time);  // the same start record time, steps and end of the input
  ASSERT_GT(a.time.size(), 100u);
  const double amplitude = max_abs(a.eta), speed = std::max(max_abs(a.u), max_abs(a.v));
  ASSERT_GT(amplitude, 0.01);  // the wave went through the child
  const double d_eta = max_abs_difference(a.eta, b.eta);
  const double d_vel = std::max(max_abs_difference(a.u, b.u), max_abs_difference(a.v, b.v));
  std::printf("[ measured ] gauges: peak |eta| %.4f m, peak speed %.4f m/s; max |difference| eta %.3e m = %.3f "
              "eps32 x peak, velocity %.3e m/s = %.3f eps32 x peak\n",
              amplitude, speed, d_eta, d_eta / (kEps32 * amplitude), d_vel, d_vel / (kEps32 * speed));
  // Bound: eps32 x the peak value, the size of the forcing's difference (measured: about 0.22 for eta, 0.15 for
  // velocity: the child's scheme does not amplify it).
  EXPECT_LE(d_eta, kEps32 * amplitude);
  EXPECT_LE(d_vel, kEps32 * speed);
  EXPECT_GT(d_eta, 0.0);  // the two inputs do differ (float32 vs float64), so the agreement is not a tautology

  // Max wave (float32 fields): within the same bound plus one float32 ulp of the value (the two double results
  // may round to neighbouring floats); measured about 0.64 (MaxE) and 0.54 (MaxV) of that.
  NcFile fa(out("child_feed_maxwave.nc"), NcFile::Mode::read), fb(out("child_sea_maxwave.nc"), NcFile::Mode::read);
  for (const char* name : {"MaxE", "MaxV"}) {
    const auto ea = fa.read_double(fa.find_var(name)), eb = fb.read_double(fb.find_var(name));
    ASSERT_EQ(ea.size(), eb.size());
    const double peak = max_abs(ea);
    double worst = 0;
    for (size_t k = 0; k < ea.size(); ++k)
      worst = std::max(worst, std::fabs(ea[k] - eb[k]) / (kEps32 * peak + 2 * kEps32 * std::fabs(ea[k])));
    std::printf("[ measured ] %s: max |difference| = %.3f x (eps32 x peak + 2 eps32 x |value|)\n", name, worst);
    EXPECT_LE(worst, 1.0) << name;
  }
}
