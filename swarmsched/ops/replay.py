"""Predicted against measured: a plan's state of charge and buffers beside telemetry.

The plan's prediction is the step replay of its decisions (``schedule.npz`` on
``problem.npz``, :func:`swarmsched.judge.simulate.simulate`) at the step boundaries,
interpolated linearly to each telemetry timestamp.  Per satellite: the number of rows
compared, and for the SoC (points, 100 x fraction) and, where telemetry has them, the
raw and processed buffers (bits): the largest absolute difference, the RMS difference,
the bias (mean of measured minus predicted) and the first time the SoC difference exceeds
the threshold.  Rows outside the plan's span, or of satellites it does not fly, are
counted, not compared; a file with no row to compare is bad input (InputError: it says why).

:func:`export_telemetry` writes the plan's own prediction as a telemetry file, sampled every
``every_s`` and perturbed by a stated SoC offset and drift: the way to rehearse the loop (and
to test this comparison against a known difference).
"""
from __future__ import annotations

import csv
import io
from datetime import timedelta
from pathlib import Path

import numpy as np

from swarmsched.errors import InputError
from swarmsched.files import save_figure, write_atomic
from swarmsched.geometry.timegrid import iso_utc
from swarmsched.jsonout import SCHEMA_VERSION
from swarmsched.ops.keep import load_previous
from swarmsched.ops.state import read_telemetry

__all__ = ["DEFAULT_THRESHOLD_POINTS", "predicted", "compare_telemetry", "replay_figure", "export_telemetry"]

#: Default SoC difference [points] beyond which the prediction has drifted.
DEFAULT_THRESHOLD_POINTS = 5.0


def _clock_s(problem, when) -> float:
    return (when - problem.start_utc).total_seconds()


def predicted(problem, trace, s: int, t_s) -> dict:
    """The replay of satellite ``s`` at ``t_s`` [s from the start]: ``soc``, ``raw_bits``,
    ``processed_bits`` (linear between step boundaries)."""
    grid = np.arange(problem.n_steps + 1) * problem.step_s
    t = np.asarray(t_s, float)
    return {"soc": np.interp(t, grid, trace.soc[s]), "raw_bits": np.interp(t, grid, trace.raw_bits[s]),
            "processed_bits": np.interp(t, grid, trace.downlink_buffer_bits[s])}


def _stats(diff: np.ndarray) -> dict:
    if diff.size == 0:
        return {"max_abs": None, "rms": None, "bias": None}
    return {"max_abs": float(np.max(np.abs(diff))), "rms": float(np.sqrt(np.mean(diff ** 2))),
            "bias": float(np.mean(diff))}


def compare_telemetry(plan_dir, telemetry_file, threshold_points: float = DEFAULT_THRESHOLD_POINTS):
    """``(document, series)``: the comparison (plain JSON, ``docs/json-schema/replay.json``) and,
    per satellite, the arrays the figure draws."""
    plan = load_previous(plan_dir, option="PLAN_DIR")
    p, trace = plan.problem, plan.trace
    rows, sha = read_telemetry(telemetry_file)
    horizon = p.horizon_s
    sats, series, skipped = {}, {}, {"outside_plan": 0, "unknown_satellite": 0}
    for s, name in enumerate(p.satellite_names):
        mine = sorted((r for r in rows if r.satellite == name), key=lambda r: r.utc)
        t = np.array([_clock_s(p, r.utc) for r in mine])
        inside = (t >= -1e-9) & (t <= horizon + 1e-9)
        skipped["outside_plan"] += int((~inside).sum())
        mine = [r for r, ok in zip(mine, inside) if ok]
        t = t[inside]
        pred = predicted(p, trace, s, t)
        soc_m = np.array([r.soc for r in mine])
        d_soc = 100.0 * (soc_m - pred["soc"])
        over = np.flatnonzero(np.abs(d_soc) > threshold_points)
        entry = {"rows": len(mine), "soc_points": _stats(d_soc),
                 "first_exceeds_utc": iso_utc(mine[over[0]].utc) if over.size else None,
                 "within_threshold": not over.size}
        for key in ("raw_bits", "processed_bits"):
            have = [i for i, r in enumerate(mine) if getattr(r, key) is not None]
            diff = np.array([getattr(mine[i], key) for i in have]) - pred[key][have] if have else np.zeros(0)
            entry[key] = dict(_stats(diff), rows=len(have)) if have else None
        sats[name] = entry
        series[name] = {"t_s": t, "soc_measured": soc_m, "soc_predicted": pred["soc"], "diff_points": d_soc,
                        "grid_s": np.arange(p.n_steps + 1) * p.step_s, "soc_plan": trace.soc[s]}
    names = set(p.satellite_names)
    skipped["unknown_satellite"] = sum(1 for r in rows if r.satellite not in names)
    compared = [v for v in sats.values() if v["rows"]]
    if not compared:
        end = iso_utc(p.start_utc + timedelta(seconds=horizon))
        raise InputError.one(str(telemetry_file), "rows", f"{len(rows)} row(s): {skipped['outside_plan']} outside "
                             f"the plan's span, {skipped['unknown_satellite']} of satellites it does not fly",
                             f"at least one row of {', '.join(p.satellite_names)} between {iso_utc(p.start_utc)} "
                             f"and {end} (nothing to compare the plan with)")
    doc = {"schema_version": SCHEMA_VERSION, "plan": str(plan_dir), "telemetry": {"file": str(telemetry_file),
           "sha256": sha, "rows": len(rows)}, "plan_start_utc": iso_utc(p.start_utc),
           "plan_end_utc": iso_utc(p.start_utc + timedelta(seconds=horizon)), "threshold_points": float(threshold_points),
           "prediction": "step replay of schedule.npz on problem.npz, linear between step boundaries",
           "within_threshold": all(v["within_threshold"] for v in compared),
           "satellites": sats, "skipped_rows": skipped, "reason": None}
    return doc, series


def replay_figure(doc: dict, series: dict, path) -> None:
    """Per satellite: predicted SoC and telemetry [%] above, their difference [points] with
    the threshold below (PNG at ``path``)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(series)
    fig, axes = plt.subplots(2 * len(names), 1, figsize=(10, 4.2 * len(names)), sharex=True, squeeze=False,
                             gridspec_kw={"height_ratios": [2, 1] * len(names)})
    hours = lambda t: np.asarray(t) / 3600.0
    thr = doc["threshold_points"]
    for i, name in enumerate(names):
        sr, top, low = series[name], axes[2 * i, 0], axes[2 * i + 1, 0]
        top.plot(hours(sr["grid_s"]), 100 * sr["soc_plan"], color="tab:blue", lw=1.4, label="plan (replay)")
        top.plot(hours(sr["t_s"]), 100 * sr["soc_measured"], "o", ms=3, color="tab:red", label="telemetry")
        top.set_ylabel(f"{name}\nSoC [%]")
        top.legend(loc="lower left", fontsize=8)
        st = doc["satellites"][name]["soc_points"]
        if st["max_abs"] is not None:
            top.set_title(f"{name}: max |diff| {st['max_abs']:.2f}, RMS {st['rms']:.2f}, bias {st['bias']:+.2f} points",
                          fontsize=10)
        low.axhspan(-thr, thr, color="0.9", label=f"within {thr:g} points")
        low.axhline(0, color="0.5", lw=0.8)
        low.plot(hours(sr["t_s"]), sr["diff_points"], ".-", ms=3, color="tab:red", label="telemetry - plan")
        low.set_ylabel("diff [points]")
        low.legend(loc="lower left", fontsize=8)
    axes[-1, 0].set_xlabel(f"hours from the plan's start ({doc['plan_start_utc']})")
    fig.tight_layout()
    save_figure(fig, path, dpi=110)


def export_telemetry(plan_dir, path, every_s: float = 600.0, soc_offset_points: float = 0.0,
                     soc_drift_points_per_day: float = 0.0, span_s: float | None = None) -> int:
    """Write the plan's predicted SoC and buffers as a telemetry CSV every ``every_s`` [s]
    over its first ``span_s`` (None: the whole plan), the SoC moved by ``soc_offset_points +
    soc_drift_points_per_day x days from the start`` (clipped to [0, 1]); returns the rows."""
    plan = load_previous(plan_dir, option="PLAN_DIR")
    p, trace = plan.problem, plan.trace
    t = np.arange(0.0, min(p.horizon_s, span_s or p.horizon_s) + 1e-9, float(every_s))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["satellite", "utc", "soc", "raw_bits", "processed_bits"])
    n = 0
    for s, name in enumerate(p.satellite_names):
        pred = predicted(p, trace, s, t)
        soc = np.clip(pred["soc"] + (soc_offset_points + soc_drift_points_per_day * t / 86400.0) / 100.0, 0.0, 1.0)
        for k, ts in enumerate(t):
            w.writerow([name, iso_utc(p.start_utc + timedelta(seconds=float(ts))), f"{soc[k]:.6f}",
                        f"{pred['raw_bits'][k]:.0f}", f"{pred['processed_bits'][k]:.0f}"])
            n += 1
    write_atomic(Path(path), buf.getvalue())
    return n
