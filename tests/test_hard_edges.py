"""Hard edges: every number checked, alias bombs, work estimates, outputs whole,
run identities, interrupts.

Expected values come from outside the code under test: the file bytes hashed by hashlib,
the step count horizon / step, the YAML the test itself writes, the target passes found
with each target alone.
"""
from __future__ import annotations

import copy
import errno
import functools
import hashlib
import json
import math
import operator
import os
import sys
import time
from datetime import datetime
from pathlib import Path

import numpy as np
import pytest
import yaml

import swarmsched.cli
from swarmsched.errors import InputError
from swarmsched.files import check_output_dir, check_output_path, clean_stale, run_folder, write_atomic
from swarmsched.scenario.load import validate_file
from swarmsched.workload import check_workload, estimate_workload

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from hostile import wait_for_highs  # noqa: E402  (the benchmark's Ctrl-C case waits the same way)
from swarmsched.scenario.yamlio import ALIAS_EXPANSION_LIMIT, read_yaml

ROOT = Path(__file__).resolve().parent.parent
RAX = yaml.safe_load((ROOT / "instances/rax-1day.yaml").read_text())
RAX_MODEL = yaml.safe_load((ROOT / "models/rax.yaml").read_text())
CIRBE = yaml.safe_load((ROOT / "instances/cirbe.yaml").read_text())
CIRBE_MODEL = yaml.safe_load((ROOT / "models/cirbe.yaml").read_text())


def _set(doc, path, value):
    """A copy of ``doc`` with the value at ``path`` (keys and list indices) replaced."""
    doc = copy.deepcopy(doc)
    functools.reduce(operator.getitem, path[:-1], doc)[path[-1]] = value
    return doc


def write_case(tmp_path: Path, scenario: dict, model: dict) -> Path:
    """The scenario as instances/case.yaml pointing at models/case-model.yaml."""
    (tmp_path / "instances").mkdir(exist_ok=True)
    (tmp_path / "models").mkdir(exist_ok=True)
    scenario = copy.deepcopy(scenario)
    for sc in scenario["spacecraft"]:
        sc["model"] = "../models/case-model.yaml"
    (tmp_path / "models" / "case-model.yaml").write_text(yaml.safe_dump(model, sort_keys=False))
    path = tmp_path / "instances" / "case.yaml"
    path.write_text(yaml.safe_dump(scenario, sort_keys=False))
    return path


def run_cli(argv, capsys):
    code = swarmsched.cli.main([str(a) for a in argv])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


# --------------------------------------------------------------------------- numbers
ORBIT = ("spacecraft", 0, "orbit", "elements")
STATION = ("ground_stations", 0)


@pytest.mark.parametrize("base, model, path, value, field", [
    (RAX, RAX_MODEL, ("duration_s",), math.inf, "duration_s"),
    (RAX, RAX_MODEL, ("duration_s",), True, "duration_s"),
    (RAX, RAX_MODEL, ORBIT + ("raan_deg",), math.nan, "spacecraft[RAX].orbit.elements.raan_deg"),
    (RAX, RAX_MODEL, ORBIT + ("mean_anomaly_deg",), math.nan, "spacecraft[RAX].orbit.elements.mean_anomaly_deg"),
    (RAX, RAX_MODEL, ORBIT + ("raan_deg",), -1.0, "spacecraft[RAX].orbit.elements.raan_deg"),
    (RAX, RAX_MODEL, STATION + ("fixed_rate_bps", "uhf"), math.inf, "ground_stations[ann-arbor].fixed_rate_bps.uhf"),
    (CIRBE, CIRBE_MODEL, STATION + ("rx_gain_dbi",), math.nan, "rx_gain_dbi"),
    (RAX, RAX_MODEL, ("duration_s",), 1e300, "duration_s"),
])
def test_scenario_numbers_refused_naming_file_and_field(tmp_path, base, model, path, value, field):
    path_ = write_case(tmp_path, _set(base, path, value), model)
    kind, problems = validate_file(path_)
    assert problems, f"{path} = {value!r} passed validate"
    first = str(problems[0])
    assert first.startswith(str(path_)) and field in first and "got" in first


@pytest.mark.parametrize("base, path, value, field", [
    (RAX_MODEL, ("components", 0, "power_w"), math.inf, "components[Bus].power_w"),
    (CIRBE_MODEL, ("solar_array", "temperature_coefficient_per_c"), math.nan, "solar_array.temperature_coefficient_per_c"),
    (CIRBE_MODEL, ("radios", 0, "frequency_hz"), math.inf, "frequency_hz"),
    (RAX_MODEL, ("radios", 0, "rates_bps"), [True], "rates_bps"),
])
def test_model_numbers_refused_naming_the_model_file(tmp_path, base, path, value, field):
    scenario = RAX if base is RAX_MODEL else CIRBE
    path_ = write_case(tmp_path, scenario, _set(base, path, value))
    _, problems = validate_file(path_)
    assert problems and "case-model.yaml" in problems[0].file and field in problems[0].field


def test_a_boolean_is_never_a_number(tmp_path):
    path_ = write_case(tmp_path, RAX, _set(RAX_MODEL, ("solar_array", "panels", 0, "area_m2"), True))
    _, problems = validate_file(path_)
    assert "not true/false" in str(problems[0])


def test_numeric_text_still_reads_as_a_number(tmp_path):
    # PyYAML (YAML 1.1) reads 1e5 as text: such numbers must keep working.
    path_ = write_case(tmp_path, _set(RAX, ("duration_s",), "3.6e3"), RAX_MODEL)
    assert validate_file(path_)[1] == []


# --------------------------------------------------------------------------- cross-references
def test_model_path_at_a_scenario_is_one_line(tmp_path):
    path_ = write_case(tmp_path, RAX, RAX_MODEL)
    doc = yaml.safe_load(path_.read_text())
    doc["spacecraft"][0]["model"] = "case.yaml"
    path_.write_text(yaml.safe_dump(doc))
    _, problems = validate_file(path_)
    assert len(problems) == 1 and "is a scenario file" in str(problems[0])


def test_unknown_station_radio_is_named_first(tmp_path):
    path_ = write_case(tmp_path, _set(RAX, STATION + ("radios",), ["uhff"]), RAX_MODEL)
    _, problems = validate_file(path_)
    assert problems[0].field == "ground_stations[ann-arbor].radios[0]" and problems[0].value == "uhff"


def test_unknown_attitude_option_names_file_and_mode(tmp_path):
    model = _set(RAX_MODEL, ("modes", 0, "attitude_options"), {"psi_degs": 10})
    path_ = write_case(tmp_path, RAX, model)
    _, problems = validate_file(path_)
    mode = RAX_MODEL["modes"][0]["name"]
    assert problems[0].file.endswith("case-model.yaml")
    assert problems[0].field == f"modes[{mode}].attitude_options.psi_degs"


# --------------------------------------------------------------------------- YAML
def test_alias_bomb_refused_quickly(tmp_path):
    lines = ["l0: &l0 [" + ",".join(["x"] * 9) + "]"]
    lines += [f"l{i}: &l{i} [" + ",".join([f"*l{i - 1}"] * 9) + "]" for i in range(1, 9)]
    path = tmp_path / "bomb.yaml"
    path.write_text("\n".join(lines) + "\n")
    t0 = time.perf_counter()
    data, problems = read_yaml(path)
    assert data is None and "aliases expand to" in str(problems[0])
    # 9 written items at the first level, then 9 aliases per level: 1 + 9 * (1 + 9 * (...)) nodes
    assert str(sum(9 ** k for k in range(10)) + 9) in str(problems[0]) or time.perf_counter() - t0 < 5


def test_ordinary_anchors_are_fine(tmp_path):
    path = tmp_path / "a.yaml"
    path.write_text("base: &b {x: 1, y: 2}\none: {<<: *b, x: 3}\ntwo: *b\n")
    data, problems = read_yaml(path)
    assert problems == [] and data["one"] == {"x": 3, "y": 2} and data["two"] == {"x": 1, "y": 2}
    assert ALIAS_EXPANSION_LIMIT >= 1000


# --------------------------------------------------------------------------- work estimate
def test_work_estimate_counts_steps_and_refuses_a_decade(tmp_path):
    from swarmsched.scenario import load_scenario

    scenario = load_scenario(ROOT / "instances/rax-1day.yaml")
    decade_s = 10 * 365.25 * 86400
    work = estimate_workload(scenario, horizon_s=decade_s)
    assert work.n_steps == math.ceil(decade_s / 60.0)
    with pytest.raises(InputError, match="SWARMSCHED_MAX_MEMORY_GB"):
        check_workload(scenario.model_copy(update={"duration_s": decade_s}))


def test_work_estimate_is_linear_in_targets():
    from swarmsched.scenario import load_scenario

    scenario = load_scenario(ROOT / "instances/rax-1day.yaml")
    t = scenario.targets[0]
    mem = [estimate_workload(scenario.model_copy(update={"targets": [t] * n})).memory_bytes for n in (1, 1001, 2001)]
    assert mem[2] - mem[1] == pytest.approx(mem[1] - mem[0], rel=1e-12)


def test_solve_refuses_a_decade_before_work(capsys):
    code, out, err = run_cli(["solve", ROOT / "instances/rax-1day.yaml", "--horizon", "3650d"], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "GB" in err and "SWARMSCHED_MAX" in err


def test_target_passes_equal_those_found_target_by_target():
    from swarmsched.scenario import load_scenario
    from swarmsched.geometry import compute_geometry
    from swarmsched.scenario.schema import Target

    scenario = load_scenario(ROOT / "instances/rax-1day.yaml")
    scenario = scenario.model_copy(update={"duration_s": 21600.0})
    targets = [Target(name=f"t{i}", lat_deg=lat, lon_deg=lon, radius_km=800.0)
               for i, (lat, lon) in enumerate([(65.0, -147.0), (0.0, 0.0), (-40.0, 120.0), (50.0, 10.0)])]
    together = compute_geometry(scenario.model_copy(update={"targets": targets}), progress=False).target_passes
    alone = [p for t in targets
             for p in compute_geometry(scenario.model_copy(update={"targets": [t]}), progress=False).target_passes]
    key = lambda p: (p.target, p.entry_utc)  # noqa: E731
    assert sorted(together, key=key) == sorted(alone, key=key) and len(alone) > 0


# --------------------------------------------------------------------------- outputs
def test_run_folder_replaces_a_used_folder_whole(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "modes.png").write_text("old")
    with pytest.raises(InputError, match="--force"):
        check_output_dir("--out", out)
    with run_folder(out, force=True) as tmp:
        (tmp / "summary.json").write_text("{}")
        assert (out / "modes.png").exists()          # the old run stays until the new one is whole
    assert sorted(p.name for p in out.iterdir()) == ["summary.json"]
    assert [p.name for p in tmp_path.iterdir()] == ["run"]


def test_run_folder_leaves_the_old_run_on_failure(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "summary.json").write_text("old")
    with pytest.raises(OSError):
        with run_folder(out, force=True) as tmp:
            (tmp / "summary.json").write_text("new")
            raise OSError(errno.ENOSPC, "No space left on device")
    assert (out / "summary.json").read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["run"]


def test_stale_temporaries_of_dead_processes_are_removed(tmp_path):
    import subprocess
    import sys

    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    pid = int(dead.stdout)
    (tmp_path / f".out.csv.tmp{pid}.abc.csv").write_text("half")
    (tmp_path / f".run.tmp{pid}.xyz").mkdir()
    (tmp_path / f".out.csv.tmp{os.getpid()}.mine.csv").write_text("live")   # a live process: kept
    write_atomic(tmp_path / "out.csv", "a\n")
    clean_stale(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["out.csv", f".out.csv.tmp{os.getpid()}.mine.csv"])


def test_unwritable_places_are_refused_before_work(tmp_path):
    with pytest.raises(InputError, match="writable"):
        check_output_dir("--out", "/proc/swarmsched-test")
    with pytest.raises(InputError, match="does not exist"):
        check_output_path("--out", tmp_path / "missing" / "t.csv")
    with pytest.raises(InputError, match="folder"):
        check_output_path("--out", tmp_path)


def test_solve_out_summary_records_identity(tmp_path, capsys):
    inst = ROOT / "instances/rax-1day.yaml"
    out = tmp_path / "run"
    code, _, err = run_cli(["solve", inst, "--method", "greedy", "--horizon", "2h", "--out", out], capsys)
    assert code == 0, err
    ident = json.loads((out / "summary.json").read_text())["identity"]
    assert ident["horizon_s"] == 7200.0 and ident["step_s"] == 60.0
    assert list(ident["instance"].values()) == [hashlib.sha256(inst.read_bytes()).hexdigest()]
    assert list(ident["models"].values()) == [hashlib.sha256((ROOT / "models/rax.yaml").read_bytes()).hexdigest()]
    assert ident["options"]["method"] == "greedy"
    code, _, err = run_cli(["solve", inst, "--method", "greedy", "--horizon", "2h", "--out", out], capsys)
    assert code == 2 and "--force" in err and len(err.strip().splitlines()) == 1


def test_solve_bad_out_and_zero_time_limit_refused(tmp_path, capsys):
    inst = ROOT / "instances/rax-1day.yaml"
    for extra in (["--out", "/proc/swarmsched-test"], ["--time-limit", "0"]):
        code, _, err = run_cli(["solve", inst, "--horizon", "1h", *extra], capsys)
        assert code == 2 and len(err.strip().splitlines()) == 1


def test_disk_full_is_one_line_and_nothing_written(tmp_path, capsys, monkeypatch):
    # The write itself fails as a full disk makes it fail (ENOSPC from the rename).
    def full(*_args, **_kw):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "replace", full)
    out = tmp_path / "run"
    code, _, err = run_cli(["solve", ROOT / "instances/rax-1day.yaml", "--method", "greedy", "--horizon", "1h",
                            "--out", out], capsys)
    assert code == 1 and len(err.strip().splitlines()) == 1 and "No space left" in err
    assert list(tmp_path.iterdir()) == []


def test_keyboard_interrupt_is_one_line_exit_130(capsys, monkeypatch):
    import swarmsched.cli.validate as command

    def interrupted(_path):
        raise KeyboardInterrupt

    monkeypatch.setattr(command, "validate_file", interrupted)
    code, _, err = run_cli(["validate", ROOT / "instances/rax-1day.yaml"], capsys)
    assert code == 130 and len(err.strip().splitlines()) == 1


# --------------------------------------------------------------------------- sweep identity
def _sweep(inst, out, *extra):
    return ["sweep", inst, "--workers", "0", "--no-progress", "--out", out,
            "--evaluator", "swarmsched.uncertainty.sweep:evaluate_battery_reserve", *extra]


def test_sweep_refuses_an_edited_instance_until_restart(tmp_path, capsys):
    inst = write_case(tmp_path, RAX, RAX_MODEL)
    out = tmp_path / "s.csv"
    assert run_cli(_sweep(inst, out, "--param", "battery.capacity_wh=10,20"), capsys)[0] == 0
    model = tmp_path / "models" / "case-model.yaml"
    model.write_text(model.read_text() + "# edited\n")
    code, _, err = run_cli(_sweep(inst, out, "--param", "battery.capacity_wh=10,20"), capsys)
    assert code == 2 and "model file case-model.yaml changed" in err and "--restart" in err and len(err.strip().splitlines()) == 1
    assert run_cli(_sweep(inst, out, "--param", "battery.capacity_wh=10,20", "--restart"), capsys)[0] == 0


def test_sweep_refuses_other_options_into_the_same_table(tmp_path, capsys):
    inst = write_case(tmp_path, RAX, RAX_MODEL)
    out = tmp_path / "s.csv"
    assert run_cli(_sweep(inst, out, "--param", "battery.capacity_wh=10"), capsys)[0] == 0
    code, _, err = run_cli(["sweep", inst, "--workers", "0", "--no-progress", "--out", out,
                            "--evaluator", "swarmsched.uncertainty.sweep:evaluate_access",
                            "--param", "battery.capacity_wh=10"], capsys)
    assert code == 2 and "evaluator" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("value", ["nan", "inf", "true"])
def test_sweep_bad_value_refused_before_any_case(tmp_path, capsys, value):
    inst = write_case(tmp_path, RAX, RAX_MODEL)
    out = tmp_path / "s.csv"
    code, _, err = run_cli(_sweep(inst, out, "--param", f"battery.capacity_wh=10,{value}"), capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1 and not out.exists()


def test_sweep_out_in_a_missing_folder_refused(tmp_path, capsys):
    inst = write_case(tmp_path, RAX, RAX_MODEL)
    code, _, err = run_cli(_sweep(inst, tmp_path / "nope" / "s.csv", "--param", "battery.capacity_wh=10"), capsys)
    assert code == 2 and "does not exist" in err and not (tmp_path / "nope").exists()


def test_montecarlo_refuses_other_seed_into_the_same_table(tmp_path, capsys):
    inst = ROOT / "instances/rax-1day.yaml"
    out = tmp_path / "mc.csv"
    base = ["montecarlo", inst, "--runs", "4", "--out", out]
    assert run_cli(base, capsys)[0] == 0
    code, _, err = run_cli(base + ["--seed", "5"], capsys)
    assert code == 2 and "seed 0 -> 5" in err
    assert run_cli(base + ["--seed", "5", "--restart"], capsys)[0] == 0


# --------------------------------------------------------------------------- orbits that end
def _orbit(**changes):
    return _set(RAX, ORBIT, {**RAX["spacecraft"][0]["orbit"]["elements"], **changes})


def _tle_lines(line1: str, line2: str) -> list[str]:
    from swarmsched.scenario.orbit_spec import tle_checksum
    return [line[:68] + str(tle_checksum(line)) for line in (line1, line2)]


#: A 160 km, high-drag element set of 2009-05-28: SGP4 itself brings it below 100 km within minutes.
REENTRY_TLE = _tle_lines("1 25544U 98067A   09148.00000000  .05000000  00000-0  50000-0 0  9005",
                         "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 16.30000000563537")


def test_a_reentering_satellite_is_refused_with_name_utc_and_reason(tmp_path, capsys):
    from sgp4.api import Satrec
    from swarmsched.geometry.propagate import altitude_km
    from swarmsched.geometry.timegrid import TimeGrid

    inst = write_case(tmp_path, _set(RAX, ("spacecraft", 0, "orbit"), {"tle": REENTRY_TLE}), RAX_MODEL)
    code, _, err = run_cli(["validate", inst], capsys)
    assert code == 2 and "RAX cannot be propagated from 2009-05-28T" in err and "re-entered" in err
    # the UTC named is sgp4's own first sample below 100 km at the 60 s validate grid
    sat = Satrec.twoline2rv(*REENTRY_TLE)
    grid = TimeGrid.from_horizon("2009-05-28T00:00:00Z", 86400, 60)
    _, r, _ = sat.sgp4_array(*grid.julian(grid.t_s))
    k = int(np.flatnonzero(altitude_km(r) < 100.0)[0])
    assert f"from {grid.utc_at(grid.t_s[k]):%Y-%m-%dT%H:%M:%S}Z" in err, err
    code, out, err = run_cli(["solve", inst, "--method", "greedy", "--horizon", "6h"], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "cannot be propagated" in err and out == ""


def test_truncate_at_decay_plans_to_the_last_good_step_and_says_so(tmp_path, capsys):
    inst = write_case(tmp_path, _orbit(semi_major_axis_km=6378.135 + 200.0, bstar=0.05), RAX_MODEL)
    code, _, err = run_cli(["validate", inst], capsys)
    assert code == 2 and "re-entered" in err
    failed_at = err.split("cannot be propagated from ")[1][:20]
    out = tmp_path / "run"
    code, text, err = run_cli(["solve", inst, "--method", "greedy", "--truncate-at-decay", "--out", out, "--json"],
                              capsys)
    assert code == 0 and "horizon truncated" in err
    summ = json.loads((out / "summary.json").read_text())
    note = next(n for n in summ["notes"] if n.startswith("horizon truncated"))
    assert failed_at in note and "horizon truncated" in (out / "report.html").read_text()
    # the plan ends on the step before the failed sample (the validate grid and the solve grid are both 60 s)
    t_fail = (datetime.fromisoformat(failed_at.replace("Z", "+00:00"))
              - datetime.fromisoformat("2009-05-28T00:00:00+00:00")).total_seconds()
    rows = (out / "schedule.csv").read_text().strip().splitlines()[1:]
    assert len(rows) == int(t_fail // 60) - 1


@pytest.mark.parametrize("orbit, words", [
    ({"elements": {**RAX["spacecraft"][0]["orbit"]["elements"], "semi_major_axis_km": 6379.135,
                   "eccentricity": 0.0}}, "below 100 km"),                       # 1 km up
    ({"elements": {**RAX["spacecraft"][0]["orbit"]["elements"], "bstar": 1000.0}}, "bstar"),
    ({"omm": {"OBJECT_NAME": "X", "OBJECT_ID": "2009-001A", "EPOCH": "2009-05-28T00:00:00", "MEAN_MOTION": 16.5,
              "ECCENTRICITY": 0.01, "INCLINATION": 72.0, "RA_OF_ASC_NODE": 121.0, "ARG_OF_PERICENTER": 0.0,
              "MEAN_ANOMALY": 180.0, "BSTAR": 0.3}}, "sgp4 error 1"),             # sgp4 cannot propagate it
])
def test_orbits_sgp4_cannot_carry_are_refused_in_one_line(tmp_path, capsys, orbit, words):
    inst = write_case(tmp_path, _set(RAX, ("spacecraft", 0, "orbit"), orbit), RAX_MODEL)
    code, _, err = run_cli(["validate", inst], capsys)
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1, err
    code, _, err = run_cli(["solve", inst, "--method", "greedy", "--horizon", "1h"], capsys)
    assert code == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1, err


def test_a_unicode_minus_in_a_tle_is_named_with_its_column(tmp_path, capsys):
    lines = _tle_lines("1 25544U 98067A   09148.00000000 -.00016717  00000-0  10270-3 0  9005",
                       "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.72125391563537")
    lines[0] = lines[0].replace("-", "\u2212", 1)
    inst = write_case(tmp_path, _set(RAX, ("spacecraft", 0, "orbit"), {"tle": lines}), RAX_MODEL)
    code, _, err = run_cli(["validate", inst], capsys)
    assert code == 2 and "U+2212 MINUS SIGN at column 34" in err and "ASCII" in err


@pytest.mark.parametrize("start, field", [("2057-01-01T00:00:00Z", "start_utc"), ("1890-01-01T00:00:00Z", "start_utc"),
                                          ("2053-10-01T00:00:00Z", "duration_s")])
def test_a_horizon_outside_the_ephemeris_is_refused(tmp_path, capsys, start, field):
    doc = _set(_set(RAX, ("start_utc",), start), ORBIT + ("epoch_utc",), start)
    inst = write_case(tmp_path, _set(doc, ("duration_s",), 30 * 86400.0), RAX_MODEL)
    code, _, err = run_cli(["validate", inst], capsys)
    assert code == 2 and f": {field}:" in err and ("DE421" in err or "2053-10-08" in err), err
    code, _, err = run_cli(["solve", inst, "--method", "greedy"], capsys)     # refused before any work
    assert code == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_a_model_that_is_a_symlink_to_itself_is_one_line(tmp_path, capsys):
    inst = write_case(tmp_path, RAX, RAX_MODEL)
    loop = tmp_path / "models" / "loop.yaml"
    os.symlink("loop.yaml", loop)
    inst.write_text(inst.read_text().replace("../models/case-model.yaml", "../models/loop.yaml"))
    for argv in (["validate", inst], ["solve", inst, "--horizon", "1h"]):
        code, _, err = run_cli(argv, capsys)
        assert code == 2 and "loop.yaml" in err and len(err.strip().splitlines()) == 1, err


# --------------------------------------------------------------------------- every file in the identity
def test_a_changed_stations_csv_is_named_when_a_sweep_resumes(tmp_path, capsys):
    import shutil
    for name in ("tle-fleet.yaml", "three-sats.tle", "three-sats.json", "stations-example.csv"):
        shutil.copy(ROOT / "instances" / name, tmp_path / name)
    (tmp_path / "tle-fleet.yaml").write_text((tmp_path / "tle-fleet.yaml").read_text().replace(
        "../models/rax.yaml", str(ROOT / "models/rax.yaml")))
    out = tmp_path / "s.csv"
    argv = _sweep(tmp_path / "tle-fleet.yaml", out, "--param", "duration_s=3600,7200")
    assert run_cli(argv, capsys)[0] == 0
    csv_path = tmp_path / "stations-example.csv"
    csv_path.write_text(csv_path.read_text().replace("78.23,15.39,500", "78.23,15.39,501"))
    code, _, err = run_cli(argv, capsys)
    assert code == 2 and "stations-example.csv changed" in err and len(err.strip().splitlines()) == 1, err


def test_run_identity_hashes_every_input_file_and_extra_files(tmp_path):
    from swarmsched.files import identity_difference, input_files, run_identity
    inst = ROOT / "instances/tle-fleet.yaml"
    names = sorted(p.name for p in input_files(inst))
    assert names == ["rax.yaml", "stations-example.csv", "three-sats.json", "three-sats.tle", "tle-fleet.yaml"]
    state = tmp_path / "state.json"
    state.write_text("{}")
    a = run_identity(inst, {}, extra_files={"--state": state})
    assert a["files"][str(inst.parent / "three-sats.tle")] == hashlib.sha256(
        (inst.parent / "three-sats.tle").read_bytes()).hexdigest()
    state.write_text('{"soc": 0.5}')
    b = run_identity(inst, {}, extra_files={"--state": state})
    assert identity_difference(a, b) == "--state file state.json changed"


# --------------------------------------------------------------------------- outputs of one run
def test_a_held_output_is_refused_and_a_dead_holder_is_no_lock(tmp_path):
    import subprocess
    import sys
    from swarmsched.files import lock_path, output_lock

    out = tmp_path / "run"
    lock = lock_path(out)
    holder = subprocess.Popen([sys.executable, "-c", (
        "import fcntl, os, sys, time; fd = os.open(sys.argv[1], os.O_RDWR | os.O_CREAT); "
        "fcntl.flock(fd, fcntl.LOCK_EX); os.write(fd, b'%d' % os.getpid()); print('held', flush=True); time.sleep(60)"),
        str(lock)], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(InputError, match=f"process {holder.pid} holds .run.lock"):
            with output_lock("--out", out):
                pass
    finally:
        holder.kill()
        holder.wait()
    assert lock.exists()                      # the dead holder's file is left: it is no lock
    with output_lock("--out", out):
        assert lock.read_text().strip() == str(os.getpid())
    assert not lock.exists()


@pytest.mark.slow
def test_two_concurrent_solves_into_one_out_never_both_succeed(tmp_path):
    import subprocess
    import sys
    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "swarmsched", "solve", str(ROOT / "instances/swarmex-sci.yaml"), "--method",
           "greedy", "--horizon", "1d", "--judge", "step", "--out", str(out)]
    procs = [subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    results = [(p.wait(timeout=600), p.stderr.read()) for p in procs]
    codes = sorted(code for code, _ in results)
    assert codes == [0, 2], results
    loser = next(err for code, err in results if code == 2)
    assert len(loser.strip().splitlines()) == 1 and ("holds .run.lock" in loser or "holds" in loser), loser
    assert (out / "summary.json").exists()


def test_a_symlinked_out_is_written_through_to_its_target(tmp_path, capsys):
    target = tmp_path / "elsewhere" / "run"
    target.parent.mkdir()
    link = tmp_path / "run"
    link.symlink_to(target, target_is_directory=True)
    code, _, _ = run_cli(["solve", ROOT / "instances/rax-1day.yaml", "--method", "greedy", "--horizon", "1h",
                          "--out", link], capsys)
    assert code == 0 and link.is_symlink() and (target / "summary.json").exists()
    table = tmp_path / "t.csv"
    table.symlink_to(tmp_path / "elsewhere" / "table.csv")
    code, _, _ = run_cli(_sweep(ROOT / "instances/rax-1day.yaml", table, "--param", "duration_s=3600"), capsys)
    assert code == 0 and table.is_symlink() and (tmp_path / "elsewhere" / "table.csv").stat().st_size > 0


def test_a_file_size_limit_is_one_true_line(tmp_path):
    import resource
    import subprocess
    import sys
    out = tmp_path / "run"

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (8192, 8192))

    done = subprocess.run([sys.executable, "-m", "swarmsched", "solve", str(ROOT / "instances/rax-1day.yaml"),
                           "--method", "greedy", "--out", str(out)], cwd=ROOT, capture_output=True, text=True,
                          preexec_fn=limit, timeout=300)
    assert done.returncode == 1 and "Traceback" not in done.stderr, done.stderr
    line, = done.stderr.strip().splitlines()
    assert "File too large" in line and "ulimit -f" in line and "half-written" not in line
    assert not out.exists() and [p.name for p in tmp_path.iterdir()] == []


# --------------------------------------------------------------------------- Ctrl-C in HiGHS
def _knapsack(n=120, m=40, seed=3):
    """A multi-dimensional 0-1 knapsack HiGHS needs far more than a second to prove at gap 0."""
    from swarmsched.program.model import LinearModel
    rng = np.random.default_rng(seed)
    model = LinearModel()
    x = model.add_var("x", n, 0, 1, integer=True)
    a = rng.integers(10, 100, size=(m, n)).astype(float)
    model.add_rows("capacity", [(x, a)], hi=a.sum(axis=1) / 2)
    model.add_cost(x, rng.integers(10, 100, size=n).astype(float))
    return model, a


def test_ctrl_c_stops_highs_within_a_second_and_keeps_its_incumbent():
    import signal
    import threading
    from swarmsched.program.model import keep_interrupted, solve_highs
    model, a = _knapsack()
    sent = {}

    def interrupt():
        sent["t"] = time.perf_counter()
        os.kill(os.getpid(), signal.SIGINT)

    threading.Timer(1.5, interrupt).start()
    with keep_interrupted():
        res = solve_highs(model, mip_gap=0.0)
    # HiGHS polls its interrupt callbacks many times a second (about 0.1 s on a quiet machine;
    # the bound leaves room for a machine shared by several test runs)
    assert time.perf_counter() - sent["t"] < 2.0
    assert res.status == "interrupted" and res.x is not None
    x = np.round(res.x)
    assert np.all(a @ x <= a.sum(axis=1) / 2 + 1e-6)          # the incumbent is a packing
    assert res.bound >= res.objective and res.gap >= 0
    # outside keep_interrupted a Ctrl-C is a KeyboardInterrupt once HiGHS has stopped
    threading.Timer(1.0, interrupt).start()
    with pytest.raises(KeyboardInterrupt):
        solve_highs(model, mip_gap=0.0)
    assert time.perf_counter() - sent["t"] < 2.0


def test_after_ctrl_c_the_next_solve_of_the_same_plan_does_not_start():
    """A plan made of several solves (the steady state, then the plan from the state): once
    Ctrl-C stopped one, the rest return ``interrupted`` at once; a new block solves again."""
    import signal
    import threading
    from swarmsched.program.model import keep_interrupted, solve_highs
    model, _ = _knapsack()
    threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    with keep_interrupted():
        first = solve_highs(model, mip_gap=0.0)
        t0 = time.perf_counter()
        second = solve_highs(model, mip_gap=0.0, time_limit_s=30.0)
        assert time.perf_counter() - t0 < 0.5
    assert first.status == "interrupted" and second.status == "interrupted" and second.x is None
    with keep_interrupted():
        third = solve_highs(model, mip_gap=0.5, time_limit_s=5.0)
    assert third.status != "interrupted" and third.x is not None


def _ctrl_c_solve(tmp_path, horizon: list[str], delay_s: float):
    import signal
    import subprocess
    import sys
    out = tmp_path / "run"
    proc = subprocess.Popen([sys.executable, "-m", "swarmsched", "solve", str(ROOT / "instances/swarmex-sci.yaml"),
                             "--method", "milp", "--fidelity", "actualized", "--mip-gap", "0", *horizon,
                             "--out", str(out)], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert wait_for_highs(proc.pid)
    time.sleep(delay_s)                        # HiGHS at work
    sent = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    return proc.returncode, time.perf_counter() - sent, err, out


@pytest.mark.slow
def test_ctrl_c_while_highs_works_on_swarmex_sci_keeps_the_plan(tmp_path):
    code, seconds, err, out = _ctrl_c_solve(tmp_path, [], 10.0)   # 7 days: HiGHS works for minutes
    assert code == 130 and seconds < 5.0, (code, seconds, err)
    line, = err.strip().splitlines()
    assert "best plan found so far" in line and "finished row" not in line
    summ = json.loads((out / "summary.json").read_text())
    assert summ["status"] == "interrupted" and "bound_bits" in summ and "mip_gap" in summ
    assert summ["downlinked_bits"] > 0 and (out / "schedule.csv").stat().st_size > 0
    assert set(summ["files_not_written"]) >= {"passes.csv", "report.html"}


# --------------------------------------------------------------------------- tables that fit
def test_compare_fits_a_100_column_pseudo_terminal(tmp_path):
    import pty
    import subprocess
    import sys
    master, slave = pty.openpty()
    env = {**os.environ, "COLUMNS": "100"}
    proc = subprocess.Popen([sys.executable, "-m", "swarmsched", "compare", "instances/rax-1day-fdr4.yaml",
                             "--horizon", "6h"], cwd=ROOT, stdout=slave, stderr=slave, env=env)
    os.close(slave)
    chunks = []
    while True:
        try:
            data = os.read(master, 65536)
        except OSError:
            break
        if not data:
            break
        chunks.append(data)
    assert proc.wait(timeout=300) == 0
    text = b"".join(chunks).decode("utf-8", "replace")
    import re
    plain = re.sub(r"\x1b\[[0-9;?]*[A-Za-z]", "", text)
    lines = [ln for ln in re.split(r"[\r\n]", plain) if ln.strip()]    # a spinner redraws after \r
    assert max(len(ln) for ln in lines) <= 100 and "…" not in plain
    row = next(ln.split() for ln in lines if ln.split()[:1] == ["milp_cyclic"])
    assert len(row) == 9 and row[1:3] == ["optimal", "optimal"]    # every compact column, uncut


def test_compare_csv_carries_every_column_and_piped_output_honours_columns(tmp_path, capsys, monkeypatch):
    from swarmsched.report.console import COMPARE_COLUMNS
    monkeypatch.setenv("COLUMNS", "100")
    csv_path = tmp_path / "c.csv"
    code, out, _ = run_cli(["compare", ROOT / "instances/rax-1day.yaml", "--horizon", "3h", "--csv", csv_path], capsys)
    assert code == 0 and max(len(ln) for ln in out.splitlines()) <= 100 and "-0.000" not in out
    import csv as _csv
    rows = list(_csv.DictReader(csv_path.open()))
    assert list(rows[0]) == [c.key for c in COMPARE_COLUMNS] and len(rows) == 7
    code, doc, _ = run_cli(["compare", ROOT / "instances/rax-1day.yaml", "--horizon", "3h", "--json"], capsys)
    by_plan = {r["plan"]: r for r in json.loads(doc)["rows"]}
    for r in rows:       # the CSV is the JSON's figures, unrounded
        assert float(r["downlinked_bits"]) == by_plan[r["plan"]]["downlinked_bits"]


def test_flags_show_no_value_in_help(capsys):
    code, out, _ = run_cli(["solve", "--help"], capsys)
    line = next(ln for ln in out.splitlines() if "--json" in ln)
    assert "<bool>" not in line


def test_no_negative_zero_and_rates_at_their_listed_value():
    from swarmsched.report.console import fixed
    from swarmsched.report.tables import clean_rate, whole_bits
    assert fixed(-0.0001) == "0.000" and fixed(-1e-9, 1, sign=True) == "+0.0" and fixed(-0.0006) == "-0.001"
    assert clean_rate(219e6 / 109.5, [2e6]) == 2e6 and clean_rate(9600 * 7 / 7.0) == 9600.0
    assert whole_bits(218994140.0000025) == 218994140


def test_xlsx_cells_carry_number_formats(tmp_path, capsys):
    openpyxl = pytest.importorskip("openpyxl")
    path = tmp_path / "b.xlsx"
    code, _, _ = run_cli(["budget", ROOT / "models/swarm-ex.yaml", "--timelines", "SCI Orbit w/ X-Band (GS dayside),"
                          "Safe Mode Orbit", "--beta", "0", "--xlsx", path], capsys)
    assert code == 0
    wb = openpyxl.load_workbook(path)
    cells = [c for ws in wb.worksheets for row in ws.iter_rows() for c in row if isinstance(c.value, float)]
    assert cells and all(c.number_format != "General" for c in cells)
    assert all(len(repr(c.value)) <= 20 for c in cells)       # 12 significant figures, no 7.920000000000001


# --------------------------------------------------------------------------- smaller edges
def test_surplus_cells_in_a_stations_csv_are_refused_with_the_row(tmp_path, capsys):
    csv_path = tmp_path / "stations.csv"
    csv_path.write_text((ROOT / "instances/stations-example.csv").read_text()
                        + "extra,10,10,0,10,uhf,9600,,a source,SURPLUS\n")
    doc = _set(RAX, ("ground_stations_file",), str(csv_path))
    inst = write_case(tmp_path, doc, RAX_MODEL)
    code, _, err = run_cli(["validate", inst], capsys)
    assert code == 2 and "stations.csv: row 4: got ['SURPLUS']" in err, err


@pytest.mark.parametrize("path, value", [(("spacecraft", 0, "mission_year"), 1000), (ORBIT + ("bstar",), 5.0),
                                         (("targets", 0, "radius_km"), 30000.0)])
def test_numbers_past_their_physical_range_are_refused(tmp_path, capsys, path, value):
    inst = write_case(tmp_path, _set(RAX, path, value), RAX_MODEL)
    code, _, err = run_cli(["validate", inst], capsys)
    assert code == 2 and path[-1] in err, err


def test_a_huge_scenario_is_sized_before_it_is_parsed(tmp_path, capsys):
    head = yaml.safe_dump({k: v for k, v in RAX.items() if k != "targets"}, sort_keys=False).replace(
        "../models/rax.yaml", str(ROOT / "models/rax.yaml"))
    n = 120_000
    body = "".join(f"  - {{name: t{i}, lat_deg: {i % 160 - 80.0}, lon_deg: {i % 360 - 180.0}, radius_km: 100.0}}\n"
                   for i in range(n))
    inst = tmp_path / "big.yaml"
    inst.write_text(head + "targets:\n" + body)
    t0 = time.perf_counter()
    code, _, err = run_cli(["validate", inst], capsys)
    # parsing 8 MB of YAML takes some 20 s: the refusal comes from the text's counts, in far less
    assert code == 2 and f"{n} targets" in err and "parsing its 8 MB included" in err, err
    assert time.perf_counter() - t0 < 10.0
