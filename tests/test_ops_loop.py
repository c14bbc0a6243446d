"""The daily operations loop: plan from a telemetry state, keep a frozen span of a previous
plan, compare a plan with telemetry, and what a plan assumed (through ``swarmsched.cli.main``)."""
from __future__ import annotations

import csv
import hashlib
import json
from datetime import datetime, timedelta, timezone
from pathlib import Path

import jsonschema
import numpy as np
import pytest

from swarmsched.cli import main
from swarmsched.judge.simulate import simulate
from swarmsched.problem.problem import ScheduleProblem
from swarmsched.problem.schedule import Schedule
from swarmsched.solvers.methods import solve

ROOT = Path(__file__).resolve().parents[1]
CUBE = str(ROOT / "instances" / "cubesat-3u-day.yaml")
TLE = ROOT / "instances" / "three-sats.tle"


def _strict(text: str):
    def refuse(name):
        raise ValueError(f"non-strict JSON constant {name}")
    return json.loads(text, parse_constant=refuse)


def _run(argv, capsys):
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture(scope="module")
def day1(tmp_path_factory):
    """A 24 h MILP plan of the 3U CubeSat (the plan the frozen span is kept from)."""
    d = tmp_path_factory.mktemp("loop") / "day1"
    assert main(["solve", CUBE, "--method", "milp", "--out", str(d)]) == 0
    return d


def test_solve_starts_at_the_state(tmp_path, capsys):
    state = tmp_path / "s.csv"
    state.write_text("satellite,utc,soc,raw_bits,processed_bits\n"
                     "CUBE-1,2025-03-20T04:30:00Z,0.81,5e7,1e8\n"
                     "CUBE-1,2025-03-20T05:40:00Z,0.62,2e7,3e7\n"      # the latest at or before the start
                     "CUBE-1,2025-03-20T06:30:00Z,0.10,0,0\n")         # after the start: not used
    out = tmp_path / "p"
    code, _, err = _run(["solve", CUBE, "--start", "2025-03-20T06:00:00Z", "--horizon", "12h", "--state", state,
                         "--out", out], capsys)
    assert code == 0, err
    summ = _strict((out / "summary.json").read_text())
    assert summ["per_satellite"]["CUBE-1"]["initial_soc"] == pytest.approx(0.62, abs=1e-9)
    assert summ["data"]["onboard_start_bits"] == pytest.approx(5e7, rel=1e-9)
    assert summ["violations"] == 0
    with open(out / "schedule.csv") as f:
        rows = list(csv.DictReader(f))
    assert rows[0]["time_utc"] == "2025-03-20T06:00:00Z" and len(rows) == 12 * 60
    sha = hashlib.sha256(state.read_bytes()).hexdigest()
    assert summ["identity"]["inputs"]["state"] == {str(state): sha}
    assert summ["identity"]["inputs"]["start_utc"] == "2025-03-20T06:00:00Z"
    st = summ["assumptions"]["start_state"]
    assert st["source"] == "telemetry" and st["satellites"]["CUBE-1"]["row"] == 2
    assert st["satellites"]["CUBE-1"]["age_s"] == pytest.approx(20 * 60)


@pytest.mark.parametrize("rows, field", [
    ("CUBE-1,2025-03-19T20:00:00Z,0.8\n", "row 1: utc"),                 # 10 h old, limit 6 h
    ("CUBE-1,2025-03-20T05:00:00Z,1.3\n", "row 1: soc"),                 # SoC outside [0, 1]
    ("CUBE-2,2025-03-20T05:00:00Z,0.8\n", "satellite"),                  # CUBE-1 missing
    ("CUBE-1,yesterday,0.8\n", "row 1: utc"),                            # malformed
    ("CUBE-1,2025-03-20T05:00:00Z,\n", "row 1: soc"),
])
def test_a_bad_state_is_one_line_and_exit_2(tmp_path, capsys, rows, field):
    state = tmp_path / "s.csv"
    state.write_text("satellite,utc,soc\n" + rows)
    out = tmp_path / "p"
    code, _, err = _run(["solve", CUBE, "--start", "2025-03-20T06:00:00Z", "--horizon", "1h", "--state", state,
                         "--out", out], capsys)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and str(state) in lines[0] and field in lines[0] and "expected" in lines[0]
    assert not out.exists()


def test_json_records_state_and_age_option(tmp_path, capsys):
    state = tmp_path / "s.json"
    state.write_text(json.dumps([{"satellite": "CUBE-1", "utc": "2025-03-19T20:00:00Z", "soc": 0.7}]))
    code, out, err = _run(["solve", CUBE, "--start", "2025-03-20T06:00:00Z", "--horizon", "2h", "--state", state,
                           "--state-max-age", "12h", "--json"], capsys)
    assert code == 0, err
    assert _strict(out)["initial_soc"] == pytest.approx(0.7)


def test_keep_flies_the_frozen_commands_unchanged(day1, tmp_path, capsys):
    out = tmp_path / "day2"
    code, _, err = _run(["solve", CUBE, "--method", "milp", "--start", "2025-03-20T06:00:00Z", "--horizon", "12h",
                         "--keep", day1, "--freeze", "3h", "--out", out], capsys)
    assert code == 0, err
    lo, hi = "2025-03-20T06:00:00.000Z", "2025-03-20T09:00:00.000Z"
    read = lambda d: list(csv.DictReader(open(d / "commands.csv")))
    key = lambda r: (r["satellite"], r["start_utc"], r["end_utc"], r["mode"], r["attitude"], r["radios"])
    before = [r for r in read(day1) if r["start_utc"] >= lo and r["end_utc"] < hi]
    after = [r for r in read(out) if r["start_utc"] >= lo and r["end_utc"] < hi]
    # the first command kept began before the start; in the new plan it begins at the start
    assert [key(r) for r in before] == [key(r) for r in after[1:]]
    assert len(before) >= 3
    for a, b in zip(before, after[1:]):
        assert float(a["bits"]) == pytest.approx(float(b["bits"]), abs=1.0)
    first_day1 = [r for r in read(day1) if r["start_utc"] < lo < r["end_utc"]]
    assert after[0]["mode"] == first_day1[0]["mode"]
    summ = _strict((out / "summary.json").read_text())
    assert summ["violations"] == 0
    # no seam: the new plan starts at day 1's predicted SoC at 06:00 (its timeline)
    t1 = [r for r in csv.DictReader(open(day1 / "schedule.csv")) if r["time_utc"] == "2025-03-20T05:59:00Z"][0]
    assert summ["initial_soc"] == pytest.approx(float(t1["soc_end"]), abs=1e-6)
    assert summ["assumptions"]["frozen"]["steps"] == 180
    assert "frozen span" in (out / "report.html").read_text()


def test_a_pass_set_up_before_the_horizon_pays_no_set_up_again():
    """Tiny hand-solved case: 4 steps of 60 s in view, 1 W idle + 2 W transmitter, no sun,
    1000 bit/s.  A fresh pass spends 30 s setting up, keyed (the transmitter on, no data), and
    50 J: it sends 210 s of data and ends at 1e4 - 240 - 2 x (30 + 210) - 50 J; a pass set up
    before the horizon sends all 240 s and ends at 1e4 - 3 x 240 J."""
    kw = dict(step_s=60.0, setup_energy_j=50.0, capacity_j=1e4, initial_j=1e4, downlink_initial_bits=1e9,
              setup_time_s=np.array([[30.0]]))
    fresh = ScheduleProblem.tiny(np.zeros(4), np.ones(4), **kw)
    paid = fresh.copy(setup_paid=np.ones((1, 1, 1), bool))
    ends, bits = [], []
    for p in (fresh, paid):
        sched = solve(p, "milp", perpetual="off")
        trace = simulate(p, sched)
        assert not trace.violations
        ends.append(float(trace.energy_j[0, -1]))
        bits.append(trace.downlinked_bits)
    assert bits[0] == pytest.approx((4 * 60 - 30) * 1000.0, rel=1e-6)
    assert bits[1] == pytest.approx(4 * 60 * 1000.0, rel=1e-6)
    assert ends[0] == pytest.approx(1e4 - 240.0 - 2.0 * (30.0 + 210.0) - 50.0, abs=1e-3)
    assert ends[1] == pytest.approx(1e4 - 3.0 * 240.0, abs=1e-3)
    # the greedy heuristic honours the flag the same way
    g = simulate(paid, solve(paid, "greedy"))
    assert not g.violations and g.downlinked_bits == pytest.approx(4 * 60 * 1000.0, rel=1e-6)


def test_replay_against_telemetry(day1, tmp_path, capsys):
    same, low = tmp_path / "same.csv", tmp_path / "low.csv"
    assert main(["replay", str(day1), "--export-telemetry", str(same)]) == 0
    assert main(["replay", str(day1), "--export-telemetry", str(low), "--soc-offset", "-5"]) == 0
    capsys.readouterr()
    code, out, _ = _run(["replay", day1, "--telemetry", same, "--json"], capsys)
    doc = _strict(out)
    assert code == 0 and doc["within_threshold"]
    v = doc["satellites"]["CUBE-1"]
    assert v["rows"] == 145 and v["soc_points"]["max_abs"] < 1e-3 and v["processed_bits"]["max_abs"] < 1.0
    jsonschema.validate(doc, json.loads((ROOT / "docs" / "json-schema" / "replay.json").read_text()))
    # 5 points low: against the timeline.csv SoC the plan wrote (an independent record of the replay)
    png = tmp_path / "r.png"
    code, out, _ = _run(["replay", day1, "--telemetry", low, "--threshold", "4", "--plot", png, "--json"], capsys)
    doc = _strict(out)
    s = doc["satellites"]["CUBE-1"]["soc_points"]
    assert code == 1 and not doc["within_threshold"]
    assert s["max_abs"] == pytest.approx(5.0, abs=1e-3) and s["bias"] == pytest.approx(-5.0, abs=1e-3)
    assert doc["satellites"]["CUBE-1"]["first_exceeds_utc"] == "2025-03-20T00:00:00Z"
    assert png.stat().st_size > 10_000
    assert _run(["replay", day1, "--telemetry", low, "--threshold", "6"], capsys)[0] == 0


def test_replay_prediction_matches_the_written_timeline(day1, tmp_path):
    """The replay interpolates the plan's trace: at step ends it equals schedule.csv's SoC."""
    from swarmsched.ops.replay import compare_telemetry
    rows = [r for r in csv.DictReader(open(day1 / "schedule.csv"))][::97]
    tm = tmp_path / "t.csv"
    start = datetime(2025, 3, 20, tzinfo=timezone.utc)
    with open(tm, "w") as f:
        f.write("satellite,utc,soc\n")
        for r in rows:
            end = start + timedelta(seconds=60 * (int(r["step"]) + 1))
            assert r["end_utc"] == f"{end:%Y-%m-%dT%H:%M:%SZ}"
            f.write(f"CUBE-1,{r['end_utc']},{float(r['soc_end']):.9f}\n")
    doc, _ = compare_telemetry(day1, tm)
    assert doc["satellites"]["CUBE-1"]["soc_points"]["max_abs"] < 1e-5


def test_a_stale_element_set_travels_with_the_plan(tmp_path, capsys):
    one = tmp_path / "one.tle"
    one.write_text("".join(TLE.read_text().splitlines(keepends=True)[:3]))
    out = tmp_path / "p"
    code, text, err = _run(["solve", CUBE, "--tle-file", one, "--allow-stale", "--horizon", "2h", "--out", out], capsys)
    assert code == 0, err
    summ = _strict((out / "summary.json").read_text())
    a = summ["assumptions"]
    es = a["element_sets"][0]
    # epoch 2024-03-19 12:00 (the file's comment) to 2025-03-20 00:00: 365.5 days (2024 is a leap year)
    assert es["kind"] == "tle" and es["age_at_start_days"] == pytest.approx(365.5, abs=1e-6)
    assert es["age_at_end_days"] == pytest.approx(365.5 + 2 / 24, abs=1e-6)
    assert es["beyond_propagation_span"] and a["allow_stale"] and a["warnings"]
    assert "PAST THE PROPAGATION SPAN" in (out / "report.html").read_text()
    assert "WARNING" in text
    assert summ["identity"]["inputs"]["element_file"] == {str(one): hashlib.sha256(one.read_bytes()).hexdigest()}
    # without --allow-stale the same plan is refused at the new start
    assert _run(["solve", CUBE, "--tle-file", one, "--horizon", "2h"], capsys)[0] == 2


def test_conops_on_a_model_without_science_keys(tmp_path, capsys):
    """cubesat-3u has no science keys: utility is the bits brought down, the plan replays
    without a violation, and every file is strict JSON in a folder --out creates."""
    out = tmp_path / "new"
    code, text, err = _run(["conops", CUBE, "--days", "1", "--out", out, "--json"], capsys)
    assert code == 0, err
    doc = _strict(text)
    f = doc["figures"]
    assert f["violations"] == 0 and f["utility"] > 0
    assert f["utility"] == pytest.approx(sum(f["downlinked_bits"]), rel=1e-9)
    assert _strict((out / "conops.json").read_text())["figures"]["utility"] == f["utility"]
    assert {p.name for p in out.iterdir()} == {"conops.json", "conops.md", "conops.csv"}


def test_budget_real_orbit_verdict_is_about_power(capsys):
    code, text, _ = _run(["budget", CUBE, "--orbit", "real", "--timelines", "nominal"], capsys)
    assert code == 0
    assert "verdict: POWER-POSITIVE" in text and "data rules: none broken" in text
    from swarmsched.conops.planner import POWER_RULES
    assert set(POWER_RULES) == {"battery_below_min", "battery_empty", "perpetuity_energy"}


def test_json_writers_are_strict():
    from swarmsched.jsonout import dumps
    text = dumps({"a": float("nan"), "b": [float("inf"), np.float64(2.5)], "c": np.array([1.0, np.nan])})
    assert _strict(text) == {"schema_version": _strict(text)["schema_version"], "a": None, "b": [None, 2.5],
                             "c": [1.0, None]}


def test_compare_and_conops_take_the_state(tmp_path, capsys):
    state = tmp_path / "s.csv"
    state.write_text("satellite,utc,soc\nCUBE-1,2025-03-20T05:50:00Z,0.55\n")
    code, out, err = _run(["compare", CUBE, "--start", "2025-03-20T06:00:00Z", "--horizon", "3h", "--state", state,
                           "--json"], capsys)
    assert code == 0, err
    doc = _strict(out)
    assert doc["assumptions"]["start_state"]["source"] == "telemetry"
    assert all(r["initial_soc"] == pytest.approx(0.55) for r in doc["rows"] if r["status"] != "infeasible")
    code, out, err = _run(["conops", CUBE, "--start", "2025-03-20T06:00:00Z", "--horizon", "12h", "--state", state,
                           "--json"], capsys)
    assert code == 0, err
    doc = _strict(out)
    assert doc["figures"]["violations"] == 0 and doc["assumptions"]["perpetuity"]["rule"] == "from-start"
    # the measured start is the replay's start (orbit 0 starts at the state's SoC)
    assert doc["orbits"][0]["min_soc_pct"] == pytest.approx(55.0, abs=1.0)


def test_keep_refuses_a_start_off_the_kept_grid(day1, tmp_path, capsys):
    code, _, err = _run(["solve", CUBE, "--start", "2025-03-20T06:00:30Z", "--horizon", "1h", "--keep", day1,
                         "--freeze", "1h"], capsys)
    assert code == 2 and "step start of the kept plan" in err
    code, _, err = _run(["solve", CUBE, "--horizon", "1h", "--keep", day1], capsys)
    assert code == 2 and "--freeze" in err


# ----------------------------------------------------------------------------- kept commands as written
def _kept_copy(day1, tmp_path, edit=None):
    """A copy of day 1's folder; ``edit(row)`` applied to every command that starts in 06:00-09:00."""
    import shutil
    d = tmp_path / "kept"
    shutil.copytree(day1, d)
    if edit is not None:
        rows = list(csv.DictReader(open(d / "commands.csv")))
        lines = [i + 2 for i, r in enumerate(rows) if "2025-03-20T06:00" <= r["start_utc"] < "2025-03-20T09:00"]
        for i in lines:
            edit(rows[i - 2])
        with open(d / "commands.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]), lineterminator="\n")
            w.writeheader()
            w.writerows(rows)
        return d, lines
    return d, []


def test_keep_flies_the_kept_commands_as_edited(day1, tmp_path, capsys):
    """Day 1's commands edited to key the S-band transmitter (12 W with its bus) through 06:00-09:00,
    from a measured 40 % at 05:59 (the floor is 30 %: 3.85 Wh above it, a quarter of an hour of
    eclipse at 12 W): the kept commands flown at 1 s break the floor; exit 1 naming it and the line."""
    def key_sband(r):
        r.update(mode="s-pass", attitude="gs-track(axis=sband)", radios="sband")
    kept, lines = _kept_copy(day1, tmp_path, key_sband)
    state = tmp_path / "s.csv"
    state.write_text("satellite,utc,soc\nCUBE-1,2025-03-20T05:59:00Z,0.40\n")
    code, out, err = _run(["solve", CUBE, "--start", "2025-03-20T06:00:00Z", "--horizon", "4h", "--judge", "step",
                           "--keep", kept, "--freeze", "3h", "--state", state], capsys)
    assert code == 1, out + err
    text = " ".join((out + err).split())
    assert "the kept commands flown at 1 s over the frozen span find" in text
    line = int(text.split("kept commands.csv line ")[1].split(":")[0])
    assert line in lines and "battery_below_min" in text.split("kept commands.csv line ")[1][:40]


def test_keep_refuses_a_folder_without_commands(day1, tmp_path, capsys):
    kept, _ = _kept_copy(day1, tmp_path)
    (kept / "commands.csv").unlink()               # as a relaxation's folder (solve --method lp) has none
    code, _, err = _run(["solve", CUBE, "--start", "2025-03-20T06:00:00Z", "--horizon", "1h", "--keep", kept,
                         "--freeze", "1h"], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "--keep: commands.csv" in err and "relaxation" in err


@pytest.mark.parametrize("cut", ["header only", "mid-line"])
def test_keep_refuses_a_truncated_commands_file(day1, tmp_path, capsys, cut):
    """A commands.csv cut after its header (nothing to fly over the freeze) or inside a row is
    one line naming the file, exit 2, nothing planned."""
    kept, _ = _kept_copy(day1, tmp_path)
    text = (kept / "commands.csv").read_text()
    head, first = text.splitlines()[:2]
    (kept / "commands.csv").write_text(head + "\n" if cut == "header only" else head + "\n" + first[:30])
    code, out, err = _run(["solve", CUBE, "--start", "2025-03-20T06:00:00Z", "--horizon", "1h", "--keep", kept,
                           "--freeze", "1h"], capsys)
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1, err
    assert str(kept / "commands.csv") in err
    assert ("no command" if cut == "header only" else "line 2: got ") in err


def test_keep_refuses_a_freeze_past_the_kept_commands(day1, capsys):
    """Day 1 ends at 2025-03-21T00:00Z: from 23:00 one hour of commands is left to keep."""
    code, _, err = _run(["solve", CUBE, "--start", "2025-03-20T23:00:00Z", "--horizon", "4h", "--keep", day1,
                         "--freeze", "3h"], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "--freeze: freeze: got '10800 s'; expected at most 3600 s" in err
    assert "2025-03-21T00:00:00Z" in err


def test_replay_without_a_comparable_row_is_bad_input(day1, tmp_path, capsys):
    tm = tmp_path / "t.csv"
    tm.write_text("satellite,utc,soc\nCUBE-9,2025-03-20T06:00:00Z,0.8\nCUBE-1,2025-03-22T06:00:00Z,0.8\n")
    code, out, err = _run(["replay", day1, "--telemetry", tm], capsys)
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "2 row(s): 1 outside the plan's span, 1 of satellites it does not fly" in err
    assert "at least one row of CUBE-1 between 2025-03-20T00:00:00Z and 2025-03-21T00:00:00Z" in err


def test_kept_contract_commands_laid_on_the_steps_hand_solved():
    """Four 60 s steps, no sun, the station in view in steps 1-2 (a pass from 60 s), set-up 30 s
    and 50 J, 1000 bit/s, idle 1 W, transmitter 2 W.  The contract rows: idle, the set-up row
    60-90 s, data 90-180 s (90 s, 90 kbit), idle.  On the steps: the data go 30 s in step 1
    (after the set-up) and 60 s in step 2; the pass is used at step 1; the replay carries
    90 kbit and ends at 1e4 - 1 x 240 - 2 x 120 - 50 J."""
    from swarmsched.ops.keep import commands_schedule
    from swarmsched.problem.commands import Command
    p = ScheduleProblem.tiny(np.zeros(4), np.array([0.0, 1.0, 1.0, 0.0]), setup_time_s=np.array([[30.0]]),
                             setup_energy_j=50.0, capacity_j=1e4, initial_j=1e4)
    rows = [(0, 60, "idle", (), (), 0.0, None, 0.0), (60, 90, "downlink", ("radio0",), ("gs0",), 0.0, None, 0.0),
            (90, 180, "downlink", ("radio0",), ("gs0",), 90.0, 1000.0, 90000.0),
            (180, 240, "idle", (), (), 0.0, None, 0.0)]
    cmds = [Command(i + 2, "sat0", a, b, m, "any", r, g, tx, rate, bits, 0.0)
            for i, (a, b, m, r, g, tx, rate, bits) in enumerate(rows)]
    sched = commands_schedule(p, cmds)
    assert sched.duty[0].tolist() == [[1.0, 0.0], [0.0, 1.0], [0.0, 1.0], [1.0, 0.0]]
    assert sched.tx_time[0, :, 0, 0].tolist() == pytest.approx([0.0, 0.5, 1.0, 0.0])
    assert sched.bits[0, :, 0, 0].tolist() == pytest.approx([0.0, 30000.0, 60000.0, 0.0])
    assert np.flatnonzero(sched.pass_used[0, :, 0, 0]).tolist() == [1]
    trace = simulate(p, sched)
    assert not trace.violations
    assert trace.downlinked_bits == pytest.approx(90000.0)
    assert trace.energy_j[0, -1] == pytest.approx(1e4 - 240.0 - 2.0 * 120.0 - 50.0, abs=1e-6)


def test_kept_slew_rows_are_booked_to_the_higher_load_neighbour():
    """A 30 s slew between idle (1 W) and downlink (3 W) at the end of step 0: in the step model
    it is downlink time (the higher load), so step 0 is half idle, half downlink."""
    from swarmsched.ops.keep import commands_schedule
    from swarmsched.problem.commands import Command
    p = ScheduleProblem.tiny(np.zeros(2), np.array([0.0, 1.0]))
    cmds = [Command(2, "sat0", 0, 30, "idle", "a", (), (), 0.0, None, 0.0, 0.0),
            Command(3, "sat0", 30, 60, "slew", "a->b", (), (), 0.0, None, 0.0, 0.0),
            Command(4, "sat0", 60, 120, "downlink", "b", ("radio0",), (), 0.0, None, 0.0, 0.0)]
    sched = commands_schedule(p, cmds)
    assert sched.duty[0].tolist() == [[0.5, 0.5], [0.0, 1.0]]
