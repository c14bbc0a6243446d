"""Plan, judge and compare: the library behind ``solve`` and ``compare``.

* :func:`plan` = :func:`~swarmsched.solvers.methods.solve` + :func:`~swarmsched.judge.verdict.judge`
  (the replay sets the status: a plan with any violation is never ``optimal``).
* :func:`compare_plans` runs every baseline and the optimum on one problem and says what
  each row assumes: the heuristics (greedy of seed 002, energy-aware, rolling horizon),
  the LP relaxation and the MILP from the heuristics' start (ending with at least the
  lowest end energy of the heuristics, so the MILP, which starts from the best of them,
  is never below any; the heuristics' end energy as the planners count energy,
  :meth:`~swarmsched.problem.problem.ScheduleProblem.planning_view`), and the steady state
  (the cyclic LP/MILP): start energy and buffers chosen, the horizon ends with at least
  them - the plan that repeats, not the spacecraft's state now.
* :func:`~swarmsched.problem.bound.bound_terms`: seed 002 Eq. 16 per radio with its terms.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

from swarmsched.judge.simulate import Trace, simulate
from swarmsched.judge.status import has_plan
from swarmsched.judge.verdict import judge
from swarmsched.problem.schedule import Schedule
from swarmsched.problem.bound import bound_terms
from swarmsched.solvers.methods import HEURISTIC_METHODS, solve
from swarmsched.solvers.reductions import SolveOptions

__all__ = ["plan", "compare_plans", "PlanRow", "bound_terms", "ROW_ASSUMPTIONS"]

#: What each row of :func:`compare_plans` assumes.
ROW_ASSUMPTIONS = {
    "greedy": "heuristic, seed 002 Sec. IV-A: downlink at every opportunity; starts as the scenario says",
    "energy-aware": "heuristic: keys a radio only on cheap passes (energy per bit), processes what they carry",
    "rolling": "heuristic: LP/MILP over the next orbits, re-planned every orbit, first orbit flown",
    "lp": "LP relaxation (a bound, not a plan to fly): starts as the scenario says, like the heuristics; "
          "ends with >= their lowest end energy",
    "milp": "optimal plan: starts as the scenario says, like the heuristics; ends with >= their lowest end energy; "
            "starts its search from the best heuristic",
    "lp_cyclic": "LP relaxation (a bound) of the steady state: start energy and buffers chosen, end >= start",
    "milp_cyclic": "steady state: the plan that repeats day after day (start energy and buffers chosen, "
                   "end >= start), not the spacecraft's state now",
}
_KIND = {"greedy": "heuristic", "energy-aware": "heuristic", "rolling": "heuristic", "lp": "bound",
         "milp": "optimal", "lp_cyclic": "bound", "milp_cyclic": "optimal"}


def plan(problem, method: str = "milp", options: SolveOptions | None = None, **kw) -> tuple[Schedule, Trace]:
    """Solve and judge: ``(schedule, trace)`` (status from the replay); ``options`` and ``kw``
    as :func:`~swarmsched.solvers.methods.solve` takes them."""
    sched = solve(problem, method, options, **kw)
    return sched, judge(problem, sched)


@dataclass
class PlanRow:
    """One row of a comparison: the plan, its replay, what it assumes and how long it took."""

    name: str
    kind: str
    assumption: str
    schedule: Schedule
    trace: Trace
    seconds: float
    extra: dict = field(default_factory=dict)


def compare_plans(problem, fidelity: str = "topological", *, time_limit_s=None, mip_gap=None,
                  methods=None, orbits: int = 2) -> list[PlanRow]:
    """Every baseline and the optimum on ``problem`` (see the module docstring).

    ``methods`` restricts the rows (names of :data:`ROW_ASSUMPTIONS`)."""
    names = list(ROW_ASSUMPTIONS) if methods is None else list(methods)
    unknown = [n for n in names if n not in ROW_ASSUMPTIONS]
    if unknown:
        raise ValueError(f"methods: got {unknown}; expected names among {', '.join(ROW_ASSUMPTIONS)}")
    base = SolveOptions.of(fidelity=fidelity, orbits=orbits, perpetual="off",
                           **({} if mip_gap is None else {"mip_gap": mip_gap}))
    rows: list[PlanRow] = []

    def add(name, method, **changes):
        t0 = time.perf_counter()
        sched, trace = plan(problem, method, replace(base, **changes))
        rows.append(PlanRow(name, _KIND[name], ROW_ASSUMPTIONS[name], sched, trace, time.perf_counter() - t0))

    for h in HEURISTIC_METHODS:
        if h in names or any(n.startswith(("lp", "milp")) for n in names):
            add(h, h)
    heur = [r for r in rows if r.kind == "heuristic" and has_plan(r.schedule)]
    # the heuristics' end energy as the planners count it (the lowest power inside each step
    # where a mode consumes): the same energy model as the program's
    view = problem.planning_view()
    end = np.min([simulate(view, r.schedule).final_energy_j for r in heur], axis=0) if heur else None
    best = max(heur, key=lambda r: r.trace.downlinked_bits) if heur else None
    for name, method, opts in (
            ("lp", "lp", dict(perpetual="off", end_energy_j=end)),
            ("milp", "milp", dict(perpetual="off", end_energy_j=end, start=best.schedule if best else None)),
            ("lp_cyclic", "lp", dict(perpetual="cyclic")),
            ("milp_cyclic", "milp", dict(perpetual="cyclic", start=best.schedule if best else None))):
        if name in names:
            add(name, method, time_limit_s=time_limit_s, **opts)
    rows = [r for r in rows if r.name in names]
    g = next((r.trace.downlinked_bits for r in rows if r.name == "greedy"), None)
    b = max((r.trace.downlinked_bits for r in rows if r.kind == "heuristic"), default=None)
    for r in rows:
        # a bound row's figure is its bound (its relaxed decisions' replay can be below the plans)
        bits = r.schedule.bound_bits if r.kind == "bound" and r.schedule.bound_bits is not None \
            else r.trace.downlinked_bits
        r.extra["gain_over_greedy"] = None if not g else bits / g - 1.0
        r.extra["gain_over_best_heuristic"] = None if not b else bits / b - 1.0
    return rows
