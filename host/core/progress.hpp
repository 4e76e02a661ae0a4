// progress.hpp — the progress line of long runs, on stderr, rewritten in place at most every 2 s once the run
// has lasted 3 s (short runs print nothing):
//   t = 2878.4 of 3000000 s (0.1%), step 95946/100000000, 31971 steps/s (1.23e+07 node-steps/s), ETA 52:03
// Checks the clock once per step.
#pragma once

#include <chrono>
#include <cstdio>

namespace scarp {

class Progress {
 public:
  // quiet: print nothing. total_steps: steps of the run; t0 (s), dt (s): its start time and time step;
  // first_step: the steps taken before (a run resumed from a checkpoint), not counted in the rate.
  Progress(bool quiet, long total_steps, double t0, double dt, long first_step = 0)
      : quiet_(quiet), total_(total_steps), first_(first_step), t_end_(t0 + total_steps * dt), start_(clock::now()),
        last_(start_) {}

  // After step `step` (1-based), at model time t (s), on a grid of `nodes` nodes.
  void update(long step, double t, double nodes) {
    if (quiet_) return;
    const auto now = clock::now();
    if (now - last_ < std::chrono::seconds(2) || now - start_ < std::chrono::seconds(3)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = (step - first_) / elapsed;  // steps per wall-clock second
    const long eta = static_cast<long>(rate > 0 ? (total_ - step) / rate + 0.5 : 0);
    char eta_text[32];
    if (eta >= 3600)
      std::snprintf(eta_text, sizeof eta_text, "%ld:%02ld:%02ld", eta / 3600, eta / 60 % 60, eta % 60);
    else
      std::snprintf(eta_text, sizeof eta_text, "%ld:%02ld", eta / 60, eta % 60);
    std::fprintf(stderr, "\r  t = %.6g of %.6g s (%.1f%%), step %ld/%ld, %.0f steps/s (%.3g node-steps/s), ETA %s   ",
                 t, t_end_, total_ > 0 ? 100.0 * step / total_ : 100.0, step, total_, rate, rate * nodes, eta_text);
    shown_ = true;
  }
  // Ends the line (if one was shown).
  void finish() {
    if (shown_) std::fprintf(stderr, "\n");
  }

 private:
  using clock = std::chrono::steady_clock;
  bool quiet_;
  long total_;
  long first_;
  double t_end_;  // model time at the last step, s
  clock::time_point start_, last_;
  bool shown_ = false;
};

}  // namespace scarp
