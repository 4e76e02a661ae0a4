// nesting.cpp — the nest tree's time loop.
#include "nesting.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "error.hpp"

namespace scarp {

NestTree::NestTree(std::vector<GridSetup> grids, double t_start) : t_start_(t_start) {
  if (grids.empty()) throw Error("nest tree: no grid");
  if (grids[0].parent != -1) throw Error("nest tree: the first grid must be the root");
  nodes_.resize(grids.size());
  for (size_t g = 0; g < grids.size(); ++g) {
    Node& n = nodes_[g];
    n.setup = std::move(grids[g]);
    const GridSetup& s = n.setup;
    if (!(s.dt > 0)) throw Error(fmt::format("grid '{}': its time step must be > 0, found {} s", s.name, s.dt));
    if (g > 0) {
      if (s.parent < 0 || static_cast<size_t>(s.parent) >= g)
        throw Error("grid '" + s.name + "': its parent must be listed before it");
      Node& p = nodes_[static_cast<size_t>(s.parent)];
      if (s.grid.nx < 3 || s.grid.ny < 3 || p.setup.grid.nx < 3 || p.setup.grid.ny < 3)
        throw Error("grid '" + s.name + "': nesting needs 2-D grids (parent and child at least 3 x 3)");
      if (s.grid.spherical != p.setup.grid.spherical)
        throw Error("grid '" + s.name + "': a child must use the coordinates of its parent (metres in metres, "
                    "degrees in degrees)");
      // Throws if the child is not inside its parent. The arrival test uses the parent's threshold and h_min, as
      // a Cliffs parent run writing the child's feed files does.
      n.feed = std::make_unique<ChildFeed>(s.name, s.grid.x, s.grid.y, p.setup.grid, p.setup.cuke, p.setup.ground);
      n.input = std::make_shared<BoundaryInput>(s.grid, s.cuke);
      p.children.push_back(static_cast<int>(g));
    } else {
      n.input = s.file_input;
    }
    n.solver = std::make_unique<Solver>(s.grid, s.dt, s.ground, s.crough, s.backend, s.backend_options);
    n.west.assign(3 * static_cast<size_t>(s.grid.ny), 0.0);
    n.east = n.west;
    n.south.assign(3 * static_cast<size_t>(s.grid.nx), 0.0);
    n.north = n.south;
  }
}

void NestTree::start() {
  Node& root = nodes_[0];
  root.t = root.t_start = t_start_;
  root.solver->set_state(root.setup.initial_state(root.t));
  root.started = true;
  if (hook_) hook_(0, 0, root.t);
  feed_children(0);
}

// The children of grid g get the parent's record at its current time (if the wave has arrived), then run.
void NestTree::feed_children(int g) {
  Node& p = nodes_[static_cast<size_t>(g)];
  for (int c : p.children) {
    Node& ch = nodes_[static_cast<size_t>(c)];
    const auto clock_start = std::chrono::steady_clock::now();
    const State& s = p.solver->state();
    const bool arrived = ch.feed->test_arrival(s, s.dep);
    if (arrived) {
      ch.feed->sides(s, s.dep, ch.fw, ch.fe, ch.fs, ch.fn);
      ch.input->append(p.t, ch.fw, ch.fe, ch.fs, ch.fn);
    }
    feed_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
    if (arrived) advance_child(c);
  }
}

// A child starts once its boundary input has its start record, then steps while the records reach.
void NestTree::advance_child(int c) {
  Node& ch = nodes_[static_cast<size_t>(c)];
  if (!ch.started) {
    if (!ch.input->started()) return;
    ch.t = ch.t_start = ch.input->start_time();
    ch.solver->set_state(ch.setup.initial_state(ch.t));
    ch.started = true;
    if (hook_) hook_(c, 0, ch.t);
    feed_children(c);
  }
  while (ch.input->covers(ch.t + ch.setup.dt)) step_grid(c, false);
}

bool NestTree::step_grid(int g, bool stop_when_forcing_ends) {
  Node& n = nodes_[static_cast<size_t>(g)];
  const auto clock_start = std::chrono::steady_clock::now();
  const double t = n.t + n.setup.dt;  // accumulated, never recomputed (§6.2)
  bool forcing = false;
  if (n.input) {
    if (n.input->advance(t)) {
      n.input_ended_at = n.steps + 1;
      if (stop_when_forcing_ends) return false;
    }
    forcing = n.input->active();
    if (forcing) n.input->fill(t, n.west, n.east, n.south, n.north);
  }
  SweepForcing fx, fy;
  if (forcing) {
    fx = {n.west.data(), n.east.data()};
    fy = {n.south.data(), n.north.data()};
  }
  n.solver->step(fx, fy);
  n.step_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  n.t = t;
  ++n.steps;
  if (hook_) hook_(g, n.steps, n.t);
  feed_children(g);
  return true;
}

bool NestTree::step_root(bool stop_when_forcing_ends) { return step_grid(0, stop_when_forcing_ends); }

}  // namespace scarp
