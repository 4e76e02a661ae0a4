// start_up.hpp — the start-up pieces both run modes share, so that `scarp cliffs` (Cliffs' files) and `scarp run`
// (a TOML case) compute the same numbers from the same inputs (docs/scheme.md §15): walls (§3.3), checks of the
// depth and of the time step, and the initial state (§4.2). The time loop is the engine's (nest_tree.hpp).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "../../backends/backend.hpp"
#include "interpolation.hpp"
#include "../../backends/error.hpp"
#include "grid.hpp"
#include "netcdf.hpp"
#include "solver.hpp"

namespace scarp {

// ---- Start-up -----------------------------------------------------------------------------------------
// The depth of a wall node (§3.3), m: land that never floods (no water surface reaches 999 m above the datum).
constexpr double kWallDepth = -999.0;
// §3.3 (Cliffs' itopo = 0): every node with dep <= wall_depth becomes dep = kWallDepth, land that never floods.
void apply_walls(Grid& grid, double wall_depth);
// The outermost nodes of each side marked in `walls` (west, east, south, north: column 0, column nx-1, row 0,
// row ny-1) become walls (dep = kWallDepth), as apply_walls makes them: the side reflects as a land wall does
// (the last wet node's mirror ghost, §7.3), half a spacing inside the outermost nodes. `scarp run`'s "wall" sides;
// of the grid's held nodes.
void apply_wall_sides(Grid& grid, const std::array<bool, 4>& walls);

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
  const std::vector<double>* values = nullptr;  // the source nodes of box, x fastest: m (eta) or m/s (u, v)
  const NodeRect* box = nullptr;                // null: values are the whole source lattice (nx_src*ny_src)
  bool present() const { return lattice != nullptr && values != nullptr; }
};

// The initial fields of a run (any of them may be absent).
struct InitialFields {
  InitialField eta;                 // eta0, m: the surface displacement, or the bottom uplift with bottom_deformation
  InitialField u;                   // velocity along x / east, m/s
  InitialField v;                   // velocity along y / north, m/s
  bool bottom_deformation = false;  // Cliffs' quake = 1: eta0 moves the bottom and the water surface with it
  // With bottom_deformation: added to the sea surface after the bottom moved (a Kajiura-filtered surface minus the
  // bottom uplift, m); absent otherwise.
  InitialField surface_after_bottom;
};

// The fields of Cliffs' IC files (one lattice shared by _h, _u and _v).
InitialFields cliffs_initial_fields(const InitialConditions& ic, bool bottom_deformation);

// §4.2 in its order: cel = dep; xvel += I[u]; yvel += I[v]; then dep += I[-eta0] (bottom deformation, changes
// grid.dep) or cel += I[eta0]; cel = celerity(cel), at the grid's held nodes. hmax and velmax are left empty
// (Solver::set_state makes them 0). `min_flow_depth_m` is h_min, m.
State initial_state(Grid& grid, const InitialFields& fields, double min_flow_depth_m);

// The largest Courant number (|u| + c) dt / dx over the wet nodes (c > celmin) and the sweep directions of the
// grid, with dx the shorter of the node's two spacings in that direction.
struct CourantNumber {
  double value = 0;            // the largest Courant number found (0 if no wet node)
  int i = -1, j = -1;          // its node, 0-based (-1 if no wet node)
  double stable_dt = 0;        // the time step that would make it 1 there, s
  double speed = 0;            // |u| + c there, m/s, along the direction that gives the number
  double spacing = 0;          // the node spacing there in that direction, m
  double depth = 0;            // the grid's still-water depth there, m
};
// The shorter of each node's two spacings along each sweep, m (the dx of a Courant number), from nx + 2 ny values
// rather than a grid-sized array: x(i, j) is the shorter x spacing of node (i, j) (a column factor times a row
// factor, as the metric of §3.2), y(j) the shorter y spacing of row j.
class ShortestSpacing {
 public:
  explicit ShortestSpacing(const Grid& grid);
  bool along_x() const { return !x_.empty(); }  // the grid has an x-sweep
  bool along_y() const { return !y_.empty(); }  // and a y-sweep
  double x(int i, int j) const {
    return spherical_ ? x_row_factor_[static_cast<size_t>(j)] * x_[static_cast<size_t>(i)] : x_[static_cast<size_t>(i)];
  }
  double y(int j) const { return y_[static_cast<size_t>(j)]; }

 private:
  bool spherical_;
  std::vector<double> x_;             // per column: the shorter x_spacing_on_equator on either side, m
  std::vector<double> x_row_factor_;  // per row: x_spacing_row_factor (cos(lat); 1 on Cartesian grids)
  std::vector<double> y_;             // per row: the shorter y spacing on either side, m
};
// Grids of at least this many nodes are scanned by every OpenMP thread (max_courant_number, first_unsound_node);
// smaller ones by one: starting a parallel region costs more than their scan (much more on a loaded machine: a
// 2-thread region on a 384-node line made a run 10 times slower).
constexpr size_t kParallelScanNodes = size_t{1} << 16;
// `dt` is the time step, s; `celmin` the celerity of h_min; `state` of the grid's held nodes. With `region`, only
// its nodes are scanned (an MPI rank's own nodes; the state is then read there only), else the held nodes.
CourantNumber max_courant_number(const Grid& grid, const ShortestSpacing& spacing, double dt, const State& state,
                                 double celmin, const NodeRect* region = nullptr);
// The largest of every rank's Courant number (each rank's max_courant_number over its nodes; of equals the first in
// memory order of a grid of nx columns, as one scan of the whole grid finds it). A collective call in an MPI run.
CourantNumber max_courant_over_ranks(const CourantNumber& mine, int nx);

// Throws Error("<where_dt> <dt> s gives Courant number ... > 1 at wet node (i, j) ...") when the number is > 1.
// `where_dt` names the time-step field, e.g. "params.txt: 'time step'".
void require_courant_at_most_one(const CourantNumber& courant, const Grid& grid, double dt, const std::string& where_dt);

}  // namespace scarp
