"""Keep what is uplinked: ``--keep PREV_DIR --freeze DURATION``.

The previous plan's commands (``PREV_DIR/commands.csv``, read as written: a team edits it
before uplink) over ``[start, start + freeze]`` fly unchanged.  How: the frozen span is
**replayed**, not re-optimised.  The commands of the span are flown at 1 s by the replay
``swarmsched check`` uses (:func:`swarmsched.judge.command_replay.replay_commands`, from the
new plan's start state: telemetry, or the previous plan's own prediction at the start); a
floor they break there is the plan's violation (:func:`replay_frozen`).  The same commands,
laid back on the plan's steps (:func:`commands_schedule`), are the decisions of the frozen
steps; their step replay on the new problem gives the state at the end of the span, and the
rest of the horizon is planned from that state by any method.  A pass the frozen commands have begun
goes on without a second set-up (``ScheduleProblem.setup_paid``).  The two parts are joined
and the whole plan is judged once on the whole horizon, so the judge sees no seam: one
battery, one pair of buffers, each pass once.

Why a replay rather than fixing the program's variables: it is the same for every method
(the heuristics have no variables to fix), and when the measured start differs from the
previous plan's prediction the frozen commands still fly as uplinked - the replay then
says what they do from the measured state (and the judge flags a floor they now break),
where fixed variables would make the program infeasible without saying why.

The frozen span covers whole steps: ``freeze`` is rounded up to the step of the plan, and
may not run past the end of the kept commands.  The new start must fall on the previous
plan's step grid, inside its horizon, with the same step, satellites, modes, stations, radios
and fidelity.  A folder without ``commands.csv`` (a relaxation's: a bound, not a plan) is
refused.  A ``commands.csv`` written before ``processed_bits`` takes the processor's work,
the collection and the used passes of the frozen steps from ``schedule.npz`` (stated in the
frozen span's ``commands`` entry).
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
from swarmsched.judge.command_replay import neighbours, one_second, replay_commands
from swarmsched.judge.simulate import Trace, simulate
from swarmsched.judge.status import has_plan
from swarmsched.judge.tolerances import TX_USED_SHARE
from swarmsched.judge.verdict import judge
from swarmsched.ops.planfolder import plan_commands
from swarmsched.problem.commands import Command, is_legacy, transitions
from swarmsched.problem.problem import ScheduleProblem
from swarmsched.problem.schedule import Schedule
from swarmsched.solvers.methods import FLEET_METHODS, OPTIMAL_METHODS, solve
from swarmsched.solvers.optimal import solve_optimal
from swarmsched.solvers.reductions import SolveOptions, Sustain, check_options

__all__ = ["PreviousPlan", "Frozen", "load_previous", "frozen_span", "start_from_previous", "plan_kept",
           "commands_schedule", "replay_frozen", "PLAN_FILES"]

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
    commands: list | None = None      # its commands.csv (times from its start), for --keep


@dataclass
class Frozen:
    """The kept span: ``steps`` steps of ``previous`` from its step ``offset``."""

    previous: PreviousPlan
    offset: int
    steps: int
    start_utc: object
    end_utc: object
    freeze_s: float
    commands: list = field(default_factory=list)   # the kept commands of the span, times from its start

    @property
    def legacy(self) -> bool:
        """The kept commands.csv has no processed_bits (its fallback: schedule.npz)."""
        return is_legacy(self.commands)

    def as_dict(self) -> dict:
        source = ("commands.csv as written (modes, radios, bits; processing, collection and used passes from "
                  "schedule.npz: the file has no processed_bits)" if self.legacy else "commands.csv as written")
        return {"from": self.previous.folder, "start_utc": iso_utc(self.start_utc), "end_utc": iso_utc(self.end_utc),
                "steps": int(self.steps), "freeze_s": float(self.freeze_s),
                "span_s": float(self.steps * self.previous.problem.step_s), "commands": source,
                "kept_commands": len(self.commands), "previous_files": dict(self.previous.sha256)}


def load_previous(folder: str | Path, option: str = "--keep") -> PreviousPlan:
    """Read a plan folder (:data:`PLAN_FILES`) and replay it (the step judge); for ``--keep`` its
    ``commands.csv`` too (refused where there is none)."""
    import hashlib
    d = Path(folder)
    if not d.is_dir():
        raise InputError.one(option, "plan folder", str(folder), "a folder written by solve --out")
    if option == "--keep" and not (d / "commands.csv").is_file():
        plan_commands(d, None, option)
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
    commands = plan_commands(d, problem.start_utc, option) if option == "--keep" else None
    return PreviousPlan(str(d), problem, schedule, simulate(problem, schedule), summ, sha, commands)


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
    commands = previous.commands or []
    if previous.commands is not None and not commands:
        raise InputError.one(str(Path(where) / "commands.csv"), "", "no command",
                             "the commands flown over the freeze (rows after the header)")
    if commands:
        ends = [max((c.end_s for c in commands if c.satellite == n), default=0.0) for n in prev.satellite_names]
        left_s = max(min(ends) - lead_s, 0.0)
        if steps * problem.step_s > left_s + 1e-3:
            end = prev.start_utc + timedelta(seconds=lead_s + left_s)
            raise InputError.one("--freeze", "freeze", f"{freeze_s:g} s",
                                 f"at most {left_s:g} s: the kept commands end at {iso_utc(end)} (freeze whole "
                                 f"steps of {problem.step_s:g} s)")
    steps = min(steps, prev.n_steps - offset, problem.n_steps)
    start = problem.start_utc
    kept = _shifted(commands, lead_s, steps * problem.step_s)
    return Frozen(previous, offset, steps, start, start + timedelta(seconds=steps * problem.step_s), float(freeze_s),
                  kept)


def _shifted(commands: list[Command], lead_s: float, span_s: float) -> list[Command]:
    """The commands inside ``[lead_s, lead_s + span_s)`` of the kept plan, times from ``lead_s``;
    a command cut by the span keeps the share of its transmit time, bits and processing that
    its kept part is of its length."""
    out = []
    for c in commands:
        a, b = max(c.start_s - lead_s, 0.0), min(c.end_s - lead_s, span_s)
        if b <= a:
            continue
        f = (b - a) / c.duration_s if c.duration_s > 0 else 0.0
        out.append(replace(c, start_s=a, end_s=b, tx_s=c.tx_s * f, bits=c.bits * f,
                           processed_bits=None if c.processed_bits is None else c.processed_bits * f))
    return out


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
    """The previous plan's decisions over the frozen steps (``schedule.npz``)."""
    prev, a = frozen.previous.schedule, frozen.offset
    b = a + frozen.steps
    arrays = {n: _part(prev, n, a, b) for n in ("duty", "tx_time", "bits", "processed_bits", "collected_bits",
                                               "pass_used", "tx_energy_j", "mode_processed_bits",
                                               "mode_collected_bits")}
    return Schedule(**arrays, method="kept", status="heuristic", link=prev.link, fidelity=prev.fidelity,
                    perpetual="off")


def _step_overlaps(c: Command, dt: float, T: int) -> tuple[np.ndarray, np.ndarray]:
    """``(steps, seconds)``: the steps command ``c`` overlaps and for how long [s]."""
    t0, t1 = int(math.floor(c.start_s / dt)), min(int(math.ceil(c.end_s / dt)), T)
    t = np.arange(t0, max(t1, t0))
    sec = np.clip(np.minimum((t + 1) * dt, c.end_s) - np.maximum(t * dt, c.start_s), 0.0, None)
    return t, sec


def _neighbour_mode(p, ordered: list[Command], i: int, s: int, t: int) -> int | None:
    """The mode a slew's time is booked to in the step model: of the rows either side, the one
    with the higher load in step ``t``."""
    names = [p.mode_names.index(ordered[j].mode) for j in neighbours(ordered, i)]
    return max(names, key=lambda m: p.load_stm_w[s, t, m]) if names else None


def _data_room(p, s: int) -> np.ndarray:
    """(T, G, K) seconds of each step a used pass can carry data in: the view less the set-up
    (none for a pass set up before the horizon)."""
    share = p.setup_share[s].copy()
    ps = p.link_passes
    for i in np.flatnonzero((ps.satellite == s) & (ps.start == 0)):
        share[:, ps.station[i]] *= ~p.setup_paid[s, ps.station[i]][None, :]
    return np.clip(p.visible[s][:, :, None] - share, 0.0, None) * p.step_s


def _lay_data(p, s: int, c: Command, t: np.ndarray, sec: np.ndarray, room: np.ndarray, cap: np.ndarray,
              tx: np.ndarray, bits: np.ndarray) -> None:
    """Book a data row's transmit time and bits on its steps: on the seconds of each step where
    its station is in view after the set-up and the link carries its rate, pro rata."""
    for g_name in c.stations:
        g = p.station_names.index(g_name)
        ks = [p.radio_names.index(k) for k in c.radios if cap[:, g, p.radio_names.index(k)].any()]
        if not ks:
            continue
        k = ks[0]
        ok = cap[t, g, k] >= (c.rate_bps or 0.0) * (1 - 1e-6)
        avail = np.minimum(sec, room[t, g, k]) * ok
        weight = avail if avail.sum() > 1e-9 else sec
        share = weight / weight.sum() if weight.sum() > 0 else weight
        tx[s, t, g, k] += c.tx_s / len(c.stations) * share / p.step_s
        bits[s, t, g, k] += c.bits / len(c.stations) * share


def commands_schedule(p, commands: list[Command], fallback: Schedule | None = None) -> Schedule:
    """The decisions per step of ``p`` that ``commands`` (times from ``p``'s start) fly.

    Each row's time is its mode's duty in the steps it overlaps (a slew's: :func:`_book_slews`);
    a data row's transmit time and bits go to the steps where its station is in view after
    the set-up and the link carries its rate, in proportion to those seconds; a row's
    ``processed_bits`` to its steps in proportion to its time there; collection at the
    collecting modes' rate; a keyed block with data marks its pass used.  ``fallback``: the
    decisions whose processing, collection and used passes a file without ``processed_bits``
    takes."""
    S, T, M, G, K = p.n_sat, p.n_steps, p.n_modes, p.n_stations, p.n_radios
    dt = p.step_s
    duty, proc = np.zeros((S, T, M)), np.zeros((S, T))
    slew_s, slew_mode = np.zeros((S, T)), np.full((S, T), -1)
    tx, bits = np.zeros((S, T, G, K)), np.zeros((S, T, G, K))
    used = np.zeros((S, T, G, K), bool)
    cap = p.rate_cap_bps(with_eta=True)
    for s, name in enumerate(p.satellite_names):
        ordered = sorted((c for c in commands if c.satellite == name), key=lambda c: (c.start_s, c.end_s))
        room = _data_room(p, s)
        for i, c in enumerate(ordered):
            t, sec = _step_overlaps(c, dt, T)
            if c.is_slew:
                slew_s[s, t] += sec
                for tt in t:
                    m = _neighbour_mode(p, ordered, i, s, tt)
                    slew_mode[s, tt] = -1 if m is None else m
                continue
            duty[s, t, p.mode_names.index(c.mode)] += sec / dt
            if c.processed_bits and c.duration_s > 0:
                proc[s, t] += c.processed_bits * sec / c.duration_s
            if c.sends and c.stations:
                _lay_data(p, s, c, t, sec, room, cap[s], tx, bits)
        _mark_used(p, s, tx, used)
    duty = _book_slews(duty, slew_s, slew_mode, dt)
    collected = (duty * p.collect_stm_bps * dt).sum(axis=2)
    extra = {}
    if fallback is not None and is_legacy(commands):
        proc, collected, used = fallback.processed_bits, fallback.collected_bits, fallback.pass_used
        extra = {"mode_processed_bits": fallback.mode_processed_bits, "mode_collected_bits": fallback.mode_collected_bits}
    return Schedule(duty=duty, tx_time=tx, bits=bits, processed_bits=proc, collected_bits=collected,
                    pass_used=np.asarray(used, bool), method="kept", status="heuristic",
                    link=fallback.link if fallback is not None else "linear",
                    fidelity=fallback.fidelity if fallback is not None else "topological", perpetual="off", **extra)


def _book_slews(duty: np.ndarray, slew_s: np.ndarray, slew_mode: np.ndarray, dt: float) -> np.ndarray:
    """``duty`` with each step's slew seconds (S, T) booked to the mode ``slew_mode`` (S, T):
    the neighbouring mode with the higher load (the step model has no slew of its own)."""
    out = duty.copy()
    s, t = np.nonzero((slew_s > 0) & (slew_mode >= 0))
    np.add.at(out, (s, t, slew_mode[s, t]), slew_s[s, t] / dt)
    return out


def _mark_used(p, s: int, tx: np.ndarray, used: np.ndarray) -> None:
    """The first step of every pass of ``p.link_passes`` that carries data (not one set up before the horizon)."""
    ps = p.link_passes
    for i in np.flatnonzero(ps.satellite == s):
        g, a, b = ps.station[i], ps.start[i], ps.stop[i]
        for k in np.flatnonzero(tx[s, a:b, g].sum(axis=0) > TX_USED_SHARE):
            if not (a == 0 and p.setup_paid[s, g, k]):
                used[s, a, g, k] = True


def replay_frozen(frozen: Frozen, built, fidelity: str) -> list[dict]:
    """The kept commands of the frozen span flown at 1 s from the plan's start state
    (:func:`~swarmsched.judge.command_replay.replay_commands`, the replay of ``swarmsched
    check``): their ``battery_below_min`` violations, each with its line in the kept
    ``commands.csv``."""
    p = built.problem
    span_s = frozen.steps * p.step_s
    fine = one_second(built.scenario, span_s, fidelity, built.options)
    planned = _frozen_schedule(frozen).processed_bits if frozen.legacy else None
    out = []
    for s, sc in enumerate(built.scenario.spacecraft):
        name = p.satellite_names[s]
        mine = [c for c in frozen.commands if c.satellite == name]
        if not mine or name not in fine:
            continue
        rep = replay_commands(mine, fine[name], transitions(sc.model), e0_j=float(p.battery_initial_j[s]),
                              start_utc=frozen.start_utc, raw0_bits=float(p.raw_initial_bits[s]),
                              planned_bits=None if planned is None else np.asarray(planned, float)[s])
        out += rep.violations
    return out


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
    p_first = problem.window(0, n)
    first = commands_schedule(p_first, frozen.commands, _frozen_schedule(frozen))
    if first.link == "shannon" and method != "conic" or first.link != "shannon" and method == "conic":
        raise InputError.one(frozen.previous.folder, "method", frozen.previous.schedule.method,
                             f"a plan with the same link model as --method {method} (linear or Shannon)")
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
