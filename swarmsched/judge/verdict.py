"""A plan's status from its replay: a plan with any violation is never ``optimal``."""
from __future__ import annotations

from swarmsched.judge.simulate import Trace, simulate
from swarmsched.judge.status import has_plan
from swarmsched.problem.schedule import Schedule

__all__ = ["judge"]


def judge(problem, schedule: Schedule) -> Trace:
    """Replay ``schedule`` and set its status from the replay (``violates`` with the list
    of violations when the replay finds any; a plan that is a bound keeps saying so)."""
    trace = simulate(problem, schedule)
    schedule.violations = [v.as_dict(problem) for v in trace.violations]
    if trace.violations and has_plan(schedule):
        schedule.info["status_before_replay"] = schedule.status
        kinds = sorted({v.kind for v in trace.violations})
        schedule.status = "violates"
        schedule.reason = (f"the replay finds {len(trace.violations)} violation(s): {', '.join(kinds)}"
                           + (f"; {schedule.reason}" if schedule.reason else ""))
    return trace
