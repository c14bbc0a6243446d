"""The rolling horizon: re-solve the LP (the MILP where passes carry overheads) over the
next ``orbits`` orbits (default 2) every orbit and fly the first orbit, what an operator
does with this tool day to day.  It is a baseline of :func:`swarmsched.solvers.compare.compare_plans`.
"""
from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from swarmsched.heuristics.greedy import Greedy
from swarmsched.judge.simulate import simulate
from swarmsched.judge.status import has_plan
from swarmsched.problem.fidelity import at_fidelity
from swarmsched.problem.infeasibility import idle_reserve_j
from swarmsched.problem.problem import ScheduleProblem
from swarmsched.problem.schedule import Schedule
from swarmsched.solvers.optimal import solve_optimal
from swarmsched.solvers.reductions import SolveOptions

__all__ = ["rolling_horizon", "ROLLING_ONBOARD_VALUE", "ROLLING_RAW_VALUE", "DEFAULT_ORBIT_S"]

#: Value per processed bit left on board at the end of a rolling window (it is flown
#: down in a later window): keeps each window from ignoring the passes beyond it.
ROLLING_ONBOARD_VALUE = 0.2
#: Value per raw bit left on board at the end of a rolling window: collect over the zones a
#: window crosses for the passes beyond it (processing then decides what is worth it).
ROLLING_RAW_VALUE = 0.01
#: Orbit period assumed when the problem does not carry one [s].
DEFAULT_ORBIT_S = 5400.0


def rolling_horizon(problem: ScheduleProblem, options: SolveOptions | None = None, **changes) -> Schedule:
    """Re-plan the next ``options.orbits`` orbits every orbit and fly the first (see the module
    docstring); each window is solved with ``options`` (rule ``off``, no time limit: the
    windows run to their optimum)."""
    t0 = time.perf_counter()
    options = SolveOptions.of(options, **changes)
    fidelity, orbits = options.fidelity, options.orbits
    p = at_fidelity(problem, fidelity)
    S, T, M = p.n_sat, p.n_steps, p.n_modes
    period = float(np.median(p.orbit_period_s)) if p.orbit_period_s is not None else DEFAULT_ORBIT_S
    fly = max(1, int(round(period / p.step_s)))
    span = max(fly, int(round(orbits * period / p.step_s)))
    inner = "milp" if p.has_pass_decisions else "lp"
    # the windows cut the problem already at its fidelity: the maximum model's averages and its
    # large battery hold over the whole horizon, not over each window
    window_fidelity = "topological" if fidelity == "maximum" else fidelity
    out = Schedule.idle(p, "rolling", "heuristic", fidelity=fidelity)
    out.mode_processed_bits = np.zeros((S, T, M))
    out.mode_collected_bits = np.zeros((S, T, M))
    E, R, D = p.battery_initial_j.copy(), p.raw_initial_bits.copy(), p.downlink_initial_bits.copy()
    reserve = idle_reserve_j(p)
    windows = 0
    for a in range(0, T, fly):
        b = min(T, a + span)
        sub = p.window(a, b, battery_initial_j=E, raw_initial_bits=R, downlink_initial_bits=D,
                     onboard_value=np.maximum(p.onboard_value, ROLLING_ONBOARD_VALUE),
                     onboard_raw_value=np.maximum(p.onboard_raw_value, ROLLING_RAW_VALUE))
        # each window is planned and handed on in one energy count, the planning view's
        view = sub.planning_view()
        sched = solve_optimal(view, inner, replace(options, fidelity=window_fidelity, perpetual="off",
                                                   time_limit_s=None, end_energy_j=reserve[:, b] if b < T else None))
        if not has_plan(sched):
            sched = Greedy(sub, window_fidelity).run()
        n = min(fly, b - a)
        tr = simulate(view, sched)   # the state handed on, as the planner counts energy
        for name in ("duty", "tx_time", "bits", "pass_used"):
            getattr(out, name)[:, a:a + n] = getattr(sched, name)[:, :n]
        out.mode_processed_bits[:, a:a + n] = sched.slice_bits(sub, "processed")[:, :n]
        out.mode_collected_bits[:, a:a + n] = sched.slice_bits(sub, "collected")[:, :n]
        E, R, D = tr.energy_j[:, n].copy(), tr.raw_bits[:, n].copy(), tr.downlink_buffer_bits[:, n].copy()
        windows += 1
    out.processed_bits = out.mode_processed_bits.sum(axis=2)
    out.collected_bits = out.mode_collected_bits.sum(axis=2)
    out.objective_bits = float(out.bits.sum())
    out.solve_seconds = time.perf_counter() - t0
    out.info = {"rule": f"rolling horizon: {inner} over the next {orbits} orbits ({span * p.step_s:.0f} s), "
                        f"re-planned every orbit ({fly * p.step_s:.0f} s), first orbit flown", "windows": windows}
    return out
