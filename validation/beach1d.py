"""BP1 (analytic beach), BP4 (lab beach) and the dam break, from the runs the regression tests make.

The regression tests (tests/regression/bp01_analytic_beach.cpp, bp04_lab_beach.cpp, dam_break.cpp) run the
solver on these benchmarks and assert their errors. With SCARP_VALIDATION_EXPORT set to a directory they also
write the series they compare and the figures they assert (tests/support/metrics.hpp, export_columns and
export_values); `run` runs them so, `analyze` reads the files, recomputes each NRMSD and MAX with metrics.py
as a check of the export (they must agree), plots the comparisons and makes the report rows.
"""
import csv
import json
import os
import subprocess
import time as _time

import numpy as np

import metrics as M
import plotting as P

# (test executable, gtest filter): the tests whose runs the report shows
TESTS = [("regression_bp01_analytic_beach", "Bp1AnalyticBeach.ProfilesGaugesRunup_H0190"),
         ("regression_bp04_lab_beach", "Bp4LabBeach.NonBreaking_H0185:Bp4LabBeach.Breaking_H030_Runup"),
         ("regression_dam_break", "DamBreak.*")]
BP1_TIMES = (35, 40, 45, 50, 55, 60, 65, 70)                       # t/tau of the NTHMP profiles
BP4_TIMES = {"0185": (30, 40, 50, 60, 70), "30": (15, 20, 25, 30)}  # t/T of the lab profiles
BP1_RUNUP_LAW = 0.0890          # R/d at H/d = 0.019 (METRICS.md 4)
# Cliffs' reported figures (METRICS.md, "Cliffs reference values"): N.St.D. / max
CLIFFS = dict(bp01_profiles=(0.03, 0.02), bp01_gauge_025=(0.02, 0.01), bp01_gauge_995=(0.03, 0.02),
              bp01_runup=0.087, bp04=(0.06, 0.04), bp04_runup=0.077)
LEVEL = dict(bp01=0.05, bp04=0.10)   # METRICS.md 6


def run(tests_dir, workdir, log=print, threads=None):
    """Runs the TESTS with the export on; returns {test: wall time (s)}. Raises if a test fails."""
    out = os.path.join(workdir, "export")
    os.makedirs(out, exist_ok=True)
    env = dict(os.environ, SCARP_VALIDATION_EXPORT=out)
    if threads:
        env["OMP_NUM_THREADS"] = str(threads)
    walls = {}
    for exe, filt in TESTS:
        cmd = [os.path.join(tests_dir, exe), f"--gtest_filter={filt}"]
        t0 = _time.time()
        res = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        walls[exe] = _time.time() - t0
        log(f"  $ SCARP_VALIDATION_EXPORT={out} {' '.join(cmd)}  [wall {walls[exe]:.1f} s]")
        if res.returncode != 0:
            raise RuntimeError(f"{exe} failed ({res.returncode}):\n{res.stdout}")
    with open(os.path.join(workdir, "timing.json"), "w") as f:
        json.dump(walls, f)
    return walls


def _columns(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[k]) for r in rows[1:]]) for k, name in enumerate(rows[0])}


def _values(path):
    with open(path) as f:
        return {r[0]: float(r[1]) for r in list(csv.reader(f))[1:]}


def _compare(series, ref_key, figures, tag):
    """Errors of one exported comparison, the NRMSD and MAX recomputed here and checked against the test's."""
    keys = list(series)
    model, ref = series["model"], series[ref_key]
    e = dict(n=int(figures[tag + "n"]), nrmsd=figures[tag + "nrmsd"], nrmsd_max=figures[tag + "nrmsd_max"],
             max=figures[tag + "max_err"], x=series[keys[0]], model=model, ref=ref)
    m, o = M._pairs(model, ref)
    mine = (M.nrmsd(model, ref), (m.max() - o.max()) / o.max(), m.size)
    if not (np.isclose(mine[0], e["nrmsd"], rtol=1e-9) and np.isclose(mine[1], e["max"], rtol=1e-9, atol=1e-15)
            and mine[2] == e["n"]):
        raise RuntimeError(f"{tag}: the exported series give NRMSD {mine[0]}, MAX {mine[1]}, n {mine[2]}; the "
                           f"test reported {e['nrmsd']}, {e['max']}, {e['n']}")
    return e


def analyze(workdir, figdir):
    ex = os.path.join(workdir, "export")
    res = dict(figures=[])
    f1 = _values(os.path.join(ex, "bp01_figures.csv"))
    bp1 = dict(figs=f1, profiles={t: _compare(_columns(os.path.join(ex, f"bp01_profile_t{t}.csv")), "analytic", f1,
                                              f"profile_t{t}_") for t in BP1_TIMES},
               gauges={x: _compare(_columns(os.path.join(ex, f"bp01_gauge_{x}.csv")), "analytic", f1, f"gauge_{x}_")
                       for x in ("0.25", "9.95")})
    res["bp01"] = bp1
    res["figures"] += [P.bp01_profiles(figdir, bp1["profiles"]), P.bp01_gauges(figdir, bp1["gauges"])]
    for case in BP4_TIMES:
        fig = _values(os.path.join(ex, f"bp04_{case}_figures.csv"))
        fig.update(_values(os.path.join(ex, f"bp04_{case}_lab.csv")))
        prof = {t: _compare(_columns(os.path.join(ex, f"bp04_{case}_profile_t{t}.csv")), "lab", fig, f"profile_t{t}_")
                for t in BP4_TIMES[case]}
        res[f"bp04_{case}"] = dict(figs=fig, profiles=prof)
        res["figures"].append(P.bp04_profiles(figdir, case, prof))
    res["dambreak"] = {k: dict(figs=_values(os.path.join(ex, f"dambreak_{k}_figures.csv")),
                               profile=_columns(os.path.join(ex, f"dambreak_{k}.csv"))) for k in ("ritter", "stoker")}
    res["figures"].append(P.dambreak(figdir, res["dambreak"]))
    return res


def _pa(v):
    return f"{100 * v:.1f}%"


def _pc(v):
    return f"{100 * v:+.1f}%"


def _pf(ok):
    return "PASS" if ok else "FAIL"


def _profile_rows(name, prof, level, unit):
    out = []
    for t, e in prof.items():
        ok = e["nrmsd"] <= level and abs(e["max"]) <= level if level else None
        out.append((name, f"profile t/{unit} = {t}: NRMSD (range / max|o|), MAX ({e['n']} points)",
                    f"{_pa(e['nrmsd'])} / {_pa(e['nrmsd_max'])}, {_pc(e['max'])}",
                    f"<= {_pa(level)} each" if level else "reported", _pf(ok) if level else "—", "—"))
    return out


def _mean_row(name, prof, cliffs, what):
    """The form of Cliffs' figure: the mean over the profiles (PASS/FAIL is per profile, the rows below)."""
    nr = float(np.mean([e["nrmsd"] for e in prof.values()]))
    mx = float(np.mean([abs(e["max"]) for e in prof.values()]))
    worst = max(prof.items(), key=lambda kv: kv[1]["nrmsd"])
    return (name, f"{what}: mean NRMSD, mean |MAX| (worst NRMSD: t = {worst[0]}, {_pa(worst[1]['nrmsd'])})",
            f"{_pa(nr)}, {_pa(mx)}", "reported (per profile below)", "—", cliffs)


def rows(res):
    """Report rows (problem, quantity, model error, threshold, PASS/FAIL, Cliffs)."""
    b1 = res["bp01"]
    f1 = b1["figs"]
    lv = LEVEL["bp01"]
    out = [_mean_row("BP1", b1["profiles"], "{} / {}".format(*map(_pa, CLIFFS["bp01_profiles"])),
                     "profiles t/tau = 35-70")]
    out += _profile_rows("BP1", b1["profiles"], lv, "tau")
    for x, key in (("0.25", "bp01_gauge_025"), ("9.95", "bp01_gauge_995")):
        e = b1["gauges"][x]
        out.append(("BP1", f"gauge x/d = {x}, t/tau <= 120: NRMSD (range / max|o|), MAX ({e['n']} samples)",
                    f"{_pa(e['nrmsd'])} / {_pa(e['nrmsd_max'])}, {_pc(e['max'])}", f"<= {_pa(lv)} each",
                    _pf(e["nrmsd"] <= lv and abs(e["max"]) <= lv),
                    f"{_pa(CLIFFS[key][0])} / {_pa(CLIFFS[key][1])}"))
    er = M.runup_error(f1["runup_maxe"], BP1_RUNUP_LAW)
    out.append(("BP1", f"max runup (MaxE at the highest ever-wet node; model {f1['runup_maxe']:.4f} d, runup law "
                f"{BP1_RUNUP_LAW} d at H/d = 0.019)", _pc(er), f"|E_R| <= {_pa(lv)}", _pf(abs(er) <= lv),
                f"R = {CLIFFS['bp01_runup']} d (H/d = 0.0185)"))
    out.append(("BP1", "dry period at x/d = 0.25 (model; analytic 66.7-81.8)",
                f"t/tau {f1['dry_from_t_over_tau']:.1f}-{f1['dry_to_t_over_tau']:.1f}", "reported", "—", "—"))
    for case, hd in (("0185", "0.0185"), ("30", "0.3")):
        b = res[f"bp04_{case}"]
        f = b["figs"]
        lv4 = LEVEL["bp04"] if case == "0185" else None
        window = "30-70" if case == "0185" else "15-30"
        out.append(_mean_row(f"BP4 H/d = {hd}", b["profiles"], "{} / {} (case not stated)".format(
            *map(_pa, CLIFFS["bp04"])), f"profiles t/T = {window}"))
        out += _profile_rows(f"BP4 H/d = {hd}", b["profiles"], lv4, "T")
        er = M.runup_error(f["runup_maxe"], f["lab_runup"])
        out.append((f"BP4 H/d = {hd}", f"max runup (MaxE at the highest ever-wet node; model {f['runup_maxe']:.4f} d, "
                    f"lab {f['lab_runup']:.4f} d)", _pc(er), f"|E_R| <= {_pa(lv4)}" if lv4 else "reported",
                    _pf(abs(er) <= lv4) if lv4 else "—",
                    f"R = {CLIFFS['bp04_runup']} d" if case == "0185" else "—"))
    r, s = res["dambreak"]["ritter"]["figs"], res["dambreak"]["stoker"]["figs"]
    out.append(("dam break, dry bed (Ritter)", "t = 36 s, dx = 1 m: L1(h) / (h0 x length); h = 0.1 h0 point; "
                "wet front", f"{_pa(r['l1'])}; {_pc(r['at_0.1h0'])}; {_pc(r['front'])}", "reported (test bounds: "
                "1.5%, 9%, 50%)", "—", "—"))
    out.append(("dam break, wet bed (Stoker, h_r / h_0 = 0.2)", "t = 36 s, dx = 1 m: L1(h) / (h0 x length); bore "
                "position; plateau depth; plateau velocity",
                f"{_pa(s['l1'])}; {_pc(s['shock'])}; {_pc(s['plateau_h'] / s['h_m'] - 1)}; "
                f"{_pc(s['plateau_u'] / s['u_m'] - 1)}", "reported (test bounds: 3.6%, 18%, 3.5%, 4.2%)", "—", "—"))
    return out
