// [boundary] side kinds and boundary input read by name (docs/case-file.md [boundary]): a "wall" side reflects exactly
// as a land wall does (the same case both ways, every output bit for bit), input files with their dimensions in
// another order give identical runs, errors name the side's own line; and the stability diagnostics ([run]
// check_every_steps): the peak Courant number of a planted fast flow, the warning above 1.
#include <cstring>

#include <fmt/format.h>

#include "native_support.hpp"

using namespace native_test;

namespace {

// Every variable of every output file of `a` has the same bits in `b`, except the variables in `skip`.
void expect_same_outputs(const fs::path& a, const fs::path& b, const std::vector<std::string>& skip = {}) {
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(a)) {
    if (entry.path().extension() != ".nc") continue;
    ++files;
    NcFile fa(entry.path().string(), NcFile::Mode::read), fb((b / entry.path().filename()).string(), NcFile::Mode::read);
    ASSERT_EQ(fa.nvars(), fb.nvars()) << entry.path();
    for (int v = 0; v < fa.nvars(); ++v) {
      const std::string name = fa.var_name(v);
      if (fa.var_type(v) == NC_STRING || fa.var_type(v) == NC_CHAR) continue;
      if (std::find(skip.begin(), skip.end(), name) != skip.end()) continue;
      const std::vector<double> va = fa.read_double(v), vb = fb.read_double(fb.find_var(name));
      ASSERT_EQ(va.size(), vb.size()) << entry.path().filename() << " " << name;
      EXPECT_EQ(std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)), 0)
          << entry.path().filename() << " variable " << name << " differs";
    }
  }
  EXPECT_GE(files, 2u);
}

std::vector<double> range(int n, double step) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(k * step);
  return v;
}

class BoundaryKinds : public ScratchTest {
 protected:
  // A flat basin 1 m deep, nx x ny nodes 1 m apart; `depth_at(i, j, d)` may change a node's depth.
  void write_grid(int nx, int ny, const std::function<double(int, int)>& depth) {
    GridFile g;
    g.x = range(nx, 1.0);
    g.y = range(ny, 1.0);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) g.depth.push_back(depth(i, j));
    g.write(dir_ / "grid.nc");
  }
  // A Gaussian hump of 5 cm at (x0, y0), 4 m wide, on the grid's lattice.
  void write_hump(int nx, int ny, double x0, double y0) {
    write_cliffs_field(dir_ / "hump.nc", range(nx, 1.0), range(ny, 1.0), {0.0}, "eta", false,
                       [&](double, double x, double y) {
                         return 0.05 * std::exp(-((x - x0) * (x - x0) + (y - y0) * (y - y0)) / 16.0);
                       });
  }
  Outcome run(const std::string& name, const std::string& grid_keys, const std::string& boundary,
              const std::string& more = "") {
    write_text(dir_ / (name + ".toml"), R"([run]
steps = 300
[physics]
min_flow_depth_m = 0.001
[[grid]]
name = "basin"
file = "grid.nc"
time_step_s = 0.1
)" + grid_keys + R"(
[initial]
surface_deformation = { file = "hump.nc" }
)" + boundary + R"(
[output]
directory = ")" + name + R"("
[output.frames]
every_steps = 10
[[gauge]]
i = 3
j = 1
)" + more);
    return run_scarp(dir_, "run --quiet " + name + ".toml");
  }
};

// A flume of 60 nodes: its east end a "wall" side, or the same last node made a wall by walls_at_depth_m (land at
// -1 m), or made high land (5 m) in inundation mode. The wave goes both ways from x = 40 m and is reflected at the
// east end; the west end is open.
TEST_F(BoundaryKinds, WallSideReflectsExactlyAsALandWallIn1D) {
  write_hump(60, 1, 40, 0);
  write_grid(60, 1, [](int, int) { return 1.0; });
  ASSERT_EQ(run("wall_side", "", "[boundary]\neast = \"wall\"").exit_code, 0);
  ASSERT_EQ(run("open_side", "", "[boundary]\neast = \"open\"").exit_code, 0);
  write_grid(60, 1, [](int i, int) { return i == 59 ? -1.0 : 1.0; });
  const Outcome walls = run("land_wall", "walls_at_depth_m = 0", "");
  ASSERT_EQ(walls.exit_code, 0) << walls.err;
  write_grid(60, 1, [](int i, int) { return i == 59 ? -5.0 : 1.0; });
  ASSERT_EQ(run("high_land", "", "").exit_code, 0);

  expect_same_outputs(dir_ / "wall_side", dir_ / "land_wall");
  // Inundation mode: the same water everywhere; only the depth written for the land node differs (-5 m, not -999).
  expect_same_outputs(dir_ / "wall_side", dir_ / "high_land", {"depth"});
  // It reflects: next to the wall the crest doubles (2 x 2.5 cm), where an open end lets it out (about 2.5 cm).
  const double at_wall = read_all(dir_ / "wall_side/basin_maxima.nc", "max_elevation")[58];
  const double at_open = read_all(dir_ / "open_side/basin_maxima.nc", "max_elevation")[58];
  std::printf("max elevation next to the east end: wall %.5f m, open %.5f m\n", at_wall, at_open);
  EXPECT_GT(at_wall, 1.6 * at_open);
  EXPECT_GT(at_wall, 0.04);
  EXPECT_TRUE(std::isnan(read_all(dir_ / "wall_side/basin_maxima.nc", "max_elevation")[59]));  // the wall node
  EXPECT_NE(slurp(dir_ / "wall_side/log.txt").find("boundary east: wall\n"), std::string::npos);
}

// [output.runup]: a region limits where the summary's runup is looked for, and says so; at = "walls" takes the
// water next to a wall; with no wall node, there is none.
TEST_F(BoundaryKinds, RunupInARegionAndAtWalls) {
  write_hump(60, 1, 40, 0);
  write_grid(60, 1, [](int, int) { return 1.0; });
  const Outcome r = run("region", "", "[boundary]\neast = \"wall\"", "[output.runup]\nx_min = 10\nx_max = 30\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<double> maxe = read_all(dir_ / "region/basin_maxima.nc", "max_elevation");
  size_t best = 10;
  for (size_t i = 10; i <= 30; ++i)
    if (maxe[i] > maxe[best]) best = i;
  const std::string line = fmt::format("max runup {:.4f} m at x = {} m, y = 0 m (no land was flooded: highest water level "
                                       "in x 10 .. 30, y -inf .. inf)",
                                       maxe[best], best);
  EXPECT_NE(r.out.find(line), std::string::npos) << line << " not in\n" << r.out;
  const Outcome w = run("walls", "", "[boundary]\neast = \"wall\"", "[output.runup]\nat = \"walls\"\n");
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_NE(w.out.find(fmt::format("max runup {:.4f} m at x = 58 m, y = 0 m (highest water at a wall)",
                                   read_all(dir_ / "walls/basin_maxima.nc", "max_elevation")[58])),
            std::string::npos)
      << w.out;
  const Outcome none = run("none", "", "[boundary]\neast = \"open\"", "[output.runup]\nat = \"walls\"\n");
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_NE(none.out.find("max runup: no node ever wet there"), std::string::npos) << none.out;
}

// A 2-D basin 30 x 20: north and east sides walls, or the same row and column land walls by walls_at_depth_m.
TEST_F(BoundaryKinds, WallSidesReflectExactlyAsLandWallsIn2D) {
  write_hump(30, 20, 22, 13);
  write_grid(30, 20, [](int, int) { return 1.0; });
  ASSERT_EQ(run("wall_side", "", "[boundary]\nnorth = \"wall\"\neast = \"wall\"\nwest = \"open\"").exit_code, 0);
  write_grid(30, 20, [](int i, int j) { return i == 29 || j == 19 ? -1.0 : 1.0; });
  ASSERT_EQ(run("land_wall", "walls_at_depth_m = 0", "").exit_code, 0);
  expect_same_outputs(dir_ / "wall_side", dir_ / "land_wall");
}

// The same run from input files whose dimensions are defined and used in another order: the boundary file as
// vals(pnt, tim, uvq) with dimensions defined tim, uvq, pnt, the initial field as eta(x, y, time) with dimensions
// defined time, x, y: every output bit for bit the same as from the CF / Cliffs order.
TEST_F(BoundaryKinds, PermutedDimensionOrderGivesIdenticalRuns) {
  const int nx = 30, ny = 12;
  write_grid(nx, ny, [](int, int) { return 1.0; });
  const std::vector<double> times = {0.0, 5.0, 10.0, 40.0};
  auto forcing = [](double t, int c, int p) { return c == 2 ? 0.02 * std::sin(0.3 * t) * (1 + 0.01 * p) : c == 0 ? 0.01 * t : 0.0; };
  write_boundary_side(dir_ / "west.nc", ny, times, forcing);
  write_hump(nx, ny, 15, 6);
  {  // the permuted boundary file
    NcFile f((dir_ / "west_permuted.nc").string(), NcFile::Mode::create_classic);
    const int dt = f.def_dim("tim", times.size()), dc = f.def_dim("uvq", 3), dp = f.def_dim("pnt", ny);
    const int vt = f.def_var("time", NC_DOUBLE, {dt}), vv = f.def_var("vals", NC_DOUBLE, {dp, dt, dc});
    f.enddef();
    std::vector<double> d;
    for (int p = 0; p < ny; ++p)
      for (double t : times)
        for (int c = 0; c < 3; ++c) d.push_back(forcing(t, c, p));
    f.write_double(vt, {0}, {times.size()}, times.data());
    f.write_double(vv, {0, 0, 0}, {static_cast<size_t>(ny), times.size(), 3}, d.data());
  }
  {  // the permuted initial field, the hump of write_hump
    const NcFile src((dir_ / "hump.nc").string(), NcFile::Mode::read);
    const std::vector<double> eta = src.read_double(src.find_var("eta"));  // (time, y, x)
    NcFile f((dir_ / "hump_permuted.nc").string(), NcFile::Mode::create_classic);
    const int dt = f.def_dim("time", 1), dx = f.def_dim("x", nx), dy = f.def_dim("y", ny);
    const int vx = f.def_var("x", NC_DOUBLE, {dx}), vy = f.def_var("y", NC_DOUBLE, {dy});
    const int vt = f.def_var("time", NC_DOUBLE, {dt}), ve = f.def_var("eta", NC_DOUBLE, {dx, dy, dt});
    f.put_att(vx, "units", "m");
    f.put_att(vy, "units", "m");
    f.put_att(vt, "units", "seconds since 2000-01-01");
    f.enddef();
    const std::vector<double> xs = range(nx, 1.0), ys = range(ny, 1.0), t0 = {0.0};
    std::vector<double> d;
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) d.push_back(eta[static_cast<size_t>(j * nx + i)]);
    f.write_double(vx, {0}, {xs.size()}, xs.data());
    f.write_double(vy, {0}, {ys.size()}, ys.data());
    f.write_double(vt, {0}, {1}, t0.data());
    f.write_double(ve, {0, 0, 0}, {static_cast<size_t>(nx), static_cast<size_t>(ny), 1}, d.data());
  }
  const Outcome a = run("standard", "", "[boundary]\nwest = \"west.nc\"");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  fs::rename(dir_ / "hump.nc", dir_ / "hump_standard.nc");
  fs::copy_file(dir_ / "hump_permuted.nc", dir_ / "hump.nc");
  const Outcome b = run("permuted", "", "[boundary]\nwest = \"west_permuted.nc\"");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  expect_same_outputs(dir_ / "standard", dir_ / "permuted");
  // And the run was forced: the west inflow raised the water there.
  EXPECT_GT(read_all(dir_ / "standard/basin_maxima.nc", "max_elevation")[static_cast<size_t>(6 * nx + 1)], 0.01);
}

// A boundary error names the side's own line ("west = ..."), not the [boundary] header.
TEST_F(BoundaryKinds, BoundaryErrorsNameTheSidesLine) {
  write_grid(30, 12, [](int, int) { return 1.0; });
  write_hump(30, 12, 15, 6);
  write_boundary_side(dir_ / "west.nc", 11, {0.0, 10.0}, [](double, int, int) { return 0.01; });  // 11 points, not 12
  const Outcome o = run("bad", "", "[boundary]\neast = \"wall\"\nwest = \"west.nc\"");
  EXPECT_EQ(o.exit_code, 1);
  // The case's lines: 1 [run] ... 12 [boundary], 13 east, 14 west.
  EXPECT_NE(o.err.find("scarp: error: bad.toml:14: 'boundary.west' west.nc: dimension 'pnt' is 11 but the grid side has 12 "
                       "nodes"),
            std::string::npos)
      << o.err;
  write_grid(30, 1, [](int, int) { return 1.0; });
  write_hump(30, 1, 15, 0);
  const Outcome w = run("unswept", "", "[boundary]\nsouth = \"wall\"");
  EXPECT_EQ(w.exit_code, 1);
  EXPECT_NE(w.err.find("unswept.toml:13: 'boundary.south' is given, but the grid (30 x 1 nodes) has no sweep across "
                       "that side: it can only be \"open\""),
            std::string::npos)
      << w.err;
  EXPECT_FALSE(fs::exists(dir_ / "unswept"));
}

// A planted fast flow: 6 m/s at one node of 1 m of still water (c = 3.1305 m/s), dt / dx = 0.1 s/m: the monitor's
// first sample (the start) finds Courant number (6 + 3.1305) x 0.1 = 0.913 there, the largest of the run.
TEST_F(BoundaryKinds, CourantMonitorReportsAPlantedFastFlow) {
  write_grid(60, 1, [](int, int) { return 1.0; });
  write_hump(60, 1, 40, 0);
  write_cliffs_field(dir_ / "u.nc", range(60, 1.0), {0.0}, {0.0}, "u", false,
                     [](double, double x, double) { return x == 30 ? 6.0 : 0.0; });
  const Outcome o = run("fast", "", "", "[initial.u_velocity]\nfile = \"u.nc\"\n");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const double expected = (6.0 + std::sqrt(static_cast<double>(9.8f))) * 0.1;
  const std::string line = fmt::format("peak Courant number {:.3g} at t = 0 s at node (31, 1) (x = 30, y = 0)", expected);
  EXPECT_NE(o.out.find(line), std::string::npos) << line << " not in\n" << o.out;
  EXPECT_NE(slurp(dir_ / "fast/log.txt").find(line), std::string::npos);
  EXPECT_EQ(o.err, "");  // below 1: no warning
}

// A dam break whose start passes the Courant check (0.9 on the deep side) but whose flow then exceeds 1: the
// warning comes at once, on stderr and in the log, and the peak is above 1.
TEST_F(BoundaryKinds, CourantAboveOneDuringTheRunIsAWarning) {
  write_grid(200, 1, [](int, int) { return 1.0; });
  write_cliffs_field(dir_ / "hump.nc", range(200, 1.0), {0.0}, {0.0}, "eta", false,
                     [](double, double x, double) { return x < 100 ? 2.0 : 0.0; });
  const double c_deep = std::sqrt(static_cast<double>(9.8f) * 3.0);
  const std::string dt = fmt::format("{:.6f}", 0.9 / c_deep);
  std::string text = R"([run]
steps = 100
check_every_steps = 1
[physics]
min_flow_depth_m = 0.001
[[grid]]
name = "basin"
file = "grid.nc"
time_step_s = DT
[initial]
surface_deformation = { file = "hump.nc" }
[output]
directory = "dam"
)";
  text.replace(text.find("DT"), 2, dt);
  write_text(dir_ / "dam.toml", text);
  const Outcome o = run_scarp(dir_, "run --quiet dam.toml");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(o.err.rfind("scarp: warning: grid 'basin': Courant number 1.", 0), 0u) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;  // once
  EXPECT_NE(slurp(dir_ / "dam/log.txt").find("warning: grid 'basin': Courant number 1."), std::string::npos);
  EXPECT_NE(o.out.find("peak Courant number 1."), std::string::npos) << o.out;
}

}  // namespace
