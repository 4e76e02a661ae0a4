#!/usr/bin/python3
"""NTHMP validation suite for scarp: every benchmark of the Cliffs benchmarking paper. BP1 (analytic beach),
BP4 (lab beach) and the dam break, BP6 (conical island A, B, C), BP7 (Monai valley), BP9 (Okushiri).

BP1, BP4 and the dam break are the runs of the regression tests (beach1d.py runs them with their export on);
BP6 and BP7 run through `scarp cliffs` (Cliffs' own argument list, parameter files and two-stage nesting);
BP9 runs as one `scarp run cases/bp09.toml` (the whole five-grid tree in one process) and, as a cross-check,
as Cliffs' two-stage chain. Computes the errors of data/METRICS.md and writes a markdown report with PNG
plots.

  full suite:  run_suite.py --scarp build/scarp            -> docs/validation/REPORT.md + PNGs
  smoke test:  run_suite.py --scarp build/scarp --smoke    -> BP6 case C to 40 s + BP7 gauge 7 to 20 s;
                                                            exit status 1 if a threshold fails
Options: --work DIR (run directory, default build-validation/ or build-validation-smoke/),
         --out DIR (report directory, default docs/validation),
         --only 1d,bp06,bp07,bp09,bp09cliffs (1d: BP1, BP4 and the dam break; bp09: the one-command run;
         bp09cliffs: the two-stage Cliffs workflow, its cross-check),
         --tests DIR (the regression test executables, default: the `tests` folder beside --scarp),
         --skip-run (analyse existing outputs in --work), --threads N (OMP_NUM_THREADS).
"""
import argparse
import json
import os
import platform
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, ".."))
sys.path.insert(0, HERE)

import numpy as np  # noqa: E402

import beach1d  # noqa: E402
import bp06  # noqa: E402
import bp07  # noqa: E402
import bp09  # noqa: E402

# Smoke-test thresholds (CI, label regression). BP6 C (5 cm) to 40 s and BP7 gauge 7 to 20 s.
ALL = ("1d", "bp06", "bp07", "bp09", "bp09cliffs")
SMOKE = dict(bp06_max_runup=0.20, bp06_mean_runup=0.20, bp06_gauge_nrmsd=0.15,
             bp07_runup=0.10, bp07_gauge_nrmsd=0.15)


def table(rows):
    out = ["| problem | quantity | model error | threshold | PASS/FAIL | Cliffs (reported) |",
           "|---|---|---|---|---|---|"]
    for r in rows:
        out.append("| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |")
    return "\n".join(out)


def fmt_s(s):
    return f"{s:.0f} s" if s < 120 else f"{s / 60:.1f} min"


class Logger:
    def __init__(self, path):
        self.f = open(path, "a")

    def __call__(self, msg):
        print(msg, flush=True)
        self.f.write(msg + "\n")
        self.f.flush()


def smoke(args):
    work = args.work or os.path.join(ROOT, "build-validation-smoke")
    figs = os.path.join(work, "figures")
    os.makedirs(figs, exist_ok=True)
    log = Logger(os.path.join(work, "smoke.log"))
    failures = []
    t0 = time.time()
    # BP6 case C, inner grid at 5 cm, to t = 40 s
    w6 = os.path.join(work, "bp06")
    if not args.skip_run:
        bp06.run(args.scarp, w6, "C", reduced=True, log=log, threads=args.threads)
    r6 = bp06.analyze(w6, "C", figs, reduced=True)
    ru = r6["runup"]
    checks = [("BP6 C (to 40 s) max runup error", abs(ru["max_err"]), SMOKE["bp06_max_runup"]),
              ("BP6 C (to 40 s) mean |runup error|", ru["mean_abs"], SMOKE["bp06_mean_runup"])]
    for g in ("6", "9", "16", "22"):
        checks.append((f"BP6 C (to 40 s) gauge {g} NRMSD", r6["gauges"][g]["nrmsd"], SMOKE["bp06_gauge_nrmsd"]))
    # BP7, gauge 7 only, to t = 20 s
    w7 = os.path.join(work, "bp07")
    if not args.skip_run:
        cdir = os.path.join(w7, "case")
        import prepare_bp07
        import cliffs_io as cio
        prepare_bp07.prepare(cdir, reduced=True, t_end=20.0, gauges=(7,))
        cio.run_cliffs(args.scarp, os.path.join(w7, "run", "monai"), cdir, "incident", "0",
                       os.path.join(cdir, "monai_params.txt"), log=log, threads=args.threads)
    r7 = bp07.analyze(w7, figs, reduced=True)
    checks.append(("BP7 valley runup error", abs(r7["runup"]["err"]), SMOKE["bp07_runup"]))
    checks.append(("BP7 gauge 7 NRMSD", r7["gauges"]["7"]["nrmsd"], SMOKE["bp07_gauge_nrmsd"]))
    for name, v, lim in checks:
        ok = np.isfinite(v) and v <= lim
        log(f"{'PASS' if ok else 'FAIL'}  {name}: {100 * v:.1f}% (threshold {100 * lim:.0f}%)")
        if not ok:
            failures.append(name)
    log(f"smoke validation: {len(checks) - len(failures)} passed, {len(failures)} failed "
        f"({time.time() - t0:.0f} s)")
    return 1 if failures else 0


def full(args):
    work = args.work or os.path.join(ROOT, "build-validation")
    out = args.out or os.path.join(ROOT, "docs", "validation")
    os.makedirs(work, exist_ok=True)
    os.makedirs(out, exist_ok=True)
    only = set((args.only or ",".join(ALL)).split(","))
    if "bp09cliffs" in only and "bp09" not in only:
        raise SystemExit("run_suite.py: --only: bp09cliffs is the cross-check of bp09; give both")
    if only - set(ALL):
        raise SystemExit(f"run_suite.py: --only: unknown benchmark(s) {', '.join(sorted(only - set(ALL)))}; "
                         f"known: {', '.join(ALL)}")
    log = Logger(os.path.join(work, "suite.log"))
    timing = {}
    results = {}
    t_all = time.time()
    if "1d" in only:
        w = os.path.join(work, "1d")
        if not args.skip_run:
            log("BP1, BP4, dam break (the regression tests' runs)")
            timing["BP1, BP4, dam break"] = beach1d.run(args.tests, w, log=log, threads=args.threads)
        else:
            p = os.path.join(w, "timing.json")
            timing["BP1, BP4, dam break"] = json.load(open(p)) if os.path.exists(p) else {}
        results["1d"] = beach1d.analyze(w, out)
    if "bp06" in only:
        for case in ("A", "B", "C"):
            w = os.path.join(work, "bp06")
            if not args.skip_run:
                log(f"BP6 case {case}")
                d = bp06.run(args.scarp, w, case, log=log, threads=args.threads)
                timing[f"BP6 {case}"] = d["wall_s"]
            else:
                p = os.path.join(w, f"run{case}", "timing.json")
                timing[f"BP6 {case}"] = json.load(open(p)) if os.path.exists(p) else {}
            results[f"bp06{case}"] = bp06.analyze(w, case, out)
    if "bp07" in only:
        w = os.path.join(work, "bp07")
        if not args.skip_run:
            log("BP7")
            d = bp07.run(args.scarp, w, log=log, threads=args.threads)
            timing["BP7"] = d["wall_s"]
        else:
            p = os.path.join(w, "run", "timing.json")
            timing["BP7"] = json.load(open(p)) if os.path.exists(p) else {}
        results["bp07"] = bp07.analyze(w, out)
    # BP9: the one-command run is the benchmark's result; the two-stage Cliffs workflow with Cliffs' own
    # time steps is its cross-check
    for key, label, runner, source, figures in (
            ("bp09", "BP9 (one command)", bp09.run_native, bp09.NativeOutputs, True),
            ("bp09cliffs", "BP9 (two-stage Cliffs workflow)", bp09.run_cliffs, bp09.CliffsOutputs, False)):
        if key not in only:
            continue
        w = os.path.join(work, key)
        if not args.skip_run:
            log(label)
            timing[label] = runner(args.scarp, w, log=log, threads=args.threads)
        else:
            p = os.path.join(w, "timing.json")
            timing[label] = json.load(open(p)) if os.path.exists(p) else {}
        results[key] = bp09.analyze(source(w), out, figures=figures)
    total = time.time() - t_all
    tfile = os.path.join(work, "suite_time.json")
    if args.skip_run:           # report the time of the last full run, not of this re-analysis
        total = json.load(open(tfile))["total_s"] if os.path.exists(tfile) else float("nan")
    elif only == set(ALL):
        with open(tfile, "w") as f:
            json.dump(dict(total_s=total), f)
    write_report(out, results, timing, total, args)
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(dict(timing=timing, results=_jsonable(results)), f, indent=1, default=str)
    log(f"report: {os.path.join(out, 'REPORT.md')} ({total:.0f} s)")
    return 0


def _jsonable(o):
    if isinstance(o, dict):
        return {str(k): _jsonable(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_jsonable(v) for v in o]
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return o


def write_report(out, results, timing, total, args):
    L = []
    L.append("# scarp validation: the benchmarks of the Cliffs paper (NTHMP BP1, BP4, BP6, BP7, BP9; dam break)\n")
    L.append("Generated by `validation/run_suite.py` from the runs of the regression tests (BP1, BP4, dam break: "
             "`tests/regression/bp01_analytic_beach.cpp`, `bp04_lab_beach.cpp`, `dam_break.cpp`, which write the "
             "series they compare when `SCARP_VALIDATION_EXPORT` is set) and the NetCDF outputs of `scarp cliffs` "
             "(BP6, BP7, the BP9 cross-check) and `scarp run` (BP9). Regenerate with\n")
    L.append("```sh\n/usr/bin/python3 validation/run_suite.py --scarp build/scarp\n```\n")
    L.append("(or `ctest --test-dir build -L validation`). Runs go to `build-validation/`; this file, "
             "`results.json`, `bp09_runup_points.csv` and the PNGs to `docs/validation/`. Error measures and "
             "acceptance levels: `data/METRICS.md`. Percentages: NRMSD is normalised by the range of the "
             "reference (METRICS.md 2), the second NRMSD figure by max|reference| (Cliffs' possible "
             "normaliser); MAX is signed (model above reference is +).\n")
    L.append(f"Machine: {platform.node()}, {os.cpu_count()} cores, {platform.platform()}.\n")
    # timing
    L.append("## Run times\n")
    L.append("| run | wall time |\n|---|---|")
    tsum = 0.0
    for k, v in timing.items():
        s = sum(v.values()) if isinstance(v, dict) else 0.0
        tsum += s
        parts = ", ".join(f"{n} {fmt_s(t)}" for n, t in v.items()) if isinstance(v, dict) else ""
        L.append(f"| {k} | {fmt_s(s)} ({parts}) |")
    L.append(f"| all scarp runs | {fmt_s(tsum)} |")
    L.append(f"| whole suite incl. preparation and analysis | {fmt_s(total) if total == total else 'not measured'} |\n")
    L.append("The machine is shared with other developers' builds and tests, and the times depend on that load: "
             "the same BP7 run took 21 s on a quiet machine and 236 s while other jobs ran (2 OpenMP threads on "
             "2 busy cores). The results do not depend on it (outputs are bitwise identical between runs).\n")
    summary = []
    if "1d" in results:
        L.append(beach1d_section(results["1d"], summary))
    if any(k.startswith("bp06") for k in results):
        L.append(bp06_section(results, summary))
    if "bp07" in results:
        L.append(bp07_section(results["bp07"], summary))
    if "bp09" in results:
        L.append(bp09_section(results["bp09"], results.get("bp09cliffs"), summary))
    head = ["## Summary\n", table(summary), ""]
    i = next(k for k, line in enumerate(L) if line.startswith("## Run times"))
    L[i:i] = head
    with open(os.path.join(out, "REPORT.md"), "w") as f:
        f.write("\n".join(L) + "\n")


def _figs(res):
    return "\n".join(f"![{f}]({f})" for f in res["figures"]) + "\n"


def _table_and_figures(L, rows, res, summary):
    """Appends one benchmark's error table and figures to the report lines L; its PASS/FAIL rows go to the
    summary."""
    L.append(table(rows) + "\n")
    summary += [r for r in rows if r[4] in ("PASS", "FAIL")]
    L.append(_figs(res))


def beach1d_section(res, summary):
    f1 = res["bp01"]["figs"]
    st = res["dambreak"]["stoker"]["figs"]
    L = ["## BP1, BP4 and the dam break (1-D, the regression tests' runs)\n"]
    L.append(
        "These are the runs of `tests/regression/bp01_analytic_beach.cpp` (test "
        "`ProfilesGaugesRunup_H0190`), `bp04_lab_beach.cpp` (`NonBreaking_H0185`, `Breaking_H030_Runup`) and "
        "`dam_break.cpp`, which assert the levels below; run with `SCARP_VALIDATION_EXPORT=DIR` they also write "
        "the series they compare (`validation/beach1d.py` checks that its own NRMSD and MAX of those series equal "
        "the tests' figures). BP1: Cliffs' 1:19.85 beach grid `slpbeach1D.nc` (d = 1 m; 1 m node spacing on the "
        "flat, 0.1 m on the slope), dt = 0.03 s, no friction, "
        f"h_min = {1000 * f1['min_flow_depth_m']:.0f} mm, the solitary wave H/d = 0.019 of the NTHMP profiles as "
        "the initial condition; the model is sampled linearly in x and in time, and samples touching a dry node "
        "are dropped (METRICS.md 1). BP4: the same grid with Manning n = 0.015 and h_min = 2 mm; H/d = 0.0185 "
        "from the analytic solitary wave, H/d = 0.3 from Cliffs' initial-condition files `solitary.30`; the lab "
        "runup interpolated between the runs nearest to H/d in `Lab_runup.txt`. Runup: MaxE (the highest water "
        "level) at the highest node that was ever wet (on the slope the highest wet node's ground alone moves in "
        "steps of 0.005 d, 6% of R). Dam break: h0 = 2.5 m, 801 nodes 1 m apart, dt = 0.05 s, flat bed, no "
        "friction, compared at t = 36 s with Ritter's (dry bed) and Stoker's (wet bed, h_r = 0.5 m) solutions. "
        "PASS/FAIL levels: METRICS.md 6 (BP1 5% each, BP4 H/d = 0.0185 10% each, the breaking case and the dam "
        "break reported).\n")
    _table_and_figures(L, beach1d.rows(res), res, summary)
    L.append(
        "Notes. BP4 H/d = 0.0185 at t/T = 70 (the backwash) is the one profile above 10% (the test holds it to "
        "15% and explains why: the measured profile is noisy, and the model's reflected crest lags the measured "
        "one by about 1 T; the original program gives the same figure, the solver being bit for bit Cliffs' on "
        "this grid). The breaking case's runup is far below the lab's: a non-dispersive model with Cliffs' "
        "friction stops the thin runup tongue (the test's comment gives the numbers). The wet-bed dam break "
        "converges, but to the state that carries both Riemann invariants through the bore "
        f"(h* = {st['h_star']:.4f} m, u* = {st['u_star']:.4f} m/s, against Stoker's h_m = {st['h_m']:.4f} m, "
        f"u_m = {st['u_m']:.4f} m/s): Cliffs' characteristic form does not conserve momentum across a bore, so "
        "the bore runs behind Stoker's shock by the same fraction at every resolution. That is Cliffs' numerics, "
        "reproduced bit for bit, not a defect of the port.\n")
    return "\n".join(L)


def bp06_section(results, summary):
    L = ["## BP6: solitary waves on a conical island (lab)\n"]
    any_desc = next(results[k]["desc"] for k in results if k.startswith("bp06"))
    L.append(
        "Setup (`validation/prepare_bp06.py`): ideal cone from the README (centre (12.96, 13.80) m, toe "
        "radius 3.6 m, crest 1.1 m, slope 1:4, d = 0.32 m). Outer grid "
        f"{any_desc['dx_outer'] * 100:.0f} cm ({any_desc['outer_nodes'][0]} x {any_desc['outer_nodes'][1]} nodes, x from "
        "two cells before the incident gauge row to 25 m, y = -0.15...27.75 m), inner grid "
        f"{any_desc['dx_inner'] * 100:.0f} cm ({any_desc['inner_nodes'][0]} x {any_desc['inner_nodes'][1]} nodes, "
        "10 m x 10 m around the island) nested with Cliffs' two-stage workflow (outer writes "
        "`outer_inner_*.nc`, inner runs with BPREFIX = outer). Manning n = 0.015 (crough = n^2), h_min = 5 mm, "
        f"dt = {any_desc['dt_outer']} s / {any_desc['dt_inner']} s. Forcing: a solitary wave "
        "H sech^2(k(x - x_g - C(t - t_g))), k = sqrt(3H/4d^3), C = sqrt(g(d + H)), imposed as the incident "
        "field on all four open sides of the outer grid (u = 2(sqrt(g(d + eta)) - sqrt(gd)), v = 0); H and "
        "t_g are the offset-corrected peak height and time of the mean of lab gauges 1-4 (the paddle was not "
        "modelled; Cliffs ran the target H/d = 0.05/0.1/0.2 instead, and did not say how it forced the wave). "
        "Lab gauge records are compared after removing their mean over 20-24 s (before the wave; 1-3.5 mm). "
        "Runup at each of the 24 measured angles = highest flooded ground (MaxE defined, i.e. h > h_min at "
        "some step, on initially dry nodes) within +-2.5 deg of the angle (METRICS.md 4); the plots also "
        "show the highest MaxE on flooded land (the water-level estimate).\n")
    L.append("| case | H/d used (lab gauges 1-4) | crest at gauges 1-4 | runs to |\n|---|---|---|---|")
    for c in "ABC":
        if f"bp06{c}" in results:
            d = results[f"bp06{c}"]["desc"]
            L.append(f"| {c} | {d['H_over_d']:.4f} | {d['t_g']:.2f} s | {d['t_end']:.0f} s |")
    L.append("")
    rows = []
    for c in "ABC":
        k = f"bp06{c}"
        if k in results:
            rows += bp06.rows(results[k])
    L.append(table(rows) + "\n")
    summary += [r for r in rows if r[4] in ("PASS", "FAIL")]
    for c in "ABC":
        k = f"bp06{c}"
        if k in results:
            r = results[k]["runup"]
            L.append(f"Case {c}, water-level estimate of the runup (highest MaxE on flooded land): max runup error "
                     f"{100 * r['max_err_maxe']:+.1f}%, mean |e| {100 * r['mean_abs_maxe']:.1f}%, NRMSD "
                     f"{100 * r['nrmsd_maxe']:.1f}%.\n")
            L.append(_figs(results[k]))
    L.append(
        "Notes. (1) On the 1:4 face a 5 cm node spacing is 1.25 cm of height, so the highest-flooded-ground "
        "runup of one node moves in steps of 1.25 cm (40% of case A's 3.2 cm maximum); the MaxE estimate has "
        "no such step but adds the flow depth of the last wet node (more than h_min = 5 mm). (2) The README "
        "warns that other publications give case A runup 30-50% higher than run2a.txt. (3) The incident "
        "solitary wave has no trailing trough; the lab wave has one (gauges 1-4 after about 33 s), so the "
        "model's water level after the first crest is higher than the lab's at every gauge. (4) The nonlinear "
        "shallow-water equations have no dispersion: the case C front steepens into a bore before the island "
        "(gauges 9 and 22).\n")
    return "\n".join(L)


def bp07_section(res, summary):
    d = res["desc"]
    L = ["## BP7: Monai valley (1:400 lab model)\n"]
    L.append(
        "Setup (`validation/prepare_bp07.py`): `Benchmark_2_Bathymetry.txt` as a "
        f"{d['nodes'][0]} x {d['nodes'][1]} Cliffs grid (the 393 x 244 data nodes at 1.4 cm plus one row of "
        "land at y = -0.014 and y = 3.416 and one column at x = 5.502, making the tank walls reflective "
        "through Cliffs' mirror condition). n = 0.012, h_min = 1 mm, "
        f"dt = {d['dt']} s, run to {d['t_end']:.0f} s. The incident wave from `Benchmark_2_input.txt` "
        "(0-22.5 s) is imposed on the west side as eta with u = 2(sqrt(g(d + eta)) - sqrt(gd)) "
        "(shallow-water simple wave, local d = 0.13535 m), v = 0; after 22.5 s the run continues with "
        "still-water forcing (freeze flag 1), i.e. Cliffs' characteristic open boundary. Gauges: bilinear over "
        "the wet nodes around (4.521, y); lab records compared after removing their mean over t < 10 s "
        f"({', '.join(f'ch{g} {100 * v:.2f} cm' for g, v in res['offsets'].items())}). Valley runup: highest "
        "flooded ground in x 5.10-5.20, y 1.80-2.00 m (METRICS.md 4).\n")
    r = res["runup"]
    L.append(f"Highest flooded ground in the valley: {100 * r['model']:.2f} cm at ({r['at'][0]:.3f}, {r['at'][1]:.3f}) m; "
             f"highest MaxE on flooded land there {100 * r['model_maxe']:.2f} cm ({100 * r['err_maxe']:+.1f}%).\n")
    _table_and_figures(L, bp07.rows(res), res, summary)
    L.append(
        "Notes. Gauges 5, 7 and 9 stand in 1.2, 0.3 and 0.6 cm of still water in the bathymetry file; in the "
        "model they fall dry during the drawdown before the main wave (about 10-15 s), and those samples are "
        "dropped (METRICS.md 1), while the lab gauges read down to -1 cm there. The model crest arrives about "
        "0.5 s late at gauges 7 and 9. The valley runup is 8.17 cm as the highest flooded node's ground "
        "height (the METRICS.md definition; one node is 1.4 cm across on a steep valley wall) and 8.66 cm as "
        "the highest MaxE on flooded land, which is close to Cliffs' 8.6 cm.\n")
    return "\n".join(L)


def bp09_section(res, cross, summary):
    L = ["## BP9: Okushiri 1993 (field)\n"]
    L.append(
        "Setup: the five-level hierarchy OK30 (30\") -> OK10 (10\") -> OK03 (3\") -> {AO15m, MB06m} run as **one "
        "command**, `scarp run cases/bp09.toml` (one process, the parents feed their children in memory), for "
        "the first hour after the earthquake. Grids, walls, h_min, Manning n^2, still-sea thresholds, the "
        "seafloor deformation (applied at t = 0) and the Iwanai / Esashi gauge nodes are those of Cliffs' "
        "parameter files (`data/bp09_okushiri/cliffs_grids/params*.txt`; as the README notes, the OK30 file "
        "puts the wall at 5 m depth and h_min at 1 m, the issue and the seed say 1 m for both outer grids: "
        "the files are followed), and so are the time steps, 4 / 1.5 / 0.6 / 0.5 / 0.2 s (as in Cliffs, a nested "
        "grid's step need not divide its parent's). The cross-check is Cliffs' own two-stage "
        "workflow (`scarp cliffs` per grid, the parameter files unchanged, Cliffs' time steps, feed files "
        "between the stages; table below).\n")
    L.append(
        "Runup at a survey point: the survey coordinates get the SWALS registration offsets (checked against "
        "the Cliffs grids below); the point is evaluated in the finest grid whose box holds it (MB06m, AO15m, "
        "else OK03). Points farther than 300 m from that grid's still-water shoreline (depth crossing 0 "
        "after the deformation, linearly interpolated between nodes) are dropped as registration failures "
        "(the SWALS rule quoted in METRICS.md 4; the test does not look at the model result), as are points "
        "without coordinates or outside OK03. R_model is the highest flooded ground (ground height after the "
        "deformation, of initially dry nodes with a maximum water level defined, i.e. depth above h_min at "
        "some step) within 20 / 50 / 150 m (MB06m / AO15m / OK03, about 1.5-5 cells), widened to twice that "
        "and then to 300 m when nothing is flooded there; a point near the shoreline with no flooded land "
        "within 300 m gets R_model = 0 (the moving shoreline never rose above still water there at the "
        "grid's resolution, e_k = -100%). Observed heights: Tohoku `Corrected Z (cm)` / 100 (tide-corrected; "
        "all quality classes, the row with 99999 dropped), UJNR `Ver. Runup (m)`, Tsuji `Tsunami Height` in "
        "m, where a range a-b (also written high-low) counts as matched when the model falls inside it and is "
        "otherwise measured against the nearer end (METRICS.md 4). Per-point values, the distance to the "
        "shoreline and the status of each point: `bp09_runup_points.csv`.\n")
    L.append("Registration check against the Cliffs grids (share of points on land at the nearest node, median "
             "distance to the still-water shoreline of the finest grid holding the point; last column: the "
             "translation that minimises that median on these grids, searched on a 0.0005 deg lattice within "
             "+-0.004 deg of the SWALS offset):\n")
    L.append("| data set | raw coordinates | with SWALS offset | best translation on the Cliffs grids |\n|---|---|---|---|")
    for ds, v in res["registration"].items():
        a, b, c = v["raw"], v["offset"], v["best"]
        L.append(f"| {ds} | {100 * a['on_land']:.0f}% on land, {a['median_shore_m']:.0f} m (n = {a['n']}) | "
                 f"{100 * b['on_land']:.0f}% on land, {b['median_shore_m']:.0f} m (n = {b['n']}) | "
                 f"({c['lon']:+.4f}, {c['lat']:+.4f}): {100 * c['on_land']:.0f}% on land, "
                 f"{c['median_shore_m']:.0f} m |")
    L.append("")
    reg = res["registration"]
    raw_m = [v["raw"]["median_shore_m"] for v in reg.values()]
    off_m = [v["offset"]["median_shore_m"] for v in reg.values()]
    gain = [v["offset"]["median_shore_m"] - v["best"]["median_shore_m"] for v in reg.values()]
    shift = [max(abs(v["best"]["lon"] - bp09.OFFSETS[k][0]), abs(v["best"]["lat"] - bp09.OFFSETS[k][1]))
             for k, v in reg.items()]
    L.append(f"Without the offsets the points lie a median {min(raw_m):.0f}-{max(raw_m):.0f} m from the Cliffs "
             f"shorelines, with them {min(off_m):.0f}-{max(off_m):.0f} m (runup marks lie inland of the shoreline, so "
             "the distance is not expected to be 0). The translation that fits the Cliffs grids best is within "
             f"{max(shift):.4f} deg of SWALS' and shortens the median by {min(gain):.0f}-{max(gain):.0f} m only "
             "(for UJNR at the cost of putting most points in the sea): the Cliffs grids carry the registration "
             "of the DEMs the offsets were fitted to, so the SWALS offsets are used unchanged (refitting them to "
             "this model's grids would be tuning).\n")
    rows = bp09.rows(res)
    L.append(table(rows) + "\n")
    summary += [x for x in rows if x[4] in ("PASS", "FAIL")]
    L.append("How the per-point figure depends on the choices the benchmark leaves open (same points; a fixed "
             "radius is used for every grid without widening, nothing flooded within it counting as 0; "
             "\"water level\" takes the highest maximum water level instead of the highest ground on the same "
             "flooded nodes):\n")
    L.append("| search radius | runup taken as | mean \\|e_k\\| | mean e_k | share \\|e_k\\| <= 20% | NRMSD |\n"
             "|---|---|---|---|---|---|")
    for v in res["sensitivity"]:
        rad = "20 / 50 / 150 m, widened (the rule above)" if v["radius"] is None else f"{v['radius']:.0f} m"
        L.append(f"| {rad} | {v['what']} | {100 * v['mean_abs']:.1f}% | {100 * v['mean_signed']:+.1f}% | "
                 f"{100 * v['within20']:.0f}% | {100 * v['nrmsd']:.1f}% |")
    best = min(v["mean_abs"] for v in res["sensitivity"])
    fails = [v for v in res["sensitivity"] if v["nrmsd"] > bp09.RUNUP_THRESHOLD]
    if fails:
        L.append(f"\nThe NRMSD is below 20% with {len(res['sensitivity']) - len(fails)} of these "
                 f"{len(res['sensitivity'])} choices; it is above with "
                 + ", ".join(f"{v['radius']:.0f} m ({v['what']}, {100 * v['nrmsd']:.1f}%)" if v["radius"] else
                             f"the rule above ({v['what']}, {100 * v['nrmsd']:.1f}%)" for v in fails)
                 + ": a circle of 50-100 m holds at most a few nodes of the 93 m OK03 grid (where most points lie), "
                 "and with the registration error (median distance to the shoreline "
                 + "-".join(f"{v['offset']['median_shore_m']:.0f}" for v in res["registration"].values())
                 + " m, above) often no flooded one, so the point counts as not flooded. The NRMSD is not a test "
                 "here, though: it divides by the range of the observations, and a constant prediction of the "
                 f"observations' mean ({res['stats']['all']['mean_obs']:.1f} m) at every point scores "
                 f"{100 * res['stats']['all']['nrmsd_constant']:.1f}%.")
    sc = res["survey_scatter"]
    L.append(f"\nNo choice brings the mean |e_k| below {100 * best:.0f}%. With the rule above the model is low "
             f"(mean e_k {100 * res['stats']['all']['mean_signed']:+.0f}%, Aida's K = {res['aida']['K']:.2f}); the "
             f"water-level estimate, an upper bound, is high (mean e_k {100 * res['stats']['all']['mean_signed_maxe']:+.0f}%); "
             "with either, the spread remains. "
             "Part of the spread is the survey's own local scatter, of the order of the 20% criterion itself: of the "
             f"{sc['pairs']} pairs of survey points less than {sc['within_m']:.0f} m apart (registered, repeated "
             f"readings at one position left out), the larger height is a median {sc['median_ratio']:.2f} times the "
             f"smaller, {100 * sc['share_over_1_5']:.0f}% of the pairs differ by more than a factor 1.5 and "
             f"{100 * sc['share_over_2']:.0f}% by more than 2; a model that matched one point of such a pair exactly "
             "would miss the other by 1 - 1/ratio or ratio - 1.\n")
    L.append(bp09_box_text(res, cross))
    if cross:
        L.append("Cross-check, the one-command run against Cliffs' two-stage workflow (`scarp cliffs` per grid "
                 "with Cliffs' parameter files and time steps, feed files between the stages; OK30 runs its 2 h "
                 "and every child stops when its feed ends; the one command runs 1 h):\n")
        L.append("| quantity | one command | two-stage Cliffs workflow |\n|---|---|---|")
        for q, x, y in bp09.cross_check_rows(res, cross):
            L.append(f"| {q} | {x} | {y} |")
        dmax = max(abs(res["stats"][ds]["mean_abs"] - cross["stats"][ds]["mean_abs"])
                   for ds in ("all", "Tohoku", "UJNR", "Tsuji"))
        L.append(f"\nThe mean |e_k| of the two differ by at most {100 * dmax:.1f} percentage points. Both take "
                 "Cliffs' time steps and feed every child after every parent step, so over their common first hour "
                 "they compute the same numbers (the converted nest equals the two-stage workflow bit for bit, "
                 "tests/regression/native_nesting.cpp; checked on BP9's five grids over 900 s); the maxima of the "
                 "two-stage workflow also hold its second hour. The highest flooded ground in the Monai grid is "
                 f"{res['sites']['Monai']['model'][0]:.1f} m against {cross['sites']['Monai']['model'][0]:.1f} m. "
                 "The Aonae crests are sampled differently (gauges every 4 s against Cliffs' screenshots every "
                 "15 s).\n")
    t = res["aonae"]
    L.append(
        f"Aonae timing: the gauges Aonae-west ({t['probe_west'][0]:.4f} E, {t['probe_west'][1]:.4f} N, "
        f"{t['probe_depth'][0]:.1f} m still depth) and Aonae-east ({t['probe_east'][0]:.4f} E, "
        f"{t['probe_east'][1]:.4f} N, {t['probe_depth'][1]:.1f} m) of `cases/bp09.toml`, every 4 s: the AO15m "
        "water nodes of 5-15 m still depth nearest to Tsuji's Aonae point on either side of the peninsula, "
        "within 0.003 deg of its latitude. Arrival = first rise of 0.5 m above the level at t = 0 (the deformed "
        "sea surface); the PASS rule is a west arrival within 3-7 min and before the east one (METRICS.md 5). "
        f"The median time at which the land nodes along the west shore near Aonae flood (maxima file "
        f"`arrival_time`, checked every step) is {_m(t['first_wet_west_shore_min'])} min, along the east shore "
        f"{_m(t['first_wet_east_shore_min'])} min. The map shows, for every AO15m node, the first frame (every "
        f"{t.get('frame_step_min', 1):.0f} min) in which the water stands 0.5 m above its initial level.\n")
    for name in ("iwanai", "esashi"):
        g = res[name]
        L.append(f"{name.capitalize()}: Cliffs' gauge node at {g['node'][0]:.4f} E, {g['node'][1]:.4f} N.")
    L.append("")
    L.append(_figs(res))
    st = res["stats"]["all"]
    k = res["aida"]
    bg = res["by_grid"]
    L.append(
        f"Notes. The field-runup level of 20% is applied to the box score above "
        f"({100 * res['boxes']['main']['error']:.1f}%: "
        f"{'PASS' if res['boxes']['main']['error'] <= bp09.RUNUP_THRESHOLD else 'FAIL'}), the measure behind "
        "Cliffs' 15% (issue 16; METRICS.md itself leaves open how NTHMP combined the BP9 errors). The per-point "
        f"mean error, reported, is {100 * st['mean_abs']:.0f}%: a box compares means of sets, so the scatter of "
        "single points around their neighbours (see the survey's own scatter above) averages out, while the per-point score counts it. The NRMSD "
        "(METRICS.md 2; Cliffs' N.St.D. of its other benchmarks) over the same points is "
        f"{100 * st['nrmsd']:.1f}% ({100 * st['nrmsd_maxe']:.1f}% with the water level), near Cliffs' 15%, but it is no "
        f"test: a constant {st['mean_obs']:.1f} m everywhere scores {100 * st['nrmsd_constant']:.1f}%, because the "
        "range of the observations (its normaliser) is wide. The mean |e_k| weighs every point alike, and the low "
        "points have the largest relative errors (mean |e_k| by observed height: "
        + ", ".join(f"{b['lo']:.0f}-{b['hi']:.0f} m {100 * b['mean_abs']:.0f}% ({b['n']} points)"
                    for b in res["by_height"]) + "). "
        f"Mean |e_k| = {100 * st['mean_abs']:.0f}% over {st['used']} points "
        f"(mean signed error {100 * st['mean_signed']:+.0f}%, {100 * st['within20']:.0f}% of the points within 20%; "
        f"Aida's K = {k['K']:.2f}, kappa = {k['kappa']:.2f}). By grid: MB06m {100 * bg['MB06']['mean_abs']:.0f}% "
        f"({bg['MB06']['n']} points), AO15m {100 * bg['AO15']['mean_abs']:.0f}% ({bg['AO15']['n']}), OK03 "
        f"{100 * bg['OK03']['mean_abs']:.0f}% ({bg['OK03']['n']}). "
        f"{st['not_flooded']} of the points lie within 300 m of the shoreline but no land near them is flooded "
        "(R_model = 0); leaving them out (a choice that depends on the model result) would give "
        f"{100 * st['mean_abs_flooded_only']:.0f}% over {st['n_flooded_only']} points. "
        "The two-stage run above follows Cliffs' own workflow and "
        "parameter files through `scarp cliffs` (bit for bit with the original program on docs/scheme.md §13.1, not "
        "compared with it on BP9) and agrees with the one command on these statistics, so the one-command nesting "
        "with its other time steps does not change them. The highest flooded ground is a "
        "lower bound of the runup on a grid whose shoreline moves node by node (most survey points north of "
        "the Aonae grid lie in the 3 arc-second grid, about 93 m, h_min = 0.5 m, where one node on a steep "
        "coast spans several metres of height); the highest water level is an upper bound (it includes the "
        "flow depth). The highest flooded ground in the Monai grid is close to the value Cliffs reports "
        "(21 m); the flooded area stops short of the surveyed valley-head points (30.6-31.7 m, see the Monai "
        "map). The tide-gauge nodes are Cliffs' (offshore, not inside the harbours), so that comparison stays "
        "qualitative.\n")
    return "\n".join(L)


def _m(v):
    return "—" if v is None else f"{v:.1f}"


def bp09_box_text(res, cross):
    """The box score: the rule, the boxes, the variants (box sizes, registration, points kept) for the
    one-command run and the two-stage cross-check."""
    bx = res["boxes"]
    m = bx["main"]
    pa = lambda v: f"{100 * v:.1f}%"           # noqa: E731
    L = ["### Field runup scored with boxes (the Cliffs paper's scoring)\n"]
    L.append(
        "The Cliffs benchmarking paper scored BP9 runup, with NTHMP's script, by comparing the minimum, maximum and "
        "mean of the computed and the measured runup around reference points, in a box of 1.5 km side in the "
        "3\" Okushiri grid and of 120 m in the Aonae and Monai grids (the survey's geo-referencing is uncertain "
        "by about 1.2 km); it reported 15%. NTHMP's reference points are not in the data, so they are made by a "
        "rule that looks only at the survey (`validation/bp09_boxes.py`; rule and formula in "
        "[bp09_box_score.md](bp09_box_score.md)): the registered survey points of each grid (the finest holding "
        "them: MB06m, AO15m, else OK03) are grouped by complete linkage so that every pair in a group is at most "
        "half a box side apart in east and in north; the reference point is the group's centroid, and the box "
        "of side L around it holds every point of the group. Observed set: the grid's survey points inside the "
        "box (a Tsuji range a-b gives a to the minimum, b to the maximum, (a + b)/2 to the mean). Modelled set: "
        "the ground height of every node in the box on the limit of inundation (flooded land, the per-point "
        "score's runup definition, next to land never flooded); where the box holds land but no limit node, "
        "the highest flooded ground, or 0 when no land in it is flooded; a box without land is left out. Box "
        "error e_b = |mean_model - mean_obs| / mean_obs;\n")
    L.append("    E_box = (1/N) * sum_b |mean_model,b - mean_obs,b| / mean_obs,b        (PASS: E_box <= 20%)\n")
    L.append("and beside it the share of boxes whose ranges [min, max] of model and observation overlap. "
             f"Result: **E_box = {pa(m['error'])}** over {m['n_boxes']} boxes ({m['n_points']} survey points; "
             f"{m['n_not_flooded']} boxes with land but nothing flooded; {m['n_no_land']} without land left out), "
             f"{pa(m['overlap'])} of the boxes overlap; by grid: OK03 {pa(m['error_OK03'])} ({m['n_OK03']} boxes), "
             f"AO15m {pa(m['error_AO15'])} ({m['n_AO15']}), MB06m {pa(m['error_MB06'])} ({m['n_MB06']}). "
             f"Cliffs reported 15%. The boxes: `bp09_runup_boxes.csv` and the map below. In "
             f"{m['n_limit_outside']} boxes (mostly the 120 m boxes of AO15m, 6 x 6 nodes) all the land is flooded: "
             "the model's limit of inundation lies outside the box, and where the survey height exceeds the box's "
             "highest flooded ground it is either a water mark on flooded ground (flow depth included) or a point "
             "registered seaward of its true place; the water-level variant below compares the model's water "
             "level instead.\n")
    L.append("| variant | one command: E_box, overlap share (boxes) | two-stage Cliffs workflow: E_box, overlap share (boxes) |"
             "\n|---|---|---|")
    variants = [(f"box sides {s:g}x ({1500 * s:g} m / {120 * s:g} m)" + (" (the score above)" if s == 1.0 else ""),
                 lambda r, s=s: r["boxes"]["scales"][s]) for s in sorted(bx["scales"])]
    variants += [("1x, survey coordinates as surveyed (no SWALS offsets)", lambda r: r["boxes"]["no_offsets"]),
                 ("1x, only the points the per-point score keeps (<= 300 m from the shoreline)",
                  lambda r: r["boxes"]["shore300"]),
                 ("1x, modelled set: the maximum water level on the same nodes (an upper bound)",
                  lambda r: r["boxes"]["water_level"]),
                 ("1x, modelled set: the per-point score's R_model at the box's survey points",
                  lambda r: r["boxes"]["points"])]
    for name, get in variants:
        a = get(res)
        b = get(cross) if cross else None
        cell = lambda v: f"{pa(v['error'])}, {pa(v['overlap'])} ({v['n_boxes']})"   # noqa: E731
        L.append(f"| {name} | {cell(a)} | {cell(b) if b else '—'} |")
    no, sc = bx["no_offsets"], bx["scales"]
    changes = abs(no["error"] - m["error"]) >= 0.005
    L.append(f"\nThe SWALS registration offsets {'change' if changes else 'do not change'} the score: E_box = "
             f"{pa(m['error'])} with them, {pa(no['error'])} without ({no['n_boxes']} boxes, {no['n_not_flooded']} "
             f"not flooded; the registration check above shows where the points fall without them). Box sides 0.5x / 1x / 2x give "
             f"{' / '.join(pa(sc[k]['error']) for k in sorted(sc))}: larger boxes average over more coast.\n")
    L.append("| box | grid, side | centre (lon, lat) | survey points (sets) | observed min / max / mean (m) | "
             "model min / max / mean (m; limit nodes) | e_b | overlap |\n|---|---|---|---|---|---|---|---|")
    for k, b in enumerate(bx["boxes"]):
        mod = "—" if b["model_mean"] is None else \
            f"{b['model_min']:.1f} / {b['model_max']:.1f} / {b['model_mean']:.1f} ({b['model_n']}; {b['model_how']})"
        L.append(f"| {k + 1} | {b['grid']}, {b['side_m']:.0f} m | {b['lon']:.4f}, {b['lat']:.4f} | {b['n_obs']} "
                 f"({', '.join(b['sets'])}) | {b['obs_min']:.1f} / {b['obs_max']:.1f} / {b['obs_mean']:.1f} | {mod} | "
                 f"{'—' if b['error'] is None else pa(b['error'])} | "
                 f"{'—' if b['overlap'] is None else ('yes' if b['overlap'] else 'no')} |")
    L.append("")
    return "\n".join(L)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scarp", required=True, help="path of the scarp binary")
    ap.add_argument("--smoke", action="store_true")
    ap.add_argument("--work")
    ap.add_argument("--out")
    ap.add_argument("--only")
    ap.add_argument("--skip-run", action="store_true")
    ap.add_argument("--threads", type=int)
    ap.add_argument("--tests")
    args = ap.parse_args()
    args.scarp = os.path.abspath(args.scarp)
    args.tests = os.path.abspath(args.tests or os.path.join(os.path.dirname(args.scarp), "tests"))
    if not args.skip_run and not os.access(args.scarp, os.X_OK):
        print(f"run_suite.py: {args.scarp} is not an executable", file=sys.stderr)
        return 2
    return smoke(args) if args.smoke else full(args)


if __name__ == "__main__":
    sys.exit(main())
