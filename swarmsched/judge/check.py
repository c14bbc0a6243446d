"""Is a command file flyable?  ``commands.csv`` re-checked against its scenario at 1 s, without the optimiser.

:func:`check_commands` takes the parsed commands (:mod:`swarmsched.problem.commands`) and the
scenario, rebuilds the scenario's geometry and power at 1 s
(:func:`~swarmsched.judge.command_replay.one_second`: :func:`swarmsched.problem.build.build`
with a 1 s step, one satellite at a time, so access windows, solar power and link caps come
from the same physics as the planner but on a grid of its own) and checks every command
against the rules a spacecraft and its ground stations impose.  It reads nothing the
optimiser decided but the commands themselves, so a hand-edited file is checked exactly like
a written one.  Reading a plan folder is :func:`swarmsched.ops.planfolder.check_plan`.

Rules (:data:`RULES`; each bad command is named with its line in ``commands.csv``):

* ``commands_overlap``: two commands of one satellite overlap (it flies one mode at a time);
  ``commands_gap``: a second of the horizon has no command;
* ``radio_not_keyed``: a command transmits or names stations but its mode keys no radio, or a
  station cannot receive any radio the mode keys;
* ``rate_not_listed``: a transmitting command's rate is not in its radio's rate set (within
  :data:`RATE_REL_TOL`); a radio without a set (any rate) is held to its link instead:
  ``rate_above_link``: the rate is above ``min(alpha P_tx, max rate)`` at every in-view second
  the command could use (seed 002 Eq. 9);
* ``bits_above_rate``: the bits are more than rate x transmit time;
* ``outside_view``: the transmit time does not fit inside the command between the station's
  AOS and LOS (access recomputed at 1 s, edges refined to
  :data:`~swarmsched.geometry.access.EVENT_TOL_S`);
* ``setup_time``: the transmit time does not fit after the radio's set-up time, counted from
  the start of the pass (AOS, or the first command of the pass that keys the radio, whichever
  is later); and a keyed block sends inside its own set-up (:mod:`~swarmsched.judge.command_rules`);
* ``min_dwell`` and ``slew``: a mode block shorter than its mode's ``min_dwell_s``; an
  attitude change without a slew row of at least its slew time, or a slew row with payload or
  link (:mod:`~swarmsched.judge.command_rules`);
* ``min_pass``: a pass that carries data is in view for less than the radio's minimum pass;
* ``station_radios``: one station would receive two radios at once (each station has one
  receiver): the transmit times of the commands sending to it cannot be laid out one at a
  time inside their windows;
* ``station_satellites``: the same for two satellites at the ``actualized`` fidelity (a
  station tracks one satellite at a time);
* ``battery_below_min``: the stored energy replayed at 1 s from the commands goes below the
  battery floor (:func:`~swarmsched.judge.command_replay.replay_commands`, the replay
  ``solve --keep`` flies kept commands with); ``command_after_horizon``: a command ends after
  the horizon.

A file written before ``processed_bits`` (:func:`~swarmsched.problem.commands.is_legacy`) has no
set-up rows or slew rows: ``min_dwell``, ``slew`` and the keyed-block ``setup_time`` are not
checked on it, and the result says so in ``notes``.

Times are compared to the millisecond (:data:`~swarmsched.judge.tolerances.COMMAND_TIME_TOL_S`: the file's rounding plus the
access refinement).  A satellite, mode, radio or station the scenario does not have is an
:class:`~swarmsched.errors.InputError` naming the file, line, field, value and what was
expected.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from swarmsched.errors import InputError
from swarmsched.judge import command_rules
from swarmsched.judge.command_replay import (
    OneSecond,
    _pass_starts,
    keyed_radios,
    one_second,
    replay_commands,
    violation,
)
from swarmsched.judge.fine import MAX_FINE_SAMPLES, fine_work_samples
from swarmsched.judge.tolerances import ABS_TOL_BITS, FILE_TIME_S, RATE_REL_TOL
from swarmsched.judge.tolerances import COMMAND_TIME_TOL_S as TIME_TOL_S
from swarmsched.problem.commands import COMMAND_COLUMNS, SLEW_MODE, Command, is_legacy, parse_commands, transitions
from swarmsched.problem.build import BuildOptions
from swarmsched.problem.fidelity import is_exclusive

__all__ = ["check_commands", "check_built_plan", "verdict_text", "CheckResult", "RULES", "TIME_TOL_S",
           "RATE_REL_TOL", "CHECK_STEP_S", "COMMAND_COLUMNS", "LEGACY_NOTE"]

#: Grid of the check [s].
CHECK_STEP_S = 1.0

#: Rule name -> what it checks (module docstring).
RULES = {
    "commands_overlap": "two commands of one satellite overlap in time",
    "commands_gap": "a stretch of the horizon without a command",
    "command_after_horizon": "a command ends after the horizon",
    "radio_not_keyed": "the command transmits but its mode keys no radio that the station receives",
    "rate_not_listed": "the rate is not in the radio's rate set",
    "rate_above_link": "the rate is above the link's cap while the station is in view",
    "bits_above_rate": "bits above rate x transmit time",
    "outside_view": "transmit time outside AOS..LOS of the station inside the command",
    "setup_time": "transmit time inside the radio's set-up time at the start of the pass or keyed block",
    "min_dwell": command_rules.TRANSITION_RULES["min_dwell"],
    "slew": command_rules.TRANSITION_RULES["slew"],
    "min_pass": "data in a pass shorter in view than the radio's minimum pass",
    "station_radios": "one station receives two radios at once",
    "station_satellites": "one station receives two satellites at once",
    "battery_below_min": "the battery replayed at 1 s goes below its floor",
}

#: The note of a file without ``processed_bits`` (module docstring).
LEGACY_NOTE = ("commands.csv is in the slice form (no processed_bits column, no slew or set-up rows, as "
               "`solve` writes it): min_dwell, slew and the keyed-block setup_time are checked only on the "
               "block form, and processing comes from the plan's schedule.csv")


@dataclass
class CheckResult:
    """The verdict on a command file: ``flyable`` when no rule is broken."""

    plan_dir: str
    scenario: str
    fidelity: str
    horizon_s: float
    commands: int
    violations: list = field(default_factory=list)
    battery: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)

    @property
    def flyable(self) -> bool:
        return not self.violations

    def as_dict(self) -> dict:
        """Plain JSON values (``docs/json-schema/check.json`` without its version)."""
        kinds = sorted({v["rule"] for v in self.violations})
        return {"plan_dir": self.plan_dir, "scenario": self.scenario, "fidelity": self.fidelity,
                "horizon_s": self.horizon_s, "step_s": CHECK_STEP_S, "commands": self.commands,
                "flyable": self.flyable, "violations": self.violations,
                "violations_by_rule": {k: sum(v["rule"] == k for v in self.violations) for k in kinds},
                "battery": self.battery, "notes": list(self.notes)}



# ----------------------------------------------------------------------------- rules
def _names(file, commands: list[Command], problem) -> None:
    """InputError for a satellite, mode, radio or station the scenario does not have."""
    known = (("satellite", problem.satellite_names), ("mode", problem.mode_names))
    for c in commands:
        for name, names in known:
            if getattr(c, name) not in names and not (name == "mode" and c.is_slew):
                raise InputError.one(file, f"line {c.line}: {name}", getattr(c, name), "one of " + ", ".join(names)
                                     + (f" (or {SLEW_MODE})" if name == "mode" else ""))
        for name, values, names in (("radios", c.radios, problem.radio_names),
                                    ("stations", c.stations, problem.station_names)):
            for v in values:
                if v not in names:
                    raise InputError.one(file, f"line {c.line}: {name}", v, "'+'-joined names among "
                                         + ", ".join(names))



def _sequence(cmds: list[Command], horizon_s: float) -> list[dict]:
    """commands_overlap / commands_gap / command_after_horizon of one satellite."""
    out = []
    t = 0.0
    for c in sorted(cmds, key=lambda c: (c.start_s, c.end_s)):
        if c.start_s < t - FILE_TIME_S:
            out.append(violation(c, "commands_overlap", f"starts {t - c.start_s:.3f} s before the previous command ends",
                            t - c.start_s, "s"))
        elif c.start_s > t + FILE_TIME_S:
            out.append(violation(c, "commands_gap", f"{c.start_s - t:.3f} s without a command before it",
                            c.start_s - t, "s"))
        if c.end_s > horizon_s + FILE_TIME_S:
            out.append(violation(c, "command_after_horizon", f"ends {c.end_s - horizon_s:.3f} s after the horizon",
                            c.end_s - horizon_s, "s"))
        t = max(t, c.end_s)
    if cmds and t < horizon_s - FILE_TIME_S:
        out.append(violation(None, "commands_gap", f"the last {horizon_s - t:.3f} s of the horizon have no command",
                        horizon_s - t, "s", satellite=cmds[0].satellite))
    return out


def _rate_rules(c: Command, p, k_list: list[int], fine: OneSecond) -> list[dict]:
    """rate_not_listed / rate_above_link / bits_above_rate of one transmitting command."""
    out = []
    if c.bits > c.rate_bps * (c.tx_s + FILE_TIME_S) * (1 + RATE_REL_TOL) + ABS_TOL_BITS:
        out.append(violation(c, "bits_above_rate", f"{c.bits:.0f} bit > {c.rate_bps:.6g} bit/s x {c.tx_s:.3f} s",
                        c.bits - c.rate_bps * c.tx_s, "bit"))
    sets = [p.rates_bps[k] for k in k_list]
    if all(sets) and len(k_list) > 1:
        # one combined rate (all bits over the longest transmit time): held to the sum of the highest
        top = sum(max(rs) for rs in sets)
        if c.rate_bps > top * (1 + RATE_REL_TOL):
            out.append(violation(c, "rate_not_listed", f"{c.rate_bps:.6g} bit/s above the radios' highest listed "
                            f"rates together ({top:.6g} bit/s)", c.rate_bps - top, "bit/s"))
        return out
    if all(sets):
        # radios keyed together send at once: the rate is one listed rate per radio, summed
        sums = {0.0}
        for rs in sets:
            sums = {a + r for a in sums for r in [0.0] + list(rs)}
        if not any(abs(c.rate_bps - v) <= RATE_REL_TOL * max(v, 1.0) for v in sums if v > 0):
            listed = " | ".join(",".join(f"{r:g}" for r in rs) for rs in sets)
            out.append(violation(c, "rate_not_listed", f"{c.rate_bps:.6g} bit/s; listed: {listed} bit/s",
                            c.rate_bps, "bit/s"))
        return out
    a, b = int(math.floor(max(c.start_s, 0.0))), int(math.ceil(c.end_s))
    cap = fine.cap_bps[a:b]                                           # (n, G, K)
    g_list = [p.station_names.index(g) for g in c.stations]
    best = float(cap[:, g_list][:, :, k_list].sum(axis=2).max(initial=0.0)) if g_list and cap.size else 0.0
    if c.rate_bps > best * (1 + RATE_REL_TOL) + 1.0:
        out.append(violation(c, "rate_above_link", f"{c.rate_bps:.6g} bit/s > the link's best {best:.6g} bit/s "
                        "in the command", c.rate_bps - best, "bit/s"))
    return out


def _passes_of(c: Command, fine: OneSecond) -> list[tuple]:
    """The windows (station, aos_s, los_s) of the command's stations that overlap it."""
    return [w for w in fine.windows if w[0] in c.stations and w[2] > c.start_s and w[1] < c.end_s]


def _view_rules(c: Command, p, k_list, fine: OneSecond, starts: dict, horizon_s: float) -> tuple[list, list]:
    """outside_view / setup_time / min_pass of one transmitting command, and its station jobs
    ``(station, release_s, deadline_s, demand_s, satellite, radios)`` for the receiver rules."""
    out, jobs = [], []
    in_view = after_setup = 0.0
    lo_job: dict = {}
    for i, (g, aos, los) in enumerate(fine.windows):
        if g not in c.stations or los <= c.start_s or aos >= c.end_s:
            continue
        in_view += max(0.0, min(c.end_s, los) - max(c.start_s, aos))
        g_i = p.station_names.index(g)
        ks = [k for k in k_list if fine.reach[g_i, k]] or k_list
        # each radio after its own set-up; the file's transmit time is the longest radio's,
        # so it must fit after the set-up of one of them
        b = min(c.end_s, los)
        a = min(max(c.start_s, aos, starts.get((k, i), max(aos, c.start_s)) + float(p.setup_time_s[0, k]))
                for k in ks)
        after_setup += max(0.0, b - a)
        need = max(float(p.min_pass_s[0, k]) for k in ks)
        view = min(los, horizon_s) - max(aos, 0.0)
        if view < need - TIME_TOL_S:
            out.append(violation(c, "min_pass", f"sends to {g} in a pass {view:.3f} s in view; the radio's minimum "
                            f"pass is {need:g} s", need - view, "s"))
        if b > a:
            lo, hi = lo_job.get(g, (a, b))
            lo_job[g] = (min(lo, a), max(hi, b))
    if c.tx_s > in_view + TIME_TOL_S:
        out.append(violation(c, "outside_view", f"{c.tx_s:.3f} s of transmission, {in_view:.3f} s of it with "
                        f"{'+'.join(c.stations)} in view (AOS..LOS at 1 s)", c.tx_s - in_view, "s"))
    elif c.tx_s > after_setup + TIME_TOL_S:
        out.append(violation(c, "setup_time", f"{c.tx_s:.3f} s of transmission, {after_setup:.3f} s of it after the "
                        "pass's set-up time", c.tx_s - after_setup, "s"))
    single = max((max(p.rates_bps[k]) if p.rates_bps[k] else math.inf) for k in k_list)
    radios = len(k_list) if (len(c.stations) == 1 and c.rate_bps > single * (1 + RATE_REL_TOL)) else 1
    for g, (lo, hi) in lo_job.items():
        jobs.append((g, lo, hi, radios * c.tx_s / len(lo_job), c, radios))
    return out, jobs


def _receiver_rules(jobs: list, exclusive: bool) -> list[dict]:
    """station_radios / station_satellites: per station, the transmit times of the commands
    sending to it laid out one at a time inside their windows (a set of jobs with release
    times and deadlines fits one receiver iff every interval [r, d] holds the jobs inside it)."""
    out = []
    key = (lambda j: j[0]) if exclusive else (lambda j: (j[0], j[4].satellite))
    for g in sorted({key(j) for j in jobs}):
        mine = sorted((j for j in jobs if key(j) == g), key=lambda j: j[1])
        station = mine[0][0]
        rel = np.array([j[1] for j in mine])
        ddl = np.array([j[2] for j in mine])
        dem = np.array([j[3] for j in mine])
        flagged = set()
        for i in range(len(mine)):
            idx = np.flatnonzero(rel >= rel[i])
            idx = idx[np.argsort(ddl[idx], kind="stable")]
            load = np.cumsum(dem[idx]) - (ddl[idx] - rel[i])
            over = np.flatnonzero(load > TIME_TOL_S)
            if not over.size:
                continue
            group = [mine[j] for j in idx[:over[0] + 1] if mine[j][1] < ddl[idx[over[0]]]]
            if len({j[4].line for j in group}) < 2 and all(j[5] == 1 for j in group):
                continue   # one command alone: outside_view or setup_time says it
            sats = {j[4].satellite for j in group}
            rule = "station_satellites" if len(sats) > 1 else "station_radios"
            for j in group:
                if (j[4].line, rule) in flagged:
                    continue
                flagged.add((j[4].line, rule))
                others = ", ".join(str(o[4].line) for o in group if o[4].line != j[4].line)
                what = f"at the same time as line(s) {others}" if others else "from two radios at once"
                out.append(violation(j[4], rule, f"{station} receives it {what}",
                                float(load[over[0]]), "s"))
    return out


def _satellite_rules(cmds: list[Command], fine: OneSecond, horizon_s: float) -> tuple[list, list]:
    """Every rule of one satellite but the battery, the transitions and the receivers; its
    station jobs."""
    p = fine.problem
    out = _sequence(cmds, horizon_s)
    starts = _pass_starts([c for c in cmds if keyed_radios(c, p)], p, fine)
    jobs = []
    for c in cmds:
        k_list = keyed_radios(c, p)
        if c.tx_s <= FILE_TIME_S and c.bits <= ABS_TOL_BITS:
            continue
        g_list = [p.station_names.index(g) for g in c.stations]
        receivable = [k for k in k_list if g_list and fine.reach[g_list, k].any()]
        if not receivable or not c.stations:
            out.append(violation(c, "radio_not_keyed", f"mode {c.mode} keys {'+'.join(c.radios) or 'no radio'}; "
                                 f"stations {'+'.join(c.stations) or 'none'}", c.tx_s, "s"))
            continue
        out += _rate_rules(c, p, receivable, fine)
        bad, mine = _view_rules(c, p, receivable, fine, starts, horizon_s)
        out += bad
        jobs += mine
    return out, jobs


def transition_rules(cmds: list[Command], model, p, horizon_s: float) -> list[dict]:
    """``min_dwell``, ``slew`` and the keyed-block ``setup_time`` of one satellite
    (:mod:`~swarmsched.judge.command_rules`); none on a file without ``processed_bits``."""
    if is_legacy(cmds):
        return []
    trans = transitions(model)
    return (command_rules.min_dwell(cmds, trans, horizon_s) + command_rules.slew(cmds, trans, horizon_s)
            + command_rules.setup_time(cmds, p))


def check_commands(commands: list[Command], scenario, *, horizon_s: float, fidelity: str = "topological",
                   options: BuildOptions | None = None, initial_soc: dict | None = None,
                   processed_bits: dict | None = None,
                   plan_dir: str = "", scenario_path: str = "", start_utc=None) -> CheckResult:
    """Check ``commands`` against ``scenario`` at 1 s (module docstring).

    Parameters
    ----------
    commands : from :func:`swarmsched.problem.commands.parse_commands`
    scenario : the Scenario the plan was made for
    horizon_s : horizon of the plan [s]
    fidelity : the plan's (``actualized``: one satellite per station at a time)
    options : the build options the plan was made with (its data-rate factor, end of life,
        link confidence; default :class:`~swarmsched.problem.build.BuildOptions`)
    initial_soc : satellite -> state of charge the plan starts from [fraction]
        (default: the scenario's)
    processed_bits : a file without ``processed_bits``: satellite -> (T,) bits processed per
        plan step (default: processing at its rate while raw data wait)
    """
    fine = one_second(scenario, horizon_s, fidelity, options)
    file = os.path.join(plan_dir, "commands.csv")     # the file the lines of a message are in
    for name, f in fine.items():
        _names(file, [c for c in commands if c.satellite == name], f.problem)
    _names(file, [c for c in commands if c.satellite not in fine],
           next(iter(fine.values())).problem)
    start = start_utc or next(iter(fine.values())).problem.start_utc
    models = {sc.name: sc.model for sc in scenario.spacecraft}
    violations, jobs, figures = [], [], {}
    for name, f in fine.items():
        mine = [c for c in commands if c.satellite == name]
        if not mine:
            violations.append(violation(None, "commands_gap", "no command for this satellite", horizon_s, "s",
                                        satellite=name))
            continue
        bad, sat_jobs = _satellite_rules(mine, f, horizon_s)
        p = f.problem
        soc = (initial_soc or {}).get(name)
        e0 = float(p.battery_initial_j[0]) if soc is None else float(soc) * float(p.battery_capacity_j[0])
        rep = replay_commands(mine, f, transitions(models[name]), e0_j=e0, start_utc=start,
                              planned_bits=(processed_bits or {}).get(name))
        figures[name] = rep.figures
        violations += bad + transition_rules(mine, models[name], p, horizon_s) + rep.violations
        jobs += sat_jobs
    violations += _receiver_rules(jobs, is_exclusive(fidelity))
    violations.sort(key=lambda v: (v["line"] if v["line"] is not None else 10 ** 9, v["rule"]))
    return CheckResult(plan_dir=plan_dir, scenario=scenario_path, fidelity=fidelity, horizon_s=float(horizon_s),
                       commands=len(commands), violations=violations, battery=figures,
                       notes=[LEGACY_NOTE] if is_legacy(commands) else [])


def check_built_plan(built, schedule, trace, command_csv: str) -> CheckResult | None:
    """The check of a plan's ``commands.csv`` text as ``solve --out`` writes it (its start state
    and processing from the plan's replay); None when the 1 s work is above the fine replay's
    limit (:data:`~swarmsched.judge.fine.MAX_FINE_SAMPLES`) or the 1 s geometry above the
    build's memory or time limit."""
    if fine_work_samples(built, CHECK_STEP_S) > MAX_FINE_SAMPLES:
        return None
    p = built.problem
    start = built.times_utc[0]
    commands = parse_commands(command_csv, "commands.csv", start)
    soc = {n: float(trace.energy_j[s, 0] / p.battery_capacity_j[s]) for s, n in enumerate(p.satellite_names)}
    processed = {n: np.asarray(schedule.processed_bits, float)[s] for s, n in enumerate(p.satellite_names)}
    try:
        return check_commands(commands, built.scenario, horizon_s=p.horizon_s, fidelity=schedule.fidelity,
                              options=built.options, initial_soc=soc, processed_bits=processed,
                              scenario_path=str(getattr(built.scenario, "name", "")), start_utc=start)
    except InputError:
        return None     # the 1 s geometry is above the build's memory or time limit


def verdict_text(result: CheckResult | None) -> str:
    """One sentence: the check's verdict on a plan's commands."""
    if result is None:
        return ("flyable: not checked (the 1 s geometry of this horizon and these stations is above the "
                "work or memory limit of a 1 s build)")
    if result.flyable:
        return f"flyable: swarmsched check finds every one of the {result.commands} commands within the rules at 1 s"
    first = result.violations[0]
    kinds = sorted({v["rule"] for v in result.violations})
    where = f"line {first['line']}" if first["line"] is not None else str(first["satellite"])
    return (f"NOT flyable: swarmsched check finds {len(result.violations)} violation(s) at 1 s "
            f"({', '.join(kinds)}); first commands.csv {where}: {first['rule']}: {first['detail']}")
