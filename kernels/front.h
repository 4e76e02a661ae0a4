/* front.h — the wet/dry front rules of one sweep, per node (docs/scheme.md §7.2 in the per-node form of §14.2).
 *
 * A node is "land" (dry) in a sweep when its celerity c <= celmin = sqrt(g h_min). A dry node floods when a
 * wet neighbour's water surface, continued horizontally, would stand more than h_min above its ground and
 * that neighbour's velocity does not point away from it. A flooded node starts on the h_min cushion
 * (c = celmin) with the velocities of the neighbour that flooded it. At most one node per shoreline floods
 * per sweep, because the tests read the neighbours' classification from the start of the sweep.
 */
#ifndef SCARP_FRONT_H
#define SCARP_FRONT_H

#include "portable.h"

/* Bits of the per-node flag byte written by the front pass. */
#define SCARP_FLAG_LAND 1u    /* dry at the start of the sweep (c <= celmin) */
#define SCARP_FLAG_WET 2u     /* wet after the front pass (wet'): originally wet or flooded in this sweep */

SCARP_FN int scarp_is_land(scarp_real c, scarp_real celmin) { return c <= celmin; }

/* Flow depth that dry node (c_to irrelevant, depth d_to) would get under the horizontal continuation of the
 * water surface of wet node (c_from, d_from): ((c*c)/g - d_from) + d_to. */
SCARP_FN scarp_real scarp_flood_depth(scarp_real c_from, scarp_real d_from, scarp_real d_to) {
  return ((c_from * c_from) / SCARP_G - d_from) + d_to;
}

/* Post-front state of one node. */
typedef struct {
  scarp_real c; /* celerity, m/s */
  scarp_real u; /* velocity along the sweep, m/s */
  scarp_real v; /* transverse velocity, m/s */
  unsigned int flags; /* SCARP_FLAG_* bits */
} scarp_front_state;

/* The post-front state of a node that is wet at the start of the sweep: its own state (the front changes only
 * dry nodes). A vectorised caller that finds a run of nodes all wet stores this without evaluating the rule. */
SCARP_FN scarp_front_state scarp_front_of_wet(scarp_real c, scarp_real u, scarp_real v) {
  scarp_front_state s;
  s.c = c;
  s.u = u;
  s.v = v;
  s.flags = SCARP_FLAG_WET;
  return s;
}

/* The post-front state of a node that is dry at the start of the sweep and stays dry (no wet neighbour floods it):
 * the zero state (§7.2 step 6). A node and both its neighbours dry stay dry, so a vectorised caller that finds a
 * run of nodes all dry, with the nodes either side of it, stores this without evaluating the rule. */
SCARP_FN scarp_front_state scarp_front_of_dry(void) {
  scarp_front_state s;
  s.c = SCARP_C(0.0);
  s.u = SCARP_C(0.0);
  s.v = SCARP_C(0.0);
  s.flags = SCARP_FLAG_LAND;
  return s;
}

/* The front decision of node k of a line of n nodes (0-based k), from the pre-sweep values of the node and
 * its neighbours (the *_l values are ignored when k == 0, the *_r values when k == n-1).
 * Flood-from-left (FR) has priority over flood-from-right (FL). */
SCARP_FN scarp_front_state scarp_front_rule(int k, int n, scarp_real celmin, scarp_real min_flow_depth_m,
                                            scarp_real c_l, scarp_real u_l, scarp_real v_l, scarp_real d_l,
                                            scarp_real c, scarp_real u, scarp_real v, scarp_real d,
                                            scarp_real c_r, scarp_real u_r, scarp_real v_r, scarp_real d_r) {
  int land = scarp_is_land(c, celmin);
  scarp_front_state s = scarp_front_of_wet(c, u, v);
  s.flags = land ? (SCARP_FLAG_LAND) : (SCARP_FLAG_WET);
  if (land) {
    int flood_from_left = (k >= 1) && !scarp_is_land(c_l, celmin) &&
                          (scarp_flood_depth(c_l, d_l, d) > min_flow_depth_m) && (u_l >= SCARP_C(0.0));
    int flood_from_right = !flood_from_left && (k <= n - 2) && !scarp_is_land(c_r, celmin) &&
                           (scarp_flood_depth(c_r, d_r, d) > min_flow_depth_m) && (u_r <= SCARP_C(0.0));
    if (flood_from_left) {
      s.c = celmin;
      s.u = u_l;
      s.v = v_l;
      s.flags |= SCARP_FLAG_WET;
    } else if (flood_from_right) {
      s.c = celmin;
      s.u = u_r;
      s.v = v_r;
      s.flags |= SCARP_FLAG_WET;
    } else {
      s = scarp_front_of_dry(); /* stays dry */
    }
  }
  return s;
}

#endif /* SCARP_FRONT_H */
