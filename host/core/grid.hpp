// grid.hpp — a structured grid: coordinates, still-water depth and the metric arrays of the sweeps
// (docs/scheme.md §2.3, §3).
#pragma once

#include <functional>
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
  // Still-water depth, m (>0 water, <0 land elevation) of the held nodes (held()): node (i, j) at held_at(i, j),
  // which is j*nx+i when the grid is held whole.
  std::vector<double> dep;
  bool spherical = false;     // true: x, y are lon/lat in degrees
  std::optional<std::vector<double>> zeta_override;  // 4th variable of a Cliffs grid: replaces zeta (ny values)
  // Set in an MPI run (docs/mpi.md): dep holds only this rectangle of the grid, the rank's block and its halo
  // (BlockLayout::local). Unset: dep holds every node. x and y always cover the whole grid.
  std::optional<NodeRect> block;

  size_t size() const { return static_cast<size_t>(nx) * static_cast<size_t>(ny); }  // nodes of the whole grid
  size_t at(int i, int j) const { return static_cast<size_t>(j) * nx + i; }  // index in the whole grid
  // The nodes dep holds, and the index there of node (i, j) of the whole grid (which must be held).
  NodeRect held() const { return block ? *block : NodeRect{0, 0, nx, ny}; }
  size_t held_at(int i, int j) const {
    return block ? static_cast<size_t>(j - block->j0) * static_cast<size_t>(block->nx) + static_cast<size_t>(i - block->i0)
                 : at(i, j);
  }
  bool holds(int i, int j) const {
    const NodeRect h = held();
    return i >= h.i0 && i < h.i0 + h.nx && j >= h.j0 && j < h.j0 + h.ny;
  }
};

// The values of `whole` (a field of nx columns, x fastest) in rectangle r, x fastest.
std::vector<double> cut_rect(const std::vector<double>& whole, int nx, const NodeRect& r);
// The values of `part` (the nodes of rectangle `from`, x fastest) in rectangle r, which must lie inside it.
std::vector<double> cut_rect(const std::vector<double>& part, const NodeRect& from, const NodeRect& r);

// Rectangles of nodes (whole-grid indices): whether `outer` holds every node of `inner` (an empty inner: yes); the
// smallest holding both (an empty one counts as none); r grown by `margin` nodes on each side, kept inside a grid
// of nx x ny nodes.
bool rect_contains(const NodeRect& outer, const NodeRect& inner);
NodeRect rect_union(const NodeRect& a, const NodeRect& b);
NodeRect rect_grown(const NodeRect& r, int margin, int nx, int ny);
// The grid held whole, cut to rectangle r (dep only; Grid::block = r).
Grid cut_grid(Grid whole, const NodeRect& r);

// The nodes a rank holds of a grid of nx x ny nodes (its block and halo in an MPI run), none for all: how a reader
// of a grid reads only a block (docs/mpi.md).
using HeldNodes = std::function<std::optional<NodeRect>(int nx, int ny)>;

// Reads a Cliffs master grid by ID: dims 1, 2 -> nx, ny; vars 1, 2, 3 -> x, y, depth(y, x); a 4th (last)
// variable, if any, is the zeta override. Coordinates must be strictly increasing. With `held`, the depth is read
// for the held nodes only (a hyperslab; Grid::block), and its check of finite values is combined over the ranks
// (every rank reads its block of the same file: a collective call).
Grid read_cliffs_grid(const std::string& path, bool spherical, const HeldNodes& held = {});

// Reads only the lattice (x, y) of a grid file by ID (child grids, docs/scheme.md §10.2).
void read_cliffs_lattice(const std::string& path, std::vector<double>& x, std::vector<double>& y);

// The x spacing of §3.2 is x_spacing_row_factor(j) * x_spacing_on_equator(i) on spherical grids (cos(lat) times
// beta dlon), x_spacing_on_equator(i) (dx) on Cartesian ones, m: from column i to i+1 (0 <= i < nx-1), row j.
double x_spacing_on_equator(const Grid& grid, int i);
double x_spacing_row_factor(const Grid& grid, int j);
// The y spacing of §3.2 from row j to j+1 (0 <= j < ny-1), m.
double y_spacing(const Grid& grid, int j);

// The metric arrays of §3.2 (s1, s2, zeta) for the sweeps, with the run parameters, over the held nodes (nx, ny
// of the result are held()'s): every value is the one the whole grid's computation gives at that node.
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
