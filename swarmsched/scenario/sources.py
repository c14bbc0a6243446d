"""Orbits and ground stations from the files users have.

* ``orbit.tle_file``: a TLE file (two lines per satellite) or a 3LE file (a name line, then
  the two element lines; Space-Track's ``0 NAME`` name lines are understood), as CelesTrak
  and Space-Track serve them.
* ``orbit.omm_file``: a CCSDS OMM file as CelesTrak serves it: JSON (a list of objects, or
  one object), CSV (a header row of OMM keywords) or XML (NDM/XML ``<segment>`` blocks).
* ``orbit.satellite``: which record of the file: a catalogue number (NORAD ID) or the
  object name (case and surrounding blanks ignored).  A file holding one satellite needs no
  ``satellite``.
* ``ground_stations_file``: a CSV file of stations, one row each (:data:`STATION_COLUMNS`).

Paths are relative to the scenario file.  Every problem names the file it is in (the
scenario for a missing file or an unknown satellite, the data file for a bad record).
"""
from __future__ import annotations

import csv
import difflib
import io
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

from pydantic import ValidationError

from swarmsched.errors import NO_VALUE, Problem
from swarmsched.scenario.messages import _expected
from swarmsched.scenario.schema import GroundStation, Omm

__all__ = ["read_text_file", "TleRecord", "read_tle_text", "read_omm_records", "select_record", "read_stations_csv",
           "STATION_COLUMNS", "OMM_SUFFIXES"]

#: Stations CSV columns: required, then optional.  ``radios`` holds radio names separated by
#: ``;`` or blanks; ``fixed_rate_bps.RADIO`` columns give a fixed rate for that radio [bit/s]
#: (an empty cell: none).  ``altitude_m`` is accepted for ``alt_m``.
STATION_COLUMNS = {
    "required": ("name", "lat_deg", "lon_deg", "min_elevation_deg"),
    "optional": ("alt_m", "radios", "rx_gain_dbi", "system_noise_temperature_k", "fixed_rate_bps.RADIO",
                 "source"),
}

#: File name endings of the OMM formats.
OMM_SUFFIXES = {".json": "json", ".csv": "csv", ".xml": "xml"}


@dataclass(frozen=True)
class TleRecord:
    """One satellite of a TLE / 3LE file: its name (None in a 2-line file) and element lines."""

    name: Optional[str]
    line1: str
    line2: str
    line_no: int          #: 1-based line number of ``line1`` in the file

    @property
    def catalogue(self) -> str:
        """Catalogue number as written (columns 3-7 of line 1, blanks stripped)."""
        return self.line1[2:7].strip()

    @property
    def lines(self) -> list[str]:
        """``[name, line1, line2]`` (or the two lines when there is no name)."""
        return ([self.name] if self.name else []) + [self.line1, self.line2]


def read_text_file(file: str, path: Path) -> tuple[Optional[str], list[Problem]]:
    if not path.is_file():
        return None, [Problem(file, "", NO_VALUE, "file does not exist")]
    try:
        return path.read_text(encoding="utf-8-sig"), []
    except UnicodeDecodeError:
        return None, [Problem(file, "", NO_VALUE, "not UTF-8 text")]
    except OSError as error:
        return None, [Problem(file, "", NO_VALUE, f"cannot be read ({error.strerror})")]


def read_tle_text(file: str, text: str) -> tuple[list[TleRecord], list[Problem]]:
    """Records of a TLE or 3LE text (blank lines ignored).

    A line starting ``1 `` opens a record and the next line must start ``2 ``; any other
    line is the name of the record that follows (a leading ``0 `` is dropped).
    """
    rows = [(k + 1, line.rstrip()) for k, line in enumerate(text.splitlines()) if line.strip()]
    records: list[TleRecord] = []
    problems: list[Problem] = []
    name: Optional[str] = None
    k = 0
    while k < len(rows):
        no, line = rows[k]
        if line.startswith("1 "):
            if k + 1 >= len(rows) or not rows[k + 1][1].startswith("2 "):
                problems.append(Problem(file, f"line {no + 1}", rows[k + 1][1][:20] if k + 1 < len(rows) else "end of file",
                                        "line 2 of the TLE (starting with '2 ') after line 1"))
                k += 1
                name = None
                continue
            records.append(TleRecord(name, line, rows[k + 1][1], no))
            name = None
            k += 2
            continue
        if line.startswith("2 "):
            problems.append(Problem(file, f"line {no}", line[:20], "line 1 of a TLE (starting with '1 ') before line 2"))
        elif name is not None:
            problems.append(Problem(file, f"line {no}", line[:30],
                                    f"a TLE line 1 after the name line {name!r} (a name line is followed by its elements)"))
        else:
            name = line[2:].strip() if line.startswith("0 ") else line.strip()
        k += 1
    if name is not None and not problems:
        problems.append(Problem(file, "end of file", name, "the two element lines after this name line"))
    if not records and not problems:
        problems.append(Problem(file, "", NO_VALUE, "no TLE in the file; expected lines starting '1 ' and '2 '"))
    return records, problems


def _omm_rows(file: str, text: str, kind: str) -> tuple[list[dict], list[Problem]]:
    """The OMM records of a file as dicts of keyword -> value (strings from CSV / XML)."""
    if kind == "json":
        try:
            data = json.loads(text)
        except json.JSONDecodeError as error:
            return [], [Problem(file, f"line {error.lineno}", NO_VALUE, f"not valid JSON ({error.msg}); expected OMM JSON")]
        data = [data] if isinstance(data, dict) else data
        if not isinstance(data, list) or not all(isinstance(r, dict) for r in data):
            return [], [Problem(file, "", type(data).__name__, "a JSON list of OMM objects (CelesTrak FORMAT=json)")]
        return data, []
    from sgp4 import omm

    if kind == "csv":
        return [dict(r) for r in omm.parse_csv(io.StringIO(text))], []
    import xml.etree.ElementTree as ET

    try:
        return list(omm.parse_xml(io.StringIO(text))), []
    except (ET.ParseError, AttributeError, TypeError) as error:
        return [], [Problem(file, "", NO_VALUE, f"not CCSDS OMM XML ({error}); expected <segment> blocks")]


def read_omm_records(file: str, text: str, kind: str) -> tuple[list[dict], list[Problem]]:
    """OMM records of a JSON / CSV / XML text, each a dict of the keys :class:`Omm` knows."""
    rows, problems = _omm_rows(file, text, kind)
    if problems:
        return [], problems
    if not rows:
        return [], [Problem(file, "", NO_VALUE, f"no OMM record in the file; expected CelesTrak {kind.upper()} rows")]
    known = set(Omm.model_fields)
    return [{k: v for k, v in r.items() if k in known and v not in (None, "")} for r in rows], []


def _is_catalogue(wanted: Any) -> bool:
    return isinstance(wanted, int) or (isinstance(wanted, str) and wanted.strip().isdigit())


def _catalogue_of(record: Any) -> str:
    raw = record.catalogue if isinstance(record, TleRecord) else str(record.get("NORAD_CAT_ID", ""))
    return (raw.lstrip("0") or "0") if raw.isdigit() else raw


def _name_of(record: Any) -> Optional[str]:
    return record.name if isinstance(record, TleRecord) else record.get("OBJECT_NAME")


def select_record(file: str, field: str, data_file: str, records: list, wanted: Any) -> tuple[Any, list[Problem]]:
    """The record of ``records`` picked by ``wanted`` (catalogue number or name).

    ``file`` / ``field`` locate the ``satellite`` key in the scenario; ``data_file`` is the
    file the records came from (named in the message).
    """
    listed = ", ".join(f"{_name_of(r) or '-'} ({_catalogue_of(r)})" for r in records[:8])
    listed += ", ..." if len(records) > 8 else ""
    if wanted is None:
        if len(records) == 1:
            return records[0], []
        return None, [Problem(file, field, NO_VALUE,
                              f"missing; expected the satellite (name or catalogue number) to take from "
                              f"{data_file}, which holds {len(records)}: {listed}")]
    if _is_catalogue(wanted):
        key = str(int(wanted))
        found = [r for r in records if _catalogue_of(r) == key]
        what = "catalogue number"
    else:
        key = " ".join(str(wanted).split()).casefold()
        found = [r for r in records if " ".join((_name_of(r) or "").split()).casefold() == key]
        what = "name"
    if len(found) == 1:
        return found[0], []
    if len(found) > 1:
        return None, [Problem(file, field, wanted, f"a {what} given once in {data_file} "
                              f"({len(found)} records have it; pick by the other key)")]
    names = [n for n in (_name_of(r) for r in records) if n]
    near = difflib.get_close_matches(str(wanted), names, n=1, cutoff=0.6)
    hint = f" (did you mean {near[0]!r}?)" if near else ""
    return None, [Problem(file, field, wanted, f"a satellite of {data_file}{hint}: {listed}")]


def _float_cell(file: str, at: str, text: str) -> tuple[Any, list[Problem]]:
    try:
        return float(text), []
    except ValueError:
        return None, [Problem(file, at, text, "a number")]


def _station_row(file: str, row_no: int, row: dict[str, str]) -> tuple[Optional[dict], list[Problem]]:
    """One CSV row as the mapping of a scenario ``ground_stations`` entry."""
    name = (row.get("name") or "").strip()
    label = f"row {row_no}" + (f" ({name})" if name else "")
    out: dict[str, Any] = {"name": name}
    problems: list[Problem] = []
    for column, key in (("lat_deg", "lat_deg"), ("lon_deg", "lon_deg"), ("min_elevation_deg", "min_elevation_deg"),
                        ("alt_m", "altitude_m"), ("altitude_m", "altitude_m"), ("rx_gain_dbi", "rx_gain_dbi"),
                        ("system_noise_temperature_k", "system_noise_temperature_k")):
        text = (row.get(column) or "").strip()
        if text:
            out[key], p = _float_cell(file, f"{label}.{column}", text)
            problems += p
    out["radios"] = (row.get("radios") or "").replace(";", " ").split()
    rates = {}
    for column, text in row.items():
        if column and column.startswith("fixed_rate_bps.") and (text or "").strip():
            rates[column.split(".", 1)[1]], p = _float_cell(file, f"{label}.{column}", text.strip())
            problems += p
    if rates:
        out["fixed_rate_bps"] = rates
    if (row.get("source") or "").strip():
        out["source"] = row["source"].strip()
    return (None if problems else out), problems


def read_stations_csv(file: str, path: Path) -> tuple[list, list[Problem]]:
    """Ground stations of a CSV file (:data:`STATION_COLUMNS`), validated as scenario entries."""
    text, problems = read_text_file(file, path)
    if problems:
        return [], problems
    reader = csv.DictReader(io.StringIO(text))
    header = [h.strip() for h in (reader.fieldnames or [])]
    reader.fieldnames = header
    missing = [c for c in STATION_COLUMNS["required"] if c not in header]
    if missing:
        return [], [Problem(file, "header", header, f"the columns {', '.join(STATION_COLUMNS['required'])} "
                            f"(missing: {', '.join(missing)}); optional: {', '.join(STATION_COLUMNS['optional'])}")]
    allowed = set(STATION_COLUMNS["required"]) | set(STATION_COLUMNS["optional"]) | {"altitude_m"}
    unknown = [c for c in header if c not in allowed and not c.startswith("fixed_rate_bps.")]
    if unknown:
        return [], [Problem(file, "header", unknown, "known columns: " + ", ".join(
            STATION_COLUMNS["required"] + STATION_COLUMNS["optional"]))]
    stations = []
    for row in reader:
        row_no = reader.line_num
        surplus = row.pop(None, None)
        if surplus:
            problems.append(Problem(file, f"row {row_no}", surplus,
                                    f"at most {len(header)} cells, one per header column (a value holding a "
                                    "comma needs double quotes)"))
            continue
        entry, row_problems = _station_row(file, row_no, row)
        problems += row_problems
        if entry is None:
            continue
        try:
            station = GroundStation.model_validate(entry)
            station._origin = (file, f"row {row_no} ({station.name})")
            stations.append(station)
        except ValidationError as error:
            for err in error.errors(include_url=False):
                column = {"altitude_m": "alt_m"}.get(str(err["loc"][0]), ".".join(map(str, err["loc"])))
                problems.append(Problem(file, f"row {row_no} ({entry['name'] or '-'}).{column}", err.get("input"),
                                        _expected(err)))
    if not stations and not problems:
        problems.append(Problem(file, "", NO_VALUE, "no station rows after the header"))
    return stations, problems
