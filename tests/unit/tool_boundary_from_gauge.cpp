// `scarp boundary-from-gauge` (host/tools/gauge_boundary.hpp): a gauge record (CSV or NetCDF) becomes one side's
// boundary file: eta at every point, the velocity across the side pointing inwards (+x west, -x east, +y south,
// -y north) from the simple-wave relation u = 2 (sqrt(g (d + eta)) - sqrt(g d)) or from the record, the transverse
// velocity 0; BoundaryInput reads the file by name and by position (scarp run and scarp cliffs); bad input is one
// error naming the file and the line or variable, with nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "host/core/boundary_input.hpp"
#include "host/core/netcdf.hpp"
#include "host/tools/gauge_boundary.hpp"

namespace {

namespace fs = std::filesystem;
using namespace scarp;

class BoundaryFromGauge : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("scarp_gauge_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const char* name) const { return (dir_ / name).string(); }
  GaugeBoundaryOptions options(const std::string& record, const std::string& side, int points) const {
    GaugeBoundaryOptions o;
    o.record = record;
    o.output = path("side.nc");
    o.side = side;
    o.depth_m = 2.0;
    o.points = points;
    o.quiet = true;
    return o;
  }
  fs::path dir_;
};

const double kG = 9.8000001907348633;  // SCARP_G

TEST_F(BoundaryFromGauge, CsvRecordIsAWaveComingInAcrossTheSide) {
  std::ofstream(path("g.csv")) << "# a record\neta_m, time_s\n0.0,0\n0.1, 1.5\n\n-0.05,3\n";
  for (const char* side : {"west", "east", "south", "north"}) {
    run_boundary_from_gauge(options(path("g.csv"), side, 4));
    Grid grid;  // a 4 x 4 grid: each side has 4 nodes
    grid.nx = grid.ny = 4;
    std::array<std::string, 4> files;
    const int k = std::string(side) == "west" ? 0 : std::string(side) == "east" ? 1 : std::string(side) == "south" ? 2 : 3;
    files[static_cast<size_t>(k)] = path("side.nc");
    for (auto layout : {BoundaryLayout::by_name, BoundaryLayout::by_position}) {
      BoundaryInput in(files, grid, 0.0, "test", layout);
      EXPECT_EQ(in.records(), 3);
      std::vector<double> w(12), e(12), s(12), n(12);
      ASSERT_FALSE(in.advance(1.5));
      in.fill(1.5, w, e, s, n);  // exactly the record at 1.5 s
      const std::vector<double>& out = k == 0 ? w : k == 1 ? e : k == 2 ? s : n;
      const double u_in = 2.0 * (std::sqrt(kG * (2.0 + 0.1)) - std::sqrt(kG * 2.0));
      EXPECT_NEAR(u_in, 0.1 * std::sqrt(kG / 2.0), 0.02 * u_in);  // to first order eta sqrt(g / d)
      const int along = k < 2 ? 0 : 1;
      const double sign = k == 0 || k == 2 ? 1.0 : -1.0;
      for (int p = 0; p < 4; ++p) {
        EXPECT_EQ(out[static_cast<size_t>(3 * p + along)], sign * u_in) << side;
        EXPECT_EQ(out[static_cast<size_t>(3 * p + 1 - along)], 0.0) << side;
        EXPECT_EQ(out[static_cast<size_t>(3 * p + 2)], 0.1) << side;
      }
    }
  }
}

TEST_F(BoundaryFromGauge, NetcdfRecordWithItsOwnVelocity) {
  {
    NcFile f(path("g.nc"), NcFile::Mode::create_classic);
    const int d = f.def_dim("t", 3);
    const int t = f.def_var("time", NC_DOUBLE, {d}), h = f.def_var("water_level", NC_DOUBLE, {d}),
              u = f.def_var("u", NC_DOUBLE, {d});
    f.enddef();
    const double tv[] = {0, 1, 2}, hv[] = {0, 0.2, 0.1}, uv[] = {0, 0.3, 0.25};
    f.write_double(t, {0}, {3}, tv);
    f.write_double(h, {0}, {3}, hv);
    f.write_double(u, {0}, {3}, uv);
  }
  GaugeBoundaryOptions o = options(path("g.nc"), "north", 2);
  o.velocity = "record";
  const std::vector<GaugeSample> r = run_boundary_from_gauge(o);
  ASSERT_EQ(r.size(), 3u);
  NcFile f(path("side.nc"), NcFile::Mode::read);
  const std::vector<double> vals = f.read_double(f.find_var("vals"));  // (tim, uvq, pnt)
  ASSERT_EQ(vals.size(), 18u);
  EXPECT_EQ(vals[6 + 2], -0.3);  // record 2, v (north side: inwards is -y), point 0
  EXPECT_EQ(vals[6 + 4], 0.2);   // its eta
  EXPECT_EQ(f.att_text(f.find_var("time"), "units"), "s");
}

TEST_F(BoundaryFromGauge, BadInputIsOneErrorAndNoFile) {
  auto error = [&](const std::string& csv, const std::string& message, const std::string& side = "west") {
    std::ofstream(path("bad.csv")) << csv;
    try {
      run_boundary_from_gauge(options(path("bad.csv"), side, 1));
      ADD_FAILURE() << "no error for " << csv;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(path("side.nc")));
  };
  error("time_s,eta\n0,0\n1,0\n", "bad.csv:1: unknown column 'eta' (the columns are time_s, eta_m and u_m_s)");
  error("time_s,eta_m\n0,0\n0,0.1\n", "bad.csv: time is not increasing at record 2 (0 s after 0 s)");
  error("time_s,eta_m\n0,0\n1,x\n", "bad.csv:3: 'eta_m' = \"x\" is not a finite number");
  error("time_s,eta_m\n0,0\n1,-2.5\n", "bad.csv: record 2 (t = 1 s): eta = -2.5 m dries the side (depth 2 m)");
  error("time_s,eta_m\n0,0\n", "bad.csv: 1 records: a boundary input needs 2 or more");
  error("time_s,eta_m\n0,0\n1,0\n", "--side must be west, east, south or north, not 'up'", "up");
}

}  // namespace
