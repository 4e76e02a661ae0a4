// Backend cross-validation: every backend compiled into this binary against the OpenMP reference, bitwise.
// Written once and instantiated per backend. A backend that is compiled in but cannot be created (e.g. no
// OpenCL device) FAILS the test: CI runs these on PoCL and must not skip them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>
#include <memory>
#include <string>
#include <vector>

#include "backends/backend.hpp"
#include "host/cliffs/cliffs_inputs.hpp"
#include "host/core/netcdf.hpp"
#include "support/parity_cases.hpp"

using scarp::Backend;
using scarp::Direction;
using scarp::Grid;
using scarp::State;

namespace {

// Index of the first element whose bits differ, or -1.
template <class T>
long first_bit_difference(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return 0;
  for (size_t k = 0; k < a.size(); ++k)
    if (std::memcmp(&a[k], &b[k], sizeof(T)) != 0) return static_cast<long>(k);
  return -1;
}

std::string where(const Grid& g, long k) {
  return "node (" + std::to_string(k % g.nx + 1) + ", " + std::to_string(k / g.nx + 1) + ")";
}

void expect_states_identical(const Grid& g, const State& ref, const State& got, double celmin, const std::string& when) {
  const char* names[5] = {"cel", "xvel", "yvel", "hmax", "velmax"};
  const std::vector<double>* r[5] = {&ref.cel, &ref.xvel, &ref.yvel, &ref.hmax, &ref.velmax};
  const std::vector<double>* c[5] = {&got.cel, &got.xvel, &got.yvel, &got.hmax, &got.velmax};
  for (int f = 0; f < 5; ++f) {
    long k = first_bit_difference(*r[f], *c[f]);
    ASSERT_EQ(k, -1) << when << ": " << names[f] << " differs first at " << where(g, k) << ": " << (*r[f])[k]
                     << " vs " << (*c[f])[k];
  }
  for (size_t k = 0; k < g.size(); ++k)
    ASSERT_EQ(ref.cel[k] > celmin, got.cel[k] > celmin) << when << ": wet masks differ at " << where(g, static_cast<long>(k));
}

// Copies of every field after every pass.
struct Capture : scarp::PassObserver {
  struct Pass {
    std::string name;
    Direction dir;
    std::vector<double> cel, xvel, yvel, hmax, velmax, fc, fu, fv;
    std::vector<unsigned char> flags, line_wet;
  };
  std::vector<Pass> passes;
  void pass(Direction dir, const char* name, const scarp::PassFields& f) override {
    passes.push_back({name, dir, f.cel, f.xvel, f.yvel, f.hmax, f.velmax, f.front_c, f.front_u, f.front_v,
                      f.front_flags, f.line_wet});
  }
};

// The first-arrival rule of docs/case-file.md ([output.maxima] arrival_threshold_m), written on the host from
// the documentation, in the kernels' precision (the host state holds scarp_real values exactly): the reference
// for Backend::update_arrival. arrival: s, NaN where not arrived.
void host_arrival(std::vector<double>& arrival, const State& s, double celmin, double threshold, double t) {
  const scarp_real cm = static_cast<scarp_real>(celmin), th = static_cast<scarp_real>(threshold);
  for (size_t k = 0; k < arrival.size(); ++k) {
    const scarp_real c = static_cast<scarp_real>(s.cel[k]);
    const scarp_real eta = (c * c) / SCARP_G - static_cast<scarp_real>(s.dep[k]);
    if (std::isnan(arrival[k]) && c > cm && std::fabs(eta) > th)
      arrival[k] = static_cast<double>(static_cast<scarp_real>(t));
  }
}

class BackendParity : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Backend> candidate(const scarp::SweepGeometry& geo) {
    try {
      return scarp::make_backend(GetParam(), geo);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "backend '" << GetParam() << "' is compiled in but cannot run here: " << e.what();
      return nullptr;
    }
  }

  // Runs `steps` steps on the reference and the candidate from the same state and compares after every step
  // (the states every 10 steps; the first-arrival times, checked at every step, at the end, also against the
  // host's rule).
  void compare_runs(const Grid& g, const State& start, double dt, double min_flow_depth_m, double manning_n_squared, int steps,
                    const std::vector<double>* west = nullptr, const std::vector<double>* east = nullptr,
                    const std::vector<double>* south = nullptr, const std::vector<double>* north = nullptr,
                    bool expect_wet_dry_change = true) {
    auto geo = scarp::make_geometry(g, dt, min_flow_depth_m, manning_n_squared);
    auto ref = scarp::make_backend("openmp", geo);
    auto cand = candidate(geo);
    if (!cand) return;
    ref->upload(start);
    cand->upload(start);
    State a = start, b = start;
    scarp::SweepForcing fx, fy;
    if (west) fx = {west->data(), east->data()};
    if (south) fy = {south->data(), north->data()};
    const double threshold = 0.01;  // m
    std::vector<double> arrival_host(g.size(), NAN);
    host_arrival(arrival_host, start, geo.celmin(), threshold, 0.0);
    for (auto* be : {ref.get(), cand.get()}) be->update_arrival(0.0, threshold);
    for (int s = 1; s <= steps; ++s) {
      for (auto* be : {ref.get(), cand.get()}) {
        be->sweep(Direction::x, fx);
        be->sweep(Direction::y, fy);
        be->update_max();
        be->update_arrival(s * dt, threshold);
      }
      ref->download(a);
      host_arrival(arrival_host, a, geo.celmin(), threshold, s * dt);
      if (s % 10 == 0 || s == steps) {
        ref->download(a);
        cand->download(b);
        expect_states_identical(g, a, b, geo.celmin(), "step " + std::to_string(s));
        if (::testing::Test::HasFatalFailure()) return;
      }
    }
    std::vector<double> arrival_ref, arrival_cand;
    ref->download_arrival(arrival_ref);
    cand->download_arrival(arrival_cand);
    const long k = first_bit_difference(arrival_ref, arrival_cand);
    EXPECT_EQ(k, -1) << "arrival times differ first at " << where(g, k) << ": " << arrival_ref[k] << " vs "
                     << arrival_cand[k];
    const long h = first_bit_difference(arrival_host, arrival_ref);
    EXPECT_EQ(h, -1) << "arrival time differs from the host rule first at " << where(g, h) << ": " << arrival_host[h]
                     << " vs " << arrival_ref[h];
    const long arrived = std::count_if(arrival_ref.begin(), arrival_ref.end(), [](double v) { return !std::isnan(v); });
    RecordProperty("arrived_nodes", static_cast<int>(arrived));
    EXPECT_GT(arrived, 0) << "the wave should reach some node";
    // The run must have exercised the shoreline: some node changed wet/dry status.
    int changed = 0;
    for (size_t k = 0; k < g.size(); ++k) changed += (start.cel[k] > geo.celmin()) != (a.hmax[k] > geo.celmin());
    RecordProperty("wet_dry_changes", changed);
    if (expect_wet_dry_change) {
      EXPECT_GT(changed, 0) << "the run should flood or dry some node";
    }
  }
};

TEST_P(BackendParity, EveryPassOnRandomPhysicalStates) {
  const Grid g = scarp_test::island_basin(37, 29);
  const double min_flow_depth_m = 0.01;
  auto geo = scarp::make_geometry(g, 0.2, min_flow_depth_m, 0.000625);
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const State s = scarp_test::random_state(g, min_flow_depth_m, seed);
    auto ref = scarp::make_backend("openmp", geo);
    auto cand = candidate(geo);
    if (!cand) return;
    Capture cr, cc;
    ref->set_pass_observer(&cr);
    cand->set_pass_observer(&cc);
    std::vector<double> low(3 * 37, 0.0), high(3 * 37, 0.0);
    for (size_t k = 0; k < low.size(); ++k) low[k] = 0.05 * std::sin(0.3 * k + seed), high[k] = 0.03 * std::cos(0.2 * k);
    for (auto p : {std::make_pair(ref.get(), &cr), std::make_pair(cand.get(), &cc)}) {
      p.first->upload(s);
      for (int step = 0; step < 3; ++step) {
        p.first->sweep(Direction::x, {low.data(), high.data()});
        p.first->sweep(Direction::y, {low.data(), high.data()});
        p.first->update_max();
      }
    }
    ASSERT_EQ(cr.passes.size(), cc.passes.size());
    ASSERT_EQ(cr.passes.size(), 27u);  // 3 steps x (4 passes x 2 sweeps + max)
    int flooded = 0;
    for (size_t p = 0; p < cr.passes.size(); ++p) {
      const auto &A = cr.passes[p], &B = cc.passes[p];
      const std::string when = "seed " + std::to_string(seed) + ", pass " + std::to_string(p) + " (" +
                               (A.dir == Direction::x ? "x " : "y ") + A.name + ")";
      ASSERT_EQ(A.name, B.name);
      for (auto [ra, rb, nm] : {std::make_tuple(&A.cel, &B.cel, "cel"), std::make_tuple(&A.xvel, &B.xvel, "xvel"),
                                std::make_tuple(&A.yvel, &B.yvel, "yvel"), std::make_tuple(&A.hmax, &B.hmax, "hmax"),
                                std::make_tuple(&A.velmax, &B.velmax, "velmax")}) {
        long k = first_bit_difference(*ra, *rb);
        ASSERT_EQ(k, -1) << when << ": " << nm << " differs at " << where(g, k);
      }
      if (A.name == "max") continue;
      ASSERT_EQ(A.line_wet, B.line_wet) << when;
      // Scratch (post-front state and flags) on the swept lines.
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const size_t k = g.at(i, j);
          if (!A.line_wet[static_cast<size_t>(A.dir == Direction::x ? j : i)]) continue;
          ASSERT_EQ(A.flags[k], B.flags[k]) << when << ": front flags at " << where(g, static_cast<long>(k));
          ASSERT_EQ(std::memcmp(&A.fc[k], &B.fc[k], 8), 0) << when << ": front c at " << where(g, static_cast<long>(k));
          ASSERT_EQ(std::memcmp(&A.fu[k], &B.fu[k], 8), 0) << when << ": front u at " << where(g, static_cast<long>(k));
          ASSERT_EQ(std::memcmp(&A.fv[k], &B.fv[k], 8), 0) << when << ": front v at " << where(g, static_cast<long>(k));
          flooded += (A.flags[k] & 3u) == 3u;
        }
    }
    EXPECT_GT(flooded, 0) << "the random states should flood some nodes";
  }
}

TEST_P(BackendParity, WholeRunBp1SlopeBeach) {
  // The Cliffs BP1 example: grid and initial conditions as scarp cliffs reads them.
  const std::string dir = std::string(SCARP_DATA_DIR) + "/bp01_analytic_beach/cliffs_inputs/";
  Grid g = scarp::read_cliffs_grid(dir + "slpbeach1D.nc", false);
  auto ic = scarp::read_initial_conditions(dir + "solitary.0185", std::nullopt);
  ASSERT_TRUE(ic);
  State s;
  s.resize(g.size());
  s.cel = g.dep;
  scarp::add_interpolated(*ic, ic->u->values, g, s.xvel);
  scarp::add_interpolated(*ic, ic->h->values, g, s.cel);
  for (double& c : s.cel) c = scarp::celerity_of_depth(c, 0.003);
  s.dep = g.dep;
  compare_runs(g, s, 0.03, 0.003, 0.0, 700);  // through the runup at t = 17 s and the start of the rundown
}

TEST_P(BackendParity, WholeRunDamBreakDryAndWet) {
  for (double h_right : {0.0, 0.5}) {
    Grid g;
    g.nx = 400;
    g.ny = 1;
    for (int i = 0; i < g.nx; ++i) g.x.push_back(i - 200.0);
    g.y = {0.0};
    g.dep.assign(g.size(), 2.5);
    std::vector<double> eta(g.size()), zero(g.size(), 0.0);
    for (int i = 0; i < g.nx; ++i) eta[static_cast<size_t>(i)] = g.x[static_cast<size_t>(i)] < 0 ? 0.0 : h_right - 2.5;
    compare_runs(g, scarp::make_state(g, eta, zero, zero, 0.001), 0.05, 0.001, 0.0, 400, nullptr, nullptr, nullptr,
                 nullptr, /*expect_wet_dry_change=*/h_right == 0.0);
  }
}

TEST_P(BackendParity, WholeRun2dRunupAroundAnIslandWithForcing) {
  const Grid g = scarp_test::island_basin(48, 40);
  std::vector<double> west(3 * 40, 0.0), east(3 * 40), south(3 * 48, 0.0), north(3 * 48);
  for (int j = 0; j < 40; ++j) east[static_cast<size_t>(3 * j + 2)] = 0.2, east[static_cast<size_t>(3 * j)] = -0.3;
  for (int i = 0; i < 48; ++i) north[static_cast<size_t>(3 * i + 2)] = 0.1;
  compare_runs(g, scarp_test::hump_state(g, 0.005, 1.5), 0.25, 0.005, 0.0004, 300, &west, &east, &south, &north);
}

TEST_P(BackendParity, WholeRunGeographicGrid) {
  const Grid g = scarp_test::island_basin(40, 36, /*spherical=*/true);
  compare_runs(g, scarp_test::hump_state(g, 0.01, 2.0), 0.2, 0.01, 0.000225, 300);
}

std::vector<std::string> candidates() {
  std::vector<std::string> c;
  for (auto& b : scarp::available_backends())
    if (b != "openmp") c.push_back(b);
  if (c.empty()) c.push_back("openmp");  // a build with no other backend still checks the harness itself
  return c;
}

INSTANTIATE_TEST_SUITE_P(Backends, BackendParity, ::testing::ValuesIn(candidates()),
                         [](const auto& info) { return info.param; });

TEST(OpenCLProgram, BuildsOnTheDeviceAndRunsAStep) {
#ifdef SCARP_HAVE_OPENCL
  // Building the backend builds the whole embedded program (kernels/cl/sweep.cl + kernels/*.h) for the device.
  const Grid g = scarp_test::island_basin(10, 8);
  auto geo = scarp::make_geometry(g, 0.1, 0.01, 0.0);
  std::unique_ptr<Backend> b;
  ASSERT_NO_THROW(b = scarp::make_backend("opencl", geo)) << "OpenCL is compiled in: an OpenCL fp64 device is required";
  b->upload(scarp_test::hump_state(g, 0.01, 1.0));
  b->sweep(Direction::x, {});
  b->sweep(Direction::y, {});
  b->update_max();
  State s = scarp_test::hump_state(g, 0.01, 1.0);
  b->download(s);
  for (double c : s.cel) ASSERT_TRUE(std::isfinite(c));
#else
  GTEST_SKIP() << "built without OpenCL (-DSCARP_WITH_OPENCL=OFF)";
#endif
}

}  // namespace

namespace {

// With a pass timer set, every backend runs its passes one at a time and times them: the results must not
// change by a bit, and every pass must have been timed.
TEST(PassTimer, SameBitsAndEveryPassTimed) {
  const Grid g = scarp_test::island_basin(160, 120);  // large enough for the OpenMP threads to be used
  const State start = scarp_test::hump_state(g, 0.01, 1.0);
  auto geo = scarp::make_geometry(g, 0.2, 0.01, 0.000225);
  for (const auto& name : scarp::available_backends()) {
    auto plain = scarp::make_backend("openmp", geo);
    auto timed = scarp::make_backend(name, geo);
    scarp::PassTimes times;
    timed->set_pass_timer(&times);
    plain->upload(start);
    timed->upload(start);
    for (int s = 0; s < 20; ++s)
      for (auto* b : {plain.get(), timed.get()}) {
        b->sweep(Direction::x, {});
        b->sweep(Direction::y, {});
        b->update_max();
      }
    State a = start, b = start;
    plain->download(a);
    timed->download(b);
    expect_states_identical(g, a, b, geo.celmin(), name + " with a pass timer");
    for (int p = 0; p < scarp::PassTimes::count; ++p)
      EXPECT_GT(times.seconds[p], 0.0) << name << ": pass '" << scarp::PassTimes::names[p] << "' not timed";
  }
}

}  // namespace
