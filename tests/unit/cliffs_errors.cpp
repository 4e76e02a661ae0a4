// Bad input to `scarp cliffs` gives one clear error line naming the file (and line or variable), a non-zero
// exit (not a crash), and leaves no output file behind but the log.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "host/core/netcdf.hpp"

namespace fs = std::filesystem;
using scarp::NcFile;

namespace {

const std::string kInputs = std::string(SCARP_DATA_DIR) + "/bp01_analytic_beach/cliffs_inputs";

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

struct Outcome {
  int exit_code = -1;    // -1 if killed by a signal
  std::string stderr_text;
  std::vector<std::string> outputs;  // files left in the output directory
};

class CliffsErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("scarp_err_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "in");
    fs::create_directories(dir_ / "out");
    for (const char* f : {"slpbeach1D.nc", "solitary.0185_h.nc", "solitary.0185_u.nc", "slpbeach_params.txt"})
      fs::copy_file(kInputs + "/" + f, dir_ / "in" / f);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes the example parameter file with line `line_no` (1-based) replaced by `text`.
  void edit_params(int line_no, const std::string& text) {
    std::ifstream in(dir_ / "in/slpbeach_params.txt");
    std::string out, line;
    for (int k = 1; std::getline(in, line); ++k) out += (k == line_no ? text : line) + "\n";
    std::ofstream(dir_ / "in/slpbeach_params.txt") << out;
  }

  Outcome run(const std::string& args) {
    std::string cmd = "cd '" + dir_.string() + "/in' && '" + SCARP_BINARY + "' cliffs --quiet " + args + " > '" +
                      (dir_ / "stdout.txt").string() + "' 2> '" + (dir_ / "stderr.txt").string() + "'";
    int st = std::system(cmd.c_str());
    Outcome o;
    o.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    o.stderr_text = slurp(dir_ / "stderr.txt");
    for (auto& e : fs::directory_iterator(dir_ / "out")) o.outputs.push_back(e.path().filename().string());
    return o;
  }
  Outcome run_default(const std::string& aprefix = "solitary.0185", const std::string& bprefix = "0") {
    return run("'" + (dir_ / "out/case").string() + "' ./ " + bprefix + " " + aprefix + " ./slpbeach_params.txt");
  }

  // One error line naming `what`, exit status 1, only the log (if anything) left.
  void expect_clean_error(const Outcome& o, const std::string& what) {
    EXPECT_EQ(o.exit_code, 1) << o.stderr_text;
    EXPECT_NE(o.stderr_text.find("scarp: error: "), std::string::npos) << o.stderr_text;
    EXPECT_NE(o.stderr_text.find(what), std::string::npos) << "error should name '" << what << "': " << o.stderr_text;
    EXPECT_EQ(std::count(o.stderr_text.begin(), o.stderr_text.end(), '\n'), 1) << o.stderr_text;
    for (auto& f : o.outputs) EXPECT_EQ(f, "case_log.txt") << "partial output left behind: " << f;
  }

  fs::path dir_;
};

TEST_F(CliffsErrors, GoodCaseRuns) {
  Outcome o = run_default();
  EXPECT_EQ(o.exit_code, 0) << o.stderr_text;
  EXPECT_EQ(o.outputs.size(), 4u);  // log, maxwave, sea_h, sea_u
}

TEST_F(CliffsErrors, MissingParameterFile) {
  expect_clean_error(run("'" + (dir_ / "out/case").string() + "' ./ 0 solitary.0185 ./nothere.txt"), "nothere.txt");
}

TEST_F(CliffsErrors, TooFewArguments) {
  Outcome o = run("a b c");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.stderr_text.find("usage"), std::string::npos) << o.stderr_text;
}

TEST_F(CliffsErrors, NoInputOfAnyKind) {
  expect_clean_error(run_default("0", "0"), "no input of any kind");
}

TEST_F(CliffsErrors, MalformedNumberNamesFileLineAndField) {
  edit_params(9, "0.0x3\ttime step (sec)");
  expect_clean_error(run_default(), "slpbeach_params.txt:9: 'time step' must be a number");
}

TEST_F(CliffsErrors, TruncatedParameterFile) {
  std::string text = slurp(dir_ / "in/slpbeach_params.txt");
  std::ofstream(dir_ / "in/slpbeach_params.txt") << text.substr(0, text.find("1\tsubsample screenshots in x"));
  expect_clean_error(run_default(), "'screenshot subsampling in x'");
}

TEST_F(CliffsErrors, HminMustBePositive) {
  edit_params(5, "0\tMinimal flow depth (m)");
  expect_clean_error(run_default(), "slpbeach_params.txt:5: 'minimal flow depth' (h_min) must be > 0");
}

TEST_F(CliffsErrors, CadenceBelowOne) {
  edit_params(13, "0\tsteps between screenshots");
  expect_clean_error(run_default(), "slpbeach_params.txt:13: 'steps between screenshots' must be >= 1");
}

TEST_F(CliffsErrors, MissingGridFile) {
  edit_params(2, "nogrid.nc");
  expect_clean_error(run_default(), "nogrid.nc");
}

TEST_F(CliffsErrors, TruncatedGridFile) {
  std::string bytes = slurp(dir_ / "in/slpbeach1D.nc");
  std::ofstream(dir_ / "in/slpbeach1D.nc", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect_clean_error(run_default(), "slpbeach1D.nc");
}

TEST_F(CliffsErrors, DepthStoredInTheWrongOrder) {
  {
    NcFile f((dir_ / "in/slpbeach1D.nc").string(), NcFile::Mode::create_classic);
    int dx = f.def_dim("xxx", 4), dy = f.def_dim("yyy", 3);
    int vx = f.def_var("xxx", NC_DOUBLE, {dx}), vy = f.def_var("yyy", NC_DOUBLE, {dy});
    int vd = f.def_var("bathy", NC_FLOAT, {dx, dy});  // (x, y): wrong
    f.enddef();
    double x[4] = {0, 1, 2, 3}, y[3] = {0, 1, 2};
    float d[12] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
    f.write_double(vx, {0}, {4}, x);
    f.write_double(vy, {0}, {3}, y);
    f.write_float(vd, {0, 0}, {4, 3}, d);
  }
  expect_clean_error(run_default(), "depth variable 'bathy' must be stored as (yyy, xxx)");
}

TEST_F(CliffsErrors, NonMonotonicCoordinates) {
  {
    NcFile f((dir_ / "in/slpbeach1D.nc").string(), NcFile::Mode::create_classic);
    int dx = f.def_dim("xxx", 4), dy = f.def_dim("yyy", 1);
    int vx = f.def_var("xxx", NC_DOUBLE, {dx}), vy = f.def_var("yyy", NC_DOUBLE, {dy});
    int vd = f.def_var("bathy", NC_FLOAT, {dy, dx});
    f.enddef();
    double x[4] = {0, 1, 1, 3}, y[1] = {0};
    float d[4] = {1, 1, 1, 1};
    f.write_double(vx, {0}, {4}, x);
    f.write_double(vy, {0}, {1}, y);
    f.write_float(vd, {0, 0}, {1, 4}, d);
  }
  expect_clean_error(run_default(), "coordinate 'xxx' is not strictly increasing");
}

TEST_F(CliffsErrors, NaNInDepth) {
  {
    NcFile f((dir_ / "in/slpbeach1D.nc").string(), NcFile::Mode::create_classic);
    int dx = f.def_dim("xxx", 4), dy = f.def_dim("yyy", 1);
    int vx = f.def_var("xxx", NC_DOUBLE, {dx}), vy = f.def_var("yyy", NC_DOUBLE, {dy});
    int vd = f.def_var("bathy", NC_FLOAT, {dy, dx});
    f.enddef();
    double x[4] = {0, 1, 2, 3}, y[1] = {0};
    float d[4] = {1, NAN, 1, 1};
    f.write_double(vx, {0}, {4}, x);
    f.write_double(vy, {0}, {1}, y);
    f.write_float(vd, {0, 0}, {1, 4}, d);
  }
  expect_clean_error(run_default(), "depth variable 'bathy' has a non-finite value at node (2, 1)");
}

TEST_F(CliffsErrors, NoInitialConditionAndNoBoundaryInput) {
  expect_clean_error(run_default("nothing"), "nothing_{h,u,v}.nc: no initial-condition file found");
}

TEST_F(CliffsErrors, MissingBoundaryFile) {
  expect_clean_error(run_default("solitary.0185", "feed"), "feed_slpbeach1D_west.nc");
}

TEST_F(CliffsErrors, GaugeOutsideTheGrid) {
  edit_params(18, "1\tN gages\n10\n385 1");
  expect_clean_error(run_default(), "gauge (385, 1) is outside the grid");
}

TEST_F(CliffsErrors, OutputDirectoryMissing) {
  Outcome o = run("'" + (dir_ / "nodir/case").string() + "' ./ 0 solitary.0185 ./slpbeach_params.txt");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.stderr_text.find("nodir/case_log.txt: cannot create the log"), std::string::npos) << o.stderr_text;
}

TEST_F(CliffsErrors, UnknownBackend) {
  Outcome o = run("--backend nosuch '" + (dir_ / "out/case").string() + "' ./ 0 solitary.0185 ./slpbeach_params.txt");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.stderr_text.find("unknown backend 'nosuch'"), std::string::npos) << o.stderr_text;
}

}  // namespace
