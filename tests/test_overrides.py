"""Overrides by dotted path on scenario and model YAML (swarmsched.uncertainty.overrides).

Every expected value is the number written in the override (or in the fixture
file), read back through the scenario loader: the test checks that the value
reaches the right spacecraft, station or key and nowhere else.
"""
from __future__ import annotations

import tempfile
from pathlib import Path

import pytest

from swarmsched.errors import InputError
from swarmsched.uncertainty.overrides import (apply_overrides, format_overrides, load_overridden,
                                              parse_value, read_docs, validate_docs)

MODEL = """\
name: tiny
source: "test fixture"
components:
  - {name: OBC, power_w: 1.0}
  - {name: UHF Radio, power_w: 4.0, radio: uhf}
modes:
  - {name: idle, components: [OBC], attitude: sun}
  - {name: tx, components: [OBC, UHF Radio], attitude: nadir}
body_frame: {instrument_axis: [0, 0, -1], array_normal: [0, -1, 0]}
solar_array:
  cell_peak_power_w: 1.0
  cell_efficiency: 0.3
  panels: [{name: body, normal_body: [0, -1, 0], cells: 6}]
battery: {capacity_wh: 40.0, min_soc: 0.2, degradation_per_year: 0.1}
radios:
  - {name: uhf, frequency_hz: 4.37e8, transmitter: UHF Radio, rates_bps: [9600]}
"""

SCENARIO = """\
name: two
start_utc: "2009-05-28T00:00:00Z"
duration_s: 3600
step_s: 60
spacecraft:
  - name: A
    model: ../models/tiny.yaml
    orbit:
      elements: {epoch_utc: "2009-05-28T00:00:00Z", altitude_km: 650, eccentricity: 0.01,
                 inclination_deg: 72, raan_deg: 100, arg_perigee_deg: 0, mean_anomaly_deg: 0}
  - name: B
    model: ../models/tiny.yaml
    radio_overrides: {uhf: {f_dr: 3}}
    orbit:
      elements: {epoch_utc: "2009-05-28T00:00:00Z", altitude_km: 650, eccentricity: 0.01,
                 inclination_deg: 72, raan_deg: 100, arg_perigee_deg: 0, mean_anomaly_deg: 180}
ground_stations:
  - {name: ann-arbor, lat_deg: 42.17, lon_deg: -83.45, altitude_m: 280, min_elevation_deg: 10,
     radios: [uhf], fixed_rate_bps: {uhf: 9600}}
  - {name: wallops, lat_deg: 37.94, lon_deg: -75.46, min_elevation_deg: 5, radios: [uhf],
     fixed_rate_bps: {uhf: 4800}}
"""


def write_fixture(root: Path) -> Path:
    """Two spacecraft sharing one model file, two stations; returns the scenario path."""
    (root / "models").mkdir(parents=True, exist_ok=True)
    (root / "instances").mkdir(parents=True, exist_ok=True)
    (root / "models" / "tiny.yaml").write_text(MODEL)
    path = root / "instances" / "two.yaml"
    path.write_text(SCENARIO)
    return path


@pytest.fixture
def instance(tmp_path):
    return write_fixture(tmp_path)


def _load(instance, overrides):
    docs = apply_overrides(read_docs(instance), overrides)
    with tempfile.TemporaryDirectory() as tmp:
        _, scenario = load_overridden(docs, tmp, format_overrides(overrides))
    return scenario


def test_scenario_key(instance):
    sc = _load(instance, {"duration_s": 7200})
    assert sc.duration_s == 7200.0
    assert sc.step_s == 60.0


def test_list_item_by_name(instance):
    sc = _load(instance, {"ground_stations.ann-arbor.min_elevation_deg": 25})
    assert sc.station_by_name("ann-arbor").min_elevation_deg == 25.0
    assert sc.station_by_name("wallops").min_elevation_deg == 5.0  # the other station untouched


def test_spacecraft_model_value_only_for_that_spacecraft(instance):
    # A and B share models/tiny.yaml; an override through spacecraft.A must not reach B.
    sc = _load(instance, {"spacecraft.A.battery.capacity_wh": 55})
    assert sc.spacecraft_by_name("A").model.battery.capacity_wh == 55.0
    assert sc.spacecraft_by_name("B").model.battery.capacity_wh == 40.0
    sc = _load(instance, {"spacecraft.B.model.battery.min_soc": 0.3})  # explicit .model. form
    assert sc.spacecraft_by_name("B").model.battery.min_soc == 0.3
    assert sc.spacecraft_by_name("A").model.battery.min_soc == 0.2


def test_optional_field_absent_from_file_can_be_set(instance):
    # f_dr is not written in tiny.yaml (schema default 1).
    sc = _load(instance, {"spacecraft.A.radios.uhf.f_dr": 2})
    assert sc.spacecraft_by_name("A").model.radio_by_name("uhf").f_dr == 2.0


def test_override_follows_a_shadowing_radio_override(instance):
    # B's scenario entry sets radio_overrides.uhf.f_dr = 3, which wins over the model;
    # sweeping the model's f_dr must change what B ends up with.
    sc = _load(instance, {"spacecraft.B.radios.uhf.f_dr": 0.5})
    assert sc.spacecraft_by_name("B").model.radio_by_name("uhf").f_dr == 0.5


def test_model_key_applies_to_every_spacecraft(instance):
    sc = _load(instance, {"battery.capacity_wh": 12.5, "radios.uhf.f_dr": 4})
    for name in ("A", "B"):
        model = sc.spacecraft_by_name(name).model
        assert model.battery.capacity_wh == 12.5
        assert model.radio_by_name("uhf").f_dr == 4.0


def test_scenario_entry_key(instance):
    sc = _load(instance, {"spacecraft.A.mission_year": 2})
    assert sc.spacecraft_by_name("A").mission_year == 2.0
    assert sc.spacecraft_by_name("B").mission_year == 0.0


def test_source_files_untouched(instance):
    before = (instance.read_text(), (instance.parent.parent / "models" / "tiny.yaml").read_text())
    _load(instance, {"battery.capacity_wh": 1.0, "duration_s": 60})
    after = (instance.read_text(), (instance.parent.parent / "models" / "tiny.yaml").read_text())
    assert before == after


@pytest.mark.parametrize("path, part, names", [
    ("spacecraft.C.battery.capacity_wh", "'C'", "at spacecraft: A, B"),
    ("spacecraft.A.radios.vhf.f_dr", "'vhf'", "at spacecraft.A.radios: uhf"),
    ("ground_stations.annarbor.min_elevation_deg", "'annarbor'", "ann-arbor, wallops"),
    ("battery.capacity", "'capacity'", "at battery: capacity_wh, min_soc"),
    ("bogus", "'bogus'", "scenario: name, start_utc"),
])
def test_unknown_path_one_line(instance, path, part, names):
    with pytest.raises(InputError) as info:
        apply_overrides(read_docs(instance), {path: 1})
    message = str(info.value)
    assert "\n" not in message
    assert f"override {path}" in message and f"got {part}" in message and names in message
    assert str(instance) in message


def test_bad_value_is_the_loaders_one_line_error(instance):
    docs = apply_overrides(read_docs(instance), {"battery.capacity_wh": -1})
    with pytest.raises(InputError) as info:
        validate_docs(docs, "battery.capacity_wh=-1")
    message = str(info.value)
    assert "\n" not in message
    # names the user's model file (not the temporary copy) and the override
    model = instance.parent.parent / "models" / "tiny.yaml"
    assert message.startswith(f"{model} (battery.capacity_wh=-1): battery.capacity_wh: got -1")


def test_parse_value():
    assert parse_value("3") == 3 and isinstance(parse_value("3"), int)
    assert parse_value("0.5") == 0.5 and parse_value("1e3") == 1000.0
    assert parse_value("true") is True and parse_value("null") is None
    assert parse_value("cylindrical") == "cylindrical"


RAX = Path(__file__).resolve().parent.parent / "instances" / "rax-1day.yaml"


@pytest.mark.skipif(not RAX.exists(), reason="instances/rax-1day.yaml not present")
def test_override_paths_on_rax():
    # One dotted path of each kind (radio of a named spacecraft, model block, named station,
    # scenario field) on the real RAX scenario; values read back through the loader.
    overrides = {"spacecraft.RAX.radios.uhf.f_dr": 4, "battery.capacity_wh": 50,
                 "ground_stations.ann-arbor.min_elevation_deg": 20, "duration_s": 43200}
    sc = _load(RAX, overrides)
    rax = sc.spacecraft_by_name("RAX").model
    assert rax.radio_by_name("uhf").f_dr == 4.0
    assert rax.battery.capacity_wh == 50.0
    assert sc.station_by_name("ann-arbor").min_elevation_deg == 20.0
    assert sc.duration_s == 43200.0
    assert sc.station_by_name("sri").min_elevation_deg == 10.0  # as in the file
