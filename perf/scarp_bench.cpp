// scarp_bench — BabelStream-style throughput runner for the sweep backends.
//
// For each backend and grid, one warm-up run is dropped, then `--reps` timed runs of `--steps` time steps
// (x-sweep, y-sweep, max-wave tracking) report min / median / max node-steps per second and the effective
// memory bandwidth at kBytesPerNodeStep bytes per node-step: in each of the two sweeps every node's h, u, v
// and depth are read and h, u, v written (7 doubles = 56 bytes per sweep, 112 per step; half in the float build). Scratch traffic,
// the metric arrays and the max-wave update are not counted, so the figure is a lower bound on the traffic.
//
// Grids: "wetN" is an N x N basin, entirely wet (depth 10..50 m) with a hump; "beachN" is N x N with a
// beach and an island (wet/dry fronts moving); "file:PATH" reads a Cliffs grid (x, y, depth by ID).
//
// With --check-every N, every N steps the timed loop also makes the stability sample of `scarp run`
// (host/core/state_monitor.hpp: the unsound-node scan and the Courant number over the state), to measure its cost.
//
//   scarp_bench [--backends openmp,kokkos,opencl] [--grids wet256,wet1024,beach1024] [--steps 20] [--reps 5]
//               [--csv out.csv] [--device SPEC] [--check-every N]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "backends/backend.hpp"
#include "backends/runtime.hpp"
#include "host/core/grid.hpp"
#include "host/core/solver.hpp"
#include "host/core/state_monitor.hpp"
#include "perf/bench_cases.hpp"
#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

constexpr double kBytesPerNodeStep = 14.0 * sizeof(scarp_real);  // 112 in the double build, 56 in float

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string t;
  while (std::getline(ss, t, ',')) out.push_back(t);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"scarp_bench: node-steps/s and effective GB/s of the sweep backends"};
  std::string backends, grids = "wet256,wet1024,wet2048,beach1024", csv, device;
  int steps = 20, reps = 5, check_every = 0;
  for (auto& b : scarp::available_backends()) backends += (backends.empty() ? "" : ",") + b;
  app.add_option("--backends", backends, "comma-separated backends")->capture_default_str();
  app.add_option("--grids", grids, "wetN, beachN or file:PATH (Cliffs grid), comma-separated")->capture_default_str();
  app.add_option("--steps", steps, "time steps per timed run")->capture_default_str();
  app.add_option("--reps", reps, "timed runs (after one warm-up)")->capture_default_str();
  app.add_option("--csv", csv, "also write the results as CSV to this file");
  app.add_option("--device", device, "OpenCL device (P:D or name part)");
  app.add_option("--check-every", check_every, "also the stability sample of scarp run every N steps (0: none)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  scarp::BackendRuntime runtime(argc, argv);
  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  fmt::print("# scarp_bench: {} steps x {} reps (+1 warm-up), {} bytes/node-step, OpenMP threads {}\n", steps, reps,
             kBytesPerNodeStep, threads);
  fmt::print("# compiler {}; flags {}\n", SCARP_COMPILER, SCARP_BUILD_FLAGS);
  for (auto& d : scarp::BackendRuntime::opencl_devices()) fmt::print("# opencl {}\n", d);
  std::ofstream out;
  if (!csv.empty()) {
    out.open(csv);
    out << "backend,grid,nx,ny,threads,steps,reps,min_nodesteps_per_s,median_nodesteps_per_s,max_nodesteps_per_s,"
           "median_GBps\n";
  }
  fmt::print("{:<8} {:<14} {:>6} {:>6} {:>12} {:>12} {:>12} {:>9}\n", "backend", "grid", "nx", "ny", "min Mns/s",
             "median Mns/s", "max Mns/s", "GB/s");
  for (const auto& gname : split(grids)) {
    scarp::Grid g;
    double min_flow_depth_m = 0.01, dt;
    if (gname.rfind("file:", 0) == 0) {
      g = scarp::read_cliffs_grid(gname.substr(5), true);
      min_flow_depth_m = 0.5;
    } else {
      const bool beach = gname.rfind("beach", 0) == 0;
      g = scarp_perf::synthetic_grid(std::stoi(gname.substr(beach ? 5 : 3)), beach);
    }
    // dt for Courant ~0.5 on the deepest node
    double dmax = 1, dmin_space = 1e30;
    for (double d : g.dep) dmax = std::max(dmax, d);
    auto geo0 = scarp::make_geometry(g, 1.0, min_flow_depth_m, 0.0);
    for (double s : geo0.s1) dmin_space = std::min(dmin_space, s);
    for (double s : geo0.s2) dmin_space = std::min(dmin_space, s);
    dt = 0.5 * dmin_space / std::sqrt(9.8 * (dmax + 2));
    const scarp::State start = scarp_perf::hump_state(g, min_flow_depth_m);
    const scarp::ShortestSpacing spacing(g);
    double courant_sum = 0;  // the samples' results, used so that they are computed
    for (const auto& bname : split(backends)) {
      scarp::BackendOptions bo;
      bo.device = device;
      scarp::Solver solver(g, dt, min_flow_depth_m, 0.0, bname, bo);
      std::vector<double> rates, step_s, sample_s;  // seconds of each timed step and of each stability sample
      for (int r = 0; r <= reps; ++r) {
        solver.set_state(start);
        const auto t0 = std::chrono::steady_clock::now();
        for (int s = 0; s < steps; ++s) {
          const auto ts = std::chrono::steady_clock::now();
          solver.step();
          const auto tc = std::chrono::steady_clock::now();
          if (check_every > 0 && (s + 1) % check_every == 0) {
            const scarp::State& now = solver.state();
            courant_sum += static_cast<double>(scarp::first_unsound_node(now).node) +
                           scarp::max_courant_number(solver.grid(), spacing, dt, now, solver.celmin()).value;
            sample_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - tc).count());
          }
          if (r > 0) step_s.push_back(std::chrono::duration<double>(tc - ts).count());
        }
        solver.state();  // includes the final download (blocking)
        const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (r > 0) rates.push_back(static_cast<double>(g.size()) * steps / sec);
      }
      std::sort(rates.begin(), rates.end());
      const double med = rates[rates.size() / 2];
      fmt::print("{:<8} {:<14} {:>6} {:>6} {:>12.2f} {:>12.2f} {:>12.2f} {:>9.2f}\n", bname,
                 gname.size() > 14 ? gname.substr(gname.size() - 14) : gname, g.nx, g.ny, rates.front() / 1e6, med / 1e6,
                 rates.back() / 1e6, med * kBytesPerNodeStep / 1e9);
      if (check_every > 0) {  // medians, measured side by side in the same loop (the same machine load)
        std::sort(step_s.begin(), step_s.end());
        std::sort(sample_s.begin(), sample_s.end());
        const double step = step_s[step_s.size() / 2], sample = sample_s[sample_s.size() / 2];
        fmt::print("# stability sample every {} steps: median {:.3f} ms per sample, {:.3f} ms per step: {:.2f} % of "
                   "the steps' time (results {:.6g})\n",
                   check_every, 1e3 * sample, 1e3 * step, 100 * sample / (check_every * step), courant_sum);
      }
      std::fflush(stdout);
      if (out)
        out << fmt::format("{},{},{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.4g}\n", bname, gname, g.nx, g.ny, threads, steps,
                           reps, rates.front(), med, rates.back(), med * kBytesPerNodeStep / 1e9);
    }
  }
  return 0;
}
