// demo.cpp — the default case of the README.
#include "demo.hpp"

#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "../cliffs/cliffs_run.hpp"
#include "../../backends/error.hpp"
#include "../../kernels/portable.h"
#include "../core/netcdf.hpp"

namespace scarp {

DemoResult run_demo(const std::string& data_dir, const std::string& out_dir, const std::string& backend, bool quiet) {
  const std::string inputs = data_dir + "/bp01_analytic_beach/cliffs_inputs/";
  if (!std::filesystem::exists(inputs + "slpbeach_params.txt"))
    throw Error(inputs + "slpbeach_params.txt: the demo's input files are missing (use --data DIR)");
  std::filesystem::create_directories(out_dir);
  CliffsRunOptions o;
  o.args = {out_dir + "/bp1", inputs, "0", "solitary.0185", inputs + "slpbeach_params.txt"};
  o.backend = backend;
  o.quiet = quiet;
  CliffsRunSummary s = run_cliffs(o);

  DemoResult r;
  r.outputs = out_dir + "/bp1";
  NcFile m(r.outputs + "_maxwave.nc", NcFile::Mode::read);
  auto E = m.read_float(m.find_var("MaxE"));
  auto x = m.read_double(m.find_var("xxx"));
  r.runup = -1e30;
  for (size_t k = 0; k < E.size(); ++k) {
    if (E[k] == static_cast<float>(SCARP_CLIFFS_FILL)) continue;
    if (E[k] > r.runup) {
      r.runup = E[k];
      r.runup_x = x[k];
    }
  }
  const double H = 0.0185, cot_beta = 19.85;
  r.runup_law = 2.831 * std::sqrt(cot_beta) * std::pow(H, 1.25);
  r.relative_error = (r.runup - r.runup_law) / r.runup_law;
  fmt::print("BP1 solitary wave H/d = {} on a 1:{} beach, {} steps to t = {:.2f} s ({:.2f} s wall, {:.3g} node-steps/s)\n",
             H, cot_beta, s.steps, s.t_end, s.wall_seconds, s.node_steps_per_second);
  fmt::print("maximum runup R/d = {:.4f} at x/d = {:.3f}; runup law 2.831 sqrt(cot b) (H/d)^1.25 = {:.4f}; error {:+.1f}%"
             " (Cliffs reports 0.087)\n",
             r.runup, r.runup_x, r.runup_law, 100 * r.relative_error);
  fmt::print("water volume: relative change {:.2e} over the run (waves leave through the open sea boundary)\n",
             s.volume_start > 0 ? (s.volume_end - s.volume_start) / s.volume_start : 0.0);
  fmt::print("outputs: {}_{{sea_h,sea_u,maxwave}}.nc and {}_log.txt\n", r.outputs, r.outputs);
  return r;
}

}  // namespace scarp
