// nesting.cpp — the run engine: the nest tree and its one time loop.
#include "nest_tree.hpp"

#include <chrono>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "../../backends/error.hpp"
#include "input_checks.hpp"
#include "parallel.hpp"

namespace scarp {

namespace {
// What a run holds per node, about: the state (6 doubles), the grid's depth, the initial-condition field while it
// is applied, arrival times and output buffers (perf/RESULTS.md measures about 61 B per node at peak in Cliffs
// mode; native mode adds the arrival times). A grid that needs more than the machine's memory is refused before
// it starts.
constexpr size_t kBytesPerNode = 96;
}  // namespace

std::string nesting_problem(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                            bool spherical, const Grid& parent) {
  const Grid& p = parent;
  const size_t nx = x.size(), ny = y.size();
  if (nx < 3 || ny < 3 || p.nx < 3 || p.ny < 3)
    return fmt::format("nesting needs 2-D grids (3 nodes or more along x and y); grid \"{}\" has {} x {} nodes and "
                       "its parent {} x {}",
                       name, nx, ny, p.nx, p.ny);
  if (spherical != p.spherical)
    return fmt::format("grid \"{}\" is {} but its parent is {}: a nested grid uses its parent's coordinates", name,
                       spherical ? "spherical" : "Cartesian", p.spherical ? "spherical" : "Cartesian");
  // §10.2: the child's outermost nodes lie within the parent's lattice.
  if (x.front() < p.x.front() || x.back() > p.x.back() || y.front() < p.y.front() || y.back() > p.y.back())
    return fmt::format("grid \"{}\" ({} {} .. {}, {} {} .. {}) is not inside its parent ({} .. {}, {} .. {})", name,
                       spherical ? "lon" : "x", x.front(), x.back(), spherical ? "lat" : "y", y.front(), y.back(),
                       p.x.front(), p.x.back(), p.y.front(), p.y.back());
  return "";
}

NestTree::NestTree(std::vector<GridSetup> grids, double t_start) : t_start_(t_start) {
  if (grids.empty()) throw Error("nest tree: no grid");
  if (grids[0].parent != -1) throw Error("nest tree: the first grid must be the root");
  nodes_.resize(grids.size());
  for (size_t g = 0; g < grids.size(); ++g) {
    Node& n = nodes_[g];
    n.setup = std::move(grids[g]);
    const GridSetup& s = n.setup;
    if (!(s.dt > 0)) throw Error(fmt::format("grid '{}': its time step must be > 0, found {} s", s.name, s.dt));
    checked_allocation_size(s.grid.held().size(), kBytesPerNode,  // in an MPI run, this rank's part
                            fmt::format("{}: a grid of {} x {} nodes (about {} bytes per node in a run)", s.grid.path,
                                        s.grid.nx, s.grid.ny, kBytesPerNode));
    if (g > 0) {
      if (s.parent < 0 || static_cast<size_t>(s.parent) >= g)
        throw Error("grid '" + s.name + "': its parent must be listed before it");
      Node& p = nodes_[static_cast<size_t>(s.parent)];
      const std::string problem = nesting_problem(s.name, s.grid.x, s.grid.y, s.grid.spherical, p.solver->grid());
      if (!problem.empty()) throw Error("nest tree: " + problem);
      // The arrival test uses the parent's threshold and h_min, as a Cliffs parent run writing the child's feed
      // files does.
      n.input = std::make_shared<BoundaryInput>(s.grid, s.still_sea_threshold_m);
      Feed f;
      f.feed = std::make_unique<ChildFeed>(s.name, s.grid.x, s.grid.y, p.solver->grid(), p.setup.still_sea_threshold_m,
                                           p.setup.min_flow_depth_m);
      f.child = static_cast<int>(g);
      BoundaryInput* input = n.input.get();
      f.record = [input](double t, const std::vector<double>& w, const std::vector<double>& e,
                         const std::vector<double>& so, const std::vector<double>& no) { input->append(t, w, e, so, no); };
      p.feeds.push_back(std::move(f));
    } else {
      n.input = s.file_input;
    }
    const size_t nx = static_cast<size_t>(s.grid.nx), ny = static_cast<size_t>(s.grid.ny);
    // An MPI run: every grid is split over all ranks (docs/mpi.md).
    const std::optional<BlockLayout> layout = run_layout(s.grid.nx, s.grid.ny, s.backend_options.decomposition, s.name);
    // The solver keeps the grid (the one copy: grid(g) is the solver's).
    n.solver = std::make_unique<Solver>(std::move(n.setup.grid), s.dt, s.min_flow_depth_m, s.manning_n_squared,
                                        s.backend, s.backend_options, layout ? &*layout : nullptr);
    n.west.assign(3 * ny, 0.0);
    n.east = n.west;
    n.south.assign(3 * nx, 0.0);
    n.north = n.south;
  }
}

void NestTree::add_file_feed(int g, ChildFeed feed, long every_steps, FeedRecord record) {
  Feed f;
  f.feed = std::make_unique<ChildFeed>(std::move(feed));
  f.every_steps = every_steps > 0 ? every_steps : 1;
  f.record = std::move(record);
  nodes_[static_cast<size_t>(g)].feeds.push_back(std::move(f));
}

void NestTree::notify(int g, long step, double t) {
  if (hook_) hook_(g, step, t);
  for (GridSink* s : sinks_) s->stepped(g, step, t);
}

void NestTree::start() {
  Node& root = nodes_[0];
  root.t = root.t_start = t_start_;
  root.solver->set_state(root.setup.initial_state(root.t));
  root.started = true;
  notify(0, 0, root.t);
  feed_children(0);
}

// The one place children are fed: each child of grid g whose record is due gets the parent's record at its
// current time (once the wave has arrived); a child run here then takes the steps the records allow.
void NestTree::feed_children(int g) {
  Node& p = nodes_[static_cast<size_t>(g)];
  for (Feed& f : p.feeds) {
    if (p.steps % f.every_steps != 0) continue;
    const auto clock_start = std::chrono::steady_clock::now();
    // The arrival test over each rank's part of the child's footprint (combined in an MPI run); then only the
    // parent nodes the sides read are fetched (not the parent's whole grid).
    bool arrived = f.feed->arrived();
    if (!arrived) {
      bool seen = f.feed->arrival_seen(p.solver->local_state(), p.solver->held(), p.solver->owned());
      if (p.solver->blocks()) seen = ranks::any(seen);
      if (seen) f.feed->set_arrived();
      arrived = seen;
    }
    if (arrived) {
      if (f.side_nodes.empty()) f.side_nodes = f.feed->side_nodes();
      f.feed->sides(p.solver->state_at(f.side_nodes), f.side_nodes, p.fw, p.fe, p.fs, p.fn);
      f.record(p.t, p.fw, p.fe, p.fs, p.fn);
    }
    feed_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
    if (arrived && f.child >= 0) advance_child(f.child);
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
    notify(c, 0, ch.t);
    feed_children(c);
  }
  while (ch.input->covers(ch.t + ch.setup.dt)) step_grid(c, false);
}

// The one time step of every grid (§6.2 steps 1-5): t <- t + dt (accumulated, never recomputed), the boundary
// forcing advanced to t and interpolated (§5.3), the x- and y-sweeps and the max-wave update; then the sinks and
// the children.
bool NestTree::step_grid(int g, bool stop_when_forcing_ends) {
  Node& n = nodes_[static_cast<size_t>(g)];
  const auto clock_start = std::chrono::steady_clock::now();
  const double t = n.t + n.setup.dt;  // accumulated, never recomputed (§6.2)
  bool forcing = false;
  if (n.input) {
    if (n.input->advance(t)) {
      n.input_ended_at = n.steps + 1;
      for (GridSink* s : sinks_) s->input_ended(g, n.input_ended_at);
      if (stop_when_forcing_ends) return false;  // the rest of this step is skipped (docs/scheme.md §12 quirk 9)
    }
    forcing = n.input->active();
    if (forcing) n.input->fill(t, n.west, n.east, n.south, n.north);
  }
  SweepForcing fx, fy;  // null: still water outside
  if (forcing) {
    fx = {n.west.data(), n.east.data()};
    fy = {n.south.data(), n.north.data()};
  }
  n.solver->step(fx, fy);
  if (n.setup.move_bottom) {
    State moved = n.solver->local_state();
    if (n.setup.move_bottom(n.t, t, moved)) n.solver->set_state(std::move(moved));
  }
  n.step_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  n.t = t;
  ++n.steps;
  notify(g, n.steps, n.t);
  feed_children(g);
  return true;
}

bool NestTree::step_root(bool stop_when_forcing_ends) { return step_grid(0, stop_when_forcing_ends); }

NestTree::GridProgress NestTree::progress(int g) const {
  const Node& n = nodes_[static_cast<size_t>(g)];
  GridProgress p;
  p.started = n.started;
  p.t_start = n.t_start;
  p.t = n.t;
  p.steps = n.steps;
  p.step_seconds = n.step_seconds;
  p.input_ended_at = n.input_ended_at;
  p.has_input = n.input != nullptr;
  if (n.input) p.input = n.input->progress();
  for (const Feed& f : n.feeds) p.feeds_arrived.push_back(f.feed->arrived());
  return p;
}

void NestTree::restore(int g, const GridProgress& p, State local, const std::vector<double>& local_arrival_s) {
  Node& n = nodes_[static_cast<size_t>(g)];
  if (p.has_input != (n.input != nullptr) || p.feeds_arrived.size() != n.feeds.size())
    throw Error(fmt::format("grid '{}': the checkpoint's boundary input or nested grids are not this case's",
                            n.setup.name));
  try {
    if (n.input) n.input->restore(p.input);
  } catch (const Error& e) {
    throw Error(fmt::format("grid '{}': {}", n.setup.name, e.what()));
  }
  for (size_t k = 0; k < n.feeds.size(); ++k) n.feeds[k].feed->restore_arrived(p.feeds_arrived[k] != 0);
  n.started = p.started;
  n.t_start = p.t_start;
  n.t = p.t;
  n.steps = p.steps;
  n.step_seconds = p.step_seconds;
  n.input_ended_at = p.input_ended_at;
  if (n.started) {
    try {
      n.solver->restore_local(std::move(local), local_arrival_s, n.steps);
    } catch (const Error& e) {
      throw Error(fmt::format("grid '{}': {}", n.setup.name, e.what()));
    }
  }
  restored_ = true;
}

long NestTree::run(const Loop& loop) {
  if (!restored_) start();
  // Cliffs' freeze needs a boundary input of >= 2 records (one record is a constant forcing that never ends).
  const BoundaryInput* input = nodes_[0].input.get();
  const bool freeze = loop.stop_when_input_ends && input != nullptr && input->records() >= 2;
  long taken = nodes_[0].steps;
  for (long istep = taken + 1; istep <= loop.steps; ++istep) {
    if (loop.stop_requested && loop.stop_requested()) break;
    if (!step_root(freeze)) break;
    taken = istep;
    if (loop.after_root_step) loop.after_root_step(istep);
  }
  return taken;
}

}  // namespace scarp
