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

namespace {
// The geometry of rank `rank`'s block (owned nodes and halo) cut from the whole grid's: the same metric values
// node for node (a block's own coordinates could give other bits: the latitude tangents are computed in vector
// lanes, cliffs_tan.hpp).
SweepGeometry block_geometry(const SweepGeometry& whole, const BlockLayout& layout, int rank) {
  const NodeRect h = layout.local(rank);
  SweepGeometry g = whole.scalars();
  g.nx = h.nx;
  g.ny = h.ny;
  g.block = sweep_block(layout, rank);
  if (!whole.s1.empty()) {
    const size_t wnx = static_cast<size_t>(whole.nx) - 1, lnx = static_cast<size_t>(h.nx) - 1;
    g.s1.resize(lnx * static_cast<size_t>(h.ny));
    for (int j = 0; j < h.ny; ++j)
      for (size_t i = 0; i < lnx; ++i)
        g.s1[static_cast<size_t>(j) * lnx + i] = whole.s1[static_cast<size_t>(h.j0 + j) * wnx + static_cast<size_t>(h.i0) + i];
  }
  if (!whole.s2.empty()) g.s2.assign(whole.s2.begin() + h.j0, whole.s2.begin() + h.j0 + h.ny - 1);
  if (!whole.zeta.empty()) g.zeta.assign(whole.zeta.begin() + h.j0, whole.zeta.begin() + h.j0 + h.ny);
  return g;
}
}  // namespace

Solver::Solver(Grid grid, double dt, double min_flow_depth_m, double manning_n_squared, const std::string& backend,
               const BackendOptions& options, const BlockLayout* layout)
    : grid_(std::move(grid)), geo_(make_geometry(grid_, dt, min_flow_depth_m, manning_n_squared)),
      celmin_(geo_.celmin()) {
  ranges_.s1 = value_range(geo_.s1);
  ranges_.s2 = value_range(geo_.s2);
  if (layout && layout->ranks() > 1) {
    exchange_ = std::make_unique<BlockExchange>(*layout, ranks::rank());
    backend_ = make_backend(backend, block_geometry(geo_, *layout, ranks::rank()), options);
  } else {
    backend_ = make_backend(backend, geo_, options);
  }
  geo_ = geo_.scalars();
  if (!(min_flow_depth_m > 0)) throw Error("minimal flow depth h_min must be > 0 (got " + std::to_string(min_flow_depth_m) + ")");
  if (!(dt > 0)) throw Error("time step must be > 0 (got " + std::to_string(dt) + ")");
}

Solver::~Solver() = default;

std::vector<double> Solver::local_part(const std::vector<double>& whole) const {
  const NodeRect h = exchange_->local();
  std::vector<double> part(h.size());
  for (int j = 0; j < h.ny; ++j) {
    const auto row = whole.begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(h.j0 + j) * grid_.nx + h.i0);
    std::copy(row, row + h.nx, part.begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(j) * h.nx));
  }
  return part;
}

void Solver::set_state(State s) {
  // A state without running maxima (initial_state) starts them at 0.
  if (s.hmax.empty()) s.hmax.assign(s.cel.size(), 0.0);
  if (s.velmax.empty()) s.velmax.assign(s.cel.size(), 0.0);
  if (exchange_) {
    State part;
    part.dep = local_part(s.dep);
    part.cel = local_part(s.cel);
    part.xvel = local_part(s.xvel);
    part.yvel = local_part(s.yvel);
    part.hmax = local_part(s.hmax);
    part.velmax = local_part(s.velmax);
    if (backend_->host_state())
      backend_->adopt(std::move(part));
    else
      backend_->upload(part);
    local_current_ = false;
    host_ = std::move(s);
    host_current_ = true;
    return;
  }
  if (backend_->host_state()) {
    backend_->adopt(std::move(s));
    return;
  }
  backend_->upload(s);
  host_ = std::move(s);
  host_current_ = true;
}

void Solver::restore_local(State local, const std::vector<double>& local_arrival, long steps_taken) {
  const size_t n = exchange_ ? exchange_->local().size() : grid_.size();
  const std::vector<double>* fields[] = {&local.dep,  &local.cel,    &local.xvel,   &local.yvel,
                                         &local.hmax, &local.velmax, &local_arrival};
  for (const std::vector<double>* a : fields)
    if (a->size() != n)
      throw Error("a restored state has " + std::to_string(a->size()) + " values per field, its block " +
                  std::to_string(n));
  if (!exchange_) {
    set_state(std::move(local));
  } else {
    // As set_state's block part, without the whole-grid copy: state() gathers when asked.
    if (backend_->host_state())
      backend_->adopt(std::move(local));
    else
      backend_->upload(local);
    local_current_ = false;
    host_ = State{};
    host_current_ = false;
  }
  backend_->upload_arrival(local_arrival);
  steps_ = steps_taken;
}

SweepGeometry Solver::geometry() const {
  return make_geometry(grid_, geo_.dt, geo_.min_flow_depth_m, geo_.manning_n_squared);
}

const State& Solver::local_state() {
  if (!exchange_) return state();
  if (const State* own = backend_->host_state()) return *own;
  if (!local_current_) {
    backend_->download(local_);
    local_current_ = true;
  }
  return local_;
}

namespace {
// Makes `host` a whole-grid state of the grid's size (block mode: filled node by node as asked for).
void ensure_whole(State& host, const Grid& grid) {
  if (host.dep.size() != grid.size()) host.dep.assign(grid.size(), 0.0);  // none after restore_local
  if (host.cel.size() == grid.size()) return;
  host.cel.assign(grid.size(), 0.0);
  host.xvel.assign(grid.size(), 0.0);
  host.yvel.assign(grid.size(), 0.0);
}
}  // namespace

const State& Solver::state_at(const std::vector<GlobalIndex>& nodes) {
  if (!exchange_ || host_current_) return state();
  ensure_whole(host_, grid_);
  const State& local = local_state();
  const BlockLayout& l = exchange_->layout();
  const NodeRect h = exchange_->local();
  // Every rank packs (cel, xvel, yvel, dep) of the listed nodes it owns, in list order; the gathered values are
  // then the list's nodes grouped by owner, in list order within each owner. (dep: the gauges' eta needs it, and a
  // moving bottom or a restored state leaves only the owner's current.)
  std::vector<double> mine;
  std::vector<int> owner(nodes.size());
  for (size_t n = 0; n < nodes.size(); ++n) {
    const int i = static_cast<int>(nodes[n] % l.nx), j = static_cast<int>(nodes[n] / l.nx);
    int bx = 0, by = 0;
    while (l.start_x(bx + 1) <= i) ++bx;
    while (l.start_y(by + 1) <= j) ++by;
    owner[n] = l.rank_of(bx, by);
    if (owner[n] != exchange_->rank()) continue;
    const size_t k = static_cast<size_t>(j - h.j0) * h.nx + static_cast<size_t>(i - h.i0);
    mine.insert(mine.end(), {local.cel[k], local.xvel[k], local.yvel[k], local.dep[k]});
  }
  std::vector<double> all;
  exchange_->gather_values(mine, all);
  std::vector<size_t> offset(static_cast<size_t>(l.ranks()) + 1, 0);
  for (size_t n = 0; n < nodes.size(); ++n) offset[static_cast<size_t>(owner[n]) + 1] += 4;
  for (size_t r = 1; r < offset.size(); ++r) offset[r] += offset[r - 1];
  for (size_t n = 0; n < nodes.size(); ++n) {
    size_t& at = offset[static_cast<size_t>(owner[n])];
    const size_t k = static_cast<size_t>(nodes[n]);
    host_.cel[k] = all[at];
    host_.xvel[k] = all[at + 1];
    host_.yvel[k] = all[at + 2];
    host_.dep[k] = all[at + 3];
    at += 4;
  }
  return host_;
}

const State& Solver::owned_state_in(const NodeRect& region) {
  if (!exchange_ || host_current_) return state();
  ensure_whole(host_, grid_);
  const State& local = local_state();
  const NodeRect o = exchange_->owned(), h = exchange_->local();
  const int i0 = std::max(o.i0, region.i0), i1 = std::min(o.i0 + o.nx, region.i0 + region.nx);
  const int j0 = std::max(o.j0, region.j0), j1 = std::min(o.j0 + o.ny, region.j0 + region.ny);
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) {
      const size_t k = static_cast<size_t>(j - h.j0) * h.nx + static_cast<size_t>(i - h.i0);
      const size_t w = grid_.at(i, j);
      host_.cel[w] = local.cel[k];
      host_.xvel[w] = local.xvel[k];
      host_.yvel[w] = local.yvel[k];
      host_.dep[w] = local.dep[k];
    }
  return host_;
}

void Solver::download_arrival(std::vector<double>& arrival) {
  if (!exchange_) return backend_->download_arrival(arrival);
  std::vector<double> local;
  backend_->download_arrival(local);
  const NodeRect o = exchange_->owned(), h = exchange_->local();
  std::vector<double> mine(o.size());
  for (int j = 0; j < o.ny; ++j)
    for (int i = 0; i < o.nx; ++i)
      mine[static_cast<size_t>(j) * o.nx + i] =
          local[static_cast<size_t>(o.j0 - h.j0 + j) * h.nx + static_cast<size_t>(o.i0 - h.i0 + i)];
  exchange_->gather(mine, arrival);
}

void Solver::upload_arrival(const std::vector<double>& arrival) {
  backend_->upload_arrival(exchange_ ? local_part(arrival) : arrival);
}

const State& Solver::state() {
  if (exchange_) {
    if (!host_current_) {
      const State& local = local_state();
      const NodeRect o = exchange_->owned(), h = exchange_->local();
      std::vector<double> mine(o.size());
      // dep too when host_ has none (a state restored by restore_local: set_state keeps the whole one's)
      const std::vector<double>* from[6] = {&local.cel, &local.xvel, &local.yvel, &local.hmax, &local.velmax, &local.dep};
      std::vector<double>* to[6] = {&host_.cel, &host_.xvel, &host_.yvel, &host_.hmax, &host_.velmax, &host_.dep};
      const int arrays = host_.dep.size() == grid_.size() ? 5 : 6;
      for (int a = 0; a < arrays; ++a) {
        for (int j = 0; j < o.ny; ++j)
          for (int i = 0; i < o.nx; ++i)
            mine[static_cast<size_t>(j) * o.nx + i] =
                (*from[a])[static_cast<size_t>(o.j0 - h.j0 + j) * h.nx + static_cast<size_t>(o.i0 - h.i0 + i)];
        exchange_->gather(mine, *to[a]);
      }
      host_current_ = true;
    }
    return host_;
  }
  if (const State* own = backend_->host_state()) return *own;
  if (!host_current_) {
    backend_->download(host_);
    host_current_ = true;
  }
  return host_;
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
  local_current_ = false;
  ++steps_;
}

double celerity_of_depth(double depth, double min_flow_depth_m) { return depth > min_flow_depth_m ? std::sqrt(SCARP_G * depth) : 0.0; }

State make_state(const Grid& grid, const std::vector<double>& eta, const std::vector<double>& u,
                 const std::vector<double>& v, double min_flow_depth_m) {
  State s;
  s.resize(grid.size());
  s.dep = grid.dep;
  for (size_t k = 0; k < grid.size(); ++k) {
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
  if (!b) return water_volume(grid, solver.state(), solver.celmin());
  const State& local = solver.local_state();
  const NodeRect h = b->local();
  ExactSum mine;
  add_water(grid, NodeAreas(grid), local, solver.celmin(), b->owned(),
            [&](int i, int j) { return static_cast<size_t>(j - h.j0) * h.nx + static_cast<size_t>(i - h.i0); }, mine);
  std::vector<std::uint64_t> all;
  b->gather_u64(std::vector<std::uint64_t>(mine.limbs().begin(), mine.limbs().end()), all);
  ExactSum total;
  for (size_t r = 0; r * ExactSum::kLimbs < all.size(); ++r) total.add(ExactSum::from_limbs(all.data() + r * ExactSum::kLimbs));
  return total.value();
}

}  // namespace scarp
