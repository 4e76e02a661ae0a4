// [source] faults in `scarp run` and `scarp deform` (host/core/fault_source.cpp, host/native/fault_inputs.cpp):
// an instantaneous fault computes, to the last bit, what the bottom_deformation file of its own `scarp deform`
// computes; a kinematic rupture raises the surface over its rise time and ends where the instantaneous one
// starts; the uplift of a thrust is up over the hanging wall; bad faults are one-line errors with exit 1 and no
// output.
#include <cmath>

#include "native_support.hpp"

using namespace native_test;

namespace {

// A 121 x 81 Cartesian basin, 3000 m deep, 1 km spacing.
void write_basin(const fs::path& path) {
  GridFile g;
  for (int i = 0; i <= 120; ++i) g.x.push_back(1000.0 * i);
  for (int j = 0; j <= 80; ++j) g.y.push_back(1000.0 * j);
  g.depth.assign(g.x.size() * g.y.size(), 3000.0);
  g.write(path);
}

const char* kFault = R"(
[[source.fault]]
strike_deg = 30
dip_deg = 20
rake_deg = 90
slip_m = 4
length_km = 40
width_km = 20
depth_km = 3
reference = "top-center"
x_m = 60000
y_m = 40000
)";

// kFault turned to strike 0 (north) with its top-center at (x_m, 40 km): its surface projection spans x .. x + 18.8
// km (the bottom edge east of the top one), y 20 .. 60 km.
std::string edge_fault(const std::string& x_m) {
  std::string s = kFault;
  s.replace(s.find("strike_deg = 30"), 15, "strike_deg = 0");
  s.replace(s.find("x_m = 60000"), 11, "x_m = " + x_m);
  return s;
}

std::string basin_case(const std::string& inputs) {
  return std::string("[run]\nsteps = 40\n[physics]\nmin_flow_depth_m = 0.01\n[[grid]]\nname = \"basin\"\n"
                     "file = \"basin.nc\"\ntime_step_s = 2\n[output.frames]\nevery_steps = 10\n") +
         inputs;
}

class FaultSource : public ScratchTest {
 protected:
  void SetUp() override {
    ScratchTest::SetUp();
    write_basin(dir_ / "basin.nc");
  }
};

TEST_F(FaultSource, InstantaneousFaultIsTheBottomDeformationOfItsDeformFile) {
  write_text(dir_ / "fault.toml", basin_case(kFault));
  const Outcome d = run_scarp(dir_, "deform fault.toml --out deform");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const std::vector<double> uz = read_all(dir_ / "deform/basin_deformation.nc", "uz");
  // A thrust: up to about a third of the slip over the hanging wall, a smaller trough beyond.
  const auto [lo, hi] = std::minmax_element(uz.begin(), uz.end());
  EXPECT_GT(*hi, 0.8);
  EXPECT_LT(*hi, 2.0);
  EXPECT_LT(*lo, 0.0);
  EXPECT_GT(*lo, -*hi);
  write_text(dir_ / "file.toml",
             basin_case("[initial]\nbottom_deformation = { file = \"deform/basin_deformation.nc\", "
                        "variable = \"bottom_uplift\" }\n"));
  const Outcome a = run_scarp(dir_, "run --quiet --out a fault.toml");
  const Outcome b = run_scarp(dir_, "run --quiet --out b file.toml");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  for (const char* v : {"eta", "u", "v"})
    EXPECT_EQ(read_all(dir_ / "a/basin_frames.nc", v), read_all(dir_ / "b/basin_frames.nc", v)) << v;
  const std::vector<double> eta0 = read_all(dir_ / "a/basin_frames.nc", "eta");
  const std::vector<double> lift = read_all(dir_ / "deform/basin_deformation.nc", "bottom_uplift");
  for (size_t k = 0; k < lift.size(); ++k) ASSERT_FLOAT_EQ(eta0[k], lift[k]) << k;  // the first frame: the uplift
}

TEST_F(FaultSource, KinematicRuptureRaisesTheSurfaceOverItsRiseTime) {
  std::string kinematic = kFault;
  kinematic += "rupture_time_s = 20\nrise_time_s = 40\n";
  write_text(dir_ / "k.toml", basin_case(kinematic));
  const Outcome k = run_scarp(dir_, "run --quiet --out k k.toml");
  ASSERT_EQ(k.exit_code, 0) << k.err;
  const std::vector<double> eta = read_all(dir_ / "k/basin_frames.nc", "eta");  // frames at 0, 20, 40, 60, 80 s
  const size_t n = 121 * 81;
  ASSERT_EQ(eta.size(), 5 * n);
  auto peak = [&](int frame) { return *std::max_element(eta.begin() + frame * n, eta.begin() + (frame + 1) * n); };
  // still water: eta = c*c/g - d is 0 in the double build's frames; float32 celerities leave up to ~1e-3 m
#if defined(SCARP_REAL_FLOAT)
  const double still = 1e-3;
#else
  const double still = 0.0;
#endif
  EXPECT_LE(std::fabs(peak(0)), still);  // before the rupture
  EXPECT_LE(std::fabs(peak(1)), still);  // at its start
  EXPECT_GT(peak(2), 0.3);  // half way up
  EXPECT_GT(peak(3), peak(2));
  write_text(dir_ / "deform.toml", basin_case(kFault));
  ASSERT_EQ(run_scarp(dir_, "deform deform.toml --out d").exit_code, 0);
  const std::vector<double> uz = read_all(dir_ / "d/basin_deformation.nc", "uz");
  EXPECT_GT(peak(2), 0.3 * *std::max_element(uz.begin(), uz.end()));
  EXPECT_LT(peak(2), 0.7 * *std::max_element(uz.begin(), uz.end()));
}

// The basin spans x 0 .. 120 km: a fault from x = 115 km has its centroid (124.4 km) outside but its top part over
// the basin, which gets that part of the deformation; at 121 km (BadFaultsAreOneLineErrors) it misses the basin.
TEST_F(FaultSource, FaultPartlyOverTheGridIsAllowed) {
  write_text(dir_ / "edge.toml", basin_case(edge_fault("115000")));
  const Outcome d = run_scarp(dir_, "deform edge.toml --out deform");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const std::vector<double> uz = read_all(dir_ / "deform/basin_deformation.nc", "uz");
  EXPECT_GT(*std::max_element(uz.begin(), uz.end()), 0.3);
}

// A finite-fault model as a CSV on a geographic grid (41 x 41 nodes of 0.05 deg around 141 E, 38 N): two adjacent
// subfaults in one file deform the grid by the sum of what each deforms alone, at every node to the last bit
// (each grid sums its subfaults at its own nodes, in double).
TEST_F(FaultSource, SubfaultsFileOnAGeographicGridIsTheSumOfItsSubfaults) {
  GridFile g;
  g.spherical = true;
  for (int i = 0; i <= 40; ++i) g.x.push_back(140.0 + 0.05 * i);
  for (int j = 0; j <= 40; ++j) g.y.push_back(37.0 + 0.05 * j);
  g.depth.assign(g.x.size() * g.y.size(), 3000.0);
  g.write(dir_ / "geo.nc");
  const std::string header = "strike_deg,dip_deg,rake_deg,slip_m,length_km,width_km,depth_km,reference,"
                             "longitude_deg,latitude_deg\n";
  const std::string south = "10,15,90,3,25,20,8,centroid,141.0,37.89\n";
  const std::string north = "10,15,80,5,25,20,8,centroid,141.04,38.11\n";
  const struct {
    const char* name;
    std::string rows;
  } files[] = {{"both", south + north}, {"south", south}, {"north", north}};
  for (const auto& f : files) {
    write_text(dir_ / (std::string(f.name) + ".csv"), header + f.rows);
    write_text(dir_ / (std::string(f.name) + ".toml"),
               std::string("[run]\nsteps = 1\n[physics]\nmin_flow_depth_m = 0.01\n[[grid]]\nname = \"geo\"\n"
                           "file = \"geo.nc\"\ntime_step_s = 2\n[source]\nsubfaults_file = \"") +
                   f.name + ".csv\"\n");
    const Outcome o = run_scarp(dir_, std::string("deform ") + f.name + ".toml --out " + f.name);
    ASSERT_EQ(o.exit_code, 0) << o.err;
  }
  const std::vector<double> both = read_all(dir_ / "both/geo_deformation.nc", "uz");
  const std::vector<double> a = read_all(dir_ / "south/geo_deformation.nc", "uz");
  const std::vector<double> b = read_all(dir_ / "north/geo_deformation.nc", "uz");
  ASSERT_EQ(both.size(), 41u * 41u);
  for (size_t k = 0; k < both.size(); ++k) ASSERT_EQ(both[k], a[k] + b[k]) << k;
  EXPECT_GT(*std::max_element(both.begin(), both.end()), 0.5);
}

TEST_F(FaultSource, BadFaultsAreOneLineErrors) {
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = kFault;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  const struct {
    std::string inputs, expected;
  } cases[] = {
      {with("dip_deg = 20", "dip_deg = 95"), "'dip_deg' must be in (0, 90], found 95"},
      {with("dip_deg = 20", "dip_deg = 0"), "'dip_deg' must be in (0, 90], found 0"},
      {with("length_km = 40", "length_km = -4"), "'length_km' must be > 0, found -4"},
      {with("depth_km = 3", "depth_km = -1"), "'depth_km' must be >= 0, found -1"},
      {with("x_m = 60000", "x_m = 900000"), "is outside every grid"},
      {edge_fault("121000"), "is outside every grid"},
      {with("reference = \"top-center\"", "reference = \"top\""), "must be \"centroid\", \"top-center\""},
      {with("x_m = 60000\ny_m = 40000", "longitude_deg = 1\nlatitude_deg = 2"), "but the grids are Cartesian"},
      {"[source]\nsubfaults_file = \"f.csv\"\n", "f.csv:2: 'dip_deg' = \"abc\" is not a number"},
      {"[source]\nsubfaults_file = \"g.csv\"\n", "g.csv:2: 'rake_deg' is missing (no such column)"},
  };
  write_text(dir_ / "f.csv", "strike_deg,dip_deg,rake_deg,slip_m,length_km,width_km,depth_km,reference,x_m,y_m\n"
                             "0,abc,90,1,10,5,3,centroid,60000,40000\n");
  write_text(dir_ / "g.csv", "strike_deg,dip_deg,slip_m,length_km,width_km,depth_km,reference,x_m,y_m\n"
                             "0,10,1,10,5,3,centroid,60000,40000\n");
  for (const auto& c : cases) {
    write_text(dir_ / "bad.toml", basin_case(c.inputs));
    for (const char* command : {"run --quiet --out out bad.toml", "deform bad.toml --out out"}) {
      const Outcome o = run_scarp(dir_, command);
      EXPECT_EQ(o.exit_code, 1) << c.inputs;
      EXPECT_NE(o.err.find(c.expected), std::string::npos) << o.err;
      EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
      EXPECT_FALSE(fs::exists(dir_ / "out")) << command;
    }
  }
}

}  // namespace
