"""The scenario a daily plan flies: another start, horizon or element-set file, without
editing the scenario file.

``--start`` moves ``start_utc``, ``--horizon`` replaces ``duration_s`` and ``--tle-file``
(a TLE / 3LE file, or a CelesTrak OMM file ending in .json, .csv or .xml, read by
:mod:`swarmsched.scenario.sources`) replaces every spacecraft's orbit by the record of that
file picked by the orbit's ``satellite`` key, or else by the spacecraft's name (a file of one
satellite needs neither).  The scenario is then loaded as usual, so the element-set age limit
(:data:`~swarmsched.scenario.orbit_spec.ELEMENT_SET_MAX_AGE_DAYS`) is checked at the new start.
"""
from __future__ import annotations

import warnings
from datetime import datetime, timezone
from pathlib import Path

from swarmsched.errors import InputError
from swarmsched.scenario.load import problems_of_scenario
from swarmsched.scenario.orbit_spec import StaleElementsWarning
from swarmsched.scenario.sources import (
    OMM_SUFFIXES,
    read_omm_records,
    read_text_file,
    read_tle_text,
)
from swarmsched.scenario.yamlio import read_yaml

__all__ = ["parse_utc", "load_plan_scenario", "UTC_HELP"]

UTC_HELP = "a UTC time like 2025-03-20T06:00:00Z (ISO 8601; no zone means UTC)"


def parse_utc(text, option: str = "--start") -> datetime:
    """An aware UTC datetime from ISO 8601 text (``Z`` or an offset; none means UTC)."""
    value = str(text).strip()
    try:
        when = datetime.fromisoformat(value[:-1] + "+00:00" if value.endswith(("Z", "z")) else value)
    except ValueError:
        raise InputError.one(option, "UTC time", text, UTC_HELP) from None
    return when.replace(tzinfo=timezone.utc) if when.tzinfo is None else when.astimezone(timezone.utc)


def _record_count(element_file: Path) -> int:
    """How many satellites the element-set file holds (0 when it cannot be read: the loader
    then reports the file's problem)."""
    text, problems = read_text_file(str(element_file), element_file)
    if problems:
        return 0
    kind = OMM_SUFFIXES.get(element_file.suffix.lower())
    records, _ = read_omm_records(str(element_file), text, kind) if kind else read_tle_text(str(element_file), text)
    return len(records)


def _orbit_from(orbit, name: str, element_file: Path, one_record: bool) -> dict:
    """The orbit entry taking ``name``'s element set from ``element_file``: by the orbit's own
    ``satellite`` key, else by the spacecraft's name unless the file holds one satellite."""
    key = "omm_file" if element_file.suffix.lower() in OMM_SUFFIXES else "tle_file"
    wanted = orbit.get("satellite") if isinstance(orbit, dict) else None
    if wanted is None and not one_record:
        wanted = name
    return {key: str(element_file.resolve()), **({"satellite": wanted} if wanted is not None else {})}


def load_plan_scenario(instance: str, *, start_utc: datetime | None = None, horizon_s: float | None = None,
                       element_file: str | None = None, allow_stale: bool | None = None):
    """The scenario of ``instance`` at ``start_utc`` over ``horizon_s`` with the orbits of
    ``element_file`` (each None: the scenario's own).

    Raises
    ------
    InputError
        The scenario's problems, a missing element file, or a stale element set at the new start.
    """
    path = Path(instance)
    if not path.is_file():
        raise InputError.one(instance, "", instance, "an existing scenario YAML file (instances/*.yaml)")
    raw, problems = read_yaml(path)
    if problems:
        raise InputError(problems)
    raw = dict(raw)
    if start_utc is not None:
        raw["start_utc"] = start_utc.strftime("%Y-%m-%dT%H:%M:%S.%fZ")
    if horizon_s is not None:
        raw["duration_s"] = float(horizon_s)
    if element_file is not None:
        target = Path(element_file)
        if not target.is_file():
            raise InputError.one("--tle-file", "element-set file", element_file,
                                 "an existing TLE / 3LE file, or a CelesTrak OMM file (.json, .csv, .xml)")
        entries = raw.get("spacecraft") if isinstance(raw.get("spacecraft"), list) else []
        one = _record_count(target) == 1
        raw["spacecraft"] = [dict(e, orbit=_orbit_from(e.get("orbit"), e.get("name"), target, one))
                             if isinstance(e, dict) else e for e in entries]
    scenario, problems = problems_of_scenario(path, raw, allow_stale=allow_stale)
    if problems:
        raise InputError(problems)
    for text in scenario.warnings:
        warnings.warn(text, StaleElementsWarning, stacklevel=2)
    return scenario
