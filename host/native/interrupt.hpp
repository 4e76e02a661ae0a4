// interrupt.hpp — Ctrl-C during `scarp run`: while an InterruptGuard lives, the first SIGINT only sets a flag
// that the time loop polls once per step, so the run stops after the current step, writes its maxima and closes
// its files (they stay readable). The flag's handler is reset by that first signal: a second SIGINT ends the
// program at once, as usual.
#pragma once

#include <csignal>

namespace scarp::native {

class InterruptGuard {
 public:
  InterruptGuard();   // installs the handler and clears the flag
  ~InterruptGuard();  // restores the previous handler
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  // True once SIGINT arrived.
  static bool requested();

 private:
  struct sigaction previous_ {};
};

}  // namespace scarp::native
