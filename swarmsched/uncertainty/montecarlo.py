"""Monte Carlo of a plan under random link efficiency (seed 002 Sec. V-B-4).

Run ``i`` of ``N`` draws its efficiency history from its own random stream,
``numpy.random.SeedSequence(seed).spawn(N)[i]``: the same seed gives the same
histories whatever the number of runs done before, and runs are independent.

The driver is independent of the scheduler; it takes three callables:

* ``build_problem(rng) -> problem``: the schedule problem of one run, its link
  efficiencies sampled from ``rng`` (:func:`pass_efficiency_builder` does this
  for a :class:`~swarmsched.problem.problem.ScheduleProblem`: one efficiency per pass);
* ``replay(problem, schedule) -> mapping``: the judge (``swarmsched.judge.simulate``),
  returning at least ``downlinked_bits``, ``min_soc`` and ``perpetual``;
* ``solve(problem) -> schedule``, used with ``replan=True`` to re-optimise on
  each sample (the value of knowing the link in advance); otherwise the fixed
  ``plan`` is replayed on every sample.
"""
from __future__ import annotations

import csv
import io
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np
import pandas as pd

from swarmsched.errors import InputError
from swarmsched.jsonout import strict
from swarmsched.judge.tolerances import ABS_TOL_J, REL_TOL
from swarmsched.uncertainty.efficiency import EfficiencyDistribution

__all__ = ["MonteCarloResult", "RunJournal", "run_montecarlo", "run_generators", "distribution_summary",
           "pass_efficiency_builder", "trace_metrics", "REQUIRED_METRICS", "PERCENTILES"]

#: Metrics every replay must return.
REQUIRED_METRICS = ("downlinked_bits", "min_soc", "perpetual")
#: Percentiles reported [%] (numpy's default linear interpolation between order statistics).
PERCENTILES = (5, 50, 95)


def run_generators(seed: int, runs: int) -> list[np.random.Generator]:
    """One independent generator per run: ``SeedSequence(seed).spawn(runs)``."""
    if not isinstance(runs, (int, np.integer)) or isinstance(runs, bool) or runs <= 0:
        raise InputError.one("--runs", "", runs, "a positive number of runs")
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0:
        raise InputError.one("--seed", "", seed, "a non-negative integer seed")
    return [np.random.default_rng(child) for child in np.random.SeedSequence(int(seed)).spawn(int(runs))]


def distribution_summary(values) -> dict[str, float]:
    """``{mean, p5, p50, p95}`` of a sample (NaN-free)."""
    x = np.asarray(values, dtype=float)
    pct = np.percentile(x, PERCENTILES)
    return {"mean": float(x.mean()), **{f"p{p}": float(v) for p, v in zip(PERCENTILES, pct)}}


@dataclass
class MonteCarloResult:
    """Per-run metrics and their distribution.

    Attributes
    ----------
    runs : pandas.DataFrame
        One row per run: ``run`` and every scalar metric of the replay.
    traces : list
        Per run, the ``"_trace"`` mapping the replay returned (time series for
        figures), if any; empty otherwise.
    summary : dict
        ``{metric: {mean, p5, p50, p95}}`` for each numeric metric, plus
        ``fraction_perpetual``, ``runs``, ``seed``, ``replan``.
    """

    runs: pd.DataFrame
    summary: dict = field(default_factory=dict)
    traces: list = field(default_factory=list)

    def to_json(self) -> str:
        return json.dumps(strict(self.summary), indent=2, sort_keys=True, allow_nan=False)


def _metrics(result: Mapping[str, Any], run: int) -> dict:
    missing = [k for k in REQUIRED_METRICS if k not in result]
    if missing:
        raise ValueError(f"replay of run {run} returned no {', '.join(missing)} (needs {', '.join(REQUIRED_METRICS)})")
    out = {}
    for key, value in result.items():
        if key.startswith("_"):
            continue
        if isinstance(value, np.generic):
            value = value.item()
        if isinstance(value, (bool, int, float, str)):
            out[key] = value
    out["perpetual"] = bool(out["perpetual"])
    return out


#: Journal column holding a run's time series (JSON) when the replay returns one.
TRACE_COLUMN = "_trace"


class RunJournal:
    """Finished runs as CSV rows, appended and flushed one at a time.

    A killed Monte Carlo keeps every finished run; run ``i`` draws from its own stream
    ``SeedSequence(seed).spawn(N)[i]``, so running only the missing runs again gives the
    same rows as one uninterrupted run.  A row is known by its ``run`` column; a torn last
    line (no ``run`` or a short row) is run again.
    """

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.columns: list[str] = []
        self.rows: dict[int, dict[str, str]] = {}
        if self.path.exists():
            with open(self.path, newline="", encoding="utf-8") as f:
                reader = csv.DictReader(f)
                self.columns = list(reader.fieldnames or [])
                for row in reader:
                    if None in row.values() or not str(row.get("run", "")).isdigit():
                        continue
                    self.rows[int(row["run"])] = row

    def add(self, row: Mapping[str, Any]) -> None:
        cells = {k: _cell_text(v) for k, v in row.items()}
        fresh = not self.columns
        if fresh:
            self.columns = list(cells)
        elif set(cells) - set(self.columns):
            raise ValueError(f"run {row.get('run')} returned other metrics ({sorted(set(cells) - set(self.columns))}) "
                             f"than the journal {self.path.name} holds")
        self.rows[int(row["run"])] = cells
        with open(self.path, "a", newline="", encoding="utf-8") as f:
            writer = csv.DictWriter(f, fieldnames=self.columns)
            if fresh:
                writer.writeheader()
            writer.writerow(cells)
            f.flush()
            os.fsync(f.fileno())


def _cell_text(value: Any) -> str:
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, (dict, list)):
        return json.dumps(value, separators=(",", ":"))
    return "" if value is None else str(value)


def _frame(rows: list[dict[str, str]], columns: list[str]) -> pd.DataFrame:
    """Rows from CSV text: the same text gives the same frame, fresh or resumed."""
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=columns, extrasaction="ignore")
    writer.writeheader()
    writer.writerows(rows)
    text.seek(0)
    return pd.read_csv(text, keep_default_na=False, na_values=[""],
                       **({"float_precision": "round_trip"} if int(pd.__version__.split(".")[0]) < 3 else {}))


def run_montecarlo(build_problem: Callable[[np.random.Generator], Any], plan: Any,
                   replay: Callable[[Any, Any], Mapping[str, Any]], *, runs: int, seed: int,
                   replan: bool = False, solve: Callable[[Any], Any] | None = None,
                   journal: str | Path | None = None) -> MonteCarloResult:
    """Replay ``plan`` (or re-solve, ``replan=True``) on ``runs`` sampled problems.

    Parameters
    ----------
    build_problem : callable
        ``build_problem(rng) -> problem`` with efficiencies drawn from ``rng``.
    plan : object
        The fixed schedule replayed on every sample (ignored with ``replan``).
    replay : callable
        ``replay(problem, schedule) -> mapping`` with ``downlinked_bits`` [bit],
        ``min_soc`` [-] and ``perpetual`` [bool] (more scalar metrics are kept).
    runs, seed : int
        Number of samples and the seed of ``SeedSequence(seed).spawn(runs)``.
    replan : bool
        Re-optimise each sample with ``solve(problem)``.
    solve : callable, optional
        Required with ``replan``.
    journal : str or Path, optional
        CSV file of finished runs (:class:`RunJournal`): each run is appended as it
        finishes, and runs already there are not run again.

    Returns
    -------
    MonteCarloResult
    """
    if replan and solve is None:
        raise ValueError("replan=True needs solve(problem) -> schedule")
    book = RunJournal(journal) if journal is not None else None
    rows: list[dict] = []
    for run, rng in enumerate(run_generators(seed, runs)):
        if book is not None and run in book.rows:
            rows.append(book.rows[run])
            continue
        problem = build_problem(rng)
        schedule = solve(problem) if replan else plan
        result = replay(problem, schedule)
        row = {"run": run, **_metrics(result, run)}
        if TRACE_COLUMN in result:
            row[TRACE_COLUMN] = result[TRACE_COLUMN]
        if book is not None:
            book.add(row)
        rows.append({k: _cell_text(v) for k, v in row.items()})
    columns = list(dict.fromkeys(c for r in rows for c in r))
    frame = _frame(rows, columns)
    traces = [json.loads(t) for t in frame.pop(TRACE_COLUMN)] if TRACE_COLUMN in frame.columns else []
    summary: dict[str, Any] = {}
    for column in frame.columns:
        if column in ("run", "perpetual"):
            continue
        if pd.api.types.is_numeric_dtype(frame[column]) and not pd.api.types.is_bool_dtype(frame[column]):
            summary[column] = distribution_summary(frame[column])
    summary["fraction_perpetual"] = float(frame["perpetual"].mean())
    summary.update(runs=int(runs), seed=int(seed), replan=bool(replan))
    return MonteCarloResult(frame, summary, traces)


def trace_metrics(trace: Any, schedule: Any = None) -> dict:
    """Scalar figures of a replay (``swarmsched.judge.simulate`` Trace) for tables.

    ``downlinked_bits`` [bit] (all satellites), ``min_soc`` and ``final_soc`` [-]
    (lowest over satellites), ``perpetual`` (every battery ends at or above its
    start, within the simulator's energy tolerance), ``violations`` (count); from the
    schedule, when given: ``solver_status`` ("heuristic" for the greedy plan),
    ``objective_bits``, ``bound_bits`` (no
    timings: results must not depend on the machine, so serial and Dask sweeps and
    repeated Monte Carlo runs agree exactly).  A trace offering ``summary()`` is taken as is.
    """
    if callable(getattr(trace, "summary", None)):
        out = {k: (v.item() if isinstance(v, np.generic) else v) for k, v in dict(trace.summary()).items()}
    else:
        energy = np.asarray(trace.energy_j, dtype=float)
        soc = np.asarray(trace.soc, dtype=float)
        tol_j = ABS_TOL_J + REL_TOL * np.abs(energy[:, 0])
        out = {
            "downlinked_bits": float(np.sum(trace.bits)),
            "min_soc": float(soc.min()),
            "final_soc": float(soc[:, -1].min()),
            "perpetual": bool(np.all(energy[:, -1] >= energy[:, 0] - tol_j)),
            "violations": len(getattr(trace, "violations", []) or []),
        }
    if schedule is not None:
        for key, attr in (("solver_status", "status"), ("objective_bits", "objective_bits"),
                          ("bound_bits", "bound_bits")):
            value = getattr(schedule, attr, None)
            if key not in out and isinstance(value, (bool, int, float, str, np.generic)):
                out[key] = value.item() if isinstance(value, np.generic) else value
    return out


def pass_efficiency_builder(problem, distribution: EfficiencyDistribution, *, base_eta=None,
                            intervals: int | None = None) -> Callable[[np.random.Generator], Any]:
    """``build_problem(rng)`` for a ScheduleProblem: one sampled efficiency per interval.

    By default each pass of :attr:`~swarmsched.problem.problem.ScheduleProblem.link_passes`
    (the passes the MILP keys) is one interval of seed 002 Sec. V-B-4; with ``intervals = N`` the horizon is cut into N
    equal time intervals instead (the paper draws 39 per day for RAX, Fig. 6), each with
    one efficiency for every link.  The efficiency multiplies the link rate
    (``problem.eta``), times ``base_eta``: the efficiency the problem was built with
    (default; the actualized model's elevation-based pass efficiency) or a given array
    or scalar (``1.0``: the sampled efficiency alone, as in seed 002 Fig. 8).
    Passes are numbered satellite, station, time, so the draw order is fixed.
    """
    base = np.broadcast_to(np.asarray(problem.eta if base_eta is None else base_eta, dtype=float),
                           problem.eta.shape).copy()
    T = problem.n_steps
    if intervals is not None:
        if not isinstance(intervals, (int, np.integer)) or isinstance(intervals, bool) or not 0 < intervals <= T:
            raise InputError.one("--intervals", "", intervals, f"a number of intervals in [1, {T}] (steps)")
        of_step = np.minimum((np.arange(T) * int(intervals)) // T, int(intervals) - 1)   # (T,)
        n = int(intervals)

        def build(rng: np.random.Generator):
            levels = distribution.sample(n, rng)
            return problem.copy(eta=base * levels[of_step][None, :, None])
    else:
        passes = problem.link_passes
        index = passes.index
        n = len(passes)

        def build(rng: np.random.Generator):
            levels = distribution.sample(n, rng)
            factor = np.where(index >= 0, levels[np.maximum(index, 0)] if n else 1.0, 1.0)
            # The sample multiplies the base efficiency.
            return problem.copy(eta=base * factor)

    build.n_intervals = n  # type: ignore[attr-defined]
    return build
