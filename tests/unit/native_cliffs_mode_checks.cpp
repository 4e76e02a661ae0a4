// The checks native mode brought to `scarp cliffs` too (docs/scheme.md §15: clear errors where the original is
// silent): a Courant number above 1 on a wet node at the start, and fill values in the depth. Each gives one
// error line naming the file and the field, exit status 1, and no output but the log (as every Cliffs-mode error).
#include "../regression/native_support.hpp"

using namespace native_test;

namespace {

class CliffsModeChecks : public ScratchTest {
 protected:
  void SetUp() override {
    ScratchTest::SetUp();
    fs::create_directories(dir_ / "out");
    for (const char* f : {"slpbeach1D.nc", "solitary.0185_h.nc", "solitary.0185_u.nc", "slpbeach_params.txt"})
      fs::copy_file(kBp01Inputs + "/" + f, dir_ / f);
  }
  // The example parameter file with line `line_no` (1-based) replaced.
  void edit_params(int line_no, const std::string& text) {
    std::ifstream in(dir_ / "slpbeach_params.txt");
    std::string out, line;
    for (int k = 1; std::getline(in, line); ++k) out += (k == line_no ? text : line) + "\n";
    write_text(dir_ / "slpbeach_params.txt", out);
  }
  Outcome run() { return run_scarp(dir_, "cliffs --quiet '" + (dir_ / "out/case").string() + "' ./ 0 solitary.0185 ./slpbeach_params.txt"); }
  void expect_clean_error(const Outcome& o, const std::vector<std::string>& what) {
    EXPECT_EQ(o.exit_code, 1) << o.err;
    for (const auto& w : what) EXPECT_NE(o.err.find(w), std::string::npos) << "error should name '" << w << "': " << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    for (auto& e : fs::directory_iterator(dir_ / "out")) EXPECT_EQ(e.path().filename(), "case_log.txt") << e.path();
  }
};

TEST_F(CliffsModeChecks, ExampleRuns) {
  Outcome o = run();
  EXPECT_EQ(o.exit_code, 0) << o.err;
}

TEST_F(CliffsModeChecks, CourantNumberAboveOne) {
  edit_params(9, "0.5\ttime step (sec)");
  expect_clean_error(run(), {"slpbeach_params.txt: 'time step' 0.5 s gives Courant number 1.61 > 1 at wet node (357, 1)",
                             "slpbeach1D.nc", "use a time step <= 0.311 s"});
}

TEST_F(CliffsModeChecks, FillValueInDepth) {
  GridFile g;
  g.x = {0, 1, 2, 3, 4};
  g.y = {0};
  g.depth = {1, 1, static_cast<double>(-1e32f), 1, 1};
  g.write(dir_ / "slpbeach1D.nc");
  expect_clean_error(run(), {"slpbeach1D.nc: depth variable 'bathy' has a fill value (-1e+32) at node (3, 1)"});
}

TEST_F(CliffsModeChecks, DeclaredFillValueInDepth) {
  GridFile g;
  g.x = {0, 1, 2, 3};
  g.y = {0};
  g.depth = {1, -999.5, 1, 1};
  g.fill_attribute = "missing_value";
  g.fill_value = -999.5;
  g.write(dir_ / "slpbeach1D.nc");
  expect_clean_error(run(), {"slpbeach1D.nc: depth variable 'bathy' has a fill value (-999.5) at node (2, 1)"});
}

}  // namespace
