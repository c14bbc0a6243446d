"""A work estimate before work: memory and time of a scenario's geometry and plan.

The cost of a run grows with the number of samples: steps (horizon / step) times
satellites, with terms per mode, per station and radio, and per target.  The
coefficients below are fitted to the peak resident memory and wall time of
``swarmsched solve --method lp`` on the shipped instances and on scenarios with
many targets; the estimate is meant to be right within a factor of about two,
enough to refuse a run that cannot finish before it starts allocating.

A run past :data:`DEFAULT_MAX_MEMORY_GB` or :data:`DEFAULT_MAX_HOURS` is refused
(:func:`check_workload`, called by :func:`swarmsched.geometry.compute_geometry`, so
every command that propagates checks it) with the numbers and the way to lift the
limit: the environment variables ``SWARMSCHED_MAX_MEMORY_GB`` and
``SWARMSCHED_MAX_HOURS``.
"""
from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any

from swarmsched.errors import InputError

__all__ = ["Workload", "estimate_workload", "check_workload", "work_limits", "prescreen_text",
           "DEFAULT_MAX_MEMORY_GB", "DEFAULT_MAX_HOURS", "PRESCREEN_BYTES"]

#: Default ceilings of one run: resident memory [GB] and wall time [h].
DEFAULT_MAX_MEMORY_GB = 8.0
DEFAULT_MAX_HOURS = 2.0

#: Resident memory of the interpreter and the imported libraries [bytes].
BASE_BYTES = 150e6
#: Bytes per satellite-sample: state vectors, Sun, shadow, beta, energy and data arrays.
BYTES_PER_SAT_STEP = 2000.0
#: ... and per mode (solar power per mode, duty cycles and their LP columns).
BYTES_PER_SAT_STEP_MODE = 500.0
#: ... and per station and radio (look angles, visibility, rate caps, link columns).
BYTES_PER_SAT_STEP_LINK = 1000.0
#: ... and per target (distance, zone flags, crossing search) [bytes].
BYTES_PER_SAT_STEP_TARGET = 48.0
#: Seconds per satellite-sample of geometry, build and LP; the LP grows faster than linearly,
#: as ``(1 + n / LP_KNEE_SAT_STEPS)``.
SECONDS_PER_SAT_STEP = 5e-4
LP_KNEE_SAT_STEPS = 20000.0
#: Seconds per satellite-sample and target (distance and crossing refinement).
SECONDS_PER_SAT_STEP_TARGET = 2.5e-7


@dataclass(frozen=True)
class Workload:
    """The size of a run and its estimated cost."""

    n_steps: int
    n_satellites: int
    n_stations: int
    n_targets: int
    n_modes: int
    n_radios: int
    memory_bytes: float
    seconds: float

    def describe(self) -> str:
        return (f"{self.n_steps} steps x {self.n_satellites} satellites x {self.n_stations} stations x "
                f"{self.n_targets} targets: about {self.memory_bytes / 1e9:.3g} GB and "
                f"{_duration(self.seconds)}")


def _duration(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.3g} h"


def estimate_workload(scenario: Any, horizon_s: float | None = None, step_s: float | None = None) -> Workload:
    """Estimated memory [bytes] and time [s] of planning ``scenario`` (horizon, step override it).

    Parameters
    ----------
    scenario : Scenario
        A loaded scenario (models attached, as ``load_scenario`` returns it).
    horizon_s, step_s : float, optional
        Horizon and step [s]; default: the scenario's.
    """
    horizon = float(horizon_s if horizon_s is not None else scenario.duration_s)
    step = float(step_s if step_s is not None else scenario.step_s)
    n_steps = int(math.ceil(horizon / step)) if step > 0 else 0
    sats = list(scenario.spacecraft)
    n_sat = len(sats)
    n_gs = len(getattr(scenario, "ground_stations", None) or [])
    n_tg = len(getattr(scenario, "targets", None) or [])
    models = [getattr(sc, "model", None) for sc in sats]
    n_modes = max((len(m.modes) for m in models if hasattr(m, "modes")), default=1)
    n_radios = max((len(m.radios) for m in models if hasattr(m, "radios")), default=1)
    sat_steps = float(n_steps) * n_sat
    per_sample = (BYTES_PER_SAT_STEP + BYTES_PER_SAT_STEP_MODE * n_modes
                  + BYTES_PER_SAT_STEP_LINK * n_gs * max(n_radios, 1) + BYTES_PER_SAT_STEP_TARGET * n_tg)
    memory = BASE_BYTES + sat_steps * per_sample
    seconds = (SECONDS_PER_SAT_STEP * sat_steps * (1.0 + sat_steps / LP_KNEE_SAT_STEPS)
               + SECONDS_PER_SAT_STEP_TARGET * sat_steps * n_tg)
    return Workload(n_steps, n_sat, n_gs, n_tg, n_modes, n_radios, memory, seconds)


def _limit(name: str, default: float) -> float:
    text = os.environ.get(name)
    if text is None or not text.strip():
        return default
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0:   # also NaN
        raise InputError.one(name, "", text, "a number > 0 (or 'inf' for no limit)")
    return value


def work_limits() -> tuple[float, float]:
    """``(max_memory_gb, max_hours)``: the environment's ``SWARMSCHED_MAX_MEMORY_GB`` / ``_HOURS`` or the defaults."""
    return (_limit("SWARMSCHED_MAX_MEMORY_GB", DEFAULT_MAX_MEMORY_GB),
            _limit("SWARMSCHED_MAX_HOURS", DEFAULT_MAX_HOURS))


def check_workload(scenario: Any, horizon_s: float | None = None, step_s: float | None = None) -> Workload:
    """The estimate; InputError (one line: the sizes, the estimate, the limit, how to lift it) past a limit."""
    work = estimate_workload(scenario, horizon_s, step_s)
    _refuse(getattr(scenario, "path", None) or "scenario", work)
    return work


def _refuse(file, work: Workload, note: str = "") -> None:
    max_gb, max_h = work_limits()
    if work.memory_bytes > max_gb * 1e9:
        raise InputError.one(str(file), "duration_s / step_s", work.describe(),
                             f"at most {max_gb:g} GB of memory{note} (a shorter horizon, a longer step, "
                             "fewer targets; or set SWARMSCHED_MAX_MEMORY_GB to lift the limit)")
    if work.seconds > max_h * 3600.0:
        raise InputError.one(str(file), "duration_s / step_s", work.describe(),
                             f"at most {max_h:g} h of work{note} (a shorter horizon, a longer step; "
                             "or set SWARMSCHED_MAX_HOURS to lift the limit)")


#: Scenario text longer than this is sized from its text before it is parsed [bytes]:
#: parsing itself costs about :data:`PARSE_BYTES_PER_BYTE` of memory and
#: :data:`PARSE_SECONDS_PER_BYTE` of time per byte of YAML (a 50 MB file: 3.2 GB, 117 s).
PRESCREEN_BYTES = 1_000_000
PARSE_BYTES_PER_BYTE = 64.0
PARSE_SECONDS_PER_BYTE = 2.4e-6


def _count(key: str, text: str) -> int:
    """Occurrences of ``key:`` as a whole key (``model`` is not ``shadow_model``), at C speed."""
    return text.count(f"{key}:") - text.count(f"_{key}:")


def _top_number(key: str, text: str) -> float | None:
    m = re.search(rf"(?:\A|\n){key}[ \t]*:[ \t]*['\"]?([0-9.eE+-]+)['\"]?[ \t]*(?:#[^\n]*)?(?:\n|\Z)", text)
    try:
        return float(m.group(1)) if m else None
    except ValueError:
        return None


def prescreen_text(file: str, text: str) -> list:
    """Problems of a large scenario text found before parsing it: its work estimate from counted
    keys (``radius_km`` per target, ``min_elevation_deg`` per station, ``model`` per spacecraft,
    the top-level ``duration_s`` and ``step_s``) plus the cost of parsing it; ``[]`` when it fits
    (or the text is small, or its horizon cannot be read without parsing).
    """
    if len(text) < PRESCREEN_BYTES:
        return []
    duration, step = _top_number("duration_s", text), _top_number("step_s", text)
    if not (duration and step and duration > 0 and step > 0 and math.isfinite(duration / step)):
        return []
    counted = SimpleNamespace(
        path=file, duration_s=duration, step_s=step,
        spacecraft=[SimpleNamespace()] * max(_count("model", text), 1),
        ground_stations=[None] * _count("min_elevation_deg", text),
        targets=[None] * _count("radius_km", text))
    work = estimate_workload(counted)
    parse = Workload(work.n_steps, work.n_satellites, work.n_stations, work.n_targets, work.n_modes, work.n_radios,
                     work.memory_bytes + PARSE_BYTES_PER_BYTE * len(text),
                     work.seconds + PARSE_SECONDS_PER_BYTE * len(text))
    try:
        _refuse(file, parse, f" at the file's own horizon, parsing its {len(text) / 1e6:.0f} MB included")
    except InputError as error:
        return error.problems
    return []
