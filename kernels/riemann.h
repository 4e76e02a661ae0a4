/* riemann.h — pure per-node functions of the Cliffs VTCS-2 scheme on Riemann invariants
 * (docs/scheme.md §1.3, §7.5, §7.6). No memory access: scalars in, scalars out.
 *
 * Along one sweep line, with c = sqrt(g h) the celerity and u the velocity along the line:
 *   P = u + 2c,  Q = u - 2c,   and back  c = (P - Q)/4,  u = (P + Q)/2.
 * Every formula is evaluated exactly as docs/scheme.md parenthesises it (bitwise reproducibility).
 */
#ifndef SCARP_RIEMANN_H
#define SCARP_RIEMANN_H

#include "portable.h"

/* A neighbour of an updated node as the update sees it: its invariants, transverse velocity and depth.
 * A dry neighbour is replaced by the mirror of the node itself (scarp_mirror). */
typedef struct {
  scarp_real p; /* P = u + 2c, m/s */
  scarp_real q; /* Q = u - 2c, m/s */
  scarp_real v; /* transverse velocity, m/s */
  scarp_real d; /* still-water depth (positive below datum), m */
} scarp_pqvd;

/* The new invariants and transverse velocity of one interior node. */
typedef struct {
  scarp_real pp; /* new P, m/s */
  scarp_real qq; /* new Q, m/s */
  scarp_real vv; /* new transverse velocity, m/s */
} scarp_pq_update;

SCARP_FN scarp_real scarp_invariant_p(scarp_real u, scarp_real c) { return u + SCARP_C(2.0) * c; }
SCARP_FN scarp_real scarp_invariant_q(scarp_real u, scarp_real c) { return u - SCARP_C(2.0) * c; }
SCARP_FN scarp_real scarp_celerity_from_pq(scarp_real p, scarp_real q) { return (p - q) / SCARP_C(4.0); }
SCARP_FN scarp_real scarp_velocity_from_pq(scarp_real p, scarp_real q) { return (p + q) / SCARP_C(2.0); }

/* Ghost for a dry neighbour: the mirror of node (P, Q, v, d) itself — u -> -u, same c, v and depth. */
SCARP_FN scarp_pqvd scarp_mirror(scarp_real p, scarp_real q, scarp_real v, scarp_real d) {
  scarp_pqvd g;
  g.p = -q;
  g.q = -p;
  g.v = v;
  g.d = d;
  return g;
}

/* "Almost Manning" friction of Cliffs (§7.5): g n^2 u |U| / h^(3/2), with manning_n_squared = n^2 and H = c^2/g. */
SCARP_FN scarp_real scarp_friction(scarp_real manning_n_squared, scarp_real uj, scarp_real vj, scarp_real H) {
  return (((SCARP_G * manning_n_squared) * uj) * sqrt((uj * uj + vj * vj) / H)) / H;
}

/* Whether there is no friction (manning_n_squared = +0): the friction term is then a zero with the sign of uj. */
SCARP_FN int scarp_frictionless(scarp_real manning_n_squared) { return manning_n_squared == SCARP_C(0.0) && !signbit(manning_n_squared); }

/* The friction term of a node with celerity cj; `frictionless` = scarp_frictionless(manning_n_squared). Without friction
 * the formula's value is a zero with the sign of uj, bit for bit, whenever it is finite (H >= h_min > 0): that
 * zero is returned without evaluating the square root and the three divisions. (A caller that knows
 * `frictionless` at compile time gets a loop without the select, which vectorises.) */
SCARP_FN scarp_real scarp_friction_sel(int frictionless, scarp_real manning_n_squared, scarp_real uj, scarp_real vj,
                                       scarp_real cj) {
  return frictionless ? copysign(SCARP_C(0.0), uj) : scarp_friction(manning_n_squared, uj, vj, (cj * cj) / SCARP_G);
}

/* The friction term of a node with celerity cj (scarp_friction_sel with the test made here). */
SCARP_FN scarp_real scarp_friction_of(scarp_real manning_n_squared, scarp_real uj, scarp_real vj, scarp_real cj) {
  return scarp_friction_sel(scarp_frictionless(manning_n_squared), manning_n_squared, uj, vj, cj);
}

/* Whether the flux term of invariant w (the other one o) at a node takes the two-cell (sonic) branch: the
 * characteristic speeds e = 3w + o of its left neighbour (w1, o1) and right neighbour (w2, o2) point apart and
 * the node and both neighbours are deep. */
SCARP_FN int scarp_two_cell(scarp_real w1, scarp_real o1, scarp_real w2, scarp_real o2, int deep) {
  scarp_real e1 = SCARP_C(3.0) * w1 + o1;
  scarp_real e2 = SCARP_C(3.0) * w2 + o2;
  return (e1 < SCARP_C(0.0)) && (e2 > SCARP_C(0.0)) && deep;
}

/* The depth condition of the two-cell branch: node and both neighbours deeper than min_flow_depth_m. */
SCARP_FN int scarp_deep(scarp_real dj, scarp_real dl, scarp_real dr, scarp_real min_flow_depth_m) {
  return (dj > min_flow_depth_m) && (dl > min_flow_depth_m) && (dr > min_flow_depth_m);
}

/* One invariant's flux term A of §7.5. `w` is the invariant being updated (P or Q) and `o` the other one,
 * at the node (wj, oj) and its left (w1, o1) and right (w2, o2) neighbours. Dp/Dm are the bottom-slope
 * terms, fm/fp the left/right spacings, tau = dt/(fm+fp), deep the depth condition of the two-cell branch. */
SCARP_FN scarp_real scarp_flux_term(scarp_real wj, scarp_real oj, scarp_real w1, scarp_real o1, scarp_real w2,
                                    scarp_real o2, scarp_real dj, scarp_real d1, scarp_real d2, scarp_real Dp,
                                    scarp_real Dm, scarp_real fm, scarp_real fp, scarp_real tau, int deep) {
  scarp_real ej = SCARP_C(3.0) * wj + oj;
  scarp_real e2 = SCARP_C(3.0) * w2 + o2;
  scarp_real e1 = SCARP_C(3.0) * w1 + o1;
  scarp_real Ap = ((SCARP_C(0.125) * (e2 + ej)) * (w2 - wj) - Dp) / fp;
  scarp_real Am = ((SCARP_C(0.125) * (ej + e1)) * (wj - w1) - Dm) / fm;
  /* two-cell (sonic) branch: centred difference over both cells (selected, not branched: vectorises) */
  scarp_real As = ((SCARP_C(0.25) * ej) * (w2 - w1) - (SCARP_C(2.0) * SCARP_G) * (sqrt(dj * d2) - sqrt(dj * d1))) /
                  (fm + fp);
  scarp_real A = scarp_two_cell(w1, o1, w2, o2, deep) ? As : (Ap + Am) / SCARP_C(2.0);
  A = A + ((SCARP_C(0.25) * ej) * tau) * (Am - Ap);
  return A;
}

/* tau = dt/(fm+fp) of the update: the time step over the two spacings around the node, s/m. */
SCARP_FN scarp_real scarp_tau(scarp_real dt, scarp_real fm, scarp_real fp) { return dt / (fm + fp); }

/* The VTCS-2 (Cliffs, Dec 2014) update of one interior node (§7.5).
 *   pj, qj, uj, vj, cj, dj : the node's invariants, velocities, celerity and depth (post-front state)
 *   left, right            : neighbours (their own values, or the node's mirror where they are dry)
 *   fm, fp                 : spacing to the left and right neighbour, m
 *   s                      : curvature factor of the node (zeta; 0 in the x-sweep), 1/m
 *   dt, manning_n_squared, min_flow_depth_m     : time step (s), friction coefficient n^2, minimal flow depth (m)
 *   tau                    : scarp_tau(dt, fm, fp), passed in so that a caller whose spacings are the same for many
 *                            nodes (a row of one spacing, a y block's row) divides once for all of them
 *   frictionless           : scarp_frictionless(manning_n_squared)
 *   two_cell_possible      : 0 only where neither flux term takes the two-cell branch (else 1) */
SCARP_FN scarp_pq_update scarp_interior_update_sel(int frictionless, int two_cell_possible, scarp_real pj, scarp_real qj, scarp_real uj, scarp_real vj,
                                               scarp_real cj, scarp_real dj, scarp_pqvd left, scarp_pqvd right,
                                               scarp_real fm, scarp_real fp, scarp_real tau, scarp_real s, scarp_real dt,
                                               scarp_real manning_n_squared, scarp_real min_flow_depth_m) {
  scarp_pq_update r;
  scarp_real Ffr = scarp_friction_sel(frictionless, manning_n_squared, uj, vj, cj);
  scarp_real S = ((pj - qj) * (pj + qj)) * s;
  scarp_real Dp = SCARP_G * (right.d - dj);
  scarp_real Dm = SCARP_G * (dj - left.d);
  /* two_cell_possible = 0: the caller knows that neither flux term takes the two-cell branch (scarp_two_cell
   * false for both), so that branch is not evaluated (a vectorised loop then skips its roots and divisions) */
  int deep = two_cell_possible && scarp_deep(dj, left.d, right.d, min_flow_depth_m);
  scarp_real A;
  scarp_real B;

  A = scarp_flux_term(pj, qj, left.p, left.q, right.p, right.q, dj, left.d, right.d, Dp, Dm, fm, fp, tau, deep);
  r.pp = pj - dt * ((A + Ffr) - S);
  A = scarp_flux_term(qj, pj, left.q, left.p, right.q, right.p, dj, left.d, right.d, Dp, Dm, fm, fp, tau, deep);
  r.qq = qj - dt * ((A + Ffr) + S);

  /* transverse velocity: second-order advection v_t + u v_x = 0 on a non-uniform grid */
  B = (right.v - vj) / fp - (vj - left.v) / fm;
  r.vv = vj - (uj * tau) * ((right.v - left.v) - B * ((uj * dt + fp) - fm));
  return r;
}

/* The update with the friction test made here. */
SCARP_FN scarp_pq_update scarp_interior_update(scarp_real pj, scarp_real qj, scarp_real uj, scarp_real vj,
                                               scarp_real cj, scarp_real dj, scarp_pqvd left, scarp_pqvd right,
                                               scarp_real fm, scarp_real fp, scarp_real s, scarp_real dt,
                                               scarp_real manning_n_squared, scarp_real min_flow_depth_m) {
  return scarp_interior_update_sel(scarp_frictionless(manning_n_squared), 1, pj, qj, uj, vj, cj, dj, left, right, fm, fp,
                                   scarp_tau(dt, fm, fp), s, dt, manning_n_squared, min_flow_depth_m);
}

#endif /* SCARP_RIEMANN_H */
