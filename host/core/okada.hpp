// okada.hpp — the surface displacement of a finite rectangular dislocation in an elastic half-space
// (Okada, 1985, "Surface deformation due to shear and tensile faults in a half-space", BSSA 75(4), 1135-1154),
// in double precision, with the singular cases handled as Okada prescribes. Runs on the host, once per case.
//
// Okada's frame: x along strike, y horizontal and perpendicular to it, z up; the fault's bottom edge is the
// segment from x = -L/2 to x = L/2 at depth d below the line y = 0, and the fault rises up-dip towards +y to its
// top edge at depth d - W sin(dip), below y = W cos(dip). The hanging wall is on the +y side.
#pragma once

namespace scarp {

// A rectangular fault in Okada's frame and its dislocation.
struct OkadaFault {
  double length_m = 0;        // L, along strike (> 0)
  double width_m = 0;         // W, along dip (> 0)
  double bottom_depth_m = 0;  // d, depth of the bottom edge (> W sin(dip): the fault is buried or reaches z = 0)
  double dip_rad = 0;         // in (0, pi/2]
  double strike_slip_m = 0;   // U1: the hanging wall moves towards +x (left-lateral)
  double dip_slip_m = 0;      // U2: the hanging wall moves up-dip (thrust)
  double opening_m = 0;       // U3: tensile opening
};

// Displacement of the free surface, m: ux along strike, uy towards +y, uz up.
struct SurfaceDisplacement {
  double ux = 0, uy = 0, uz = 0;
};

// Okada's (1985) equations (25)-(30) at the surface point (x, y), m, for Poisson ratio `poisson` (0.25 is
// lambda = mu). A dip that is vertical to double's rounding (|cos(dip)| < 1e-14) takes the cos(dip) = 0 forms of
// the I terms (eq. 29); steep dips (cos(dip) < 0.1) take eq. (28) rewritten without its divisions by cos(dip)
// (okada.cpp, steep_i_terms), so that the displacement is as precise at 89.9999 deg as at 45 deg.
SurfaceDisplacement okada_surface_displacement(const OkadaFault& fault, double x_m, double y_m, double poisson);

}  // namespace scarp
