// Block parity: a grid split into blocks (MPI domain decomposition, issue 12) gives, on every backend, the same
// bits on every block's own nodes as the whole grid. In process, without MPI: each sweep, every block is given
// the whole grid's pre-sweep state on its rectangle (its own nodes plus the halo, write_rect), the blocks' line
// flags are combined over each line (logical OR), every block sweeps its lines, and its own nodes are compared
// bit for bit with the whole grid after the same sweep (read_rect, memcmp). Taking the pre-sweep state from the
// reference every sweep tests the backend's side of the contract exactly (backends/backend.hpp SweepBlock);
// the host's halo exchange is the MPI code's to test.
//
// The reference is the openmp backend on the whole grid. Every other backend's blocks, and blocks run pass by
// pass (an observer or a timer set), are also compared with plain openmp blocks on every local node, halo
// included (what the owned nodes cannot show: an edge pass run at a block's inner end, or a halo line swept,
// changes only halo nodes). A planted bug (a halo of 2, the line flags not
// combined, the edge pass never run) must make the checker fail: the test runs it with each and expects a
// mismatch, so it shows that it can see one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "backends/backend.hpp"
#include "support/parity_cases.hpp"

using scarp::Backend;
using scarp::Direction;
using scarp::Grid;
using scarp::NodeRect;
using scarp::State;
using scarp::SweepBlock;
using scarp::SweepGeometry;

namespace {

constexpr int kHalo = 3;  // docs/scheme.md §14: a node's result reads pre-sweep values up to 3 nodes away

// A layout of PX x PY blocks: block (p, q) owns columns xcuts[p] .. xcuts[p+1]-1 and rows ycuts[q] .. ycuts[q+1]-1.
struct Layout {
  std::vector<int> xcuts, ycuts;  // from 0 to nx (ny), increasing
  std::string name() const {
    return std::to_string(xcuts.size() - 1) + "x" + std::to_string(ycuts.size() - 1);
  }
};

// A test case: a grid, its start, boundary forcing on all four sides and the layouts to split it into.
struct Case {
  std::string name;
  Grid grid;
  SweepGeometry geo;  // the whole grid's (make_geometry)
  State start;
  std::vector<double> west, east, south, north;  // SweepForcing arrays (3 per line); empty: still water
  std::vector<Layout> layouts;
  int warmup = 0;  // steps the reference runs alone first (the wave then reaches the shore)
  int steps = 0;   // steps in lock step
};

// What the checker may get wrong on purpose (the planted bugs) and how the block backends run.
struct CheckOptions {
  int halo = kHalo;
  bool combine_flags = true;  // false: every block sweeps by its own line flags
  bool edges = true;          // false: the edge pass never runs (no block side is the grid's edge)
  enum Instrument { none, observer, timer } instrument = none;  // the blocks' pass-by-pass paths
  int steps = -1;             // lock-step steps (-1: the case's)
};

// One block of a layout: its own nodes and its local grid (own nodes plus the halo), in the whole grid's indices.
struct Block {
  int oi0, oi1, oj0, oj1;  // own nodes: columns oi0 .. oi1-1, rows oj0 .. oj1-1
  NodeRect local;          // the local grid: own nodes grown by the halo on the sides that have a neighbour
  NodeRect own_local;      // the own nodes in the local grid's indices
  std::unique_ptr<Backend> backend, twin;  // twin: a plain openmp block (null where backend is one)
};

std::string rect_text(const NodeRect& r) {
  return "columns " + std::to_string(r.i0) + ".." + std::to_string(r.i0 + r.nx - 1) + ", rows " +
         std::to_string(r.j0) + ".." + std::to_string(r.j0 + r.ny - 1);
}

// The rectangle r of the state's cel, xvel, yvel, packed as Backend::read_rect packs it.
std::vector<double> pack(const State& s, int nx, const NodeRect& r) {
  std::vector<double> out(3 * r.size());
  const std::vector<double>* arrays[3] = {&s.cel, &s.xvel, &s.yvel};
  for (int a = 0; a < 3; ++a)
    for (int j = 0; j < r.ny; ++j)
      for (int i = 0; i < r.nx; ++i)
        out[(static_cast<size_t>(a) * r.ny + j) * r.nx + i] = (*arrays[a])[static_cast<size_t>(r.j0 + j) * nx + r.i0 + i];
  return out;
}

// Index of the first value whose bits differ, or -1.
long first_difference(const std::vector<double>& a, const std::vector<double>& b) {
  for (size_t k = 0; k < a.size(); ++k)
    if (std::memcmp(&a[k], &b[k], sizeof(double)) != 0) return static_cast<long>(k);
  return -1;
}

// "cel at (i, j)" for packed index k of rectangle r (whole-grid indices when r is in them).
std::string packed_node(const NodeRect& r, long k) {
  const char* names[3] = {"cel", "xvel", "yvel"};
  const long n = static_cast<long>(r.size());
  const long node = k % n;
  return std::string(names[k / n]) + " at (" + std::to_string(r.i0 + node % r.nx) + ", " +
         std::to_string(r.j0 + node / r.nx) + ")";
}

// The geometry of block b of the whole grid `whole`: local metric arrays, and as a SweepBlock the whole grid's
// swept lines among the block's own, in local indices, and which of its sides are the grid's edges.
SweepGeometry block_geometry(const SweepGeometry& whole, const Block& b, bool edges) {
  SweepGeometry g = whole.scalars();
  const NodeRect& L = b.local;
  g.nx = L.nx;
  g.ny = L.ny;
  if (whole.nx > 2)
    for (int j = 0; j < L.ny; ++j)
      for (int i = 0; i < L.nx - 1; ++i)
        g.s1.push_back(whole.s1[static_cast<size_t>(L.j0 + j) * (whole.nx - 1) + L.i0 + i]);
  if (whole.ny > 2) {
    for (int j = 0; j < L.ny - 1; ++j) g.s2.push_back(whole.s2[static_cast<size_t>(L.j0 + j)]);
    for (int j = 0; j < L.ny; ++j) g.zeta.push_back(whole.zeta[static_cast<size_t>(L.j0 + j)]);
  }
  SweepBlock s;
  s.xrun = whole.xrun();
  s.yrun = whole.yrun();
  // The whole grid's lines lo..hi that the block owns, in local indices (own0..own1-1 owned, origin: local start).
  auto own_lines = [](int lo, int hi, int own0, int own1, int origin, int& first, int& last) {
    first = std::max(lo, own0) - origin;
    last = std::min(hi, own1 - 1) - origin;
    if (last < first) first = 0, last = -1;
  };
  own_lines(whole.first_row(), whole.last_row(), b.oj0, b.oj1, L.j0, s.first_row, s.last_row);
  own_lines(whole.first_column(), whole.last_column(), b.oi0, b.oi1, L.i0, s.first_column, s.last_column);
  s.edge[SweepBlock::west] = edges && b.oi0 == 0;
  s.edge[SweepBlock::east] = edges && b.oi1 == whole.nx;
  s.edge[SweepBlock::south] = edges && b.oj0 == 0;
  s.edge[SweepBlock::north] = edges && b.oj1 == whole.ny;
  g.block = s;
  return g;
}

// The state of rectangle r of the whole grid's state (dep, cel, xvel, yvel; zero running maxima).
State local_state(const State& s, int nx, const NodeRect& r) {
  State out;
  out.resize(r.size());
  for (int j = 0; j < r.ny; ++j)
    for (int i = 0; i < r.nx; ++i) {
      const size_t k = static_cast<size_t>(j) * r.nx + i, w = static_cast<size_t>(r.j0 + j) * nx + r.i0 + i;
      out.dep[k] = s.dep[w];
      out.cel[k] = s.cel[w];
      out.xvel[k] = s.xvel[w];
      out.yvel[k] = s.yvel[w];
    }
  return out;
}

// A pass observer that counts the passes it is shown (the blocks' pass-by-pass path).
struct PassCounter : scarp::PassObserver {
  int passes = 0;
  void pass(Direction, const char*, const scarp::PassFields&) override { ++passes; }
};

// The blocks of a layout on `backend`, each built once with the start state's dep uploaded.
class BlockedGrid {
 public:
  BlockedGrid(const Case& c, const Layout& layout, const std::string& backend, const CheckOptions& opt)
      : c_(c), layout_(layout) {
    const int nx = c.grid.nx, ny = c.grid.ny;
    for (size_t q = 0; q + 1 < layout.ycuts.size(); ++q)
      for (size_t p = 0; p + 1 < layout.xcuts.size(); ++p) {
        Block b;
        b.oi0 = layout.xcuts[p], b.oi1 = layout.xcuts[p + 1], b.oj0 = layout.ycuts[q], b.oj1 = layout.ycuts[q + 1];
        const int i0 = std::max(0, b.oi0 - opt.halo), i1 = std::min(nx, b.oi1 + opt.halo);
        const int j0 = std::max(0, b.oj0 - opt.halo), j1 = std::min(ny, b.oj1 + opt.halo);
        b.local = {i0, j0, i1 - i0, j1 - j0};
        b.own_local = {b.oi0 - i0, b.oj0 - j0, b.oi1 - b.oi0, b.oj1 - b.oj0};
        const SweepGeometry g = block_geometry(c.geo, b, opt.edges);
        b.backend = scarp::make_backend(backend, g);
        // The twin: plain openmp, beside another backend or an instrumented one (its pass-by-pass path).
        if (backend != "openmp" || opt.instrument != CheckOptions::none) b.twin = scarp::make_backend("openmp", g);
        for (Backend* be : {b.backend.get(), b.twin.get()})
          if (be) be->upload(local_state(c.start, nx, b.local));
        if (opt.instrument == CheckOptions::observer) b.backend->set_pass_observer(&counter_);
        if (opt.instrument == CheckOptions::timer) b.backend->set_pass_timer(&times_);
        blocks_.push_back(std::move(b));
      }
  }

  // One sweep of every block from the whole grid's pre-sweep state `pre`; "" if every block's own nodes then
  // equal `post` (the whole grid after the sweep) and every block equals its openmp twin, else the first
  // difference.
  std::string sweep(Direction dir, const State& pre, const State& post, const CheckOptions& opt) {
    const bool along_x = dir == Direction::x;
    const int nx = c_.grid.nx, lines = along_x ? c_.grid.ny : c_.grid.nx;
    std::vector<unsigned char> combined(static_cast<size_t>(lines), 0);
    std::vector<std::vector<unsigned char>> own(blocks_.size());
    for (size_t b = 0; b < blocks_.size(); ++b) {
      Block& B = blocks_[b];
      const std::vector<double> values = pack(pre, nx, B.local);
      for (Backend* be : {B.backend.get(), B.twin.get()})
        if (be) be->write_rect({0, 0, B.local.nx, B.local.ny}, values.data());
      B.backend->line_flags(dir, own[b]);
      // The flags by the whole grid's line index: OR over the blocks that share the line.
      const int origin = along_x ? B.local.j0 : B.local.i0;
      for (size_t l = 0; l < own[b].size(); ++l) combined[origin + l] |= own[b][l];
    }
    for (size_t b = 0; b < blocks_.size(); ++b) {
      Block& B = blocks_[b];
      const int origin = along_x ? B.local.j0 : B.local.i0;
      const unsigned char* flags = opt.combine_flags ? combined.data() + origin : own[b].data();
      // The forcing of the block's lines: the whole grid's arrays from its first line on.
      const std::vector<double>& low = along_x ? c_.west : c_.south;
      const std::vector<double>& high = along_x ? c_.east : c_.north;
      scarp::SweepForcing f;
      if (!low.empty()) f = {low.data() + 3 * origin, high.data() + 3 * origin};
      for (Backend* be : {B.backend.get(), B.twin.get()})
        if (be) be->sweep(dir, f, flags);
      const std::string where = "layout " + layout_.name() + ", block of " +
                                rect_text({B.oi0, B.oj0, B.oi1 - B.oi0, B.oj1 - B.oj0}) + ", " +
                                (along_x ? "x" : "y") + "-sweep: ";
      std::vector<double> got(3 * B.own_local.size());
      B.backend->read_rect(B.own_local, got.data());
      const NodeRect own_global = {B.oi0, B.oj0, B.own_local.nx, B.own_local.ny};
      const std::vector<double> want = pack(post, nx, own_global);
      const long k = first_difference(got, want);
      if (k >= 0)
        return where + packed_node(own_global, k) + " is " + std::to_string(got[k]) + ", the whole grid's " +
               std::to_string(want[k]);
      if (B.twin) {
        const NodeRect all = {0, 0, B.local.nx, B.local.ny};
        std::vector<double> mine(3 * all.size()), twin(3 * all.size());
        B.backend->read_rect(all, mine.data());
        B.twin->read_rect(all, twin.data());
        const long t = first_difference(mine, twin);
        if (t >= 0) return where + "local " + packed_node(all, t) + " differs from the openmp block's";
      }
    }
    return "";
  }

  int observed_passes() const { return counter_.passes; }
  double timed_seconds() const {
    double s = 0;
    for (double v : times_.seconds) s += v;
    return s;
  }

 private:
  const Case& c_;
  Layout layout_;
  std::vector<Block> blocks_;
  PassCounter counter_;
  scarp::PassTimes times_;
};

struct Outcome {
  std::string mismatch;      // the first difference ("": none)
  int steps_done = 0;        // lock-step steps completed without a difference
  int wet_dry_changes = 0;   // node wet/dry changes of the whole grid over the lock-step steps
  int observed_passes = 0;   // passes the blocks' observers saw (instrument = observer)
  double timed_seconds = 0;  // seconds the blocks' pass timers took (instrument = timer)
};

// The whole grid on the openmp backend against its blocks on `backend` for every layout of the case, in lock
// step; stops at the first difference.
Outcome run_lock_step(const Case& c, const std::string& backend, const CheckOptions& opt) {
  Outcome out;
  auto ref = scarp::make_backend("openmp", c.geo);
  ref->upload(c.start);
  scarp::SweepForcing fx, fy;
  if (!c.west.empty()) fx = {c.west.data(), c.east.data()};
  if (!c.south.empty()) fy = {c.south.data(), c.north.data()};
  auto step = [&](Backend& b) {
    b.sweep(Direction::x, fx);
    b.sweep(Direction::y, fy);
    b.update_max();
  };
  for (int s = 0; s < c.warmup; ++s) step(*ref);
  std::vector<std::unique_ptr<BlockedGrid>> grids;
  for (const Layout& l : c.layouts) grids.push_back(std::make_unique<BlockedGrid>(c, l, backend, opt));
  State pre = c.start, post = c.start;
  ref->download(pre);
  const double celmin = c.geo.celmin();
  std::vector<bool> wet(c.grid.size());
  for (size_t k = 0; k < wet.size(); ++k) wet[k] = pre.cel[k] > celmin;
  const int steps = opt.steps >= 0 ? opt.steps : c.steps;
  for (int s = 1; s <= steps; ++s) {
    for (Direction dir : {Direction::x, Direction::y}) {
      ref->download(pre);
      ref->sweep(dir, dir == Direction::x ? fx : fy);
      ref->download(post);
      for (auto& g : grids) {
        out.mismatch = g->sweep(dir, pre, post, opt);
        if (!out.mismatch.empty()) {
          out.mismatch = "step " + std::to_string(s) + ", " + out.mismatch;
          return out;
        }
      }
    }
    ref->update_max();
    for (size_t k = 0; k < wet.size(); ++k)
      if ((post.cel[k] > celmin) != wet[k]) wet[k] = !wet[k], ++out.wet_dry_changes;
    out.steps_done = s;
  }
  for (auto& g : grids) {
    out.observed_passes += g->observed_passes();
    out.timed_seconds += g->timed_seconds();
  }
  return out;
}

// A 2-D basin (sloping beach to the west, a conical island, variable spacing) with friction, a hump running
// west onto the beach and the island, and open-boundary forcing on all four sides (different on every line).
Case basin_case() {
  Case c;
  c.name = "2-D basin";
  c.grid = scarp_test::island_basin(41, 31);
  const int nx = c.grid.nx, ny = c.grid.ny;
  c.geo = scarp::make_geometry(c.grid, 0.25, 0.005, 0.0004);
  c.start = scarp_test::hump_state(c.grid, 0.005, 1.5);
  c.west.assign(3 * ny, 0.0), c.east.assign(3 * ny, 0.0), c.south.assign(3 * nx, 0.0), c.north.assign(3 * nx, 0.0);
  for (int j = 0; j < ny; ++j) {
    c.west[3 * j + 2] = 0.05 + 0.002 * j;  // eta, m (the west end is land: its edge test fails)
    c.east[3 * j] = -0.3 + 0.004 * j, c.east[3 * j + 1] = 0.02 * std::sin(0.5 * j), c.east[3 * j + 2] = 0.2 + 0.003 * j;
  }
  for (int i = 0; i < nx; ++i) {
    c.south[3 * i + 1] = 0.05 * std::cos(0.4 * i), c.south[3 * i + 2] = 0.08 + 0.002 * i;
    c.north[3 * i] = 0.03, c.north[3 * i + 2] = 0.1 - 0.001 * i;
  }
  // Uneven blocks; blocks exactly kHalo wide at the west, east, south and north edges.
  c.layouts = {
      {{0, nx}, {0, 13, ny}},                     // 1x2
      {{0, kHalo, nx}, {0, ny}},                  // 2x1, west block kHalo wide
      {{0, 17, nx}, {0, ny - kHalo, ny}},         // 2x2, north blocks kHalo wide
      {{0, 9, 25, nx}, {0, ny}},                  // 3x1
      {{0, nx}, {0, kHalo, 20, ny}},              // 1x3, south block kHalo wide
      {{0, 12, nx - kHalo, nx}, {0, 16, ny}},     // 3x2, east blocks kHalo wide
  };
  c.warmup = 8;  // the wave then floods and dries the island and the beach through the lock-step steps
  c.steps = 30;
  return c;
}

// A 1-D line (ny = 1) with a beach: a hump running east up the slope, forcing at both ends.
Case line_case() {
  Case c;
  c.name = "1-D beach";
  Grid& g = c.grid;
  g.nx = 150;
  g.ny = 1;
  for (int i = 0; i < g.nx; ++i) g.x.push_back(2.0 * i);
  g.y = {0.0};
  g.dep.resize(g.size());
  for (int i = 0; i < g.nx; ++i) g.dep[static_cast<size_t>(i)] = 4.0 - 8.0 * i / (g.nx - 1.0);  // land from i = 75
  const double hmin = 0.002;
  c.geo = scarp::make_geometry(g, 0.1, hmin, 0.0001);
  std::vector<double> eta(g.size(), 0.0), u(g.size(), 0.0), v(g.size(), 0.0);
  for (int i = 0; i < g.nx; ++i) {
    const double e = 0.6 * std::exp(-std::pow((i - 45.0) / 6.0, 2));
    eta[static_cast<size_t>(i)] = e;
    u[static_cast<size_t>(i)] = g.dep[static_cast<size_t>(i)] > 0 ? e * std::sqrt(9.8 / g.dep[static_cast<size_t>(i)]) : 0;
  }
  c.start = scarp::make_state(g, eta, u, v, hmin);
  c.west = {0.1, 0.0, 0.05};
  c.east = {0.0, 0.0, 0.0};
  c.layouts = {
      {{0, kHalo, g.nx}, {0, 1}},          // 2x1, west block kHalo wide
      {{0, 70, 78, g.nx}, {0, 1}},         // 3x1, the middle block on the shore
      {{0, 50, 100, g.nx - kHalo, g.nx}, {0, 1}},  // 4x1, east block kHalo wide
  };
  c.warmup = 110;  // the shoreline then runs up and down the beach through the lock-step steps
  c.steps = 200;
  return c;
}

// Random but physical states on the basin (scarp_test::random_state: flow depths around h_min near the shore,
// random velocities on dry nodes too), swept a few steps: wet/dry patterns that a sweep from a smooth state rarely
// gives, where a halo of 2 or uncombined line flags show.
Case random_case(unsigned seed) {
  Case c = basin_case();
  c.name = "random state " + std::to_string(seed);
  c.start = scarp_test::random_state(c.grid, 0.005, seed);
  c.warmup = 0;
  c.steps = 3;
  return c;
}

// A 1-D line along x (along_x) or along y on a flat bottom, with the one wet/dry pattern where a halo of 2 is
// not enough (docs/scheme.md §14): a node 3 before the cut floods the dry node 2 before it; in the block after
// the cut that node is the line's end (an end node floods from no neighbour), which changes the update of the
// node 1 before the cut (its neighbour's flag), which the shore limiter of the first node after the cut reads
// (flooded from that node; dry after it). Pre-sweep, from the cut at node kCut: W W .. W D W D D .. D.
constexpr int kCut = 20;
Case shore_pattern_case(bool along_x) {
  Case c;
  c.name = along_x ? "shore pattern along x" : "shore pattern along y";
  Grid& g = c.grid;
  const int n = 40;
  g.nx = along_x ? n : 1;
  g.ny = along_x ? 1 : n;
  for (int i = 0; i < g.nx; ++i) g.x.push_back(2.0 * i);
  for (int j = 0; j < g.ny; ++j) g.y.push_back(2.0 * j);
  g.dep.assign(g.size(), 0.0);
  const double hmin = 0.005;
  c.geo = scarp::make_geometry(g, 0.1, hmin, 0.0);
  std::vector<double> eta(g.size(), 0.0), u(g.size(), 0.0), zero(g.size(), 0.0);
  for (int k = 0; k < n; ++k) {
    const size_t at = static_cast<size_t>(k);
    if (k <= kCut - 3) eta[at] = 0.1, u[at] = 0.3;   // wet, flowing towards the cut
    if (k == kCut - 1) eta[at] = 0.006, u[at] = 0.3;  // barely wet: the limiter binds on the node after it
  }
  c.start = along_x ? scarp::make_state(g, eta, u, zero, hmin) : scarp::make_state(g, eta, zero, u, hmin);
  c.layouts = {along_x ? Layout{{0, kCut, n}, {0, 1}} : Layout{{0, 1}, {0, kCut, n}}};
  c.warmup = 0;
  c.steps = 1;
  return c;
}

// The case with only some of its layouts (by index): each block is a backend to build (an OpenCL program each).
Case with_layouts(Case c, std::vector<int> keep) {
  std::vector<Layout> kept;
  for (int k : keep) kept.push_back(c.layouts[static_cast<size_t>(k)]);
  c.layouts = kept;
  return c;
}

class BlockParity : public ::testing::TestWithParam<std::string> {
 protected:
  // The checker on the case with the given options; a backend that cannot run here fails the test.
  bool run(const Case& c, const CheckOptions& opt, Outcome& out) {
    try {
      out = run_lock_step(c, GetParam(), opt);
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.name << ": backend '" << GetParam() << "' cannot run blocks here: " << e.what();
      return false;
    }
    return true;
  }
  void expect_same_bits(const Case& c) {
    Outcome out;
    if (!run(c, {}, out)) return;
    EXPECT_EQ(out.mismatch, "") << c.name;
    if (out.mismatch.empty()) {
      EXPECT_GT(out.wet_dry_changes, 5) << c.name << ": the lock-step steps should flood and dry nodes";
    }
    RecordProperty(c.name == "1-D beach" ? "line_wet_dry_changes" : "basin_wet_dry_changes", out.wet_dry_changes);
  }
  // The checker with a planted bug must find a difference.
  void expect_sees(const Case& c, const CheckOptions& bug, const char* what) {
    Outcome out;
    if (!run(c, bug, out)) return;
    EXPECT_NE(out.mismatch, "") << c.name << ": the checker did not see the planted bug (" << what << ")";
    if (getenv("SCARP_TEST_VERBOSE")) std::printf("%s, %s: %s\n", c.name.c_str(), what, out.mismatch.c_str());
  }
};

TEST_P(BlockParity, BasinBlocksEqualTheWholeGrid) { expect_same_bits(basin_case()); }

TEST_P(BlockParity, LineBlocksEqualTheWholeLine) { expect_same_bits(line_case()); }

TEST_P(BlockParity, RandomStateBlocksEqualTheWholeGrid) {
  for (unsigned seed = 1; seed <= 2; ++seed) {
    Outcome out;
    if (!run(seed == 1 ? random_case(seed) : with_layouts(random_case(seed), {2, 5}), {}, out)) return;
    EXPECT_EQ(out.mismatch, "") << "seed " << seed;
  }
}

TEST_P(BlockParity, ShorePatternAtACutEqualsTheWholeLine) {
  for (bool along_x : {true, false}) {
    Outcome out;
    if (!run(shore_pattern_case(along_x), {}, out)) return;
    EXPECT_EQ(out.mismatch, "") << shore_pattern_case(along_x).name;
  }
}

// The pass-by-pass paths (--dump-dir's observer, --profile's timer) follow the block's rules too.
TEST_P(BlockParity, PassByPassPathsEqualTheWholeGrid) {
  const Case c = with_layouts(basin_case(), {2});  // 2x2: every block has two inner sides
  for (auto instrument : {CheckOptions::observer, CheckOptions::timer}) {
    CheckOptions opt;
    opt.instrument = instrument;
    opt.steps = 3;
    Outcome out;
    if (!run(c, opt, out)) return;
    const char* what = instrument == CheckOptions::observer ? "observer" : "timer";
    EXPECT_EQ(out.mismatch, "") << "with a pass " << what;
    if (!out.mismatch.empty()) continue;
    if (instrument == CheckOptions::observer) {
      EXPECT_GT(out.observed_passes, 0) << "the observer saw no pass";
    } else {
      EXPECT_GT(out.timed_seconds, 0.0) << "the timer timed no pass";
    }
  }
}

TEST_P(BlockParity, CheckerSeesPlantedBugs) {
  // The layouts where each bug shows first (fewer blocks to build).
  const Case basin = with_layouts(basin_case(), {0}), line = with_layouts(line_case(), {0}),
             random = with_layouts(random_case(1), {1});
  CheckOptions halo2;
  halo2.halo = kHalo - 1;
  expect_sees(shore_pattern_case(true), halo2, "halo 2");
  expect_sees(shore_pattern_case(false), halo2, "halo 2");
  CheckOptions own_flags;
  own_flags.combine_flags = false;
  expect_sees(random, own_flags, "line flags not combined");
  CheckOptions no_edges;
  no_edges.edges = false;
  expect_sees(basin, no_edges, "no edge pass");
  expect_sees(line, no_edges, "no edge pass");
}

// A rectangle outside the grid is refused with a message naming it.
TEST_P(BlockParity, RectangleOutsideTheGridIsRefused) {
  const Case c = basin_case();
  std::unique_ptr<Backend> b;
  try {
    b = scarp::make_backend(GetParam(), c.geo);
  } catch (const std::exception& e) {
    FAIL() << "backend '" << GetParam() << "' cannot run here: " << e.what();
  }
  b->upload(c.start);
  std::vector<double> values(3 * 4 * 4);
  try {
    b->read_rect({c.grid.nx - 2, 0, 4, 4}, values.data());
    ADD_FAILURE() << "read_rect past the east side was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("not inside the 41 x 31 grid"), std::string::npos) << e.what();
  }
  EXPECT_ANY_THROW(b->write_rect({0, -1, 2, 2}, values.data()));
  // A rectangle written and read back comes back as written, and no node outside it changes.
  std::vector<double> in(3 * 5 * 2), out(in.size()), before(3 * c.grid.size()), after(before.size());
  for (size_t k = 0; k < in.size(); ++k) in[k] = 0.25 * static_cast<double>(k) + 1.0;
  const NodeRect whole = {0, 0, c.grid.nx, c.grid.ny}, r = {7, 3, 5, 2};
  b->read_rect(whole, before.data());
  b->write_rect(r, in.data());
  b->read_rect(r, out.data());
  EXPECT_EQ(first_difference(in, out), -1);
  b->read_rect(whole, after.data());
  for (int a = 0; a < 3; ++a)
    for (int j = 0; j < c.grid.ny; ++j)
      for (int i = 0; i < c.grid.nx; ++i) {
        const size_t k = (static_cast<size_t>(a) * c.grid.ny + j) * c.grid.nx + i;
        const bool inside = i >= r.i0 && i < r.i0 + r.nx && j >= r.j0 && j < r.j0 + r.ny;
        if (inside) continue;
        ASSERT_EQ(std::memcmp(&before[k], &after[k], sizeof(double)), 0) << packed_node(whole, static_cast<long>(k));
      }
}

INSTANTIATE_TEST_SUITE_P(Backends, BlockParity, ::testing::ValuesIn(scarp::available_backends()),
                         [](const auto& info) { return info.param; });

}  // namespace
