"""Loader API and the numbers the shipped files take from the papers (seed 000, seed 002)."""
from __future__ import annotations

import math
from datetime import datetime, timezone
from pathlib import Path

import pytest

from swarmsched.errors import InputError
from swarmsched.scenario import SpacecraftModel, load_model, load_scenario

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def swarmex() -> SpacecraftModel:
    return load_model(ROOT / "models/swarm-ex.yaml")


@pytest.fixture(scope="module")
def rax_day():
    return load_scenario(ROOT / "instances/rax-1day.yaml")


def test_load_scenario_objects(rax_day):
    s = rax_day
    assert s.path == str(ROOT / "instances/rax-1day.yaml")
    assert s.start_utc == datetime(2009, 5, 28, tzinfo=timezone.utc)  # seed 002 Table 1, t_o
    assert s.start_utc.tzinfo is not None
    assert s.duration_s == 86400 and s.step_s == 60
    sc = s.spacecraft[0]
    assert isinstance(sc.model, SpacecraftModel)
    assert sc.model_path == "../models/rax.yaml"
    assert sc.model.path.endswith("models/rax.yaml")
    assert sc.soc0 == 1.0
    # seed 002 Sec. IV-C / Fig. 4 stations and fixed rates
    aa, sri = s.station_by_name("ann-arbor"), s.station_by_name("sri")
    assert (aa.lat_deg, aa.lon_deg, aa.min_elevation_deg) == (42.17, -83.45, 10)
    assert (sri.lat_deg, sri.lon_deg) == (37.25, -122.9)
    assert aa.fixed_rate_bps == {"uhf": 9600} and sri.fixed_rate_bps == {"sband": 115200}
    # 2,400 km diameter experimental zone (seed 002 Sec. IV-C)
    assert 2 * s.target_by_name("poker-flat-isr").radius_km == 2400
    with pytest.raises(KeyError):
        s.station_by_name("boulder")


def test_rax_model_numbers(rax_day):
    m = rax_day.spacecraft[0].model
    # seed 002 Table 1: 117.22 kJ (printed "MJoules", a typo) and the 94 kJ floor (Sec. IV-C).
    # Tolerance 2 J: capacity_wh is written to 1 mWh (3.6 J) resolution.
    assert m.battery.capacity_wh * 3600 == pytest.approx(117220, abs=2)
    assert m.battery.min_soc * m.battery.capacity_wh * 3600 == pytest.approx(94000, abs=2)
    assert (m.battery.charge_efficiency, m.battery.discharge_efficiency) == (0.8, 0.8)
    # P_op, P_op + P_pr, P_op + P_dl (Table 1)
    assert m.mode_power_w("nominal") == pytest.approx(3.47, abs=1e-12)
    assert m.mode_power_w("process") == pytest.approx(3.47 + 2.5, abs=1e-12)
    assert m.mode_power_w("downlink-uhf") == pytest.approx(3.47 + 3.2, abs=1e-12)
    assert m.mode_radios("downlink-sband") == ["sband"]
    assert m.mode_by_name("collect").collects and m.mode_by_name("process").processes
    assert m.radio_by_name("uhf").max_rate_bps == 9600 and m.radio_by_name("sband").max_rate_bps == 115200
    assert (m.data.collection_rate_bps, m.data.processing_rate_bps) == (32e6, 11100)
    # eta_sol * S * P_sd on one face: 0.24 * 212.8 cm^2 * 1367 W/m^2 = 6.98 W (Eq. 5 at normal incidence)
    face = m.solar_array.panels[0]
    assert m.solar_array.cell_efficiency * face.area_m2 * m.solar_array.irradiance_w_m2 == pytest.approx(6.9815, abs=1e-3)


def test_fdr4_override_applies_only_to_that_scenario():
    s = load_scenario(ROOT / "instances/rax-1day-fdr4.yaml")
    m = s.spacecraft[0].model
    assert m.radio_by_name("uhf").f_dr == 4 and m.radio_by_name("sband").f_dr == 4
    assert load_model(ROOT / "models/rax.yaml").radio_by_name("uhf").f_dr == 1.0


# seed 000 Fig. 3: the components with a value in each mode column.
FIG3_FPX1 = {"EPS Board", "CDH Board", "GNC Processor", "GPS", "PROP Electronics + Sensors", "ADCS",
             "UHF Radio (RX)", "FIPEX", "Langmuir Probe", "FIPEX Sensor", "PROP Misc. Electronics"}
FIG3_FPX2 = FIG3_FPX1 | {"UHF Radio (TX)"}
FIG3_FPX3 = FIG3_FPX2 | {"X-Band Radio"}
# seed 000 Fig. 4: the 21 mode names.
FIG4_MODES = {"FPX1", "FPX2", "FPX3", "SP1", "SP2", "SP3", "SP4", "SP5", "GS OPS", "PROP OPS", "SAFE", "PHX",
              "UHF CM1", "UHF CM2", "UHF CM3", "ADCS CM1", "ADCS CM2", "ADCS CM3", "GS XCM", "GS PROP CM",
              "PROP CM"}


def test_swarmex_modes_and_timelines(swarmex):
    m = swarmex
    assert {x.name for x in m.modes} == FIG4_MODES
    assert set(m.mode_by_name("FPX1").components) == FIG3_FPX1
    assert set(m.mode_by_name("FPX2").components) == FIG3_FPX2
    assert set(m.mode_by_name("FPX3").components) == FIG3_FPX3
    # Fig. 3 totals.  Tolerance 0.015 W: each of the 11-13 entries is printed rounded to 0.01 W,
    # and the printed totals (from unrounded values) are 0.01 W above the sums of printed entries.
    for mode, total in (("FPX1", 25.51), ("FPX2", 40.49), ("FPX3", 56.24)):
        assert m.mode_power_w(mode) == pytest.approx(total, abs=0.015)
    assert set(m.mode_by_name("PHX").components) == {"EPS Board", "CDH Board", "UHF Radio (RX)"}  # footnote 2
    assert m.mode_by_name("PHX").attitude == "tumble" and m.mode_by_name("SAFE").attitude == "sun"
    assert m.mode_by_name("PROP OPS").attitude == "ram"
    # Sec. V-N: FPX1 psi = 30 deg, SP1 lambda = 45 deg, in the improved SCI profile (Sec. V-G)
    assert m.mode_by_name("FPX1").attitude == "sci" and m.mode_by_name("FPX1").attitude_options["psi_deg"] == 30
    assert m.mode_by_name("SP1").attitude == "sci" and m.mode_by_name("SP1").attitude_options["psi_deg"] == 45
    assert m.mode_radios("FPX3") == ["uhf", "xband"]
    assert sum("Fig. 4" in (t.source or "") for t in m.timelines) == 13   # plus pass-free variants
    for t in m.timelines:
        assert math.fsum(s.duty_pct for s in t.segments) == pytest.approx(100, abs=1e-9)
    fig17 = m.timeline_by_name("SCI Orbit w/ X-Band (GS dayside)")  # seed 000 Fig. 17
    assert [(s.mode, s.duty_pct) for s in fig17.segments] == [("FPX1", 24), ("FPX3", 6), ("SP1", 64),
                                                              ("SP2", 5), ("PROP OPS", 1)]


def test_swarmex_array_and_frame(swarmex):
    sa = swarmex.solar_array
    # seed 000 Table 2: 7-7-6-7-7 co-planar on -Y, 1.18 W / 32.2 % cells
    assert sorted(p.cells for p in sa.panels) == [6, 7, 7, 7, 7]
    assert all(p.normal_body == [0, -1, 0] for p in sa.panels)
    assert (sa.cell_peak_power_w, sa.cell_efficiency) == (1.18, 0.322)
    ref = sa.reference
    assert (ref.cell_peak_power_w, ref.cell_efficiency, ref.wing_cells, ref.body_cells,
            ref.wing_panels, ref.body_panels) == (1.03, 0.28, 7, 7, 2, 1)
    bf = swarmex.body_frame
    assert (bf.instrument_axis, bf.array_normal, bf.gnss_axis) == ([0, 0, -1], [0, -1, 0], [0, -1, 0])
    assert swarmex.radio_by_name("xband").boresight_body == [0, 1, 0]


def test_swarmex_scenario_elements():
    s = load_scenario(ROOT / "instances/swarmex-sci.yaml")
    assert s.duration_s == 7 * 86400
    els = [sc.orbit.elements for sc in s.spacecraft]
    assert len(els) == 3
    for el in els:  # seed 000 Eq. 2
        assert (el.sma_km, el.eccentricity, el.inclination_deg, el.raan_deg, el.arg_perigee_deg) == \
            (6798.14, 0.001, 52.0, 45.0, 90.0)
    gap_km = 6798.14 * math.radians(els[1].mean_anomaly_deg - els[0].mean_anomaly_deg)
    assert gap_km > 10  # SCI experiments: separation well above the ~10 km OGNC/SCI partition (Sec. III)
    assert s.spacecraft[0].model is s.spacecraft[1].model  # one model file, loaded once
    boulder = s.station_by_name("boulder")
    assert boulder.radios == ["uhf", "xband"] and boulder.rx_gain_for("xband") == 45.0


def test_cirbe_budget_consistent_with_table10():
    s = load_scenario(ROOT / "instances/cirbe.yaml")
    m = s.spacecraft[0].model
    el = s.spacecraft[0].orbit.elements
    assert (el.inclination_deg, el.sma_km - 6378.135) == (97.0, pytest.approx(500.0))  # Sec. VIII
    t = m.timelines[0]
    avg_w = sum(m.mode_power_w(seg.mode) * seg.duty_pct / 100 for seg in t.segments)
    # Table 10: 25.6 W over 53 sunlit min of 94 balances the orbit: 14.43 W.  0.05 W: our
    # assumed component powers are given to 0.1 W.
    assert avg_w == pytest.approx(25.6 * 53 / 94, abs=0.05)
    cells = sum(p.cells for p in m.solar_array.panels)
    assert cells * m.solar_array.cell_peak_power_w == pytest.approx(28.4, abs=0.01)  # Sec. VIII


def test_load_errors_carry_every_problem(tmp_path):
    bad = tmp_path / "m.yaml"
    bad.write_text((ROOT / "models/rax.yaml").read_text().replace("capacity_wh: 32.561", "capacity_wh: -3")
                   .replace("min_soc: 0.80191", "min_soc: 7"))
    with pytest.raises(InputError) as info:
        load_model(bad)
    assert len(info.value.problems) == 2
    assert "\n" not in str(info.value) and str(info.value).startswith(f"{bad}: battery.")


def test_nested_duplicate_key_has_lines(tmp_path):
    text = (ROOT / "models/rax.yaml").read_text().replace("  min_soc: 0.80191", "  min_soc: 0.80191\n  min_soc: 0.5")
    bad = tmp_path / "m.yaml"
    bad.write_text(text)
    with pytest.raises(InputError) as info:
        load_model(bad)
    line = str(info.value)
    assert "min_soc" in line and "key given twice" in line


@pytest.mark.parametrize("name", ["swarm-ex", "rax", "cirbe"])
def test_every_model_item_names_its_source(name):
    """Every number says where it came from: items and blocks carry `source:`."""
    m = load_model(ROOT / f"models/{name}.yaml")
    items = [*m.components, *m.modes, *m.timelines, *m.radios, *m.solar_array.panels]
    blocks = [m.body_frame, m.solar_array, m.battery, m.data]
    missing = [getattr(x, "name", type(x).__name__) for x in items + blocks if not x.source]
    assert missing == []
    assert m.source
