// demo.hpp — the embedded default case: BP1, a solitary wave (H/d = 0.0185) on a 1:19.85 beach, run with
// Cliffs' own example inputs shipped in data/bp01_analytic_beach/cliffs_inputs.
#pragma once

#include <string>

namespace scarp {

struct DemoResult {
  double runup = 0;           // maximum run-up R/d: the largest MaxE over ever-wet nodes (d = 1 m)
  double runup_x = 0;         // where it occurred, x/d
  double runup_law = 0;       // Synolakis' runup law 2.831 sqrt(cot beta) (H/d)^(5/4)
  double relative_error = 0;  // (runup - runup_law) / runup_law
  std::string outputs;        // output prefix
};

// Runs the case into out_dir (created if needed) and prints the runup and its error against the runup law.
DemoResult run_demo(const std::string& data_dir, const std::string& out_dir, const std::string& backend, bool quiet);

}  // namespace scarp
