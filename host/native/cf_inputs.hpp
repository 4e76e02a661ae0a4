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
// finite coordinates, a depth at every node) and converted to depth positive down, m.
Grid read_grid_file(const GridSpec& spec, const Case& c, GridReport& report);

// One initial field on its own source lattice, at the record chosen for the start time (docs/scheme.md §4.1: the
// left bracket of the boundary start time, or the first record).
struct InitialSource {
  InitialConditions lattice;   // xs, ys: the source lattice (strictly increasing), m or degrees
  std::vector<double> values;  // nx_src*ny_src values at the record, x fastest, read through float32 as Cliffs
                               // reads its IC files (§1.1); fill values and values below -1e10 become 0
  std::string variable;        // the data variable used
  std::vector<double> times;   // its record times, s (empty: the variable has no time axis)
  int record = 0;              // 0-based record used
  double min = 0, max = 0;     // of values
};
InitialSource read_initial_source(const FieldSource& spec, const Case& c, std::optional<double> t_start,
                                  bool grid_spherical);

}  // namespace scarp::native
