// bench_cases.hpp — the synthetic grids and initial states of the throughput benchmarks (scarp_bench and
// scarp_microbench): "wetN" is an N x N basin, entirely wet (10..50 m deep, 10 m spacing); "beachN" the same
// size with a beach rising out of the water in the west and a conical island (moving wet/dry fronts). The
// initial state is a 1 m Gaussian hump in the east, at rest.
#pragma once

#include <cmath>
#include <vector>

#include "host/core/grid.hpp"
#include "host/core/solver.hpp"

namespace scarp_perf {

inline scarp::Grid synthetic_grid(int n, bool beach) {
  scarp::Grid g;
  g.nx = g.ny = n;
  for (int i = 0; i < n; ++i) {
    g.x.push_back(10.0 * i);
    g.y.push_back(10.0 * i);
  }
  g.dep.resize(g.size());
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double d = 10.0 + 40.0 * i / (n - 1.0);
      if (beach) {
        d = -5.0 + 55.0 * i / (n - 1.0);
        const double r = std::hypot(i - 0.6 * n, j - 0.5 * n) / (0.1 * n);
        if (r < 1) d -= 45.0 * (1 - r);
      }
      g.dep[g.at(i, j)] = d;
    }
  return g;
}

inline scarp::State hump_state(const scarp::Grid& g, double min_flow_depth_m) {
  std::vector<double> eta(g.size(), 0.0), zero(g.size(), 0.0);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double di = (i - 0.8 * g.nx) / (0.05 * g.nx + 1), dj = (j - 0.5 * g.ny) / (0.05 * g.ny + 1);
      const size_t k = g.at(i, j);
      if (g.dep[k] > 0) eta[k] = 1.0 * std::exp(-(di * di + dj * dj));
    }
  return scarp::make_state(g, eta, zero, zero, min_flow_depth_m);
}

}  // namespace scarp_perf
