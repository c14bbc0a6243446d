"""A plan folder read from disk: ``swarmsched check PLAN_DIR`` and the kept plan of ``--keep``.

:func:`check_plan` reads a plan folder (``commands.csv`` and the ``summary.json`` that names the
scenario, its fidelity and the options the plan was made with, both written by ``swarmsched
solve --out``), loads the scenario as the plan saw it and hands the commands to
:func:`swarmsched.judge.check.check_commands`.  :func:`plan_commands` reads a folder's
``commands.csv`` alone (refusing a folder that has none, such as a relaxation's).  Bad input (a
missing folder or file, a malformed line, a scenario that changed) is an
:class:`~swarmsched.errors.InputError` naming the file, field, value and what was expected.
"""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from swarmsched.errors import InputError
from swarmsched.files import _sha256
from swarmsched.geometry.timegrid import as_utc
from swarmsched.judge.check import CheckResult, check_commands
from swarmsched.problem.build import BuildOptions
from swarmsched.problem.commands import Command, is_legacy, read_commands
from swarmsched.scenario import load_scenario

__all__ = ["check_plan", "plan_commands"]


def plan_commands(folder: str | Path, start_utc, option: str = "PLAN_DIR") -> list[Command]:
    """The commands of ``folder/commands.csv``, times from ``start_utc``; InputError for a
    folder without one (a relaxation's folder: a bound, not a plan to fly)."""
    path = Path(folder) / "commands.csv"
    if not path.is_file():
        raise InputError.one(option, "commands.csv", str(path), "a plan folder with the commands.csv that "
                             "`swarmsched solve --out` writes (a relaxation, --method lp, writes none: it is a "
                             "bound, not a plan to fly)")
    return read_commands(path, start_utc)


def _plan_summary(plan_dir: Path) -> dict:
    path = plan_dir / "summary.json"
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError.one(str(path), "", "missing", "the summary.json that `swarmsched solve --out` writes "
                             "beside commands.csv") from None
    except (OSError, ValueError) as error:
        raise InputError.one(str(path), "", str(error)[:60], "a JSON document (summary.json)") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("instance"), str):
        raise InputError.one(str(path), "instance", None if not isinstance(doc, dict) else doc.get("instance"),
                             "the scenario file's path")
    return doc


def _scenario_path(plan_dir: Path, summ: dict, scenario: str | None) -> Path:
    if scenario is not None:
        path = Path(scenario)
        if not path.is_file():
            raise InputError.one("--scenario", "", scenario, "an existing scenario YAML file")
        return path
    recorded = Path(summ["instance"])
    for path in (recorded, plan_dir / recorded, plan_dir.parent / recorded):
        if path.is_file():
            break
    else:
        raise InputError.one(str(plan_dir / "summary.json"), "instance", summ["instance"],
                             "a scenario file that exists (run from the folder `solve` ran in, or give --scenario)")
    recorded_sha = (summ.get("identity") or {}).get("instance", {}).get(summ["instance"])
    if recorded_sha is not None and _sha256(path) != recorded_sha:
        raise InputError.one(str(path), "SHA-256", _sha256(path)[:12],
                             f"{recorded_sha[:12]}, the scenario the plan was made for "
                             "(give --scenario to check against this one)")
    return path


def check_plan(plan_dir: str | Path, *, scenario: str | None = None, loader=None) -> CheckResult:
    """Check the ``commands.csv`` of a plan folder against the scenario its ``summary.json``
    names (or ``scenario``), at 1 s.  InputError for a missing or malformed input.

    ``loader(path, start_utc=, horizon_s=, element_file=)`` builds the scenario as the plan saw
    it (its ``--start`` and ``--tle-file`` options, recorded in ``summary.json``); default
    :func:`swarmsched.scenario.load_scenario`, which knows neither."""
    folder = Path(plan_dir)
    if not folder.is_dir():
        raise InputError.one(str(folder), "", str(folder), "a plan folder written by `swarmsched solve --out`")
    path = folder / "commands.csv"
    if not path.is_file():
        raise InputError.one(str(path), "", "missing", "the commands.csv that `swarmsched solve --out` writes")
    summ = _plan_summary(folder)
    scen_path = _scenario_path(folder, summ, scenario)
    ident = summ.get("identity") or {}
    options = ident.get("options") or {}
    if loader is not None and (options.get("start") or options.get("tle_file")):
        sc = loader(str(scen_path), start_utc=as_utc(options["start"]) if options.get("start") else None,
                    horizon_s=ident.get("horizon_s"), element_file=options.get("tle_file"))
    else:
        sc = load_scenario(str(scen_path))
    horizon_s = float(ident.get("horizon_s") or sc.duration_s)
    fidelity = str(summ.get("fidelity") or "topological")
    built_with = BuildOptions(f_dr=options.get("f_dr"), eol=bool(options.get("eol") or False),
                              link_confidence=options.get("link_confidence"))
    start = as_utc(sc.start_utc)
    commands = read_commands(path, start)
    legacy = is_legacy(commands)
    soc = {n: v.get("initial_soc") for n, v in (summ.get("per_satellite") or {}).items()
           if isinstance(v, dict) and isinstance(v.get("initial_soc"), (int, float))}
    planned = _planned_processing(folder / "schedule.csv") if legacy else None
    return check_commands(commands, sc, horizon_s=horizon_s, fidelity=fidelity, options=built_with,
                          initial_soc=soc, processed_bits=planned,
                          plan_dir=str(folder), scenario_path=str(scen_path), start_utc=start)


def _planned_processing(path: Path) -> dict | None:
    """satellite -> (T,) ``processed_bits`` per step of the plan's ``schedule.csv``; None when
    the file is missing or has no such column."""
    if not path.is_file():
        return None
    out: dict = {}
    try:
        with path.open(encoding="utf-8", newline="") as fh:
            for row in csv.DictReader(fh):
                out.setdefault(row["satellite"], []).append(float(row["processed_bits"]))
    except (KeyError, ValueError, OSError):
        return None
    return {k: np.array(v) for k, v in out.items()}
