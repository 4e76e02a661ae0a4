// The original program's own numbers on its slope-beach example (docs/scheme.md §13.1), reproduced through the
// `scarp cliffs` command with Cliffs' unchanged inputs from data/bp01_analytic_beach/cliffs_inputs.
// Every figure below was produced by the original Fortran Cliffs; floats are compared exactly against the
// value the printed digits round to (9 significant digits identify a float32 uniquely, 17 a double).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "host/core/netcdf.hpp"
#include "support/precision.hpp"

namespace fs = std::filesystem;
using scarp::NcFile;

namespace {

const std::string kInputs = std::string(SCARP_DATA_DIR) + "/bp01_analytic_beach/cliffs_inputs";
const float kFill = -1e32f;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

// Runs `scarp cliffs OUT/slp ./ 0 solitary.0185 PARAMS` in the inputs directory; returns the exit status.
int run_cliffs(const fs::path& outdir, const fs::path& params) {
  std::string cmd = "cd '" + kInputs + "' && '" + SCARP_BINARY + "' cliffs --quiet '" + (outdir / "slp").string() +
                    "' ./ 0 solitary.0185 '" + params.string() + "' > '" + (outdir / "stdout.txt").string() + "' 2>&1";
  return std::system(cmd.c_str());
}

// The example parameter file plus the four gauges of §13.1: "4 / 500 / 287 1 / 296 1 / 304 1 / 384 1".
fs::path params_with_gauges(const fs::path& dir) {
  std::string text = slurp(kInputs + "/slpbeach_params.txt");
  const std::string last = "0\tN gages";
  auto at = text.rfind(last);
  EXPECT_NE(at, std::string::npos);
  text = text.substr(0, at) + "4\tN gages\n500\n287 1\n296 1\n304 1\n384 1\n";
  fs::path p = dir / "slpbeach_params_gauges.txt";
  std::ofstream(p) << text;
  // The grid file name in the parameter file is relative to the parameter file's directory.
  fs::copy_file(kInputs + "/slpbeach1D.nc", dir / "slpbeach1D.nc", fs::copy_options::overwrite_existing);
  return p;
}

class SlopeBeach : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    base_ = fs::temp_directory_path() / ("scarp_slp_" + std::to_string(::getpid()));
    fs::remove_all(base_);
    fs::create_directories(base_ / "plain");
    fs::create_directories(base_ / "gauges");
    fs::create_directories(base_ / "again");
    status_plain_ = run_cliffs(base_ / "plain", fs::path(kInputs) / "slpbeach_params.txt");
    status_again_ = run_cliffs(base_ / "again", fs::path(kInputs) / "slpbeach_params.txt");
    status_gauges_ = run_cliffs(base_ / "gauges", params_with_gauges(base_ / "gauges"));
  }
  static void TearDownTestSuite() { fs::remove_all(base_); }
  static fs::path base_;
  static int status_plain_, status_again_, status_gauges_;
};
fs::path SlopeBeach::base_;
int SlopeBeach::status_plain_ = -1, SlopeBeach::status_again_ = -1, SlopeBeach::status_gauges_ = -1;

TEST_F(SlopeBeach, RunsAndWritesCliffsFiles) {
  ASSERT_EQ(status_plain_, 0) << slurp(base_ / "plain/stdout.txt");
  const fs::path d = base_ / "plain";
  EXPECT_TRUE(fs::exists(d / "slp_log.txt"));
  EXPECT_FALSE(fs::exists(d / "slp_sea_v.nc"));  // 1-D along x: no v screenshots
  // Same layout as the original's files, hence the same sizes in bytes.
  EXPECT_EQ(fs::file_size(d / "slp_sea_h.nc"), 1033364u);
  EXPECT_EQ(fs::file_size(d / "slp_sea_u.nc"), 1033372u);
  EXPECT_EQ(fs::file_size(d / "slp_maxwave.nc"), 6584u);
}

TEST_F(SlopeBeach, OutputIsByteIdenticalAcrossRunsAndWithGauges) {
  ASSERT_EQ(status_plain_, 0);
  ASSERT_EQ(status_again_, 0);
  ASSERT_EQ(status_gauges_, 0) << slurp(base_ / "gauges/stdout.txt");
  for (const char* f : {"slp_sea_h.nc", "slp_sea_u.nc", "slp_maxwave.nc"}) {
    EXPECT_EQ(slurp(base_ / "plain" / f), slurp(base_ / "again" / f)) << f;
    EXPECT_EQ(slurp(base_ / "plain" / f), slurp(base_ / "gauges" / f)) << f;
  }
}

TEST_F(SlopeBeach, ScreenshotsMatchTheOriginal) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts the original program's exact numbers");
  ASSERT_EQ(status_plain_, 0);
  NcFile h((base_ / "plain/slp_sea_h.nc").string(), NcFile::Mode::read);
  auto time = h.read_double(h.find_var("time"));
  ASSERT_EQ(time.size(), 667u);
  EXPECT_EQ(time[0], 0.0);
  EXPECT_EQ(time[1], 0.09);
  EXPECT_EQ(time[2], 0.17999999999999999);
  EXPECT_EQ(time[666], 59.940000000001511);
  auto ha = h.read_float(h.find_var("ha"));
  ASSERT_EQ(ha.size(), 667u * 384u);
  auto frame = [&](int f, int node) { return ha[static_cast<size_t>(f - 1) * 384 + (node - 1)]; };
  auto wet_count = [&](int f, int& first, int& argmax, float& mx) {
    int n = 0;
    first = 0;
    mx = kFill;
    for (int k = 1; k <= 384; ++k) {
      if (frame(f, k) == kFill) continue;
      ++n;
      if (!first) first = k;
      if (frame(f, k) > mx) {
        mx = frame(f, k);
        argmax = k;
      }
    }
    return n;
  };
  int first = 0, argmax = 0;
  float mx = 0;
  EXPECT_EQ(wet_count(1, first, argmax, mx), 81);
  EXPECT_EQ(first, 304);
  EXPECT_EQ(argmax, 357);
  EXPECT_NEAR(mx, 0.01843788, 5e-9);  // given to 7 digits
  // Frame 2 and the last frame: the log's "Max elevation" figures (max of the float array, fill included).
  wet_count(2, first, argmax, mx);
  EXPECT_EQ(mx, 1.84893403E-02f);
  wet_count(667, first, argmax, mx);
  EXPECT_EQ(mx, 9.17216705E-04f);
  EXPECT_EQ(wet_count(223, first, argmax, mx), 89);
  EXPECT_EQ(first, 296);
  EXPECT_NEAR(mx, 0.03763779, 5e-9);  // given to 7 digits
  // Maximum run-up: node 287, first reached in frame 192, wet for 16 frames.
  int leftmost = 385, first_frame = 0, frames_wet = 0;
  for (int f = 1; f <= 667; ++f) {
    wet_count(f, first, argmax, mx);
    if (first && first < leftmost) {
      leftmost = first;
      first_frame = f;
    }
  }
  for (int f = 1; f <= 667; ++f) frames_wet += frame(f, 287) != kFill;
  EXPECT_EQ(leftmost, 287);
  EXPECT_EQ(first_frame, 192);
  EXPECT_EQ(frames_wet, 16);
}

TEST_F(SlopeBeach, MaxwaveMatchesTheOriginal) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts the original program's exact numbers");
  ASSERT_EQ(status_plain_, 0);
  NcFile m((base_ / "plain/slp_maxwave.nc").string(), NcFile::Mode::read);
  auto E = m.read_float(m.find_var("MaxE"));
  auto V = m.read_float(m.find_var("MaxV"));
  ASSERT_EQ(E.size(), 384u);
  int nonfill = 0, argE = 0, argV = 0;
  double sumE = 0, sumV = 0;
  for (int k = 1; k <= 384; ++k) {
    if (k <= 286) {
      EXPECT_EQ(E[k - 1], kFill) << k;
      EXPECT_EQ(V[k - 1], kFill) << k;
    }
    if (E[k - 1] == kFill) continue;
    ++nonfill;
    sumE += E[k - 1];
    sumV += V[k - 1];
    if (!argE || E[k - 1] > E[argE - 1]) argE = k;
    if (!argV || V[k - 1] > V[argV - 1]) argV = k;
  }
  EXPECT_EQ(nonfill, 98);
  EXPECT_EQ(argE, 287);
  EXPECT_EQ(E[286], 0.0851290524f);
  EXPECT_EQ(E[287], 0.0813028738f);
  EXPECT_EQ(E[288], 0.0772436634f);
  EXPECT_EQ(E[289], 0.0760622546f);
  EXPECT_EQ(argV, 304);
  EXPECT_EQ(V[303], 0.615808666f);
  EXPECT_EQ(E[383], 0.0127226319f);
  EXPECT_EQ(V[383], 0.039702259f);
  EXPECT_NEAR(sumE, 2.85038007, 5e-7);  // the spec gives these sums to 9 digits only
  EXPECT_NEAR(sumV, 17.1509606, 5e-6);
}

TEST_F(SlopeBeach, GaugesMatchTheOriginalToTheLastBit) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts the original program's exact numbers");
  ASSERT_EQ(status_gauges_, 0);
  NcFile g((base_ / "gauges/slp_gages.nc").string(), NcFile::Mode::read);
  auto time = g.read_double(g.find_var("time"));
  auto gage = g.read_double(g.find_var("gage"));
  auto u = g.read_double(g.find_var("u"));
  EXPECT_EQ(g.find_var("v"), -1);
  const double fill = static_cast<double>(-1e32f);
  const double t_ref[5] = {0, 14.999999999999872, 30.00000000000038, 45.000000000000945, 60.000000000001513};
  const double gage_ref[5][4] = {
      {fill, fill, 9.1589236035369628e-06, 0.00014304941578302532},
      {fill, 0.041489409755802301, 0.043205394181979807, 2.41106928524637e-05},
      {fill, fill, -0.0026669100218172639, 0.0032040194635676311},
      {fill, fill, 0.0014183683813041477, 0.0066012715140797429},
      {fill, fill, -0.00038347687029010626, 1.6847949402487572e-05}};
  const double u296[5] = {0, -0.29795722561741178, 0, 0, 0};
  const double u304[5] = {-0.0003267225984018296, -0.29836644664517697, -0.040896263516158576, 0.046589887018549769,
                          -0.006363383548642576};
  const double u384[5] = {-0.00044804395292885602, 7.547795326390272e-05, 0.010022146180242775,
                          0.020631256655705421, 5.2742202568012431e-05};
  ASSERT_EQ(time.size(), 5u);
  ASSERT_EQ(gage.size(), 20u);
  for (int r = 0; r < 5; ++r) {
    EXPECT_EQ(time[r], t_ref[r]) << "record " << r;
    for (int p = 0; p < 4; ++p) EXPECT_EQ(gage[r * 4 + p], gage_ref[r][p]) << "record " << r << " gauge " << p;
    EXPECT_EQ(u[r * 4 + 1], u296[r]) << "record " << r;
    EXPECT_EQ(u[r * 4 + 2], u304[r]) << "record " << r;
    EXPECT_EQ(u[r * 4 + 3], u384[r]) << "record " << r;
  }
}

}  // namespace
