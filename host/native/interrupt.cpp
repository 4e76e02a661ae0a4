// interrupt.cpp — the SIGINT/SIGTERM flag of `scarp run`.
#include "interrupt.hpp"

#include <time.h>

namespace scarp::native {

namespace {
volatile std::sig_atomic_t g_signal = 0;  // the first signal, 0 if none
volatile std::sig_atomic_t g_first_s = 0;  // when it came, whole seconds of CLOCK_MONOTONIC

std::sig_atomic_t now_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);  // async-signal-safe
  return static_cast<std::sig_atomic_t>(ts.tv_sec);
}

extern "C" void on_signal(int s) {
  if (g_signal == 0) {
    g_first_s = now_s();
    g_signal = s;
    return;
  }
  if (now_s() - g_first_s <= InterruptGuard::kGraceSeconds) return;  // the same request, sent twice
  std::signal(s, SIG_DFL);  // insisted on: end at once
  std::raise(s);
}
}  // namespace

InterruptGuard::InterruptGuard() {
  g_signal = 0;
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);  // one handler at a time
  sigaddset(&action.sa_mask, SIGTERM);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

bool InterruptGuard::requested() { return g_signal != 0; }

int InterruptGuard::signal_number() { return g_signal; }

const char* InterruptGuard::signal_name(int signal_number) { return signal_number == SIGTERM ? "SIGTERM" : "SIGINT"; }

}  // namespace scarp::native
