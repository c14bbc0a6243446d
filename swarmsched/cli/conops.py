"""``swarmsched drag`` (seed 000 Sec. VI) and ``swarmsched conops`` (the timeline planner).

Thin layer over :mod:`swarmsched.conops`; the exit code is the status's
(:data:`swarmsched.judge.status.EXIT_CODES`).
"""
from __future__ import annotations

from typing import List, Optional

import typer

from swarmsched.cli.app import app
from swarmsched.cli.budget import _load_instance, _pick, _timelines_of
from swarmsched.cli.solve import parse_duration
from swarmsched.errors import InputError
from swarmsched.files import check_output_dir, run_folder, write_atomic
from swarmsched.jsonout import dumps
from swarmsched.ops.assumptions import assumption_lines, plan_assumptions
from swarmsched.ops.inputs import load_plan_scenario, parse_utc
from swarmsched.ops.state import STATE_MAX_AGE_S, start_state
from swarmsched.report.console import conops_lines, drag_table


@app.command()
def drag(
    instance: str = typer.Argument(..., help="scenario or model YAML file"),
    low: str = typer.Option("SCI Orbit w/ X-Band (GS dayside)", "--low", help="low-drag timeline"),
    high: str = typer.Option("Safe Mode Orbit", "--high", help="high-drag timeline"),
    beta: Optional[List[float]] = typer.Option(None, "--beta", help="beta angle [deg]; repeat for several (default 0 and 73.5, seed 000 Table 8)"),
    spacecraft: Optional[str] = typer.Option(None, "--spacecraft", help="spacecraft of a scenario (default: the first)"),
    json_out: bool = typer.Option(False, "--json", help="print JSON"),
) -> None:
    """Ballistic coefficient B = C_D A / m of two timelines and their dB (seed 000 Eq. 21, Table 8)."""
    from swarmsched.conops.drag import TABLE8_DELTA_B_PCT as TABLE8_PCT
    from swarmsched.conops.drag import differential_drag

    craft = _pick(_load_instance(instance, None, None), spacecraft)
    tls = _timelines_of(craft)
    betas = list(beta) if beta else sorted(TABLE8_PCT)
    rows = [differential_drag(craft.model, tls, low, high, b) for b in betas]
    if json_out:
        print(dumps({"spacecraft": craft.name,
                          "rows": [dict(r.as_dict(), table8_pct=TABLE8_PCT.get(r.beta_deg)) for r in rows]}, indent=2))
        return
    print("\n".join(drag_table(craft.name, rows, TABLE8_PCT)))


@app.command("conops")
def conops_cmd(
    instance: str = typer.Argument(..., help="scenario YAML file"),
    days: Optional[float] = typer.Option(None, "--days", help="horizon [days] (default: the scenario's)"),
    method: str = typer.Option("milp", "--method", help="milp | greedy | fixed"),
    sequence: Optional[str] = typer.Option(None, "--sequence", help="timelines repeated by --method fixed, comma-separated"),
    out: Optional[str] = typer.Option(None, "--out", help="folder for conops.md, conops.csv, conops.json (created; one that holds files needs --force)"),
    force: bool = typer.Option(False, "--force", help="replace an --out folder that already holds files"),
    start: Optional[str] = typer.Option(None, "--start", help="start of the plan, UTC (default: the scenario's start_utc)"),
    tle_file: Optional[str] = typer.Option(None, "--tle-file", help="TLE / 3LE or OMM file replacing every orbit of the scenario"),
    horizon: Optional[str] = typer.Option(None, "--horizon", help="horizon (12h, 1d; instead of --days)"),
    state: Optional[str] = typer.Option(None, "--state", help="telemetry CSV / JSON records: the latest row per satellite at or before --start is the start state"),
    state_max_age: Optional[str] = typer.Option(None, "--state-max-age", help="largest age of the state at --start (default 6h)"),
    json_out: bool = typer.Option(False, "--json", help="print JSON"),
    time_limit: float = typer.Option(120.0, "--time-limit", help="MILP time limit [s]"),
) -> int:
    """Choose one orbital timeline per orbit per satellite for mission utility; replay; tabulate."""
    from pathlib import Path

    from swarmsched.conops import conops, orbit_rows, plan_document, summary_rows, to_csv, to_markdown
    from swarmsched.judge.status import EXIT_CODES
    if out is not None:
        check_output_dir("--out", out, force)
    seq = [x.strip() for x in sequence.split(",") if x.strip()] if sequence else None
    if horizon is not None and days is not None:
        raise InputError.one("--horizon", "horizon", horizon, "--horizon or --days, not both")
    if horizon is not None:
        days = parse_duration(horizon) / 86400.0
    scenario = load_plan_scenario(instance, start_utc=parse_utc(start) if start else None, element_file=tle_file,
                                  horizon_s=days * 86400.0 if days is not None and days > 0 else None)
    state0 = None
    if state is not None:
        max_age = parse_duration(state_max_age, "--state-max-age") if state_max_age else STATE_MAX_AGE_S
        state0 = start_state(state, [sc.name for sc in scenario.spacecraft], scenario.start_utc, max_age)
    cp, result = conops(scenario, days=days, method=method, sequence=seq, time_limit_s=time_limit,
                        start_state=state0)
    if not result.figures:
        print(dumps({"method": method, "status": result.status, "reason": result.reason})
              if json_out else f"{method}: {result.status}: {result.reason}")
        raise typer.Exit(code=EXIT_CODES[result.status])
    rows = orbit_rows(cp, result)
    totals = summary_rows(rows)
    assumed = plan_assumptions(scenario, perpetual="from-start" if state0 is not None else "cyclic",
                               judge="step (actualized)", state=state0)
    md, data = to_markdown(rows, totals), plan_document(cp, result, rows, totals, assumed)
    if out is not None:
        with run_folder(Path(out), force) as tmp:
            write_atomic(tmp / "conops.md", md)
            write_atomic(tmp / "conops.csv", to_csv(rows, totals))
            write_atomic(tmp / "conops.json", dumps(data, indent=2, default=str) + "\n")
    if json_out:
        print(dumps(data, indent=2, default=str))
    else:
        print("\n".join(conops_lines(result, list(cp.notes) + assumption_lines(assumed))))
        print(md)
    if EXIT_CODES[result.status]:
        raise typer.Exit(code=EXIT_CODES[result.status])
