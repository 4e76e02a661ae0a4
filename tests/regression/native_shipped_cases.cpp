// The example cases shipped in cases/ run through `scarp run` and give their benchmark's numbers; cases/bp01.toml
// is the README's default case; cases/bp09.toml is checked against Cliffs' parameter files. Checked on its outputs: the maximum runup of the original program (docs/scheme.md
// §13.1: MaxE = 0.0851290524 at node 287), the runup-law comparison of the summary, the gauges placed by
// coordinates at their nearest nodes, the frame cadence of every_s = 0.09, and the first-arrival times.
#include <map>
#include <toml++/toml.h>

#include "host/cliffs/cliffs_params.hpp"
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

// The first-arrival check on its cadence (arrival_every_steps = 3 of dt = 0.03 s): every arrival time is a check
// time (a multiple of 0.09 s), at or after the node's arrival checked every step, and within one cadence of it
// where the wave, once above the threshold, stays above it for 3 steps. Exercises the run's wiring of
// Backend::update_arrival (the parity tests check the kernel itself).
TEST_F(ShippedCases, Bp01ArrivalChecksOnTheirCadence) {
  std::string text = slurp(kCases / "bp01.toml");
  for (size_t k = text.find("\"../data/"); k != std::string::npos; k = text.find("\"../data/", k))
    text.replace(k + 1, 7, std::string(SCARP_DATA_DIR) + "/");
  write_text(dir_ / "every.toml", text);
  const size_t at = text.find("arrival_threshold_m = 0.001");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "arrival_every_steps = 3\n");
  write_text(dir_ / "third.toml", text);
  ASSERT_EQ(run_scarp(dir_, "run --quiet --out every every.toml").exit_code, 0);
  ASSERT_EQ(run_scarp(dir_, "run --quiet --out third third.toml").exit_code, 0);
  const std::vector<double> a1 = read_all(dir_ / "every/beach_maxima.nc", "arrival_time");
  const std::vector<double> a3 = read_all(dir_ / "third/beach_maxima.nc", "arrival_time");
  ASSERT_EQ(a1.size(), a3.size());
  int arrived = 0, within_one_cadence = 0;
  for (size_t k = 0; k < a1.size(); ++k) {
    if (std::isnan(a3[k])) continue;
    ++arrived;
#if defined(SCARP_REAL_FLOAT)
    const double tolerance = 1e-4;  // the float build stores the times as float (docs/case-file.md)
#else
    const double tolerance = 1e-9;
#endif
    EXPECT_NEAR(a3[k] / 0.09, std::round(a3[k] / 0.09), tolerance) << "node " << k + 1 << ": " << a3[k];
    ASSERT_FALSE(std::isnan(a1[k])) << "node " << k + 1;
    EXPECT_GE(a3[k], a1[k] - tolerance) << "node " << k + 1;
    within_one_cadence += a3[k] - a1[k] < 0.09 - tolerance;
  }
  EXPECT_GT(arrived, 50);
  EXPECT_GT(within_one_cadence, arrived * 9 / 10);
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

// cases/bp09.toml follows Cliffs' parameter files of the Okushiri example (data/bp09_okushiri/cliffs_grids/
// params*.txt): `scarp convert-cliffs --child` makes one case of the five files, and per grid file the two cases
// have the same parent, walls, h_min, n^2, still-sea threshold and gauge nodes; both cases' time steps are Cliffs'
// own, read from the parameter files (4 / 1.5 / 0.6 / 0.5 / 0.2 s, which do not all divide their parents').
TEST_F(ShippedCases, Bp09CaseFollowsCliffsParameterFiles) {
  const fs::path params = fs::path(SCARP_DATA_DIR) / "bp09_okushiri/cliffs_grids";
  auto p = [&](const char* f) { return "'" + (params / f).string() + "'"; };
  fs::copy_file(fs::path(SCARP_DATA_DIR) / "bp09_okushiri/bottomdefBP9_h.nc", dir_ / "bottomdefBP9_h.nc");
  const Outcome c = run_scarp(dir_, "convert-cliffs -o converted.toml --child " + p("paramsMB06m.txt") + " --child " +
                                        p("paramsAO15m.txt") + " --child " + p("paramsOK03s.txt") + " --child " +
                                        p("paramsOK10s.txt") + " out/OK30 ./ 0 bottomdefBP9 " + p("paramsOK30s.txt"));
  ASSERT_EQ(c.exit_code, 0) << c.err;

  // Per grid file name: parent's file name, walls, h_min, n^2, threshold, time step, gauge nodes (i, j).
  struct GridFacts {
    std::string parent;
    double walls = -1, min_flow_depth_m = 0, n2 = 0, still_sea_threshold_m = 0, dt = 0;
    std::vector<std::pair<long, long>> gauges;
  };
  auto facts = [](const fs::path& file) {
    const toml::table t = toml::parse_file(file.string());
    const toml::table& phys = *t["physics"].as_table();
    std::map<std::string, std::string> file_of;  // grid name -> its file name
    std::map<std::string, GridFacts> out;
    const toml::array& grids = *t["grid"].as_array();
    for (const auto& g : grids)
      file_of[g.as_table()->at("name").value<std::string>().value()] =
          fs::path(g.as_table()->at("file").value<std::string>().value()).filename().string();
    std::string root;
    for (const auto& node : grids) {
      const toml::table& g = *node.as_table();
      GridFacts f;
      const std::string name = g["name"].value<std::string>().value();
      if (auto par = g["parent"].value<std::string>())
        f.parent = file_of.at(*par);
      else
        root = name;
      auto num = [&](const char* key, const toml::table& dflt) {
        auto v = g[key].value<double>();
        return v ? *v : *dflt[key].value<double>();
      };
      f.walls = g["walls_at_depth_m"].value<double>().value_or(-1);
      f.min_flow_depth_m = num("min_flow_depth_m", phys);
      f.n2 = num("manning_n_squared", phys);
      f.still_sea_threshold_m = num("still_sea_threshold_m", phys);
      f.dt = *g["time_step_s"].value<double>();
      out[file_of.at(name)] = f;
    }
    for (const auto& node : *t["gauge"].as_array()) {
      const toml::table& g = *node.as_table();
      if (!g.contains("i")) continue;  // gauges placed by coordinates (the shipped case's Aonae probes)
      const std::string grid = g["grid"].value<std::string>().value_or(root);
      out[file_of.at(grid)].gauges.emplace_back(*g["i"].value<long>(), *g["j"].value<long>());
    }
    return out;
  };
  const auto converted = facts(dir_ / "converted.toml");
  const auto shipped = facts(kCases / "bp09.toml");
  ASSERT_EQ(converted.size(), 5u);
  ASSERT_EQ(shipped.size(), 5u);
  for (const auto& [file, cv] : converted) {
    SCOPED_TRACE(file);
    ASSERT_TRUE(shipped.count(file));
    const GridFacts& sh = shipped.at(file);
    EXPECT_EQ(sh.parent, cv.parent);
    EXPECT_EQ(sh.walls, cv.walls);
    EXPECT_EQ(sh.min_flow_depth_m, cv.min_flow_depth_m);
    EXPECT_EQ(sh.n2, cv.n2);
    EXPECT_EQ(sh.still_sea_threshold_m, cv.still_sea_threshold_m);
    EXPECT_EQ(sh.gauges, cv.gauges);
    const std::string stem = file.substr(0, 4);  // OK30, OK10, OK03, AO15, MB06 -> paramsOK30s.txt, ...
    const fs::path pf = params / (stem == "AO15" || stem == "MB06" ? "params" + stem + "m.txt" : "params" + stem + "s.txt");
    const double cliffs_dt = scarp::read_cliffs_params(pf.string()).dt;
    EXPECT_EQ(sh.dt, cliffs_dt) << "cases/bp09.toml";
    EXPECT_EQ(cv.dt, cliffs_dt) << "converted";
  }
}

}  // namespace
