// Nested grids in `scarp run` (docs/case-file.md, docs/scheme.md §10, §15): a tree of [[grid]] tables runs in one
// command through NestTree.
//   * Two levels, child refined 2x with nodes not on the parent's: the native run equals, bit for bit, Cliffs'
//     two-stage workflow (`scarp cliffs` for the parent writing the child's feed files, then `scarp cliffs` for
//     the child reading them), in the child's gauges and both grids' maxima; so does the case that
//     `scarp convert-cliffs --child` makes of the two parameter files.
//   * Three levels with time steps that do not divide their parents' (1 s, 0.3 s, 0.2 s, as Cliffs allows): the
//     converted case equals Cliffs' three-stage workflow, and the gauges follow the cadence rule.
//   * Three levels (a grandchild): every grid writes its files, on cadences of the same simulated interval.
//   * The errors of a nest tree: one line naming the case file and key, exit status 1, nothing written.
#include <cstring>
#include <sstream>

#include "native_support.hpp"

using namespace native_test;

namespace {

const double kCliffsFill = static_cast<double>(-1e32f);

// Depth of the test basin at (x, y), m: a beach rising to the west (dry above x ~ 1200 m) and an island
// (as tests/regression/nesting_equivalence.cpp).
double basin_depth(double x, double y) {
  double d = -6.0 + 30.0 * x / 6000.0;
  const double r = std::hypot(x - 2000.0, y - 1700.0);
  if (r < 500) d -= 10.0 * (1.0 - r / 500.0);
  return d;
}

std::vector<double> lattice(double first, double step, int n) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(first + step * k);
  return v;
}

void write_basin_grid(const fs::path& path, const std::vector<double>& x, const std::vector<double>& y) {
  GridFile g;
  g.x = x;
  g.y = y;
  for (double yy : y)
    for (double xx : x) g.depth.push_back(basin_depth(xx, yy));
  g.write(path);
}

// Counts the values where Cliffs' field (masked with -1e32) and the native one (masked with NaN) differ.
// `native_masks_more`: the native field may be NaN where Cliffs has a value (gauge u, v on dry nodes).
long differences(const std::vector<double>& cliffs, const std::vector<double>& native, bool native_masks_more = false) {
  EXPECT_EQ(cliffs.size(), native.size());
  long bad = 0;
  for (size_t k = 0; k < std::min(cliffs.size(), native.size()); ++k) {
    if (cliffs[k] == kCliffsFill)
      bad += !std::isnan(native[k]);
    else if (std::isnan(native[k]))
      bad += !native_masks_more;
    else
      bad += std::memcmp(&cliffs[k], &native[k], sizeof(double)) != 0;
  }
  return bad;
}

// A Cliffs parameter file (docs/scheme.md §2.2) with the test's physics: still_sea_threshold_m 0.001, h_min 0.1, n^2 0.0004.
std::string cliffs_params(const std::string& grid, const std::string& child, double dt, long steps, int freeze_flag,
                          long gout, const std::vector<std::pair<int, int>>& gauges) {
  std::ostringstream f;
  f << "1\n" << grid << "\n" << (child.empty() ? 0 : 1) << "\n";
  if (!child.empty()) f << child << "\n";
  f << "0.001\n0.1\n0.0004\n1\n0\n" << dt << "\n" << steps << "\n0\n" << freeze_flag << "\n100000\n1\n1\n1\n100000\n";
  f << gauges.size() << "\n";
  if (!gauges.empty()) {
    f << gout << "\n";
    for (auto [i, j] : gauges) f << i << " " << j << "\n";
  }
  return f.str();
}

// The native case of the test basin: a parent on a 100 m lattice with dt 1 s, then the given [[grid]] tables.
std::string basin_case(long steps, const std::string& more) {
  return "[run]\nsteps = " + std::to_string(steps) + R"(

[physics]
min_flow_depth_m = 0.1
manning_n_squared = 0.0004
still_sea_threshold_m = 0.001

[initial]
surface_deformation = { file = "hump_h.nc" }

[output]
directory = "native"

[[grid]]
name = "parent"
file = "parent.nc"
time_step_s = 1.0
)" + more;
}

class NativeNesting : public ScratchTest {
 protected:
  void SetUp() override {
    ScratchTest::SetUp();
    xp_ = lattice(0, 100, 61);
    yp_ = lattice(0, 100, 51);
    write_basin_grid(dir_ / "parent.nc", xp_, yp_);
    // Initial surface: a 1 m hump offshore (it splits and runs up the beach and around the island).
    write_cliffs_field(dir_ / "hump_h.nc", xp_, yp_, {0.0}, "ha", false, [](double, double x, double y) {
      return std::exp(-(std::pow(x - 3500, 2) + std::pow(y - 2000, 2)) / 2.0e5);
    });
  }
  std::vector<double> xp_, yp_;
};

// The two-level setup of the equivalence tests: a child at 50 m spacing, dt 0.5 s, nodes half-way between the
// parent's, with whole rows of gauges (the boundary, the shoreline and the island), run first as Cliffs' two-stage
// workflow into out/P_* and out/C_*. The child's gauges every 2 of its steps = every parent step, as the native
// cadence of 1 root step; the child gets the same initial surface (from srcdir, as Cliffs wants it) at its start.
class TwoLevelNest : public NativeNesting {
 protected:
  static constexpr long kParentSteps = 320;
  void SetUp() override {
    NativeNesting::SetUp();
    write_basin_grid(dir_ / "child.nc", lattice(1050, 50, 31), lattice(1030, 50, 25));
    for (int j : {1, 9, 13, 25})
      for (int i = 1; i <= 31; ++i) gauges_.emplace_back(i, j);
    write_text(dir_ / "parent_params.txt", cliffs_params("parent.nc", "child.nc", 1.0, kParentSteps, 1, 1, {}));
    write_text(dir_ / "child_params.txt", cliffs_params("child.nc", "", 0.5, 100000, 0, 2, gauges_));
    fs::create_directories(dir_ / "out");
    fs::copy_file(dir_ / "hump_h.nc", dir_ / "out/hump_h.nc");
    Outcome p = run_scarp(dir_, "cliffs --quiet out/P ./ 0 hump ./parent_params.txt");
    ASSERT_EQ(p.exit_code, 0) << p.err;
    Outcome c = run_scarp(dir_, "cliffs --quiet out/C out/ P hump ./child_params.txt");
    ASSERT_EQ(c.exit_code, 0) << c.err;
  }

  // Expects the native outputs in `native` (grids named "parent" and "child", the child's gauges in the order
  // of gauges_) to equal the two-stage workflow's, bit for bit: the child's gauge series and both grids' maxima.
  void expect_equal_to_two_stage(const fs::path& native) {
    const fs::path g = native / "child_gauges.nc";
    const std::vector<double> times = read_all(dir_ / "out/C_gages.nc", "time");
    ASSERT_GT(times.size(), 100u);
    EXPECT_EQ(read_all(g, "time"), times);
    auto cliffs = [&](const char* v) {  // (time, gauge) -> (gauge, time)
      const std::vector<double> a = read_all(dir_ / "out/C_gages.nc", v);
      std::vector<double> t(a.size());
      for (size_t r = 0; r < times.size(); ++r)
        for (size_t q = 0; q < gauges_.size(); ++q) t[q * times.size() + r] = a[r * gauges_.size() + q];
      return t;
    };
    EXPECT_EQ(differences(cliffs("gage"), read_all(g, "eta")), 0);
    EXPECT_EQ(differences(cliffs("u"), read_all(g, "u"), true), 0);
    EXPECT_EQ(differences(cliffs("v"), read_all(g, "v"), true), 0);
    for (const char* grid : {"C", "P"}) {
      const fs::path nm = native / (std::string(grid) == "C" ? "child_maxima.nc" : "parent_maxima.nc");
      const fs::path cm = dir_ / "out" / (std::string(grid) + "_maxwave.nc");
      EXPECT_EQ(differences(read_all(cm, "MaxE"), read_all(nm, "max_elevation")), 0) << grid;
      EXPECT_EQ(differences(read_all(cm, "MaxV"), read_all(nm, "max_speed")), 0) << grid;
    }
    // The wave reached the child and moved its shoreline at some gauge.
    const std::vector<double> eta = read_all(g, "eta");
    const double peak = *std::max_element(eta.begin(), eta.end(), [](double a, double b) {
      return (std::isnan(a) ? -1e9 : a) < (std::isnan(b) ? -1e9 : b);
    });
    EXPECT_GT(peak, 0.05);
    EXPECT_LT(peak, 2.0);
  }
  std::vector<std::pair<int, int>> gauges_;
};

TEST_F(TwoLevelNest, NativeCaseEqualsCliffsTwoStageWorkflowBitForBit) {
  std::string more = R"(
[[grid]]
name = "child"
parent = "parent"
file = "child.nc"
time_step_s = 0.5

[output.gauges]
every_steps = 1
)";
  for (auto [i, j] : gauges_)
    more += "\n[[gauge]]\nname = \"n" + std::to_string(i) + "_" + std::to_string(j) + "\"\ngrid = \"child\"\ni = " +
            std::to_string(i) + "\nj = " + std::to_string(j) + "\n";
  write_text(dir_ / "case.toml", basin_case(kParentSteps, more));
  Outcome n = run_scarp(dir_, "run --quiet case.toml");
  ASSERT_EQ(n.exit_code, 0) << n.err;
  EXPECT_NE(n.out.find("grid 'child' in 'parent'"), std::string::npos) << n.out;
  expect_equal_to_two_stage(dir_ / "native");
}

// `scarp convert-cliffs --child`: the two-stage workflow's parameter files become one nested case that computes
// the same numbers.
TEST_F(TwoLevelNest, ConvertedTwoStageWorkflowEqualsItBitForBit) {
  Outcome c = run_scarp(dir_, "convert-cliffs -o conv.toml --child ./child_params.txt conv/P ./ 0 hump "
                              "./parent_params.txt");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const std::string text = slurp(dir_ / "conv.toml");
  for (const char* w : {"name = \"child\"\nparent = \"parent\"", "time_step_s = 0.5\n", "[output.gauges]\nevery_steps = 1\n",
                        "name = \"child_node_31_25\"\ngrid = \"child\"", "./child_params.txt"})
    EXPECT_NE(text.find(w), std::string::npos) << w << " not in\n" << text;
  Outcome n = run_scarp(dir_, "run --quiet conv.toml");
  ASSERT_EQ(n.exit_code, 0) << n.err;
  expect_equal_to_two_stage(dir_ / "conv/P");
}

// Three levels whose time steps do not divide their parents' (as Cliffs allows, and as BP9's do): parent 1 s,
// child 0.3 s, grandchild 0.2 s on the island (0.3 / 0.2 is not 1.5 in binary). Cliffs' three-stage workflow,
// each grid recording its gauges every one of its steps, runs first into out/P_*, out/C_*, out/G_*.
class NonDividingNest : public NativeNesting {
 protected:
  void SetUp() override {
    NativeNesting::SetUp();
    write_basin_grid(dir_ / "child.nc", lattice(1050, 50, 31), lattice(1030, 50, 25));
    write_basin_grid(dir_ / "grandchild.nc", lattice(1212.5, 25, 41), lattice(1112.5, 25, 33));
    for (int i = 1; i <= 31; ++i) child_gauges_.emplace_back(i, 13);      // a row across the child
    for (int j = 1; j <= 33; ++j) grand_gauges_.emplace_back(31, j);      // a column over the island
    write_text(dir_ / "parent_params.txt", cliffs_params("parent.nc", "child.nc", 1.0, kParentSteps, 1, 1, {}));
    write_text(dir_ / "child_params.txt", cliffs_params("child.nc", "grandchild.nc", 0.3, 100000, 0, 1, child_gauges_));
    write_text(dir_ / "grandchild_params.txt", cliffs_params("grandchild.nc", "", 0.2, 100000, 0, 1, grand_gauges_));
    fs::create_directories(dir_ / "out");
    fs::copy_file(dir_ / "hump_h.nc", dir_ / "out/hump_h.nc");
    for (const char* stage : {"out/P ./ 0 hump ./parent_params.txt", "out/C out/ P hump ./child_params.txt",
                              "out/G out/ C hump ./grandchild_params.txt"}) {
      Outcome o = run_scarp(dir_, std::string("cliffs --quiet ") + stage);
      ASSERT_EQ(o.exit_code, 0) << stage << ": " << o.err;
    }
  }

  // Expects the native gauges of a grid (`native`, stations in the order of `gauges`) to be, bit for bit, Cliffs'
  // records (`cliffs`, one per step) of the same times, and to be the records the cadence rule picks: the grid's
  // start, then its first step at or past each whole second (gauges every root step of 1 s).
  void expect_gauges_equal(const fs::path& native, const fs::path& cliffs, size_t gauges) {
    const std::vector<double> tc = read_all(cliffs, "time"), tn = read_all(native, "time");
    std::vector<size_t> picked;  // the Cliffs record of each native one
    for (size_t r = 0; r < tc.size(); ++r)
      if (r == 0 || std::floor(tc[r] + 1e-9) > std::floor(tc[r - 1] + 1e-9)) picked.push_back(r);
    ASSERT_GT(picked.size(), 100u);
    ASSERT_EQ(tn.size(), picked.size()) << native;
    for (size_t k = 0; k < picked.size(); ++k) ASSERT_EQ(tn[k], tc[picked[k]]) << native << " record " << k;
    for (const auto& [cv, nv] : {std::pair<const char*, const char*>{"gage", "eta"}, {"u", "u"}, {"v", "v"}}) {
      const std::vector<double> a = read_all(cliffs, cv);  // (time, gauge)
      std::vector<double> b(tn.size() * gauges);           // the picked records as (gauge, time)
      for (size_t k = 0; k < tn.size(); ++k)
        for (size_t q = 0; q < gauges; ++q) b[q * tn.size() + k] = a[picked[k] * gauges + q];
      EXPECT_EQ(differences(b, read_all(native, nv), std::string(cv) != "gage"), 0) << native << " " << nv;
    }
  }
  static constexpr long kParentSteps = 320;
  std::vector<std::pair<int, int>> child_gauges_, grand_gauges_;
};

// `scarp convert-cliffs --child` of the three parameter files keeps their time steps, and `scarp run` of the case
// computes the three-stage workflow's numbers: every grid's maxima and the nested grids' gauges, bit for bit.
TEST_F(NonDividingNest, ConvertedCaseEqualsCliffsWorkflowBitForBit) {
  Outcome c = run_scarp(dir_, "convert-cliffs -o conv.toml --child ./grandchild_params.txt --child ./child_params.txt "
                              "conv/P ./ 0 hump ./parent_params.txt");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const std::string text = slurp(dir_ / "conv.toml");
  for (const char* w : {"time_step_s = 1\n", "time_step_s = 0.3\n", "time_step_s = 0.2\n",
                        "[output.gauges]\nevery_steps = 1\n"})
    EXPECT_NE(text.find(w), std::string::npos) << w << " not in\n" << text;
  Outcome n = run_scarp(dir_, "run --quiet conv.toml");
  ASSERT_EQ(n.exit_code, 0) << n.err;
  const fs::path native = dir_ / "conv/P";
  expect_gauges_equal(native / "child_gauges.nc", dir_ / "out/C_gages.nc", child_gauges_.size());
  expect_gauges_equal(native / "grandchild_gauges.nc", dir_ / "out/G_gages.nc", grand_gauges_.size());
  for (const auto& [cliffs, grid] : {std::pair<const char*, const char*>{"P", "parent"}, {"C", "child"},
                                     {"G", "grandchild"}}) {
    const fs::path nm = native / (std::string(grid) + "_maxima.nc");
    const fs::path cm = dir_ / "out" / (std::string(cliffs) + "_maxwave.nc");
    EXPECT_EQ(differences(read_all(cm, "MaxE"), read_all(nm, "max_elevation")), 0) << grid;
    EXPECT_EQ(differences(read_all(cm, "MaxV"), read_all(nm, "max_speed")), 0) << grid;
  }
  // The wave reached the island, and the log gives the ratios of the steps.
  const std::vector<double> eta = read_all(native / "grandchild_gauges.nc", "eta");
  double peak = 0;
  for (double e : eta) peak = std::isnan(e) ? peak : std::max(peak, e);
  EXPECT_GT(peak, 0.05);
  EXPECT_LT(peak, 2.0);
  const std::string log = slurp(native / "log.txt");
  for (const char* w : {"nested in 'parent': 3.33333 steps per parent step, 3.33333 per root step",
                        "nested in 'child': 1.5 steps per parent step, 5 per root step"})
    EXPECT_NE(log.find(w), std::string::npos) << w << " not in the log:\n" << log;
}

TEST_F(NativeNesting, ThreeLevelsWriteEveryGridsOutputsOnTheSameIntervals) {
  write_basin_grid(dir_ / "child.nc", lattice(1050, 50, 31), lattice(1030, 50, 25));
  write_basin_grid(dir_ / "grandchild.nc", lattice(1212.5, 25, 41), lattice(1112.5, 25, 33));
  // Listed out of order (the grandchild first): the case file resolves the tree. The grandchild has its own h_min.
  write_text(dir_ / "case.toml", basin_case(120, R"(
[[grid]]
name = "island"
parent = "child"
file = "grandchild.nc"
time_step_s = 0.25
min_flow_depth_m = 0.05

[[grid]]
name = "child"
parent = "parent"
file = "child.nc"
time_step_s = 0.5

[output.frames]
every_s = 20

[output.gauges]
every_steps = 2

[[gauge]]
name = "offshore"
x = 4000
y = 2000

[[gauge]]
name = "island shore"
grid = "island"
x = 1700
y = 1700
)"));
  Outcome o = run_scarp(dir_, "run --quiet case.toml");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const fs::path out = dir_ / "native";
  for (const char* f : {"parent_frames.nc", "parent_maxima.nc", "parent_gauges.nc", "child_frames.nc",
                        "child_maxima.nc", "island_frames.nc", "island_maxima.nc", "island_gauges.nc", "log.txt"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  EXPECT_FALSE(fs::exists(out / "child_gauges.nc"));
  // Frames every 20 s on every grid: at each grid's start, then at 20, 40, ... s of model time.
  for (const char* grid : {"parent", "child", "island"}) {
    const std::vector<double> t = read_all(out / (std::string(grid) + "_frames.nc"), "time");
    ASSERT_GE(t.size(), 5u) << grid;
    for (size_t k = 1; k < t.size(); ++k) EXPECT_EQ(std::fmod(t[k], 20.0), 0.0) << grid << " frame " << k;
    EXPECT_EQ(read_all(out / (std::string(grid) + "_frames.nc"), "water_volume").size(), t.size());
  }
  // Gauges every 2 root steps = 2 s, in the grandchild too (8 of its steps).
  const std::vector<double> tg = read_all(out / "island_gauges.nc", "time");
  ASSERT_GE(tg.size(), 10u);
  for (size_t k = 2; k < tg.size(); ++k) EXPECT_EQ(tg[k] - tg[k - 1], 2.0) << k;
  // The log and the summary list every grid.
  const std::string log = slurp(out / "log.txt");
  for (const char* w : {"grid 'parent'", "grid 'child'", "grid 'island'", "nested in 'child': 2 steps per parent step, "
                        "4 per root step", "h_min 0.05 m", "grid 'island' frame 1 at t ="})
    EXPECT_NE(log.find(w), std::string::npos) << w << " not in the log:\n" << log;
  for (const char* w : {"grid 'parent':", "grid 'child' in 'parent'", "grid 'island' in 'child'", "node-steps/s",
                        "120 root steps to t = 120 s"})
    EXPECT_NE(o.out.find(w), std::string::npos) << w << " not in\n" << o.out;
  std::cout << o.out;
}

// ---- Errors ---------------------------------------------------------------------------------------------

class NativeNestingErrors : public NativeNesting {
 protected:
  void SetUp() override {
    NativeNesting::SetUp();
    write_basin_grid(dir_ / "child.nc", lattice(1050, 50, 31), lattice(1030, 50, 25));
  }
  std::vector<std::string> files_here() const {
    std::vector<std::string> names;
    for (auto& e : fs::recursive_directory_iterator(dir_)) names.push_back(fs::relative(e.path(), dir_).string());
    std::sort(names.begin(), names.end());
    return names;
  }
  // Runs the basin case with `more` and expects one line "scarp: error: ..." holding every piece of `what`, exit
  // status 1, and no file added.
  void expect_clean_error(const std::string& more, const std::vector<std::string>& what) {
    write_text(dir_ / "case.toml", basin_case(10, more));
    const std::vector<std::string> before = files_here();
    const Outcome o = run_scarp(dir_, "run --quiet case.toml");
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_EQ(o.err.rfind("scarp: error: ", 0), 0u) << o.err;
    for (const auto& w : what) EXPECT_NE(o.err.find(w), std::string::npos) << "error should name '" << w << "': " << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_EQ(files_here(), before) << "the failed run left files behind";
  }
  static std::string child(const std::string& keys) {
    return "\n[[grid]]\nname = \"child\"\nfile = \"child.nc\"\n" + keys + "\n";
  }
};

TEST_F(NativeNestingErrors, ChildNotInsideItsParent) {
  write_basin_grid(dir_ / "far.nc", lattice(4000, 50, 60), lattice(1030, 50, 25));  // reaches x = 6950 > 6000
  expect_clean_error("\n[[grid]]\nname = \"far\"\nfile = \"far.nc\"\nparent = \"parent\"\ntime_step_s = 0.5\n",
                     {"case.toml:", "'grid[2].parent' = \"parent\"", "grid \"far\"", "is not inside its parent"});
}

TEST_F(NativeNestingErrors, UnknownParent) {
  expect_clean_error(child("parent = \"mother\"\ntime_step_s = 0.5"),
                     {"'grid[2].parent' = \"mother\" names no grid (the grids are \"parent\", \"child\")"});
}

TEST_F(NativeNestingErrors, TwoRoots) {
  expect_clean_error(child("time_step_s = 0.5"), {"'grid[2].parent' is missing, as on grid[1]", "one root grid"});
}

TEST_F(NativeNestingErrors, Cycle) {
  expect_clean_error(child("parent = \"child2\"\ntime_step_s = 0.5") +
                         "\n[[grid]]\nname = \"child2\"\nfile = \"child.nc\"\nparent = \"child\"\ntime_step_s = 0.5\n",
                     {"'grid[2].parent' = \"child2\": the parents form a cycle"});
}

TEST_F(NativeNestingErrors, OneDimensionalGridInANest) {
  GridFile line;
  line.x = lattice(1050, 50, 31);
  line.y = {1500};
  for (double x : line.x) line.depth.push_back(basin_depth(x, 1500));
  line.write(dir_ / "line.nc");
  expect_clean_error("\n[[grid]]\nname = \"line\"\nfile = \"line.nc\"\nparent = \"parent\"\ntime_step_s = 0.5\n",
                     {"'grid[2].parent' = \"parent\": nesting needs 2-D grids", "31 x 1 nodes"});
}

TEST_F(NativeNestingErrors, ChildInOtherCoordinates) {
  expect_clean_error(child("parent = \"parent\"\ntime_step_s = 0.5\ncoordinates = \"spherical\""),
                     {"'grid[2].parent' = \"parent\": grid \"child\" is spherical but its parent is Cartesian"});
}

TEST_F(NativeNestingErrors, GaugeInAnUnknownGrid) {
  expect_clean_error(child("parent = \"parent\"\ntime_step_s = 0.5") + "\n[[gauge]]\ngrid = \"kid\"\ni = 3\nj = 3\n",
                     {"'gauge[1].grid' = \"kid\" names no grid"});
}

TEST_F(NativeNestingErrors, UnknownKeyAndBadOverrideInAGrid) {
  expect_clean_error(child("parent = \"parent\"\ntime_step_s = 0.5\nh_min = 0.2"),
                     {"unknown key 'grid[2].h_min'", "min_flow_depth_m"});
  expect_clean_error(child("parent = \"parent\"\ntime_step_s = 0.5\nmin_flow_depth_m = 0"),
                     {"'grid[2].min_flow_depth_m' (h_min) must be > 0, found 0"});
}

// Converting a nest keeps Cliffs' time steps as they are, dividing their parents' or not (0.3 s, or 0.3333 s
// under 1 s), and the case runs.
TEST_F(NativeNestingErrors, ConvertedNestKeepsCliffsTimeSteps) {
  write_text(dir_ / "parent_params.txt", cliffs_params("parent.nc", "child.nc", 1.0, 10, 1, 1, {}));
  Outcome c;
  for (const auto& [dt, ratio] : {std::pair<std::string, std::string>{"0.3", "3.33333"}, {"0.3333", "3.0003"}}) {
    write_text(dir_ / "child_params.txt", cliffs_params("child.nc", "", std::stod(dt), 100, 0, 1, {}));
    c = run_scarp(dir_, "convert-cliffs -o conv.toml --child child_params.txt conv/P ./ 0 hump parent_params.txt");
    ASSERT_EQ(c.exit_code, 0) << c.err;
    const std::string text = slurp(dir_ / "conv.toml");
    EXPECT_NE(text.find("time_step_s = " + dt + "\n"), std::string::npos) << text;
    EXPECT_EQ(text.find("# time step"), std::string::npos) << text;
    EXPECT_EQ(text.find("# feed:"), std::string::npos) << text;
    Outcome n = run_scarp(dir_, "run --quiet conv.toml");
    ASSERT_EQ(n.exit_code, 0) << n.err;
    EXPECT_NE(n.out.find("dt = " + dt + " s"), std::string::npos) << n.out;
    const std::string log = slurp(dir_ / "conv/P/log.txt");
    EXPECT_NE(log.find("nested in 'parent': " + ratio + " steps per parent step, " + ratio + " per root step"),
              std::string::npos) << log;
    fs::remove_all(dir_ / "conv");
  }
  // A parent feeding its child every 4 steps (bndout): the case feeds every step, and says so.
  std::string sparse = cliffs_params("parent.nc", "child.nc", 1.0, 10, 1, 1, {});
  const size_t bnd = sparse.find("\n100000\n1\n1\n1\n100000\n");  // seaout, lonsub, latsub, bndout, maxout
  ASSERT_NE(bnd, std::string::npos);
  sparse.replace(bnd + 12, 1, "4");
  write_text(dir_ / "parent_params.txt", sparse);
  c = run_scarp(dir_, "convert-cliffs -o conv.toml --child child_params.txt conv/P ./ 0 hump parent_params.txt");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(slurp(dir_ / "conv.toml").find("# feed: Cliffs' parent writes it every 4 of its steps"), std::string::npos);
}

// The errors of converting a nest: one line naming the parameter file, exit status 1, no case file.
TEST_F(NativeNestingErrors, ConvertingANestNeedsEveryNestedGridsParameters) {
  write_text(dir_ / "parent_params.txt", cliffs_params("parent.nc", "child.nc", 1.0, 10, 1, 1, {}));
  write_text(dir_ / "child_params.txt", cliffs_params("child.nc", "", 0.5, 100, 0, 1, {}));
  write_basin_grid(dir_ / "other.nc", lattice(1050, 50, 31), lattice(1030, 50, 25));
  write_text(dir_ / "other_params.txt", cliffs_params("other.nc", "", 0.5, 100, 0, 1, {}));
  std::string quake = cliffs_params("child.nc", "", 0.5, 100, 0, 1, {});
  quake.replace(quake.find("\n100\n0\n") + 5, 1, "1");  // the deformation flag after the step count
  write_text(dir_ / "quake_params.txt", quake);
  // a child that lists a grandchild whose parameter file is not given
  write_text(dir_ / "mid_params.txt", cliffs_params("child.nc", "grand.nc", 0.5, 100, 0, 1, {}));
  const struct {
    const char* children;
    std::vector<std::string> what;
    const char* after = "";  // arguments after the Cliffs run's
  } cases[] = {
      {"", {"parent_params.txt: 1 nested grid(s): give the parameter file of each nested grid", "--child"}},
      {"--child child_params.txt --child other_params.txt",
       {"other_params.txt: its grid other.nc is not among the nested grids of parent_params.txt"}},
      {"--child quake_params.txt", {"quake_params.txt: deformation flag 1 differs from the root's (0"}},
      {"--child mid_params.txt", {"mid_params.txt: nested grid grand.nc has no parameter file", "--child PARAMFILE"}},
      {"--child child_params.txt --child ./child_params.txt", {"./child_params.txt: given twice with --child"}},
      {"", {"'--child' among the arguments of the Cliffs run", "go before OUTDIR/CASETITLE"}, " --child child_params.txt"},
  };
  for (const auto& k : cases) {
    const Outcome o = run_scarp(dir_, std::string("convert-cliffs -o conv.toml ") + k.children +
                                          " conv/P ./ 0 hump parent_params.txt" + k.after);
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    for (const auto& w : k.what) EXPECT_NE(o.err.find(w), std::string::npos) << "error should name '" << w << "': " << o.err;
    EXPECT_FALSE(fs::exists(dir_ / "conv.toml")) << k.children;
  }
}

TEST_F(NativeNestingErrors, GaugeOutsideItsGrid) {
  expect_clean_error(child("parent = \"parent\"\ntime_step_s = 0.5") +
                         "\n[[gauge]]\ngrid = \"child\"\nx = 4000\ny = 1500\n",
                     {"'gauge[1].x' = 4000 is outside the grid"});
}

}  // namespace
