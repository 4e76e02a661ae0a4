// fault_inputs.hpp — the [source] faults of a case on its grids: the checks of their positions against the grids,
// each grid's deformation and bottom motion, and the <grid>_deformation.nc file of `scarp deform`.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "../core/fault_source.hpp"
#include "../core/interpolation.hpp"
#include "../core/start_up.hpp"
#include "case_file.hpp"

namespace scarp::native {

// The case's faults on one grid, at the nodes this rank needs (all of them in one process).
struct GridSource {
  GridDeformation deformation;          // of the instantaneous subfaults, at the nodes of deformation.rect: those the
                                        // grid's held nodes interpolate from (source_box of the grid's own lattice)
  InitialConditions lattice;            // the grid's own nodes: the lattice of the fields below
  std::vector<double> surface_extra;    // surface_uplift - bottom_uplift (Kajiura's filter), m, of deformation.rect;
                                        // empty without it
  std::shared_ptr<BottomMotion> motion; // the kinematic subfaults at the grid's held nodes; null if none
};

// Reads the depth (positive down, before walls) of a rectangle of nodes of a grid's file: a Grid like the grid but
// holding that rectangle (Grid::block). A collective call in an MPI run (every rank reads its own rectangle).
using DepthReader = std::function<Grid(const NodeRect& box)>;

// Each fault in the grids' coordinates (longitude_deg/latitude_deg on spherical grids, x_m/y_m on Cartesian ones),
// and its surface projection meeting at least one grid (partly is enough); else a CaseError naming the fault's table or row.
void check_fault_positions(const Case& c, const std::vector<const Grid*>& grids);

// The faults on `grid` (its depth as read, before walls: the slope of the horizontal-displacement term and the
// reach of Kajiura's filter), at the nodes its held nodes need. A grid held as an MPI rank's block reads the depths
// of the nodes around it that the source needs through `read_depth` (source_depth_box: one node for the slope, the
// filter's reach of the block's wet nodes); every rank calls it the same number of times.
GridSource source_on_grid(const Case& c, const Grid& grid, const DepthReader& read_depth);

// The initial fields of a grid with the source: its bottom uplift as a bottom deformation (the path of an
// [initial] bottom_deformation file, interpolated from the grid's own nodes, which is exact), plus the filtered
// surface if any; the velocities of `base`.
InitialFields source_initial_fields(const InitialFields& base, const GridSource& source);

// `scarp deform CASE.toml --out DIR`: the final deformation of every subfault (kinematic ones at the end of their
// rise) on every grid, as DIR/<grid>_deformation.nc; no tsunami is run. Returns the files written.
std::vector<std::string> deform_case(const std::string& case_path, const std::string& out_dir);

}  // namespace scarp::native
