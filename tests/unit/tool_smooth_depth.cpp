// `scarp smooth-depth` (Cliffs' depth_ssl, docs/scheme.md §11.1): on a grid with a smooth background, a planted
// shoal spike, a spike on the boundary, a spike in a corner and a planted coastal jump, exactly the nodes §11.1
// names change, to the values it gives, and every other node keeps its bits; the file keeps its dimensions,
// attributes and types; bad options and inputs give one clear error line and no output.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "host/core/netcdf.hpp"
#include "host/tools/smooth_depth.hpp"
#include "../support/tool_files.hpp"

using scarp::NcFile;
using namespace scarp_test;

namespace {

constexpr int kNx = 24, kNy = 18;  // grid nodes along x (columns i) and y (rows j)
constexpr int kLandColumns = 3;    // columns i = 0..2 are land: a straight north-south coast west of i = 3

size_t at(int i, int j) { return static_cast<size_t>(j) * kNx + i; }

// Background depth, m: land (negative) west of the coast, then a gentle irregular slope offshore. Every ratio
// between neighbours is far below the thresholds, so no background node is ever adjusted; the values are not
// squares of short binary fractions, so a sqrt/square round trip would change their bits.
double background(int i, int j) {
  if (i < kLandColumns) return -3.0 - 0.5 * i - 0.1 * j;
  return 1.0 + 0.37 * (i - kLandColumns) + 0.013 * j + 0.01 * std::sin(0.7 * i + 1.3 * j);
}

// Planted features (0-based node indices).
constexpr int kSpikeI = 12, kSpikeJ = 9;      // interior shoal: 1/30 of the background depth
constexpr int kEdgeI = kNx - 1, kEdgeJ = 6;   // shoal on the east boundary column (end node of its row)
constexpr int kCornerI = kNx - 1, kCornerJ = kNy - 1;  // shoal in a corner (end node of its row and column)
constexpr int kCoastI = kLandColumns, kCoastJ = 5;     // shore node much shallower than its offshore neighbour
constexpr double kCoastDepth = 0.32;  // m: D/depth = 4.5 > alpha^2 = 4 offshore, but sqrt(1.07/0.32) < 2 alongshore

std::vector<double> planted_grid() {
  std::vector<double> d(static_cast<size_t>(kNx) * kNy);
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i) d[at(i, j)] = background(i, j);
  d[at(kSpikeI, kSpikeJ)] = background(kSpikeI, kSpikeJ) / 30.0;
  d[at(kEdgeI, kEdgeJ)] = background(kEdgeI, kEdgeJ) / 30.0;
  d[at(kCornerI, kCornerJ)] = background(kCornerI, kCornerJ) / 30.0;
  d[at(kCoastI, kCoastJ)] = kCoastDepth;
  return d;
}

// The values §11.1 gives the planted nodes with alpha = 2 (computed here from the formulas, in double):
//  * interior and boundary-column spikes: smoothed along their column (columns come first), from the untouched
//    neighbours above and below: q = (sqrt(d(j-1)) + sqrt(d(j+1)))/2, depth = q*q; their rows then see no jump;
//  * coastal jump: its row has exactly one dry neighbour (west); D = depth of the east neighbour: depth = D/4;
//  * corner: an end node of both its lines, never modified.
double smoothed_spike(int i, int j) {
  const double q = (std::sqrt(background(i, j - 1)) + std::sqrt(background(i, j + 1))) / 2.0;
  return q * q;
}
double smoothed_coast() { return background(kCoastI + 1, kCoastJ) / (2.0 * 2.0); }

std::vector<double> expected_grid() {
  std::vector<double> d = planted_grid();
  d[at(kSpikeI, kSpikeJ)] = smoothed_spike(kSpikeI, kSpikeJ);
  d[at(kEdgeI, kEdgeJ)] = smoothed_spike(kEdgeI, kEdgeJ);
  d[at(kCoastI, kCoastJ)] = smoothed_coast();
  return d;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

GridSpec planted_spec() {
  GridSpec g;
  g.x = linspace(0.0, 50.0, kNx);
  g.y = linspace(1000.0, 50.0, kNy);
  g.depth = planted_grid();
  return g;
}

}  // namespace

// ---- The numerics, in process -------------------------------------------------------------------------------

TEST(DepthSmoothing, ChangesExactlyThePlantedNodesAsSpecified) {
  std::vector<double> depth = planted_grid();
  const std::vector<double> expected = expected_grid();
  scarp::SmoothingReport r = scarp::smooth_depth(depth, kNx, kNy, scarp::SmoothingOptions{});
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i)
      EXPECT_TRUE(same_bits(depth[at(i, j)], expected[at(i, j)]))
          << "node (" << i << ", " << j << "): " << depth[at(i, j)] << " expected " << expected[at(i, j)];
  // The features really were jumps, and the corner kept its planted value.
  EXPECT_GT(depth[at(kSpikeI, kSpikeJ)], 20 * planted_grid()[at(kSpikeI, kSpikeJ)]);
  EXPECT_EQ(depth[at(kCornerI, kCornerJ)], background(kCornerI, kCornerJ) / 30.0);

  // Open water: pass 1 adjusts the two spikes along their columns, pass 2 nothing. Coastline: pass 1 adjusts the
  // shore node along its row, pass 2 nothing (D / (D/4) is exactly 4, not > 4).
  ASSERT_EQ(r.open_water.size(), 2u);
  EXPECT_EQ(r.open_water[0].column_adjustments, 2);
  EXPECT_EQ(r.open_water[0].row_adjustments, 0);
  EXPECT_EQ(r.open_water[1].adjustments(), 0);
  ASSERT_EQ(r.coastline.size(), 2u);
  EXPECT_EQ(r.coastline[0].column_adjustments, 0);
  EXPECT_EQ(r.coastline[0].row_adjustments, 1);
  EXPECT_EQ(r.coastline[1].adjustments(), 0);
  EXPECT_TRUE(r.open_water_converged());
  EXPECT_TRUE(r.coastline_converged());
}

TEST(DepthSmoothing, OpenWaterIsGaussSeidelInIncreasingIndex) {
  // One row (nx = 5, ny = 1), q = sqrt(depth) = 1, 1, 9, 1, 1: a hole at node 2 (0-based). At k = 1: q2/q1 = 9 > 2
  // -> q1 = (1 + 9)/2 = 5. At k = 2: 5/9 and 1/9, no change. At k = 3: q2/q3 = 9 -> q3 = (9 + 1)/2 = 5. Pass 2:
  // q = 1, 5, 9, 5, 1 has no ratio above 2. So the depths become 1, 25, 81, 25, 1 in one pass of 2 changes.
  std::vector<double> depth = {1, 1, 81, 1, 1};
  auto r = scarp::smooth_depth(depth, 5, 1, scarp::SmoothingOptions{});
  EXPECT_EQ(depth, (std::vector<double>{1, 25, 81, 25, 1}));
  ASSERT_EQ(r.open_water.size(), 2u);
  EXPECT_EQ(r.open_water[0].row_adjustments, 2);
  EXPECT_EQ(r.open_water[1].adjustments(), 0);
  // A two-node shoal: node 2 sees the updated q of node 1. q = 4, 1, 1, 4: k = 1: 4/1 > 2 -> q1 = (4 + 1)/2 = 2.5;
  // k = 2: 4/1 > 2 -> q2 = (2.5 + 4)/2 = 3.25 (Jacobi would give (1 + 4)/2 = 2.5).
  depth = {16, 1, 1, 16};
  scarp::SmoothingOptions one_pass;
  one_pass.max_passes = 1;
  scarp::smooth_depth(depth, 4, 1, one_pass);
  EXPECT_EQ(depth, (std::vector<double>{16, 6.25, 3.25 * 3.25, 16}));
}

TEST(DepthSmoothing, CoastlineNeedsExactlyOneDryNeighbourAndUsesAlphaSquared) {
  // alpha = 1.5 (alpha^2 = 2.25), depmin 0.1, so -1, 0.05 and -2 are land. One row:
  //   node 1 (0.5): one dry neighbour, D = 3.0, 3/0.5 = 6 > 2.25 -> 3/2.25;
  //   node 2 (3.0): one dry neighbour (node 3), D = the updated node 1, no jump;
  //   node 4 (2.9): both neighbours dry -> untouched; node 6 (3.0): one dry neighbour, no jump.
  // No open-water change: every interior wet node has a dry neighbour.
  std::vector<double> depth = {-1.0, 0.5, 3.0, 0.05, 2.9, -2.0, 3.0, 3.0};
  scarp::SmoothingOptions o;
  o.ratio = 1.5;
  auto r = scarp::smooth_depth(depth, 8, 1, o);
  EXPECT_EQ(depth, (std::vector<double>{-1.0, 3.0 / (1.5 * 1.5), 3.0, 0.05, 2.9, -2.0, 3.0, 3.0}));
  EXPECT_EQ(r.open_water[0].adjustments(), 0);
  ASSERT_EQ(r.coastline.size(), 2u);
  EXPECT_EQ(r.coastline[0].row_adjustments, 1);
  EXPECT_EQ(r.coastline[1].adjustments(), 0);
}

TEST(DepthSmoothing, ANoOpReadjustmentDoesNotPreventConvergence) {
  // alpha = 2.1: with D = 8.93, D/(D/alpha^2) rounds to just above alpha^2, so the condition holds again in every
  // pass and sets the same value. Only changes count, so the stage converges at pass 2 with the same grid.
  const double alpha_squared = 2.1 * 2.1, D = 8.93;
  ASSERT_GT(D / (D / alpha_squared), alpha_squared);  // the rounding this test is about
  std::vector<double> depth = {-1.0, 0.5, D, D, D};
  scarp::SmoothingOptions o;
  o.ratio = 2.1;
  auto r = scarp::smooth_depth(depth, 5, 1, o);
  EXPECT_EQ(depth, (std::vector<double>{-1.0, D / alpha_squared, D, D, D}));
  ASSERT_EQ(r.coastline.size(), 2u);
  EXPECT_EQ(r.coastline[0].adjustments(), 1);
  EXPECT_TRUE(r.coastline_converged());
}

TEST(DepthSmoothing, StopsAfterTwelvePassesAndReportsNoConvergence) {
  // A 1e12 m "trench" at the (never modified) end of a row of 1 m depths: every pass carries the smoothing one
  // node further, and sqrt halves about 20 times before the ratios fall below 2.
  std::vector<double> depth(40, 1.0);
  depth.back() = 1e12;
  auto r = scarp::smooth_depth(depth, 40, 1, scarp::SmoothingOptions{});
  EXPECT_EQ(r.open_water.size(), 12u);
  EXPECT_GT(r.open_water.back().adjustments(), 0);
  EXPECT_FALSE(r.open_water_converged());
  EXPECT_TRUE(r.coastline_converged());
  EXPECT_EQ(depth.back(), 1e12);
  EXPECT_EQ(depth.front(), 1.0);
}

// ---- The command ----------------------------------------------------------------------------------------------

TEST(SmoothDepthCommand, WritesTheSmoothedGridAndKeepsEverythingElse) {
  TempDir dir("smooth");
  GridSpec spec = planted_spec();
  write_grid(dir / "planted.nc", spec);
  Outcome o = run_scarp(dir.path, "smooth-depth planted.nc " + quoted(dir / "") + " < /dev/null");
  ASSERT_EQ(o.exit_code, 0) << o.stderr_text;
  EXPECT_EQ(o.stderr_text, "");  // converged: no warning
  // Per-pass progress.
  EXPECT_NE(o.stdout_text.find("open water pass  1: 2 adjustments (2 along columns, 0 along rows)"), std::string::npos)
      << o.stdout_text;
  EXPECT_NE(o.stdout_text.find("open water pass  2: 0 adjustments"), std::string::npos) << o.stdout_text;
  EXPECT_NE(o.stdout_text.find("coastline  pass  1: 1 adjustments (0 along columns, 1 along rows)"), std::string::npos)
      << o.stdout_text;
  EXPECT_NE(o.stdout_text.find("coastline  pass  2: 0 adjustments"), std::string::npos) << o.stdout_text;
  EXPECT_NE(o.stdout_text.find("3 nodes changed"), std::string::npos) << o.stdout_text;

  NcFile f(dir / "planted_ssl.nc", NcFile::Mode::read);  // default name <stem>_ssl.nc
  ASSERT_EQ(f.ndims(), 2);
  EXPECT_EQ(f.dim_name(0), "xxx");
  EXPECT_EQ(f.dim_len(0), static_cast<size_t>(kNx));
  EXPECT_EQ(f.dim_name(1), "yyy");
  EXPECT_EQ(f.dim_len(1), static_cast<size_t>(kNy));
  ASSERT_EQ(f.nvars(), 3);
  EXPECT_EQ(f.var_name(2), "bathy");
  EXPECT_EQ(f.att_text(0, "units"), "meters");
  EXPECT_EQ(f.att_text(2, "units"), "meters");
  EXPECT_EQ(f.att_text(NC_GLOBAL, "author"), "scarp test");
  EXPECT_EQ(f.read_double(0), spec.x);
  EXPECT_EQ(f.read_double(1), spec.y);
  const std::vector<double> depth = f.read_double(2), expected = expected_grid();
  ASSERT_EQ(depth.size(), expected.size());
  for (size_t k = 0; k < depth.size(); ++k)
    EXPECT_TRUE(same_bits(depth[k], expected[k])) << "node " << k % kNx << ", " << k / kNx;
}

TEST(SmoothDepthCommand, KeepsFloatTypesAndRoundsTheNewDepthsToFloat) {
  TempDir dir("smooth");
  GridSpec spec = planted_spec();
  spec.x_type = NC_FLOAT;  // y stays double
  spec.depth_type = NC_FLOAT;
  for (double& d : spec.depth) d = static_cast<float>(d);  // what the file holds
  write_grid(dir / "planted.nc", spec);
  Outcome o = run_scarp(dir.path, "smooth-depth --quiet planted.nc . --name smooth.nc");
  ASSERT_EQ(o.exit_code, 0) << o.stderr_text;
  EXPECT_EQ(o.stdout_text, "");
  NcFile f(dir / "smooth.nc", NcFile::Mode::read);
  EXPECT_EQ(f.var_type(0), NC_FLOAT);
  EXPECT_EQ(f.var_type(1), NC_DOUBLE);
  EXPECT_EQ(f.var_type(2), NC_FLOAT);
  const std::vector<double> depth = f.read_double(2);
  // Planted spike, smoothed in double from the file's float values, rounded to float; all else identical.
  const auto d = [&](int i, int j) { return spec.depth[at(i, j)]; };
  const double q = (std::sqrt(d(kSpikeI, kSpikeJ - 1)) + std::sqrt(d(kSpikeI, kSpikeJ + 1))) / 2.0;
  EXPECT_EQ(depth[at(kSpikeI, kSpikeJ)], static_cast<double>(static_cast<float>(q * q)));
  EXPECT_EQ(depth[at(kCoastI, kCoastJ)], static_cast<double>(static_cast<float>(d(kCoastI + 1, kCoastJ) / 4.0)));
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i) {
      if ((i == kSpikeI && j == kSpikeJ) || (i == kEdgeI && j == kEdgeJ) || (i == kCoastI && j == kCoastJ)) continue;
      EXPECT_TRUE(same_bits(depth[at(i, j)], spec.depth[at(i, j)])) << "node " << i << ", " << j;
    }
}

TEST(SmoothDepthCommand, WarnsWhenAStageDidNotConverge) {
  TempDir dir("smooth");
  GridSpec g;
  g.x = linspace(0.0, 10.0, 40);
  g.y = {0.0};
  g.depth.assign(40, 1.0);
  g.depth.back() = 1e12;
  write_grid(dir / "trench.nc", g);
  Outcome o = run_scarp(dir.path, "smooth-depth trench.nc .");
  EXPECT_EQ(o.exit_code, 0) << o.stderr_text;
  EXPECT_NE(o.stdout_text.find("open water pass 12:"), std::string::npos) << o.stdout_text;
  EXPECT_EQ(o.stdout_text.find("open water pass 13:"), std::string::npos) << o.stdout_text;
  EXPECT_NE(o.stderr_text.find("scarp: warning: open-water smoothing did not converge in 12 passes"), std::string::npos)
      << o.stderr_text;
  EXPECT_TRUE(fs::exists(dir / "trench_ssl.nc"));
}

TEST(SmoothDepthCommand, RatioAndMinDepthOptions) {
  TempDir dir("smooth");
  write_grid(dir / "planted.nc", planted_spec());
  // alpha = 2.5: the coastal jump (4.5 < 6.25) stays; the spikes (ratio sqrt(30) = 5.5) are still smoothed.
  Outcome o = run_scarp(dir.path, "smooth-depth planted.nc . --ratio 2.5 --name a.nc");
  ASSERT_EQ(o.exit_code, 0) << o.stderr_text;
  NcFile f(dir / "a.nc", NcFile::Mode::read);
  const std::vector<double> depth = f.read_double(2);
  EXPECT_EQ(depth[at(kCoastI, kCoastJ)], kCoastDepth);
  EXPECT_TRUE(same_bits(depth[at(kSpikeI, kSpikeJ)], smoothed_spike(kSpikeI, kSpikeJ)));
  // depmin = 0.4: the 0.32 m shore node is land now, so its offshore neighbour is the shore node: no change.
  o = run_scarp(dir.path, "smooth-depth planted.nc . --min-depth 0.4 --name b.nc");
  ASSERT_EQ(o.exit_code, 0) << o.stderr_text;
  EXPECT_EQ(NcFile(dir / "b.nc", NcFile::Mode::read).read_double(2)[at(kCoastI, kCoastJ)], kCoastDepth);
}

TEST(SmoothDepthCommand, BadOptionsAndInputsAreClearErrors) {
  TempDir dir("smooth");
  write_grid(dir / "planted.nc", planted_spec());
  auto expect_no_output = [&] {
    for (auto& e : fs::directory_iterator(dir.path))
      EXPECT_EQ(e.path().filename().string().find("_ssl"), std::string::npos) << e.path();
  };
  expect_clean_error(run_scarp(dir.path, "smooth-depth planted.nc . --ratio 3"),
                     "smooth-depth: --ratio 3 is outside the range [1.5, 2.5]");
  expect_clean_error(run_scarp(dir.path, "smooth-depth planted.nc . --ratio 1.4"), "--ratio 1.4 is outside");
  expect_clean_error(run_scarp(dir.path, "smooth-depth planted.nc . --min-depth 0"),
                     "--min-depth 0 must be a positive depth");
  expect_clean_error(run_scarp(dir.path, "smooth-depth nothere.nc ."), "nothere.nc");
  expect_clean_error(run_scarp(dir.path, "smooth-depth planted.nc nodir/"), "output directory 'nodir/' does not exist");
  expect_clean_error(run_scarp(dir.path, "smooth-depth planted.nc . --name planted.nc"), "would overwrite the input");
  expect_no_output();

  // The same messages as scarp cliffs gives for a master grid.
  {
    NcFile f(dir / "transposed.nc", NcFile::Mode::create_classic);
    int dx = f.def_dim("xxx", 4), dy = f.def_dim("yyy", 3);
    f.def_var("xxx", NC_DOUBLE, {dx});
    f.def_var("yyy", NC_DOUBLE, {dy});
    f.def_var("bathy", NC_FLOAT, {dx, dy});
    f.enddef();
    double x[4] = {0, 1, 2, 3}, y[3] = {0, 1, 2};
    f.write_double(0, {0}, {4}, x);
    f.write_double(1, {0}, {3}, y);
  }
  expect_clean_error(run_scarp(dir.path, "smooth-depth transposed.nc ."), "depth variable 'bathy' must be stored as (yyy, xxx)");
  GridSpec bad = planted_spec();
  bad.depth[at(4, 4)] = std::nan("");
  write_grid(dir / "nan.nc", bad);
  expect_clean_error(run_scarp(dir.path, "smooth-depth nan.nc ."), "has a non-finite value at node (5, 5)");
  bad = planted_spec();
  bad.x[5] = bad.x[4];
  write_grid(dir / "flat.nc", bad);
  expect_clean_error(run_scarp(dir.path, "smooth-depth flat.nc ."), "coordinate 'xxx' is not strictly increasing");
  expect_no_output();
}
