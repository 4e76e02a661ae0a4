// state_monitor.cpp — the run's sampled stability diagnostics (state_monitor.hpp).
#include "state_monitor.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "parallel.hpp"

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

UnsoundNode first_unsound_node(const State& s, const Grid& grid, const NodeRect& r) {
  for (int j = r.j0; j < r.j0 + r.ny; ++j)
    for (int i = r.i0; i < r.i0 + r.nx; ++i) {
      const size_t k = grid.held_at(i, j);
      const bool finite = std::isfinite(s.cel[k]) && std::isfinite(s.xvel[k]) && std::isfinite(s.yvel[k]);
      if (!finite || s.cel[k] < 0)
        return {static_cast<long long>(grid.at(i, j)), finite ? "has a negative flow depth (celerity < 0)" : "is not finite"};
    }
  return {};
}

namespace {
// An MPI run: the monitor's two scans over each rank's own nodes, merged so that the answers are the one-process
// scans' (the first unsound node in memory order; the largest Courant number, the first in memory order of equals).
struct BlockScan {
  UnsoundNode bad;
  CourantNumber courant;
};
BlockScan scan_blocks(Solver& solver, const Grid& grid, const ShortestSpacing& spacing) {
  const BlockExchange& b = *solver.blocks();
  BlockScan out;
  out.bad = first_unsound_node(solver);
  const CourantNumber c =
      max_courant_number(grid, spacing, solver.scalars().dt, solver.local_state(), solver.celmin(), &b.owned());
  out.courant = max_courant_over_ranks(c, grid.nx);
  return out;
}
}  // namespace

UnsoundNode first_unsound_node(Solver& solver) {
  const BlockExchange* b = solver.blocks();
  if (!b) return first_unsound_node(solver.state());
  const UnsoundNode mine = first_unsound_node(solver.local_state(), solver.grid(), b->owned());
  std::vector<double> all;
  b->gather_values({static_cast<double>(mine.node), mine.node >= 0 && mine.what[0] == 'i' ? 1.0 : 0.0}, all);
  UnsoundNode first;
  for (size_t r = 0; 2 * r < all.size(); ++r)
    if (all[2 * r] >= 0 && (first.node < 0 || static_cast<long long>(all[2 * r]) < first.node))
      first = {static_cast<long long>(all[2 * r]), all[2 * r + 1] != 0 ? "is not finite" : "has a negative flow depth (celerity < 0)"};
  return first;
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
  const Grid& grid = tree_.grid(g);
  BlockScan scan;
  if (solver.blocks()) {
    scan = scan_blocks(solver, grid, spacing_[static_cast<size_t>(g)]);
  } else {
    const State& s = solver.state();
    scan.bad = first_unsound_node(s);
    if (scan.bad.node < 0)
      scan.courant = max_courant_number(grid, spacing_[static_cast<size_t>(g)], solver.scalars().dt, s, solver.celmin());
  }
  if (const UnsoundNode bad = scan.bad; bad.node >= 0) {
    failed_ = true;
    fail_(g, bad.node, bad.what, t);
    return;
  }
  const CourantNumber now = scan.courant;
  Peak& peak = peaks_[static_cast<size_t>(g)];
  if (now.value > peak.courant.value) peak = {now, t};
  if (now.value > 1 && !warned_[static_cast<size_t>(g)]) {
    warned_[static_cast<size_t>(g)] = true;
    warn_(fmt::format("grid '{}': Courant number {:.3g} > 1 at t = {} s at node ({}, {}) (x = {:g}, y = {:g}, depth "
                      "{:g} m): |u| + c = {:.4g} m/s over {:.4g} m; the run may blow up (a time step <= {:.3g} s is "
                      "stable there)",
                      tree_.name(g), now.value, t, now.i + 1, now.j + 1, grid.x[static_cast<size_t>(now.i)],
                      grid.y[static_cast<size_t>(now.j)], now.depth, now.speed, now.spacing, now.stable_dt));
  }
}

}  // namespace scarp
