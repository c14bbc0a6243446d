"""The contact model of station sharing (swarmsched.problem.contacts): a satellite's pass
over a station cut where passes overlap, one clique row per elementary interval, against
hand-solved cases and the step model."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from swarmsched import simulate, solve
from swarmsched.cli import main
from swarmsched.judge.status import has_plan
from swarmsched.problem.contacts import find_contacts

ROOT = Path(__file__).resolve().parents[1]


def _cli(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_contacts_by_hand():
    """One station; satellite 0 sees it in steps 0-5, satellite 1 in steps 3-8, satellite 2
    sees another station.  By hand: the events on station 0 are 0, 3, 6, 9, so satellite 0
    has pieces [0, 3) and [3, 6), satellite 1 [3, 6) and [6, 9); one clique, [3, 6), of
    satellite 0's second piece and satellite 1's first; satellite 2 has one piece, in no
    clique."""

    on = np.zeros((3, 10, 2), bool)
    on[0, 0:6, 0] = True
    on[1, 3:9, 0] = True
    on[2, 2:7, 1] = True
    ct = find_contacts(on)
    got = sorted(zip(ct.satellite.tolist(), ct.station.tolist(), ct.start.tolist(), ct.stop.tolist(),
                     ct.clique.tolist()))
    assert got == [(0, 0, 0, 3, -1), (0, 0, 3, 6, 0), (1, 0, 3, 6, 0), (1, 0, 6, 9, -1), (2, 1, 2, 7, -1)]
    assert ct.n_cliques == 1
    assert sorted(ct.shared.tolist()) == [False] + [True] * 4
    one = ct.select([1])
    assert one.n_sat == 1 and one.satellite.tolist() == [0, 0] and one.clique.tolist() == [0, -1]


def test_contact_milp_is_the_step_milp_without_mid_piece_hand_overs(two_satellites_one_station):
    """The two-satellite case by hand: one piece each over the same two steps, so the
    contact and step models are the same program (240 kbit, satellite 1 alone)."""
    p = two_satellites_one_station
    hand_bits = 2 * 60.0 * 2000.0
    for method in ("lp", "milp"):
        c = solve(p, method, fidelity="actualized", perpetual="off", exclusivity="contact")
        assert c.objective_bits == pytest.approx(hand_bits, rel=1e-9)
        assert not simulate(p, c).violations


@pytest.mark.slow
def test_contact_model_against_the_step_model_on_six_satellites(request):
    """benchmarks/solve.py's synthetic fleet: every pass shared by up to four satellites two
    minutes apart (the worst case for hand-overs at pass events only).  The contact MILP is
    a restriction of the step MILP (no mid-piece hand-over, a set-up at each re-acquisition),
    so it is at most the step optimum, which is at most the step LP; its plans replay clean."""
    if "slow" not in (request.config.option.markexpr or ""):
        pytest.skip("slow: run with pytest -m slow")
    import sys
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from solve import synthetic
    p = synthetic(6, 1)
    step = solve(p, "milp", fidelity="actualized", time_limit_s=120)
    contact = solve(p, "milp", fidelity="actualized", time_limit_s=120, exclusivity="contact")
    step_lp = solve(p, "lp", fidelity="actualized")
    # any contact plan is below the step MILP's dual bound, and that bound below the step LP's
    assert has_plan(contact) and contact.objective_bits <= step.bound_bits * (1 + 1e-6)
    assert step.bound_bits <= step_lp.objective_bits * (1 + 1e-6)
    assert not simulate(p, contact).violations


def test_cli_exclusivity_bad_value_is_one_line_exit_2(capsys):
    code, out, err = _cli(capsys, "solve", str(ROOT / "instances" / "rax-1day.yaml"), "--method", "milp",
                          "--exclusivity", "per-minute")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "--exclusivity" in err
