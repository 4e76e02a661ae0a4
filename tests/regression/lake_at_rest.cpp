// Lake at rest on topography with shorelines: eta = 0, u = v = 0 must stay so (well-balancing of VTCS-2: at rest
// the flux difference ((c2 + cj)/2)(2 c2 - 2 cj) equals the bottom term g (d2 - dj) up to rounding; at a shore
// the mirror ghost has the node's own depth; at the open edges the still-water forcing matches the state).
//
// Checked after every step: no node changes wet/dry status (c > celmin), and the largest |eta| on wet nodes and
// |u|, |v| on all nodes over the run, which are printed and bounded.
#include <gtest/gtest.h>

#include <iostream>

#include "../support/metrics.hpp"
#include "support/precision.hpp"

using namespace scarp_test;

namespace {

struct RestResult {
  int flips = 0;          // node-steps whose wet/dry status differs from the initial one
  double max_eta = 0;     // max |eta| on wet nodes over the run
  double max_u = 0, max_v = 0;
  int wet = 0, dry = 0;   // initial counts
  int shore = 0;          // dry nodes with a wet 4-neighbour
  double max_eta0 = 0;    // max |eta| of the initial state (eta = c*c/g - dep is not exactly 0)
  long changed = 0;       // nodes whose (cel, xvel, yvel) differ bitwise from the initial state at the end
};

RestResult run_rest(const scarp::Grid& g, double dt, double min_flow_depth_m, double manning_n_squared, int steps) {
  std::vector<double> zero(g.size(), 0.0);
  scarp::Solver s(g, dt, min_flow_depth_m, manning_n_squared);
  const scarp::State s0 = scarp::make_state(g, zero, zero, zero, min_flow_depth_m);
  s.set_state(s0);
  const double celmin = s.celmin();
  RestResult r;
  std::vector<char> wet0(g.size());
  for (size_t k = 0; k < g.size(); ++k) {
    wet0[k] = s0.cel[k] > celmin;
    (wet0[k] ? r.wet : r.dry)++;
    if (wet0[k]) r.max_eta0 = std::max(r.max_eta0, std::fabs(scarp::elevation(s0, k)));
  }
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      if (wet0[g.at(i, j)]) continue;
      bool nb = (i > 0 && wet0[g.at(i - 1, j)]) || (i < g.nx - 1 && wet0[g.at(i + 1, j)]) ||
                (j > 0 && wet0[g.at(i, j - 1)]) || (j < g.ny - 1 && wet0[g.at(i, j + 1)]);
      r.shore += nb;
    }
  for (int n = 0; n < steps; ++n) {
    s.step();
    const scarp::State& st = s.state();
    for (size_t k = 0; k < g.size(); ++k) {
      const bool w = st.cel[k] > celmin;
      if (w != static_cast<bool>(wet0[k])) ++r.flips;
      if (w) r.max_eta = std::max(r.max_eta, std::fabs(scarp::elevation(st, k)));
      r.max_u = std::max(r.max_u, std::fabs(st.xvel[k]));
      r.max_v = std::max(r.max_v, std::fabs(st.yvel[k]));
    }
  }
  const scarp::State& st = s.state();
  for (size_t k = 0; k < g.size(); ++k)
    r.changed += (st.cel[k] != s0.cel[k]) || (st.xvel[k] != s0.xvel[k]) || (st.yvel[k] != s0.yvel[k]);
  return r;
}

void print(const char* what, const RestResult& r) {
  std::cout << std::scientific << std::setprecision(3) << what << ": " << r.wet << " wet, " << r.dry << " dry ("
            << r.shore << " on a shoreline); wet/dry flips " << r.flips << "; max |eta| " << r.max_eta
            << " m (initial " << r.max_eta0 << "), max |u| " << r.max_u << " m/s, max |v| " << r.max_v
            << " m/s; nodes changed bitwise by the run: " << r.changed << "\n"
            << std::defaultfloat;
}

}  // namespace

// 2-D Cartesian basin, 60 x 50 (1204 m x 728 m), variable spacing (dx 10..30 m, dy 9..21 m): a beach rising to
// land (up to 14 m) along the west side and one along the north side, a Gaussian island emerging 14 m from the
// west beach, a seabed dip from 10 to 20 m, and a column of 50 nodes with 0 < dep = 1.06 mm < h_min (dry below
// datum) on the west beach. Depth 20 m offshore; open edges on the east and south (still water outside).
TEST(LakeAtRest, Basin2D) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts rest to double round-off (1e-14)");
  scarp::Grid g;
  g.nx = 60;
  g.ny = 50;
  double x = 0, y = 0;
  for (int i = 0; i < g.nx; ++i) {
    g.x.push_back(x);
    x += 20.0 * (1.0 + 0.5 * std::sin(0.3 * i));
  }
  for (int j = 0; j < g.ny; ++j) {
    g.y.push_back(y);
    y += 15.0 * (1.0 + 0.4 * std::cos(0.25 * j));
  }
  const double Lx = g.x.back(), Ly = g.y.back();
  g.dep.resize(g.size());
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double xi = g.x[static_cast<size_t>(i)], yj = g.y[static_cast<size_t>(j)];
      double d = std::min(20.0, 40.0 * (xi / Lx - 0.2));              // west beach: land for x < 0.2 Lx
      d = std::min(d, 20.0 - 60.0 * std::max(0.0, yj / Ly - 0.75));   // north beach: land beyond y ~ 0.86 Ly
      const double ri = std::hypot(xi - 0.6 * Lx, yj - 0.4 * Ly), rd = std::hypot(xi - 0.45 * Lx, yj - 0.2 * Ly);
      d -= 30.0 * std::exp(-(ri * ri) / (0.01 * Lx * Lx));           // island, top 14 m above datum
      d += 10.0 * std::exp(-(rd * rd) / (0.005 * Lx * Lx));          // dip, 10 m -> 20 m deep at its centre
      g.dep[g.at(i, j)] = d;
    }
  const double min_flow_depth_m = 0.01, dt = 0.25;  // Courant: c = sqrt(g 20) = 14 m/s, dy >= 9 m -> 0.39
  // No dry node may sit within rounding distance of the threshold (flood test: eta_{i-1} + d_i > min_flow_depth_m).
  double closest = 1e300;
  for (double d : g.dep) closest = std::min(closest, std::fabs(d - min_flow_depth_m));
  ASSERT_GT(closest, 1e-6);
  Stopwatch sw;
  RestResult r = run_rest(g, dt, min_flow_depth_m, 0.0, 1000);
  print("Lake at rest 2-D 60x50, 1000 steps", r);
  std::cout << "  runtime " << sw.seconds() << " s\n";
  ASSERT_GT(r.shore, 50);  // the case must really have shorelines
  EXPECT_EQ(r.flips, 0);
  // Measured: max |eta| = 3.6e-15 m, which is the initial state's own rounding (eta = c*c/g - dep, 1 ulp of a
  // 16-20 m depth), u = v = 0 exactly, and no node changes bitwise: the residual of the bottom-term balance
  // (~1e-15 m/s^2 per node) times dt is below half an ulp of P = 2c, so rest is a fixed point of the
  // arithmetic. Bounds: 4 ulps of the deepest depth (20 m) for eta and 1e-14 m/s for u, v, which still allows
  // a few-ulp residual from a differently rounded but balanced evaluation; an unbalanced bottom term, ghost
  // depth or edge forcing gives 1e-6 or more.
  EXPECT_LT(r.max_eta, 1.5e-14);
  EXPECT_LT(r.max_u, 1e-14);
  EXPECT_LT(r.max_v, 1e-14);
}

// 1-D: the BP1 grid (slpbeach1D.nc) with friction on (it acts only on velocity, so it must not matter at rest).
TEST(LakeAtRest, SlopeBeach1D) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts rest to double round-off (1e-14)");
  const scarp::Grid g =
      scarp::read_cliffs_grid(data_path("bp01_analytic_beach/cliffs_inputs/slpbeach1D.nc"), false);
  RestResult r = run_rest(g, 0.03, 0.003, 0.000225, 1000);
  print("Lake at rest 1-D slpbeach1D.nc, h_min 3 mm, n = 0.015, 1000 steps", r);
  EXPECT_EQ(r.flips, 0);
  // Measured: max |eta| 2.2e-16 m (1 ulp of the 1 m depth), u = 0 exactly, state bitwise unchanged. Bounds:
  // 4 ulps of the 1 m depth, and 1e-15 m/s.
  EXPECT_LT(r.max_eta, 1e-15);
  EXPECT_LT(r.max_u, 1e-15);
  EXPECT_LT(r.max_v, 1e-15);
}
