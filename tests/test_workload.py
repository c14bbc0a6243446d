"""The work estimate by phase and the judge it decides before any work.

The measured figures quoted come from ``python benchmarks/estimates.py`` on a 2-core
machine (peak resident memory and wall time of each phase).
"""
from __future__ import annotations

from pathlib import Path

import pytest

import swarmsched.cli
from swarmsched.errors import InputError
from swarmsched.scenario import load_scenario
from swarmsched.workload import PHASES, estimate_workload, plan_judge

ROOT = Path(__file__).resolve().parent.parent
WEEK_S = 7 * 86400.0


@pytest.fixture(scope="module")
def cubesat():
    return load_scenario(ROOT / "instances/cubesat-3u-day.yaml")


def test_every_phase_is_estimated_and_the_peak_is_the_largest_phase(cubesat):
    work = estimate_workload(cubesat, WEEK_S, judge="fine")
    assert tuple(ph.name for ph in work.phases) == PHASES
    assert work.memory_bytes == max(ph.memory_bytes for ph in work.phases)
    assert work.seconds == pytest.approx(sum(ph.seconds for ph in work.phases))


def test_the_week_of_one_cubesat_is_estimated_near_what_it_measures(cubesat):
    """Measured: the 1 s judge of the 3U week 3.9-12.8 s and 693 MB peak; the whole run 445-505 MB."""
    work = estimate_workload(cubesat, WEEK_S, judge="fine")
    fine = work.phase("fine judge")
    assert 3.9 / 3 <= fine.seconds <= 12.8 * 3
    assert 693e6 / 3 <= fine.memory_bytes <= 693e6 * 3
    assert plan_judge(cubesat, WEEK_S) == ("auto", "")


def test_auto_turns_to_the_step_replay_in_one_line_where_the_1s_judge_does_not_fit(cubesat, monkeypatch):
    work = estimate_workload(cubesat, WEEK_S, judge="fine")
    plan_peak = work.only(*PHASES[:4]).memory_bytes
    fine_peak = work.phase("fine judge").memory_bytes
    assert plan_peak < fine_peak
    monkeypatch.setenv("SWARMSCHED_MAX_MEMORY_GB", str((plan_peak + fine_peak) / 2e9))
    judge, note = plan_judge(cubesat, WEEK_S, judge="auto")
    assert judge == "step" and "\n" not in note and "1 s replay" in note and "GB" in note
    with pytest.raises(InputError, match="--judge step"):
        plan_judge(cubesat, WEEK_S, judge="fine")
    assert plan_judge(cubesat, WEEK_S, judge="step") == ("step", "")


def test_a_judge_that_cannot_fit_is_refused_before_any_work(cubesat, capsys, monkeypatch):
    """--judge fine past the limit exits 2 in one line before the geometry is computed."""
    import swarmsched.ops.day as day

    work = estimate_workload(cubesat, WEEK_S, judge="fine")
    limit_gb = (work.only(*PHASES[:4]).memory_bytes + work.phase("fine judge").memory_bytes) / 2e9

    def no_build(*args, **kwargs):
        raise AssertionError("built before the judge was checked")

    monkeypatch.setattr(day, "build", no_build)
    monkeypatch.setenv("SWARMSCHED_MAX_MEMORY_GB", str(limit_gb))
    code = swarmsched.cli.main(["solve", str(ROOT / "instances/cubesat-3u-day.yaml"), "--horizon", "7d",
                                "--judge", "fine", "--method", "greedy"])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and "--judge step" in err


def test_a_fleet_s_assumptions_are_counted_on_the_console_and_listed_in_the_report():
    """Eight satellites from one TLE file, ages 0.5-1.2 d at the start (hand-made block)."""
    from swarmsched.ops.assumptions import FLEET_LINES, assumption_lines

    ages = [0.5 + 0.1 * i for i in range(8)]
    sets = [{"satellite": f"S{i}", "kind": "tle", "source": "fleet.tle", "epoch_utc": "2025-03-19T00:00:00Z",
             "age_at_start_days": a, "age_at_end_days": a + 1.0, "beyond_propagation_span": False}
            for i, a in enumerate(ages)]
    block = {"element_sets": sets, "allow_stale": False, "frozen": None, "warnings": [],
             "start_state": {"source": "scenario", "initial_soc": {f"S{i}": 0.8 + 0.02 * i for i in range(8)}},
             "perpetuity": {"rule": "sustain", "meaning": "m"}, "judge": "step"}
    assert len(sets) > FLEET_LINES
    lines = assumption_lines(block)
    assert lines[0] == ("element sets: 8 satellites, tle (fleet.tle), age 0.50-1.20 d at start, "
                        "up to 2.20 d at end (each in summary.json)")
    assert lines[1] == "start state: 8 satellites, SoC 80.0-94.0 % (scenario; each in summary.json)"
    assert len(lines) == 3
    assert len(assumption_lines(block, per_satellite=True)) == 8 + 2


def test_progress_lines_say_incumbent_bound_and_gap_and_are_quiet_outside_a_block():
    """Incumbent 97, bound 100: a 3.00 % gap (by hand)."""
    import io

    from swarmsched.progress import progress_line, progress_lines, say_progress

    assert progress_line("round 2", 97.0, 100.0) == "round 2: incumbent 97.000, bound 100.000, gap 3.00 %"
    assert progress_line("HiGHS 4 s", float("inf"), float("inf")).endswith("incumbent none yet, bound none yet, gap -")
    loud, quiet = io.StringIO(), io.StringIO()
    with progress_lines(True, loud):
        say_progress("a")
    with progress_lines(False, quiet):
        say_progress("b")
    say_progress("c")
    assert loud.getvalue() == "a\n" and quiet.getvalue() == ""


def test_a_fleet_s_reason_is_cut_to_a_count_on_the_console():
    from swarmsched.cli.solve import _counted

    parts = [f"perpetuity impossible for S{i}: loses 1.0 Wh" for i in range(50)]
    assert _counted("; ".join(parts)) == "; ".join(parts[:2]) + "; and 48 more (each in summary.json)"
    assert _counted("; ".join(parts[:3])) == "; ".join(parts[:3])


@pytest.mark.slow
def test_a_user_s_week_of_one_cubesat_flies_with_the_default_options(capsys):
    """issue 27: ``solve cubesat-3u-day --horizon 7d`` was refused (5.02 GB, 2.62 h) though it
    takes seconds; with the default options it exits 0 with the 1 s judge."""
    code = swarmsched.cli.main(["solve", str(ROOT / "instances/cubesat-3u-day.yaml"), "--horizon", "7d"])
    out = capsys.readouterr().out
    assert code == 0 and "judge: fine replay" in out


def test_the_1s_judge_s_own_sample_limit_is_checked_before_any_work(cubesat):
    """The 3U week: 604800 s x 1 satellite x its modes; a limit one below that turns auto to step
    and refuses fine."""
    n_modes = estimate_workload(cubesat, WEEK_S).n_modes
    limit = 604800 * n_modes - 1
    judge, note = plan_judge(cubesat, WEEK_S, max_fine_samples=limit)
    assert judge == "step" and f"{604800 * n_modes} samples" in note
    with pytest.raises(InputError, match="--judge step"):
        plan_judge(cubesat, WEEK_S, judge="fine", max_fine_samples=limit)
