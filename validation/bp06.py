"""BP6 conical island: run (outer -> inner, Cliffs' two-stage nesting) and analysis."""
import json
import os

import numpy as np

import cliffs_io as cio
import metrics as M
import plotting as P
import prepare_bp06 as prep

CLIFFS = {  # reported in the brief (data/bp06_conical_island/README.md), fractions
    "A": dict(runup_nrmsd=0.14, runup_max=0.12, gauge_nrmsd=0.08, gauge_max=0.185),
    "B": dict(runup_nrmsd=0.18, runup_max=0.04, gauge_nrmsd=0.08, gauge_max=0.19),
    "C": dict(runup_nrmsd=0.11, runup_max=0.07, gauge_nrmsd=0.075, gauge_max=0.11),
}
GAUGE_WINDOW = (20.0, 40.0)   # METRICS.md 6: first wave and lee collision
SECTOR_HALF_WIDTH = 2.5       # degrees: runup at angle a = max over nodes within a +- 2.5 deg


def run(scarp, workdir, case, reduced=False, log=print, threads=None):
    cdir = os.path.join(workdir, f"case{case}")
    rdir = os.path.join(workdir, f"run{case}")
    desc = prep.prepare(case, cdir, reduced=reduced)
    os.makedirs(rdir, exist_ok=True)
    walls = {}
    walls["outer"] = cio.run_cliffs(scarp, os.path.join(rdir, "outer"), cdir, "solitary", "0",
                                    os.path.join(cdir, "outer_params.txt"), log=log, threads=threads)
    walls["inner"] = cio.run_cliffs(scarp, os.path.join(rdir, "inner"), rdir, "outer", "0",
                                    os.path.join(cdir, "inner_params.txt"), log=log, threads=threads)
    desc["wall_s"] = walls
    with open(os.path.join(rdir, "timing.json"), "w") as f:
        json.dump(walls, f)
    return desc


def runup_by_angle(x, y, dep, maxe, angles, half=SECTOR_HALF_WIDTH):
    """Per angle: highest flooded ground (-dep over nodes with MaxE defined and dep < 0) within the
    sector, and the highest MaxE there (the water-level estimate)."""
    X, Y = np.meshgrid(x, y)
    th = np.degrees(np.arctan2(X - prep.XC, -(Y - prep.YC))) % 360.0
    land_wet = np.isfinite(maxe) & (dep < 0)
    rg, rm = [], []
    for a in angles:
        s = (np.abs((th - a + 180.0) % 360.0 - 180.0) <= half) & land_wet
        rg.append(float((-dep[s]).max()) if s.any() else 0.0)
        rm.append(float(maxe[s].max()) if s.any() else 0.0)
    return np.array(rg), np.array(rm)


def analyze(workdir, case, figdir, reduced=False):
    cdir = os.path.join(workdir, f"case{case}")
    rdir = os.path.join(workdir, f"run{case}")
    desc = json.load(open(os.path.join(cdir, "case.json")))
    tag = f"bp06{case}" + ("_smoke" if reduced else "")
    res = dict(case=case, desc=desc, figures=[])
    # runup
    x, y, maxe, _ = cio.read_maxwave(os.path.join(rdir, "inner_maxwave.nc"))
    _, _, dep = cio.read_grid(os.path.join(cdir, "inner.nc"))
    ang, run_obs = prep.read_runup(case)
    rg, rm = runup_by_angle(x, y, dep, maxe, ang)
    e = (rg - run_obs) / run_obs
    res["runup"] = dict(angles=ang.tolist(), obs=run_obs.tolist(), model=rg.tolist(), model_maxe=rm.tolist(),
                        nrmsd=M.nrmsd(rg, run_obs), nrmsd_max=M.nrmsd_max(rg, run_obs),
                        max_err=M.runup_error(rg.max(), run_obs.max()), mean_abs=float(np.mean(np.abs(e))),
                        max_err_maxe=M.runup_error(rm.max(), run_obs.max()),
                        nrmsd_maxe=M.nrmsd(rm, run_obs), mean_abs_maxe=float(np.mean(np.abs((rm - run_obs) / run_obs))),
                        model_max=float(rg.max()), obs_max=float(run_obs.max()))
    # gauges
    t_lab, s_lab, off = prep.read_ts(case)
    Gi = cio.read_gauges(os.path.join(rdir, "inner_gages.nc"))
    Go = cio.read_gauges(os.path.join(rdir, "outer_gages.nc"))
    gres, series = {}, {}
    for g, ent in desc["inner_gauges"].items():
        m = cio.combine_wet([Gi["eta"][:, k] for k, _ in ent], [w for _, w in ent])
        o = s_lab["g" + g] - off["g" + g]
        gres[g] = M.series_errors(Gi["time"], m, t_lab, o, GAUGE_WINDOW)
        series[g] = (Gi["time"], m, o)
    for g, k in desc["outer_gauges"].items():
        m = Go["eta"][:, k]
        o = s_lab["g" + g] - off["g" + g]
        gres[g] = M.series_errors(Go["time"], m, t_lab, o, GAUGE_WINDOW)
        series[g] = (Go["time"], m, o)
    res["gauges"] = gres
    res["offsets"] = off
    main4 = ["6", "9", "16", "22"]
    res["gauge_mean_nrmsd"] = float(np.mean([gres[g]["nrmsd"] for g in main4]))
    res["gauge_mean_nrmsd_max"] = float(np.mean([gres[g]["nrmsd_max"] for g in main4]))
    res["gauge_mean_absmax"] = float(np.mean([abs(gres[g]["max"]) for g in main4]))
    # figures
    res["figures"].append(P.bp06_runup(figdir, tag, case, ang, run_obs, rg, rm))
    res["figures"].append(P.bp06_gauges(figdir, tag, case, t_lab, series, GAUGE_WINDOW))
    sh = cio.Screens(os.path.join(rdir, "inner_sea_h.nc"))
    res["figures"].append(P.bp06_snapshots(figdir, tag, case, sh, dep, desc["t_g"]))
    sh.close()
    res["figures"].append(P.bp06_maxwave(figdir, tag, case, x, y, maxe, dep))
    return res


def rows(res):
    """Report rows: (problem, quantity, model, threshold, status, cliffs)."""
    c = res["case"]
    cl = CLIFFS[c]
    r = res["runup"]
    pc = lambda v: f"{100 * v:+.1f}%"          # noqa: E731
    pa = lambda v: f"{100 * v:.1f}%"           # noqa: E731
    out = [
        (f"BP6 {c}", f"max runup (model {100 * r['model_max']:.2f} cm, lab {100 * r['obs_max']:.2f} cm)",
         pc(r["max_err"]), "|E_R| <= 20%", "PASS" if abs(r["max_err"]) <= 0.20 else "FAIL", pa(cl["runup_max"])),
        (f"BP6 {c}", "runup around the island, mean |e| over 24 angles", pa(r["mean_abs"]), "<= 20%",
         "PASS" if r["mean_abs"] <= 0.20 else "FAIL", "—"),
        (f"BP6 {c}", "runup around the island, NRMSD (range / max|o|)",
         f"{pa(r['nrmsd'])} / {pa(r['nrmsd_max'])}", "reported", "—", pa(cl["runup_nrmsd"])),
    ]
    for g in ("6", "9", "16", "22"):
        gr = res["gauges"][g]
        out.append((f"BP6 {c}", f"gauge {g}, 20-40 s: NRMSD (range / max|o|), MAX",
                    f"{pa(gr['nrmsd'])} / {pa(gr['nrmsd_max'])}, {pc(gr['max'])}", "reported", "—", "—"))
    out.append((f"BP6 {c}", "gauges 6, 9, 16, 22: mean NRMSD (range / max|o|), mean |MAX|",
                f"{pa(res['gauge_mean_nrmsd'])} / {pa(res['gauge_mean_nrmsd_max'])}, {pa(res['gauge_mean_absmax'])}",
                "reported", "—", f"{pa(cl['gauge_nrmsd'])}, {pa(cl['gauge_max'])}"))
    g14 = [res["gauges"][g] for g in ("1", "2", "3", "4")]
    out.append((f"BP6 {c}", "incident gauges 1-4 (forcing check): mean NRMSD, mean MAX",
                f"{pa(np.mean([g['nrmsd'] for g in g14]))}, {pc(np.mean([g['max'] for g in g14]))}",
                "reported", "—", "—"))
    return out
