// solver.hpp — one grid's time step, backend-neutral:
//   x-sweep of every row (Jx), then y-sweep of every column (Iy), then max-wave tracking (docs/scheme.md §6.2).
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "../../backends/backend.hpp"
#include "decomposition.hpp"
#include "grid.hpp"

namespace scarp {

class BlockExchange;  // parallel.hpp

class Solver {
 public:
  // dt: time step (s); min_flow_depth_m: h_min (m, > 0); manning_n_squared: friction coefficient n^2. The solver
  // keeps the grid (pass it with std::move where the caller does not need its own copy).
  // With a layout of more than one block (an MPI run, docs/mpi.md), the solver runs this rank's block: it holds
  // only the block's nodes and halo (BlockExchange::local), and each step exchanges halos and line flags with the
  // other ranks; every rank must then make the same calls in the same order. `grid` is then either held as that
  // rectangle (Grid::block, what a run reads) or whole (tests), and is cut to it. Without a layout it is whole.
  Solver(Grid grid, double dt, double min_flow_depth_m, double manning_n_squared, const std::string& backend = "openmp",
         const BackendOptions& options = {}, const BlockLayout* layout = nullptr);
  ~Solver();

  // The grid: x, y of the whole grid; dep of the held nodes (held()).
  const Grid& grid() const { return grid_; }
  // The nodes this rank holds (its block and halo; the whole grid without blocks) and owns (its block; the whole
  // grid without blocks), as rectangles of the whole grid.
  NodeRect held() const { return grid_.held(); }
  NodeRect owned() const;
  // The full geometry of the held nodes (metric arrays included), made again on each call: the solver does not
  // keep the arrays (its backend has its own copy). For tests and tools; scalars() has the time step and physics.
  SweepGeometry geometry() const;
  const SweepGeometry& scalars() const { return geo_; }
  Backend& backend() { return *backend_; }
  double celmin() const { return celmin_; }

  // Sets the state of the held nodes (dep included; held() x fastest: in block mode the local state, in
  // local_state's layout); pass it with std::move to hand it over without a copy. Empty hmax and velmax (a state
  // from initial_state) start at 0.
  void set_state(State s);
  // The current state of the held nodes: the backend's own where it lives on the host, else downloaded when it
  // changed since the last call. Node (i, j) of the whole grid at grid().held_at(i, j).
  const State& local_state();
  // The whole grid's state (no blocks only: a solver of an MPI block holds no whole field; throws Error there).
  const State& state();
  // Block mode: this rank's block (null otherwise).
  const BlockExchange* blocks() const { return exchange_.get(); }
  // cel, xvel, yvel and dep of the listed nodes (whole-grid indices j*nx + i), one value per node in list order
  // (hmax and velmax empty): what gauges and a child's sides need, without any whole field. In block mode a
  // collective call (every rank gives the same list; each node's owner sends it).
  State state_at(const std::vector<GlobalIndex>& nodes);
  // The first-arrival times of the held nodes (local_state's layout; Backend::download_arrival), and their
  // inverse; update_arrival as the backend's.
  void local_arrival(std::vector<double>& arrival) { backend_->download_arrival(arrival); }
  void upload_arrival(const std::vector<double>& arrival) { backend_->upload_arrival(arrival); }
  // The whole grid's arrival times (no blocks only, as state()).
  void download_arrival(std::vector<double>& arrival);
  void update_arrival(double t, double threshold_m) { backend_->update_arrival(t, threshold_m); }
  // The ranges of the spacings over the whole grid (the logs; in block mode combined over the ranks).
  struct MetricRanges {
    std::pair<double, double> s1, s2;  // (min, max) of the x and y spacings, m ((0, 0) without that sweep)
  };
  const MetricRanges& metric_ranges() const { return ranges_; }
  // One time step with the given boundary forcing of each sweep (defaults: still water outside).
  void step(const SweepForcing& fx = {}, const SweepForcing& fy = {});
  // Time steps taken since construction (or since the run's start, after restore).
  long steps() const { return steps_; }
  // A run resumed from a checkpoint: this rank's state (maxima included) and arrival times of the held nodes, in
  // local_state()'s layout (the whole grid without blocks; in block mode the owned nodes and their halo, read
  // from the checkpoint as a hyperslab: no rank builds a whole-grid state), and the steps taken before it.
  // Throws Error if the arrays are not of the held rectangle's size.
  void restore_local(State local, const std::vector<double>& local_arrival, long steps_taken);

 private:
  void sweep(Direction dir, const SweepForcing& f);
  MetricRanges whole_ranges(const SweepGeometry& g) const;
  Grid grid_;
  SweepGeometry geo_;  // without its metric arrays (SweepGeometry::scalars) once the backend is made
  std::unique_ptr<BlockExchange> exchange_;  // block mode only
  std::vector<unsigned char> line_wet_;      // block mode: a split sweep's line flags
  double celmin_ = 0;
  std::unique_ptr<Backend> backend_;
  MetricRanges ranges_;
  State host_;  // the downloaded state of the held nodes (backends without host_state)
  bool host_current_ = false;
  long steps_ = 0;
};

// The celerity of flow depth `depth` with the h_min rule of §4.2: sqrt(g depth) if depth > min_flow_depth_m, else 0.
double celerity_of_depth(double depth, double min_flow_depth_m);

// A state from surface elevation eta (m) and velocities (m/s) on the grid's depth, all of the held nodes (§4.2
// step 5). hmax = velmax = 0.
State make_state(const Grid& grid, const std::vector<double>& eta, const std::vector<double>& u,
                 const std::vector<double>& v, double min_flow_depth_m);

// The state's arrays (those not empty; of a grid of nx columns, x fastest) in rectangle r.
State cut_state(const State& whole, int nx, const NodeRect& r);

// Surface elevation eta = c*c/g - dep over still-water depth dep at celerity c (docs/scheme.md §1.3), meaningful
// where wet; at the running maximum of c it is the maximum elevation (§8). The one copy of the formula in host/.
inline double surface_elevation(double cel, double dep) { return (cel * cel) / SCARP_G - dep; }
// surface_elevation() of node k.
inline double elevation(const State& s, size_t k) { return surface_elevation(s.cel[k], s.dep[k]); }

// Total water volume sum(h * area) over wet nodes (c > celmin), m^3 (per unit width in 1-D grids), of a grid and
// state held whole.
double water_volume(const Grid& grid, const State& s, double celmin);
// The same of a solver's current state; in block mode summed per rank and combined (collective), the same bits.
double water_volume(Solver& solver);
// The relative change (to - from) / from of a water volume, 0 when `from` is not > 0 (logs and summaries).
inline double relative_change(double from, double to) { return from > 0 ? (to - from) / from : 0.0; }

}  // namespace scarp
