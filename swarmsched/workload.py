"""A work estimate before work: memory and time of a scenario's geometry and plan.

The cost of a run grows with the number of samples: steps (horizon / step) times
satellites, with terms per mode, per station and radio, and per target, and with the
seconds of the horizon (the build samples inside each step; the 1 s judge works on a 1 s
grid).  It is estimated phase by phase (:data:`PHASES`: geometry, build, solve, the step
replay and the 1 s judge); the coefficients below are fitted to the wall time and peak
resident memory of each phase as ``benchmarks/estimates.py`` measures them on the shipped
instances (one to fifty satellites, one hour to seven days, 1 s and 60 s steps), where the
estimate is within a factor of about two to three, enough to refuse a run that cannot
finish before it starts allocating.

A run past :data:`DEFAULT_MAX_MEMORY_GB` or :data:`DEFAULT_MAX_HOURS` is refused with the
numbers and the way to lift the limit (the environment variables
``SWARMSCHED_MAX_MEMORY_GB`` and ``SWARMSCHED_MAX_HOURS``): a scenario's own horizon when it
is loaded (:func:`check_workload`), the geometry of every propagation
(:func:`swarmsched.geometry.compute_geometry`), and a plan and its judge before its build
(:func:`plan_judge`: the 1 s judge that does not fit is refused under ``--judge fine`` and
replaced by the step replay, said in one line, under ``--judge auto``).
"""
from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, replace
from types import SimpleNamespace
from typing import Any

from swarmsched.errors import InputError

__all__ = ["Workload", "Phase", "PHASES", "estimate_workload", "check_workload", "plan_judge", "work_limits",
           "prescreen_text",
           "DEFAULT_MAX_MEMORY_GB", "DEFAULT_MAX_HOURS", "PRESCREEN_BYTES"]

#: Default ceilings of one run: resident memory [GB] and wall time [h].
DEFAULT_MAX_MEMORY_GB = 8.0
DEFAULT_MAX_HOURS = 2.0

#: Resident memory of the interpreter and the imported libraries [bytes].
BASE_BYTES = 150e6
#: Bytes per satellite-sample held by the geometry and the problem's arrays: state vectors,
#: Sun, shadow, beta, energy and data arrays ...
BYTES_PER_SAT_STEP = 1000.0
#: ... and per mode (solar power per mode, duty cycles) ...
BYTES_PER_SAT_STEP_MODE = 300.0
#: ... and per station and radio (look angles, visibility, rate caps) ...
BYTES_PER_SAT_STEP_LINK = 30.0
#: ... and per target (distance, zone flags, crossing search) [bytes].
BYTES_PER_SAT_STEP_TARGET = 48.0
#: Bytes per second of horizon of the satellite being built: the build samples power and
#: visibility inside each step (eclipse entries and exits, pass edges), whatever the step,
#: one satellite at a time.
BYTES_PER_SECOND = 500.0
#: Seconds of geometry per satellite-sample, and per station and per target on top.
GEOMETRY_S_PER_SAT_STEP = 2e-5
GEOMETRY_S_PER_SAT_STEP_STATION = 5e-6
GEOMETRY_S_PER_SAT_STEP_TARGET = 2.5e-7
#: Seconds of the problem's build per satellite-second of horizon.
BUILD_S_PER_SAT_SECOND = 1e-5
#: The program (LP / MILP) has per satellite-sample a column per mode, a few state columns
#: (:data:`STATE_COLUMNS`) and link columns where a station is in view, about
#: :data:`LINK_IN_VIEW` of the samples of each station and radio (a low orbit at 10 deg).
STATE_COLUMNS = 6
LINK_IN_VIEW = 0.1
#: Seconds per column of the program, growing as ``(1 + columns / SOLVE_KNEE_COLUMNS)``
#: (HiGHS's simplex, interior point and branch and bound are worse than linear in its size).
SOLVE_S_PER_COLUMN = 1.5e-4
SOLVE_KNEE_COLUMNS = 1e6
#: Bytes per column of the program (the matrix, HiGHS's copy and factors, the solution).
SOLVE_BYTES_PER_COLUMN = 2000.0
#: Rounds over the satellites of a plan solved satellite by satellite (``decompose``).
SPLIT_ROUNDS = 2
#: Seconds and working bytes per satellite-sample and mode of the step replay.
REPLAY_S_PER_SAMPLE = 2e-6
REPLAY_BYTES_PER_SAMPLE = 100.0
#: Seconds per satellite-second of the 1 s judge (its 1 s geometry and build of one satellite
#: and its replay), and per station on top.
FINE_S_PER_SAT_SECOND = 1.5e-5
FINE_S_PER_SAT_SECOND_STATION = 3e-6
#: Bytes per second of the 1 s judge's one satellite, and per station and radio on top.
FINE_BYTES_PER_SECOND = 400.0
FINE_BYTES_PER_SECOND_LINK = 40.0
#: Step of the 1 s judge [s] (:data:`swarmsched.judge.fine.FINE_STEP_S`).
FINE_STEP_S = 1.0

#: Phases of a run, in their order (:attr:`Workload.phases`).
PHASES = ("geometry", "build", "solve", "step judge", "fine judge")


@dataclass(frozen=True)
class Phase:
    """One phase of a run: its estimated wall time [s] and the peak resident memory of the
    run while it works [bytes] (what the phases before it keep, plus its own arrays)."""

    name: str
    seconds: float
    memory_bytes: float


@dataclass(frozen=True)
class Workload:
    """The size of a run and its estimated cost, phase by phase (:data:`PHASES`).

    ``memory_bytes`` is the peak over the phases, ``seconds`` their sum."""

    n_steps: int
    n_satellites: int
    n_stations: int
    n_targets: int
    n_modes: int
    n_radios: int
    phases: tuple = ()

    @property
    def memory_bytes(self) -> float:
        return max((ph.memory_bytes for ph in self.phases), default=BASE_BYTES)

    @property
    def seconds(self) -> float:
        return float(sum(ph.seconds for ph in self.phases))

    def phase(self, name: str) -> Phase:
        """The phase called ``name`` (:data:`PHASES`)."""
        return next(ph for ph in self.phases if ph.name == name)

    def only(self, *names: str) -> "Workload":
        """The same run restricted to the phases ``names``."""
        return replace(self, phases=tuple(ph for ph in self.phases if ph.name in names))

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


def _held_bytes(sat_steps: float, horizon_s: float, n_modes: int, n_links: int, n_tg: int) -> float:
    """Bytes the geometry and the problem's arrays hold (``sat_steps`` samples over ``horizon_s``)."""
    return (BASE_BYTES + BYTES_PER_SECOND * horizon_s
            + sat_steps * (BYTES_PER_SAT_STEP + BYTES_PER_SAT_STEP_MODE * n_modes
                           + BYTES_PER_SAT_STEP_LINK * n_links + BYTES_PER_SAT_STEP_TARGET * n_tg))


def _solve_phase(sat_steps: float, n_sat: int, n_modes: int, n_links: int, held: float, split: bool) -> Phase:
    """The program's solve: one program, or ``SPLIT_ROUNDS`` rounds of one per satellite."""
    columns = sat_steps * (n_modes + STATE_COLUMNS + LINK_IN_VIEW * n_links)
    if split and n_sat > 1:    # the coordinator keeps every satellite's program and plans
        one = columns / n_sat
        return Phase("solve", SPLIT_ROUNDS * n_sat * SOLVE_S_PER_COLUMN * one * (1.0 + one / SOLVE_KNEE_COLUMNS),
                     held + SOLVE_BYTES_PER_COLUMN * columns)
    return Phase("solve", SOLVE_S_PER_COLUMN * columns * (1.0 + columns / SOLVE_KNEE_COLUMNS),
                 held + SOLVE_BYTES_PER_COLUMN * columns)


def estimate_workload(scenario: Any, horizon_s: float | None = None, step_s: float | None = None, *,
                      judge: str = "step", split: bool = False) -> Workload:
    """Estimated memory [bytes] and time [s] of planning ``scenario``, phase by phase.

    Parameters
    ----------
    scenario : Scenario
        A loaded scenario (models attached, as ``load_scenario`` returns it).
    horizon_s, step_s : float, optional
        Horizon and step [s]; default: the scenario's.
    judge : {"step", "fine"}
        The judge whose phase is estimated beside the step replay: ``fine`` adds the 1 s
        replay (its 1 s geometry and build, one satellite at a time, and its replay).
    split : bool
        The program is solved satellite by satellite (``decompose``): its time is
        :data:`SPLIT_ROUNDS` rounds over the satellites.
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
    n_links = n_gs * max(n_radios, 1)
    sat_steps, sat_seconds = float(n_steps) * n_sat, horizon * n_sat
    held = _held_bytes(sat_steps, horizon, n_modes, n_links, n_tg)
    geometry_s = sat_steps * (GEOMETRY_S_PER_SAT_STEP + GEOMETRY_S_PER_SAT_STEP_STATION * n_gs
                              + GEOMETRY_S_PER_SAT_STEP_TARGET * n_tg)
    build_s = BUILD_S_PER_SAT_SECOND * sat_seconds
    replay = sat_steps * n_modes
    phases = [Phase("geometry", geometry_s, held), Phase("build", build_s, held),
              _solve_phase(sat_steps, n_sat, n_modes, n_links, held, split),
              Phase("step judge", REPLAY_S_PER_SAMPLE * replay, held + REPLAY_BYTES_PER_SAMPLE * replay)]
    if judge == "fine":
        seconds = sat_seconds * (FINE_S_PER_SAT_SECOND + FINE_S_PER_SAT_SECOND_STATION * n_gs)
        one = horizon / FINE_STEP_S * (FINE_BYTES_PER_SECOND + FINE_BYTES_PER_SECOND_LINK * n_links)
        phases.append(Phase("fine judge", seconds, held + one))
    return Workload(n_steps, n_sat, n_gs, n_tg, n_modes, n_radios, tuple(phases))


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


def check_workload(scenario: Any, horizon_s: float | None = None, step_s: float | None = None, *,
                   phases: tuple = PHASES[:4], judge: str = "step") -> Workload:
    """The estimate of ``phases`` (:data:`PHASES`; default: a plan judged by the step replay);
    InputError (one line: the sizes, the estimate, the limit, how to lift it) past a limit."""
    work = estimate_workload(scenario, horizon_s, step_s, judge=judge).only(*phases)
    _refuse(getattr(scenario, "path", None) or "scenario", work)
    return work


def plan_judge(scenario: Any, horizon_s: float | None = None, step_s: float | None = None, *,
               judge: str = "auto", split: bool = False, max_fine_samples: float = math.inf) -> tuple[str, str]:
    """The judge of a plan decided before any work: ``(judge, note)``.

    ``judge`` is ``auto``, ``step`` or ``fine`` (:data:`swarmsched.judge.fine.JUDGES`).  The plan
    judged by the step replay is checked first (InputError past a limit); ``fine`` is refused
    (InputError) when the 1 s judge's phase is past a limit; ``auto`` stays ``auto`` (the 1 s
    judge where it applies) when that phase fits, else becomes ``step`` with a one-line
    ``note`` saying why.  ``split``: the plan is solved satellite by satellite (``decompose``).
    ``max_fine_samples``: the 1 s judge's own limit of seconds x satellites x modes
    (:data:`swarmsched.judge.fine.MAX_FINE_SAMPLES`), checked the same way.
    """
    file = getattr(scenario, "path", None) or "scenario"
    work = estimate_workload(scenario, horizon_s, step_s, judge="step" if judge == "step" else "fine", split=split)
    _refuse(file, work.only(*PHASES[:4]))
    if judge == "step":
        return "step", ""
    fine = work.only("fine judge")
    samples = math.ceil(float(horizon_s if horizon_s is not None else scenario.duration_s) / FINE_STEP_S) \
        * work.n_satellites * work.n_modes
    if judge == "fine":
        _refuse(file, fine, " for the 1 s judge (--judge step replays the plan at its own step)")
        if samples > max_fine_samples:
            raise InputError.one(str(file), "duration_s", f"{samples} samples (1 s steps x satellites x modes)",
                                 f"at most {max_fine_samples:.0f} for the 1 s judge (--judge step replays the "
                                 "plan at its own step)")
        return "fine", ""
    max_gb, max_h = work_limits()
    if samples > max_fine_samples:
        return "step", (f"judge: the step replay; the 1 s replay's {samples} samples (1 s steps x satellites x "
                        f"modes) are past its limit of {max_fine_samples:.0f}")
    if fine.memory_bytes <= max_gb * 1e9 and fine.seconds <= max_h * 3600.0:
        return "auto", ""
    return "step", (f"judge: the step replay; the 1 s replay would take about {fine.memory_bytes / 1e9:.3g} GB "
                    f"and {_duration(fine.seconds)}, past the limit of {max_gb:g} GB and {max_h:g} h")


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
    parse = replace(work, phases=(Phase("parse", PARSE_SECONDS_PER_BYTE * len(text),
                                        BASE_BYTES + PARSE_BYTES_PER_BYTE * len(text)),) + work.phases)
    try:
        _refuse(file, parse, f" at the file's own horizon, parsing its {len(text) / 1e6:.0f} MB included")
    except InputError as error:
        return error.problems
    return []
