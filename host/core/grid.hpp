// grid.hpp — a structured grid: coordinates, still-water depth and the metric arrays of the sweeps
// (docs/scheme.md §2.3, §3).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "../../backends/backend.hpp"

namespace scarp {

struct Grid {
  std::string path;           // file it was read from
  int nx = 0, ny = 0;         // nodes along x (lon) and y (lat)
  std::vector<double> x;      // x coordinate per column i (nx values): m (Cartesian) or degrees east
  std::vector<double> y;      // y coordinate per row j (ny values): m or degrees north
  std::vector<double> dep;    // still-water depth at (i,j), index j*nx+i, m: >0 water, <0 land elevation
  bool spherical = false;     // true: x, y are lon/lat in degrees
  std::optional<std::vector<double>> zeta_override;  // 4th variable of a Cliffs grid: replaces zeta (ny values)

  size_t size() const { return static_cast<size_t>(nx) * static_cast<size_t>(ny); }
  size_t at(int i, int j) const { return static_cast<size_t>(j) * nx + i; }
};

// Reads a Cliffs master grid by ID: dims 1, 2 -> nx, ny; vars 1, 2, 3 -> x, y, depth(y, x); a 4th (last)
// variable, if any, is the zeta override. Coordinates must be strictly increasing.
Grid read_cliffs_grid(const std::string& path, bool spherical);

// Reads only the lattice (x, y) of a grid file by ID (child grids, docs/scheme.md §10.2).
void read_cliffs_lattice(const std::string& path, std::vector<double>& x, std::vector<double>& y);

// The x spacing of §3.2 is x_spacing_row_factor(j) * x_spacing_on_equator(i) on spherical grids (cos(lat) times
// beta dlon), x_spacing_on_equator(i) (dx) on Cartesian ones, m: from column i to i+1 (0 <= i < nx-1), row j.
double x_spacing_on_equator(const Grid& grid, int i);
double x_spacing_row_factor(const Grid& grid, int j);
// The y spacing of §3.2 from row j to j+1 (0 <= j < ny-1), m.
double y_spacing(const Grid& grid, int j);

// The metric arrays of §3.2 (s1, s2, zeta) for the sweeps, with the run parameters.
SweepGeometry make_geometry(const Grid& grid, double dt, double min_flow_depth_m, double manning_n_squared);

// Area represented by node (i,j), m^2 (half-spacing box, with cos(lat) in spherical grids); for mass balance.
// Holds one factor per column and two per row, not one value per node.
class NodeAreas {
 public:
  explicit NodeAreas(const Grid& grid);
  double at(int i, int j) const { return (half_x_[static_cast<size_t>(i)] * x_scale_[static_cast<size_t>(j)]) *
                                         width_y_[static_cast<size_t>(j)]; }

 private:
  std::vector<double> half_x_;   // per column: half the sum of its two x spacings, m or degrees
  std::vector<double> x_scale_;  // per row: degrees -> m along x (beta cos(lat)), 1 in Cartesian grids
  std::vector<double> width_y_;  // per row: its y half-spacing sum, m
};
// NodeAreas as one value per node (nx*ny).
std::vector<double> node_areas(const Grid& grid);

}  // namespace scarp
