"""Is a command file flyable?  ``commands.csv`` re-checked against its scenario, without the optimiser.

:func:`check_plan` reads a plan folder (``commands.csv`` and the ``summary.json`` that names
the scenario and its fidelity, both written by ``swarmsched solve --out``), rebuilds the
scenario's geometry and power at 1 s (:func:`swarmsched.problem.build.fine_build`, the fine
replay's 1 s problem, one satellite at a time with the plan's build options, so access
windows, solar power and link caps come from the same physics as the planner but on a grid of
its own) and checks every command against the rules a spacecraft and its ground stations
impose.  It reads nothing the optimiser decided but the commands themselves, so a hand-edited
file is checked exactly like a written one.

Rules (:data:`RULES`; each bad command is named with its line in ``commands.csv``):

* ``commands_overlap``: two commands of one satellite overlap (it flies one mode at a time);
  ``commands_gap``: a second of the horizon has no command;
* ``radio_not_keyed``: a command transmits or names stations but its mode keys no radio, or a
  station cannot receive any radio the mode keys;
* ``rate_not_listed``: a transmitting command's rate is not in its radio's rate set (within
  :data:`~swarmsched.judge.tolerances.RATE_REL_TOL`); a radio without a set (any rate) is held
  to its link instead: ``rate_above_link``: the rate is above ``min(alpha P_tx, max rate)`` at
  every in-view second the command could use (seed 002 Eq. 9; a problem built from a scenario
  always has a set: every radio lists its rates);
* ``bits_above_rate``: the bits are more than rate x transmit time;
* ``outside_view``: the transmit time does not fit inside the command between the station's
  AOS and LOS (access recomputed at 1 s, edges refined to
  :data:`~swarmsched.geometry.access.EVENT_TOL_S`);
* ``setup_time``: the transmit time does not fit after the radio's set-up time, counted from
  the start of the pass (AOS, or the first command of the pass that keys the radio, whichever
  is later); a command keying several radios gives the longest radio's transmit time, which
  must fit after the set-up of one of them;
* ``min_pass``: a pass that carries data is in view for less than the radio's minimum pass;
* ``station_radios``: one station would receive two radios at once (each station has one
  receiver): the transmit times of the commands sending to it cannot be laid out one at a
  time inside their windows;
* ``station_satellites``: the same for two satellites at the ``actualized`` fidelity (a
  station tracks one satellite at a time);
* ``battery_below_min``: the stored energy replayed at 1 s from the commands goes below the
  battery floor (the energy law of :mod:`swarmsched.power.battery`: each mode's share of
  every second at that second's solar power and its load; processing modes process at their
  rate while raw data wait (data collected in collecting modes at the 1 s collection rate)
  and pay ``processing_j_per_bit``; the set-up energy of each used pass is drawn at its
  start); ``battery_over_horizon``: a command ends after the horizon.

Times are compared to the millisecond (:data:`~swarmsched.judge.tolerances.COMMAND_TIME_TOL_S`:
the file's rounding plus the access refinement).  Bad input (a missing folder or file, a malformed line) is an
:class:`~swarmsched.errors.InputError` naming the file, line, field, value and what was
expected.
"""
from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from datetime import datetime, timedelta, timezone
from pathlib import Path

import numpy as np

from swarmsched.errors import InputError
from swarmsched.files import _sha256
from swarmsched.geometry.timegrid import as_utc, iso_utc
from swarmsched.judge.fine import MAX_FINE_SAMPLES, fine_work_samples
from swarmsched.judge.tolerances import ABS_TOL_BITS, FILE_TIME_S, RATE_REL_TOL, energy_tol_j
from swarmsched.judge.tolerances import COMMAND_TIME_TOL_S as TIME_TOL_S
from swarmsched.power.battery import replay_energy, slice_changes_j
from swarmsched.problem.build import BuildOptions, fine_build
from swarmsched.problem.fidelity import at_fidelity, is_exclusive
from swarmsched.scenario import load_scenario

__all__ = ["check_plan", "check_commands", "check_built_plan", "verdict_text", "read_commands", "parse_commands", "CheckResult", "RULES", "CHECK_STEP_S"]

#: Columns of ``commands.csv`` (those :mod:`swarmsched.report.commands` writes).
COMMAND_COLUMNS = ("satellite", "start_utc", "end_utc", "duration_s", "mode", "attitude", "radios",
                   "stations", "tx_s", "rate_bps", "bits")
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
    "setup_time": "transmit time inside the radio's set-up time at the start of the pass",
    "min_pass": "data in a pass shorter in view than the radio's minimum pass",
    "station_radios": "one station receives two radios at once",
    "station_satellites": "one station receives two satellites at once",
    "battery_below_min": "the battery replayed at 1 s goes below its floor",
}


@dataclass
class Command:
    """One line of ``commands.csv`` (times in seconds from the horizon start)."""

    line: int
    satellite: str
    start_s: float
    end_s: float
    mode: str
    radios: list
    stations: list
    tx_s: float
    rate_bps: float
    bits: float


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
                "battery": self.battery}


# ----------------------------------------------------------------------------- reading
def _utc(text: str) -> datetime:
    return datetime.strptime(text, "%Y-%m-%dT%H:%M:%S.%fZ").replace(tzinfo=timezone.utc)


def _number(file, line, name, text) -> float:
    try:
        value = float(text)
    except (TypeError, ValueError):
        value = math.nan
    if not math.isfinite(value) or value < 0:
        raise InputError.one(file, f"line {line}: {name}", text, "a finite number >= 0")
    return value


def read_commands(path: Path, start_utc: datetime) -> list[Command]:
    """The commands of ``path`` (columns :data:`COMMAND_COLUMNS`);
    InputError at the first malformed line."""
    file = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        raise InputError.one(file, "", str(error), "a readable UTF-8 CSV file (commands.csv)") from None
    return parse_commands(text, file, start_utc)


def parse_commands(text: str, file: str, start_utc: datetime) -> list[Command]:
    """The commands of the CSV ``text`` of ``file`` (see :func:`read_commands`)."""
    rows = list(csv.reader(text.splitlines()))
    if not rows or tuple(rows[0]) != COMMAND_COLUMNS:
        raise InputError.one(file, "line 1: header", ",".join(rows[0]) if rows else "",
                             ",".join(COMMAND_COLUMNS))
    out = []
    for i, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(COMMAND_COLUMNS):
            raise InputError.one(file, f"line {i}", ",".join(row), f"{len(COMMAND_COLUMNS)} fields "
                                 f"({','.join(COMMAND_COLUMNS)})")
        r = dict(zip(COMMAND_COLUMNS, row))
        times = []
        for name in ("start_utc", "end_utc"):
            try:
                times.append((_utc(r[name]) - start_utc).total_seconds())
            except ValueError:
                raise InputError.one(file, f"line {i}: {name}", r[name],
                                     "ISO 8601 UTC with milliseconds, like 2025-03-20T11:41:15.073Z") from None
        if times[1] < times[0]:
            raise InputError.one(file, f"line {i}: end_utc", r["end_utc"], f"at or after start_utc {r['start_utc']}")
        nums = {n: _number(file, i, n, r[n]) for n in ("tx_s", "rate_bps", "bits")}
        split = lambda s: [x for x in s.split("+") if x]
        out.append(Command(i, r["satellite"], times[0], times[1], r["mode"], split(r["radios"]),
                           split(r["stations"]), nums["tx_s"], nums["rate_bps"], nums["bits"]))
    return out


def _names(file, commands: list[Command], problem) -> None:
    """InputError for a satellite, mode, radio or station the scenario does not have."""
    known = (("satellite", problem.satellite_names), ("mode", problem.mode_names))
    for c in commands:
        for name, names in known:
            if getattr(c, name) not in names:
                raise InputError.one(file, f"line {c.line}: {name}", getattr(c, name), "one of " + ", ".join(names))
        for name, values, names in (("radios", c.radios, problem.radio_names),
                                    ("stations", c.stations, problem.station_names)):
            for v in values:
                if v not in names:
                    raise InputError.one(file, f"line {c.line}: {name}", v, "'+'-joined names among "
                                         + ", ".join(names))


def _plan_summary(plan_dir: Path) -> dict:
    path = plan_dir / "summary.json"
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError.one(str(path), "", "missing", "the summary.json that `swarmsched solve --out` writes "
                             "beside commands.csv") from None
    except (OSError, ValueError) as error:
        raise InputError.one(str(path), "", str(error)[:60], "a JSON document (summary.json)") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("instance"), str):
        raise InputError.one(str(path), "instance", None if not isinstance(doc, dict) else doc.get("instance"),
                             "the scenario file's path")
    return doc


def _scenario_path(plan_dir: Path, summ: dict, scenario: str | None) -> Path:
    if scenario is not None:
        path = Path(scenario)
        if not path.is_file():
            raise InputError.one("--scenario", "", scenario, "an existing scenario YAML file")
        return path
    recorded = Path(summ["instance"])
    for path in (recorded, plan_dir / recorded, plan_dir.parent / recorded):
        if path.is_file():
            break
    else:
        raise InputError.one(str(plan_dir / "summary.json"), "instance", summ["instance"],
                             "a scenario file that exists (run from the folder `solve` ran in, or give --scenario)")
    recorded_sha = (summ.get("identity") or {}).get("instance", {}).get(summ["instance"])
    if recorded_sha is not None and _sha256(path) != recorded_sha:
        raise InputError.one(str(path), "SHA-256", _sha256(path)[:12],
                             f"{recorded_sha[:12]}, the scenario the plan was made for "
                             "(give --scenario to check against this one)")
    return path


# ----------------------------------------------------------------------------- 1 s arrays
@dataclass
class _Fine:
    """One satellite at 1 s: its problem at the plan's fidelity and its access windows."""

    problem: object
    windows: list          # (station, aos_s, los_s)
    cap_bps: np.ndarray    # (N, G, K) link cap at each second, link efficiency included [bit/s]
    reach: np.ndarray      # (G, K) bool: the station can receive the radio at some second


def _fine_satellites(scenario, horizon_s: float, fidelity: str, options: BuildOptions) -> dict:
    """Each satellite's 1 s problem: :func:`~swarmsched.problem.build.fine_build`, the fine
    replay's, with the plan's build options."""
    out = {}
    for s in range(len(scenario.spacecraft)):
        fb = fine_build(scenario, s, options, horizon_s=horizon_s, step_s=CHECK_STEP_S)
        start = fb.times_utc[0]
        wins = [(w.station, (w.aos_utc - start).total_seconds(), (w.los_utc - start).total_seconds())
                for w in fb.windows]
        pf = at_fidelity(fb.problem, "topological" if fidelity == "maximum" else fidelity)
        cap = pf.rate_cap_bps(with_eta=True)[0]
        out[fb.problem.satellite_names[0]] = _Fine(pf, wins, cap, (pf.alpha_bpj[0] > 0).any(axis=0))
    return out


# ----------------------------------------------------------------------------- rules
def _bad(c: Command | None, rule: str, detail: str, amount: float | None = None, unit: str | None = None,
         satellite: str | None = None, utc: str | None = None) -> dict:
    return {"line": None if c is None else c.line, "satellite": c.satellite if c is not None else satellite,
            "rule": rule, "detail": detail, "utc": utc,
            "amount": None if amount is None else float(amount), "unit": unit}


def _sequence(cmds: list[Command], horizon_s: float) -> list[dict]:
    """commands_overlap / commands_gap / command_after_horizon of one satellite."""
    out = []
    t = 0.0
    for c in sorted(cmds, key=lambda c: (c.start_s, c.end_s)):
        if c.start_s < t - FILE_TIME_S:
            out.append(_bad(c, "commands_overlap", f"starts {t - c.start_s:.3f} s before the previous command ends",
                            t - c.start_s, "s"))
        elif c.start_s > t + FILE_TIME_S:
            out.append(_bad(c, "commands_gap", f"{c.start_s - t:.3f} s without a command before it",
                            c.start_s - t, "s"))
        if c.end_s > horizon_s + FILE_TIME_S:
            out.append(_bad(c, "command_after_horizon", f"ends {c.end_s - horizon_s:.3f} s after the horizon",
                            c.end_s - horizon_s, "s"))
        t = max(t, c.end_s)
    if cmds and t < horizon_s - FILE_TIME_S:
        out.append(_bad(None, "commands_gap", f"the last {horizon_s - t:.3f} s of the horizon have no command",
                        horizon_s - t, "s", satellite=cmds[0].satellite))
    return out


def _rate_rules(c: Command, p, k_list: list[int], fine: _Fine) -> list[dict]:
    """rate_not_listed / rate_above_link / bits_above_rate of one transmitting command."""
    out = []
    if c.bits > c.rate_bps * (c.tx_s + FILE_TIME_S) * (1 + RATE_REL_TOL) + ABS_TOL_BITS:
        out.append(_bad(c, "bits_above_rate", f"{c.bits:.0f} bit > {c.rate_bps:.6g} bit/s x {c.tx_s:.3f} s",
                        c.bits - c.rate_bps * c.tx_s, "bit"))
    sets = [p.rates_bps[k] for k in k_list]
    if all(sets) and len(k_list) > 1:
        # one combined rate (all bits over the longest transmit time): held to the sum of the highest
        top = sum(max(rs) for rs in sets)
        if c.rate_bps > top * (1 + RATE_REL_TOL):
            out.append(_bad(c, "rate_not_listed", f"{c.rate_bps:.6g} bit/s above the radios' highest listed "
                            f"rates together ({top:.6g} bit/s)", c.rate_bps - top, "bit/s"))
        return out
    if all(sets):
        # radios keyed together send at once: the rate is one listed rate per radio, summed
        sums = {0.0}
        for rs in sets:
            sums = {a + r for a in sums for r in [0.0] + list(rs)}
        if not any(abs(c.rate_bps - v) <= RATE_REL_TOL * max(v, 1.0) for v in sums if v > 0):
            listed = " | ".join(",".join(f"{r:g}" for r in rs) for rs in sets)
            out.append(_bad(c, "rate_not_listed", f"{c.rate_bps:.6g} bit/s; listed: {listed} bit/s",
                            c.rate_bps, "bit/s"))
        return out
    a, b = int(math.floor(max(c.start_s, 0.0))), int(math.ceil(c.end_s))
    cap = fine.cap_bps[a:b]                                           # (n, G, K)
    g_list = [p.station_names.index(g) for g in c.stations]
    best = float(cap[:, g_list][:, :, k_list].sum(axis=2).max(initial=0.0)) if g_list and cap.size else 0.0
    if c.rate_bps > best * (1 + RATE_REL_TOL) + 1.0:
        out.append(_bad(c, "rate_above_link", f"{c.rate_bps:.6g} bit/s > the link's best {best:.6g} bit/s "
                        "in the command", c.rate_bps - best, "bit/s"))
    return out


def _passes_of(c: Command, fine: _Fine) -> list[tuple]:
    """The windows (station, aos_s, los_s) of the command's stations that overlap it."""
    return [w for w in fine.windows if w[0] in c.stations and w[2] > c.start_s and w[1] < c.end_s]


def _keyed(c: Command, p) -> list[int]:
    m = p.mode_names.index(c.mode)
    return [int(k) for k in np.flatnonzero(p.mode_radio[0, m])]


def _pass_starts(cmds: list[Command], p, fine: _Fine) -> dict:
    """(radio, window index) -> when the pass starts: AOS or the first command of the window
    that keys the radio, whichever is later [s]."""
    out: dict = {}
    for c in cmds:
        for k in _keyed(c, p):
            for i, (_, aos, los) in enumerate(fine.windows):
                if c.end_s > aos and c.start_s < los:
                    t = max(aos, c.start_s)
                    out[(k, i)] = min(out.get((k, i), t), t)
    return out


def _view_rules(c: Command, p, k_list, fine: _Fine, starts: dict, horizon_s: float) -> tuple[list, list]:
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
            out.append(_bad(c, "min_pass", f"sends to {g} in a pass {view:.3f} s in view; the radio's minimum "
                            f"pass is {need:g} s", need - view, "s"))
        if b > a:
            lo, hi = lo_job.get(g, (a, b))
            lo_job[g] = (min(lo, a), max(hi, b))
    if c.tx_s > in_view + TIME_TOL_S:
        out.append(_bad(c, "outside_view", f"{c.tx_s:.3f} s of transmission, {in_view:.3f} s of it with "
                        f"{'+'.join(c.stations)} in view (AOS..LOS at 1 s)", c.tx_s - in_view, "s"))
    elif c.tx_s > after_setup + TIME_TOL_S:
        out.append(_bad(c, "setup_time", f"{c.tx_s:.3f} s of transmission, {after_setup:.3f} s of it after the "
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
                out.append(_bad(j[4], rule, f"{station} receives it {what}",
                                float(load[over[0]]), "s"))
    return out


def _shares(cmds: list[Command], p, n: int) -> np.ndarray:
    """(n, M) share of every second spent in each mode, from the commands' intervals."""
    M = p.n_modes
    x = np.zeros((n + 1, M))
    full = np.zeros((n + 2, M))
    for c in cmds:
        m = p.mode_names.index(c.mode)
        a, b = min(max(c.start_s, 0.0), n), min(max(c.end_s, 0.0), n)
        ia, ib = int(math.floor(a)), int(math.floor(b))
        if ia == ib:
            x[ia, m] += b - a
            continue
        x[ia, m] += ia + 1 - a
        full[ia + 1, m] += 1.0
        full[ib, m] -= 1.0
        x[ib, m] += b - ib
    return (x + np.cumsum(full, axis=0)[:n + 1])[:n]


def _processing_j(p, x: np.ndarray, raw0: float, planned_bits=None) -> np.ndarray:
    """(n,) processing energy per second [J].

    ``planned_bits`` ((T,) bits processed per plan step of ``n / T`` seconds, from the plan's
    ``schedule.csv``): the processor's throttle; each step's bits are spread over its seconds in
    processing modes.  None: processing modes process at their rate while raw data wait
    (collected in collecting modes at the 1 s rate)."""
    proc_share = x @ p.mode_processes[0].astype(float)
    if p.processing_bps[0] <= 0 or p.processing_j_per_bit[0] <= 0 or not proc_share.any():
        return np.zeros(x.shape[0])
    if planned_bits is not None and x.shape[0] % len(planned_bits) == 0:
        per = x.shape[0] // len(planned_bits)
        share = proc_share.reshape(len(planned_bits), per)
        total = share.sum(axis=1, keepdims=True)
        spread = np.where(total > 0, share / np.where(total > 0, total, 1.0), 0.0) * np.asarray(planned_bits)[:, None]
        return np.minimum(spread.ravel(), proc_share * p.processing_bps[0] * CHECK_STEP_S) * p.processing_j_per_bit[0]
    collected = (x * p.collect_stm_bps[0]).sum(axis=1) * CHECK_STEP_S
    if p.collect_to_downlink[0]:
        collected = np.zeros_like(collected)
    want = proc_share * p.processing_bps[0] * CHECK_STEP_S
    cap = float(p.raw_capacity_bits[0])
    done = np.zeros_like(want)
    r = float(raw0)
    for j in np.flatnonzero((want > 0) | (collected > 0)):
        r = min(r + collected[j], cap)
        done[j] = min(want[j], r)
        r -= done[j]
    return done * p.processing_j_per_bit[0]


def _battery(cmds: list[Command], p, starts: dict, e0_j: float, start_utc,
             planned_bits=None) -> tuple[list, dict]:
    """battery_below_min of one satellite: its commands' energy replayed at 1 s."""
    n = p.n_steps
    x = _shares(cmds, p, n)
    slices = np.zeros((n, p.n_modes + 1))
    slices[:, :-1] = x * CHECK_STEP_S * (p.solar_w[0] - p.load_stm_w[0])
    # the processing energy is part of its mode's slice (the energy law nets nothing else)
    proc = x * p.mode_processes[0]
    total = proc.sum(axis=1, keepdims=True)
    slices[:, :-1] -= np.where(total > 0, proc / np.where(total > 0, total, 1.0), 0.0) \
        * _processing_j(p, x, float(p.raw_initial_bits[0]), planned_bits)[:, None]
    for (k, _), t in starts.items():
        j = min(int(math.floor(t)), n - 1)
        slices[j, -1] -= float(p.setup_energy_j[0, k])
    ec, ed = float(p.charge_efficiency[0]), float(p.discharge_efficiency[0])
    draw, gain = slice_changes_j(slices, charge_efficiency=ec, discharge_efficiency=ed)
    cap, floor = float(p.battery_capacity_j[0]), float(p.battery_min_j[0])
    rep = replay_energy(e0_j, draw, gain, cap, 0.0, charge_efficiency=ec, discharge_efficiency=ed)
    energy, lowest = np.ravel(rep.energy_j), np.ravel(rep.lowest_j)
    low = np.minimum(lowest, energy[1:])
    below = floor - low
    bad = below > energy_tol_j(cap)
    out = []
    if bad.any():
        idx = np.flatnonzero(bad)
        runs = np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
        ordered = sorted(cmds, key=lambda c: c.start_s)
        starts_s = np.array([c.start_s for c in ordered])
        for run in runs:
            worst = int(run[np.argmax(below[run])])
            c = ordered[max(int(np.searchsorted(starts_s, worst + 0.5, side="right")) - 1, 0)]
            when = iso_utc(start_utc + timedelta(seconds=int(run[0])))
            out.append(_bad(c, "battery_below_min", f"{len(run)} s below the floor from {when}, down to "
                            f"{below[worst]:.2f} J below it", below[worst], "J", utc=when))
    figures = {"initial_soc": e0_j / cap, "min_soc": float(low.min(initial=e0_j)) / cap,
               "final_soc": float(energy[-1]) / cap, "floor_soc": floor / cap}
    return out, figures


def _satellite_rules(cmds: list[Command], fine: _Fine, horizon_s: float) -> tuple[list, list, dict]:
    """Every rule of one satellite but the battery and the receivers; its station jobs and
    used passes."""
    p = fine.problem
    out = _sequence(cmds, horizon_s)
    starts = _pass_starts([c for c in cmds if _keyed(c, p)], p, fine)
    used = {}
    jobs = []
    for c in cmds:
        k_list = _keyed(c, p)
        if c.tx_s <= FILE_TIME_S and c.bits <= ABS_TOL_BITS:
            continue
        g_list = [p.station_names.index(g) for g in c.stations]
        receivable = [k for k in k_list if g_list and fine.reach[g_list, k].any()]
        if not receivable or not c.stations:
            out.append(_bad(c, "radio_not_keyed", f"mode {c.mode} keys {'+'.join(c.radios) or 'no radio'}; "
                            f"stations {'+'.join(c.stations) or 'none'}", c.tx_s, "s"))
            continue
        out += _rate_rules(c, p, receivable, fine)
        bad, mine = _view_rules(c, p, receivable, fine, starts, horizon_s)
        out += bad
        jobs += mine
        for k in receivable:
            for i, (g, aos, los) in enumerate(fine.windows):
                if g in c.stations and (k, i) in starts and aos < c.end_s and los > c.start_s:
                    used[(k, i)] = starts[(k, i)]
    return out, jobs, used


def check_commands(commands: list[Command], scenario, *, horizon_s: float, fidelity: str = "topological",
                   options: BuildOptions | None = None, initial_soc: dict | None = None, processed_bits: dict | None = None,
                   plan_dir: str = "", scenario_path: str = "", start_utc=None) -> CheckResult:
    """Check ``commands`` against ``scenario`` at 1 s (module docstring).

    Parameters
    ----------
    commands : from :func:`read_commands`
    scenario : the Scenario the plan was made for
    horizon_s : horizon of the plan [s]
    fidelity : the plan's (``actualized``: one satellite per station at a time)
    options : the build options the plan was made with (its data-rate factor, end of life,
        link confidence; default :class:`~swarmsched.problem.build.BuildOptions`)
    initial_soc : satellite -> state of charge the plan starts from [fraction]
        (default: the scenario's)
    processed_bits : satellite -> (T,) bits processed per plan step (the processor's
        throttle; default: processing at its rate while raw data wait)
    """
    fine = _fine_satellites(scenario, horizon_s, fidelity, options or BuildOptions())
    for name, f in fine.items():
        _names(plan_dir or "commands.csv", [c for c in commands if c.satellite == name], f.problem)
    _names(plan_dir or "commands.csv", [c for c in commands if c.satellite not in fine],
           next(iter(fine.values())).problem)
    start = start_utc or next(iter(fine.values())).problem.start_utc
    violations, jobs, figures = [], [], {}
    for name, f in fine.items():
        mine = [c for c in commands if c.satellite == name]
        if not mine:
            violations.append(_bad(None, "commands_gap", "no command for this satellite", horizon_s, "s",
                                   satellite=name))
            continue
        bad, sat_jobs, used = _satellite_rules(mine, f, horizon_s)
        p = f.problem
        soc = (initial_soc or {}).get(name)
        e0 = float(p.battery_initial_j[0]) if soc is None else float(soc) * float(p.battery_capacity_j[0])
        bat, figures[name] = _battery(mine, p, used, e0, start, (processed_bits or {}).get(name))
        violations += bad + bat
        jobs += sat_jobs
    violations += _receiver_rules(jobs, is_exclusive(fidelity))
    violations.sort(key=lambda v: (v["line"] if v["line"] is not None else 10 ** 9, v["rule"]))
    return CheckResult(plan_dir=plan_dir, scenario=scenario_path, fidelity=fidelity, horizon_s=float(horizon_s),
                       commands=len(commands), violations=violations, battery=figures)


def check_plan(plan_dir: str | Path, *, scenario: str | None = None, loader=None) -> CheckResult:
    """Check the ``commands.csv`` of a plan folder against the scenario its ``summary.json``
    names (or ``scenario``), at 1 s.  InputError for a missing or malformed input.

    ``loader(path, start_utc=, horizon_s=, element_file=)`` builds the scenario as the plan saw
    it (its ``--start`` and ``--tle-file`` options, recorded in ``summary.json``); default
    :func:`swarmsched.scenario.load_scenario`, which knows neither."""
    folder = Path(plan_dir)
    if not folder.is_dir():
        raise InputError.one(str(folder), "", str(folder), "a plan folder written by `swarmsched solve --out`")
    path = folder / "commands.csv"
    if not path.is_file():
        raise InputError.one(str(path), "", "missing", "the commands.csv that `swarmsched solve --out` writes")
    summ = _plan_summary(folder)
    scen_path = _scenario_path(folder, summ, scenario)
    ident = summ.get("identity") or {}
    options = ident.get("options") or {}
    if loader is not None and (options.get("start") or options.get("tle_file")):
        sc = loader(str(scen_path), start_utc=as_utc(options["start"]) if options.get("start") else None,
                    horizon_s=ident.get("horizon_s"), element_file=options.get("tle_file"))
    else:
        sc = load_scenario(str(scen_path))
    horizon_s = float(ident.get("horizon_s") or sc.duration_s)
    fidelity = str(summ.get("fidelity") or "topological")
    built_with = BuildOptions(f_dr=options.get("f_dr"), eol=bool(options.get("eol") or False),
                              link_confidence=options.get("link_confidence"))
    start = as_utc(sc.start_utc)
    commands = read_commands(path, start)
    soc = {n: v.get("initial_soc") for n, v in (summ.get("per_satellite") or {}).items()
           if isinstance(v, dict) and isinstance(v.get("initial_soc"), (int, float))}
    return check_commands(commands, sc, horizon_s=horizon_s, fidelity=fidelity, options=built_with, initial_soc=soc,
                          processed_bits=_planned_processing(folder / "schedule.csv"), plan_dir=str(folder),
                          scenario_path=str(scen_path), start_utc=start)


def _planned_processing(path: Path) -> dict | None:
    """satellite -> (T,) ``processed_bits`` per step of the plan's ``schedule.csv``; None when
    the file is missing or has no such column."""
    if not path.is_file():
        return None
    out: dict = {}
    try:
        with path.open(encoding="utf-8", newline="") as fh:
            for row in csv.DictReader(fh):
                out.setdefault(row["satellite"], []).append(float(row["processed_bits"]))
    except (KeyError, ValueError, OSError):
        return None
    return {k: np.array(v) for k, v in out.items()}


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
