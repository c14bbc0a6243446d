"""Seed 002 Fig. 5 (data-rate factor) and Fig. 8 (stochastic link efficiency) on rax-1day,
through the commands that give the tables (``swarmsched sweep``, ``swarmsched montecarlo``).

Paper (Sec. V-B-2, V-B-4), greedy simulation of one RAX day:
* Fig. 5: f_dr 0.5 / 1 / 2 / 4 -> about 150 / 300 / 600 / ~800 Mbit, battery ending near
  100 / 100 / 92 / 84 %.
* Fig. 8: mean efficiency 0.1 / 0.5 / 0.7 / 0.9 (levels {0, eta_2, 1}, p(0) = p(1) = 0.05,
  39 intervals a day) -> data in the ratios 1 : 5.5 : 8 : 8.5.

Ours differ in absolute terms because our assumed orbit offers ~182 Mbit of link time after
the first zone crossing at f_dr = 1 (instances/rax-1day.yaml); the shapes are asserted against
the paper where our physics agrees and against hand figures where it does not (stated below).
"""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from swarmsched.cli import main
import swarmsched.cli.trade  # noqa: F401  (registers sweep / montecarlo)
from swarmsched import solve, simulate
from swarmsched.uncertainty.efficiency import solve_unknown_level
from swarmsched.uncertainty.figures import series_from_json, trace_figure
from swarmsched.uncertainty.montecarlo import pass_efficiency_builder, run_montecarlo
from swarmsched.uncertainty.overrides import read_docs
from swarmsched.uncertainty.sweep import build_cases

ROOT = Path(__file__).resolve().parents[1]
RAX = ROOT / "instances" / "rax-1day.yaml"
F_DR = (0.5, 1.0, 2.0, 4.0)
MEANS = (0.1, 0.5, 0.7, 0.9)
RATE_BPS = {"ann-arbor": 9600.0, "sri": 115200.0}   # seed 002 Sec. IV-C


@pytest.fixture(scope="module")
def rax(rax_day):
    return rax_day


def access_bits(geo):
    """Link capacity after the first zone entry at f_dr = 1, from the refined AOS/LOS: the
    fastest station in view, one radio at a time (see tests/test_instances_plan.py)."""
    first = min(tp.entry_utc for tp in geo.target_passes)
    t0 = geo.grid.start_utc
    iv = [(max((w.aos_utc - t0).total_seconds(), (first - t0).total_seconds()),
           (w.los_utc - t0).total_seconds(), RATE_BPS[w.station]) for w in geo.windows]
    iv = [x for x in iv if x[1] > x[0]]
    edges = sorted({e for a, b, _ in iv for e in (a, b)})
    return sum(max([r for lo, hi, r in iv if lo <= 0.5 * (a + b) < hi], default=0.0) * (b - a)
               for a, b in zip(edges[:-1], edges[1:]))


def _rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# --------------------------------------------------------------------------- Fig. 5
def test_f_dr_alias_sets_both_radios():
    # spacecraft.RAX.f_dr is the data-rate factor of the spacecraft: both radios (Fig. 5
    # scales "the nominal data rate"; RAX has a UHF and an S-band radio)
    cases = build_cases(RAX, {"spacecraft.RAX.f_dr": [2.0]})
    radios = {r["name"]: r.get("f_dr") for r in cases[0].docs.models[0]["radios"]}
    assert radios == {"uhf": 2.0, "sband": 2.0}
    assert {r["name"]: r.get("f_dr", 1.0) for r in read_docs(RAX).models[0]["radios"]} == {"uhf": 1.0, "sband": 1.0}


@pytest.fixture(scope="module")
def fig5(tmp_path_factory):
    """The Fig. 5 tables and plots of the two commands (greedy; milp ending with greedy's energy)."""
    d = tmp_path_factory.mktemp("fig5")
    out = {}
    for method, extra in (("greedy", []), ("milp", ["--end-energy", "greedy"])):
        table, plot = d / f"fig5-{method}.csv", d / f"fig5-{method}.png"
        code = main(["sweep", str(RAX), "--param", "spacecraft.RAX.f_dr=0.5,1,2,4", "--method", method, *extra,
                     "--workers", "0", "--no-progress", "--out", str(table), "--plot", str(plot)])
        assert code == 0
        assert plot.stat().st_size > 0
        out[method] = {float(r["spacecraft.RAX.f_dr"]): r for r in _rows(table)}
    out["dir"] = d
    return out


def test_fig5_greedy_and_optimum(fig5, rax):
    g = np.array([float(fig5["greedy"][f]["downlinked_bits"]) for f in F_DR])
    m = np.array([float(fig5["milp"][f]["downlinked_bits"]) for f in F_DR])
    g_end = np.array([float(fig5["greedy"][f]["final_soc"]) for f in F_DR])
    for f in F_DR:
        assert fig5["greedy"][f]["status"] == fig5["milp"][f]["status"] == "ok"
        assert fig5["greedy"][f]["solver_status"] == "heuristic"
        assert int(fig5["greedy"][f]["violations"]) == int(fig5["milp"][f]["violations"]) == 0
    # the optimum is at least greedy (greedy's plan is feasible for it; MILP gap 1e-4)
    assert np.all(m >= g * (1 - 1e-4) - 1.0)
    # Paper: 0.5 -> 1 doubles (150 -> 300).  Ours: access-limited, exactly the hand access
    # figure x f_dr (1e-6 relative + 2 us of datetime rounding per window end)
    hand = access_bits(rax.geometry)
    tol = 115200 * 4e-6 * len(rax.geometry.windows)
    for b in (g, m):
        assert b[0] == pytest.approx(0.5 * hand, rel=1e-6, abs=tol)
        assert b[1] == pytest.approx(hand, rel=1e-6, abs=tol)
    # Paper: 1 -> 2 doubles again (600); 2 -> 4 "just over 30 %" (~800, energy-limited).
    # Ours: both double exactly (still access-limited; greedy processes continuously and keeps
    # the coming passes' downlink energy); 2 -> 4: the optimum within 1.2-1.5 (paper 1.33),
    # greedy, which filled every f_dr 2 pass, within 1.1-1.5
    for b in (g, m):
        assert b[2] == pytest.approx(2 * hand, rel=1e-6, abs=2 * tol)
    assert 1.1 <= g[3] / g[2] <= 1.5 and 1.2 <= m[3] / m[2] <= 1.5
    # Fig. 5a (paper 100, 100, 92, 84 %): greedy processes continuously down to the eclipse
    # reserve, so it ends near that reserve at every f_dr (ours 83-84 %); 84 % at f_dr 4
    # within 3 points
    assert np.all(g_end > rax.problem.battery_min_j[0] / rax.problem.battery_capacity_j[0])
    assert g_end[3] == pytest.approx(0.84, abs=0.03)


def test_fig5_side_by_side_figure(fig5):
    groups = {}
    for method in ("greedy", "milp"):
        groups[method] = [(f"{f:g}", series_from_json(fig5[method][f]["trace"])) for f in F_DR]
    s = groups["greedy"][3][1]
    # the series ends at the table's figures (the series is sampled from the same replay)
    assert s["downlinked_mbit"][-1] == pytest.approx(float(fig5["greedy"][4.0]["downlinked_bits"]) / 1e6, rel=1e-6)
    assert s["soc"][-1] == pytest.approx(float(fig5["greedy"][4.0]["final_soc"]), abs=1e-6)
    assert s["t_h"][-1] == pytest.approx(24.0)
    out = trace_figure(groups, fig5["dir"] / "fig5.png", title="seed 002 Fig. 5", legend_title="f_dr")
    assert out.stat().st_size > 0


# --------------------------------------------------------------------------- Fig. 8
def test_fig8_levels_solvable_for_every_mean():
    # Eqs. 17-18 with eta in {0, eta_2, 1}, p(0) = p(1) = 0.05: eta_2 = (mean - 0.05) / 0.9,
    # p(eta_2) = 0.9 - in [0, 1] for all four means (0.0556, 0.5, 0.7222, 0.9444)
    for mean in MEANS:
        d = solve_unknown_level([0.0, 1.0], [0.05, 0.05], mean)
        assert d.levels[1] == pytest.approx((mean - 0.05) / 0.9, abs=1e-12)
        assert d.probabilities == pytest.approx((0.05, 0.9, 0.05), abs=1e-12)
        assert d.mean == pytest.approx(mean, abs=1e-12)


RUNS_G = 40


@pytest.fixture(scope="module")
def fig8_greedy(tmp_path_factory):
    d = tmp_path_factory.mktemp("fig8")
    table, plot = d / "fig8-greedy.csv", d / "fig8-greedy.png"
    code = main(["montecarlo", str(RAX), "--runs", str(RUNS_G), "--seed", "1", "--method", "greedy", "--replan",
                 "--mean-efficiency", "0.1,0.5,0.7,0.9", "--base-efficiency", "one", "--intervals", "39",
                 "--out", str(table), "--plot", str(plot)])
    assert code == 0
    assert plot.stat().st_size > 0 and (d / "fig8-greedy-hist.png").stat().st_size > 0
    return {float(r["mean_efficiency"]): r for r in _rows(table)}


def test_fig8_greedy_ratios(fig8_greedy, rax):
    mean_bits = np.array([float(fig8_greedy[m]["downlinked_mbit_mean"]) for m in MEANS]) * 1e6
    # Our day is access-limited at f_dr = 1 (energy and processing keep up), so the expected
    # data is linear in the mean efficiency: E = mean x the hand access figure - ratios
    # 1 : 5 : 7 : 9 where the paper reports 1 : 5.5 : 8 : 8.5 (its f_dr = 1 day saturates at 0.9;
    # ours does not).  Tolerance: 4 standard errors of the 40-run mean, from the spread of the
    # runs (P5-P95 / 3.3 ~ the standard deviation of a normal), plus 1.1 Mbit for the one
    # overlap (09:37 UHF inside an S-band pass) where greedy may take the UHF link instead.
    hand = access_bits(rax.geometry)
    for m, b in zip(MEANS, mean_bits):
        r = fig8_greedy[m]
        sd = (float(r["downlinked_mbit_p95"]) - float(r["downlinked_mbit_p5"])) * 1e6 / 3.3
        assert b == pytest.approx(m * hand, abs=4 * sd / np.sqrt(RUNS_G) + 1.1e6), m
    assert np.all(np.diff(mean_bits) > 0)
    # the efficiency cuts data, not energy (Sec. V-B-4): the battery follows the same path
    # (min SoC equal across means within 1 %: only processing for less-filled passes changes)
    soc = [float(fig8_greedy[m]["min_soc_mean"]) for m in MEANS]
    assert max(soc) - min(soc) < 0.01


def test_fig8_optimum_beside_greedy(rax):
    # The same samples (same seed: the same uniform draws per run and interval) for greedy
    # (closed loop: it re-plans each sample, seeing the efficiency only as it transmits) and
    # the MILP knowing the sample in advance, from the same start and ending with at least
    # greedy's energy: greedy's plan is feasible for it, milp >= greedy run by run (gap 1e-4).
    p = rax.problem.copy(eta=None)
    runs = 4
    for mean in (0.1, 0.9):
        builder = pass_efficiency_builder(p, solve_unknown_level([0.0, 1.0], [0.05, 0.05], mean),
                                          base_eta=1.0, intervals=39)

        def replay(q, s):
            t = simulate(q, s)
            return {"downlinked_bits": t.downlinked_bits, "min_soc": float(t.soc.min()),
                    "perpetual": bool(t.energy_j[0, -1] >= t.energy_j[0, 0] - 1e-2), "violations": len(t.violations)}

        def optimum(q):
            end = simulate(q, solve(q, "greedy", fidelity="actualized")).final_energy_j
            return solve(q, "milp", fidelity="actualized", perpetual="off", end_energy_j=end)

        res = {m: run_montecarlo(builder, None, replay, runs=runs, seed=3, replan=True,
                                 solve=(lambda q: solve(q, "greedy", fidelity="actualized")) if m == "greedy"
                                 else optimum)
               for m in ("greedy", "milp")}
        g, o = (res[m].runs["downlinked_bits"].to_numpy() for m in ("greedy", "milp"))
        assert np.all(o >= g * (1 - 1e-4) - 1.0), mean
        assert (res["greedy"].runs["violations"] == 0).all() and (res["milp"].runs["violations"] == 0).all()

