// `scarp convert-cliffs` + `scarp run` compute the same numbers as `scarp cliffs` (docs/scheme.md §15): the case
// converted from a Cliffs run, run in native mode, gives frames, maxima and gauges equal to the last bit to Cliffs'
// outputs of the same run (Cliffs' -1e32 masks are NaN in native mode; native gauges also mask dry u, v).
// Three runs: Cliffs' own slope-beach example with the §13.1 gauges (and its published figures), a spherical
// 2-D case (walls, bottom deformation from the previous IC record, four-sided boundary input, freeze stop,
// subsampled frames), and a Cartesian 2-D case (inundation of a beach and an island, friction, u and v ICs).
#include "native_support.hpp"
#include "support/precision.hpp"

using namespace native_test;

namespace {

const double kCliffsFill = static_cast<double>(-1e32f);

// Counts the values where Cliffs' field (masked with -1e32) and the native one (masked with NaN) differ.
// `native_masks_more`: the native field may be NaN where Cliffs has a value (gauge u, v on dry nodes).
long differences(const std::vector<double>& cliffs, const std::vector<double>& native, bool native_masks_more = false) {
  EXPECT_EQ(cliffs.size(), native.size());
  long bad = 0;
  for (size_t k = 0; k < std::min(cliffs.size(), native.size()); ++k) {
    if (cliffs[k] == kCliffsFill) {
      bad += !std::isnan(native[k]);
    } else if (std::isnan(native[k])) {
      bad += !native_masks_more;
    } else {
      bad += cliffs[k] != native[k];
    }
  }
  return bad;
}

// (time, point) -> (point, time)
std::vector<double> transposed(const std::vector<double>& v, size_t rows, size_t cols) {
  std::vector<double> t(v.size());
  for (size_t r = 0; r < rows; ++r)
    for (size_t c = 0; c < cols; ++c) t[c * rows + r] = v[r * cols + c];
  return t;
}

class CliffsEquivalence : public ScratchTest {
 protected:
  // Runs `scarp cliffs ARGS` and `scarp convert-cliffs -o case.toml ARGS` + `scarp run case.toml` in `cwd`.
  void run_both(const fs::path& cwd, const std::string& args) {
    fs::create_directories(dir_ / "out");
    Outcome cliffs = run_scarp(cwd, "cliffs --quiet " + args);
    ASSERT_EQ(cliffs.exit_code, 0) << cliffs.err;
    Outcome convert = run_scarp(cwd, "convert-cliffs -o '" + (dir_ / "case.toml").string() + "' " + args);
    ASSERT_EQ(convert.exit_code, 0) << convert.err;
    case_text_ = slurp(dir_ / "case.toml");
    Outcome run = run_scarp(dir_, "run --quiet case.toml");
    ASSERT_EQ(run.exit_code, 0) << run.err << "\n" << case_text_;
  }

  // Compares every output; grid = the native grid name, gauges = the number of gauges.
  void expect_same_numbers(const std::string& grid, bool xrun, bool yrun, size_t gauges) {
    const fs::path c = dir_ / "out", n = dir_ / "out" / "case";
    const fs::path frames = n / (grid + "_frames.nc"), maxima = n / (grid + "_maxima.nc");
    EXPECT_EQ(read_all(c / "case_sea_h.nc", "time"), read_all(frames, "time"));
    EXPECT_EQ(differences(read_all(c / "case_sea_h.nc", "ha"), read_all(frames, "eta")), 0);
    const std::vector<double> eta = read_all(frames, "eta");
    EXPECT_GT(std::count_if(eta.begin(), eta.end(), [](double v) { return std::isfinite(v); }), 0);
    EXPECT_EQ(std::count_if(eta.begin(), eta.end(), [](double v) { return std::isinf(v); }), 0);
    if (xrun) {
      EXPECT_EQ(differences(read_all(c / "case_sea_u.nc", "ua"), read_all(frames, "u")), 0);
    }
    if (yrun) {
      EXPECT_EQ(differences(read_all(c / "case_sea_v.nc", "va"), read_all(frames, "v")), 0);
    }
    EXPECT_EQ(differences(read_all(c / "case_maxwave.nc", "MaxE"), read_all(maxima, "max_elevation")), 0);
    EXPECT_EQ(differences(read_all(c / "case_maxwave.nc", "MaxV"), read_all(maxima, "max_speed")), 0);
    if (gauges == 0) return;
    const fs::path g = n / (grid + "_gauges.nc");
    const std::vector<double> times = read_all(c / "case_gages.nc", "time");
    EXPECT_EQ(times, read_all(g, "time"));
    auto native = [&](const char* v) { return read_all(g, v); };
    auto cliffs = [&](const char* v) { return transposed(read_all(c / "case_gages.nc", v), times.size(), gauges); };
    EXPECT_EQ(differences(cliffs("gage"), native("eta")), 0);
    if (xrun) {
      EXPECT_EQ(differences(cliffs("u"), native("u"), true), 0);
    }
    if (yrun) {
      EXPECT_EQ(differences(cliffs("v"), native("v"), true), 0);
    }
  }

  std::string case_text_;
};

// Cliffs' slope-beach example (docs/scheme.md §13.1) with its four gauges "287 1 / 296 1 / 304 1 / 384 1" every 500 steps.
TEST_F(CliffsEquivalence, SlopeBeachExample) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts the original program's exact numbers");
  std::string params = slurp(kBp01Inputs + "/slpbeach_params.txt");
  params = params.substr(0, params.rfind("0\tN gages")) + "4\tN gages\n500\n287 1\n296 1\n304 1\n384 1\n";
  write_text(dir_ / "params.txt", params);
  fs::copy_file(kBp01Inputs + "/slpbeach1D.nc", dir_ / "slpbeach1D.nc");
  run_both(kBp01Inputs, "'" + (dir_ / "out/case").string() + "' ./ 0 solitary.0185 '" + (dir_ / "params.txt").string() + "'");
  expect_same_numbers("slpbeach1D", true, false, 4);
  // The converted case names Cliffs' variables explicitly and keeps its cadences.
  for (const char* key : {"depth_variable = \"bathy\"", "variable = \"ha\"", "variable = \"ua\"", "every_steps = 3",
                          "every_steps = 500", "i = 287", "min_flow_depth_m = 0.003", "time_step_s = 0.03"})
    EXPECT_NE(case_text_.find(key), std::string::npos) << key << " not in\n" << case_text_;
  // And the original program's figures (§13.1) come out of the native outputs.
  const fs::path n = dir_ / "out/case";
  const std::vector<double> maxe = read_all(n / "slpbeach1D_maxima.nc", "max_elevation");
  EXPECT_EQ(maxe[286], static_cast<double>(0.0851290524f));
  EXPECT_TRUE(std::isnan(maxe[285]));
  const std::vector<double> eta = read_all(n / "slpbeach1D_gauges.nc", "eta");  // (station, time): 4 x 5
  ASSERT_EQ(eta.size(), 20u);
  EXPECT_EQ(eta[1 * 5 + 1], 0.041489409755802301);   // gauge 296 at t = 15
  EXPECT_EQ(eta[2 * 5 + 4], -0.00038347687029010626);  // gauge 304 at t = 60
  EXPECT_TRUE(std::isnan(eta[0 * 5 + 1]));           // 287 is dry at t = 15
}

// Spherical 30 x 25: walls at 5 m, bottom deformation (the IC record before the boundary start time, quirk 7),
// IC v, four-sided boundary input starting at its second record, freeze stop when it ends, frames every 4 steps
// subsampled 2 x 3, gauges on corners, an edge and the interior every 3 steps.
TEST_F(CliffsEquivalence, Spherical2DBoundaryInputWallsBottomDeformation) {
  GridFile grid;
  grid.spherical = true;
  grid.x_name = "lon";
  grid.y_name = "lat";
  for (int i = 0; i < 30; ++i) grid.x.push_back(140.0 + 0.01 * i);
  for (int j = 0; j < 25; ++j) grid.y.push_back(38.0 + 0.01 * j);
  for (int j = 0; j < 25; ++j)
    for (int i = 0; i < 30; ++i) grid.depth.push_back(100.0 * (i - 5) / 24.0 + 5.0 * std::sin(0.5 * j));
  grid.write(dir_ / "grid.nc");
  std::vector<double> sx, sy;
  for (int i = 0; i < 21; ++i) sx.push_back(140.05 + 0.01 * i);
  for (int j = 0; j < 18; ++j) sy.push_back(38.03 + 0.01 * j);
  auto bump = [](double x, double y) { return std::exp(-((x - 140.15) * (x - 140.15) + (y - 38.12) * (y - 38.12)) / 0.002); };
  write_cliffs_field(dir_ / "src_h.nc", sx, sy, {0, 30, 60}, "ha", true,
                     [&](double t, double x, double y) { return (1.0 + t / 30.0) * 0.5 * bump(x, y); });
  write_cliffs_field(dir_ / "src_v.nc", sx, sy, {0, 30, 60}, "va", true,
                     [&](double, double x, double y) { return 0.05 * bump(x, y); });
  const std::vector<double> times = {0, 30, 60, 90, 120, 150, 180};
  auto signal = [](double t, int c, int p) { return t == 0 ? 0.0 : (c == 2 ? 0.3 : 0.02) * std::sin(t / 40.0 + 0.1 * p); };
  write_boundary_side(dir_ / "feed_grid_west.nc", 25, times, signal);
  write_boundary_side(dir_ / "feed_grid_east.nc", 25, times, signal);
  write_boundary_side(dir_ / "feed_grid_south.nc", 30, times, signal);
  write_boundary_side(dir_ / "feed_grid_north.nc", 30, times, signal);
  CliffsParams p;
  p.coord_flag = 0;
  p.still_sea_threshold_m = 0.001;
  p.min_flow_depth_m = 0.01;
  p.itopo = 0;
  p.dwall = 5;
  p.dt = 5;
  p.steps = 60;
  p.quake = 1;
  p.freeze = 0;
  p.seaout = 4;
  p.lonsub = 2;
  p.latsub = 3;
  p.maxout = 7;
  p.gout = 3;
  p.gauges = {{1, 1}, {30, 25}, {15, 1}, {15, 12}, {2, 12}, {29, 20}};
  write_text(dir_ / "params.txt", p.text());
  run_both(dir_, "'" + (dir_ / "out/case").string() + "' ./ feed src ./params.txt");
  expect_same_numbers("grid", true, true, p.gauges.size());
  EXPECT_NE(case_text_.find("bottom_deformation"), std::string::npos) << case_text_;
  EXPECT_NE(case_text_.find("walls_at_depth_m = 5"), std::string::npos) << case_text_;
  EXPECT_NE(case_text_.find("stop_when_input_ends = true"), std::string::npos) << case_text_;
  // The run starts at the boundary's second record (t0 = 30 s) and stops when the input ends (t >= 180 s).
  const std::vector<double> t = read_all(dir_ / "out/case/grid_frames.nc", "time");
  ASSERT_FALSE(t.empty());
  EXPECT_EQ(t.front(), 30.0);
  EXPECT_LT(t.back(), 180.0);
}

// Cartesian 36 x 28 with variable spacing: a beach in the west and an island that the wave floods, surface
// deformation with u and v moving west, friction, h_min 5 cm, frames subsampled 3 x 2, gauges every step.
TEST_F(CliffsEquivalence, Cartesian2DInundation) {
  GridFile grid;
  double x = 0;
  for (int i = 0; i < 36; ++i) {
    grid.x.push_back(x);
    x += 50 + 2 * i;
  }
  for (int j = 0; j < 28; ++j) grid.y.push_back(40.0 * j);
  for (int j = 0; j < 28; ++j)
    for (int i = 0; i < 36; ++i)
      grid.depth.push_back(-4.0 + 0.5 * i - 7.0 * std::exp(-((i - 20.0) * (i - 20.0) + (j - 14.0) * (j - 14.0)) / 10.0));
  grid.write(dir_ / "grid.nc");
  std::vector<double> sx, sy;
  for (int i = 0; i < 34; ++i) sx.push_back(-100.0 + 100.0 * i);
  for (int j = 0; j < 25; ++j) sy.push_back(-50.0 + 50.0 * j);
  auto hump = [](double x, double y) {
    return 1.0 * std::exp(-((x - 2000) * (x - 2000) + (y - 500) * (y - 500)) / (300.0 * 300.0));
  };
  write_cliffs_field(dir_ / "src_h.nc", sx, sy, {0}, "ha", false, [&](double, double x, double y) { return hump(x, y); });
  write_cliffs_field(dir_ / "src_u.nc", sx, sy, {0}, "ua", false,
                     [&](double, double x, double y) { return -0.8 * hump(x, y); });
  write_cliffs_field(dir_ / "src_v.nc", sx, sy, {0}, "va", false,
                     [&](double, double x, double y) { return 0.1 * hump(x, y); });
  CliffsParams p;
  p.min_flow_depth_m = 0.05;
  p.manning_n_squared = 0.000625;
  p.dt = 1;
  p.steps = 240;
  p.seaout = 5;
  p.lonsub = 3;
  p.latsub = 2;
  p.maxout = 10;
  p.gout = 1;
  p.gauges = {{9, 14}, {10, 14}, {20, 14}, {36, 1}, {1, 28}, {30, 5}};
  write_text(dir_ / "params.txt", p.text());
  run_both(dir_, "'" + (dir_ / "out/case").string() + "' ./ 0 src ./params.txt");
  expect_same_numbers("grid", true, true, p.gauges.size());
  // The wave floods land: some node of depth <= 0 has a maximum inundation depth.
  const std::vector<double> inundation = read_all(dir_ / "out/case/grid_maxima.nc", "max_inundation_depth");
  EXPECT_GT(std::count_if(inundation.begin(), inundation.end(), [](double v) { return v > 0; }), 10);
}

}  // namespace
