"""The ConOps planner: one orbital timeline per orbit per satellite, chosen for mission utility.

Mission utility [value-bits].  A mode measures science at its own rate and value per bit
(:func:`swarmsched.conops.realorbit.mode_science`); a plan's utility is, per satellite, the
value-weighted science measured times the share of it brought down:
``U_s = V_s * min(1, downlinked_s / measured_s)`` (science never downlinked has no value),
summed over the swarm.  Every reported figure is the replay's
(:func:`swarmsched.judge.simulate` at the actualized fidelity: link efficiency, station
exclusivity); the planners' own counts only choose.

Per-timeline constants.  Each timeline is flown on every orbit of every satellite that
allows it (:func:`~swarmsched.conops.realorbit.place`), and that schedule replayed by
``simulate``; from the replay's net energy per step ``n_t`` [J] the battery gain per step is
``g_t = eta_c n_t`` (``n_t >= 0``) or ``n_t / eta_d``: the efficiencies act on each step's
net energy.  This is the MILP's battery approximation (per-step, not per mode slice), the
replay of the chosen plan is the judge.  With the cumulative gain ``G(k)`` over an orbit's
steps (``G(0) = 0``), an orbit entered with energy ``E`` ends at
``min(E + G(n), C + G(n) - max_k G(k))`` (``C`` the capacity; the excess is curtailed) and
stays above the floor ``F`` iff ``E + min_k G(k) >= F`` and its largest drawdown
``max_{j<k} G(j) - G(k) <= C - F``.  One binary ``z[s,o,l]`` per satellite, orbit and
timeline picks exactly one timeline, so these are linear in ``z``:

* ``E[s,o+1] <= E[s,o] + sum_l z G_l(n)``, ``E[s,o+1] <= C + sum_l z (G_l(n) - max G_l)``,
  ``E[s,o] + sum_l z min G_l >= F``; a timeline whose drawdown exceeds ``C - F`` is not
  offered; ``F <= E <= C``;
* cyclic perpetuity ``E[s,O] >= E[s,0]`` (the start energy is a decision unless the scenario's
  ``initial_soc`` or a telemetry state gives it; the replay starts there);
* passes: only the timelines an orbit allows; station exclusivity: at every step and
  station, at most one (satellite, orbit, timeline) transmitting;
* data: ``y[s,o]``, the value brought down in orbit ``o``, is at most the chosen pass's
  capacity [bit] times the highest orbit-average value per bit of any timeline and at most the value on board, a buffer
  ``b[s,o+1] = b[s,o] + value measured - y[s,o] >= 0`` from ``b[s,0] = 0`` (the orbit's own
  science counts before its pass: optimistic by at most what is measured after it);
* mission rules (model ``mission_rules``): ``min_share`` (orbits of a group per satellite per
  day, pro rata on a partial day, rounded down), ``max_run`` (consecutive orbits of a group),
  ``swarm_pairs`` (each orbit of the window: at least one satellite in ``low``, one in
  ``high``; with ``min_delta_b_pct`` only the high-drag timelines whose ballistic
  coefficient on that real orbit beats every low-drag one's by that much, seed 000 Eq. 21,
  :func:`swarm_window`).

Objective: the value brought down, ``sum y``, plus 1 % of the value measured (a tie-break:
of plans bringing down the same, the one measuring more; what is measured after the last pass
goes down in the next cycle).  ``greedy`` takes, orbit by orbit in time order,
the highest-utility power-positive (``G(n) >= 0``) timeline that keeps the battery above its
floor and its station free, scoring the science of the orbit plus the stored value it brings
down, under ``max_run``, ``swarm_pairs`` and ``min_share`` (an orbit flies the group when the
orbits left in its day that could fly it are no more than the share still owed); ``fixed``
repeats a sequence.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from swarmsched.conops.drag import mode_area_m2, orbit_b_m2_kg
from swarmsched.conops.realorbit import (
    ConopsProblem,
    conops_problem,
    first_flyable,
    fixed_schedule,
    place,
)
from swarmsched.errors import InputError
from swarmsched.judge import simulate
from swarmsched.judge.status import SOLUTION_STATUSES
from swarmsched.ops.state import apply_state
from swarmsched.power.battery import stored_change_j
from swarmsched.program.model import LinearModel, solve_highs
from swarmsched.program.families import KJ, MBIT

__all__ = ["TimelineConstants", "timeline_constants", "plan_milp", "plan_greedy", "plan_fixed",
           "PlanResult", "evaluate", "check_rules", "swarm_window", "real_budget", "METHODS"]

METHODS = ("milp", "greedy", "fixed")
#: Planning floor above the battery floor [fraction of capacity]: 0.5 % of 77 Wh is 1.4 Wh.
SOC_MARGIN = 0.005
# The MILP's rows are in value-Mbit and kJ, the scheduling program's units (program.MBIT,
# program.KJ): HiGHS misjudges optimality on rows mixing 1e8-bit and 1e5-J coefficients with
# binaries.
#: Relative MIP gap at which HiGHS stops (0.5 %, the gap the scheduler's MILP is held to).
MIP_REL_GAP = 0.005
#: Objective weight of the start energy [value-Mbit per kJ]: 277 kJ (77 Wh) is worth 0.003,
#: below the MIP gap, so it only breaks ties between plans of equal utility.
START_ENERGY_WEIGHT = 1e-5
#: Objective weight of value measured but not brought down within the horizon [-]: 1 % so
#: that it only breaks ties (science after the last pass goes down in the next cycle).
MEASURED_WEIGHT = 0.01


@dataclass
class TimelineConstants:
    """Per (satellite, orbit, timeline) constants; ``ok[s][o, l]`` the orbit allows it."""

    names: list
    ok: list                 # per s: (O, L) bool
    reason: list             # per s: {(o, l): reason}
    g_end_j: list            # per s: (O, L)
    g_min_j: list
    g_max_j: list
    drawdown_j: list
    science_bits: list
    value: list
    downlink_cap_bits: list
    tx_steps: list           # per s: {(o, l): [(g, t), ...]}
    seconds: float = 0.0


def _orbit_stats(gain: np.ndarray):
    """(G(n), min_k G(k), max_k G(k), drawdown) of one orbit's gains (k = 0..n)."""
    G = np.r_[0.0, np.cumsum(gain)]
    peak = np.maximum.accumulate(G)
    return G[-1], G.min(), G.max(), float((peak - G).max())


def timeline_constants(cp: ConopsProblem) -> TimelineConstants:
    """Fly each timeline everywhere it can go, replay it, and tabulate (module docstring)."""
    t0 = time.perf_counter()
    p = cp.problem
    names = list(cp.timelines)
    S, L = p.n_sat, len(names)
    shape = [(len(cp.orbits[s]), L) for s in range(S)]
    out = TimelineConstants(names, [np.zeros(sh, bool) for sh in shape], [dict() for _ in range(S)],
                            *[[np.zeros(sh) for sh in shape] for _ in range(7)], [dict() for _ in range(S)])
    rate = p.rate_cap_bps(with_eta=True) * p.step_s
    # orbits that refuse a timeline fly a pass-free one in its replay (their figures are unused)
    filler = next((n for n in names if all(place(cp, s, o, n).ok for s in range(S)
                                           for o in range(len(cp.orbits[s])))), None)
    for li, name in enumerate(names):
        plan = [[name if place(cp, s, o, name).ok else filler for o in range(len(cp.orbits[s]))]
                for s in range(S)]
        sched = fixed_schedule(cp, plan, strict=False)
        trace = simulate(p, sched)
        sci_bits = (sched.duty * cp.science_bps).sum(axis=2) * p.step_s
        sci_val = (sched.duty * cp.science_bps * cp.value_per_bit[:, None, :]).sum(axis=2) * p.step_s
        dl = (rate * sched.tx_time).sum(axis=3)                 # (S, T, G)
        for s in range(S):
            orb = cp.orbits[s]
            # one slice a step: the efficiencies act on each step's net energy
            gain = stored_change_j(trace.net_energy_j[s], charge_efficiency=p.charge_efficiency[s],
                                   discharge_efficiency=p.discharge_efficiency[s])
            for o in range(len(orb)):
                pl = place(cp, s, o, name)
                if not pl.ok:
                    out.reason[s][o, li] = pl.reason
                    continue
                a, b = int(orb.start[o]), int(orb.stop[o])
                out.ok[s][o, li] = True
                (out.g_end_j[s][o, li], out.g_min_j[s][o, li], out.g_max_j[s][o, li],
                 out.drawdown_j[s][o, li]) = _orbit_stats(gain[a:b])
                out.science_bits[s][o, li] = sci_bits[s, a:b].sum()
                out.value[s][o, li] = sci_val[s, a:b].sum()
                out.downlink_cap_bits[s][o, li] = dl[s, a:b].sum()
                gt = np.argwhere(sched.tx_time[s, a:b].sum(axis=2) > 0)
                out.tx_steps[s][o, li] = [(int(g), int(a + t)) for t, g in gt]
    out.seconds = time.perf_counter() - t0
    return out


# ----------------------------------------------------------------------------- rules
def check_rules(model, names: list, *, file: str = "model"):
    """The model's mission rules with their group names resolved to timeline indices."""
    rules = getattr(model, "mission_rules", None)
    if rules is None:
        return None
    idx = {n: i for i, n in enumerate(names)}
    groups = {}
    for g, members in rules.groups.items():
        for m in members:
            if m not in idx:
                raise InputError.one(file, f"mission_rules.groups.{g}", m, "a timeline of the model")
        groups[g] = [idx[m] for m in members]
    refs = ([("min_share", r.group) for r in rules.min_share] + [("max_run", r.group) for r in rules.max_run]
            + [("swarm_pairs", x) for r in rules.swarm_pairs for x in (r.low, r.high)])
    for where, g in refs:
        if g not in groups:
            raise InputError.one(file, f"mission_rules.{where}", g, "a group of mission_rules.groups: " + ", ".join(groups))
    return rules, groups


# ----------------------------------------------------------------------------- MILP
class _Infeasible(Exception):
    """No plan exists; the message is the reason."""


def _no_timeline(cp, tc, s: int, o: int) -> str:
    """Why no timeline can fly orbit o of satellite s (each refusal, shortened)."""
    why = sorted({r for (oo, _), r in tc.reason[s].items() if oo == o})
    return (f"{cp.problem.satellite_names[s]} orbit {o} ({cp.node_utc(s, o):%Y-%m-%dT%H:%M:%SZ}): no timeline "
            f"flies it within the battery ({'; '.join(why) or 'every timeline drains below the floor'})")


class _Columns:
    """Where each decision sits in its variable block of the :class:`LinearModel`:
    ``z[s,o,l]`` (the allowed timelines whose drawdown fits the battery), ``E[s,o]`` the
    energy at orbit ``o``'s node [kJ] (``o = 0..O``), ``y[s,o]`` the value brought down in
    orbit ``o`` and ``b[s,o]`` the value on board at its node [value-Mbit]; each maps a key
    to its index in the block."""

    def __init__(self, tc: TimelineConstants, cp: ConopsProblem):
        self.z = {}
        for s, ok in enumerate(tc.ok):
            room_j = float(cp.problem.battery_capacity_j[s] - cp.problem.battery_min_j[s])
            for o, l in zip(*np.nonzero(ok & (tc.drawdown_j[s] <= room_j + 1e-9))):
                self.z[s, int(o), int(l)] = len(self.z)
        n_orbits = [len(cp.orbits[s]) for s in range(len(tc.ok))]
        self.e = {key: i for i, key in enumerate((s, o) for s, n in enumerate(n_orbits) for o in range(n + 1))}
        self.y = {key: i for i, key in enumerate((s, o) for s, n in enumerate(n_orbits) for o in range(n))}
        self.b = dict(self.e)

    def of_orbit(self, s: int, o: int) -> dict:
        """``{l: index of z[s,o,l]}`` of the timelines orbit ``o`` of satellite ``s`` offers."""
        return {l: c for (ss, oo, l), c in self.z.items() if ss == s and oo == o}


class _Rows:
    """One named family of rows ``lo <= sum coef * column <= hi``, written row by row as
    ``{index: coef}`` per variable block, added to the model as one row block on exit."""

    def __init__(self, model: LinearModel, name: str):
        self.model, self.name = model, name
        self.terms: dict = {}
        self.lo, self.hi = [], []

    def add(self, lo: float, hi: float, **blocks: dict) -> None:
        k = len(self.lo)
        for block, coefs in blocks.items():
            r, c, v = self.terms.setdefault(block, ([], [], []))
            for col, val in coefs.items():
                r.append(k); c.append(col); v.append(val)
        self.lo.append(lo); self.hi.append(hi)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if exc[0] is None and self.lo:
            m = len(self.lo)
            terms = [(self.model.blocks[b], sp.csr_matrix((v, (r, c)), shape=(m, self.model.blocks[b].size)))
                     for b, (r, c, v) in self.terms.items()]
            self.model.add_rows(self.name, terms, self.lo, self.hi)
        return False


def _energy_rows(m: LinearModel, C: _Columns, tc, cp, margin: float) -> None:
    """Battery rows of the module docstring, energies in kJ: one timeline per orbit, the end
    energy within the gain and within the capacity after the peak, the lowest energy above
    the floor, and cyclic perpetuity."""
    p = cp.problem
    with (_Rows(m, "one_timeline") as one, _Rows(m, "energy_gain") as gain, _Rows(m, "energy_capacity") as full,
          _Rows(m, "energy_floor") as floor, _Rows(m, "energy_cyclic") as cyclic):
        for s in range(p.n_sat):
            cap_kj = float(p.battery_capacity_j[s]) / KJ
            floor_kj = float(p.battery_min_j[s]) / KJ + margin * cap_kj
            for o in range(len(cp.orbits[s])):
                zs = C.of_orbit(s, o)
                if not zs:
                    raise _Infeasible(_no_timeline(cp, tc, s, o))
                e0, e1 = C.e[s, o], C.e[s, o + 1]
                one.add(1.0, 1.0, z={c: 1.0 for c in zs.values()})
                gain.add(-np.inf, 0.0, E={e1: 1.0, e0: -1.0}, z={c: -tc.g_end_j[s][o, l] / KJ for l, c in zs.items()})
                full.add(-np.inf, cap_kj, E={e1: 1.0},
                         z={c: -(tc.g_end_j[s][o, l] - tc.g_max_j[s][o, l]) / KJ for l, c in zs.items()})
                floor.add(floor_kj, np.inf, E={e0: 1.0}, z={c: tc.g_min_j[s][o, l] / KJ for l, c in zs.items()})
            cyclic.add(0.0, np.inf, E={C.e[s, len(cp.orbits[s])]: 1.0, C.e[s, 0]: -1.0})


def _value_density(tc, s: int) -> float:
    """The highest orbit-average value per bit any timeline measures on satellite s: the data
    on board are a mix of orbits, so a pass brings down at most this much value per bit."""
    ok = tc.ok[s] & (tc.science_bits[s] > 0)
    if not ok.any():
        return 0.0
    return float((tc.value[s][ok] / tc.science_bits[s][ok]).max())


def _data_rows(m: LinearModel, C: _Columns, tc, cp) -> None:
    """Delivered value y[s,o]: within the chosen pass's capacity (at the highest orbit-average
    value per bit, :func:`_value_density`) and within the value on board,
    ``b[s,o+1] = b[s,o] + value measured in o - y[s,o] >= 0`` (``b[s,0] = 0``; the orbit's own
    science counts before its pass).  y and b in value-Mbit."""
    with _Rows(m, "downlink_capacity") as down, _Rows(m, "value_on_board") as board:
        for s in range(cp.problem.n_sat):
            rho = _value_density(tc, s)
            for o in range(len(cp.orbits[s])):
                zs = C.of_orbit(s, o)
                down.add(-np.inf, 0.0, y={C.y[s, o]: 1.0},
                         z={c: -rho * tc.downlink_cap_bits[s][o, l] / MBIT for l, c in zs.items()})
                board.add(0.0, 0.0, b={C.b[s, o + 1]: 1.0, C.b[s, o]: -1.0}, y={C.y[s, o]: 1.0},
                          z={c: -tc.value[s][o, l] / MBIT for l, c in zs.items()})


def _exclusive_rows(m: LinearModel, C: _Columns, tc) -> None:
    """Station exclusivity: at every (station, step) two or more satellites could transmit
    at, at most one chosen timeline transmitting (one row per distinct set of users)."""
    users: dict = {}
    for (s, o, l), c in C.z.items():
        for g, t in tc.tx_steps[s].get((o, l), []):
            users.setdefault((g, t), set()).add((s, c))
    seen = set()
    with _Rows(m, "station_exclusive") as rows:
        for members in users.values():
            if len({s for s, _ in members}) < 2:
                continue
            key = frozenset(c for _, c in members)
            if key in seen:
                continue
            seen.add(key)
            rows.add(-np.inf, 1.0, z={c: 1.0 for c in key})


def _orbit_days(cp, s):
    """Day index (from the scenario start) of each orbit's node, and the horizon in days."""
    days = np.floor(np.maximum(cp.orbits[s].node_s, 0.0) / 86400.0).astype(int)
    return days, cp.problem.horizon_s / 86400.0


def _rule_rows(m: LinearModel, C: _Columns, tc, cp, rules) -> None:
    """The model's mission rules (module docstring): ``min_share``, ``max_run``, ``swarm_pairs``."""
    if rules is None:
        return
    rules, groups = rules
    S = cp.problem.n_sat
    with _Rows(m, "min_share") as share, _Rows(m, "max_run") as run, _Rows(m, "swarm_pairs") as pairs:
        for r in rules.min_share:
            for s in range(S):
                days, horizon_d = _orbit_days(cp, s)
                for d in range(int(np.ceil(horizon_d))):
                    need = np.floor(r.min_per_day * min(1.0, horizon_d - d) + 1e-9)
                    cols = {C.z[s, o, l]: 1.0 for o in np.flatnonzero(days == d) for l in groups[r.group]
                            if (s, o, l) in C.z}
                    if need > 0:
                        share.add(need, np.inf, z=cols)
        for r in rules.max_run:
            for s in range(S):
                for o0 in range(len(cp.orbits[s]) - r.max_consecutive):
                    cols = {C.z[s, o, l]: 1.0 for o in range(o0, o0 + r.max_consecutive + 1)
                            for l in groups[r.group] if (s, o, l) in C.z}
                    if cols:
                        run.add(-np.inf, float(r.max_consecutive), z=cols)
        for r in rules.swarm_pairs:
            for o, highs in swarm_window(cp, tc, r, groups).items():
                pairs.add(1.0, np.inf, z={C.z[s, o, l]: 1.0 for s in range(S) for l in groups[r.low] if (s, o, l) in C.z})
                pairs.add(1.0, np.inf, z={C.z[s, o, l]: 1.0 for s in range(S) for l in highs if (s, o, l) in C.z})


def swarm_window(cp, tc, pair, groups) -> dict:
    """Orbits of a swarm-pair manoeuvre -> the high-drag timelines that count there.

    With ``min_delta_b_pct`` > 0, a high-drag timeline counts in an orbit only if its
    ballistic coefficient on the real orbit (satellite 0's, the swarm flies within a degree of
    it) exceeds every low-drag timeline's by that much (seed 000 Eq. 21); an orbit where
    none does makes the rule infeasible, with the reason.
    """
    O = min(len(o) for o in cp.orbits)
    stop = O if pair.orbits is None else min(O, pair.from_orbit + pair.orbits)
    window = {o: list(groups[pair.high]) for o in range(pair.from_orbit, stop)}
    if pair.min_delta_b_pct <= 0:
        return window

    used = sorted({cp.problem.mode_names.index(seg.mode) for l in groups[pair.low] + groups[pair.high]
                   for seg in cp.timelines[tc.names[l]].segments})
    areas = mode_area_m2(cp, 0, used)
    for o in window:
        b_low = [orbit_b_m2_kg(cp, 0, o, tc.names[l], areas) for l in groups[pair.low] if tc.ok[0][o, l]]
        if not b_low:
            continue
        b_hi = {l: orbit_b_m2_kg(cp, 0, o, tc.names[l], areas) for l in groups[pair.high] if tc.ok[0][o, l]}
        dbs = {l: 100.0 * (b - max(b_low)) / max(b_low) for l, b in b_hi.items()}
        window[o] = [l for l, d in dbs.items() if d >= pair.min_delta_b_pct]
        if not window[o]:
            best = max(dbs.values(), default=float("nan"))
            raise InputError.one("mission_rules.swarm_pairs", f"{pair.low}/{pair.high} orbit {o}",
                                 f"dB {best:.1f} %", f"a high-drag timeline with dB >= {pair.min_delta_b_pct:g} % "
                                 "over every low-drag one (seed 000 Eq. 21)")
    return window


@dataclass
class PlanResult:
    """A chosen plan, its replay and its figures (all from the replay)."""

    method: str
    status: str
    plan: list                      # per satellite: timeline names per orbit
    schedule: object = None
    trace: object = None
    problem: object = None
    reason: str = ""
    build_seconds: float = 0.0
    solve_seconds: float = 0.0
    objective: float | None = None
    bound: float | None = None
    mip_gap: float | None = None
    figures: dict = field(default_factory=dict)


def _build_milp(cp: ConopsProblem, tc: TimelineConstants, rules, soc_margin: float) -> tuple[LinearModel, _Columns]:
    """The MILP of the module docstring as a :class:`LinearModel` (value-Mbit and kJ, the
    scheduler's program units :data:`~swarmsched.program.families.MBIT`, ``KJ``); raises
    :class:`_Infeasible` when an orbit offers no timeline."""
    p = cp.problem
    C = _Columns(tc, cp)
    m = LinearModel()
    z = m.add_var("z", len(C.z), 0.0, 1.0, integer=True)
    e_lo, e_hi = np.zeros(len(C.e)), np.zeros(len(C.e))
    for (s, o), i in C.e.items():
        e_lo[i] = (p.battery_min_j[s] + soc_margin * p.battery_capacity_j[s]) / KJ
        e_hi[i] = p.battery_capacity_j[s] / KJ
        if o == 0 and (cp.fixed_start or p.fix_initial_energy[s]):   # a given start is not a decision
            e_lo[i] = e_hi[i] = p.battery_initial_j[s] / KJ
    E = m.add_var("E", len(C.e), e_lo, e_hi)
    y = m.add_var("y", len(C.y), 0.0, np.inf)
    m.add_var("b", len(C.b), 0.0, np.array([0.0 if o == 0 else np.inf for (_, o) in C.b]))
    _energy_rows(m, C, tc, cp, soc_margin)
    _data_rows(m, C, tc, cp)
    _exclusive_rows(m, C, tc)
    _rule_rows(m, C, tc, cp, rules)
    m.add_cost(y, 1.0)
    # tie-breaks: of equal-utility plans, the one starting fuller, and the one measuring more
    # (what it measures after the last pass goes down in the next cycle)
    m.add_cost(E, [START_ENERGY_WEIGHT if o == 0 else 0.0 for (_, o) in C.e])
    m.add_cost(z, [MEASURED_WEIGHT * tc.value[s][o, l] / MBIT for (s, o, l) in C.z])
    return m, C


def plan_milp(cp: ConopsProblem, tc: TimelineConstants, rules=None, *, time_limit_s: float = 120.0,
              mip_rel_gap: float = MIP_REL_GAP, soc_margin: float = SOC_MARGIN) -> PlanResult:
    """The MILP of the module docstring, solved by HiGHS (:func:`~swarmsched.program.model.solve_highs`).

    ``soc_margin`` [fraction of capacity] raises the floor the MILP plans to, so that the
    per-step battery approximation cannot put the replay below the real floor.  The status is
    the solver's (:func:`~swarmsched.judge.status.map_highs_status`); a solve that ends
    without a plan is ``infeasible``, ``unbounded`` or ``error`` with HiGHS's reason.
    """
    t0 = time.perf_counter()
    p = cp.problem
    try:
        m, C = _build_milp(cp, tc, rules, soc_margin)
    except _Infeasible as why:
        return PlanResult("milp", "infeasible", [], reason=str(why), build_seconds=time.perf_counter() - t0)
    build_s = time.perf_counter() - t0
    res = solve_highs(m, time_limit_s=time_limit_s, mip_gap=mip_rel_gap)
    if res.x is None:
        status = "error" if res.status in SOLUTION_STATUSES else res.status
        return PlanResult("milp", status, [], reason=f"HiGHS: {res.detail}; no plan found",
                          build_seconds=build_s, solve_seconds=res.seconds)
    zv, e = m.value(res.x, "z"), m.value(res.x, "E")
    plan = [[None] * len(cp.orbits[s]) for s in range(p.n_sat)]
    for (s, o, l), i in C.z.items():
        if zv[i] > 0.5:
            plan[s][o] = tc.names[l]
    e0 = np.array([min(e[C.e[s, 0]] * KJ, p.battery_capacity_j[s]) for s in range(p.n_sat)])
    return PlanResult("milp", res.status, plan, problem=p.copy(battery_initial_j=e0), build_seconds=build_s,
                      solve_seconds=res.seconds, objective=float(m.value(res.x, "y").sum() * MBIT),
                      bound=None if res.bound is None else res.bound * MBIT, mip_gap=res.gap)


# ----------------------------------------------------------------------------- greedy
def _orbit_end(e: float, tc, s, o, l, cap: float) -> tuple[float, float]:
    """(end energy, lowest energy) of orbit o flown with l from energy e (module docstring)."""
    end = min(e + tc.g_end_j[s][o, l], cap + tc.g_end_j[s][o, l] - tc.g_max_j[s][o, l])
    low = min(e + tc.g_min_j[s][o, l], cap - tc.drawdown_j[s][o, l])
    return end, low


class _GreedyRules:
    """The mission rules a greedy choice honours as it goes: ``max_run``, ``swarm_pairs`` and
    ``min_share`` (an orbit must fly the group once the orbits of its day that could still fly
    it are no more than the orbits the day still owes)."""

    def __init__(self, cp, tc, rules):
        self.runs, self.pairs, self.shares = [], [], []
        self.days = [_orbit_days(cp, s) for s in range(cp.problem.n_sat)]
        self.tc = tc
        if rules is not None:
            rules, groups = rules
            self.runs = [(set(groups[r.group]), r.max_consecutive) for r in rules.max_run]
            self.shares = [(set(groups[r.group]), float(r.min_per_day)) for r in rules.min_share]
            for r in rules.swarm_pairs:
                window = swarm_window(cp, tc, r, groups)
                self.pairs.append((set(groups[r.low]), {o: set(h) for o, h in window.items()}))
        self.S = cp.problem.n_sat

    def allowed(self, plan_s, o, l, names) -> bool:
        for members, most in self.runs:
            if l in members and o >= most and all(names.index(x) in members for x in plan_s[o - most:o]):
                return False
        return True

    def owed(self, plan_s, s, o, names) -> list:
        """The ``min_share`` groups orbit ``o`` of satellite ``s`` must fly (the MILP's share
        per day: ``floor(min_per_day * min(1, horizon - day))``)."""
        days, horizon_d = self.days[s]
        d = days[o]
        same_day = np.flatnonzero(days == d)
        out = []
        for members, per_day in self.shares:
            need = np.floor(per_day * min(1.0, horizon_d - d) + 1e-9)
            done = sum(1 for x in same_day if x < o and names.index(plan_s[x]) in members)
            could = [x for x in same_day if x >= o and any(self.tc.ok[s][x, l] for l in members)]
            if need - done > 0 and len(could) <= need - done and o in could:
                out.append(members)
        return out

    def needed(self, plan, s, o, names):
        """The groups the last satellite to choose in orbit ``o`` must fly (swarm pairs)."""
        need = []
        others = [names.index(plan[x][o]) for x in range(self.S) if x != s and o < len(plan[x]) and plan[x][o]]
        undecided = sum(1 for x in range(self.S) if x != s and o < len(plan[x]) and plan[x][o] is None)
        for low, window in self.pairs:
            if o in window and undecided == 0:
                for grp in (low, window[o]):
                    if not any(l in grp for l in others):
                        need.append(grp)
        return need


def _greedy_pick(tc, gr, plan, s, o, need, state):
    """The greedy's choice for orbit ``o`` of satellite ``s`` among the timelines in every group
    of ``need``: ``(key, l, end energy, share downlinked)`` or None (module docstring)."""
    energy, cap, floor, backlog_bits, backlog_value, taken = state
    best = None
    for l in np.flatnonzero(tc.ok[s][o]):
        if any(gt in taken for gt in tc.tx_steps[s].get((o, l), [])):
            continue
        if not gr.allowed(plan[s], o, int(l), tc.names) or any(int(l) not in grp for grp in need):
            continue
        end, low = _orbit_end(energy, tc, s, o, l, cap)
        if low < floor:
            continue
        bits_on_board = backlog_bits + tc.science_bits[s][o, l]
        down = min(1.0, tc.downlink_cap_bits[s][o, l] / bits_on_board) if bits_on_board > 0 else 0.0
        score = tc.value[s][o, l] + down * backlog_value
        key = (tc.g_end_j[s][o, l] >= 0.0, score, end)
        if best is None or key > best[0]:
            best = (key, int(l), end, down)
    return best


def plan_greedy(cp: ConopsProblem, tc: TimelineConstants, rules=None) -> PlanResult:
    """Orbit by orbit in time order, the best power-positive timeline (module docstring);
    ``max_run``, ``swarm_pairs`` and ``min_share`` are honoured as it goes (``min_share``
    yields where no timeline of its group keeps the floor or the other rules)."""
    t0 = time.perf_counter()
    p = cp.problem
    S = p.n_sat
    gr = _GreedyRules(cp, tc, rules)
    plan = [[None] * len(cp.orbits[s]) for s in range(S)]
    energy = [float(p.battery_initial_j[s]) for s in range(S)]
    backlog_bits, backlog_value = np.zeros(S), np.zeros(S)
    taken: set = set()
    order = sorted((int(cp.orbits[s].start[o]), s, o) for s in range(S) for o in range(len(cp.orbits[s])))
    for _, s, o in order:
        cap, floor = float(p.battery_capacity_j[s]), float(p.battery_min_j[s])
        need = gr.needed(plan, s, o, tc.names)
        owed = gr.owed(plan[s], s, o, tc.names)
        state = (energy[s], cap, floor, backlog_bits[s], backlog_value[s], taken)
        best = _greedy_pick(tc, gr, plan, s, o, need + owed, state)
        if best is None and owed:
            best = _greedy_pick(tc, gr, plan, s, o, need, state)
        if best is None:   # nothing keeps the floor: the most energy-positive allowed timeline
            ls = np.flatnonzero(tc.ok[s][o])
            if not ls.size:
                return PlanResult("greedy", "infeasible", [], reason=_no_timeline(cp, tc, s, o))
            l = int(ls[np.argmax(tc.g_end_j[s][o, ls])])
            best = (None, l, _orbit_end(energy[s], tc, s, o, l, cap)[0], 0.0)
        _, l, end, down = best
        plan[s][o] = tc.names[l]
        energy[s] = end
        taken.update(tc.tx_steps[s].get((o, l), []))
        backlog_bits[s] = (backlog_bits[s] + tc.science_bits[s][o, l]) * (1.0 - down)
        backlog_value[s] = (backlog_value[s] + tc.value[s][o, l]) * (1.0 - down)
    return PlanResult("greedy", "heuristic", plan, problem=p, solve_seconds=time.perf_counter() - t0)


def plan_fixed(cp: ConopsProblem, sequence: list[str]) -> PlanResult:
    """Repeat ``sequence`` over every orbit of every satellite, from its first orbit."""
    for name in sequence:
        if name not in cp.timelines:
            raise InputError.one("--sequence", "timeline", name, "one of: " + "; ".join(cp.timelines))
    plan = [[sequence[o % len(sequence)] for o in range(len(cp.orbits[s]))] for s in range(cp.problem.n_sat)]
    for s, names in enumerate(plan):
        for o, name in enumerate(names):
            pl = place(cp, s, o, name)
            if not pl.ok:
                return PlanResult("fixed", "infeasible", plan, problem=cp.problem,
                                  reason=f"{cp.problem.satellite_names[s]} orbit {o} "
                                         f"({cp.node_utc(s, o):%Y-%m-%dT%H:%M:%SZ}): {name!r}: {pl.reason}")
    return PlanResult("fixed", "heuristic", plan, problem=cp.problem)


# ----------------------------------------------------------------------------- the judge
def evaluate(cp: ConopsProblem, result: PlanResult) -> PlanResult:
    """Replay the plan with ``simulate`` and fill ``result.figures`` (module docstring)."""
    if not result.plan or result.status not in SOLUTION_STATUSES:
        return result
    problem = result.problem or cp.problem
    sched = fixed_schedule(cp, result.plan, method=result.method)
    trace = simulate(problem, sched)
    duty = sched.duty
    want = (duty * cp.science_bps).sum(axis=2) * problem.step_s
    want_value = (duty * cp.science_bps * cp.value_per_bit[:, None, :]).sum(axis=2) * problem.step_s
    ratio = np.divide(trace.collected_bits, want, out=np.zeros_like(want), where=want > 0)
    measured = trace.collected_bits.sum(axis=1)
    value = (want_value * ratio).sum(axis=1)
    down = trace.downlinked_bits_per_satellite
    share = np.divide(down, measured, out=np.zeros_like(down), where=measured > 0)
    utility = value * np.minimum(1.0, share)
    result.schedule, result.trace = sched, trace
    result.figures = {
        "utility": float(utility.sum()), "utility_per_satellite": utility.tolist(),
        "science_bits": measured.tolist(), "downlinked_bits": down.tolist(),
        "min_soc": trace.min_soc.tolist(), "end_soc": trace.soc[:, -1].tolist(),
        "violations": len(trace.violations),
        "violation_kinds": sorted({v.kind for v in trace.violations}),
    }
    if trace.violations and result.status in SOLUTION_STATUSES:
        result.status = "violates"
        counts = {}
        for v in trace.violations:
            counts[v.kind] = counts.get(v.kind, 0) + 1
        said = ", ".join(f"{k} x{n}" for k, n in sorted(counts.items()))
        result.reason = (f"the replay finds {len(trace.violations)} violation(s) by rule: {said}"
                         + (f"; {result.reason}" if result.reason else ""))
    return result


# ----------------------------------------------------------------------------- the pipeline
def best_single(cp: ConopsProblem, tc: TimelineConstants) -> PlanResult:
    """The best single timeline repeated on every orbit (replayed): among those every orbit
    allows and that are power-positive on every orbit (``G(n) >= 0``); ``infeasible`` if none."""
    best = None
    for l, name in enumerate(tc.names):
        if not all(ok[:, l].all() and (g[:, l] >= 0).all() for ok, g in zip(tc.ok, tc.g_end_j)):
            continue
        r = evaluate(cp, plan_fixed(cp, [name]))
        if r.figures and r.figures["violations"] == 0 and (best is None or r.figures["utility"] > best.figures["utility"]):
            best = r
    return best or PlanResult("fixed", "infeasible", [], reason="no timeline is power-positive on every orbit")


def conops(scenario, *, days: float | None = None, method: str = "milp", sequence: list[str] | None = None,
           time_limit_s: float = 120.0, start_state=None):
    """Plan a scenario's ConOps and replay it: ``(ConopsProblem, PlanResult)``.

    Parameters
    ----------
    scenario : Scenario
    days : horizon [days] (default the scenario's)
    method : ``milp`` | ``greedy`` | ``fixed`` (``fixed`` repeats ``sequence``)
    start_state : :class:`~swarmsched.ops.state.StartState` from telemetry (None: the
        scenario's start; the MILP then chooses its start energy, cyclic)
    """
    if method not in METHODS:
        raise InputError.one("--method", "method", method, "one of " + ", ".join(METHODS))
    if method == "fixed" and not sequence:
        raise InputError.one("--sequence", "sequence", sequence, "timeline names, comma-separated (with --method fixed)")
    cp = conops_problem(scenario, days=days)
    if start_state is not None:
        cp.problem = cp.built.problem = apply_state(cp.problem, start_state)
        cp.fixed_start = True
    model = scenario.spacecraft[0].model
    rules = check_rules(model, list(cp.timelines), file=str(model.path or "model"))
    if method == "fixed":
        result = plan_fixed(cp, list(sequence))
    else:
        tc = timeline_constants(cp)
        result = plan_milp(cp, tc, rules, time_limit_s=time_limit_s) if method == "milp" else plan_greedy(cp, tc, rules)
        result.build_seconds += cp.build_seconds + tc.seconds
    return cp, evaluate(cp, result)


def real_budget(scenario, sequence: list[str], *, spacecraft: str | None = None, days: float = 1.0,
                repeats: int = 1):
    """The SoC budget of ``sequence`` flown on the scenario's own orbit (``budget --orbit real``).

    The sequence (repeated ``repeats`` times) starts at the first ascending node within
    ``days`` from which every orbit can fly its timeline (a timeline that keys a radio needs a
    pass in its orbit); the scenario is then re-timed to start on that node, built and the
    plan replayed.  Returns ``(ConopsProblem, PlanResult)``; a sequence that no run of orbits
    allows is ``infeasible`` with the reason.
    """
    entry = scenario.spacecraft[0] if spacecraft is None else scenario.spacecraft_by_name(spacecraft)
    one = scenario.model_copy(update={"spacecraft": [entry]})
    seq = list(sequence) * int(repeats)
    scout = conops_problem(one, days=days)
    for name in seq:
        if name not in scout.timelines:
            raise InputError.one("--timelines", "timeline", name, "one of: " + "; ".join(scout.timelines))
    o0, why = first_flyable(scout, 0, seq)
    if o0 is None:
        return scout, PlanResult("fixed", "infeasible", [], reason=f"no {len(seq)} consecutive orbits in "
                                 f"{days:g} days fly the sequence ({why})")
    orb = scout.orbits[0]
    step = scout.problem.step_s
    start = scout.node_utc(0, o0)
    span_s = float(orb.node_s[o0 + len(seq)] - orb.node_s[o0]) if o0 + len(seq) < len(orb) else \
        float(orb.length[o0:o0 + len(seq)].sum() * step)
    timed = one.model_copy(update={"start_utc": start, "duration_s": np.floor(span_s / step) * step})
    cp = conops_problem(timed)
    plan = [[seq[o % len(seq)] for o in range(len(cp.orbits[0]))]]
    result = evaluate(cp, PlanResult("fixed", "heuristic", plan, problem=cp.problem))
    # power-positive on the real orbit: no power rule broken (the battery floor) and the replay
    # ends at least as full; the data rules (buffers, links, collection) are a verdict of their own
    start_soc = float(cp.problem.battery_initial_j[0] / cp.problem.battery_capacity_j[0])
    kinds = result.figures["violation_kinds"]
    power = [k for k in kinds if k in POWER_RULES]
    data = [k for k in kinds if k not in POWER_RULES]
    result.figures["power_rules_broken"] = power
    result.figures["data_rules_broken"] = data
    result.figures["power_positive"] = not power and result.figures["end_soc"][0] >= start_soc - 1e-9
    return cp, result


#: Replay rules about power (the battery floor, an empty battery, ending below the start);
#: every other rule of the replay is about data (buffers, links, rates, collection).
POWER_RULES = ("battery_below_min", "battery_empty", "perpetuity_energy")
