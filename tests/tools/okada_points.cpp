// okada_points.cpp — a test driver of okada_surface_displacement (host/core/okada.hpp) for the Python comparison
// with Okada's own DC3D (tests/python/test_okada_dc3d.py). Each line of stdin is one evaluation:
//   length_m width_m bottom_depth_m dip_deg strike_slip_m dip_slip_m opening_m poisson x_m y_m
// and each line of stdout its displacement "ux uy uz" (m, Okada's frame) to 17 significant digits.
#include <cstdio>

#include "host/core/okada.hpp"

int main() {
  constexpr double kDegree = 3.14159265358979323846 / 180.0;
  double L, W, d, dip, u1, u2, u3, nu, x, y;
  while (std::scanf("%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", &L, &W, &d, &dip, &u1, &u2, &u3, &nu, &x, &y) == 10) {
    scarp::OkadaFault f;
    f.length_m = L;
    f.width_m = W;
    f.bottom_depth_m = d;
    f.dip_rad = dip * kDegree;
    f.strike_slip_m = u1;
    f.dip_slip_m = u2;
    f.opening_m = u3;
    const scarp::SurfaceDisplacement u = scarp::okada_surface_displacement(f, x, y, nu);
    std::printf("%.17g %.17g %.17g\n", u.ux, u.uy, u.uz);
  }
  return 0;
}
