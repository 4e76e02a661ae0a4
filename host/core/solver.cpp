// solver.cpp — the time step of one grid.
#include "solver.hpp"

#include <cmath>

#include "../../kernels/portable.h"
#include "../../backends/error.hpp"
#include "run_log.hpp"

namespace scarp {

Solver::Solver(Grid grid, double dt, double min_flow_depth_m, double manning_n_squared, const std::string& backend,
               const BackendOptions& options)
    : grid_(std::move(grid)), geo_(make_geometry(grid_, dt, min_flow_depth_m, manning_n_squared)),
      celmin_(geo_.celmin()), backend_(make_backend(backend, geo_, options)) {
  ranges_.s1 = value_range(geo_.s1);
  ranges_.s2 = value_range(geo_.s2);
  geo_ = geo_.scalars();
  if (!(min_flow_depth_m > 0)) throw Error("minimal flow depth h_min must be > 0 (got " + std::to_string(min_flow_depth_m) + ")");
  if (!(dt > 0)) throw Error("time step must be > 0 (got " + std::to_string(dt) + ")");
}

void Solver::set_state(State s) {
  // A state without running maxima (initial_state) starts them at 0.
  if (s.hmax.empty()) s.hmax.assign(s.cel.size(), 0.0);
  if (s.velmax.empty()) s.velmax.assign(s.cel.size(), 0.0);
  if (backend_->host_state()) {
    backend_->adopt(std::move(s));
    return;
  }
  backend_->upload(s);
  host_ = std::move(s);
  host_current_ = true;
}

SweepGeometry Solver::geometry() const {
  return make_geometry(grid_, geo_.dt, geo_.min_flow_depth_m, geo_.manning_n_squared);
}

const State& Solver::state() {
  if (const State* own = backend_->host_state()) return *own;
  if (!host_current_) {
    backend_->download(host_);
    host_current_ = true;
  }
  return host_;
}

void Solver::step(const SweepForcing& fx, const SweepForcing& fy) {
  if (geo_.xrun()) backend_->sweep(Direction::x, fx);
  if (geo_.yrun()) backend_->sweep(Direction::y, fy);
  backend_->update_max();
  host_current_ = false;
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


double water_volume(const Grid& grid, const State& s, double celmin) {
  const NodeAreas area(grid);
  double total = 0;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const size_t k = grid.at(i, j);
      if (s.cel[k] > celmin) total += (s.cel[k] * s.cel[k]) / SCARP_G * area.at(i, j);
    }
  return total;
}

}  // namespace scarp
