"""``swarmsched solve``, ``swarmsched compare`` and ``swarmsched bound``: a thin layer
over :mod:`swarmsched.solvers` (plan, compare), :mod:`swarmsched.judge` and :mod:`swarmsched.report`.

Every figure printed or written comes from the replay, never from an optimiser's
objective.  Exit codes (:data:`swarmsched.judge.status.EXIT_CODES`): 0 a plan without
violations; 1 infeasible, violating, or no plan; 2 bad input (one line, nothing
written).  ``--f-dr`` replaces every radio's data-rate factor (it does not multiply the
scenario's).
"""
from __future__ import annotations

import contextlib
import math
import re
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import Optional

import numpy as np
import typer

from swarmsched.cli.app import app, hold_output, phase
from swarmsched.comms.rainfade import CONFIDENCE_RANGE
from swarmsched.errors import InputError, Interrupted
from swarmsched.files import check_output_dir, check_output_path, run_folder, run_identity, write_atomic
from swarmsched.jsonout import dumps
from swarmsched.judge.status import has_plan
from swarmsched.ops.assumptions import assumption_lines, plan_assumptions
from swarmsched.ops.inputs import parse_utc
from swarmsched.ops.state import STATE_MAX_AGE_S
from swarmsched.report.console import compare_csv, compare_table
from swarmsched.scenario import load_scenario

_DURATION = re.compile(r"^\s*([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)\s*([smhd]?)\s*$")
_UNIT_S = {"": 1.0, "s": 1.0, "m": 60.0, "h": 3600.0, "d": 86400.0}
DURATION_HELP = "a duration > 0 like 86400, 86400s, 90m, 24h or 1d"

#: seed 002 Sec. V-A: Eq. 16 for RAX, 303 Mbit/day over UHF and 670 Mbit/day over S-band.
PAPER_CMAX_BITS = {"uhf": 303e6, "sband": 670e6}
#: The scenario ``reference`` that says an instance is seed 002's RAX case.
PAPER_REFERENCE = "seed-002"


def paper_cmax_bits(scenario) -> dict:
    """seed 002's Eq. 16 figures per radio when the scenario reproduces that paper's RAX case
    (``reference: seed-002`` and every spacecraft the RAX model), else ``{}``."""
    same = getattr(scenario, "reference", None) == PAPER_REFERENCE and all(
        getattr(sc.model, "name", None) == "RAX" for sc in scenario.spacecraft)
    return dict(PAPER_CMAX_BITS) if same else {}


def parse_duration(text: str, option: str = "--horizon") -> float:
    """Seconds from ``86400``, ``86400s``, ``90m``, ``24h``, ``1d``; InputError otherwise."""
    m = _DURATION.match(str(text))
    if not m:
        raise InputError.one(option, "duration", text, DURATION_HELP)
    value = float(m.group(1)) * _UNIT_S[m.group(2)]
    if not (math.isfinite(value) and value > 0):
        raise InputError.one(option, "duration", text, DURATION_HELP)
    return value


def _check_options(method, options, horizon, step, f_dr, judge="auto"):
    """The solve options (:func:`swarmsched.solvers.reductions.check_options`, the rule the
    method plans to filled in) and the horizon [s] (None: the scenario's), or InputError."""
    from swarmsched.solvers.reductions import check_options
    options = check_options(method, options)
    if judge not in JUDGES:
        raise InputError.one("--judge", "judge", judge, "one of " + ", ".join(JUDGES))
    horizon_s = parse_duration(horizon) if horizon is not None else None
    if step is not None and not (math.isfinite(step) and step > 0):
        raise InputError.one("--step", "step", step, "seconds > 0 (and at most the horizon)")
    if step is not None and horizon_s is not None and step > horizon_s:
        raise InputError.one("--step", "step", step, f"seconds in (0, horizon = {horizon_s:g} s]")
    if f_dr is not None and not (math.isfinite(f_dr) and f_dr > 0):
        raise InputError.one("--f-dr", "data-rate factor", f_dr, "a factor > 0")
    return options, horizon_s


def _options(fidelity, time_limit, mip_gap, **fields):
    """:class:`~swarmsched.solvers.reductions.SolveOptions` from the command line's values
    (an unset ``--mip-gap`` keeps the default)."""
    from swarmsched.solvers.reductions import SolveOptions
    return SolveOptions.of(fidelity=fidelity, time_limit_s=time_limit, **fields,
                           **({"mip_gap": mip_gap} if mip_gap is not None else {}))


#: Which replay judges the plan and gives the headline figures: ``auto`` (the fine replay
#: where its work estimate allows, else the step replay), the step replay (the problem's
#: arrays) or the fine replay (1 s, geometry recomputed; its work estimate refuses horizons
#: beyond its limit).
JUDGES = ("auto", "step", "fine")


def _load(instance: str, horizon_s, step, f_dr, fidelity="topological", link_confidence=None,
          truncate_at_decay: bool = False):
    from swarmsched.problem.build import build
    if not Path(instance).is_file():
        raise InputError.one(instance, "", instance, "an existing scenario YAML file (instances/*.yaml)")
    sc = load_scenario(instance)
    dur = horizon_s if horizon_s is not None else float(sc.duration_s)
    if step is not None and step > dur:
        raise InputError.one("--step", "step", step, f"seconds in (0, horizon = {dur:g} s]")
    built = build(sc, fidelity=fidelity, horizon_s=horizon_s, step_s=step, f_dr=f_dr, link_confidence=link_confidence,
                  truncate_at_decay=truncate_at_decay)
    _say_truncation(built)
    return built


#: Help texts of the daily-loop options ``solve``, ``compare`` and ``conops`` share.
START_HELP = "start of the plan, UTC (2025-03-20T06:00:00Z; default: the scenario's start_utc)"
STATE_HELP = ("telemetry CSV / JSON records (satellite,utc,soc[,energy_wh,raw_bits,processed_bits]): "
              "the latest row per satellite at or before --start is the start state")
STATE_AGE_HELP = "largest age of the state at --start (default 6h)"
TLE_FILE_HELP = "TLE / 3LE or OMM (.json/.csv/.xml) file replacing every orbit of the scenario"


def _load_day(instance, horizon, step, f_dr, fidelity, start=None, state=None, state_max_age=None,
              tle_file=None, keep=None, freeze=None, link_confidence=None, truncate_at_decay: bool = False,
              judge: str = "auto", split: bool = False):
    """The day's problem (:func:`swarmsched.ops.day.prepare_day`) from the command-line options;
    a horizon cut at a decay, and a judge that the work estimate turned to the step replay,
    are said on stderr."""
    from swarmsched.ops.day import prepare_day
    day = prepare_day(instance, fidelity=fidelity, horizon_s=parse_duration(horizon) if horizon else None,
                      step_s=step, f_dr=f_dr, start_utc=parse_utc(start) if start else None, element_file=tle_file,
                      state_file=state, keep=keep, freeze_s=parse_duration(freeze, "--freeze") if freeze else None,
                      state_max_age_s=parse_duration(state_max_age, "--state-max-age") if state_max_age
                      else STATE_MAX_AGE_S, link_confidence=link_confidence, truncate_at_decay=truncate_at_decay,
                      judge=judge, split=split)
    _say_truncation(day.built)
    if day.judge_note:
        print(day.judge_note, file=sys.stderr)
    return day


def _say_truncation(built) -> None:
    for note in built.notes:
        if note.startswith("horizon truncated"):
            print(f"warning: {note}", file=sys.stderr)


def _assumed(summ: dict, day, perpetual: str) -> dict:
    """``summ`` with the plan's ``assumptions`` (:func:`swarmsched.ops.assumptions.plan_assumptions`)."""
    summ["assumptions"] = plan_assumptions(day.built.scenario, perpetual=perpetual, judge=summ["judge"],
                                           state=day.state, frozen=day.frozen)
    return summ


def _fine(built, schedule, judge: str):
    """The fine replay's summary, or None when the judge is the step replay (``auto``: the
    fine replay where it applies, :func:`swarmsched.judge.fine.resolve_judge`)."""
    from swarmsched.judge.fine import fine_judge, resolve_judge
    if resolve_judge(judge, built, schedule) == "step":
        return None
    return fine_judge(built, schedule).summary()


def _console():
    from swarmsched.cli.app import console
    return console()


def _pct(x) -> str:
    from swarmsched.report.console import fixed
    return fixed(None if x is None else 100.0 * x, 2)


#: A fleet of more satellites than this shows on the console its :data:`FLEET_TABLE_LOWEST`
#: satellites of lowest state of charge and a row for the whole fleet (every satellite in
#: summary.json and the tables of --out).
FLEET_TABLE_ROWS = 12
FLEET_TABLE_LOWEST = 5


def _counted(reason: str, shown: int = 2) -> str:
    """A reason made of many "; "-joined parts (one per satellite) cut to its first ``shown``
    and a count of the rest (the whole reason is in summary.json)."""
    parts = reason.split("; ")
    if len(parts) <= shown + 1:
        return reason
    return "; ".join(parts[:shown]) + f"; and {len(parts) - shown} more (each in summary.json)"


def _print_summary(summ: dict, schedule, trace, built, out_dir=None, written=None) -> None:
    from rich.markup import escape

    from swarmsched.report.console import fitted_table, fixed
    from swarmsched.report.tables import pass_rows
    con = _console()
    kind = " (relaxation: a bound, not a plan to fly)" if summ.get("relaxation") else ""
    passes = pass_rows(built, schedule, trace)
    cells = []
    sats = summ["per_satellite"]
    shown = sats if len(sats) <= FLEET_TABLE_ROWS else dict(
        sorted(sats.items(), key=lambda kv: kv[1]["min_soc"])[:FLEET_TABLE_LOWEST])
    for name, v in shown.items():
        n_used = sum(1 for r in passes if r["satellite"] == name and r["used"])
        n_all = sum(1 for r in passes if r["satellite"] == name)
        cells.append([name, fixed(v["downlinked_bits"] / 1e6), fixed(v["collected_bits"] / 1e6),
                      fixed(v["onboard_end_bits"] / 1e6), _pct(v["initial_soc"]), _pct(v["min_soc"]),
                      _pct(v["final_soc"]), f"{n_used}/{n_all}"])
    if len(shown) < len(sats):
        vals = list(sats.values())
        total = lambda key: fixed(sum(v[key] for v in vals) / 1e6)
        low = lambda key: _pct(min(v[key] for v in vals))
        cells.append([f"all {len(vals)} (lowest SoC)", total("downlinked_bits"), total("collected_bits"),
                      total("onboard_end_bits"), low("initial_soc"), low("min_soc"), low("final_soc"),
                      f"{sum(1 for r in passes if r['used'])}/{len(passes)}"])
    t = fitted_table(f"{summ['instance']}: {summ['method']}{kind} / {summ['fidelity']} / {summ['perpetual_label']} "
                     f"-> {summ['status']}", ["satellite", "downlinked\n[Mbit]", "collected\n[Mbit]",
                                              "on board at\nend [Mbit]", "start\nSoC [%]", "min\nSoC [%]",
                                              "final\nSoC [%]", "passes\nused"], cells)
    con.print(t)
    bound = summ["bound_bits"]
    con.print(f"downlinked ({summ['judge']} replay): {summ['downlinked_bits'] / 1e6:.3f} Mbit; utility "
              f"{summ['utility'] / 1e6:.3f} Mbit"
              + (f"; solver bound{' (on the guaranteed utility)' if summ.get('robust') else ''} {bound / 1e6:.3f} Mbit"
                 if bound is not None else "")
              + (f"; MIP gap {summ['mip_gap']:.2e}" if summ["mip_gap"] is not None else ""))
    fine = summ.get("fine")
    if fine:
        step = summ["step"]
        con.print(escape(f"step replay ({built.problem.step_s:g} s): "
                         f"{step['downlinked_bits'] / 1e6:.3f} Mbit, min SoC {_pct(step['min_soc'])} %, final SoC "
                         f"{_pct(step['final_soc'])} %, {step['violations']} violation(s); fine minus step: "
                         f"{(fine['downlinked_bits'] - step['downlinked_bits']) / 1e6:+.3f} Mbit, min SoC "
                         f"{100 * (min(fine['min_soc']) - step['min_soc']):+.2f} points"))
    for note in summ["notes"]:
        if note.startswith("link law:"):
            con.print(escape(note))
    con.print(f"violations in the replay: {summ['violations']}; build {summ['build_seconds']:.2f} s, "
              f"solve {summ['solve_seconds']:.2f} s")
    for v in summ["violation_list"][:10]:
        con.print(escape(f"  {v['kind']}: {v['satellite']} {v['utc']}: {v['amount']:.6g} {v['unit']}"))
    if schedule.reason:
        con.print(escape(f"reason: {_counted(schedule.reason)}"))
    for note in built.notes:
        if note.startswith("horizon truncated"):
            con.print(escape(f"note: {note}"))
    if summ.get("relaxation"):
        con.print(escape(f"relaxation: {summ['relaxation']}; a bound on what the MILP can plan: no commands.csv "
                         "or passes.ics"))
    for fade in (summ.get("link_confidence") or {}).get("fades", []):
        con.print(escape(f"link confidence {100 * summ['link_confidence']['confidence']:g} %: {fade['radio']} to "
                         f"{fade['station']} holds {fade['fade_db_at_mask']:.2f} dB of rain fade at its mask, "
                         f"{fade['fade_db_at_zenith']:.2f} dB at zenith (ITU-R P.618, exceeded "
                         f"{fade['exceedance_percent']:.3g} % of the year)"))
    rob = summ.get("robust")
    if rob:
        con.print(escape(f"if any {rob['budget']} pass(es) are lost: nominal {rob['nominal_bits'] / 1e6:.3f} Mbit, "
                         f"guaranteed {rob['guaranteed_bits'] / 1e6:.3f} Mbit; {rob['patterns']} of "
                         f"{rob['patterns_total']} loss patterns replayed, {rob['violating_patterns']} with a violation, "
                         f"min SoC {_pct(rob['min_soc'])} %, at most {rob['max_onboard_end_bits'] / 1e6:.3f} Mbit on board at the end"))
    if summ.get("assumptions"):
        for line in assumption_lines(summ["assumptions"]):
            con.print(escape(f"assumed: {line}"))
    if out_dir is not None:
        con.print(escape(f"written: {out_dir}/ ({', '.join(written or [])})"))


#: What an interrupted solve writes at once: the plan, its summary and its problem (the
#: tables and products that take seconds more on a long horizon are left out, and listed).
INTERRUPTED_FILES = ("schedule.csv", "summary.json", "problem.npz", "schedule.npz")


def _write_outputs(out: Path, built, schedule, trace, summ, plot: bool, force: bool = False,
                   options: dict | None = None, day=None) -> list[str]:
    """The run's files, written into a temporary folder that then replaces ``out`` as a whole;
    returns their names."""
    from swarmsched.report.products import PRODUCT_NAMES, write_plan_products
    from swarmsched.report.tables import dumps, pass_rows, rows_to_csv, schedule_csv, timeline_rows
    full = dict(summ)
    full.update({"f_dr": built.f_dr,
                 "final_energy_j": {n: float(trace.energy_j[s, -1]) for s, n in enumerate(built.problem.satellite_names)},
                 "objective_bits": float(schedule.objective_bits) if np.isfinite(schedule.objective_bits) else None})
    full["identity"] = run_identity(summ["instance"], options or {},
                                    horizon_s=float(built.scenario.duration_s), step_s=float(built.problem.step_s))
    if day is not None:
        from swarmsched.ops.day import identity_inputs
        full["identity"]["inputs"] = identity_inputs(day)
    tables = {"schedule.csv": schedule_csv, "passes.csv": lambda *a: rows_to_csv(pass_rows(*a)),
              "timeline.csv": lambda *a: rows_to_csv(timeline_rows(*a))}
    names = list(tables) + ["summary.json", "problem.npz", "schedule.npz", *PRODUCT_NAMES]
    if schedule.status == "interrupted":
        names = list(INTERRUPTED_FILES)
        full["files_not_written"] = [n for n in list(tables) + list(PRODUCT_NAMES) if n not in names]
    with run_folder(out, force) as tmp:
        for name in names:
            if name in tables:
                write_atomic(tmp / name, tables[name](built, schedule, trace))
        write_atomic(tmp / "summary.json", dumps(full) + "\n")
        write_atomic(tmp / "problem.npz", built.problem.to_npz_bytes())
        write_atomic(tmp / "schedule.npz", schedule.to_npz_bytes())
        if schedule.status != "interrupted":
            names = [n for n in names if n not in PRODUCT_NAMES] + [
                Path(p).name for p in write_plan_products(tmp, built, schedule, trace, summ)]
        if plot:
            from swarmsched.report.figures import write_figures
            names += [Path(p).name for p in write_figures(tmp, built, schedule, trace) or []]
    return names


def _exit_for(schedule, out=None) -> None:
    from swarmsched.judge.status import EXIT_CODES, is_clean
    if schedule.status == "interrupted":
        bound, gap = schedule.bound_bits, schedule.mip_gap
        figures = ", ".join(x for x in (
            f"solver bound {bound / 1e6:.3f} Mbit" if bound is not None and np.isfinite(bound) else "",
            f"MIP gap {gap:.2e}" if gap is not None and np.isfinite(gap) else "") if x)
        kept = f"written to {out}/ with status interrupted" if out is not None else "not written (no --out)"
        raise Interrupted(f"interrupted: the solver stopped; the best plan found so far"
                          f"{' (' + figures + ')' if figures else ''} is {kept}")
    if not is_clean(schedule.status) and schedule.reason:
        print(f"status {schedule.status}: {schedule.reason}", file=sys.stderr)
    code = EXIT_CODES.get(schedule.status, 1)
    if code:
        raise typer.Exit(code=code)


def _remaining(time_limit, t0):
    if time_limit is None:
        return None
    return max(float(time_limit) - (time.perf_counter() - t0), 1e-3)


@app.command()
def solve(
    instance: str = typer.Argument(..., help="scenario file (instances/*.yaml)"),
    method: str = typer.Option("milp", "--method", help="milp (default: discrete rates, set-up, minimum pass) | lp (the relaxation: a bound, no commands) | conic | greedy | energy-aware | rolling | decompose"),
    fidelity: str = typer.Option("topological", "--fidelity", help="maximum | topological | actualized"),
    horizon: Optional[str] = typer.Option(None, "--horizon", help="horizon: 86400, 86400s, 90m, 24h, 1d (default: the scenario's)"),
    step: Optional[float] = typer.Option(None, "--step", help="step [s] (default: the scenario's)"),
    f_dr: Optional[float] = typer.Option(None, "--f-dr", help="data-rate factor for every radio [ratio] (replaces the scenario's)"),
    time_limit: Optional[float] = typer.Option(None, "--time-limit", help="wall-clock budget of the program's build, the solve and the replay [s]"),
    mip_gap: Optional[float] = typer.Option(None, "--mip-gap", help="relative MIP gap [fraction], in [0, 1) (default 1e-4)"),
    perpetual: Optional[str] = typer.Option(None, "--perpetual", help="sustain (default of the optimal and fleet methods: start from the scenario's state, end with at least the lower of the start energy and the steady-state level) | cyclic (the steady state: start chosen, end >= start) | from-start | off (default of the heuristics, the only rule they plan to)"),
    one_mode_per_step: bool = typer.Option(False, "--one-mode-per-step", help="milp: one mode per step (binary duty cycles; for short horizons)"),
    exclusivity: str = typer.Option("step", "--exclusivity", help="lp | milp: station sharing per step (hand-over at any step end) or per contact (hand-over where a pass starts or stops); decompose always uses contacts"),
    orbits: int = typer.Option(2, "--orbits", help="rolling: orbits planned ahead [count]"),
    judge: str = typer.Option("auto", "--judge", help="replay that judges the plan: auto (default: fine where its work estimate allows, a week of ten satellites; else step) | step | fine (1 s, geometry recomputed)"),
    truncate_at_decay: bool = typer.Option(False, "--truncate-at-decay", help="plan only up to the last step a decaying satellite can be propagated (said in every product); otherwise such a satellite is refused"),
    export: Optional[str] = typer.Option(None, "--export", help="also write the LP/MILP as FILE.mps or FILE.lp"),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="decompose: address of an existing Dask scheduler (tcp://host:8786)"),
    workers: Optional[int] = typer.Option(None, "--workers", help="decompose: LocalCluster worker processes [count] (default 2; 0: serial)"),
    out: Optional[str] = typer.Option(None, "--out", help="folder for schedule.csv, passes.csv, timeline.csv, summary.json, problem.npz, commands.csv, passes.ics, report.html (replaced as a whole)"),
    force: bool = typer.Option(False, "--force", help="replace an --out folder that already holds files"),
    plot: bool = typer.Option(False, "--plot", help="also energy/data/rates/modes PNGs in --out"),
    as_json: bool = typer.Option(False, "--json", help="print the summary as JSON (docs/json-schema/solve.json)"),
    start: Optional[str] = typer.Option(None, "--start", help=START_HELP),
    state: Optional[str] = typer.Option(None, "--state", help=STATE_HELP),
    state_max_age: Optional[str] = typer.Option(None, "--state-max-age", help=STATE_AGE_HELP),
    tle_file: Optional[str] = typer.Option(None, "--tle-file", help=TLE_FILE_HELP),
    keep: Optional[str] = typer.Option(None, "--keep", help="a solve --out folder whose commands fly unchanged over --freeze"),
    freeze: Optional[str] = typer.Option(None, "--freeze", help="span from --start kept from --keep (90m, 3h; whole steps)"),
    robust_passes: int = typer.Option(0, "--robust-passes", help="lp/milp: plan for the most data guaranteed if any G passes are lost (a pass-loss budget) [count]; the summary gives nominal and guaranteed figures"),
    link_confidence: Optional[float] = typer.Option(None, "--link-confidence", help="each X/Ka-band link's rate closes with this probability [fraction] (ITU-R P.618 rain fade at 1 - confidence)"),
) -> None:
    """Plan an instance and replay the plan; every figure comes from the replay."""
    from swarmsched.ops.day import plan_day
    from swarmsched.report.tables import summary
    options, _ = _check_options(method, _options(
        fidelity, time_limit, mip_gap, perpetual=perpetual, one_mode_per_step=one_mode_per_step,
        exclusivity=exclusivity, orbits=orbits, robust_passes=robust_passes, scheduler_address=scheduler,
        workers=workers, export_path=export), horizon, step, f_dr, judge)
    if plot and out is None:
        raise InputError.one("--plot", "output directory", None, "--out DIR (the figures go there)")
    if out is not None:
        hold_output("--out", out)        # one run at a time into one folder, from the check to the end
        check_output_dir("--out", out, force)
    if link_confidence is not None and not CONFIDENCE_RANGE[0] <= link_confidence <= CONFIDENCE_RANGE[1]:
        raise InputError.one("--link-confidence", "", link_confidence,
                             "a probability in [0.95, 0.99999] (ITU-R P.618 exceedances 0.001-5 %), e.g. 0.99")
    if export is not None:
        check_output_path("--export", export)
        exported_before = Path(export).stat().st_mtime_ns if Path(export).is_file() else None
    with phase("geometry, power and the problem's arrays"):
        day = _load_day(instance, horizon, step, f_dr, fidelity, start, state, state_max_age, tle_file, keep, freeze,
                        link_confidence, truncate_at_decay, judge, split=method == "decompose")
        built = day.built
    t0 = time.perf_counter()   # the time limit covers the program's build, the solve and the replay
    from swarmsched.program.model import keep_interrupted
    from swarmsched.progress import progress_lines
    keep_plan = keep_interrupted() if method in ("lp", "milp") else contextlib.nullcontext()
    with phase(f"{method}: build, solve and replay"), keep_plan, progress_lines(not as_json):   # Ctrl-C in HiGHS: the plan so far
        # --export: the program solved, after every reduction, written by the solve itself
        schedule, trace = plan_day(day, method, replace(options, time_limit_s=_remaining(time_limit, t0)))
    if export is not None and (not Path(export).is_file() or Path(export).stat().st_mtime_ns == exported_before):
        print(f"warning: --export: no program was built to write to {export} (the time limit ran out first)",
              file=sys.stderr)
    with phase("the judge's replay"):
        fine = _fine(built, schedule, day.judge if schedule.status != "interrupted" else "step")
    summ = _assumed(summary(instance, built, schedule, trace, judge="fine" if fine else "step", fine=fine), day,
                    schedule.perpetual)
    if robust_passes and has_plan(schedule):
        from swarmsched.uncertainty.passloss import guaranteed
        with phase(f"replays through the loss patterns of {robust_passes} lost passes"):
            summ["robust"] = guaranteed(built.problem, schedule, robust_passes)
    if link_confidence is not None:
        summ["link_confidence"] = {k: v for k, v in built.link_margin.items() if k != "fade_db"}
    written = None
    if out is not None:
        with phase("report: tables, products and figures"):
            written = _write_outputs(Path(out), built, schedule, trace, summ, plot, force,
                           dict(method=method, fidelity=fidelity, f_dr=f_dr, time_limit=time_limit, mip_gap=mip_gap,
                                perpetual=options.perpetual, exclusivity=exclusivity, one_mode_per_step=one_mode_per_step, orbits=orbits, judge=judge,
                                plot=plot, start=start, state_max_age=state_max_age, freeze=freeze, robust_passes=robust_passes,
                                link_confidence=link_confidence, truncate_at_decay=truncate_at_decay), day)
    if as_json:
        print(dumps(summ, allow_nan=False))
    else:
        _print_summary(summ, schedule, trace, built, out, written)
    _exit_for(schedule, out)


def _compare_json(instance, built, rows, judge: str = "step") -> dict:
    from swarmsched.report.tables import SCHEMA_VERSION, pass_rows, summary
    out = []
    for r in rows:
        fine = _fine(built, r.schedule, judge) if has_plan(r.schedule) else None
        sm = summary(instance, built, r.schedule, r.trace, judge="fine" if fine else "step", fine=fine)
        sm.update({"plan": r.name, "kind": r.kind, "assumption": r.assumption, "seconds": r.seconds,
                   "passes_used": sum(1 for x in pass_rows(built, r.schedule, r.trace) if x["used"]), **r.extra})
        out.append(sm)
    return {"schema_version": SCHEMA_VERSION, "instance": instance, "rows": out}


@app.command()
def compare(
    instance: str = typer.Argument(..., help="scenario file (instances/*.yaml)"),
    fidelity: str = typer.Option("topological", "--fidelity", help="maximum | topological | actualized"),
    horizon: Optional[str] = typer.Option(None, "--horizon", help="horizon (default: the scenario's)"),
    step: Optional[float] = typer.Option(None, "--step", help="step [s]"),
    f_dr: Optional[float] = typer.Option(None, "--f-dr", help="data-rate factor for every radio [ratio]"),
    time_limit: Optional[float] = typer.Option(None, "--time-limit", help="solver time limit per plan [s]"),
    mip_gap: Optional[float] = typer.Option(None, "--mip-gap", help="relative MIP gap [fraction], in [0, 1)"),
    orbits: int = typer.Option(2, "--orbits", help="rolling: orbits planned ahead [count]"),
    judge: str = typer.Option("auto", "--judge", help="replay that judges every plan: auto (default: fine where its work estimate allows; else step) | step | fine (1 s, geometry recomputed)"),
    truncate_at_decay: bool = typer.Option(False, "--truncate-at-decay", help="plan only up to the last step a decaying satellite can be propagated (said in every product); otherwise such a satellite is refused"),
    wide: bool = typer.Option(False, "--wide", help="every column on the console (the default fits a 100-column terminal)"),
    csv_out: Optional[str] = typer.Option(None, "--csv", help="also write every column of every plan to this CSV file (units as the keys say)"),
    as_json: bool = typer.Option(False, "--json", help="print {schema_version, instance, rows: [...]}"),
    start: Optional[str] = typer.Option(None, "--start", help=START_HELP),
    state: Optional[str] = typer.Option(None, "--state", help=STATE_HELP),
    state_max_age: Optional[str] = typer.Option(None, "--state-max-age", help=STATE_AGE_HELP),
    tle_file: Optional[str] = typer.Option(None, "--tle-file", help=TLE_FILE_HELP),
) -> None:
    """Every baseline (greedy, energy-aware, rolling) beside the LP bound and the MILP,
    from the scenario's state and as the steady state (cyclic)."""
    from rich.markup import escape

    from swarmsched.solvers.compare import compare_plans
    _check_options(None, _options(fidelity, time_limit, mip_gap, orbits=orbits), horizon, step, f_dr, judge)
    if csv_out is not None:
        if Path(csv_out).suffix.lower() != ".csv":
            raise InputError.one("--csv", "", csv_out, "a .csv file name")
        check_output_path("--csv", csv_out)
    with phase("geometry, power and the problem's arrays"):
        day = _load_day(instance, horizon, step, f_dr, fidelity, start, state, state_max_age, tle_file,
                        truncate_at_decay=truncate_at_decay, judge=judge)
        built = day.built
    with phase("every baseline and the optimum: build, solve and replay"):
        rows = compare_plans(built.problem, fidelity, time_limit_s=time_limit, mip_gap=mip_gap, orbits=orbits)
    with phase("replays and summaries"):
        doc = _compare_json(instance, built, rows, day.judge)
        used = "fine" if any("fine" in sm for sm in doc["rows"]) else "step"
        doc["assumptions"] = _assumed({"judge": used}, day, "per row")["assumptions"]
    if as_json:
        print(dumps(doc, allow_nan=False))
        return
    if csv_out is not None:
        write_atomic(csv_out, compare_csv(doc))
    t = compare_table(doc, f"{instance}: {fidelity}", wide=wide, fine=any("fine" in sm for sm in doc["rows"]))
    con = _console()
    con.print(t)
    for sm in doc["rows"]:
        con.print(escape(f"{sm['plan']}: {sm['assumption']}"))
    for r in rows:
        if r.schedule.reason:
            con.print(escape(f"{r.name}: {r.schedule.status}: {r.schedule.reason}"))
    for line in assumption_lines(doc["assumptions"]):
        con.print(escape(f"assumed: {line}"))


@app.command()
def bound(
    instance: str = typer.Argument(..., help="scenario file (instances/*.yaml)"),
    horizon: Optional[str] = typer.Option(None, "--horizon", help="horizon (default: the scenario's)"),
    step: Optional[float] = typer.Option(None, "--step", help="step [s]"),
    f_dr: Optional[float] = typer.Option(None, "--f-dr", help="data-rate factor for every radio [ratio]"),
    as_json: bool = typer.Option(False, "--json", help='print {"radios": {NAME: {"cmax_bits"}}, "horizon_s"} (docs/json-schema/bound.json)'),
) -> None:
    """The seed 002 Eq. 16 capacity per radio: (eta_sol P_sol - P_op) T / (K_pr + 1/alpha)."""
    _, horizon_s = _check_options(None, _options("topological", None, None), horizon, step, f_dr)
    built = _load(instance, horizon_s, step, f_dr)
    from swarmsched.problem.bound import bound_terms
    terms = bound_terms(built)
    if as_json:
        print(dumps({"radios": terms["radios"], "horizon_s": terms["horizon_s"]}, allow_nan=False))
        return
    from rich.table import Table
    con = _console()
    paper_bits = paper_cmax_bits(built.scenario)
    for row in terms["per_satellite"]:
        t = Table(title=(f"{row['satellite']}: Eq. 16 over {terms['horizon_s'] / 3600:g} h; eta_sol P_sol = "
                         f"{row['p_sol_w']:.3f} W ({row['nominal_mode']} attitude, horizon mean), "
                         f"P_op = {row['p_op_w']:.3f} W, K_pr = {row['k_pr_j_per_bit']:.4g} J/bit"))
        from rich.markup import escape
        for c in ("radio", "rate [bit/s]", "P_dl [W]", "alpha [bit/J]", "C_max [Mbit]") + (
                ("seed 002 [Mbit/day]",) if paper_bits else ()):
            t.add_column(escape(c), justify="left" if c == "radio" else "right")
        for rn, v in row["radios"].items():
            paper = paper_bits.get(rn)
            t.add_row(rn, f"{v['rate_bps']:.6g}", f"{v['p_dl_w']:.3g}", f"{v['alpha_bpj']:.6g}",
                      f"{v['cmax_bits'] / 1e6:.2f}", *(("-" if paper is None else f"{paper / 1e6:.0f}",)
                                                       if paper_bits else ()))
        con.print(t)
        rs = list(row["radios"].values())
        if paper_bits and len(rs) == 2 and min(r["cmax_bits"] for r in rs) > 0:
            hi, lo = max(r["cmax_bits"] for r in rs), min(r["cmax_bits"] for r in rs)
            con.print(f"capacity ratio {hi / lo:.3f} (seed 002 RAX: 670 / 303 = {670 / 303:.3f})")
