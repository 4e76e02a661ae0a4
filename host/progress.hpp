// progress.hpp — the progress line of long runs: simulated time, steps/s and ETA, at most every 2 s on
// stderr, only when the run has lasted more than a few seconds. Checks the clock once per step.
#pragma once

#include <chrono>
#include <cstdio>

namespace scarp {

class Progress {
 public:
  Progress(bool quiet, long total_steps, double t0, double dt)
      : quiet_(quiet), total_(total_steps), t0_(t0), dt_(dt), start_(clock::now()), last_(start_) {}

  void update(long step, double t, double nodes) {
    if (quiet_) return;
    const auto now = clock::now();
    if (now - last_ < std::chrono::seconds(2) || now - start_ < std::chrono::seconds(3)) return;
    last_ = now;
    const double el = std::chrono::duration<double>(now - start_).count();
    const double rate = step / el;
    const double eta = rate > 0 ? (total_ - step) / rate : 0;
    std::fprintf(stderr, "\r  t = %.2f s (step %ld/%ld)  %.1f steps/s  %.3g node-steps/s  ETA %.0f s   ", t, step,
                 total_, rate, rate * nodes, eta);
    shown_ = true;
    (void)t0_;
    (void)dt_;
  }
  void finish() {
    if (shown_) std::fprintf(stderr, "\n");
  }

 private:
  using clock = std::chrono::steady_clock;
  bool quiet_;
  long total_;
  double t0_, dt_;
  clock::time_point start_, last_;
  bool shown_ = false;
};

}  // namespace scarp
