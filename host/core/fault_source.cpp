// fault_source.cpp — subfaults on a grid (fault_source.hpp). The local frame of a subfault is GeoClaw's
// (dtopotools.SubFault): the reference point is moved along the dip to the bottom edge's centre, the offset turned
// into degrees with the cosine of the reference point's latitude; a node at (lon, lat) is then
// (x, y) = (LAT2METER cos(lat) (lon - lon_b), LAT2METER (lat - lat_b)) metres from it, turned to along-strike and
// up-dip distances for Okada's formulas.
#include "fault_source.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

#include "../../backends/error.hpp"
#include "okada.hpp"

namespace scarp {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;

// A subfault in its Okada frame: the bottom edge's centre (grid coordinates), the strike and the dislocation.
struct FaultFrame {
  OkadaFault okada;
  double x_bottom = 0, y_bottom = 0;  // degrees or m
  double sin_strike = 0, cos_strike = 0;
};

// The horizontal vector (up_x, up_y) from the bottom edge to the top edge (up-dip: to the left of the strike), in
// grid units (degrees with the cosine of the reference point's latitude, as GeoClaw), and the share of the width
// between the reference point and the bottom edge (returned).
double up_dip_offset(const Subfault& f, bool spherical, double& up_x, double& up_y) {
  const double up_dip_m = f.width_m * std::cos(f.dip_deg * kDegree);
  up_x = -up_dip_m * std::cos(f.strike_deg * kDegree);
  up_y = up_dip_m * std::sin(f.strike_deg * kDegree);
  if (spherical) {
    up_x /= kFaultMetresPerDegree * std::cos(f.y * kDegree);
    up_y /= kFaultMetresPerDegree;
  }
  return f.reference == FaultReference::top_center ? 1.0 : f.reference == FaultReference::centroid ? 0.5 : 0.0;
}

FaultFrame fault_frame(const Subfault& f, bool spherical) {
  FaultFrame fr;
  const double dip = f.dip_deg * kDegree;
  fr.sin_strike = std::sin(f.strike_deg * kDegree);
  fr.cos_strike = std::cos(f.strike_deg * kDegree);
  double up_x = 0, up_y = 0;
  const double below = up_dip_offset(f, spherical, up_x, up_y);
  fr.x_bottom = f.x - below * up_x;
  fr.y_bottom = f.y - below * up_y;
  fr.okada.length_m = f.length_m;
  fr.okada.width_m = f.width_m;
  fr.okada.bottom_depth_m = f.depth_m + below * f.width_m * std::sin(dip);
  fr.okada.dip_rad = dip;
  fr.okada.strike_slip_m = f.slip_m * std::cos(f.rake_deg * kDegree);
  fr.okada.dip_slip_m = f.slip_m * std::sin(f.rake_deg * kDegree);
  return fr;
}

// The index of node (i, j) (whole-grid indices) among the nodes of rectangle r, x fastest.
size_t in_rect(const NodeRect& r, int i, int j) {
  return static_cast<size_t>(j - r.j0) * static_cast<size_t>(r.nx) + static_cast<size_t>(i - r.i0);
}

// Adds the displacement of one subfault at every node of d.rect to (ux, uy, uz), east/north/up.
void add_subfault(const Grid& grid, const Subfault& f, double poisson, GridDeformation& d) {
  const FaultFrame fr = fault_frame(f, grid.spherical);
  const NodeRect& r = d.rect;
  for (int j = r.j0; j < r.j0 + r.ny; ++j) {
    const double lat = grid.y[static_cast<size_t>(j)];
    const double yy = grid.spherical ? kFaultMetresPerDegree * (lat - fr.y_bottom) : lat - fr.y_bottom;
    const double metres_x = grid.spherical ? kFaultMetresPerDegree * std::cos(lat * kDegree) : 1.0;
    for (int i = r.i0; i < r.i0 + r.nx; ++i) {
      const double xx = metres_x * (grid.x[static_cast<size_t>(i)] - fr.x_bottom);
      const double along = xx * fr.sin_strike + yy * fr.cos_strike;
      const double up_dip = -(xx * fr.cos_strike - yy * fr.sin_strike);
      const SurfaceDisplacement u = okada_surface_displacement(fr.okada, along, up_dip, poisson);
      const size_t k = in_rect(r, i, j);
      d.ux[k] += u.ux * fr.sin_strike - u.uy * fr.cos_strike;
      d.uy[k] += u.ux * fr.cos_strike + u.uy * fr.sin_strike;
      d.uz[k] += u.uz;
    }
  }
}

// Metres per unit of the grid's x at row j, and of its y.
double metres_per_x(const Grid& g, int j) {
  return g.spherical ? kFaultMetresPerDegree * std::cos(g.y[static_cast<size_t>(j)] * kDegree) : 1.0;
}
double metres_per_y(const Grid& g) { return g.spherical ? kFaultMetresPerDegree : 1.0; }

}  // namespace

std::vector<double> slope_uplift(const Grid& g, const NodeRect& r, const std::vector<double>& ux,
                                 const std::vector<double>& uy) {
  if (!rect_contains(g.held(), rect_grown(r, 1, g.nx, g.ny)))
    throw Error(g.path + ": slope_uplift needs the depth of the nodes' neighbours");
  std::vector<double> h(r.size(), 0.0);
  auto slope = [](const std::vector<double>& c, int k, int n, auto depth_at, double metres) {
    if (n < 2) return 0.0;
    const int lo = std::max(k - 1, 0), hi = std::min(k + 1, n - 1);
    return (depth_at(hi) - depth_at(lo)) / (metres * (c[static_cast<size_t>(hi)] - c[static_cast<size_t>(lo)]));
  };
  for (int j = r.j0; j < r.j0 + r.ny; ++j) {
    for (int i = r.i0; i < r.i0 + r.nx; ++i) {
      const double dx = slope(g.x, i, g.nx, [&](int m) { return g.dep[g.held_at(m, j)]; }, metres_per_x(g, j));
      const double dy = slope(g.y, j, g.ny, [&](int m) { return g.dep[g.held_at(i, m)]; }, metres_per_y(g));
      const size_t k = in_rect(r, i, j);
      h[k] = ux[k] * dx + uy[k] * dy;
    }
  }
  return h;
}

namespace {

// Kajiura's Green function of the surface above a unit bottom uplift at distance rho depths (Kajiura 1963):
//   G(rho) = (1/pi) sum_n (-1)^n (2n+1) / ((2n+1)^2 + rho^2)^(3/2), whose 2-D Fourier transform is 1/cosh(kH),
// tabulated on rho in [0, kKajiuraReach] (the series alternates: the mean of two partial sums).
constexpr double kKajiuraReach = 6.0;  // depths: G(6) / G(0) ~ 1e-4 (G decays as exp(-pi rho / 2))
constexpr int kKajiuraTable = 600;

const std::array<double, kKajiuraTable + 1>& kajiura_table() {
  static const std::array<double, kKajiuraTable + 1> table = [] {
    std::array<double, kKajiuraTable + 1> t{};
    for (int m = 0; m <= kKajiuraTable; ++m) {
      const double rho2 = std::pow(kKajiuraReach * m / kKajiuraTable, 2);
      double sum = 0, previous = 0;
      for (int n = 0; n < 20000; ++n) {
        const double a = 2.0 * n + 1.0;
        previous = sum;
        sum += (n % 2 ? -1.0 : 1.0) * a / std::pow(a * a + rho2, 1.5);
      }
      t[static_cast<size_t>(m)] = 0.5 * (sum + previous) / kPi;
    }
    return t;
  }();
  return table;
}

double kajiura_green(double rho) {
  const auto& t = kajiura_table();
  const double s = rho / kKajiuraReach * kKajiuraTable;
  const int m = static_cast<int>(s);
  if (m >= kKajiuraTable) return 0.0;
  const double w = s - m;
  return t[static_cast<size_t>(m)] * (1 - w) + t[static_cast<size_t>(m) + 1] * w;
}

// The nodes within kKajiuraReach depths of node (i, j) of depth H > 0 (the support of its filter): columns i0 ..
// i1-1, rows j0 .. j1-1, from the coordinates alone.
NodeRect kajiura_reach(const Grid& g, int i, int j, double H) {
  const double reach_m = kKajiuraReach * H;
  const double mx = metres_per_x(g, j), my = metres_per_y(g);
  const double x0 = g.x[static_cast<size_t>(i)], y0 = g.y[static_cast<size_t>(j)];
  auto range = [](const std::vector<double>& c, double lo, double hi) {
    return std::make_pair(static_cast<int>(std::lower_bound(c.begin(), c.end(), lo) - c.begin()),
                          static_cast<int>(std::upper_bound(c.begin(), c.end(), hi) - c.begin()));
  };
  const auto [i0, i1] = range(g.x, x0 - reach_m / mx, x0 + reach_m / mx);
  const auto [j0, j1] = range(g.y, y0 - reach_m / my, y0 + reach_m / my);
  return {i0, j0, i1 - i0, j1 - j0};
}

// The filtered surface at node (i, j) of depth H > 0: the uplift (of the nodes of `box`, which holds the node's
// reach) weighted by G(r / H) times the nodes' areas within kKajiuraReach depths, the weights normalised to sum 1 (a
// uniform uplift passes unchanged).
double kajiura_at(const Grid& g, const std::vector<double>& uplift, const NodeRect& box, const NodeAreas& area, int i,
                  int j) {
  const double H = g.dep[g.held_at(i, j)];
  const double mx = metres_per_x(g, j), my = metres_per_y(g);
  const double x0 = g.x[static_cast<size_t>(i)], y0 = g.y[static_cast<size_t>(j)];
  const NodeRect reach = kajiura_reach(g, i, j, H);
  double sum = 0, weights = 0;
  for (int jj = reach.j0; jj < reach.j0 + reach.ny; ++jj) {
    const double dy = my * (g.y[static_cast<size_t>(jj)] - y0);
    for (int ii = reach.i0; ii < reach.i0 + reach.nx; ++ii) {
      const double dx = mx * (g.x[static_cast<size_t>(ii)] - x0);
      const double w = kajiura_green(std::sqrt(dx * dx + dy * dy) / H) * area.at(ii, jj);
      sum += w * uplift[in_rect(box, ii, jj)];
      weights += w;
    }
  }
  return weights > 0 ? sum / weights : uplift[in_rect(box, i, j)];
}

// The union of the reaches of the wet nodes (depth > 0) of rect, and rect itself (the grid holds rect's depths).
NodeRect kajiura_box(const Grid& g, const NodeRect& r) {
  NodeRect box = r;
  for (int j = r.j0; j < r.j0 + r.ny; ++j)
    for (int i = r.i0; i < r.i0 + r.nx; ++i)
      if (const double H = g.dep[g.held_at(i, j)]; H > 0) box = rect_union(box, kajiura_reach(g, i, j, H));
  return box;
}

// The filtered surface at the nodes of rect from the uplift of the nodes of box (kajiura_box of rect).
std::vector<double> kajiura_filter(const Grid& g, const std::vector<double>& uplift, const NodeRect& box,
                                   const NodeRect& r) {
  const NodeAreas area(g);
  std::vector<double> out = cut_rect(uplift, box, r);  // land (depth <= 0) keeps the uplift: no water column to filter
  for (int j = r.j0; j < r.j0 + r.ny; ++j)
    for (int i = r.i0; i < r.i0 + r.nx; ++i)
      if (g.dep[g.held_at(i, j)] > 0) out[in_rect(r, i, j)] = kajiura_at(g, uplift, box, area, i, j);
  return out;
}

double as_float32(double v) { return static_cast<double>(static_cast<float>(v)); }

// uz, ux, uy and the horizontal term of the instantaneous (or the kinematic) subfaults at the nodes of rect; the
// bottom uplift (rounded).
GridDeformation sum_subfaults(const Grid& grid, const std::vector<Subfault>& faults, const SourceOptions& options,
                              bool kinematic, const NodeRect& rect) {
  GridDeformation d;
  d.rect = rect;
  for (auto* v : {&d.uz, &d.ux, &d.uy, &d.horizontal_term}) v->assign(rect.size(), 0.0);
  for (const Subfault& f : faults)
    if (f.kinematic() == kinematic) add_subfault(grid, f, options.poisson_ratio, d);
  if (options.horizontal_displacement) d.horizontal_term = slope_uplift(grid, rect, d.ux, d.uy);
  d.bottom_uplift.resize(rect.size());
  for (size_t k = 0; k < rect.size(); ++k) d.bottom_uplift[k] = as_float32(d.uz[k] + d.horizontal_term[k]);
  return d;
}

// The arrays of d (of the nodes of d.rect) cut to rectangle r inside it.
void cut_deformation(GridDeformation& d, const NodeRect& r) {
  if (r.i0 == d.rect.i0 && r.j0 == d.rect.j0 && r.nx == d.rect.nx && r.ny == d.rect.ny) return;  // one process
  for (auto* v : {&d.uz, &d.ux, &d.uy, &d.horizontal_term, &d.bottom_uplift})
    if (!v->empty()) *v = cut_rect(*v, d.rect, r);
  d.rect = r;
}

}  // namespace

std::string subfault_problem(const Subfault& f) {
  auto finite = [](double v) { return std::isfinite(v); };
  for (double v : {f.strike_deg, f.dip_deg, f.rake_deg, f.slip_m, f.length_m, f.width_m, f.depth_m, f.x, f.y,
                   f.rupture_time_s, f.rise_time_s})
    if (!finite(v)) return "has a value that is not a finite number";
  if (!(f.dip_deg > 0 && f.dip_deg <= 90)) return fmt::format("'dip_deg' must be in (0, 90], found {}", f.dip_deg);
  if (!(f.length_m > 0)) return fmt::format("'length_km' must be > 0, found {}", f.length_m / 1e3);
  if (!(f.width_m > 0)) return fmt::format("'width_km' must be > 0, found {}", f.width_m / 1e3);
  if (!(f.depth_m >= 0)) return fmt::format("'depth_km' must be >= 0, found {}", f.depth_m / 1e3);
  if (f.rupture_time_s < 0) return fmt::format("'rupture_time_s' must be >= 0, found {}", f.rupture_time_s);
  if (f.rise_time_s < 0) return fmt::format("'rise_time_s' must be >= 0, found {}", f.rise_time_s);
  const double above = f.reference == FaultReference::bottom_center ? 1.0
                       : f.reference == FaultReference::centroid    ? 0.5
                                                                    : 0.0;
  const double top_m = f.depth_m - above * f.width_m * std::sin(f.dip_deg * kDegree);
  if (top_m < -1e-9 * f.width_m)
    return fmt::format("'depth_km' = {} puts the top edge {:.4g} km above the sea floor's datum (depth {:.4g} km at "
                       "the {}): the fault must be under ground",
                       f.depth_m / 1e3, -top_m / 1e3, f.depth_m / 1e3,
                       above == 1.0 ? "bottom edge" : above == 0.5 ? "centroid" : "top edge");
  return "";
}

std::array<std::array<double, 2>, 4> subfault_outline(const Subfault& f, bool spherical) {
  double up_x = 0, up_y = 0;
  const double below = up_dip_offset(f, spherical, up_x, up_y);
  // Half the length along the strike, in grid units (degrees with the reference latitude's cosine, as up_dip_offset).
  double half_x = 0.5 * f.length_m * std::sin(f.strike_deg * kDegree);
  double half_y = 0.5 * f.length_m * std::cos(f.strike_deg * kDegree);
  if (spherical) {
    half_x /= kFaultMetresPerDegree * std::cos(f.y * kDegree);
    half_y /= kFaultMetresPerDegree;
  }
  const double bottom_x = f.x - below * up_x, bottom_y = f.y - below * up_y;  // the bottom edge's centre
  return {{{bottom_x - half_x, bottom_y - half_y},
           {bottom_x + half_x, bottom_y + half_y},
           {bottom_x + up_x - half_x, bottom_y + up_y - half_y},
           {bottom_x + up_x + half_x, bottom_y + up_y + half_y}}};
}

bool outline_meets_grid(const std::array<std::array<double, 2>, 4>& outline, const Grid& grid) {
  // Separating axes of two convex sets: they are apart if and only if their projections on one of the rectangle's
  // axes or on the normal of one of the outline's edges do not overlap. The outline's edges, in order around it:
  // bottom (0-1), up the dip (1-3), top (3-2), down (2-0).
  const std::array<double, 2> box[4] = {{grid.x.front(), grid.y.front()}, {grid.x.back(), grid.y.front()},
                                        {grid.x.front(), grid.y.back()}, {grid.x.back(), grid.y.back()}};
  std::vector<std::array<double, 2>> axes = {{1, 0}, {0, 1}};
  const int order[5] = {0, 1, 3, 2, 0};
  for (int e = 0; e < 4; ++e) {
    const auto& a = outline[static_cast<size_t>(order[e])];
    const auto& b = outline[static_cast<size_t>(order[e + 1])];
    if (a != b) axes.push_back({a[1] - b[1], b[0] - a[0]});
  }
  for (const auto& n : axes) {
    auto project = [&](const std::array<double, 2>& p) { return n[0] * p[0] + n[1] * p[1]; };
    double lo_o = project(outline[0]), hi_o = lo_o, lo_b = project(box[0]), hi_b = lo_b;
    for (int k = 1; k < 4; ++k) {
      lo_o = std::min(lo_o, project(outline[static_cast<size_t>(k)]));
      hi_o = std::max(hi_o, project(outline[static_cast<size_t>(k)]));
      lo_b = std::min(lo_b, project(box[k]));
      hi_b = std::max(hi_b, project(box[k]));
    }
    if (hi_o < lo_b || hi_b < lo_o) return false;
  }
  return true;
}

NodeRect source_depth_box(const Grid& grid, const NodeRect& rect, const SourceOptions& options) {
  if (!options.kajiura_filter && !options.horizontal_displacement) return NodeRect{};
  const NodeRect uplift = options.kajiura_filter ? kajiura_box(grid, rect) : rect;  // the nodes whose uplift is read
  return options.horizontal_displacement ? rect_grown(uplift, 1, grid.nx, grid.ny) : uplift;
}

GridDeformation deform_grid(const Grid& grid, const std::vector<Subfault>& faults, const SourceOptions& options,
                            const NodeRect& rect) {
  if (!options.kajiura_filter) {
    GridDeformation d = sum_subfaults(grid, faults, options, false, rect);
    d.surface_uplift = d.bottom_uplift;
    return d;
  }
  // The filter of rect's nodes reads the uplift of every node within its reach (kajiura_box): the uplift is made
  // there, filtered at rect's nodes, and the rest let go.
  if (!rect_contains(grid.held(), rect)) throw Error(grid.path + ": Kajiura's filter needs the depth of its nodes");
  GridDeformation d = sum_subfaults(grid, faults, options, false, kajiura_box(grid, rect));
  d.surface_uplift = kajiura_filter(grid, d.bottom_uplift, d.rect, rect);
  for (double& v : d.surface_uplift) v = as_float32(v);
  cut_deformation(d, rect);
  return d;
}

GridDeformation deform_grid(const Grid& grid, const std::vector<Subfault>& faults, const SourceOptions& options) {
  return deform_grid(grid, faults, options, grid.held());
}

void BottomMotion::add(double rupture_time_s, double rise_time_s, std::vector<double> uplift_m) {
  groups_.push_back({rupture_time_s, rise_time_s, std::move(uplift_m)});
}

double BottomMotion::fraction(const Group& g, double t_s) {
  if (!(t_s > g.rupture_time_s)) return 0.0;
  if (!(t_s < g.rupture_time_s + g.rise_time_s)) return 1.0;
  return (t_s - g.rupture_time_s) / g.rise_time_s;
}

bool BottomMotion::move(double t0_s, double t1_s, State& s) const {
  bool moved = false;
  for (const Group& g : groups_) {
    const double step = fraction(g, t1_s) - fraction(g, t0_s);
    if (step == 0) continue;
    moved = true;
    for (size_t k = 0; k < s.dep.size(); ++k) s.dep[k] -= step * g.uplift_m[k];  // the water column rises with it
  }
  return moved;
}

BottomMotion bottom_motion(const Grid& grid, const std::vector<Subfault>& faults, const SourceOptions& options,
                           const NodeRect& rect) {
  std::vector<std::pair<double, double>> timings;
  for (const Subfault& f : faults)
    if (f.kinematic() && std::find(timings.begin(), timings.end(), std::make_pair(f.rupture_time_s, f.rise_time_s)) ==
                             timings.end())
      timings.emplace_back(f.rupture_time_s, f.rise_time_s);
  BottomMotion motion;
  for (const auto& [rupture, rise] : timings) {
    std::vector<Subfault> group;
    for (const Subfault& f : faults)
      if (f.kinematic() && f.rupture_time_s == rupture && f.rise_time_s == rise) group.push_back(f);
    motion.add(rupture, rise, sum_subfaults(grid, group, options, true, rect).bottom_uplift);
  }
  return motion;
}

}  // namespace scarp
