// host/core/fault_source.cpp on grids built in memory: the horizontal-displacement term on a planar slope (an
// answer known by hand), a fault on a geographic grid against Okada evaluated by this test in GeoClaw's frame, and
// the deformation of a rectangle of a grid (an MPI rank's part) against the whole grid's, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "host/core/fault_source.hpp"
#include "backends/error.hpp"
#include "host/core/okada.hpp"

namespace scarp {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

Grid lattice(bool spherical, double x0, double dx, int nx, double y0, double dy, int ny) {
  Grid g;
  g.spherical = spherical;
  g.nx = nx;
  g.ny = ny;
  for (int i = 0; i < nx; ++i) g.x.push_back(x0 + dx * i);
  for (int j = 0; j < ny; ++j) g.y.push_back(y0 + dy * j);
  g.dep.assign(g.size(), 0.0);
  return g;
}

// A sea floor deepening eastward by 5 cm per m (depth 1000 + 0.05 x) and shoaling northward by 2 cm per m, moved
// 2 m east and 3 m north everywhere: at a fixed point the floor is now the one that was 2 m west (0.1 m shallower)
// and 3 m south (0.06 m deeper): an uplift of 0.1 - 0.06 = 0.04 m, at every node (the slope is planar, so the
// one-sided differences at the edges are exact too).
TEST(SlopeUplift, PlanarSlopeMovedSideways) {
  Grid g = lattice(false, 0.0, 500.0, 7, 0.0, 400.0, 5);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) g.dep[g.at(i, j)] = 1000.0 + 0.05 * g.x[i] - 0.02 * g.y[j];
  const std::vector<double> ux(g.size(), 2.0), uy(g.size(), 3.0);
  for (double h : slope_uplift(g, g.held(), ux, uy)) EXPECT_NEAR(h, 0.04, 1e-12);
  // Moved west, up the slope: the floor that arrives is deeper, a subsidence.
  const std::vector<double> west(g.size(), -2.0), none(g.size(), 0.0);
  for (double h : slope_uplift(g, g.held(), west, none)) EXPECT_NEAR(h, -0.1, 1e-12);
}

// The same on a geographic grid: the slope per degree is turned into metres with LAT2METER (and cos(lat) along x).
TEST(SlopeUplift, GeographicSlopeInMetres) {
  Grid g = lattice(true, 140.0, 0.01, 5, 38.0, 0.01, 4);
  const double per_degree_y = kFaultMetresPerDegree;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) g.dep[g.at(i, j)] = 2000.0 + 0.01 * per_degree_y * (g.y[j] - 38.0);
  const std::vector<double> ux(g.size(), 5.0), uy(g.size(), 4.0);
  for (double h : slope_uplift(g, g.held(), ux, uy)) EXPECT_NEAR(h, 0.04, 1e-9);  // 4 m north, 1 cm per m deeper
}

// A thrust on a 41 x 41 node grid of 0.05 degrees around (141 E, 38 N), its centroid given: scarp's uz, ux, uy at
// every node against Okada evaluated here in GeoClaw's frame (dtopotools.SubFault.okada): the bottom edge's centre
// is the centroid moved down the dip by W cos(dip) / 2 (in degrees with the centroid's latitude), a node is at
// x = LAT2METER cos(lat) (lon - lon_b), y = LAT2METER (lat - lat_b) from it, turned to along-strike and up-dip.
TEST(FaultOnGeographicGrid, MatchesOkadaInGeoClawsFrame) {
  const Grid g = lattice(true, 140.0, 0.05, 41, 37.0, 0.05, 41);
  // where, strike, dip, rake (deg), slip (m), length, width, depth of the centroid (m), reference, lon, lat.
  const Subfault f{"test", 30, 25, 80, 5, 60e3, 30e3, 15e3, FaultReference::centroid, 141.0, 38.0};
  const GridDeformation d = deform_grid(g, {f}, SourceOptions{});

  const double strike = f.strike_deg * kDegree, dip = f.dip_deg * kDegree;
  const double half_up_m = 0.5 * f.width_m * std::cos(dip);  // horizontal, centroid to bottom edge
  const double lon_b = f.x + half_up_m * std::cos(strike) / (kFaultMetresPerDegree * std::cos(f.y * kDegree));
  const double lat_b = f.y - half_up_m * std::sin(strike) / kFaultMetresPerDegree;
  OkadaFault o;
  o.length_m = f.length_m;
  o.width_m = f.width_m;
  o.bottom_depth_m = f.depth_m + 0.5 * f.width_m * std::sin(dip);
  o.dip_rad = dip;
  o.strike_slip_m = f.slip_m * std::cos(f.rake_deg * kDegree);
  o.dip_slip_m = f.slip_m * std::sin(f.rake_deg * kDegree);
  double worst = 0, peak = 0;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const double xx = kFaultMetresPerDegree * std::cos(g.y[j] * kDegree) * (g.x[i] - lon_b);
      const double yy = kFaultMetresPerDegree * (g.y[j] - lat_b);
      const double along = xx * std::sin(strike) + yy * std::cos(strike);
      const double up_dip = -(xx * std::cos(strike) - yy * std::sin(strike));
      const SurfaceDisplacement u = okada_surface_displacement(o, along, up_dip, 0.25);
      const double east = u.ux * std::sin(strike) - u.uy * std::cos(strike);
      const double north = u.ux * std::cos(strike) + u.uy * std::sin(strike);
      const size_t k = g.at(i, j);
      worst = std::max({worst, std::fabs(d.uz[k] - u.uz), std::fabs(d.ux[k] - east), std::fabs(d.uy[k] - north)});
      peak = std::max(peak, std::fabs(u.uz));
    }
  }
  EXPECT_GT(peak, 0.5);  // a real uplift on the grid (about a third of the slip)
  EXPECT_LE(worst, 1e-12 * peak);
}

// The deformation of a rectangle of nodes (an MPI rank's part: deform_grid over the rectangle, from the depths of
// source_depth_box only) is the whole grid's at those nodes, bit for bit, with the horizontal term and Kajiura's
// filter: over a sea floor from 4 km deep to land, so that the filter's reach (6 depths: up to 24 km, 12 nodes of
// 2 km) varies from node to node, for rectangles inside the grid, at its edges and corners, and the whole grid.
TEST(FaultOnBlock, RectangleIsTheWholeGridsPart) {
  Grid g = lattice(false, 0.0, 2000.0, 60, 0.0, 2000.0, 50);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) g.dep[g.at(i, j)] = 4000.0 - 80.0 * i + 15.0 * std::sin(0.3 * j);
  const Subfault f{"test", 10, 20, 90, 4, 40e3, 20e3, 5e3, FaultReference::top_center, 50e3, 50e3};
  SourceOptions o;
  o.horizontal_displacement = true;
  o.kajiura_filter = true;
  const GridDeformation whole = deform_grid(g, {f}, o);
  double filtered = 0;  // how much the filter changes: the test must see it at work
  for (size_t k = 0; k < g.size(); ++k) filtered = std::max(filtered, std::fabs(whole.surface_uplift[k] - whole.bottom_uplift[k]));
  EXPECT_GT(filtered, 0.01);
  for (const NodeRect r : {NodeRect{20, 15, 10, 8}, NodeRect{0, 0, 7, 9}, NodeRect{45, 30, 15, 20},
                           NodeRect{58, 0, 2, 50}, NodeRect{0, 0, 60, 50}}) {
    const NodeRect box = source_depth_box(g, r, o);
    EXPECT_TRUE(rect_contains(box, r));
    const Grid part = cut_grid(g, box);
    const GridDeformation d = deform_grid(part, {f}, o, r);
    ASSERT_EQ(d.surface_uplift.size(), r.size());
    for (int j = r.j0; j < r.j0 + r.ny; ++j)
      for (int i = r.i0; i < r.i0 + r.nx; ++i) {
        const size_t k = static_cast<size_t>(j - r.j0) * r.nx + (i - r.i0), w = g.at(i, j);
        EXPECT_EQ(d.bottom_uplift[k], whole.bottom_uplift[w]) << i << ", " << j;
        EXPECT_EQ(d.surface_uplift[k], whole.surface_uplift[w]) << i << ", " << j;
        EXPECT_EQ(d.uz[k], whole.uz[w]) << i << ", " << j;
      }
    const BottomMotion none = bottom_motion(part, {f}, o, r);
    EXPECT_TRUE(none.empty());  // the fault slips at once: no motion during the run
  }
  // A rectangle whose depths around it are not held is refused, not computed from other nodes.
  const NodeRect r{20, 15, 10, 8};
  const Grid short_of_one = cut_grid(g, rect_grown(r, 1, g.nx, g.ny));
  EXPECT_THROW(deform_grid(short_of_one, {f}, o, r), Error);
}

}  // namespace
}  // namespace scarp
