"""Plan products of ``solve --out``: commands.csv, passes.csv look angles and margin, passes.ics,
report.html (loaded in headless Chromium).

Reference values: hand-laid slices of one step (the slice order rule of
``swarmsched.report.commands``), the schedule's own duty cycles (the commands must add up to
them), the geometry's refined access windows (the mask at AOS and LOS, the culmination),
skyfield's topocentric azimuth (an independent implementation), a hand-solved link margin,
and icalendar's parser.
"""
from __future__ import annotations

import csv
import re
import shutil
import subprocess
import warnings
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import pytest

from swarmsched.cli import main
from swarmsched import ScheduleProblem, simulate, solve
from swarmsched.problem.build import build
from swarmsched.report.commands import command_rows, order_step
from swarmsched.report.passes import pass_margin_db, window_look_angles
from swarmsched.report.tables import pass_rows
from swarmsched.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
RAX = ROOT / "instances" / "rax-1day.yaml"


def _spans(slices):
    return [(sl.mode, round(sl.start_s, 6), round(sl.end_s, 6)) for sl in slices]


# ----------------------------------------------------------------------------- one step, by hand
def test_order_without_transmission_consuming_first_then_mode_order():
    # modes 0 and 2 charge (net >= 0), 1 and 3 consume: 1, 3, then 0, 2, each duty x 60 s
    duty = np.array([0.25, 0.25, 0.125, 0.375])
    net = np.array([2.0, -1.0, 0.0, -3.0])
    got = _spans(order_step(duty, net, 600.0, 60.0))
    assert got == [(1, 600.0, 615.0), (3, 615.0, 637.5), (0, 637.5, 652.5), (2, 652.5, 660.0)]


def test_order_keying_block_starts_at_aos():
    # mode 2 keys the radio; the station rises at 620 s, the slice is 15 s: [620, 635);
    # the others (1 consuming, then 0 charging) fill the rest, mode 1 cut around the block
    duty = np.array([0.5, 0.25, 0.25])
    net = np.array([1.0, -1.0, -5.0])
    got = _spans(order_step(duty, net, 600.0, 60.0, {2: (620.0, 660.0)}))
    assert got == [(1, 600.0, 615.0), (0, 615.0, 620.0), (2, 620.0, 635.0), (0, 635.0, 660.0)]


def test_order_keying_block_ends_at_step_end_when_longer_than_what_is_left():
    # AOS at 650 s, 30 s of keying: the block is [630, 660), covering all 10 s of view
    duty = np.array([0.5, 0.5])
    got = _spans(order_step(duty, np.array([1.0, -4.0]), 600.0, 60.0, {1: (650.0, 660.0)}))
    assert got == [(0, 600.0, 630.0), (1, 630.0, 660.0)]


def test_order_keying_block_first_when_the_pass_goes_on():
    # in view from the step start (LOS at 640 s): the radio flies first
    duty = np.array([0.75, 0.25])
    got = _spans(order_step(duty, np.array([-1.0, -4.0]), 0.0, 60.0, {1: (0.0, 40.0)}))
    assert got == [(1, 0.0, 15.0), (0, 15.0, 60.0)]


def test_order_two_stations_earliest_view_end_first():
    # radio A (mode 1) sees a station until 18 s, radio B (mode 2) another from 28 s to the end:
    # A at [0, 17.9), a gap for mode 0, B at [27.7, 60) - each radio over its own station
    duty = np.array([9.8, 17.9, 32.3]) / 60.0
    got = _spans(order_step(duty, np.array([1.0, -2.0, -2.0]), 0.0, 60.0, {1: (0.0, 18.0), 2: (28.0, 60.0)}))
    assert got == [(1, 0.0, 17.9), (0, 17.9, 27.7), (2, 27.7, 60.0)]


# ----------------------------------------------------------------------------- the RAX day
@pytest.fixture(scope="module")
def rax(rax_day):
    built = rax_day
    schedule = solve(built.problem, "lp")
    return built, schedule, simulate(built.problem, schedule)


def _secs(text: str, start: datetime) -> float:
    when = datetime.strptime(text, "%Y-%m-%dT%H:%M:%S.%fZ").replace(tzinfo=timezone.utc)
    return (when - start).total_seconds()


def test_commands_add_up_to_the_duty_cycles_to_the_second(rax):
    built, schedule, trace = rax
    p = built.problem
    rows = command_rows(built, schedule, trace)
    start = built.times_utc[0]
    for s, sat in enumerate(p.satellite_names):
        mine = [r for r in rows if r["satellite"] == sat]
        # contiguous from the start to the end of the horizon, no overlap, no gap
        edges = [(_secs(r["start_utc"], start), _secs(r["end_utc"], start)) for r in mine]
        assert edges[0][0] == 0.0 and edges[-1][1] == pytest.approx(p.horizon_s, abs=1e-3)
        assert all(abs(b0 - a1) < 1e-6 for (_, a1), (b0, _) in zip(edges, edges[1:]))
        # merged: no two consecutive commands of the same mode
        assert all(a["mode"] != b["mode"] for a, b in zip(mine, mine[1:]))
        for m, mode in enumerate(p.mode_names):
            flown = sum(b - a for (a, b), r in zip(edges, mine) if r["mode"] == mode)
            assert abs(flown - schedule.duty[s, :, m].sum() * p.step_s) < 1.0, mode


def test_downlink_commands_lie_inside_their_stations_windows(rax):
    built, schedule, trace = rax
    start = built.times_utc[0]
    rows = [r for r in command_rows(built, schedule, trace) if r["bits"] > 0]
    # whole bits per command: the sum is within half a bit per command of the replay's
    assert rows and abs(sum(r["bits"] for r in rows) - trace.downlinked_bits) <= 0.5 * len(rows)
    for r in rows:
        a, b = _secs(r["start_utc"], start), _secs(r["end_utc"], start)
        spans = [((w.aos_utc - start).total_seconds(), (w.los_utc - start).total_seconds())
                 for w in built.windows if w.station in r["stations"].split("+")]
        # the transmit time is inside the command and inside a window of the station
        overlap = max(min(b, hi) - max(a, lo) for lo, hi in spans)
        assert overlap >= r["tx_s"] - 2e-3, r


def test_look_angles_at_the_mask_and_the_culmination(rax):
    built, _, _ = rax
    masks = {st.name: st.min_elevation_deg for st in built.scenario.ground_stations}
    for w in built.windows:
        look = window_look_angles(built.geometry, w)
        end = (w.los_utc - built.times_utc[0]).total_seconds()
        assert look.aos_elevation_deg == pytest.approx(masks[w.station], abs=0.01)
        if end < built.geometry.grid.duration_s - 1:        # a window cut by the horizon end is not at the mask
            assert look.los_elevation_deg == pytest.approx(masks[w.station], abs=0.01)
        assert look.max_elevation_deg == pytest.approx(w.max_elevation_deg, abs=0.01)


def test_aos_azimuth_matches_skyfield(rax):
    warnings.simplefilter("ignore")
    from skyfield.api import EarthSatellite, wgs84
    from swarmsched.geometry.sun import skyfield_context

    built, _, _ = rax
    ts, _ = skyfield_context()
    geo = built.geometry
    sat = EarthSatellite.from_satrec(geo.satrecs[0], ts)
    for w in built.windows:
        st = geo.stations[geo.station_names.index(w.station)]
        top = wgs84.latlon(st.lat_deg, st.lon_deg, st.altitude_m)
        look = window_look_angles(geo, w)
        for when, az in ((w.aos_utc, look.aos_azimuth_deg), (look.max_utc, look.max_azimuth_deg)):
            sky = (sat - top).at(ts.from_datetime(when)).altaz()[1].degrees
            assert abs((az - sky + 180.0) % 360.0 - 180.0) < 0.05


def test_margin_hand_solved():
    # alpha = 1000 bit/s / 2 W = 500 bit/J: the link closes at 1000 bit/s; 500 bit/s flown over
    # half of a 60 s step (15 000 bit) leaves 10 log10(1000 / 500) = 3.0103 dB
    p = ScheduleProblem.tiny(np.full(3, 5.0), np.ones(3), rate_bps=1000.0, tx_power_w=2.0)
    bits = np.array([[0.0], [15_000.0], [0.0]])
    tx = np.array([[0.0], [0.5], [0.0]])
    assert pass_margin_db(p, 0, 0, slice(0, 3), bits, tx, np.array([False])) == pytest.approx(3.0103, abs=1e-4)
    assert pass_margin_db(p, 0, 0, slice(0, 3), bits, tx, np.array([True])) is None     # fixed rate
    assert pass_margin_db(p, 0, 0, slice(0, 3), 0 * bits, tx, np.array([False])) is None  # unused


# ----------------------------------------------------------------------------- solve --out
@pytest.fixture(scope="module")
def out_dir(tmp_path_factory):
    # three satellites from a TLE file, two stations from a CSV (instances/tle-fleet.yaml)
    out = tmp_path_factory.mktemp("fleet-products")
    fleet = ROOT / "instances" / "tle-fleet.yaml"
    assert main(["solve", str(fleet), "--out", str(out), "--json"]) == 0
    return out


def test_solve_out_holds_every_product(out_dir):
    for name in ("schedule.csv", "passes.csv", "timeline.csv", "summary.json", "problem.npz", "commands.csv",
                 "passes.ics", "report.html"):
        assert (out_dir / name).stat().st_size > 0, name
    with open(out_dir / "commands.csv", newline="") as f:
        sats = {r["satellite"] for r in csv.DictReader(f)}
    assert len(sats) == 3


def test_passes_ics_one_event_per_used_pass(out_dir):
    from icalendar import Calendar

    with open(out_dir / "passes.csv", newline="") as f:
        used = [r for r in csv.DictReader(f) if r["used"] == "True"]
    cal = Calendar.from_ical((out_dir / "passes.ics").read_bytes())
    events = list(cal.walk("VEVENT"))
    assert len(events) == len(used) > 0
    for station in {r["station"] for r in used}:
        mine = sorted(e.decoded("dtstart") for e in events if str(e["location"]) == station)
        aos = sorted(datetime.strptime(r["aos_utc"], "%Y-%m-%dT%H:%M:%S.%fZ").replace(tzinfo=timezone.utc,
                                                                                      microsecond=0)
                     for r in used if r["station"] == station)
        assert mine == aos
    assert len({str(e["uid"]) for e in events}) == len(events)


def test_report_html_is_self_contained(out_dir):
    text = (out_dir / "report.html").read_text()
    assert not re.search(r"""(src|href)\s*=\s*["']?\s*(https?:)?//""", text, re.I)
    assert not re.search(r"url\(\s*['\"]?(https?:)?//", text, re.I)
    assert "<script" not in text.lower() and "<link" not in text.lower()
    assert text.count("src='data:image/png;base64,") == 4
    for heading in ("Summary", "Timeline", "Passes used", "Orbital timeline", "Notes and assumptions"):
        assert f"<h2>{heading}" in text


def test_report_html_shows_compare_rows(rax, tmp_path):
    from swarmsched.report.products import write_plan_products
    from swarmsched.report.tables import summary

    built, schedule, trace = rax
    rows = [{"plan": "greedy", "downlinked [Mbit]": 1.25}, {"plan": "lp", "downlinked [Mbit]": 181.79}]
    write_plan_products(tmp_path, built, schedule, trace, summary("rax", built, schedule, trace), rows)
    text = (tmp_path / "report.html").read_text()
    assert "<h2>Plans compared</h2>" in text and "181.790" in text and "greedy" in text


def test_report_renders_in_chromium(out_dir, tmp_path):
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        pytest.skip("chromium not installed (.ci/run installs it)")
    shot = tmp_path / "report.png"
    subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu", f"--screenshot={shot}",
                    "--window-size=1280,2400", (out_dir / "report.html").as_uri()],
                   check=True, capture_output=True, timeout=120)
    import matplotlib.image as mpimg
    img = mpimg.imread(str(shot))
    assert img.shape[:2] == (2400, 1280)
    grey = img[..., :3].mean(axis=2)
    # not blank: text and figures darken a fair share of the page
    assert (grey < 0.9).mean() > 0.03 and grey.std() > 0.05


def test_commands_outside_view_hand_made(rax):
    from swarmsched.report.commands import commands_outside_view

    built, _, _ = rax
    w = built.windows[1]
    aos = w.aos_utc

    def row(offset_s, length_s, tx_s):
        from datetime import timedelta
        fmt = lambda t: t.strftime("%Y-%m-%dT%H:%M:%S.") + f"{t.microsecond // 1000:03d}Z"
        a = aos + timedelta(seconds=offset_s)
        return {"satellite": w.satellite, "stations": w.station, "start_utc": fmt(a),
                "end_utc": fmt(a + timedelta(seconds=length_s)), "tx_s": tx_s}

    # 40 s from 30 s before AOS: 10 s in view; 30 s of transmission cannot fit, 10 s can
    late, fits = row(-30.0, 40.0, 30.0), row(-30.0, 40.0, 10.0)
    assert commands_outside_view(built, [late, fits]) == [late]


def test_user_guide_example_plans_every_pass():
    example = ROOT / "instances" / "cubesat-3u-day.yaml"
    built = build(load_scenario(example))
    schedule = solve(built.problem, "lp")
    trace = simulate(built.problem, schedule)
    assert schedule.status == "optimal" and not trace.violations
    rows = pass_rows(built, schedule, trace)
    assert len(rows) == 4 and all(r["used"] for r in rows)
    # S-band closes at 1 Mbit/s with margin: the 3 m dish and a 6 dBi patch at <= 2500 km
    assert all(r["margin_db"] > 3.0 for r in rows)


def test_gantt_draws_slews_and_keyed_blocks_from_the_command_rows():
    """The contract rows of the 3U pass (tests/test_check.py): one slew row on the Gantt per slew
    row, the one set-up row hatched, the one data row edged."""
    from datetime import timedelta

    from matplotlib.collections import PolyCollection

    from swarmsched.problem.commands import Command
    from swarmsched.report.figures import modes_figure
    start = datetime(2025, 3, 20, 11, 30, tzinfo=timezone.utc)
    built = build(load_scenario(str(ROOT / "instances" / "cubesat-3u-day.yaml")).model_copy(
        update={"start_utc": start, "duration_s": 1800.0}))
    track = "gs-track(axis=sband)"
    rows = [(0, 616, "idle", "sun", (), (), 0.0), (616, 676, "slew", f"sun->{track}", (), (), 0.0),
            (676, 706, "s-pass", track, ("sband",), ("munich",), 0.0),
            (706, 956, "s-pass", track, ("sband",), ("munich",), 250.0),
            (956, 1016, "slew", f"{track}->sun", (), (), 0.0), (1016, 1800, "idle", "sun", (), (), 0.0)]
    cmds = [Command(i + 2, "CUBE-1", a, b, m, att, r, g, tx, 1e6 if tx else None, tx * 1e6, 0.0)
            for i, (a, b, m, att, r, g, tx) in enumerate(rows)]
    sched = solve(built.problem, "greedy")
    fig = modes_figure(built, sched, simulate(built.problem, sched), commands=cmds)
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.get_yticklabels()][-1] == "slew"
    bars = [c for c in ax.collections if isinstance(c, PolyCollection)]
    hatched = [c for c in bars if c.get_hatch() == "////"]
    slews = [c for c in bars if c.get_hatch() == "xx"]
    assert len(hatched) == 1 and len(slews) == 1 and len(slews[0].get_paths()) == 2
    x0 = hatched[0].get_paths()[0].vertices[:, 0].min()
    import matplotlib.dates as mdates
    assert mdates.num2date(x0) == pytest.approx(start + timedelta(seconds=676), abs=timedelta(seconds=0.01))
