"""Solar array model: cosine law, factors, Eq. 4 (seed 000 Table 2), model-file construction."""
from pathlib import Path

import numpy as np
import pytest

from swarmsched.errors import InputError
from swarmsched.power.solar import (SolarArray, array_power_w, eq4_peak_w, make_panel,
                                    solar_array_from_model, tumble_power_w)

ROOT = Path(__file__).resolve().parents[1]


def test_cosine_law_one_sided_and_illumination():
    arr = SolarArray((make_panel("a", [0, -1, 0], 10.0), make_panel("b", [1, 0, 0], 4.0)))
    th = np.radians([0.0, 60.0, 90.0, 120.0])
    sun = np.stack([np.zeros(4), -np.cos(th), np.sin(th)], axis=1)    # in the y-z plane from -Y
    p = array_power_w(arr, sun, np.ones(4))
    assert np.allclose(p, [10.0, 5.0, 0.0, 0.0], atol=1e-12)          # back side gives nothing
    s2 = np.array([[np.sqrt(0.5), -np.sqrt(0.5), 0.0]])
    assert np.allclose(array_power_w(arr, s2, np.array([0.5])), 0.5 * 14 * np.sqrt(0.5))


def test_peak_of_non_coplanar_array():
    # Two perpendicular panels 3 W and 4 W: best direction is along (3, 4)/5 -> 3*0.6 + 4*0.8 = 5 W.
    arr = SolarArray((make_panel("x", [1, 0, 0], 3.0), make_panel("y", [0, 1, 0], 4.0)))
    assert arr.peak_w == pytest.approx(5.0, abs=1e-12)


def test_peak_of_four_sided_box():
    # Four faces of 1 W around z: the best direction is between two faces, 2 cos 45 deg = sqrt 2 W.
    arr = SolarArray(tuple(make_panel(f"f{i}", v, 1.0) for i, v in
                           enumerate([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0]])))
    assert arr.peak_w == pytest.approx(np.sqrt(2.0), abs=1e-12)


def test_factors_temperature_and_degradation():
    spec = {"name": "t", "solar_array": {
        "cell_peak_power_w": 1.0, "cell_efficiency": 0.3, "temperature_coefficient_per_c": -0.002,
        "reference_temperature_c": 28.0, "cell_temperature_c": 78.0, "degradation_per_year": 0.1,
        "panels": [{"name": "p", "normal_body": [0, 0, 1], "cells": 10}]}}
    bol = solar_array_from_model(spec)
    assert bol.peak_w == pytest.approx(10 * (1 - 0.002 * 50))           # 9.0 W
    eol = solar_array_from_model(spec, eol=True, year=2)
    assert eol.peak_w == pytest.approx(9.0 * 0.9 ** 2)


def test_area_model_is_eta_area_irradiance():
    # RAX-style (seed 002 App. A): P = eta x S x P_sd.
    spec = {"solar_array": {"cell_efficiency": 0.25, "irradiance_w_m2": 1367.0,
                            "panels": [{"name": "p", "normal_body": [0, 0, 1], "area_m2": 0.02}]}}
    assert solar_array_from_model(spec).peak_w == pytest.approx(0.25 * 0.02 * 1367.0)


def test_eq4_literal_from_table2():
    # Seed 000 Table 2 by hand: (1.18/1.03)(0.322/0.28)[(7/7)(4/2)(7 x 2 x 1.03) + (6/7)(1/1)(7 x 1.03)]
    # = 1.15 x 1.18 x 34 = 46.138 W.
    assert eq4_peak_w(1.18, 0.322, 7, 4, 6, 1, 1.03, 0.28, 7, 2, 7, 1) == pytest.approx(46.138, abs=1e-9)


def test_swarmex_model_file_uses_eq4_scaling():
    from swarmsched.scenario import load_model

    model = load_model(ROOT / "models" / "swarm-ex.yaml")
    arr = solar_array_from_model(model)
    assert arr.peak_w == pytest.approx(46.138, abs=1e-6)                # 34 cells x 1.18 W x 0.322/0.28
    assert tumble_power_w(arr, np.ones(1))[0] == pytest.approx(46.138 / 4)
    d = model.solar_array.degradation_per_year
    assert solar_array_from_model(model, eol=True, year=3).peak_w == pytest.approx(46.138 * (1 - d) ** 3)


def test_zero_normal_rejected_on_one_line():
    with pytest.raises(InputError) as err:
        solar_array_from_model({"name": "m", "solar_array": {"cell_peak_power_w": 1.0, "cell_efficiency": 0.3,
                                                            "panels": [{"name": "p", "normal_body": [0, 0, 0], "cells": 3}]}})
    assert "normal_body" in str(err.value) and "\n" not in str(err.value)
