"""Network design end to end: the scenario with every candidate, the selection, the
scenario of the chosen network (the flown plan's), a plan's cost, the cost-vs-data front.

The flown plan is an ordinary plan of the scenario with the chosen stations
(:func:`network_scenario` writes it, self-contained); every figure of it comes from the
replay.  The points of the front are plans of the problem with the unchosen candidates shut
(:func:`shut_others`: their visibility zeroed, nothing else changed), judged by the step
replay.
"""
from __future__ import annotations

import copy
import os
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import yaml

from swarmsched.errors import InputError
from swarmsched.network.catalogue import Candidate, load_catalogue
from swarmsched.network.costs import Costs, load_costs, period_factors
from swarmsched.network.select import COST_ITEMS, NetworkOptions, Selection, select_network, shut_others, station_candidates
from swarmsched.ops.inputs import load_plan_scenario
from swarmsched.problem.build import build
from swarmsched.problem.problem import ScheduleProblem, find_passes, link_support
from swarmsched.scenario.yamlio import read_yaml
from swarmsched.solvers.compare import plan

__all__ = ["NetworkInputs", "load_network", "build_all", "network_scenario", "shut_others", "plan_cost",
           "longest_gap_s", "pareto_front", "flown_on_problem", "check_pareto", "PARETO_MAX"]

#: Most points of a cost-vs-data front: each is a selection MILP and a plan with its replay
#: (tens of seconds on a day's problem), and a front of a few candidates has few distinct
#: networks; 50 points already resolve any step of the front a catalogue can give.
PARETO_MAX = 50


@dataclass
class NetworkInputs:
    """The scenario (its stations owned), the candidates and their costs."""

    scenario_path: str
    scenario: object
    candidates: list
    costs: Costs

    @property
    def all_in(self):
        """The scenario with every candidate's antennas added after its own stations."""
        extra = [st for c in self.candidates for st in c.antenna_stations()]
        return self.scenario.model_copy(update={"ground_stations": list(self.scenario.ground_stations) + extra})


def load_network(scenario_path: str, catalogue_path: str, costs_path: str, *, horizon_s: float | None = None) -> NetworkInputs:
    """Load and check the three inputs (InputError, one line each, before any work)."""
    sc = load_plan_scenario(scenario_path, horizon_s=horizon_s)
    cands = load_catalogue(catalogue_path, sc)
    return NetworkInputs(scenario_path=str(scenario_path), scenario=sc, candidates=cands,
                         costs=load_costs(costs_path, cands))


def build_all(inputs: NetworkInputs, *, fidelity: str = "topological", step_s: float | None = None):
    """The :class:`~swarmsched.problem.build.BuiltProblem` with every station."""
    return build(inputs.all_in, fidelity=fidelity, step_s=step_s)


def network_scenario(inputs: NetworkInputs, chosen: list[str], *, duration_s: float, step_s: float) -> str:
    """The YAML text of the scenario with the chosen candidates' antennas added to its own
    stations, its horizon and step those planned with, and every file it names (models,
    element sets, stations CSV) absolute, so that it loads from any folder."""
    raw, _ = read_yaml(inputs.scenario_path)     # it loaded once already: no problems left to report
    doc = copy.deepcopy(raw)
    base = Path(inputs.scenario_path).resolve().parent
    absolute = lambda v: os.path.normpath(str(base / v))
    if isinstance(doc.get("ground_stations_file"), str):
        doc["ground_stations_file"] = absolute(doc["ground_stations_file"])
    for entry in doc.get("spacecraft") or []:
        entry["model"] = absolute(entry["model"])
        orbit = entry.get("orbit") or {}
        for key in ("tle_file", "omm_file"):
            if isinstance(orbit.get(key), str):
                orbit[key] = absolute(orbit[key])
    keep = set(chosen)
    added = [st.model_dump(mode="json", exclude_none=True, exclude_defaults=True)
             for c in inputs.candidates if c.name in keep for st in c.antenna_stations()]
    doc["ground_stations"] = list(doc.get("ground_stations") or []) + added
    doc["duration_s"] = float(duration_s)
    doc["step_s"] = float(step_s)
    doc["start_utc"] = inputs.scenario.start_utc.isoformat().replace("+00:00", "Z")
    return yaml.safe_dump(doc, sort_keys=False, allow_unicode=True)


def plan_cost(problem: ScheduleProblem, candidates: list[Candidate], costs: Costs, chosen, schedule,
              period_s: float) -> dict:
    """``{"cost_usd", "cost_breakdown_usd": {item: USD}}`` of a network and a plan flown through
    it over ``period_s``: one-off fees once, monthly x period / 30 d, a licence for every
    satellite that sends through a station, pass and minute fees as the plan uses them,
    x period / horizon."""
    cand_of = station_candidates(problem.station_names, candidates)
    idx = [i for i, c in enumerate(candidates) if c.name in set(chosen)]
    months, usage = period_factors(period_s, problem.horizon_s)
    out = {k: 0.0 for k in COST_ITEMS}
    for name in dict.fromkeys(candidates[i].provider for i in idx):
        out["integration_usd"] += costs.integration_usd.get(name, 0.0)
    tx = np.asarray(schedule.tx_time, float)                        # (S, T, G, K) share of a step
    bits = np.asarray(schedule.bits, float)
    passes = find_passes(link_support(problem).any(axis=3).astype(float))
    for i in idx:
        fee = costs.fees[i]
        cols = np.flatnonzero(cand_of == i)
        out["setup_usd"] += fee["setup_usd"]
        out["monthly_usd"] += fee["monthly_usd"] * months
        out["per_satellite_usd"] += fee["per_satellite_usd"] * int(np.sum(bits[:, :, cols, :].sum(axis=(1, 2, 3)) > 0))
        out["per_minute_usd"] += fee["per_minute_usd"] * usage * float(tx[:, :, cols, :].sum()) * problem.step_s / 60.0
        used = sum(1 for j in range(len(passes)) if passes.station[j] in cols
                   and bits[passes.satellite[j], passes.start[j]:passes.stop[j], passes.station[j], :].sum() > 0)
        out["per_pass_usd"] += fee["per_pass_usd"] * usage * used
    return {"cost_usd": float(sum(out.values())), "cost_breakdown_usd": out}


def longest_gap_s(problem: ScheduleProblem) -> dict:
    """satellite -> the longest time [s] with no station in view that can receive it (whole
    steps; the horizon's edges count), as the selection's ``min-gap`` counts it."""
    cover = link_support(problem).any(axis=(2, 3))                 # (S, T)
    out = {}
    for s, name in enumerate(problem.satellite_names):
        run = best = 0
        for c in cover[s]:
            run = 0 if c else run + 1
            best = max(best, run)
        out[name] = float(best * problem.step_s)
    return out


def flown_on_problem(problem: ScheduleProblem, inputs: NetworkInputs, chosen, opts: NetworkOptions):
    """``(schedule, trace)``: the plan of the problem with only the chosen candidates open
    (an ordinary MILP plan, judged by the step replay)."""
    return plan(shut_others(problem, inputs.candidates, chosen), "milp", fidelity=opts.fidelity,
                perpetual=opts.perpetual, mip_gap=opts.mip_gap, time_limit_s=opts.time_limit_s)


def _point(problem, inputs, opts, sel: Selection, budget) -> dict:
    sched, trace = flown_on_problem(problem, inputs, sel.chosen, opts)
    cost = plan_cost(problem, inputs.candidates, inputs.costs, sel.chosen, sched, opts.period_s)
    return {"budget_usd": _usd(budget), "status": sel.status, "plan_status": sched.status, "chosen": sel.chosen,
            "providers": sel.providers, "cost_usd": _usd(cost["cost_usd"]), "downlinked_bits": _bits(trace.downlinked_bits),
            "bound_bits": _bits(sel.bound_bits), "mip_gap": _gap3(sel.mip_gap), "seconds": round(sel.seconds, 3)}


def pareto_front(problem: ScheduleProblem, inputs: NetworkInputs, opts: NetworkOptions, n: int) -> list[dict]:
    """``n`` max-data networks at budgets evenly spaced from the cheapest network (the
    min-cost one, meeting ``opts.min_data_bits`` if given) to the all-in one (every
    candidate the orbit sees), each with its plan's replayed data and cost.  ``n`` in
    2..:data:`PARETO_MAX` (InputError otherwise)."""
    check_pareto(n)
    cheapest = select_network(problem, inputs.candidates, inputs.costs, replace(opts, objective="min-cost", budget_usd=None))
    lo = cheapest.planned_cost_usd or 0.0
    seen = [c.name for c in inputs.candidates
            if np.any(link_support(problem)[:, :, station_candidates(problem.station_names, inputs.candidates) ==
                                              inputs.candidates.index(c)])]
    hi_plan, _ = flown_on_problem(problem, inputs, seen, opts)
    hi = plan_cost(problem, inputs.candidates, inputs.costs, seen, hi_plan, opts.period_s)["cost_usd"]
    points = []
    for budget in np.linspace(lo, max(hi, lo), n):
        sel = select_network(problem, inputs.candidates, inputs.costs,
                             replace(opts, objective="max-data", budget_usd=float(budget) * (1 + 1e-9) + 1e-6))
        usable = sel.status in ("optimal", "time_limit", "interrupted") and (sel.planned_cost_usd is not None or sel.fallback)
        points.append(_point(problem, inputs, opts, sel, float(budget)) if usable else
                      {"budget_usd": _usd(budget), "status": sel.status, "reason": sel.reason})
    return points


def check_pareto(n) -> int:
    """``n`` if it is a usable number of front points, else InputError (one line)."""
    if isinstance(n, bool) or not isinstance(n, int) or not 2 <= n <= PARETO_MAX:
        raise InputError.one("--pareto", "points", n, f"a whole number from 2 to {PARETO_MAX}")
    return n


def _usd(x) -> float | None:
    return None if x is None else round(float(x), 2)


def _bits(x) -> float | None:
    return None if x is None else float(round(float(x)))


def _gap3(x) -> float | None:
    return None if x is None else float(f"{x:.3g}")


def network_document(inputs: NetworkInputs, sel: Selection, cost: dict, summ: dict, opts: NetworkOptions,
                     problem: ScheduleProblem) -> dict:
    """``network.json``: the chosen network, its cost over the period with the breakdown, the
    flown plan's replayed data, the selection's bound and gap (USD to the cent, bits whole)."""
    _, usage = period_factors(opts.period_s, problem.horizon_s)
    return {
        "instance": inputs.scenario_path, "objective": opts.objective, "status": sel.status,
        "plan_status": summ["status"], "owned": [st.name for st in inputs.scenario.ground_stations],
        "chosen": list(sel.chosen), "providers": list(sel.providers),
        "cost_usd": _usd(cost["cost_usd"]),
        "cost_breakdown_usd": {k: _usd(v) for k, v in cost["cost_breakdown_usd"].items()},
        "budget_usd": _usd(opts.budget_usd), "min_data_bits": _bits(opts.min_data_bits),
        "period_s": float(opts.period_s), "horizon_s": float(problem.horizon_s),
        "downlinked_bits": _bits(summ["downlinked_bits"]), "judge": summ["judge"],
        "downlinked_bits_per_period": _bits(summ["downlinked_bits"] * usage),
        "bound": sel.bound if sel.bound is None else round(float(sel.bound), 6),
        "bound_bits": _bits(sel.bound_bits), "mip_gap": _gap3(sel.mip_gap),
        "selection_seconds": round(sel.seconds, 3), "n_binaries": sel.n_binaries,
        "planned_cost_usd": _usd(sel.planned_cost_usd),
        "reason": sel.reason if sel.status != "optimal" else "",
        "longest_gap_s": longest_gap_s(shut_others(problem, inputs.candidates, sel.chosen)),
        "notes": [f"cost over {opts.period_s / 86400:g} d: one-off fees once, monthly fees x period / 30 d, pass and "
                  f"minute fees as the plan uses them over the {problem.horizon_s / 3600:g} h horizon x "
                  f"{usage:.4g} (period / horizon)",
                  "downlinked_bits: the flown plan's replay over the horizon; bound_bits: the selection MILP's bound "
                  "on the same plan model (max-data)"],
    }
