"""Products of a network design (docs/network.md): the cost-vs-data front as CSV and PNG."""
from __future__ import annotations

from pathlib import Path

from swarmsched.files import save_figure
from swarmsched.report.tables import rows_to_csv

__all__ = ["pareto_csv", "pareto_figure", "PARETO_COLUMNS"]

#: Columns of ``network-pareto.csv``.
PARETO_COLUMNS = ("budget_usd", "status", "plan_status", "cost_usd", "downlinked_bits", "bound_bits", "mip_gap",
                  "seconds", "providers", "chosen")


def pareto_csv(points: list[dict]) -> str:
    """One row per point (:data:`PARETO_COLUMNS`; names joined by ``+``)."""
    rows = []
    for pt in points:
        row = {k: pt.get(k) for k in PARETO_COLUMNS}
        row["providers"] = "+".join(pt.get("providers") or [])
        row["chosen"] = "+".join(pt.get("chosen") or [])
        rows.append({k: ("" if v is None else v) for k, v in row.items()})
    return rows_to_csv(rows)


def pareto_figure(points: list[dict], path: str | Path, title: str = "") -> None:
    """Downlinked data [Mbit] (the replay of each point's plan) against the network's cost
    [USD over the period], each point labelled with its stations; written atomically."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ok = [pt for pt in points if pt.get("downlinked_bits") is not None]
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    xs = [pt["cost_usd"] for pt in ok]
    ys = [pt["downlinked_bits"] / 1e6 for pt in ok]
    ax.step(xs, ys, where="post", color="0.6", lw=1)
    ax.plot(xs, ys, "o", color="tab:blue")
    right = max(xs, default=0.0)
    for pt, x, y in zip(ok, xs, ys):
        label = ", ".join(pt.get("chosen") or []) or "owned only"
        late = right > 0 and x > 0.6 * right
        ax.annotate(label, (x, y), textcoords="offset points", xytext=(-4 if late else 4, -12), fontsize=7,
                    ha="right" if late else "left")
    ax.margins(x=0.08, y=0.1)
    ax.set_xlabel("network cost over the period [USD]")
    ax.set_ylabel("downlinked over the horizon [Mbit]")
    ax.set_title(title or "cost vs data: one flyable plan per point")
    ax.grid(alpha=0.3)
    save_figure(fig, path, dpi=120)
