// interpolation.hpp — fields on a source lattice (initial conditions of either mode) and their interpolation onto
// a grid: locate() and I[q] of docs/scheme.md §4.3.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "grid.hpp"

namespace scarp {

// locate() of docs/scheme.md §4.3 on a strictly increasing array: returns the 0-based left bracket index ip and
// the weight w of xx[ip] (value = f[ip]*w + f[ip+1]*(1-w)); w = 0.5 when xx has one value.
// Values of initial fields and sea states below this are missing and count as 0 (Cliffs' nanum, docs/scheme.md §1.2).
constexpr double kMissingBelow = -1.0e10;

struct Bracket {
  int ip = 0;
  double w = 0.5;
};
Bracket locate(const std::vector<double>& xx, double xp);

// One initial field on its source lattice, one time record, values widened from float32 (below -1e10 -> 0).
struct IcField {
  std::string path;
  std::vector<double> values;  // the source nodes of `box`, x fastest
  NodeRect box;                // the whole source lattice, or the part a block needs (source_box)
};
struct InitialConditions {
  std::vector<double> xs, ys, ts;  // source lattice and record times (from the primary file)
  int record = 0;                  // 0-based record used
  std::optional<IcField> h, u, v;  // present files
  std::string primary;             // primary file path
  // Log figures (docs/scheme.md §9.4): max and min of each field, -99999 when absent.
  double max_u = -99999, max_v = -99999, max_h = -99999, min_u = -99999, min_v = -99999, min_h = -99999;
};

// Adds the interpolation I[q] of a source field onto the grid's held nodes to `target` (Grid::held_at), §4.3.
// q holds the source nodes of `box` (x fastest; null: the whole source lattice).
void add_interpolated(const InitialConditions& ic, const std::vector<double>& q, const Grid& grid,
                      std::vector<double>& target, double sign = 1.0, const NodeRect* box = nullptr);
// The source nodes add_interpolated reads for the grid's held nodes (an empty rectangle if none): what a rank reads
// of an initial field for its block.
NodeRect source_box(const InitialConditions& ic, const Grid& grid);

}  // namespace scarp
