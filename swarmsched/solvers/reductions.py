"""A solve's options as one frozen value, the one check of what a method honours, and
the reductions that turn a solve into the program that is solved.

A call that solves for another (the steady state of ``sustain``, a kept plan's rest, a
rolling window, a re-plan) passes :class:`SolveOptions` on with :func:`dataclasses.replace`,
so no option is dropped.  A :class:`Reduction` (cvxpy's ``Reduction`` is the model) maps a
problem and options to another solve (:meth:`~Reduction.apply`) and that solve's plan back
(:meth:`~Reduction.invert`): :class:`Sustain`, :class:`SteadyState`, :class:`AtFidelity`.
The program of :func:`apply_chain`'s last problem and options is the one solved and the one
``--export`` writes.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Callable

import numpy as np

from swarmsched.errors import InputError
from swarmsched.judge.status import has_plan
from swarmsched.problem.fidelity import FIDELITIES, at_fidelity
from swarmsched.problem.problem import ScheduleProblem
from swarmsched.problem.schedule import Schedule
from swarmsched.program.families import EXCLUSIVITY, PERPETUAL

__all__ = ["SolveOptions", "check_options", "Reduction", "Sustain", "SteadyState", "AtFidelity", "apply_chain",
           "invert_chain", "steady_state", "sustain_end_energy_j", "OPTIMAL_METHODS", "HEURISTIC_METHODS",
           "FLEET_METHODS", "METHODS"]

OPTIMAL_METHODS = ("lp", "milp", "conic")
HEURISTIC_METHODS = ("greedy", "energy-aware", "rolling")
#: Methods that split the fleet (:mod:`swarmsched.solvers.decompose`).
FLEET_METHODS = ("decompose",)
METHODS = OPTIMAL_METHODS + HEURISTIC_METHODS + FLEET_METHODS
#: Methods whose program is linear (what exclusivity per contact, a pass-loss budget and
#: an exported model need).
_LINEAR = ("lp", "milp")


@dataclass(frozen=True, eq=False)
class SolveOptions:
    """The options of one solve (:func:`check_options` says which method honours which).

    fidelity : maximum | topological | actualized (seed 002 Sec. III)
    perpetual : sustain | cyclic | from-start | off (:data:`~swarmsched.program.families.PERPETUAL`);
        None: the method's own (sustain; off for the heuristics)
    end_energy_j, end_raw_bits, end_downlink_bits : (S,) or scalar [J, bit], the least each
        battery and buffer ends with, on top of the rule
    time_limit_s : budget [s] of the build and the solve (the heuristics run to their end)
    mip_gap : relative MIP gap at which HiGHS stops
    one_mode_per_step : milp: binary duty; start : milp: a plan whose passes are a MIP start
    station_price : (T, G) [Mbit per unit of station time share] off the objective
    backend : highs | cvxpy (LP/MILP); verbose : the solver's log on stdout
    robust_passes : lp/milp: the pass-loss budget G (:mod:`swarmsched.program.robust`)
    exclusivity : step | contact (:data:`~swarmsched.program.families.EXCLUSIVITY`)
    orbits : rolling: the window [orbits]
    iterations, scheduler_address, workers : decompose: priced rounds, Dask scheduler, processes
    export_path : lp/milp: write the program solved (every reduction applied; not when a time
        limit runs out before the build) to this ``.mps`` / ``.lp`` file
    """

    fidelity: str = "topological"
    perpetual: str | None = None
    end_energy_j: Any = None
    time_limit_s: float | None = None
    mip_gap: float = 1e-4
    one_mode_per_step: bool = False
    start: Schedule | None = None
    station_price: Any = None
    backend: str = "highs"
    verbose: bool = False
    robust_passes: int = 0
    end_raw_bits: Any = None
    end_downlink_bits: Any = None
    exclusivity: str = "step"
    orbits: int = 2
    iterations: int = 60
    scheduler_address: str | None = None
    workers: int | None = None
    export_path: str | None = None

    @classmethod
    def of(cls, options: "SolveOptions | None" = None, **changes) -> "SolveOptions":
        """``options`` (default: the defaults) with ``changes``."""
        base = cls() if options is None else options
        return replace(base, **changes) if changes else base

    def rule(self, method: str) -> str:
        """The perpetuity rule ``method`` plans to (``perpetual`` or the method's own)."""
        if self.perpetual is not None:
            return self.perpetual
        return "off" if method in HEURISTIC_METHODS else "sustain"


#: Options only some methods honour: name -> (methods, the command-line option, what it needs).
_ONLY = {
    "exclusivity": (_LINEAR, "--exclusivity", "--method lp or milp (decompose always uses contacts)"),
    "robust_passes": (_LINEAR, "--robust-passes", "--method lp or milp (the budget is a linear program's rows)"),
    "one_mode_per_step": (("milp",), "--one-mode-per-step", "--method milp (binary duty cycles are a MILP)"),
    "export_path": (_LINEAR, "--export", "FILE.mps or FILE.lp with --method lp or milp"),
    "start": (OPTIMAL_METHODS, "start", "an optimal method (lp, milp, conic)"),
    "station_price": (OPTIMAL_METHODS, "station_price", "an optimal method (lp, milp, conic)"),
    "end_energy_j": (OPTIMAL_METHODS + FLEET_METHODS, "end_energy_j", "an optimal or fleet method"),
    "end_raw_bits": (OPTIMAL_METHODS, "end_raw_bits", "an optimal method (lp, milp, conic)"),
    "end_downlink_bits": (OPTIMAL_METHODS, "end_downlink_bits", "an optimal method (lp, milp, conic)"),
    "scheduler_address": (FLEET_METHODS, "--scheduler", "--method decompose"),
    "workers": (FLEET_METHODS, "--workers", "--method decompose"),
}
_DEFAULTS = SolveOptions()


def check_options(method: str | None, options: SolveOptions) -> SolveOptions:
    """``options`` with the rule ``method`` plans to filled in; :class:`InputError` (one line,
    the command line's option named) for a value out of range or an option ``method``
    cannot honour (``method`` None: the values only)."""
    o = options
    if method is not None and method not in METHODS:
        raise InputError.one("--method", "method", method, "one of " + ", ".join(METHODS))
    if o.fidelity not in FIDELITIES:
        raise InputError.one("--fidelity", "fidelity", o.fidelity, "one of " + ", ".join(FIDELITIES))
    if o.perpetual is not None and o.perpetual not in PERPETUAL:
        raise InputError.one("--perpetual", "perpetuity rule", o.perpetual, "one of " + ", ".join(PERPETUAL))
    if o.exclusivity not in EXCLUSIVITY:
        raise InputError.one("--exclusivity", "", o.exclusivity, " or ".join(EXCLUSIVITY))
    if o.backend not in ("highs", "cvxpy"):
        raise InputError.one("backend", "", o.backend, "highs or cvxpy")
    if o.time_limit_s is not None and not (o.time_limit_s > 0 and math.isfinite(o.time_limit_s)):
        raise InputError.one("--time-limit", "time limit", o.time_limit_s, "seconds > 0")
    if not (0 <= o.mip_gap < 1):
        raise InputError.one("--mip-gap", "MIP gap", o.mip_gap, "a fraction in [0, 1)")
    g = o.robust_passes
    if isinstance(g, bool) or not isinstance(g, (int, np.integer)) or g < 0:
        raise InputError.one("--robust-passes", "robust_passes", g, "a whole number of passes >= 0")
    for option, name, value, lo, what in (("--orbits", "orbits", o.orbits, 1, "a whole number of orbits >= 1"),
                                          ("iterations", "iterations", o.iterations, 1, "a whole number of rounds >= 1"),
                                          ("--workers", "workers", o.workers, 0, "a whole number of processes >= 0 (0: serial)")):
        if value is not None and (isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < lo):
            raise InputError.one(option, name, value, what)
    if o.export_path is not None and Path(o.export_path).suffix.lower() not in (".mps", ".lp"):
        raise InputError.one("--export", "model file", o.export_path, _ONLY["export_path"][2])
    if method is None:
        return o
    for name, (methods, option, needs) in _ONLY.items():
        value, default = getattr(o, name), getattr(_DEFAULTS, name)
        given = value is not None if default is None else value != default
        if method not in methods and given:
            raise InputError.one(option, "method", method, needs)
    rule = o.rule(method)
    if method in HEURISTIC_METHODS and rule != "off":
        raise InputError.one("--perpetual", "method", method, f"--perpetual off with --method {method} (a "
                             "heuristic plans to no end condition)")
    return replace(o, perpetual=rule, robust_passes=int(g))


class Reduction:
    """A transformation of a solve (cvxpy's ``Reduction``): :meth:`apply` gives the problem
    and options to solve instead and the data :meth:`invert` needs to map that solve's
    plan back to a plan of the original."""

    def accepts(self, method: str, options: SolveOptions) -> bool:
        return True

    def apply(self, problem: ScheduleProblem, method: str, options: SolveOptions):
        """``(problem', options', inverse data)``."""
        raise NotImplementedError

    def invert(self, schedule: Schedule, inverse) -> Schedule:
        return schedule


class SteadyState(Reduction):
    """The steady state: the ``cyclic`` program with the start energy and buffers decisions,
    every other option kept.  Left out: the plan's end conditions and MIP start (the plan
    from the state's, not the repeating day's) and the pass-loss budget (the repeating day
    is the nominal one: a lost pass leaves its energy unspent)."""

    def apply(self, problem, method, options):
        free = problem.copy(fix_initial_energy=np.zeros(problem.n_sat, bool),
                            fix_initial_buffers=np.zeros(problem.n_sat, bool))
        return free, replace(options, perpetual="cyclic", start=None, end_energy_j=None, end_raw_bits=None,
                             end_downlink_bits=None, robust_passes=0, export_path=None), None


def steady_state(problem: ScheduleProblem, method: str, options: SolveOptions, solve: Callable) -> np.ndarray | None:
    """(S,) [J]: the steady-state level, the start energy of the ``cyclic`` optimum of
    ``method`` under ``options`` (:class:`SteadyState`; None when it has no plan).
    ``solve(problem, method, options) -> Schedule`` solves it."""
    free, opts, _ = SteadyState().apply(problem, method, options)
    cyc = solve(free, method, opts)
    if not has_plan(cyc) or cyc.initial_energy_j is None:
        return None
    return np.asarray(cyc.initial_energy_j, float)


def sustain_end_energy_j(problem: ScheduleProblem, steady_j, end_energy_j=None) -> np.ndarray:
    """(S,) [J] a ``sustain`` plan must end with: the lower of the start energy and the
    steady-state level ``steady_j`` (the start energy where it is None), and at least
    ``end_energy_j`` where given."""
    start = np.asarray(problem.battery_initial_j, float)
    need = start if steady_j is None else np.minimum(start, np.asarray(steady_j, float))
    if end_energy_j is not None:
        need = np.maximum(need, np.broadcast_to(np.asarray(end_energy_j, float), need.shape))
    return np.minimum(need, problem.battery_capacity_j)


@dataclass(frozen=True)
class Sustain(Reduction):
    """``sustain``: the steady state (:func:`steady_state`, the same options, at most half of
    a time limit), then the plan from the spacecraft's state with the rule ``off`` and the
    end bound :func:`sustain_end_energy_j`; the plan comes back stamped ``sustain`` with
    ``info["steady_state_energy_j"]``.  The maximum model's battery is sized never to
    bind, so its steady state is any start: there the rule is Eq. 12's, ``from-start``."""

    solve: Callable

    def accepts(self, method, options):
        return options.perpetual == "sustain"

    def apply(self, problem, method, options):
        if options.fidelity == "maximum":
            return problem, replace(options, perpetual="from-start"), None
        t0, limit = time.perf_counter(), options.time_limit_s
        steady = steady_state(problem, method, replace(options, time_limit_s=None if limit is None else 0.5 * limit),
                              self.solve)
        end = sustain_end_energy_j(at_fidelity(problem, options.fidelity), steady, options.end_energy_j)
        left = None if limit is None else max(float(limit) - (time.perf_counter() - t0), 1e-3)
        return problem, replace(options, perpetual="off", end_energy_j=end, time_limit_s=left), {"steady": steady}

    def invert(self, schedule, inverse):
        if inverse is not None:
            steady = inverse["steady"]
            schedule.perpetual = "sustain"
            schedule.info["steady_state_energy_j"] = None if steady is None else [float(v) for v in steady]
        return schedule


class AtFidelity(Reduction):
    """The problem at ``options.fidelity`` (:func:`swarmsched.problem.fidelity.at_fidelity`),
    the end energy held to its battery's capacity."""

    def apply(self, problem, method, options):
        p = at_fidelity(problem, options.fidelity)
        end = options.end_energy_j
        if end is not None:
            end = np.minimum(np.broadcast_to(np.asarray(end, float), (p.n_sat,)), p.battery_capacity_j)
        return p, replace(options, end_energy_j=end), None


def apply_chain(problem: ScheduleProblem, method: str, options: SolveOptions, solve: Callable):
    """``(problem', options', inverse)``: :class:`Sustain` (with ``solve`` for its steady
    state) and :class:`AtFidelity` applied where they accept ``options``; ``options'`` is
    never ``sustain``.  ``inverse`` is what :func:`invert_chain` takes."""
    inverse = []
    for r in (Sustain(solve), AtFidelity()):
        if r.accepts(method, options):
            problem, options, data = r.apply(problem, method, options)
            inverse.append((r, data))
    return problem, options, inverse


def invert_chain(schedule: Schedule, inverse) -> Schedule:
    """The plan of the original solve from the plan of the reduced one."""
    for r, data in reversed(inverse):
        schedule = r.invert(schedule, data)
    return schedule
