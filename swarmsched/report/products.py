"""The plan products an operator flies and a team shows, written in one call.

:func:`write_plan_products` writes, next to ``schedule.csv`` / ``passes.csv`` /
``timeline.csv`` / ``summary.json``:

* ``commands.csv``: per satellite, the commands in flyable order (UTC start and end, mode,
  attitude, radios keyed, stations, rate, bits; :mod:`swarmsched.report.commands`);
* ``passes.ics``: one calendar event per used pass (RFC 5545; :mod:`swarmsched.report.calendar`);
* ``report.html``: the self-contained report (:mod:`swarmsched.report.html`), with the
  flyable verdict of ``swarmsched check`` on the commands (:mod:`swarmsched.judge.check`).

A relaxation (``lp``, a bound: :func:`swarmsched.judge.status.relaxation_of`) is not a plan
to fly: its folder has ``report.html`` (which says so) and no ``commands.csv`` or
``passes.ics``.  Each file is written atomically (:func:`swarmsched.files.write_atomic`).
"""
from __future__ import annotations

from pathlib import Path

from swarmsched.files import write_atomic
from swarmsched.judge.check import check_built_plan
from swarmsched.judge.status import relaxation_of
from swarmsched.report.calendar import passes_calendar
from swarmsched.report.commands import command_rows
from swarmsched.report.html import report_html
from swarmsched.report.tables import pass_rows, rows_to_csv, timeline_rows

__all__ = ["write_plan_products", "PRODUCT_NAMES"]

#: File names written by :func:`write_plan_products`.
PRODUCT_NAMES = ("commands.csv", "passes.ics", "report.html")


def write_plan_products(out_dir: str | Path, built, schedule, trace, summ: dict,
                        compare_rows: list[dict] | None = None) -> list[str]:
    """Write :data:`PRODUCT_NAMES` into ``out_dir`` (created if missing; a relaxation: only
    ``report.html``); returns their paths.

    Parameters
    ----------
    out_dir : output directory
    built, schedule, trace : the plan and its replay
    summ : :func:`swarmsched.report.tables.summary` of the plan
    compare_rows : optional rows of a comparison of plans, shown in the report
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    passes = pass_rows(built, schedule, trace)
    relaxed = relaxation_of(schedule) is not None
    commands = [] if relaxed else command_rows(built, schedule, trace)
    command_csv = rows_to_csv(commands)
    check = check_built_plan(built, schedule, trace, command_csv) if commands else None
    texts = {} if relaxed else {"commands.csv": command_csv,
                                "passes.ics": passes_calendar(passes, f"{summ['instance']} {summ['method']}")}
    texts["report.html"] = report_html(built, schedule, trace, summ, passes, timeline_rows(built, schedule, trace),
                                       compare_rows, command_rows=commands, check=check)
    paths = []
    for name, text in texts.items():
        write_atomic(out / name, text)
        paths.append(str(out / name))
    return paths
