// Nested grids in one process (NestTree) give the same numbers, bit for bit, as Cliffs' two-stage workflow:
// a `scarp cliffs` parent run writing feed files for its child every step, then a `scarp cliffs` child run
// reading them as boundary input (numerics.md §10, §15). The child here is refined 2x in space and time and
// its nodes do not align with the parent's, so the space and time interpolation are both exercised.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "host/cliffs_inputs.hpp"
#include "host/nesting.hpp"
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

TEST(Nesting, OneProcessTreeEqualsCliffsTwoStageBitForBit) {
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
  write_params(dir / "child_params.txt", "child.nc", "", 0.5, 100000, 0, gauges);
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
    s.ground = 0.1;
    s.crough = 0.0004;
    s.cuke = 0.001;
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
  setups[1].dt = 0.5;
  setups[1].initial_state = [&](double) {
    scarp::State s;
    s.resize(child.size());
    s.dep = child.dep;
    for (size_t k = 0; k < child.size(); ++k) s.cel[k] = scarp::celerity_of_depth(child.dep[k], 0.1);
    return s;
  };
  scarp::NestTree tree(setups, 0.0);
  EXPECT_EQ(tree.ratio(1), 2);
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
  std::cout << "child: " << g_time.size() << " records from t = " << g_time.front() << " to " << g_time.back()
            << " s, peak eta at gauges " << peak << " m, " << wet_changes << " wet/dry changes at gauges\n";
}

TEST(Nesting, RejectsAChildOutsideItsParentAndABadTimeStep) {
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
  s[0].ground = 0.01;
  s[1].grid = b;
  s[1].parent = 0;
  s[1].dt = 0.5;
  s[1].ground = 0.01;
  s[1].name = "outside";
  EXPECT_THROW(scarp::NestTree(s, 0.0), scarp::Error);
  s[1].grid = a;
  s[1].dt = 0.3;
  s[1].name = "bad_dt";
  try {
    scarp::NestTree t(s, 0.0);
    FAIL() << "a time step of 0.3 s does not divide 1 s";
  } catch (const scarp::Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not divide"), std::string::npos) << e.what();
  }
}

}  // namespace
