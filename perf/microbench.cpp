// scarp_microbench — Google Benchmark micro-benchmarks of the per-node pass bodies of kernels/sweep.h, one pass
// at a time over one line, plus whole-grid sweeps of every backend compiled in (perf/README.md).
//
// Line benchmarks (single thread, kernels called exactly as the OpenMP backend's fused line loop calls them:
// an x-sweep row, state and scratch with stride 1, zero curvature factor):
//   line_flag      scarp_line_is_wet over the line (returns at the first wet node)
//   line_flag_dry  the same on an all-dry line (scans every node: its worst case)
//   front          scarp_front_node, k = 0..n-1
//   update         scarp_update_node, k = 0..n-1 (inputs: the front pass's scratch)
//   shore          scarp_shore_node, k = 1..n-2 (inputs: the update pass's state)
//   edge           scarp_edge_node at k = 0 and k = n-1
//   max            scarp_max_node, i = 0..n-1
//   line_sweep     all five passes in a row, as OpenMP's sweep_block does for one row
// The line is a beach of n nodes, 10 m apart: dry land on the first ~9% (rising to the left), then water from
// 0.5 m to 50 m deep under a 0.3 m surface with a 0.5 m Gaussian hump, flowing shoreward (u < 0), friction
// n^2 = 0.000625 (n = 0.025), dt at Courant 0.5 on the deepest node. The front pass floods one node (the
// shoreline), so the shore limiter runs once per line; the left end is dry (its edge test fails), the right
// end is wet and forced (0.1 m/s along, 0.2 m elevation).
//
// Resetting. front, update and edge read only arrays that they do not write, so repeating them gives the same
// work every iteration. shore rewrites the flooded nodes in place: their pre-shore values are put back after
// every call, inside the timed region (two stores per flooded node, one node per line). line_sweep is double
// buffered: front reads state A, update/shore/edge write state B (update rewrites all of B every call). max
// runs in place on a running maximum that already holds the line's values after the first iteration (its
// steady state in a run: compares, no stores).
//
// Counters. items/s = line nodes per second (n per call for every pass, edge and line_flag included, so the
// per-pass ns/node add up to the cost of sweeping a line); s_per_node is its inverse. bytes/s counts, per
// node, the arrays each pass reads and writes (R = sizeof(scarp_real), flags 1 byte):
//   front 7R+1 (reads c,u,v,d; writes fc,fu,fv,flag), update 9R+1 (reads fc,fu,fv,flag,d,ds,curv; writes
//   c,u,v), shore 1 (reads the flag; flooded nodes touch more, not counted), max 7R (reads c,u,v,hmax,velmax;
//   writes hmax,velmax), line_flag R per node scanned, edge 2*(13R+2) per line (each end: fc,fu,fv,flag of
//   two nodes, two depths, ds, curv; writes c,u,v), line_sweep 16R+2 per node + the edge's 26R+4 per line.
// Grid benchmarks (grid_sweep_x / grid_sweep_y/<backend>/<N>): Backend::sweep of an N x N beach (scarp_bench's
// beachN: a beach and an island, a 1 m hump), 56 bytes per node as in scarp_bench (read h,u,v,d, write h,u,v in
// double). The state is uploaded once per benchmark and then advances sweep after sweep (a stable run of
// that direction only); every call blocks until its results are in place (backend.hpp).
//
//   scarp_microbench [--benchmark_filter=REGEX] [--benchmark_min_time=0.2] [--benchmark_out=FILE
//                    --benchmark_out_format=csv|json] [--kokkos-...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "backends/backend.hpp"
#include "backends/runtime.hpp"
#include "host/core/grid.hpp"
#include "host/core/solver.hpp"
#include "perf/bench_cases.hpp"

extern "C" {
#include "kernels/sweep.h"
}

namespace {

using Vec = std::vector<scarp_real>;
using Flags = std::vector<unsigned char>;
constexpr double R = sizeof(scarp_real);

// One line of realistic data with every pass's inputs, computed once.
struct LineData {
  int n = 0;
  scarp_line L{};
  scarp_sweep_params sp{};
  scarp_forcing low{}, high{};
  Vec dep, ds, curv;
  Vec cel, un, ut;        // pre-sweep state (inputs of front)
  Vec fc, fu, fv;         // post-front scratch (inputs of update and edge)
  Flags flg;
  Vec cel_up, un_up, ut_up;  // post-update state (inputs of shore)
  int scanned = 0;        // nodes line_flag reads before it finds the first wet one

  LineData(int nodes, bool all_dry = false) : n(nodes) {
    const size_t N = static_cast<size_t>(n);
    L.n = n;
    L.base = 0;
    L.stride = 1;
    L.sbase = 0;
    L.sstride = 1;
    L.dsbase = 0;
    L.dsstride = 1;
    L.cvbase = 0;
    L.cvstride = 1;
    const double min_flow_depth_m = 0.01, spacing = 10.0, dmax = 50.0;
    sp.min_flow_depth_m = static_cast<scarp_real>(min_flow_depth_m);
    sp.celmin = static_cast<scarp_real>(std::sqrt(9.8 * min_flow_depth_m));
    sp.manning_n_squared = static_cast<scarp_real>(0.000625);
    sp.dt = static_cast<scarp_real>(0.5 * spacing / std::sqrt(9.8 * (dmax + 2)));
    low = {0, 0, 0};
    high = {static_cast<scarp_real>(0.1), 0, static_cast<scarp_real>(0.2)};
    dep.assign(N, 0);
    cel.assign(N, 0);
    un.assign(N, 0);
    ut.assign(N, 0);
    ds.assign(N - 1, static_cast<scarp_real>(spacing));
    curv.assign(N, 0);
    const int ks = std::max(2, n * 9 / 100);  // first wet node
    for (int k = 0; k < n; ++k) {
      if (all_dry || k < ks) {
        dep[k] = static_cast<scarp_real>(-0.05 - 0.2 * (ks - 1 - k));  // land rising to the left
        continue;
      }
      const double d = 0.5 + (dmax - 0.5) * (k - ks) / (n - 1.0 - ks);
      const double g = (k - 0.6 * n) / (0.05 * n);
      const double eta = 0.3 + 0.5 * std::exp(-g * g);
      dep[k] = static_cast<scarp_real>(d);
      cel[k] = static_cast<scarp_real>(std::sqrt(9.8 * (d + eta)));
      un[k] = static_cast<scarp_real>(-0.3 + 0.1 * std::sin(0.1 * k));
      ut[k] = static_cast<scarp_real>(0.05 * std::cos(0.07 * k));
    }
    scanned = 0;
    while (scanned < n && cel[scanned] <= sp.celmin) ++scanned;
    scanned = std::min(n, scanned + 1);
    fc.assign(N, 0);
    fu.assign(N, 0);
    fv.assign(N, 0);
    flg.assign(N, 0);
    for (int k = 0; k < n; ++k)
      scarp_front_node(cel.data(), un.data(), ut.data(), dep.data(), fc.data(), fu.data(), fv.data(), flg.data(), L,
                       sp, k);
    cel_up = cel;
    un_up = un;
    ut_up = ut;
    for (int k = 0; k < n; ++k)
      scarp_update_node(fc.data(), fu.data(), fv.data(), flg.data(), dep.data(), ds.data(), curv.data(),
                        cel_up.data(), un_up.data(), ut_up.data(), L, sp, k);
  }
};

void set_counters(benchmark::State& state, int n, double bytes_per_call) {
  const int64_t it = state.iterations();
  state.SetItemsProcessed(it * n);
  state.SetBytesProcessed(static_cast<int64_t>(static_cast<double>(it) * bytes_per_call));
  state.counters["s_per_node"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_line_flag(benchmark::State& state, bool dry) {
  const LineData d(static_cast<int>(state.range(0)), dry);
  const scarp_real* cel = d.cel.data();
  for (auto _ : state) {
    benchmark::DoNotOptimize(cel);
    int wet = scarp_line_is_wet(cel, d.L, d.sp.celmin);
    benchmark::DoNotOptimize(wet);
  }
  set_counters(state, d.n, R * d.scanned);
}

void BM_front(benchmark::State& state) {
  LineData d(static_cast<int>(state.range(0)));
  const int n = d.n;
  for (auto _ : state) {
    for (int k = 0; k < n; ++k)
      scarp_front_node(d.cel.data(), d.un.data(), d.ut.data(), d.dep.data(), d.fc.data(), d.fu.data(), d.fv.data(),
                       d.flg.data(), d.L, d.sp, k);
    benchmark::ClobberMemory();
  }
  set_counters(state, n, (7 * R + 1) * n);
}

void BM_update(benchmark::State& state) {
  LineData d(static_cast<int>(state.range(0)));
  const int n = d.n;
  Vec cel = d.cel, un = d.un, ut = d.ut;  // outputs (overwritten identically every call)
  for (auto _ : state) {
    for (int k = 0; k < n; ++k)
      scarp_update_node(d.fc.data(), d.fu.data(), d.fv.data(), d.flg.data(), d.dep.data(), d.ds.data(),
                        d.curv.data(), cel.data(), un.data(), ut.data(), d.L, d.sp, k);
    benchmark::ClobberMemory();
  }
  set_counters(state, n, (9 * R + 1) * n);
}

void BM_shore(benchmark::State& state) {
  LineData d(static_cast<int>(state.range(0)));
  const int n = d.n;
  Vec cel = d.cel_up, un = d.un_up;
  std::vector<int> flooded;  // the nodes the limiter may rewrite
  for (int k = 1; k < n - 1; ++k)
    if ((d.flg[k] & SCARP_FLAG_LAND) && (d.flg[k] & SCARP_FLAG_WET)) flooded.push_back(k);
  if (flooded.empty()) state.SkipWithError("no flooded node on the line");
  for (auto _ : state) {
    for (int k = 1; k < n - 1; ++k) scarp_shore_node(d.flg.data(), cel.data(), un.data(), d.L, k);
    benchmark::ClobberMemory();
    for (int k : flooded) {  // back to the pre-shore values for the next call
      cel[k] = d.cel_up[k];
      un[k] = d.un_up[k];
    }
  }
  set_counters(state, n, 1.0 * n);
  state.counters["flooded"] = static_cast<double>(flooded.size());
}

void BM_edge(benchmark::State& state) {
  LineData d(static_cast<int>(state.range(0)));
  const int n = d.n;
  Vec cel = d.cel_up, un = d.un_up, ut = d.ut_up;
  for (auto _ : state) {
    scarp_edge_node(d.fc.data(), d.fu.data(), d.fv.data(), d.flg.data(), d.dep.data(), d.ds.data(), d.curv.data(),
                    cel.data(), un.data(), ut.data(), d.L, d.sp, 0, d.low);
    scarp_edge_node(d.fc.data(), d.fu.data(), d.fv.data(), d.flg.data(), d.dep.data(), d.ds.data(), d.curv.data(),
                    cel.data(), un.data(), ut.data(), d.L, d.sp, n - 1, d.high);
    benchmark::ClobberMemory();
  }
  set_counters(state, n, 2 * (13 * R + 2));
}

void BM_max(benchmark::State& state) {
  LineData d(static_cast<int>(state.range(0)));
  const int n = d.n;
  Vec hmax(static_cast<size_t>(n), 0), velmax(static_cast<size_t>(n), 0);
  for (auto _ : state) {
    for (scarp_index i = 0; i < n; ++i)
      scarp_max_node(d.cel_up.data(), d.un_up.data(), d.ut_up.data(), hmax.data(), velmax.data(), i);
    benchmark::ClobberMemory();
  }
  set_counters(state, n, 7 * R * n);
}

void BM_line_sweep(benchmark::State& state) {
  LineData d(static_cast<int>(state.range(0)));
  const int n = d.n;
  Vec cel = d.cel, un = d.un, ut = d.ut;  // state B (A = d.cel/un/ut is never written)
  for (auto _ : state) {
    benchmark::DoNotOptimize(d.cel.data());
    if (scarp_line_is_wet(d.cel.data(), d.L, d.sp.celmin)) {
      for (int k = 0; k < n; ++k)
        scarp_front_node(d.cel.data(), d.un.data(), d.ut.data(), d.dep.data(), d.fc.data(), d.fu.data(),
                         d.fv.data(), d.flg.data(), d.L, d.sp, k);
      for (int k = 0; k < n; ++k)
        scarp_update_node(d.fc.data(), d.fu.data(), d.fv.data(), d.flg.data(), d.dep.data(), d.ds.data(),
                          d.curv.data(), cel.data(), un.data(), ut.data(), d.L, d.sp, k);
      for (int k = 1; k < n - 1; ++k) scarp_shore_node(d.flg.data(), cel.data(), un.data(), d.L, k);
      scarp_edge_node(d.fc.data(), d.fu.data(), d.fv.data(), d.flg.data(), d.dep.data(), d.ds.data(), d.curv.data(),
                      cel.data(), un.data(), ut.data(), d.L, d.sp, 0, d.low);
      scarp_edge_node(d.fc.data(), d.fu.data(), d.fv.data(), d.flg.data(), d.dep.data(), d.ds.data(), d.curv.data(),
                      cel.data(), un.data(), ut.data(), d.L, d.sp, n - 1, d.high);
    }
    benchmark::ClobberMemory();
  }
  set_counters(state, n, (16 * R + 2) * n + 2 * (13 * R + 2) + R * d.scanned);
}

void BM_grid_sweep(benchmark::State& state, std::string backend, scarp::Direction dir) {
  const int n = static_cast<int>(state.range(0));
  const double min_flow_depth_m = 0.01;
  const scarp::Grid g = scarp_perf::synthetic_grid(n, /*beach=*/true);
  const double dt = 0.5 * 10.0 / std::sqrt(9.8 * (50.0 + 2));
  const scarp::SweepGeometry geo = scarp::make_geometry(g, dt, min_flow_depth_m, 0.000625);
  std::unique_ptr<scarp::Backend> b;
  try {
    b = scarp::make_backend(backend, geo);
    b->upload(scarp_perf::hump_state(g, min_flow_depth_m));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  b->sweep(dir, {});  // warm-up (kernel compilation, first touch)
  for (auto _ : state) b->sweep(dir, {});
  const double nodes = static_cast<double>(g.size());
  state.SetItemsProcessed(static_cast<int64_t>(nodes * static_cast<double>(state.iterations())));
  state.SetBytesProcessed(static_cast<int64_t>(56.0 * nodes * static_cast<double>(state.iterations())));
  state.counters["s_per_node"] =
      benchmark::Counter(nodes, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

int main(int argc, char** argv) {
  scarp::BackendRuntime runtime(argc, argv);  // before benchmark::Initialize: removes the --kokkos-* arguments
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("scarp_real", std::is_same_v<scarp_real, double> ? "double" : "float");
  benchmark::AddCustomContext("compiler", SCARP_COMPILER);
  benchmark::AddCustomContext("build_flags", SCARP_BUILD_FLAGS);
#ifdef SCARP_HAVE_KOKKOS
  benchmark::AddCustomContext("kokkos", scarp::BackendRuntime::kokkos_description());
#endif
  auto lines = [](benchmark::internal::Benchmark* bm) {  // the line lengths
    for (int64_t n : {256, 1024, 4096}) bm->Arg(n);
  };
  benchmark::RegisterBenchmark("line_flag", BM_line_flag, false)->Apply(lines);
  benchmark::RegisterBenchmark("line_flag_dry", BM_line_flag, true)->Apply(lines);
  benchmark::RegisterBenchmark("front", BM_front)->Apply(lines);
  benchmark::RegisterBenchmark("update", BM_update)->Apply(lines);
  benchmark::RegisterBenchmark("shore", BM_shore)->Apply(lines);
  benchmark::RegisterBenchmark("edge", BM_edge)->Apply(lines);
  benchmark::RegisterBenchmark("max", BM_max)->Apply(lines);
  benchmark::RegisterBenchmark("line_sweep", BM_line_sweep)->Apply(lines);
  for (const auto& name : scarp::available_backends())
    for (auto dir : {scarp::Direction::x, scarp::Direction::y})
      benchmark::RegisterBenchmark(((dir == scarp::Direction::x ? "grid_sweep_x/" : "grid_sweep_y/") + name).c_str(),
                                   BM_grid_sweep, name, dir)
          ->Arg(256)
          ->Arg(1024)
          ->Arg(4096)  // the grid-size dependence (issue 11: flat cost per node from 256^2 to 4096^2)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
