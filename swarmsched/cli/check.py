"""``swarmsched check PLAN_DIR``: is a command file flyable?  A thin layer over
:mod:`swarmsched.ops.planfolder` and :mod:`swarmsched.judge.check` (exit 0 flyable, 1 not flyable, 2 bad
input)."""
from __future__ import annotations

from typing import Optional

import typer

from swarmsched.cli.app import app
from swarmsched.cli.solve import _console
from swarmsched.jsonout import dumps
from swarmsched.ops.inputs import load_plan_scenario

#: Violations printed on the console (the count is printed in full; --json lists all).
SHOWN_VIOLATIONS = 50


@app.command()
def check(
    plan_dir: str = typer.Argument(..., help="plan folder written by `solve --out` (commands.csv, summary.json)"),
    scenario: Optional[str] = typer.Option(None, "--scenario", help="check against this scenario file instead of the one summary.json names"),
    as_json: bool = typer.Option(False, "--json", help="print the verdict as JSON (docs/json-schema/check.json)"),
) -> None:
    """Re-check commands.csv against its scenario at 1 s, without the optimiser: rates, set-up,
    dwell, slews, minimum pass, AOS..LOS, one radio and one satellite per station, battery."""
    from rich.markup import escape

    from swarmsched.ops.planfolder import check_plan
    result = check_plan(plan_dir, scenario=scenario,
                        loader=lambda path, **kw: load_plan_scenario(path, allow_stale=True, **kw))
    doc = result.as_dict()
    if as_json:
        print(dumps(doc, allow_nan=False))
    else:
        con = _console()
        verdict = "flyable" if result.flyable else f"NOT flyable: {len(result.violations)} violation(s)"
        con.print(escape(f"{plan_dir}: {result.commands} commands against {result.scenario} "
                         f"({result.fidelity}, 1 s): {verdict}"))
        for note in result.notes:
            con.print(escape(f"  note: {note}"))
        for v in result.violations[:SHOWN_VIOLATIONS]:
            where = f"line {v['line']}" if v["line"] is not None else v["satellite"]
            con.print(escape(f"  commands.csv {where}: {v['rule']}: {v['detail']}"))
        if len(result.violations) > SHOWN_VIOLATIONS:
            con.print(escape(f"  ... and {len(result.violations) - SHOWN_VIOLATIONS} more (--json lists every one)"))
        for name, b in result.battery.items():
            con.print(escape(f"  {name}: SoC at 1 s start {100 * b['initial_soc']:.2f} %, min "
                             f"{100 * b['min_soc']:.2f} %, end {100 * b['final_soc']:.2f} % (floor "
                             f"{100 * b['floor_soc']:.2f} %)"))
    if not result.flyable:
        raise typer.Exit(code=1)
