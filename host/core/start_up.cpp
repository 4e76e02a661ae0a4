// start_up.cpp — walls, depth and time-step checks, and the initial state (start_up.hpp).
#include "start_up.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include <fmt/format.h>

#include "parallel.hpp"

namespace scarp {

void apply_walls(Grid& grid, double wall_depth) {
  for (double& d : grid.dep)
    if (d <= wall_depth) d = kWallDepth;
}

void apply_wall_sides(Grid& grid, const std::array<bool, 4>& walls) {
  // Of the held nodes (an MPI rank's block and halo): the sides' nodes it holds.
  const NodeRect h = grid.held();
  auto wall = [&](int i, int j) {
    if (grid.holds(i, j)) grid.dep[grid.held_at(i, j)] = kWallDepth;
  };
  for (int j = h.j0; j < h.j0 + h.ny; ++j) {
    if (walls[0]) wall(0, j);
    if (walls[1]) wall(grid.nx - 1, j);
  }
  for (int i = h.i0; i < h.i0 + h.nx; ++i) {
    if (walls[2]) wall(i, 0);
    if (walls[3]) wall(i, grid.ny - 1);
  }
}

std::vector<double> declared_fill_values(const NcFile& file, int varid) {
  std::vector<double> fills;
  for (const char* att : {"_FillValue", "missing_value"})
    for (double v : file.att_numbers(varid, att)) fills.push_back(v);
  return fills;
}

namespace {
constexpr double kFillMagnitude = 1e30;  // no real depth or height comes near this
bool is_fill(double d, const std::vector<double>& fills) {
  return std::find(fills.begin(), fills.end(), d) != fills.end() ||
         std::find(fills.begin(), fills.end(), -d) != fills.end() ||  // depth may be negated
         std::fabs(d) >= kFillMagnitude;
}
std::string fill_message(const std::string& path, const std::string& variable, double d, long long node, int nx) {
  return fmt::format("{}: depth variable '{}' has a fill value ({:g}) at node ({}, {}): every node needs a depth", path,
                     variable, d, node % nx + 1, node / nx + 1);
}
}  // namespace

void reject_fill_values_in_depth(const Grid& grid, const std::string& variable, const std::vector<double>& fills) {
  // The first fill value of the held nodes (whole-grid index); in an MPI run the first over every rank's.
  const NodeRect h = grid.held();
  long long bad = -1;
  double value = 0;
  for (size_t k = 0; k < grid.dep.size() && bad < 0; ++k)
    if (is_fill(grid.dep[k], fills)) {
      bad = static_cast<long long>(grid.at(h.i0 + static_cast<int>(k % h.nx), h.j0 + static_cast<int>(k / h.nx)));
      value = grid.dep[k];
    }
  if (grid.block) {
    const long long first = ranks::first_index(bad);
    // The value is the first node's owner's (any rank holding it has the same): sent as the largest of one value.
    value = ranks::max(first >= 0 && bad == first ? value : -INFINITY);
    bad = first;
  }
  if (bad >= 0) throw Error(fill_message(grid.path, variable, value, bad, grid.nx));
}

void reject_fill_values_in_depth(const std::string& path, const std::vector<double>& dep, int nx,
                                 const std::string& variable, const std::vector<double>& fills) {
  for (size_t k = 0; k < dep.size(); ++k)
    if (is_fill(dep[k], fills)) throw Error(fill_message(path, variable, dep[k], static_cast<long long>(k), nx));
}

InitialFields cliffs_initial_fields(const InitialConditions& ic, bool bottom_deformation) {
  InitialFields f;
  if (ic.h) f.eta = {&ic, &ic.h->values, &ic.h->box};
  if (ic.u) f.u = {&ic, &ic.u->values, &ic.u->box};
  if (ic.v) f.v = {&ic, &ic.v->values, &ic.v->box};
  f.bottom_deformation = bottom_deformation;
  return f;
}

State initial_state(Grid& grid, const InitialFields& f, double min_flow_depth_m) {
  State s;
  // hmax and velmax stay empty: the solver makes them zero when it takes the state (Solver::set_state), after the
  // initial-condition fields are released, so the start-up peak holds them and the fields never at once.
  s.xvel.assign(grid.dep.size(), 0.0);
  s.yvel.assign(grid.dep.size(), 0.0);
  s.cel = grid.dep;
  auto add = [&](const InitialField& q, std::vector<double>& target, double sign) {
    add_interpolated(*q.lattice, *q.values, grid, target, sign, q.box);
  };
  if (f.u.present()) add(f.u, s.xvel, 1.0);
  if (f.v.present()) add(f.v, s.yvel, 1.0);
  if (f.eta.present()) {
    if (f.bottom_deformation)
      add(f.eta, grid.dep, -1.0);  // dep + I[-eta0]
    else
      add(f.eta, s.cel, 1.0);  // cel + I[eta0]
  }
  if (f.surface_after_bottom.present()) add(f.surface_after_bottom, s.cel, 1.0);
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
  const NodeRect r = region ? *region : grid.held();
  // Rows in parallel on large grids (static blocks of rows, in thread order), each thread keeping the first largest
  // of its rows; merged in thread order, the node found is the serial loop's, the first largest in memory order.
  std::vector<CourantNumber> best(static_cast<size_t>(omp_get_max_threads()));
#pragma omp parallel if (r.size() >= kParallelScanNodes)
  {
    CourantNumber& mine = best[static_cast<size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (int j = r.j0; j < r.j0 + r.ny; ++j) {
      for (int i = r.i0; i < r.i0 + r.nx; ++i) {
        const size_t k = grid.held_at(i, j);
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
          mine.depth = grid.dep[k];
        }
      }
    }
  }
  CourantNumber worst;
  for (const CourantNumber& b : best)
    if (b.value > worst.value) worst = b;
  return worst;
}

CourantNumber max_courant_over_ranks(const CourantNumber& mine, int nx) {
  if (ranks::size() == 1) return mine;
  std::vector<double> all;  // per rank: the number, its node and figures (node indices exact as doubles)
  ranks::gather_values({mine.value, static_cast<double>(mine.i), static_cast<double>(mine.j), mine.stable_dt, mine.speed,
                        mine.spacing, mine.depth},
                       all);
  constexpr size_t per = 7;
  auto node_of = [&](const double* v) { return static_cast<long long>(v[2]) * nx + static_cast<long long>(v[1]); };
  const double* best = nullptr;
  for (size_t r = 0; r * per < all.size(); ++r) {
    const double* v = all.data() + r * per;
    if (v[1] >= 0 && (!best || v[0] > best[0] || (v[0] == best[0] && node_of(v) < node_of(best)))) best = v;
  }
  if (!best) return {};
  return {best[0], static_cast<int>(best[1]), static_cast<int>(best[2]), best[3], best[4], best[5], best[6]};
}

void require_courant_at_most_one(const CourantNumber& c, const Grid& grid, double dt, const std::string& where_dt) {
  if (!(c.value > 1.0)) return;
  // The advice: a time step that is stable there, if a positive one is (a spacing of 0 m allows none).
  const std::string advice = c.stable_dt > 0 && std::isfinite(c.stable_dt)
                                 ? fmt::format("use a time step <= {:.3g} s", c.stable_dt)
                                 : std::string("no positive time step is stable there");
  throw Error(fmt::format("{} {:g} s gives Courant number {:.3g} > 1 at wet node ({}, {}) (x = {:g}, y = {:g}, depth "
                          "{:g} m) of {}: the wave speed |u| + c = {:.4g} m/s over a node spacing of {:.4g} m is "
                          "unstable; {}",
                          where_dt, dt, c.value, c.i + 1, c.j + 1, grid.x[static_cast<size_t>(c.i)],
                          grid.y[static_cast<size_t>(c.j)], c.depth, grid.path, c.speed, c.spacing, advice));
}

}  // namespace scarp
