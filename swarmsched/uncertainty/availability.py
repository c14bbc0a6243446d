"""Pass availability: the probability that a pass is usable (not lost to weather, a
station taken by another mission, an antenna fault).

Each ground station's ``availability`` key (default 1) applies to all its passes; a
per-pass CSV file (``station,utc,availability``; ``utc`` any instant inside the pass,
ISO 8601) overrides the passes it names, e.g. from a weather forecast or a booking
calendar.  Passes are those of :func:`swarmsched.program.robust.station_passes`.
"""
from __future__ import annotations

import csv
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from swarmsched.errors import InputError
from swarmsched.program.robust import station_passes

__all__ = ["pass_availability", "AVAILABILITY_COLUMNS"]

AVAILABILITY_COLUMNS = ("station", "utc", "availability")


def _utc(text: str) -> datetime:
    t = datetime.fromisoformat(text.strip().replace("Z", "+00:00"))
    return t if t.tzinfo is not None else t.replace(tzinfo=timezone.utc)


def pass_availability(built, path: str | Path | None = None) -> np.ndarray:
    """(P,) availability of every station pass of ``built.problem`` [fraction]."""
    p = built.problem
    passes = station_passes(p)
    per_station = np.array([float(getattr(st, "availability", 1.0)) for st in built.scenario.ground_stations])
    out = per_station[passes.station] if len(passes) else np.zeros(0)
    if path is None:
        return out
    path = Path(path)
    if not path.is_file():
        raise InputError.one("--availability", "", str(path), "an existing CSV file (station,utc,availability)")
    names = list(p.station_names)
    start = p.start_utc
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        if list(reader.fieldnames or [])[:3] != list(AVAILABILITY_COLUMNS):
            raise InputError.one(str(path), "header", ",".join(reader.fieldnames or []), ",".join(AVAILABILITY_COLUMNS))
        for n, row in enumerate(reader, start=2):
            where = f"row {n}"
            if row["station"] not in names:
                raise InputError.one(str(path), f"{where}.station", row["station"], f"one of {', '.join(names)}")
            try:
                when = _utc(row["utc"])
            except (ValueError, AttributeError):
                raise InputError.one(str(path), f"{where}.utc", row["utc"], "an ISO 8601 UTC time, e.g. 2009-05-28T09:35:00Z") from None
            try:
                value = float(row["availability"])
            except (TypeError, ValueError):
                value = float("nan")
            if not 0.0 <= value <= 1.0:
                raise InputError.one(str(path), f"{where}.availability", row["availability"], "a probability in [0, 1]")
            step = (when - start).total_seconds() / p.step_s
            g = names.index(row["station"])
            hit = np.flatnonzero((passes.station == g) & (passes.start <= step) & (step < passes.stop))
            if not hit.size:
                raise InputError.one(str(path), f"{where}.utc", row["utc"], f"a time inside a pass of {row['station']}")
            out[hit] = value
    return out
