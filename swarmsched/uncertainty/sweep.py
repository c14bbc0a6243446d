"""Parameter sweeps: the grid of overridden scenarios, evaluated serially or on Dask.

:func:`run_sweep` builds one case per point of the Cartesian product of the
parameter values (dotted override paths, :mod:`swarmsched.uncertainty.overrides`),
validates every case up front (a bad value is bad input: one line, nothing
run), then evaluates the cases

* serially in this process (``workers=0``), or
* on Dask: an embedded ``distributed.LocalCluster`` (processes, one thread
  each, no dashboard) or an existing cluster (``scheduler_address``).

A case carries its overridden YAML data (plain dicts, picklable); the worker
writes it to a temporary directory and calls ``evaluate(scenario_path)``, so a
case runs the same on a remote machine.  A case that raises becomes a row with
``status="error"`` and the one-line message; the sweep goes on.

Every finished row is appended at once to a CSV journal beside the output
(``OUT.partial.csv``); the table itself is written at the end through a temporary
file and a rename, so a file under the output's name is always a whole table.  Beside the output,
``OUT.run.json`` records the run's identity (:func:`swarmsched.files.run_identity`:
package version, hashes of the instance and model files, every option).  Running
the same sweep again skips the cases already in the output (key: the tuple of
fixed and parameter values), but only when the identity matches: otherwise it
is bad input naming what differs (``restart=True`` starts afresh).  The final table is in grid order and always goes
through the same CSV text round trip, so serial, Dask, and interrupted then
resumed runs give identical tables.
"""
from __future__ import annotations

import contextlib
import csv
import io
import itertools
import math
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

import numpy as np
import pandas as pd

from swarmsched.cluster import dask_client
from swarmsched.errors import InputError
from swarmsched.files import (
    check_output_path,
    named,
    output_lock,
    through_links,
    resume_or_refuse,
    run_identity,
    save_figure,
    write_atomic,
)
from swarmsched.geometry import compute_geometry
from swarmsched.judge.simulate import simulate
from swarmsched.problem.build import build_problem
from swarmsched.scenario import load_scenario
from swarmsched.solvers.methods import solve
from swarmsched.uncertainty.figures import trace_json, trace_series
from swarmsched.uncertainty.montecarlo import trace_metrics
from swarmsched.uncertainty.overrides import (
    ScenarioDocs,
    apply_overrides,
    format_overrides,
    load_overridden,
    parse_value,
    read_docs,
    validate_docs,
)

__all__ = ["SweepCase", "dask_client", "grid", "build_cases", "expand_aliases", "END_ENERGY", "run_case", "run_sweep",
           "journal_path", "identity_path", "check_resume",
           "evaluate_case", "evaluate_battery_reserve", "evaluate_access", "parse_param", "plot_sweep", "STATUS", "ERROR"]

STATUS = "status"
ERROR = "error"
#: How long to wait for an existing Dask scheduler to answer [s] (distributed's default is 30 s).

Evaluator = Callable[[str], Mapping[str, Any]]


@dataclass
class SweepCase:
    """One point of the grid: its position, its values and its overridden data."""

    index: int
    key: tuple            # fixed values then parameter values (the resume key)
    row: dict             # column -> value for the key columns
    overrides: dict       # override path -> value
    docs: ScenarioDocs    # the overridden scenario and models (plain dicts)


# --------------------------------------------------------------------------- grid
def grid(params: Mapping[str, Sequence[Any]]) -> list[tuple]:
    """The Cartesian product of the parameter values; the first parameter varies slowest."""
    for name, values in params.items():
        if isinstance(values, (str, bytes)) or not isinstance(values, Iterable):
            raise InputError.one("sweep", f"param {name}", values, "a list of values")
        if len(list(values)) == 0:
            raise InputError.one("sweep", f"param {name}", [], "at least one value")
    return list(itertools.product(*[list(v) for v in params.values()]))


def parse_param(text: str) -> tuple[str, list[Any]]:
    """``NAME=V1,V2,...`` -> ``(NAME, [v1, v2, ...])`` with numbers parsed."""
    name, sep, values = text.partition("=")
    name = name.strip()
    if not sep or not name or not values.strip():
        raise InputError.one("--param", "", text, "NAME=V1,V2,... (a dotted path, '=', comma-separated values)")
    items = [v for v in values.split(",")]
    if any(not v.strip() for v in items):
        raise InputError.one("--param", name, values, "comma-separated values with none empty")
    return name, [parse_value(v) for v in items]


def build_cases(instance_path: str | Path, params: Mapping[str, Sequence[Any]],
                fixed: Mapping[str, Any] | None = None) -> list[SweepCase]:
    """Every case of the grid, each validated by the scenario loader.

    Raises
    ------
    InputError
        For an unknown path or a value the loader rejects (naming the case).
    """
    fixed = dict(fixed or {})
    clash = set(fixed) & set(params) | ({STATUS, ERROR} & (set(fixed) | set(params)))
    if clash:
        raise InputError.one("sweep", "param", sorted(clash), "names distinct from each other and from status/error")
    base = read_docs(instance_path)
    cases = []
    for index, values in enumerate(grid(params)):
        overrides = dict(zip(params, values))
        docs = apply_overrides(base, expand_aliases(base, overrides))
        validate_docs(docs, format_overrides(overrides))
        row = {**fixed, **overrides}
        cases.append(SweepCase(index, tuple(row.values()), row, overrides, docs))
    return cases


# --------------------------------------------------------------------------- aliases
def expand_aliases(docs: ScenarioDocs, overrides: Mapping[str, Any]) -> dict:
    """Override paths with the data-rate factor aliases expanded.

    ``spacecraft.NAME.f_dr`` sets ``spacecraft.NAME.radios.R.f_dr`` for every radio R of that
    spacecraft's model, and ``f_dr`` does so for every spacecraft: seed 002 Sec. V-B-2 scales
    the data rate of the spacecraft (both RAX radios together, Fig. 5), which one radio path
    per value cannot express in a grid.  Other paths pass through unchanged.
    """
    out: dict = {}
    entries = docs.scenario.get("spacecraft") or []
    for path, value in overrides.items():
        parts = path.split(".")
        if parts == ["f_dr"]:
            which = list(range(len(entries)))
        elif len(parts) == 3 and parts[0] == "spacecraft" and parts[2] == "f_dr":
            which = [i for i, e in enumerate(entries) if str(e.get("name")) == parts[1]]
            if not which:
                out[path] = value   # let apply_overrides name the unknown spacecraft
                continue
        else:
            out[path] = value
            continue
        for i in which:
            radios = [r.get("name") for r in (docs.models[i].get("radios") or []) if isinstance(r, dict)]
            if not radios:
                raise InputError.one(docs.source, f"override {path}", entries[i].get("name"),
                                     "a spacecraft whose model has radios (f_dr scales their rates)")
            for r in radios:
                out[f"spacecraft.{entries[i].get('name')}.radios.{r}.f_dr"] = value
    return out


# --------------------------------------------------------------------------- one case
def _one_line(error: BaseException) -> str:
    text = str(error) if isinstance(error, InputError) else f"{type(error).__name__}: {error}"
    return " ".join(text.split())


def _plain(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    return value


def run_case(case: SweepCase, evaluate: Evaluator) -> dict:
    """Write the case to a temporary directory and evaluate it; never raises (but on interrupt).

    Returns the row: key columns, the evaluator's columns, ``status`` and ``error``.
    """
    row = dict(case.row)
    try:
        with tempfile.TemporaryDirectory(prefix="swarmsched-case-") as tmp:
            path, _ = load_overridden(case.docs, tmp, format_overrides(case.overrides))
            result = dict(evaluate(str(path)))
        reserved = set(result) & (set(row) | {STATUS, ERROR})
        if reserved:
            raise ValueError(f"the evaluator returned reserved column(s) {sorted(reserved)}")
        row.update({k: _plain(v) for k, v in result.items()})
        row[STATUS], row[ERROR] = "ok", ""
    except Exception as error:  # a failed case is a row; KeyboardInterrupt still stops the sweep
        row[STATUS], row[ERROR] = "error", _one_line(error)
    return row


# --------------------------------------------------------------------------- journal
def journal_path(out_path: str | Path) -> Path:
    """The CSV journal of an output, ``OUT.partial.csv`` beside it: the table under its own
    name is only ever the whole table, renamed into place at the end."""
    out = Path(out_path)
    return out.with_name(out.name + ".partial.csv")


def identity_path(out_path: str | Path) -> Path:
    """The run-identity record of an output: ``OUT.run.json`` beside it."""
    out = Path(out_path)
    return out.with_name(out.name + ".run.json")


def check_resume(out_path: str | Path, identity: Mapping[str, Any], restart: bool = False) -> None:
    """Refuse to resume into ``out_path`` written by another run (``restart``: remove it instead).

    See :func:`swarmsched.files.check_resume`; the record is :func:`identity_path`.
    """
    out = Path(out_path)
    resume_or_refuse(out, identity_path(out), [out, journal_path(out)], identity, restart)


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float) and math.isnan(value):
        return ""
    return str(_plain(value))  # str(float) is the shortest repr that round-trips


def _canon(value: Any) -> tuple:
    """A comparable form of a key value, equal for 2, 2.0 and the CSV text "2"."""
    if isinstance(value, str):
        value = None if value == "" else parse_value(value)
    value = _plain(value)
    if value is None:
        return ("none",)
    if isinstance(value, bool):
        return ("bool", value)
    if isinstance(value, (int, float)):
        return ("num", float(value))
    return ("str", str(value))


class _Journal:
    """Rows as CSV text, appended one at a time and flushed (a crash loses at most the row being written)."""

    def __init__(self, path: Path, key_columns: list[str]):
        self.path = path
        self.key_columns = key_columns
        self.result_columns: list[str] = []
        self.rows: list[dict[str, str]] = []

    @property
    def columns(self) -> list[str]:
        return self.key_columns + self.result_columns + [STATUS, ERROR]

    def load(self, out_path: Path) -> None:
        """Read earlier rows (from the journal, or seed it from a finished Parquet output)."""
        if self.path.exists():
            with open(self.path, newline="", encoding="utf-8") as f:
                reader = csv.DictReader(f)
                header = reader.fieldnames or []
                rows = list(reader)
        elif out_path != self.path and out_path.exists():
            frame = pd.read_parquet(out_path) if out_path.suffix.lower() == ".parquet" else pd.read_csv(
                out_path, dtype=str, keep_default_na=False)
            header = list(frame.columns)
            rows = [{c: _cell(v) for c, v in zip(header, rec)} for rec in frame.itertuples(index=False)]
        else:
            return
        missing = [c for c in self.key_columns + [STATUS, ERROR] if c not in header]
        if missing:
            raise InputError.one(str(out_path), "columns", header,
                                 f"the columns of this sweep (missing {missing}); a different sweep? "
                                 "remove the file or choose another --out")
        self.result_columns = [c for c in header if c not in self.key_columns and c not in (STATUS, ERROR)]
        # A row without a status is the torn last line of an interrupted write: run it again.
        self.rows = [{c: (r.get(c) or "") for c in self.columns} for r in rows
                     if r.get(STATUS) in ("ok", "error")]
        self._rewrite()  # normalise the header order (and drop a torn last line)

    def text(self) -> str:
        """The rows as CSV text, header first."""
        buf = io.StringIO(newline="")
        writer = csv.DictWriter(buf, fieldnames=self.columns)
        writer.writeheader()
        writer.writerows(self.rows)
        return buf.getvalue()

    def _rewrite(self) -> None:
        write_atomic(self.path, self.text())

    def add(self, record: dict, persist: bool) -> None:
        new = [c for c in record if c not in self.key_columns and c not in (STATUS, ERROR)
               and c not in self.result_columns]
        self.result_columns += new
        row = {c: _cell(record.get(c)) for c in self.columns}
        self.rows.append(row)
        if not persist:
            return
        if new or not self.path.exists():
            self._rewrite()  # a new column: rewrite the file with the wider header
        else:
            try:
                with open(self.path, "a", newline="", encoding="utf-8") as f:
                    csv.DictWriter(f, fieldnames=self.columns).writerow(row)
                    f.flush()
                    os.fsync(f.fileno())
            except OSError as error:
                raise (named(error, self.path) if not error.filename else error) from error

    def drop(self, keys: set[tuple]) -> None:
        self.rows = [r for r in self.rows if self.key(r) not in keys]
        if self.path.exists():
            self._rewrite()

    def key(self, row: Mapping[str, Any]) -> tuple:
        return tuple(_canon(row[c]) for c in self.key_columns)


def _table(rows: list[dict[str, str]], key_columns: list[str], result_columns_hint: list[str]) -> pd.DataFrame:
    """The final table from CSV cells: the same text gives the same frame, whatever the run."""
    seen: dict[str, None] = {}
    for row in rows:  # result columns in order of first non-empty appearance (grid order)
        for c in result_columns_hint:
            if row.get(c, "") != "":
                seen.setdefault(c, None)
    columns = key_columns + list(seen) + [STATUS, ERROR]
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=columns, extrasaction="ignore")
    writer.writeheader()
    writer.writerows(rows)
    text.seek(0)
    frame = pd.read_csv(text, keep_default_na=False, na_values=[""], dtype={STATUS: str, ERROR: str},
                        **_ROUND_TRIP)
    frame[ERROR] = frame[ERROR].fillna("")
    return frame


#: Exact float parsing of CSV text: pandas < 3 needs the round-trip parser; pandas 3 parses
#: exactly by default and deprecates the option.
_ROUND_TRIP = {"float_precision": "round_trip"} if int(pd.__version__.split(".")[0]) < 3 else {}


def _write_parquet(frame: pd.DataFrame, out: Path) -> None:
    write_atomic(out, writer=lambda tmp: frame.to_parquet(tmp, index=False))


# --------------------------------------------------------------------------- runners
def _progress(enabled: bool, total: int, done: int):
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    progress = Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                        TimeRemainingColumn(), console=Console(stderr=True), disable=not enabled)
    task = progress.add_task("sweep", total=total, completed=done)
    return progress, task


def _run_serial(cases: list[SweepCase], evaluate: Evaluator, on_row: Callable[[dict], None]) -> None:
    for case in cases:
        on_row(run_case(case, evaluate))


def _run_dask(cases: list[SweepCase], evaluate: Evaluator, on_row: Callable[[dict], None],
              scheduler_address: str | None, workers: int | None) -> None:
    from distributed import as_completed

    with dask_client(scheduler_address, workers) as client:
        futures = {client.submit(run_case, case, evaluate, pure=False): case for case in cases}
        for future in as_completed(futures):
            case = futures[future]
            try:
                row = future.result()
            except Exception as error:  # the task itself failed (worker lost, unpicklable evaluator)
                row = {**case.row, STATUS: "error", ERROR: _one_line(error)}
            on_row(row)
            future.release()


def run_sweep(instance_path: str | Path, params: Mapping[str, Sequence[Any]], evaluate: Evaluator, *,
              scheduler_address: str | None = None, workers: int | None = None,
              out_path: str | Path | None = None, progress: bool = True,
              fixed: Mapping[str, Any] | None = None, retry_errors: bool = False,
              restart: bool = False) -> pd.DataFrame:
    """Evaluate every case of a parameter grid; one row per case.

    Parameters
    ----------
    instance_path : str or Path
        The scenario file.
    params : mapping of str to list
        Override path -> values; the grid is their Cartesian product (first slowest).
    evaluate : callable
        ``evaluate(scenario_path) -> dict`` of result columns.  Must be picklable
        for Dask (a module-level function or a ``functools.partial`` of one).
    scheduler_address : str, optional
        ``tcp://host:port`` of an existing Dask scheduler (``workers`` is then ignored).
    workers : int, optional
        ``0``: serial, in this process, no Dask.  Else the number of LocalCluster
        worker processes (default 2).
    out_path : str or Path, optional
        ``.csv`` or ``.parquet``.  Rows are journalled as they finish; cases already
        in the output are skipped (resume).  ``None``: nothing written, nothing resumed.
    progress : bool
        A progress bar on stderr.
    fixed : mapping, optional
        Constant columns (e.g. ``{"method": "greedy"}``), part of the resume key but
        not overrides.
    retry_errors : bool
        Evaluate again the cases whose earlier row is an error.
    restart : bool
        Remove an earlier output (and its journal) first instead of resuming it.  Without
        it, an output written by another run (other instance or model file contents,
        other ``fixed`` options, another package version) is refused.

    Returns
    -------
    pandas.DataFrame
        Columns: fixed, parameters, the evaluator's columns, ``status`` (ok/error),
        ``error`` (one line, empty when ok); one row per case, in grid order.  Rows of
        an earlier sweep in ``out_path`` that are not in this grid are kept in the file
        (after this grid's rows) but not returned.
    """
    with contextlib.ExitStack() as stack:   # the output's lock, held to the end
        return _run_sweep(stack, instance_path, params, evaluate, scheduler_address, workers, out_path, progress,
                          fixed, retry_errors, restart)


def _run_sweep(stack, instance_path, params, evaluate, scheduler_address, workers, out_path, progress,
               fixed, retry_errors, restart) -> pd.DataFrame:
    fixed = dict(fixed or {})
    cases = build_cases(instance_path, params, fixed)
    key_columns = list(fixed) + list(params)
    out = Path(out_path) if out_path is not None else None
    if out is not None and out.suffix.lower() not in (".csv", ".parquet"):
        raise InputError.one("--out", "", str(out), "a .csv or .parquet file name")
    journal = _Journal(journal_path(out) if out is not None else Path(os.devnull), key_columns)
    if out is not None:
        check_output_path("--out", out)
        out = through_links(out)
        stack.enter_context(output_lock("--out", out))
        check_resume(out, run_identity(instance_path, {**fixed, "parameters": list(params)}), restart)
        journal.load(out)
    if retry_errors:
        journal.drop({journal.key(r) for r in journal.rows if r[STATUS] != "ok"})
    have = {journal.key(r) for r in journal.rows}
    todo = [c for c in cases if tuple(_canon(v) for v in c.key) not in have]

    bar, task = _progress(progress, len(cases), len(cases) - len(todo))

    def on_row(row: dict) -> None:
        journal.add(row, persist=out is not None)
        bar.advance(task)

    with bar:
        if todo:
            if workers == 0:
                _run_serial(todo, evaluate, on_row)
            else:
                _run_dask(todo, evaluate, on_row, scheduler_address, workers)

    by_key = {journal.key(r): r for r in journal.rows}
    ordered = []
    for case in cases:
        row = dict(by_key.pop(tuple(_canon(v) for v in case.key)))
        row.update({c: _cell(v) for c, v in case.row.items()})  # the grid's spelling of the key
        ordered.append(row)
    frame = _table(ordered, key_columns, journal.result_columns)
    if out is not None:
        # Rows of an earlier sweep in the same file that are not in this grid (another value
        # list, another --method) stay in the file, after this grid's rows.
        kept = ordered + list(by_key.values())
        if out.suffix.lower() == ".parquet":
            _write_parquet(_table(kept, key_columns, journal.result_columns) if by_key else frame, out)
            journal.path.unlink(missing_ok=True)
        else:
            journal.rows = kept
            shown = [c for c in frame.columns if c not in key_columns and c not in (STATUS, ERROR)]
            journal.result_columns = shown + [c for c in journal.result_columns if c not in shown]
            write_atomic(out, journal.text())  # grid order, columns in the table's order
            journal.path.unlink(missing_ok=True)
    return frame


# --------------------------------------------------------------------------- evaluators
def evaluate_battery_reserve(scenario_path: str) -> dict:
    """A cheap real evaluator: the energy each battery holds above its floor [Wh].

    ``reserve_wh = sum over spacecraft of capacity_wh * (1 - degradation_per_year)**mission_year
    * (soc0 - min_soc)``, read back from the loaded (overridden) scenario; also the
    horizon in hours.  For tests and benchmarks of the sweep machinery when the
    scheduler is not wanted.
    """


    scenario = load_scenario(scenario_path)
    reserve = 0.0
    for sc in scenario.spacecraft:
        b = sc.model.battery
        capacity = b.capacity_wh * (1.0 - b.degradation_per_year) ** sc.mission_year
        reserve += capacity * (sc.soc0 - b.min_soc)
    return {"reserve_wh": reserve, "horizon_h": scenario.duration_s / 3600.0}


def evaluate_access(scenario_path: str) -> dict:
    """A real precompute evaluator: propagate, find access windows and eclipses (no scheduler).

    Columns: ``contact_s`` (total access time over all satellite-station pairs) [s],
    ``n_windows``, ``eclipse_s`` (total umbra time) [s], and ``contact_s[<station>]``
    per station.  For benchmarks of the sweep machinery at the cost of a real
    geometry pass.
    """

    geometry = compute_geometry(load_scenario(scenario_path), progress=False)
    row: dict[str, Any] = {
        "contact_s": float(sum(w.duration_s for w in geometry.windows)),
        "n_windows": len(geometry.windows),
        "eclipse_s": float(sum((e.exit_utc - e.entry_utc).total_seconds() for e in geometry.eclipses)),
    }
    for name in geometry.station_names:
        row[f"contact_s[{name}]"] = float(sum(w.duration_s for w in geometry.windows if w.station == name))
    return row


#: ``end_energy`` rules of :func:`evaluate_case` for the optimisers.
END_ENERGY = ("perpetual", "greedy", "free")


def evaluate_case(scenario_path: str, method: str = "greedy", fidelity: str = "topological",
                  end_energy: str = "perpetual", traces: bool = False) -> dict:
    """The default sweep evaluator: build the schedule problem, solve with ``method``, replay.

    Returns :func:`~swarmsched.uncertainty.montecarlo.trace_metrics` of the replay
    (downlinked bits, min and final SoC, perpetuity, violations, solver status - "heuristic"
    for greedy).  ``end_energy`` (optimisers only): ``perpetual`` (end >= start, seed 002
    Eq. 12), ``greedy`` (end >= the greedy plan's replayed end energy: ``compare``'s rule,
    under which greedy's plan is feasible and the optimum >= greedy) or ``free``.
    ``traces`` adds a ``trace`` column: the energy / SoC / cumulative data series as JSON
    (:func:`swarmsched.uncertainty.figures.trace_series`) for Fig. 5-style plots.
    """

    if end_energy not in END_ENERGY:
        raise InputError.one("--end-energy", "", end_energy, "one of " + ", ".join(END_ENERGY))
    problem = build_problem(load_scenario(scenario_path))
    if method in ("greedy", "energy-aware", "rolling"):
        schedule = solve(problem, method, fidelity=fidelity)    # a heuristic's own rule: off
    elif end_energy == "perpetual":
        schedule = solve(problem, method, fidelity=fidelity, perpetual="cyclic")
    elif end_energy == "free":
        schedule = solve(problem, method, fidelity=fidelity, perpetual="off")
    else:
        # greedy's end energy as the planners count it (ScheduleProblem.planning_view)
        g = simulate(problem.planning_view(), solve(problem, "greedy", fidelity=fidelity))
        schedule = solve(problem, method, fidelity=fidelity, perpetual="off", end_energy_j=g.final_energy_j)
    trace = simulate(problem, schedule)
    row = trace_metrics(trace, schedule)
    if traces:
        row["trace"] = trace_json(trace_series(trace, problem.step_s, floor_j=problem.battery_min_j))
    return row


def _default_out(instance_path: str | Path) -> Path:
    return Path(f"{Path(instance_path).stem}-sweep.csv")


def plot_sweep(frame: pd.DataFrame, params: Sequence[str], out: str | Path) -> str:
    """Line (one parameter) or heat map (two or more: the first two, others averaged) of the
    first numeric result column; written through a temporary file.  Returns the column plotted."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = frame[frame[STATUS] == "ok"]
    candidates = [c for c in frame.columns if c not in params and c not in (STATUS, ERROR)
                  and pd.api.types.is_numeric_dtype(frame[c]) and not pd.api.types.is_bool_dtype(frame[c])]
    if not candidates or ok.empty:
        raise InputError.one("--plot", "", str(out), "a sweep with at least one ok case and a numeric result column")
    column = candidates[0]
    fig, ax = plt.subplots(figsize=(6, 4))
    if len(params) == 1:
        data = ok.sort_values(params[0])
        ax.plot(data[params[0]], data[column], marker="o")
        ax.set_xlabel(params[0])
        ax.set_ylabel(column)
    else:
        table = ok.pivot_table(index=params[1], columns=params[0], values=column, aggfunc="mean")
        image = ax.imshow(table.to_numpy(dtype=float), origin="lower", aspect="auto")
        ax.set_xticks(range(len(table.columns)), [str(v) for v in table.columns])
        ax.set_yticks(range(len(table.index)), [str(v) for v in table.index])
        ax.set_xlabel(params[0])
        ax.set_ylabel(params[1])
        fig.colorbar(image, ax=ax, label=column + (" (mean over other parameters)" if len(params) > 2 else ""))
    ax.set_title(f"{column} over the sweep")
    fig.tight_layout()
    save_figure(fig, Path(out))
    return column
