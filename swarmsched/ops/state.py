"""The start state of a plan from telemetry: ``--state FILE``.

A telemetry file is a CSV file (a header row) or JSON records (a list of objects, or
``{"records": [...]}``) with the columns :data:`STATE_COLUMNS`: ``satellite``, ``utc``
(ISO 8601) and ``soc`` (state of charge, a fraction in [0, 1]), optionally
``energy_wh`` (the battery's energy; it wins over ``soc`` for the start energy),
``raw_bits`` and ``processed_bits`` (data on board, before and after processing).

Per satellite the start state is the latest row at or before the plan's start.  Refused,
one line naming the file, the row, the field, the value and what was expected (exit 2):
a malformed row, a SoC outside [0, 1], a satellite of the scenario with no row at or before
the start, and a latest row older than the stated age (``--state-max-age``, default
:data:`STATE_MAX_AGE_S`).  The state fixes the plan's start (``fix_initial_energy``; the
buffers too when the file gives them), whatever the perpetuity rule.
"""
from __future__ import annotations

import csv
import hashlib
import io
import json
import math
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from swarmsched.constants import J_PER_WH
from swarmsched.errors import NO_VALUE, InputError
from swarmsched.geometry.timegrid import iso_utc
from swarmsched.ops.inputs import UTC_HELP, parse_utc

__all__ = ["STATE_COLUMNS", "STATE_MAX_AGE_S", "TelemetryRow", "StartState", "read_telemetry", "start_state",
           "apply_state"]

#: Columns of a telemetry file: required, then optional.
STATE_COLUMNS = {"required": ("satellite", "utc", "soc"), "optional": ("energy_wh", "raw_bits", "processed_bits")}

#: Default largest age of the state at the plan's start [s]: 6 h, about four LEO orbits.
#: Telemetry older than that has missed several eclipses and passes, so the SoC and the data
#: on board have moved by more than the plan's own step-to-step changes.
STATE_MAX_AGE_S = 6 * 3600.0


@dataclass(frozen=True)
class TelemetryRow:
    """One row of a telemetry file (``row``: 1-based data row, the header not counted)."""

    satellite: str
    utc: datetime
    soc: float
    energy_wh: float | None
    raw_bits: float | None
    processed_bits: float | None
    row: int


@dataclass(frozen=True)
class StartState:
    """The start state of every satellite (``rows`` by satellite name) and where it came from."""

    file: str
    sha256: str
    start_utc: datetime
    max_age_s: float
    rows: dict

    def age_s(self, name: str) -> float:
        return (self.start_utc - self.rows[name].utc).total_seconds()

    def as_dict(self) -> dict:
        """Plain JSON: the file, its hash and per satellite the row taken, its time and age."""
        per = {}
        for name, r in self.rows.items():
            per[name] = {"row": r.row, "utc": iso_utc(r.utc), "age_s": self.age_s(name), "soc": r.soc,
                         "energy_wh": r.energy_wh, "raw_bits": r.raw_bits, "processed_bits": r.processed_bits}
        return {"file": self.file, "sha256": self.sha256, "max_age_s": self.max_age_s,
                "max_state_age_s": max((self.age_s(n) for n in self.rows), default=0.0), "satellites": per}


def _records(file: str, text: str) -> list[dict]:
    stripped = text.lstrip()
    if stripped.startswith(("[", "{")):
        try:
            data = json.loads(text, parse_constant=lambda c: (_ for _ in ()).throw(ValueError(c)))
        except ValueError as error:
            raise InputError.one(file, "", NO_VALUE, f"JSON records (a list of objects): {error}") from None
        if isinstance(data, dict):
            data = data.get("records")
        if not isinstance(data, list) or not all(isinstance(r, dict) for r in data):
            raise InputError.one(file, "", NO_VALUE, 'JSON records: a list of objects, or {"records": [...]}')
        return data
    reader = csv.DictReader(io.StringIO(text))
    header = [h.strip() for h in (reader.fieldnames or [])]
    missing = [c for c in STATE_COLUMNS["required"] if c not in header]
    if missing:
        raise InputError.one(file, "header", ",".join(header),
                             f"the columns {', '.join(STATE_COLUMNS['required'])} (optional: "
                             f"{', '.join(STATE_COLUMNS['optional'])}); missing {', '.join(missing)}")
    reader.fieldnames = header
    return [{k: v for k, v in r.items() if k is not None} for r in reader]


def _number(file, at, value, lo=None, hi=None, expected="a number"):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InputError.one(file, at, value, expected) from None
    if not math.isfinite(x) or (lo is not None and x < lo) or (hi is not None and x > hi):
        raise InputError.one(file, at, value, expected)
    return x


def _row(file: str, i: int, rec: dict) -> TelemetryRow:
    where = lambda f: f"row {i}: {f}"
    name = str(rec.get("satellite") or "").strip()
    if not name:
        raise InputError.one(file, where("satellite"), rec.get("satellite"), "a satellite name of the scenario")
    if rec.get("utc") in (None, ""):
        raise InputError.one(file, where("utc"), rec.get("utc"), UTC_HELP)
    utc = parse_utc(rec["utc"], option=f"{file}: {where('utc')}")
    soc = _number(file, where("soc"), rec.get("soc"), 0.0, 1.0, "a state of charge in [0, 1] (a fraction)")
    opt = {}
    for key in STATE_COLUMNS["optional"]:
        v = rec.get(key)
        opt[key] = None if v in (None, "") else _number(file, where(key), v, 0.0, None, f"{key} >= 0 (or empty)")
    return TelemetryRow(name, utc, soc, opt["energy_wh"], opt["raw_bits"], opt["processed_bits"], i)


def read_telemetry(path: str | Path) -> tuple[list[TelemetryRow], str]:
    """Every row of a telemetry file, checked (:class:`InputError` on the first bad one), and
    the SHA-256 of its bytes."""
    file = str(path)
    p = Path(path)
    if not p.is_file():
        raise InputError.one(file, "", NO_VALUE, "an existing telemetry file (CSV or JSON records)")
    data = p.read_bytes()
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise InputError.one(file, "", NO_VALUE, "UTF-8 text (CSV or JSON records)") from None
    recs = _records(file, text)
    if not recs:
        raise InputError.one(file, "", NO_VALUE, "at least one telemetry row")
    return [_row(file, i, r) for i, r in enumerate(recs, start=1)], hashlib.sha256(data).hexdigest()


def start_state(path: str | Path, satellites, start_utc: datetime, max_age_s: float = STATE_MAX_AGE_S) -> StartState:
    """The latest row at or before ``start_utc`` of each of ``satellites`` (names)."""
    rows, sha = read_telemetry(path)
    file = str(path)
    start_utc = start_utc.astimezone(timezone.utc)
    chosen = {}
    for name in satellites:
        mine = [r for r in rows if r.satellite == name and r.utc <= start_utc]
        if not mine:
            known = sorted({r.satellite for r in rows})
            raise InputError.one(file, "satellite", name,
                                 f"a row of {name} at or before the start {iso_utc(start_utc)} "
                                 f"(the file has rows of {', '.join(known)})")
        last = max(mine, key=lambda r: (r.utc, r.row))
        age = (start_utc - last.utc).total_seconds()
        if age > max_age_s:
            raise InputError.one(file, f"row {last.row}: utc", iso_utc(last.utc),
                                 f"telemetry of {name} at most {max_age_s / 3600:g} h before the start "
                                 f"{iso_utc(start_utc)} (it is {age / 3600:.1f} h old; --state-max-age to accept it)")
        chosen[name] = last
    return StartState(file, sha, start_utc, float(max_age_s), chosen)


def apply_state(problem, state: StartState, file_label: str | None = None):
    """``problem`` starting from ``state``: the start energy (``energy_wh``, else SoC x
    capacity) and, where telemetry gives them, the buffers; both fixed for every rule."""
    e0 = problem.battery_initial_j.copy()
    raw0 = problem.raw_initial_bits.copy()
    dl0 = problem.downlink_initial_bits.copy()
    fix_buf = problem.fix_initial_buffers.copy()
    for s, name in enumerate(problem.satellite_names):
        r = state.rows[name]
        cap = float(problem.battery_capacity_j[s])
        if r.energy_wh is not None:
            if r.energy_wh * J_PER_WH > cap * (1 + 1e-9):
                raise InputError.one(state.file, f"row {r.row}: energy_wh", r.energy_wh,
                                     f"at most the battery capacity of {name}, {cap / J_PER_WH:.3f} Wh")
            e0[s] = r.energy_wh * J_PER_WH
        else:
            e0[s] = r.soc * cap
        if r.raw_bits is not None or r.processed_bits is not None:
            fix_buf[s] = True
            raw0[s] = r.raw_bits if r.raw_bits is not None else 0.0
            dl0[s] = r.processed_bits if r.processed_bits is not None else 0.0
        for key, value, capacity in (("raw_bits", raw0[s], problem.raw_capacity_bits[s]),
                                     ("processed_bits", dl0[s], problem.downlink_capacity_bits[s])):
            if value > capacity * (1 + 1e-9):
                raise InputError.one(state.file, f"row {r.row}: {key}", value,
                                     f"at most the buffer of {name}, {capacity:.6g} bit")
    return problem.copy(battery_initial_j=np.minimum(e0, problem.battery_capacity_j), raw_initial_bits=raw0,
                        downlink_initial_bits=dl0, fix_initial_energy=np.ones(problem.n_sat, bool),
                        fix_initial_buffers=fix_buf)
