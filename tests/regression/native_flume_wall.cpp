// The worked example of docs/case-file.md (A flume forced by a gauge record), cases/flume_wall.toml: a solitary wave
// H = 0.04 m in 0.4 m of water comes in across the west side from a gauge record and is reflected by the east
// "wall". Checked: the shipped boundary file is what `scarp boundary-from-gauge` makes of the shipped record; the
// incoming crest at x = 5 m has the record's height H (eta and the simple-wave u together), and half of it when the
// same eta comes with u = 0 (docs/scheme.md §5.4); the summary's runup is the highest water at the wall, above 2 H
// (a vertical wall doubles a crest; the slope raises it more); the wall node stays dry.
#include <sstream>

#include <fmt/format.h>

#include "native_support.hpp"

using namespace native_test;

namespace {

const fs::path kCases = fs::path(SCARP_DATA_DIR).parent_path() / "cases";
constexpr double kH = 0.04;  // the record's wave height, m

class FlumeWall : public ScratchTest {
 protected:
  // The largest eta of gauge `station` (0: x = 5 m) before `t_max` s.
  static double crest(const fs::path& gauges, size_t station, double t_max) {
    const std::vector<double> t = read_all(gauges, "time"), eta = read_all(gauges, "eta");
    double m = -INFINITY;
    for (size_t k = 0; k < t.size() && t[k] < t_max; ++k) m = std::max(m, eta[station * t.size() + k]);
    return m;
  }
};

TEST_F(FlumeWall, ShippedBoundaryFileIsTheToolsOutput) {
  const Outcome o = run_scarp(dir_, "boundary-from-gauge --quiet --side west --depth 0.4 '" +
                                        (kCases / "flume_wall/gauge.csv").string() + "' west.nc");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  for (const char* v : {"vals", "time"})
    EXPECT_EQ(read_all(dir_ / "west.nc", v), read_all(kCases / "flume_wall/west.nc", v)) << v;
}

TEST_F(FlumeWall, IncomingWaveIsTheRecordsAndTheWallReflectsIt) {
  const Outcome o = run_scarp(dir_, "run --quiet --out out '" + (kCases / "flume_wall.toml").string() + "'");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(o.err, "");
  EXPECT_NE(o.out.find("(highest water at a wall)"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("peak Courant number 0.4"), std::string::npos) << o.out;
  // Before its reflection comes back (at about 20 s) gauge 1 sees the incoming crest only.
  const double incoming = crest(dir_ / "out/flume_gauges.nc", 0, 12.0);
  std::printf("incoming crest at x = 5 m: %.5f m (record: %.3f m)\n", incoming, kH);
  EXPECT_NEAR(incoming, kH, 0.02 * kH);
  const std::vector<double> maxe = read_all(dir_ / "out/flume_maxima.nc", "max_elevation");
  ASSERT_EQ(maxe.size(), 382u);
  EXPECT_TRUE(std::isnan(maxe[381]));  // the wall node
  std::printf("highest water at the wall: %.5f m\n", maxe[380]);
  EXPECT_GT(maxe[380], 2 * kH);
  EXPECT_NE(o.out.find(fmt::format("max runup {:.4f} m at x = 19 m", maxe[380])), std::string::npos) << o.out;
}

TEST_F(FlumeWall, EtaWithoutItsVelocityBringsInHalfTheCrest) {
  // The same record with u = 0 given (--velocity record): the incoming invariant gets only half the wave.
  std::string csv = slurp(kCases / "flume_wall/gauge.csv"), out;
  std::stringstream in(csv);
  for (std::string line; std::getline(in, line);)
    out += line + (line.rfind('#', 0) == 0 ? "" : line.rfind("time_s", 0) == 0 ? ",u_m_s" : ",0") + "\n";
  write_text(dir_ / "still.csv", out);
  const Outcome tool = run_scarp(dir_, "boundary-from-gauge --quiet --velocity record --depth 0.4 still.csv west.nc");
  ASSERT_EQ(tool.exit_code, 0) << tool.err;
  std::string text = slurp(kCases / "flume_wall.toml");
  text.replace(text.find("\"flume_wall/flume.nc\""), 21, "\"" + (kCases / "flume_wall/flume.nc").string() + "\"");
  text.replace(text.find("\"flume_wall/west.nc\""), 20, "\"west.nc\"");
  write_text(dir_ / "still.toml", text);
  const Outcome o = run_scarp(dir_, "run --quiet --out out still.toml");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const double incoming = crest(dir_ / "out/flume_gauges.nc", 0, 12.0);
  std::printf("incoming crest at x = 5 m with u = 0 at the boundary: %.5f m\n", incoming);
  EXPECT_NEAR(incoming, kH / 2, 0.05 * kH / 2);
}

}  // namespace
