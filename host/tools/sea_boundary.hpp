// sea_boundary.hpp — `scarp boundary-from-sea`: Cliffs' ComputeBoundaryInput tool (docs/scheme.md §11.2). Builds the
// boundary-input files of a target grid (§5.1 format, read by `scarp cliffs` with BPREFIX = the case) from a
// lon x lat x time sea-state data set: an h file plus u and v files whose paths differ from it only in the last
// 'h' (for example a parent run's screenshots <case>_sea_h.nc, _sea_u.nc, _sea_v.nc).
#pragma once

#include <string>
#include <vector>

namespace scarp {

struct SeaBoundaryOptions {
  std::string h_file;       // sea-surface elevation data set; u and v files are named after it
  std::string target_grid;  // grid whose boundary is built (its lattice is read by ID, as a nested grid's)
  std::string out_case;     // OUTDIR/CASE: writes OUTDIR/CASE_<target stem>_{west,east,south,north}.nc
  std::string units = "m";  // units of the data set: "m", or "cm" (all three fields are then scaled by 0.01)
  double threshold = 0.0;   // still-sea threshold in the data set's units: the files start at the first record
                            // whose |h| exceeds it (strictly) somewhere in the source block around the target
  bool quiet = false;
};

struct SeaBoundaryResult {
  std::vector<std::string> files;  // west, east, south, north
  std::string stem;                // target grid stem used in the file names
  int first_record = 0;            // 0-based source record of the first boundary record
  int records = 0;                 // boundary records written (source records first_record..end)
};

// Runs the tool. Throws scarp::Error on bad options or input (then no output file is left behind).
SeaBoundaryResult run_boundary_from_sea(const SeaBoundaryOptions& options);

// The u (component 'u') or v file name of an h file: its path with the last 'h' replaced (§11.2 step 3).
// Throws Error if the file name part has no 'h'.
std::string sea_companion_file(const std::string& h_file, char component);

}  // namespace scarp
