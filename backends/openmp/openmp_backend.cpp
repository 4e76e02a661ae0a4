// openmp_backend.cpp — thin launcher of kernels/sweep.h over the lines of the grid.
#include "openmp_backend.hpp"

#include <algorithm>
#include <stdexcept>

#ifdef _OPENMP
#include <omp.h>
#endif

extern "C" {
#include "../../kernels/sweep.h"
}

namespace scarp {

namespace {
int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}
int thread_id() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}
}  // namespace

OpenMPBackend::OpenMPBackend(const SweepGeometry& geometry) : geo_(geometry) {
  const size_t n = static_cast<size_t>(geo_.nx) * geo_.ny;
  s_.resize(n);
  const size_t longest = static_cast<size_t>(std::max(geo_.nx, geo_.ny));
  zeros_.assign(longest, 0.0);
  scratch_.resize(static_cast<size_t>(max_threads()));
  for (auto& b : scratch_) {
    b.c.assign(longest, 0.0);
    b.u.assign(longest, 0.0);
    b.v.assign(longest, 0.0);
    b.flags.assign(longest, 0);
  }
}

void OpenMPBackend::upload(const State& state) {
  const size_t n = static_cast<size_t>(geo_.nx) * geo_.ny;
  for (auto* a : {&state.dep, &state.cel, &state.xvel, &state.yvel, &state.hmax, &state.velmax})
    if (a->size() != n) throw std::invalid_argument("openmp backend: state array size does not match the grid");
  s_ = state;
}

void OpenMPBackend::download(State& state) {
  state.cel = s_.cel;
  state.xvel = s_.xvel;
  state.yvel = s_.yvel;
  state.hmax = s_.hmax;
  state.velmax = s_.velmax;
  if (state.dep.size() != s_.dep.size()) state.dep = s_.dep;
}

void OpenMPBackend::sweep(Direction dir, const SweepForcing& forcing) {
  const int nx = geo_.nx, ny = geo_.ny;
  const bool along_x = (dir == Direction::x);
  if (along_x ? !geo_.xrun() : !geo_.yrun()) return;
  const int first = along_x ? geo_.first_row() : geo_.first_column();
  const int last = along_x ? geo_.last_row() : geo_.last_column();

  scarp_sweep_params sp;
  sp.dt = geo_.dt;
  sp.ground = geo_.ground;
  sp.celmin = std::sqrt(SCARP_G * geo_.ground);
  sp.crough = geo_.crough;

  double* cel = s_.cel.data();
  double* un = along_x ? s_.xvel.data() : s_.yvel.data();  // along the sweep
  double* ut = along_x ? s_.yvel.data() : s_.xvel.data();  // transverse
  const double* dep = s_.dep.data();
  const double* ds = along_x ? geo_.s1.data() : geo_.s2.data();
  const double* curv = along_x ? zeros_.data() : geo_.zeta.data();
  const int along = along_x ? 0 : 1;  // forcing component along the sweep (u east or v north)

#pragma omp parallel for schedule(static)
  for (int line = first; line <= last; ++line) {
    scarp_line L;
    L.n = along_x ? nx : ny;
    L.base = along_x ? static_cast<scarp_index>(line) * nx : line;
    L.stride = along_x ? 1 : nx;
    L.sbase = 0;
    L.sstride = 1;
    L.dsbase = along_x ? static_cast<scarp_index>(line) * (nx - 1) : 0;
    L.dsstride = 1;
    L.cvbase = 0;
    L.cvstride = 1;
    if (!scarp_line_is_wet(cel, L, sp.celmin)) continue;  // a dry line is not written back (§14.1)

    LineScratch& b = scratch_[static_cast<size_t>(thread_id())];
    double *fc = b.c.data(), *fu = b.u.data(), *fv = b.v.data();
    unsigned char* flg = b.flags.data();
    for (int k = 0; k < L.n; ++k) scarp_front_node(cel, un, ut, dep, fc, fu, fv, flg, L, sp, k);
    for (int k = 0; k < L.n; ++k) scarp_update_node(fc, fu, fv, flg, dep, ds, curv, cel, un, ut, L, sp, k);
    for (int k = 1; k < L.n - 1; ++k) scarp_shore_node(flg, cel, un, L, k);
    scarp_forcing low = {0.0, 0.0, 0.0}, high = {0.0, 0.0, 0.0};
    if (forcing.low) {
      const double* e = forcing.low + 3 * line;
      low.along = e[along];
      low.trans = e[1 - along];
      low.eta = e[2];
    }
    if (forcing.high) {
      const double* e = forcing.high + 3 * line;
      high.along = e[along];
      high.trans = e[1 - along];
      high.eta = e[2];
    }
    scarp_edge_node(fc, fu, fv, flg, dep, ds, curv, cel, un, ut, L, sp, 0, low);
    scarp_edge_node(fc, fu, fv, flg, dep, ds, curv, cel, un, ut, L, sp, L.n - 1, high);
  }
}

void OpenMPBackend::update_max() {
  const scarp_index n = static_cast<scarp_index>(geo_.nx) * geo_.ny;
  const double* cel = s_.cel.data();
  const double* xv = s_.xvel.data();
  const double* yv = s_.yvel.data();
  double* hmax = s_.hmax.data();
  double* vmax = s_.velmax.data();
#pragma omp parallel for schedule(static)
  for (scarp_index i = 0; i < n; ++i) scarp_max_node(cel, xv, yv, hmax, vmax, i);
}

}  // namespace scarp
