"""Pass availability, the pass-loss draws and ``montecarlo --plans`` on the command line."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import swarmsched.cli
from swarmsched.errors import InputError
from swarmsched.uncertainty.availability import pass_availability
from swarmsched.uncertainty.passloss import draw_losses, pass_loss_probability

RAX4 = Path(__file__).resolve().parent.parent / "instances" / "rax-1day-fdr4.yaml"


@pytest.fixture(scope="module")
def built():
    from swarmsched.problem.build import build
    from swarmsched.scenario import load_scenario

    sc = load_scenario(RAX4)
    sc.ground_stations[1].availability = 0.7           # sri
    return build(sc)


def test_station_availability_and_per_pass_file(built, tmp_path):
    from swarmsched.program.robust import station_passes

    passes = station_passes(built.problem)
    sri = built.problem.station_names.index("sri")
    a = pass_availability(built)
    np.testing.assert_array_equal(a, np.where(passes.station == sri, 0.7, 1.0))
    # a time inside the second SRI pass sets that pass only
    i = np.flatnonzero(passes.station == sri)[1]
    when = built.times_utc[int(passes.start[i]) + 1].strftime("%Y-%m-%dT%H:%M:%SZ")
    f = tmp_path / "avail.csv"
    f.write_text(f"station,utc,availability\nsri,{when},0.25\n")
    b = pass_availability(built, f)
    want = a.copy()
    want[i] = 0.25
    np.testing.assert_array_equal(b, want)
    np.testing.assert_allclose(pass_loss_probability(built.problem, None, b), 1 - want)


@pytest.mark.parametrize("row, field", [("nowhere,2009-05-28T09:35:00Z,0.5", "station"),
                                        ("sri,2009-05-28T03:00:00Z,0.5", "utc"),
                                        ("sri,yesterday,0.5", "utc"),
                                        ("sri,2009-05-28T09:35:00Z,1.5", "availability")])
def test_bad_availability_rows_are_named(built, tmp_path, row, field):
    f = tmp_path / "avail.csv"
    f.write_text("station,utc,availability\n" + row + "\n")
    with pytest.raises(InputError, match=f"row 2.{field}"):
        pass_availability(built, f)


def test_loss_draws_have_their_probability():
    # 20000 Bernoulli(0.2) draws: the mean is within 4 standard errors (0.0028) of 0.2
    lost = draw_losses(np.full(20000, 0.2), np.random.default_rng(1))
    assert abs(lost.mean() - 0.2) < 4 * np.sqrt(0.2 * 0.8 / 20000)


def test_montecarlo_plans_json_and_figure(tmp_path, capsys):
    png = tmp_path / "loss.png"
    args = ["montecarlo", str(RAX4), "--pass-loss", "0.3", "--plans", "milp,robust", "--robust-passes", "1",
            "--runs", "20", "--seed", "3", "--perpetual", "cyclic", "--json", "--plot", str(png)]
    assert swarmsched.cli.main(args) == 0
    out = json.loads(capsys.readouterr().out)
    nom, rob = out["plans"]["milp"], out["plans"]["robust"]
    assert out["runs"] == 20 and out["budget"] == 1 and png.stat().st_size > 10_000
    assert out["perpetual"] == nom["perpetual"] == rob["perpetual"] == "cyclic"
    for r in (nom, rob):
        assert r["p5_bits"] <= r["p50_bits"] <= r["guaranteed"]["nominal_bits"] + 1.0
        assert 0.0 < r["lowest_soc"] <= 1.0
    # the same drawn patterns: with no pass lost both deliver their nominal figure
    assert rob["guaranteed"]["guaranteed_bits"] >= nom["guaranteed"]["guaranteed_bits"]


@pytest.mark.parametrize("args, option", [(["--plans", "milp,warp"], "--plans"), (["--pass-loss", "1.5"], "--pass-loss"),
                                          (["--plans", "milp", "--perpetual", "forever"], "--perpetual"),
                                          (["--plans", "milp", "--availability", "/nonexistent.csv"], "--availability")])
def test_bad_pass_loss_options_exit_2(args, option, capsys):
    code = swarmsched.cli.main(["montecarlo", str(RAX4), *args])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and option in err


def test_solve_refuses_a_budget_for_a_heuristic(capsys):
    code = swarmsched.cli.main(["solve", str(RAX4), "--method", "greedy", "--robust-passes", "2"])
    assert code == 2 and "--robust-passes" in capsys.readouterr().err
