// state_monitor.cpp — the run's sampled stability diagnostics (state_monitor.hpp).
#include "state_monitor.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace scarp {

UnsoundNode first_unsound_node(const State& s) {
  auto finite = [&](size_t k) { return std::isfinite(s.cel[k]) && std::isfinite(s.xvel[k]) && std::isfinite(s.yvel[k]); };
  const long long n = static_cast<long long>(s.cel.size());
  long long first = n;  // the smallest unsound index (every node is scanned: a sound state, the usual one, needs it)
#pragma omp parallel for reduction(min : first) schedule(static) if (s.cel.size() >= kParallelScanNodes)
  for (long long k = 0; k < n; ++k)
    if (!finite(static_cast<size_t>(k)) || s.cel[static_cast<size_t>(k)] < 0) first = std::min(first, k);
  if (first == n) return {};
  return {first, finite(static_cast<size_t>(first)) ? "has a negative flow depth (celerity < 0)" : "is not finite"};
}

StateMonitor::StateMonitor(NestTree& tree, long every_steps, std::function<void(const std::string&)> warn,
                           std::function<void(int, long long, const char*, double)> fail)
    : tree_(tree), every_steps_(every_steps), warn_(std::move(warn)), fail_(std::move(fail)),
      peaks_(static_cast<size_t>(tree.size())), warned_(static_cast<size_t>(tree.size()), false) {
  for (int g = 0; g < tree.size(); ++g) spacing_.emplace_back(tree.grid(g));
}

void StateMonitor::stepped(int g, long step, double t) {
  if (failed_ || step % every_steps_ != 0) return;
  ++samples_;
  Solver& solver = tree_.solver(g);
  const State& s = solver.state();
  const Grid& grid = tree_.grid(g);
  if (const UnsoundNode bad = first_unsound_node(s); bad.node >= 0) {
    failed_ = true;
    fail_(g, bad.node, bad.what, t);
    return;
  }
  const CourantNumber now = max_courant_number(grid, spacing_[static_cast<size_t>(g)], solver.scalars().dt, s,
                                               solver.celmin());
  Peak& peak = peaks_[static_cast<size_t>(g)];
  if (now.value > peak.courant.value) peak = {now, t};
  if (now.value > 1 && !warned_[static_cast<size_t>(g)]) {
    warned_[static_cast<size_t>(g)] = true;
    const size_t k = grid.at(now.i, now.j);
    warn_(fmt::format("grid '{}': Courant number {:.3g} > 1 at t = {} s at node ({}, {}) (x = {:g}, y = {:g}, depth "
                      "{:g} m): |u| + c = {:.4g} m/s over {:.4g} m; the run may blow up (a time step <= {:.3g} s is "
                      "stable there)",
                      tree_.name(g), now.value, t, now.i + 1, now.j + 1, grid.x[static_cast<size_t>(now.i)],
                      grid.y[static_cast<size_t>(now.j)], grid.dep[k], now.speed, now.spacing, now.stable_dt));
  }
}

}  // namespace scarp
