"""Seed 002 Fig. 5 / Fig. 8-style figures: battery energy and data downlinked over the day.

One column of panels per group (e.g. the greedy heuristic and the optimum side by
side), two rows: (a) energy stored in the on-board battery [kJ], (b) cumulative data
downlinked [Mbit]; one curve per case (a data-rate factor, a mean link efficiency).
The inputs are plain per-case traces (:func:`trace_series`), so sweeps (whose rows
carry them as JSON text, :func:`trace_json`) and Monte Carlo runs (mean over runs,
:func:`mean_series`) draw the same way.  Files are written through a temporary file
and a rename.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from swarmsched.files import save_figure

__all__ = ["trace_series", "trace_json", "series_from_json", "mean_series", "trace_figure", "pass_loss_figure",
           "SAMPLE_EVERY_S"]

#: Sampling of the stored series [s]: 10 min resolves the 7-10 min passes' steps of the
#: cumulative data curve well enough for a figure and keeps a sweep row small (145 points/day).
SAMPLE_EVERY_S = 600.0


def trace_series(trace, step_s: float, every_s: float = SAMPLE_EVERY_S, floor_j=None) -> dict:
    """Time series of a replay (``swarmsched.judge.simulate`` Trace), summed over satellites.

    Returns ``{"t_h": [h], "energy_kj": [kJ], "soc": [-], "downlinked_mbit": [Mbit]}`` at
    the step boundaries every ``every_s`` (and the last); ``floor_kj`` when ``floor_j`` is given.
    """
    energy = np.asarray(trace.energy_j, float).sum(axis=0)                    # (T+1,)
    soc = np.asarray(trace.soc, float).min(axis=0)
    bits = np.concatenate([[0.0], np.cumsum(np.asarray(trace.bits, float).sum(axis=(0, 2, 3)))])
    T1 = energy.size
    stride = max(int(round(every_s / step_s)), 1)
    idx = np.unique(np.concatenate([np.arange(0, T1, stride), [T1 - 1]]))
    out = {"t_h": (idx * step_s / 3600.0).round(6).tolist(),
           "energy_kj": (energy[idx] / 1e3).round(6).tolist(),
           "soc": soc[idx].round(6).tolist(),
           "downlinked_mbit": (bits[idx] / 1e6).round(6).tolist()}
    if floor_j is not None:
        out["floor_kj"] = float(np.sum(floor_j)) / 1e3
    return out


def trace_json(series: Mapping) -> str:
    """Compact JSON text of a series (one CSV cell)."""
    return json.dumps(series, separators=(",", ":"))


def series_from_json(text) -> dict | None:
    """The series of a sweep cell, or None for an empty / missing cell."""
    if not isinstance(text, str) or not text.strip():
        return None
    return json.loads(text)


def mean_series(series: Sequence[Mapping]) -> dict:
    """Mean over runs (same time base) of energy, SoC and cumulative data, with P5/P95 of data."""
    t = series[0]["t_h"]
    out = {"t_h": list(t)}
    for key in ("energy_kj", "soc", "downlinked_mbit"):
        stack = np.array([s[key] for s in series], float)
        out[key] = stack.mean(axis=0).tolist()
        if key == "downlinked_mbit":
            out["downlinked_mbit_p5"] = np.percentile(stack, 5, axis=0).tolist()
            out["downlinked_mbit_p95"] = np.percentile(stack, 95, axis=0).tolist()
    if "floor_kj" in series[0]:
        out["floor_kj"] = series[0]["floor_kj"]
    return out


def trace_figure(groups: Mapping[str, Sequence[tuple[str, Mapping]]], out: str | Path, *,
                 title: str = "", legend_title: str = "") -> Path:
    """Write a Fig. 5 / Fig. 8-style figure.

    Parameters
    ----------
    groups : ``{column title: [(case label, series), ...]}``; series as from
        :func:`trace_series` or :func:`mean_series` (a P5-P95 band is drawn when present)
    out : .png, .pdf or .svg file
    title, legend_title : figure title; legend heading (e.g. ``"f_dr"``)
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(groups)
    fig, axes = plt.subplots(2, len(names), figsize=(5.2 * len(names), 7.0), sharex=True, sharey="row",
                             squeeze=False)
    for j, name in enumerate(names):
        a, b = axes[0, j], axes[1, j]
        floor = None
        for label, s in groups[name]:
            line, = a.plot(s["t_h"], s["energy_kj"], label=str(label))
            b.plot(s["t_h"], s["downlinked_mbit"], color=line.get_color(), label=str(label))
            if "downlinked_mbit_p5" in s:
                b.fill_between(s["t_h"], s["downlinked_mbit_p5"], s["downlinked_mbit_p95"],
                               color=line.get_color(), alpha=0.15, linewidth=0)
            floor = s.get("floor_kj", floor)
        if floor is not None:
            a.axhline(floor, color="0.4", linestyle="--", linewidth=0.8, label="floor")
        a.set_title(f"{name}\na) energy stored in on-board battery")
        b.set_title("b) data downlinked")
        a.set_ylabel("energy [kJ]")
        b.set_ylabel("data downlinked [Mbit]")
        b.set_xlabel("time [h]")
        a.grid(alpha=0.3)
        b.grid(alpha=0.3)
        b.legend(title=legend_title or None, fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    out = Path(out)
    save_figure(fig, out)
    return out


def pass_loss_figure(result: Mapping, out: str | Path, *, title: str) -> None:
    """Distributions of the downlinked data of each plan flown through the same loss
    patterns (:func:`swarmsched.uncertainty.passloss.run_pass_loss`): histogram and CDF,
    with each plan's P5 and mean marked."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    per_run = result["per_run"]
    allv = np.concatenate([np.asarray(v, float) for v in per_run.values()]) / 1e6
    bins = np.linspace(allv.min(), allv.max() if allv.max() > allv.min() else allv.min() + 1.0, 25)
    for i, (name, values) in enumerate(per_run.items()):
        x = np.sort(np.asarray(values, float) / 1e6)
        summ = result["plans"][name]
        color = f"C{i}"
        label = f"{name}: mean {summ['mean_bits'] / 1e6:.0f}, P5 {summ['p5_bits'] / 1e6:.0f} Mbit"
        a.hist(x, bins=bins, alpha=0.5, color=color, label=label)
        b.plot(x, np.arange(1, x.size + 1) / x.size, drawstyle="steps-post", color=color, label=label)
        b.axvline(summ["p5_bits"] / 1e6, color=color, ls=":", lw=1)
        b.axvline(summ["mean_bits"] / 1e6, color=color, ls="--", lw=1)
    b.axhline(0.05, color="grey", lw=0.8)
    a.set_xlabel("downlinked data [Mbit]")
    a.set_ylabel("runs")
    b.set_xlabel("downlinked data [Mbit]")
    b.set_ylabel("fraction of runs at or below")
    b.text(0.99, 0.02, "dotted: P5, dashed: mean", transform=b.transAxes, ha="right", fontsize=8)
    a.legend(fontsize=8, loc="upper left")
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, Path(out))
