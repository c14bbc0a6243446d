"""`swarmsched validate` / `swarmsched schema` on the shipped files and on every kind of
bad input.  Bad files are built in tmp_path by mutating a shipped file
(load, change one field, dump), so these tests follow the shipped files."""
from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest
import yaml

from swarmsched.cli import main

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted((ROOT / "instances").glob("*.yaml")) + sorted((ROOT / "models").glob("*.yaml"))

# The ISS TLE printed in skyfield's documentation ("Loading a TLE set from a string").
ISS_TLE = ["1 25544U 98067A   14020.93268519  .00009878  00000-0  18200-3 0  5082",
           "2 25544  51.6498 109.4756 0003572  55.9686 274.8005 15.49815350868473"]


def _load(name: str) -> dict:
    return yaml.safe_load((ROOT / name).read_text())


def _scenario(name: str = "instances/rax-1day.yaml") -> dict:
    """A shipped scenario with its model paths made absolute (so it works from tmp_path)."""
    data = _load(name)
    for sc in data["spacecraft"]:
        sc["model"] = str((ROOT / name).parent.joinpath(sc["model"]).resolve())
    return data


def _write(tmp_path: Path, data, name: str = "bad.yaml") -> Path:
    path = tmp_path / name
    if isinstance(data, (bytes, str)):
        path.write_bytes(data if isinstance(data, bytes) else data.encode())
    else:
        path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _run_bad(capsys, tmp_path, path: Path) -> str:
    """Validate one bad file: exit 2, nothing on stdout, exactly one line on stderr, nothing written."""
    before = sorted(p.name for p in tmp_path.iterdir())
    code = main(["validate", str(path)])
    out, err = capsys.readouterr()
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err and "pydantic" not in err and "http" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == before
    return lines[0]


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_files_validate(path, capsys):
    assert main(["validate", str(path)]) == 0
    out, err = capsys.readouterr()
    assert out.strip() == f"{path}: ok ({'scenario' if path.parent.name == 'instances' else 'model'})"
    assert err == ""


def test_all_shipped_files_at_once(capsys):
    names = {p.name for p in SHIPPED}
    # these must ship (rax-1day-fdr4 is the f_dr = 4 variant of seed 002 Fig. 5)
    assert {"rax-1day.yaml", "rax-1day-fdr4.yaml", "swarmex-sci.yaml", "cirbe.yaml",
            "rax.yaml", "swarm-ex.yaml"} <= names
    assert main(["validate", *map(str, SHIPPED)]) == 0
    out, _ = capsys.readouterr()
    assert len(out.strip().splitlines()) == len(SHIPPED)


# --------------------------------------------------------------------------- one line each
def _model_mutations():
    def missing(m):
        del m["battery"]["capacity_wh"]
        return "battery.capacity_wh", "missing"

    def typo(m):
        m["battery"]["capacity_whh"] = m["battery"].pop("capacity_wh")
        return "battery.capacity_whh", "the required field 'capacity_wh'"

    def zero_capacity(m):
        m["battery"]["capacity_wh"] = 0
        return "battery.capacity_wh", "got 0"

    def negative_capacity(m):
        m["battery"]["capacity_wh"] = -5.0
        return "battery.capacity_wh", "got -5.0"

    def min_soc_above_one(m):
        m["battery"]["min_soc"] = 1.5
        return "battery.min_soc", "got 1.5"

    def min_soc_above_initial(m):
        m["battery"]["min_soc"] = 0.9
        m["battery"]["initial_soc"] = 0.5
        return "battery.min_soc", "initial_soc"

    def soc_above_one(m):
        m["battery"]["initial_soc"] = 1.2
        return "battery.initial_soc", "got 1.2"

    def efficiency_zero(m):
        m["battery"]["charge_efficiency"] = 0
        return "battery.charge_efficiency", "got 0"

    def unknown_component(m):
        m["modes"][0]["components"][2] = "GNC Procesor"
        return "modes[FPX1].components[2]", "'GNC Procesor'"

    def unknown_mode(m):
        m["timelines"][0]["segments"][0]["mode"] = "FPX9"
        return "timelines[SCI Orbit w/ X-Band (GS dayside)].segments[0].mode", "'FPX9'"

    def unknown_transmitter(m):
        m["radios"][1]["transmitter"] = "X Band Radio"
        return "radios[xband].transmitter", "'X Band Radio'"

    def duplicate_component(m):
        m["components"].append(copy.deepcopy(m["components"][0]))
        return "components[EPS Board]", "unique component names"

    def duplicate_mode(m):
        m["modes"].append(copy.deepcopy(m["modes"][3]))
        return "modes[SP1]", "unique mode names"

    def duplicate_panel(m):
        m["solar_array"]["panels"][1]["name"] = "wing-1"
        return "solar_array.panels[wing-1]", "unique panel names"

    def duty_sum(m):
        m["timelines"][0]["segments"][0]["duty_pct"] = 25
        return "timelines[SCI Orbit w/ X-Band (GS dayside)].segments", "sum 101"

    def wrong_type(m):
        m["components"][0]["power_w"] = "a lot"
        return "components[EPS Board].power_w", "expected a number"

    def zero_vector(m):
        m["solar_array"]["panels"][0]["normal_body"] = [0, 0, 0]
        return "solar_array.panels[wing-1].normal_body", "non-zero vector"

    def bad_attitude(m):
        m["modes"][0]["attitude"] = "psi_cone"
        return "modes[FPX1].attitude", "'psi-cone'"

    def cone_angle(m):
        m["modes"][0]["attitude_options"] = {"psi_deg": 120}
        return "modes[FPX1].attitude_options.psi_deg", "[0, 90] deg"

    def tracking_axis(m):
        m["modes"][18]["attitude_options"] = {"axis": "uhf"}  # GS XCM: the UHF antenna has no boresight
        return "modes[GS XCM].attitude_options.axis", "'uhf'"

    def segment_attitude(m):
        m["timelines"][4]["segments"][0]["attitude"] = "phi_cone"
        return "timelines[OGNC Orbit w/ X-Band].segments[0].attitude", "'phi-cone'"

    def panel_cells_and_area(m):
        m["solar_array"]["panels"][0]["area_m2"] = 0.01
        return "solar_array.panels[wing-1]", "exactly one of cells and area_m2"

    return [cone_angle, tracking_axis, segment_attitude, panel_cells_and_area, missing, typo, zero_capacity, negative_capacity, min_soc_above_one, min_soc_above_initial,
            soc_above_one, efficiency_zero, unknown_component, unknown_mode, unknown_transmitter,
            duplicate_component, duplicate_mode, duplicate_panel, duty_sum, wrong_type, zero_vector,
            bad_attitude]


@pytest.mark.parametrize("mutate", _model_mutations(), ids=lambda f: f.__name__)
def test_bad_model_gives_one_line(mutate, capsys, tmp_path):
    data = _load("models/swarm-ex.yaml")
    field, words = mutate(data)
    path = _write(tmp_path, data)
    line = _run_bad(capsys, tmp_path, path)
    assert line.startswith(f"{path}: {field}: "), line
    assert words in line, line


def _scenario_mutations():
    def missing(s):
        del s["duration_s"]
        return "duration_s", "missing"

    def typo(s):
        s["ground_stations"][0]["min_elevaton_deg"] = s["ground_stations"][0].pop("min_elevation_deg")
        return "ground_stations[ann-arbor].min_elevaton_deg", "the required field 'min_elevation_deg'"

    def wrong_type(s):
        s["duration_s"] = "one day"
        return "duration_s", "got 'one day'; expected a number"

    def mask_above_90(s):
        s["ground_stations"][0]["min_elevation_deg"] = 95
        return "ground_stations[ann-arbor].min_elevation_deg", "got 95"

    def mask_negative(s):
        s["ground_stations"][1]["min_elevation_deg"] = -1
        return "ground_stations[sri].min_elevation_deg", "got -1"

    def step_longer_than_horizon(s):
        s["step_s"] = 90000
        return "step_s", "got 90000"

    def horizon_zero(s):
        s["duration_s"] = 0
        return "duration_s", "got 0"

    def horizon_negative(s):
        s["duration_s"] = -3600
        return "duration_s", "got -3600"

    def tle_bad_checksum(s):
        l2 = ISS_TLE[1][:-1] + "4"
        s["spacecraft"][0]["orbit"] = {"tle": [ISS_TLE[0], l2]}
        return "spacecraft[RAX].orbit.tle[1]", "checksum 3"

    def tle_wrong_length(s):
        s["spacecraft"][0]["orbit"] = {"tle": [ISS_TLE[0][:40] + ISS_TLE[0][41:], ISS_TLE[1]]}
        return "spacecraft[RAX].orbit.tle[0]", "got '68 characters'"

    def tle_catalogue_mismatch(s):
        l2 = ISS_TLE[1][:2] + "25545" + ISS_TLE[1][7:68]
        from swarmsched.scenario.orbit_spec import tle_checksum
        s["spacecraft"][0]["orbit"] = {"tle": [ISS_TLE[0], l2 + str(tle_checksum(l2))]}
        return "spacecraft[RAX].orbit.tle[1]", "25544"

    def eccentricity_one(s):
        s["spacecraft"][0]["orbit"]["elements"]["eccentricity"] = 1.0
        return "spacecraft[RAX].orbit.elements.eccentricity", "got 1.0"

    def perigee_below_surface(s):
        s["spacecraft"][0]["orbit"]["elements"]["eccentricity"] = 0.2
        return "spacecraft[RAX].orbit.elements.semi_major_axis_km", "below the Earth's surface"

    def both_sma_and_altitude(s):
        s["spacecraft"][0]["orbit"]["elements"]["altitude_km"] = 675.0
        return "spacecraft[RAX].orbit.elements", "exactly one of semi_major_axis_km and altitude_km"

    def two_orbit_kinds(s):
        s["spacecraft"][0]["orbit"]["tle"] = list(ISS_TLE)
        return "spacecraft[RAX].orbit", "exactly one of tle, omm, elements"

    def omm_missing_field(s):
        s["spacecraft"][0]["orbit"] = {"omm": {"EPOCH": "2014-01-20T22:23:04Z", "MEAN_MOTION": 15.5,
                                               "ECCENTRICITY": 0.0003572, "INCLINATION": 51.6498,
                                               "RA_OF_ASC_NODE": 109.4756, "ARG_OF_PERICENTER": 55.9686}}
        return "spacecraft[RAX].orbit.omm.MEAN_ANOMALY", "missing"

    def unknown_station_radio(s):
        s["ground_stations"][0]["radios"] = ["vhf"]
        s["ground_stations"][0]["fixed_rate_bps"] = {}
        return "ground_stations[ann-arbor].radios[0]", "'vhf'"

    def fixed_rate_for_unlisted_radio(s):
        s["ground_stations"][0]["fixed_rate_bps"] = {"sband": 115200}
        return "ground_stations[ann-arbor].fixed_rate_bps.sband", "this station's radios"

    def unknown_override_radio(s):
        s["spacecraft"][0]["radio_overrides"] = {"xband": {"f_dr": 4}}
        return "spacecraft[RAX].radio_overrides.xband", "a radio of model RAX"

    def duplicate_station(s):
        s["ground_stations"][1]["name"] = "ann-arbor"
        return "ground_stations[ann-arbor]", "unique ground station names"

    def duplicate_target(s):
        s["targets"].append(copy.deepcopy(s["targets"][0]))
        return "targets[poker-flat-isr]", "unique target names"

    def duplicate_spacecraft(s):
        s["spacecraft"].append(copy.deepcopy(s["spacecraft"][0]))
        return "spacecraft[RAX]", "unique spacecraft names"

    def model_path_missing(s):
        s["spacecraft"][0]["model"] = "nowhere/rax.yaml"
        return "spacecraft[RAX].model", "'nowhere/rax.yaml'"

    def model_not_a_path(s):
        s["spacecraft"][0]["model"] = 5
        return "spacecraft[RAX].model", "got 5; expected the path of a model file"

    def latitude_range(s):
        s["targets"][0]["lat_deg"] = 95
        return "targets[poker-flat-isr].lat_deg", "got 95"

    def initial_soc_below_floor(s):
        s["spacecraft"][0]["initial_soc"] = 0.5
        return "spacecraft[RAX].initial_soc", "min_soc"

    def naive_start(s):
        s["start_utc"] = "2009-05-28T00:00:00"
        return "start_utc", "UTC time with its zone"

    return [missing, typo, wrong_type, mask_above_90, mask_negative, step_longer_than_horizon, horizon_zero,
            horizon_negative, tle_bad_checksum, tle_wrong_length, tle_catalogue_mismatch, eccentricity_one,
            perigee_below_surface, both_sma_and_altitude, two_orbit_kinds, omm_missing_field,
            unknown_station_radio, fixed_rate_for_unlisted_radio, unknown_override_radio, duplicate_station,
            duplicate_target, duplicate_spacecraft, model_path_missing, model_not_a_path, latitude_range, initial_soc_below_floor,
            naive_start]


@pytest.mark.parametrize("mutate", _scenario_mutations(), ids=lambda f: f.__name__)
def test_bad_scenario_gives_one_line(mutate, capsys, tmp_path):
    data = _scenario()
    field, words = mutate(data)
    path = _write(tmp_path, data)
    line = _run_bad(capsys, tmp_path, path)
    assert line.startswith(f"{path}: {field}: "), line
    assert words in line, line


def test_good_tle_scenario_validates(capsys, tmp_path):
    data = _scenario()
    data["spacecraft"][0]["orbit"] = {"tle": list(ISS_TLE)}
    data["start_utc"] = "2014-01-21T00:00:00Z"     # the day after the TLE's epoch (a fresh element set)
    path = _write(tmp_path, data)
    assert main(["validate", str(path)]) == 0, capsys.readouterr().err


def test_bad_model_reported_under_the_model_file(capsys, tmp_path):
    model = _load("models/rax.yaml")
    model["battery"]["capacity_wh"] = -1
    model_path = _write(tmp_path, model, "rax.yaml")
    scenario = _scenario()
    scenario["spacecraft"][0]["model"] = "rax.yaml"  # relative to the scenario file
    path = _write(tmp_path, scenario, "scenario.yaml")
    line = _run_bad(capsys, tmp_path, path)
    assert line.startswith(f"{model_path}: battery.capacity_wh: got -1"), line


@pytest.mark.parametrize("text, words", [
    ("", "file is empty"),
    ("   \n# only a comment\n", "file is empty"),
    ("name: [unclosed\nsteps: 3\n", "not valid YAML"),
    ("\tname: x\n", "not valid YAML"),
    (b"\x00\xff\xfe binary", "not UTF-8"),
    ("just a sentence, not a mapping\n", "a YAML mapping"),
    ("name: a\nname: b\n", "key given twice (lines 1 and 2)"),
])
def test_unreadable_files(text, words, capsys, tmp_path):
    path = _write(tmp_path, text)
    line = _run_bad(capsys, tmp_path, path)
    assert line.startswith(f"{path}: "), line
    assert words in line, line


def test_missing_file(capsys, tmp_path):
    path = tmp_path / "nope.yaml"
    line = _run_bad(capsys, tmp_path, path)
    assert line == f"{path}: file does not exist"


def test_every_problem_is_reported(capsys, tmp_path):
    data = _load("models/rax.yaml")
    data["battery"]["capacity_wh"] = -1
    data["battery"]["min_soc"] = 2
    data["radios"][0]["rates_bps"] = "fast"
    path = _write(tmp_path, data)
    assert main(["validate", str(path)]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    fields = sorted(line.split(": ")[1] for line in err.strip().splitlines())
    assert fields == ["battery.capacity_wh", "battery.min_soc", "radios[uhf].rates_bps"]


def test_ok_and_bad_files_together(capsys, tmp_path):
    bad = _write(tmp_path, "")
    good = ROOT / "models" / "rax.yaml"
    assert main(["validate", str(good), str(bad)]) == 2
    out, err = capsys.readouterr()
    assert out.strip() == f"{good}: ok (model)"
    assert err.strip() == f"{bad}: file is empty; expected a YAML mapping"


def test_schema_command(capsys):
    assert main(["schema"]) == 0
    schemas = json.loads(capsys.readouterr().out)
    assert set(schemas) == {"scenario", "model"}
    assert schemas["scenario"]["additionalProperties"] is False
    assert {"start_utc", "duration_s", "step_s", "spacecraft"} <= set(schemas["scenario"]["required"])
    assert "battery" in schemas["model"]["properties"]
    assert main(["schema", "--kind", "model"]) == 0
    model_only = json.loads(capsys.readouterr().out)
    assert model_only["title"] == "SpacecraftModel"


def test_schema_bad_kind(capsys):
    assert main(["schema", "--kind", "satellite"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and "Traceback" not in err


def test_scenario_and_model_problems_in_one_run(capsys, tmp_path):
    """A scenario that fails its own schema still gets its model files checked."""
    model = _load("models/rax.yaml")
    model["battery"]["capacity_wh"] = 0
    model_path = _write(tmp_path, model, "rax.yaml")
    scenario = _scenario()
    scenario["spacecraft"][0]["model"] = "rax.yaml"
    scenario["step_s"] = "fast"
    path = _write(tmp_path, scenario, "scenario.yaml")
    assert main(["validate", str(path)]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.strip().splitlines() == [
        f"{path}: step_s: got 'fast'; expected a number",
        f"{model_path}: battery.capacity_wh: got 0; expected a number > 0.0",
    ]


def test_console_entry_no_traceback(tmp_path):
    """Through the real entry point: exit 2, one line, no traceback."""
    import subprocess
    import sys

    bad = _write(tmp_path, "spacecraft: [\n")
    run = subprocess.run([sys.executable, "-m", "swarmsched", "validate", str(bad)],
                         capture_output=True, text=True, cwd=ROOT, timeout=60)
    assert run.returncode == 2
    assert run.stdout == ""
    assert len(run.stderr.strip().splitlines()) == 1 and "Traceback" not in run.stderr
    assert run.stderr.startswith(f"{bad}: not valid YAML")


def test_validate_without_files(capsys):
    assert main(["validate"]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.strip() == "error: validate: FILE: missing; expected one or more YAML files"
