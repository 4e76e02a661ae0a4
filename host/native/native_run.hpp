// native_run.hpp — `scarp run CASE.toml`: a TOML case (docs/case-file.md), the numerics of `scarp cliffs`
// (numerics.md §15), CF-1.8 NetCDF-4 outputs, a progress line, a mass balance and a summary.
#pragma once

#include <string>
#include <vector>

#include "../../backends/backend.hpp"

namespace scarp::native {

struct RunOptions {
  std::string case_path;           // the case file
  std::string out_dir;             // --out; "" = the case's output.directory, else "<case stem>-output"
  std::string backend = "openmp";
  BackendOptions backend_options;
  bool quiet = false;              // no progress line
};

struct RunSummary {
  std::string case_path, title;
  std::string grid_name;
  int nx = 0, ny = 0;
  bool spherical = false;
  double dt = 0;                        // time step, s
  long steps = 0;                       // steps computed
  double t_end = 0;                     // model time at the end, s
  bool interrupted = false;             // stopped by SIGINT
  double wall_seconds = 0;              // time spent in the time loop, s
  double node_steps_per_second = 0;
  double volume_start = 0, volume_end = 0;  // water volume, m^3 (m^2 per metre on a grid of one row)
  bool land_flooded = false;            // some node of depth <= 0 was wet
  double max_runup_m = 0;               // highest max_elevation on flooded land (else on any wet node), m
  double runup_x = 0, runup_y = 0;      // where
  double reference_runup_m = 0;         // [reference] max_runup_m (0: none)
  std::string reference_description;
  std::string directory;                // output directory
  std::vector<std::string> outputs;     // file names in it
  size_t frames = 0;                    // frames written
};

// Runs the case. Bad input throws Error (one line naming the file and the key) before any file is created;
// a failure during the run removes what it wrote.
RunSummary run_case(const RunOptions& options);

// The summary lines printed at the end of a run.
void print_summary(const RunSummary& s);

}  // namespace scarp::native
