// decomposition.cpp — block layouts of a grid over MPI ranks.
#include "decomposition.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

#include <fmt/format.h>

#include "../../backends/error.hpp"

namespace scarp {

NodeRect BlockLayout::owned(int rank) const {
  const int bx = block_x(rank), by = block_y(rank);
  NodeRect r;
  r.i0 = start_x(bx);
  r.j0 = start_y(by);
  r.nx = start_x(bx + 1) - r.i0;
  r.ny = start_y(by + 1) - r.j0;
  return r;
}

NodeRect BlockLayout::local(int rank) const {
  const NodeRect o = owned(rank);
  const int bx = block_x(rank), by = block_y(rank);
  const int west = bx > 0 ? kHaloWidth : 0, east = bx < px - 1 ? kHaloWidth : 0;
  const int south = by > 0 ? kHaloWidth : 0, north = by < py - 1 ? kHaloWidth : 0;
  return NodeRect{o.i0 - west, o.j0 - south, o.nx + west + east, o.ny + south + north};
}

std::string layout_problem(const BlockLayout& l, int ranks, const std::string& grid_name) {
  if (l.px < 1 || l.py < 1) return fmt::format("decomposition {}: both counts must be >= 1", l.text());
  if (l.ranks() != ranks)
    return fmt::format("decomposition {} has {} blocks but the job has {} ranks (PX * PY must equal the rank count)",
                       l.text(), l.ranks(), ranks);
  if (l.px > 1 && l.nx <= 2) return fmt::format("decomposition {}: grid \"{}\" has no x-sweep to split", l.text(), grid_name);
  if (l.py > 1 && l.ny <= 2) return fmt::format("decomposition {}: grid \"{}\" has no y-sweep to split", l.text(), grid_name);
  // Along an axis that is split, the smallest block (the last ones: n / p nodes) must hold the halo.
  if (l.px > 1 && l.nx / l.px < kHaloWidth)
    return fmt::format("decomposition {}: grid \"{}\" has {} columns, so its blocks would be {} nodes wide, fewer than "
                       "the halo of {} (use fewer blocks along x)",
                       l.text(), grid_name, l.nx, l.nx / l.px, kHaloWidth);
  if (l.py > 1 && l.ny / l.py < kHaloWidth)
    return fmt::format("decomposition {}: grid \"{}\" has {} rows, so its blocks would be {} nodes tall, fewer than the "
                       "halo of {} (use fewer blocks along y)",
                       l.text(), grid_name, l.ny, l.ny / l.py, kHaloWidth);
  return "";
}

BlockLayout choose_layout(int nx, int ny, int ranks, const std::string& grid_name) {
  BlockLayout best;
  best.nx = nx;
  best.ny = ny;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int px = ranks; px >= 1; --px) {
    if (ranks % px != 0) continue;
    BlockLayout l = best;
    l.px = px;
    l.py = ranks / px;
    if (!layout_problem(l, ranks, grid_name).empty()) continue;
    // Halo nodes per block: the boundary length of the cuts (a cut along x costs a column of ny / py nodes).
    const double cost = (px - 1) * static_cast<double>(ny) + (l.py - 1) * static_cast<double>(nx);
    if (cost < best_cost) {
      best_cost = cost;
      best.px = l.px;
      best.py = l.py;
    }
  }
  if (best_cost == std::numeric_limits<double>::infinity())
    throw Error(fmt::format("grid \"{}\" ({} x {} nodes) cannot be split over {} ranks: every layout has blocks "
                            "narrower than the halo of {} nodes (use fewer ranks)",
                            grid_name, nx, ny, ranks, kHaloWidth));
  return best;
}

BlockLayout parse_layout(const std::string& text, int nx, int ny, int ranks, const std::string& grid_name) {
  BlockLayout l;
  l.nx = nx;
  l.ny = ny;
  int used = 0;
  if (std::sscanf(text.c_str(), "%dx%d%n", &l.px, &l.py, &used) != 2 || used != static_cast<int>(text.size()))
    throw Error(fmt::format("--decomposition \"{}\": expected PXxPY, e.g. 2x2", text));
  const std::string problem = layout_problem(l, ranks, grid_name);
  if (!problem.empty()) throw Error(problem);
  return l;
}

SweepBlock sweep_block(const BlockLayout& l, int rank) {
  const NodeRect o = l.owned(rank), h = l.local(rank);
  SweepBlock b;
  b.xrun = l.nx > 2;
  b.yrun = l.ny > 2;
  // The whole grid's swept lines (§3.1: x-sweep rows 1..ny-2, or row 0 of a 1-D grid; y-sweep columns 1..nx-2)
  // that this block owns, in local indices.
  const int row_lo = l.ny > 2 ? 1 : 0, row_hi = l.ny > 2 ? l.ny - 2 : 0;
  const int col_lo = l.nx > 2 ? 1 : 0, col_hi = l.nx > 2 ? l.nx - 2 : 0;
  b.first_row = std::max(row_lo, o.j0) - h.j0;
  b.last_row = std::min(row_hi, o.j0 + o.ny - 1) - h.j0;
  b.first_column = std::max(col_lo, o.i0) - h.i0;
  b.last_column = std::min(col_hi, o.i0 + o.nx - 1) - h.i0;
  b.edge[SweepBlock::west] = h.i0 == 0;
  b.edge[SweepBlock::east] = h.i0 + h.nx == l.nx;
  b.edge[SweepBlock::south] = h.j0 == 0;
  b.edge[SweepBlock::north] = h.j0 + h.ny == l.ny;
  return b;
}

}  // namespace scarp
