// BP4 (NTHMP): solitary wave on a simple 1:19.85 beach against the Caltech laboratory data (Synolakis 1987).
// data/bp04_lab_beach/README.md, data/METRICS.md. d = 1 m, T = sqrt(d/g) with g = 9.8.
//
// Set-up as Cliffs' BP4 run: grid slpbeach1D.nc, dt = 0.03 s, h_min = 2 mm, Manning n = 0.015 (crough = n^2).
// Time origin: t = 0 is the initial condition with the crest at xs = x0 + L (README). The files agree with that
// origin: at t/T = 30 the measured crest is at x/d ~ 9, which is where a long wave started at 38.3 d reaches
// after 18.5 T on the flat and 11.5 T up the slope (x = (sqrt(x0) - t/(2 sqrt(x0)))^2 cot(beta) ~ 9.9 d).
// Model samples: linear in x between nodes and in time between steps; a measured point where the model is dry
// (a bracketing node at c <= celmin) is dropped (METRICS §1) and counted in the printout.
#include <gtest/gtest.h>

#include <iostream>

#include "../support/metrics.hpp"

using namespace scarp_test;

namespace {

const double kT = std::sqrt(1.0 / 9.8);
constexpr double kDt = 0.03;
constexpr double kGround = 0.002;
constexpr double kCrough = 0.000225;  // n = 0.015

scarp::Grid slope_grid() {
  return scarp::read_cliffs_grid(data_path("bp01_analytic_beach/cliffs_inputs/slpbeach1D.nc"), false);
}

// Lab run-up at H/d: linear interpolation between the mean R/d of the runs at the nearest H/d below and above.
double lab_runup(double hd) {
  auto rows = read_table(data_path("bp04_lab_beach/Lab_runup.txt"));
  double below = -1, above = 1e9;
  for (const auto& r : rows) {
    if (r[0] <= hd) below = std::max(below, r[0]);
    if (r[0] >= hd) above = std::min(above, r[0]);
  }
  auto mean_at = [&](double h) {
    double s = 0;
    int n = 0;
    for (const auto& r : rows)
      if (r[0] == h) {
        s += r[1];
        ++n;
      }
    return s / n;
  };
  const double rb = mean_at(below), ra = mean_at(above);
  if (above == below) return rb;
  return rb + (ra - rb) * (hd - below) / (above - below);
}

struct Bp4Result {
  std::vector<Errors> prof;
  double runup_maxe = kNaN, runup_ground = kNaN;
  bool finite = true;
};

Bp4Result run_bp4(const scarp::State& s0, const std::string& stem, const std::vector<int>& times) {
  const scarp::Grid g = slope_grid();
  Run1D run(g, kDt, kGround, kCrough, s0);
  std::vector<Series> ref;
  std::vector<size_t> ids;
  for (int t : times) {
    // Two H/d = 0.3 files are not sorted in x (t=20 repeats its tail); sorting only orders the points, each
    // measured point is compared with the model at its own x.
    Series s = columns(read_table(data_path("bp04_lab_beach/profs/" + stem + ".t=" + std::to_string(t))), 0, 1, true);
    ids.push_back(run.add(std::vector<double>(s.size(), t * kT), s.x));
    ref.push_back(s);
  }
  run.run_until(times.back() * kT + kDt);
  // Continue to 120 T for the run-up (max run-up is at ~55 T for the small wave).
  run.run_until(120 * kT);
  Bp4Result r;
  for (size_t k = 0; k < times.size(); ++k) r.prof.push_back(compare(run.result(ids[k]), ref[k].v));
  const scarp::State& s = run.solver().state();
  for (size_t k = 0; k < s.cel.size(); ++k)
    if (!std::isfinite(s.cel[k]) || !std::isfinite(s.xvel[k]) || !std::isfinite(s.hmax[k])) r.finite = false;
  r.runup_maxe = runup_maxe(g, s, run.solver().celmin()).second;
  r.runup_ground = run.max_wet_ground();
  return r;
}

}  // namespace

// Non-breaking H/d = 0.0185, analytic IC centred at xs = 38.34 d. Acceptance 10% (METRICS §6, lab criterion) for
// every profile's NRMSD and |MAX| and the run-up.
TEST(Bp4LabBeach, NonBreaking_H0185) {
  const scarp::Grid g = slope_grid();
  const Solitary w = solitary(0.0185);
  const std::vector<int> times{30, 40, 50, 60, 70};
  Bp4Result r = run_bp4(solitary_state(g, w, kGround), "Case0_0185", times);
  const double lab = lab_runup(0.0185);
  std::cout << "BP4 H/d = 0.0185, n = 0.015, h_min = 2 mm, IC crest at X1 = " << w.X1 << "\n";
  for (size_t k = 0; k < times.size(); ++k)
    std::cout << "  profile t/T = " << times[k] << ": " << describe(r.prof[k]) << "\n";
  std::cout << std::setprecision(5) << "  run-up: MaxE at leftmost ever-wet node " << r.runup_maxe << ", lab "
            << lab << " (E_R " << pct(rel_err(r.runup_maxe, lab)) << "; Cliffs reported 0.077), highest wet ground "
            << r.runup_ground << " (E_R " << pct(rel_err(r.runup_ground, lab)) << ")\n";
  ASSERT_TRUE(r.finite);
  for (size_t k = 0; k < times.size(); ++k) {
    SCOPED_TRACE("t/T = " + std::to_string(times[k]));
    EXPECT_GT(r.prof[k].n, 40);
    EXPECT_LT(r.prof[k].nrmsd, 0.10);
    EXPECT_LT(std::fabs(r.prof[k].max_err), 0.10);
  }
  EXPECT_LT(std::fabs(rel_err(r.runup_maxe, lab)), 0.10);
}

// Breaking H/d = 0.3 from the Cliffs IC files (solitary.30_h/_u.nc). A non-dispersive shallow-water model only
// approximates breaking (README), so the profile errors are reported and only sanity is asserted: finite state,
// profiles compared at most points, run-up within 30% of the lab value.
TEST(Bp4LabBeach, Breaking_H030) {
  const scarp::Grid g = slope_grid();
  scarp::State s0 = cliffs_ic_state(g, data_path("bp04_lab_beach/cliffs_inputs/solitary.30"), kGround);
  const std::vector<int> times{15, 20, 25, 30};
  Bp4Result r = run_bp4(s0, "Case0_3", times);
  const double lab = lab_runup(0.3);
  std::cout << "BP4 H/d = 0.3 (Cliffs IC files), n = 0.015, h_min = 2 mm\n";
  for (size_t k = 0; k < times.size(); ++k)
    std::cout << "  profile t/T = " << times[k] << ": " << describe(r.prof[k]) << "\n";
  std::cout << std::setprecision(5) << "  run-up: MaxE at leftmost ever-wet node " << r.runup_maxe << ", lab "
            << lab << " (E_R " << pct(rel_err(r.runup_maxe, lab)) << "), highest wet ground " << r.runup_ground
            << " (E_R " << pct(rel_err(r.runup_ground, lab)) << ")\n";
  ASSERT_TRUE(r.finite);
  for (size_t k = 0; k < times.size(); ++k) {
    SCOPED_TRACE("t/T = " + std::to_string(times[k]));
    EXPECT_TRUE(std::isfinite(r.prof[k].nrmsd));
    EXPECT_GT(r.prof[k].n, 40);
  }
  EXPECT_LT(std::fabs(rel_err(r.runup_maxe, lab)), 0.30);
}
