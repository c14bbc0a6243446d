"""swarmsched.problem: the seam every planner consumes.

``ScheduleProblem`` (plain arrays, shapes checked; ``ScheduleProblem.tiny`` for hand-built
tests), ``Schedule`` (a plan's decisions per step), the fidelity levels of seed 002 Sec. III,
the energy-budget analysis that says why no plan can exist, and the builder from a scenario
(``swarmsched.problem.build``, imported on use: it pulls in the geometry).
"""
from swarmsched.problem.fidelity import (
           FIDELITIES,
           at_fidelity,
           is_exclusive,
           maximum_model,
)
from swarmsched.problem.infeasibility import (
           idle_reserve_j,
           infeasibility_reason,
           max_energy_trajectory,
)
from swarmsched.problem.problem import (
           ScheduleProblem,
           find_passes,
           link_support,
           overlap_segments,
)
from swarmsched.problem.schedule import Schedule

__all__ = ["ScheduleProblem", "Schedule", "FIDELITIES", "at_fidelity", "is_exclusive", "maximum_model",
           "idle_reserve_j", "infeasibility_reason", "max_energy_trajectory", "find_passes", "link_support",
           "overlap_segments"]
