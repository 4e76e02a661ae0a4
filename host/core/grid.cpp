// grid.cpp — grid input and the metric arrays.
#include "grid.hpp"

#include <algorithm>
#include <cmath>

#include "../../kernels/portable.h"
#include "cliffs_tan.hpp"
#include "netcdf.hpp"
#include "parallel.hpp"

namespace scarp {

namespace {

// The variable's values (float values widen exactly); with read = false only the check of its type.
std::vector<double> read_real_variable(const NcFile& f, int varid, const std::string& role, bool read = true) {
  nc_type t = f.var_type(varid);
  if (t != NC_FLOAT && t != NC_DOUBLE)
    throw Error(f.path() + ": variable " + std::to_string(varid + 1) + " ('" + f.var_name(varid) + "', " + role +
                ") must be float or double");
  return read ? f.read_double(varid) : std::vector<double>();
}

void check_increasing(const std::vector<double>& c, const std::string& file, const std::string& name) {
  require_coordinate_values(c, file, name);
  for (size_t k = 0; k + 1 < c.size(); ++k) {
    if (!(c[k + 1] > c[k]))
      throw Error(file + ": coordinate '" + name + "' is not strictly increasing (values " + std::to_string(k + 1) +
                  " and " + std::to_string(k + 2) + ")");
  }
  for (double v : c)
    if (!std::isfinite(v)) throw Error(file + ": coordinate '" + name + "' has a non-finite value");
}

void read_lattice_by_id(const NcFile& f, std::vector<double>& x, std::vector<double>& y, int& nx, int& ny) {
  if (f.ndims() < 2) throw Error(f.path() + ": a grid file needs 2 dimensions (x, y); it has " + std::to_string(f.ndims()));
  if (f.nvars() < 2)
    throw Error(f.path() + ": a grid file needs the variables x, y (and depth); it has " + std::to_string(f.nvars()));
  nx = static_cast<int>(f.dim_len(0));
  ny = static_cast<int>(f.dim_len(1));
  x = read_real_variable(f, 0, "x coordinate");
  y = read_real_variable(f, 1, "y coordinate");
  if (x.size() != static_cast<size_t>(nx))
    throw Error(f.path() + ": x coordinate '" + f.var_name(0) + "' has " + std::to_string(x.size()) +
                " values but dimension 1 ('" + f.dim_name(0) + "') is " + std::to_string(nx));
  if (y.size() != static_cast<size_t>(ny))
    throw Error(f.path() + ": y coordinate '" + f.var_name(1) + "' has " + std::to_string(y.size()) +
                " values but dimension 2 ('" + f.dim_name(1) + "') is " + std::to_string(ny));
  check_increasing(x, f.path(), f.var_name(0));
  check_increasing(y, f.path(), f.var_name(1));
}

}  // namespace

Grid read_cliffs_grid(const std::string& path, bool spherical, const HeldNodes& held) {
  NcFile f(path, NcFile::Mode::read);
  Grid g;
  g.path = path;
  g.spherical = spherical;
  read_lattice_by_id(f, g.x, g.y, g.nx, g.ny);
  if (f.nvars() < 3) throw Error(path + ": no depth variable (variable 3)");
  auto dims = f.var_dims(2);
  if (dims.size() != 2 || dims[0] != 1 || dims[1] != 0)
    throw Error(path + ": depth variable '" + f.var_name(2) + "' must be stored as (" + f.dim_name(1) + ", " +
                f.dim_name(0) + ")");
  if (held) g.block = held(g.nx, g.ny);
  const NodeRect h = g.held();
  read_real_variable(f, 2, "depth", false);  // the type check only
  // A read error of one rank's hyperslab ends every rank here, before the combined check below (collective()).
  collective([&] {
    g.dep = f.read_double(2, {static_cast<size_t>(h.j0), static_cast<size_t>(h.i0)},
                          {static_cast<size_t>(h.ny), static_cast<size_t>(h.nx)});  // float values widen exactly
  });
  // The first non-finite depth (whole-grid index; of every rank's held nodes, whose union is the grid).
  long long bad = -1;
  for (size_t k = 0; k < g.dep.size() && bad < 0; ++k)
    if (!std::isfinite(g.dep[k]))
      bad = static_cast<long long>(g.at(h.i0 + static_cast<int>(k % h.nx), h.j0 + static_cast<int>(k / h.nx)));
  if (g.block) bad = ranks::first_index(bad);
  if (bad >= 0)
    throw Error(path + ": depth variable '" + f.var_name(2) + "' has a non-finite value at node (" +
                std::to_string(bad % g.nx + 1) + ", " + std::to_string(bad / g.nx + 1) + ")");
  if (f.nvars() > 3) {
    int last = f.nvars() - 1;
    if (g.ny <= 2)
      throw Error(path + ": extra variable '" + f.var_name(last) +
                  "' (zeta override) needs more than 2 rows; Cliffs crashes here, scarp refuses");
    auto z = read_real_variable(f, last, "zeta override");
    if (z.size() < static_cast<size_t>(g.ny))
      throw Error(path + ": zeta override '" + f.var_name(last) + "' needs " + std::to_string(g.ny) + " values");
    z.resize(static_cast<size_t>(g.ny));
    g.zeta_override = z;
  }
  return g;
}

void read_cliffs_lattice(const std::string& path, std::vector<double>& x, std::vector<double>& y) {
  NcFile f(path, NcFile::Mode::read);
  int nx = 0, ny = 0;
  read_lattice_by_id(f, x, y, nx, ny);
}

double x_spacing_on_equator(const Grid& g, int i) {
  const double dx = g.x[static_cast<size_t>(i) + 1] - g.x[static_cast<size_t>(i)];
  return g.spherical ? ((SCARP_PI * SCARP_EARTH_R) / 180.0) * dx : dx;
}

double y_spacing(const Grid& g, int j) {
  const double dy = g.y[static_cast<size_t>(j) + 1] - g.y[static_cast<size_t>(j)];
  return g.spherical ? ((SCARP_PI * SCARP_EARTH_R) / 180.0) * dy : dy;
}

double x_spacing_row_factor(const Grid& g, int j) {
  return g.spherical ? std::cos((SCARP_PI / 180.0) * g.y[static_cast<size_t>(j)]) : 1.0;
}

SweepGeometry make_geometry(const Grid& g, double dt, double min_flow_depth_m, double manning_n_squared) {
  const NodeRect h = g.held();
  SweepGeometry s;
  s.nx = h.nx;
  s.ny = h.ny;
  s.dt = dt;
  s.min_flow_depth_m = min_flow_depth_m;
  s.manning_n_squared = manning_n_squared;
  const double pi = SCARP_PI, R = SCARP_EARTH_R;
  // Whether the whole grid has the x- and y-sweeps decides which arrays exist, not the held part's size.
  if (g.nx > 2) {
    const size_t lnx = static_cast<size_t>(h.nx) - 1;
    s.s1.resize(lnx * static_cast<size_t>(h.ny));
    for (int j = 0; j < h.ny; ++j) {
      const double a = x_spacing_row_factor(g, h.j0 + j);
      for (size_t i = 0; i < lnx; ++i) {
        const int gi = h.i0 + static_cast<int>(i);
        s.s1[static_cast<size_t>(j) * lnx + i] = g.spherical ? a * x_spacing_on_equator(g, gi) : x_spacing_on_equator(g, gi);
      }
    }
  }
  if (g.ny > 2) {
    // Per row of the whole grid (ny values), then the held rows: zeta's tangents are computed in vector lanes
    // (cliffs_tan.hpp), so the whole column of latitudes goes through cliffs_loop_tan as in one process.
    std::vector<double> s2(static_cast<size_t>(g.ny - 1)), zeta(static_cast<size_t>(g.ny), 0.0);
    for (int j = 0; j < g.ny - 1; ++j) s2[j] = y_spacing(g, j);
    if (g.spherical) {
      const double f = 0.125 / R;
      std::vector<double> phi(static_cast<size_t>(g.ny));
      for (int j = 0; j < g.ny; ++j) phi[j] = (pi / 180.0) * g.y[j];
      const std::vector<double> tan_phi = cliffs_loop_tan(phi);  // Cliffs' vectorised tan (cliffs_tan.hpp)
      for (int j = 0; j < g.ny; ++j) zeta[j] = f * tan_phi[j];
    }
    if (g.zeta_override) zeta = *g.zeta_override;
    s.s2.assign(s2.begin() + h.j0, s2.begin() + h.j0 + h.ny - 1);
    s.zeta.assign(zeta.begin() + h.j0, zeta.begin() + h.j0 + h.ny);
  }
  return s;
}

std::vector<double> cut_rect(const std::vector<double>& whole, int nx, const NodeRect& r) {
  std::vector<double> part(r.size());
  for (int j = 0; j < r.ny; ++j) {
    const auto row = whole.begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(r.j0 + j) * static_cast<size_t>(nx) + r.i0);
    std::copy(row, row + r.nx, part.begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(j) * r.nx));
  }
  return part;
}

std::vector<double> cut_rect(const std::vector<double>& part, const NodeRect& from, const NodeRect& r) {
  if (!rect_contains(from, r)) throw Error("cut_rect: the rectangle is not inside the values' rectangle");
  std::vector<double> out(r.size());
  for (int j = 0; j < r.ny; ++j) {
    const size_t first = static_cast<size_t>(r.j0 - from.j0 + j) * static_cast<size_t>(from.nx) +
                         static_cast<size_t>(r.i0 - from.i0);
    std::copy(part.begin() + static_cast<std::ptrdiff_t>(first), part.begin() + static_cast<std::ptrdiff_t>(first + r.nx),
              out.begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(j) * r.nx));
  }
  return out;
}

bool rect_contains(const NodeRect& o, const NodeRect& r) {
  return r.size() == 0 || (r.i0 >= o.i0 && r.j0 >= o.j0 && r.i0 + r.nx <= o.i0 + o.nx && r.j0 + r.ny <= o.j0 + o.ny);
}

NodeRect rect_union(const NodeRect& a, const NodeRect& b) {
  if (a.size() == 0) return b;
  if (b.size() == 0) return a;
  const int i0 = std::min(a.i0, b.i0), j0 = std::min(a.j0, b.j0);
  return {i0, j0, std::max(a.i0 + a.nx, b.i0 + b.nx) - i0, std::max(a.j0 + a.ny, b.j0 + b.ny) - j0};
}

NodeRect rect_grown(const NodeRect& r, int margin, int nx, int ny) {
  if (r.size() == 0) return r;
  const int i0 = std::max(r.i0 - margin, 0), j0 = std::max(r.j0 - margin, 0);
  return {i0, j0, std::min(r.i0 + r.nx + margin, nx) - i0, std::min(r.j0 + r.ny + margin, ny) - j0};
}

Grid cut_grid(Grid whole, const NodeRect& r) {
  if (whole.block) throw Error(whole.path + ": cut_grid needs a grid held whole");
  whole.dep = cut_rect(whole.dep, whole.nx, r);
  whole.block = r;
  return whole;
}

NodeAreas::NodeAreas(const Grid& g) {
  const double pi = SCARP_PI, R = SCARP_EARTH_R;
  const double beta = (pi * R) / 180.0;
  auto half_width = [](const std::vector<double>& c, int k) {
    const int n = static_cast<int>(c.size());
    if (n == 1) return 1.0;  // a 1-D grid: per unit width
    const double lo = k > 0 ? c[k] - c[k - 1] : 0.0;
    const double hi = k < n - 1 ? c[k + 1] - c[k] : 0.0;
    return 0.5 * (lo + hi);
  };
  for (int i = 0; i < g.nx; ++i) half_x_.push_back(half_width(g.x, i));
  for (int j = 0; j < g.ny; ++j) {
    width_y_.push_back(half_width(g.y, j) * ((g.spherical && g.ny > 1) ? beta : 1.0));
    const double cl = g.spherical ? std::cos((pi / 180.0) * g.y[j]) : 1.0;
    x_scale_.push_back((g.spherical && g.nx > 1) ? beta * cl : 1.0);
  }
}

std::vector<double> node_areas(const Grid& g) {
  const NodeAreas areas(g);
  std::vector<double> a(g.size());
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) a[g.at(i, j)] = areas.at(i, j);
  return a;
}

}  // namespace scarp
