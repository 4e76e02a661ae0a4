// Mass balance of `scarp run`: the total water volume sum(h * area) over wet nodes, recorded per frame in the
// log and in <grid>_frames.nc (water_volume), on closed basins (land all around: no water crosses the grid's edge).
//
// What the scheme allows: Cliffs integrates the Riemann invariants u +- 2c, not the conservative form of the
// shallow-water equations, so volume is not conserved to rounding; and its moving shoreline gives newly flooded
// nodes an h_min cushion and drops the water of nodes that fall dry. Measured here (scarp 0.1.0, OpenMP; the same
// numbers in `scarp cliffs`, see native_cliffs_equivalence.cpp), 41 x 41 nodes of 10 m, 100 s, 21 frames:
//   lake at rest (the bowl below, zero initial deformation): the volume is the same to the last bit at every frame;
//   a 0.3 m hump in a flat basin with vertical walls (no moving shoreline): max |V(t) - V(0)| / V(0) = 4.9e-5;
//   the same hump in a parabolic bowl whose beaches it runs up and down: 4.8e-3, a steady loss (V falls) that is
//     about half the hump's own volume (8.5e-3 of V). It is the shoreline: a 0.03 m hump loses 1.1e-4; h_min
//     = 1 cm instead of 1 mm loses 2.0e-3; and it grows with resolution (8.5e-3 at 5 m, 1.3e-2 at 2.5 m).
// The tests assert exactly 0, 1e-4 and 1e-2 (about twice the measured drift), and that the bowl loses water.
// A last test makes the bowl's run blow up (strong explicit friction on its wetting fronts): the run stops with
// an error and readable outputs.
// The grid is written with CF attributes (an elevation, positive up, found by its standard_name) and the hump as
// a CF field without a time axis, so the test also covers those readers.
#include "native_support.hpp"
#include "support/precision.hpp"

using namespace native_test;

namespace {

constexpr int kN = 41;          // nodes along x and y
constexpr double kDx = 10.0;    // spacing, m: the basin spans -200 .. 200 m

double coordinate(int k) { return (k - kN / 2) * kDx; }

// A CF field `name`(y, x) on the lattice: x(x), y(y) in m with axis attributes, and the field's attributes.
void write_cf_field(const fs::path& path, const std::string& name, nc_type type, const std::string& standard_name,
                    const std::function<double(double, double)>& value) {
  NcFile f(path.string(), NcFile::Mode::create_netcdf4);
  const int dx = f.def_dim("x", kN), dy = f.def_dim("y", kN);
  const int vx = f.def_var("x", NC_DOUBLE, {dx}), vy = f.def_var("y", NC_DOUBLE, {dy});
  const int v = f.def_var(name, type, {dy, dx});
  f.put_att(vx, "units", "m");
  f.put_att(vx, "axis", "X");
  f.put_att(vy, "units", "m");
  f.put_att(vy, "axis", "Y");
  if (!standard_name.empty()) f.put_att(v, "standard_name", standard_name);
  f.put_att(v, "units", "m");
  f.enddef();
  std::vector<double> c, values;
  for (int k = 0; k < kN; ++k) c.push_back(coordinate(k));
  for (int j = 0; j < kN; ++j)
    for (int i = 0; i < kN; ++i) values.push_back(value(c[i], c[j]));
  f.write_double(vx, {0}, {c.size()}, c.data());
  f.write_double(vy, {0}, {c.size()}, c.data());
  f.write_double(v, {0, 0}, {c.size(), c.size()}, values.data());
}

// The grid: an elevation (positive up) found by its standard_name.
void write_cf_grid(const fs::path& path, const std::function<double(double, double)>& depth) {
  write_cf_field(path, "z_surface", NC_DOUBLE, "height_above_mean_sea_level",
                 [&](double x, double y) { return -depth(x, y); });
}

// The initial surface deformation: a Gaussian hump of radius 40 m off the centre, without a time axis.
void write_cf_hump(const fs::path& path, double amplitude) {
  write_cf_field(path, "eta", NC_FLOAT, "", [&](double x, double y) {
    return amplitude * std::exp(-((x - 20) * (x - 20) + (y + 10) * (y + 10)) / (40.0 * 40.0));
  });
}

const char* kCase = R"(title = "closed basin"
[run]
duration_s = 100
[physics]
min_flow_depth_m = 0.001
%FRICTION%
[[grid]]
name = "basin"
file = "basin.nc"
time_step_s = 0.25
%WALLS%
[initial]
surface_deformation = { file = "hump.nc" }
[output]
directory = "out"
[output.frames]
every_s = 5
)";

class ClosedBasin : public ScratchTest {
 protected:
  // Runs the case; returns the relative volume change at every frame.
  Outcome run_case(const std::function<double(double, double)>& depth, double amplitude, const std::string& walls,
                   const std::string& friction = "") {
    write_cf_grid(dir_ / "basin.nc", depth);
    write_cf_hump(dir_ / "hump.nc", amplitude);
    std::string text = kCase;
    text.replace(text.find("%WALLS%"), 7, walls);
    text.replace(text.find("%FRICTION%"), 10, friction);
    write_text(dir_ / "case.toml", text);
    return run_scarp(dir_, "run --quiet case.toml");
  }
  std::vector<double> run(const std::function<double(double, double)>& depth, double amplitude, const std::string& walls) {
    const Outcome o = run_case(depth, amplitude, walls);
    EXPECT_EQ(o.exit_code, 0) << o.err;
    EXPECT_NE(o.out.find("mass balance: water volume"), std::string::npos) << o.out;
    const std::vector<double> volume = read_all(dir_ / "out/basin_frames.nc", "water_volume");
    EXPECT_EQ(volume.size(), 21u);  // t = 0, 5, ..., 100 s
    // The log has one mass-balance line per frame.
    const std::string log = slurp(dir_ / "out/log.txt");
    size_t lines = 0;
    for (size_t at = log.find("water volume"); at != std::string::npos; at = log.find("water volume", at + 1)) ++lines;
    EXPECT_EQ(lines, volume.size() + 1);  // + the end-of-run line
    EXPECT_NE(log.find("found by standard_name 'height_above_mean_sea_level', an elevation: negated"), std::string::npos)
        << log;
    std::vector<double> drift;
    for (double v : volume) drift.push_back((v - volume.front()) / volume.front());
    return drift;
  }
  static double max_abs(const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m = std::max(m, std::fabs(x));
    return m;
  }
};

// A paraboloid bowl: 5 m deep at the centre, shoreline at r = 150 m, land up to 12.8 m at the corners.
double bowl(double x, double y) { return 5.0 * (1.0 - (x * x + y * y) / (150.0 * 150.0)); }

TEST_F(ClosedBasin, LakeAtRestKeepsItsVolumeExactly) {
  SCARP_SKIP_IN_FLOAT_BUILD("asserts a volume kept exactly in double");
  const std::vector<double> drift = run(bowl, 0.0, "");
  EXPECT_EQ(max_abs(drift), 0.0);
}

TEST_F(ClosedBasin, HumpInABowlWithBeaches) {
  const std::vector<double> drift = run(bowl, 0.3, "");
  std::printf("closed bowl with beaches: max relative volume drift %.3e over %zu frames\n", max_abs(drift), drift.size());
  EXPECT_LT(max_abs(drift), 1e-2);
  EXPECT_LT(drift.back(), -1e-3);  // the shoreline loses water (a measured property of the scheme, see above)
}

TEST_F(ClosedBasin, HumpInAFlatBasinWithVerticalWalls) {
  // 5 m deep inside |x|, |y| < 150 m, land outside; walls_at_depth_m = 0 turns the land into vertical walls.
  auto flat = [](double x, double y) { return std::max(std::fabs(x), std::fabs(y)) < 150 ? 5.0 : -1.0; };
  const std::vector<double> drift = run(flat, 0.3, "walls_at_depth_m = 0");
  std::printf("closed flat basin with walls: max relative volume drift %.3e over %zu frames\n", max_abs(drift),
              drift.size());
  EXPECT_LT(max_abs(drift), 1e-4);
  EXPECT_GT(max_abs(drift), 0.0);
}

// Cliffs' friction is explicit, g n^2 u|U| / h^(3/2): on the thin water of a wetting front a large n^2 makes it
// unstable. The run stops at the first stability sample ([run] check_every_steps = 10 steps of 0.25 s) whose state is
// not finite, with an error naming the time, the node and the grid, exit status 1, and the outputs so far in place
// and readable. (Before the samples, the frame at 15 s found it.)
TEST_F(ClosedBasin, SolutionThatBlowsUpStopsTheRunWithReadableOutputs) {
  const Outcome o = run_case(bowl, 0.3, "", "manning_n_squared = 0.01");
#if defined(SCARP_REAL_FLOAT)
  const std::string what = "the solution has a negative flow depth (celerity < 0)";  // float32 meets this first
#else
  const std::string what = "the solution is not finite";
#endif
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("scarp: error: case.toml: " + what + " at t = 12.5 s at node ("), std::string::npos) << o.err;
  EXPECT_NE(o.err.find(" m) of grid 'basin': the run stopped there"), std::string::npos) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  const std::vector<double> t = read_all(dir_ / "out/basin_frames.nc", "time");
  ASSERT_EQ(t.size(), 3u);  // 0, 5 and 10 s, the frames before it
  EXPECT_EQ(t.back(), 10.0);
  EXPECT_EQ(read_all(dir_ / "out/basin_maxima.nc", "max_elevation").size(), static_cast<size_t>(kN * kN));
  EXPECT_NE(slurp(dir_ / "out/log.txt").find("error: case.toml: " + what), std::string::npos);
}

}  // namespace
