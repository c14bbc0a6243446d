"""Figures of a replayed plan (matplotlib, Agg), on a UTC time axis, one panel per satellite.

* ``energy.png``: stored energy [Wh] with the floor and the capacity, SoC [%] on the right
  axis (seed 002 Fig. 3a);
* ``data.png``: raw and downlink buffers and the cumulative downlinked data [Mbit] (Fig. 3b);
* ``rates.png``: collection, processing and downlink rates [bit/s], log scale (Fig. 2b);
* ``modes.png``: a Gantt chart of the commands flown, drawn from the ``commands.csv`` rows
  (:mod:`swarmsched.report.commands`, read back by :mod:`swarmsched.problem.commands`): one
  row per mode of the model, unused modes included, and a row of slews; a keyed block's
  set-up (keyed, no data) hatched, its data rows edged (a command shorter than
  :data:`MIN_BAR_SHARE` of the horizon is drawn that wide, so that it shows).

Every panel shades the satellite's eclipses (grey) and its access windows (green: used by the
plan, blue: not used).  Every number comes from the replay (``Trace``) except the commands,
which are the plan's ``commands.csv``.  Files are written atomically
(:func:`swarmsched.files.save_figure`).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from swarmsched.constants import J_PER_WH
from swarmsched.files import save_figure
from swarmsched.problem.commands import parse_commands
from swarmsched.report.commands import command_rows
from swarmsched.report.tables import rows_to_csv

__all__ = ["plan_figures", "write_figures", "FIGURE_NAMES"]

#: File names of :func:`write_figures`, in order.
FIGURE_NAMES = ("energy.png", "data.png", "rates.png", "modes.png")

#: Narrowest bar of the mode Gantt, as a share of the horizon [-].
MIN_BAR_SHARE = 1.0 / 800.0

#: tab20 colours of the mode bars, without the light blue, greens and greys of the shading.
MODE_COLORS = tuple(i for i in range(20) if i not in (1, 4, 5, 14, 15))

ECLIPSE_COLOR = "0.85"
USED_PASS_COLOR = "#7fc97f"
UNUSED_PASS_COLOR = "#a6cee3"


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _axis_times(built, n: int) -> np.ndarray:
    """Matplotlib date numbers of the first ``n`` step boundaries (UTC)."""
    from datetime import timedelta

    import matplotlib.dates as mdates
    t0 = built.times_utc[0]
    dt = built.problem.step_s
    return mdates.date2num([t0 + timedelta(seconds=k * dt) for k in range(n)])


def _utc_axis(ax) -> None:
    from datetime import timezone

    import matplotlib.dates as mdates
    loc = mdates.AutoDateLocator(tz=timezone.utc, maxticks=10)
    ax.xaxis.set_major_locator(loc)
    ax.xaxis.set_major_formatter(mdates.ConciseDateFormatter(loc, tz=timezone.utc))


def _shade(ax, built, sat: str, used: set) -> None:
    """Eclipses and access windows of one satellite as vertical bands (one collection per kind)."""
    import matplotlib.dates as mdates

    def spans(pairs):
        return [(mdates.date2num(a), mdates.date2num(b) - mdates.date2num(a)) for a, b in pairs]

    eclipses = [(e.entry_utc, e.exit_utc) for e in built.geometry.eclipses if e.satellite == sat]
    mine = [w for w in built.windows if w.satellite == sat]
    on = [(w.aos_utc, w.los_utc) for w in mine if (w.satellite, w.station, w.aos_utc) in used]
    off = [(w.aos_utc, w.los_utc) for w in mine if (w.satellite, w.station, w.aos_utc) not in used]
    band = ax.get_xaxis_transform()                     # x in dates, y in axes fraction
    for pairs, color, alpha in ((eclipses, ECLIPSE_COLOR, 1.0), (on, USED_PASS_COLOR, 0.6),
                                (off, UNUSED_PASS_COLOR, 0.6)):
        if pairs:
            ax.broken_barh(spans(pairs), (0.0, 1.0), transform=band, facecolors=color, alpha=alpha,
                           lw=0, zorder=0)


def _used_windows(built, trace) -> set:
    """(satellite, station, AOS) of the windows that carry more than one bit in the replay."""
    p = built.problem
    dt = p.step_s
    start = built.times_utc[0]
    st = {n: g for g, n in enumerate(p.station_names)}
    sat = {n: s for s, n in enumerate(p.satellite_names)}
    out = set()
    for w in built.windows:
        k0 = max(int(np.floor((w.aos_utc - start).total_seconds() / dt)), 0)
        k1 = min(int(np.ceil((w.los_utc - start).total_seconds() / dt)), p.n_steps)
        if trace.bits[sat[w.satellite], k0:k1, st[w.station]].sum() > 1.0:
            out.add((w.satellite, w.station, w.aos_utc))
    return out


def _legend_patches():
    from matplotlib.patches import Patch
    return [Patch(color=ECLIPSE_COLOR, label="eclipse"), Patch(color=USED_PASS_COLOR, alpha=0.6, label="pass used"),
            Patch(color=UNUSED_PASS_COLOR, alpha=0.6, label="pass not used")]


def _panels(plt, n_sat: int, height_in: float, title: str):
    fig, axes = plt.subplots(n_sat, 1, figsize=(11, 0.8 + height_in * n_sat), sharex=True, squeeze=False)
    axes[0, 0].set_title(title, fontsize=11, loc="left", pad=22)
    return fig, axes[:, 0]


def _legend(ax, handles) -> None:
    """One legend row above the first panel, clear of the curves."""
    ax.legend(handles=handles, fontsize=7, loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=len(handles),
              frameon=False, borderaxespad=0.2)


def _series_figure(built, trace, height_in: float, title: str, draw):
    """One panel per satellite over the step boundaries, shaded: ``draw(ax, s, name, x)`` plots."""
    plt = _plt()
    p = built.problem
    x = _axis_times(built, p.n_steps + 1)
    used = _used_windows(built, trace)
    fig, axes = _panels(plt, p.n_sat, height_in, title)
    for s, (ax, name) in enumerate(zip(axes, p.satellite_names)):
        _shade(ax, built, name, used)
        draw(ax, s, name, x)
        ax.set_xlim(x[0], x[-1])
        _utc_axis(ax)
    _legend(axes[0], axes[0].get_legend_handles_labels()[0] + _legend_patches())
    axes[-1].set_xlabel("UTC")
    fig.tight_layout()
    return fig


def energy_figure(built, schedule, trace):
    """Stored energy [Wh] and SoC [%] per satellite, floor dashed, capacity dotted."""
    p = built.problem

    def draw(ax, s, name, x):
        cap_wh = p.battery_capacity_j[s] / J_PER_WH
        ax.plot(x, trace.energy_j[s] / J_PER_WH, color="C0", lw=1.2, label="stored energy")
        ax.axhline(p.battery_min_j[s] / J_PER_WH, color="r", ls="--", lw=0.8, label="floor")
        ax.axhline(cap_wh, color="g", ls=":", lw=0.8, label="capacity")
        lo = min(p.battery_min_j[s], trace.energy_j[s].min()) / J_PER_WH
        ax.set_ylim(max(0.0, lo - 0.05 * cap_wh), 1.03 * cap_wh)
        ax.set_ylabel(f"{name}\nenergy [Wh]")
        right = ax.twinx()
        right.set_ylim(*(np.array(ax.get_ylim()) / cap_wh * 100.0))
        right.set_ylabel("SoC [%]")

    return _series_figure(built, trace, 3.0, f"{schedule.method} / {schedule.fidelity}: battery", draw)


def data_figure(built, schedule, trace):
    """Raw and downlink buffers and cumulative downlinked data [Mbit] per satellite."""
    def draw(ax, s, name, x):
        cum = np.concatenate([[0.0], np.cumsum(trace.bits[s].sum(axis=(1, 2)))])
        ax.plot(x, trace.raw_bits[s] / 1e6, color="C1", lw=1.2, label="raw buffer")
        ax.plot(x, trace.downlink_buffer_bits[s] / 1e6, color="C0", lw=1.2, label="downlink buffer")
        ax.plot(x, cum / 1e6, color="k", ls="--", lw=1.0, label="downlinked (cumulative)")
        ax.set_ylabel(f"{name}\ndata [Mbit]")

    return _series_figure(built, trace, 3.0, "data on board and downlinked", draw)


def _rate_segments(ax, x: np.ndarray, series: np.ndarray, color, label: str) -> None:
    """A step-mean series as horizontal segments, one per run of equal positive values (log-safe)."""
    from matplotlib.collections import LineCollection
    on = series > 0
    # a run starts where the value changes or the series switches on
    start = np.flatnonzero(on & np.concatenate([[True], (series[1:] != series[:-1]) | ~on[:-1]]))
    stop = np.append(start[1:], series.size)
    segs = []
    for a, b in zip(start, stop):
        b = a + int(np.argmin(np.append(series[a:b] == series[a], False)))   # end of the equal run
        segs.append([(x[a], series[a]), (x[b], series[a])])
    ax.add_collection(LineCollection(segs, colors=color, linewidths=2.5, label=label))
    ax.update_datalim(np.array([p for seg in segs for p in seg]))
    ax.autoscale_view()


def rates_figure(built, schedule, trace):
    """Collection, processing and downlink rates [bit/s] per satellite (step means, log scale)."""
    dt = built.problem.step_s

    def draw(ax, s, name, x):
        drawn = False
        for color, label, series in (("C1", "collection", trace.collected_bits[s] / dt),
                                     ("C2", "processing", trace.processed_bits[s] / dt),
                                     ("C0", "downlink", trace.bits[s].sum(axis=(1, 2)) / dt)):
            if (series > 0).any():
                _rate_segments(ax, x, series, color, label)
                drawn = True
        if drawn:
            ax.set_yscale("log")
        ax.set_ylabel(f"{name}\nrate [bit/s]")

    return _series_figure(built, trace, 2.6, "rates (step means)", draw)


def _bar(c, t0: float, horizon_s: float) -> tuple[float, float]:
    return t0 + c.start_s / 86400.0, max(c.end_s - c.start_s, MIN_BAR_SHARE * horizon_s) / 86400.0


def _gantt_panel(ax, p, cmds: list, t0: float, cmap) -> tuple[set, set]:
    """One satellite's commands as bars: each mode a row (a keyed row's set-up hatched, its data
    edged), the slews on a last row; ``(modes flown, kinds drawn among set-up, data, slew)``."""
    bars: dict[int, list] = {}
    setup, data, slews = [], [], []
    for c in cmds:
        bar = _bar(c, t0, p.horizon_s)
        if c.is_slew:
            slews.append(bar)
            continue
        m = p.mode_names.index(c.mode)
        bars.setdefault(m, []).append(bar)
        if c.radios and c.stations:
            (data if c.sends else setup).append((m, bar))
    for m, spans in bars.items():
        ax.broken_barh(spans, (m - 0.4, 0.8), color=cmap(MODE_COLORS[m % len(MODE_COLORS)]), lw=0, zorder=2)
    for m, bar in setup:
        ax.broken_barh([bar], (m - 0.4, 0.8), facecolor="white", edgecolor="0.2", hatch="////", lw=0.6, zorder=3)
    for m, bar in data:
        ax.broken_barh([bar], (m - 0.4, 0.8), facecolor="none", edgecolor="black", lw=0.9, zorder=3)
    if slews:
        ax.broken_barh(slews, (p.n_modes - 0.4, 0.8), facecolor="0.45", edgecolor="0.2", hatch="xx", lw=0.4,
                       zorder=2)
    kinds = {k for k, on in (("set-up", setup), ("data", data), ("slew", slews)) if on}
    return set(bars), kinds


def _gantt_patches(kinds: set) -> list:
    from matplotlib.patches import Patch
    patches = {"set-up": Patch(facecolor="white", edgecolor="0.2", hatch="////", label="set-up (keyed, no data)"),
               "data": Patch(facecolor="none", edgecolor="black", label="data"),
               "slew": Patch(facecolor="0.45", edgecolor="0.2", hatch="xx", label="slew")}
    return [v for k, v in patches.items() if k in kinds]


def plan_commands(built, schedule, trace) -> list:
    """The plan's ``commands.csv`` rows (:func:`~swarmsched.report.commands.command_rows`) read
    back by the one parser (:func:`swarmsched.problem.commands.parse_commands`)."""
    text = rows_to_csv(command_rows(built, schedule, trace))
    return parse_commands(text, "commands.csv", built.times_utc[0]) if text else []


def modes_figure(built, schedule, trace, commands: list | None = None):
    """Gantt chart of the commands (``commands.csv`` as written, or ``commands``: parsed rows),
    every mode of the model a row, slews on a row of their own, each keyed block's set-up
    hatched and its data edged."""
    import matplotlib.dates as mdates

    plt = _plt()
    p = built.problem
    cmds = plan_commands(built, schedule, trace) if commands is None else commands
    used = _used_windows(built, trace)
    cmap = plt.get_cmap("tab20")
    t0 = mdates.date2num(built.times_utc[0])
    slewing = any(c.is_slew for c in cmds)
    rows = p.n_modes + int(slewing)
    fig, axes = _panels(plt, p.n_sat, 0.7 + 0.14 * rows, "modes flown (commands.csv)")
    kinds: set = set()
    for ax, name in zip(axes, p.satellite_names):
        _shade(ax, built, name, used)
        flown, drawn = _gantt_panel(ax, p, [c for c in cmds if c.satellite == name], t0, cmap)
        kinds |= drawn
        ax.set_yticks(range(rows))
        ax.set_yticklabels(list(p.mode_names) + (["slew"] if slewing else []), fontsize=7)
        for m, label in enumerate(ax.get_yticklabels()[:p.n_modes]):
            if m not in flown:
                label.set_color("0.55")         # never flown in this plan
        ax.set_ylim(rows - 0.5, -0.5)
        ax.set_xlim(t0, t0 + p.horizon_s / 86400.0)
        ax.set_ylabel(name)
        _utc_axis(ax)
    _legend(axes[0], _legend_patches() + _gantt_patches(kinds))
    axes[-1].set_xlabel("UTC (grey labels: modes not flown)")
    fig.tight_layout()
    return fig


def plan_figures(built, schedule, trace) -> dict:
    """``{file name: matplotlib Figure}`` for :data:`FIGURE_NAMES` (the caller closes them)."""
    makers = (energy_figure, data_figure, rates_figure, modes_figure)
    figs = {name: make(built, schedule, trace) for name, make in zip(FIGURE_NAMES, makers)}
    frozen = int(schedule.info.get("frozen_steps", 0) or 0)
    if frozen:
        for fig in figs.values():
            _mark_frozen(fig, built, frozen)
    return figs


def _mark_frozen(fig, built, steps: int) -> None:
    """Hatch the frozen span (the kept plan's commands) on every axis of ``fig``."""
    from datetime import timedelta

    import matplotlib.dates as mdates
    start = built.times_utc[0]
    end = start + timedelta(seconds=steps * built.problem.step_s)
    for i, ax in enumerate(fig.axes):
        lo, hi = mdates.date2num(start), mdates.date2num(end)
        if ax.get_xlim()[1] < lo - 1:       # an axis not on the clock (hours from the start)
            lo, hi = 0.0, steps * built.problem.step_s / 3600.0
        ax.axvspan(lo, hi, facecolor="none", edgecolor="0.72", hatch="//", linewidth=0,
                   label="frozen (kept commands)" if i == 0 else None, zorder=0.5)


def write_figures(out_dir: str | Path, built, schedule, trace) -> list[str]:
    """Write the four PNGs of :data:`FIGURE_NAMES` into ``out_dir``; returns their paths."""
    out = Path(out_dir)
    paths = []
    for name, fig in plan_figures(built, schedule, trace).items():
        save_figure(fig, out / name, dpi=110)
        paths.append(str(out / name))
    return paths
