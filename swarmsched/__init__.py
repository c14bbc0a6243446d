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

``build`` returns the problem with what the reports need (geometry, UTC times, notes);
``write_plan_products`` writes the operator's commands, the pass calendar and the HTML
report of a plan.  The walkthrough notebooks use only the names of ``__all__``.

The heavy modules (cvxpy, skyfield) are imported on first use, so ``import
swarmsched`` and the command line start fast.
"""
from importlib import import_module

from swarmsched.errors import InputError, Problem

__version__ = "0.1.0"

#: public name -> module that defines it (imported lazily, PEP 562)
_LAZY = {
    # the pipeline
    "load_scenario": "swarmsched.scenario",
    "load_model": "swarmsched.scenario",
    "compute_geometry": "swarmsched.geometry",
    "build_problem": "swarmsched.problem.build",
    "build": "swarmsched.problem.build",
    "BuiltProblem": "swarmsched.problem.build",
    "ScheduleProblem": "swarmsched.problem",
    "Schedule": "swarmsched.problem",
    "Trace": "swarmsched.judge",
    "solve": "swarmsched.solvers",
    "SolveOptions": "swarmsched.solvers",
    "simulate": "swarmsched.judge",
    "cmax_bits": "swarmsched.solvers",
    "implied_net_power_w": "swarmsched.solvers",
    # geometry and power
    "beta_history": "swarmsched.geometry.history",
    "beta_period_days": "swarmsched.geometry.beta",
    "mode_loads": "swarmsched.power.loads",
    "orbit_average_load_w": "swarmsched.power.loads",
    "profile_power_w": "swarmsched.power.generation",
    "circular_orbit": "swarmsched.power.orbit",
    "SolarArray": "swarmsched.power.solar",
    "make_panel": "swarmsched.power.solar",
    "attitude": "swarmsched.power.attitude",
    "body_frame_from": "swarmsched.power.attitude",
    "BudgetSettings": "swarmsched.power.budget",
    "budget": "swarmsched.power.budget",
    "timelines_from_model": "swarmsched.power.timelines",
    # plan products
    "summary": "swarmsched.report.tables",
    "pass_rows": "swarmsched.report.tables",
    "timeline_rows": "swarmsched.report.tables",
    "command_rows": "swarmsched.report.commands",
    "write_plan_products": "swarmsched.report.products",
    # trade studies
    "apply_overrides": "swarmsched.uncertainty.overrides",
    "load_overridden": "swarmsched.uncertainty.overrides",
    "read_docs": "swarmsched.uncertainty.overrides",
    "evaluate_case": "swarmsched.uncertainty.sweep",
    "run_sweep": "swarmsched.uncertainty.sweep",
    "run_montecarlo": "swarmsched.uncertainty.montecarlo",
    "pass_efficiency_builder": "swarmsched.uncertainty.montecarlo",
    "trace_metrics": "swarmsched.uncertainty.montecarlo",
    "solve_unknown_level": "swarmsched.uncertainty",
    # ground-network design
    "load_network": "swarmsched.network.design",
    "select_network": "swarmsched.network.select",
    "NetworkOptions": "swarmsched.network.select",
    "pareto_front": "swarmsched.network.design",
}

__all__ = ["InputError", "Problem", "__version__", *_LAZY]


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'swarmsched' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
