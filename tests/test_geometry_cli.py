"""``swarmsched access`` and ``swarmsched geometry`` on the shipped RAX instance."""
from __future__ import annotations

import json
import warnings
from datetime import datetime
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from swarmsched.cli import main
from swarmsched.cli.access import WINDOW_COLUMNS

ROOT = Path(__file__).resolve().parents[1]
RAX = ROOT / "instances" / "rax-1day.yaml"
FLEET = ROOT / "instances" / "tle-fleet.yaml"
pytestmark = pytest.mark.skipif(not RAX.exists(), reason="instances/rax-1day.yaml not shipped yet")


def _ts(text: str) -> float:
    return datetime.fromisoformat(text.replace("Z", "+00:00")).timestamp()


@pytest.fixture(scope="module")
def report():
    import io
    import contextlib

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["access", str(RAX), "--json"])
    assert code == 0, err.getvalue()
    return json.loads(out.getvalue())       # stdout is exactly one JSON document


def test_access_json_keys(report):
    assert list(report) == ["schema_version", "start_utc", "end_utc", "satellites", "stations", "windows",
                            "eclipses", "target_passes", "beta_deg"]
    assert report["start_utc"] == "2009-05-28T00:00:00Z"
    assert report["end_utc"] == "2009-05-29T00:00:00Z"
    assert {s["name"] for s in report["stations"]} == {"ann-arbor", "sri"}
    assert report["windows"] and report["eclipses"]
    w = report["windows"][0]
    assert tuple(w) == WINDOW_COLUMNS
    assert w["aos_utc"].endswith("Z") and len(w["aos_utc"]) == 20
    b = report["beta_deg"]["RAX"]
    assert -90 <= b["min"] <= b["max"] <= 90


def test_access_json_windows_reproduced_by_skyfield_from_its_tle(report):
    """The printed TLE lets another tool (skyfield) reproduce the windows (within 2 s)."""
    warnings.simplefilter("ignore")
    from skyfield.api import EarthSatellite, wgs84

    from swarmsched.geometry.sun import skyfield_context

    ts, _ = skyfield_context()
    sat_info = report["satellites"][0]
    sat = EarthSatellite(*sat_info["tle"], sat_info["name"], ts)
    t0 = ts.from_datetime(datetime.fromisoformat(report["start_utc"].replace("Z", "+00:00")))
    t1 = ts.from_datetime(datetime.fromisoformat(report["end_utc"].replace("Z", "+00:00")))
    for st in report["stations"]:
        top = wgs84.latlon(st["lat_deg"], st["lon_deg"], st["altitude_m"])
        times, events = sat.find_events(top, t0, t1, altitude_degrees=st["min_elevation_deg"])
        when = np.array([x.timestamp() for x in times.utc_datetime()])
        ev = list(events)
        # Drop partial passes at the horizon edges (find_events reports no AOS/LOS there).
        if ev and ev[0] != 0:
            k = ev.index(0)
            when, ev = when[k:], ev[k:]
        aos, los = when[np.array(ev) == 0], when[np.array(ev) == 2]
        ours = [w for w in report["windows"] if w["station"] == st["name"]
                and w["aos_utc"] != report["start_utc"] and w["los_utc"] != report["end_utc"]]
        assert len(ours) == min(len(aos), len(los)) > 0
        for w, a, b in zip(ours, aos, los):
            # within 2 s of skyfield's find_events; the JSON rounds to the second.
            assert abs(_ts(w["aos_utc"]) - a) < 2.0
            assert abs(_ts(w["los_utc"]) - b) < 2.0


def _access_json(instance: Path) -> dict:
    import contextlib
    import io

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main(["access", str(instance), "--json"]) == 0
    return json.loads(out.getvalue())


@pytest.mark.parametrize("instance", [RAX, FLEET], ids=["rax-1day", "tle-fleet"])
def test_window_azimuths_and_sunlight_match_skyfield(instance):
    """AOS / max / LOS azimuths from skyfield's altaz() of the propagated TLE (1e-3 deg), and
    the sunlit flag from skyfield's is_sunlit() at the maximum (Sun centre above the limb)."""
    from skyfield.api import EarthSatellite, wgs84

    from swarmsched.geometry import compute_geometry
    from swarmsched.geometry.sun import skyfield_context
    from swarmsched.scenario import load_scenario

    ts, eph = skyfield_context()
    geo = compute_geometry(load_scenario(instance), progress=False)
    sats = {n: EarthSatellite(*tle, n, ts) for n, tle in zip(geo.satellite_names, geo.tles)}
    stations = {s.name: wgs84.latlon(s.lat_deg, s.lon_deg, s.altitude_m) for s in geo.stations}
    for w in geo.windows:
        sat, top = sats[w.satellite], stations[w.station]
        for key, when in (("aos", w.aos_utc), ("max_elevation", w.max_elevation_utc), ("los", w.los_utc)):
            alt, az, _ = (sat - top).at(ts.from_datetime(when)).altaz()
            d = (getattr(w, f"{key}_azimuth_deg") - az.degrees + 180) % 360 - 180
            assert abs(d) < 1e-3, (w, key, az.degrees)
        assert bool(sat.at(ts.from_datetime(w.max_elevation_utc)).is_sunlit(eph)) == w.sunlit, w
        assert 0.0 <= w.sunlit_fraction <= 1.0
    report = _access_json(instance)
    assert [x["sunlit"] for x in report["windows"]] == [w.sunlit for w in geo.windows]


def test_geometry_ground_track_matches_skyfield(tmp_path, capsys):
    """lat_deg, lon_deg, alt_km against skyfield's wgs84.geographic_position_of and
    subpoint_of (skyfield also takes TEME to the Earth-fixed frame through GMST; its built-in
    timescale has no polar motion): the same point to 1e-6 deg and 1 m."""
    from skyfield.api import EarthSatellite, wgs84

    from swarmsched.geometry.sun import skyfield_context

    out = tmp_path / "geo.csv"
    assert main(["geometry", str(FLEET), "--out", str(out)]) == 0
    df = pd.read_csv(out)
    assert df["time_utc"].str.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ").all()
    ts, _ = skyfield_context()
    for s in _access_json(FLEET)["satellites"]:
        rows = df[df.satellite == s["name"]].iloc[::15]
        sat = EarthSatellite(*s["tle"][-2:], s["name"], ts)
        t = ts.from_datetimes([datetime.fromisoformat(x.replace("Z", "+00:00")) for x in rows.time_utc])
        pos = wgs84.geographic_position_of(sat.at(t))
        assert np.abs(rows.lat_deg.to_numpy() - pos.latitude.degrees).max() < 1e-6
        dlon = (rows.lon_deg.to_numpy() - pos.longitude.degrees + 180) % 360 - 180
        assert np.abs(dlon).max() < 1e-6
        assert np.abs(rows.alt_km.to_numpy() - pos.elevation.km).max() < 1e-3
        sub = wgs84.subpoint_of(sat.at(t))
        assert np.abs(rows.lat_deg.to_numpy() - sub.latitude.degrees).max() < 1e-6


def test_access_table_and_csv(tmp_path, capsys):
    out = tmp_path / "windows.csv"
    assert main(["access", str(RAX), "--csv", str(out)]) == 0
    text = capsys.readouterr().out
    assert "ann-arbor" in text and "Eclipses" in text and "Beta" in text
    df = pd.read_csv(out)
    assert tuple(df.columns) == WINDOW_COLUMNS
    assert (df.max_elevation_deg >= 10.0 - 1e-6).all()     # above the 10 deg mask


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_geometry_export(tmp_path, suffix, capsys):
    out = tmp_path / f"geo{suffix}"
    assert main(["geometry", str(RAX), "--out", str(out)]) == 0
    df = pd.read_csv(out) if suffix == ".csv" else pd.read_parquet(out)
    assert len(df) == 1440                     # 1 satellite x 86400 s / 60 s
    for col in ("time_utc", "sunlit_fraction", "beta_deg", "elevation_deg.ann-arbor",
                "range_km.sri", "in_target.poker-flat-isr", "r_ecef_x_km"):
        assert col in df.columns
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_geometry_bad_extension_is_one_line_exit_2(tmp_path, capsys):
    out = tmp_path / "geo.txt"
    assert main(["geometry", str(RAX), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--out" in err[0] and ".parquet" in err[0]
    assert list(tmp_path.iterdir()) == []


def test_access_missing_instance_is_exit_2(tmp_path, capsys):
    assert main(["access", str(tmp_path / "nope.yaml"), "--json"]) == 2
    cap = capsys.readouterr()
    assert cap.out == "" and len(cap.err.strip().splitlines()) == 1
