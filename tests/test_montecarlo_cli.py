"""``swarmsched montecarlo`` command line."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

import swarmsched.cli

RAX = Path(__file__).resolve().parent.parent / "instances" / "rax-1day.yaml"


@pytest.mark.parametrize("args, option", [(["--runs", "0"], "--runs"), (["--seed", "-3"], "--seed"),
                                          (["--mean-efficiency", "0.99", "--levels", "0,0.5",
                                            "--probabilities", "0.5,0.4"], "mean")])
def test_bad_options_exit_2_one_line(args, option, capsys):
    code = swarmsched.cli.main(["montecarlo", str(RAX), *args])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and option in err


@pytest.mark.skipif(not RAX.exists(), reason="instances/rax-1day.yaml not present")
def test_same_seed_same_json(capsys):
    args = ["montecarlo", str(RAX), "--runs", "3", "--seed", "5", "--method", "greedy", "--json"]
    assert swarmsched.cli.main(args) == 0
    first = json.loads(capsys.readouterr().out)
    assert swarmsched.cli.main(args) == 0
    second = json.loads(capsys.readouterr().out)
    assert first == second
    s = first["downlinked_bits"]
    assert s["p5"] <= s["p50"] <= s["p95"] and first["runs"] == 3 and first["seed"] == 5
    assert 0.0 <= first["fraction_perpetual"] <= 1.0


def test_plot_written(tmp_path):
    import numpy as np

    from swarmsched.problem.problem import ScheduleProblem
    from swarmsched.uncertainty.efficiency import solve_unknown_level
    from swarmsched.uncertainty.montecarlo import pass_efficiency_builder, run_montecarlo

    visible = np.zeros(20)
    visible[3:8] = 1.0
    build = pass_efficiency_builder(ScheduleProblem.tiny(np.full(20, 5.0), visible),
                                    solve_unknown_level([0.0, 1.0], [0.05, 0.05], 0.7))

    def replay(p, plan):
        bits = float(p.rate_cap_bps()[0, :, 0, 0].sum() * p.step_s)
        return {"downlinked_bits": bits, "min_soc": 1.0, "perpetual": True}

    result = run_montecarlo(build, None, replay, runs=30, seed=2)
    out = tmp_path / "mc.png"
    swarmsched.cli.trade._plot_montecarlo(result, str(out))
    assert out.stat().st_size > 0 and list(tmp_path.iterdir()) == [out]  # no temporary left
