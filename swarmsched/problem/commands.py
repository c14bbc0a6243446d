"""The command model and its parser: ``commands.csv``, the plan a spacecraft flies.

One row per contiguous block of one satellite (columns :data:`COMMAND_COLUMNS`):

* ``satellite``, ``start_utc``, ``end_utc`` (ISO 8601 UTC with milliseconds and Z),
  ``duration_s``;
* ``mode`` and ``attitude`` (the profile label, with its options); a **slew** is a row of mode
  ``slew`` (:data:`SLEW_MODE`) with attitude ``FROM->TO``, the labels of the rows either side;
* ``radios`` and ``stations`` (``+``-joined names; empty for none), ``tx_s`` transmit time
  [s], ``rate_bps`` (empty when the row sends nothing: a set-up row or a slew), ``bits`` sent;
* ``processed_bits``: bits the processor turns from raw into downlink data during the row
  [bit], so that a command file is replayed from itself and its scenario alone.

A file written before ``processed_bits`` existed (:data:`LEGACY_COLUMNS`) is read with
``processed_bits`` None on every command; :func:`is_legacy` says so, and the readers of such a
file state what they fall back to.

:class:`Transitions` gives the rules a command sequence obeys from a spacecraft model:
a mode block lasts at least the mode's ``min_dwell_s`` (default :data:`DEFAULT_MIN_DWELL_S`),
an attitude change is a slew row of at least its ``slew_s`` (default :data:`DEFAULT_SLEW_S`;
per attitude pair, or a rate and settle time), flown at ``load_w`` (default: the higher of the
neighbouring modes' loads).

Bad input is an :class:`~swarmsched.errors.InputError` naming the file, the line, the field,
the value and what was expected.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path

from swarmsched.errors import InputError

__all__ = ["Command", "COMMAND_COLUMNS", "LEGACY_COLUMNS", "SLEW_MODE", "read_commands", "parse_commands",
           "is_legacy", "Transitions", "transitions", "DEFAULT_MIN_DWELL_S", "DEFAULT_SLEW_S"]

#: Columns of ``commands.csv``, in order (the writer's and the parser's).
COMMAND_COLUMNS = ("satellite", "start_utc", "end_utc", "duration_s", "mode", "attitude", "radios",
                   "stations", "tx_s", "rate_bps", "bits", "processed_bits")
#: Columns of a file written before the rows carried the processor's work.
LEGACY_COLUMNS = COMMAND_COLUMNS[:-1]
#: Mode of a slew row.
SLEW_MODE = "slew"
#: Separator of a slew row's attitude ``FROM->TO``.
SLEW_ARROW = "->"
#: Shortest mode block of a model that does not say [s].
DEFAULT_MIN_DWELL_S = 60.0
#: Slew time of an attitude change of a model that does not say [s].
DEFAULT_SLEW_S = 60.0
#: Transmit time below which a row sends nothing [s] (the file's millisecond).
NO_TX_S = 1e-3
#: Bits below which a row sends or processes nothing [bit] (the file's whole bits).
NO_BITS = 1.0
#: Largest difference between a row's ``duration_s`` and ``end_utc - start_utc`` [s]: the
#: writer rounds each of the three to the millisecond.
DURATION_TOL_S = 2e-3


@dataclass(frozen=True)
class Command:
    """One row of ``commands.csv``; times in seconds from the plan's start.

    ``line`` is the row's line in the file (the header is line 1); ``rate_bps`` is None where
    the cell is empty; ``processed_bits`` is None in a file without that column."""

    line: int
    satellite: str
    start_s: float
    end_s: float
    mode: str
    attitude: str
    radios: tuple
    stations: tuple
    tx_s: float
    rate_bps: float | None
    bits: float
    processed_bits: float | None = None

    @property
    def duration_s(self) -> float:
        return self.end_s - self.start_s

    @property
    def is_slew(self) -> bool:
        return self.mode == SLEW_MODE

    @property
    def slew_attitudes(self) -> tuple[str, str]:
        """``(FROM, TO)`` of a slew row."""
        a, _, b = self.attitude.partition(SLEW_ARROW)
        return a, b

    @property
    def sends(self) -> bool:
        """The row carries data (transmit time or bits)."""
        return self.tx_s > NO_TX_S or self.bits > NO_BITS


def is_legacy(commands: list[Command]) -> bool:
    """The commands come from a file without ``processed_bits`` (:data:`LEGACY_COLUMNS`)."""
    return any(c.processed_bits is None for c in commands)


# ----------------------------------------------------------------------------- parsing
def _utc(text: str) -> datetime:
    return datetime.strptime(text, "%Y-%m-%dT%H:%M:%S.%fZ").replace(tzinfo=timezone.utc)


def _number(file, line, name, text, *, empty_ok: bool = False) -> float | None:
    if empty_ok and text.strip() == "":
        return None
    try:
        value = float(text)
    except (TypeError, ValueError):
        value = math.nan
    if not math.isfinite(value) or value < 0:
        raise InputError.one(file, f"line {line}: {name}", text,
                             "a finite number >= 0" + (" or empty" if empty_ok else ""))
    return value


def read_commands(path: Path, start_utc: datetime) -> list[Command]:
    """The commands of the file ``path`` (:func:`parse_commands`)."""
    file = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise InputError.one(file, "", str(error), "a readable UTF-8 CSV file (commands.csv)") from None
    return parse_commands(text, file, start_utc)


def _times(file, i: int, r: dict, start_utc: datetime) -> tuple[float, float]:
    times = []
    for name in ("start_utc", "end_utc"):
        try:
            times.append((_utc(r[name]) - start_utc).total_seconds())
        except ValueError:
            raise InputError.one(file, f"line {i}: {name}", r[name],
                                 "ISO 8601 UTC with milliseconds, like 2025-03-20T11:41:15.073Z") from None
    if times[1] < times[0]:
        raise InputError.one(file, f"line {i}: end_utc", r["end_utc"], f"at or after start_utc {r['start_utc']}")
    return times[0], times[1]


def _row(file, i: int, r: dict, start_utc: datetime, legacy: bool) -> Command:
    start_s, end_s = _times(file, i, r, start_utc)
    duration_s = _number(file, i, "duration_s", r["duration_s"])
    if abs(duration_s - (end_s - start_s)) > DURATION_TOL_S:
        raise InputError.one(file, f"line {i}: duration_s", r["duration_s"],
                             f"end_utc - start_utc = {end_s - start_s:.3f} s")
    split = lambda s: tuple(x for x in s.split("+") if x)
    nums = {n: _number(file, i, n, r[n]) for n in ("tx_s", "bits")}
    rate = _number(file, i, "rate_bps", r["rate_bps"], empty_ok=True)
    processed = None if legacy else _number(file, i, "processed_bits", r["processed_bits"])
    c = Command(i, r["satellite"], start_s, end_s, r["mode"], r["attitude"], split(r["radios"]),
                split(r["stations"]), nums["tx_s"], rate, nums["bits"], processed)
    if c.is_slew:
        a, b = c.slew_attitudes
        if not a or not b or SLEW_ARROW not in c.attitude or SLEW_ARROW in b:
            raise InputError.one(file, f"line {i}: attitude", c.attitude,
                                 f"FROM{SLEW_ARROW}TO on a {SLEW_MODE} row (the attitudes of the rows either side)")
    if c.sends and (c.rate_bps is None):
        raise InputError.one(file, f"line {i}: rate_bps", r["rate_bps"], "the rate of a row that sends data [bit/s]")
    return c


def parse_commands(text: str, file: str, start_utc: datetime) -> list[Command]:
    """The commands of the CSV ``text`` of ``file``, times from ``start_utc``.

    The header is :data:`COMMAND_COLUMNS`, or :data:`LEGACY_COLUMNS` for a file written before
    ``processed_bits`` (then every command's ``processed_bits`` is None).  InputError at the
    first malformed line (file, line, field, value and what was expected)."""
    rows = list(csv.reader(text.splitlines()))
    head = tuple(rows[0]) if rows else ()
    if head not in (COMMAND_COLUMNS, LEGACY_COLUMNS):
        raise InputError.one(file, "line 1: header", ",".join(head), ",".join(COMMAND_COLUMNS))
    legacy = head == LEGACY_COLUMNS
    out = []
    for i, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(head):
            raise InputError.one(file, f"line {i}", ",".join(row), f"{len(head)} fields ({','.join(head)})")
        out.append(_row(file, i, dict(zip(head, row)), start_utc, legacy))
    return out


# ----------------------------------------------------------------------------- transitions
def _get(obj, key, default=None):
    if obj is None:
        return default
    if isinstance(obj, dict):
        return obj.get(key, default)
    return getattr(obj, key, default)


def _bare(label: str) -> str:
    return label.split("(", 1)[0]


@dataclass(frozen=True)
class Transitions:
    """How a spacecraft changes mode and attitude (module docstring).

    Attributes
    ----------
    min_dwell_s : mode name -> shortest mode block [s]
    slew_s : slew time of an attitude change without its own [s]
    pairs : (from, to) attitude (label or profile name) -> slew time [s], either direction
    settle_s, rate_deg_s : the rate form (``rate_deg_s`` None: not used): a change takes
        ``180 deg / rate_deg_s + settle_s`` (the worst-case angle) unless ``slew_s`` is given
    load_w : load during a slew [W]; None: the higher of the neighbouring modes' loads
    defaulted : the keys the model does not give, which took their defaults
    """

    min_dwell_s: dict
    slew_s: float = DEFAULT_SLEW_S
    pairs: dict = field(default_factory=dict)
    settle_s: float = 0.0
    rate_deg_s: float | None = None
    load_w: float | None = None
    defaulted: tuple = ()

    def dwell_s(self, mode: str) -> float:
        """Shortest block of ``mode`` [s]."""
        return float(self.min_dwell_s.get(mode, DEFAULT_MIN_DWELL_S))

    def slew_time_s(self, a: str, b: str) -> float:
        """Least slew time from attitude label ``a`` to ``b`` [s]."""
        for key in ((a, b), (b, a), (_bare(a), _bare(b)), (_bare(b), _bare(a))):
            if key in self.pairs:
                return float(self.pairs[key])
        return float(self.slew_s)


def transitions(model) -> Transitions:
    """The :class:`Transitions` of a spacecraft model (its modes' ``min_dwell_s`` and its
    ``slew`` keys where it has them, the defaults where not)."""
    defaulted = []
    dwell = {}
    for mode in _get(model, "modes") or []:
        value = _get(mode, "min_dwell_s")
        dwell[_get(mode, "name")] = DEFAULT_MIN_DWELL_S if value is None else float(value)
        if value is None and "min_dwell_s" not in defaulted:
            defaulted.append("min_dwell_s")
    slew = _get(model, "slew")
    if slew is None:
        defaulted.append("slew")
    pairs = {}
    for pair in _get(slew, "pairs") or []:
        pairs[(str(_get(pair, "from", _get(pair, "from_"))), str(_get(pair, "to")))] = float(_get(pair, "slew_s"))
    rate, settle = _get(slew, "rate_deg_s"), float(_get(slew, "settle_s", 0.0) or 0.0)
    load = _get(slew, "load_w")
    change = _get(slew, "slew_s")
    if change is None:
        change = DEFAULT_SLEW_S if rate is None else 180.0 / float(rate) + settle
    return Transitions(dwell, float(change), pairs, settle, None if rate is None else float(rate),
                       None if load is None else float(load), tuple(defaulted))
