// backend_shared.hpp — code the backends share and the host does not see: the kernels' sweep parameters and the
// hand-over of a pass's fields to a PassObserver (--dump-dir).
#pragma once

#include <chrono>
#include <cstddef>
#include <vector>

#include "../kernels/sweep.h"
#include "backend.hpp"

namespace scarp {

// The fixed parameters of the sweep kernels (kernels/sweep.h), rounded to scarp_real.
scarp_sweep_params sweep_params(const SweepGeometry& g);

// What a device backend copies back for a pass observer (the arrays of PassFields, in its order);
// line_wet_swept holds the line flags from the first swept line on (the device layout).
struct PassCopies {
  std::vector<double> cel, xvel, yvel, hmax, velmax, front_c, front_u, front_v;
  std::vector<unsigned char> front_flags, line_wet_swept;
};
// Hands the copies to the observer as PassFields, the line flags by line index.
void report_pass(PassObserver& observer, const SweepGeometry& g, Direction dir, const char* pass,
                 const PassCopies& copies);

// Throws Error("<backend> backend: ...") unless rectangle r lies inside the grid (read_rect / write_rect).
void check_rect(const NodeRect& r, const SweepGeometry& g, const char* backend);

// Rounds a sweep's boundary forcing (SweepForcing: 3 values per line at each end, `lines` lines) into the
// staging arrays `low` and `high` (3*lines values each) of a float build.
void stage_forcing(const SweepForcing& forcing, size_t lines, scarp_real* low, scarp_real* high);

// The per-pass wall clock of --profile: lap(pass) adds the time since the previous lap (or since construction)
// to the timer's entry for that pass; without a timer (null) it does nothing. The caller waits for the device
// before a lap.
class PassClock {
 public:
  explicit PassClock(PassTimes* timer) : timer_(timer), start_(std::chrono::steady_clock::now()) {}
  void lap(int pass) {
    if (!timer_) return;
    const auto now = std::chrono::steady_clock::now();
    timer_->seconds[pass] += std::chrono::duration<double>(now - start_).count();
    start_ = now;
  }

 private:
  PassTimes* timer_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace scarp
