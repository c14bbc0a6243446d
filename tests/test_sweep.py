"""Parameter sweeps (swarmsched.uncertainty.sweep): grid, errors, resume, serial vs Dask, CLI.

The evaluator is a cheap real one: the battery energy above the floor,
``capacity_wh * (1 - degradation_per_year)**mission_year * (soc0 - min_soc)`` summed
over the two spacecraft, read back from each overridden scenario.  Expected
values are that formula worked by hand from the fixture's numbers
(degradation 0.1 / year, min_soc 0.2, initial_soc 1), so a case that receives
the wrong override gives a wrong number.
"""
from __future__ import annotations

import itertools

import pandas as pd
import pytest

import swarmsched.cli
import swarmsched.cli.trade  # noqa: F401  (registers sweep / montecarlo)
from swarmsched.errors import InputError
from swarmsched.uncertainty.sweep import (evaluate_battery_reserve, grid, journal_path, parse_param,
                                          run_sweep)
try:  # tests/ is on sys.path under pytest's default (prepend) import mode
    from test_overrides import write_fixture
except ImportError:  # pragma: no cover - tests as a package
    from tests.test_overrides import write_fixture

CAPACITIES = [10, 20.5, 40]
YEARS = [0, 1, 2]
PARAMS = {"battery.capacity_wh": CAPACITIES, "spacecraft.A.mission_year": YEARS}


def expected_reserve_wh(capacity_wh: float, year_a: float) -> float:
    # A degrades 10 %/year, B stays at year 0; both usable from SoC 1.0 down to 0.2.
    return capacity_wh * 0.9 ** year_a * 0.8 + capacity_wh * 0.8


def fail_when_degraded(scenario_path: str) -> dict:
    """Raises for cases where A has aged (mission_year > 1): an evaluator that fails on some cases."""
    from swarmsched.scenario import load_scenario

    if load_scenario(scenario_path).spacecraft_by_name("A").mission_year > 1:
        raise ValueError("battery A past its end of life\nsecond line of detail")
    return evaluate_battery_reserve(scenario_path)


class StopAfter:
    """Evaluates ``k`` cases, then raises KeyboardInterrupt (a user pressing Ctrl-C)."""

    def __init__(self, k: int):
        self.k, self.calls = k, 0

    def __call__(self, scenario_path: str) -> dict:
        if self.calls == self.k:
            raise KeyboardInterrupt
        self.calls += 1
        return evaluate_battery_reserve(scenario_path)


class Counting:
    def __init__(self):
        self.calls = 0

    def __call__(self, scenario_path: str) -> dict:
        self.calls += 1
        return evaluate_battery_reserve(scenario_path)


@pytest.fixture
def instance(tmp_path):
    return write_fixture(tmp_path / "case")


def test_grid_order_first_parameter_slowest():
    assert grid({"a": [1, 2], "b": ["x", "y", "z"]}) == list(itertools.product([1, 2], ["x", "y", "z"]))


def test_parse_param():
    assert parse_param("battery.capacity_wh=10,20.5,40") == ("battery.capacity_wh", [10, 20.5, 40])
    with pytest.raises(InputError):
        parse_param("battery.capacity_wh")
    with pytest.raises(InputError):
        parse_param("a=1,,2")


def test_serial_sweep_values(instance, tmp_path):
    frame = run_sweep(instance, PARAMS, evaluate_battery_reserve, workers=0,
                      out_path=tmp_path / "out.csv", progress=False)
    assert list(frame.columns) == ["battery.capacity_wh", "spacecraft.A.mission_year", "reserve_wh",
                                   "horizon_h", "status", "error"]
    assert list(zip(frame["battery.capacity_wh"], frame["spacecraft.A.mission_year"])) == list(
        itertools.product(CAPACITIES, YEARS))
    for row in frame.itertuples(index=False):
        # float round-off of a handful of products: 1e-9 Wh
        assert row.reserve_wh == pytest.approx(expected_reserve_wh(row[0], row[1]), abs=1e-9)
    assert (frame["status"] == "ok").all() and (frame["error"] == "").all()
    assert (frame["horizon_h"] == 1.0).all()  # duration_s 3600 in the fixture
    on_disk = pd.read_csv(tmp_path / "out.csv")
    assert on_disk["reserve_wh"].tolist() == pytest.approx(frame["reserve_wh"].tolist(), rel=1e-15)


def test_failing_case_becomes_error_row(instance, tmp_path):
    frame = run_sweep(instance, PARAMS, fail_when_degraded, workers=0, out_path=tmp_path / "o.csv",
                      progress=False)
    bad = frame["spacecraft.A.mission_year"] > 1
    assert (frame.loc[bad, "status"] == "error").all() and bad.sum() == len(CAPACITIES)
    assert (frame.loc[~bad, "status"] == "ok").all()
    message = frame.loc[bad, "error"].iloc[0]
    assert message == "ValueError: battery A past its end of life second line of detail"  # one line
    assert frame.loc[bad, "reserve_wh"].isna().all()
    ok = frame[~bad]
    assert ok["reserve_wh"].tolist() == pytest.approx(
        [expected_reserve_wh(c, y) for c, y in zip(ok.iloc[:, 0], ok.iloc[:, 1])], abs=1e-9)


def test_interrupted_and_resumed_equals_uninterrupted(instance, tmp_path):
    whole = run_sweep(instance, PARAMS, evaluate_battery_reserve, workers=0,
                      out_path=tmp_path / "whole.csv", progress=False)
    out = tmp_path / "part.csv"
    with pytest.raises(KeyboardInterrupt):
        run_sweep(instance, PARAMS, StopAfter(4), workers=0, out_path=out, progress=False)
    assert len(pd.read_csv(journal_path(out))) == 4 and not out.exists()  # rows journalled as they finished
    # a crash while writing row 5 leaves a torn line: it must be run again, not kept
    with open(journal_path(out), "a") as f:
        f.write("40,0,51.2")
    counting = Counting()
    resumed = run_sweep(instance, PARAMS, counting, workers=0, out_path=out, progress=False)
    assert counting.calls == 9 - 4
    pd.testing.assert_frame_equal(resumed, whole)
    assert out.read_bytes() == (tmp_path / "whole.csv").read_bytes()
    again = Counting()
    run_sweep(instance, PARAMS, again, workers=0, out_path=out, progress=False)
    assert again.calls == 0  # nothing left to do


def test_parquet_journal_and_resume(instance, tmp_path):
    out = tmp_path / "res.parquet"
    with pytest.raises(KeyboardInterrupt):
        run_sweep(instance, PARAMS, StopAfter(3), workers=0, out_path=out, progress=False)
    assert not out.exists() and len(pd.read_csv(journal_path(out))) == 3
    resumed = run_sweep(instance, PARAMS, evaluate_battery_reserve, workers=0, out_path=out, progress=False)
    assert out.exists() and not journal_path(out).exists()
    whole = run_sweep(instance, PARAMS, evaluate_battery_reserve, workers=0, out_path=None, progress=False)
    pd.testing.assert_frame_equal(resumed, whole)
    pd.testing.assert_frame_equal(pd.read_parquet(out), whole, check_dtype=False)
    counting = Counting()  # the finished Parquet alone is enough to skip every case
    run_sweep(instance, PARAMS, counting, workers=0, out_path=out, progress=False)
    assert counting.calls == 0


def test_resume_refuses_a_different_sweep(instance, tmp_path):
    out = tmp_path / "o.csv"
    run_sweep(instance, {"duration_s": [60, 120]}, evaluate_battery_reserve, workers=0, out_path=out,
              progress=False)
    with pytest.raises(InputError, match="written by another run .*parameters.*--restart"):
        run_sweep(instance, PARAMS, evaluate_battery_reserve, workers=0, out_path=out, progress=False)


def test_dask_local_cluster_equals_serial(instance, tmp_path):
    # One small Dask test (LocalCluster start costs seconds): same table, error rows included.
    params = {"battery.capacity_wh": [10, 40], "spacecraft.A.mission_year": [0, 2]}
    serial = run_sweep(instance, params, fail_when_degraded, workers=0, out_path=tmp_path / "s.csv",
                       progress=False)
    dask = run_sweep(instance, params, fail_when_degraded, workers=2, out_path=tmp_path / "d.csv",
                     progress=False)
    pd.testing.assert_frame_equal(dask, serial)
    assert (tmp_path / "d.csv").read_bytes() == (tmp_path / "s.csv").read_bytes()
    assert (serial["status"] == "error").sum() == 2


def test_bad_value_fails_before_any_case_runs(instance, tmp_path):
    counting = Counting()
    with pytest.raises(InputError, match="battery.capacity_wh: got -1"):
        run_sweep(instance, {"battery.capacity_wh": [10, -1]}, counting, workers=0,
                  out_path=tmp_path / "o.csv", progress=False)
    assert counting.calls == 0 and not (tmp_path / "o.csv").exists()


def test_cli_sweep(instance, tmp_path, capsys):
    out, plot = tmp_path / "cli.csv", tmp_path / "cli.png"
    code = swarmsched.cli.main([
        "sweep", str(instance), "--param", "battery.capacity_wh=10,40", "--param", "duration_s=3600,7200",
        "--workers", "0", "--no-progress", "--out", str(out), "--plot", str(plot),
        "--evaluator", "swarmsched.uncertainty.sweep:evaluate_battery_reserve"])
    assert code == 0
    frame = pd.read_csv(out)
    assert frame["horizon_h"].tolist() == [1.0, 2.0, 1.0, 2.0]  # duration_s / 3600
    assert frame["reserve_wh"].tolist() == pytest.approx([16.0, 16.0, 64.0, 64.0], abs=1e-9)
    assert plot.stat().st_size > 0
    assert "4 cases: 4 ok, 0 error" in capsys.readouterr().out


def test_cli_unknown_path_exit_2_nothing_written(instance, tmp_path, capsys):
    out = tmp_path / "cli.csv"
    code = swarmsched.cli.main(["sweep", str(instance), "--param", "battery.capacity=10,40",
                                "--workers", "0", "--out", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 2 and not out.exists()
    assert len(err.splitlines()) == 1
    assert "override battery.capacity: got 'capacity'; expected a name that exists at battery:" in err


def test_rows_of_another_grid_stay_in_the_file(instance, tmp_path):
    out = tmp_path / "o.csv"
    run_sweep(instance, {"duration_s": [60, 120]}, evaluate_battery_reserve, workers=0, out_path=out,
              progress=False, fixed={"method": "greedy"})
    frame = run_sweep(instance, {"duration_s": [120, 180]}, evaluate_battery_reserve, workers=0,
                      out_path=out, progress=False, fixed={"method": "greedy"})
    assert frame["duration_s"].tolist() == [120, 180]
    on_disk = pd.read_csv(out)
    assert on_disk["duration_s"].tolist() == [120, 180, 60]
    # another option is another run: refused, naming the option, until --restart
    with pytest.raises(InputError, match="method 'greedy' -> 'lp'"):
        run_sweep(instance, {"duration_s": [120]}, evaluate_battery_reserve, workers=0,
                  out_path=out, progress=False, fixed={"method": "lp"})
    frame = run_sweep(instance, {"duration_s": [120]}, evaluate_battery_reserve, workers=0,
                      out_path=out, progress=False, fixed={"method": "lp"}, restart=True)
    assert pd.read_csv(out)["method"].tolist() == ["lp"]
