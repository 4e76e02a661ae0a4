// pass_dump.hpp — `--dump-dir DIR`: every field after every pass of every sweep, one file per pass, so that
// a divergence between two backends can be traced to the first pass and node that differ
// (`scarp dump-diff DIR_A DIR_B`).
//
// File DIR/<seq>_<x|y>_<pass>.bin, seq = 6-digit pass counter from 000000; little-endian:
//   int64 nx, ny, nlines; then cel, xvel, yvel, hmax, velmax, front_c, front_u, front_v (nx*ny doubles each,
//   x fastest), front_flags (nx*ny bytes), line_wet (nlines bytes: nx for the y-sweep, ny for the x-sweep).
#pragma once

#include <string>

#include "../backends/backend.hpp"

namespace scarp {

class PassDumper final : public PassObserver {
 public:
  PassDumper(const std::string& dir, int nx, int ny);  // creates dir
  void pass(Direction dir, const char* pass, const PassFields& fields) override;
  long passes() const { return seq_; }

 private:
  std::string dir_;
  int nx_, ny_;
  long seq_ = 0;
};

// The first difference between two dump directories, in pass order; "" if they are identical.
// Post-front scratch values are compared only on the lines swept in that pass.
std::string first_dump_difference(const std::string& dir_a, const std::string& dir_b);

}  // namespace scarp
