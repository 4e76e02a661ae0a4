// case_setup.hpp — (header-only) the start-up and time-step pieces that both run modes share, so that `scarp cliffs` (Cliffs'
// files) and `scarp run` (a TOML case) compute the same numbers from the same inputs (docs/scheme.md §15):
//   walls (§3.3), checks of the depth and of the time step, and the initial state (§4.2). The time loop is the
//   engine's (nesting.hpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "../../backends/backend.hpp"
#include "interpolation.hpp"
#include "../../backends/error.hpp"
#include "grid.hpp"
#include "netcdf.hpp"
#include "solver.hpp"

namespace scarp {

// ---- Run bookkeeping ----------------------------------------------------------------------------------
// The local date and time "YYYY-MM-DD hh:mm:ss" (logs, history attributes).
std::string local_time_text();
// Cliffs' split of an argument at its last '/': (directory including the '/', or "", and the rest).
std::pair<std::string, std::string> split_at_last_slash(const std::string& s);
// (min, max) of the values, (0, 0) if there are none (spacing and depth ranges of the logs).
std::pair<double, double> value_range(const std::vector<double>& values);

// ---- Start-up -----------------------------------------------------------------------------------------
// §3.3 (Cliffs' itopo = 0): every node with dep <= wall_depth becomes dep = -999 m, land that never floods.
void apply_walls(Grid& grid, double wall_depth);

// The fill markers a depth variable declares (_FillValue, missing_value), as doubles; empty if none.
std::vector<double> declared_fill_values(const NcFile& file, int varid);

// Throws Error("<grid file>: depth variable '<name>' has a fill value (...) at node (i, j)") if a depth is a
// declared fill value or of magnitude >= 1e30 (Cliffs' -1e32 marker, netCDF's default fill 9.97e36): such a node
// has no depth, and running it would put a 1e32 m deep hole or mountain into the grid.
void reject_fill_values_in_depth(const Grid& grid, const std::string& variable, const std::vector<double>& fills);
// The same for the depths `dep` (x fastest, rows of `nx`) of the file `path`.
void reject_fill_values_in_depth(const std::string& path, const std::vector<double>& dep, int nx,
                                 const std::string& variable, const std::vector<double>& fills);

// One initial field and the source lattice it is given on; I[q] of §4.3 adds it to the grid's nodes.
struct InitialField {
  const InitialConditions* lattice = nullptr;  // xs, ys of the source (the field values are not used from it)
  const std::vector<double>* values = nullptr;  // nx_src*ny_src values, x fastest: m (eta) or m/s (u, v)
  bool present() const { return lattice != nullptr && values != nullptr; }
};

// The initial fields of a run (any of them may be absent).
struct InitialFields {
  InitialField eta;                 // eta0, m: the surface displacement, or the bottom uplift with bottom_deformation
  InitialField u;                   // velocity along x / east, m/s
  InitialField v;                   // velocity along y / north, m/s
  bool bottom_deformation = false;  // Cliffs' quake = 1: eta0 moves the bottom and the water surface with it
};

// The fields of Cliffs' IC files (one lattice shared by _h, _u and _v).
InitialFields cliffs_initial_fields(const InitialConditions& ic, bool bottom_deformation);

// §4.2 in its order: cel = dep; xvel += I[u]; yvel += I[v]; then dep += I[-eta0] (bottom deformation, changes
// grid.dep) or cel += I[eta0]; cel = celerity(cel). hmax = velmax = 0. `ground` is h_min, m.
State initial_state(Grid& grid, const InitialFields& fields, double ground);

// The largest Courant number (|u| + c) dt / dx over the wet nodes (c > celmin) and the sweep directions of the
// grid, with dx the shorter of the node's two spacings in that direction.
struct CourantNumber {
  double value = 0;            // the largest Courant number found (0 if no wet node)
  int i = -1, j = -1;          // its node, 0-based (-1 if no wet node)
  double stable_dt = 0;        // the time step that would make it 1 there, s
  double speed = 0;            // |u| + c there, m/s, along the direction that gives the number
  double spacing = 0;          // the node spacing there in that direction, m
};
CourantNumber max_courant_number(const Grid& grid, const SweepGeometry& geometry, const State& state, double celmin);

// Throws Error("<where_dt> <dt> s gives Courant number ... > 1 at wet node (i, j) ...") when the number is > 1.
// `where_dt` names the time-step field, e.g. "params.txt: 'time step'".
void require_courant_at_most_one(const CourantNumber& courant, const Grid& grid, double dt, const std::string& where_dt);

// ---- Definitions (header-only: both modes include this file) ---------------------------------------------

inline std::string local_time_text() {
  std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", std::localtime(&t));
  return buf;
}

inline std::pair<std::string, std::string> split_at_last_slash(const std::string& s) {
  const size_t k = s.find_last_of('/');
  if (k == std::string::npos) return {"", s};
  return {s.substr(0, k + 1), s.substr(k + 1)};
}

inline std::pair<double, double> value_range(const std::vector<double>& values) {
  if (values.empty()) return {0, 0};
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return {*lo, *hi};
}

inline void apply_walls(Grid& grid, double wall_depth) {
  for (double& d : grid.dep)
    if (d <= wall_depth) d = -999.0;
}

inline std::vector<double> declared_fill_values(const NcFile& file, int varid) {
  std::vector<double> fills;
  for (const char* att : {"_FillValue", "missing_value"})
    for (double v : file.att_numbers(varid, att)) fills.push_back(v);
  return fills;
}

inline void reject_fill_values_in_depth(const Grid& grid, const std::string& variable, const std::vector<double>& fills) {
  reject_fill_values_in_depth(grid.path, grid.dep, grid.nx, variable, fills);
}

inline void reject_fill_values_in_depth(const std::string& path, const std::vector<double>& dep, int nx,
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

inline InitialFields cliffs_initial_fields(const InitialConditions& ic, bool bottom_deformation) {
  InitialFields f;
  if (ic.h) f.eta = {&ic, &ic.h->values};
  if (ic.u) f.u = {&ic, &ic.u->values};
  if (ic.v) f.v = {&ic, &ic.v->values};
  f.bottom_deformation = bottom_deformation;
  return f;
}

inline State initial_state(Grid& grid, const InitialFields& f, double ground) {
  State s;
  s.resize(grid.size());
  s.cel = grid.dep;
  if (f.u.present()) add_interpolated(*f.u.lattice, *f.u.values, grid, s.xvel);
  if (f.v.present()) add_interpolated(*f.v.lattice, *f.v.values, grid, s.yvel);
  if (f.eta.present()) {
    if (f.bottom_deformation)
      add_interpolated(*f.eta.lattice, *f.eta.values, grid, grid.dep, -1.0);  // dep + I[-eta0]
    else
      add_interpolated(*f.eta.lattice, *f.eta.values, grid, s.cel);  // cel + I[eta0]
  }
  for (double& c : s.cel) c = celerity_of_depth(c, ground);
  s.dep = grid.dep;
  return s;
}

inline CourantNumber max_courant_number(const Grid& grid, const SweepGeometry& geo, const State& s, double celmin) {
  CourantNumber worst;
  // Shorter spacing on either side of index k of a line of n nodes; spacing(m) = distance from node m to m+1.
  auto shortest = [](int k, int n, auto spacing) {
    double dx = INFINITY;
    if (k > 0) dx = std::min(dx, spacing(k - 1));
    if (k < n - 1) dx = std::min(dx, spacing(k));
    return dx;
  };
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const size_t k = grid.at(i, j);
      if (!(s.cel[k] > celmin)) continue;
      double courant = 0, speed = 0, spacing = 0;
      auto consider = [&](double u, double d) {
        const double c = (std::fabs(u) + s.cel[k]) * geo.dt / d;
        if (c > courant) std::tie(courant, speed, spacing) = std::make_tuple(c, std::fabs(u) + s.cel[k], d);
      };
      if (geo.xrun())
        consider(s.xvel[k], shortest(i, grid.nx, [&](int m) { return geo.s1[static_cast<size_t>(j) * (grid.nx - 1) + m]; }));
      if (geo.yrun()) consider(s.yvel[k], shortest(j, grid.ny, [&](int m) { return geo.s2[static_cast<size_t>(m)]; }));
      if (courant > worst.value) {
        worst.value = courant;
        worst.i = i;
        worst.j = j;
        worst.stable_dt = spacing / speed;  // not dt / courant: that overflows for a huge dt
        worst.speed = speed;
        worst.spacing = spacing;
      }
    }
  }
  return worst;
}

inline void require_courant_at_most_one(const CourantNumber& c, const Grid& grid, double dt, const std::string& where_dt) {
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
