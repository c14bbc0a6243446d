"""swarmsched.solvers: plans from a ``ScheduleProblem``.

::

    solve(problem, method, options | fidelity=..., perpetual=...)  -> Schedule      (methods.py)
        options: one frozen SolveOptions; sustain, the steady state and the fidelity are
        reductions (apply / invert) before the program is built (reductions.py)
        lp | milp | conic (optimal.py, the program of program.py on model.py's backends)
        | greedy | energy-aware (swarmsched.heuristics) | rolling (rolling.py)
        | decompose (the fleet, decompose.py)
    plan(problem, method) -> (Schedule, Trace)    solve and judge (compare.py)
    compare_plans(problem)                        every baseline beside the optimum
    cmax_bits(problem), eq16_cmax_bits(...)       seed 002 Eq. 16 (bound.py)
    export_model(problem, path, method, options)  the program solved, as MPS / LP with named rows and columns
"""
from swarmsched.problem.bound import cmax_bits, eq16_cmax_bits, implied_net_power_w
from swarmsched.solvers.compare import compare_plans, plan
from swarmsched.solvers.methods import (
           FLEET_METHODS,
           HEURISTIC_METHODS,
           METHODS,
           OPTIMAL_METHODS,
           PERPETUAL,
           solve,
)
from swarmsched.solvers.reductions import SolveOptions
from swarmsched.solvers.optimal import export_model
from swarmsched.solvers.rolling import rolling_horizon

__all__ = ["solve", "plan", "compare_plans", "cmax_bits", "eq16_cmax_bits", "implied_net_power_w", "export_model",
           "rolling_horizon", "SolveOptions", "METHODS", "OPTIMAL_METHODS", "HEURISTIC_METHODS", "FLEET_METHODS", "PERPETUAL"]
