"""``swarmsched sweep`` and ``swarmsched montecarlo``: trade studies."""
from __future__ import annotations

import importlib
import sys
from enum import Enum
from functools import partial
from pathlib import Path
from typing import List, Optional

import typer

from swarmsched.cli.app import app, hold_output
from swarmsched.errors import InputError
from swarmsched.files import (
    check_output_path,
    resume_or_refuse,
    run_identity,
    save_figure,
    write_atomic,
)
from swarmsched.jsonout import dumps
from swarmsched.problem import FIDELITIES
from swarmsched.report.console import console_frame, console_label
from swarmsched.scenario import load_scenario
from swarmsched.uncertainty.efficiency import solve_unknown_level
from swarmsched.uncertainty.figures import (
    mean_series,
    series_from_json,
    trace_figure,
    trace_series,
)


class _Method(str, Enum):
    greedy = "greedy"
    lp = "lp"
    milp = "milp"
    conic = "conic"


def _error(message: str, code: int = 1) -> typer.Exit:
    print(f"error: {' '.join(message.split())}", file=sys.stderr)
    return typer.Exit(code=code)


def _evaluator(spec: str):
    """``module:function`` -> the function (picklable by reference for Dask)."""
    module_name, sep, name = spec.partition(":")
    if not sep or not module_name or not name:
        raise InputError.one("--evaluator", "", spec, "MODULE:FUNCTION, e.g. swarmsched.uncertainty.sweep:evaluate_battery_reserve")
    try:
        function = getattr(importlib.import_module(module_name), name)
    except (ImportError, AttributeError) as error:
        raise InputError.one("--evaluator", "", spec, f"an importable function ({type(error).__name__}: {error})") from None
    if not callable(function):
        raise InputError.one("--evaluator", "", spec, "a callable")
    return function


@app.command()
def sweep(
    instance: str = typer.Argument(..., help="scenario YAML file"),
    param: List[str] = typer.Option(..., "--param", help="NAME=V1,V2,... (dotted path, e.g. battery.capacity_wh=40,60); repeat for a grid"),
    method: _Method = typer.Option(_Method.greedy, "--method", help="scheduler of every case"),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="tcp://host:port of an existing Dask scheduler"),
    workers: Optional[int] = typer.Option(None, "--workers", help="LocalCluster worker processes [count] (default 2); 0 = serial, no Dask"),
    out: Optional[str] = typer.Option(None, "--out", help="results table, .csv or .parquet (default INSTANCE-sweep.csv); resumable"),
    plot: Optional[str] = typer.Option(None, "--plot", help="plot of the first numeric result over the parameters (.png, .pdf, .svg)"),
    evaluator: Optional[str] = typer.Option(None, "--evaluator", help="MODULE:FUNCTION(scenario_path) -> dict instead of the scheduler"),
    retry_errors: bool = typer.Option(False, "--retry-errors", help="evaluate again the cases whose earlier row is an error"),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="progress bar on stderr"),
    end_energy: str = typer.Option("perpetual", "--end-energy", help="optimisers: perpetual (end >= start) | greedy (end >= greedy's end, as compare) | free"),
    fidelity: str = typer.Option("topological", "--fidelity", help="maximum | topological | actualized"),
    restart: bool = typer.Option(False, "--restart", help="start afresh: remove an earlier --out table instead of resuming it"),
) -> None:
    """Sweep scenario/model parameters over a grid; one row per case (Dask or serial).

    spacecraft.NAME.f_dr (or f_dr) sets the data-rate factor of every radio of the
    spacecraft (seed 002 Fig. 5). With --plot (and the scheduler as evaluator) each row
    also carries its energy / data series (trace column) and the plot is the Fig. 5-style
    energy and data over the horizon, one curve per case.
    """
    from swarmsched.uncertainty.sweep import (
        END_ENERGY,
        STATUS,
        evaluate_case,
        parse_param,
        plot_sweep,
        run_sweep,
    )

    if end_energy not in END_ENERGY:
        raise InputError.one("--end-energy", "", end_energy, "one of " + ", ".join(END_ENERGY))
    if fidelity not in FIDELITIES:
        raise InputError.one("--fidelity", "", fidelity, "one of " + ", ".join(FIDELITIES))

    params: dict[str, list] = {}
    for text in param:
        name, values = parse_param(text)
        if name in params:
            raise InputError.one("--param", name, text, "each parameter once")
        params[name] = values
    if workers is not None and workers < 0:
        raise InputError.one("--workers", "", workers, "0 (serial) or a positive number of workers")
    if out is not None and Path(out).suffix.lower() not in (".csv", ".parquet"):
        raise InputError.one("--out", "", out, "a .csv or .parquet file name")
    if plot is not None and Path(plot).suffix.lower() not in (".png", ".pdf", ".svg"):
        raise InputError.one("--plot", "", plot, "a .png, .pdf or .svg file name")
    if evaluator is not None:
        evaluate, fixed = _evaluator(evaluator), {"evaluator": evaluator}
    else:
        evaluate = partial(evaluate_case, method=method.value, fidelity=fidelity, end_energy=end_energy,
                           traces=plot is not None)
        fixed = {"method": method.value}
        if method.value != "greedy" and end_energy != "perpetual":
            fixed["end_energy"] = end_energy
        if fidelity != "topological":
            fixed["fidelity"] = fidelity
    out_path = Path(out) if out is not None else Path(f"{Path(instance).stem}-sweep.csv")
    check_output_path("--out", out_path)
    if plot is not None:
        check_output_path("--plot", plot)
    frame = run_sweep(instance, params, evaluate, scheduler_address=scheduler, workers=workers,
                      out_path=out_path, progress=progress, fixed={**fixed}, retry_errors=retry_errors,
                      restart=restart)
    ok = int((frame[STATUS] == "ok").sum())
    print(f"{len(frame)} cases: {ok} ok, {len(frame) - ok} error; table: {out_path}")
    shown = frame.drop(columns=[c for c in ("trace",) if c in frame.columns])
    if len(frame) <= 40:
        print(console_frame(shown).to_string(index=False))
    if plot is not None and ok:
        if "trace" in frame.columns and frame["trace"].notna().any():
            _plot_sweep_traces(frame, list(params), plot, instance, method.value)
            print(f"plot of energy and data over the horizon per case: {plot}")
        else:
            column = plot_sweep(frame, list(params), plot)
            print(f"plot of {column}: {plot}")
    if ok == 0:
        first = frame["error"].iloc[0] if len(frame) else ""
        raise _error(f"every case failed; first: {first}")


def _plot_sweep_traces(frame, params, out, instance, method) -> None:
    """Fig. 5-style figure of a sweep whose rows carry their series."""
    cases = []
    for _, row in frame.iterrows():
        series = series_from_json(row.get("trace"))
        if series is None or row.get("status") != "ok":
            continue
        label = ", ".join(f"{row[p]:g}" if isinstance(row[p], float) else str(row[p]) for p in params)
        cases.append((f"{label}: {row['downlinked_bits'] / 1e6:.0f} Mbit, end {100 * row['final_soc']:.0f} %", series))
    trace_figure({method: cases}, out, title=f"{Path(instance).stem}: sweep of {', '.join(params)}",
                 legend_title=", ".join(p.split(".")[-1] for p in params))


# --------------------------------------------------------------------------- montecarlo
def _floats(option: str, text: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise InputError.one(option, "", text, "comma-separated numbers") from None


def _replay_metrics(simulate, traces: bool = False):
    """``replay(problem, schedule)`` from the scheduler's ``simulate`` (with the series for figures)."""
    from swarmsched.uncertainty.montecarlo import trace_metrics

    def replay(problem, schedule):
        trace = simulate(problem, schedule)
        out = trace_metrics(trace, schedule)
        if traces:
            out["_trace"] = trace_series(trace, problem.step_s, floor_j=problem.battery_min_j)
        return out

    return replay


def _plot_montecarlo(result, out: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    results = result if isinstance(result, (list, tuple)) else [result]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for r in results:
        bits = r.runs["downlinked_bits"].to_numpy(dtype=float) / 1e6
        label = f"mean {r.summary['mean_efficiency']:g}" if "mean_efficiency" in r.summary else None
        a.hist(bits, bins=min(30, max(5, len(bits) // 5)), alpha=0.6 if len(results) > 1 else 1.0, label=label)
        s = np.sort(bits)
        b.plot(s, np.arange(1, s.size + 1) / s.size, drawstyle="steps-post", label=label)
    a.set_xlabel("downlinked data [Mbit]")
    a.set_ylabel("runs")
    b.set_xlabel("downlinked data [Mbit]")
    b.set_ylabel("fraction of runs at or below")
    if len(results) > 1:
        b.legend(fontsize=8)
    first = results[0].summary
    fig.suptitle(f"{first['runs']} runs, seed {first['seed']}" + (", replanned" if first["replan"] else ", fixed plan"))
    fig.tight_layout()
    save_figure(fig, Path(out))


def _hist_path(plot: str) -> Path:
    p = Path(plot)
    return p.with_name(p.stem + "-hist" + p.suffix)


@app.command()
def montecarlo(
    instance: str = typer.Argument(..., help="scenario YAML file"),
    runs: int = typer.Option(100, "--runs", help="number of sampled efficiency histories [count]"),
    seed: int = typer.Option(0, "--seed", help="seed of SeedSequence(seed).spawn(runs) [integer]"),
    method: _Method = typer.Option(_Method.greedy, "--method", help="scheduler of the fixed plan (and of --replan)"),
    replan: bool = typer.Option(False, "--replan", help="re-plan on each sample instead of replaying one plan (greedy: the closed-loop simulation of seed 002 Fig. 8; optimisers: knowing the link in advance)"),
    mean_efficiency: str = typer.Option("0.7", "--mean-efficiency", help="mean link efficiency [fraction] (seed 002 Eq. 18); a comma list runs one Monte Carlo per mean (Fig. 8: 0.1,0.5,0.7,0.9)"),
    levels: str = typer.Option("0,1", "--levels", help="known efficiency levels [fraction], comma-separated"),
    probabilities: str = typer.Option("0.05,0.05", "--probabilities", help="their probabilities [fraction], comma-separated; the last level is solved from Eqs. 17-18"),
    intervals: Optional[int] = typer.Option(None, "--intervals", help="draw one efficiency per equal time interval [count] (seed 002: 39 a day) instead of one per pass"),
    base_efficiency: str = typer.Option("elevation", "--base-efficiency", help="elevation: the sample multiplies the actualized pass efficiency (0.80-0.97 by elevation); one: the sample alone (seed 002 Fig. 8)"),
    as_json: bool = typer.Option(False, "--json", help="print the summary as JSON ({\"cases\": [...]} for several means; docs/json-schema/montecarlo.json)"),
    out: Optional[str] = typer.Option(None, "--out", help="CSV table, one row per mean efficiency; finished runs are journalled beside it and resumed"),
    plot: Optional[str] = typer.Option(None, "--plot", help="Fig. 8-style energy and data over the horizon per mean (mean over runs, P5-P95 band) in FILE; histogram and CDF in FILE-hist"),
    restart: bool = typer.Option(False, "--restart", help="start afresh: remove an earlier --out table and its journals instead of resuming"),
    pass_loss: Optional[float] = typer.Option(None, "--pass-loss", help="lose each pass with this probability [fraction] instead of drawing link efficiencies (with --plans; default there: 1 - each station's availability)"),
    plans: Optional[str] = typer.Option(None, "--plans", help="fly these plans through the same drawn pass losses, comma-separated: milp, lp, greedy, ..., robust (the MILP with --robust-passes)"),
    robust_passes: int = typer.Option(2, "--robust-passes", help="pass-loss budget G of the robust plans [count]", min=0),
    availability: Optional[str] = typer.Option(None, "--availability", help="with --plans: CSV of per-pass availability (station, utc inside the pass, availability); other passes keep their station's"),
    perpetual: Optional[str] = typer.Option(None, "--perpetual", help="the perpetuity rule every optimal plan is made to: sustain (default: from the scenario's state, end with at least the lower of the start energy and the steady-state level) | cyclic (the steady state) | from-start | off; the heuristics plan to off"),
) -> None:
    """Replay a plan under random link efficiency (or lost passes, --plans); distribution of data, min SoC, perpetuity."""
    from swarmsched.judge.simulate import simulate
    from swarmsched.problem.build import build_problem as build
    from swarmsched.solvers.methods import solve
    from swarmsched.solvers.reductions import SolveOptions, check_options
    from swarmsched.uncertainty.montecarlo import (
        pass_efficiency_builder,
        run_generators,
        run_montecarlo,
    )

    run_generators(seed, runs)  # checks --runs / --seed before any work
    if plans is not None or pass_loss is not None or availability is not None:
        check_options(None, SolveOptions.of(perpetual=perpetual))
        _pass_loss_montecarlo(instance, plans or "milp,robust", pass_loss, robust_passes, availability, runs, seed,
                              replan, as_json, plot, perpetual or "sustain")
        return
    options = check_options(method.value, SolveOptions.of(fidelity="actualized", perpetual=perpetual))
    perpetual = options.perpetual
    if plot is not None and Path(plot).suffix.lower() not in (".png", ".pdf", ".svg"):
        raise InputError.one("--plot", "", plot, "a .png, .pdf or .svg file name")
    if out is not None and Path(out).suffix.lower() != ".csv":
        raise InputError.one("--out", "", out, "a .csv file name")
    if base_efficiency not in ("elevation", "one"):
        raise InputError.one("--base-efficiency", "", base_efficiency, "elevation or one")
    means = _floats("--mean-efficiency", mean_efficiency)
    if not means:
        raise InputError.one("--mean-efficiency", "", mean_efficiency, "one or more mean efficiencies")
    known_levels, known_probs = _floats("--levels", levels), _floats("--probabilities", probabilities)
    distributions = [solve_unknown_level(known_levels, known_probs, m) for m in means]
    scenario = load_scenario(instance)
    for option, path in (("--out", out), ("--plot", plot), ("--plot", plot and _hist_path(plot))):
        if path is not None:
            check_output_path(option, path)
    journals = _montecarlo_journals(instance, out, means, restart, dict(
        seed=seed, method=method.value, perpetual=perpetual, replan=replan, mean_efficiency=means, levels=known_levels,
        probabilities=known_probs, intervals=intervals, base_efficiency=base_efficiency, traces=plot is not None))
    nominal = build(scenario)
    if intervals is not None and not 0 < intervals <= nominal.n_steps:
        raise InputError.one("--intervals", "", intervals, f"a number of intervals in [1, {nominal.n_steps}] (steps)")
    base = None if base_efficiency == "elevation" else 1.0
    planned = nominal if base is None else nominal.copy(eta=None)
    # The fixed plan is made for the link as built (at the actualized fidelity: the base
    # efficiency, no sampled failures); replayed, a sampled efficiency cuts the data it
    # delivers, not the energy it spends (seed 002 Sec. V-B-4).  --replan re-plans knowing the sample.
    plan = None if replan else solve(planned, method.value, options)
    results = []
    for mean, distribution, journal in zip(means, distributions, journals):
        result = run_montecarlo(pass_efficiency_builder(nominal, distribution, base_eta=base, intervals=intervals),
                                plan, _replay_metrics(simulate, traces=plot is not None),
                                runs=runs, seed=seed, replan=replan,
                                solve=lambda p: solve(p, method.value, options),
                                journal=journal)
        result.summary["method"] = method.value
        result.summary["perpetual"] = perpetual
        result.summary["mean_efficiency"] = mean
        result.summary["efficiency"] = {"levels": list(distribution.levels),
                                        "probabilities": list(distribution.probabilities)}
        result.summary["intervals"] = intervals if intervals is not None else "pass"
        result.summary["base_efficiency"] = base_efficiency
        results.append(result)
    rows = _montecarlo_rows(results)
    if out is not None:
        _write_csv(rows, out)
        for journal in journals:
            journal.unlink(missing_ok=True)
    if as_json:
        print(dumps(results[0].summary if len(results) == 1 else {"cases": [r.summary for r in results]},
                    indent=2, sort_keys=True))
    elif len(results) == 1:
        for key, value in results[0].summary.items():
            if isinstance(value, dict) and "mean" in value:
                label, f = console_label(key)
                print(f"{label:>20}: mean {f * value['mean']:.6g}  P5 {f * value['p5']:.6g}  "
                      f"P50 {f * value['p50']:.6g}  P95 {f * value['p95']:.6g}")
        print(f"{'fraction_perpetual':>20}: {results[0].summary['fraction_perpetual']:.3f}")
    else:
        import pandas as pd

        print(console_frame(pd.DataFrame(rows)).to_string(index=False, float_format=lambda x: f"{x:.4g}"))
    if plot is not None:
        label = f"{method.value}{' re-planned per sample' if replan else ' fixed plan'}"
        cases = [(f"{r.summary['mean_efficiency']:g}: {r.summary['downlinked_bits']['mean'] / 1e6:.0f} Mbit",
                  mean_series(r.traces)) for r in results]
        trace_figure({label: cases}, plot, legend_title="mean efficiency",
                     title=f"{Path(instance).stem}: stochastic link efficiency\n{runs} runs per mean, seed {seed}")
        _plot_montecarlo(results[0] if len(results) == 1 else results, str(_hist_path(plot)))


def _montecarlo_rows(results) -> list[dict]:
    """The table of ``montecarlo``: one row per mean efficiency."""
    first_mean = results[0].summary["downlinked_bits"]["mean"]
    rows = []
    for r in results:
        d = r.summary["downlinked_bits"]
        rows.append({"mean_efficiency": r.summary["mean_efficiency"],
                     "levels": " ".join(f"{x:.4g}" for x in r.summary["efficiency"]["levels"]),
                     "probabilities": " ".join(f"{x:.4g}" for x in r.summary["efficiency"]["probabilities"]),
                     "method": r.summary["method"], "replan": r.summary["replan"], "runs": r.summary["runs"],
                     "seed": r.summary["seed"], "downlinked_mbit_mean": d["mean"] / 1e6,
                     "downlinked_mbit_p5": d["p5"] / 1e6, "downlinked_mbit_p50": d["p50"] / 1e6,
                     "downlinked_mbit_p95": d["p95"] / 1e6,
                     "ratio_to_first": d["mean"] / first_mean if first_mean > 0 else float("nan"),
                     "min_soc_mean": r.summary["min_soc"]["mean"], "final_soc_mean": r.summary["final_soc"]["mean"],
                     "fraction_perpetual": r.summary["fraction_perpetual"]})
    return rows


def _pass_loss_montecarlo(instance, plans, pass_loss, robust_passes, availability, runs, seed, replan, as_json,
                          plot, perpetual="sustain") -> None:
    """``montecarlo --plans``: plans flown through the same drawn pass losses."""
    from swarmsched.problem.build import build
    from swarmsched.scenario import load_scenario
    from swarmsched.solvers.methods import METHODS
    from swarmsched.uncertainty.availability import pass_availability
    from swarmsched.uncertainty.figures import pass_loss_figure
    from swarmsched.uncertainty.passloss import (
        ROBUST_PLANS,
        pass_loss_probability,
        pass_loss_study,
    )

    names = [n.strip() for n in plans.split(",") if n.strip()]
    bad = [n for n in names if n not in METHODS and n not in ROBUST_PLANS]
    if not names or bad or len(set(names)) != len(names):
        raise InputError.one("--plans", "", plans, f"distinct plan names from {', '.join((*METHODS, *ROBUST_PLANS))}")
    if pass_loss is not None and not 0.0 <= pass_loss <= 1.0:
        raise InputError.one("--pass-loss", "", pass_loss, "a probability in [0, 1]")
    if plot is not None:
        if Path(plot).suffix.lower() not in (".png", ".pdf", ".svg"):
            raise InputError.one("--plot", "", plot, "a .png, .pdf or .svg file name")
        check_output_path("--plot", plot)
    built = build(load_scenario(instance))
    avail = pass_availability(built, availability) if pass_loss is None else None
    probability = pass_loss_probability(built.problem, pass_loss, avail)
    result = pass_loss_study(built.problem, names, probability, budget=robust_passes, runs=runs, seed=seed,
                             replan=replan, perpetual=perpetual)
    result["instance"] = instance
    result["pass_loss"] = pass_loss if pass_loss is not None else "availability"
    per_run = result.pop("per_run")
    if plot is not None:
        pass_loss_figure({**result, "per_run": per_run}, plot, title=(
            f"{Path(instance).stem}: each pass lost with p = {result['pass_loss_mean']:.2g}, {runs} runs, seed {seed}"
            f"{', re-planned after each loss' if replan else ', fixed plans'}; robust G = {robust_passes}\n"
            f"perpetuity rule {perpetual}: {result['perpetual_label']}"))
    if as_json:
        from swarmsched.jsonout import dumps
        print(dumps(result, indent=2, sort_keys=True))
        return
    from swarmsched.report.console import pass_loss_table
    print(pass_loss_table(result))
    if plot is not None:
        print(f"figure of the distributions: {plot}")


def _montecarlo_journals(instance: str, out: Optional[str], means: list[float], restart: bool,
                         options: dict) -> list:
    """Per mean efficiency, the journal of finished runs beside ``--out`` (None without --out).

    Refuses (exit 2) an ``--out`` whose table or journals another run wrote, unless ``restart``.
    """
    if out is None:
        return [None] * len(means)
    hold_output("--out", out)      # one run at a time into one table, to the command's end
    table = Path(out)
    journals = [table.with_name(f"{table.name}.mean{m:g}.partial.csv") for m in means]
    earlier = sorted(table.parent.glob(f"{table.name}.mean*.partial.csv"))
    resume_or_refuse(table, table.with_name(table.name + ".run.json"), [table, *journals, *earlier],
                     run_identity(instance, options), restart)
    return journals


def _write_csv(rows, out) -> None:
    import csv
    import io

    buf = io.StringIO(newline="")
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]))
    writer.writeheader()
    writer.writerows(rows)
    write_atomic(Path(out), buf.getvalue())
