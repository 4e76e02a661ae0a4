// nesting.hpp — the run engine: a tree of one-way nested grids and its one time loop (docs/scheme.md §6.2, §10, §15).
// Both run modes use it: `scarp cliffs` as a tree of one grid whose children are fed through files (Cliffs'
// feed files), `scarp run` as a tree of one or more grids run together. What a run writes is up to the sinks
// (GridSink) the mode adds: the engine calls them after each step of each grid, and nowhere else.
//
// Each time a grid completes a step (and once at its start time), every child of it runs the §10.1 arrival
// test on the parent's state; once the wave has arrived, the child receives the parent's values interpolated
// onto its four boundary sides, as one more record of its in-memory boundary input. A child starts at the first
// record whose max |eta| reaches its still-sea threshold, and then takes its own steps as far as the records
// reach, with the forcing interpolated linearly in time between records (§5.3). This is exactly what Cliffs'
// two-stage workflow does with feed files written every parent step: the numbers are the same. As in Cliffs, a
// child's time step need not divide its parent's: a child takes whatever number of steps the records allow after
// each parent step (none, one or several). A child steps only to times before its parent's latest record, so it
// runs behind its parent by up to one of its own steps.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "../../backends/backend.hpp"
#include "boundary_input.hpp"
#include "child_feed.hpp"
#include "grid.hpp"
#include "solver.hpp"

namespace scarp {

// The one set of checks of a nested grid against its parent (§10.2): both 2-D (3 nodes or more along x and y), the
// same coordinates, and the child's outermost nodes within the parent's lattice. Returns what is wrong (a phrase
// naming the grid `name`), "" if nothing.
std::string nesting_problem(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                            bool spherical, const Grid& parent);

class NestTree {
 public:
  // What the tree needs to know about one grid. The root comes first; every parent before its children.
  struct GridSetup {
    std::string name;                 // for messages and output names
    // Coordinates and (final) depth; the tree moves it into the grid's solver. In an MPI run its dep may be held
    // for this rank's block only (Grid::block, of run_layout's layout), as the initial state.
    Grid grid;
    int parent = -1;                  // index of the parent grid in the list, -1 for the root
    double dt = 0;                    // time step, s (> 0; a child's need not divide its parent's)
    double min_flow_depth_m = 0;                // h_min, m
    double manning_n_squared = 0;                // n^2
    // Still-sea threshold, m: the start of this grid's boundary input, and (as Cliffs' parent `still_sea_threshold_m`) the arrival
    // test of its children's feeds.
    double still_sea_threshold_m = 0;
    std::string backend = "openmp";
    BackendOptions backend_options;
    // The initial state (dep included) at start time t: the root's at the run start, a child's when it starts; of
    // the held nodes (Solver::set_state).
    std::function<State(double t)> initial_state;
    // Boundary input read from files (the root only); null = still water outside.
    std::shared_ptr<BoundaryInput> file_input;
    // A sea floor that moves during the run (a kinematic rupture): after each step from t0 to t1, s, moves the
    // bottom (dep) of the state (of the held nodes) and returns true if it moved. Null: the bottom stays.
    std::function<bool(double t0, double t1, State& state)> move_bottom;
  };

  // Called after a grid starts (step 0) and after each of its steps, with the grid's index, step and time.
  using StepHook = std::function<void(int grid, long step, double t)>;
  // Receives one record of a child's boundary: time, s, and the four sides' (u, v, eta) as ChildFeed::sides.
  using FeedRecord = std::function<void(double t, const std::vector<double>& west, const std::vector<double>& east,
                                        const std::vector<double>& south, const std::vector<double>& north)>;

  // An output of the run (frames, maxima, gauges, log, ...): the engine calls it, in the order added.
  class GridSink {
   public:
    virtual ~GridSink() = default;
    // After grid g starts (step 0) and after each of its steps.
    virtual void stepped(int g, long step, double t) = 0;
    // Grid g's boundary input ended in its step `step` (1-based; a step that is not taken when the run stops).
    virtual void input_ended(int /*g*/, long /*step*/) {}
  };

  // How the time loop runs: the number of root steps, Cliffs' freeze, and the mode's own checks.
  struct Loop {
    long steps = 0;                     // root steps to take at most
    bool stop_when_input_ends = false;  // Cliffs' freeze (flag 0): stop when the root's boundary input ends
    std::function<bool()> stop_requested;             // before each root step: true ends the run there
    std::function<void(long step)> after_root_step;   // after each root step (progress, syncing)
  };

  NestTree(std::vector<GridSetup> grids, double t_start);

  int size() const { return static_cast<int>(nodes_.size()); }
  const std::string& name(int g) const { return nodes_[static_cast<size_t>(g)].setup.name; }
  const Grid& grid(int g) const { return nodes_[static_cast<size_t>(g)].solver->grid(); }
  bool started(int g) const { return nodes_[static_cast<size_t>(g)].started; }
  double time(int g) const { return nodes_[static_cast<size_t>(g)].t; }
  double start_time(int g) const { return nodes_[static_cast<size_t>(g)].t_start; }
  long steps(int g) const { return nodes_[static_cast<size_t>(g)].steps; }
  Solver& solver(int g) { return *nodes_[static_cast<size_t>(g)].solver; }
  int parent(int g) const { return nodes_[static_cast<size_t>(g)].setup.parent; }
  // Wall-clock seconds grid g has spent in its steps (forcing and sweeps), s.
  double step_seconds(int g) const { return nodes_[static_cast<size_t>(g)].step_seconds; }
  // Wall time spent feeding children (arrival tests, interpolation onto their sides, records), s.
  double feed_seconds() const { return feed_seconds_; }
  // The step (1-based) in which grid g's boundary input ended, -1 while it goes on. The input of a stopped run
  // (step_root returned false) ended in step steps(0) + 1, which was not taken.
  long input_ended_at(int g) const { return nodes_[static_cast<size_t>(g)].input_ended_at; }

  // Everything the time loop carries for grid g besides its solver's state and arrival times: what a checkpoint
  // holds of it (host/native/checkpoint.cpp). restore() puts it back into a tree made from the same inputs, before
  // run(), which then goes on from the root's step instead of starting.
  struct GridProgress {
    bool started = false;
    double t_start = 0, t = 0;        // s
    long steps = 0;
    double step_seconds = 0;          // wall time so far, s
    long input_ended_at = -1;
    bool has_input = false;           // a boundary input (files or a parent's records)
    BoundaryInput::Progress input;
    std::vector<unsigned char> feeds_arrived;  // per child fed by this grid, in the order added: the wave arrived
  };
  GridProgress progress(int g) const;
  // Throws Error naming the grid if p does not fit it. `local` and `local_arrival_s` (Solver::restore_local: this
  // rank's local rectangle, the whole grid without blocks) go to its backend.
  void restore(int g, const GridProgress& p, State local, const std::vector<double>& local_arrival_s);
  void restore_feed_seconds(double s) { feed_seconds_ = s; }

  void set_step_hook(StepHook hook) { hook_ = std::move(hook); }
  // Adds an output; the tree does not own it.
  void add_sink(GridSink* sink) { sinks_.push_back(sink); }
  // A child fed through files rather than run here (Cliffs' feed files, §10.3): from the start of grid `g`, at its
  // start and after every `every_steps` of its steps, once the wave has arrived (the arrival test of `feed`), the
  // record of the child's sides goes to `record`. Call before start().
  void add_file_feed(int g, ChildFeed feed, long every_steps, FeedRecord record);
  // Starts the root (and feeds its children at the start time).
  void start();
  // One step of the root and, recursively, every child as far as its parent's records reach. Returns false if
  // the root's boundary input ended and the run stops there (Cliffs' freeze).
  bool step_root(bool stop_when_forcing_ends);

  // The time loop of every run: start() (unless restored), then root steps up to loop.steps in all. Cliffs'
  // freeze applies only to a boundary input of >= 2 records. Returns the root steps taken in all.
  long run(const Loop& loop);

 private:
  // A child of a grid: run here (child >= 0, a record every step) or fed through files (child = -1).
  struct Feed {
    std::unique_ptr<ChildFeed> feed;  // the interpolation onto the child's sides and the arrival test
    int child = -1;                   // the child's grid, or -1
    long every_steps = 1;             // records at the parent's start and after every every_steps of its steps
    FeedRecord record;
    std::vector<GlobalIndex> side_nodes;  // MPI runs: the parent nodes the sides read (ChildFeed::side_nodes)
  };
  struct Node {
    GridSetup setup;
    std::unique_ptr<Solver> solver;
    std::shared_ptr<BoundaryInput> input;        // file input (root) or in-memory records (children)
    std::vector<Feed> feeds;                     // this grid's children
    bool started = false;
    double t_start = 0;  // the start time: the run's (root), the start record's (children)
    double t = 0;
    long steps = 0;
    double step_seconds = 0;
    long input_ended_at = -1;
    std::vector<double> west, east, south, north;  // forcing of the current step, 3 per line
    std::vector<double> fw, fe, fs, fn;            // a record being fed to a child of this grid
  };
  void feed_children(int g);
  void advance_child(int c);
  bool step_grid(int g, bool stop_when_forcing_ends);
  void notify(int g, long step, double t);
  std::vector<Node> nodes_;
  StepHook hook_;
  std::vector<GridSink*> sinks_;
  double feed_seconds_ = 0;
  double t_start_;
  bool restored_ = false;  // restore() was called: run() goes on from the root's step
};

}  // namespace scarp
