// decomposition.hpp — a grid split into a PX x PY layout of blocks, one per MPI rank (docs/mpi.md).
//
// Block (bx, by) belongs to rank by * px + bx. Along each axis the nodes are dealt as evenly as possible: the first
// (n % p) blocks get one node more. A rank holds its block's own nodes (owned) and a halo of kHaloWidth nodes of
// each neighbouring block (local = owned grown by the halo on every side that has a neighbour). Why the halo is 3
// (docs/scheme.md §14): after one sweep a node's value depends on the limiter (updated neighbours i±1), whose inputs
// come from the update (post-front i±1 of those), whose inputs come from the front (pre-sweep i±1 of those): the
// pre-sweep state up to 3 nodes away along the sweep, and nothing across it. So the halo along a sweep's direction
// is exchanged before that sweep (docs/mpi.md), and a block must be at least 3 nodes wide wherever it is split.
//
// Indices: a grid's nodes along one axis fit an int (Grid::nx); a node's index in the whole grid j * nx + i does not
// (50 000 x 50 000 = 2.5e9 nodes), so every whole-grid index here is 64-bit (GlobalIndex).
#pragma once

#include <cstdint>
#include <string>

#include "../../backends/backend.hpp"

namespace scarp {

constexpr int kHaloWidth = 3;
using GlobalIndex = std::int64_t;

// Index of node (i, j) in a whole grid of nx columns, row-major (x fastest).
inline GlobalIndex global_index(GlobalIndex i, GlobalIndex j, GlobalIndex nx) { return j * nx + i; }

struct BlockLayout {
  int nx = 1, ny = 1;  // the whole grid's nodes along x and y
  int px = 1, py = 1;  // blocks along x and y
  int ranks() const { return px * py; }
  // First node of block b along x (0 <= b <= px; start_x(px) = nx), and the same along y.
  int start_x(int b) const { return start(nx, px, b); }
  int start_y(int b) const { return start(ny, py, b); }
  int block_x(int rank) const { return rank % px; }
  int block_y(int rank) const { return rank / px; }
  // The rank of block (bx, by), -1 outside the layout.
  int rank_of(int bx, int by) const { return (bx < 0 || by < 0 || bx >= px || by >= py) ? -1 : by * px + bx; }
  // The nodes rank `rank` owns, and the nodes it holds (owned plus halo), as rectangles of the whole grid.
  NodeRect owned(int rank) const;
  NodeRect local(int rank) const;
  // Whole-grid nodes held by rank `rank` in all (owned and halo).
  GlobalIndex local_nodes(int rank) const { return static_cast<GlobalIndex>(local(rank).nx) * local(rank).ny; }
  // "PXxPY".
  std::string text() const { return std::to_string(px) + "x" + std::to_string(py); }

 private:
  static int start(int n, int p, int b) {
    const int base = n / p, extra = n % p;
    return b * base + (b < extra ? b : extra);
  }
};

// The layout of `ranks` blocks for a grid of nx x ny nodes: of the PX x PY = ranks that fit (a 1-D grid, nx or
// ny <= 2, splits only along its line), the one with the least halo (the shortest block boundaries), ties to the
// larger PX. Throws Error (one line) if no layout gives every split axis blocks of at least kHaloWidth nodes.
BlockLayout choose_layout(int nx, int ny, int ranks, const std::string& grid_name);
// The layout "PXxPY" (`--decomposition`): throws Error if the text is not of that form, PX * PY != ranks, or a
// block would be narrower than the halo.
BlockLayout parse_layout(const std::string& text, int nx, int ny, int ranks, const std::string& grid_name);
// What is wrong with `layout` for `ranks` ranks (a phrase naming grid_name), "" if nothing.
std::string layout_problem(const BlockLayout& layout, int ranks, const std::string& grid_name);

// The sweep part of rank `rank`'s block as its backend sees it (SweepGeometry::block): swept lines in local
// indices (the whole grid's swept lines, docs/scheme.md §3.1, that the rank owns) and which sides are the grid's edges.
SweepBlock sweep_block(const BlockLayout& layout, int rank);

}  // namespace scarp
