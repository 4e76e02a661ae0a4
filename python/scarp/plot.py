"""scarp plot OUTDIR [--out DIR] [--frames FIRST:LAST] [--fps N] [--grid NAME]...: the pictures of a run.

For every grid of the run in OUTDIR (a `scarp run`'s or scarp.run's outputs), into DIR (default OUTDIR):
  <grid>_maxima.png     maximum elevation over the sea and inundation depth on land, the initial shoreline,
                        the gauges, colour bars with units (a profile along the grid for a grid of one row)
  <grid>_arrival.png    first-arrival time in minutes after the event start, with contours
  <grid>_gauges.png     every gauge's water level, with the observations the case names ([[gauge]] observations)
  <grid>_animation.mp4  the frames' water level with the model time on each (ffmpeg), or .gif without ffmpeg
Matplotlib only (no Cartopy): lon/lat grids get the aspect of their mean latitude. docs/python.md shows them."""
import argparse
import math
import os
import sys

import numpy as np
import xarray as xr
from matplotlib import animation, colors, ticker
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .observations import case_observations
from .results import grid_names

FIGSIZE_IN, DPI = (8.0, 6.0), 120      # every picture: 960 x 720 pixels
ANIMATION_DPI = 80                      # animations: 640 x 480 pixels
MAX_ANIMATION_FRAMES = 200              # more frames selected are thinned evenly to this many
SEA_CMAP, LAND_CMAP, ARRIVAL_CMAP, ETA_CMAP = "viridis", "Reds", "plasma_r", "RdBu_r"
LAND_COLOUR = "#d4d4d4"                 # land never flooded
GAUGE_STYLE = dict(marker="^", markersize=7, markerfacecolor="white", markeredgecolor="black", linestyle="none")


class Grid:
    """One grid's outputs (opened with times as seconds after the event start) and its geometry.
    x, y: node coordinates (m, or degrees east/north); depth[j, i]: still-water depth, m (negative on land)."""

    def __init__(self, directory, name):
        self.name = name
        open_ = lambda kind: _open(os.path.join(directory, f"{name}_{kind}.nc"))
        self.maxima, self.frames, self.gauges = open_("maxima"), open_("frames"), open_("gauges")
        self.spherical = "lon" in self.maxima.variables  # coordinates lon, lat (degrees), else x, y (m)
        self.x_name, self.y_name = ("lon", "lat") if self.spherical else ("x", "y")
        self.x, self.y = self.maxima[self.x_name].values, self.maxima[self.y_name].values
        self.depth = self.maxima.depth.values.astype(np.float64)
        self.profile = self.depth.shape[0] == 1 or self.depth.shape[1] == 1  # a grid of one row or column
        self.title = str(self.maxima.attrs.get("title", "")).rsplit(": ", 1)[0]
        self.case_file = self.maxima.attrs.get("scarp_case_file", "")

    def close(self):
        for ds in (self.maxima, self.frames, self.gauges):
            if ds is not None:
                ds.close()

    def along(self):
        """A profile's coordinate and its label."""
        if self.depth.shape[0] == 1:
            return self.x, "longitude (degrees east)" if self.spherical else "x (m)"
        return self.y, "latitude (degrees north)" if self.spherical else "y (m)"

    def line(self, field):
        """A field of a profile grid along it."""
        return np.asarray(field, dtype=np.float64).ravel()


def _open(path):
    return xr.open_dataset(path, decode_times=False) if os.path.exists(path) else None


def _figure():
    fig = Figure(figsize=FIGSIZE_IN, dpi=DPI)
    FigureCanvasAgg(fig)
    return fig


def _save(fig, path):
    fig.savefig(path, dpi=DPI)  # no bbox_inches="tight": every picture has the same size
    return path


def _map_axes(fig, g):
    """Axes with the grid's coordinates: degrees scaled by the mean latitude (lon/lat aspect right), metres equal."""
    ax = fig.add_subplot(1, 1, 1)
    if g.spherical:
        ax.set_aspect(1.0 / math.cos(math.radians(float(np.mean(g.y)))))
        ax.set_xlabel("longitude (degrees east)")
        ax.set_ylabel("latitude (degrees north)")
    else:
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    ax.set_xlim(g.x[0], g.x[-1])
    ax.set_ylim(g.y[0], g.y[-1])
    ax.ticklabel_format(useOffset=False)  # 139.42, not 0.02 + 1.394e2
    return ax


def _land(ax, g):
    """Land (depth <= 0) in grey, and the initial shoreline as a black contour."""
    land = np.where(g.depth <= 0, 1.0, np.nan)
    ax.pcolormesh(g.x, g.y, land, cmap=colors.ListedColormap([LAND_COLOUR]), shading="nearest")
    if np.nanmin(g.depth) < 0 < np.nanmax(g.depth):
        ax.contour(g.x, g.y, g.depth, levels=[0.0], colors="black", linewidths=0.7)


def _gauges(ax, g, profile=False):
    """The gauges of this grid, marked and labelled."""
    if g.gauges is None:
        return
    names = [str(n) for n in g.gauges.station_name.values]
    xs, ys = g.gauges[g.x_name].values, g.gauges[g.y_name].values
    for k, name in enumerate(names):
        if profile:
            s = xs[k] if g.depth.shape[0] == 1 else ys[k]
            ax.axvline(s, color="grey", linewidth=0.6, linestyle=":")
            ax.annotate(name, (s, 1.0), xycoords=("data", "axes fraction"), xytext=(2, -12),
                        textcoords="offset points", fontsize=8, rotation=90, va="top")
        else:
            ax.plot(xs[k], ys[k], **GAUGE_STYLE)
            ax.annotate(name, (xs[k], ys[k]), xytext=(5, 4),
                        textcoords="offset points", fontsize=8,
                        bbox=dict(boxstyle="round,pad=0.15", facecolor="white", alpha=0.7, linewidth=0))


def _finite_range(values):
    finite = np.asarray(values, dtype=np.float64)
    finite = finite[np.isfinite(finite)]
    if finite.size == 0:
        return None
    lo, hi = float(finite.min()), float(finite.max())
    return (lo, hi) if hi > lo else (lo - 0.5 * abs(lo) - 1e-3, hi + 0.5 * abs(hi) + 1e-3)


def maxima_figure(g):
    """The maxima map: (figure, {"sea": (cmap, vmin, vmax), "land": ...}), the colour ranges being the data's."""
    fig = _figure()
    elevation = g.maxima.max_elevation.values.astype(np.float64)
    inundation = g.maxima.max_inundation_depth.values.astype(np.float64)
    if g.profile:
        return _maxima_profile(fig, g, elevation), {}
    ax = _map_axes(fig, g)
    _land(ax, g)
    ranges = {}
    sea = np.where(g.depth > 0, elevation, np.nan)
    for key, field, cmap, label in (("sea", sea, SEA_CMAP, "maximum elevation over the sea (m)"),
                                    ("land", inundation, LAND_CMAP, "maximum inundation depth on land (m)")):
        r = _finite_range(field)
        if r is None:
            continue
        mesh = ax.pcolormesh(g.x, g.y, field, cmap=cmap, vmin=r[0], vmax=r[1], shading="nearest")
        fig.colorbar(mesh, ax=ax, label=label, shrink=0.8, pad=0.02)
        ranges[key] = (cmap, r[0], r[1])
    if np.nanmin(g.depth) < 0 < np.nanmax(g.depth):  # the shoreline over the colours
        ax.contour(g.x, g.y, g.depth, levels=[0.0], colors="black", linewidths=0.7)
    _gauges(ax, g)
    ax.set_title(f"{g.name}: maximum elevation and inundation" + (f"\n{g.title}" if g.title else ""), fontsize=10)
    return fig, ranges


def _maxima_profile(fig, g, elevation):
    """A grid of one row: the ground, the initial sea level and the highest water level along it."""
    s, label = g.along()
    ground = -g.line(g.depth)
    ax = fig.add_subplot(1, 1, 1)
    ax.fill_between(s, ground, np.nanmin(ground), color=LAND_COLOUR, label="ground")
    ax.plot(s, np.where(ground < 0, 0.0, np.nan), color="tab:blue", linewidth=0.8, linestyle="--",
            label="initial sea level")
    ax.plot(s, g.line(elevation), color="tab:blue", linewidth=1.5, label="maximum water level")
    _profile_window(ax, s, ground, np.nanmax(np.abs(g.line(elevation))))
    _gauges(ax, g, profile=True)
    ax.set_xlabel(label)
    ax.set_ylabel("elevation (m)")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title(f"{g.name}: highest water level" + (f"\n{g.title}" if g.title else ""), fontsize=10)
    return fig


def _profile_window(ax, s, ground, height):
    """The part of a profile where a wave of `height` m shows: elevations -2 to 1.6 heights, where the ground is
    below 1.6 heights."""
    if not np.isfinite(height) or height <= 0:
        ax.set_xlim(s[0], s[-1])
        return
    ax.set_ylim(-2 * height, 1.6 * height)
    low = np.flatnonzero(ground < 1.6 * height)
    ax.set_xlim(s[low[0]] if low.size else s[0], s[-1])


def arrival_figure(g):
    """First-arrival time in minutes after the event start: (figure, (cmap, vmin, vmax) or None)."""
    fig = _figure()
    minutes = g.maxima.arrival_time.values.astype(np.float64) / 60.0
    r = _finite_range(minutes)
    threshold = g.maxima.arrival_time.attrs.get("threshold_m")
    what = f"first arrival (|eta| > {threshold:g} m)" if threshold is not None else "first arrival"
    if g.profile:
        s, label = g.along()
        ax = fig.add_subplot(1, 1, 1)
        ax.plot(s, g.line(minutes), color="tab:purple")
        ax.set_xlabel(label)
        ax.set_ylabel("minutes after the event start")
        ax.set_xlim(s[0], s[-1])
        _gauges(ax, g, profile=True)
        ax.set_title(f"{g.name}: {what}", fontsize=10)
        return fig, None
    ax = _map_axes(fig, g)
    _land(ax, g)
    if r is not None:
        mesh = ax.pcolormesh(g.x, g.y, minutes, cmap=ARRIVAL_CMAP, vmin=r[0], vmax=r[1], shading="nearest")
        fig.colorbar(mesh, ax=ax, label="first arrival (minutes after the event start)", shrink=0.8, pad=0.02)
        levels = ticker.MaxNLocator(8).tick_values(r[0], r[1])
        levels = levels[(levels > r[0]) & (levels < r[1])]
        if levels.size:
            lines = ax.contour(g.x, g.y, minutes, levels=levels, colors="black", linewidths=0.6)
            ax.clabel(lines, fmt="%g", fontsize=7)
    _gauges(ax, g)
    ax.set_title(f"{g.name}: {what}, minutes", fontsize=10)
    return fig, (ARRIVAL_CMAP, r[0], r[1]) if r else None


def _time_axis(seconds):
    """Minutes for runs longer than 10 minutes, else seconds: (scale, label)."""
    return (60.0, "minutes after the event start") if seconds.size and np.nanmax(seconds) > 600 else \
        (1.0, "seconds after the event start")


def gauges_figure(g, observations=None):
    """Every gauge's water level over time, one panel each, with the observations {name: (t_s, eta_m)}."""
    fig = _figure()
    names = [str(n) for n in g.gauges.station_name.values]
    t = g.gauges.time.values.astype(np.float64)
    scale, label = _time_axis(t)
    axes = fig.subplots(len(names), 1, sharex=True, squeeze=False)[:, 0]
    for k, (ax, name) in enumerate(zip(axes, names)):
        ax.plot(t / scale, g.gauges.eta.values[k], color="tab:blue", linewidth=1.0, label="scarp")
        if observations and name in observations:
            ot, oeta = observations[name]
            ax.plot(np.asarray(ot) / scale, oeta, "o-", color="black", markersize=2.5, linewidth=0.6,
                    label="observed")
            ax.legend(loc="upper right", fontsize=7)
        ax.set_ylabel("eta (m)", fontsize=8)
        ax.set_title(f"{name} (depth {float(g.gauges.depth.values[k]):.3g} m)", fontsize=8, loc="left")
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(label)
    fig.suptitle(f"{g.name}: gauges", fontsize=10)
    fig.tight_layout()
    return fig


def _time_text(t):
    """The model time of a frame: "t = 754.0 s (12:34 after the event start)"."""
    m, s = divmod(float(t), 60.0)
    h, m = divmod(int(m), 60)
    clock = f"{h}:{m:02d}:{s:04.1f}" if h else f"{m}:{s:04.1f}"
    return f"t = {float(t):.1f} s ({clock} after the event start)"


def frame_indices(count, frames=None):
    """The frames to animate: `frames` = "FIRST:LAST" (1-based, inclusive, either may be left out) of `count`,
    thinned evenly to at most MAX_ANIMATION_FRAMES."""
    first, last = 1, count
    if frames:
        a, sep, b = frames.partition(":")
        if not sep:
            raise ValueError(f"--frames {frames}: give FIRST:LAST (1-based, e.g. 10:200, :50 or 100:)")
        first, last = int(a) if a else 1, int(b) if b else count
        if not 1 <= first <= last <= count:
            raise ValueError(f"--frames {frames}: the run has frames 1 to {count}")
    chosen = np.arange(first - 1, last)
    if chosen.size > MAX_ANIMATION_FRAMES:
        chosen = chosen[np.unique(np.linspace(0, chosen.size - 1, MAX_ANIMATION_FRAMES).round().astype(int))]
    return chosen


def write_animation(g, path_stem, frames=None, fps=10):
    """The frames' water level as <path_stem>.mp4 (ffmpeg) or .gif (Pillow); returns the path."""
    eta = g.frames.eta
    chosen = frame_indices(eta.sizes["time"], frames)
    times = g.frames.time.values[chosen]
    vmax = max(float(np.nanmax(np.abs(eta.isel(time=int(k)).values))) for k in chosen) or 1.0
    fig = Figure(figsize=FIGSIZE_IN, dpi=ANIMATION_DPI)
    FigureCanvasAgg(fig)
    if g.profile:
        s, label = g.along()
        ground = -g.line(g.depth)
        ax = fig.add_subplot(1, 1, 1)
        ax.fill_between(s, ground, np.nanmin(ground), color=LAND_COLOUR)
        (line,) = ax.plot(s, g.line(eta.isel(time=int(chosen[0])).values), color="tab:blue")
        _profile_window(ax, s, ground, vmax)
        ax.set_xlabel(label)
        ax.set_ylabel("elevation (m)")
        draw = lambda k: line.set_ydata(g.line(eta.isel(time=int(k)).values))
    else:
        ax = _map_axes(fig, g)
        _land(ax, g)
        mesh = ax.pcolormesh(g.x, g.y, eta.isel(time=int(chosen[0])).values, cmap=ETA_CMAP, vmin=-vmax, vmax=vmax,
                             shading="nearest")
        fig.colorbar(mesh, ax=ax, label="water surface elevation eta (m)", shrink=0.8, pad=0.02)
        _gauges(ax, g)
        draw = lambda k: mesh.set_array(np.asarray(eta.isel(time=int(k)).values).ravel())
    title = ax.set_title("", fontsize=10)

    def frame(n):
        draw(chosen[n])
        title.set_text(f"{g.name}: {_time_text(times[n])}")
        return ()

    movie = animation.FuncAnimation(fig, frame, frames=len(chosen), blit=False)
    if animation.writers.is_available("ffmpeg"):
        path, writer = path_stem + ".mp4", animation.FFMpegWriter(fps=fps)
    else:
        path, writer = path_stem + ".gif", animation.PillowWriter(fps=fps)
    movie.save(path, writer=writer, dpi=ANIMATION_DPI)
    return path


def plot_outputs(directory, out=None, frames=None, fps=10, grids=None, animate=True, quiet=True):
    """Writes every picture of every grid (or of `grids`) of the run in `directory` into `out` (default: the same
    directory); returns the paths written."""
    out = os.fspath(out or directory)
    os.makedirs(out, exist_ok=True)
    names = grid_names(directory)
    if not names:
        raise FileNotFoundError(f"{directory}: no <grid>_maxima.nc: not the outputs of a scarp run")
    for name in grids or []:
        if name not in names:
            raise ValueError(f"--grid {name}: the run has the grids {', '.join(names)}")
    written = []
    for name in grids or names:
        g = Grid(directory, name)
        try:
            stem = os.path.join(out, name)
            written.append(_save(maxima_figure(g)[0], stem + "_maxima.png"))
            written.append(_save(arrival_figure(g)[0], stem + "_arrival.png"))
            if g.gauges is not None:
                obs = case_observations(g.case_file, name, directory)
                written.append(_save(gauges_figure(g, obs), stem + "_gauges.png"))
            if animate and g.frames is not None and "eta" in g.frames:
                written.append(write_animation(g, stem + "_animation", frames, fps))
        finally:
            g.close()
        if not quiet:
            for path in written:
                if os.path.basename(path).startswith(name + "_"):
                    print(f"wrote {path}")
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(prog="scarp plot", description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n", 1)[1])
    parser.add_argument("outdir", help="the output directory of a run (scarp run --out DIR)")
    parser.add_argument("--out", help="where to write the pictures (default: OUTDIR)")
    parser.add_argument("--frames", help="the frames to animate, FIRST:LAST, 1-based, inclusive (default: all; more "
                                         f"than {MAX_ANIMATION_FRAMES} are thinned evenly)")
    parser.add_argument("--fps", type=float, default=10, help="frames per second of the animation (default 10)")
    parser.add_argument("--grid", action="append", help="only this grid (repeat for more)")
    parser.add_argument("--no-animation", action="store_true", help="only the pictures")
    args = parser.parse_args(argv)
    if not args.fps > 0:
        parser.error(f"--fps {args.fps}: must be > 0")
    try:
        plot_outputs(args.outdir, args.out, args.frames, args.fps, args.grid, not args.no_animation, quiet=False)
    except (OSError, ValueError) as e:
        print(f"scarp: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
