// pass_dump.hpp — `--dump-dir DIR`: every field after every pass of every sweep, one file per pass, so that
// a divergence between two backends can be traced to the first pass and node that differ
// (`scarp dump-diff DIR_A DIR_B`).
//
// Only the passes of time steps first_step..last_step (1-based, counted by the end-of-step "max" pass) are
// written, so that a divergence late in a long run can be looked at without dumping every step before it;
// seq still counts every pass, so the same window in two runs gives the same file names.
//
// File DIR/<seq>_<x|y>_<pass>.bin, seq = 6-digit pass counter from 000000; little-endian:
//   int64 nx, ny, nlines; then cel, xvel, yvel, hmax, velmax, front_c, front_u, front_v (nx*ny doubles each,
//   x fastest), front_flags (nx*ny bytes), line_wet (nlines bytes: nx for the y-sweep, ny for the x-sweep).
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "../../backends/backend.hpp"

namespace scarp {

class PassDumper final : public PassObserver {
 public:
  // Creates dir. Steps first_step..last_step are dumped (default: all).
  PassDumper(const std::string& dir, int nx, int ny, long first_step = 1, long last_step = -1);
  void pass(Direction dir, const char* pass, const PassFields& fields) override;
  long passes() const { return seq_; }

 private:
  std::string dir_;
  int nx_, ny_;
  long first_step_, last_step_;  // last_step_ < 0: no upper bound
  long seq_ = 0;                 // passes seen, dumped or not
  long step_ = 1;                // the time step the next pass belongs to
};

// The first difference between two dump directories, in pass order; "" if they are identical.
// Post-front scratch values are compared only on the lines swept in that pass.
std::string first_dump_difference(const std::string& dir_a, const std::string& dir_b);

// `--dump-dir DIR [--dump-steps FIRST:LAST]` of a run (both modes): a dumper observing `backend` for a grid of
// nx x ny nodes, or null when dir is "". Keep it alive as long as the backend steps.
std::unique_ptr<PassDumper> attach_pass_dumper(Backend& backend, const std::string& dir, const std::string& steps,
                                               int nx, int ny);

// "A:B" (or "A", one step) -> {A, B}; an error names the option if the text is not two steps A <= B.
std::pair<long, long> parse_dump_steps(const std::string& text);

}  // namespace scarp
