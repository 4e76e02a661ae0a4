// parity_cases.hpp — physical test states for backend cross-validation: grids with shorelines, islands,
// geographic coordinates, and random but physical wet/dry states.
#pragma once

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "host/core/grid.hpp"
#include "host/core/solver.hpp"

namespace scarp_test {

// A 2-D Cartesian basin (variable spacing) with a sloping beach on the west, a conical island, a dip and a
// deep open boundary on the east: depth in m, positive below datum.
inline scarp::Grid island_basin(int nx, int ny, bool spherical = false) {
  scarp::Grid g;
  g.nx = nx;
  g.ny = ny;
  g.spherical = spherical;
  double x = spherical ? 139.0 : 0.0, y = spherical ? 41.5 : 0.0;
  for (int i = 0; i < nx; ++i) {
    g.x.push_back(x);
    x += (spherical ? 1.0 / 3600 : 1.0) * (8.0 + 4.0 * std::sin(0.37 * i));  // variable spacing
  }
  for (int j = 0; j < ny; ++j) {
    g.y.push_back(y);
    y += (spherical ? 1.0 / 3600 : 1.0) * (9.0 + 3.0 * std::cos(0.29 * j));
  }
  g.dep.resize(g.size());
  const double xi = 0.55 * nx, yi = 0.5 * ny, r = 0.18 * std::min(nx, ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      double d = -3.0 + 13.0 * i / (nx - 1.0);                               // beach rising to the west
      const double ri = std::hypot(i - xi, j - yi);
      if (ri < r) d -= 12.0 * (1.0 - ri / r);                               // island above water at its top
      d += 1.5 * std::exp(-((i - 0.3 * nx) * (i - 0.3 * nx) + (j - 0.25 * ny) * (j - 0.25 * ny)) / 6.0);  // dip
      g.dep[g.at(i, j)] = d;
    }
  return g;
}

// A Gaussian hump of amplitude `a` (m) moving west (u < 0) over the grid, at rest elsewhere.
inline scarp::State hump_state(const scarp::Grid& g, double min_flow_depth_m, double a) {
  std::vector<double> eta(g.size(), 0.0), u(g.size(), 0.0), v(g.size(), 0.0);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double di = (i - 0.75 * g.nx) / (0.08 * g.nx + 1), dj = (j - 0.4 * g.ny) / (0.2 * g.ny + 1);
      const double e = a * std::exp(-(di * di + dj * dj));
      const size_t k = g.at(i, j);
      if (g.dep[k] + e > min_flow_depth_m) {
        eta[k] = e;
        u[k] = -std::sqrt(9.8 / std::max(g.dep[k], 1.0)) * e;
        v[k] = 0.1 * e;
      }
    }
  return scarp::make_state(g, eta, u, v, min_flow_depth_m);
}

// A random but physical state: random surface and velocities on the wet part, random flow depths from 0 to a
// few h_min near shore (so nodes sit on both sides of every wet/dry test), zero hmax/velmax.
inline scarp::State random_state(const scarp::Grid& g, double min_flow_depth_m, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  scarp::State s;
  s.resize(g.size());
  s.dep = g.dep;
  for (size_t k = 0; k < g.size(); ++k) {
    double h = g.dep[k] + 0.5 * U(rng);
    if (g.dep[k] < 0.5 && g.dep[k] > -1.0) h = std::max(0.0, 3.0 * min_flow_depth_m * (U(rng) + 0.6));
    s.cel[k] = scarp::celerity_of_depth(h, min_flow_depth_m);
    s.xvel[k] = 0.8 * U(rng);
    s.yvel[k] = 0.8 * U(rng);
  }
  return s;
}

}  // namespace scarp_test
