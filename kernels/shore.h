/* shore.h — the water-surface-angle limiter on nodes flooded in this sweep (docs/scheme.md §7.7, §14.5).
 *
 * A newly flooded node may hold at most half its wet neighbour's flow depth (c <= c_j / sqrt2), and its
 * velocity may not exceed the neighbour's in the direction of the advance. */
#ifndef SCARP_SHORE_H
#define SCARP_SHORE_H

#include "portable.h"

typedef struct {
  scarp_real c; /* celerity, m/s */
  scarp_real u; /* velocity along the sweep, m/s */
} scarp_cu;

/* Left shore (the flooded node's left neighbour is dry; j is its right neighbour). */
SCARP_FN scarp_cu scarp_limit_left_shore(scarp_real c, scarp_real u, scarp_real c_j, scarp_real u_j) {
  scarp_cu r;
  r.c = (SCARP_SQRT2 * c > c_j) ? c_j / SCARP_SQRT2 : c;
  r.u = (u < u_j) ? u_j : u;
  return r;
}

/* Right shore (the flooded node's right neighbour is dry; j is its left neighbour). */
SCARP_FN scarp_cu scarp_limit_right_shore(scarp_real c, scarp_real u, scarp_real c_j, scarp_real u_j) {
  scarp_cu r;
  r.c = (SCARP_SQRT2 * c > c_j) ? c_j / SCARP_SQRT2 : c;
  r.u = (u > u_j) ? u_j : u;
  return r;
}

#endif /* SCARP_SHORE_H */
