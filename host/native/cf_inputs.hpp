// cf_inputs.hpp — the NetCDF inputs of `scarp run`, found by name and CF attributes rather than by position:
// the grid of a [[grid]] table and the initial fields of [initial]. Every error names the case file, the key
// and the NetCDF file with its variable.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "../core/interpolation.hpp"
#include "../core/grid.hpp"
#include "case_file.hpp"

namespace scarp::native {

// How the grid's variables were found (for the log).
struct GridReport {
  std::string depth_variable, x_variable, y_variable;  // the variables used
  std::string depth_found_by;                          // e.g. "standard_name 'sea_floor_depth_below_geoid'"
  bool depth_is_elevation = false;                     // positive up in the file: negated into depth
  std::string coordinates_from;                        // e.g. "units 'meters' of 'xxx'" or "the case"
};

// Reads the grid of a [[grid]] table: depth(y, x) with its coordinate variables, checked (strictly increasing
// finite coordinates, a depth at every node) and converted to depth positive down, m. With `held` (an MPI run), the
// depth is read for the held nodes only (a hyperslab; Grid::block) and its checks are combined over the ranks so that
// they give the one-process error (a collective call: every rank reads its block of the same file).
Grid read_grid_file(const GridSpec& spec, const Case& c, GridReport& report, const HeldNodes& held = {});

// The depth (positive down, as read_grid_file converts it; no walls) of the nodes of `box` of a grid read by
// read_grid_file (its file and the variable `report` names): a Grid like `grid` holding box (Grid::block). The nodes'
// depths were checked by the ranks that hold them. A collective call in an MPI run.
Grid read_depth_box(const Grid& grid, const GridReport& report, const NodeRect& box);

// One initial field on its own source lattice, at the record chosen for the start time (docs/scheme.md §4.1: the
// left bracket of the boundary start time, or the first record), and the part of it each grid of the run reads.
struct InitialSource {
  InitialConditions lattice;   // xs, ys: the source lattice (strictly increasing), m or degrees
  // Per grid (in the order given to read_initial_source): the source nodes its held nodes interpolate from
  // (source_box; the whole lattice or less) and their values at the record, x fastest, read through float32 as
  // Cliffs reads its IC files (§1.1); fill values and values below -1e10 become 0.
  struct Part {
    NodeRect box;
    std::vector<double> values;
  };
  std::vector<Part> parts;
  std::string variable;        // the data variable used
  std::vector<double> times;   // its record times, s (empty: the variable has no time axis)
  int record = 0;              // 0-based record used
  double min = 0, max = 0;     // of the whole field's values (the log)
};
// The checks of the whole field (finite values, unless NaN is its fill value) and its min / max are made over bands
// of its rows, one band per rank in an MPI run (a grid held as a block), combined so that the error is the one-process
// error; no rank reads the whole field (a collective call then).
InitialSource read_initial_source(const FieldSource& spec, const Case& c, std::optional<double> t_start,
                                  bool grid_spherical, const std::vector<const Grid*>& grids);

}  // namespace scarp::native
