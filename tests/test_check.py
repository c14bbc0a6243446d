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
    code = main(["check", str(folder), "--json"])
    return code, json.loads(capsys.readouterr().out)


def test_check_reads_the_columns_solve_writes():
    from swarmsched.judge.check import COMMAND_COLUMNS
    from swarmsched.report.commands import COMMAND_COLUMNS as WRITTEN
    assert COMMAND_COLUMNS == WRITTEN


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
    from swarmsched.cli.tables import compare_records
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
              "station_satellites", "station_radios"}
    from swarmsched.judge.check import RULES
    assert set(RULES) - tested == {"rate_above_link"}
