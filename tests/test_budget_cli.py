"""`swarmsched modes`, `timelines`, `budget`: output shapes and bad input (one line, exit 2)."""
import csv
import json
from pathlib import Path

import pytest
import yaml

from swarmsched.cli import main

MODELS = Path(__file__).resolve().parents[1] / "models"
SWARMEX = str(MODELS / "swarm-ex.yaml")
SCI_DAY = "SCI Orbit w/ X-Band (GS dayside)"


def _run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_modes_json(capsys):
    code, out, _ = _run(capsys, "modes", SWARMEX, "--json")
    assert code == 0
    modes = json.loads(out)["spacecraft"]["SWARM-EX"]["modes"]
    assert len(modes) == 21  # seed 000 Sec. IV: twenty-one operational modes
    fpx1 = modes["FPX1"]
    assert set(fpx1) >= {"load_w", "profile", "components"}
    # Fig. 3: 25.51 W; the printed components sum to 25.50 (each rounded to 0.01 W).
    assert fpx1["load_w"] == pytest.approx(25.51, abs=0.06)
    assert fpx1["profile"] == "sci" and "FIPEX" in fpx1["components"]   # seed 000 Sec. V-G, Table 7 P_SCI


def test_budget_json_three_timelines(capsys):
    seq = [SCI_DAY, "OGNC Orbit w/ X-Band", "Safe Mode Orbit"]
    code, out, _ = _run(capsys, "budget", SWARMEX, "--timelines", ",".join(seq), "--beta", "0",
                        "--orbits", "6", "--json")
    assert code == 0
    r = json.loads(out)
    assert set(r) >= {"beta_deg", "orbits", "min_soc", "final_soc", "power_positive", "hours_to_depletion"}
    assert [o["timeline"] for o in r["orbits"]] == seq * 2
    assert r["min_soc"] == pytest.approx(min(o["min_soc"] for o in r["orbits"]), abs=1e-12)
    assert r["final_soc"] == pytest.approx(r["orbits"][-1]["end_soc"], abs=1e-12)
    assert r["power_positive"] is True and r["hours_to_depletion"] is None
    for o in r["orbits"]:
        assert set(o) >= {"timeline", "generated_wh", "used_wh", "min_soc", "end_soc"}


def test_budget_depleting_case_and_plot(capsys, tmp_path):
    png = tmp_path / "soc.png"
    code, out, _ = _run(capsys, "budget", SWARMEX, "--timelines", "UHF Commissioning Orbit", "--beta", "0",
                        "--plot", str(png))
    assert code == 0
    assert "NOT power-positive" in out and "time to depletion" in out
    assert png.stat().st_size > 1000
    assert not list(tmp_path.glob(".*"))  # no temporary file left behind


def test_timelines_markdown_and_csv(capsys, tmp_path):
    code, out, _ = _run(capsys, "timelines", SWARMEX, "--markdown")
    assert code == 0
    assert out.count("\n### ") == 16   # the 13 of seed 000 Fig. 4 and the model's 3 pass-free variants
    target = tmp_path / "tl.csv"
    code, out, _ = _run(capsys, "timelines", SWARMEX, "--beta", "0", "--csv", str(target))
    assert code == 0
    rows = list(csv.DictReader(target.open()))
    by_tl = {}
    for row in rows:
        by_tl.setdefault(row["timeline"], 0.0)
        by_tl[row["timeline"]] += float(row["duty_pct"])
    assert len(by_tl) == 16
    assert all(v == pytest.approx(100.0, abs=1e-9) for v in by_tl.values())


def _bad_model(tmp_path, edit) -> str:
    data = yaml.safe_load(Path(SWARMEX).read_text())
    edit(data)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return str(path)


def _unknown_mode(d):
    d["timelines"][0]["segments"][0]["mode"] = "FPX9"


def _sum_99(d):
    d["timelines"][0]["segments"][0]["duty_pct"] = 23  # 24 -> 23: the timeline sums to 99 %


@pytest.mark.parametrize("args,needle", [
    (["budget", SWARMEX, "--timelines", "No Such Orbit"], "No Such Orbit"),
    (["budget", SWARMEX, "--timelines", SCI_DAY, "--contingency", "-0.1"], "-0.1"),
    (["budget", SWARMEX, "--timelines", SCI_DAY, "--year", "31"], "31"),
    (["budget", SWARMEX, "--timelines", SCI_DAY, "--eol"], "--eol"),
    (["timelines", SWARMEX, "--contingency", "-0.1"], "contingency"),
    (["modes", "no/such/file.yaml"], "no/such/file.yaml"),
])
def test_bad_options_one_line_exit_2(capsys, tmp_path, args, needle):
    plot = tmp_path / "p.png"
    code, out, err = _run(capsys, *args, *(["--plot", str(plot)] if args[0] == "budget" else []))
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and needle in err and "Traceback" not in err
    assert not plot.exists()


@pytest.mark.parametrize("edit,needle", [(_unknown_mode, "FPX9"), (_sum_99, "99")])
def test_bad_model_timelines_one_line_exit_2(capsys, tmp_path, edit, needle):
    path = _bad_model(tmp_path, edit)
    for cmd in (["timelines", path], ["budget", path, "--timelines", SCI_DAY]):
        code, out, err = _run(capsys, *cmd)
        assert code == 2, cmd
        assert len(err.strip().splitlines()) == 1 and needle in err
