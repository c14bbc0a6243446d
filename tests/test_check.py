"""``swarmsched check PLAN_DIR``: a command file re-checked at 1 s without the optimiser, and the
time-limited MILP and the maximum fidelity that the same plans go through."""
from __future__ import annotations

import csv
import io
import json
import shutil
from datetime import datetime, timedelta, timezone
from pathlib import Path

import numpy as np
import pytest

from swarmsched.cli import main

ROOT = Path(__file__).resolve().parents[1]
RAX = str(ROOT / "instances" / "rax-1day.yaml")


def _utc(text):
    fmt = "%Y-%m-%dT%H:%M:%S.%fZ" if "." in text else "%Y-%m-%dT%H:%M:%SZ"
    return datetime.strptime(text, fmt).replace(tzinfo=timezone.utc)


def _ms(when):
    return when.strftime("%Y-%m-%dT%H:%M:%S.") + f"{when.microsecond // 1000:03d}Z"


@pytest.fixture(scope="module")
def plan(tmp_path_factory):
    """A 6 h MILP plan of RAX (rates 9600 and 115200 bit/s, no set-up) written by solve: the
    steady state, which starts with data on board, so that the first passes carry data."""
    out = tmp_path_factory.mktemp("check") / "plan"
    assert main(["solve", RAX, "--method", "milp", "--horizon", "6h", "--perpetual", "cyclic", "--out", str(out)]) == 0
    return out


def _copy(plan, tmp_path):
    dst = tmp_path / "plan"
    shutil.copytree(plan, dst)
    return dst


def _rows(folder):
    with (folder / "commands.csv").open(newline="") as fh:
        return list(csv.DictReader(fh))


def _write(folder, rows):
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
    w.writeheader()
    w.writerows(rows)
    (folder / "commands.csv").write_text(buf.getvalue())


def _check_json(capsys, folder):
    import jsonschema
    code = main(["check", str(folder), "--json"])
    doc = json.loads(capsys.readouterr().out)
    jsonschema.validate(doc, json.loads((ROOT / "docs" / "json-schema" / "check.json").read_text()))
    return code, doc


def test_check_reads_the_columns_solve_writes():
    """The parser reads the writer's header: the contract's columns, or a file written before
    processed_bits (read with the fallback its note states)."""
    from swarmsched.problem.commands import COMMAND_COLUMNS, LEGACY_COLUMNS
    from swarmsched.report.commands import COMMAND_COLUMNS as WRITTEN
    assert WRITTEN in (COMMAND_COLUMNS, LEGACY_COLUMNS)
    assert COMMAND_COLUMNS[-1] == "processed_bits" and COMMAND_COLUMNS[:-1] == LEGACY_COLUMNS


def test_check_passes_what_solve_wrote(plan, capsys):
    code, doc = _check_json(capsys, plan)
    assert code == 0 and doc["flyable"] and doc["violations"] == []
    assert doc["commands"] == len(_rows(plan)) and doc["step_s"] == 1.0
    # the battery replayed at 1 s stays on the floor the model gives (80.191 % of capacity)
    b = doc["battery"]["RAX"]
    assert b["floor_soc"] == pytest.approx(0.80191) and b["min_soc"] >= b["floor_soc"] - 1e-6


def test_check_names_a_command_moved_before_aos(plan, tmp_path, capsys):
    folder = _copy(plan, tmp_path)
    rows = _rows(folder)
    i = next(j for j, r in enumerate(rows) if float(r["tx_s"]) > 10)
    r = rows[i]
    with (folder / "passes.csv").open(newline="") as fh:
        aos = max(_utc(p["aos_utc"]) for p in csv.DictReader(fh)
                  if p["station"] == r["stations"] and _utc(p["aos_utc"]) <= _utc(r["start_utc"]) + timedelta(seconds=1))
    # the whole command now ends 5 s before AOS: none of its transmit time is in view
    end = aos - timedelta(seconds=5)
    r["end_utc"], r["start_utc"] = _ms(end), _ms(end - timedelta(seconds=float(r["duration_s"])))
    _write(folder, rows)
    code, doc = _check_json(capsys, folder)
    assert code == 1 and not doc["flyable"]
    mine = [v for v in doc["violations"] if v["line"] == i + 2]
    view = next(v for v in mine if v["rule"] == "outside_view")
    assert view["amount"] == pytest.approx(float(r["tx_s"]), abs=0.2)
    assert any(v["rule"] == "commands_overlap" or v["rule"] == "commands_gap" for v in doc["violations"])


def test_check_names_a_raised_rate(plan, tmp_path, capsys):
    folder = _copy(plan, tmp_path)
    rows = _rows(folder)
    i = next(j for j, r in enumerate(rows) if float(r["rate_bps"]) == pytest.approx(115200.0))
    rows[i]["rate_bps"] = "230400.0"
    rows[i]["bits"] = str(2 * float(rows[i]["bits"]))
    _write(folder, rows)
    code = main(["check", str(folder)])
    out = capsys.readouterr().out
    assert code == 1
    assert f"line {i + 2}: rate_not_listed: 230400 bit/s; listed: 115200 bit/s" in out


def test_check_bad_input_is_one_line_and_exit_2(plan, tmp_path, capsys):
    folder = _copy(plan, tmp_path)
    rows = _rows(folder)
    rows[3]["start_utc"] = "yesterday"
    _write(folder, rows)
    assert main(["check", str(folder)]) == 2
    err = capsys.readouterr().err.strip()
    assert "commands.csv: line 5: start_utc: got 'yesterday'; expected ISO 8601 UTC" in err
    assert len(err.splitlines()) == 1
    assert main(["check", str(tmp_path / "missing")]) == 2
    (folder / "commands.csv").unlink()
    assert main(["check", str(folder)]) == 2
    assert "commands.csv" in capsys.readouterr().err


@pytest.mark.parametrize("field, value, words", [
    ("duration_s", "-60.0", "line 5: duration_s: got '-60.0'; expected a finite number >= 0"),
    ("duration_s", "1.0", "line 5: duration_s: got '1.0'; expected end_utc - start_utc = "),
    ("mode", "warp", "commands.csv: line 5: mode: got 'warp'; expected one of "),
    ("satellite", "GHOST", "commands.csv: line 5: satellite: got 'GHOST'; expected one of "),
])
def test_check_refuses_a_row_that_contradicts_itself_or_the_scenario(plan, tmp_path, capsys, field, value, words):
    """A duration that is not end - start, or a name the scenario lacks, is one line naming
    commands.csv (not only its folder), the line, the field and the value; exit 2."""
    folder = _copy(plan, tmp_path)
    rows = _rows(folder)
    rows[3][field] = value
    _write(folder, rows)
    assert main(["check", str(folder)]) == 2
    err = capsys.readouterr().err.strip()
    assert words in err and str(folder / "commands.csv") in err and len(err.splitlines()) == 1, err


def test_time_limited_milp_keeps_the_cyclic_rule():
    """A limit too short for the solver returns the greedy plan under the rule: a cyclic plan
    that ends with at least its start energy and replays without a violation."""
    from swarmsched.problem.build import build
    from swarmsched.scenario import load_scenario
    from swarmsched.solvers.compare import plan as plan_and_judge
    built = build(load_scenario(RAX), horizon_s=12 * 3600.0)
    sched, trace = plan_and_judge(built.problem, "milp", perpetual="cyclic", time_limit_s=1e-3)
    assert sched.status == "time_limit" and sched.perpetual == "cyclic"
    assert trace.violations == []
    assert trace.downlinked_bits > 0
    assert np.all(trace.energy_j[:, -1] >= trace.energy_j[:, 0] - 1e-2)   # the replay's tolerance [J]


def test_compare_at_maximum_fidelity(capsys):
    """The maximum model (always in view, mean power, large battery) in every row: the LP,
    ending with at least the heuristics' lowest end energy, carries at least each of them."""
    code = main(["compare", RAX, "--fidelity", "maximum", "--horizon", "6h", "--json"])
    assert code == 0
    doc = json.loads(capsys.readouterr().out)
    rows = {r["plan"]: r for r in doc["rows"]}
    # the LP row's figure in the table is its bound, at least the MILP's replay
    from swarmsched.report.console import compare_records
    shown = {r["plan"]: r["figure_bits"] for r in compare_records(doc)}
    assert shown["lp"] == rows["lp"]["bound_bits"] and shown["lp"] >= rows["milp"]["downlinked_bits"] - 1.0
    for h in ("greedy", "energy-aware", "rolling"):
        assert rows[h]["fidelity"] == "maximum"
        assert rows["lp"]["downlinked_bits"] >= rows[h]["downlinked_bits"] - 1.0
        assert rows["milp"]["downlinked_bits"] >= rows[h]["downlinked_bits"] - 1.0
    assert main(["solve", RAX, "--method", "rolling", "--fidelity", "maximum", "--horizon", "6h"]) == 0


@pytest.mark.slow
@pytest.mark.parametrize("instance, limit_s", [
    ("swarmex-sci.yaml", 10.0),
    pytest.param("qb50-1day.yaml", 6.0, marks=pytest.mark.xfail(
        reason="50 satellites x 50 stations: the greedy's set-up (link support, energy ahead) and the replay "
               "are outside the heuristic's deadline; 13 s for a 6 s limit on a loaded 2-core machine",
        strict=False)),
])
def test_time_limit_cases(instance, limit_s, request):
    if "slow" not in (request.config.option.markexpr or ""):
        pytest.skip("slow: run with pytest -m slow")
    import time

    from swarmsched.problem.build import build
    from swarmsched.scenario import load_scenario
    from swarmsched.solvers.compare import plan as plan_and_judge
    built = build(load_scenario(str(ROOT / "instances" / instance)))
    t0 = time.perf_counter()
    sched, trace = plan_and_judge(built.problem, "milp", perpetual="cyclic", time_limit_s=limit_s)
    # the limit covers the program's build, the solve and the replay (the geometry is before it)
    assert time.perf_counter() - t0 <= 1.1 * limit_s + 2.0
    if sched.status == "time_limit":    # a plan: it keeps the rule it reports and brings data down
        assert sched.perpetual == "cyclic" and trace.violations == [] and trace.downlinked_bits > 0
    else:                               # never an exit 0 with nothing brought down
        assert sched.status == "error" and "longer --time-limit" in sched.reason


def test_check_rebuilds_the_plan_at_its_own_start(tmp_path, capsys):
    """A plan made with --start is checked on the geometry of that start: its commands pass,
    and the same commands against the scenario's own start do not (the passes are elsewhere)."""
    out = tmp_path / "later"
    assert main(["solve", RAX, "--method", "milp", "--start", "2009-05-28T03:00:00Z", "--horizon", "6h",
                 "--out", str(out)]) == 0
    capsys.readouterr()
    code, doc = _check_json(capsys, out)
    assert code == 0 and doc["flyable"]
    summary = json.loads((out / "summary.json").read_text())
    summary["identity"]["options"]["start"] = None
    (out / "summary.json").write_text(json.dumps(summary))
    code, doc = _check_json(capsys, out)
    assert code == 1 and any(v["rule"] == "outside_view" for v in doc["violations"])


def _tx_row(rows):
    return next(j for j, r in enumerate(rows) if float(r["tx_s"]) > 10)


def _more_bits(rows, summ):
    i = _tx_row(rows)
    rows[i]["bits"] = str(int(10 * float(rows[i]["rate_bps"]) * float(rows[i]["tx_s"])))
    return i


def _past_horizon(rows, summ):
    r = rows[-1]
    r["end_utc"] = _ms(_utc(r["end_utc"]) + timedelta(seconds=60))
    r["duration_s"] = str(float(r["duration_s"]) + 60)
    return len(rows) - 1


def _unkeyed(rows, summ):
    i = _tx_row(rows)
    rows[i]["mode"], rows[i]["radios"] = "nominal", ""     # nominal keys no radio
    return i


def _overlap(rows, summ):
    r = rows[0]
    r["end_utc"] = _ms(_utc(r["end_utc"]) + timedelta(seconds=30))
    r["duration_s"] = str(float(r["duration_s"]) + 30)
    return 1                                                # the next command starts inside it


def _gap(rows, summ):
    del rows[1]
    return None


def _below_floor(rows, summ):
    summ["per_satellite"]["RAX"]["initial_soc"] = 0.5        # the floor is 80.191 %
    return None


@pytest.mark.parametrize("tamper, rule", [(_more_bits, "bits_above_rate"), (_past_horizon, "command_after_horizon"),
                                          (_unkeyed, "radio_not_keyed"), (_gap, "commands_gap"),
                                          (_overlap, "commands_overlap"),
                                          (_below_floor, "battery_below_min")])
def test_check_names_each_broken_rule(plan, tmp_path, capsys, tamper, rule):
    """A plan solve wrote, tampered one way: check exits 1 and names the rule (at the line
    tampered where the rule is of one command)."""
    from swarmsched.judge.check import RULES
    assert rule in RULES
    folder = _copy(plan, tmp_path)
    rows = _rows(folder)
    summ = json.loads((folder / "summary.json").read_text())
    i = tamper(rows, summ)
    _write(folder, rows)
    (folder / "summary.json").write_text(json.dumps(summ))
    code, doc = _check_json(capsys, folder)
    assert code == 1 and not doc["flyable"]
    hits = [v for v in doc["violations"] if v["rule"] == rule]
    assert hits and (i is None or any(v["line"] == i + 2 for v in hits))


def _variant(tmp_path, *, overrides: str = "", model_text=None, twin: bool = False) -> str:
    """rax-1day.yaml with the RAX entry changed: ``overrides`` its radio_overrides, ``model_text``
    the text of its model file, ``twin`` a second satellite RAX2 on the same orbit."""
    text = Path(RAX).read_text()
    model = ROOT / "models" / "rax.yaml"
    if model_text is not None:
        model = tmp_path / "rax-model.yaml"
        model.write_text(model_text)
    text = text.replace("../models/rax.yaml", str(model))
    if overrides:
        text = text.replace("    mission_year: 0\n", f"    mission_year: 0\n    radio_overrides: {overrides}\n", 1)
    if twin:
        head, rest = text.split("spacecraft:\n", 1)
        entry, tail = rest.split("ground_stations:", 1)
        text = head + "spacecraft:\n" + entry + entry.replace("name: RAX", "name: RAX2") + "ground_stations:" + tail
    path = tmp_path / "variant.yaml"
    path.write_text(text)
    return str(path)


def _check_against(capsys, folder, scenario):
    code = main(["check", str(folder), "--json", "--scenario", scenario])
    return code, json.loads(capsys.readouterr().out)


def _sband_rows(rows):
    return [j for j, r in enumerate(rows) if "sband" in r["radios"] and float(r["tx_s"]) > 10]


@pytest.mark.parametrize("overrides, rule", [("{sband: {setup_time_s: 45}}", "setup_time"),
                                             ("{sband: {min_pass_s: 86400}}", "min_pass")])
def test_check_holds_the_plan_to_the_radio_it_is_checked_against(plan, tmp_path, capsys, overrides, rule):
    """The plan was made for an S-band radio without set-up or minimum pass; checked against one
    with 45 s of set-up its full-pass S-band commands send inside the set-up, and against a
    minimum pass of a day every pass is too short."""
    folder = _copy(plan, tmp_path)
    code, doc = _check_against(capsys, folder, _variant(tmp_path, overrides=overrides))
    lines = {j + 2 for j in _sband_rows(_rows(folder))}
    assert code == 1 and lines
    assert {v["line"] for v in doc["violations"] if v["rule"] == rule} & lines


def test_check_a_station_serves_one_satellite_at_a_time(plan, tmp_path, capsys):
    """Two satellites on one orbit flying the same commands at the actualized fidelity: each
    station hears both at once."""
    folder = _copy(plan, tmp_path)
    rows = _rows(folder)
    _write(folder, rows + [dict(r, satellite="RAX2") for r in rows])
    summ = json.loads((folder / "summary.json").read_text())
    summ["fidelity"] = "actualized"
    (folder / "summary.json").write_text(json.dumps(summ))
    code, doc = _check_against(capsys, folder, _variant(tmp_path, twin=True))
    assert code == 1
    hits = [v for v in doc["violations"] if v["rule"] == "station_satellites"]
    assert {v["satellite"] for v in hits} == {"RAX", "RAX2"}


@pytest.fixture(scope="module")
def cirbe_plan(tmp_path_factory):
    """CIRBE's first 7 h (one pass over Boulder at 18:26), planned by solve: its downlink mode
    keys the S-band and the UHF radio together, both to Boulder."""
    out = tmp_path_factory.mktemp("check-cirbe") / "plan"
    assert main(["solve", str(ROOT / "instances" / "cirbe.yaml"), "--horizon", "7h", "--out", str(out)]) == 0
    return out


@pytest.mark.slow      # its own plan (CIRBE's 7 h, about 5 s): the one shipped model keying two radios at once
def test_check_a_station_hears_one_radio_at_a_time(cirbe_plan, tmp_path, capsys):
    """A command that sends on both radios at once (their listed rates summed, 1 Mbit/s +
    9600 bit/s) for its whole transmit time asks Boulder's one receiver for twice that time
    inside the command's view: more than the view holds."""
    folder = _copy(cirbe_plan, tmp_path)
    rows = _rows(folder)
    i = next(j for j, r in enumerate(rows) if r["radios"] == "sband+uhf" and float(r["tx_s"]) > 10)
    rows[i]["rate_bps"] = "1009600.0"
    rows[i]["bits"] = str(int(1009600 * float(rows[i]["tx_s"])))
    assert 2 * float(rows[i]["tx_s"]) > float(rows[i]["duration_s"])
    _write(folder, rows)
    code, doc = _check_json(capsys, folder)
    assert code == 1
    assert any(v["rule"] == "station_radios" and v["line"] == i + 2 for v in doc["violations"])


def test_every_rule_has_a_negative_test():
    """The rules these tests break (rate_above_link is held only by a radio without a rate set,
    which no scenario has: every radio lists its rates)."""
    tested = {"outside_view", "commands_overlap", "rate_not_listed", "bits_above_rate", "command_after_horizon",
              "radio_not_keyed", "commands_gap", "battery_below_min", "setup_time", "min_pass",
              "station_satellites", "station_radios", "min_dwell", "slew"}
    from swarmsched.judge.check import RULES
    assert set(RULES) - tested == {"rate_above_link"}


# ----------------------------------------------------------------------------- dwell, slews, set-up
CUBE = str(ROOT / "instances" / "cubesat-3u-day.yaml")
TRACK = "gs-track(axis=sband)"
#: A hand-written contract file for the 3U over 11:30-12:00 (the munich pass 11:41:15-11:46:01,
#: S-band set-up 30 s): idle in sun, a 60 s slew to the station, the 30 s set-up keyed without
#: data, 250 s of data at 1 Mbit/s inside the view, a 60 s slew back to sun, idle.
CONTRACT_ROWS = [
    ("11:30:00.000", "11:40:16.000", "idle", "sun", "", "", 0.0, "", 0),
    ("11:40:16.000", "11:41:16.000", "slew", f"sun->{TRACK}", "", "", 0.0, "", 0),
    ("11:41:16.000", "11:41:46.000", "s-pass", TRACK, "sband", "munich", 0.0, "", 0),
    ("11:41:46.000", "11:45:56.000", "s-pass", TRACK, "sband", "munich", 250.0, "1000000.0", 250000000),
    ("11:45:56.000", "11:46:56.000", "slew", f"{TRACK}->sun", "", "", 0.0, "", 0),
    ("11:46:56.000", "12:00:00.000", "idle", "sun", "", "", 0.0, "", 0),
]


def _contract_folder(tmp_path, rows=CONTRACT_ROWS):
    """A plan folder with the contract's commands.csv (``rows``: start, end, mode, attitude, radios,
    stations, tx_s, rate_bps, bits) and the summary.json that names the 3U day at 11:30 for 30 min."""
    from swarmsched.problem.commands import COMMAND_COLUMNS
    folder = tmp_path / "contract"
    folder.mkdir()
    day = "2025-03-20T"
    lines = [",".join(COMMAND_COLUMNS)]
    for a, b, mode, att, radios, stations, tx, rate, bits in rows:
        dur = (_utc(day + b + "Z") - _utc(day + a + "Z")).total_seconds()
        lines.append(",".join(["CUBE-1", f"{day}{a}Z", f"{day}{b}Z", f"{dur:.3f}", mode, att, radios, stations,
                               f"{tx}", rate, f"{bits}", "0"]))
    (folder / "commands.csv").write_text("\n".join(lines) + "\n")
    (folder / "summary.json").write_text(json.dumps({
        "instance": CUBE, "fidelity": "topological",
        "identity": {"horizon_s": 1800.0, "options": {"start": "2025-03-20T11:30:00Z"}}}))
    return folder


def test_contract_file_written_by_hand_is_flyable(tmp_path, capsys):
    code, doc = _check_json(capsys, _contract_folder(tmp_path))
    assert code == 0, doc["violations"]
    assert doc["flyable"] and doc["commands"] == 6 and doc["notes"] == []


def _rules_at(doc, line):
    return {v["rule"] for v in doc["violations"] if v["line"] == line}


def test_five_seconds_of_another_mode_break_min_dwell(tmp_path, capsys):
    rows = list(CONTRACT_ROWS)
    rows[0:1] = [("11:30:00.000", "11:35:00.000", "idle", "sun", "", "", 0.0, "", 0),
                 ("11:35:00.000", "11:35:05.000", "process", "sun", "", "", 0.0, "", 0),
                 ("11:35:05.000", "11:40:16.000", "idle", "sun", "", "", 0.0, "", 0)]
    code = main(["check", str(_contract_folder(tmp_path, rows))])
    out = " ".join(capsys.readouterr().out.split())   # the console folds long lines
    assert code == 1
    # line 3 is the 5 s process row; the idle blocks either side are 300 s and 311 s
    assert "commands.csv line 3: min_dwell: mode process flown 5.000 s (line 3); its min_dwell_s is 60 s" in out
    assert out.count(": min_dwell:") == 1


def test_an_attitude_change_without_its_slew_row_breaks_slew(tmp_path, capsys):
    rows = list(CONTRACT_ROWS)
    del rows[4]
    rows[4] = ("11:45:56.000", "12:00:00.000", "idle", "sun", "", "", 0.0, "", 0)
    code, doc = _check_json(capsys, _contract_folder(tmp_path, rows))
    assert code == 1
    assert _rules_at(doc, 6) == {"slew"}
    assert {v["rule"] for v in doc["violations"]} == {"slew"}
    assert f"from {TRACK} (line 5) to sun without a slew row" in doc["violations"][0]["detail"]


def test_a_short_slew_row_and_one_with_payload_break_slew(tmp_path, capsys):
    rows = list(CONTRACT_ROWS)
    rows[0] = ("11:30:00.000", "11:40:46.000", "idle", "sun", "", "", 0.0, "", 0)
    rows[1] = ("11:40:46.000", "11:41:16.000", "slew", f"sun->{TRACK}", "sband", "", 0.0, "", 0)
    code, doc = _check_json(capsys, _contract_folder(tmp_path, rows))
    assert code == 1
    slews = [v for v in doc["violations"] if v["line"] == 3]
    assert [v["rule"] for v in slews] == ["slew", "slew"]
    assert any(v["amount"] == pytest.approx(30.0) for v in slews)          # 30 s of a 60 s slew
    assert any("payload or link (radios)" in v["detail"] for v in slews)


def test_data_in_the_setup_row_breaks_setup_time(tmp_path, capsys):
    rows = list(CONTRACT_ROWS)
    rows[2] = ("11:41:16.000", "11:41:46.000", "s-pass", TRACK, "sband", "munich", 30.0, "1000000.0", 30000000)
    code, doc = _check_json(capsys, _contract_folder(tmp_path, rows))
    assert code == 1
    assert _rules_at(doc, 4) == {"setup_time"}
    block = [v for v in doc["violations"] if "keyed block" in v["detail"]]
    assert len(block) == 1 and block[0]["amount"] == pytest.approx(30.0)


def test_a_restarted_link_pays_setup_again(tmp_path, capsys):
    """Two bursts in one pass: the second keyed block has no set-up row, so its first data is in
    its own set-up time (the pass's set-up, paid 100 s before, does not cover it)."""
    rows = list(CONTRACT_ROWS)
    rows[3:4] = [("11:41:46.000", "11:43:00.000", "s-pass", TRACK, "sband", "munich", 74.0, "1000000.0", 74000000),
                 ("11:43:00.000", "11:44:00.000", "s-pass", TRACK, "sband", "", 0.0, "", 0),
                 ("11:44:00.000", "11:45:56.000", "s-pass", TRACK, "sband", "munich", 116.0, "1000000.0", 116000000)]
    code, doc = _check_json(capsys, _contract_folder(tmp_path, rows))
    assert code == 1
    assert _rules_at(doc, 7) == {"setup_time"} and {v["rule"] for v in doc["violations"]} == {"setup_time"}


def test_a_legacy_file_says_what_it_does_not_check(plan, tmp_path, capsys):
    """A commands.csv in the slice form (no processed_bits column, as `solve` writes it)."""
    folder = _copy(plan, tmp_path)
    rows = _rows(folder)
    for r in rows:
        r.pop("processed_bits", None)
    _write(folder, rows)
    code, doc = _check_json(capsys, folder)
    assert code == 0 and len(doc["notes"]) == 1 and "min_dwell, slew" in doc["notes"][0]
    assert main(["check", str(folder)]) == 0
    assert "note: commands.csv is in the slice form" in " ".join(capsys.readouterr().out.split())


def test_parser_reads_the_contract_and_names_a_bad_cell():
    from swarmsched.errors import InputError
    from swarmsched.problem.commands import COMMAND_COLUMNS, parse_commands
    start = _utc("2025-03-20T00:00:00Z")
    head = ",".join(COMMAND_COLUMNS)
    row = "CUBE-1,2025-03-20T00:00:00.000Z,2025-03-20T00:01:00.500Z,60.5,slew,sun->nadir,,,0,,0,0"
    (c,) = parse_commands(f"{head}\n{row}\n", "x.csv", start)
    assert c.is_slew and c.slew_attitudes == ("sun", "nadir") and c.rate_bps is None
    assert c.duration_s == pytest.approx(60.5) and c.processed_bits == 0.0 and c.line == 2
    with pytest.raises(InputError) as e:
        parse_commands(f"{head}\n{row.replace('sun->nadir', 'nadir')}\n", "x.csv", start)
    assert str(e.value).startswith("x.csv: line 2: attitude: got 'nadir'; expected FROM->TO")
    with pytest.raises(InputError) as e:
        parse_commands(f"{head}\n{row.replace(',0,,0,0', ',5,,5000,0')}\n", "x.csv", start)
    assert str(e.value).startswith("x.csv: line 2: rate_bps: got ''; expected the rate of a row that sends")
    with pytest.raises(InputError) as e:
        parse_commands(f"{head}\n{row[:-1]}-1\n", "x.csv", start)
    assert str(e.value) == "x.csv: line 2: processed_bits: got '-1'; expected a finite number >= 0"


def test_transitions_of_a_model_with_and_without_the_keys():
    """Defaults 60 s; a pair override in either direction, by label or profile name; the rate
    form 180 deg / rate + settle (the worst-case angle)."""
    from swarmsched.problem.commands import transitions
    bare = transitions({"modes": [{"name": "idle"}, {"name": "image"}]})
    assert bare.dwell_s("idle") == 60.0 and bare.slew_time_s("sun", "nadir") == 60.0
    assert set(bare.defaulted) == {"min_dwell_s", "slew"}
    t = transitions({"modes": [{"name": "idle", "min_dwell_s": 120.0}],
                     "slew": {"rate_deg_s": 3.0, "settle_s": 10.0, "pairs": [{"from": "sun", "to": "gs-track",
                                                                              "slew_s": 90.0}]}})
    assert t.dwell_s("idle") == 120.0 and t.slew_time_s("gs-track(axis=sband)", "sun") == 90.0
    assert t.slew_time_s("sun", "nadir") == pytest.approx(180.0 / 3.0 + 10.0)


def test_command_replay_hand_solved():
    """1 s replay of hand-made rows (no sun; idle 1 W, downlink 3 W, set-up 50 J): idle 60 s, a
    60 s slew between idle and downlink (at the higher load, 3 W), a keyed block 120-180 s,
    60 s keyed with no station, a second block 240-300 s with no set-up row: two set-ups paid.
    Drawn: 60 + 180 + 3 x 180 + 2 x 50 = 880 J."""
    from swarmsched.judge.command_replay import OneSecond, replay_commands, setup_draws
    from swarmsched.problem.commands import Command, transitions
    from swarmsched.problem.problem import ScheduleProblem
    p = ScheduleProblem.tiny(np.zeros(300), np.ones(300), step_s=1.0, setup_energy_j=50.0, capacity_j=1e4,
                             initial_j=1e4, setup_time_s=np.array([[30.0]]))
    one = OneSecond(p, [("gs0", 0.0, 300.0)], p.rate_cap_bps()[0], np.ones((1, 1), bool))
    k, g = ("radio0",), ("gs0",)
    rows = [(0, 60, "idle", "a", (), (), 0.0), (60, 120, "slew", "a->b", (), (), 0.0),
            (120, 150, "downlink", "b", k, g, 0.0), (150, 180, "downlink", "b", k, g, 30.0),
            (180, 240, "downlink", "b", k, (), 0.0), (240, 300, "downlink", "b", k, g, 60.0)]
    cmds = [Command(i + 2, "sat0", a, b, m, att, r, st, tx, 1000.0 if tx else None, 1000.0 * tx, 0.0)
            for i, (a, b, m, att, r, st, tx) in enumerate(rows)]
    assert setup_draws(cmds, p, one) == [(0, 120.0), (0, 240.0)]
    rep = replay_commands(cmds, one, transitions({"modes": []}), e0_j=1e4, start_utc=_utc("2025-03-20T00:00:00Z"))
    assert rep.energy_j[-1] == pytest.approx(1e4 - 880.0, abs=1e-9)
    assert rep.energy_j[120] == pytest.approx(1e4 - 60.0 - 180.0, abs=1e-9)
    assert rep.downlinked_bits == pytest.approx(90000.0) and rep.violations == []


@pytest.mark.parametrize("attitude", ["A->", "->B", "A->B->C", "AB"])
def test_a_slew_row_names_one_attitude_each_side(attitude):
    """A slew row's attitude is FROM->TO, one label each side of one arrow."""
    from swarmsched.errors import InputError
    from swarmsched.problem.commands import COMMAND_COLUMNS, parse_commands
    row = ["SAT", "2025-03-20T00:00:00.000Z", "2025-03-20T00:01:00.000Z", "60.0", "slew", attitude,
           "", "", "0.0", "", "0", "0"]
    text = ",".join(COMMAND_COLUMNS) + "\n" + ",".join(row) + "\n"
    with pytest.raises(InputError, match=r"cmd.csv: line 2: attitude: got '.*'; expected FROM->TO"):
        parse_commands(text, "cmd.csv", _utc("2025-03-20T00:00:00.000Z"))
    ok = text.replace(attitude, "sun->nadir")
    assert parse_commands(ok, "cmd.csv", _utc("2025-03-20T00:00:00.000Z"))[0].slew_attitudes == ("sun", "nadir")
