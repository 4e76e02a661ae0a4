// Mass balance in closed basins (nothing reaches the open edges, so every change of the water volume is made by
// the scheme). Volume = water_volume(): sum of h * node area over wet nodes (c > celmin).
//
// What the Cliffs scheme allows (docs/scheme.md §7):
//  * it evolves the Riemann invariants P, Q (non-conservative form), so even in the wet interior mass is
//    conserved only to truncation error, not to rounding;
//  * flooding creates water: a newly flooded node starts at c = celmin (h = h_min) or, after the shoreline
//    limiter, up to half its neighbour's depth, taken from nowhere;
//  * drying destroys water: a node whose c falls to celmin or below is zeroed, dropping up to h_min, and a
//    negative reconstructed c (no positivity clip, §7.6) is dropped too.
// Printed: the relative volume change max over the run, the final one, and how many nodes changed wet/dry status.
#include <gtest/gtest.h>

#include <iostream>

#include "../support/metrics.hpp"

using namespace scarp_test;

namespace {

struct Balance {
  double v0 = 0, max_rel = 0, final_rel = 0;
  long flips = 0;       // node-steps with a wet/dry status different from the previous step
  int max_wet = 0, min_wet = 1 << 30;
  double max_runup_r = 0;  // farthest wet node from the basin centre, m
  bool edges_dry = true;   // no node of the outer rows/columns was ever wet
};

Balance run_balance(const scarp::Grid& g, const std::vector<double>& eta, double dt, double min_flow_depth_m, int steps) {
  std::vector<double> zero(g.size(), 0.0);
  scarp::Solver s(g, dt, min_flow_depth_m, 0.0);
  const scarp::State s0 = scarp::make_state(g, eta, zero, zero, min_flow_depth_m);
  s.set_state(s0);
  Balance b;
  b.v0 = scarp::water_volume(g, s0, s.celmin());
  std::vector<char> wet(g.size());
  for (size_t k = 0; k < g.size(); ++k) wet[k] = s0.cel[k] > s.celmin();
  const double xc = 0.5 * (g.x.front() + g.x.back()), yc = 0.5 * (g.y.front() + g.y.back());
  for (int n = 0; n < steps; ++n) {
    s.step();
    const scarp::State& st = s.state();
    const double rel = (scarp::water_volume(g, st, s.celmin()) - b.v0) / b.v0;
    b.max_rel = std::max(b.max_rel, std::fabs(rel));
    b.final_rel = rel;
    int nw = 0;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const size_t k = g.at(i, j);
        const bool w = st.cel[k] > s.celmin();
        if (w != static_cast<bool>(wet[k])) ++b.flips;
        wet[k] = w;
        if (!w) continue;
        ++nw;
        b.max_runup_r = std::max(b.max_runup_r, std::hypot(g.x[static_cast<size_t>(i)] - xc, g.y[static_cast<size_t>(j)] - yc));
        if (i == 0 || j == 0 || i == g.nx - 1 || j == g.ny - 1) b.edges_dry = false;
      }
    b.max_wet = std::max(b.max_wet, nw);
    b.min_wet = std::min(b.min_wet, nw);
  }
  return b;
}

scarp::Grid square_grid(int n, double dx) {
  scarp::Grid g;
  g.nx = g.ny = n;
  for (int i = 0; i < n; ++i) g.x.push_back(-0.5 * (n - 1) * dx + dx * i);
  g.y = g.x;
  g.dep.resize(g.size());
  return g;
}

void print(const char* what, const Balance& b) {
  std::cout << std::setprecision(4) << what << ": V0 = " << b.v0 << " m^3; |dV/V0| max over the run "
            << std::scientific << b.max_rel << ", final " << b.final_rel << std::defaultfloat
            << "; wet/dry changes " << b.flips << " (wet nodes " << b.min_wet << ".." << b.max_wet
            << "), farthest wet node " << b.max_runup_r << " m from the centre\n";
}

}  // namespace

// Paraboloid bowl (Thacker-like): dep = 2 (1 - r^2 / 150^2) m on an 80 x 80 grid, dx = dy = 5 m; the rim is
// land rising to 1.5 m above datum at the edge midpoints and 4.9 m at the corners. A 0.3 m Gaussian hump off
// centre sloshes and runs up and down the shores: the shoreline moves between r = 141 and 156 m (initially
// 150 m). dt = 0.4 s (Courant 0.38), 500 steps = 200 s, 1.3 periods of the bowl.
TEST(MassBalance, BowlWithMovingShoreline) {
  scarp::Grid g = square_grid(80, 5.0);
  std::vector<double> eta(g.size(), 0.0);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x[static_cast<size_t>(i)], y = g.y[static_cast<size_t>(j)];
      g.dep[g.at(i, j)] = 2.0 * (1.0 - (x * x + y * y) / (150.0 * 150.0));
      const double r2 = (x + 40) * (x + 40) + (y - 20) * (y - 20);
      eta[g.at(i, j)] = 0.3 * std::exp(-r2 / (30.0 * 30.0));
    }
  Stopwatch sw;
  Balance b = run_balance(g, eta, 0.4, 0.01, 500);
  print("Bowl, moving shoreline, h_min 1 cm, 500 steps", b);
  std::cout << "  runtime " << sw.seconds() << " s\n";
  ASSERT_TRUE(b.edges_dry);          // closed: nothing reached the open edges
  ASSERT_GT(b.max_runup_r, 155.0);   // the shoreline really moved (a node beyond r = 155 m was wet)
  ASSERT_GT(b.flips, 500);
  // Measured: |dV/V0| max 1.075e-2, a loss (769 m^3, 91% of the hump's own 848 m^3) that grows in steps while
  // the wave is on the shores. Water created by flooding and dropped by drying is ~213 m^3 each way and cancels
  // to 1 m^3; the loss is made by the invariant-form update of the thin shore-zone water. It grows with the
  // amplitude (A = 0.05 / 0.1 / 0.2 / 0.3 m: 2.9e-4 / 1.5e-3 / 6.2e-3 / 1.1e-2) and with a thinner h_min
  // (1 mm: 2.9e-2, 5 cm: 4.0e-3), and shrinks with the grid spacing (a 1-D analogue: 1.13 / 0.49 / 0.29% at
  // dx = 5 / 2.5 / 1.25 m). Bound = measured + 25%; PMEL-135 asks for 5%.
  EXPECT_LT(b.max_rel, 1.35e-2);
}

// Flat 10 m deep rectangular basin (60 x 40 nodes, dx = 10 m, dy = 8 m) walled by land 10 m above datum, a 5 cm
// hump: no node changes wet/dry status, so only the non-conservative interior update changes the volume.
TEST(MassBalance, WalledBasinNoWetDry) {
  scarp::Grid g;
  g.nx = 60;
  g.ny = 40;
  for (int i = 0; i < g.nx; ++i) g.x.push_back(10.0 * i);
  for (int j = 0; j < g.ny; ++j) g.y.push_back(8.0 * j);
  g.dep.assign(g.size(), 10.0);
  std::vector<double> eta(g.size(), 0.0);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      if (i < 2 || j < 2 || i >= g.nx - 2 || j >= g.ny - 2) g.dep[g.at(i, j)] = -10.0;  // two-node land rim
      const double x = g.x[static_cast<size_t>(i)] - 200, y = g.y[static_cast<size_t>(j)] - 180;
      eta[g.at(i, j)] = g.dep[g.at(i, j)] > 0 ? 0.05 * std::exp(-(x * x + y * y) / (40.0 * 40.0)) : 0.0;
    }
  Balance b = run_balance(g, eta, 0.4, 0.01, 500);  // c = 9.9 m/s, Courant 0.5 on dy = 8 m
  print("Walled flat basin, no wet/dry, 500 steps", b);
  ASSERT_TRUE(b.edges_dry);
  EXPECT_EQ(b.flips, 0);
  // Measured: |dV/V0| max 1.00e-6 (1.6 m^3, 0.6% of the hump's volume): truncation error of the non-conservative
  // interior update only, 10^4 times smaller than with a moving shoreline. Bound = measured + 30%.
  EXPECT_LT(b.max_rel, 1.3e-6);
}
