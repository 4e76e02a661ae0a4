// Nested grids in one process (NestTree) give the same numbers, bit for bit, as Cliffs' two-stage workflow:
// a `scarp cliffs` parent run writing feed files for its child every step, then a `scarp cliffs` child run
// reading them as boundary input (docs/scheme.md §10, §15). The child here is refined 2x in space and its nodes do
// not align with the parent's, so the space and time interpolation are both exercised; its time step is half the
// parent's, or (as Cliffs allows) one that does not divide it: 0.3 s and 0.375 s under 1 s, and even 1.5 s (the
// child then takes no step after some parent steps).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "host/cliffs/cliffs_inputs.hpp"
#include "host/core/nest_tree.hpp"
#include "support/tool_files.hpp"

namespace {

using scarp_test::TempDir;

// Depth of the test basin at (x, y), m: a beach rising to the west (dry above x ~ 1200 m) and an island.
double basin_depth(double x, double y) {
  double d = -6.0 + 30.0 * x / 6000.0;
  const double r = std::hypot(x - 2000.0, y - 1700.0);
  if (r < 500) d -= 10.0 * (1.0 - r / 500.0);
  return d;
}

scarp_test::GridSpec grid_spec(const std::vector<double>& x, const std::vector<double>& y) {
  scarp_test::GridSpec g;
  g.x = x;
  g.y = y;
  for (double yy : y)
    for (double xx : x) g.depth.push_back(basin_depth(xx, yy));
  return g;
}

void write_params(const std::string& path, const std::string& grid, const std::string& child, double dt, long steps,
                  int freeze_flag, const std::vector<std::pair<int, int>>& gauges) {
  std::ofstream f(path);
  f << "1\n" << grid << "\n" << (child.empty() ? 0 : 1) << "\n";
  if (!child.empty()) f << child << "\n";
  f << "0.001\n0.1\n0.0004\n1\n0\n" << dt << "\n" << steps << "\n0\n" << freeze_flag << "\n100000\n1\n1\n1\n100000\n";
  f << gauges.size() << "\n";
  if (!gauges.empty()) {
    f << "1\n";
    for (auto [i, j] : gauges) f << i << " " << j << "\n";
  }
}

// The child's time step, s (the parent's is 1 s).
class ChildTimeStep : public ::testing::TestWithParam<double> {};

TEST_P(ChildTimeStep, OneProcessTreeEqualsCliffsTwoStageBitForBit) {
  const double child_dt = GetParam();
  TempDir dir("nest");
  const auto xp = scarp_test::linspace(0, 100, 61), yp = scarp_test::linspace(0, 100, 51);
  const auto xc = scarp_test::linspace(1050, 50, 31), yc = scarp_test::linspace(1030, 50, 25);
  scarp_test::write_grid(dir / "parent.nc", grid_spec(xp, yp));
  scarp_test::write_grid(dir / "child.nc", grid_spec(xc, yc));
  // Initial surface: a 1 m hump offshore, moving nowhere (it splits and runs up the beach).
  std::vector<float> hump;
  for (double y : yp)
    for (double x : xp) hump.push_back(static_cast<float>(1.0 * std::exp(-(std::pow(x - 3500, 2) + std::pow(y - 2000, 2)) / 2.0e5)));
  scarp_test::write_sea_state(dir / "hump_h.nc", xp, yp, {0.0}, "ha", {hump});
  std::vector<std::pair<int, int>> gauges;
  for (int j : {1, 9, 13, 25})  // whole rows: the boundary, the shoreline and the island
    for (int i = 1; i <= 31; ++i) gauges.emplace_back(i, j);
  const long parent_steps = 320;
  write_params(dir / "parent_params.txt", "parent.nc", "child.nc", 1.0, parent_steps, 1, {});
  write_params(dir / "child_params.txt", "child.nc", "", child_dt, 100000, 0, gauges);
  std::filesystem::create_directories(dir.path / "out");

  // Two-stage Cliffs workflow.
  auto p = scarp_test::run_scarp(dir.path, "cliffs --quiet out/P ./ 0 hump ./parent_params.txt");
  ASSERT_EQ(p.exit_code, 0) << p.stderr_text;
  auto c = scarp_test::run_scarp(dir.path, "cliffs --quiet out/C out/ P 0 ./child_params.txt");
  ASSERT_EQ(c.exit_code, 0) << c.stderr_text;
  scarp::NcFile gf(dir / "out/C_gages.nc", scarp::NcFile::Mode::read);
  const auto g_time = gf.read_double(gf.find_var("time"));
  const auto g_eta = gf.read_double(gf.find_var("gage"));
  const auto g_u = gf.read_double(gf.find_var("u"));
  const auto g_v = gf.read_double(gf.find_var("v"));
  ASSERT_GT(g_time.size(), 100u);

  // The same in one process.
  const scarp::Grid parent = scarp::read_cliffs_grid(dir / "parent.nc", false);
  const scarp::Grid child = scarp::read_cliffs_grid(dir / "child.nc", false);
  auto ic = scarp::read_initial_conditions(dir / "hump", std::nullopt);
  ASSERT_TRUE(ic && ic->h);
  std::vector<scarp::NestTree::GridSetup> setups(2);
  for (auto& s : setups) {
    s.min_flow_depth_m = 0.1;
    s.manning_n_squared = 0.0004;
    s.still_sea_threshold_m = 0.001;
  }
  setups[0].name = "parent";
  setups[0].grid = parent;
  setups[0].dt = 1.0;
  setups[0].initial_state = [&](double) {
    scarp::State s;
    s.resize(parent.size());
    s.cel = parent.dep;
    scarp::add_interpolated(*ic, ic->h->values, parent, s.cel);
    for (double& v : s.cel) v = scarp::celerity_of_depth(v, 0.1);
    s.dep = parent.dep;
    return s;
  };
  setups[1].name = "child";
  setups[1].grid = child;
  setups[1].parent = 0;
  setups[1].dt = child_dt;
  setups[1].initial_state = [&](double) {
    scarp::State s;
    s.resize(child.size());
    s.dep = child.dep;
    for (size_t k = 0; k < child.size(); ++k) s.cel[k] = scarp::celerity_of_depth(child.dep[k], 0.1);
    return s;
  };
  scarp::NestTree tree(setups, 0.0);
  std::vector<double> t_rec, eta_rec, u_rec, v_rec;
  tree.set_step_hook([&](int g, long, double t) {
    if (g != 1) return;
    const scarp::State& s = tree.solver(1).state();
    t_rec.push_back(t);
    for (auto [i, j] : gauges) {
      const size_t k = child.at(i - 1, j - 1);
      eta_rec.push_back(s.cel[k] > tree.solver(1).celmin() ? (s.cel[k] * s.cel[k]) / SCARP_G - s.dep[k]
                                                           : static_cast<double>(-1e32f));
      u_rec.push_back(s.xvel[k]);
      v_rec.push_back(s.yvel[k]);
    }
  });
  tree.start();
  for (long k = 0; k < parent_steps; ++k) ASSERT_TRUE(tree.step_root(false));

  ASSERT_EQ(t_rec.size(), g_time.size()) << "the child took a different number of steps";
  int wet_changes = 0;
  for (size_t r = 0; r < g_time.size(); ++r) {
    ASSERT_EQ(t_rec[r], g_time[r]) << "record " << r;
    for (size_t q = 0; q < gauges.size(); ++q) {
      const size_t n = r * gauges.size() + q;
      ASSERT_EQ(std::memcmp(&eta_rec[n], &g_eta[n], 8), 0) << "record " << r << " gauge " << q << ": " << eta_rec[n]
                                                           << " vs " << g_eta[n];
      ASSERT_EQ(std::memcmp(&u_rec[n], &g_u[n], 8), 0) << "record " << r << " gauge " << q;
      ASSERT_EQ(std::memcmp(&v_rec[n], &g_v[n], 8), 0) << "record " << r << " gauge " << q;
      if (r > 0) wet_changes += (g_eta[n] < -1e31) != (g_eta[n - gauges.size()] < -1e31);
    }
  }
  // The wave did reach the child and moved its shoreline at some gauge.
  double peak = 0;
  for (double e : g_eta) peak = std::max(peak, e);
  EXPECT_GT(peak, 0.05);
  EXPECT_LT(peak, 2.0);  // a 1 m hump: anything larger is an instability
  EXPECT_GT(wet_changes, 0);
  std::cout << "child dt " << child_dt << " s: " << g_time.size() << " records from t = " << g_time.front()
            << " to " << g_time.back() << " s, peak eta at gauges " << peak << " m, " << wet_changes
            << " wet/dry changes at gauges\n";
}

INSTANTIATE_TEST_SUITE_P(Nesting, ChildTimeStep, ::testing::Values(0.5, 0.3, 0.375, 1.5));

// A child outside its parent and a time step that is not > 0 are errors; any positive step is not (Cliffs'
// steps need not divide their parents').
TEST(Nesting, RejectsAChildOutsideItsParentOrAStepNotAboveZero) {
  scarp::Grid a, b;
  a.nx = a.ny = 10;
  a.x = scarp_test::linspace(0, 1, 10);
  a.y = a.x;
  a.dep.assign(100, 5.0);
  b = a;
  b.x = scarp_test::linspace(5, 1, 10);  // reaches x = 14 > 9
  std::vector<scarp::NestTree::GridSetup> s(2);
  s[0].grid = a;
  s[0].dt = 1.0;
  s[0].min_flow_depth_m = 0.01;
  s[1].grid = b;
  s[1].parent = 0;
  s[1].dt = 0.5;
  s[1].min_flow_depth_m = 0.01;
  s[1].name = "outside";
  EXPECT_THROW(scarp::NestTree(s, 0.0), scarp::Error);
  s[1].grid = a;
  s[1].name = "inside";
  for (double dt : {0.3, 1.5}) {
    s[1].dt = dt;
    EXPECT_NO_THROW(scarp::NestTree(s, 0.0)) << dt;
  }
  s[1].dt = 0;
  s[1].name = "no_dt";
  try {
    scarp::NestTree t(s, 0.0);
    FAIL() << "a time step of 0 s";
  } catch (const scarp::Error& e) {
    EXPECT_NE(std::string(e.what()).find("grid 'no_dt': its time step must be > 0"), std::string::npos) << e.what();
  }
}

}  // namespace

namespace {

// A nest of the test basin: the parent on a 100 m lattice, a child covering [x0, x0 + (m-1) dxc] x [y0, ...]
// with spacing dxc and time step dt_parent / ratio; the same hump starts in both (the child starts at once:
// still-sea threshold 0).
struct TwoLevel {
  scarp::Grid parent, child;
  std::unique_ptr<scarp::NestTree> tree;
  TwoLevel(double dxc, int m, int l, double x0, double y0, int ratio) {
    auto make = [](const std::vector<double>& x, const std::vector<double>& y) {
      scarp::Grid g;
      g.nx = static_cast<int>(x.size());
      g.ny = static_cast<int>(y.size());
      g.x = x;
      g.y = y;
      for (double yy : y)
        for (double xx : x) g.dep.push_back(basin_depth(xx, yy));
      return g;
    };
    parent = make(scarp_test::linspace(0, 100, 61), scarp_test::linspace(0, 100, 51));
    child = make(scarp_test::linspace(x0, dxc, m), scarp_test::linspace(y0, dxc, l));
    auto hump_state = [](const scarp::Grid& g) {
      std::vector<double> eta(g.size()), zero(g.size(), 0.0);
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i)
          eta[g.at(i, j)] = 0.5 * std::exp(-(std::pow(g.x[i] - 2800, 2) + std::pow(g.y[j] - 2500, 2)) / 1.2e5);
      return scarp::make_state(g, eta, zero, zero, 0.1);
    };
    std::vector<scarp::NestTree::GridSetup> s(2);
    for (auto& e : s) {
      e.min_flow_depth_m = 0.1;
      e.manning_n_squared = 0.0004;
      e.still_sea_threshold_m = 0.0;
    }
    s[0].grid = parent;
    s[0].dt = 1.0;
    s[0].initial_state = [this, hump_state](double) { return hump_state(parent); };
    s[1].grid = child;
    s[1].parent = 0;
    s[1].dt = 1.0 / ratio;
    s[1].name = "child";
    s[1].initial_state = [this, hump_state](double) { return hump_state(child); };
    tree = std::make_unique<scarp::NestTree>(s, 0.0);
    tree->start();
  }
};

// A child at the parent's own resolution, on the parent's nodes, reproduces the parent's solution bit for
// bit wherever its boundary cannot have reached yet: the stencil reaches one node per sweep, so after n steps
// every child node more than n nodes from the child's boundary depends only on the same initial data. Nearer the
// boundary the child's open-boundary edge update (forced by the parent's values) replaces the parent's interior
// update, a first-order difference that is bounded below.
TEST(Nesting, ChildAtParentResolutionReproducesTheParent) {
  TwoLevel t(100.0, 31, 31, 1300.0, 1000.0, 1);
  const int steps = 4;
  // A child steps once its parent's records reach past its next time, so it lags its parent by one parent
  // step: keep the parent's state of time `steps` and compare after the child has got there too.
  for (int k = 0; k < steps; ++k) ASSERT_TRUE(t.tree->step_root(false));
  const scarp::State p = t.tree->solver(0).state();
  ASSERT_TRUE(t.tree->step_root(false));
  ASSERT_EQ(t.tree->time(1), t.tree->time(0) - 1.0);
  const scarp::State& c = t.tree->solver(1).state();
  int identical = 0, compared = 0;
  double max_diff = 0, peak = 0;
  for (int j = 0; j < t.child.ny; ++j)
    for (int i = 0; i < t.child.nx; ++i) {
      const size_t kc = t.child.at(i, j), kp = t.parent.at(13 + i, 10 + j);
      const double ec = scarp::elevation(c, kc), ep = scarp::elevation(p, kp);
      const int from_edge = std::min({i, j, t.child.nx - 1 - i, t.child.ny - 1 - j});
      if (p.cel[kp] > t.tree->solver(0).celmin()) peak = std::max(peak, std::fabs(ep));
      // Within one sweep the front pass reads k-1 and k+1, the update the front of k-1 and k+1, the limiter the
      // updated k+-1: three nodes per sweep at most.
      if (from_edge > 3 * steps) {
        ++compared;
        identical += std::memcmp(&c.cel[kc], &p.cel[kp], 8) == 0 && std::memcmp(&c.xvel[kc], &p.xvel[kp], 8) == 0 &&
                     std::memcmp(&c.yvel[kc], &p.yvel[kp], 8) == 0;
      } else if (p.cel[kp] > t.tree->solver(0).celmin()) {
        max_diff = std::max(max_diff, std::fabs(ec - ep));
      }
    }
  EXPECT_GT(compared, 0);
  EXPECT_EQ(identical, compared) << "nodes out of reach of the child's boundary must be bitwise equal";
  std::cout << "child = parent resolution, " << steps << " steps: " << identical << "/" << compared
            << " interior nodes bitwise equal; near the boundary max |d eta| = " << max_diff << " m (peak " << peak
            << " m)\n";
  EXPECT_LT(max_diff, 0.05 * peak);
}

// A child refined 2x in space and time agrees with the parent where their nodes coincide, to the order of the
// interpolation and of the discretisation: the RMS surface difference over the child stays a small fraction of
// the wave height as the wave crosses it (measured 1.6%). The largest single difference (20% of the peak) is at
// the moving shoreline, where the two resolutions flood different nodes.
TEST(Nesting, RefinedChildAgreesWithTheParent) {
  TwoLevel t(50.0, 41, 41, 1300.0, 1000.0, 2);
  double max_diff = 0, peak = 0, sum2 = 0;
  long count = 0;
  // The child lags its parent (it steps once the parent's records reach past its next time): compare the
  // parent's state of time tp with the child's when the child reaches tp.
  double target = -1;
  scarp::State c;
  t.tree->set_step_hook([&](int g, long, double time) {
    if (g == 1 && time == target) c = t.tree->solver(1).state();
  });
  for (int k = 0; k < 120; ++k) {
    const bool check = (k % 10 == 9);
    const scarp::State p = t.tree->solver(0).state();
    target = check ? t.tree->time(0) : -1;
    c.cel.clear();
    ASSERT_TRUE(t.tree->step_root(false));
    if (!check) continue;
    ASSERT_FALSE(c.cel.empty()) << "the child did not reach t = " << target;
    for (int j = 0; j < t.child.ny; j += 2)
      for (int i = 0; i < t.child.nx; i += 2) {
        const size_t kc = t.child.at(i, j), kp = t.parent.at(13 + i / 2, 10 + j / 2);
        if (!(p.cel[kp] > t.tree->solver(0).celmin() && c.cel[kc] > t.tree->solver(1).celmin())) continue;
        const double d = scarp::elevation(c, kc) - scarp::elevation(p, kp);
        max_diff = std::max(max_diff, std::fabs(d));
        sum2 += d * d;
        ++count;
        peak = std::max(peak, std::fabs(scarp::elevation(p, kp)));
      }
  }
  const double rms = std::sqrt(sum2 / count);
  std::cout << "child refined 2x: at coincident wet nodes RMS |d eta| " << rms << " m, max " << max_diff
            << " m, parent peak " << peak << " m\n";
  EXPECT_GT(peak, 0.05);
  EXPECT_LT(rms, 0.05 * peak);
}

}  // namespace
