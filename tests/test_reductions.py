"""One options object through every reduction: sustain keeps every option of its steady
state and its plan (station exclusivity per contact among them), the library refuses what
the command line refuses, and ``--export`` writes the program that was solved."""
from __future__ import annotations

import numpy as np
import pytest

from swarmsched import InputError, simulate, solve
from swarmsched.problem import ScheduleProblem
from swarmsched.solvers import SolveOptions, export_model

T = 12


def _four_satellites_one_station():
    """Four satellites, one station, 60 s steps, each with 180 kbit on board (three steps at
    1 kbit/s) and energy to spare.  Satellites 0 and 1 see the station in steps [0, 4) and
    [2, 6), satellites 2 and 3 in [6, 10) and [8, 12).

    By hand: per step (hand-over at any step end) every satellite sends its 180 kbit
    (0: steps 0-2, 1: 3-5), 720 kbit.  Per contact the pieces are [0, 2), [2, 4) | [2, 4),
    [4, 6) (and the same from step 6): one clique per pair, [2, 4) and [8, 10), whose piece
    goes to one satellite whole, so each pair sends 180 + 120 kbit: 600 kbit."""
    sats = []
    for i, (a, b) in enumerate(((0, 4), (2, 6), (6, 10), (8, 12))):
        vis = np.zeros(T)
        vis[a:b] = 1.0
        sats.append(ScheduleProblem.tiny(np.full(T, 5.0), vis, rate_bps=1000.0, downlink_initial_bits=180e3,
                                         fix_initial_buffers=True, satellite_names=[f"sat{i}"]))
    return ScheduleProblem.concat(sats)


def test_sustain_keeps_exclusivity_per_contact(tmp_path):
    p = _four_satellites_one_station()
    got = {(rule, ex): solve(p, "milp", fidelity="actualized", perpetual=rule, exclusivity=ex)
           for rule in ("sustain", "off") for ex in ("step", "contact")}
    assert got["off", "step"].objective_bits == pytest.approx(720e3, rel=1e-9)
    assert got["off", "contact"].objective_bits == pytest.approx(600e3, rel=1e-9)
    # sustain adds an end bound to off: never more data under the same station sharing
    assert got["sustain", "contact"].objective_bits <= got["off", "contact"].objective_bits * (1 + 1e-9)
    assert got["sustain", "contact"].objective_bits == pytest.approx(600e3, rel=1e-9)
    assert got["sustain", "step"].objective_bits == pytest.approx(720e3, rel=1e-9)
    # the program sustain solved is the contact program: two clique rows, no per-step rows
    model = export_model(p, str(tmp_path / "contact.lp"), "milp", fidelity="actualized", exclusivity="contact")
    rows = model.row_names()
    assert sum(r.startswith("contact_clique_") for r in rows) == 2
    assert not any(r.startswith("station_shared_") for r in rows)
    plan = got["sustain", "contact"]
    assert plan.perpetual == "sustain" and plan.info["exclusivity"] == "contact"
    assert plan.info["n_constraints"] == model.n_rows
    assert plan.info["n_constraints"] != got["sustain", "step"].info["n_constraints"]
    assert not simulate(p, plan).violations


def _eclipse_first():
    """One satellite: four steps of eclipse (5 W idle load: 1200 J), then eight sunlit steps
    at 8 W (+1440 J idle), passes in steps 6, 7, 10, 11 at 1 kbit/s, a downlink step 120 J;
    floor 1000 J, start 2400 J.

    By hand: the steady state starts at the floor plus the eclipse, 2200 J (and sends 240 J
    worth, 120 kbit); from 2400 J ``sustain`` ends >= min(2400, 2200): 2400 - 1200 + 1440 -
    120 k >= 2200, k = 11/3 steps, 220 kbit; ``off`` sends every pass, 240 kbit."""
    vis = np.zeros(T)
    vis[[6, 7, 10, 11]] = 1.0
    solar = np.full(T, 8.0)
    solar[:4] = 0.0
    return ScheduleProblem.tiny(solar, vis, rate_bps=1000.0, idle_load_w=5.0, capacity_j=4000.0, min_j=1000.0,
                                initial_j=2400.0, fix_initial_buffers=True)


def _highs_objective(path) -> float:
    """The file's optimum by HiGHS read from the file alone (its own MIP search, gap 0)."""
    import highspy
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("mip_rel_gap", 0.0)
    assert h.readModel(str(path)) == highspy.HighsStatus.kOk
    h.run()
    assert h.getModelStatus() == highspy.HighsModelStatus.kOptimal
    return float(h.getInfo().objective_function_value)


def test_exported_program_is_the_one_solved(tmp_path):
    p = _eclipse_first()
    path = tmp_path / "plan.mps"
    plan = solve(p, "milp", export_path=str(path), mip_gap=0.0)    # the default rule: sustain
    assert plan.perpetual == "sustain" and plan.info["steady_state_energy_j"] == pytest.approx([2200.0])
    assert plan.objective_bits == pytest.approx(220e3, rel=1e-9)
    assert _highs_objective(path) == pytest.approx(plan.info["objective_utility_mbit"], rel=1e-6)
    # the library's export of the same solve writes the same program
    again = export_model(p, str(tmp_path / "again.mps"), "milp", mip_gap=0.0)
    assert _highs_objective(tmp_path / "again.mps") == pytest.approx(plan.info["objective_utility_mbit"], rel=1e-6)
    assert again.n_rows == plan.info["n_constraints"]
    # the test can fail: the programs of the other rules have other optima (240 and 120 kbit)
    for rule, bits in (("off", 240e3), ("cyclic", 120e3)):
        other = solve(p, "milp", perpetual=rule, mip_gap=0.0)
        assert other.objective_bits == pytest.approx(bits, rel=1e-9)
        assert abs(other.info["objective_utility_mbit"] - plan.info["objective_utility_mbit"]) > 1e-3


@pytest.mark.parametrize("method, options, cli_option", [
    ("greedy", dict(perpetual="cyclic"), "--perpetual"),
    ("energy-aware", dict(perpetual="sustain"), "--perpetual"),
    ("rolling", dict(perpetual="from-start"), "--perpetual"),
    ("greedy", dict(robust_passes=2), "--robust-passes"),
    ("conic", dict(robust_passes=1), "--robust-passes"),
    ("greedy", dict(exclusivity="contact"), "--exclusivity"),
    ("decompose", dict(exclusivity="contact"), "--exclusivity"),
    ("lp", dict(one_mode_per_step=True), "--one-mode-per-step"),
    ("greedy", dict(end_energy_j=1.0), "end_energy_j"),
    ("milp", dict(workers=2), "--workers"),
    ("milp", dict(export_path="model.txt"), "--export"),
    ("milp", dict(mip_gap=1.0), "--mip-gap"),
])
def test_library_refuses_what_the_command_line_refuses(method, options, cli_option):
    p = ScheduleProblem.tiny([5.0, 5.0], [1.0, 1.0])
    with pytest.raises(InputError) as err:
        solve(p, method, **options)
    assert str(err.value).startswith(cli_option + ":")


def test_heuristics_plan_to_their_own_rule():
    p = ScheduleProblem.tiny([5.0, 5.0], [1.0, 1.0])
    for method in ("greedy", "energy-aware", "rolling"):
        assert solve(p, method).perpetual == "off"
        assert solve(p, method, perpetual="off").perpetual == "off"
    assert SolveOptions().rule("milp") == "sustain" and SolveOptions().rule("greedy") == "off"


def test_cli_refuses_a_rule_a_heuristic_cannot_keep(capsys):
    from pathlib import Path

    from swarmsched.cli import main
    rax = Path(__file__).resolve().parents[1] / "instances" / "rax-1day.yaml"
    code = main(["solve", str(rax), "--method", "greedy", "--perpetual", "cyclic"])
    out, err = capsys.readouterr()
    p = ScheduleProblem.tiny([5.0, 5.0], [1.0, 1.0])
    with pytest.raises(InputError) as lib:
        solve(p, "greedy", perpetual="cyclic")
    assert code == 2 and out == "" and err.strip() == f"error: {lib.value}"


@pytest.mark.parametrize("method, options, argv", [
    ("lp", dict(robust_passes=-1), ["--robust-passes", "-1"]),
    ("rolling", dict(orbits=0), ["--orbits", "0"]),
    ("decompose", dict(workers=-1), ["--workers", "-1"]),
])
def test_cli_and_library_refuse_a_bad_count_in_the_same_line(method, options, argv, capsys):
    """A count out of range is refused by check_options, one line, the same from the command
    line (exit 2, nothing on stdout) and from the library."""
    from pathlib import Path

    from swarmsched.cli import main
    rax = Path(__file__).resolve().parents[1] / "instances" / "rax-1day.yaml"
    code = main(["solve", str(rax), "--method", method, *argv])
    out, err = capsys.readouterr()
    with pytest.raises(InputError) as lib:
        solve(ScheduleProblem.tiny([5.0, 5.0], [1.0, 1.0]), method, **options)
    assert code == 2 and out == "" and err.strip() == f"error: {lib.value}"
    assert str(lib.value).startswith(argv[0] + ":") and len(err.strip().splitlines()) == 1
