"""Plans a team can fly: set-up at AOS, one pass definition, the start where the spacecraft
is, plans that hold at 1 s, and a 1 s judge that lists everything it counts.

Expected numbers are worked by hand beside each assertion (``ScheduleProblem.tiny``), come
from the scenario files (initial state, rate sets, set-up and minimum pass), or from the
step replay that the 1 s replay is compared with.
"""
from __future__ import annotations

import csv
import json
from dataclasses import replace
from datetime import datetime, timedelta
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from swarmsched import ScheduleProblem, simulate, solve
from swarmsched.cli import app
from swarmsched.judge.fine import fine_judge, fine_replay
from swarmsched.judge.status import is_clean, map_highs_status, relaxation_of
from swarmsched.problem.build import build
from swarmsched.scenario import load_scenario
from swarmsched.solvers.optimal import steady_state_energy_j
from swarmsched.program.families import build_program

ROOT = Path(__file__).resolve().parents[1]
CUBE = ROOT / "instances" / "cubesat-3u-day.yaml"
CIRBE = ROOT / "instances" / "cirbe.yaml"
FDR4 = ROOT / "instances" / "rax-1day-fdr4.yaml"


def _setup_tiny(**kw):
    """One pass over steps 1-3 of 60 s: 30 s of view in step 1 (AOS at 30 s), then two full
    steps; one radio at 1000 bit/s from a 1000 bit/s rate set, 30 s of set-up."""
    return ScheduleProblem.tiny([10.0] * 5, [0.0, 0.5, 1.0, 1.0, 0.0], rates_bps=[[1000.0]],
                                setup_time_s=np.array([[30.0]]), **kw)


def test_setup_is_the_first_seconds_after_aos():
    p = _setup_tiny()
    # set-up takes the first 30 s of view: all of step 1's 30 s, nothing of steps 2-3
    assert np.allclose(p.setup_share[0, :, 0, 0], [0.0, 0.5, 0.0, 0.0, 0.0])
    s = solve(p, "milp", perpetual="off")
    tr = simulate(p, s)
    assert tr.violations == []
    # 150 s of view - 30 s of set-up = 120 s at 1000 bit/s, all in steps 2 and 3
    assert tr.downlinked_bits == pytest.approx(120_000.0, rel=1e-9)
    assert s.tx_time[0, 1].sum() == pytest.approx(0.0, abs=1e-9)
    assert np.allclose(s.tx_time[0, 2:4, 0, 0], 1.0)


def test_step_judge_flags_data_inside_the_setup():
    p = _setup_tiny()
    s = solve(p, "milp", perpetual="off")
    moved = replace(s, tx_time=s.tx_time.copy(), bits=s.bits.copy(), info=dict(s.info))
    moved.duty = s.duty.copy()
    moved.duty[0, 1] = [0.0, 1.0]          # the radio keyed over step 1
    moved.tx_time[0, 1, 0, 0] = 0.5        # 30 s of step 1: the set-up seconds
    moved.bits[0, 1, 0, 0] = 30_000.0
    kinds = [v.kind for v in simulate(p, moved).violations]
    assert "setup_time" in kinds


def test_step_judge_and_milp_use_the_same_passes():
    # station 1 is in view for one step but no radio can reach it there (alpha 0): it is a
    # run of `visible` and not a pass; the program's pass binaries and the judge's set-up
    # windows and pass list are the passes of link_support
    vis = np.array([[0, 0], [0.5, 1], [1, 0], [1, 0], [0, 0]], float)
    p = ScheduleProblem.tiny([10.0] * 5, vis, rates_bps=[[1000.0]], setup_time_s=np.array([[30.0]]))
    p.alpha_bpj[0, :, 1, 0] = 0.0
    p.__dict__.pop("_link_passes", None)
    passes = p.link_passes
    assert list(passes.start) == [1] and list(passes.station) == [0]
    m, ix = build_program(p, "milp", exclusive=False, perpetual="off")
    assert set(ix.y_vars.pass_id.tolist()) == {0} and set(ix.y_vars.first_step.tolist()) == {1}
    tr = simulate(p, solve(p, "milp", perpetual="off"))
    assert [(r["station"], r["start_step"], r["stop_step"]) for r in tr.pass_bits] == [(0, 1, 4)]


def test_status_helpers():
    assert map_highs_status("Optimal") == "optimal" and map_highs_status("Time limit reached") == "time_limit"
    assert map_highs_status("something new") == "error"
    assert is_clean("optimal") and is_clean("heuristic") and not is_clean("time_limit")
    p = _setup_tiny()
    assert relaxation_of(solve(p, "lp", perpetual="off")) and relaxation_of(solve(p, "milp", perpetual="off")) is None


@pytest.fixture(scope="module")
def cube():
    return build(load_scenario(CUBE))


def test_default_plan_starts_where_the_spacecraft_is():
    sc = load_scenario(CUBE)
    full = sc.model_copy(update={"spacecraft": [sc.spacecraft[0].model_copy(update={"initial_soc": 1.0})]})
    b = build(full)
    p = b.problem
    s = solve(p)                                # the defaults: milp, sustain
    tr = simulate(p, s)
    assert s.method == "milp" and s.perpetual == "sustain" and tr.violations == []
    assert tr.soc[0, 0] == pytest.approx(1.0, abs=1e-12)
    assert tr.raw_bits[0, 0] == 0.0 and tr.downlink_buffer_bits[0, 0] == 0.0
    steady = steady_state_energy_j(p)
    need = min(p.battery_initial_j[0], steady[0])
    assert tr.final_energy_j[0] >= need - 1e-2
    assert s.end_energy_j[0] == pytest.approx(need)


def test_default_solve_writes_only_listed_rates_and_setup_after_aos(tmp_path, cube):
    out = tmp_path / "plan"
    r = CliRunner().invoke(app, ["solve", str(CUBE), "--out", str(out)])
    assert r.exit_code == 0, r.output
    summ = json.loads((out / "summary.json").read_text())
    assert summ["method"] == "milp" and summ["perpetual"] == "sustain" and summ["relaxation"] is None
    assert summ["judge"] == "fine" and summ["violations"] == 0
    model = cube.scenario.spacecraft[0].model
    radio = {r_.name: r_ for r_ in model.radios}["sband"]
    rates = set(float(x) for x in cube.problem.rates_bps[cube.problem.radio_names.index("sband")])
    when = lambda t: datetime.fromisoformat(t.replace("Z", "+00:00"))
    passes = [x for x in csv.DictReader(open(out / "passes.csv")) if x["used"] == "True"]
    assert passes
    for x in passes:      # the model's 120 s minimum pass
        assert (when(x["los_utc"]) - when(x["aos_utc"])).total_seconds() >= radio.min_pass_s
    sending = [c for c in csv.DictReader(open(out / "commands.csv")) if float(c["bits"]) > 0]
    assert sending
    for c in sending:
        assert any(abs(float(c["rate_bps"]) - r_) <= 1e-6 * r_ for r_ in rates)
        # the transmit time fits in the command after AOS + the set-up time (keyed, no data)
        start, end = when(c["start_utc"]), when(c["end_utc"])
        aos = [when(x["aos_utc"]) for x in passes if when(x["aos_utc"]) - timedelta(seconds=1) <= start <= when(x["los_utc"])]
        assert aos
        after = (end - max(start, aos[0] + timedelta(seconds=radio.setup_time_s))).total_seconds()
        assert after >= float(c["tx_s"]) - 1e-3
    # and the plan checker, which re-reads commands.csv at 1 s, finds it flyable
    r = CliRunner().invoke(app, ["check", str(out)])
    assert r.exit_code == 0, r.output


def test_relaxation_writes_no_commands(tmp_path):
    out = tmp_path / "lp"
    r = CliRunner().invoke(app, ["solve", str(CUBE), "--method", "lp", "--judge", "step", "--out", str(out)])
    assert r.exit_code == 0, r.output
    summ = json.loads((out / "summary.json").read_text())
    assert summ["relaxation"] and "relaxation" in r.output
    assert not (out / "commands.csv").exists() and not (out / "passes.ics").exists()
    assert "not a plan to fly" in (out / "report.html").read_text()


@pytest.fixture(scope="module")
def cirbe():
    b = build(load_scenario(CIRBE))
    return b, solve(b.problem, "milp")


def test_cirbe_holds_at_one_second(cirbe):
    b, s = cirbe
    p = b.problem
    ft = fine_replay(b, s)
    step_bits = simulate(p, s).downlinked_bits
    # collected bits go straight to the downlink buffer (no processing stage)
    assert p.collect_to_downlink[0] and ft.downlinked_bits >= 0.95 * step_bits > 0
    assert ft.violations == []
    # one radio to a station at a time: the radios' transmit times to Boulder add up to at
    # most the time the downlink mode (which keys both) is on
    keying = s.duty[0][:, p.mode_radio[0].any(axis=1)].sum(axis=1)
    assert np.all(s.tx_time[0].sum(axis=(1, 2)) <= keying + 1e-7)


def test_fine_judge_lists_shortfall_and_perpetuity(cirbe):
    b, s = cirbe
    # twice the bits, and the transmitter keyed over the last five hours from a full battery
    # under the rule that the day ends with its start energy
    p = b.problem
    duty = s.duty.copy()
    duty[0, -300:] = 0.0
    duty[0, -300:, p.mode_names.index("downlink")] = 1.0
    greedy_claims = replace(s, bits=s.bits * 2.0, duty=duty, info=dict(s.info), violations=[],
                            perpetual="from-start", initial_energy_j=p.battery_capacity_j.copy())
    ft = fine_judge(b, greedy_claims)
    kinds = {v.kind for v in ft.violations}
    assert {"downlink_shortfall", "perpetuity_energy", "link_rate"} <= kinds
    short = [v for v in ft.violations if v.kind == "downlink_shortfall"][0]
    # the plan claims twice what flies: the shortfall is what the 1 s replay did not carry
    assert short.excess == pytest.approx(ft.planned_bits.sum() - ft.downlinked_bits, rel=1e-9)
    assert greedy_claims.status == "violates"
    listed = [v for v in greedy_claims.violations if v.get("kind") in kinds]
    assert len(listed) == len(ft.violations) and ft.summary()["violation_list"]
    # like with like: the step figure is its lowest point inside the steps too
    tr = simulate(b.problem, greedy_claims)
    assert ft.step["min_energy_j"][0] == pytest.approx(min(tr.energy_j[0].min(), tr.lowest_energy_j[0].min()))


@pytest.mark.slow
def test_fdr4_every_compare_row_holds_at_one_second():
    r = CliRunner().invoke(app, ["compare", str(FDR4), "--judge", "fine", "--json"])
    assert r.exit_code == 0, r.output
    rows = {x["plan"]: x for x in json.loads(r.output)["rows"]}
    assert all(x["violations"] == 0 and x["violation_list"] == [] for x in rows.values())
    assert rows["milp_cyclic"]["judge"] == "fine"
