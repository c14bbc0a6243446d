"""Orbits from TLE / 3LE / OMM files and stations from a CSV (swarmsched.scenario.sources),
and the element-set age check.  The parsed element sets are checked against skyfield's own
TLE file reader (``load.tle_file``) and propagated against skyfield's EarthSatellite."""
from __future__ import annotations

import csv
import json
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml
from sgp4 import exporter
from sgp4.api import Satrec

from swarmsched.cli import main
from swarmsched.errors import InputError
from swarmsched.geometry.orbits import satrec_from_orbit
from swarmsched.scenario import load_scenario
from swarmsched.scenario.orbit_spec import (ELEMENT_SET_MAX_AGE_DAYS, ELEMENT_SET_WARN_AGE_DAYS,
                                            StaleElementsWarning)

ROOT = Path(__file__).resolve().parents[1]
FLEET = ROOT / "instances" / "tle-fleet.yaml"
TLE = ROOT / "instances" / "three-sats.tle"
STATIONS = ROOT / "instances" / "stations-example.csv"


@pytest.fixture(scope="module")
def skyfield_sats():
    from skyfield.api import load
    ts = load.timescale()
    return ts, {s.name: s for s in load.tle_file(str(TLE), ts=ts)}


def _fleet_copy(tmp_path: Path, edit=None) -> Path:
    """tle-fleet.yaml and its files in tmp_path (model path made absolute), edited by ``edit(data)``."""
    data = yaml.safe_load(FLEET.read_text())
    for sc in data["spacecraft"]:
        sc["model"] = str((ROOT / "models" / "rax.yaml").resolve())
    for name in ("three-sats.tle", "three-sats.json", "stations-example.csv"):
        (tmp_path / name).write_bytes((ROOT / "instances" / name).read_bytes())
    if edit is not None:
        edit(data)
    path = tmp_path / "fleet.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _r_teme_km(satrec, jd, fr):
    e, r, _ = satrec.sgp4(jd, fr)
    assert e == 0
    return np.array(r)


def test_fleet_orbits_are_skyfields_tle_records(skyfield_sats):
    """Each spacecraft gets the record skyfield reads for its name / catalogue number."""
    _, sats = skyfield_sats
    scenario = load_scenario(FLEET)
    for sc in scenario.spacecraft:
        ours = satrec_from_orbit(sc.orbit)
        theirs = sats[sc.name].model
        assert ours.satnum == theirs.satnum
        assert abs((ours.jdsatepoch + ours.jdsatepochF) - (theirs.jdsatepoch + theirs.jdsatepochF)) < 1e-8
        # DEMOSAT-3 comes from the OMM JSON: the same orbit to the round-off of its printed fields.
        jd, fr = theirs.jdsatepoch, theirs.jdsatepochF + 0.625          # start_utc + 3 h
        diff_km = np.linalg.norm(_r_teme_km(ours, jd, fr) - _r_teme_km(theirs, jd, fr))
        assert diff_km < 1e-3, (sc.name, diff_km)
        assert sc.orbit.from_file.split(":")[0] in ("three-sats.tle", "three-sats.json")


def _omm_rows(sats) -> list[dict]:
    return [exporter.export_omm(s.model, name) for name, s in sats.items()]


def _write_omm(tmp_path: Path, rows: list[dict], kind: str) -> Path:
    path = tmp_path / f"fleet-omm.{kind}"
    if kind == "json":
        path.write_text(json.dumps(rows))
    elif kind == "csv":
        with path.open("w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    else:  # CCSDS NDM/XML as CelesTrak serves it (FORMAT=xml)
        meta = ("OBJECT_NAME", "OBJECT_ID", "CENTER_NAME", "REF_FRAME", "TIME_SYSTEM", "MEAN_ELEMENT_THEORY")
        mean = ("EPOCH", "MEAN_MOTION", "ECCENTRICITY", "INCLINATION", "RA_OF_ASC_NODE", "ARG_OF_PERICENTER",
                "MEAN_ANOMALY")
        segs = []
        for r in rows:
            tle = [k for k in r if k not in meta + mean]
            block = lambda keys: "".join(f"<{k}>{r[k]}</{k}>" for k in keys)  # noqa: E731
            segs.append(f"<segment><metadata>{block(meta)}</metadata><data><meanElements>{block(mean)}"
                        f"</meanElements><tleParameters>{block(tle)}</tleParameters></data></segment>")
        path.write_text('<?xml version="1.0" encoding="UTF-8"?><ndm><omm id="CCSDS_OMM_VERS" version="2.0">'
                        f"<header><CREATION_DATE/><ORIGINATOR/></header><body>{''.join(segs)}</body></omm></ndm>")
    return path


@pytest.mark.parametrize("kind", ["json", "csv", "xml"])
def test_omm_files_propagate_as_the_tle(kind, tmp_path, skyfield_sats):
    """A CelesTrak OMM file in each format, picked by catalogue number, flies as skyfield's TLE."""
    _, sats = skyfield_sats
    omm = _write_omm(tmp_path, _omm_rows(sats), kind)

    def edit(data):
        data["spacecraft"][0]["orbit"] = {"omm_file": omm.name, "satellite": 99103}
    scenario = load_scenario(_fleet_copy(tmp_path, edit))
    ours = satrec_from_orbit(scenario.spacecraft[0].orbit)
    theirs = sats["DEMOSAT-3"].model
    for dt_day in (0.0, 0.5, 1.0):
        diff_km = np.linalg.norm(_r_teme_km(ours, theirs.jdsatepoch, theirs.jdsatepochF + dt_day)
                                 - _r_teme_km(theirs, theirs.jdsatepoch, theirs.jdsatepochF + dt_day))
        assert diff_km < 1e-6, (kind, dt_day, diff_km)


@pytest.mark.parametrize("satellite, words", [
    ("DEMOSAT1", "did you mean 'DEMOSAT-1'?"),
    (12345, "a satellite of"),
    (None, "holds 3: DEMOSAT-1 (99101), DEMOSAT-2 (99102), DEMOSAT-3 (99103)"),
])
def test_unknown_satellite_is_one_line_naming_the_file(satellite, words, tmp_path):
    def edit(data):
        orbit = {"tle_file": "three-sats.tle"}
        if satellite is not None:
            orbit["satellite"] = satellite
        data["spacecraft"][0]["orbit"] = orbit
    path = _fleet_copy(tmp_path, edit)
    with pytest.raises(InputError) as err:
        load_scenario(path)
    line = str(err.value)
    assert line.startswith(f"{path}: spacecraft[DEMOSAT-1].orbit.satellite: "), line
    assert words in line and "three-sats.tle" in line, line


def test_bad_tle_record_is_reported_in_the_tle_file(tmp_path):
    path = _fleet_copy(tmp_path)
    lines = (tmp_path / "three-sats.tle").read_text().splitlines()
    lines[1] = lines[1][:-1] + str((int(lines[1][-1]) + 1) % 10)      # DEMOSAT-1 line 1 checksum off
    (tmp_path / "three-sats.tle").write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError) as err:
        load_scenario(path)
    assert str(err.value).startswith(f"{tmp_path / 'three-sats.tle'}: line 2 (DEMOSAT-1)"), str(err.value)
    assert "checksum" in str(err.value)


def test_stations_csv_rows_become_stations():
    """The two rows of stations-example.csv, read by the csv module independently."""
    scenario = load_scenario(FLEET)
    rows = list(csv.DictReader(STATIONS.open()))
    assert [s.name for s in scenario.ground_stations] == [r["name"] for r in rows]
    for st, row in zip(scenario.ground_stations, rows):
        assert (st.lat_deg, st.lon_deg, st.altitude_m, st.min_elevation_deg) == tuple(
            float(row[k]) for k in ("lat_deg", "lon_deg", "alt_m", "min_elevation_deg"))
        assert st.radios == row["radios"].split(";")
        assert st.fixed_rate_bps == {r: float(row[f"fixed_rate_bps.{r}"]) for r in st.radios}


@pytest.mark.parametrize("column, value, words", [
    ("lat_deg", "98.2", "row 3 (svalbard).lat_deg: got 98.2; expected a number <= 90"),
    ("alt_m", "high", "row 3 (svalbard).alt_m: got 'high'; expected a number"),
    ("radios", "uhf;sband;vhf", "stations-example.csv: row 3 (svalbard).radios[2]: got 'vhf'"),
])
def test_bad_station_row_is_one_line(column, value, words, tmp_path):
    path = _fleet_copy(tmp_path)
    rows = list(csv.DictReader((tmp_path / "stations-example.csv").open()))
    rows[1][column] = value
    with (tmp_path / "stations-example.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    with pytest.raises(InputError) as err:
        load_scenario(path)
    assert words in str(err.value), str(err.value)


def _start_after_epoch(days: float):
    from datetime import datetime, timedelta, timezone
    start = datetime(2024, 3, 19, 12, tzinfo=timezone.utc) + timedelta(days=days)   # three-sats epoch

    def edit(data):
        data["start_utc"] = start.strftime("%Y-%m-%dT%H:%M:%SZ")
    return edit


def test_element_set_age_warns_then_refuses(tmp_path, capsys):
    young = _fleet_copy(tmp_path, _start_after_epoch(ELEMENT_SET_WARN_AGE_DAYS - 0.5))
    with warnings.catch_warnings():
        warnings.simplefilter("error", StaleElementsWarning)
        load_scenario(young)
    with pytest.warns(StaleElementsWarning, match="days before start_utc"):
        load_scenario(_fleet_copy(tmp_path, _start_after_epoch(ELEMENT_SET_WARN_AGE_DAYS + 0.5)))
    stale = _fleet_copy(tmp_path, _start_after_epoch(ELEMENT_SET_MAX_AGE_DAYS + 1))
    with pytest.raises(InputError, match=f"at most {ELEMENT_SET_MAX_AGE_DAYS:g} days from start_utc"):
        load_scenario(stale)
    with pytest.warns(StaleElementsWarning):
        assert load_scenario(stale, allow_stale=True).spacecraft[0].orbit.tle is not None
    # A 2024 element set flown in 2031 (7 x 365 days + 2028-02-29 + 12 h).
    far = _fleet_copy(tmp_path, lambda d: d.update(start_utc="2031-03-20T00:00:00Z"))
    assert main(["validate", str(far)]) == 2
    err = capsys.readouterr().err
    assert "2556.5 days before start_utc" in err, err
    # allowed, the 7-year-old element sets are propagated: SGP4's drag brings DEMOSAT-3 (480 km,
    # B* 4.2e-4) down before 2031, and that is what validate says
    assert main(["validate", str(far), "--allow-stale"]) == 2
    err = capsys.readouterr().err
    assert "warning: " in err and "DEMOSAT-3 cannot be propagated" in err and "decayed" in err, err


def test_fleet_solves_with_greedy(capsys):
    assert main(["solve", str(FLEET), "--method", "greedy", "--horizon", "6h", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert set(summary["per_satellite"]) == {"DEMOSAT-1", "DEMOSAT-2", "DEMOSAT-3"}
    assert summary["violations"] == 0


def test_sweep_case_copy_still_finds_the_orbit_and_station_files(tmp_path):
    """Sweeps write each case's scenario elsewhere: the files it names must still be found."""
    from swarmsched.uncertainty.overrides import load_overridden, read_docs

    _, scenario = load_overridden(read_docs(FLEET), tmp_path / "case")
    inst = ROOT / "instances"
    assert [s.orbit.from_file for s in scenario.spacecraft] == [
        f"{inst / 'three-sats.tle'}: DEMOSAT-1", f"{inst / 'three-sats.tle'}: DEMOSAT-2",
        f"{inst / 'three-sats.json'}: DEMOSAT-3"]
    assert [s.name for s in scenario.ground_stations] == ["ann-arbor", "svalbard"]


def _variants(text: str) -> dict[str, str]:
    lines = text.strip().splitlines()
    names, elements = lines[0::3], [(a, b) for a, b in zip(lines[1::3], lines[2::3])]
    return {
        "3le": text,
        "2le": "\n".join(f"{a}\n{b}" for a, b in elements) + "\n",
        "space-track 0 names": "".join(f"0 {n}\n{a}\n{b}\n" for n, (a, b) in zip(names, elements)),
        "crlf and blank lines": "\r\n\r\n".join(f"{n}\r\n{a}\r\n{b}" for n, (a, b) in zip(names, elements)),
    }


@pytest.mark.parametrize("variant", list(_variants(TLE.read_text())))
def test_tle_reader_agrees_with_skyfields_parser(variant, tmp_path):
    """The records (name, both lines) of read_tle_text are skyfield's load.tle_file records."""
    from skyfield.api import load

    from swarmsched.scenario.sources import read_tle_text

    text = _variants(TLE.read_text())[variant]
    path = tmp_path / "sats.tle"
    path.write_bytes(text.encode())
    theirs = load.tle_file(str(path), ts=load.timescale())
    ours, problems = read_tle_text(str(path), text)
    assert problems == [] and len(ours) == len(theirs) == 3
    for r, s in zip(ours, theirs):
        assert r.name == s.name                       # None in a 2-line file for both
        assert int(r.catalogue) == s.model.satnum
        mine = Satrec.twoline2rv(r.line1, r.line2)
        assert (mine.no_kozai, mine.ecco, mine.inclo, mine.nodeo, mine.bstar) == (
            s.model.no_kozai, s.model.ecco, s.model.inclo, s.model.nodeo, s.model.bstar)
        assert s.model.jdsatepoch + s.model.jdsatepochF == pytest.approx(2460389.0, abs=1e-9)  # 2024-03-19 12:00


def test_two_line_file_is_picked_by_catalogue_number(tmp_path):
    two_line = _variants(TLE.read_text())["2le"]

    def edit(data):
        (tmp_path / "plain.tle").write_text(two_line)
        data["spacecraft"][0]["orbit"] = {"tle_file": "plain.tle", "satellite": "99103"}
    scenario = load_scenario(_fleet_copy(tmp_path, edit))
    assert scenario.spacecraft[0].orbit.tle[-2].startswith("1 99103U")
