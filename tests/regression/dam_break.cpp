// 1-D dam break on a flat bottom against the Ritter (dry bed) and Stoker (wet bed) solutions.
//
// Set-up: x = -300 .. 500 m, dx = 1 m (801 nodes), dam at x = 0, h0 = 2.5 m on the left. dep = 2.5 m everywhere
// (flat bottom) and eta = -2.5 m (dry) or -2.0 m (h_r = 0.5 m) on the right. h_min = 1e-3 m, no friction.
// dt = 0.05 s: Courant (|u| + c) dt/dx <= 2 c0 dt/dx = 0.495 for the fastest characteristic of the Ritter
// solution (u = 2 c0 at the front) and 0.25 for c0 itself. Compared at t = 36 s (720 steps), when the rarefaction
// head is at -c0 t = -178 m and the Ritter front at 2 c0 t = +356 m, so no wave reaches either end.
// Ends: the left end is open onto still water of depth 2.5 m, which is the state there. On the right the open
// boundary would feed still water at eta = 0 (depth 2.5 m), inconsistent with the 0.5 m bed of the Stoker case,
// so in that case the last node is made land (dep = -100 m), a wall that nothing reaches before t = 36 s.
//
// Each case is also run at dx = 0.5 m (dt = 0.025 s, same Courant number) to see how the errors converge.
//
// Error measures (printed, all normalised):
//   L1 = sum |h_model - h_exact| dx over the disturbed region plus 20 m at each end, divided by h0 times the
//        length of the disturbed region ([-c0 t, 2 c0 t] for Ritter, [-c0 t, S t] for Stoker; h_model = 0 on dry
//        nodes);
//   front / shock position errors as a fraction of the distance the exact front / shock travelled;
//   plateau (Stoker middle state) depth and velocity errors, relative.
#include <gtest/gtest.h>

#include <functional>
#include <iostream>

#include "../support/metrics.hpp"
#include "support/precision.hpp"

using namespace scarp_test;

namespace {

constexpr double kG = SCARP_G;
constexpr double kH0 = 2.5, kT = 36.0, kGround = 1e-3;
constexpr double kX0 = -300.0, kX1 = 500.0;

struct DamBreak {
  double dx = 1.0;
  scarp::Grid grid;
  scarp::State state;
  double celmin = 0;
};

DamBreak run_dam_break(double h_right, double dx = 1.0) {
  const double dt = 0.05 * dx;  // Courant 2 c0 dt / dx = 0.495
  scarp::Grid g;
  g.nx = static_cast<int>(std::lround((kX1 - kX0) / dx)) + 1;
  g.ny = 1;
  for (int i = 0; i < g.nx; ++i) g.x.push_back(kX0 + dx * i);
  g.y = {0.0};
  g.dep.assign(g.size(), kH0);
  std::vector<double> eta(g.size(), 0.0), u(g.size(), 0.0), v(g.size(), 0.0);
  for (int i = 0; i < g.nx; ++i)
    if (g.x[static_cast<size_t>(i)] > 0) eta[static_cast<size_t>(i)] = h_right - kH0;
  if (h_right > 0) g.dep.back() = -100.0;  // wall at the right end (see above)
  scarp::Solver s(g, dt, kGround, 0.0);
  s.set_state(scarp::make_state(g, eta, u, v, kGround));
  const int steps = static_cast<int>(std::lround(kT / dt));
  for (int n = 0; n < steps; ++n) s.step();
  return {dx, g, s.state(), s.celmin()};
}

double depth(const DamBreak& d, size_t k) {
  return d.state.cel[k] > d.celmin ? (d.state.cel[k] * d.state.cel[k]) / kG : 0.0;
}

// The depth profile at t = 36 s against the exact solution, to SCARP_VALIDATION_EXPORT as <name>.csv (metrics.hpp).
void export_profile(const std::string& name, const DamBreak& d, const std::function<double(double)>& exact) {
  std::vector<double> h(d.grid.x.size()), e(d.grid.x.size());
  for (size_t k = 0; k < h.size(); ++k) {
    h[k] = d.grid.dep[k] < 0 ? kNaN : depth(d, k);  // NaN: the wall node of the Stoker case
    e[k] = exact(d.grid.x[k]);
  }
  export_columns(name, {"x_m", "model_h_m", "exact_h_m"}, {d.grid.x, h, e});
}

double l1_error(const DamBreak& d, const std::function<double(double)>& exact, double xa, double xb) {
  double s = 0;
  for (int i = 0; i < d.grid.nx; ++i) {
    const double x = d.grid.x[static_cast<size_t>(i)];
    if (x < xa || x > xb || d.grid.dep[static_cast<size_t>(i)] < 0) continue;
    s += std::fabs(depth(d, static_cast<size_t>(i)) - exact(x)) * d.dx;
  }
  return s;
}

// Rightmost x where the model depth crosses `level` downward (linear between nodes).
double crossing(const DamBreak& d, double level) {
  for (int i = d.grid.nx - 2; i >= 0; --i) {
    const double a = depth(d, static_cast<size_t>(i)), b = depth(d, static_cast<size_t>(i) + 1);
    if (a >= level && b < level) {
      const double xa = d.grid.x[static_cast<size_t>(i)], xb = d.grid.x[static_cast<size_t>(i) + 1];
      return xa + (a - level) / (a - b) * (xb - xa);
    }
  }
  return kNaN;
}

struct RitterErrors {
  double l1, front, at10, at1cm, dam;
  double xf, x10m, x1cmm, hdam;
};

RitterErrors ritter_errors(double dx) {
  const double c0 = std::sqrt(kG * kH0), t = kT;
  auto ritter = [&](double x) {
    const double xi = x / t;
    if (xi <= -c0) return kH0;
    if (xi >= 2 * c0) return 0.0;
    return (2 * c0 - xi) * (2 * c0 - xi) / (9 * kG);
  };
  DamBreak d = run_dam_break(0.0, dx);
  RitterErrors e;
  e.l1 = l1_error(d, ritter, -c0 * t - 20, 2 * c0 * t + 20) / (kH0 * 3 * c0 * t);
  e.xf = kNaN;  // model wet front: rightmost node with c > celmin
  for (int i = d.grid.nx - 1; i >= 0; --i)
    if (d.state.cel[static_cast<size_t>(i)] > d.celmin) {
      e.xf = d.grid.x[static_cast<size_t>(i)];
      break;
    }
  e.front = (e.xf - 2 * c0 * t) / (2 * c0 * t);
  // Where the depth is a given level: Ritter x = t (2 c0 - 3 sqrt(g level)).
  const double x10 = t * (2 * c0 - 3 * std::sqrt(0.1 * kG * kH0)), x1cm = t * (2 * c0 - 3 * std::sqrt(0.01 * kG));
  e.x10m = crossing(d, 0.1 * kH0);
  e.x1cmm = crossing(d, 0.01);
  e.at10 = (e.x10m - x10) / x10;
  e.at1cm = (e.x1cmm - x1cm) / x1cm;
  // Depth at the dam site: Ritter gives h = 4/9 h0 for all t > 0.
  e.hdam = depth(d, static_cast<size_t>(std::lround(-kX0 / dx)));
  e.dam = rel_err(e.hdam, 4 * kH0 / 9);
  if (dx == 1.0) {
    export_profile("dambreak_ritter", d, ritter);
    export_values("dambreak_ritter_figures", {{"l1", e.l1}, {"front", e.front}, {"x_front", e.xf},
                                              {"at_0.1h0", e.at10}, {"at_1cm", e.at1cm}, {"dam_depth", e.dam}});
  }
  return e;
}

}  // namespace

TEST(DamBreak, RitterDryBed) {
  const double c0 = std::sqrt(kG * kH0), t = kT;
  const RitterErrors a = ritter_errors(1.0), b = ritter_errors(0.5);
  std::cout << std::setprecision(5) << "Ritter dam break h0 = 2.5 m, t = 36 s, dt = 0.05 dx, h_min = 1 mm\n";
  for (const auto& [dx, e] : {std::pair<double, RitterErrors>{1.0, a}, {0.5, b}})
    std::cout << "  dx = " << dx << " m: L1(h) / (h0 * 3 c0 t) = " << pct(e.l1) << "; wet front (c > celmin) at x = "
              << e.xf << " m vs 2 c0 t = " << 2 * c0 * t << " m: " << pct(e.front) << "; h = 0.1 h0 at x = " << e.x10m
              << ": " << pct(e.at10) << "; h = 1 cm at x = " << e.x1cmm << ": " << pct(e.at1cm)
              << "; h at the dam " << e.hdam << " vs 4/9 h0: " << pct(e.dam) << "\n";
  // Bounds at dx = 1 m: the measured figures (L1 1.21%, 0.1 h0 point -7.24%, 1 cm point -40.8%, wet front
  // -46.1%, dam depth +0.24%) plus ~20% margin. The rarefaction is resolved (the dam-site depth is right and the
  // 0.1 h0 point converges at first order), but the vanishing film at the tip of the Ritter wave is not: the
  // Cliffs front (a flooded node takes at most half its neighbour's depth and no more than its velocity, and is
  // wet only above h_min) advances the wet edge at ~1.08 c0 instead of 2 c0 at dx = 1 m. The exact depth is below
  // 1 cm over the last 34 m and below 10 cm over the last 107 m before the front, so the lag costs little water.
  EXPECT_LT(a.l1, 0.015);
  EXPECT_LT(std::fabs(a.at10), 0.09);
  EXPECT_LT(std::fabs(a.at1cm), 0.45);
  EXPECT_LT(std::fabs(a.front), 0.50);
  EXPECT_LT(std::fabs(a.dam), 0.005);
  // Convergence dx = 1 -> 0.5 m (measured ratios: L1 1.86, 0.1 h0 point 2.07, wet front 1.41): first order in
  // the wave body, slower at the film front.
  EXPECT_GT(a.l1 / b.l1, 1.6);
  EXPECT_GT(std::fabs(a.at10 / b.at10), 1.7);
  EXPECT_GT(std::fabs(a.front / b.front), 1.2);
}

TEST(DamBreak, StokerWetBed) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts agreement with the exact solution to double round-off (1e-7)");
  const double hr = 0.5, c0 = std::sqrt(kG * kH0), cr = std::sqrt(kG * hr), t = kT;
  // Middle state h_m: the rarefaction gives u_m = 2 (c0 - c_m); the shock into still water of depth hr moves at
  // S = sqrt(g h_m (h_m + hr) / (2 hr)) with u_m = S (1 - hr / h_m). Bisection on h_m in (hr, h0).
  auto shock_speed = [&](double hm) { return std::sqrt(kG * hm * (hm + hr) / (2 * hr)); };
  auto f = [&](double hm) { return 2 * (c0 - std::sqrt(kG * hm)) - shock_speed(hm) * (1 - hr / hm); };
  double lo = hr, hi = kH0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? lo : hi) = mid;
  }
  const double hm = 0.5 * (lo + hi), cm = std::sqrt(kG * hm), um = 2 * (c0 - cm), S = shock_speed(hm);
  ASSERT_NEAR(f(hm), 0.0, 1e-12);
  auto stoker = [&](double x) {
    const double xi = x / t;
    if (xi <= -c0) return kH0;
    if (xi <= um - cm) return (2 * c0 - xi) * (2 * c0 - xi) / (9 * kG);
    if (xi <= S) return hm;
    return hr;
  };
  // The state a scheme that carries both Riemann invariants through the jump (P = u + 2c from the left, Q = u - 2c
  // from the right, the non-conservative characteristic form of VTCS-2) converges to:
  // u* = c0 - cr, c* = (c0 + cr) / 2.
  const double ui = c0 - cr, hi_ = ((c0 + cr) / 2) * ((c0 + cr) / 2) / kG;
  struct E {
    double l1, xs, es, xp, hp, up;
  };
  auto measure = [&](double dx) {
    DamBreak d = run_dam_break(hr, dx);
    E e;
    const double xa = -c0 * t - 20, xb = S * t + 20;
    e.l1 = l1_error(d, stoker, xa, xb) / (kH0 * (xb - xa - 40));
    e.xs = crossing(d, 0.5 * (hm + hr));
    e.es = (e.xs - S * t) / (S * t);
    e.xp = 0.5 * ((um - cm) * t + S * t);  // plateau: the middle of [ (u_m - c_m) t, S t ]
    const size_t kp = static_cast<size_t>(std::lround((e.xp - kX0) / dx));
    e.hp = depth(d, kp);
    e.up = d.state.xvel[kp];
    if (dx == 1.0) {
      export_profile("dambreak_stoker", d, stoker);
      export_values("dambreak_stoker_figures",
                    {{"l1", e.l1}, {"shock", e.es}, {"x_shock", e.xs}, {"S_t", S * t}, {"plateau_h", e.hp},
                     {"plateau_u", e.up}, {"h_m", hm}, {"u_m", um}, {"h_star", hi_}, {"u_star", ui}});
    }
    return e;
  };
  const E a = measure(1.0), b = measure(0.5);
  std::cout << std::setprecision(6) << "Stoker dam break h0 = 2.5 m, hr = 0.5 m, t = 36 s: h_m = " << hm
            << " m, u_m = " << um << " m/s, S = " << S << " m/s; invariant-continuous state h* = " << hi_
            << " m, u* = " << ui << " m/s\n";
  for (const auto& [dx, e] : {std::pair<double, E>{1.0, a}, {0.5, b}})
    std::cout << "  dx = " << dx << " m: L1(h) / (h0 * length) = " << pct(e.l1) << "; shock (h = (h_m + hr)/2) at x = "
              << e.xs << " vs S t = " << S * t << ": " << pct(e.es) << "; plateau at x = " << e.xp << ": h " << e.hp
              << " (" << pct(rel_err(e.hp, hm)) << " vs Stoker, " << std::scientific << rel_err(e.hp, hi_) << std::defaultfloat << " vs h*), u "
              << e.up << " (" << pct(rel_err(e.up, um)) << " vs Stoker, " << std::scientific << rel_err(e.up, ui) << std::defaultfloat << " vs u*)\n";
  // Measured at dx = 1 m: L1 3.26%, shock -16.25%, plateau h +3.10%, u -3.81%; at dx = 2 / 0.5 / 0.25 m the shock
  // error is -16.1 / -16.4 / -16.4% and the plateau identical: the scheme converges, but to the invariant-continuous state, not to the Stoker solution -- the
  // invariant form does not conserve momentum across the bore, so the bore is too slow and the plateau too deep.
  // This is Cliffs' numerics (reproduced bit for bit), not a defect of the port. Bounds: measured + ~10%.
  EXPECT_LT(a.l1, 0.036);
  EXPECT_LT(std::fabs(a.es), 0.18);
  EXPECT_LT(std::fabs(rel_err(a.hp, hm)), 0.035);
  EXPECT_LT(std::fabs(rel_err(a.up, um)), 0.042);
  // The plateau is the invariant-continuous state: measured relative differences 7e-10 / 9e-10 (h / u) at dx = 1 m
  // and 2e-15 at dx = 0.5 m (the remaining transient of the rarefaction/bore decays exponentially there).
  for (const E& e : {a, b}) {
    EXPECT_LT(std::fabs(rel_err(e.hp, hi_)), 1e-7);
    EXPECT_LT(std::fabs(rel_err(e.up, ui)), 1e-7);
  }
  // And the shock-speed error does not shrink with dx (the signature of a non-conservative scheme).
  EXPECT_NEAR(a.es, b.es, 0.005);
}
