// smooth_depth_tool.hpp — `scarp smooth-depth`: Cliffs' depth_ssl tool (docs/scheme.md §11.1) on a grid file.
// Reads a Cliffs bathymetry grid (by ID: dims 1, 2 = x, y; vars 1, 2, 3 = x, y, depth(y, x)), smooths the depth
// and writes a copy of the file in which only the depth values differ: every dimension, attribute and other
// variable is copied with its type, and the depth keeps its type (computed in double, rounded if float).
#pragma once

#include <string>

#include "smooth_depth.hpp"

namespace scarp {

struct SmoothDepthOptions {
  std::string input;        // bathymetry grid file
  std::string outdir;       // existing output directory
  std::string name;         // output file name inside outdir; "" = <input stem>_ssl.nc
  SmoothingOptions smoothing;
  bool quiet = false;       // no per-pass progress on stdout (warnings are still printed)
};

struct SmoothDepthResult {
  std::string output;       // file written
  SmoothingReport report;
  long nodes_changed = 0;   // nodes whose depth value differs from the input's
};

// The alpha range depth_ssl accepts (it clamped with a prompt; scarp refuses values outside).
constexpr double kSmoothingRatioMin = 1.5, kSmoothingRatioMax = 2.5;

// Runs the tool. Throws scarp::Error on bad options or input (then no output file is left behind).
SmoothDepthResult run_smooth_depth(const SmoothDepthOptions& options);

}  // namespace scarp
