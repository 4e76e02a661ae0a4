// test_scan_equivalence.cpp — the per-node (data-parallel) kernels of scarp give BITWISE the same results as the
// sequential Cliffs scan of docs/scheme.md §7 (tests/reference/cliffs_scan.hpp), docs/scheme.md §14.
//
// Coverage (§14: misreadings are only caught by fuzzed and exhaustive lines):
//   * exhaustive short lines: every pattern of a 10-type node palette (make_palette) for n = 3..6, x- and y-sweeps,
//     with and without forcing, and every pattern of an 8-type sub-palette for n = 7 (x-sweeps with forcing); the
//     lines are batched as the rows / columns of one grid and swept once through the backend (lines of a sweep are
//     independent, §6.2). Every pattern for n = 3..5 (x) and 3..4 (y) also as 1-row / 1-column grids through
//     scarp::Solver, one step each, with and without forcing. Flood-depth and edge-depth tests land exactly on
//     `min_flow_depth_m` (a dyadic min_flow_depth_m makes that reachable) and on the next double above it;
//   * random lines (seeded mt19937_64), n = 3..40, as 1-row (x-sweep) and 1-column (y-sweep, curvature) grids,
//     including exactly critical flow (u = +-c) and exact flood/edge depth tests; long alternating lines with up
//     to 201 segments (the original's tables stop at 99, §12.18);
//   * multi-step 1-D and 2-D simulations (beaches, a channel along y, bars, islands, a spherical grid, random
//     grids down to 1xN, 2xN and 3x3), reference step vs Solver step, bitwise after every step; also through the
//     OpenMP backend's pass-by-pass path (pass observer) and through every other compiled backend.
// The reference counts the branches of §7 it takes (ScanCounters); the tests require every branch to be hit.
// All comparisons are bitwise (uint64 images of the doubles), reporting the first differing node.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "backends/backend.hpp"
#include "host/core/grid.hpp"
#include "host/core/solver.hpp"
#include "tests/reference/cliffs_scan.hpp"
#include "support/precision.hpp"

namespace {

using scarp::Direction;
using scarp::Grid;
using scarp::Solver;
using scarp::State;
using scarp::SweepForcing;
using scarp::SweepGeometry;
namespace ref = scarp::reference;

constexpr double g = ref::kG;

uint64_t bits(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

std::string show(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g [0x%016" PRIx64 "]", x, bits(x));
  return buf;
}

// First node (lowest index over all fields) where two arrays of a field differ bitwise; SIZE_MAX if none.
size_t first_diff(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return 0;
  for (size_t k = 0; k < a.size(); ++k)
    if (bits(a[k]) != bits(b[k])) return k;
  return SIZE_MAX;
}

// Compares the fields of two states bitwise. `with_max`: also hmax and velmax. Returns "" if equal, else a report
// of the first differing node (node index k, grid position (i, j), 1-based as in docs/scheme.md), every field.
std::string compare_states(const State& want, const State& got, int nx, bool with_max = true) {
  struct F {
    const char* name;
    const std::vector<double>* w;
    const std::vector<double>* g;
  };
  std::vector<F> fields = {{"cel", &want.cel, &got.cel}, {"xvel", &want.xvel, &got.xvel},
                           {"yvel", &want.yvel, &got.yvel}};
  if (with_max) {
    fields.push_back({"hmax", &want.hmax, &got.hmax});
    fields.push_back({"velmax", &want.velmax, &got.velmax});
  }
  size_t first = SIZE_MAX;
  for (auto& f : fields) {
    if (f.w->size() != f.g->size()) return std::string("size of ") + f.name + " differs";
    first = std::min(first, first_diff(*f.w, *f.g));
  }
  if (first == SIZE_MAX) return "";
  std::ostringstream os;
  os << "first differing node k=" << first << " (i=" << first % nx + 1 << ", j=" << first / nx + 1 << ", 1-based):";
  for (auto& f : fields) {
    const double a = (*f.w)[first], b = (*f.g)[first];
    os << "\n    " << f.name << (bits(a) == bits(b) ? "  (same) " : "  DIFFER ") << "reference " << show(a)
       << "  kernel " << show(b);
  }
  return os.str();
}

// The exactly-equal construction of §14: a value x with (h + x) == target exactly, searching a few ulps around
// target - h. `above`: instead the smallest such x with (h + x) > target. *exact (if given) tells whether the
// equality could be reached (it needs target - h to be representable, e.g. a dyadic target; otherwise the result is
// the nearest value below or above).
double exact_addend(double h, double target, bool above, bool* exact = nullptr) {
  double x = target - h;
  for (int tries = 0; tries < 8 && (h + x) != target; ++tries)
    x = (h + x) < target ? std::nextafter(x, 1e300) : std::nextafter(x, -1e300);
  if (exact) *exact = (h + x) == target;
  if (above) {
    while (!((h + x) > target)) x = std::nextafter(x, 1e300);
  } else {
    while ((h + x) > target) x = std::nextafter(x, -1e300);
  }
  return x;
}

// ------------------------------------------------------------------------------------------------------------
// The node palette of the exhaustive lines.
struct NodeType {
  char name;
  double c, u, v, d;
};

// Dyadic (2^-7), so that flood-depth tests F = h + d can land on min_flow_depth_m exactly (min_flow_depth_m - h representable).
constexpr double kGround = 0.0078125;

std::vector<NodeType> make_palette(double min_flow_depth_m) {
  const double celmin = std::sqrt(g * min_flow_depth_m);
  std::vector<NodeType> p;
  // W: deep wet, still (u exactly 0: may flood both ways), surface 0.3 above datum.
  p.push_back({'W', std::sqrt(g * 2.3), 0.0, 0.05, 2.0});
  // P: wet moving +u.
  p.push_back({'P', std::sqrt(g * 1.1), 0.4, -0.1, 1.0});
  // M: wet moving -u.
  p.push_back({'M', std::sqrt(g * 0.5), -0.5, 0.2, 0.4});
  // s: shallow wet land node, c the next double above celmin, u exactly 0 (may flood both ways; its flooded
  // neighbours reach the celerity limiter of §7.7).
  p.push_back({'s', std::nextafter(celmin, 1e300), 0.0, 0.01, -0.1});
  // H: dry high land, with non-zero velocities (they must persist on a dry line, be zeroed otherwise).
  p.push_back({'H', 0.0, 0.3, -0.7, -3.0});
  // l: dry land low enough to flood from every wet type.
  p.push_back({'l', 0.0, 0.0, 0.0, -0.05});
  // b: dry node with positive still depth and a flow depth below h_min (c > 0, < celmin), moving.
  p.push_back({'b', std::sqrt(g * (0.4 * min_flow_depth_m)), -0.1, 0.03, 0.005});
  // S: deep supercritical flow to the left (u + c < 0): the two-cell branch of §7.5 (P equation with S as the
  // left neighbour; Q equation at a right shore, through the mirror ghost).
  p.push_back({'S', std::sqrt(g * 0.5), -3.0, 0.1, 0.5});
  // e: c exactly celmin (dry: c <= celmin).
  p.push_back({'e', celmin, 0.1, 0.0, -0.02});
  // x: dry land where the flood-depth test from W gives F == min_flow_depth_m EXACTLY (no flood: the test is >).
  const double hW = (p[0].c * p[0].c) / g - p[0].d;
  const double dx = exact_addend(hW, min_flow_depth_m, false);
  p.push_back({'x', 0.0, -0.2, 0.1, dx});
  return p;
}

TEST(ScanEquivalence, PaletteHasExactThresholds) {
  const auto p = make_palette(kGround);
  const double hW = (p[0].c * p[0].c) / g - p[0].d;
  ASSERT_EQ(p.size(), 10u);
  ASSERT_EQ(p[9].name, 'x');
  EXPECT_LT(p[7].u + p[7].c, 0.0);  // S is supercritical
  EXPECT_TRUE((hW + p[9].d) == kGround);
  EXPECT_TRUE((hW + std::nextafter(p[9].d, 1e300)) > kGround);
  EXPECT_EQ(p[8].name, 'e');
  EXPECT_EQ(p[8].c, std::sqrt(g * kGround));
  // the forms used by the flood-right and flood-left tests are the same value
  EXPECT_TRUE((((p[0].c * p[0].c) / g - p[0].d) + p[9].d) == kGround);
  // the edge depth tests of forcing variants 1 and 2 can land exactly on min_flow_depth_m for every palette depth
  for (const NodeType& t : p) {
    bool ok = false;
    const double e = exact_addend(t.d, kGround, false, &ok);
    EXPECT_TRUE(ok && (e + t.d) == kGround && (t.d + e) == kGround) << t.name;
    EXPECT_TRUE((exact_addend(t.d, kGround, true) + t.d) > kGround) << t.name;
  }
}

// Spacing sets of the exhaustive lines (non-uniform), indexed by line.
const double kSpacings[3][6] = {{0.8, 1.3, 0.9, 1.1, 1.2, 0.7}, {1.0, 1.0, 1.0, 1.0, 1.0, 1.0},
                                {0.5, 2.0, 0.75, 1.5, 0.6, 1.7}};
const double kCurv[7] = {0.01, -0.02, 0.005, 0.0, 0.03, -0.015, 0.008};

// Forcing of an exhaustive line: mode 0 = none (null pointers); mode 1 = a variant per line among:
//   0 wave, 1 edge depth test exactly = min_flow_depth_m (no update), 2 just above min_flow_depth_m, 3 deep negative eta (edge dry).
void line_forcing(int variant, double d1, double dn, double min_flow_depth_m, double lo[3], double hi[3]) {
  switch (variant) {
    case 0:
      lo[0] = 0.1, lo[1] = -0.05, lo[2] = 0.2;
      hi[0] = -0.08, hi[1] = 0.03, hi[2] = 0.15;
      break;
    case 1:
      lo[0] = 0.07, lo[1] = 0.02, lo[2] = exact_addend(d1, min_flow_depth_m, false);
      hi[0] = -0.03, hi[1] = -0.04, hi[2] = exact_addend(dn, min_flow_depth_m, false);
      break;
    case 2:
      lo[0] = -0.06, lo[1] = 0.01, lo[2] = exact_addend(d1, min_flow_depth_m, true);
      hi[0] = 0.05, hi[1] = 0.09, hi[2] = exact_addend(dn, min_flow_depth_m, true);
      break;
    default:
      lo[0] = 0.2, lo[1] = 0.2, lo[2] = -2.5;
      hi[0] = -0.2, hi[1] = -0.2, hi[2] = -2.5;
      break;
  }
}

uint64_t mix(uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdULL;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ULL;
  x ^= x >> 33;
  return x;
}

std::string pattern_name(const std::vector<NodeType>& pal, uint64_t idx, int n) {
  std::string s;
  for (int k = 0; k < n; ++k) {
    s += pal[idx % pal.size()].name;
    idx /= pal.size();
  }
  return s;
}

struct ExhaustiveStats {
  long lines = 0, dry_lines = 0, flood_right_or_left = 0;
};

// Every pattern of `pal` of length n, batched as the lines (rows 1..m for x, columns 1..m for y) of one grid,
// one backend sweep per batch, against the reference scan of each line. Returns "" or a failure report.
std::string run_exhaustive(Direction dir, int n, const std::vector<NodeType>& pal, bool forcing_on, double dt,
                           double manning_n_squared, ExhaustiveStats& stats, ref::ScanCounters* counters,
                           const std::string& backend_name = "openmp") {
  const double min_flow_depth_m = kGround;
  const double celmin = std::sqrt(g * min_flow_depth_m);
  const bool along_x = dir == Direction::x;
  uint64_t total = 1;
  for (int k = 0; k < n; ++k) total *= pal.size();
  const int m = static_cast<int>(std::min<uint64_t>(total, 8192));  // lines per batch

  SweepGeometry geo;
  geo.nx = along_x ? n : m + 2;
  geo.ny = along_x ? m + 2 : n;
  geo.dt = dt;
  geo.min_flow_depth_m = min_flow_depth_m;
  geo.manning_n_squared = manning_n_squared;
  geo.s1.assign(static_cast<size_t>(geo.nx - 1) * geo.ny, 1.0);
  if (along_x)
    for (int r = 0; r < geo.ny; ++r)
      for (int k = 0; k < n - 1; ++k) geo.s1[static_cast<size_t>(r) * (n - 1) + k] = kSpacings[r % 3][k];
  geo.s2.resize(geo.ny - 1);
  for (int k = 0; k < geo.ny - 1; ++k) geo.s2[k] = kSpacings[2][k % 6];
  geo.zeta.resize(geo.ny);
  for (int k = 0; k < geo.ny; ++k) geo.zeta[k] = kCurv[k % 7];
  auto backend = scarp::make_backend(backend_name, geo);

  const size_t N = static_cast<size_t>(geo.nx) * geo.ny;
  State st, want, got;  // reused between batches (no reallocation)
  st.resize(N);
  const int nlines = along_x ? geo.ny : geo.nx;
  std::vector<double> lo(3 * static_cast<size_t>(nlines), 0.0), hi(3 * static_cast<size_t>(nlines), 0.0);
  std::vector<int> variant(nlines, -1);
  auto node = [&](int line, int k) -> size_t {
    return along_x ? static_cast<size_t>(line) * geo.nx + k : static_cast<size_t>(k) * geo.nx + line;
  };
  const NodeType& dryH = pal[4];

  for (uint64_t base = 0; base < total; base += static_cast<uint64_t>(m)) {
    for (int line = 0; line < nlines; ++line) {
      const bool inside = line >= 1 && line <= m && base + static_cast<uint64_t>(line - 1) < total;
      uint64_t idx = inside ? base + static_cast<uint64_t>(line - 1) : 0;
      for (int k = 0; k < n; ++k) {
        const NodeType& t = inside ? pal[idx % pal.size()] : dryH;
        idx /= inside ? pal.size() : 1;
        const size_t q = node(line, k);
        st.cel[q] = t.c;
        st.dep[q] = t.d;
        (along_x ? st.xvel : st.yvel)[q] = t.u;
        (along_x ? st.yvel : st.xvel)[q] = t.v;
        st.hmax[q] = 0;
        st.velmax[q] = 0;
      }
      if (forcing_on) {
        const int var = static_cast<int>(mix(base + static_cast<uint64_t>(line) * 7919u + n) % 4);
        variant[line] = var;
        line_forcing(var, st.dep[node(line, 0)], st.dep[node(line, n - 1)], min_flow_depth_m, &lo[3 * line], &hi[3 * line]);
      }
    }
    SweepForcing f;
    if (forcing_on) f = SweepForcing{lo.data(), hi.data()};
    want = st;
    ref::reference_sweep(geo, want, dir, f, counters);
    backend->upload(st);
    backend->sweep(dir, f);
    got = st;
    backend->download(got);
    const std::string diff = compare_states(want, got, geo.nx);
    if (!diff.empty()) {
      // Identify the line.
      const size_t k = std::min(
          {first_diff(want.cel, got.cel), first_diff(want.xvel, got.xvel), first_diff(want.yvel, got.yvel)});
      const int line = along_x ? static_cast<int>(k / geo.nx) : static_cast<int>(k % geo.nx);
      const int pos = along_x ? static_cast<int>(k % geo.nx) : static_cast<int>(k / geo.nx);
      std::ostringstream os;
      os << backend_name << " backend, " << (along_x ? "x" : "y") << "-sweep, n=" << n << ", line pattern (node 1..n) '"
         << pattern_name(pal, base + static_cast<uint64_t>(line - 1), n) << "', node " << pos + 1
         << ", forcing " << (forcing_on ? "variant " + std::to_string(variant[line]) : std::string("none"))
         << ", dt=" << dt << ", manning_n_squared=" << manning_n_squared << "\n  " << diff;
      return os.str();
    }
    for (int line = 1; line <= m; ++line) {
      if (base + static_cast<uint64_t>(line - 1) >= total) break;
      ++stats.lines;
      bool wet = false, flooded = false;
      for (int k = 0; k < n; ++k) {
        const size_t q = node(line, k);
        if (st.cel[q] > celmin) wet = true;
        if (st.cel[q] <= celmin && want.cel[q] != 0.0 && want.cel[q] != st.cel[q]) flooded = true;
      }
      if (!wet) ++stats.dry_lines;
      if (flooded) ++stats.flood_right_or_left;
    }
  }
  return "";
}

// Every branch of the scan was taken at least once (the §13.2 case F list, plus the u = 0 floods, exact
// F == min_flow_depth_m tests and the right-shore velocity clamp). `except`: names allowed to be 0.
void expect_all_branches(const ref::ScanCounters& c, const char* what, const std::vector<std::string>& except = {}) {
#define SCARP_X_EXPECT(f)                                                             \
  if (std::find(except.begin(), except.end(), std::string(#f)) == except.end()) { \
    EXPECT_GT(c.f, 0) << what << ": branch " #f " never taken";                  \
  }
  SCARP_REFERENCE_SCAN_COUNTERS(SCARP_X_EXPECT)
#undef SCARP_X_EXPECT
}

TEST(ScanEquivalence, ExhaustiveShortLinesBatched) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts bitwise equality with the double-precision reference scan");
  const auto pal = make_palette(kGround);
  // n = 7 uses an 8-type sub-palette (10^7 lines per configuration would take too long): without 'b' and 'S',
  // which n <= 6 cover.
  std::vector<NodeType> pal8;
  for (const NodeType& t : pal)
    if (t.name != 'b' && t.name != 'S') pal8.push_back(t);
  ASSERT_EQ(pal8.size(), 8u);
  ASSERT_EQ(pal8[4].name, 'H');  // run_exhaustive pads with pal[4]
  ExhaustiveStats stats;
  ref::ScanCounters cnt;
  for (int n = 3; n <= 7; ++n) {
    for (Direction dir : {Direction::x, Direction::y}) {
      for (bool forcing : {false, true}) {
        if (n == 7 && (dir == Direction::y || !forcing)) continue;  // runtime: n = 7 as x-sweeps with forcing only
        const double manning_n_squared = forcing ? 0.0025 : 0.0;
        const std::string r = run_exhaustive(dir, n, n == 7 ? pal8 : pal, forcing, 0.05, manning_n_squared, stats, &cnt);
        ASSERT_TRUE(r.empty()) << r;
      }
    }
  }
  std::printf("[exhaustive batched] %ld lines (%ld entirely dry, %ld with a flooded node)\n  reference branches: %s\n",
              stats.lines, stats.dry_lines, stats.flood_right_or_left, cnt.str().c_str());
  expect_all_branches(cnt, "exhaustive batched", {"sonic_tie"});
}

// The OpenMP backend's vectorised path (front and update passes with SIMD lanes along a row in the x-sweep and
// across the adjacent columns of a block in the y-sweep; it runs where every line of a block is wet) against the
// reference scan: widths nx = 3..21 and 2085 (rows and column blocks whose interior is not a multiple of the vector
// width, a last y block narrower than the others, the wide y blocks of grids of 2048 columns and more), rows and
// columns that start at unaligned addresses (odd nx: row j starts at j*nx doubles; y lanes start at column 1 + 8b),
// rows of one spacing (spacing passed as a scalar) and of varying spacing, friction on and off (manning_n_squared = +0 and -0), dry nodes inside wet lines (mirror ghosts,
// floods, shore limiter) and supercritical flow (the two-cell branch). Every node compared bitwise.
TEST(ScanEquivalence, VectorisedPathTailsAndOffsets) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts bitwise equality with the double-precision reference scan");
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double min_flow_depth_m = kGround, celmin = std::sqrt(g * min_flow_depth_m);
  ref::ScanCounters cnt;
  long compared = 0;
  std::vector<int> widths;
  for (int nx = 3; nx <= 21; ++nx) widths.push_back(nx);
  // wide y blocks (OpenMPBackend::kWideFromColumns: 2048 columns and more sweep 64 at a time), the last one
  // narrower (2085 = 32 * 64 + 37), on two threads where the test runs with them
  widths.push_back(2085);
  for (int nx : widths) {
    for (int ny : {3, 4, 11, 12}) {
      for (int variant = 0; variant < 4; ++variant) {
        const bool uniform = variant % 2 == 0;
        const double manning_n_squared = variant == 0 ? 0.0 : variant == 1 ? 0.0025 : variant == 2 ? -0.0 : 0.0004;
        SweepGeometry geo;
        geo.nx = nx;
        geo.ny = ny;
        geo.dt = 0.02 + 0.03 * U(rng);
        geo.min_flow_depth_m = min_flow_depth_m;
        geo.manning_n_squared = manning_n_squared;
        geo.s1.resize(static_cast<size_t>(nx - 1) * ny);
        for (int j = 0; j < ny; ++j) {
          const double row = 0.8 + U(rng);
          for (int i = 0; i < nx - 1; ++i)
            geo.s1[static_cast<size_t>(j) * (nx - 1) + i] = uniform ? row : row * (0.7 + 0.6 * U(rng));
        }
        geo.s2.resize(ny - 1);
        for (auto& x : geo.s2) x = 0.8 + 0.5 * U(rng);
        geo.zeta.resize(ny);
        for (auto& x : geo.zeta) x = 1e-3 * (U(rng) - 0.5);
        auto backend = scarp::make_backend("openmp", geo);
        const size_t N = static_cast<size_t>(nx) * ny;
        State st;
        st.resize(N);
        for (size_t q = 0; q < N; ++q) {
          const double r = U(rng);
          if (r < 0.12) {  // dry land, low enough to flood from most wet neighbours
            st.dep[q] = -0.3 * U(rng);
            st.cel[q] = 0.0;
          } else {
            st.dep[q] = 0.05 + 3.0 * U(rng);
            st.cel[q] = std::sqrt(g * (st.dep[q] + 0.2 * (U(rng) - 0.3)));
          }
          const double speed = r < 0.3 ? 2.5 : 0.8;  // some supercritical flow (two-cell branch)
          st.xvel[q] = speed * st.cel[q] * (2.0 * U(rng) - 1.0);
          st.yvel[q] = speed * st.cel[q] * (2.0 * U(rng) - 1.0);
          if (st.cel[q] <= celmin) st.cel[q] = 0.0;
        }
        for (Direction dir : {Direction::x, Direction::y}) {
          State want = st, got = st;
          ref::reference_sweep(geo, want, dir, SweepForcing{}, &cnt);
          backend->upload(st);
          backend->sweep(dir, SweepForcing{});
          backend->download(got);
          const std::string diff = compare_states(want, got, nx);
          ASSERT_TRUE(diff.empty()) << (dir == Direction::x ? "x" : "y") << "-sweep, nx=" << nx << " ny=" << ny
                                    << " variant " << variant << "\n  " << diff;
          ++compared;
        }
      }
    }
  }
  std::printf("[vectorised path] %ld sweeps compared\n  reference branches: %s\n", compared, cnt.str().c_str());
  EXPECT_GT(cnt.two_cell_P + cnt.two_cell_Q, 0);
  EXPECT_GT(cnt.flood_right + cnt.flood_left, 0);
}

// ------------------------------------------------------------------------------------------------------------
// One line as a 1-row (x) or 1-column (y) grid, one Solver step vs one reference step.
struct LineCase {
  int n = 0;
  std::vector<double> c, u, v, d, delta, s;  // s: curvature (y lines only; x lines use none)
  double dt = 0.05, min_flow_depth_m = kGround, manning_n_squared = 0.0;
  bool forcing = false;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool along_y = false;
  int exact_flood = 0, exact_edge = 0;  // flood-depth / edge-depth tests constructed to land exactly on min_flow_depth_m
};

std::string describe(const LineCase& L) {
  std::ostringstream os;
  os.precision(17);
  os << (L.along_y ? "1-column grid (y-sweep)" : "1-row grid (x-sweep)") << " n=" << L.n << " dt=" << L.dt
     << " min_flow_depth_m=" << L.min_flow_depth_m << " manning_n_squared=" << L.manning_n_squared;
  if (L.forcing)
    os << " forcing low=(" << L.lo[0] << "," << L.lo[1] << "," << L.lo[2] << ") high=(" << L.hi[0] << "," << L.hi[1]
       << "," << L.hi[2] << ")";
  else
    os << " no forcing";
  os << "\n  node: c u v d [delta = intended spacing; the grid's is x(k+1) - x(k) of the summed coordinates]";
  for (int k = 0; k < L.n; ++k) {
    os << "\n  " << k + 1 << ": " << L.c[k] << " " << L.u[k] << " " << L.v[k] << " " << L.d[k];
    if (k < L.n - 1) os << " [" << L.delta[k] << "]";
    if (L.along_y) os << " s=" << L.s[k];
  }
  return os.str();
}

// Returns "" or a report.
std::string run_line_case(const LineCase& L, ref::ScanCounters* counters = nullptr,
                          const std::string& backend = "openmp") {
  Grid grid;
  grid.nx = L.along_y ? 1 : L.n;
  grid.ny = L.along_y ? L.n : 1;
  std::vector<double> coord(L.n, 0.0);
  for (int k = 1; k < L.n; ++k) coord[k] = coord[k - 1] + L.delta[k - 1];
  grid.x = L.along_y ? std::vector<double>{0.0} : coord;
  grid.y = L.along_y ? coord : std::vector<double>{0.0};
  grid.dep = L.d;
  grid.spherical = false;
  if (L.along_y) grid.zeta_override = L.s;
  Solver solver(grid, L.dt, L.min_flow_depth_m, L.manning_n_squared, backend);
  State st;
  st.resize(static_cast<size_t>(L.n));
  st.dep = L.d;
  st.cel = L.c;
  st.xvel = L.along_y ? L.v : L.u;
  st.yvel = L.along_y ? L.u : L.v;
  solver.set_state(st);
  SweepForcing f;
  if (L.forcing) f = SweepForcing{L.lo, L.hi};
  State want = st;
  if (L.along_y) {
    solver.step({}, f);
    ref::reference_step(solver.geometry(), want, {}, f, counters);
  } else {
    solver.step(f, {});
    ref::reference_step(solver.geometry(), want, f, {}, counters);
  }
  const std::string diff = compare_states(want, solver.state(), grid.nx);
  if (diff.empty()) return "";
  return describe(L) + "\n  " + diff;
}

// Every pattern for n = 3..5 through Solver on 1-row grids (ny = 1), with and without forcing; n = 3..4 also as
// 1-column grids (nx = 1, y-sweep with curvature).
TEST(ScanEquivalence, ExhaustiveShortLinesSolver) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts bitwise equality with the double-precision reference scan");
  const auto pal = make_palette(kGround);
  long count = 0;
  ref::ScanCounters cnt;
  for (bool along_y : {false, true}) {
    for (int n = 3; n <= (along_y ? 4 : 5); ++n) {
      uint64_t total = 1;
      for (int k = 0; k < n; ++k) total *= pal.size();
      for (int fmode = 0; fmode < 2; ++fmode) {
        for (uint64_t idx = 0; idx < total; ++idx) {
          LineCase L;
          L.n = n;
          L.along_y = along_y;
          L.dt = 0.04;
          L.manning_n_squared = fmode ? 0.000625 : 0.0;
          uint64_t p = idx;
          for (int k = 0; k < n; ++k) {
            const NodeType& t = pal[p % pal.size()];
            p /= pal.size();
            L.c.push_back(t.c);
            L.u.push_back(t.u);
            L.v.push_back(t.v);
            L.d.push_back(t.d);
            L.s.push_back(along_y ? kCurv[(k + idx) % 7] : 0.0);
          }
          for (int k = 0; k < n - 1; ++k) L.delta.push_back(kSpacings[idx % 3][k]);
          L.forcing = fmode == 1;
          if (L.forcing) line_forcing(static_cast<int>(mix(idx) % 4), L.d[0], L.d[n - 1], L.min_flow_depth_m, L.lo, L.hi);
          const std::string r = run_line_case(L, &cnt);
          ASSERT_TRUE(r.empty()) << "pattern '" << pattern_name(pal, idx, n) << "'\n" << r;
          ++count;
        }
      }
    }
  }
  std::printf("[exhaustive Solver 1-row/1-column] %ld lines\n  reference branches: %s\n", count, cnt.str().c_str());
  expect_all_branches(cnt, "exhaustive Solver", {"sonic_tie"});
}

// ------------------------------------------------------------------------------------------------------------
// Random lines.
LineCase random_line(std::mt19937_64& rng, int n, bool along_y) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto uni = [&](double a, double b) { return a + (b - a) * U(rng); };
  auto chance = [&](double p) { return U(rng) < p; };
  LineCase L;
  L.n = n;
  L.along_y = along_y;
  // dyadic values let the exact constructions below hit F == min_flow_depth_m; the others give the nearest doubles
  const double grounds[6] = {1.0 / 1024, 0.003, 0.0078125, 0.01, 0.03125, 0.05};
  L.min_flow_depth_m = grounds[rng() % 6];
  const double celmin = std::sqrt(g * L.min_flow_depth_m);
  const double croughs[4] = {0.0, 0.000625, 0.003, 0.02};
  L.manning_n_squared = croughs[rng() % 4];
  L.dt = uni(0.005, 0.08);
  // bathymetry family
  const int fam = static_cast<int>(rng() % 4);
  const double eta0 = uni(-0.1, 0.2);
  const double slope = uni(-0.1, 0.1), off = uni(-0.5, 1.0);
  const bool uniform = chance(0.3);
  const double du = uni(0.3, 2.0);
  for (int k = 0; k < n - 1; ++k) L.delta.push_back(uniform ? du : uni(0.2, 3.0));
  for (int k = 0; k < n; ++k) {
    double d;
    switch (fam) {
      case 0: d = uni(-0.5, 1.5); break;                                    // independent
      case 1: d = off + slope * k + uni(-0.02, 0.02); break;                // slope
      case 2: d = uni(-3.0, 3.0) * L.min_flow_depth_m; break;                         // near datum
      default: d = 0.3 * std::sin(0.9 * k + off) + uni(-0.05, 0.05); break;  // bars
    }
    const double h = eta0 + d + uni(-0.05, 0.05);
    double c, u, v;
    if (h > L.min_flow_depth_m && !chance(0.15)) {
      c = std::sqrt(g * h);
      u = chance(0.2) ? 0.0 : uni(-1.0, 1.0);
      v = uni(-0.5, 0.5);
    } else {
      const int kind = static_cast<int>(rng() % 4);
      c = kind == 0 ? 0.0 : kind == 1 ? uni(0.0, celmin) : kind == 2 ? celmin : -uni(0.0, 0.3);
      u = chance(0.5) ? 0.0 : uni(-0.5, 0.5);
      v = chance(0.5) ? 0.0 : uni(-0.5, 0.5);
    }
    if (chance(0.04)) c = std::nextafter(celmin, 1e300), d = std::max(d, -0.05);
    if (c > celmin && chance(0.05)) u = chance(0.5) ? c : -c;  // critical flow: e = 4(u -+ c) is exactly 0
    if (chance(0.03)) u = -0.0;
    L.c.push_back(c);
    L.u.push_back(u);
    L.v.push_back(v);
    L.d.push_back(d);
    L.s.push_back(along_y ? (chance(0.2) ? 0.0 : uni(-0.05, 0.05)) : 0.0);
  }
  // Exact flood-depth tests: dry node next to a wet one gets a depth with F == min_flow_depth_m (or the next above/below).
  for (int k = 0; k < n; ++k) {
    if (!(L.c[k] <= celmin) || !chance(0.3)) continue;
    int from = -1;
    if (k > 0 && L.c[k - 1] > celmin && (k == n - 1 || chance(0.5))) from = k - 1;
    else if (k < n - 1 && L.c[k + 1] > celmin) from = k + 1;
    if (from < 0) continue;
    const double h = (L.c[from] * L.c[from]) / g - L.d[from];
    const int which = static_cast<int>(rng() % 3);
    bool ok = false;
    double dk = exact_addend(h, L.min_flow_depth_m, which == 1, &ok);
    if (which == 2) dk = std::nextafter(dk, -1e300);
    if (ok && which == 0) ++L.exact_flood;
    L.d[k] = dk;
    if (chance(0.5)) L.u[from] = chance(0.5) ? 0.0 : (from < k ? 1 : -1) * uni(0.0, 0.5);
  }
  L.forcing = chance(0.6);
  if (L.forcing) {
    for (double* e : {L.lo, L.hi}) {
      e[0] = uni(-0.5, 0.5);
      e[1] = uni(-0.5, 0.5);
      const double dedge = e == L.lo ? L.d[0] : L.d[n - 1];
      const int kind = static_cast<int>(rng() % 5);
      bool ok = false;
      e[2] = kind <= 1 ? uni(-0.3, 0.3)
             : kind == 2 ? exact_addend(dedge, L.min_flow_depth_m, false, &ok)
             : kind == 3 ? exact_addend(dedge, L.min_flow_depth_m, true)
                         : -dedge;
      if (ok) ++L.exact_edge;
    }
  }
  return L;
}

TEST(ScanEquivalence, RandomLines) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts bitwise equality with the double-precision reference scan");
  std::mt19937_64 rng(20240611);
  long count = 0, exact_flood = 0, exact_edge = 0;
  ref::ScanCounters cnt;
  for (int it = 0; it < 24000; ++it) {
    const int n = 3 + static_cast<int>(rng() % 38);  // 3..40
    const bool along_y = (it % 3) == 2;
    const LineCase L = random_line(rng, n, along_y);
    const std::string r = run_line_case(L, &cnt);
    ASSERT_TRUE(r.empty()) << "random line " << it << "\n" << r;
    ++count;
    exact_flood += L.exact_flood;
    exact_edge += L.exact_edge;
  }
  std::printf("[random lines] %ld lines, %ld flood-depth tests F == min_flow_depth_m exactly, %ld edge tests F == min_flow_depth_m\n"
              "  reference branches: %s\n",
              count, exact_flood, exact_edge, cnt.str().c_str());
  expect_all_branches(cnt, "random lines");
  EXPECT_GT(exact_flood, 500);
  EXPECT_GT(exact_edge, 500);
}

// Long alternating lines: more than 99 segments (beyond the original's table size, §12.18; §7 and §14 have no
// limit). Variant bits: 1 = along y, 2 = the other parity wet, 4 = floodable gaps (floods and glues instead).
TEST(ScanEquivalence, LongAlternatingLines) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts bitwise equality with the double-precision reference scan");
  std::mt19937_64 rng(99);
  long count = 0, max_segments = 0;
  for (int n : {199, 200, 201, 257, 401}) {
    for (int variant = 0; variant < 8; ++variant) {
      const bool floodable = variant & 4;
      LineCase L;
      L.n = n;
      L.along_y = variant & 1;
      L.dt = 0.02;
      L.manning_n_squared = 0.001;
      L.min_flow_depth_m = kGround;
      long wet_nodes = 0;
      for (int k = 0; k < n; ++k) {
        const bool wet = (k % 2 == 0) != ((variant & 2) != 0);
        wet_nodes += wet;
        const double d = wet ? 0.5 : floodable ? -0.05 - 0.1 * static_cast<double>(rng() % 3) : -2.0;
        L.d.push_back(d);
        L.c.push_back(wet ? std::sqrt(g * (0.5 + 0.01 * static_cast<double>(rng() % 5))) : 0.0);
        const int us = static_cast<int>(rng() % 3);
        L.u.push_back(wet ? (us == 0 ? 0.0 : us == 1 ? 0.2 : -0.2) : 0.1);
        L.v.push_back(0.01 * static_cast<double>(k % 7));
        L.s.push_back(L.along_y ? 0.001 * static_cast<double>(k % 5) : 0.0);
      }
      for (int k = 0; k < n - 1; ++k) L.delta.push_back(1.0 + 0.01 * static_cast<double>(k % 11));
      L.forcing = true;
      L.lo[2] = 0.1;
      L.hi[2] = 0.05;
      ref::ScanCounters cnt;
      const std::string r = run_line_case(L, &cnt);
      ASSERT_TRUE(r.empty()) << r;
      if (!floodable) {  // one segment per wet node: 99 (n = 199 starting dry) to 201
        EXPECT_EQ(cnt.max_segments, wet_nodes) << "n=" << n << " variant " << variant;
        max_segments = std::max(max_segments, cnt.max_segments);
      }
      ++count;
    }
  }
  std::printf("[long alternating lines] %ld lines of 199..401 nodes, up to %ld segments\n", count, max_segments);
  EXPECT_GT(max_segments, 99);
}

// ------------------------------------------------------------------------------------------------------------
// Multi-step simulations: reference step vs Solver step, bitwise after every step.
struct Sim {
  std::string name;
  Grid grid;
  double dt = 0, min_flow_depth_m = 0, manning_n_squared = 0;
  State init;
  int steps = 0;
  // Fills the forcing arrays (xlo/xhi: ny*3 for the x-sweep, ylo/yhi: nx*3 for the y-sweep) at time t.
  std::function<void(double t, std::vector<double>& xlo, std::vector<double>& xhi, std::vector<double>& ylo,
                     std::vector<double>& yhi)>
      forcing;
};

struct SimStats {
  long wetted = 0, dried = 0;  // dry->wet and wet->dry transitions over all steps (by cel > celmin)
  int min_wet = 1 << 30, max_wet = 0;
  bool ok = true;
};

// A pass observer that only counts (switching the OpenMP backend to its grid-wide pass-by-pass path).
struct CountingObserver : scarp::PassObserver {
  long passes = 0;
  void pass(Direction, const char*, const scarp::PassFields&) override { ++passes; }
};

SimStats run_sim(const Sim& sim, const std::string& backend = "openmp", scarp::PassObserver* observer = nullptr,
                 ref::ScanCounters* counters = nullptr, bool quiet = false) {
  SimStats stats;
  Solver solver(sim.grid, sim.dt, sim.min_flow_depth_m, sim.manning_n_squared, backend);
  if (observer) solver.backend().set_pass_observer(observer);
  const double celmin = std::sqrt(g * sim.min_flow_depth_m);
  solver.set_state(sim.init);
  State want = sim.init;
  const int nx = sim.grid.nx, ny = sim.grid.ny;
  std::vector<double> xlo(3 * static_cast<size_t>(ny)), xhi(3 * static_cast<size_t>(ny)),
      ylo(3 * static_cast<size_t>(nx)), yhi(3 * static_cast<size_t>(nx));
  double t = 0;
  std::vector<char> wet(want.cel.size());
  for (size_t k = 0; k < wet.size(); ++k) wet[k] = want.cel[k] > celmin;
  for (int step = 1; step <= sim.steps; ++step) {
    t = t + sim.dt;
    SweepForcing fx, fy;
    if (sim.forcing) {
      std::fill(xlo.begin(), xlo.end(), 0.0);
      std::fill(xhi.begin(), xhi.end(), 0.0);
      std::fill(ylo.begin(), ylo.end(), 0.0);
      std::fill(yhi.begin(), yhi.end(), 0.0);
      sim.forcing(t, xlo, xhi, ylo, yhi);
      fx = SweepForcing{xlo.data(), xhi.data()};
      fy = SweepForcing{ylo.data(), yhi.data()};
    }
    ref::reference_step(solver.geometry(), want, fx, fy, counters);
    solver.step(fx, fy);
    const std::string diff = compare_states(want, solver.state(), nx);
    if (!diff.empty()) {
      ADD_FAILURE() << sim.name << " (" << backend << (observer ? ", pass by pass" : "") << "): step " << step
                    << " (t=" << t << "), grid " << nx << "x" << ny << "\n  " << diff;
      stats.ok = false;
      return stats;
    }
    for (size_t k = 0; k < want.cel.size(); ++k)
      if (!std::isfinite(want.cel[k]) || !std::isfinite(want.xvel[k]) || !std::isfinite(want.yvel[k])) {
        ADD_FAILURE() << sim.name << ": simulation went non-finite (test set-up too violent) at step " << step
                      << ", node k=" << k;
        stats.ok = false;
        return stats;
      }
    int nwet = 0;
    for (size_t k = 0; k < wet.size(); ++k) {
      const bool w = want.cel[k] > celmin;
      nwet += w;
      if (w && !wet[k]) ++stats.wetted;
      if (!w && wet[k]) ++stats.dried;
      wet[k] = w;
    }
    stats.min_wet = std::min(stats.min_wet, nwet);
    stats.max_wet = std::max(stats.max_wet, nwet);
  }
  if (!quiet)
    std::printf("[sim %s] %dx%d, %d steps: %ld wettings, %ld dryings, wet nodes %d..%d\n", sim.name.c_str(), nx, ny,
                sim.steps, stats.wetted, stats.dried, stats.min_wet, stats.max_wet);
  return stats;
}

double celerity(double h, double min_flow_depth_m) { return h > min_flow_depth_m ? std::sqrt(g * h) : 0.0; }

State initial_state(const Grid& grid, double min_flow_depth_m, const std::function<double(int, int)>& eta,
                    const std::function<double(int, int)>& u, const std::function<double(int, int)>& v) {
  State s;
  s.resize(grid.size());
  s.dep = grid.dep;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const size_t k = grid.at(i, j);
      s.cel[k] = celerity(grid.dep[k] + eta(i, j), min_flow_depth_m);
      s.xvel[k] = u(i, j);
      s.yvel[k] = v(i, j);
    }
  return s;
}

double sech2(double x) {
  const double c = std::cosh(x);
  return 1.0 / (c * c);
}

// 1-D slope beach along x. land_west: the land is on the west (left) side; otherwise east. A solitary wave runs up
// the beach and back, and the open side is forced with a time-varying wave.
Sim beach_1d(bool land_west) {
  Sim s;
  s.name = land_west ? "beach_1d_land_west" : "beach_1d_land_east";
  const int nx = 200;
  Grid& G = s.grid;
  G.nx = nx;
  G.ny = 1;
  G.y = {0.0};
  G.x.resize(nx);
  G.dep.resize(nx);
  // spacing fine near the shore, coarse offshore
  G.x[0] = 0;
  for (int i = 1; i < nx; ++i) {
    const int io = land_west ? i : nx - i;  // distance index from the land side
    G.x[i] = G.x[i - 1] + 0.2 + 0.6 * static_cast<double>(io) / nx;
  }
  const double L = G.x[nx - 1];
  for (int i = 0; i < nx; ++i) {
    const double xs = land_west ? G.x[i] : L - G.x[i];  // distance from the land end
    G.dep[i] = std::min(1.0, -1.0 + 0.04 * xs);
  }
  s.dt = 0.03;
  s.min_flow_depth_m = 0.003;
  s.manning_n_squared = 0.000625;
  s.steps = 1400;
  const double x0 = land_west ? 0.7 * L : 0.3 * L;
  const double dir = land_west ? -1.0 : 1.0;
  s.init = initial_state(
      G, s.min_flow_depth_m, [&](int i, int) { return 0.12 * sech2(0.25 * (G.x[i] - x0)); },
      [&](int i, int) {
        const double e = 0.12 * sech2(0.25 * (G.x[i] - x0));
        return G.dep[i] > 0 ? dir * e * std::sqrt(g / G.dep[i]) : 0.0;
      },
      [&](int i, int) { return 0.01 * std::sin(0.1 * i); });
  s.forcing = [land_west](double t, std::vector<double>& xlo, std::vector<double>& xhi, std::vector<double>&,
                          std::vector<double>&) {
    const double e = 0.05 * std::sin(2 * M_PI * t / 7.0);
    std::vector<double>& open = land_west ? xhi : xlo;
    open[0] = (land_west ? -1.0 : 1.0) * e * std::sqrt(g);
    open[1] = 0.003 * std::cos(t);
    open[2] = e;
    std::vector<double>& land = land_west ? xlo : xhi;  // the dry edge: forcing present but edge test fails
    land[0] = 0.1;
    land[1] = 0.1;
    land[2] = 0.05;
  };
  return s;
}

// 1-D along y (nx = 1): a channel of varying width (zeta override = -b'/(8b)) with a beach at the north end,
// south/north forcing.
Sim channel_y() {
  Sim s;
  s.name = "channel_y";
  const int ny = 150;
  Grid& G = s.grid;
  G.nx = 1;
  G.ny = ny;
  G.x = {0.0};
  G.y.resize(ny);
  G.dep.resize(ny);
  G.y[0] = 0;
  for (int j = 1; j < ny; ++j) G.y[j] = G.y[j - 1] + 0.5 + 0.3 * std::sin(0.37 * j);
  std::vector<double> zeta(ny);
  for (int j = 0; j < ny; ++j) {
    G.dep[j] = 1.2 - 0.04 * G.y[j];
    const double b = 2.0 + std::sin(0.05 * j), bp = 0.05 * std::cos(0.05 * j);
    zeta[j] = -bp / (8 * b);
  }
  G.zeta_override = zeta;
  s.dt = 0.04;
  s.min_flow_depth_m = 0.002;
  s.manning_n_squared = 0.001;
  s.steps = 1200;
  s.init = initial_state(
      G, s.min_flow_depth_m, [&](int, int j) { return 0.15 * sech2(0.3 * (G.y[j] - 12.0)); }, [](int, int) { return 0.02; },
      [&](int, int j) {
        return G.dep[j] > 0 ? 0.15 * sech2(0.3 * (G.y[j] - 12.0)) * std::sqrt(g / G.dep[j]) : 0.0;
      });
  s.forcing = [](double t, std::vector<double>&, std::vector<double>&, std::vector<double>& ylo,
                 std::vector<double>& yhi) {
    const double e = 0.04 * std::sin(2 * M_PI * t / 6.0);
    ylo[0] = 0.01;
    ylo[1] = e * std::sqrt(g / 1.2);
    ylo[2] = e;
    yhi[2] = 0.2 * std::sin(t);  // north end is land; its edge test fails
  };
  return s;
}

// 1-D bars and islands near the datum: many segments, one-node segments, segments touching both domain edges,
// edges going dry under the forcing.
Sim bars_1d(int seed) {
  std::mt19937_64 rng(1000 + seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Sim s;
  s.name = "bars_1d_seed" + std::to_string(seed);
  const int nx = 120;
  Grid& G = s.grid;
  G.nx = nx;
  G.ny = 1;
  G.y = {0.0};
  G.x.resize(nx);
  G.dep.resize(nx);
  G.x[0] = 0;
  for (int i = 1; i < nx; ++i) G.x[i] = G.x[i - 1] + 0.5 + 0.25 * U(rng);
  for (int i = 0; i < nx; ++i) G.dep[i] = 0.04 + 0.12 * std::sin(0.45 * i + seed) + 0.03 * U(rng);
  s.dt = 0.02;
  s.min_flow_depth_m = 0.003;
  s.manning_n_squared = seed == 1 ? 0.0 : 0.0025;
  s.steps = 600;
  std::vector<double> e0(nx), u0(nx), v0(nx);
  for (int i = 0; i < nx; ++i) {
    e0[i] = 0.05 * sech2(0.2 * (G.x[i] - 30.0)) + 0.01 * U(rng);
    u0[i] = 0.1 * U(rng);
    v0[i] = 0.05 * U(rng);
  }
  s.init = initial_state(G, s.min_flow_depth_m, [&](int i, int) { return e0[i]; }, [&](int i, int) { return u0[i]; },
                         [&](int i, int) { return v0[i]; });
  const double d1 = G.dep[0], dn = G.dep[nx - 1];
  s.forcing = [d1, dn](double t, std::vector<double>& xlo, std::vector<double>& xhi, std::vector<double>&,
                       std::vector<double>&) {
    // the edge depth test F = eta + d swings through min_flow_depth_m
    const double el = -d1 + 0.06 * std::sin(2 * M_PI * t / 3.0) + 0.01;
    const double er = -dn + 0.06 * std::cos(2 * M_PI * t / 4.0) + 0.01;
    xlo[0] = 0.3 * std::sin(t);
    xlo[1] = 0.05;
    xlo[2] = el;
    xhi[0] = -0.3 * std::cos(t);
    xhi[1] = -0.05;
    xhi[2] = er;
  };
  return s;
}

// 2-D Cartesian 36x28, variable dx/dy, a beach on the west, an island and a dip, friction, h/u/v initial
// condition, four-sided time-varying forcing.
Sim cartesian_2d() {
  Sim s;
  s.name = "cartesian_2d";
  const int nx = 36, ny = 28;
  Grid& G = s.grid;
  G.nx = nx;
  G.ny = ny;
  G.x.resize(nx);
  G.y.resize(ny);
  G.x[0] = 0;
  for (int i = 1; i < nx; ++i) G.x[i] = G.x[i - 1] + 1.0 + 0.4 * std::sin(0.7 * i);
  G.y[0] = 0;
  for (int j = 1; j < ny; ++j) G.y[j] = G.y[j - 1] + 1.2 + 0.3 * std::cos(0.5 * j);
  G.dep.resize(G.size());
  const double xi = G.x[22], yi = G.y[14];
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      double d = std::min(1.5, -0.6 + 0.08 * G.x[i]);  // beach
      const double r2 = (G.x[i] - xi) * (G.x[i] - xi) + (G.y[j] - yi) * (G.y[j] - yi);
      d -= 1.7 * std::exp(-r2 / 12.0);  // island
      const double r3 = (G.x[i] - G.x[10]) * (G.x[i] - G.x[10]) + (G.y[j] - G.y[6]) * (G.y[j] - G.y[6]);
      d += 0.4 * std::exp(-r3 / 6.0);  // dip
      G.dep[G.at(i, j)] = d;
    }
  s.dt = 0.05;
  s.min_flow_depth_m = 0.005;
  s.manning_n_squared = 0.000625;
  s.steps = 500;
  const double x0 = G.x[28], y0 = G.y[10];
  auto hump = [&](int i, int j) {
    const double r2 = (G.x[i] - x0) * (G.x[i] - x0) + (G.y[j] - y0) * (G.y[j] - y0);
    return 0.08 * std::exp(-r2 / 20.0);
  };
  s.init = initial_state(
      G, s.min_flow_depth_m, hump, [&](int i, int j) { return -0.5 * hump(i, j); },
      [&](int i, int j) { return 0.2 * hump(i, j) + 0.003 * std::sin(0.3 * (i + j)); });
  s.forcing = [nx, ny](double t, std::vector<double>& xlo, std::vector<double>& xhi, std::vector<double>& ylo,
                       std::vector<double>& yhi) {
    for (int j = 0; j < ny; ++j) {
      const double e = 0.02 * std::sin(2 * M_PI * t / 6.0 + 0.2 * j);
      xhi[3 * j + 0] = -e * std::sqrt(g / 1.5);
      xhi[3 * j + 1] = 0.004 * std::cos(t + j);
      xhi[3 * j + 2] = e;
      xlo[3 * j + 2] = 0.3;  // west edge is land
      xlo[3 * j + 0] = 0.1;
    }
    for (int i = 0; i < nx; ++i) {
      const double e = 0.01 * std::sin(2 * M_PI * t / 4.0 + 0.1 * i);
      ylo[3 * i + 0] = 0.002 * i;
      ylo[3 * i + 1] = e * std::sqrt(g / 1.5);
      ylo[3 * i + 2] = e;
      yhi[3 * i + 0] = -0.001 * i;
      yhi[3 * i + 1] = -e * std::sqrt(g / 1.5);
      yhi[3 * i + 2] = -e;
    }
  };
  return s;
}

// 2-D spherical (non-zero zeta), 30x25, coast and island, four-sided forcing, friction.
Sim spherical_2d() {
  Sim s;
  s.name = "spherical_2d";
  const int nx = 30, ny = 25;
  Grid& G = s.grid;
  G.nx = nx;
  G.ny = ny;
  G.spherical = true;
  G.x.resize(nx);
  G.y.resize(ny);
  for (int i = 0; i < nx; ++i) G.x[i] = 139.5 + 0.002 * i + 0.0003 * std::sin(0.9 * i);
  for (int j = 0; j < ny; ++j) G.y[j] = 41.8 + 0.0016 * j + 0.0002 * std::cos(1.1 * j);
  G.dep.resize(G.size());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      double d = std::min(20.0, -2.0 + 0.6 * (nx - 1 - i));  // coast on the east
      const double r2 = (i - 9.0) * (i - 9.0) + (j - 12.0) * (j - 12.0);
      d -= 22.0 * std::exp(-r2 / 8.0);  // island
      d += 0.5 * std::sin(0.8 * j);
      G.dep[G.at(i, j)] = d;
    }
  s.dt = 1.5;
  s.min_flow_depth_m = 0.1;  // thin layers with explicit friction and this dt would be unstable
  s.manning_n_squared = 0.000625;
  s.steps = 500;
  auto hump = [&](int i, int j) {
    const double r2 = (i - 16.0) * (i - 16.0) + (j - 8.0) * (j - 8.0);
    return 0.6 * std::exp(-r2 / 10.0);
  };
  s.init = initial_state(
      G, s.min_flow_depth_m, hump, [&](int i, int j) { return 0.3 * hump(i, j); },
      [&](int i, int j) { return -0.2 * hump(i, j); });
  s.forcing = [nx, ny](double t, std::vector<double>& xlo, std::vector<double>& xhi, std::vector<double>& ylo,
                       std::vector<double>& yhi) {
    for (int j = 0; j < ny; ++j) {
      const double e = 0.5 * std::sin(2 * M_PI * t / 90.0 + 0.1 * j);
      xlo[3 * j + 0] = e * std::sqrt(g / 20.0);
      xlo[3 * j + 1] = 0.01;
      xlo[3 * j + 2] = e;
      xhi[3 * j + 2] = 0.5;  // coast
    }
    for (int i = 0; i < nx; ++i) {
      const double e = 0.2 * std::cos(2 * M_PI * t / 70.0 + 0.2 * i);
      ylo[3 * i + 0] = -0.01;
      ylo[3 * i + 1] = e * std::sqrt(g / 20.0);
      ylo[3 * i + 2] = e;
      yhi[3 * i + 0] = 0.02;
      yhi[3 * i + 1] = -e * std::sqrt(g / 20.0);
      yhi[3 * i + 2] = 0.5 * e;
    }
  };
  return s;
}

// Seeded random simulations: random shapes (including 1-row, 1-column, 2-wide and 3-wide grids), random
// bathymetry around the datum, random initial humps and velocities, friction, spherical or Cartesian, random
// time-varying forcing on all sides, edge depth tests exactly at min_flow_depth_m.
constexpr int kRandomSims = 14;
Sim random_sim(int sim_i) {
  std::mt19937_64 rng(7700 + sim_i);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto uni = [&](double a, double b) { return a + (b - a) * U(rng); };
  const int shapes[kRandomSims][2] = {{60, 1}, {1, 60}, {2, 30}, {30, 2}, {3, 20}, {20, 3},  {15, 12},
                                      {25, 25}, {9, 31}, {40, 8}, {3, 3},  {17, 5}, {4, 40}, {33, 14}};
  Sim s;
  s.name = "random" + std::to_string(sim_i);
  Grid& G = s.grid;
  G.nx = shapes[sim_i][0];
  G.ny = shapes[sim_i][1];
  G.spherical = sim_i % 4 == 3;
  const double hscale = G.spherical ? 10.0 : 1.0;
  const double dxy = G.spherical ? 0.001 : 1.0;
  G.x.resize(G.nx);
  G.y.resize(G.ny);
  G.x[0] = G.spherical ? 10.0 : 0.0;
  for (int i = 1; i < G.nx; ++i) G.x[i] = G.x[i - 1] + dxy * uni(0.5, 1.5);
  G.y[0] = G.spherical ? -35.0 : 0.0;
  for (int j = 1; j < G.ny; ++j) G.y[j] = G.y[j - 1] + dxy * uni(0.5, 1.5);
  G.dep.resize(G.size());
  const double a1 = uni(0, 6), a2 = uni(0, 6), k1 = uni(0.1, 0.6), k2 = uni(0.1, 0.6), base = uni(-0.05, 0.3);
  for (int j = 0; j < G.ny; ++j)
    for (int i = 0; i < G.nx; ++i)
      G.dep[G.at(i, j)] = hscale * (base + 0.25 * std::sin(k1 * i + a1) * std::cos(k2 * j + a2) + 0.03 * uni(-1, 1));
  if (G.ny > 2 && sim_i % 5 == 1) {  // a zeta override now and then
    std::vector<double> z(G.ny);
    for (auto& v : z) v = uni(-0.02, 0.02);
    G.zeta_override = z;
  }
  s.min_flow_depth_m = hscale * (sim_i % 2 ? 0.005 : 0.002);
  s.manning_n_squared = (sim_i % 3 == 0) ? 0.0 : 0.002;
  const double cmax = std::sqrt(g * hscale * 0.8) + 1.0;
  const double dmin = G.spherical ? 0.5 * dxy * 111000.0 * 0.8 : 0.5;
  s.dt = 0.25 * dmin / cmax;
  s.steps = 150;
  const double ci = uni(0, G.nx - 1), cj = uni(0, G.ny - 1), amp = hscale * uni(0.05, 0.15);
  auto hump = [=](int i, int j) { return amp * std::exp(-((i - ci) * (i - ci) + (j - cj) * (j - cj)) / 8.0); };
  std::vector<double> nu(G.size()), nv(G.size());
  for (auto& v : nu) v = uni(-0.1, 0.1);
  for (auto& v : nv) v = uni(-0.1, 0.1);
  const int nxx = G.nx;
  s.init = initial_state(
      G, s.min_flow_depth_m, hump, [&](int i, int j) { return nu[static_cast<size_t>(j) * nxx + i]; },
      [&](int i, int j) { return nv[static_cast<size_t>(j) * nxx + i]; });
  const double ph[4] = {uni(0, 6), uni(0, 6), uni(0, 6), uni(0, 6)};
  const double per = uni(2, 8) * (G.spherical ? 30.0 : 1.0);
  const double famp = hscale * uni(0.0, 0.06);
  std::vector<double> dl(G.ny), dr(G.ny), ds(G.nx), dn(G.nx);
  for (int j = 0; j < G.ny; ++j) dl[j] = G.dep[G.at(0, j)], dr[j] = G.dep[G.at(G.nx - 1, j)];
  for (int i = 0; i < G.nx; ++i) ds[i] = G.dep[G.at(i, 0)], dn[i] = G.dep[G.at(i, G.ny - 1)];
  const int nx = G.nx, ny = G.ny;
  const double min_flow_depth_m = s.min_flow_depth_m;
  s.forcing = [=](double t, std::vector<double>& xlo, std::vector<double>& xhi, std::vector<double>& ylo,
                  std::vector<double>& yhi) {
    const double w = 2 * M_PI / per;
    for (int j = 0; j < ny; ++j) {
      xlo[3 * j + 0] = 0.1 * std::sin(w * t + ph[0] + j);
      xlo[3 * j + 1] = 0.05 * std::cos(w * t + j);
      xlo[3 * j + 2] = famp * std::sin(w * t + ph[0]);
      xhi[3 * j + 0] = -0.1 * std::sin(w * t + ph[1] + j);
      xhi[3 * j + 1] = 0.05 * std::sin(w * t - j);
      xhi[3 * j + 2] = famp * std::sin(w * t + ph[1]);
      // edge depth tests F = d + eta exactly at min_flow_depth_m, just above it, or at 0
      if (j % 5 == 2) xlo[3 * j + 2] = exact_addend(dl[j], min_flow_depth_m, (j / 5) % 2 == 1);
      if (j % 7 == 3) xhi[3 * j + 2] = -dr[j];
    }
    for (int i = 0; i < nx; ++i) {
      ylo[3 * i + 0] = 0.05 * std::cos(w * t + i);
      ylo[3 * i + 1] = 0.1 * std::sin(w * t + ph[2] + i);
      ylo[3 * i + 2] = famp * std::sin(w * t + ph[2]);
      yhi[3 * i + 0] = -0.05 * std::cos(w * t + i);
      yhi[3 * i + 1] = -0.1 * std::sin(w * t + ph[3] + i);
      yhi[3 * i + 2] = famp * std::sin(w * t + ph[3]);
      if (i % 6 == 1) yhi[3 * i + 2] = -dn[i] + famp * std::sin(w * t);
      if (i % 4 == 2) ylo[3 * i + 2] = exact_addend(ds[i], min_flow_depth_m, (i / 4) % 2 == 1);
    }
  };
  return s;
}

std::vector<Sim> all_sims() {
  std::vector<Sim> v = {beach_1d(true), beach_1d(false), channel_y(), bars_1d(0), bars_1d(1), bars_1d(2),
                        cartesian_2d(), spherical_2d()};
  for (int i = 0; i < kRandomSims; ++i) v.push_back(random_sim(i));
  return v;
}

TEST(ScanEquivalence, SimBeach1D) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts bitwise equality with the double-precision reference scan");
  for (bool west : {true, false}) {
    const SimStats st = run_sim(beach_1d(west));
    EXPECT_GE(st.wetted, 5);
    EXPECT_GE(st.dried, 5);
  }
}

TEST(ScanEquivalence, SimChannelAlongY) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts bitwise equality with the double-precision reference scan");
  const SimStats st = run_sim(channel_y());
  EXPECT_GT(st.wetted, 5);
  EXPECT_GT(st.dried, 5);
}

TEST(ScanEquivalence, SimBarsAndIslands1D) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts bitwise equality with the double-precision reference scan");
  for (int seed = 0; seed < 3; ++seed) {
    const SimStats st = run_sim(bars_1d(seed));
    EXPECT_GT(st.wetted, 10);
    EXPECT_GT(st.dried, 10);
  }
}

TEST(ScanEquivalence, SimCartesian2D) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts bitwise equality with the double-precision reference scan");
  const SimStats st = run_sim(cartesian_2d());
  EXPECT_GT(st.wetted, 20);
  EXPECT_GT(st.dried, 20);
}

TEST(ScanEquivalence, SimSpherical2D) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts bitwise equality with the double-precision reference scan");
  const Sim s = spherical_2d();
  // the curvature term must be active
  const SweepGeometry geo = scarp::make_geometry(s.grid, s.dt, s.min_flow_depth_m, s.manning_n_squared);
  ASSERT_EQ(geo.zeta.size(), static_cast<size_t>(s.grid.ny));
  EXPECT_NE(geo.zeta[0], 0.0);
  const SimStats st = run_sim(s);
  EXPECT_GT(st.wetted, 5);
  EXPECT_GT(st.dried, 5);
}

TEST(ScanEquivalence, SimRandom) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts bitwise equality with the double-precision reference scan");
  long total_steps = 0;
  for (int i = 0; i < kRandomSims; ++i) {
    const Sim s = random_sim(i);
    if (!run_sim(s).ok) return;
    total_steps += s.steps;
  }
  std::printf("[random sims] %d grids, %ld steps\n", kRandomSims, total_steps);
}

// All simulations together take every branch of the scan (reference counters).
TEST(ScanEquivalence, SimsCoverEveryBranch) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts bitwise equality with the double-precision reference scan");
  ref::ScanCounters cnt;
  for (const Sim& s : all_sims())
    if (!run_sim(s, "openmp", nullptr, &cnt, true).ok) return;
  std::printf("[all sims] reference branches: %s\n", cnt.str().c_str());
  // a wet node with u exactly 0 next to floodable land, F == min_flow_depth_m exactly and exactly critical flow do not
  // arise in these simulations (as in case F of docs/scheme.md §13.2); the line tests cover them
  expect_all_branches(cnt, "simulations", {"flood_right_u0", "flood_left_u0", "flood_F_eq_ground", "sonic_tie"});
}

// The OpenMP backend with a pass observer runs each pass grid-wide (the GPU order of §14): same results.
TEST(ScanEquivalence, SimsPassByPass) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts bitwise equality with the double-precision reference scan");
  for (const Sim& s : all_sims()) {
    CountingObserver obs;
    if (!run_sim(s, "openmp", &obs, nullptr, true).ok) return;
    EXPECT_GT(obs.passes, 0) << s.name;
  }
}

// Every other backend compiled into this build (Kokkos, OpenCL, ...): batched exhaustive lines (n = 3..5) and the
// first 200 steps of ten of the simulations. A backend that cannot be constructed here (no device) is reported and skipped.
std::vector<std::string> other_backends() {
  std::vector<std::string> usable;
  for (const std::string& name : scarp::available_backends()) {
    if (name == "openmp") continue;
    try {
      SweepGeometry geo;
      geo.nx = 3;
      geo.ny = 3;
      geo.dt = 0.01;
      geo.min_flow_depth_m = kGround;
      geo.s1.assign(6, 1.0);
      geo.s2.assign(2, 1.0);
      geo.zeta.assign(3, 0.0);
      (void)scarp::make_backend(name, geo);
      usable.push_back(name);
    } catch (const std::exception& e) {
      std::printf("[backend %s] not usable here, skipped: %s\n", name.c_str(), e.what());
    }
  }
  return usable;
}

TEST(ScanEquivalence, OtherBackendsLines) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts bitwise equality with the double-precision reference scan");
  const auto pal = make_palette(kGround);
  for (const std::string& name : other_backends()) {
    const auto t0 = std::chrono::steady_clock::now();
    ExhaustiveStats stats;
    for (int n = 3; n <= 5; ++n)
      for (Direction dir : {Direction::x, Direction::y})
        for (bool forcing : {false, true}) {
          const std::string r =
              run_exhaustive(dir, n, pal, forcing, 0.05, forcing ? 0.0025 : 0.0, stats, nullptr, name);
          ASSERT_TRUE(r.empty()) << r;
        }
    std::printf("[backend %s] %ld exhaustive lines bitwise equal to the reference (%.1f s)\n", name.c_str(),
                stats.lines, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
}

TEST(ScanEquivalence, OtherBackendsSims) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts bitwise equality with the double-precision reference scan");
  // a representative subset, 200 steps each (runtime: an OpenCL step costs about 0.5 ms on this machine)
  std::vector<Sim> sims = {beach_1d(true), channel_y(),    bars_1d(0),     cartesian_2d(), spherical_2d(),
                           random_sim(2),  random_sim(3), random_sim(10), random_sim(11), random_sim(13)};
  for (Sim& s : sims) s.steps = std::min(s.steps, 200);
  for (const std::string& name : other_backends()) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const Sim& s : sims)
      if (!run_sim(s, name, nullptr, nullptr, true).ok) return;
    std::printf("[backend %s] %zu simulations bitwise equal to the reference (%.1f s)\n", name.c_str(), sims.size(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
}

}  // namespace
