"""Keep what is uplinked: ``--keep PREV_DIR --freeze DURATION``.

The previous plan's decisions (``PREV_DIR/schedule.npz``, on ``PREV_DIR/problem.npz``; its
``commands.csv`` is their flyable form) over ``[start, start + freeze]`` fly unchanged.
How: the frozen steps are **replayed**, not re-optimised.  The new horizon is split at the
end of the frozen span; the frozen steps carry the previous plan's decisions as they are,
the replay of them on the new problem (its start state: telemetry, or the previous plan's
own prediction at the start) gives the state at the end of the span, and the rest of the
horizon is planned from that state by any method.  A pass the frozen commands have begun
goes on without a second set-up (``ScheduleProblem.setup_paid``).  The two parts are joined
and the whole plan is judged once on the whole horizon, so the judge sees no seam: one
battery, one pair of buffers, each pass once.

Why a replay rather than fixing the program's variables: it is the same for every method
(the heuristics have no variables to fix), and when the measured start differs from the
previous plan's prediction the frozen commands still fly as uplinked - the replay then
says what they do from the measured state (and the judge flags a floor they now break),
where fixed variables would make the program infeasible without saying why.

The frozen span covers whole steps: ``freeze`` is rounded up to the step of the plan.  The
new start must fall on the previous plan's step grid, inside its horizon, with the same
step, satellites, modes, stations, radios and fidelity.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, replace
from datetime import timedelta
from pathlib import Path

import numpy as np

from swarmsched.errors import NO_VALUE, InputError, Problem
from swarmsched.geometry.timegrid import iso_utc
from swarmsched.judge.simulate import Trace, simulate
from swarmsched.judge.status import has_plan
from swarmsched.judge.tolerances import TX_USED_SHARE
from swarmsched.judge.verdict import judge
from swarmsched.problem.problem import ScheduleProblem
from swarmsched.problem.schedule import Schedule
from swarmsched.solvers.methods import FLEET_METHODS, OPTIMAL_METHODS, solve
from swarmsched.solvers.optimal import solve_optimal
from swarmsched.solvers.reductions import SolveOptions, Sustain, check_options

__all__ = ["PreviousPlan", "Frozen", "load_previous", "frozen_span", "start_from_previous", "plan_kept",
           "PLAN_FILES"]

#: Files of a ``solve --out`` folder that keeping and replaying a plan read.
PLAN_FILES = ("problem.npz", "schedule.npz", "summary.json")


@dataclass
class PreviousPlan:
    """A plan written by ``solve --out``: its problem, decisions, replay and summary."""

    folder: str
    problem: ScheduleProblem
    schedule: Schedule
    trace: Trace
    summary: dict
    sha256: dict = field(default_factory=dict)


@dataclass
class Frozen:
    """The kept span: ``steps`` steps of ``previous`` from its step ``offset``."""

    previous: PreviousPlan
    offset: int
    steps: int
    start_utc: object
    end_utc: object
    freeze_s: float

    def as_dict(self) -> dict:
        return {"from": self.previous.folder, "start_utc": iso_utc(self.start_utc), "end_utc": iso_utc(self.end_utc),
                "steps": int(self.steps), "freeze_s": float(self.freeze_s),
                "span_s": float(self.steps * self.previous.problem.step_s),
                "previous_files": dict(self.previous.sha256)}


def load_previous(folder: str | Path, option: str = "--keep") -> PreviousPlan:
    """Read a plan folder (:data:`PLAN_FILES`) and replay it (the step judge)."""
    import hashlib
    d = Path(folder)
    if not d.is_dir():
        raise InputError.one(option, "plan folder", str(folder), "a folder written by solve --out")
    missing = [n for n in PLAN_FILES if not (d / n).is_file()]
    if missing:
        raise InputError(Problem(str(d), "", NO_VALUE, f"a plan folder written by solve --out (it lacks "
                                                       f"{', '.join(missing)}; plans written before schedule.npz "
                                                       "existed must be planned again)"))
    try:
        problem = ScheduleProblem.from_npz(d / "problem.npz")
        schedule = Schedule.from_npz(d / "schedule.npz")
        summ = json.loads((d / "summary.json").read_text(encoding="utf-8"))
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise InputError(Problem(str(d), "", NO_VALUE, f"a readable plan folder ({error})")) from None
    if problem.start_utc is None:
        raise InputError.one(str(d / "problem.npz"), "start_utc", None, "a plan on the clock (a UTC start)")
    sha = {n: hashlib.sha256((d / n).read_bytes()).hexdigest() for n in PLAN_FILES + ("commands.csv",)
           if (d / n).is_file()}
    return PreviousPlan(str(d), problem, schedule, simulate(problem, schedule), summ, sha)


def frozen_span(previous: PreviousPlan, problem: ScheduleProblem, freeze_s: float, fidelity: str) -> Frozen:
    """The steps of ``previous`` that fly unchanged from ``problem``'s start (checked)."""
    prev, where = previous.problem, previous.folder
    for name in ("satellite_names", "mode_names", "station_names", "radio_names"):
        if list(getattr(prev, name)) != list(getattr(problem, name)):
            raise InputError.one(where, name, getattr(prev, name), f"the plan's {name.split('_')[0]}s "
                                 f"{', '.join(getattr(problem, name))} (the same scenario)")
    if not math.isclose(prev.step_s, problem.step_s):
        raise InputError.one(where, "step_s", prev.step_s, f"the step of this plan, {problem.step_s:g} s")
    if previous.schedule.fidelity != fidelity:
        raise InputError.one(where, "fidelity", previous.schedule.fidelity, f"the fidelity of this plan, {fidelity}")
    lead_s = (problem.start_utc - prev.start_utc).total_seconds()
    offset = lead_s / prev.step_s
    if abs(offset - round(offset)) > 1e-6 or round(offset) < 0 or round(offset) >= prev.n_steps:
        end = prev.start_utc + timedelta(seconds=prev.horizon_s)
        raise InputError.one("--start", "start", iso_utc(problem.start_utc),
                             f"a step start of the kept plan ({iso_utc(prev.start_utc)} + k x {prev.step_s:g} s, "
                             f"before its end {iso_utc(end)})")
    offset = int(round(offset))
    steps = int(math.ceil(freeze_s / problem.step_s - 1e-9))
    steps = min(steps, prev.n_steps - offset, problem.n_steps)
    start = problem.start_utc
    return Frozen(previous, offset, steps, start, start + timedelta(seconds=steps * problem.step_s), float(freeze_s))


def _paid_at(problem: ScheduleProblem, tx: np.ndarray, boundary: int, paid0: np.ndarray) -> np.ndarray:
    """(S, G, K): a pass of ``problem`` (:attr:`ScheduleProblem.link_passes`) at steps
    ``boundary - 1`` and ``boundary`` on
    which the decisions ``tx`` (steps ``[0, boundary)``) already sent (its set-up is paid)."""
    S, G, K = problem.n_sat, problem.n_stations, problem.n_radios
    paid = np.zeros((S, G, K), bool)
    if boundary <= 0 or boundary >= problem.n_steps:
        return paid
    passes = problem.link_passes
    for s in range(S):
        for g in range(G):
            i = passes.index[s, boundary, g]
            if i < 0 or passes.index[s, boundary - 1, g] != i:
                continue
            a = int(passes.start[i])
            sent = tx[s, a:boundary, g, :].sum(axis=0) > TX_USED_SHARE
            paid[s, g] = sent | (paid0[s, g] if a == 0 else False)
    return paid


def start_from_previous(problem: ScheduleProblem, frozen: Frozen, state=None) -> ScheduleProblem:
    """``problem`` starting where the kept plan is at the start: the energy and buffers the
    telemetry ``state`` gives (:class:`~swarmsched.ops.state.StartState`, already applied to
    ``problem``), the kept plan's prediction at the start for the rest, and the passes it has begun."""
    prev, trace, k = frozen.previous.problem, frozen.previous.trace, frozen.offset
    paid = _paid_at(prev, np.asarray(frozen.previous.schedule.tx_time, float), k, prev.setup_paid)
    e0 = np.minimum(trace.energy_j[:, k], problem.battery_capacity_j)
    raw0, dl0 = trace.raw_bits[:, k].copy(), trace.downlink_buffer_bits[:, k].copy()
    for s, name in enumerate(problem.satellite_names):
        row = state.rows.get(name) if state is not None else None
        if row is not None:
            e0[s] = problem.battery_initial_j[s]
            if row.raw_bits is not None or row.processed_bits is not None:
                raw0[s], dl0[s] = problem.raw_initial_bits[s], problem.downlink_initial_bits[s]
    return problem.copy(battery_initial_j=e0, raw_initial_bits=raw0, downlink_initial_bits=dl0,
                        fix_initial_energy=np.ones(problem.n_sat, bool),
                        fix_initial_buffers=np.ones(problem.n_sat, bool), setup_paid=paid)


def _part(sched: Schedule, name: str, a: int, b: int):
    v = getattr(sched, name)
    return None if v is None else np.asarray(v)[:, a:b].copy()


def _frozen_schedule(frozen: Frozen) -> Schedule:
    prev, a = frozen.previous.schedule, frozen.offset
    b = a + frozen.steps
    arrays = {n: _part(prev, n, a, b) for n in ("duty", "tx_time", "bits", "processed_bits", "collected_bits",
                                               "pass_used", "tx_energy_j", "mode_processed_bits",
                                               "mode_collected_bits")}
    return Schedule(**arrays, method="kept", status="heuristic", link=prev.link, fidelity=prev.fidelity,
                    perpetual="off")


def _join(problem: ScheduleProblem, first: Schedule, p_first, rest: Schedule, p_rest) -> dict:
    out = {}
    for n in ("duty", "tx_time", "bits", "processed_bits", "collected_bits", "pass_used"):
        out[n] = np.concatenate([np.asarray(getattr(first, n)), np.asarray(getattr(rest, n))], axis=1)
    for n, which in (("mode_processed_bits", "processed"), ("mode_collected_bits", "collected")):
        out[n] = np.concatenate([first.slice_bits(p_first, which), rest.slice_bits(p_rest, which)], axis=1)
    if first.link == "shannon" or rest.link == "shannon":
        zero = lambda s: np.zeros_like(np.asarray(s.tx_time, float))
        out["tx_energy_j"] = np.concatenate([first.tx_energy_j if first.tx_energy_j is not None else zero(first),
                                             rest.tx_energy_j if rest.tx_energy_j is not None else zero(rest)], axis=1)
    return out


def plan_kept(problem: ScheduleProblem, frozen: Frozen, method: str, options: SolveOptions | None = None,
              **changes) -> tuple[Schedule, Trace]:
    """The plan of ``problem`` whose first ``frozen.steps`` steps are the kept plan's (module
    docstring), the rest solved with ``options`` (and ``changes``): ``(schedule, trace)``,
    judged on the whole horizon."""
    o = check_options(method, SolveOptions.of(options, **changes))
    fidelity, perpetual = o.fidelity, o.perpetual
    n, T = frozen.steps, problem.n_steps
    first = _frozen_schedule(frozen)
    if first.link == "shannon" and method != "conic" or first.link != "shannon" and method == "conic":
        raise InputError.one(frozen.previous.folder, "method", frozen.previous.schedule.method,
                             f"a plan with the same link model as --method {method} (linear or Shannon)")
    p_first = problem.window(0, n)
    t_first = simulate(p_first, first)
    if n >= T:
        sched = replace(first, method=f"kept ({frozen.previous.schedule.method})")
        return sched, judge(problem, sched)
    paid = _paid_at(problem, np.asarray(first.tx_time, float), n, problem.setup_paid)
    p_rest = problem.window(n, T, battery_initial_j=np.minimum(t_first.energy_j[:, -1], problem.battery_capacity_j),
                            raw_initial_bits=t_first.raw_bits[:, -1],
                            downlink_initial_bits=t_first.downlink_buffer_bits[:, -1],
                            fix_initial_energy=np.ones(problem.n_sat, bool),
                            fix_initial_buffers=np.ones(problem.n_sat, bool), setup_paid=paid)
    optimal = method in OPTIMAL_METHODS + FLEET_METHODS
    ends = perpetual in ("sustain", "cyclic", "from-start")
    rest_o, sustain, inverse = replace(o, start=None), Sustain(solve_optimal), None
    if optimal and perpetual == "sustain":
        # the whole plan's rule: end with at least the lower of its start energy and the steady
        # state, the steady state of the whole problem with the same options (one program)
        _, red, inverse = sustain.apply(problem, method if method in OPTIMAL_METHODS else "milp",
                                        replace(rest_o, scheduler_address=None, workers=None))
        rest_o = replace(rest_o, end_energy_j=red.end_energy_j, time_limit_s=red.time_limit_s)
    if optimal and ends and inverse is None:   # the whole plan's rule: end with at least its start energy
        need = np.minimum(problem.battery_initial_j, problem.battery_capacity_j)
        rest_o = replace(rest_o, end_energy_j=need if o.end_energy_j is None else np.maximum(need, o.end_energy_j))
    rest = solve(p_rest, method, replace(rest_o, perpetual="off" if optimal else perpetual))
    status, reason = rest.status, rest.reason
    if not has_plan(rest):
        reason = f"after the frozen span ({n} steps): {rest.reason}"
        rest = Schedule.idle(p_rest, method, rest.status, reason, fidelity=fidelity)
    joined = _join(problem, first, p_first, rest, p_rest)
    bound = None if rest.bound_bits is None else float(rest.bound_bits) + float(t_first.downlinked_bits)
    info = dict(rest.info, frozen_steps=n, kept_from=frozen.previous.folder)
    sched = Schedule(**joined, method=rest.method, status=status, reason=reason, link=rest.link, fidelity=fidelity,
                     perpetual=perpetual if (optimal and ends) else rest.perpetual, bound_bits=bound,
                     mip_gap=rest.mip_gap, objective_bits=rest.objective_bits, build_seconds=rest.build_seconds,
                     solve_seconds=rest.solve_seconds, info=info,
                     end_energy_j=rest_o.end_energy_j if optimal and ends else rest.end_energy_j)
    sched = sustain.invert(sched, inverse)
    return sched, judge(problem, sched)
