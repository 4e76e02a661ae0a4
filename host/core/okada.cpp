// okada.cpp — Okada's (1985) surface displacement of a rectangular dislocation (okada.hpp). Equation numbers are
// those of the paper. The displacement is Chinnery's sum f(xi, eta)|| = f(x', p) - f(x', p - W) - f(x' - L, p)
// + f(x' - L, p - W) over the four corners of the fault (x' = x + L/2: the fault spans x' in [0, L]).
#include "okada.hpp"

#include <cmath>

namespace scarp {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Below this |cos(dip)| the fault is vertical: the general I terms divide by cos(dip) (Okada's DC3D uses 1e-6 too).
constexpr double kVerticalCos = 1e-6;

struct DipGeometry {
  double sd = 0, cd = 0;  // sin and cos of the dip (cd = 0 for a vertical fault)
  double m = 0;           // mu / (lambda + mu) = 1 - 2 nu
};

// One corner (xi, eta) of Chinnery's sum, with the combinations that Okada's singular cases rewrite:
//   R + eta, R + xi and R + d~ are formed without cancellation (a + R = (R^2 - a^2) / (R - a) for a < 0), and where
//   R + eta = 0 (xi = q = 0, eta < 0) the terms 1/(R + eta) are 0 and ln(R + eta) becomes -ln(R - eta); likewise
//   1/(R + xi) is 0 where R + xi = 0; atan(xi eta / (q R)) is 0 where q = 0 (the mean of its two one-sided limits).
struct Corner {
  double xi = 0, eta = 0, q = 0;
  double r = 0;           // R = sqrt(xi^2 + eta^2 + q^2)
  double yt = 0, dt = 0;  // y~ = eta cos + q sin, d~ = eta sin - q cos
  double x = 0;           // X = sqrt(xi^2 + q^2)
  double theta = 0;       // atan(xi eta / (q R))
  double ln_r_eta = 0;    // ln(R + eta)
  double inv_r_eta = 0;   // 1 / (R + eta)
  double inv_r_xi = 0;    // 1 / (R + xi)
  double r_dt = 0;        // R + d~
};

// a + R without cancellation when a < 0 (R^2 = a^2 + rest2).
double plus_r(double a, double r, double rest2) { return a >= 0 ? r + a : rest2 / (r - a); }

Corner make_corner(double xi, double eta, double q, const DipGeometry& g) {
  Corner c;
  c.xi = xi;
  c.eta = eta;
  c.q = q;
  c.r = std::sqrt(xi * xi + eta * eta + q * q);
  c.yt = eta * g.cd + q * g.sd;
  c.dt = eta * g.sd - q * g.cd;
  c.x = std::sqrt(xi * xi + q * q);
  c.theta = q != 0 ? std::atan(xi * eta / (q * c.r)) : 0.0;
  const double r_eta = plus_r(eta, c.r, xi * xi + q * q);
  if (r_eta > 0) {
    c.ln_r_eta = std::log(r_eta);
    c.inv_r_eta = 1.0 / r_eta;
  } else {  // R + eta = 0
    c.ln_r_eta = -std::log(c.r - eta);
    c.inv_r_eta = 0;
  }
  const double r_xi = plus_r(xi, c.r, eta * eta + q * q);
  c.inv_r_xi = r_xi > 0 ? 1.0 / r_xi : 0.0;
  c.r_dt = plus_r(c.dt, c.r, xi * xi + c.yt * c.yt);
  return c;
}

struct ITerms {
  double i1 = 0, i2 = 0, i3 = 0, i4 = 0, i5 = 0;
};

// The I terms of eq. (28), or of eq. (29) for a vertical fault (cos(dip) = 0).
ITerms i_terms(const Corner& c, const DipGeometry& g) {
  ITerms t;
  const double m = g.m;
  if (g.cd != 0) {
    // I5 is 0 where xi = 0 (Okada's singular case).
    if (c.xi != 0)
      t.i5 = m * 2.0 / g.cd *
             std::atan((c.eta * (c.x + c.q * g.cd) + c.x * (c.r + c.x) * g.sd) / (c.xi * (c.r + c.x) * g.cd));
    t.i4 = m / g.cd * (std::log(c.r_dt) - g.sd * c.ln_r_eta);
    t.i3 = m * (c.yt / (g.cd * c.r_dt) - c.ln_r_eta) + g.sd / g.cd * t.i4;
    t.i1 = m * (-c.xi / (g.cd * c.r_dt)) - g.sd / g.cd * t.i5;
  } else {
    const double r_dt2 = c.r_dt * c.r_dt;
    t.i1 = -m / 2.0 * c.xi * c.q / r_dt2;
    t.i3 = m / 2.0 * (c.eta / c.r_dt + c.yt * c.q / r_dt2 - c.ln_r_eta);
    t.i4 = -m * c.q / c.r_dt;
    t.i5 = -m * c.xi * g.sd / c.r_dt;
  }
  t.i2 = m * (-c.ln_r_eta) - t.i3;
  return t;
}

// The brackets of eqs. (25)-(27) at one corner, per dislocation: strike-slip, dip-slip and tensile, each (x, y, z).
struct CornerTerms {
  double strike[3] = {0, 0, 0}, dip[3] = {0, 0, 0}, tensile[3] = {0, 0, 0};
};

CornerTerms corner_terms(double xi, double eta, double q, const DipGeometry& g) {
  CornerTerms out;
  const Corner c = make_corner(xi, eta, q, g);
  if (c.r == 0) return out;  // the corner itself (only on a fault that reaches the surface)
  const ITerms I = i_terms(c, g);
  const double sd = g.sd, cd = g.cd;
  const double q_r_reta = c.q / c.r * c.inv_r_eta;  // q / (R (R + eta))
  const double q_r_rxi = c.q / c.r * c.inv_r_xi;    // q / (R (R + xi))
  // (25) strike-slip
  out.strike[0] = c.xi * q_r_reta + c.theta + I.i1 * sd;
  out.strike[1] = c.yt * q_r_reta + c.q * cd * c.inv_r_eta + I.i2 * sd;
  out.strike[2] = c.dt * q_r_reta + c.q * sd * c.inv_r_eta + I.i4 * sd;
  // (26) dip-slip
  out.dip[0] = c.q / c.r - I.i3 * sd * cd;
  out.dip[1] = c.yt * q_r_rxi + cd * c.theta - I.i1 * sd * cd;
  out.dip[2] = c.dt * q_r_rxi + sd * c.theta - I.i5 * sd * cd;
  // (27) tensile
  const double xi_term = c.xi * q_r_reta - c.theta;
  out.tensile[0] = c.q * q_r_reta - I.i3 * sd * sd;
  out.tensile[1] = -c.dt * q_r_rxi - sd * xi_term - I.i1 * sd * sd;
  out.tensile[2] = c.yt * q_r_rxi + cd * xi_term - I.i5 * sd * sd;
  return out;
}

}  // namespace

SurfaceDisplacement okada_surface_displacement(const OkadaFault& f, double x_m, double y_m, double poisson) {
  DipGeometry g;
  g.sd = std::sin(f.dip_rad);
  g.cd = std::cos(f.dip_rad);
  if (std::fabs(g.cd) < kVerticalCos) {
    g.cd = 0;
    g.sd = g.sd > 0 ? 1.0 : -1.0;
  }
  g.m = 1.0 - 2.0 * poisson;
  const double d = f.bottom_depth_m;
  const double p = y_m * g.cd + d * g.sd;  // eq. (30)
  const double q = y_m * g.sd - d * g.cd;
  const double x0 = x_m + 0.5 * f.length_m;  // x' of the paper: the fault spans [0, L]
  const double xis[2] = {x0, x0 - f.length_m};
  const double etas[2] = {p, p - f.width_m};
  double sum[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // [dislocation][component]
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      const double sign = (a == b) ? 1.0 : -1.0;  // Chinnery's + - - +
      const CornerTerms t = corner_terms(xis[a], etas[b], q, g);
      for (int k = 0; k < 3; ++k) {
        sum[0][k] += sign * t.strike[k];
        sum[1][k] += sign * t.dip[k];
        sum[2][k] += sign * t.tensile[k];
      }
    }
  }
  const double s1 = -f.strike_slip_m / (2 * kPi), s2 = -f.dip_slip_m / (2 * kPi), s3 = f.opening_m / (2 * kPi);
  SurfaceDisplacement u;
  u.ux = s1 * sum[0][0] + s2 * sum[1][0] + s3 * sum[2][0];
  u.uy = s1 * sum[0][1] + s2 * sum[1][1] + s3 * sum[2][1];
  u.uz = s1 * sum[0][2] + s2 * sum[1][2] + s3 * sum[2][2];
  return u;
}

}  // namespace scarp
