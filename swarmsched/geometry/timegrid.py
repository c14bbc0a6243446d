"""The time axis shared by every per-step array.

A :class:`TimeGrid` holds ``n_steps`` samples ``t_s = k * step_s`` (k = 0 .. n_steps-1)
from ``start_utc``; sample k stands for the step ``[t_s[k], t_s[k] + step_s)``, so
``n_steps = ceil(duration_s / step_s)`` and the horizon ends at ``start + duration_s``.
Times are UTC; ``jd`` / ``fr`` are the split Julian date that sgp4 takes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from datetime import datetime, timedelta, timezone

import numpy as np
from sgp4.api import jday

from swarmsched.constants import SECONDS_PER_DAY


def as_utc(when: datetime | str) -> datetime:
    """Parse an ISO 8601 string (``Z`` allowed) or a datetime into an aware UTC datetime."""
    if isinstance(when, str):
        when = datetime.fromisoformat(when.strip().replace("Z", "+00:00"))
    if when.tzinfo is None:
        when = when.replace(tzinfo=timezone.utc)
    return when.astimezone(timezone.utc)


def split_julian(when: datetime) -> tuple[float, float]:
    """Split Julian date ``(jd, fr)`` of a UTC datetime, as sgp4 takes it."""
    when = as_utc(when)
    sec = when.second + when.microsecond * 1e-6
    return jday(when.year, when.month, when.day, when.hour, when.minute, sec)


#: The one format of every time swarmsched writes: ISO 8601, UTC, ``Z``, whole seconds.
ISO_UTC_FORMAT = "%Y-%m-%dT%H:%M:%SZ"


def iso_utc(when: datetime) -> str:
    """``2009-05-28T01:02:03Z`` (rounded to the second)."""
    when = as_utc(when)
    if when.microsecond >= 500_000:
        when = when + timedelta(seconds=1)
    return when.strftime(ISO_UTC_FORMAT)


def iso_utc_ms(when: datetime) -> str:
    """``2009-05-28T01:02:03.456Z`` (rounded to the millisecond): the times of a plan's
    products (``commands.csv``, ``passes.csv``; ``passes.ics`` from the same values)."""
    when = as_utc(when)
    ms = int(round(when.microsecond / 1000.0))
    when = when.replace(microsecond=0) + timedelta(milliseconds=ms)
    return when.strftime(ISO_UTC_FORMAT[:-1]) + f".{when.microsecond // 1000:03d}Z"


def iso_utc_many(start_utc: datetime, t_s: np.ndarray) -> np.ndarray:
    """:func:`iso_utc` of ``start_utc + t_s`` for many offsets [s], vectorised (object array)."""
    import pandas as pd

    times = pd.Timestamp(as_utc(start_utc)) + pd.to_timedelta(np.asarray(t_s, dtype=float), unit="s")
    return np.asarray(times.round("s").strftime(ISO_UTC_FORMAT), dtype=object)


@dataclass(frozen=True)
class TimeGrid:
    """Uniform UTC sample grid.

    Attributes
    ----------
    start_utc : datetime
        Start of the horizon (timezone-aware, UTC).
    step_s : float
        Sample spacing [s].
    n_steps : int
        Number of samples.
    duration_s : float
        Horizon length [s] (``(n_steps - 1) * step_s < duration_s <= n_steps * step_s``).
    """

    start_utc: datetime
    step_s: float
    n_steps: int
    duration_s: float
    t_s: np.ndarray = field(repr=False)
    jd: np.ndarray = field(repr=False)
    fr: np.ndarray = field(repr=False)

    @classmethod
    def from_horizon(cls, start_utc: datetime | str, duration_s: float, step_s: float) -> "TimeGrid":
        """Grid of ``ceil(duration_s / step_s)`` samples from ``start_utc``."""
        if not duration_s > 0 or not step_s > 0:
            raise ValueError(f"duration_s and step_s must be > 0, got {duration_s}, {step_s}")
        start = as_utc(start_utc)
        # 1e-9 guards against 86400/60 = 1440.0000000002 style rounding.
        n = max(1, math.ceil(duration_s / step_s - 1e-9))
        t_s = np.arange(n, dtype=float) * float(step_s)
        jd0, fr0 = split_julian(start)
        return cls(start, float(step_s), n, float(duration_s), t_s, *julian_at(jd0, fr0, t_s))

    @property
    def end_utc(self) -> datetime:
        """End of the horizon ``start_utc + duration_s``."""
        return self.start_utc + timedelta(seconds=self.duration_s)

    def datetimes(self) -> list[datetime]:
        """The samples as aware UTC datetimes."""
        return [self.start_utc + timedelta(seconds=float(t)) for t in self.t_s]

    def utc_at(self, t_s: float) -> datetime:
        """UTC datetime of an offset ``t_s`` [s] from the start."""
        return self.start_utc + timedelta(seconds=float(t_s))

    def julian(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Split Julian dates of arbitrary offsets ``t_s`` [s] from the start."""
        return julian_at(float(self.jd[0]), float(self.fr[0]), np.asarray(t_s, dtype=float))


def julian_at(jd0: float, fr0: float, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Split Julian date of ``jd0 + fr0 + t_s / 86400`` keeping the whole part constant.

    sgp4 only uses ``jd + fr``; keeping ``jd`` fixed and letting ``fr`` exceed 1 keeps
    full double precision in ``fr`` (about 1e-11 day = 1 microsecond).
    """
    t_s = np.asarray(t_s, dtype=float)
    return np.full(t_s.shape, jd0), fr0 + t_s / SECONDS_PER_DAY
