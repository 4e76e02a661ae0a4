// profile.hpp — `--profile`: where the time of a run goes. The passes of the sweeps are timed by the backend
// (PassTimes: they then run one at a time over the whole grid); the host adds nesting feeds and output I/O.
#pragma once

#include <chrono>
#include <string>

#include <fmt/format.h>

#include "../../backends/backend.hpp"

namespace scarp {

struct PhaseProfile {
  PassTimes passes;     // front, update, shore, edge, max (and the line flags), from the backend
  double nesting = 0;   // child feeds: arrival test, interpolation, feed records, s
  double io = 0;        // screenshots / frames, gauges, maxima, s

  // Adds the wall time of `f()` to `slot`.
  template <class F>
  static void time(double& slot, F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    slot += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // The table: seconds and share of the time loop per phase; "other" is what the phases do not cover
  // (forcing interpolation, state downloads for outputs, bookkeeping).
  std::string table(double loop_seconds) const {
    std::string out = fmt::format("{:<12} {:>10} {:>7}\n", "phase", "seconds", "share");
    double covered = 0;
    auto row = [&](const char* name, double s) {
      covered += s;
      out += fmt::format("{:<12} {:>10.3f} {:>6.1f}%\n", name, s, loop_seconds > 0 ? 100 * s / loop_seconds : 0.0);
    };
    for (int p = 0; p < PassTimes::count; ++p) row(PassTimes::names[p], passes.seconds[p]);
    row("nesting", nesting);
    row("I/O", io);
    const double other = loop_seconds - covered;
    out += fmt::format("{:<12} {:>10.3f} {:>6.1f}%\n", "other", other, loop_seconds > 0 ? 100 * other / loop_seconds : 0.0);
    out += fmt::format("{:<12} {:>10.3f}\n", "time loop", loop_seconds);
    return out;
  }
};

}  // namespace scarp
