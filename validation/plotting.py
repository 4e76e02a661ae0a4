"""PNG plots of every validation comparison (matplotlib, Agg)."""
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 90


def _save(fig, figdir, name):
    os.makedirs(figdir, exist_ok=True)
    path = os.path.join(figdir, name)
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    return name


# ------------------------------------------------------------------ BP6

def bp06_runup(figdir, tag, case, ang, obs, model, model_maxe):
    fig, ax = plt.subplots(figsize=(8, 3.6))
    ax.plot(ang, 100 * obs, "ko", label="lab (run2%s)" % case.lower())
    ax.plot(ang, 100 * model, "r.-", label="scarp: highest flooded ground (METRICS.md)")
    ax.plot(ang, 100 * model_maxe, "b--", lw=1, label="scarp: highest MaxE on flooded land")
    ax.set_xlabel("angle (deg; 0 = -y, 90 = lee, 270 = facing the wave)")
    ax.set_ylabel("runup (cm)")
    ax.set_xlim(0, 360)
    ax.set_title(f"BP6 case {case}: maximum runup around the island")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, figdir, f"{tag}_runup.png")


def bp06_gauges(figdir, tag, case, t_lab, series, window):
    names = ["1", "2", "3", "4", "6", "9", "16", "22"]
    fig, axs = plt.subplots(4, 2, figsize=(10, 8), sharex=True)
    for ax, g in zip(axs.T.ravel(), names):
        tm, m, o = series[g]
        ax.plot(t_lab, 100 * o, "k-", lw=1, label="lab (offset removed)")
        ax.plot(tm, 100 * m, "r-", lw=1, label="scarp")
        ax.axvspan(window[0], window[1], color="0.9", zorder=0)
        ax.set_title(f"gauge {g}", fontsize=9)
        ax.set_xlim(20, 50)
        ax.grid(alpha=0.3)
        ax.set_ylabel("eta (cm)")
    axs[0, 0].legend(fontsize=7)
    for ax in axs[-1]:
        ax.set_xlabel("t (s, lab clock)")
    fig.suptitle(f"BP6 case {case}: water level at the gauges (shaded: comparison window)")
    return _save(fig, figdir, f"{tag}_gauges.png")


def bp06_snapshots(figdir, tag, case, sh, dep, t_g):
    """Fronts splitting in front of the island and meeting behind it."""
    t = sh.time
    # six frames from the arrival at the island front to after the lee collision (t_g: crest at gauges 1-4)
    wanted = t_g + np.array([2.0, 3.5, 5.0, 6.0, 7.0, 8.5])
    ks = sorted(set(int(np.argmin(np.abs(t - w))) for w in wanted))
    fig, axs = plt.subplots(1, len(ks), figsize=(3 * len(ks), 3.2))
    axs = np.atleast_1d(axs)
    ext = [sh.x[0], sh.x[-1], sh.y[0], sh.y[-1]]
    vmax = None
    for ax, k in zip(axs, ks):
        f = sh.frame(k)
        vmax = vmax or max(float(np.nanpercentile(np.abs(f), 99.5)), 1e-3)
        im = ax.imshow(f, origin="lower", extent=ext, cmap="RdBu_r", vmin=-vmax, vmax=vmax)
        ax.contour(sh.x, sh.y, dep, levels=[0.0], colors="k", linewidths=0.6)
        ax.set_title(f"t = {t[k]:.1f} s", fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.colorbar(im, ax=axs.tolist(), shrink=0.8, label="eta (m)")
    fig.suptitle(f"BP6 case {case}: the wave splits in front of the island and the two fronts meet behind it "
                 "(inner grid; wave travels to +x)", fontsize=10)
    return _save(fig, figdir, f"{tag}_snapshots.png")


def bp06_maxwave(figdir, tag, case, x, y, maxe, dep):
    fig, ax = plt.subplots(figsize=(5, 4.4))
    im = ax.imshow(maxe * 100, origin="lower", extent=[x[0], x[-1], y[0], y[-1]], cmap="viridis")
    ax.contour(x, y, dep, levels=[0.0], colors="w", linewidths=0.8)
    fig.colorbar(im, ax=ax, label="MaxE (cm)")
    ax.set_title(f"BP6 case {case}: maximum water level (white: still shoreline)", fontsize=9)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return _save(fig, figdir, f"{tag}_maxwave.png")


# ------------------------------------------------------------------ BP7

def bp07_gauges(figdir, tag, series, window):
    fig, axs = plt.subplots(len(series), 1, figsize=(8, 2.4 * len(series)), sharex=True)
    axs = np.atleast_1d(axs)
    for ax, (g, (tm, m, tl, o)) in zip(axs, series.items()):
        ax.plot(tl, 100 * o, "k-", lw=1, label="lab (offset removed)")
        ax.plot(tm, 100 * m, "r-", lw=1, label="scarp")
        ax.axvspan(window[0], window[1], color="0.92", zorder=0)
        ax.set_xlim(0, 30)
        ax.set_ylabel("eta (cm)")
        ax.set_title(f"gauge {g}", fontsize=9)
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=8)
    axs[-1].set_xlabel("t (s)")
    fig.suptitle("BP7 Monai valley: water level at the gauges")
    return _save(fig, figdir, f"{tag}_gauges.png")


def bp07_inundation(figdir, tag, x, y, maxe, dep, obs_pts, valley):
    fig, ax = plt.subplots(figsize=(6, 5))
    sx = (x >= 4.6) & (x <= 5.5)
    sy = (y >= 1.4) & (y <= 2.6)
    X, Y = x[sx], y[sy]
    d = dep[np.ix_(sy, sx)]
    flooded = np.isfinite(maxe[np.ix_(sy, sx)]) & (d < 0)
    ax.contourf(X, Y, -d * 100, levels=np.arange(-4, 14, 1), cmap="terrain")
    ax.contourf(X, Y, flooded.astype(float), levels=[0.5, 1.5], colors="none", hatches=["...."])
    ax.contour(X, Y, flooded.astype(float), levels=[0.5], colors="b", linewidths=1.2)
    ax.contour(X, Y, d, levels=[0.0], colors="k", linewidths=0.8)
    for (px, py, r, lo, hi) in obs_pts:
        ax.plot(px, py, "r*", ms=12)
        ax.annotate(f"obs {100 * r:.1f} cm", (px, py), xytext=(5, 5), textcoords="offset points", color="r",
                    fontsize=8)
    ax.add_patch(plt.Rectangle((valley["x"][0], valley["y"][0]), valley["x"][1] - valley["x"][0],
                               valley["y"][1] - valley["y"][0], fill=False, ec="m", lw=1))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("BP7: flooded land (blue line, dotted) over ground elevation (cm);\n"
                 "black: still shoreline; magenta: valley search box; stars: observed runup", fontsize=9)
    return _save(fig, figdir, f"{tag}_inundation.png")


def bp07_snapshots(figdir, tag, sh, dep, times):
    sx = (sh.x >= 4.6) & (sh.x <= 5.3)
    sy = (sh.y >= 1.4) & (sh.y <= 2.3)
    ks = [int(np.argmin(np.abs(sh.time - t))) for t in times]
    fig, axs = plt.subplots(1, len(ks), figsize=(3.2 * len(ks), 3.6))
    axs = np.atleast_1d(axs)
    d = dep[np.ix_(sy, sx)]
    for ax, k in zip(axs, ks):
        f = sh.frame(k)[np.ix_(sy, sx)]
        wet = np.isfinite(f)
        ax.contourf(sh.x[sx], sh.y[sy], -d * 100, levels=np.arange(-4, 14, 1), cmap="terrain")
        ax.contourf(sh.x[sx], sh.y[sy], wet.astype(float), levels=[0.5, 1.5], colors=["b"], alpha=0.35)
        ax.contour(sh.x[sx], sh.y[sy], wet.astype(float), levels=[0.5], colors="b", linewidths=1)
        ax.contour(sh.x[sx], sh.y[sy], d, levels=[0.0], colors="k", linewidths=0.6)
        ax.set_title(f"t = {sh.time[k]:.2f} s", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xticks([4.7, 5.0, 5.2])
    fig.suptitle("BP7: wet area (blue; black: still shoreline) near the valley at the video-frame times (frames 10-70 at about "
                 "15.3-17.3 s; GeoClaw matched from 15.0 s)", fontsize=9)
    return _save(fig, figdir, f"{tag}_frames.png")


# ------------------------------------------------------------------ BP9

def bp09_tide(figdir, tag, name, t_min, eta, obs_t, obs_eta):
    fig, ax = plt.subplots(figsize=(8, 3))
    ax.plot(t_min, eta, "r-", lw=1, label="scarp (Cliffs gauge node)")
    ax.plot(obs_t, obs_eta, "ko-", ms=3, lw=0.8, label="tide gauge (digitised)")
    ax.set_xlim(0, max(np.nanmax(t_min), np.nanmax(obs_t)))
    ax.set_xlabel("minutes after the earthquake")
    ax.set_ylabel("eta (m)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"BP9: {name} tide gauge (qualitative: the record is digitised and weak)", fontsize=9)
    return _save(fig, figdir, f"{tag}_{name.lower()}.png")


def bp09_map(figdir, name, lon, lat, dep, maxe, pts, title, vmax=None):
    """Inundation map: flooded land coloured by flooded ground height, observed points on top."""
    fig, ax = plt.subplots(figsize=(7, 7 * (lat[-1] - lat[0]) / ((lon[-1] - lon[0]) * np.cos(np.radians(lat.mean())))
                                    if lon.size > 1 else 6))
    flooded = np.isfinite(maxe) & (dep < 0)
    land = dep < 0
    ax.contourf(lon, lat, land.astype(float), levels=[0.5, 1.5], colors=["0.85"])
    ground = np.where(flooded, -dep, np.nan)
    im = ax.pcolormesh(lon, lat, ground, cmap="plasma", shading="auto", vmin=0, vmax=vmax)
    ax.contour(lon, lat, dep, levels=[0.0], colors="k", linewidths=0.5)
    if pts:
        px = [p[0] for p in pts]
        py = [p[1] for p in pts]
        pv = [p[2] for p in pts]
        ax.scatter(px, py, c=pv, cmap="plasma", vmin=0, vmax=vmax, edgecolors="c", s=40, marker="o", zorder=5)
    fig.colorbar(im, ax=ax, shrink=0.7, label="flooded ground height (model, fill) / observed runup (circles), m")
    ax.set_aspect(1.0 / np.cos(np.radians(lat.mean())))
    ax.set_xlim(lon[0], lon[-1])
    ax.set_ylim(lat[0], lat[-1])
    ax.set_xlabel("lon (deg E)")
    ax.set_ylabel("lat (deg N)")
    ax.set_title(title, fontsize=9)
    return _save(fig, figdir, name)


def bp09_runup_profile(figdir, tag, lat_obs, obs, lat_mod, mod, coast):
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(lat_obs, obs, "ko", ms=4, label="survey (all sets)")
    ax.plot(lat_mod, mod, "r^", ms=4, label="scarp at the survey points")
    ax.set_xlabel("latitude (deg N)")
    ax.set_ylabel("runup (m)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"BP9: runup along the {coast} coast of Okushiri", fontsize=9)
    return _save(fig, figdir, f"{tag}_runup_{coast}.png")


def bp09_scatter(figdir, tag, obs, mod, labels):
    fig, ax = plt.subplots(figsize=(5, 5))
    for lab, mk in (("Tohoku", "o"), ("UJNR", "s"), ("Tsuji", "^")):
        sel = [i for i, l in enumerate(labels) if l == lab]
        ax.plot([obs[i] for i in sel], [mod[i] for i in sel], mk, ms=4, label=lab, alpha=0.7)
    m = max(max(obs), max(mod)) * 1.05
    ax.plot([0, m], [0, m], "k-", lw=0.8)
    ax.plot([0, m], [0, 1.2 * m], "k:", lw=0.8)
    ax.plot([0, m], [0, 0.8 * m], "k:", lw=0.8)
    ax.set_xlim(0, m)
    ax.set_ylim(0, m)
    ax.set_xlabel("observed runup (m)")
    ax.set_ylabel("modelled runup (m)")
    ax.legend(fontsize=8)
    ax.set_title("BP9: modelled vs observed runup (dotted: +-20%)", fontsize=9)
    return _save(fig, figdir, f"{tag}_runup_scatter.png")


def bp09_aonae_arrival(figdir, tag, t_min, west, east, arr_w, arr_e, lon, lat, dep, arrival, pw, pe):
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.6), gridspec_kw=dict(width_ratios=[1.4, 1]))
    ax = axs[0]
    ax.plot(t_min, west, "b-", label=f"west of the peninsula ({pw[0]:.4f} E, {pw[1]:.4f} N)")
    ax.plot(t_min, east, "r-", label=f"east of the peninsula ({pe[0]:.4f} E, {pe[1]:.4f} N)")
    for a, c in ((arr_w, "b"), (arr_e, "r")):
        if a is not None:
            ax.axvline(a, color=c, ls=":")
    ax.axhline(0.5, color="0.5", lw=0.6)
    ax.set_xlim(0, 30)
    ax.set_xlabel("minutes after the earthquake")
    ax.set_ylabel("eta - initial eta (m)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("BP9 Aonae (AO15m grid): water level west and east of the peninsula", fontsize=9)
    ax = axs[1]
    im = ax.pcolormesh(lon, lat, arrival, cmap="turbo", shading="auto", vmin=3, vmax=20)
    ax.contour(lon, lat, dep, levels=[0.0], colors="k", linewidths=0.6)
    ax.plot(*pw, "bo", mec="w")
    ax.plot(*pe, "ro", mec="w")
    fig.colorbar(im, ax=ax, shrink=0.8, label="first time eta rises 0.5 m (min)")
    ax.set_aspect(1.0 / np.cos(np.radians(lat.mean())))
    ax.set_title("arrival time (rise of 0.5 m above the initial level)", fontsize=9)
    return _save(fig, figdir, f"{tag}_aonae_arrival.png")


# ------------------------------------------------------------------ BP1, BP4, dam break (analytic.py)

def _profile_panels(figdir, name, prof, unit, ref_label, title, xlim):
    """One panel per profile: model and reference eta/d against x/d (x positive seaward)."""
    ncol = 4 if len(prof) > 4 else len(prof)
    nrow = -(-len(prof) // ncol)
    fig, axs = plt.subplots(nrow, ncol, figsize=(3.2 * ncol, 2.6 * nrow), squeeze=False)
    for ax, (t, e) in zip(axs.ravel(), prof.items()):
        ax.plot(e["x"], e["ref"], "k.", ms=3, label=ref_label)
        ax.plot(e["x"], e["model"], "r-", lw=1, label="scarp")
        vals = np.concatenate([e["ref"], e["model"]])
        lo, hi = np.nanmin(vals), np.nanmax(vals)
        xb = np.linspace(*xlim, 200)
        ax.plot(xb, np.maximum(-xb / 19.85, -1.0), color="0.5", lw=0.8)      # the beach, z = -x / cot(beta)
        ax.set_ylim(lo - 0.1 * (hi - lo), hi + 0.1 * (hi - lo))
        ax.set_xlim(*xlim)
        ax.set_title(f"t/{unit} = {t}: NRMSD {100 * e['nrmsd']:.1f}%, MAX {100 * e['max']:+.1f}%", fontsize=8)
        ax.grid(alpha=0.3)
    for ax in axs.ravel()[len(prof):]:
        ax.set_visible(False)
    for ax in axs[-1]:
        ax.set_xlabel("x/d (seaward of the initial shoreline)")
    for ax in axs[:, 0]:
        ax.set_ylabel("eta/d")
    axs[0, 0].legend(fontsize=7)
    fig.suptitle(title, fontsize=10, y=1.02)
    return _save(fig, figdir, name)


def bp01_profiles(figdir, prof):
    return _profile_panels(figdir, "bp01_profiles.png", prof, "tau", "analytic (canonical_profiles.txt)",
                           "BP1: solitary wave H/d = 0.019 on a 1:19.85 beach, profiles", (-3, 25))


def bp01_gauges(figdir, gauges):
    fig, axs = plt.subplots(1, 2, figsize=(11, 3.2))
    for ax, (x, e) in zip(axs, gauges.items()):
        ax.plot(e["x"], e["ref"], "k-", lw=1.5, label="analytic (canonical_ts.txt)")
        ax.plot(e["x"], e["model"], "r--", lw=1, label="scarp (gaps: model dry)")
        ax.set_xlabel("t/tau")
        ax.set_ylabel("eta/d")
        ax.set_title(f"x/d = {x}: NRMSD {100 * e['nrmsd']:.1f}%, MAX {100 * e['max']:+.1f}%", fontsize=9)
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=7)
    fig.suptitle("BP1: water level at the two gauges", fontsize=10)
    return _save(fig, figdir, "bp01_gauges.png")


def bp04_profiles(figdir, case, prof):
    hd = {"0185": "0.0185", "30": "0.3"}[case]
    return _profile_panels(figdir, f"bp04_{case}_profiles.png", prof, "T", "lab (profs/)",
                           f"BP4: solitary wave H/d = {hd} on the 1:19.85 lab beach, profiles", (-3, 25 if case == "0185" else 15))


def dambreak(figdir, res):
    fig, axs = plt.subplots(1, 2, figsize=(11, 3.4))
    for ax, (k, title) in zip(axs, (("ritter", "dry bed (Ritter)"), ("stoker", "wet bed h_r = 0.5 m (Stoker)"))):
        p = res[k]["profile"]
        ax.plot(p["x_m"], p["exact_h_m"], "k-", lw=1.5, label="exact")
        ax.plot(p["x_m"], p["model_h_m"], "r--", lw=1, label="scarp (dx = 1 m)")
        if k == "stoker":
            f = res[k]["figs"]
            ax.axhline(f["h_star"], color="b", lw=0.8, ls=":", label="invariant-continuous state h*")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("depth (m)")
        ax.set_title(f"dam break h0 = 2.5 m, t = 36 s: {title}", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    return _save(fig, figdir, "dambreak.png")


# ------------------------------------------------------------------ BP9 boxes (bp09_boxes.py)

def bp09_boxes(figdir, name, grids, boxes, pts):
    """The boxes on the Okushiri grid (OK03) and on the Aonae (AO15m) and Monai (MB06m) grids, coloured by
    their error; survey points as dots."""
    import matplotlib.patches as mpatches
    mb, ao, ok = grids
    fig, axs = plt.subplots(1, 3, figsize=(15, 7.5), gridspec_kw=dict(width_ratios=[1.2, 1, 1]))
    cmap, norm = plt.get_cmap("RdYlGn_r"), matplotlib.colors.Normalize(0, 1)
    for ax, g, title in ((axs[0], ok, "Okushiri (OK03), 1.5 km boxes"), (axs[1], ao, "Aonae (AO15m), 120 m boxes"),
                         (axs[2], mb, "Monai (MB06m), 120 m boxes")):
        # land grey, flooded land blue, sea white
        shade = np.where(g.flooded, 0.75, np.where(g.dep < 0, 0.15, np.nan))
        ax.pcolormesh(g.lon, g.lat, shade, cmap="Blues", vmin=0, vmax=1, shading="auto")
        ax.contour(g.lon, g.lat, g.dep, levels=[0.0], colors="k", linewidths=0.4)
        for b in boxes:
            if not g.contains(b["lon"], b["lat"]) or b["error"] is None:
                continue
            ax.add_patch(mpatches.Rectangle((b["lon"] - b["half_lon"], b["lat"] - b["half_lat"]), 2 * b["half_lon"],
                                            2 * b["half_lat"], fill=False, lw=1.2 if b["grid"] == "OK03" else 0.8,
                                            ec=cmap(norm(min(b["error"], 1.0))), zorder=4))
        sel = [q for q in pts if g.contains(q[0], q[1])]
        ax.plot([q[0] for q in sel], [q[1] for q in sel], "k.", ms=2, zorder=5)
        ax.set_aspect(1.0 / np.cos(np.radians(g.lat.mean())))
        ax.set_xlim(g.lon[0], g.lon[-1])
        ax.set_ylim(g.lat[0], g.lat[-1])
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("lon (deg E)")
        ax.ticklabel_format(useOffset=False)
        ax.tick_params(labelsize=7)
        ax.locator_params(axis="x", nbins=4)
    axs[0].set_ylabel("lat (deg N)")
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=axs.tolist(), shrink=0.6, label="box error |mean model - mean obs| / mean obs (1 = 100% or more)")
    fig.suptitle("BP9: runup boxes around the reference points (survey points registered with the SWALS offsets, "
                 "land light, flooded land dark blue)", fontsize=10)
    return _save(fig, figdir, name)
