// solver.cpp — the time step of one grid.
#include "solver.hpp"

#include <algorithm>
#include <cmath>

#include "../../kernels/portable.h"
#include "../../backends/error.hpp"
#include "exact_sum.hpp"
#include "parallel.hpp"
#include "run_log.hpp"

namespace scarp {

Solver::Solver(Grid grid, double dt, double min_flow_depth_m, double manning_n_squared, const std::string& backend,
               const BackendOptions& options, const BlockLayout* layout) {
  if (!(min_flow_depth_m > 0)) throw Error("minimal flow depth h_min must be > 0 (got " + std::to_string(min_flow_depth_m) + ")");
  if (!(dt > 0)) throw Error("time step must be > 0 (got " + std::to_string(dt) + ")");
  if (layout && layout->ranks() > 1) {
    exchange_ = std::make_unique<BlockExchange>(*layout, ranks::rank());
    const NodeRect l = exchange_->local();
    if (!grid.block) grid = cut_grid(std::move(grid), l);
    const NodeRect h = grid.held();
    if (h.i0 != l.i0 || h.j0 != l.j0 || h.nx != l.nx || h.ny != l.ny)
      throw Error(grid.path + ": the grid's held nodes are not this rank's block and halo");
  } else if (grid.block) {
    throw Error(grid.path + ": a grid cut to a block needs its block layout");
  }
  grid_ = std::move(grid);
  // The metric arrays of the held nodes (the same values node for node as the whole grid's: make_geometry).
  SweepGeometry g = make_geometry(grid_, dt, min_flow_depth_m, manning_n_squared);
  if (exchange_) g.block = sweep_block(*layout, ranks::rank());
  celmin_ = g.celmin();
  ranges_ = whole_ranges(g);
  backend_ = make_backend(backend, g, options);
  geo_ = g.scalars();
}

Solver::~Solver() = default;

NodeRect Solver::owned() const { return exchange_ ? exchange_->owned() : grid_.held(); }

// The spacings' ranges over the whole grid: over the owned nodes' spacings (to the next node), which partition the
// whole grid's, combined over the ranks.
Solver::MetricRanges Solver::whole_ranges(const SweepGeometry& g) const {
  const NodeRect o = owned(), h = held();
  // (min, max) of values[(first_row + j) * row_length + first + i] for j < rows, i < count.
  auto range = [&](const std::vector<double>& values, size_t row_length, int first_row, int rows, int first, int count) {
    std::pair<double, double> r{INFINITY, -INFINITY};
    for (int j = first_row; j < first_row + rows; ++j)
      for (int i = first; i < first + count; ++i) {
        const double v = values[static_cast<size_t>(j) * row_length + static_cast<size_t>(i)];
        r = {std::min(r.first, v), std::max(r.second, v)};
      }
    if (exchange_) r = {-ranks::max(-r.first), ranks::max(r.second)};
    return r.first <= r.second ? r : std::pair<double, double>{0, 0};
  };
  MetricRanges m;
  // Spacing i -> i+1 for the owned columns i < nx - 1 over the owned rows; j -> j+1 for the owned rows j < ny - 1.
  if (!g.s1.empty())
    m.s1 = range(g.s1, static_cast<size_t>(h.nx - 1), o.j0 - h.j0, o.ny, o.i0 - h.i0,
                 std::min(o.i0 + o.nx, grid_.nx - 1) - o.i0);
  if (!g.s2.empty()) m.s2 = range(g.s2, 0, 0, 1, o.j0 - h.j0, std::min(o.j0 + o.ny, grid_.ny - 1) - o.j0);
  return m;
}

void Solver::set_state(State s) {
  const size_t n = grid_.held().size();
  if (s.cel.size() != n || s.dep.size() != n || s.xvel.size() != n || s.yvel.size() != n)
    throw Error(grid_.path + ": the state given to the solver is not of its held nodes (" + std::to_string(n) + ")");
  // A state without running maxima (initial_state) starts them at 0.
  if (s.hmax.empty()) s.hmax.assign(n, 0.0);
  if (s.velmax.empty()) s.velmax.assign(n, 0.0);
  if (backend_->host_state()) {
    backend_->adopt(std::move(s));
    return;
  }
  backend_->upload(s);
  host_ = std::move(s);
  host_current_ = true;
}

void Solver::restore_local(State local, const std::vector<double>& local_arrival, long steps_taken) {
  const size_t n = grid_.held().size();
  const std::vector<double>* fields[] = {&local.dep,  &local.cel,    &local.xvel,   &local.yvel,
                                         &local.hmax, &local.velmax, &local_arrival};
  for (const std::vector<double>* a : fields)
    if (a->size() != n)
      throw Error("a restored state has " + std::to_string(a->size()) + " values per field, its block " +
                  std::to_string(n));
  set_state(std::move(local));
  backend_->upload_arrival(local_arrival);
  steps_ = steps_taken;
}

SweepGeometry Solver::geometry() const {
  SweepGeometry g = make_geometry(grid_, geo_.dt, geo_.min_flow_depth_m, geo_.manning_n_squared);
  g.block = geo_.block;
  return g;
}

const State& Solver::local_state() {
  if (const State* own = backend_->host_state()) return *own;
  if (!host_current_) {
    backend_->download(host_);
    host_current_ = true;
  }
  return host_;
}

const State& Solver::state() {
  if (exchange_) throw Error(grid_.path + ": the whole state of a grid split over MPI ranks is held by no rank");
  return local_state();
}

void Solver::download_arrival(std::vector<double>& arrival) {
  if (exchange_) throw Error(grid_.path + ": the arrival times of a grid split over MPI ranks are held by no rank whole");
  backend_->download_arrival(arrival);
}

State Solver::state_at(const std::vector<GlobalIndex>& nodes) {
  const State& local = local_state();
  const int nx = grid_.nx;
  State at;
  at.cel.resize(nodes.size());
  at.xvel.resize(nodes.size());
  at.yvel.resize(nodes.size());
  at.dep.resize(nodes.size());
  std::vector<double>* fields[4] = {&at.cel, &at.xvel, &at.yvel, &at.dep};
  const std::vector<double>* from[4] = {&local.cel, &local.xvel, &local.yvel, &local.dep};
  if (!exchange_) {
    for (size_t n = 0; n < nodes.size(); ++n)
      for (int a = 0; a < 4; ++a) (*fields[a])[n] = (*from[a])[static_cast<size_t>(nodes[n])];
    return at;
  }
  const BlockLayout& l = exchange_->layout();
  // Every rank packs the 4 values of the listed nodes it owns, in list order; the gathered values are then the
  // list's nodes grouped by owner, in list order within each owner.
  std::vector<double> mine;
  std::vector<int> owner(nodes.size());
  for (size_t n = 0; n < nodes.size(); ++n) {
    const int i = static_cast<int>(nodes[n] % nx), j = static_cast<int>(nodes[n] / nx);
    int bx = 0, by = 0;
    while (l.start_x(bx + 1) <= i) ++bx;
    while (l.start_y(by + 1) <= j) ++by;
    owner[n] = l.rank_of(bx, by);
    if (owner[n] != exchange_->rank()) continue;
    const size_t k = grid_.held_at(i, j);
    for (int a = 0; a < 4; ++a) mine.push_back((*from[a])[k]);
  }
  std::vector<double> all;
  exchange_->gather_values(mine, all);
  std::vector<size_t> offset(static_cast<size_t>(l.ranks()) + 1, 0);
  for (size_t n = 0; n < nodes.size(); ++n) offset[static_cast<size_t>(owner[n]) + 1] += 4;
  for (size_t r = 1; r < offset.size(); ++r) offset[r] += offset[r - 1];
  for (size_t n = 0; n < nodes.size(); ++n) {
    size_t& p = offset[static_cast<size_t>(owner[n])];
    for (int a = 0; a < 4; ++a) (*fields[a])[n] = all[p + static_cast<size_t>(a)];
    p += 4;
  }
  return at;
}

// One sweep. In block mode: the halo along the sweep first, then (lines split over blocks) pass 0's flags
// combined over the blocks of each line; the forcing arrays (per whole-grid line) start at the block's first line.
void Solver::sweep(Direction dir, const SweepForcing& f) {
  if (!exchange_) return backend_->sweep(dir, f);
  const NodeRect h = exchange_->local();
  const size_t first_line = static_cast<size_t>(dir == Direction::x ? h.j0 : h.i0);
  const SweepForcing local{f.low ? f.low + 3 * first_line : nullptr, f.high ? f.high + 3 * first_line : nullptr};
  exchange_->exchange_halo(dir, *backend_);
  if (!exchange_->split(dir)) return backend_->sweep(dir, local);
  backend_->line_flags(dir, line_wet_);
  exchange_->combine_line_flags(dir, line_wet_);
  backend_->sweep(dir, local, line_wet_.data());
}

void Solver::step(const SweepForcing& fx, const SweepForcing& fy) {
  if (geo_.xrun()) sweep(Direction::x, fx);
  if (geo_.yrun()) sweep(Direction::y, fy);
  backend_->update_max();
  host_current_ = false;
  ++steps_;
}

State cut_state(const State& whole, int nx, const NodeRect& r) {
  State part;
  const std::vector<double>* from[6] = {&whole.dep, &whole.cel, &whole.xvel, &whole.yvel, &whole.hmax, &whole.velmax};
  std::vector<double>* to[6] = {&part.dep, &part.cel, &part.xvel, &part.yvel, &part.hmax, &part.velmax};
  for (int a = 0; a < 6; ++a)
    if (!from[a]->empty()) *to[a] = cut_rect(*from[a], nx, r);
  return part;
}

double celerity_of_depth(double depth, double min_flow_depth_m) { return depth > min_flow_depth_m ? std::sqrt(SCARP_G * depth) : 0.0; }

State make_state(const Grid& grid, const std::vector<double>& eta, const std::vector<double>& u,
                 const std::vector<double>& v, double min_flow_depth_m) {
  State s;
  s.resize(grid.dep.size());
  s.dep = grid.dep;
  for (size_t k = 0; k < grid.dep.size(); ++k) {
    s.cel[k] = celerity_of_depth(grid.dep[k] + eta[k], min_flow_depth_m);
    s.xvel[k] = u[k];
    s.yvel[k] = v[k];
  }
  return s;
}


namespace {
// The wet nodes' water h * area in `region`, into `sum`; the state indexed by whole-grid node (k_of(i, j)).
template <class Index>
void add_water(const Grid& grid, const NodeAreas& area, const State& s, double celmin, const NodeRect& region,
               Index k_of, ExactSum& sum) {
  for (int j = region.j0; j < region.j0 + region.ny; ++j)
    for (int i = region.i0; i < region.i0 + region.nx; ++i) {
      const size_t k = k_of(i, j);
      if (s.cel[k] > celmin) sum.add((s.cel[k] * s.cel[k]) / SCARP_G * area.at(i, j));
    }
  (void)grid;
}
}  // namespace

// The sum is exact until one final rounding (ExactSum), so that an MPI run's, summed block by block, has the
// same bits.
double water_volume(const Grid& grid, const State& s, double celmin) {
  ExactSum sum;
  add_water(grid, NodeAreas(grid), s, celmin, NodeRect{0, 0, grid.nx, grid.ny},
            [&](int i, int j) { return grid.at(i, j); }, sum);
  return sum.value();
}

double water_volume(Solver& solver) {
  const Grid& grid = solver.grid();
  const BlockExchange* b = solver.blocks();
  const State& local = solver.local_state();
  ExactSum mine;
  add_water(grid, NodeAreas(grid), local, solver.celmin(), solver.owned(),
            [&](int i, int j) { return grid.held_at(i, j); }, mine);
  if (!b) return mine.value();
  std::vector<std::uint64_t> all;
  b->gather_u64(std::vector<std::uint64_t>(mine.limbs().begin(), mine.limbs().end()), all);
  ExactSum total;
  for (size_t r = 0; r * ExactSum::kLimbs < all.size(); ++r) total.add(ExactSum::from_limbs(all.data() + r * ExactSum::kLimbs));
  return total.value();
}

}  // namespace scarp
