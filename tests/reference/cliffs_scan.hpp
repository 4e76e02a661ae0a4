// cliffs_scan.hpp — TEST-ONLY sequential implementation of the Cliffs 1-D sweep, written straight from
// docs/scheme.md §7.1–§7.9 (the scan form), independently of kernels/ (which use the per-node form of §14).
// Its only purpose is to prove, bit for bit, that the data-parallel kernels equal the original scan.
//
// Every formula is evaluated exactly as parenthesised in docs/scheme.md, left to right where there are no
// parentheses, with x*x (never pow). The project builds with -ffp-contract=off, so no FMA contraction.
//
// Internally all line arrays are 1-based as in the spec (index 0 unused), so that the code can be read
// side by side with §7.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "backends/backend.hpp"

namespace scarp {
namespace reference {

// Constants of docs/scheme.md §1.2: float32 literals widened to double.
inline constexpr double kG = static_cast<double>(9.8f);
inline constexpr double kSqrt2 = static_cast<double>(1.41421356f);

// Branch counters of the scan (which rules of §7 a test exercised). Optional; they never change the result.
#define SCARP_REFERENCE_SCAN_COUNTERS(X)                                                              \
  X(lines)             /* lines swept */                                                            \
  X(dry_lines)         /* lines with no wet node: nothing written (§7.2 step 4) */                   \
  X(flood_right)       /* §7.2 step 3 */                                                            \
  X(flood_left)                                                                                     \
  X(flood_right_u0)    /* ... from a node with u exactly 0 */                                       \
  X(flood_left_u0)                                                                                  \
  X(flood_left_at_2)   /* L = 1: flooded node 1 is a real left neighbour */                         \
  X(flood_right_at_n)                                                                               \
  X(flood_F_eq_ground) /* a flood-depth test with F == min_flow_depth_m exactly (so no flood) */              \
  X(glue)              /* L[K] < R[K-1]: merged */                                                  \
  X(shared_ghost)      /* L[K] == R[K-1]: kept apart */                                             \
  X(segments)                                                                                       \
  X(empty_segments)    /* i1 > i2 */                                                                \
  X(one_node_segments) /* i1 == i2 */                                                               \
  X(two_cell_P)        /* sonic branch of §7.5 */                                                   \
  X(two_cell_Q)                                                                                     \
  X(sonic_tie)         /* deep, and e1 == 0 or e2 == 0 exactly (the strict tests of the branch) */   \
  X(limit_c_left)      /* §7.7 */                                                                   \
  X(limit_u_left)                                                                                   \
  X(limit_c_right)                                                                                  \
  X(limit_u_right)                                                                                  \
  X(edge_left)         /* §7.8 edge updated */                                                      \
  X(edge_right)                                                                                     \
  X(edge_left_outflow)                                                                              \
  X(edge_right_outflow)                                                                             \
  X(edge_F_eq_ground)  /* an edge depth test with F == min_flow_depth_m exactly (so no update) */

struct ScanCounters {
#define SCARP_X_DECLARE(f) long f = 0;
  SCARP_REFERENCE_SCAN_COUNTERS(SCARP_X_DECLARE)
#undef SCARP_X_DECLARE
  long max_segments = 0;  // most segments in one line
  void add(const ScanCounters& o) {
#define SCARP_X_ADD(f) f += o.f;
    SCARP_REFERENCE_SCAN_COUNTERS(SCARP_X_ADD)
#undef SCARP_X_ADD
    max_segments = std::max(max_segments, o.max_segments);
  }
  std::string str() const {
    std::string r;
#define SCARP_X_STR(f) r += std::string(r.empty() ? "" : " ") + #f "=" + std::to_string(f);
    SCARP_REFERENCE_SCAN_COUNTERS(SCARP_X_STR)
#undef SCARP_X_STR
    return r + " max_segments=" + std::to_string(max_segments);
  }
};

// Work arrays of one sweep, reusable between calls (the scan has no segment limit: §12.18).
struct ScanWork {
  ScanCounters* counters = nullptr;  // optional branch counting
  std::vector<double> c, u, v, d, s, dl;  // 1-based line copies; dl = spacing Δ_1..Δ_{n-1}
  std::vector<char> land, newland;
  std::vector<int> L, R;
  std::vector<double> P, Q, pp, qq, vv;
  struct Ghost {
    double p = 0, q = 0, v = 0, d = 0;
  };
  std::vector<Ghost> GL, GR;
};

// What the scan decided, for diagnostics in tests.
struct ScanInfo {
  int K = 0;        // number of segments after gluing (0: dry line, nothing written)
  int k1 = 0, k2 = 0;
  bool written = false;
};

// ONE Cliffs 1-D sweep of one line (§7.2–§7.9).
//   n         number of nodes, n >= 3
//   c, u, v   celerity, along-sweep velocity, transverse velocity (n values each, 0-based); modified in
//             place only if the line has a wet node (§7.9); v receives vv.
//   d         still-water depth (n)
//   delta     spacing Δ_k between node k and k+1 (n-1 values, 0-based: delta[k-1] = Δ_k)
//   s         curvature factor (n)
//   B1, B2    forcing 3-vectors (u_east, v_north, eta) at the low and high end; a = index (0-based) of the
//             along-sweep component (0 in the x-sweep, 1 in the y-sweep); the transverse one is 1 - a.
inline ScanInfo cliffs_sweep_line(int n, double* c0, double* u0, double* v0, const double* d0, const double* delta0,
                                  const double* s0, double dt, double min_flow_depth_m, double manning_n_squared, const double B1[3],
                                  const double B2[3], int a, ScanWork& w) {
  if (n < 3) throw std::invalid_argument("cliffs_sweep_line: n must be >= 3");
  const double g = kG;
  const double celmin = std::sqrt(g * min_flow_depth_m);
  const int at = 1 - a;  // transverse component (3 - iu in 1-based terms)
  ScanCounters dummy;
  ScanCounters& cnt = w.counters ? *w.counters : dummy;
  ++cnt.lines;

  // ---- §7.1 gather into 1-based work arrays
  w.c.assign(n + 2, 0.0);
  w.u.assign(n + 2, 0.0);
  w.v.assign(n + 2, 0.0);
  w.d.assign(n + 2, 0.0);
  w.s.assign(n + 2, 0.0);
  w.dl.assign(n + 1, 0.0);
  for (int k = 1; k <= n; ++k) {
    w.c[k] = c0[k - 1];
    w.u[k] = u0[k - 1];
    w.v[k] = v0[k - 1];
    w.d[k] = d0[k - 1];
    w.s[k] = s0[k - 1];
  }
  for (int k = 1; k <= n - 1; ++k) w.dl[k] = delta0[k - 1];
  std::vector<double>&c = w.c, &u = w.u, &v = w.v;
  const std::vector<double>&d = w.d, &s = w.s, &D = w.dl;

  // Segment tables, all initialised to 0. At most n segments exist; index K+1 may be read, so size n+2.
  w.L.assign(n + 2, 0);
  w.R.assign(n + 2, 0);
  std::vector<int>&L = w.L, &R = w.R;

  // ---- §7.2 wet/dry classification and segment scan
  w.land.assign(n + 2, 0);
  for (int k = 1; k <= n; ++k) w.land[k] = (c[k] <= celmin) ? 1 : 0;
  const std::vector<char>& land = w.land;  // the original classification, never changed
  w.newland = w.land;
  std::vector<char>& newland = w.newland;

  bool inwater = false;
  int K = 0;
  if (!land[1]) {
    inwater = true;
    K = 1;
    L[1] = 1;
  }
  const int k1 = K + 1;

  for (int i = 2; i <= n; ++i) {
    if (inwater) {
      if (land[i]) {
        const double F = ((c[i - 1] * c[i - 1]) / g - d[i - 1]) + d[i];
        if (F == min_flow_depth_m && !land[i - 1] && u[i - 1] >= 0) ++cnt.flood_F_eq_ground;
        if (F > min_flow_depth_m && !land[i - 1] && u[i - 1] >= 0) {  // flood right
          ++cnt.flood_right;
          if (u[i - 1] == 0) ++cnt.flood_right_u0;
          if (i == n) ++cnt.flood_right_at_n;
          u[i] = u[i - 1];
          v[i] = v[i - 1];
          c[i] = celmin;
          newland[i] = 0;
        } else {  // close the segment
          inwater = false;
          R[K] = i;
        }
      }
    } else if (!land[i]) {  // a new segment starts at i
      inwater = true;
      K = K + 1;
      const double F = ((c[i] * c[i]) / g - d[i]) + d[i - 1];
      if (F == min_flow_depth_m && u[i] <= 0) ++cnt.flood_F_eq_ground;
      if (F > min_flow_depth_m && u[i] <= 0) {  // flood left
        ++cnt.flood_left;
        if (u[i] == 0) ++cnt.flood_left_u0;
        if (i == 2) ++cnt.flood_left_at_2;
        L[K] = std::max(i - 2, 1);
        newland[i - 1] = 0;
        u[i - 1] = u[i];
        v[i - 1] = v[i];
        c[i - 1] = celmin;
      } else {
        L[K] = i - 1;
      }
      if (K > 1 && L[K] == R[K - 1]) ++cnt.shared_ghost;
      if (K > 1 && L[K] < R[K - 1]) {  // glue into the previous segment
        ++cnt.glue;
        L[K] = 0;
        K = K - 1;
        R[K] = 0;
      }
    }
  }

  ScanInfo info;
  info.K = K;
  info.k1 = k1;
  if (K == 0) {  // step 4: whole line dry, nothing written back
    ++cnt.dry_lines;
    return info;
  }

  if (R[K] == 0) R[K] = n;  // step 5
  const int k2 = newland[R[K]] ? K : K - 1;
  info.k2 = k2;

  for (int k = 1; k <= n; ++k) {  // step 6
    if (newland[k]) {
      c[k] = 0;
      u[k] = 0;
      v[k] = 0;
    }
  }
  w.vv = v;
  std::vector<double>& vv = w.vv;

  // ---- §7.3 invariants and ghost values
  w.P.assign(n + 2, 0.0);
  w.Q.assign(n + 2, 0.0);
  std::vector<double>&P = w.P, &Q = w.Q;
  for (int k = 1; k <= K; ++k) {
    for (int i = L[k] + 1; i <= R[k] - 1; ++i) {
      P[i] = u[i] + 2 * c[i];
      Q[i] = u[i] - 2 * c[i];
    }
  }
  using Ghost = ScanWork::Ghost;
  w.GL.assign(n + 2, Ghost{});
  w.GR.assign(n + 2, Ghost{});
  std::vector<Ghost>&GL = w.GL, &GR = w.GR;
  for (int k = k1; k <= K; ++k) {
    const int j = L[k] + 1;
    GL[k] = Ghost{-Q[j], -P[j], v[j], d[j]};
  }
  for (int k = 1; k <= k2; ++k) {
    const int j = R[k] - 1;
    GR[k] = Ghost{-Q[j], -P[j], v[j], d[j]};
  }
  if (!newland[1]) {
    P[1] = u[1] + 2 * c[1];
    Q[1] = u[1] - 2 * c[1];
    GL[1] = Ghost{P[1], Q[1], v[1], d[1]};
  }
  if (!newland[n]) {
    P[n] = u[n] + 2 * c[n];
    Q[n] = u[n] - 2 * c[n];
    GR[K] = Ghost{P[n], Q[n], v[n], d[n]};
  }
  w.pp = P;
  w.qq = Q;
  std::vector<double>&pp = w.pp, &qq = w.qq;

  // ---- §7.4 / §7.5 interior loop (reads P, Q, v, u, c; writes pp, qq, vv only)
  cnt.segments += K;
  cnt.max_segments = std::max<long>(cnt.max_segments, K);
  for (int k = 1; k <= K; ++k) {
    const int i1 = L[k] + 1, i2 = R[k] - 1;
    if (i1 == i2) ++cnt.one_node_segments;
    if (i1 > i2) {
      ++cnt.empty_segments;
      continue;
    }
    for (int i = i1; i <= i2; ++i) {
      double p1, q1, v1, d1, p2, q2, v2, d2;
      if (i == i1) {
        p1 = GL[k].p;
        q1 = GL[k].q;
        v1 = GL[k].v;
        d1 = GL[k].d;
      } else {
        p1 = P[i - 1];
        q1 = Q[i - 1];
        v1 = v[i - 1];
        d1 = d[i - 1];
      }
      if (i == i2) {
        p2 = GR[k].p;
        q2 = GR[k].q;
        v2 = GR[k].v;
        d2 = GR[k].d;
      } else {
        p2 = P[i + 1];
        q2 = Q[i + 1];
        v2 = v[i + 1];
        d2 = d[i + 1];
      }

      const double uj = u[i];
      const double vj = v[i];
      const double H = (c[i] * c[i]) / g;
      const double Ffr = (((g * manning_n_squared) * uj) * std::sqrt((uj * uj + vj * vj) / H)) / H;
      const double pj = P[i];
      const double qj = Q[i];
      const double S = ((pj - qj) * (pj + qj)) * s[i];
      const double fm = D[i - 1];
      const double fp = D[i];
      const double tau = dt / (fm + fp);
      const double dj = d[i];
      const double Dp = g * (d2 - dj);
      const double Dm = g * (dj - d1);
      const bool deep = (dj > min_flow_depth_m) && (d1 > min_flow_depth_m) && (d2 > min_flow_depth_m);

      {  // P equation
        const double ej = 3 * pj + qj;
        const double e2 = 3 * p2 + q2;
        const double e1 = 3 * p1 + q1;
        const double Ap = ((0.125 * (e2 + ej)) * (p2 - pj) - Dp) / fp;
        const double Am = ((0.125 * (ej + e1)) * (pj - p1) - Dm) / fm;
        if (deep && (e1 == 0 || e2 == 0)) ++cnt.sonic_tie;
        double A;
        if ((e1 < 0) && (e2 > 0) && deep) {
          A = ((0.25 * ej) * (p2 - p1) - (2 * g) * (std::sqrt(dj * d2) - std::sqrt(dj * d1))) / (fm + fp);
          ++cnt.two_cell_P;
        } else
          A = (Ap + Am) / 2;
        A = A + ((0.25 * ej) * tau) * (Am - Ap);
        pp[i] = pj - dt * ((A + Ffr) - S);
      }
      {  // Q equation
        const double ej = 3 * qj + pj;
        const double e2 = 3 * q2 + p2;
        const double e1 = 3 * q1 + p1;
        const double Ap = ((0.125 * (e2 + ej)) * (q2 - qj) - Dp) / fp;
        const double Am = ((0.125 * (ej + e1)) * (qj - q1) - Dm) / fm;
        if (deep && (e1 == 0 || e2 == 0)) ++cnt.sonic_tie;
        double A;
        if ((e1 < 0) && (e2 > 0) && deep) {
          A = ((0.25 * ej) * (q2 - q1) - (2 * g) * (std::sqrt(dj * d2) - std::sqrt(dj * d1))) / (fm + fp);
          ++cnt.two_cell_Q;
        } else
          A = (Ap + Am) / 2;
        A = A + ((0.25 * ej) * tau) * (Am - Ap);
        qq[i] = qj - dt * ((A + Ffr) + S);
      }
      {  // transverse velocity
        const double B = (v2 - vj) / fp - (vj - v1) / fm;
        vv[i] = vj - (uj * tau) * ((v2 - v1) - B * ((uj * dt + fp) - fm));
      }
    }
  }

  // ---- §7.6 reconstruction
  for (int k = 1; k <= K; ++k) {
    for (int i = L[k] + 1; i <= R[k] - 1; ++i) {
      c[i] = (pp[i] - qq[i]) / 4;
      u[i] = (pp[i] + qq[i]) / 2;
    }
  }

  // ---- §7.7 limiter on newly flooded shoreline nodes
  for (int k = k1; k <= K; ++k) {  // left shores
    const int i = L[k] + 1, j = i + 1;
    if (land[i]) {
      if (kSqrt2 * c[i] > c[j]) c[i] = c[j] / kSqrt2, ++cnt.limit_c_left;
      if (u[i] < u[j]) u[i] = u[j], ++cnt.limit_u_left;
    }
  }
  for (int k = 1; k <= k2; ++k) {  // right shores
    const int i = R[k] - 1, j = i - 1;
    if (land[i]) {
      if (kSqrt2 * c[i] > c[j]) c[i] = c[j] / kSqrt2, ++cnt.limit_c_right;
      if (u[i] > u[j]) u[i] = u[j], ++cnt.limit_u_right;
    }
  }

  // ---- §7.8 open-boundary edges (pre-step P, Q of §7.3; u, v after §7.2 step 6)
  {
    const double F = B1[2] + d[1];
    if (!newland[1] && !newland[2] && F == min_flow_depth_m) ++cnt.edge_F_eq_ground;
    if (!newland[1] && !newland[2] && F > min_flow_depth_m) {
      ++cnt.edge_left;
      if (u[1] < 0) ++cnt.edge_left_outflow;
      const double pj = P[1], qj = Q[1], p2 = P[2], q2 = Q[2];
      const double S = ((pj - qj) * (pj + qj)) * s[1];
      const double A = ((((3 * (q2 + qj)) + p2) + pj) * (q2 - qj)) / 8 - g * (d[2] - d[1]);
      qq[1] = qj - dt * (A / D[1] + S);
      pp[1] = B1[a] + 2 * std::sqrt(g * F);
      if (u[1] < 0)
        vv[1] = v[1] - ((dt * (v[2] - v[1])) * u[1]) / D[1];
      else
        vv[1] = B1[at];
      c[1] = (pp[1] - qq[1]) / 4;
      u[1] = (pp[1] + qq[1]) / 2;
    }
  }
  {
    const double F = d[n] + B2[2];
    if (!newland[n - 1] && !newland[n] && F == min_flow_depth_m) ++cnt.edge_F_eq_ground;
    if (!newland[n - 1] && !newland[n] && F > min_flow_depth_m) {
      ++cnt.edge_right;
      if (u[n] > 0) ++cnt.edge_right_outflow;
      const double pj = P[n], qj = Q[n], p1 = P[n - 1], q1 = Q[n - 1];
      const double S = ((pj - qj) * (pj + qj)) * s[n];
      const double A = ((((3 * (p1 + pj)) + q1) + qj) * (pj - p1)) / 8 - g * (d[n] - d[n - 1]);
      pp[n] = pj - dt * (A / D[n - 1] - S);
      qq[n] = B2[a] - 2 * std::sqrt(g * F);
      if (u[n] > 0)
        vv[n] = v[n] - ((dt * (v[n] - v[n - 1])) * u[n]) / D[n - 1];
      else
        vv[n] = B2[at];
      c[n] = (pp[n] - qq[n]) / 4;
      u[n] = (pp[n] + qq[n]) / 2;
    }
  }

  // ---- §7.9 write-back (K >= 1 here)
  for (int k = 1; k <= n; ++k) {
    c0[k - 1] = c[k];
    u0[k - 1] = u[k];
    v0[k - 1] = vv[k];
  }
  info.written = true;
  return info;
}

inline ScanInfo cliffs_sweep_line(int n, double* c, double* u, double* v, const double* d, const double* delta,
                                  const double* s, double dt, double min_flow_depth_m, double manning_n_squared, const double B1[3],
                                  const double B2[3], int a) {
  ScanWork w;
  return cliffs_sweep_line(n, c, u, v, d, delta, s, dt, min_flow_depth_m, manning_n_squared, B1, B2, a, w);
}

// One sweep of every line of a grid in direction `dir` (§6.2 steps 3/4, §7.1 gathering, §3.1 lines):
// x-sweep of rows Jx with s1(., j) and no curvature; y-sweep of columns Iy with s2 and zeta.
// Forcing: per line (row index j / column index i, 0-based) 3-vectors, nullptr = still water.
inline void reference_sweep(const SweepGeometry& geo, State& st, Direction dir, const SweepForcing& forcing,
                            ScanCounters* counters = nullptr) {
  const int nx = geo.nx, ny = geo.ny;
  const bool along_x = (dir == Direction::x);
  if (along_x ? !(nx > 2) : !(ny > 2)) return;
  const int n = along_x ? nx : ny;
  // Lines of §3.1, 0-based.
  int first, last;
  if (along_x) {
    first = ny > 2 ? 1 : 0;
    last = ny > 2 ? ny - 2 : 0;
  } else {
    first = nx > 2 ? 1 : 0;
    last = nx > 2 ? nx - 2 : 0;
  }
  const int a = along_x ? 0 : 1;
  std::vector<double> c(n), u(n), v(n), d(n), s(n), delta(n - 1);
  ScanWork w;
  w.counters = counters;
  const double zero3[3] = {0.0, 0.0, 0.0};
  for (int r = first; r <= last; ++r) {
    auto idx = [&](int k) -> size_t {
      return along_x ? static_cast<size_t>(r) * nx + k : static_cast<size_t>(k) * nx + r;
    };
    for (int k = 0; k < n; ++k) {
      const size_t q = idx(k);
      d[k] = st.dep[q];
      c[k] = st.cel[q];
      u[k] = along_x ? st.xvel[q] : st.yvel[q];
      v[k] = along_x ? st.yvel[q] : st.xvel[q];
      s[k] = along_x ? 0.0 : geo.zeta[k];
    }
    for (int k = 0; k < n - 1; ++k)
      delta[k] = along_x ? geo.s1[static_cast<size_t>(r) * (nx - 1) + k] : geo.s2[k];
    const double* B1 = forcing.low ? forcing.low + 3 * static_cast<size_t>(r) : zero3;
    const double* B2 = forcing.high ? forcing.high + 3 * static_cast<size_t>(r) : zero3;
    const ScanInfo info = cliffs_sweep_line(n, c.data(), u.data(), v.data(), d.data(), delta.data(), s.data(), geo.dt,
                                            geo.min_flow_depth_m, geo.manning_n_squared, B1, B2, a, w);
    if (!info.written) continue;
    for (int k = 0; k < n; ++k) {
      const size_t q = idx(k);
      st.cel[q] = c[k];
      if (along_x) {
        st.xvel[q] = u[k];
        st.yvel[q] = v[k];
      } else {
        st.yvel[q] = u[k];
        st.xvel[q] = v[k];
      }
    }
  }
}

// Max-wave tracking of §8 / §6.2 step 5, every node.
inline void reference_update_max(State& st) {
  for (size_t k = 0; k < st.cel.size(); ++k) {
    if (st.cel[k] > st.hmax[k]) st.hmax[k] = st.cel[k];
    const double a = st.xvel[k] * st.xvel[k] + st.yvel[k] * st.yvel[k];
    if (a > st.velmax[k]) st.velmax[k] = a;
  }
}

// One whole time step of one grid (§6.2 steps 3–5): x-sweep, then y-sweep, then max tracking.
inline void reference_step(const SweepGeometry& geo, State& st, const SweepForcing& fx = {},
                           const SweepForcing& fy = {}, ScanCounters* counters = nullptr) {
  reference_sweep(geo, st, Direction::x, fx, counters);
  reference_sweep(geo, st, Direction::y, fy, counters);
  reference_update_max(st);
}

}  // namespace reference
}  // namespace scarp
