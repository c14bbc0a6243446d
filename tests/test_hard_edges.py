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
import time
from pathlib import Path

import pytest
import yaml

import swarmsched.cli
from swarmsched.errors import InputError
from swarmsched.files import check_output_dir, check_output_path, clean_stale, run_folder, write_atomic
from swarmsched.scenario.load import validate_file
from swarmsched.workload import check_workload, estimate_workload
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
    assert code == 2 and "model files changed" in err and "--restart" in err and len(err.strip().splitlines()) == 1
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
