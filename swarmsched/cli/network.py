"""``swarmsched network``: which ground stations to contract.  A thin layer over
:mod:`swarmsched.network` (the selection), the ordinary plan and its products
(``solve``'s code path) and :mod:`swarmsched.report.network` (the front)."""
from __future__ import annotations

import math
import sys
import tempfile
from pathlib import Path
from typing import Optional

import typer

from swarmsched.cli.app import app, hold_output, phase
from swarmsched.cli.solve import (
    DURATION_HELP,
    _assumed,
    _console,
    _exit_for,
    _fine,
    _load_day,
    _write_outputs,
    parse_duration,
)
from swarmsched.errors import InputError
from swarmsched.files import check_output_dir, write_atomic
from swarmsched.jsonout import dumps

#: The end rules a network design takes: the selection and the flown plan keep the same one.
NETWORK_PERPETUAL = ("from-start", "cyclic", "off")


def _check(objective, budget, min_data, period, pareto, time_limit, mip_gap, perpetual, step) -> float:
    from swarmsched.network.design import check_pareto
    from swarmsched.network.select import OBJECTIVES
    if objective not in OBJECTIVES:
        raise InputError.one("--objective", "objective", objective, "one of " + ", ".join(OBJECTIVES))
    if perpetual not in NETWORK_PERPETUAL:
        raise InputError.one("--perpetual", "perpetuity rule", perpetual, "one of " + ", ".join(NETWORK_PERPETUAL))
    for option, value, what in (("--budget", budget, "USD >= 0"), ("--min-data", min_data, "Mbit > 0"),
                                ("--time-limit", time_limit, "seconds > 0"), ("--step", step, "seconds > 0")):
        if value is not None and not (math.isfinite(value) and (value >= 0 if option == "--budget" else value > 0)):
            raise InputError.one(option, "", value, what)
    if mip_gap is not None and not 0 <= mip_gap < 1:
        raise InputError.one("--mip-gap", "MIP gap", mip_gap, "a fraction in [0, 1)")
    if pareto is not None:
        check_pareto(pareto)
    if objective == "min-cost" and min_data is None:
        raise InputError.one("--min-data", "", None, "the data the cheapest network must bring down (--objective min-cost)")
    return parse_duration(period, "--period")


def _print(doc: dict, out) -> None:
    from rich.markup import escape

    from swarmsched.report.console import fitted_table
    con = _console()
    rows = [[k.replace("_usd", ""), f"{v:,.2f}"] for k, v in doc["cost_breakdown_usd"].items()]
    t = fitted_table(f"network ({doc['objective']}) -> {doc['status']}; plan {doc['plan_status']}",
                     ["cost item", "USD over the period"], rows + [["total", f"{doc['cost_usd']:,.2f}"]])
    con.print(t)
    con.print(escape(f"owned: {', '.join(doc['owned']) or 'none'}; chosen: {', '.join(doc['chosen']) or 'none'}"
                     f" (providers {', '.join(doc['providers']) or 'none'})"))
    bound = doc["bound_bits"]
    con.print(escape(f"downlinked ({doc['judge']} replay): {doc['downlinked_bits'] / 1e6:.3f} Mbit over the horizon"
                     + (f"; selection bound {bound / 1e6:.3f} Mbit" if bound is not None else
                        (f"; selection bound {doc['bound']:.6g}" if doc["bound"] is not None else ""))
                     + (f"; MIP gap {doc['mip_gap']:.2e}" if doc["mip_gap"] is not None else "")
                     + f"; selection {doc['selection_seconds']:.2f} s"))
    for sat, gap in doc["longest_gap_s"].items():
        con.print(escape(f"{sat}: longest time without a station in view {gap / 3600:.2f} h"))
    for note in doc["notes"]:
        con.print(escape(f"note: {note}"))
    if doc.get("reason"):
        con.print(escape(f"selection: {doc['status']}: {doc['reason']}"))
    for pt in doc.get("pareto") or []:
        con.print(escape(f"pareto: budget {pt['budget_usd']:,.2f} USD -> " + (
            f"{pt['cost_usd']:,.2f} USD, {pt['downlinked_bits'] / 1e6:.3f} Mbit ({', '.join(pt['chosen']) or 'owned only'})"
            if "cost_usd" in pt else f"{pt['status']}: {pt.get('reason', '')}")))
    if out is not None:
        con.print(escape(f"written: {out}/ (network.json, network-scenario.yaml, plan/"
                         + (", network-pareto.csv, network-pareto.png" if doc.get("pareto") else "") + ")"))


@app.command()
def network(
    instance: str = typer.Argument(..., help="scenario file (instances/*.yaml): its own stations are owned"),
    catalogue: str = typer.Option(..., "--catalogue", help="candidate stations: GeoJSON Points (gsopt's station lists as they are) or a stations CSV"),
    costs: str = typer.Option(..., "--costs", help="COSTS.yaml: provider integration, station set-up / monthly / per-satellite / per-pass / per-minute fees, caps, required stations"),
    budget: Optional[float] = typer.Option(None, "--budget", help="most the network may cost over --period [USD]"),
    objective: str = typer.Option("max-data", "--objective", help="max-data (default, within --budget) | min-cost (meeting --min-data) | min-gap (the longest time without a contact)"),
    min_data: Optional[float] = typer.Option(None, "--min-data", help="least data brought down over --period [Mbit] (the horizon's plan, scaled)"),
    period: str = typer.Option("30d", "--period", help=f"contract period costs and data are counted over: {DURATION_HELP} (default 30d)"),
    pareto: Optional[int] = typer.Option(None, "--pareto", help="also a cost-vs-data front of N budgets from the cheapest to the all-in network [count]"),
    time_limit: Optional[float] = typer.Option(None, "--time-limit", help="time limit of each MILP (selection and plan) [s]"),
    mip_gap: Optional[float] = typer.Option(None, "--mip-gap", help="relative MIP gap [fraction], in [0, 1) (default 1e-4)"),
    fidelity: str = typer.Option("topological", "--fidelity", help="topological | actualized (station exclusivity, link efficiency)"),
    perpetual: str = typer.Option("from-start", "--perpetual", help="from-start (default: end with the start energy) | cyclic | off; the selection and the flown plan keep the same rule"),
    horizon: Optional[str] = typer.Option(None, "--horizon", help="horizon: 6h, 1d, 7d (default: the scenario's)"),
    step: Optional[float] = typer.Option(None, "--step", help="step [s] (default: the scenario's)"),
    judge: str = typer.Option("auto", "--judge", help="replay that judges the flown plan: auto | step | fine"),
    out: Optional[str] = typer.Option(None, "--out", help="folder for network.json, network-scenario.yaml, plan/ (solve's folder), network-pareto.csv / .png"),
    force: bool = typer.Option(False, "--force", help="replace an --out folder that already holds files"),
    as_json: bool = typer.Option(False, "--json", help="print network.json (chosen, providers, cost_usd and its breakdown, downlinked_bits, bound_bits, mip_gap, pareto)"),
) -> None:
    """Choose the ground stations and providers to contract, on the energy and data model of
    the plan, and fly the plan through the chosen network; every figure comes from the replay."""
    from dataclasses import replace

    from swarmsched.network.design import (
        build_all,
        load_network,
        network_document,
        network_scenario,
        pareto_front,
        plan_cost,
    )
    from swarmsched.network.select import NetworkOptions, select_network
    from swarmsched.ops.day import plan_day
    from swarmsched.report.tables import summary
    period_s = _check(objective, budget, min_data, period, pareto, time_limit, mip_gap, perpetual, step)
    if judge not in ("auto", "step", "fine"):
        raise InputError.one("--judge", "judge", judge, "auto, step or fine")
    if out is not None:
        hold_output("--out", out)
        check_output_dir("--out", out, force)
    opts = NetworkOptions(objective=objective, budget_usd=budget, min_data_bits=None if min_data is None else min_data * 1e6,
                          period_s=period_s, fidelity=fidelity, perpetual=perpetual, time_limit_s=time_limit,
                          **({"mip_gap": mip_gap} if mip_gap is not None else {}))
    with phase("geometry, power and links of every station, owned and candidate"):
        inputs = load_network(instance, catalogue, costs, horizon_s=parse_duration(horizon) if horizon else None)
        built_all = build_all(inputs, fidelity=fidelity, step_s=step)
    with phase("the selection MILP"):
        sel = select_network(built_all.problem, inputs.candidates, inputs.costs, opts)
    if sel.status not in ("optimal", "time_limit", "interrupted") or (sel.planned_cost_usd is None and not sel.fallback):
        print(f"status {sel.status}: {sel.reason}", file=sys.stderr)
        raise typer.Exit(code=1)
    text = network_scenario(inputs, sel.chosen, duration_s=built_all.problem.horizon_s, step_s=built_all.problem.step_s)
    with tempfile.TemporaryDirectory(prefix="swarmsched-network-") as tmp:
        scen = Path(out) / "network-scenario.yaml" if out is not None else Path(tmp) / "network-scenario.yaml"
        if out is not None:
            Path(out).mkdir(parents=True, exist_ok=True)
        write_atomic(scen, text)
        with phase("the plan flown through the chosen network: build, solve and replay"):
            day = _load_day(str(scen), None, None, None, fidelity)
            schedule, trace = plan_day(day, "milp", fidelity=fidelity, perpetual=perpetual, time_limit_s=time_limit,
                                       **({"mip_gap": mip_gap} if mip_gap is not None else {}))
            fine = _fine(day.built, schedule, judge)
            summ = _assumed(summary(str(scen), day.built, schedule, trace, judge="fine" if fine else "step", fine=fine),
                            day, schedule.perpetual)
        cost = plan_cost(day.built.problem, inputs.candidates, inputs.costs, sel.chosen, schedule, period_s)
        doc = network_document(inputs, sel, cost, summ, opts, built_all.problem)
        if pareto:
            with phase(f"the cost-vs-data front: {pareto} budgets"):
                doc["pareto"] = pareto_front(built_all.problem, inputs, replace(opts, objective="max-data"), pareto)
        if out is not None:
            _write_products(Path(out), doc, day, schedule, trace, summ, dict(
                method="milp", fidelity=fidelity, perpetual=perpetual, time_limit=time_limit, mip_gap=mip_gap,
                judge=judge, network=dict(catalogue=catalogue, costs=costs, objective=objective, budget=budget,
                                          min_data=min_data, period=period)))
    if as_json:
        print(dumps(doc, allow_nan=False))
    else:
        _print(doc, out)
    _exit_for(schedule, out)


def _write_products(out: Path, doc, day, schedule, trace, summ, options) -> None:
    from swarmsched.report.network import pareto_csv, pareto_figure
    _write_outputs(out / "plan", day.built, schedule, trace, summ, False, True, options, day)
    write_atomic(out / "network.json", dumps(doc, indent=2, allow_nan=False) + "\n")
    if doc.get("pareto"):
        write_atomic(out / "network-pareto.csv", pareto_csv(doc["pareto"]))
        pareto_figure(doc["pareto"], out / "network-pareto.png", f"{doc['instance']}: cost vs data")
