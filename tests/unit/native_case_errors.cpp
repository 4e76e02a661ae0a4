// Bad input to `scarp run` gives one clear error line naming the file and the field (the case file with the line
// and key, and the NetCDF file with its variable where one is involved), exit status 1, and leaves no output
// behind: not the output directory, not a temporary file. One test per kind of bad input.
#include "../regression/native_support.hpp"

using namespace native_test;

namespace {

// A valid case on Cliffs' slope-beach inputs, short, with a gauge by coordinates.
const std::string kGoodCase = slope_beach_case(20, R"(
[output]
directory = "out"

[[gauge]]
x = 0.25
)");

class NativeErrors : public ScratchTest {
 protected:
  void SetUp() override {
    ScratchTest::SetUp();
    copy_slope_beach_inputs(dir_);
    write_case(kGoodCase);
  }
  void write_case(const std::string& text) { write_text(dir_ / "case.toml", text); }
  // The good case with `from` replaced by `to` (which must be there).
  void edit_case(const std::string& from, const std::string& to) {
    std::string text = kGoodCase;
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    write_case(text.replace(at, from.size(), to));
  }
  std::vector<std::string> files_here() const {
    std::vector<std::string> names;
    for (auto& e : fs::recursive_directory_iterator(dir_)) names.push_back(fs::relative(e.path(), dir_).string());
    std::sort(names.begin(), names.end());
    return names;
  }
  Outcome run(const std::string& args = "run --quiet case.toml") {
    before_ = files_here();
    return run_scarp(dir_, args);
  }
  // One line "scarp: error: ..." holding every piece of `what`, exit status 1, and no file added.
  void expect_clean_error(const Outcome& o, const std::vector<std::string>& what) {
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_EQ(o.err.rfind("scarp: error: ", 0), 0u) << o.err;
    for (const auto& w : what) EXPECT_NE(o.err.find(w), std::string::npos) << "error should name '" << w << "': " << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_EQ(files_here(), before_) << "the failed run left files behind";
  }
  // A grid file "grid.nc" in Cliffs' layout on 4 x 1 nodes with the given depths.
  void small_grid(const std::vector<double>& x, const std::vector<double>& depth) {
    GridFile g;
    g.x = x;
    g.y = {0};
    g.depth = depth;
    g.write(dir_ / "grid.nc");
    edit_case("file = \"slpbeach1D.nc\"", "file = \"grid.nc\"");
  }
  std::vector<std::string> before_;
};

TEST_F(NativeErrors, GoodCaseRunsAndLeavesOnlyFinishedOutputs) {
  Outcome o = run();
  ASSERT_EQ(o.exit_code, 0) << o.err;
  for (const char* f : {"out/log.txt", "out/slpbeach1D_frames.nc", "out/slpbeach1D_maxima.nc", "out/slpbeach1D_gauges.nc"})
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  for (auto& e : fs::directory_iterator(dir_ / "out")) EXPECT_NE(e.path().extension(), ".part") << e.path();
  EXPECT_NE(o.out.find("outputs in out/"), std::string::npos) << o.out;
}

TEST_F(NativeErrors, MissingCaseFile) {
  expect_clean_error(run("run --quiet nothere.toml"), {"nothere.toml", "cannot find the case file"});
}

TEST_F(NativeErrors, BadToml) {
  edit_case("steps = 20", "steps = = 20");
  expect_clean_error(run(), {"case.toml:2:", "bad TOML"});
}

TEST_F(NativeErrors, UnknownKey) {
  edit_case("steps = 20", "steps = 20\nstepz = 3");
  expect_clean_error(run(), {"case.toml:3:", "unknown key 'run.stepz'", "steps"});
}

TEST_F(NativeErrors, UnknownTable) {
  write_case(kGoodCase + "\n[outptu]\ndirectory = \"x\"\n");
  expect_clean_error(run(), {"case.toml:", "unknown key 'outptu'"});
}

TEST_F(NativeErrors, WrongType) {
  edit_case("time_step_s = 0.03", "time_step_s = \"0.03\"");
  expect_clean_error(run(), {"case.toml:9:", "'grid[1].time_step_s' must be a number, found a string"});
}

TEST_F(NativeErrors, WrongTypeOfArray) {
  write_case(kGoodCase + "\n[output.frames]\nvariables = \"eta\"\n");
  expect_clean_error(run(), {"'output.frames.variables' must be an array of strings, found a string"});
}

TEST_F(NativeErrors, UnknownFrameVariable) {
  write_case(kGoodCase + "\n[output.frames]\nvariables = [\"eta\", \"h\"]\n");
  expect_clean_error(run(), {"'output.frames.variables'", "found \"h\""});
}

TEST_F(NativeErrors, MissingRequiredKey) {
  edit_case("min_flow_depth_m = 0.003", "");
  expect_clean_error(run(), {"case.toml", "'physics.min_flow_depth_m' is missing"});
}

TEST_F(NativeErrors, HminNotPositive) {
  edit_case("min_flow_depth_m = 0.003", "min_flow_depth_m = 0");
  expect_clean_error(run(), {"case.toml:5:", "'physics.min_flow_depth_m' (h_min) must be > 0"});
}

TEST_F(NativeErrors, CadenceBelowOne) {
  write_case(kGoodCase + "\n[output.frames]\nevery_steps = 0\n");
  expect_clean_error(run(), {"'output.frames.every_steps' must be >= 1"});
}

TEST_F(NativeErrors, CadenceNotAWholeNumberOfSteps) {
  write_case(kGoodCase + "\n[output.gauges]\nevery_s = 0.05\n");
  expect_clean_error(run(), {"'output.gauges.every_s'", "not a whole number of time steps of 0.03 s"});
}

TEST_F(NativeErrors, StepsAndDurationBothGiven) {
  edit_case("steps = 20", "steps = 20\nduration_s = 1");
  expect_clean_error(run(), {"'run.duration_s' and 'steps' are both given"});
}

TEST_F(NativeErrors, CheckpointCadences) {
  edit_case("steps = 20", "steps = 20\ncheckpoint_every_steps = 0");
  expect_clean_error(run(), {"'run.checkpoint_every_steps' must be >= 1, found 0"});
  edit_case("steps = 20", "steps = 20\ncheckpoint_every_s = -2");
  expect_clean_error(run(), {"'run.checkpoint_every_s' must be > 0 (seconds of wall time), found -2"});
}

// Nesting needs 2-D grids (tests/regression/native_nesting.cpp has the other errors of a nest tree).
TEST_F(NativeErrors, NestedGridInAOneDimensionalRoot) {
  fs::copy_file(dir_ / "slpbeach1D.nc", dir_ / "child.nc");
  write_case(kGoodCase + "\n[[grid]]\nfile = \"child.nc\"\nparent = \"slpbeach1D\"\ntime_step_s = 0.01\n");
  expect_clean_error(run(), {"'grid[2].parent' = \"slpbeach1D\": nesting needs 2-D grids"});
}

TEST_F(NativeErrors, MissingGridFile) {
  edit_case("file = \"slpbeach1D.nc\"", "file = \"nogrid.nc\"");
  expect_clean_error(run(), {"case.toml:8: 'grid[1].file'", "nogrid.nc: cannot find the file"});
}

TEST_F(NativeErrors, UnreadableNetcdf) {
  write_text(dir_ / "grid.nc", "this is not a NetCDF file\n");
  edit_case("file = \"slpbeach1D.nc\"", "file = \"grid.nc\"");
  expect_clean_error(run(), {"'grid[1].file'", "grid.nc: cannot open for reading"});
}

TEST_F(NativeErrors, TruncatedNetcdf) {
  const std::string bytes = slurp(dir_ / "slpbeach1D.nc");
  std::ofstream(dir_ / "slpbeach1D.nc", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect_clean_error(run(), {"'grid[1].file'", "slpbeach1D.nc"});
}

TEST_F(NativeErrors, WrongDepthVariableName) {
  edit_case("time_step_s = 0.03", "time_step_s = 0.03\ndepth_variable = \"nosuch\"");
  expect_clean_error(run(), {"'grid[1].depth_variable' = \"nosuch\": no such variable", "xxx, yyy, bathy",
                             "slpbeach1D.nc"});
}

TEST_F(NativeErrors, DepthVariableNotFound) {
  GridFile g;
  g.x = {0, 1, 2, 3};
  g.y = {0};
  g.depth = {1, 1, 1, 1};
  g.depth_name = "foo";
  g.write(dir_ / "grid.nc");
  edit_case("file = \"slpbeach1D.nc\"", "file = \"grid.nc\"");
  expect_clean_error(run(), {"grid.nc: cannot tell which variable is the depth", "'grid[1].depth_variable'", "foo"});
}

TEST_F(NativeErrors, DepthStoredInTheWrongOrder) {
  GridFile g;
  g.x = {0, 1, 2, 3};
  g.y = {0, 1, 2};
  g.depth.assign(12, 1.0);
  g.stored_x_first = true;  // depth(xxx, yyy)
  g.write(dir_ / "grid.nc");
  edit_case("file = \"slpbeach1D.nc\"", "file = \"grid.nc\"");
  expect_clean_error(run(), {"'grid[1].file'", "grid.nc: depth variable 'bathy' must be stored as (y, x); it is "
                             "stored as (xxx, yyy)"});
}

TEST_F(NativeErrors, DepthWithThreeDimensions) {
  write_cliffs_field(dir_ / "grid.nc", {0, 1, 2, 3}, {0}, {0}, "bathy", false, [](double, double, double) { return 1.0; });
  edit_case("file = \"slpbeach1D.nc\"", "file = \"grid.nc\"");
  expect_clean_error(run(), {"grid.nc: depth variable 'bathy' must have 2 dimensions (y, x); it has 3"});
}

TEST_F(NativeErrors, NonMonotonicCoordinates) {
  small_grid({0, 1, 1, 3}, {1, 1, 1, 1});
  expect_clean_error(run(), {"'grid[1].file'", "grid.nc: coordinate 'xxx' is not strictly increasing (values 2 and 3"});
}

TEST_F(NativeErrors, NaNInDepth) {
  small_grid({0, 1, 2, 3}, {1, NAN, 1, 1});
  expect_clean_error(run(), {"grid.nc: depth variable 'bathy' has a non-finite value (nan) at node (2, 1)"});
}

TEST_F(NativeErrors, DeclaredFillValueInDepth) {
  GridFile g;
  g.x = {0, 1, 2, 3};
  g.y = {0};
  g.depth = {-1, -1, -9999, -1};
  g.depth_name = "elevation";
  g.fill_attribute = "_FillValue";
  g.fill_value = -9999;
  g.write(dir_ / "grid.nc");
  edit_case("file = \"slpbeach1D.nc\"", "file = \"grid.nc\"");
  expect_clean_error(run(), {"'grid[1].file'", "grid.nc: depth variable 'elevation' has a fill value (-9999) at node (3, 1)"});
}

TEST_F(NativeErrors, CliffsFillMarkerInDepth) {
  small_grid({0, 1, 2, 3}, {1, 1, 1, static_cast<double>(-1e32f)});
  expect_clean_error(run(), {"grid.nc: depth variable 'bathy' has a fill value (-1e+32) at node (4, 1)"});
}

TEST_F(NativeErrors, CourantNumberAboveOne) {
  edit_case("time_step_s = 0.03", "time_step_s = 0.5");
  expect_clean_error(run(), {"case.toml:9: 'grid[1].time_step_s' 0.5 s gives Courant number", "> 1 at wet node",
                             "slpbeach1D.nc"});
}

TEST_F(NativeErrors, GaugeOutsideTheGrid) {
  edit_case("x = 0.25", "x = 100");
  expect_clean_error(run(), {"case.toml:19: 'gauge[1].x' = 100 is outside the grid (x from -30.14"});
}

TEST_F(NativeErrors, MissingSourceFile) {
  edit_case("solitary.0185_h.nc", "nothere_h.nc");
  expect_clean_error(run(), {"case.toml:12: 'initial.surface_deformation.file'", "nothere_h.nc: cannot find the file"});
}

TEST_F(NativeErrors, WrongSourceVariableName) {
  edit_case("{ file = \"solitary.0185_h.nc\" }", "{ file = \"solitary.0185_h.nc\", variable = \"eta\" }");
  expect_clean_error(run(), {"'initial.surface_deformation.variable' = \"eta\": no such variable", "ha"});
}

TEST_F(NativeErrors, NoInputOfAnyKind) {
  edit_case("[initial]\nsurface_deformation = { file = \"solitary.0185_h.nc\" }\nu_velocity = { file = \"solitary.0185_u.nc\" }\n", "");
  expect_clean_error(run(), {"case.toml: the case has no input"});
}

TEST_F(NativeErrors, BothDeformations) {
  edit_case("u_velocity =", "bottom_deformation = { file = \"solitary.0185_h.nc\" }\nu_velocity =");
  expect_clean_error(run(), {"'initial.bottom_deformation' and 'initial.surface_deformation' are both given"});
}

// A side left out of [boundary] is "open" (still water outside); an empty value is an error on its own line.
TEST_F(NativeErrors, BoundarySideEmpty) {
  write_boundary_side(dir_ / "west.nc", 1, {0, 1, 2}, [](double t, int c, int) { return c == 2 ? 0.01 * t : 0.0; });
  write_case(kGoodCase + "\n[boundary]\nwest = \"west.nc\"\neast = \"\"\n");
  expect_clean_error(run(), {"case.toml:23: 'boundary.east' is empty: give \"open\", \"wall\" or a boundary file"});
}

// Walls and open sides force nothing: without other input the case has none.
TEST_F(NativeErrors, BoundaryOfWallsIsNoInput) {
  write_case("[run]\nsteps = 2\n[physics]\nmin_flow_depth_m = 0.003\n[[grid]]\nfile = \"slpbeach1D.nc\"\n"
             "time_step_s = 0.03\n[boundary]\neast = \"wall\"\n");
  expect_clean_error(run(), {"case.toml: the case has no input"});
}

// [[gauge]] observations (for scarp plot): the file must be there, the columns 1-based, the keys known.
TEST_F(NativeErrors, GaugeObservations) {
  edit_case("x = 0.25", "x = 0.25\nobservations = { file = \"nosuch.csv\" }");
  expect_clean_error(run(), {"case.toml:", "'gauge[1].observations.file' = \"nosuch.csv\": cannot find the file"});
  write_text(dir_ / "obs.csv", "0,0\n1,0.01\n");
  edit_case("x = 0.25", "x = 0.25\nobservations = { file = \"obs.csv\", time_column = 0 }");
  expect_clean_error(run(), {"'gauge[1].observations.time_column' must be >= 1, found 0"});
  edit_case("x = 0.25", "x = 0.25\nobservations = { file = \"obs.csv\", scale = 60 }");
  expect_clean_error(run(), {"unknown key 'gauge[1].observations.scale'", "time_scale_s, value_scale_m"});
  edit_case("x = 0.25", "x = 0.25\nobservations = { file = \"obs.csv\", time_scale_s = 60 }");
  EXPECT_EQ(run().exit_code, 0);
}

TEST_F(NativeErrors, OutputDirectoryIsAFile) {
  write_text(dir_ / "out", "a file\n");
  expect_clean_error(run(), {"out: the output directory is a file"});
}

TEST_F(NativeErrors, UnknownBackend) {
  expect_clean_error(run("run --quiet --backend nosuch case.toml"), {"unknown backend 'nosuch'"});
}

}  // namespace
