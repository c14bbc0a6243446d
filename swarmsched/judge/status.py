"""The one table from solver statuses to swarmsched statuses.

Every outcome is one of :data:`STATUSES`.  cvxpy normalises each solver's own codes
(HiGHS ``kTimeLimit`` / ``kIterationLimit`` / ``kSolutionLimit`` / ``kObjectiveBound``
all become ``user_limit``; Clarabel ``MaxTime`` / ``MaxIterations`` likewise) before
they reach us, so this table is keyed by cvxpy's status strings
(``cvxpy.settings``).  We only ever set time limits, so ``user_limit`` means
"time_limit" here.
"""
from __future__ import annotations

__all__ = ["STATUSES", "CVXPY_STATUS", "HIGHS_STATUS", "map_status", "map_highs_status", "SOLUTION_STATUSES",
           "EXIT_CODES", "CLEAN_STATUSES", "is_clean", "has_plan", "relaxation_of", "fine_verdict",
           "kept_verdict"]

STATUSES = ("optimal", "heuristic", "time_limit", "iteration_limit", "interrupted", "infeasible", "violates",
            "unbounded", "error")

#: Exit code of the command line for each status: 0 a plan without violations, 1 no
#: usable plan (infeasible, violating, or failed), 2 is reserved for bad input, 130 a solve
#: stopped by Ctrl-C (``interrupted``: the best plan found so far, with bound and gap).
#: ``time_limit`` and ``iteration_limit`` are plans stopped by the clock or by an iteration
#: cap (the fleet decomposition's priced rounds) before the gap closed: the best plan found,
#: with its bound and gap.
EXIT_CODES = {"optimal": 0, "heuristic": 0, "time_limit": 0, "iteration_limit": 0, "interrupted": 130,
              "infeasible": 1, "violates": 1, "unbounded": 1, "error": 1}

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

#: HiGHS model status text (``Highs.modelStatusToString``) -> swarmsched status.
HIGHS_STATUS: dict[str, str] = {
    "Optimal": "optimal", "Time limit reached": "time_limit", "Infeasible": "infeasible",
    "Primal infeasible or unbounded": "infeasible", "Unbounded": "unbounded",
    "Iteration limit reached": "time_limit", "Interrupted by user": "interrupted",
}

#: swarmsched statuses that come with a plan.
SOLUTION_STATUSES = ("optimal", "heuristic", "time_limit", "iteration_limit", "interrupted")
#: Statuses of a finished plan with nothing to qualify it (no limit hit, no violation).
CLEAN_STATUSES = ("optimal", "heuristic")


def map_status(cvxpy_status: str | None) -> str:
    """Map a cvxpy status string to one of :data:`STATUSES` (unknown -> "error")."""
    return CVXPY_STATUS.get(cvxpy_status, "error")


def map_highs_status(text: str) -> str:
    """Map a HiGHS model status text to one of :data:`STATUSES` (unknown -> "error")."""
    return HIGHS_STATUS.get(text, "error")


def is_clean(status: str) -> bool:
    """The status of a finished plan with nothing to qualify it (:data:`CLEAN_STATUSES`)."""
    return status in CLEAN_STATUSES


def has_plan(schedule) -> bool:
    """Whether ``schedule`` comes with a plan (its status is in :data:`SOLUTION_STATUSES`)."""
    return schedule.status in SOLUTION_STATUSES


def relaxation_of(schedule) -> str | None:
    """What a relaxation leaves out (a bound, not a plan to fly), or None for a plan."""
    info = getattr(schedule, "info", None) or {}
    return info.get("relaxation")


def fine_verdict(schedule, violations: list) -> None:
    """The 1 s judge's verdict on ``schedule``: a plan with fine-replay ``violations``
    (dicts with a ``kind``) gets status ``violates`` and the reason; its status before
    is kept in ``info["status_before_fine_replay"]``."""
    if not violations or schedule.status not in SOLUTION_STATUSES:
        return
    kinds = sorted({v["kind"] for v in violations})
    schedule.info["status_before_fine_replay"] = schedule.status
    schedule.status = "violates"
    schedule.reason = f"the fine replay (1 s) finds {len(violations)} violation(s): {', '.join(kinds)}"


def kept_verdict(schedule, violations: list) -> None:
    """The verdict of the kept commands flown at 1 s over a frozen span (``solve --keep``): a
    plan whose kept commands break a rule (``violations``: dicts with ``rule``, ``line``,
    ``detail``) gets status ``violates`` (if it has not already) and a reason naming the first;
    the violations join ``schedule.violations``."""
    if not violations:
        return
    schedule.violations = list(schedule.violations) + [dict(v, kind=v["rule"]) for v in violations]
    first = violations[0]
    kinds = sorted({v["rule"] for v in violations})
    text = (f"the kept commands flown at 1 s over the frozen span find {len(violations)} violation(s): "
            f"{', '.join(kinds)}; first: kept commands.csv line {first['line']}: {first['rule']}: {first['detail']}")
    if schedule.status in SOLUTION_STATUSES:
        schedule.info["status_before_kept_commands"] = schedule.status
        schedule.status = "violates"
        schedule.reason = text + (f"; {schedule.reason}" if schedule.reason else "")
    elif schedule.status == "violates":
        schedule.reason = f"{schedule.reason}; {text}" if schedule.reason else text
