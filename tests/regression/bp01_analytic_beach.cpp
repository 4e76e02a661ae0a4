// BP1 (NTHMP): solitary wave on a simple 1:19.85 beach against the analytic solution (Synolakis 1986/87).
// data/bp01_analytic_beach/README.md, data/METRICS.md. d = 1 m, so x/d = x in metres and tau = sqrt(d/g).
//
// Set-up: the Cliffs example grid slpbeach1D.nc (384 nodes, x positive seaward, dx 1 m on the flat down to 0.1 m
// on the slope), dt = 0.03 s, no friction. The IC eta = H sech^2(gamma (x - X1)), u = -sqrt(g/d) eta is
// evaluated on every wet node (dep > 0) -- at the initial shoreline the hump is ~1e-5 d, far below anything the
// comparison resolves, so it is applied there as well rather than cut off -- and eta = u = 0 on land.
// Model samples: linear in x between nodes and linear in time between steps; a sample touching a node that is
// dry (c <= celmin) at one of the two steps is "model dry" and dropped (METRICS §1), and the count is printed.
#include <gtest/gtest.h>

#include <iostream>

#include "../support/metrics.hpp"
#include "support/precision.hpp"

using namespace scarp_test;

namespace {

const double kTau = std::sqrt(1.0 / 9.8);  // sqrt(d/g), g = 9.8 as in the benchmark
constexpr double kDt = 0.03;

scarp::Grid slope_grid() {
  return scarp::read_cliffs_grid(data_path("bp01_analytic_beach/cliffs_inputs/slpbeach1D.nc"), false);
}

struct Bp1Result {
  std::vector<Errors> profiles;
  Errors ts025, ts995;
  double dry_from = kNaN, dry_to = kNaN;  // model dry interval at x/d = 0.25 (t/tau), first one after t/tau 40
  double runup_maxe = kNaN, runup_ground = kNaN, runup_ground_t = kNaN;
  int runup_node = -1;
};

// export_tag non-empty: the compared series and the figures go to SCARP_VALIDATION_EXPORT (metrics.hpp) as
// <tag>_profile_t<t/tau>.csv, <tag>_gauge_<x/d>.csv and <tag>_figures.csv.
Bp1Result run_bp1(double min_flow_depth_m, const std::string& export_tag = "") {
  const scarp::Grid g = slope_grid();
  const Solitary w = solitary(0.019);
  Run1D run(g, kDt, min_flow_depth_m, 0.0, solitary_state(g, w, min_flow_depth_m));

  // Profiles: 5 lines of header, then x/d and 8 columns t/tau = 35..70.
  auto prof = read_table(data_path("bp01_analytic_beach/canonical_profiles.txt"), 5);
  std::vector<size_t> pid;
  std::vector<Series> pref;
  for (int c = 0; c < 8; ++c) {
    Series s = columns(prof, 0, static_cast<size_t>(c + 1));
    const double t = (35.0 + 5.0 * c) * kTau;
    pid.push_back(run.add(std::vector<double>(s.size(), t), s.x));
    pref.push_back(s);
  }
  // Time series: columns 1-2 (x/d = 0.25), 3-4 (x/d = 9.95), t/tau <= 120.
  auto ts = read_table(data_path("bp01_analytic_beach/canonical_ts.txt"), 5);
  Series g1 = columns(ts, 0, 1), g2 = columns(ts, 2, 3);
  auto times = [](const Series& s) {
    std::vector<double> t;
    for (double v : s.x) t.push_back(v * kTau);
    return t;
  };
  const size_t id1 = run.add(times(g1), std::vector<double>(g1.size(), 0.25));
  const size_t id2 = run.add(times(g2), std::vector<double>(g2.size(), 9.95));
  run.run_until(120.0 * kTau + kDt);

  Bp1Result r;
  for (int c = 0; c < 8; ++c) r.profiles.push_back(compare(run.result(pid[static_cast<size_t>(c)]), pref[static_cast<size_t>(c)].v));
  r.ts025 = compare(run.result(id1), g1.v);
  r.ts995 = compare(run.result(id2), g2.v);
  const auto& m1 = run.result(id1);
  for (size_t k = 0; k < g1.size(); ++k) {
    if (g1.x[k] < 40.0) continue;
    if (std::isnan(m1[k]) && std::isnan(r.dry_from)) r.dry_from = g1.x[k];
    if (!std::isnan(m1[k]) && !std::isnan(r.dry_from) && std::isnan(r.dry_to)) r.dry_to = g1.x[k];
  }
  auto ru = runup_maxe(g, run.solver().state(), run.solver().celmin());
  r.runup_node = ru.first;
  r.runup_maxe = ru.second;
  r.runup_ground = run.max_wet_ground();
  r.runup_ground_t = run.max_wet_ground_time() / kTau;
  if (!export_tag.empty()) {
    std::vector<std::pair<std::string, double>> fig;
    for (int c = 0; c < 8; ++c) {
      const size_t k = static_cast<size_t>(c);
      const std::string t = std::to_string(35 + 5 * c);
      export_columns(export_tag + "_profile_t" + t, {"x_over_d", "model", "analytic"},
                     {pref[k].x, run.result(pid[k]), pref[k].v});
      auto e = error_values("profile_t" + t + "_", r.profiles[k]);
      fig.insert(fig.end(), e.begin(), e.end());
    }
    export_columns(export_tag + "_gauge_0.25", {"t_over_tau", "model", "analytic"}, {g1.x, run.result(id1), g1.v});
    export_columns(export_tag + "_gauge_9.95", {"t_over_tau", "model", "analytic"}, {g2.x, run.result(id2), g2.v});
    for (auto e : {error_values("gauge_0.25_", r.ts025), error_values("gauge_9.95_", r.ts995)})
      fig.insert(fig.end(), e.begin(), e.end());
    fig.insert(fig.end(), {{"dry_from_t_over_tau", r.dry_from}, {"dry_to_t_over_tau", r.dry_to},
                           {"runup_maxe", r.runup_maxe}, {"runup_ground", r.runup_ground},
                           {"min_flow_depth_m", min_flow_depth_m}});
    export_values(export_tag + "_figures", fig);
  }
  return r;
}

void report(const Bp1Result& r, double min_flow_depth_m) {
  std::cout << "BP1 H/d = 0.019, h_min = " << min_flow_depth_m << " m, dt = " << kDt << " s\n";
  for (int c = 0; c < 8; ++c)
    std::cout << "  profile t/tau = " << 35 + 5 * c << ": " << describe(r.profiles[static_cast<size_t>(c)]) << "\n";
  std::cout << "  gauge x/d = 0.25: " << describe(r.ts025) << "\n";
  std::cout << "  gauge x/d = 9.95: " << describe(r.ts995) << "\n";
  std::cout << "  model dry at x/d = 0.25 from t/tau ~ " << r.dry_from << " to " << r.dry_to
            << " (analytic: 66.7 - 81.8)\n";
  std::cout << std::setprecision(6) << "  run-up: MaxE at leftmost ever-wet node " << r.runup_node + 1 << " = "
            << r.runup_maxe << " (E_R " << pct(rel_err(r.runup_maxe, 0.0890)) << " vs 0.0890 law, "
            << pct(rel_err(r.runup_maxe, 0.0909)) << " vs 0.0909 profile)\n"
            << "          highest wet ground = " << r.runup_ground << " at t/tau = " << r.runup_ground_t << " (E_R "
            << pct(rel_err(r.runup_ground, 0.0890)) << ")\n";
}

}  // namespace

// Acceptance (README / METRICS §6): 5% for every NRMSD, every |MAX| and the run-up.
TEST(Bp1AnalyticBeach, ProfilesGaugesRunup_H0190) {
  Stopwatch sw;
  const double min_flow_depth_m = 0.002;  // Cliffs' BP1 set-up (2 mm); the example parameter file's 3 mm is reported below
  Bp1Result r = run_bp1(min_flow_depth_m, "bp01");
  report(r, min_flow_depth_m);
  for (int c = 0; c < 8; ++c) {
    const Errors& e = r.profiles[static_cast<size_t>(c)];
    SCOPED_TRACE("profile t/tau = " + std::to_string(35 + 5 * c));
    EXPECT_GT(e.n, 100);
    EXPECT_LT(e.nrmsd, 0.05);
    EXPECT_LT(std::fabs(e.max_err), 0.05);
  }
  // 1200 samples: 152 are analytic-dry (NaN, t/tau 66.7-81.8) and ~100 more model-dry (see below).
  EXPECT_GT(r.ts025.n, 900);
  EXPECT_LT(r.ts025.nrmsd, 0.05);
  EXPECT_LT(std::fabs(r.ts025.max_err), 0.05);
  EXPECT_EQ(r.ts995.n, 480);
  EXPECT_LT(r.ts995.nrmsd, 0.05);
  EXPECT_LT(std::fabs(r.ts995.max_err), 0.05);
  // The dry period at x/d = 0.25: it must start with the analytic one (66.7 tau). It ends later than the
  // analytic 81.8 tau because of h_min, not of the dynamics: the analytic flow depth there is 0.0005 d at
  // 82 tau and the model's left bracketing node (x = 0.153, depth 0.0077) needs eta > -0.0057 to hold
  // more than 2 mm, which the analytic curve at x/d = 0.25 reaches only at ~91 tau (model: wet again at 91.6).
  EXPECT_NEAR(r.dry_from, 66.7, 1.0);
  EXPECT_GE(r.dry_to, 81.8);
  EXPECT_LE(r.dry_to, 93.0);
  // Run-up: MaxE at the highest ever-wet node. The highest wet ground elevation alone is quantised by the
  // 0.1 d node spacing on the slope (0.005 d = 6% of R) and lies below the water line by up to one node, so it
  // is reported, not asserted.
  EXPECT_LT(std::fabs(rel_err(r.runup_maxe, 0.0890)), 0.05);
  std::cout << "  runtime " << sw.seconds() << " s\n";
}

// The same with the example parameter file's h_min = 3 mm: reported, same acceptance.
TEST(Bp1AnalyticBeach, ProfilesGaugesRunup_H0190_hmin3mm) {
  const double min_flow_depth_m = 0.003;
  Bp1Result r = run_bp1(min_flow_depth_m);
  report(r, min_flow_depth_m);
  for (int c = 0; c < 8; ++c) {
    const Errors& e = r.profiles[static_cast<size_t>(c)];
    SCOPED_TRACE("profile t/tau = " + std::to_string(35 + 5 * c));
    EXPECT_LT(e.nrmsd, 0.05);
    EXPECT_LT(std::fabs(e.max_err), 0.05);
  }
  EXPECT_LT(r.ts025.nrmsd, 0.05);
  EXPECT_LT(std::fabs(r.ts025.max_err), 0.05);
  EXPECT_LT(r.ts995.nrmsd, 0.05);
  EXPECT_LT(std::fabs(r.ts995.max_err), 0.05);
  EXPECT_LT(std::fabs(rel_err(r.runup_maxe, 0.0890)), 0.05);
}

// H/d = 0.0185 from the Cliffs example IC files (solitary.0185_h/_u.nc, §4), h_min = 3 mm, 2000 steps: the
// Cliffs slope-beach example itself. Run-up vs the law's 0.0861 and Cliffs' reported 0.087.
TEST(Bp1AnalyticBeach, CliffsExampleRunup_H0185) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts the original program's exact runup");
  const scarp::Grid g = slope_grid();
  const double min_flow_depth_m = 0.003;
  scarp::State s0 = cliffs_ic_state(g, data_path("bp01_analytic_beach/cliffs_inputs/solitary.0185"), min_flow_depth_m);
  int wet0 = 0;
  double max0 = -1;
  for (int i = 0; i < g.nx; ++i)
    if (s0.cel[static_cast<size_t>(i)] > std::sqrt(SCARP_G * min_flow_depth_m)) {
      ++wet0;
      max0 = std::max(max0, scarp::elevation(s0, static_cast<size_t>(i)));
    }
  Run1D run(g, kDt, min_flow_depth_m, 0.0, s0);
  run.run_until(2000 * kDt - 1e-6);
  ASSERT_EQ(run.solver().steps(), 2000);
  auto ru = runup_maxe(g, run.solver().state(), run.solver().celmin());
  std::cout << std::setprecision(9) << "BP1 H/d = 0.0185 (Cliffs IC files), h_min = 3 mm, 2000 steps\n"
            << "  IC: " << wet0 << " wet nodes, max eta " << max0 << " (docs/scheme.md §13.1: 81, 0.01843788)\n"
            << "  run-up: MaxE at leftmost ever-wet node " << ru.first + 1 << " = " << ru.second
            << " (§13.1: node 287, 0.0851290524); E_R " << pct(rel_err(ru.second, 0.0861)) << " vs 0.0861 law, "
            << pct(rel_err(ru.second, 0.087)) << " vs Cliffs' reported 0.087\n"
            << "  highest wet ground " << run.max_wet_ground() << " at t/tau " << run.max_wet_ground_time() / kTau
            << "\n";
  EXPECT_EQ(wet0, 81);
  // This run is the Cliffs slope-beach example itself: the original program's maxwave has its leftmost
  // non-NaN node at 287 with MaxE = 0.0851290524 (float32), so the IC reading and the solver must give
  // exactly that float32 value.
  EXPECT_EQ(ru.first + 1, 287);
  EXPECT_EQ(static_cast<float>(ru.second), 0.0851290524f);
  EXPECT_LT(std::fabs(rel_err(ru.second, 0.0861)), 0.05);
}
