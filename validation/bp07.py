"""BP7 Monai valley: run and analysis."""
import json
import os

import numpy as np

import cliffs_io as cio
import metrics as M
import plotting as P
import prepare_bp07 as prep

GAUGE_WINDOW = (0.0, 25.0)    # METRICS.md 6: the first wave
RUNUP_THRESHOLD = 0.10        # 10% of the observed mean (suggested lab criterion)
CLIFFS_RUNUP = 0.086


def run(scarp, workdir, reduced=False, gauges=(5, 7, 9), log=print, threads=None):
    cdir = os.path.join(workdir, "case")
    rdir = os.path.join(workdir, "run")
    desc = prep.prepare(cdir, reduced=reduced, gauges=gauges)
    walls = {"monai": cio.run_cliffs(scarp, os.path.join(rdir, "monai"), cdir, "incident", "0",
                                     os.path.join(cdir, "monai_params.txt"), log=log, threads=threads)}
    with open(os.path.join(rdir, "timing.json"), "w") as f:
        json.dump(walls, f)
    desc["wall_s"] = walls
    return desc


def analyze(workdir, figdir, reduced=False):
    cdir = os.path.join(workdir, "case")
    rdir = os.path.join(workdir, "run")
    desc = json.load(open(os.path.join(cdir, "case.json")))
    tag = "bp07" + ("_smoke" if reduced else "")
    res = dict(desc=desc, figures=[])
    G = cio.read_gauges(os.path.join(rdir, "monai_gages.nc"))
    t_lab, g_lab, off = prep.read_lab_gauges()
    gres, series = {}, {}
    for g, ent in desc["gauges"].items():
        m = cio.combine_wet([G["eta"][:, k] for k, _ in ent], [w for _, w in ent])
        o = g_lab[int(g)] - off[int(g)]
        gres[g] = M.series_errors(G["time"], m, t_lab, o, GAUGE_WINDOW)
        # timing of the main crest
        sel = (t_lab <= GAUGE_WINDOW[1])
        gres[g]["t_peak_lab"] = float(t_lab[sel][np.argmax(o[sel])])
        selm = G["time"] <= GAUGE_WINDOW[1]
        mm = np.where(np.isfinite(m[selm]), m[selm], -np.inf)
        gres[g]["t_peak_model"] = float(G["time"][selm][np.argmax(mm)])
        series[g] = (G["time"], m, t_lab, o)
    res["gauges"] = gres
    res["offsets"] = off
    x, y, maxe, _ = cio.read_maxwave(os.path.join(rdir, "monai_maxwave.nc"))
    _, _, dep = cio.read_grid(os.path.join(cdir, "monai.nc"))
    X, Y = np.meshgrid(x, y)
    v = prep.VALLEY
    box = (X >= v["x"][0]) & (X <= v["x"][1]) & (Y >= v["y"][0]) & (Y <= v["y"][1])
    fl = box & np.isfinite(maxe) & (dep < 0)
    r_ground = float((-dep[fl]).max()) if fl.any() else 0.0
    r_maxe = float(maxe[fl].max()) if fl.any() else 0.0
    jj, ii = np.unravel_index(np.argmax(np.where(fl, -dep, -np.inf)), dep.shape)
    res["runup"] = dict(model=r_ground, model_maxe=r_maxe, obs=prep.R_OBS, err=M.runup_error(r_ground, prep.R_OBS),
                        err_maxe=M.runup_error(r_maxe, prep.R_OBS), at=(float(x[ii]), float(y[jj])))
    others = []
    for (px, py, r, lo, hi) in prep.read_obs_runup()[1:]:
        near = (np.hypot(X - px, Y - py) <= 0.05) & np.isfinite(maxe) & (dep < 0)
        rm = float((-dep[near]).max()) if near.any() else 0.0
        others.append(dict(x=px, y=py, obs=r, model=rm, err=M.runup_error(rm, r)))
    res["runup_other"] = others
    res["figures"].append(P.bp07_gauges(figdir, tag, series, GAUGE_WINDOW))
    res["figures"].append(P.bp07_inundation(figdir, tag, x, y, maxe, dep, prep.read_obs_runup(), v))
    sh = cio.Screens(os.path.join(rdir, "monai_sea_h.nc"))
    res["figures"].append(P.bp07_snapshots(figdir, tag, sh, dep, [15.0, 15.5, 16.0, 16.5, 17.0]))
    sh.close()
    return res


def rows(res):
    pc = lambda v: f"{100 * v:+.1f}%"          # noqa: E731
    pa = lambda v: f"{100 * v:.1f}%"           # noqa: E731
    r = res["runup"]
    out = [("BP7", f"max runup in the valley (model {100 * r['model']:.2f} cm, lab {100 * r['obs']:.2f} cm)",
            pc(r["err"]), "|E_R| <= 10%", "PASS" if abs(r["err"]) <= RUNUP_THRESHOLD else "FAIL",
            f"{100 * CLIFFS_RUNUP:.1f} cm ({pc(M.runup_error(CLIFFS_RUNUP, r['obs']))})")]
    for g, gr in res["gauges"].items():
        out.append(("BP7", f"gauge {g}, 0-25 s: NRMSD (range / max|o|), MAX; crest time model/lab",
                    f"{pa(gr['nrmsd'])} / {pa(gr['nrmsd_max'])}, {pc(gr['max'])}; "
                    f"{gr['t_peak_model']:.2f}/{gr['t_peak_lab']:.2f} s", "reported", "—", "—"))
    for o in res.get("runup_other", []):
        out.append(("BP7", f"runup near ({o['x']:.4f}, {o['y']:.4f}) m (model {100 * o['model']:.2f} cm, "
                    f"lab {100 * o['obs']:.2f} cm, within 5 cm)", pc(o["err"]), "reported", "—", "—"))
    return out
