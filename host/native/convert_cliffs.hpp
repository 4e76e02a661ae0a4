// convert_cliffs.hpp — `scarp convert-cliffs`: the TOML case of an existing Cliffs run. It takes the same
// arguments as `scarp cliffs` (OUTDIR/CASETITLE SRCDIR/ BPREFIX|0 APREFIX|0 PARAMDIR/PARAMS [notes]) and writes a
// case that `scarp run` computes to the same numbers: the grid, initial-condition and boundary files Cliffs would
// read (their variables named explicitly, as Cliffs finds them by position), the parameters, cadences and gauges.
// With the parameter files of the nested grids (--child), the whole nest of a Cliffs two-stage workflow becomes one
// case: a [[grid]] per file, each nested in the grid whose parameter file lists its grid file.
#pragma once

#include <string>
#include <vector>

namespace scarp::native {

struct ConvertOptions {
  std::vector<std::string> cliffs_args;  // the five (or more) arguments of `scarp cliffs`
  std::string case_path;                 // the case file to write; "" = "<CASETITLE>.toml" in the current directory
  std::vector<std::string> child_params; // parameter files of the nested grids (--child), any depth, any order
};

// Writes the case file and returns its path. Throws Error naming the file and the line or variable.
std::string convert_cliffs(const ConvertOptions& options);

}  // namespace scarp::native
