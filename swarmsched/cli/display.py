"""Console units: what a person reads is in Mbit and SoC %, whatever the tables hold.

Files and JSON keep the unit their key names (``downlinked_bits``, ``min_soc`` as a
fraction); the console shows the same figures as ``downlinked [Mbit]`` and ``min SoC [%]``.
"""
from __future__ import annotations

import contextlib
import math
import os
import re
import sys
from typing import Any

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


@contextlib.contextmanager
def phase(label: str):
    """A spinner with the phase's name on stderr (a terminal only), so that a phase that
    takes more than a moment shows it is working; stdout (tables, ``--json``) is untouched."""
    if not sys.stderr.isatty():
        yield
        return
    from rich.console import Console
    with Console(stderr=True).status(f"{label} ...", spinner="dots") as status:
        yield status


#: Width of piped or captured output when ``COLUMNS`` does not say.
PIPE_WIDTH = 220


def console(piped_width: int = PIPE_WIDTH):
    """A rich console as wide as ``COLUMNS`` (piped or not), else the terminal, else ``piped_width``."""
    from rich.console import Console

    columns = os.environ.get("COLUMNS", "")
    if columns.isdigit() and int(columns) > 0:
        return Console(width=int(columns))
    con = Console()
    return con if con.is_terminal else Console(width=piped_width)


_NEG_ZERO = re.compile(r"^-(0(\.0*)?)(e[+-]?0+)?$")


def fixed(value: float | None, decimals: int = 3, *, sign: bool = False, missing: str = "-") -> str:
    """``value`` with ``decimals`` places, never ``-0.000`` (a rounded zero has no sign)."""
    if value is None or not math.isfinite(value):
        return missing
    text = f"{value:+.{decimals}f}" if sign else f"{value:.{decimals}f}"
    if float(text) == 0.0:
        text = f"{0.0:+.{decimals}f}" if sign else f"{0.0:.{decimals}f}"
    return text


def whole_bits(value_bits: float) -> str:
    """A number of bits as a whole number (``218994140``, not ``218994140.0000025``)."""
    return "-" if value_bits is None or not math.isfinite(value_bits) else f"{round(value_bits) + 0:d}"


def snapped_rate(rate_bps: float, listed_bps=()) -> str:
    """A data rate [bit/s]: the radio's listed rate it equals to 1e-9 relative (``2000000``, not
    ``1999999.9999999998``), else 6 significant figures."""
    for r in listed_bps:
        if r and abs(rate_bps - r) <= 1e-9 * abs(r):
            rate_bps = float(r)
            break
    if float(rate_bps).is_integer():
        return f"{int(rate_bps):d}"
    return f"{rate_bps:.6g}"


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
