"""swarmsched: plan the operations of small satellites.

Geometry (orbits, Sun, shadow, beta, access) is precomputed once; attitude
profiles turn it into solar power per operational mode; a linear, mixed-integer
or conic program then picks mode duty cycles and downlink rates, and an
independent simulator replays every plan.

The pipeline in five names::

    scenario = load_scenario("instances/rax-1day.yaml")
    geometry = compute_geometry(scenario)
    problem = build_problem(scenario, geometry, fidelity="topological")
    schedule = solve(problem, "milp")
    trace = simulate(problem, schedule)      # every reported figure comes from here

The heavy modules (cvxpy, skyfield) are imported on first use, so ``import
swarmsched`` and the command line start fast.
"""
from importlib import import_module

from swarmsched.errors import InputError, Problem

__version__ = "0.1.0"

#: public name -> module that defines it (imported lazily, PEP 562)
_LAZY = {
    "load_scenario": "swarmsched.scenario",
    "load_model": "swarmsched.scenario",
    "compute_geometry": "swarmsched.geometry",
    "build_problem": "swarmsched.plan.build",
    "ScheduleProblem": "swarmsched.plan",
    "Schedule": "swarmsched.plan",
    "Trace": "swarmsched.plan",
    "solve": "swarmsched.plan",
    "simulate": "swarmsched.plan",
    "cmax_bits": "swarmsched.plan",
}

__all__ = ["InputError", "Problem", "__version__", *_LAZY]


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'swarmsched' has no attribute {name!r}")
