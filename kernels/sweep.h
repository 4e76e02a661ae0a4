/* sweep.h — per-node bodies of one Cliffs 1-D sweep (docs/scheme.md §14), shared by every backend.
 *
 * A sweep runs on every line of the grid (rows in the x-sweep, columns in the y-sweep) as five passes; all
 * nodes of one pass are independent, so a backend may run a pass node by node in any order:
 *   0. line flag : does the line have a wet node? If not, the sweep writes nothing on it.
 *   1. front     : wet/dry decisions and flooding -> post-front state in scratch arrays (fc, fu, fv, flags)
 *   2. update    : VTCS-2 update of wet interior nodes, reading scratch only, writing the state
 *   3. shore     : limiter on flooded nodes, reading the updated state of their wet neighbour
 *   4. edge      : the two end nodes, from the scratch (pre-update) values and the boundary forcing
 *
 * Addressing. Node k (0-based, 0..n-1) of a line is at
 *   state arrays (cel, un, ut, dep) : base + k*stride
 *   scratch arrays (fc, fu, fv, flg): sbase + k*sstride   (the grid's own layout on GPUs, a line buffer on CPUs)
 *   spacing ds (n-1 values, ds[k] = distance from node k to k+1, m): dsbase + k*dsstride
 *   curvature factor curv (n values, 1/m; zeros in the x-sweep): cvbase + k*cvstride
 * `un` is the velocity along the sweep (xvel in the x-sweep, yvel in the y-sweep), `ut` the transverse one.
 */
#ifndef SCARP_SWEEP_H
#define SCARP_SWEEP_H

#include "portable.h"
#include "riemann.h"
#include "front.h"
#include "shore.h"
#include "edge.h"

/* Where the nodes of one line are. */
typedef struct {
  scarp_index base, stride;     /* state and depth arrays */
  scarp_index sbase, sstride;   /* scratch arrays */
  scarp_index dsbase, dsstride; /* spacing array */
  scarp_index cvbase, cvstride; /* curvature-factor array */
  int n;                        /* number of nodes, >= 3 */
} scarp_line;

/* Scalars of one sweep. */
typedef struct {
  scarp_real dt;     /* time step, s */
  scarp_real celmin; /* sqrt(g h_min): celerity at and below which a node is dry, m/s */
  scarp_real min_flow_depth_m; /* h_min, minimal flow depth, m (> 0) */
  scarp_real manning_n_squared; /* friction coefficient n^2 (Cliffs' "Manning n^2"), s^2/m^(2/3) */
} scarp_sweep_params;

SCARP_FN scarp_index scarp_at(scarp_index base, scarp_index stride, int k) { return base + (scarp_index)k * stride; }

/* Line `line` of a sweep whose scratch arrays have the grid's own layout (grid-wide passes, GPUs):
 * node k at line*line_step + k*stride; spacing at line*ds_line_step + k; curvature factor at k.
 *   x-sweep (line = row j):    line_step = nx, stride = 1,  ds_line_step = nx-1
 *   y-sweep (line = column i): line_step = 1,  stride = nx, ds_line_step = 0 */
SCARP_FN scarp_line scarp_grid_line(int line, scarp_index line_step, scarp_index stride, scarp_index ds_line_step,
                                    int n) {
  scarp_line L;
  L.n = n;
  L.base = (scarp_index)line * line_step;
  L.stride = stride;
  L.sbase = L.base;
  L.sstride = stride;
  L.dsbase = (scarp_index)line * ds_line_step;
  L.dsstride = 1;
  L.cvbase = 0;
  L.cvstride = 1;
  return L;
}

/* The forcing of one end from a per-line array of 3-vectors (u east, v north, eta); `along` is the component
 * along the sweep (0 in the x-sweep, 1 in the y-sweep). A null array means still water. */
SCARP_FN scarp_forcing scarp_line_forcing(SCARP_GLOBAL const scarp_real* f, int line, int along) {
  scarp_forcing b;
  b.along = f[3 * line + along];
  b.trans = f[3 * line + (1 - along)];
  b.eta = f[3 * line + 2];
  return b;
}

/* Pass 0. 1 if some node of the line is wet (c > celmin). */
SCARP_FN int scarp_line_is_wet(SCARP_GLOBAL const scarp_real* cel, scarp_line L, scarp_real celmin) {
  int k;
  for (k = 0; k < L.n; ++k) {
    if (!scarp_is_land(cel[scarp_at(L.base, L.stride, k)], celmin)) return 1;
  }
  return 0;
}

/* Pass 1: the front decision of the node at state index i (neighbours at il, ir), place k in a line of n nodes.
 * No branch around a load, nothing stored: the form a vectorised loop runs (lanes along a row or across
 * columns), storing the result where it keeps its scratch. */
SCARP_FN scarp_front_state scarp_front_at(SCARP_GLOBAL const scarp_real* cel, SCARP_GLOBAL const scarp_real* un,
                                          SCARP_GLOBAL const scarp_real* ut, SCARP_GLOBAL const scarp_real* dep,
                                          scarp_index i, scarp_index il, scarp_index ir, int k, int n,
                                          scarp_sweep_params sp) {
  return scarp_front_rule(k, n, sp.celmin, sp.min_flow_depth_m, cel[il], un[il], ut[il], dep[il], cel[i], un[i], ut[i], dep[i],
                          cel[ir], un[ir], ut[ir], dep[ir]);
}

/* Pass 1. Front decision of node k: writes its post-front state and flag byte to scratch. */
SCARP_FN void scarp_front_node(SCARP_GLOBAL const scarp_real* cel, SCARP_GLOBAL const scarp_real* un,
                               SCARP_GLOBAL const scarp_real* ut, SCARP_GLOBAL const scarp_real* dep,
                               SCARP_GLOBAL scarp_real* fc, SCARP_GLOBAL scarp_real* fu, SCARP_GLOBAL scarp_real* fv,
                               SCARP_GLOBAL unsigned char* flg, scarp_line L, scarp_sweep_params sp, int k) {
  scarp_index i = scarp_at(L.base, L.stride, k);
  scarp_index il = (k > 0) ? i - L.stride : i;
  scarp_index ir = (k < L.n - 1) ? i + L.stride : i;
  scarp_front_state s = scarp_front_at(cel, un, ut, dep, i, il, ir, k, L.n, sp);
  scarp_index o = scarp_at(L.sbase, L.sstride, k);
  fc[o] = s.c;
  fu[o] = s.u;
  fv[o] = s.v;
  flg[o] = (unsigned char)s.flags;
}

/* The (P, Q, v, d) a neighbour (scratch index o, state index i, flag bits f) contributes to the update of node
 * (pj, qj, vj, dj): its own if it is wet after the front, else the mirror of the node. Every load is made and
 * the result selected (no branch: the same values, and a form that vectorises). The flag bits are passed as a
 * value (of the width of an index, so that a vectorised loop has no narrow lanes). */
SCARP_FN scarp_pqvd scarp_neighbour_at(SCARP_GLOBAL const scarp_real* fc, SCARP_GLOBAL const scarp_real* fu,
                                       SCARP_GLOBAL const scarp_real* fv, SCARP_GLOBAL const scarp_real* dep,
                                       scarp_index f, scarp_index o, scarp_index i, scarp_real pj, scarp_real qj,
                                       scarp_real vj, scarp_real dj) {
  int wet = (f & SCARP_FLAG_WET) != 0;
  scarp_real c = fc[o], u = fu[o], v = fv[o], d = dep[i];
  scarp_pqvd m = scarp_mirror(pj, qj, vj, dj);
  scarp_pqvd w;
  w.p = wet ? scarp_invariant_p(u, c) : m.p;
  w.q = wet ? scarp_invariant_q(u, c) : m.q;
  w.v = wet ? v : m.v;
  w.d = wet ? d : m.d;
  return w;
}

/* An interior node as the update sees it (scratch index o, state index i; neighbours at o -/+ so, i -/+ st,
 * with flag bits fl, fr): its post-front state and invariants, and its two neighbours (mirrors where dry). */
typedef struct {
  scarp_real cj, uj, vj, dj; /* celerity, velocity along and across the sweep, depth */
  scarp_real pj, qj;         /* its invariants P, Q */
  scarp_pqvd left, right;    /* the neighbours */
} scarp_stencil;

SCARP_FN scarp_stencil scarp_stencil_at(SCARP_GLOBAL const scarp_real* fc, SCARP_GLOBAL const scarp_real* fu,
                                        SCARP_GLOBAL const scarp_real* fv, SCARP_GLOBAL const scarp_real* dep,
                                        scarp_index fl, scarp_index fr, scarp_index o, scarp_index so,
                                        scarp_index i, scarp_index st) {
  scarp_stencil n;
  n.cj = fc[o];
  n.uj = fu[o];
  n.vj = fv[o];
  n.dj = dep[i];
  n.pj = scarp_invariant_p(n.uj, n.cj);
  n.qj = scarp_invariant_q(n.uj, n.cj);
  n.left = scarp_neighbour_at(fc, fu, fv, dep, fl, o - so, i - st, n.pj, n.qj, n.vj, n.dj);
  n.right = scarp_neighbour_at(fc, fu, fv, dep, fr, o + so, i + st, n.pj, n.qj, n.vj, n.dj);
  return n;
}

/* The VTCS-2 update of an interior node (scratch index o, state index i; neighbours at o -/+ so, i -/+ st, with
 * flag bits fl, fr) as if it were wet after the front: its new celerity, velocity along and across the sweep.
 * fm, fp: spacing to the left and right neighbour; tau: scarp_tau(sp.dt, fm, fp); s: its curvature factor;
 * frictionless: scarp_frictionless(sp.manning_n_squared). */
SCARP_FN scarp_cuv scarp_updated_at(int frictionless, int two_cell_possible, SCARP_GLOBAL const scarp_real* fc,
                                    SCARP_GLOBAL const scarp_real* fu, SCARP_GLOBAL const scarp_real* fv,
                                    SCARP_GLOBAL const scarp_real* dep, scarp_index fl, scarp_index fr,
                                    scarp_index o, scarp_index so, scarp_index i, scarp_index st, scarp_real fm,
                                    scarp_real fp, scarp_real tau, scarp_real s, scarp_sweep_params sp) {
  scarp_stencil n = scarp_stencil_at(fc, fu, fv, dep, fl, fr, o, so, i, st);
  scarp_pq_update r = scarp_interior_update_sel(frictionless, two_cell_possible, n.pj, n.qj, n.uj, n.vj, n.cj, n.dj,
                                                n.left, n.right, fm, fp, tau, s, sp.dt, sp.manning_n_squared,
                                                sp.min_flow_depth_m);
  scarp_cuv out;
  out.c = scarp_celerity_from_pq(r.pp, r.qq); /* no positivity clip (§7.6) */
  out.u = scarp_velocity_from_pq(r.pp, r.qq);
  out.v = r.vv;
  return out;
}

/* Whether either flux term of the interior node (addressed as in scarp_updated_at) would take the two-cell
 * branch, from the same values as the update: a vectorised caller that finds it false on a whole line (or
 * block row) runs the update with two_cell_possible = 0. */
SCARP_FN int scarp_two_cell_at(SCARP_GLOBAL const scarp_real* fc, SCARP_GLOBAL const scarp_real* fu,
                               SCARP_GLOBAL const scarp_real* fv, SCARP_GLOBAL const scarp_real* dep,
                               scarp_index fl, scarp_index fr, scarp_index o, scarp_index so, scarp_index i,
                               scarp_index st, scarp_real min_flow_depth_m) {
  scarp_stencil n = scarp_stencil_at(fc, fu, fv, dep, fl, fr, o, so, i, st);
  int deep = scarp_deep(n.dj, n.left.d, n.right.d, min_flow_depth_m);
  return scarp_two_cell(n.left.p, n.left.q, n.right.p, n.right.q, deep) |
         scarp_two_cell(n.left.q, n.left.p, n.right.q, n.right.p, deep);
}

/* Whether a node with post-front celerity c (>= 0: 0 or celmin on land, > celmin wet) and velocity u along the
 * sweep might make a neighbour's update take the two-cell branch: |u| > c/2, tested as 2|u| > c (exact). If no
 * node of a line (or block row and its two neighbour rows) passes, scarp_two_cell_at is 0 for every node of it
 * and a vectorised caller skips that test (the bits are the same: the test's answer is known). Why: the branch
 * needs a characteristic speed e = 3P + Q < 0 on the left (exactly 4(u + c), or for a mirror 4(c - u)) or
 * 3Q + P > 0 on the right (4(u - c), or for a mirror -4(u + c)); with |u| <= c/2 these are >= 2c or <= -2c, far
 * from 0 beside the rounding of P, Q and e (relative 2^-52), and with c = u = 0 exactly 0 (not < 0, not > 0). A
 * non-finite u or c makes e NaN (no branch) unless u is infinite, which passes here. */
SCARP_FN int scarp_maybe_two_cell(scarp_real c, scarp_real u) {
  return SCARP_C(2.0) * fabs(u) > c;
}

/* Pass 2 on an interior node (1 <= k <= n-2; flag bits fj, its neighbours' fl, fr) without a branch: the update
 * where the node is wet after the front, its post-front state elsewhere (both computed, one selected: the form a
 * vectorised loop runs). */
SCARP_FN void scarp_update_interior_at(int frictionless, int two_cell_possible, SCARP_GLOBAL const scarp_real* fc,
                                       SCARP_GLOBAL const scarp_real* fu, SCARP_GLOBAL const scarp_real* fv,
                                       SCARP_GLOBAL const scarp_real* dep, SCARP_GLOBAL scarp_real* cel,
                                       SCARP_GLOBAL scarp_real* un, SCARP_GLOBAL scarp_real* ut, scarp_index fj,
                                       scarp_index fl, scarp_index fr, scarp_index o, scarp_index so, scarp_index i,
                                       scarp_index st, scarp_real fm, scarp_real fp, scarp_real tau,
                                       scarp_real s, scarp_sweep_params sp) {
  int wet = (fj & SCARP_FLAG_WET) != 0;
  scarp_cuv r = scarp_updated_at(frictionless, two_cell_possible, fc, fu, fv, dep, fl, fr, o, so, i, st, fm, fp, tau, s,
                                 sp);
  cel[i] = wet ? r.c : fc[o];
  un[i] = wet ? r.u : fu[o];
  ut[i] = wet ? r.v : fv[o];
}

/* Pass 2. Node k's new state: the VTCS-2 update if 1 <= k <= n-2 and wet after the front, otherwise its
 * post-front state carried forward. Writes cel, un, ut of node k. */
SCARP_FN void scarp_update_node(SCARP_GLOBAL const scarp_real* fc, SCARP_GLOBAL const scarp_real* fu,
                                SCARP_GLOBAL const scarp_real* fv, SCARP_GLOBAL const unsigned char* flg,
                                SCARP_GLOBAL const scarp_real* dep, SCARP_GLOBAL const scarp_real* ds,
                                SCARP_GLOBAL const scarp_real* curv, SCARP_GLOBAL scarp_real* cel,
                                SCARP_GLOBAL scarp_real* un, SCARP_GLOBAL scarp_real* ut, scarp_line L,
                                scarp_sweep_params sp, int k) {
  scarp_index o = scarp_at(L.sbase, L.sstride, k);
  scarp_index i = scarp_at(L.base, L.stride, k);
  if (k >= 1 && k <= L.n - 2 && (flg[o] & SCARP_FLAG_WET)) {
    scarp_real fm = ds[scarp_at(L.dsbase, L.dsstride, k - 1)], fp = ds[scarp_at(L.dsbase, L.dsstride, k)];
    scarp_cuv r = scarp_updated_at(scarp_frictionless(sp.manning_n_squared), 1, fc, fu, fv, dep, flg[o - L.sstride],
                                   flg[o + L.sstride], o, L.sstride, i, L.stride, fm, fp, scarp_tau(sp.dt, fm, fp),
                                   curv[scarp_at(L.cvbase, L.cvstride, k)], sp);
    cel[i] = r.c;
    un[i] = r.u;
    ut[i] = r.v;
  } else {
    cel[i] = fc[o];
    un[i] = fu[o];
    ut[i] = fv[o];
  }
}

/* Whether a node's flag bits say it flooded in this sweep (dry at its start, wet after the front): the nodes pass 3
 * limits. */
SCARP_FN int scarp_flooded(scarp_index f) { return (f & SCARP_FLAG_LAND) && (f & SCARP_FLAG_WET); }

/* Pass 3. Limiter on node k if it was updated and flooded in this sweep; reads the updated state of its wet
 * neighbour j (never limited itself, so the pass may run in place in any order). */
SCARP_FN void scarp_shore_node(SCARP_GLOBAL const unsigned char* flg, SCARP_GLOBAL scarp_real* cel,
                               SCARP_GLOBAL scarp_real* un, scarp_line L, int k) {
  scarp_index o, i, j;
  unsigned int f;
  scarp_cu r;
  if (k < 1 || k > L.n - 2) return;
  o = scarp_at(L.sbase, L.sstride, k);
  f = flg[o];
  if (!scarp_flooded(f)) return;
  i = scarp_at(L.base, L.stride, k);
  r.c = cel[i];
  r.u = un[i];
  if (!(flg[o - L.sstride] & SCARP_FLAG_WET)) {
    j = i + L.stride;
    r = scarp_limit_left_shore(r.c, r.u, cel[j], un[j]);
  }
  if (!(flg[o + L.sstride] & SCARP_FLAG_WET)) {
    j = i - L.stride;
    r = scarp_limit_right_shore(r.c, r.u, cel[j], un[j]);
  }
  cel[i] = r.c;
  un[i] = r.u;
}

/* Pass 4. The end node `k` (0 or n-1) with the forcing `b` of that end. Reads only scratch (post-front) values
 * of the end node and its neighbour; writes cel, un, ut of the end node when the edge test passes. */
SCARP_FN void scarp_edge_node(SCARP_GLOBAL const scarp_real* fc, SCARP_GLOBAL const scarp_real* fu,
                              SCARP_GLOBAL const scarp_real* fv, SCARP_GLOBAL const unsigned char* flg,
                              SCARP_GLOBAL const scarp_real* dep, SCARP_GLOBAL const scarp_real* ds,
                              SCARP_GLOBAL const scarp_real* curv, SCARP_GLOBAL scarp_real* cel,
                              SCARP_GLOBAL scarp_real* un, SCARP_GLOBAL scarp_real* ut, scarp_line L,
                              scarp_sweep_params sp, int k, scarp_forcing b) {
  int left = (k == 0);
  int kn = left ? 1 : L.n - 2;
  scarp_index o = scarp_at(L.sbase, L.sstride, k), on = scarp_at(L.sbase, L.sstride, kn);
  scarp_index i = scarp_at(L.base, L.stride, k), in = scarp_at(L.base, L.stride, kn);
  scarp_real F;
  scarp_real spacing;
  scarp_cuv r;
  if (!((flg[o] & SCARP_FLAG_WET) && (flg[on] & SCARP_FLAG_WET))) return;
  F = left ? (b.eta + dep[i]) : (dep[i] + b.eta);
  if (!(F > sp.min_flow_depth_m)) return;
  spacing = ds[scarp_at(L.dsbase, L.dsstride, left ? 0 : L.n - 2)];
  if (left) {
    r = scarp_edge_left(fc[o], fu[o], fv[o], dep[i], curv[scarp_at(L.cvbase, L.cvstride, k)], fc[on], fu[on],
                        fv[on], dep[in], spacing, b, F, sp.dt);
  } else {
    r = scarp_edge_right(fc[o], fu[o], fv[o], dep[i], curv[scarp_at(L.cvbase, L.cvstride, k)], fc[on], fu[on],
                         fv[on], dep[in], spacing, b, F, sp.dt);
  }
  cel[i] = r.c;
  un[i] = r.u;
  ut[i] = r.v;
}

/* Maximum-wave tracking after both sweeps (§8): hmax holds the running maximum of the celerity and velmax
 * that of u*u + v*v, both from 0, over all nodes. Both are stored unconditionally (the old value where it stays):
 * a vectorised loop then needs no masked store, which is slow on some CPUs (AMD Zen). */
SCARP_FN void scarp_max_node(SCARP_GLOBAL const scarp_real* cel, SCARP_GLOBAL const scarp_real* xvel,
                             SCARP_GLOBAL const scarp_real* yvel, SCARP_GLOBAL scarp_real* hmax,
                             SCARP_GLOBAL scarp_real* velmax, scarp_index i) {
  scarp_real c = cel[i], h = hmax[i], m = velmax[i];
  scarp_real a = xvel[i] * xvel[i] + yvel[i] * yvel[i];
  hmax[i] = (c > h) ? c : h;
  velmax[i] = (a > m) ? a : m;
}

/* First arrival (the maxima file of native mode, docs/case-file.md [output.maxima]): arrival[i] is the model
 * time t (s) of the first check at which node i was wet (cel > celmin) with |eta| > threshold (m), eta the
 * water level cel*cel/g - dep (on land: ground elevation + flow depth); SCARP_NOT_ARRIVED (portable.h) until then. */
SCARP_FN void scarp_arrival_node(SCARP_GLOBAL const scarp_real* cel, SCARP_GLOBAL const scarp_real* dep,
                                 SCARP_GLOBAL scarp_real* arrival, scarp_real celmin, scarp_real threshold,
                                 scarp_real t, scarp_index i) {
  scarp_real eta;
  if (arrival[i] != SCARP_NOT_ARRIVED || !(cel[i] > celmin)) return;
  eta = (cel[i] * cel[i]) / SCARP_G - dep[i];
  if (eta > threshold || -eta > threshold) arrival[i] = t; /* |eta| > threshold, without fabs */
}

#endif /* SCARP_SWEEP_H */
