"""Error measures of data/METRICS.md.

NRMSD (section 2), the maximum-amplitude error MAX (section 3) and the runup error E_R (section 4).
All return fractions (multiply by 100 for %). Reference points where either value is NaN are dropped.
"""
import numpy as np


def interp_no_extrap(t_model, m, t_ref):
    """Model series interpolated linearly to the reference times; NaN outside the model's time range
    and next to dry (NaN) model samples (METRICS.md 1: interpolate, do not extrapolate)."""
    t_model = np.asarray(t_model, np.float64)
    m = np.asarray(m, np.float64)
    t_ref = np.asarray(t_ref, np.float64)
    out = np.full(t_ref.size, np.nan)
    inside = (t_ref >= t_model[0]) & (t_ref <= t_model[-1])
    k = np.clip(np.searchsorted(t_model, t_ref[inside], side="right") - 1, 0, t_model.size - 2)
    w = (t_ref[inside] - t_model[k]) / (t_model[k + 1] - t_model[k])
    a, b = m[k], m[k + 1]
    v = a * (1 - w) + b * w
    v[w == 0] = a[w == 0]
    out[inside] = v
    return out


def _pairs(m, o):
    m = np.asarray(m, np.float64)
    o = np.asarray(o, np.float64)
    ok = np.isfinite(m) & np.isfinite(o)
    return m[ok], o[ok]


def nrmsd(m, o):
    """sqrt(mean (m - o)^2) / (max o - min o)."""
    m, o = _pairs(m, o)
    if o.size == 0:
        return np.nan
    return float(np.sqrt(np.mean((m - o) ** 2)) / (o.max() - o.min()))


def nrmsd_max(m, o):
    """sqrt(mean (m - o)^2) / max |o| (the alternative normaliser, for comparison with Cliffs)."""
    m, o = _pairs(m, o)
    if o.size == 0:
        return np.nan
    return float(np.sqrt(np.mean((m - o) ** 2)) / np.max(np.abs(o)))


def max_error(m, o):
    """(max m - max o) / max o, each maximum over the window (signed)."""
    m = np.asarray(m, np.float64)
    o = np.asarray(o, np.float64)
    return float((np.nanmax(m) - np.nanmax(o)) / np.nanmax(o))


def runup_error(r_model, r_ref):
    """(R_model - R_ref) / R_ref (signed)."""
    return float((r_model - r_ref) / r_ref)


def series_errors(t_model, m, t_ref, o, window):
    """NRMSD, NRMSD_max and MAX of a model series against a reference series on the reference
    times within window = (t0, t1). Returns a dict (fractions)."""
    t_ref = np.asarray(t_ref, np.float64)
    sel = (t_ref >= window[0]) & (t_ref <= window[1])
    mi = interp_no_extrap(t_model, m, t_ref[sel])
    oi = np.asarray(o, np.float64)[sel]
    mp, op = _pairs(mi, oi)
    return dict(nrmsd=nrmsd(mi, oi), nrmsd_max=nrmsd_max(mi, oi),
                max=float((mp.max() - op.max()) / op.max()) if op.size else np.nan,
                n=int(op.size), model_max=float(mp.max()) if mp.size else np.nan,
                ref_max=float(op.max()) if op.size else np.nan)


def field_runup_error(r_model, r_obs_lo, r_obs_hi=None):
    """e_k for a field point; for a range a-b the error is 0 inside it and measured against the nearer
    end outside it (METRICS.md 4, BP9)."""
    if r_obs_hi is None or r_obs_hi == r_obs_lo:
        return (r_model - r_obs_lo) / r_obs_lo
    lo, hi = min(r_obs_lo, r_obs_hi), max(r_obs_lo, r_obs_hi)
    if lo <= r_model <= hi:
        return 0.0
    ref = lo if r_model < lo else hi
    return (r_model - ref) / ref


def field_nrmsd(r_model, r_obs_lo, r_obs_hi):
    """NRMSD (section 2) of field runup over survey points, and NRMSD_max: the deviation of a point is its e_k's
    numerator (0 inside an observed range a-b, else the distance to the nearer end; METRICS.md 4) and the
    normaliser is the range (max - min) of the observations, or their maximum. Returns (nrmsd, nrmsd_max)."""
    m = np.asarray(r_model, np.float64)
    lo = np.asarray(r_obs_lo, np.float64)
    hi = np.asarray(r_obs_hi, np.float64)
    if m.size == 0:
        return np.nan, np.nan
    rms = float(np.sqrt(np.mean((m - np.clip(m, lo, hi)) ** 2)))
    return rms / float(hi.max() - lo.min()), rms / float(hi.max())
