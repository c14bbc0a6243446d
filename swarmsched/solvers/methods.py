"""``solve``: the one entry point for every planning method.

* optimal: ``lp`` (the relaxation), ``milp``, ``conic`` (:mod:`swarmsched.solvers.optimal`);
* heuristics: ``greedy`` (seed 002 Sec. IV-A), ``energy-aware``
  (:mod:`swarmsched.heuristics`), ``rolling`` (:mod:`swarmsched.solvers.rolling`);
* fleet: ``decompose`` (:mod:`swarmsched.solvers.decompose`).
"""
from __future__ import annotations

from swarmsched.heuristics.energy_aware import energy_aware
from swarmsched.heuristics.greedy import Greedy
from swarmsched.problem.fidelity import at_fidelity
from swarmsched.problem.infeasibility import infeasibility_reason
from swarmsched.problem.problem import ScheduleProblem
from swarmsched.problem.schedule import Schedule
from swarmsched.solvers.decompose import decompose
from swarmsched.solvers.optimal import (
    OPTIMAL_METHODS,
    PERPETUAL,
    perpetual_rule,
    solve_optimal,
)
from swarmsched.solvers.rolling import rolling_horizon

__all__ = ["solve", "METHODS", "OPTIMAL_METHODS", "HEURISTIC_METHODS", "FLEET_METHODS", "PERPETUAL"]

HEURISTIC_METHODS = ("greedy", "energy-aware", "rolling")
#: Options only the optimal methods take (the others ignore them).
OPTIMAL_OPTIONS = ("one_mode_per_step", "start", "station_price", "backend", "verbose", "robust_passes",
                   "end_raw_bits", "end_downlink_bits", "exclusivity")
#: Methods that split the fleet (:mod:`swarmsched.solvers.decompose`).
FLEET_METHODS = ("decompose",)
METHODS = OPTIMAL_METHODS + HEURISTIC_METHODS + FLEET_METHODS


def solve(problem: ScheduleProblem, method: str = "milp", *, fidelity: str = "topological",
          perpetual: str = "sustain", end_energy_j=None, time_limit_s: float | None = None,
          mip_gap: float = 1e-4, orbits: int = 2, **options) -> Schedule:
    """Plan ``problem`` with ``method`` (:data:`METHODS`).

    Parameters
    ----------
    fidelity : maximum | topological | actualized (seed 002 Sec. III)
    perpetual : sustain (start where the spacecraft is, end with at least the lower of
        the start energy and the steady-state level) | cyclic (the steady state) |
        from-start | off (seed 002 Eq. 12; :data:`swarmsched.solvers.program.PERPETUAL`)
    end_energy_j : (S,) or scalar [J], energy each battery must end with, on top of
        the perpetuity rule
    time_limit_s : wall-clock budget [s]
    mip_gap : relative MIP gap at which HiGHS stops
    orbits : rolling only: the window, in orbits
    options : of the optimal methods (``one_mode_per_step``, ``start``, ``station_price``, ``robust_passes``,
        ``backend``, ``verbose``; :func:`~swarmsched.solvers.optimal.solve_optimal`) and of
        ``decompose`` (``scheduler_address``, ``workers``, ``iterations``)

    Returns a :class:`Schedule`; infeasible problems come back with
    ``status == "infeasible"`` and a ``reason``, never an exception.
    """
    if method not in METHODS:
        raise ValueError(f"method: got {method!r}; expected one of {', '.join(METHODS)}")
    perpetual = perpetual_rule(perpetual)
    if method == "greedy":
        return Greedy(problem, fidelity).run()
    if method == "energy-aware":
        return energy_aware(problem, fidelity=fidelity)
    if method == "rolling":
        return rolling_horizon(problem, fidelity=fidelity, orbits=orbits, mip_gap=mip_gap)
    if method in FLEET_METHODS:
        fleet = {k: v for k, v in options.items() if k not in OPTIMAL_OPTIONS}
        return _decompose(problem, fidelity, perpetual, end_energy_j, time_limit_s, mip_gap, fleet)
    return solve_optimal(problem, method, fidelity=fidelity, perpetual=perpetual, end_energy_j=end_energy_j,
                         time_limit_s=time_limit_s, mip_gap=mip_gap, **options)


def _decompose(problem, fidelity, perpetual, end_energy_j, time_limit_s, mip_gap, options) -> Schedule:
    """``decompose``: the energy budget check first, then :func:`swarmsched.solvers.decompose.decompose`."""
    p = at_fidelity(problem, fidelity)   # sustain ends at most at the start energy: "off" is its energy check
    reason = infeasibility_reason(p, end_energy_j, perpetual="off" if perpetual == "sustain" else perpetual)
    if reason is not None:
        return Schedule.idle(p, "decompose", "infeasible", reason=reason, fidelity=fidelity, perpetual=perpetual)
    return decompose(problem, fidelity=fidelity, perpetual=perpetual, end_energy_j=end_energy_j,
                     time_limit_s=time_limit_s, mip_gap=max(mip_gap, 1e-4), **options)
