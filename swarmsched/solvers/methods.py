"""``solve``: the one entry point for every planning method.

* optimal: ``lp`` (the relaxation), ``milp``, ``conic`` (:mod:`swarmsched.solvers.optimal`);
* heuristics: ``greedy`` (seed 002 Sec. IV-A), ``energy-aware``
  (:mod:`swarmsched.heuristics`), ``rolling`` (:mod:`swarmsched.solvers.rolling`);
* fleet: ``decompose`` (:mod:`swarmsched.solvers.decompose`).

The options travel as one :class:`~swarmsched.solvers.reductions.SolveOptions`, built from
the keywords once, here, and checked against the method
(:func:`~swarmsched.solvers.reductions.check_options`: what the command line refuses,
``solve`` refuses, with the same message).
"""
from __future__ import annotations

from swarmsched.heuristics.energy_aware import energy_aware
from swarmsched.heuristics.greedy import Greedy
from swarmsched.problem.fidelity import at_fidelity
from swarmsched.problem.infeasibility import infeasibility_reason
from swarmsched.problem.problem import ScheduleProblem
from swarmsched.problem.schedule import Schedule
from swarmsched.solvers.decompose import decompose
from swarmsched.solvers.optimal import PERPETUAL, solve_optimal
from swarmsched.solvers.reductions import (
    FLEET_METHODS,
    HEURISTIC_METHODS,
    METHODS,
    OPTIMAL_METHODS,
    SolveOptions,
    check_options,
)
from swarmsched.solvers.rolling import rolling_horizon

__all__ = ["solve", "METHODS", "OPTIMAL_METHODS", "HEURISTIC_METHODS", "FLEET_METHODS", "PERPETUAL", "SolveOptions"]


def solve(problem: ScheduleProblem, method: str = "milp", options: SolveOptions | None = None, **keywords) -> Schedule:
    """Plan ``problem`` with ``method`` (:data:`METHODS`).

    Parameters
    ----------
    options : :class:`~swarmsched.solvers.reductions.SolveOptions` (default: the defaults)
    keywords : fields of :class:`~swarmsched.solvers.reductions.SolveOptions` that change
        ``options``: ``fidelity``, ``perpetual`` (default: ``sustain`` for the optimal
        and fleet methods, ``off`` for the heuristics), ``end_energy_j``,
        ``time_limit_s``, ``mip_gap``, ``robust_passes``, ``exclusivity``, ``orbits``, ...

    Raises :class:`~swarmsched.errors.InputError` for an option the method cannot honour.
    Returns a :class:`Schedule`; infeasible problems come back with
    ``status == "infeasible"`` and a ``reason``, never an exception.
    """
    if method not in METHODS:
        raise ValueError(f"method: got {method!r}; expected one of {', '.join(METHODS)}")
    opts = check_options(method, SolveOptions.of(options, **keywords))
    if method == "greedy":
        return Greedy(problem, opts.fidelity).run()
    if method == "energy-aware":
        return energy_aware(problem, fidelity=opts.fidelity)
    if method == "rolling":
        return rolling_horizon(problem, opts)
    if method in FLEET_METHODS:
        return _decompose(problem, opts)
    return solve_optimal(problem, method, opts)


def _decompose(problem: ScheduleProblem, o: SolveOptions) -> Schedule:
    """``decompose``: the energy budget check first, then :func:`swarmsched.solvers.decompose.decompose`."""
    perpetual = o.perpetual
    p = at_fidelity(problem, o.fidelity)   # sustain ends at most at the start energy: "off" is its energy check
    reason = infeasibility_reason(p, o.end_energy_j, perpetual="off" if perpetual == "sustain" else perpetual)
    if reason is not None:
        return Schedule.idle(p, "decompose", "infeasible", reason=reason, fidelity=o.fidelity, perpetual=perpetual)
    return decompose(problem, fidelity=o.fidelity, perpetual=perpetual, end_energy_j=o.end_energy_j,
                     time_limit_s=o.time_limit_s, mip_gap=max(o.mip_gap, 1e-4), iterations=o.iterations,
                     scheduler_address=o.scheduler_address, workers=o.workers, verbose=o.verbose)
