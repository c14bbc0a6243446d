"""The one table from solver statuses to swarmsched statuses.

Every outcome is one of :data:`STATUSES`.  cvxpy normalises each solver's own codes
(HiGHS ``kTimeLimit`` / ``kIterationLimit`` / ``kSolutionLimit`` / ``kObjectiveBound``
all become ``user_limit``; Clarabel ``MaxTime`` / ``MaxIterations`` likewise) before
they reach us, so this table is keyed by cvxpy's status strings
(``cvxpy.settings``).  We only ever set time limits, so ``user_limit`` means
"time_limit" here.
"""
from __future__ import annotations

__all__ = ["STATUSES", "CVXPY_STATUS", "map_status", "SOLUTION_STATUSES", "EXIT_CODES"]

STATUSES = ("optimal", "heuristic", "time_limit", "interrupted", "infeasible", "violates", "unbounded", "error")

#: Exit code of the command line for each status: 0 a plan without violations, 1 no
#: usable plan (infeasible, violating, or failed), 2 is reserved for bad input, 130 a solve
#: stopped by Ctrl-C (``interrupted``: the best plan found so far, with bound and gap).
EXIT_CODES = {"optimal": 0, "heuristic": 0, "time_limit": 0, "interrupted": 130, "infeasible": 1, "violates": 1,
              "unbounded": 1, "error": 1}

#: cvxpy status -> swarmsched status.  ``*_inaccurate`` keep their meaning: the
#: simulator replays every plan and reports any violated bound, so an inaccurate
#: optimum is still judged on physics.
CVXPY_STATUS: dict[str | None, str] = {
    "optimal": "optimal",
    "optimal_inaccurate": "optimal",
    "user_limit": "time_limit",
    "infeasible": "infeasible",
    "infeasible_inaccurate": "infeasible",
    # our programs are bounded (bits <= rate x time), so "infeasible or unbounded"
    # from a presolve can only be infeasibility
    "infeasible_or_unbounded": "infeasible",
    "unbounded": "unbounded",
    "unbounded_inaccurate": "unbounded",
    "solver_error": "error",
    None: "error",
}

#: swarmsched statuses that come with a plan.
SOLUTION_STATUSES = ("optimal", "heuristic", "time_limit", "interrupted")


def map_status(cvxpy_status: str | None) -> str:
    """Map a cvxpy status string to one of :data:`STATUSES` (unknown -> "error")."""
    return CVXPY_STATUS.get(cvxpy_status, "error")
