// Block layouts over MPI ranks (host/core/decomposition.hpp): every node owned exactly once, halos where a neighbour
// is, the swept lines of each block, errors, and 64-bit whole-grid indices on a 50 000 x 50 000 grid.
#include <gtest/gtest.h>

#include <vector>

#include "../../backends/error.hpp"
#include "../../host/core/decomposition.hpp"

using namespace scarp;

namespace {
// Every node of the grid is owned by exactly one rank, and each rank's local rectangle is its owned one grown by the
// halo exactly on the sides that have a neighbour.
void expect_partition(const BlockLayout& l) {
  std::vector<int> owner(static_cast<size_t>(l.nx) * l.ny, -1);
  for (int r = 0; r < l.ranks(); ++r) {
    const NodeRect o = l.owned(r), h = l.local(r);
    ASSERT_GE(o.nx, 1);
    ASSERT_GE(o.ny, 1);
    for (int j = o.j0; j < o.j0 + o.ny; ++j)
      for (int i = o.i0; i < o.i0 + o.nx; ++i) {
        int& w = owner[static_cast<size_t>(global_index(i, j, l.nx))];
        EXPECT_EQ(w, -1) << "node (" << i << ", " << j << ") owned twice";
        w = r;
      }
    const int bx = l.block_x(r), by = l.block_y(r);
    EXPECT_EQ(o.i0 - h.i0, bx > 0 ? kHaloWidth : 0);
    EXPECT_EQ(h.i0 + h.nx - (o.i0 + o.nx), bx < l.px - 1 ? kHaloWidth : 0);
    EXPECT_EQ(o.j0 - h.j0, by > 0 ? kHaloWidth : 0);
    EXPECT_EQ(h.j0 + h.ny - (o.j0 + o.ny), by < l.py - 1 ? kHaloWidth : 0);
    EXPECT_GE(h.i0, 0);
    EXPECT_GE(h.j0, 0);
    EXPECT_LE(h.i0 + h.nx, l.nx);
    EXPECT_LE(h.j0 + h.ny, l.ny);
  }
  for (int w : owner) EXPECT_GE(w, 0);
}
}  // namespace

TEST(Decomposition, EveryNodeOwnedOnce) {
  for (int nx : {1, 7, 30, 101})
    for (int ny : {1, 2, 9, 64})
      for (int ranks : {1, 2, 3, 4, 6}) {
        BlockLayout l;
        try {
          l = choose_layout(nx, ny, ranks, "g");
        } catch (const Error&) {
          continue;  // too small to split (checked below)
        }
        SCOPED_TRACE(l.text() + " on " + std::to_string(nx) + " x " + std::to_string(ny));
        EXPECT_EQ(l.ranks(), ranks);
        expect_partition(l);
      }
}

TEST(Decomposition, ChoosesShortBoundaries) {
  EXPECT_EQ(choose_layout(1000, 10, 4, "g").text(), "4x1");   // wide grid: cut across x
  EXPECT_EQ(choose_layout(10, 1000, 4, "g").text(), "1x4");
  EXPECT_EQ(choose_layout(100, 100, 4, "g").text(), "2x2");
  EXPECT_EQ(choose_layout(500, 1, 3, "g").text(), "3x1");     // 1-D grids split along their line
  EXPECT_EQ(choose_layout(1, 500, 3, "g").text(), "1x3");
  EXPECT_EQ(choose_layout(357, 568, 1, "g").text(), "1x1");
}

TEST(Decomposition, Errors) {
  EXPECT_THROW(parse_layout("2x2", 100, 100, 3, "g"), Error);  // PX * PY != ranks
  EXPECT_THROW(parse_layout("2by2", 100, 100, 4, "g"), Error);
  EXPECT_THROW(parse_layout("2x2x", 100, 100, 4, "g"), Error);
  EXPECT_THROW(parse_layout("4x1", 11, 100, 4, "g"), Error);    // blocks of 2 columns < halo 3
  EXPECT_NO_THROW(parse_layout("4x1", 12, 100, 4, "g"));       // blocks of exactly 3
  EXPECT_THROW(parse_layout("1x2", 100, 1, 2, "g"), Error);     // a 1-D row cannot split along y
  EXPECT_THROW(choose_layout(5, 5, 4, "g"), Error);
  try {
    parse_layout("2x2", 100, 100, 3, "ok30");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("3 ranks"), std::string::npos) << e.what();
  }
}

TEST(Decomposition, SweptLinesAndEdges) {
  // 10 x 8 grid, 2 x 2 blocks: columns 0..4 | 5..9, rows 0..3 | 4..7.
  BlockLayout l = parse_layout("2x2", 10, 8, 4, "g");
  const SweepBlock b0 = sweep_block(l, 0), b3 = sweep_block(l, 3);
  // Block 0: local = columns 0..7, rows 0..6; swept rows 1..3, columns 1..4 (the owned part of 1..ny-2, 1..nx-2).
  EXPECT_EQ(b0.first_row, 1);
  EXPECT_EQ(b0.last_row, 3);
  EXPECT_EQ(b0.first_column, 1);
  EXPECT_EQ(b0.last_column, 4);
  EXPECT_TRUE(b0.edge[SweepBlock::west] && b0.edge[SweepBlock::south]);
  EXPECT_FALSE(b0.edge[SweepBlock::east] || b0.edge[SweepBlock::north]);
  // Block 3: local = columns 2..9, rows 1..7 (halo 3); owned rows 4..7 of which 4..6 swept -> local 3..5.
  EXPECT_EQ(l.local(3).i0, 2);
  EXPECT_EQ(l.local(3).j0, 1);
  EXPECT_EQ(b3.first_row, 3);
  EXPECT_EQ(b3.last_row, 5);
  EXPECT_EQ(b3.first_column, 3);
  EXPECT_EQ(b3.last_column, 6);
  EXPECT_TRUE(b3.edge[SweepBlock::east] && b3.edge[SweepBlock::north]);
  EXPECT_TRUE(b3.xrun && b3.yrun);
  // A 1-D row: the x-sweep sweeps row 0, no y-sweep.
  const SweepBlock r = sweep_block(parse_layout("3x1", 30, 1, 3, "g"), 1);
  EXPECT_EQ(r.first_row, 0);
  EXPECT_EQ(r.last_row, 0);
  EXPECT_FALSE(r.yrun);
  EXPECT_FALSE(r.edge[SweepBlock::west] || r.edge[SweepBlock::east]);
}

TEST(Decomposition, SixtyFourBitIndicesOnFiftyThousandSquared) {
  const int n = 50000;
  const BlockLayout l = choose_layout(n, n, 64, "big");
  EXPECT_EQ(l.text(), "8x8");
  GlobalIndex owned = 0;
  for (int r = 0; r < l.ranks(); ++r) {
    const NodeRect o = l.owned(r);
    owned += static_cast<GlobalIndex>(o.nx) * o.ny;
  }
  EXPECT_EQ(owned, GlobalIndex{2500000000});  // > 2^31
  // The last node's index, and the first node of the last rank's block, past 2^31 and exact.
  EXPECT_EQ(global_index(n - 1, n - 1, n), GlobalIndex{2499999999});
  const NodeRect last = l.owned(63);
  EXPECT_EQ(last.i0, 43750);
  EXPECT_EQ(last.j0, 43750);
  EXPECT_EQ(global_index(last.i0, last.j0, n), GlobalIndex{43750} * 50000 + 43750);
  EXPECT_GT(global_index(last.i0, last.j0, n), GlobalIndex{1} << 31);
  // NodeRect::size of a whole-grid rectangle does not wrap.
  EXPECT_EQ((NodeRect{0, 0, n, n}.size()), size_t{2500000000});
}
