"""Mode loads against seed 000 Fig. 3."""
from pathlib import Path

import numpy as np
import pytest

from swarmsched.errors import InputError
from swarmsched.power.loads import mode_load_w, mode_loads, orbit_average_load_w
from swarmsched.scenario import load_model

MODELS = Path(__file__).resolve().parents[1] / "models"

# Seed 000 Fig. 3, typed in as the outside authority: component, voltage line [V], power [W],
# on in FPX1 / FPX2 / FPX3.  (Voltage cells are merged in the print; only the printed ones.)
FIG3 = [
    ("EPS Board", None, 0.34, 1, 1, 1),
    ("CDH Board", None, 1.43, 1, 1, 1),
    ("GNC Processor", 3.3, 1.56, 1, 1, 1),
    ("GPS", None, 2.03, 1, 1, 1),
    ("PROP Electronics + Sensors", None, 0.28, 1, 1, 1),
    ("ADCS", None, 5.45, 1, 1, 1),
    ("ADCS Peak Power", 12, 9.23, 0, 0, 0),
    ("UHF Radio (RX)", 12, 0.37, 1, 1, 1),
    ("UHF Radio (TX)", None, 14.98, 0, 1, 1),
    ("FIPEX", 24, 7.36, 1, 1, 1),
    ("Langmuir Probe", 15, 0.76, 1, 1, 1),
    ("FIPEX Sensor", 24, 5.89, 1, 1, 1),
    ("GlobalStar", None, 6.00, 0, 0, 0),
    ("X-Band Radio", None, 15.75, 0, 0, 1),
    ("PROP Misc. Electronics", 10.9, 0.03, 1, 1, 1),
    ("PROP Valves", None, 8.38, 0, 0, 0),
    ("Battery Heaters", None, 13.00, 0, 0, 0),
]
FIG3_TOTALS_W = {"FPX1": 25.51, "FPX2": 40.49, "FPX3": 56.24}


def _rounding_tol_w(n_terms: int) -> float:
    # Fig. 3 prints every component and every total rounded to 0.01 W (+-0.005 W each), so
    # a sum of n printed components may differ from the printed total by (n + 1) * 0.005 W.
    # (The printed components sum to 25.50 / 40.48 / 56.23: the sheet holds unrounded values.)
    return (n_terms + 1) * 0.005


def test_fig3_table_totals():
    power = np.array([row[2] for row in FIG3])
    on = np.array([[row[3 + k] for row in FIG3] for k in range(3)], dtype=bool)
    loads = mode_load_w(power, on)
    for k, mode in enumerate(FIG3_TOTALS_W):
        assert loads[k] == pytest.approx(FIG3_TOTALS_W[mode], abs=_rounding_tol_w(on[k].sum()))


def test_model_fpx_loads_match_fig3():
    model = load_model(MODELS / "swarm-ex.yaml")
    loads = mode_loads(model, contingency=0.0)
    for mode, total in FIG3_TOTALS_W.items():
        got = loads[mode]
        assert got.load_w == pytest.approx(total, abs=_rounding_tol_w(len(got.components)))
        # Same component set as Fig. 3, by name.
        k = list(FIG3_TOTALS_W).index(mode)
        assert set(got.components) == {row[0] for row in FIG3 if row[3 + k]}
        # Per-voltage-line loads add up to the total.
        assert sum(got.by_voltage_w.values()) == pytest.approx(got.load_w, abs=1e-12)
    # The differences are exact in the paper (40.49 - 25.51 = 14.98 UHF TX;
    # 56.24 - 40.49 = 15.75 X-band) and must be exact here: 1e-9 W is float round-off.
    assert loads["FPX2"].load_w - loads["FPX1"].load_w == pytest.approx(14.98, abs=1e-9)
    assert loads["FPX3"].load_w - loads["FPX2"].load_w == pytest.approx(15.75, abs=1e-9)
    # FPX1's 24 V line is FIPEX + FIPEX Sensor (Fig. 3): 7.36 + 5.89 W.
    assert loads["FPX1"].by_voltage_w["24 V"] == pytest.approx(13.25, abs=1e-9)
    assert loads["FPX1"].profile == "sci"   # the improved SCI profile the SCI timelines fly (seed 000 Sec. V-G)


def test_contingency_scales_every_line_and_rejects_negative():
    model = load_model(MODELS / "swarm-ex.yaml")
    base = mode_loads(model, contingency=0.0)
    more = mode_loads(model, contingency=0.1)
    for name in base:
        assert more[name].load_w == pytest.approx(1.1 * base[name].load_w, rel=1e-12)
        for line, w in base[name].by_voltage_w.items():
            assert more[name].by_voltage_w[line] == pytest.approx(1.1 * w, rel=1e-12)
    with pytest.raises(InputError, match="contingency.*-0.1"):
        mode_loads(model, contingency=-0.1)


def test_orbit_average_of_fig17_timeline():
    # Duty-weighted by hand: 0.24 FPX1 + 0.06 FPX3 + ...; checks the weights, not the loads.
    model = load_model(MODELS / "swarm-ex.yaml")
    loads = mode_loads(model, contingency=0.0)
    duty = {"FPX1": 24, "FPX3": 6, "SP1": 64, "SP2": 5, "PROP OPS": 1}
    by_hand = sum(loads[m].load_w * d for m, d in duty.items()) / 100
    assert orbit_average_load_w(loads, duty) == pytest.approx(by_hand, rel=1e-12)
