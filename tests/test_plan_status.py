"""The solver-status table covers every status cvxpy can return."""
import cvxpy.settings as s
import numpy as np

from swarmsched import ScheduleProblem, simulate, solve
from swarmsched.judge.status import CVXPY_STATUS, STATUSES, map_status


def test_every_cvxpy_status_is_mapped():
    every = set(s.SOLUTION_PRESENT) | set(s.INF_OR_UNB) | set(s.ERROR) | set(s.INACCURATE)
    assert every <= set(CVXPY_STATUS)
    assert set(CVXPY_STATUS.values()) <= set(STATUSES)
    assert map_status(s.USER_LIMIT) == "time_limit"
    assert map_status(s.OPTIMAL_INACCURATE) == "optimal"
    assert map_status(s.INFEASIBLE_INACCURATE) == "infeasible"
    assert map_status(s.UNBOUNDED) == "unbounded"
    assert map_status(s.SOLVER_ERROR) == "error"
    assert map_status(None) == "error"
    assert map_status("something new") == "error"


def test_highs_time_limit_is_time_limit_with_a_plan():
    # a MILP stopped at once: HiGHS reports kTimeLimit -> cvxpy user_limit -> time_limit;
    # the plan returned (an incumbent or the do-nothing plan) replays without violations
    rng = np.random.default_rng(3)
    T = 200
    vis = (rng.uniform(size=(T, 2)) > 0.7).astype(float)
    p = ScheduleProblem.tiny(solar_w=rng.uniform(0, 5, T), visible=vis, capacity_j=2000.0,
                             initial_j=1500.0, min_j=500.0, rates_bps=[[300.0, 700.0, 1000.0]],
                             setup_energy_j=20.0)
    p.alpha_bpj[:] = rng.uniform(100, 600, p.alpha_bpj.shape)
    sch = solve(p, "milp", perpetual="off", time_limit_s=1e-6)   # a time limit is > 0 (as --time-limit)
    assert sch.status == "time_limit"
    assert simulate(p, sch).violations == []
