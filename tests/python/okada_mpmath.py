"""Okada's (1985) surface displacement of a rectangular dislocation evaluated with mpmath at 50 significant digits:
the reference of tests/python/test_okada_dc3d.py, written from the paper (BSSA 75(4), eqs. 25-30) independently of
host/core/okada.cpp. At 50 digits the textbook formulas can be used as printed: the cancellations that cost double
precision its digits (the four corners of Chinnery's sum far away, the 1/cos(dip) of the I terms near vertical)
cost at most ~20 digits here, leaving far more than the 1e-9 the test asks for.

Frame (scarp's tests/tools/okada_points): x along strike with the fault spanning x in [-L/2, L/2], y horizontal
and perpendicular, z up; the bottom edge at depth d under y = 0; U1 strike-slip, U2 dip-slip, U3 opening.
The singular cases take Okada's prescriptions, decided on the exact (not rounded) values: q = 0 -> the arctangent
term is 0; xi = 0 -> I5 = 0; R + eta = 0 -> 1/(R + eta) terms are 0 and ln(R + eta) is -ln(R - eta); R + xi = 0
-> 1/(R + xi) terms are 0.
"""
import mpmath

DIGITS = 50


def _corner(xi, eta, q, sd, cd, m):
    """The brackets of eqs. (25)-(27) at one corner: ((ss_x, ss_y, ss_z), (ds_x, ...), (tf_x, ...))."""
    mp = mpmath.mp
    R = mp.sqrt(xi * xi + eta * eta + q * q)
    if R == 0:
        return [[mp.mpf(0)] * 3 for _ in range(3)]
    yt = eta * cd + q * sd
    dt = eta * sd - q * cd
    X = mp.sqrt(xi * xi + q * q)
    theta = mp.atan(xi * eta / (q * R)) if q != 0 else mp.mpf(0)
    if R + eta != 0:
        ln_re, inv_re = mp.log(R + eta), 1 / (R + eta)
    else:
        ln_re, inv_re = -mp.log(R - eta), mp.mpf(0)
    inv_rx = 1 / (R + xi) if R + xi != 0 else mp.mpf(0)
    rd = R + dt
    if cd != 0:  # eq. (28)
        i5 = m * 2 / cd * mp.atan((eta * (X + q * cd) + X * (R + X) * sd) / (xi * (R + X) * cd)) if xi != 0 else 0
        i4 = m / cd * (mp.log(rd) - sd * ln_re)
        i3 = m * (yt / (cd * rd) - ln_re) + sd / cd * i4
        i1 = m * (-xi / (cd * rd)) - sd / cd * i5
    else:  # eq. (29), cos(dip) = 0
        i1 = -m / 2 * xi * q / rd ** 2
        i3 = m / 2 * (eta / rd + yt * q / rd ** 2 - ln_re)
        i4 = -m * q / rd
        i5 = -m * xi * sd / rd
    i2 = m * (-ln_re) - i3
    qre = q / R * inv_re
    qrx = q / R * inv_rx
    ss = [xi * qre + theta + i1 * sd, yt * qre + q * cd * inv_re + i2 * sd, dt * qre + q * sd * inv_re + i4 * sd]
    ds = [q / R - i3 * sd * cd, yt * qrx + cd * theta - i1 * sd * cd, dt * qrx + sd * theta - i5 * sd * cd]
    tf = [q * qre - i3 * sd * sd, -dt * qrx - sd * (xi * qre - theta) - i1 * sd * sd,
          yt * qrx + cd * (xi * qre - theta) - i5 * sd * sd]
    return [ss, ds, tf]


def displacement(L, W, d, dip_deg, u1, u2, u3, nu, x, y):
    """(ux, uy, uz) as floats (each the nearest double of the 50-digit value); the inputs are taken as exact."""
    with mpmath.workdps(DIGITS):
        mp = mpmath.mp
        L, W, d, x, y = (mp.mpf(v) for v in (L, W, d, x, y))
        dip_deg = mp.mpf(dip_deg)
        if dip_deg == 90:
            sd, cd = mp.mpf(1), mp.mpf(0)
        else:
            sd, cd = mp.sin(dip_deg * mp.pi / 180), mp.cos(dip_deg * mp.pi / 180)
        m = 1 - 2 * mp.mpf(nu)  # mu / (lambda + mu)
        p = y * cd + d * sd  # eq. (30)
        q = y * sd - d * cd
        x0 = x + L / 2
        total = [[mp.mpf(0)] * 3 for _ in range(3)]
        for xi, eta, sign in ((x0, p, 1), (x0, p - W, -1), (x0 - L, p, -1), (x0 - L, p - W, 1)):  # Chinnery
            c = _corner(xi, eta, q, sd, cd, m)
            for k in range(3):
                for j in range(3):
                    total[k][j] += sign * c[k][j]
        s = (-mp.mpf(u1) / (2 * mp.pi), -mp.mpf(u2) / (2 * mp.pi), mp.mpf(u3) / (2 * mp.pi))
        return tuple(float(sum(s[k] * total[k][j] for k in range(3))) for j in range(3))


# Okada's (1985) Table 2 check values (his frame: the fault spans x in [0, L]): (x, y, d, dip, L, W), then per
# dislocation (U1, U2, U3) the published (ux, uy, uz), 4 significant digits.
OKADA_TABLE2 = [
    ((2.0, 3.0, 4.0, 70.0, 3.0, 2.0), {(1, 0, 0): (-8.689e-3, -4.298e-3, -2.747e-3),
                                       (0, 1, 0): (-4.682e-3, -3.527e-2, -3.564e-2),
                                       (0, 0, 1): (-2.660e-4, +1.056e-2, +3.214e-3)}),
    ((0.0, 0.0, 4.0, 90.0, 3.0, 2.0), {(1, 0, 0): (0.0, +5.253e-3, 0.0),
                                       (0, 1, 0): (0.0, 0.0, 0.0),
                                       (0, 0, 1): (+1.223e-2, 0.0, -1.606e-2)}),
    ((0.0, 0.0, 6.0, 90.0, 3.0, 2.0), {(-1, 0, 0): (0.0, -1.303e-3, 0.0),
                                       (0, 1, 0): (0.0, 0.0, 0.0),
                                       (0, 0, 1): (+3.507e-3, 0.0, -7.740e-3)}),
]


def table2_worst():
    """The largest difference from Okada's published values, in units of their last digit (<= 0.5 + rounding)."""
    worst = 0.0
    for (x, y, d, dip, L, W), cases in OKADA_TABLE2:
        for (u1, u2, u3), expected in cases.items():
            got = displacement(L, W, d, dip, u1, u2, u3, 0.25, x - L / 2, y)
            for g, e in zip(got, expected):
                unit = 10.0 ** (mpmath.floor(mpmath.log10(abs(e))) - 3) if e != 0 else 1e-6
                worst = max(worst, abs(g - e) / float(unit))
    return worst


if __name__ == "__main__":
    print(f"Okada's Table 2: worst difference {table2_worst():.2f} units of the last published digit")
