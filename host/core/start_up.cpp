// start_up.cpp — walls, depth and time-step checks, and the initial state (start_up.hpp).
#include "start_up.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include <fmt/format.h>

namespace scarp {

void apply_walls(Grid& grid, double wall_depth) {
  for (double& d : grid.dep)
    if (d <= wall_depth) d = kWallDepth;
}

void apply_wall_sides(Grid& grid, const std::array<bool, 4>& walls) {
  for (int j = 0; j < grid.ny; ++j) {
    if (walls[0]) grid.dep[grid.at(0, j)] = kWallDepth;
    if (walls[1]) grid.dep[grid.at(grid.nx - 1, j)] = kWallDepth;
  }
  for (int i = 0; i < grid.nx; ++i) {
    if (walls[2]) grid.dep[grid.at(i, 0)] = kWallDepth;
    if (walls[3]) grid.dep[grid.at(i, grid.ny - 1)] = kWallDepth;
  }
}

std::vector<double> declared_fill_values(const NcFile& file, int varid) {
  std::vector<double> fills;
  for (const char* att : {"_FillValue", "missing_value"})
    for (double v : file.att_numbers(varid, att)) fills.push_back(v);
  return fills;
}

void reject_fill_values_in_depth(const Grid& grid, const std::string& variable, const std::vector<double>& fills) {
  reject_fill_values_in_depth(grid.path, grid.dep, grid.nx, variable, fills);
}

void reject_fill_values_in_depth(const std::string& path, const std::vector<double>& dep, int nx,
                                 const std::string& variable, const std::vector<double>& fills) {
  constexpr double kFillMagnitude = 1e30;  // no real depth or height comes near this
  for (size_t k = 0; k < dep.size(); ++k) {
    const double d = dep[k];
    const bool declared = std::find(fills.begin(), fills.end(), d) != fills.end() ||
                          std::find(fills.begin(), fills.end(), -d) != fills.end();  // depth may be negated
    if (declared || std::fabs(d) >= kFillMagnitude)
      throw Error(fmt::format("{}: depth variable '{}' has a fill value ({:g}) at node ({}, {}): every node needs a "
                              "depth",
                              path, variable, d, k % static_cast<size_t>(nx) + 1, k / static_cast<size_t>(nx) + 1));
  }
}

InitialFields cliffs_initial_fields(const InitialConditions& ic, bool bottom_deformation) {
  InitialFields f;
  if (ic.h) f.eta = {&ic, &ic.h->values};
  if (ic.u) f.u = {&ic, &ic.u->values};
  if (ic.v) f.v = {&ic, &ic.v->values};
  f.bottom_deformation = bottom_deformation;
  return f;
}

State initial_state(Grid& grid, const InitialFields& f, double min_flow_depth_m) {
  State s;
  // hmax and velmax stay empty: the solver makes them zero when it takes the state (Solver::set_state), after the
  // initial-condition fields are released, so the start-up peak holds them and the fields never at once.
  s.xvel.assign(grid.size(), 0.0);
  s.yvel.assign(grid.size(), 0.0);
  s.cel = grid.dep;
  if (f.u.present()) add_interpolated(*f.u.lattice, *f.u.values, grid, s.xvel);
  if (f.v.present()) add_interpolated(*f.v.lattice, *f.v.values, grid, s.yvel);
  if (f.eta.present()) {
    if (f.bottom_deformation)
      add_interpolated(*f.eta.lattice, *f.eta.values, grid, grid.dep, -1.0);  // dep + I[-eta0]
    else
      add_interpolated(*f.eta.lattice, *f.eta.values, grid, s.cel);  // cel + I[eta0]
  }
  if (f.surface_after_bottom.present())
    add_interpolated(*f.surface_after_bottom.lattice, *f.surface_after_bottom.values, grid, s.cel);
  for (double& c : s.cel) c = celerity_of_depth(c, min_flow_depth_m);
  s.dep = grid.dep;
  return s;
}

ShortestSpacing::ShortestSpacing(const Grid& g) : spherical_(g.spherical) {
  // The shorter of the spacings on either side of node k of a line of n nodes; spacing(m): node m to m+1.
  auto shortest = [](int k, int n, auto spacing) {
    double dx = INFINITY;
    if (k > 0) dx = std::min(dx, spacing(k - 1));
    if (k < n - 1) dx = std::min(dx, spacing(k));
    return dx;
  };
  if (g.nx > 2) {
    for (int i = 0; i < g.nx; ++i) x_.push_back(shortest(i, g.nx, [&](int m) { return x_spacing_on_equator(g, m); }));
    for (int j = 0; j < g.ny; ++j) x_row_factor_.push_back(x_spacing_row_factor(g, j));
  }
  if (g.ny > 2) {
    for (int j = 0; j < g.ny; ++j) y_.push_back(shortest(j, g.ny, [&](int m) { return y_spacing(g, m); }));
  }
}

CourantNumber max_courant_number(const Grid& grid, const ShortestSpacing& dx, double dt, const State& s, double celmin,
                                 const NodeRect* region) {
  const NodeRect r = region ? *region : NodeRect{0, 0, grid.nx, grid.ny};
  // Rows in parallel on large grids (static blocks of rows, in thread order), each thread keeping the first largest
  // of its rows; merged in thread order, the node found is the serial loop's, the first largest in memory order.
  std::vector<CourantNumber> best(static_cast<size_t>(omp_get_max_threads()));
#pragma omp parallel if (r.size() >= kParallelScanNodes)
  {
    CourantNumber& mine = best[static_cast<size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (int j = r.j0; j < r.j0 + r.ny; ++j) {
      for (int i = r.i0; i < r.i0 + r.nx; ++i) {
        const size_t k = grid.at(i, j);
        if (!(s.cel[k] > celmin)) continue;
        double courant = 0, speed = 0, spacing = 0;
        auto consider = [&](double u, double d) {
          const double c = (std::fabs(u) + s.cel[k]) * dt / d;
          if (c > courant) std::tie(courant, speed, spacing) = std::make_tuple(c, std::fabs(u) + s.cel[k], d);
        };
        if (dx.along_x()) consider(s.xvel[k], dx.x(i, j));
        if (dx.along_y()) consider(s.yvel[k], dx.y(j));
        if (courant > mine.value) {
          mine.value = courant;
          mine.i = i;
          mine.j = j;
          mine.stable_dt = spacing / speed;  // not dt / courant: that overflows for a huge dt
          mine.speed = speed;
          mine.spacing = spacing;
        }
      }
    }
  }
  CourantNumber worst;
  for (const CourantNumber& b : best)
    if (b.value > worst.value) worst = b;
  return worst;
}

void require_courant_at_most_one(const CourantNumber& c, const Grid& grid, double dt, const std::string& where_dt) {
  if (!(c.value > 1.0)) return;
  const size_t k = grid.at(c.i, c.j);
  // The advice: a time step that is stable there, if a positive one is (a spacing of 0 m allows none).
  const std::string advice = c.stable_dt > 0 && std::isfinite(c.stable_dt)
                                 ? fmt::format("use a time step <= {:.3g} s", c.stable_dt)
                                 : std::string("no positive time step is stable there");
  throw Error(fmt::format("{} {:g} s gives Courant number {:.3g} > 1 at wet node ({}, {}) (x = {:g}, y = {:g}, depth "
                          "{:g} m) of {}: the wave speed |u| + c = {:.4g} m/s over a node spacing of {:.4g} m is "
                          "unstable; {}",
                          where_dt, dt, c.value, c.i + 1, c.j + 1, grid.x[static_cast<size_t>(c.i)],
                          grid.y[static_cast<size_t>(c.j)], grid.dep[k], grid.path, c.speed, c.spacing, advice));
}

}  // namespace scarp
