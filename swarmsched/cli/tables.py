"""Console and CSV forms of the ``compare`` table: a compact default that fits a terminal,
every column behind ``--wide`` and in ``--csv`` (and ``--json``).

Console cells carry console units (Mbit, SoC %); the CSV keeps the unit its column names
(``downlinked_bits``, ``min_soc`` as a fraction), like the JSON.
"""
from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from typing import Any, Callable

from swarmsched.cli.display import fixed
from swarmsched.jsonout import strict

__all__ = ["COMPARE_COLUMNS", "compare_table", "compare_csv", "compare_records", "fitted_table"]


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
