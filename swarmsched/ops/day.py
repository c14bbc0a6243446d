"""One day's planning inputs, read and checked in one place: the scenario at a start and
horizon, another element-set file, a start state from telemetry, a kept plan and its
frozen span (:mod:`swarmsched.ops.inputs`, :mod:`~swarmsched.ops.state`,
:mod:`~swarmsched.ops.keep`), and the plan made from them."""
from __future__ import annotations

import hashlib
from dataclasses import dataclass, replace
from pathlib import Path

from swarmsched.errors import InputError
from swarmsched.geometry.timegrid import iso_utc
from swarmsched.judge.fine import MAX_FINE_SAMPLES
from swarmsched.judge.status import kept_verdict
from swarmsched.ops.inputs import load_plan_scenario
from swarmsched.ops.keep import (
    Frozen,
    frozen_span,
    load_previous,
    plan_kept,
    replay_frozen,
    start_from_previous,
)
from swarmsched.ops.state import STATE_MAX_AGE_S, StartState, apply_state, start_state
from swarmsched.problem.build import build
from swarmsched.solvers.compare import plan
from swarmsched.solvers.reductions import SolveOptions
from swarmsched.workload import plan_judge

__all__ = ["DayInputs", "prepare_day", "plan_day", "identity_inputs"]


@dataclass
class DayInputs:
    """The built problem (start state applied) and what it was made from."""

    built: object
    start_utc: object
    state: StartState | None = None
    frozen: Frozen | None = None
    element_file: str | None = None
    #: The judge decided before any work (:func:`swarmsched.workload.plan_judge`) and the
    #: line that says why ``auto`` became the step replay ("" when it did not).
    judge: str = "auto"
    judge_note: str = ""


def prepare_day(instance: str, *, fidelity: str = "topological", horizon_s: float | None = None,
                step_s: float | None = None, f_dr: float | None = None, start_utc=None,
                element_file: str | None = None, state_file: str | None = None,
                state_max_age_s: float = STATE_MAX_AGE_S, keep: str | None = None,
                freeze_s: float | None = None, link_confidence: float | None = None,
                truncate_at_decay: bool = False, judge: str = "auto", split: bool = False) -> DayInputs:
    """Load, build and set the start of one plan (every input checked before any solving).

    Parameters
    ----------
    instance : scenario file
    horizon_s, step_s, f_dr, fidelity : as ``solve`` takes them (None: the scenario's)
    start_utc : aware datetime, the plan's start (None: the scenario's ``start_utc``)
    element_file : TLE / 3LE or OMM file replacing every orbit
    state_file, state_max_age_s : telemetry giving the start state, and its largest age [s]
    keep, freeze_s : a ``solve --out`` folder whose commands fly unchanged over the first
        ``freeze_s`` seconds
    link_confidence : X/Ka-band links close with this probability (ITU-R P.618 rain fade,
        :func:`swarmsched.problem.build.build`); None: no rain margin
    truncate_at_decay : plan up to the last step sgp4 carries every satellite (``build``)
    judge, split : the judge asked for and whether the plan is solved satellite by satellite;
        the work of the plan and its judge is checked before the build
        (:func:`swarmsched.workload.plan_judge`, refused with InputError past a limit)
    """
    if (keep is None) != (freeze_s is None):
        raise InputError.one("--keep" if keep is None else "--freeze", "kept plan", keep or freeze_s,
                             "--keep PREV_DIR and --freeze DURATION together")
    if not (state_max_age_s > 0):
        raise InputError.one("--state-max-age", "age", state_max_age_s, "a duration > 0")
    previous = load_previous(keep) if keep is not None else None
    scenario = load_plan_scenario(instance, start_utc=start_utc, horizon_s=horizon_s, element_file=element_file)
    if step_s is not None and step_s > float(scenario.duration_s):
        raise InputError.one("--step", "step", step_s, f"seconds in (0, horizon = {float(scenario.duration_s):g} s]")
    judge, judge_note = plan_judge(scenario, step_s=step_s, judge=judge, split=split, max_fine_samples=MAX_FINE_SAMPLES)
    built = build(scenario, fidelity=fidelity, step_s=step_s, f_dr=f_dr, link_confidence=link_confidence,
                  truncate_at_decay=truncate_at_decay)
    day = DayInputs(built, scenario.start_utc, element_file=element_file, judge=judge, judge_note=judge_note)
    if state_file is not None:
        day.state = start_state(state_file, built.problem.satellite_names, scenario.start_utc, state_max_age_s)
        built.problem = apply_state(built.problem, day.state)
    if previous is not None:
        day.frozen = frozen_span(previous, built.problem, float(freeze_s), fidelity)
        built.problem = start_from_previous(built.problem, day.frozen, day.state)
    return day


def plan_day(day: DayInputs, method: str, options: SolveOptions | None = None, **changes):
    """``(schedule, trace)``: :func:`swarmsched.solvers.compare.plan`, or with a kept plan
    :func:`swarmsched.ops.keep.plan_kept` and the kept commands flown at 1 s over the frozen
    span (:func:`swarmsched.ops.keep.replay_frozen`: a floor they break makes the plan ``violates``)."""
    options = SolveOptions.of(options, **changes)
    if day.frozen is None:
        return plan(day.built.problem, method, options)
    schedule, trace = plan_kept(day.built.problem, day.frozen, method, replace(options, start=None))
    kept_verdict(schedule, replay_frozen(day.frozen, day.built, options.fidelity))
    return schedule, trace


def _sha(path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def identity_inputs(day: DayInputs) -> dict:
    """The day's inputs for the run's identity: start, element-set, state and kept-plan files
    (SHA-256 of their bytes)."""
    out = {"start_utc": iso_utc(day.start_utc)}
    if day.element_file is not None:
        out["element_file"] = {str(day.element_file): _sha(day.element_file)}
    if day.state is not None:
        out["state"] = {day.state.file: day.state.sha256}
    if day.frozen is not None:
        out["kept_plan"] = {day.frozen.previous.folder: dict(day.frozen.previous.sha256)}
    return out
