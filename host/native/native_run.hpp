// native_run.hpp — `scarp run CASE.toml`: a TOML case (docs/case-file.md), the numerics of `scarp cliffs`
// (docs/scheme.md §15), CF-1.8 NetCDF-4 outputs, a progress line, a mass balance and a summary.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "../../backends/backend.hpp"

namespace scarp::native {

struct RunOptions {
  std::string case_path;           // the case file ("" with resume_dir: the one its checkpoint names)
  std::string resume_dir;          // --resume OUTDIR: go on from OUTDIR/checkpoint.nc (checkpoint.hpp)
  std::string out_dir;             // --out; "" = the case's output.directory, else "<case stem>-output"
  std::string backend = "openmp";
  BackendOptions backend_options;
  std::string dump_dir;            // --dump-dir: every field after every pass (pass_dump.hpp); per grid in a nest
  std::string dump_steps;          // --dump-steps FIRST:LAST: only these time steps are dumped ("" = all)
  bool quiet = false;              // no progress line
  bool profile = false;            // per-phase timer table (front, update, shore, edge, max, nesting, I/O)
  // In-process callers (the Python package, python/): the case as a table instead of case_path's file (case_path
  // then only names it in messages), keys put over the case's (read_case), and a call after each root step
  // (step 1..steps, the case's steps, the root's model time t in s).
  const toml::table* case_table = nullptr;
  const toml::table* overrides = nullptr;
  std::function<void(long step, long steps, double t)> on_root_step;
};

// What one grid of the run did.
struct GridSummary {
  std::string name, parent;             // parent: "" for the root
  int nx = 0, ny = 0;
  bool spherical = false;
  double dt = 0;                        // time step, s
  bool started = false;                 // a nested grid starts when the wave reaches it
  long steps = 0;                       // steps computed
  double t_start = 0, t_end = 0;        // model time at its start and at the end, s
  double step_seconds = 0;              // wall-clock time spent in its steps, s
  double node_steps_per_second = 0;     // nodes * steps / step_seconds
  double volume_start = 0, volume_end = 0;  // water volume, m^3 (m^2 per metre on a grid of one row)
  bool land_flooded = false;            // some node of depth <= 0 was wet
  double max_runup_m = 0;               // highest max_elevation on flooded land (else on any wet node), m
  double runup_x = 0, runup_y = 0;      // where
  bool runup_found = false;             // some node of [output.runup]'s choice was ever wet
  std::string runup_what;               // what the runup is, e.g. "highest water at a wall" (and the region)
  size_t frames = 0;                    // frames written
  // The largest Courant number (|u| + c) dt / dx over the samples of the run ([run] check_every_steps), its model
  // time, s, and its node (1-based; -1: no wet node sampled) and coordinates.
  double peak_courant = 0, peak_courant_t = 0;
  int peak_courant_i = -1, peak_courant_j = -1;
  double peak_courant_x = 0, peak_courant_y = 0;
};

struct RunSummary {
  std::string case_path, title;
  std::vector<GridSummary> grids;       // the root first, every parent before its children
  long steps = 0;                       // steps of the root grid
  long resumed_at_step = 0;             // --resume: the root step of the checkpoint (0: a run from the start)
  double t_end = 0;                     // the root's model time at the end, s
  bool interrupted = false;             // stopped by SIGINT or SIGTERM
  int interrupt_signal = 0;             // which (SIGINT, SIGTERM), 0 if not interrupted
  double wall_seconds = 0;              // time spent in the time loop, s
  double node_steps_per_second = 0;     // of all grids together
  bool land_flooded = false;            // of the grid with the highest runup (below)
  double max_runup_m = 0;               // the highest runup of all grids (flooded land first), m
  double reference_runup_m = 0;         // [reference] max_runup_m (0: none)
  std::string reference_description;
  std::string directory;                // output directory
  std::vector<std::string> outputs;     // file names in it
};

// Runs the case. Bad input throws Error (one line naming the file and the key) before any file is created;
// a failure during the run removes what it wrote.
RunSummary run_case(const RunOptions& options);

// The summary lines printed at the end of a run.
void print_summary(const RunSummary& s);

}  // namespace scarp::native
