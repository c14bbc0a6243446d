"""``swarmsched sweep`` and ``swarmsched montecarlo``: trade studies (issue 6)."""
from __future__ import annotations

import importlib
import sys
from enum import Enum
from functools import partial
from pathlib import Path
from typing import List, Optional

import typer

from swarmsched.cli import app
from swarmsched.errors import InputError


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
    workers: Optional[int] = typer.Option(None, "--workers", help="LocalCluster worker processes (default 2); 0 = serial, no Dask"),
    out: Optional[str] = typer.Option(None, "--out", help="results table, .csv or .parquet (default INSTANCE-sweep.csv); resumable"),
    plot: Optional[str] = typer.Option(None, "--plot", help="plot of the first numeric result over the parameters (.png, .pdf, .svg)"),
    evaluator: Optional[str] = typer.Option(None, "--evaluator", help="MODULE:FUNCTION(scenario_path) -> dict instead of the scheduler"),
    retry_errors: bool = typer.Option(False, "--retry-errors", help="evaluate again the cases whose earlier row is an error"),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="progress bar on stderr"),
) -> None:
    """Sweep scenario/model parameters over a grid; one row per case (Dask or serial)."""
    from swarmsched.uncertainty.sweep import STATUS, evaluate_case, parse_param, plot_sweep, run_sweep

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
        evaluate, fixed = partial(evaluate_case, method=method.value), {"method": method.value}
    out_path = Path(out) if out is not None else Path(f"{Path(instance).stem}-sweep.csv")
    frame = run_sweep(instance, params, evaluate, scheduler_address=scheduler, workers=workers,
                      out_path=out_path, progress=progress, fixed=fixed, retry_errors=retry_errors)
    ok = int((frame[STATUS] == "ok").sum())
    print(f"{len(frame)} cases: {ok} ok, {len(frame) - ok} error; table: {out_path}")
    if len(frame) <= 40:
        print(frame.to_string(index=False))
    if plot is not None and ok:
        column = plot_sweep(frame, list(params), plot)
        print(f"plot of {column}: {plot}")
    if ok == 0:
        first = frame["error"].iloc[0] if len(frame) else ""
        raise _error(f"every case failed; first: {first}")


# --------------------------------------------------------------------------- montecarlo
def _floats(option: str, text: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise InputError.one(option, "", text, "comma-separated numbers") from None


def _replay_metrics(simulate):
    """``replay(problem, schedule)`` from the scheduler's ``simulate``."""
    from swarmsched.uncertainty.montecarlo import trace_metrics

    return lambda problem, schedule: trace_metrics(simulate(problem, schedule), schedule)


def _plot_montecarlo(result, out: str) -> None:
    import os
    import tempfile

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    bits = result.runs["downlinked_bits"].to_numpy(dtype=float) / 1e6
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.hist(bits, bins=min(30, max(5, len(bits) // 5)))
    a.set_xlabel("downlinked data [Mbit]")
    a.set_ylabel("runs")
    s = np.sort(bits)
    b.plot(s, np.arange(1, s.size + 1) / s.size, drawstyle="steps-post")
    b.set_xlabel("downlinked data [Mbit]")
    b.set_ylabel("fraction of runs at or below")
    fig.suptitle(f"{result.summary['runs']} runs, seed {result.summary['seed']}"
                 + (", replanned" if result.summary["replan"] else ", fixed plan"))
    fig.tight_layout()
    path = Path(out)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=path.suffix, dir=path.parent)
    os.close(fd)
    try:
        fig.savefig(tmp)
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.unlink(tmp)


@app.command()
def montecarlo(
    instance: str = typer.Argument(..., help="scenario YAML file"),
    runs: int = typer.Option(100, "--runs", help="number of sampled efficiency histories"),
    seed: int = typer.Option(0, "--seed", help="seed of SeedSequence(seed).spawn(runs)"),
    method: _Method = typer.Option(_Method.greedy, "--method", help="scheduler of the fixed plan (and of --replan)"),
    replan: bool = typer.Option(False, "--replan", help="re-optimise on each sample instead of replaying one plan"),
    mean_efficiency: float = typer.Option(0.7, "--mean-efficiency", help="mean link efficiency (seed 002 Eq. 18)"),
    levels: str = typer.Option("0,1", "--levels", help="known efficiency levels"),
    probabilities: str = typer.Option("0.05,0.05", "--probabilities", help="their probabilities; the last level is solved from Eqs. 17-18"),
    as_json: bool = typer.Option(False, "--json", help="print the summary as JSON"),
    plot: Optional[str] = typer.Option(None, "--plot", help="histogram and CDF of downlinked data (.png, .pdf, .svg)"),
) -> None:
    """Replay a plan under random link efficiency; distribution of data, min SoC, perpetuity."""
    from swarmsched.scenario import load_scenario
    from swarmsched.uncertainty.efficiency import solve_unknown_level
    from swarmsched.uncertainty.montecarlo import pass_efficiency_builder, run_generators, run_montecarlo
    from swarmsched.uncertainty.sweep import scheduler_api

    run_generators(seed, runs)  # checks --runs / --seed before any work
    if plot is not None and Path(plot).suffix.lower() not in (".png", ".pdf", ".svg"):
        raise InputError.one("--plot", "", plot, "a .png, .pdf or .svg file name")
    distribution = solve_unknown_level(_floats("--levels", levels), _floats("--probabilities", probabilities),
                                       mean_efficiency)
    scenario = load_scenario(instance)
    try:
        build, solve, simulate = scheduler_api()
    except RuntimeError as error:
        raise _error(str(error)) from None
    nominal = build(scenario)
    # The fixed plan is made for the link as built (efficiency 1: full rate whenever in view);
    # replayed at the actualized fidelity, a sampled efficiency cuts the data it delivers, not
    # the energy it spends (seed 002 Sec. V-B-4).  --replan re-solves knowing the sample.
    plan = solve(nominal, method.value, fidelity="actualized")
    result = run_montecarlo(pass_efficiency_builder(nominal, distribution), plan, _replay_metrics(simulate),
                            runs=runs, seed=seed, replan=replan,
                            solve=lambda p: solve(p, method.value, fidelity="actualized"))
    result.summary["method"] = method.value
    result.summary["efficiency"] = {"levels": list(distribution.levels),
                                    "probabilities": list(distribution.probabilities)}
    if as_json:
        print(result.to_json())
    else:
        for key, value in result.summary.items():
            if isinstance(value, dict) and "mean" in value:
                print(f"{key:>20}: mean {value['mean']:.6g}  P5 {value['p5']:.6g}  "
                      f"P50 {value['p50']:.6g}  P95 {value['p95']:.6g}")
        print(f"{'fraction_perpetual':>20}: {result.summary['fraction_perpetual']:.3f}")
    if plot is not None:
        _plot_montecarlo(result, plot)
