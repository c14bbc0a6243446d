"""What a person reads on the console: figures in console units, the command tables.

Files and JSON keep the unit their key names (``downlinked_bits``, ``min_soc`` as a
fraction); the console shows the same figures as ``downlinked [Mbit]`` and ``min SoC [%]``.
The ``compare`` table has a compact default that fits a terminal and every column behind
``--wide`` and in ``--csv`` (whose cells keep their key's unit, like the JSON).  Also here:
the pass-loss table of ``montecarlo --plans``, the ConOps plan's summary line and the
ballistic-coefficient table of ``drag``.  Nothing here loads a heavy package at import
(the command line's start imports it); rich tables are built on use.
"""
from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from typing import Any, Callable

from swarmsched.jsonout import strict

__all__ = ["console_label", "console_frame", "fixed", "COMPARE_COLUMNS", "fitted_table", "compare_table",
           "compare_records", "compare_csv", "pass_loss_table", "conops_lines", "drag_table"]

#: Key ending -> (console unit, factor from the key's unit).
_UNITS = (("_bits", "Mbit", 1e-6), ("_j", "Wh", 1.0 / 3600.0))


def console_label(key: str) -> tuple[str, float]:
    """``(label with unit, factor)`` of a table key: ``downlinked_bits -> ("downlinked [Mbit]", 1e-6)``."""
    for end, unit, factor in _UNITS:
        if key.endswith(end):
            return f"{key[: -len(end)]} [{unit}]", factor
    if key.endswith("soc") or key.endswith("soc_mean"):
        return f"{key} [%]", 100.0
    return key, 1.0


def console_frame(frame: Any) -> Any:
    """A copy of a pandas table with its bit / joule / SoC columns in console units."""
    out = frame.copy()
    renames = {}
    for column in out.columns:
        label, factor = console_label(str(column))
        if factor != 1.0 and out[column].dtype.kind in "fiu":
            out[column] = out[column] * factor
            renames[column] = label
    return out.rename(columns=renames)


def fixed(value: float | None, decimals: int = 3, *, sign: bool = False, missing: str = "-") -> str:
    """``value`` with ``decimals`` places, never ``-0.000`` (a rounded zero has no sign)."""
    if value is None or not math.isfinite(value):
        return missing
    text = f"{value:+.{decimals}f}" if sign else f"{value:.{decimals}f}"
    if float(text) == 0.0:
        text = f"{0.0:+.{decimals}f}" if sign else f"{0.0:.{decimals}f}"
    return text


@dataclass(frozen=True)
class Column:
    """One column: its CSV key, console header, whether the compact table shows it, the
    value of a row (in the key's unit) and its console text."""

    key: str
    header: str
    compact: bool
    value: Callable[[dict], Any]
    text: Callable[[Any], str]


def _mbit(x) -> str:
    return fixed(None if x is None else x / 1e6, 3)


def _pct(x) -> str:
    return fixed(None if x is None else 100.0 * x, 2)


def _gain(x) -> str:
    return "-" if x is None else fixed(100.0 * x, 1, sign=True) + " %"


def _gap(x) -> str:
    return "-" if x is None else f"{x:.1e}"


def _onboard(row: dict) -> float:
    return sum(v["onboard_end_bits"] for v in row["per_satellite"].values())


def _figure_bits(row: dict):
    """The row's figure [bit]: a plan's downlinked bits (its replay); a bound's (kind ``bound``,
    the LP relaxation) its bound, not the replay of its relaxed decisions, which can be below
    the plans it bounds (that replay is in ``downlinked_bits``)."""
    if row.get("kind") == "bound" and row.get("bound_bits") is not None:
        return row["bound_bits"]
    return row["downlinked_bits"]


COMPARE_COLUMNS = (
    Column("plan", "plan", True, lambda r: r["plan"], str),
    Column("kind", "kind", True, lambda r: r["kind"], str),
    Column("status", "status", True, lambda r: r["status"], str),
    Column("figure_bits", "Mbit", True, _figure_bits, _mbit),
    Column("downlinked_bits", "downlinked [Mbit]", False, lambda r: r["downlinked_bits"], _mbit),
    Column("step_downlinked_bits", "step replay [Mbit]", False,
           lambda r: r["step"]["downlinked_bits"] if r.get("step") else None, _mbit),
    Column("gain_over_greedy", "vs\ngreedy", True, lambda r: r["gain_over_greedy"], _gain),
    Column("gain_over_best_heuristic", "vs best heuristic", False, lambda r: r["gain_over_best_heuristic"], _gain),
    Column("collected_bits", "collected [Mbit]", False, lambda r: r["data"]["collected_bits"], _mbit),
    Column("onboard_end_bits", "on board at end [Mbit]", False, _onboard, _mbit),
    Column("initial_soc", "start SoC [%]", False, lambda r: r["initial_soc"], _pct),
    Column("min_soc", "min SoC\n[%]", True, lambda r: r["min_soc"], _pct),
    Column("final_soc", "final\nSoC [%]", True, lambda r: r["final_soc"], _pct),
    Column("passes_used", "passes used", False, lambda r: r["passes_used"], str),
    Column("violations", "violations", True, lambda r: r["violations"], str),
    Column("seconds", "time [s]", False, lambda r: r["seconds"], lambda x: fixed(x, 2)),
    Column("mip_gap", "MIP\ngap", True, lambda r: r["mip_gap"], _gap),
    Column("bound_bits", "bound [Mbit]", False, lambda r: r.get("bound_bits"), _mbit),
    Column("assumption", "assumption", False, lambda r: r["assumption"], str),
)

_LEFT = ("plan", "kind", "status", "assumption")


def _columns(wide: bool, fine: bool) -> list[Column]:
    return [c for c in COMPARE_COLUMNS if c.key != "assumption" and (wide or c.compact)
            and (fine or c.key != "step_downlinked_bits")]


def fitted_table(title: str, headers: list[str], rows: list[list[str]], left: tuple[int, ...] = (0,)):
    """A rich table whose every column is at least as wide as its widest cell: cells are never
    cut; headers (``\\n`` for a second line) and the title fold instead."""
    from rich import box
    from rich.markup import escape
    from rich.table import Table

    t = Table(title=escape(title), box=box.SIMPLE_HEAD, pad_edge=False, collapse_padding=True)
    for k, header in enumerate(headers):
        widest = max([len(row[k]) for row in rows] + [1])
        t.add_column(escape(header), justify="left" if k in left else "right", min_width=widest, overflow="fold")
    for row in rows:
        t.add_row(*(escape(x) for x in row))
    return t


def compare_table(doc: dict, title: str, *, wide: bool = False, fine: bool = False):
    """The rich table of a ``compare`` document: compact (or every column with ``wide``).

    Figures never shrink (a column is at least as wide as its widest figure) and headers are
    set on two lines, so the compact table fits a 100-column console.
    """
    from rich import box
    from rich.markup import escape
    from rich.table import Table

    t = Table(title=escape(title), box=box.SIMPLE_HEAD, pad_edge=False, collapse_padding=True)
    cols = _columns(wide, fine)
    cells = [[c.text(c.value(r)) for c in cols] for r in doc["rows"]]
    for k, c in enumerate(cols):
        widest = max([len(row[k]) for row in cells] + [1])
        figure = c.key not in _LEFT
        t.add_column(escape(c.header), justify="left" if not figure else "right",
                     min_width=widest if figure else min(widest, 12), overflow="fold")
    for row in cells:
        t.add_row(*(escape(x) for x in row))
    return t


def compare_records(doc: dict) -> list[dict]:
    """Every column of every row, in the units their keys name (for ``--csv``), rounded as the
    JSON rounds them (:func:`swarmsched.jsonout.strict`)."""
    return [strict({c.key: c.value(r) for c in COMPARE_COLUMNS}) for r in doc["rows"]]


def compare_csv(doc: dict) -> str:
    """:func:`compare_records` as CSV text (empty cell: no value)."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=[c.key for c in COMPARE_COLUMNS], lineterminator="\n")
    writer.writeheader()
    for rec in compare_records(doc):
        writer.writerow({k: "" if v is None else v for k, v in rec.items()})
    return buf.getvalue()


def pass_loss_table(result: dict) -> str:
    """The console table of ``montecarlo --plans``: per plan mean, P5, P50 [Mbit], the
    guaranteed figure, the lowest SoC [%] and the mean data left on board [Mbit]."""
    head = ("plan", "mean [Mbit]", "P5 [Mbit]", "P50 [Mbit]", "guaranteed [Mbit]", "min SoC [%]",
            "on board [Mbit]", "clean runs")
    rows = [head]
    for name, r in result["plans"].items():
        g = r.get("guaranteed") or {}
        rows.append((name, f"{r['mean_bits'] / 1e6:.1f}", f"{r['p5_bits'] / 1e6:.1f}", f"{r['p50_bits'] / 1e6:.1f}",
                     f"{g['guaranteed_bits'] / 1e6:.1f}" if g else "-", f"{100 * r['lowest_soc']:.2f}",
                     f"{r['onboard_end_mean_bits'] / 1e6:.1f}", f"{100 * r['fraction_clean']:.0f} %"))
    width = [max(len(row[i]) for row in rows) for i in range(len(head))]
    lines = ["  ".join(c.rjust(w) if i else c.ljust(w) for i, (c, w) in enumerate(zip(row, width))) for row in rows]
    lost = result["losses"]
    lines.append(f"{result['runs']} runs, seed {result['seed']}; passes lost per run: mean {lost['mean']:.2f}, "
                 f"P95 {lost['p95']:.0f}; guaranteed: the least any pattern of {result['budget']} lost passes delivers")
    if result.get("perpetual"):
        lines.append(f"every plan made to the perpetuity rule {result['perpetual']} ({result['perpetual_label']})")
    for name, pr in result.get("price", {}).items():
        lines.append(f"price of robustness ({name} vs {pr['against']}): nominal {pr['nominal_mbit_given_up']:+.1f} Mbit "
                     f"given up, mean kept {100 * pr['mean_kept']:.1f} %, P5 {pr['p5_mbit_gained']:+.1f} Mbit gained")
    return "\n".join(lines)


def conops_lines(result, assumed: list[str]) -> list[str]:
    """The console lines of a replayed ConOps plan (:func:`swarmsched.conops.conops`): method,
    status and the replay's figures (utility [value-Mbit], science and downlinked [Mbit],
    lowest SoC [%], violations, build and solve seconds), the reason if any, then each
    assumption (``assumed``) on a line of its own."""
    f = result.figures
    lines = [f"{result.method}: {result.status}; utility {f['utility'] / 1e6:.2f} value-Mbit, "
             f"science {sum(f['science_bits']) / 1e6:.1f} Mbit, downlinked {sum(f['downlinked_bits']) / 1e6:.1f} Mbit, "
             f"min SoC {100 * min(f['min_soc']):.1f} %, {f['violations']} replay violations "
             f"(build {result.build_seconds:.1f} s, solve {result.solve_seconds:.1f} s)"]
    if result.reason:
        lines.append(f"reason: {result.reason}")
    return lines + [f"assumed: {line}" for line in assumed]


def drag_table(craft: str, rows: list, table8_pct: dict) -> list[str]:
    """The Markdown table of ``drag``: per beta angle the projected areas [m^2], ballistic
    coefficients [m^2/kg] and dB [%] of two timelines (:class:`~swarmsched.conops.DragResult`)
    beside seed 000 Table 8 (``table8_pct``: beta [deg] -> dB [%])."""
    lines = [f"{craft}: low drag {rows[0].low!r}, high drag {rows[0].high!r}",
             "| beta [deg] | A_LD [m^2] | A_HD [m^2] | B_LD [m^2/kg] | B_HD [m^2/kg] | dB_avg [%] | dB of avg B [%] "
             "| Table 8 [%] | >= 200 % |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|:---:|"]
    for r in rows:
        ref = table8_pct.get(r.beta_deg)
        lines.append(f"| {r.beta_deg:g} | {r.low_area_m2:.4f} | {r.high_area_m2:.4f} | {r.low_b_m2_kg:.5f} "
                     f"| {r.high_b_m2_kg:.5f} | {r.delta_b_avg_pct:.1f} | {r.delta_b_of_avg_pct:.1f} "
                     f"| {'' if ref is None else f'{ref:g}'} | {'yes' if r.meets_requirement else 'no'} |")
    return lines
