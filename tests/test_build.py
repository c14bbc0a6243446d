"""scenario + geometry + power -> ScheduleProblem (swarmsched.problem.build).

Numbers are checked against the model files (seed 002 Table 1 / Sec. IV-C), the
refined access windows of the geometry, a hand-written SMAD link budget, and hand
arithmetic on tiny inputs.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from swarmsched.constants import BOLTZMANN_J_K, SPEED_OF_LIGHT_M_S
from swarmsched.errors import InputError
from swarmsched.problem.build import build, pass_efficiency, processor_components, step_fractions
from swarmsched.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
RAX = ROOT / "instances" / "rax-1day.yaml"
RAX4 = ROOT / "instances" / "rax-1day-fdr4.yaml"
SWX = ROOT / "instances" / "swarmex-sci.yaml"


@pytest.fixture(scope="module")
def rax(rax_day):
    return rax_day


def test_step_fractions_hand_solved():
    # steps of 60 s: [0,60) [60,120) [120,180) [180,240); window 30 s .. 150 s
    f = step_fractions(np.arange(4) * 60.0, 60.0, [(30.0, 150.0)])
    np.testing.assert_allclose(f, [0.5, 1.0, 0.5, 0.0], atol=1e-12)
    # two windows in one step add up; a window past the end is clipped
    f = step_fractions(np.arange(2) * 10.0, 10.0, [(1.0, 3.0), (6.0, 7.0), (15.0, 40.0)])
    np.testing.assert_allclose(f, [0.3, 0.5], atol=1e-12)


def test_pass_efficiency_seed002_endpoints():
    # seed 002 Sec. V-B-4: ~80 % at 10 deg culmination, 97 % at 90 deg, linear between
    np.testing.assert_allclose(pass_efficiency([5.0, 10.0, 50.0, 90.0]), [0.80, 0.80, 0.885, 0.97])


def test_rax_loads_rates_and_processing(rax):
    p = rax.problem
    m = {n: i for i, n in enumerate(p.mode_names)}
    # seed 002 Table 1: P_op 3.47 W, P_dl 3.2 W; the 2.5 W processor is drawn per bit, not in the mode
    assert processor_components(rax.scenario.spacecraft[0].model) == ["Processor"]
    np.testing.assert_allclose(p.load_w[0, [m["nominal"], m["process"], m["downlink-uhf"], m["downlink-sband"]]],
                               [3.47, 3.47, 6.67, 6.67], atol=1e-12)
    np.testing.assert_allclose(p.processing_j_per_bit, [2.5 / 11100], rtol=1e-12)   # K_pr of Eq. 15
    np.testing.assert_allclose(p.tx_power_w, [[3.2, 3.2]])
    k = {n: i for i, n in enumerate(p.radio_names)}
    g = {n: i for i, n in enumerate(p.station_names)}
    # alpha = r / P_dl (seed 002 Sec. V-A), only for the radio the station lists
    assert np.all(p.alpha_bpj[0, :, g["ann-arbor"], k["uhf"]] == 9600 / 3.2)
    assert np.all(p.alpha_bpj[0, :, g["sri"], k["sband"]] == 115200 / 3.2)
    assert np.all(p.alpha_bpj[0, :, g["ann-arbor"], k["sband"]] == 0)
    assert np.all(p.alpha_bpj[0, :, g["sri"], k["uhf"]] == 0)
    # battery: 117.22 kJ, floor 94 kJ (seed 002 Table 1, Sec. IV-C), full at the start
    np.testing.assert_allclose(p.battery_capacity_j, [32.561 * 3600], rtol=1e-12)
    np.testing.assert_allclose(p.battery_min_j, [0.80191 * 32.561 * 3600], rtol=1e-12)
    np.testing.assert_allclose(p.battery_initial_j, p.battery_capacity_j)
    np.testing.assert_allclose([p.charge_efficiency[0], p.discharge_efficiency[0]], [0.8, 0.8])


def test_visibility_is_the_refined_window_time(rax):
    p, geo = rax.problem, rax.geometry
    # every second of every refined window lands in the steps (the horizon is 1440 whole steps)
    for g, st in enumerate(p.station_names):
        total = sum(w.duration_s for w in geo.windows if w.station == st)
        # AOS/LOS are datetimes (1 us resolution): at most 1 us per end per window
        n = sum(1 for w in geo.windows if w.station == st)
        assert p.visible[0, :, g].sum() * p.step_s == pytest.approx(total, abs=2e-6 * n)
    # partial steps at AOS and LOS, not just samples
    assert np.any((p.visible > 0) & (p.visible < 1))


def test_collection_only_in_the_zone(rax):
    p, geo = rax.problem, rax.geometry
    zone_s = sum(tp.duration_s for tp in geo.target_passes)
    # 32 Mbit/s (seed 002 Table 1) times the refined time in the 1200 km zone
    assert p.collect_bps.sum() * p.step_s == pytest.approx(32e6 * zone_s, rel=1e-9)
    assert p.collect_bps.max() == pytest.approx(32e6)


def test_fdr4_instance_equals_fdr_option(rax):
    four = build(load_scenario(RAX4)).problem
    opt = build(load_scenario(RAX), f_dr=4.0).problem
    for name in ("load_w", "tx_power_w", "alpha_bpj", "max_rate_bps"):
        np.testing.assert_array_equal(getattr(four, name), getattr(opt, name))
    assert four.rates_bps == opt.rates_bps == [[38400.0], [460800.0]]
    # f_dr scales rate and power together: alpha unchanged, transmit modes + 3 x 3.2 W
    np.testing.assert_array_equal(four.alpha_bpj, rax.problem.alpha_bpj)
    np.testing.assert_allclose(four.load_w - rax.problem.load_w, 3 * 3.2 * rax.problem.mode_radio.any(axis=2))
    # the option replaces the scenario's factor (it does not multiply it)
    again = build(load_scenario(RAX4), f_dr=4.0).problem
    np.testing.assert_array_equal(again.tx_power_w, four.tx_power_w)


def test_link_budget_alpha_matches_smad_by_hand():
    bp = build(load_scenario(SWX), horizon_s=6 * 3600)
    p, geo, sc = bp.problem, bp.geometry, bp.scenario
    model, st = sc.spacecraft[0].model, sc.ground_stations[0]
    k = p.radio_names.index("xband")
    r = model.radio_by_name("xband")
    t = int(np.argmax(p.visible[0, :, 0]))
    d_m = geo.range_km[0, t, 0] * 1e3
    # Eb/N0 = P Gt Gr / (L_line L_fs k T r): r per watt of RF at the required Eb/N0
    ls = (4 * np.pi * d_m * r.frequency_hz / SPEED_OF_LIGHT_M_S) ** 2
    gain = 10 ** ((r.antenna_gain_dbi + st.rx_gain_for("xband") - r.line_loss_db - r.required_ebn0_db) / 10)
    alpha_rf = gain / (ls * BOLTZMANN_J_K * st.noise_temperature_for("xband"))
    expected = alpha_rf * r.rf_power_w / 15.75            # per joule of the 15.75 W DC draw
    assert p.alpha_bpj[0, t, 0, k] == pytest.approx(expected, rel=1e-9)
    assert p.max_rate_bps[0, t, 0, k] == 12.5e6
    # in-situ science without a processing stage: collected bits go straight to the downlink
    # buffer (see build docstring); FIPEX modes measure 2 kbit/s on the dayside only
    assert p.collect_to_downlink[0] and p.processing_bps[0] == 0.0 and p.raw_initial_bits[0] == 0.0
    fpx = p.mode_names.index("FPX1")
    sunlit = geo.sunlit_fraction[0, :p.n_steps]
    assert p.collect_stm_bps[0, :, fpx] == pytest.approx(2000.0 * sunlit)


def test_bad_options_raise_input_error():
    sc = load_scenario(RAX)
    with pytest.raises(InputError):
        build(sc, f_dr=0.0)
    with pytest.raises(InputError):
        build(sc, step_s=0.0)
    with pytest.raises(InputError):
        build(sc, horizon_s=600.0, step_s=601.0)
