// The example cases shipped in cases/ run through `scarp run` and give their benchmark's numbers; cases/bp01.toml
// is the README's default case. Checked on its outputs: the maximum runup of the original program (numerics.md
// §13.1: MaxE = 0.0851290524 at node 287), the runup-law comparison of the summary, the gauges placed by
// coordinates at their nearest nodes, the frame cadence of every_s = 0.09, and the first-arrival times.
#include "native_support.hpp"
#include "support/precision.hpp"

using namespace native_test;

namespace {

const fs::path kCases = fs::path(SCARP_DATA_DIR).parent_path() / "cases";

class ShippedCases : public ScratchTest {
 protected:
  Outcome run_case(const std::string& name) {
    return run_scarp(dir_, "run --quiet --out out '" + (kCases / (name + ".toml")).string() + "'");
  }
};

TEST_F(ShippedCases, Bp01DefaultCase) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts the original program's exact runup");
  const Outcome o = run_case("bp01");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(o.err, "");
  // The summary: runup, its error against the runup law, node-steps/s, the mass balance, where the outputs are.
  for (const char* w : {"max runup 0.0851 m at x = -1.54698 m", "reference 0.0861 m", "error -1.1%", "node-steps/s",
                        "mass balance: water volume 55.238255 at the start", "outputs in out/"})
    EXPECT_NE(o.out.find(w), std::string::npos) << w << " not in\n" << o.out;
  const fs::path out = dir_ / "out";
  const std::vector<double> maxe = read_all(out / "beach_maxima.nc", "max_elevation");
  ASSERT_EQ(maxe.size(), 384u);
  EXPECT_EQ(maxe[286], static_cast<double>(0.0851290524f));
  EXPECT_TRUE(std::isnan(maxe[285]));
  // Frames at t = 0, 0.09, ..., 59.94 (667, as Cliffs' screenshots every 3 steps).
  const std::vector<double> t = read_all(out / "beach_frames.nc", "time");
  ASSERT_EQ(t.size(), 667u);
  EXPECT_EQ(t[1], 0.09);
  // Gauges x = 0.25 and 9.95 sit at the nearest nodes, 305 (x = 0.2696) and 328 (x = 10.255).
  EXPECT_EQ(read_all(out / "beach_gauges.nc", "node_i"), (std::vector<double>{305, 328}));
  EXPECT_EQ(read_all(out / "beach_gauges.nc", "requested_x"), (std::vector<double>{0.25, 9.95}));
  EXPECT_EQ(read_all(out / "beach_gauges.nc", "time").size(), 2001u);
  // The wave (moving shoreward) arrives at x = 9.95 before x = 0.25; the highest flooded node is reached later.
  const std::vector<double> arrival = read_all(out / "beach_maxima.nc", "arrival_time");
  EXPECT_GT(arrival[304], arrival[327]);
  EXPECT_GT(arrival[286], arrival[304]);
  EXPECT_TRUE(std::isnan(arrival[280]));  // never wet
}

TEST_F(ShippedCases, Bp04NonBreaking) {
  const Outcome o = run_case("bp04_nonbreaking");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  // Cliffs reported 0.077 d; the laboratory, 0.0757 d (tests/regression/bp04_lab_beach.cpp: E_R -4.5%).
  EXPECT_NE(o.out.find("max runup 0.0723 m"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("error -4.5%"), std::string::npos) << o.out;
}

TEST_F(ShippedCases, Bp04Breaking) {
  const Outcome o = run_case("bp04_breaking");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("max runup 0.2233 m"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("reference 0.5543 m"), std::string::npos) << o.out;
}

// cases/bp09.toml (five nested grids, an hour of which takes minutes) is valid and starts: the case with its
// duration cut to 2 root steps (8 s) writes every grid's files, the gauges in their grids.
TEST_F(ShippedCases, Bp09NestStarts) {
  std::string text = slurp(kCases / "bp09.toml");
  const size_t at = text.find("duration_s = 3600");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 17, "duration_s = 8");
  for (size_t k = text.find("\"../data/"); k != std::string::npos; k = text.find("\"../data/", k))
    text.replace(k + 1, 7, std::string(SCARP_DATA_DIR) + "/");
  write_text(dir_ / "bp09.toml", text);
  const Outcome o = run_scarp(dir_, "run --quiet --out out bp09.toml");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  for (const char* grid : {"OK30s", "OK10s", "OK03s", "AO15m", "MB06m"}) {
    EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / (std::string(grid) + "_frames.nc"))) << grid;
    EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / (std::string(grid) + "_maxima.nc"))) << grid;
  }
  EXPECT_EQ(read_all(dir_ / "out/OK30s_gauges.nc", "node_i"), std::vector<double>{265});
  EXPECT_EQ(read_all(dir_ / "out/OK10s_gauges.nc", "node_j"), std::vector<double>{94});
  EXPECT_NE(o.out.find("grid 'MB06m' in 'OK03s'"), std::string::npos) << o.out;
}

}  // namespace
