// interrupt.hpp — Ctrl-C (SIGINT) and SIGTERM during `scarp run`: while an InterruptGuard lives, the first such
// signal only sets a flag that the time loop polls once per step, so the run stops after the current step, writes
// its maxima and closes its files (they stay readable). More signals within kGraceSeconds (2 to 3 s) of the first are taken
// as the same request (`timeout -s INT` and a terminal send one to each process of a group, a batch system may
// send SIGTERM twice); one later than that ends the program at once, as usual.
#pragma once

#include <csignal>

namespace scarp::native {

class InterruptGuard {
 public:
  static constexpr int kGraceSeconds = 2;  // whole seconds of the monotonic clock: 2 to 3 s
  InterruptGuard();   // installs the handlers and clears the flag
  ~InterruptGuard();  // restores the previous handlers
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  // True once SIGINT or SIGTERM arrived.
  static bool requested();
  // The first signal that arrived (SIGINT or SIGTERM), 0 if none.
  static int signal_number();
  // "SIGINT", "SIGTERM".
  static const char* signal_name(int signal_number);

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

}  // namespace scarp::native
