"""Figures of a replayed plan (matplotlib, Agg): like seed 002 Figs. 2-3, plus a mode Gantt chart.

* ``energy.png``: battery energy [kJ] and SoC with the floor and capacity (Fig. 3a);
* ``data.png``: raw and downlink buffers [Mbit] and cumulative downlinked bits (Fig. 3b);
* ``rates.png``: collection, processing and downlink rates [bit/s], log scale (Fig. 2b);
* ``modes.png``: which mode each satellite flies (duty per step), a Gantt chart.

Each is written to a temporary file and renamed.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from swarmsched.files import save_figure

__all__ = ["write_figures"]


def _hours(p):
    return np.arange(p.n_steps + 1) * p.step_s / 3600.0


def write_figures(out_dir: str | Path, built, schedule, trace) -> list[str]:
    """Write the four PNGs into ``out_dir``; returns their paths."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    p = built.problem
    out = Path(out_dir)
    h = _hours(p)
    hs = h[:-1]
    dt = p.step_s
    paths = []

    def save(fig, name):
        path = out / name
        save_figure(fig, path, dpi=110)
        paths.append(str(path))

    fig, ax = plt.subplots(figsize=(9, 4))
    for s, name in enumerate(p.satellite_names):
        ax.plot(h, trace.energy_j[s] / 1e3, label=f"{name}")
        ax.axhline(p.battery_min_j[s] / 1e3, color="r", ls="--", lw=0.8)
        ax.axhline(p.battery_capacity_j[s] / 1e3, color="g", ls=":", lw=0.8)
    ax.set_xlabel("time since start [h]")
    ax.set_ylabel("stored energy [kJ]")
    ax.set_title(f"{schedule.method} / {schedule.fidelity}: battery (floor dashed, capacity dotted)")
    ax.legend(fontsize=8)
    save(fig, "energy.png")

    fig, ax = plt.subplots(figsize=(9, 4))
    for s, name in enumerate(p.satellite_names):
        ax.plot(h, trace.downlink_buffer_bits[s] / 1e6, label=f"{name} downlink buffer")
        cum = np.concatenate([[0.0], np.cumsum(trace.bits[s].sum(axis=(1, 2)))])
        ax.plot(h, cum / 1e6, ls="--", label=f"{name} downlinked (cumulative)")
    ax.set_xlabel("time since start [h]")
    ax.set_ylabel("data [Mbit]")
    ax.legend(fontsize=8)
    save(fig, "data.png")

    fig, ax = plt.subplots(figsize=(9, 4))
    for s, name in enumerate(p.satellite_names):
        for label, series in (("collection", trace.collected_bits[s] / dt),
                              ("processing", trace.processed_bits[s] / dt),
                              ("downlink", trace.bits[s].sum(axis=(1, 2)) / dt)):
            y = np.where(series > 0, series, np.nan)
            if np.isfinite(y).any():
                ax.step(hs, y, where="post", label=f"{name} {label}")
    ax.set_yscale("log")
    ax.set_xlabel("time since start [h]")
    ax.set_ylabel("rate [bit/s]")
    ax.legend(fontsize=8)
    save(fig, "rates.png")

    fig, ax = plt.subplots(figsize=(10, 1.0 + 0.6 * p.n_sat * p.n_modes / 3))
    cmap = plt.get_cmap("tab20")
    yt, yl = [], []
    for s, name in enumerate(p.satellite_names):
        for m, mode in enumerate(p.mode_names):
            y = s * (p.n_modes + 1) + m
            d = schedule.duty[s, :, m]
            on = np.flatnonzero(d > 1e-6)
            if on.size == 0:
                continue
            ax.bar(hs[on], np.full(on.size, 0.8), width=dt / 3600.0, bottom=y - 0.4, align="edge",
                   color=cmap(m % 20), alpha=np.clip(0.3 + 0.7 * d[on].mean(), 0, 1), lw=0)
            yt.append(y)
            yl.append(f"{name}: {mode}" if p.n_sat > 1 else mode)
    ax.set_yticks(yt)
    ax.set_yticklabels(yl, fontsize=7)
    ax.set_xlabel("time since start [h]")
    ax.set_title("modes flown")
    fig.tight_layout()
    save(fig, "modes.png")
    return paths
