"""``swarmsched solve / compare / bound`` through ``swarmsched.cli.main``."""
from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from swarmsched.cli import main
from swarmsched.cli.solve import parse_duration
from swarmsched.errors import InputError

ROOT = Path(__file__).resolve().parents[1]
RAX = str(ROOT / "instances" / "rax-1day.yaml")

from swarmsched.report.tables import SUMMARY_KEYS as _KEYS

SUMMARY_KEYS = set(_KEYS) | {"assumptions"}   # the command adds what the plan assumed


def _run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("text, seconds", [("86400", 86400.0), ("86400s", 86400.0), ("24h", 86400.0),
                                           ("1d", 86400.0), ("90m", 5400.0), ("1.5h", 5400.0)])
def test_parse_duration(text, seconds):
    assert parse_duration(text) == seconds


@pytest.mark.parametrize("text", ["", "abc", "10x", "-5", "0", "1 day", "h"])
def test_parse_duration_rejects(text):
    with pytest.raises(InputError):
        parse_duration(text)


@pytest.mark.parametrize("args", [
    ["--method", "simplex"], ["--fidelity", "best"], ["--horizon", "tomorrow"], ["--horizon", "0"],
    ["--step", "0"], ["--step", "-60"], ["--horizon", "1h", "--step", "7200"], ["--step", "90000"],
    ["--f-dr", "0"], ["--f-dr", "-1"], ["--time-limit", "-1"], ["--mip-gap", "1"], ["--mip-gap", "-0.1"],
])
def test_bad_input_one_line_exit_2_nothing_written(capsys, tmp_path, args):
    out_dir = tmp_path / "out"
    code, out, err = _run(capsys, "solve", RAX, "--out", str(out_dir), *args)
    assert code == 2
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:"), err
    assert not out_dir.exists()


def test_missing_instance_exit_2(capsys, tmp_path):
    code, _, err = _run(capsys, "solve", str(tmp_path / "nope.yaml"))
    assert code == 2 and len(err.strip().splitlines()) == 1


def test_solve_json_and_files_agree_with_the_replay(capsys, tmp_path):
    out_dir = tmp_path / "run"
    code, out, _ = _run(capsys, "solve", RAX, "--method", "milp", "--perpetual", "off", "--horizon", "12h",
                        "--judge", "step", "--out", str(out_dir), "--plot", "--json")
    assert code == 0
    summ = json.loads(out)
    assert set(summ) == SUMMARY_KEYS and summ["judge"] == "step"
    assert summ["status"] == "optimal" and summ["violations"] == 0
    assert set(summ["per_satellite"]) == {"RAX"}
    for name in ("schedule.csv", "passes.csv", "timeline.csv", "summary.json",
                 "energy.png", "data.png", "rates.png", "modes.png"):
        assert (out_dir / name).stat().st_size > 0, name
    assert not list(out_dir.glob(".*.tmp"))
    rows = list(csv.DictReader(open(out_dir / "schedule.csv")))
    assert len(rows) == 720                         # 12 h at the scenario's 60 s
    step_bits = sum(float(r["bits.ann-arbor"]) + float(r["bits.sri"]) for r in rows)
    passes = list(csv.DictReader(open(out_dir / "passes.csv")))
    pass_bits = sum(float(r["bits"]) for r in passes)
    timeline = list(csv.DictReader(open(out_dir / "timeline.csv")))
    orbit_bits = sum(float(r["bits"]) for r in timeline)
    # three views of the same replayed bits (float sums: 1e-9 relative; passes in whole bits)
    for b in (step_bits, orbit_bits):
        assert b == pytest.approx(summ["downlinked_bits"], rel=1e-9)
    assert abs(pass_bits - summ["downlinked_bits"]) <= 0.5 * len(passes)
    assert summ["downlinked_bits"] > 0
    assert float(rows[-1]["soc_end"]) == pytest.approx(summ["final_soc"], rel=1e-12)
    # the summary's minimum includes the lowest point inside each step (consuming slices first)
    assert summ["min_soc"] <= min(float(r["soc_end"]) for r in rows) + 1e-12
    # problem.npz holds every ScheduleProblem field: the plan can be re-checked from it
    from swarmsched.problem import ScheduleProblem
    again = ScheduleProblem.from_npz(out_dir / "problem.npz")
    assert again.n_steps == 720 and again.mode_names == [c[5:] for c in rows[0] if c.startswith("duty.")]
    # each used pass carries at most rate x duration (fixed rates, seed 002 Sec. IV-C)
    cap = {"ann-arbor": 9600.0, "sri": 115200.0}
    for r in passes:
        assert float(r["bits"]) <= cap[r["station"]] * float(r["duration_s"]) * (1 + 1e-9) + 1.0
    # orbits from the ascending node: RAX's ~98.3 min period (a = 7053 km)
    full = [float(r["duration_s"]) for r in timeline if r["full_orbit"] == "True"]
    assert full and all(abs(d - 98.3 * 60) <= 120 for d in full)   # 60 s steps: +- 2 samples
    disk = json.loads((out_dir / "summary.json").read_text())
    assert disk["downlinked_bits"] == summ["downlinked_bits"]


def test_solve_perpetual_infeasible_is_a_result(capsys):
    # rax-1day starts full; a 23 h horizon ends inside the 22:49-23:11 UTC eclipse, so no
    # plan can end with its starting energy (seed 002 Eq. 12)
    code, out, err = _run(capsys, "solve", RAX, "--method", "lp", "--horizon", "23h", "--perpetual",
                          "from-start", "--json")
    assert code == 1
    summ = json.loads(out)
    assert summ["status"] == "infeasible" and summ["downlinked_bits"] == 0.0
    assert "perpetuity impossible" in err


def test_compare_json(capsys):
    code, out, _ = _run(capsys, "compare", RAX, "--horizon", "12h", "--judge", "step", "--json")
    assert code == 0
    doc = json.loads(out)
    res = {r["plan"]: r for r in doc["rows"]}
    assert set(res) == {"greedy", "energy-aware", "rolling", "lp", "milp", "lp_cyclic", "milp_cyclic"}
    for v in res.values():
        assert set(_KEYS) <= set(v) and v["kind"] in ("heuristic", "optimal", "bound") and v["assumption"]
        assert v["violations"] == 0
    g, l, m = (res[k]["downlinked_bits"] for k in ("greedy", "lp", "milp"))
    best = max(res[k]["downlinked_bits"] for k in ("greedy", "energy-aware", "rolling"))
    assert l >= m * (1 - 1e-9) - 1 and m >= best * (1 - 1e-9) - 1
    assert res["milp_cyclic"]["final_soc"] >= res["milp_cyclic"]["initial_soc"] - 1e-6


def test_compare_table(capsys):
    code, out, _ = _run(capsys, "compare", RAX, "--horizon", "12h")
    assert code == 0 and "milp_cyclic" in out and "greedy" in out and "steady state" in out


def test_bound_json_ratio(capsys):
    code, out, _ = _run(capsys, "bound", RAX, "--json")
    assert code == 0
    res = json.loads(out)
    assert set(res) == {"schema_version", "radios", "horizon_s"} and res["horizon_s"] == 86400.0
    ratio = res["radios"]["sband"]["cmax_bits"] / res["radios"]["uhf"]["cmax_bits"]
    assert ratio == pytest.approx(670 / 303, rel=5e-3)      # seed 002 Sec. V-A, rounded figures


def test_bound_table(capsys):
    code, out, _ = _run(capsys, "bound", RAX)
    assert code == 0 and "303" in out and "670" in out


@pytest.mark.parametrize("args", [["compare", RAX, "--fidelity", "best"], ["compare", RAX, "--mip-gap", "2"],
                                  ["bound", RAX, "--horizon", "1y"], ["bound", RAX, "--f-dr", "0"],
                                  ["solve", RAX, "--plot"]])
def test_other_commands_bad_input(capsys, args):
    code, _, err = _run(capsys, *args)
    assert code == 2 and len(err.strip().splitlines()) == 1 and err.startswith("error:")


def test_out_is_a_file(capsys, tmp_path):
    f = tmp_path / "taken"
    f.write_text("x")
    code, _, err = _run(capsys, "solve", RAX, "--out", str(f))
    assert code == 2 and f.read_text() == "x"


def test_one_mode_per_step_binary_duty(tmp_path, capsys):
    # a MILP with binary duty cycles: every step spends its whole length in exactly one mode
    out_dir = tmp_path / "one"
    code, out, _ = _run(capsys, "solve", RAX, "--method", "milp", "--one-mode-per-step", "--perpetual", "off",
                        "--horizon", "3h", "--out", str(out_dir), "--json")
    assert code == 0
    assert json.loads(out)["violations"] == 0
    import csv
    rows = list(csv.DictReader((out_dir / "schedule.csv").open()))
    duty_cols = [c for c in rows[0] if c.startswith("duty")]
    assert duty_cols
    for r in rows:
        duties = sorted(float(r[c]) for c in duty_cols)
        assert abs(duties[-1] - 1.0) < 1e-6 and abs(sum(duties[:-1])) < 1e-6


def test_one_mode_per_step_needs_milp(capsys):
    code, out, err = _run(capsys, "solve", RAX, "--method", "lp", "--one-mode-per-step")
    assert code == 2 and out == "" and err.count("\n") == 1 and "--one-mode-per-step" in err


def test_fine_judge_beside_the_step_replay(capsys):
    # the fine replay (1 s, geometry recomputed) gives the headline, the step replay stays
    # beside it; on an access-limited 6 h they agree to the pass-edge refinement (0.05 s
    # of the fastest rate per window edge)
    code, out, _ = _run(capsys, "solve", RAX, "--method", "greedy", "--horizon", "6h", "--judge", "fine", "--json")
    summ = json.loads(out)
    assert summ["judge"] == "fine" and "step" in summ and "fine" in summ
    assert summ["downlinked_bits"] == summ["fine"]["downlinked_bits"]
    assert summ["downlinked_bits"] == pytest.approx(summ["step"]["downlinked_bits"], abs=115200 * 0.1 * 20)
    assert code == (1 if summ["violations"] else 0)
