/* edge.h — open-boundary update of the two end nodes of a sweep line (docs/scheme.md §7.8, §14.6).
 *
 * The outgoing invariant is advanced with a first-order one-sided difference; the incoming one is set from
 * the boundary forcing (u_along, u_transverse, eta): P_in = u_along + 2 sqrt(g (d + eta)). With no forcing
 * the outside is still water at rest. The edges have no friction term. */
#ifndef SCARP_EDGE_H
#define SCARP_EDGE_H

#include "portable.h"
#include "riemann.h"

/* Boundary forcing seen by one end of one line. */
typedef struct {
  scarp_real along; /* velocity along the sweep, m/s */
  scarp_real trans; /* transverse velocity, m/s */
  scarp_real eta;   /* sea-surface elevation, m */
} scarp_forcing;

typedef struct {
  scarp_real c; /* celerity, m/s */
  scarp_real u; /* velocity along the sweep, m/s */
  scarp_real v; /* transverse velocity, m/s */
} scarp_cuv;

/* Left end (node 0, neighbour node 1). Inputs are post-front values; call only when both nodes are wet
 * after the front pass and F = eta + d0 > min_flow_depth_m (the test in scarp_edge_node, sweep.h). */
SCARP_FN scarp_cuv scarp_edge_left(scarp_real c0, scarp_real u0, scarp_real v0, scarp_real d0, scarp_real s0,
                                   scarp_real c1, scarp_real u1, scarp_real v1, scarp_real d1, scarp_real ds0,
                                   scarp_forcing b, scarp_real F, scarp_real dt) {
  scarp_cuv r;
  scarp_real pj = scarp_invariant_p(u0, c0);
  scarp_real qj = scarp_invariant_q(u0, c0);
  scarp_real p2 = scarp_invariant_p(u1, c1);
  scarp_real q2 = scarp_invariant_q(u1, c1);
  scarp_real S = ((pj - qj) * (pj + qj)) * s0;
  scarp_real A = ((((SCARP_C(3.0) * (q2 + qj)) + p2) + pj) * (q2 - qj)) / SCARP_C(8.0) - SCARP_G * (d1 - d0);
  scarp_real qq = qj - dt * (A / ds0 + S);
  scarp_real pp = b.along + SCARP_C(2.0) * sqrt(SCARP_G * F);
  if (u0 < SCARP_C(0.0)) {
    r.v = v0 - ((dt * (v1 - v0)) * u0) / ds0; /* outflow: upwind advection */
  } else {
    r.v = b.trans; /* inflow: prescribed transverse velocity */
  }
  r.c = scarp_celerity_from_pq(pp, qq);
  r.u = scarp_velocity_from_pq(pp, qq);
  return r;
}

/* Right end (node n-1, neighbour n-2); ds is the spacing between them. */
SCARP_FN scarp_cuv scarp_edge_right(scarp_real cn, scarp_real un, scarp_real vn, scarp_real dn, scarp_real sn,
                                    scarp_real c1, scarp_real u1, scarp_real v1, scarp_real d1, scarp_real ds,
                                    scarp_forcing b, scarp_real F, scarp_real dt) {
  scarp_cuv r;
  scarp_real pj = scarp_invariant_p(un, cn);
  scarp_real qj = scarp_invariant_q(un, cn);
  scarp_real p1 = scarp_invariant_p(u1, c1);
  scarp_real q1 = scarp_invariant_q(u1, c1);
  scarp_real S = ((pj - qj) * (pj + qj)) * sn;
  scarp_real A = ((((SCARP_C(3.0) * (p1 + pj)) + q1) + qj) * (pj - p1)) / SCARP_C(8.0) - SCARP_G * (dn - d1);
  scarp_real pp = pj - dt * (A / ds - S);
  scarp_real qq = b.along - SCARP_C(2.0) * sqrt(SCARP_G * F);
  if (un > SCARP_C(0.0)) {
    r.v = vn - ((dt * (vn - v1)) * un) / ds;
  } else {
    r.v = b.trans;
  }
  r.c = scarp_celerity_from_pq(pp, qq);
  r.u = scarp_velocity_from_pq(pp, qq);
  return r;
}

#endif /* SCARP_EDGE_H */
