// smooth_depth.hpp — the depth smoothing of Cliffs' companion tool depth_ssl (docs/scheme.md §11.1): node-wise
// changes to a depth map that limit abrupt depth jumps, which destabilise VTCS-2. Pure numerics on an
// in-memory array; the file tool around it is smooth_depth_tool.hpp.
#pragma once

#include <functional>
#include <vector>

namespace scarp {

struct SmoothingOptions {
  double ratio = 2.0;      // alpha: largest allowed ratio sqrt(depth) neighbour / sqrt(depth) node (depth_ssl: 1.5..2.5)
  double min_depth = 0.1;  // depmin, m: a node with depth < depmin is land (must be > 0)
  int max_passes = 12;     // passes per stage; a stage stops at the first pass with no adjustment
};

// One pass over the grid: every column (along y), then every row (along x).
struct SmoothingPass {
  int number = 0;               // 1-based pass number within its stage
  long column_adjustments = 0;  // node values changed while processing the columns
  long row_adjustments = 0;     // ... and the rows
  long adjustments() const { return column_adjustments + row_adjustments; }
};

struct SmoothingReport {
  std::vector<SmoothingPass> open_water;  // stage 1 passes, in order
  std::vector<SmoothingPass> coastline;   // stage 2 passes, in order
  // A stage converged when its last pass made no adjustment (false: max_passes passes all adjusted something).
  bool open_water_converged() const { return !open_water.empty() && open_water.back().adjustments() == 0; }
  bool coastline_converged() const { return !coastline.empty() && coastline.back().adjustments() == 0; }
};

enum class SmoothingStage { open_water, coastline };

// Smooths depth in place. depth: nx*ny values, index j*nx + i (i = 0..nx-1 along x, j = 0..ny-1 along y), m,
// positive = water depth, negative = land elevation.
//  1. Open water: on each line, with q = sqrt(depth) on wet nodes (depth >= depmin), every interior node k whose
//     neighbours are both wet and q(k+1)/q(k) > alpha or q(k-1)/q(k) > alpha gets q(k) = (q(k-1) + q(k+1))/2 and
//     depth(k) = q(k)*q(k), in increasing k (an updated q(k-1) is used at node k).
//  2. Coastline: on each line, with the land flags of the line's start, every interior wet node with exactly one
//     dry neighbour whose wet neighbour's depth D gives D/depth(k) > alpha^2 gets depth(k) = D/alpha^2.
// The end nodes of every line are never changed, and nodes not adjusted keep their exact value. An adjustment
// counts only when it changes the value: the condition can hold again for a node already set (for instance
// D/(D/alpha^2) > alpha^2 after rounding), and such a no-op must not keep a stage from converging. The grid
// produced is the same as when every adjustment is counted. `on_pass` is called after every pass.
SmoothingReport smooth_depth(std::vector<double>& depth, int nx, int ny, const SmoothingOptions& options,
                             const std::function<void(SmoothingStage, const SmoothingPass&)>& on_pass = {});

}  // namespace scarp
