// openmp_backend.cpp — thin launcher of kernels/sweep.h over the lines of the grid.
#include "openmp_backend.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#ifdef _OPENMP
#include <omp.h>
#endif

// The vectorised loops (front_update_simd) need the if-conversion of the kernels' selects, which GCC only makes
// when floating-point operations may be assumed not to trap: the values (IEEE +, -, *, /, sqrt, compares, no
// contraction) are the same, only the exception flags are not observed.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-trapping-math")
#endif
extern "C" {
#include "../../kernels/sweep.h"
}
#include "../backend_shared.hpp"
#include "../error.hpp"

namespace scarp {

namespace {
// Grids below this many nodes are swept on one thread.
constexpr long kMinNodesForThreads = 16384;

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
int omp_team_size() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

// Splits blocks 0..cost.size()-1 into `parts` contiguous ranges of about equal summed cost: range r is
// bounds[r] .. bounds[r+1]-1 (bounds has parts+1 entries, the first 0 and the last cost.size(); a range may be
// empty). Blocks whose cost is 0 (dry) are spread like the others: a range ends after the block whose prefix sum
// first reaches its share.
std::vector<int> balanced_ranges(const std::vector<double>& cost, int parts) {
  const int n = static_cast<int>(cost.size());
  std::vector<int> bounds(static_cast<size_t>(parts) + 1, n);
  bounds[0] = 0;
  double total = 0;
  for (double c : cost) total += c;
  double sum = 0;
  int r = 1;
  for (int b = 0; b < n && r < parts; ++b) {
    sum += cost[static_cast<size_t>(b)];
    while (r < parts && sum >= total * r / parts) bounds[static_cast<size_t>(r++)] = b + 1;
  }
  return bounds;
}
}  // namespace

OpenMPBackend::OpenMPBackend(const SweepGeometry& geometry) : geo_(geometry.scalars()) {
  // The state arrays come with the first upload or adopt (so a state handed over by adopt is never held twice).
  // arrival_ is allocated by the first arrival check (ensure_arrival): runs without one do not hold it.
  to_real(s2_, geometry.s2);
  to_real(zeta_, geometry.zeta);
  // Rows whose x spacing is one value in scarp_real (every grid scarp builds: the spacing depends on the row only).
  const size_t nx = static_cast<size_t>(geo_.nx), ny = static_cast<size_t>(geo_.ny);
  uniform_row_.assign(ny, 0);
  bool all_uniform = geo_.nx > 2;
  if (geo_.nx > 2)
    for (size_t j = 0; j < ny; ++j) {
      const double* r = geometry.s1.data() + j * (nx - 1);
      const scarp_real first = static_cast<scarp_real>(r[0]);
      bool same = true;
      for (size_t i = 1; i < nx - 1 && same; ++i) {
        const scarp_real v = static_cast<scarp_real>(r[i]);
        same = std::memcmp(&v, &first, sizeof v) == 0;
      }
      uniform_row_[j] = same;
      all_uniform = all_uniform && same;
    }
  // Every row of one spacing: s1_ keeps one value per row (the lines then address it with stride 0), not nx-1.
  if (all_uniform) {
    s1_.resize(ny);
    for (size_t j = 0; j < ny; ++j) s1_[j] = static_cast<scarp_real>(geometry.s1[j * (nx - 1)]);
    s1_per_row_ = true;
  } else {
    to_real(s1_, geometry.s1);
  }
  const size_t longest = static_cast<size_t>(std::max(geo_.nx, geo_.ny));
  zeros_.assign(longest, 0);
  if (!kRealIsDouble) {
    force_low_.assign(3 * longest, 0);
    force_high_.assign(3 * longest, 0);
  }
  line_block_ = geo_.nx >= kWideFromColumns ? kWideLineBlock : kLineBlock;
  scratch_.resize(static_cast<size_t>(max_threads()));
  for (auto& b : scratch_) {
    b.c.assign(line_block_ * longest, 0.0);
    b.u.assign(line_block_ * longest, 0.0);
    b.v.assign(line_block_ * longest, 0.0);
    b.flags.assign(line_block_ * longest, 0);
    b.wide_flags.assign(line_block_ * longest, 0);
    b.row_bits.assign(longest, 0);
  }
}

void OpenMPBackend::upload(const State& state) {
  check_state_size(state, geo_, "openmp");
  to_real(s_.dep, state.dep);
  to_real(s_.cel, state.cel);
  to_real(s_.xvel, state.xvel);
  to_real(s_.yvel, state.yvel);
  to_real(s_.hmax, state.hmax);
  to_real(s_.velmax, state.velmax);
}

void OpenMPBackend::adopt(State&& state) {
#if defined(SCARP_REAL_FLOAT)
  upload(state);
#else
  check_state_size(state, geo_, "openmp");
  s_ = std::move(state);
#endif
}

const State* OpenMPBackend::host_state() const {
#if defined(SCARP_REAL_FLOAT)
  return nullptr;
#else
  return &s_;
#endif
}

void OpenMPBackend::download(State& state) {
  to_double(state.cel, s_.cel);
  to_double(state.xvel, s_.xvel);
  to_double(state.yvel, s_.yvel);
  to_double(state.hmax, s_.hmax);
  to_double(state.velmax, s_.velmax);
  if (state.dep.size() != s_.dep.size()) to_double(state.dep, s_.dep);
}

namespace {

// Everything one sweep direction needs, taken from the geometry and the state.
struct SweepSetup {
  bool along_x;
  int first, last;           // lines swept: rows (x) or columns (y), 0-based
  int lines;                 // number of lines of that kind in the grid (ny or nx): forcing arrays hold 3 per line
  scarp_sweep_params sp;
  scarp_real *cel, *un, *ut;  // state: celerity, velocity along and across the sweep
  const scarp_real *dep, *ds, *curv;
  int along;                 // forcing component along the sweep
  const scarp_real *force_low, *force_high;  // forcing (3 per line) or null: still water
  bool ds_per_row;           // x-sweep: ds holds one spacing per row (all rows of one spacing)
  bool low_edge, high_edge;  // the edge pass runs at the lines' low / high end (a block: only at the grid's edge)
  const unsigned char* given_wet;  // pass 0's line flags per line index (a block's, combined), or null: tested here
  // Line `line` with grid-layout scratch (scratch pointers then index like the state).
  scarp_line grid_line(int line, const SweepGeometry& g) const {
    if (!along_x) return scarp_grid_line(line, 1, g.nx, 0, g.ny);
    scarp_line L = scarp_grid_line(line, g.nx, 1, g.nx - 1, g.nx);
    if (ds_per_row) {
      L.dsbase = line;
      L.dsstride = 0;
    }
    return L;
  }
};

// The forcing array f (3 per line, `lines` lines) as scarp_real: f itself in the double build, else rounded
// into the preallocated `buffer`. Null stays null (still water).
const scarp_real* real_forcing(const double* f, int lines, RealVector& buffer) {
  if (!f) return nullptr;
#if defined(SCARP_REAL_FLOAT)
  const size_t n = 3 * static_cast<size_t>(lines);
  for (size_t k = 0; k < n; ++k) buffer[k] = static_cast<scarp_real>(f[k]);
  return buffer.data();
#else
  (void)lines;
  (void)buffer;
  return f;
#endif
}

template <class StateT>
SweepSetup make_setup(Direction dir, const SweepGeometry& g, StateT& s, const RealVector& s1, const RealVector& s2,
                      const RealVector& zeta, const RealVector& zeros) {
  SweepSetup S;
  S.along_x = (dir == Direction::x);
  S.first = S.along_x ? g.first_row() : g.first_column();
  S.last = S.along_x ? g.last_row() : g.last_column();
  S.lines = S.along_x ? g.ny : g.nx;
  S.sp = sweep_params(g);
  S.cel = s.cel.data();
  S.un = S.along_x ? s.xvel.data() : s.yvel.data();
  S.ut = S.along_x ? s.yvel.data() : s.xvel.data();
  S.dep = s.dep.data();
  S.ds = S.along_x ? s1.data() : s2.data();
  S.curv = S.along_x ? zeros.data() : zeta.data();
  S.along = S.along_x ? 0 : 1;
  S.force_low = S.force_high = nullptr;
  S.ds_per_row = false;
  S.low_edge = g.low_edge(S.along_x);
  S.high_edge = g.high_edge(S.along_x);
  S.given_wet = nullptr;
  return S;
}

scarp_forcing end_forcing(const scarp_real* f, int line, int along) {
  scarp_forcing still = {0, 0, 0};
  return f ? scarp_line_forcing(f, line, along) : still;
}

}  // namespace

namespace {

// The front and update passes of one block of lines, vectorised (`#pragma omp simd`): in the x-sweep (one row)
// the lanes run along the row, in the y-sweep (`count` adjacent columns, all wet) across the columns, node by
// node. The interior nodes go through the branch-free per-node forms of kernels/sweep.h (scarp_front_at,
// scarp_update_interior_at: the same operations on the same values as scarp_front_node / scarp_update_node, so
// the same bits); the end nodes through the per-node functions. kNoFriction: manning_n_squared is +0 (its shortcut then
// folds away at compile time). x-sweep rows whose spacing is one value (uniform_row) pass it as a scalar, so the
// spacing-only subexpressions (tau = dt/(fm+fp)) are computed once per row.
__attribute__((always_inline)) inline void store_front(scarp_real* fc, scarp_real* fu, scarp_real* fv, scarp_index* wf,
                                                       scarp_index o, scarp_front_state st) {
  fc[o] = st.c;
  fu[o] = st.u;
  fv[o] = st.v;
  wf[o] = static_cast<scarp_index>(st.flags);
}

// Whether some node o0..o1-1 of the scratch is wet after the front (flag bits wf).
__attribute__((always_inline)) inline bool any_wet(const scarp_index* wf, scarp_index o0, scarp_index o1) {
  scarp_index bits = 0;
#pragma omp simd reduction(| : bits)
  for (scarp_index o = o0; o < o1; ++o) bits |= wf[o];
  return (bits & SCARP_FLAG_WET) != 0;
}

// Whether every node o0..o1-1 of the scratch is wet after the front (flag bits wf).
__attribute__((always_inline)) inline bool all_wet_after_front(const scarp_index* wf, scarp_index o0, scarp_index o1) {
  scarp_index bits = SCARP_FLAG_WET;
#pragma omp simd reduction(& : bits)
  for (scarp_index o = o0; o < o1; ++o) bits &= wf[o];
  return (bits & SCARP_FLAG_WET) != 0;
}

// What a row (the line in the x-sweep, one row of a y block) holds after its front pass, as bits.
constexpr unsigned kRowFlooded = 1;  // a node that flooded in this sweep (scarp_flooded: the shore pass's nodes)
constexpr unsigned kRowFast = 2;     // a node that passes scarp_maybe_two_cell
constexpr unsigned kRowAllWet = 4;   // every node wet after the front

// The flag bytes of scratch nodes o0..o1-1 narrowed from their index-wide bits wf (the shore and edge passes read
// bytes), and the row's kRow* bits.
__attribute__((always_inline)) inline unsigned narrow_flags(const scarp_index* wf, const scarp_real* fc,
                                                            const scarp_real* fu, unsigned char* flg, scarp_index o0,
                                                            scarp_index o1) {
  scarp_index any = 0, fast = 0;  // index-wide, as the lanes of the doubles: no narrowing of the compares
#pragma omp simd reduction(| : any, fast)
  for (scarp_index o = o0; o < o1; ++o) {
    any |= wf[o];
    fast |= static_cast<scarp_index>(scarp_maybe_two_cell(fc[o], fu[o]));
  }
  const unsigned bits = fast ? kRowFast : 0u;
  // No node dry at the start (no SCARP_FLAG_LAND; the flags are never 0): every flag is SCARP_FLAG_WET, all wet
  // after the front, none flooded. The bytes are then stored as a fill (the narrowing of the 64-bit lanes to bytes
  // was about 2% of the sweeps' instructions, valgrind on OK30).
  if (!(any & SCARP_FLAG_LAND)) {
    std::memset(flg + o0, SCARP_FLAG_WET, static_cast<size_t>(o1 - o0));
    return bits | kRowAllWet;
  }
  // flooded: bit 0 of f & (f >> 1) is scarp_flooded(f) (SCARP_FLAG_LAND and SCARP_FLAG_WET both set), one shift
  // and one AND per lane where the bool of scarp_flooded costs compares and a widening
  static_assert(SCARP_FLAG_LAND == 1u && SCARP_FLAG_WET == 2u, "flooded: f & (f >> 1) needs LAND = 1, WET = 2");
  scarp_index flooded = 0, all = SCARP_FLAG_WET;
#pragma omp simd reduction(| : flooded) reduction(& : all)
  for (scarp_index o = o0; o < o1; ++o) {
    flg[o] = static_cast<unsigned char>(wf[o]);
    flooded |= wf[o] & (wf[o] >> 1);
    all &= wf[o];
  }
  return bits | ((flooded & 1) ? kRowFlooded : 0u) | ((all & SCARP_FLAG_WET) ? kRowAllWet : 0u);
}

// The update of nodes that are all dry after the front: their post-front state carried forward (what
// scarp_update_interior_at selects for them), scratch nodes o0.. to state nodes i0.. with stride st.
__attribute__((always_inline)) inline void carry_front(const scarp_real* fc, const scarp_real* fu, const scarp_real* fv,
                                                       scarp_real* cel, scarp_real* un, scarp_real* ut, scarp_index o0,
                                                       scarp_index i0, int count) {
#pragma omp simd  // scratch and state never overlap
  for (int w = 0; w < count; ++w) {
    cel[i0 + w] = fc[o0 + w];
    un[i0 + w] = fu[o0 + w];
    ut[i0 + w] = fv[o0 + w];
  }
}

// Columns of a full y block (OpenMPBackend::kLineBlock, kWideLineBlock): the common cases, compiled with the count
// as a constant.
constexpr int kFullBlock = 32;
constexpr int kWideBlock = 64;

// Nodes of a row taken together in the x-sweep: a chunk with no wet node after the front (land) is carried, not
// updated; a chunk wet before the front is its own post-front state, the front rule not evaluated.
constexpr int kUpdateChunk = 32;

// Whether the `count` nodes from cel on are all wet at the start of the sweep.
__attribute__((always_inline)) inline bool all_wet(const scarp_real* cel, int count, scarp_real celmin) {
  int land = 0;
#pragma omp simd reduction(| : land)
  for (int w = 0; w < count; ++w) land |= scarp_is_land(cel[w], celmin);
  return land == 0;
}

// Whether the `count` nodes from cel on are all dry at the start of the sweep.
__attribute__((always_inline)) inline bool all_dry(const scarp_real* cel, int count, scarp_real celmin) {
  int wet = 0;
#pragma omp simd reduction(| : wet)
  for (int w = 0; w < count; ++w) wet |= !scarp_is_land(cel[w], celmin);
  return wet == 0;
}

// The front pass of `count` nodes that stay dry (all dry, and so are their neighbours along the sweep): scratch
// nodes o0.. get the zero state.
__attribute__((always_inline)) inline void front_of_dry_run(scarp_real* fc, scarp_real* fu, scarp_real* fv,
                                                            scarp_index* wf, scarp_index o0, int count) {
#pragma omp simd
  for (int w = 0; w < count; ++w) store_front(fc, fu, fv, wf, o0 + w, scarp_front_of_dry());
}

// The front pass of `count` nodes that are all wet (all_wet): scratch nodes o0.. get their own state.
__attribute__((always_inline)) inline void front_of_wet_run(const scarp_real* cel, const scarp_real* un,
                                                            const scarp_real* ut, scarp_real* fc, scarp_real* fu,
                                                            scarp_real* fv, scarp_index* wf, scarp_index o0, int count) {
#pragma omp simd
  for (int w = 0; w < count; ++w) store_front(fc, fu, fv, wf, o0 + w, scarp_front_of_wet(cel[w], un[w], ut[w]));
}

// The flag bits a vectorised update uses for a node's own and its neighbours' wet test: their own (wf), or, where
// the caller knows that they are all wet after the front (kAllWet), the constant SCARP_FLAG_WET, so that the
// mirror selects of scarp_neighbour_at and the final select of scarp_update_interior_at fold away (they would
// pick the same values).
template <bool kAllWet>
__attribute__((always_inline)) inline scarp_index flag_of(const scarp_index* wf, scarp_index o) {
  return kAllWet ? static_cast<scarp_index>(SCARP_FLAG_WET) : wf[o];
}

// The vectorised update of a row's interior nodes k0..k1-1 (x-sweep). kTwoCell = false: no node of the row takes
// the two-cell branch (its roots and divisions are then not computed). kUniform: the row has one spacing, ds[0].
// kAllWet: nodes k0-1..k1 are all wet after the front.
template <bool kNoFriction, bool kTwoCell, bool kUniform, bool kAllWet>
__attribute__((always_inline)) inline void update_x_chunk(const scarp_real* fc, const scarp_real* fu,
                                                          const scarp_real* fv, const scarp_index* wf,
                                                          const scarp_real* dep, scarp_real* cel, scarp_real* un,
                                                          scarp_real* ut, const scarp_real* ds, int k0, int k1,
                                                          scarp_sweep_params sp) {
  if (kUniform) {
    const scarp_real f = ds[0], tau = scarp_tau(sp.dt, f, f);
#pragma omp simd
    for (int k = k0; k < k1; ++k)
      scarp_update_interior_at(kNoFriction, kTwoCell, fc, fu, fv, dep, cel, un, ut, flag_of<kAllWet>(wf, k),
                               flag_of<kAllWet>(wf, k - 1), flag_of<kAllWet>(wf, k + 1), k, 1, k, 1, f, f, tau,
                               SCARP_C(0.0), sp);
  } else {
#pragma omp simd
    for (int k = k0; k < k1; ++k)
      scarp_update_interior_at(kNoFriction, kTwoCell, fc, fu, fv, dep, cel, un, ut, flag_of<kAllWet>(wf, k),
                               flag_of<kAllWet>(wf, k - 1), flag_of<kAllWet>(wf, k + 1), k, 1, k, 1, ds[k - 1], ds[k],
                               scarp_tau(sp.dt, ds[k - 1], ds[k]), SCARP_C(0.0), sp);
  }
}

// The vectorised update of a row's interior nodes (x-sweep), chunk by chunk: a chunk with no wet node is carried,
// one wet throughout (with its two neighbours) runs without the dry-neighbour selects. row_all_wet: the row's
// kRowAllWet (every chunk is then wet throughout).
template <bool kNoFriction, bool kTwoCell, bool kUniform>
__attribute__((always_inline)) inline void update_x(const scarp_real* fc, const scarp_real* fu, const scarp_real* fv,
                                                    const scarp_index* wf, const scarp_real* dep, scarp_real* cel,
                                                    scarp_real* un, scarp_real* ut, const scarp_real* ds, int n,
                                                    bool row_all_wet, scarp_sweep_params sp) {
  if (row_all_wet) {
    for (int k0 = 1; k0 < n - 1; k0 += kUpdateChunk)
      update_x_chunk<kNoFriction, kTwoCell, kUniform, true>(fc, fu, fv, wf, dep, cel, un, ut, ds, k0,
                                                            std::min(k0 + kUpdateChunk, n - 1), sp);
    return;
  }
  for (int k0 = 1; k0 < n - 1; k0 += kUpdateChunk) {
    const int k1 = std::min(k0 + kUpdateChunk, n - 1);
    if (!any_wet(wf, k0, k1)) {
      carry_front(fc, fu, fv, cel, un, ut, k0, k0, k1 - k0);
      continue;
    }
    if (all_wet_after_front(wf, k0 - 1, k1 + 1))
      update_x_chunk<kNoFriction, kTwoCell, kUniform, true>(fc, fu, fv, wf, dep, cel, un, ut, ds, k0, k1, sp);
    else
      update_x_chunk<kNoFriction, kTwoCell, kUniform, false>(fc, fu, fv, wf, dep, cel, un, ut, ds, k0, k1, sp);
  }
}

// The vectorised update of one node row of a y block (lanes across its `count` columns); kAllWet: the row and its
// two neighbour rows are all wet after the front.
template <bool kNoFriction, bool kTwoCell, bool kAllWet>
__attribute__((always_inline)) inline void update_y(const scarp_real* kc, const scarp_real* ku, const scarp_real* kv,
                                                    const scarp_index* kf, const scarp_real* dep, scarp_real* cel,
                                                    scarp_real* un, scarp_real* ut, int count, int nx, scarp_real fm,
                                                    scarp_real fp, scarp_real s, scarp_sweep_params sp) {
  const scarp_real tau = scarp_tau(sp.dt, fm, fp);
#pragma omp simd
  for (int w = 0; w < count; ++w)
    scarp_update_interior_at(kNoFriction, kTwoCell, kc, ku, kv, dep, cel, un, ut, flag_of<kAllWet>(kf, w),
                             flag_of<kAllWet>(kf, w - count), flag_of<kAllWet>(kf, w + count), w, count, w, nx, fm, fp,
                             tau, s, sp);
}

// The y-sweep of `count` adjacent wet columns (lanes across the columns), row by row. Row k's update needs the
// post-front state of rows k-1..k+1 and overwrites row k, whose pre-sweep values the front of row k+1 has already
// read; the shore limiter of row k-1 needs the updated rows k-2 and k. So the passes roll down the block: front of
// row k+1, update of row k, shore of row k-1: the same operations
// on the same values as pass after pass (kernels/sweep.h), with every row's data touched while it is in cache.
// The scratch holds row k of column w at k*count + w.
template <bool kSimdFront>
__attribute__((always_inline)) inline unsigned front_row_y(const SweepSetup& S, scarp_index line0, int count, int nx,
                                                           int n, int k, scarp_real* fc, scarp_real* fu, scarp_real* fv,
                                                           unsigned char* flg, scarp_index* wf) {
  const scarp_sweep_params sp = S.sp;
  const scarp_index row = static_cast<scarp_index>(k) * nx + line0;
  const scarp_index o0 = static_cast<scarp_index>(k) * count;
  const scarp_real *cel = S.cel + row, *un = S.un + row, *ut = S.ut + row, *dep = S.dep + row;
  if (k == 0) {
    for (int w = 0; w < count; ++w) store_front(fc, fu, fv, wf, o0 + w, scarp_front_at(cel, un, ut, dep, w, w, w + nx, 0, n, sp));
  } else if (k == n - 1) {
    for (int w = 0; w < count; ++w) store_front(fc, fu, fv, wf, o0 + w, scarp_front_at(cel, un, ut, dep, w, w - nx, w, k, n, sp));
  } else if (kSimdFront) {
    if (all_wet(cel, count, sp.celmin)) {
      front_of_wet_run(cel, un, ut, fc, fu, fv, wf, o0, count);
    } else if (all_dry(cel, count, sp.celmin) && all_dry(cel - nx, count, sp.celmin) &&
               all_dry(cel + nx, count, sp.celmin)) {
      front_of_dry_run(fc, fu, fv, wf, o0, count);
    } else {
#pragma omp simd
      for (int w = 0; w < count; ++w) store_front(fc, fu, fv, wf, o0 + w, scarp_front_at(cel, un, ut, dep, w, w - nx, w + nx, k, n, sp));
    }
  } else {
    for (int w = 0; w < count; ++w) store_front(fc, fu, fv, wf, o0 + w, scarp_front_at(cel, un, ut, dep, w, w - nx, w + nx, k, n, sp));
  }
  return narrow_flags(wf, fc, fu, flg, o0, o0 + count);
}

// The update of interior row k (1 <= k <= n-2) of the block, from the scratch rows k-1..k+1; `near`: the kRow* bits
// of these rows, or-ed (kRowFast) and and-ed (kRowAllWet).
template <bool kNoFriction>
__attribute__((always_inline)) inline void update_row_y(const SweepSetup& S, scarp_index line0, int count, int nx,
                                                        int k, const scarp_real* fc, const scarp_real* fu,
                                                        const scarp_real* fv, const scarp_index* wf, unsigned near) {
  const scarp_sweep_params sp = S.sp;
  const scarp_index row = static_cast<scarp_index>(k) * nx + line0;
  const scarp_real* dep = S.dep + row;
  scarp_real *cel = S.cel + row, *un = S.un + row, *ut = S.ut + row;
  const scarp_real fm = S.ds[k - 1], fp = S.ds[k], s = S.curv[k];
  const scarp_index o0 = static_cast<scarp_index>(k) * count;
  const scarp_real *kc = fc + o0, *ku = fu + o0, *kv = fv + o0;
  const scarp_index* kf = wf + o0;
  const bool rows_all_wet = (near & kRowAllWet) != 0;
  if (!rows_all_wet && !any_wet(kf, 0, count)) return carry_front(kc, ku, kv, cel, un, ut, 0, 0, count);
  // the two-cell branch only where some node of the row takes it (scarp_two_cell_at: the update's own test), which
  // needs a fast node in rows k-1..k+1 (scarp_maybe_two_cell: the cheap test first)
  int two_cell = 0;
  if (near & kRowFast) {
#pragma omp simd reduction(| : two_cell)
    for (int w = 0; w < count; ++w)
      two_cell |= scarp_two_cell_at(kc, ku, kv, dep, kf[w - count], kf[w + count], w, count, w, nx, sp.min_flow_depth_m);
  }
  if (two_cell)
    update_y<kNoFriction, true, false>(kc, ku, kv, kf, dep, cel, un, ut, count, nx, fm, fp, s, sp);
  else if (rows_all_wet)
    update_y<kNoFriction, false, true>(kc, ku, kv, kf, dep, cel, un, ut, count, nx, fm, fp, s, sp);
  else
    update_y<kNoFriction, false, false>(kc, ku, kv, kf, dep, cel, un, ut, count, nx, fm, fp, s, sp);
}

// Rows ahead of the front pass that the y roll asks the memory for (prefetch_row_y). A block reads each row's
// 32 columns (4 cache lines per array) with a stride of a whole grid row: on grids of thousands of columns the
// hardware prefetcher does not run far enough ahead of such a walk.
constexpr int kPrefetchRows = 6;

// Prefetch of row k's state (celerity, velocities, depth) for a block of `count` columns from line0.
__attribute__((always_inline)) inline void prefetch_row_y(const SweepSetup& S, scarp_index line0, int count, int nx,
                                                          int k) {
  const scarp_index row = static_cast<scarp_index>(k) * nx + line0;
  constexpr int kPerLine = 64 / static_cast<int>(sizeof(scarp_real));
  for (int w = 0; w < count; w += kPerLine) {
    __builtin_prefetch(S.cel + row + w, 1);
    __builtin_prefetch(S.un + row + w, 1);
    __builtin_prefetch(S.ut + row + w, 1);
    __builtin_prefetch(S.dep + row + w, 0);
  }
}

// kCount > 0: the block has that many columns (count == kCount), a constant in every loop below (no remainder
// iterations, constant scratch strides); 0: count as given.
template <bool kNoFriction, bool kSimdFront, int kCount>
__attribute__((always_inline)) inline void sweep_columns_y(const SweepSetup& S, const scarp_line* L, int count, int nx,
                                                           scarp_real* fc, scarp_real* fu, scarp_real* fv,
                                                           unsigned char* flg, scarp_index* wf, unsigned char* rows) {
  if (kCount > 0) count = kCount;
  const scarp_sweep_params sp = S.sp;
  const int n = L[0].n;
  const scarp_index line0 = L[0].base;
  // rows[k]: row k's kRow* bits (its front pass's): rows without a flooded node skip the shore pass, the update of a
  // row skips the two-cell test unless it or a neighbour row has a fast node
  rows[0] = static_cast<unsigned char>(front_row_y<kSimdFront>(S, line0, count, nx, n, 0, fc, fu, fv, flg, wf));
  rows[1] = static_cast<unsigned char>(front_row_y<kSimdFront>(S, line0, count, nx, n, 1, fc, fu, fv, flg, wf));
  for (int w = 0; w < count; ++w) scarp_update_node(fc, fu, fv, flg, S.dep, S.ds, S.curv, S.cel, S.un, S.ut, L[w], sp, 0);
  for (int k = 1; k <= n - 2; ++k) {
    if (k + kPrefetchRows < n) prefetch_row_y(S, line0, count, nx, k + kPrefetchRows);
    rows[k + 1] = static_cast<unsigned char>(front_row_y<kSimdFront>(S, line0, count, nx, n, k + 1, fc, fu, fv, flg, wf));
    update_row_y<kNoFriction>(S, line0, count, nx, k, fc, fu, fv, wf,
                              ((rows[k - 1] | rows[k] | rows[k + 1]) & kRowFast) |
                                  (rows[k - 1] & rows[k] & rows[k + 1] & kRowAllWet));
    if (k == n - 2)
      for (int w = 0; w < count; ++w)
        scarp_update_node(fc, fu, fv, flg, S.dep, S.ds, S.curv, S.cel, S.un, S.ut, L[w], sp, n - 1);
    if (k >= 2 && (rows[k - 1] & kRowFlooded)) {
      for (int w = 0; w < count; ++w) scarp_shore_node(flg, S.cel, S.un, L[w], k - 1);
    }
  }
  if (rows[n - 2] & kRowFlooded)
    for (int w = 0; w < count; ++w) scarp_shore_node(flg, S.cel, S.un, L[w], n - 2);
}

// Returns the x-sweep row's kRow* bits (0 in the y-sweep, which runs its shore pass itself); `rows`: scratch of
// one byte per row of a y block.
template <bool kNoFriction, bool kSimdFront>
__attribute__((always_inline)) inline unsigned front_update_simd(const SweepSetup& S, const scarp_line* L, int count,
                                                             int nx, bool uniform_row, scarp_real* fc,
                                                             scarp_real* fu, scarp_real* fv, unsigned char* flg,
                                                             scarp_index* wf, unsigned char* rows) {
  const scarp_sweep_params sp = S.sp;
  const int n = L[0].n;
  // Front: post-front state to fc, fu, fv and the flag bits to wf (index-wide: no narrow lanes in the loops);
  // the flag bytes that the shore and edge passes read are narrowed from wf afterwards.
  if (S.along_x) {
    const scarp_line& l = L[0];
    const scarp_real *cel = S.cel + l.base, *un = S.un + l.base, *ut = S.ut + l.base, *dep = S.dep + l.base;
    const scarp_real* ds = S.ds + l.dsbase;
    store_front(fc, fu, fv, wf, 0, scarp_front_at(cel, un, ut, dep, 0, 0, 1, 0, n, sp));
    if (kSimdFront) {
      for (int k0 = 1; k0 < n - 1; k0 += kUpdateChunk) {
        const int k1 = std::min(k0 + kUpdateChunk, n - 1);
        if (all_wet(cel + k0, k1 - k0, sp.celmin)) {
          front_of_wet_run(cel + k0, un + k0, ut + k0, fc, fu, fv, wf, k0, k1 - k0);
          continue;
        }
        if (all_dry(cel + k0 - 1, k1 - k0 + 2, sp.celmin)) {  // the chunk and the nodes either side of it
          front_of_dry_run(fc, fu, fv, wf, k0, k1 - k0);
          continue;
        }
#pragma omp simd
        for (int k = k0; k < k1; ++k) store_front(fc, fu, fv, wf, k, scarp_front_at(cel, un, ut, dep, k, k - 1, k + 1, k, n, sp));
      }
    } else {
      for (int k = 1; k < n - 1; ++k) store_front(fc, fu, fv, wf, k, scarp_front_at(cel, un, ut, dep, k, k - 1, k + 1, k, n, sp));
    }
    store_front(fc, fu, fv, wf, n - 1, scarp_front_at(cel, un, ut, dep, n - 1, n - 2, n - 1, n - 1, n, sp));
    const unsigned bits = narrow_flags(wf, fc, fu, flg, 0, n);
    const bool row_all_wet = (bits & kRowAllWet) != 0;
    scarp_real *ocel = S.cel + l.base, *oun = S.un + l.base, *out = S.ut + l.base;
    scarp_update_node(fc, fu, fv, flg, S.dep, S.ds, S.curv, S.cel, S.un, S.ut, l, sp, 0);
    // the two-cell branch only where some node of the row takes it (scarp_two_cell_at: the update's own test), which
    // needs a fast node in the row (scarp_maybe_two_cell: the cheap test first)
    int two_cell = 0;
    if (bits & kRowFast) {
#pragma omp simd reduction(| : two_cell)
      for (int k = 1; k < n - 1; ++k) two_cell |= scarp_two_cell_at(fc, fu, fv, dep, wf[k - 1], wf[k + 1], k, 1, k, 1, sp.min_flow_depth_m);
    }
    if (uniform_row) {
      if (two_cell)
        update_x<kNoFriction, true, true>(fc, fu, fv, wf, dep, ocel, oun, out, ds, n, row_all_wet, sp);
      else
        update_x<kNoFriction, false, true>(fc, fu, fv, wf, dep, ocel, oun, out, ds, n, row_all_wet, sp);
    } else {
      if (two_cell)
        update_x<kNoFriction, true, false>(fc, fu, fv, wf, dep, ocel, oun, out, ds, n, row_all_wet, sp);
      else
        update_x<kNoFriction, false, false>(fc, fu, fv, wf, dep, ocel, oun, out, ds, n, row_all_wet, sp);
    }
    scarp_update_node(fc, fu, fv, flg, S.dep, S.ds, S.curv, S.cel, S.un, S.ut, l, sp, n - 1);
    return bits;
  }
  if (count == kFullBlock)
    sweep_columns_y<kNoFriction, kSimdFront, kFullBlock>(S, L, count, nx, fc, fu, fv, flg, wf, rows);
  else if (count == kWideBlock)
    sweep_columns_y<kNoFriction, kSimdFront, kWideBlock>(S, L, count, nx, fc, fu, fv, flg, wf, rows);
  else
    sweep_columns_y<kNoFriction, kSimdFront, 0>(S, L, count, nx, fc, fu, fv, flg, wf, rows);
  return 0;
}

// The instruction sets of front_update_simd: the baseline (x86-64: SSE2, 2 doubles per vector; there the
// front pass is faster branchy and scalar) and, chosen at run time where the CPU has it, AVX2 (4 doubles, front
// vectorised too). AVX2 alone: no FMA (and -ffp-contract=off), so both give the bits of the scalar code.
unsigned front_update_default(bool no_friction, const SweepSetup& S, const scarp_line* L, int count, int nx,
                              bool uniform_row, scarp_real* fc, scarp_real* fu, scarp_real* fv, unsigned char* flg,
                              scarp_index* wf, unsigned char* rows) {
  if (no_friction)
    return front_update_simd<true, false>(S, L, count, nx, uniform_row, fc, fu, fv, flg, wf, rows);
  else
    return front_update_simd<false, false>(S, L, count, nx, uniform_row, fc, fu, fv, flg, wf, rows);
}
#if defined(__GNUC__) && !defined(__clang__) && (defined(__x86_64__) || defined(__i386__))
#define SCARP_HAVE_AVX2_PATH 1
__attribute__((target("avx2"))) unsigned front_update_avx2(bool no_friction, const SweepSetup& S, const scarp_line* L,
                                                           int count, int nx, bool uniform_row, scarp_real* fc,
                                                           scarp_real* fu, scarp_real* fv, unsigned char* flg,
                                                           scarp_index* wf, unsigned char* rows) {
  if (no_friction)
    return front_update_simd<true, true>(S, L, count, nx, uniform_row, fc, fu, fv, flg, wf, rows);
  else
    return front_update_simd<false, true>(S, L, count, nx, uniform_row, fc, fu, fv, flg, wf, rows);
}
#endif
using FrontUpdateFn = unsigned (*)(bool, const SweepSetup&, const scarp_line*, int, int, bool, scarp_real*, scarp_real*,
                                   scarp_real*, unsigned char*, scarp_index*, unsigned char*);
// SCARP_SIMD=sse2 (or anything but "avx2"/unset) forces the baseline path: for comparing the two.
FrontUpdateFn pick_front_update() {
#if defined(SCARP_HAVE_AVX2_PATH)
  __builtin_cpu_init();
  const char* force = std::getenv("SCARP_SIMD");
  if ((!force || std::strcmp(force, "avx2") == 0) && __builtin_cpu_supports("avx2")) return front_update_avx2;
#endif
  return front_update_default;
}
const FrontUpdateFn front_update = pick_front_update();

// The shore and edge passes of the block's wet lines L[0..count-1] (at lines line_of[]), after its front and
// update passes.
void shore_and_edges(const SweepSetup& S, const scarp_line* L, const int* line_of, int count, bool with_shore,
                     const scarp_real* fc, const scarp_real* fu, const scarp_real* fv, const unsigned char* flg) {
  const int n = L[0].n;
  if (with_shore)
    for (int k = 1; k < n - 1; ++k)
      for (int w = 0; w < count; ++w) scarp_shore_node(flg, S.cel, S.un, L[w], k);
  for (int w = 0; w < count; ++w) {
    if (S.low_edge)
      scarp_edge_node(fc, fu, fv, flg, S.dep, S.ds, S.curv, S.cel, S.un, S.ut, L[w], S.sp, 0,
                      end_forcing(S.force_low, line_of[w], S.along));
    if (S.high_edge)
      scarp_edge_node(fc, fu, fv, flg, S.dep, S.ds, S.curv, S.cel, S.un, S.ut, L[w], S.sp, n - 1,
                      end_forcing(S.force_high, line_of[w], S.along));
  }
}

}  // namespace

// All passes of a block of `count` adjacent lines (count <= line_block_; one row in the x-sweep), node index
// outermost: in the y-sweep the block's columns are then read as contiguous runs of the rows. Dry lines are
// skipped (§14.1): the y-sweep runs each run of adjacent wet columns as one block of lanes (front_update), its
// scratch interleaving the run's columns (node k of its c-th column at k*count + c).
void OpenMPBackend::sweep_block(const void* setup, int line0, int count, LineScratch& b) {
  const SweepSetup& S = *static_cast<const SweepSetup*>(setup);
  const scarp_sweep_params sp = S.sp;
  scarp_real *fc = b.c.data(), *fu = b.u.data(), *fv = b.v.data();
  unsigned char* flg = b.flags.data();
  const bool frictionless = scarp_frictionless(sp.manning_n_squared);
  if (S.along_x) {
    scarp_line l = S.grid_line(line0, geo_);
    if (S.given_wet ? !S.given_wet[line0] : !scarp_line_is_wet(S.cel, l, sp.celmin)) return;
    l.sbase = 0;
    l.sstride = 1;
    const unsigned bits = front_update(frictionless, S, &l, 1, geo_.nx, uniform_row_[static_cast<size_t>(line0)] != 0,
                                       fc, fu, fv, flg, b.wide_flags.data(), nullptr);
    shore_and_edges(S, &l, &line0, 1, (bits & kRowFlooded) != 0, fc, fu, fv, flg);
    return;
  }
  static_assert(kLineBlock == kFullBlock && kWideLineBlock == kWideBlock,
                "front_update_simd's constant block widths are the y blocks'");
  const int nx = geo_.nx;
  unsigned char wet[kWideLineBlock];
  if (S.given_wet)
    std::memcpy(wet, S.given_wet + line0, static_cast<size_t>(count));
  else
    columns_wet(S.cel, line0, count, wet);
  for (int c = 0; c < count;) {
    if (!wet[c]) {
      ++c;
      continue;
    }
    int end = c + 1;
    while (end < count && wet[end]) ++end;
    const int run = end - c;
    scarp_line L[kWideLineBlock];
    int line_of[kWideLineBlock];
    for (int w = 0; w < run; ++w) {
      line_of[w] = line0 + c + w;
      L[w] = S.grid_line(line_of[w], geo_);
      L[w].sbase = w;
      L[w].sstride = run;
    }
    front_update(frictionless, S, L, run, nx, false, fc, fu, fv, flg, b.wide_flags.data(), b.row_bits.data());
    shore_and_edges(S, L, line_of, run, false, fc, fu, fv, flg);
    c = end;
  }
}

// Pass 0 of `count` adjacent columns from column `line0`: wet[c] = 1 if column line0+c has a wet node
// (scarp_line_is_wet's answer, found row by row: the columns' nodes of one row are adjacent in memory).
void OpenMPBackend::columns_wet(const scarp_real* cel, int line0, int count, unsigned char* wet) const {
  const scarp_real celmin = static_cast<scarp_real>(geo_.celmin());
  int found = 0;
  for (int c = 0; c < count; ++c) wet[c] = 0;
  for (int k = 0; k < geo_.ny && found < count; ++k) {
    const scarp_real* row = cel + static_cast<scarp_index>(k) * geo_.nx + line0;
    for (int c = 0; c < count; ++c)
      if (!wet[c] && !scarp_is_land(row[c], celmin)) wet[c] = 1, ++found;
  }
}

// `count` lines from line0: one block of columns (y), or `count` rows one by one (x).
void OpenMPBackend::sweep_lines(const void* setup, int line0, int count, LineScratch& b) {
  if (!static_cast<const SweepSetup*>(setup)->along_x) return sweep_block(setup, line0, count, b);
  for (int r = 0; r < count; ++r) sweep_block(setup, line0 + r, 1, b);
}

void OpenMPBackend::sweep(Direction dir, const SweepForcing& forcing, const unsigned char* line_wet) {
  if (dir == Direction::x ? !geo_.xrun() : !geo_.yrun()) return;
  if (observer_ || timer_) return sweep_pass_by_pass(dir, forcing, line_wet);
  SweepSetup S = make_setup(dir, geo_, s_, s1_, s2_, zeta_, zeros_);
  S.ds_per_row = s1_per_row_;
  S.given_wet = line_wet;
  S.force_low = real_forcing(forcing.low, S.lines, force_low_);
  S.force_high = real_forcing(forcing.high, S.lines, force_high_);
  // Rows are contiguous: each row on its own, kRowsPerBlock of them timed together (a clock read per row was 1% of
  // BP9's nest). Columns are strided: line_block_ adjacent columns at a time.
  const int block = S.along_x ? kRowsPerBlock : line_block_;
  const int nblocks = (S.last - S.first + block) / block;
  // Small grids run on one thread: waking a team costs more than the work (and far more when the cores are
  // oversubscribed, as under a parallel ctest).
  const bool parallel = static_cast<long>(geo_.nx) * geo_.ny >= kMinNodesForThreads;
  std::vector<double>& seconds = block_seconds_[S.along_x ? 0 : 1];
  if (seconds.size() != static_cast<size_t>(nblocks)) seconds.assign(static_cast<size_t>(nblocks), 1.0);
  if (!parallel) {
    for (int blk = 0; blk < nblocks; ++blk)
      sweep_lines(&S, S.first + blk * block, std::min(block, S.last - S.first - blk * block + 1), scratch_[0]);
    return;
  }
  // Each thread sweeps one contiguous range of blocks, the ranges of about equal cost as the last sweep measured
  // it: the wet part of a grid (the work) is rarely spread evenly, so equal counts of lines leave a thread
  // waiting (OK30, 2 threads: 11% of the time in the barrier). Contiguous, because neighbouring blocks share a
  // cache line in every row (rows are not 64-byte multiples), which two threads would write at the same time.
  const std::vector<int> bounds = balanced_ranges(seconds, max_threads());
#pragma omp parallel
  {
    const int team = omp_team_size(), t = thread_id();
    LineScratch& scratch = scratch_[static_cast<size_t>(t)];
    for (size_t r = static_cast<size_t>(t); r + 1 < bounds.size(); r += static_cast<size_t>(team))
      for (int blk = bounds[r]; blk < bounds[r + 1]; ++blk) {
        const auto t0 = std::chrono::steady_clock::now();
        const int line0 = S.first + blk * block;
        sweep_lines(&S, line0, std::min(block, S.last - line0 + 1), scratch);
        seconds[static_cast<size_t>(blk)] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
  }
}

void OpenMPBackend::ensure_arrival() {
  const size_t n = static_cast<size_t>(geo_.nx) * geo_.ny;
  if (arrival_.size() != n) arrival_.assign(n, SCARP_NOT_ARRIVED);
}

void OpenMPBackend::set_pass_observer(PassObserver* observer) {
  observer_ = observer;
  if (observer_) ensure_grid_scratch();
}

void OpenMPBackend::set_pass_timer(PassTimes* timer) {
  timer_ = timer;
  if (timer_) ensure_grid_scratch();
}

void OpenMPBackend::ensure_grid_scratch() {
  const size_t n = static_cast<size_t>(geo_.nx) * geo_.ny;
  if (grid_scratch_.c.size() != n) {
    grid_scratch_.c.assign(n, 0);
    grid_scratch_.u.assign(n, 0);
    grid_scratch_.v.assign(n, 0);
    grid_scratch_.flags.assign(n, 0);
    line_wet_.assign(static_cast<size_t>(std::max(geo_.nx, geo_.ny)), 0);
  }
}

// Grid-wide passes one after the other, for an observer (serial, fields reported after every pass) or a pass
// timer (parallel over lines within each pass).
void OpenMPBackend::report(Direction dir, const char* pass) {
#if !defined(SCARP_REAL_FLOAT)
  observer_->pass(dir, pass,
                  PassFields{s_.cel, s_.xvel, s_.yvel, s_.hmax, s_.velmax, grid_scratch_.c, grid_scratch_.u,
                             grid_scratch_.v, grid_scratch_.flags, line_wet_});
#else
  {
    std::vector<double> cel, xv, yv, hm, vm, c, u, v;
    to_double(cel, s_.cel);
    to_double(xv, s_.xvel);
    to_double(yv, s_.yvel);
    to_double(hm, s_.hmax);
    to_double(vm, s_.velmax);
    to_double(c, grid_scratch_.c);
    to_double(u, grid_scratch_.u);
    to_double(v, grid_scratch_.v);
    observer_->pass(dir, pass, PassFields{cel, xv, yv, hm, vm, c, u, v, grid_scratch_.flags, line_wet_});
  }
#endif
}

void OpenMPBackend::line_flags(Direction dir, std::vector<unsigned char>& wet) {
  SweepSetup S = make_setup(dir, geo_, s_, s1_, s2_, zeta_, zeros_);
  S.ds_per_row = s1_per_row_;
  wet.assign(static_cast<size_t>(S.lines), 0);
  if (dir == Direction::x ? !geo_.xrun() : !geo_.yrun()) return;
  const scarp_real celmin = S.sp.celmin;
  if (S.along_x) {
    for (int line = S.first; line <= S.last; ++line)
      wet[static_cast<size_t>(line)] = static_cast<unsigned char>(scarp_line_is_wet(S.cel, S.grid_line(line, geo_), celmin));
    return;
  }
  for (int line0 = S.first; line0 <= S.last; line0 += kLineBlock)
    columns_wet(S.cel, line0, std::min(kLineBlock, S.last - line0 + 1), wet.data() + line0);
}

namespace {
// Copies the rectangle r of the three state arrays to or from `values` (Backend::read_rect's packing).
template <class StateT>
void copy_rect(StateT& s, int nx, const NodeRect& r, double* values, bool out) {
  scarp_real* arrays[3] = {s.cel.data(), s.xvel.data(), s.yvel.data()};
  for (int a = 0; a < 3; ++a)
    for (int j = 0; j < r.ny; ++j) {
      scarp_real* row = arrays[a] + static_cast<scarp_index>(r.j0 + j) * nx + r.i0;
      double* packed = values + (static_cast<size_t>(a) * r.ny + j) * r.nx;
      for (int i = 0; i < r.nx; ++i) {
        if (out)
          packed[i] = static_cast<double>(row[i]);
        else
          row[i] = static_cast<scarp_real>(packed[i]);
      }
    }
}
}  // namespace

void OpenMPBackend::read_rect(const NodeRect& r, double* values) {
  check_rect(r, geo_, "openmp");
  copy_rect(s_, geo_.nx, r, values, true);
}
void OpenMPBackend::write_rect(const NodeRect& r, const double* values) {
  check_rect(r, geo_, "openmp");
  copy_rect(s_, geo_.nx, r, const_cast<double*>(values), false);
}

void OpenMPBackend::sweep_pass_by_pass(Direction dir, const SweepForcing& forcing, const unsigned char* line_wet) {
  SweepSetup S = make_setup(dir, geo_, s_, s1_, s2_, zeta_, zeros_);
  S.ds_per_row = s1_per_row_;
  S.force_low = real_forcing(forcing.low, S.lines, force_low_);
  S.force_high = real_forcing(forcing.high, S.lines, force_high_);
  const scarp_sweep_params sp = S.sp;
  scarp_real *fc = grid_scratch_.c.data(), *fu = grid_scratch_.u.data(), *fv = grid_scratch_.v.data();
  unsigned char* flg = grid_scratch_.flags.data();
  unsigned char* wet = line_wet_.data();
  const bool parallel = !observer_ && static_cast<long>(geo_.nx) * geo_.ny >= kMinNodesForThreads;
  PassClock clock(timer_);
  auto done = [&](int pass) {
    clock.lap(pass);
    if (observer_ && pass != PassTimes::line_flag) report(dir, PassTimes::names[pass]);
  };
  // Runs body(line, L) for every line (wet ones only unless all_lines), in parallel when allowed.
  auto each_line = [&](bool all_lines, auto body) {
#pragma omp parallel for schedule(static) if (parallel)
    for (int line = S.first; line <= S.last; ++line)
      if (all_lines || wet[line]) body(line, S.grid_line(line, geo_));
  };
  std::fill(line_wet_.begin(), line_wet_.end(), 0);
  each_line(true, [&](int line, scarp_line L) {
    wet[line] = static_cast<unsigned char>(line_wet ? line_wet[line] != 0 : scarp_line_is_wet(S.cel, L, sp.celmin));
  });
  done(PassTimes::line_flag);
  each_line(false, [&](int, scarp_line L) {
    for (int k = 0; k < L.n; ++k) scarp_front_node(S.cel, S.un, S.ut, S.dep, fc, fu, fv, flg, L, sp, k);
  });
  done(PassTimes::front);
  each_line(false, [&](int, scarp_line L) {
    for (int k = 0; k < L.n; ++k) scarp_update_node(fc, fu, fv, flg, S.dep, S.ds, S.curv, S.cel, S.un, S.ut, L, sp, k);
  });
  done(PassTimes::update);
  each_line(false, [&](int, scarp_line L) {
    for (int k = 1; k < L.n - 1; ++k) scarp_shore_node(flg, S.cel, S.un, L, k);
  });
  done(PassTimes::shore);
  each_line(false, [&](int line, scarp_line L) {
    if (S.low_edge)
      scarp_edge_node(fc, fu, fv, flg, S.dep, S.ds, S.curv, S.cel, S.un, S.ut, L, sp, 0,
                      end_forcing(S.force_low, line, S.along));
    if (S.high_edge)
      scarp_edge_node(fc, fu, fv, flg, S.dep, S.ds, S.curv, S.cel, S.un, S.ut, L, sp, L.n - 1,
                      end_forcing(S.force_high, line, S.along));
  });
  done(PassTimes::edge);
}

void OpenMPBackend::update_max() {
  const scarp_index n = static_cast<scarp_index>(geo_.nx) * geo_.ny;
  const scarp_real* cel = s_.cel.data();
  const scarp_real* xv = s_.xvel.data();
  const scarp_real* yv = s_.yvel.data();
  scarp_real* hmax = s_.hmax.data();
  scarp_real* vmax = s_.velmax.data();
  const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for simd schedule(static) if (n >= kMinNodesForThreads)
  for (scarp_index i = 0; i < n; ++i) scarp_max_node(cel, xv, yv, hmax, vmax, i);
  if (timer_) timer_->seconds[PassTimes::max] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (observer_) report(Direction::y, "max");
}

void OpenMPBackend::update_arrival(double t, double threshold_m) {
  const scarp_index n = static_cast<scarp_index>(geo_.nx) * geo_.ny;
  const scarp_real* cel = s_.cel.data();
  const scarp_real* dep = s_.dep.data();
  ensure_arrival();
  scarp_real* arrival = arrival_.data();
  const scarp_real celmin = static_cast<scarp_real>(geo_.celmin()), threshold = static_cast<scarp_real>(threshold_m),
                   time = static_cast<scarp_real>(t);
#pragma omp parallel for schedule(static) if (n >= kMinNodesForThreads)
  for (scarp_index i = 0; i < n; ++i) scarp_arrival_node(cel, dep, arrival, celmin, threshold, time, i);
}

void OpenMPBackend::download_arrival(std::vector<double>& arrival) {
  ensure_arrival();
  arrival_to_host(arrival_.data(), arrival_.size(), arrival);
}

void OpenMPBackend::upload_arrival(const std::vector<double>& arrival) {
  if (arrival.size() != static_cast<size_t>(geo_.nx) * geo_.ny)
    throw Error("openmp backend: arrival array size does not match the grid");
  arrival_from_host(arrival, arrival_);
}

}  // namespace scarp
