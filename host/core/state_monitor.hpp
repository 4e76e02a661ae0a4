// state_monitor.hpp — stability diagnostics of a run, sampled every N steps of each grid: the peak Courant number
// with where and when it occurred, a warning the first time it exceeds 1, and a stop at the first node whose state
// is not finite or has a negative celerity (a negative flow depth). A sink of the engine (NestTree::GridSink): it
// reads the backend's state (the OpenMP backend's own arrays, no copy; other backends download it) only when a
// sample is due.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "nest_tree.hpp"
#include "start_up.hpp"

namespace scarp {

// The first node (index j*nx + i) whose cel, xvel or yvel is not finite or whose cel is negative, and what is wrong
// with it; node = -1 when every node is sound.
struct UnsoundNode {
  long long node = -1;
  const char* what = "";  // "is not finite" or "has a negative flow depth (celerity < 0)"
};
UnsoundNode first_unsound_node(const State& state);
// The same over the nodes of `region` (an MPI rank's own nodes) of a state of the grid's held nodes; the node is
// given by its whole-grid index.
UnsoundNode first_unsound_node(const State& state, const Grid& grid, const NodeRect& region);
// The same of a solver's current state; in block mode each rank scans its own nodes and the first of them is taken
// (collective).
UnsoundNode first_unsound_node(Solver& solver);

class StateMonitor final : public NestTree::GridSink {
 public:
  // The largest Courant number a grid's samples found, and the model time of that sample, s.
  struct Peak {
    CourantNumber courant;
    double t = 0;
  };
  // Samples after every `every_steps` steps of each grid and at its start. `warn` receives a one-line message the
  // first time a grid's Courant number exceeds 1; `fail` one naming the grid, node and time at the first unsound
  // node (the mode stops the run there).
  StateMonitor(NestTree& tree, long every_steps, std::function<void(const std::string&)> warn,
               std::function<void(int grid, long long node, const char* what, double t)> fail);
  void stepped(int g, long step, double t) override;
  const Peak& peak(int g) const { return peaks_[static_cast<size_t>(g)]; }
  long samples() const { return samples_; }

 private:
  NestTree& tree_;
  long every_steps_;
  std::function<void(const std::string&)> warn_;
  std::function<void(int, long long, const char*, double)> fail_;
  std::vector<ShortestSpacing> spacing_;  // per grid
  std::vector<Peak> peaks_;               // per grid
  std::vector<bool> warned_;              // per grid: the Courant warning was given
  bool failed_ = false;
  long samples_ = 0;
};

}  // namespace scarp
