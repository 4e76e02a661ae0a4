// cliffs_run.hpp — `scarp cliffs`: the original program's command line, parameter file, inputs and outputs
// (docs/scheme.md §2–§10), run on a scarp backend.
#pragma once

#include <string>
#include <vector>

#include "../../backends/backend.hpp"

namespace scarp {

struct CliffsRunOptions {
  std::vector<std::string> args;  // Cliffs' own arguments: OUT/PREFIX SRCDIR/ BPREFIX APREFIX PARAMDIR/PARAMS [notes]
  std::string backend = "openmp";
  BackendOptions backend_options;  // OpenCL device choice
  std::string dump_dir;            // if set: every field after every pass is written there (pass_dump.hpp)
  std::string dump_steps;          // "FIRST:LAST": only these time steps are dumped ("" = all)
  bool quiet = false;              // no progress line
  bool profile = false;            // time every phase of the time loop and print the table
};

struct CliffsRunSummary {
  long steps = 0;                // steps computed
  double t_end = 0;              // model time at the end, s
  double wall_seconds = 0;       // time spent in the time loop, s
  double node_steps_per_second = 0;
  double volume_start = 0, volume_end = 0;  // water volume sum(h*area) over wet nodes, m^3 (1-D: m^2)
  std::vector<std::string> outputs;         // files written
};

// Runs one Cliffs case. Throws scarp::Error on bad input (nothing is left half-written).
CliffsRunSummary run_cliffs(const CliffsRunOptions& options);

}  // namespace scarp
