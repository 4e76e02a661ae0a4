// okada.cpp — Okada's (1985) surface displacement of a rectangular dislocation (okada.hpp). Equation numbers are
// those of the paper. The displacement is Chinnery's sum f(xi, eta)|| = f(x', p) - f(x', p - W) - f(x' - L, p)
// + f(x' - L, p - W) over the four corners of the fault (x' = x + L/2: the fault spans x' in [0, L]).
#include "okada.hpp"

#include <cmath>

namespace scarp {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Below this |cos(dip)| the fault is vertical (eq. 29): only a dip that is 90 degrees to the rounding of double
// (cos(pi/2) = 6.1e-17 in double). Okada's DC3D takes the vertical forms below 1e-6, which moves the displacement
// by O(cos(dip)) ~ 1e-6 relative; scarp does not need to: steep_i_terms stays accurate down to cos(dip) = 0.
constexpr double kVerticalCos = 1e-14;
// Below this cos(dip) the I terms are taken from steep_i_terms: eq. (28) divides by cos(dip) twice (I1 and I3 hold
// sin/cos times I5 and I4), so its terms grow as 1/cos^2 and cancel in Chinnery's sum, losing ~eps/cos^2 (1e-4 at
// 89.9999 deg). At and above 0.1 (dips below 84.3 deg) eq. (28) as printed loses at most ~1e-14.
constexpr double kSteepCos = 0.1;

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
  double r_eta = 0;       // R + eta (0 on the singular line)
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
  c.r_eta = r_eta > 0 ? r_eta : 0.0;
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

// (ln(1 + a) - a) / a^2 (-> -1/2 at a = 0), without the cancellation of its direct form for small a.
double log1p_rest(double a) {
  if (std::fabs(a) > 0.1) return (std::log1p(a) - a) / (a * a);
  double sum = 0, power = 1;  // the series -1/2 + a/3 - a^2/4 + ... to a^21 (< 1e-21)
  for (int k = 2; k < 24; ++k, power *= a) sum += (k % 2 ? power : -power) / k;
  return sum;
}

// (atan(t) - t) / t^3 (-> -1/3 at t = 0), likewise.
double atan_rest(double t) {
  if (std::fabs(t) > 0.3) return (std::atan(t) - t) / (t * t * t);
  double sum = 0, power = 1;  // the series -1/3 + t^2/5 - t^4/7 + ... to t^36 (< 1e-18)
  for (int k = 1; k < 20; ++k, power *= t * t) sum += (k % 2 ? -power : power) / (2 * k + 1);
  return sum;
}

// The I terms of eq. (28) for a steep fault (0 < cos(dip) < kSteepCos, R + eta > 0), rewritten so that nothing is
// divided by cos(dip) (c, s below). They are the printed ones up to a function of xi and q alone at each corner,
// which cancels exactly in Chinnery's sum (the two corners of one xi share it):
//  - I4 = m/c [ln(R + d~) - s ln(R + eta)]: with R + d~ = (R + eta)(1 + c b), b = -(q + eta c/(1 + s)) / (R + eta)
//    (d~ - eta = -c (q + eta c/(1 + s)), as 1 - s = c^2/(1 + s)), I4 = m [b + c b^2 rest(c b) + c ln(R + eta)/(1 + s)]
//    with rest(a) = (ln(1 + a) - a)/a^2; likewise I3, whose two O(1/c) parts cancel analytically.
//  - I5 = (2m/c) atan(N / D), N = eta (X + q c) + X (R + X) s, D = xi (R + X) c, is sign(xi) m pi/c - (2m/c)
//    atan2(D, N): the first part is dropped (a function of xi). With t = D/N and N > 0, atan(t)/c = (D/N)/c (1 + t^2
//    rest(t)), rest(t) = (atan t - t)/t^3, and I1 = -m xi/(c (R + d~)) - s/c I5 less the function m xi/(c X) is
//    -m xi Q / (N X (R + d~)) + 2 m s c xi^3 (R + X)^3 rest(t) / N^3, with Q = q [eta (R + eta s) + s X (X + R)]
//    + eta c (xi^2 + X R) (the numerator of 1/(R + d~) + 1/X - 2 s (R + X)/N, divided by its factor c).
//    Where N <= 0 (within ~c|eta| of the singular point xi = q = 0) the shifted forms are taken as they are.
ITerms steep_i_terms(const Corner& c, const DipGeometry& g) {
  const double m = g.m, s = g.sd, cd = g.cd, one_s = 1.0 + s;
  const double b = -(c.q + c.eta * cd / one_s) / c.r_eta;
  const double a = cd * b, rest = log1p_rest(a);
  ITerms t;
  t.i4 = m * (b + cd * b * b * rest + cd / one_s * c.ln_r_eta);
  t.i3 = m * ((c.eta / one_s + s * b * b * c.r_eta) / (c.r_eta * (1 + a)) + s * b * b * rest - c.ln_r_eta / one_s);
  if (c.xi == 0) return t;  // I5 = 0 (Okada's singular case), and so I1
  // R s + eta and R + eta s without cancellation where eta < 0 (R + eta is c.r_eta, R - R s = R c^2/(1 + s)).
  const double cc = cd * cd / one_s;
  const double rs_eta = c.eta >= 0 ? c.r * s + c.eta : c.r_eta - c.r * cc;
  const double r_eta_s = c.eta >= 0 ? c.r + c.eta * s : c.r_eta - c.eta * cc;
  const double n = c.x * (rs_eta + c.x * s) + c.eta * c.q * cd;
  const double d = c.xi * (c.r + c.x) * cd;
  if (n > 0) {
    const double tt = d / n, rest_t = atan_rest(tt), rx = c.r + c.x;
    t.i5 = -2.0 * m * c.xi * rx / n * (1 + tt * tt * rest_t);
    const double q_num = c.q * (c.eta * r_eta_s + s * c.x * rx) + c.eta * cd * (c.xi * c.xi + c.x * c.r);
    t.i1 = -m * c.xi * q_num / (n * c.x * c.r_dt) + 2.0 * m * s * cd * std::pow(c.xi * rx / n, 3) * rest_t;
  } else {
    t.i5 = -2.0 * m / cd * std::atan2(d, n);
    t.i1 = -m / cd * (c.xi / c.r_dt + c.xi / c.x) - s / cd * t.i5;
  }
  return t;
}

// The I terms of eq. (28), or of eq. (29) for a vertical fault (cos(dip) = 0).
ITerms i_terms(const Corner& c, const DipGeometry& g) {
  ITerms t;
  const double m = g.m;
  if (g.cd != 0 && g.cd < kSteepCos && c.r_eta > 0) {
    t = steep_i_terms(c, g);
  } else if (g.cd != 0) {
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
