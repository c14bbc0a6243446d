"""CIRBE worst-case orbit (seed 000 Sec. VIII, Table 10)."""
import json
from pathlib import Path

import pytest

from swarmsched.cli import main
from swarmsched.power.battery import Battery
from swarmsched.power.worst_case import required_array_power_w, worst_case_orbit

MODELS = Path(__file__).resolve().parents[1] / "models"

# Seed 000 Table 10.
REQUIRED_W, AVAILABLE_W, MARGIN, WORST_SOC = 25.6, 28.4, 0.108, 0.8593


def test_required_power_formula_by_hand():
    # 10 W all orbit, 20 W in a 10 min pass, 100 min orbit, 30 min eclipse: energy
    # 10 x 90 + 20 x 10 = 1100 W min over 60 generating minutes = 18.333 W.
    assert required_array_power_w(10.0, 20.0, 100.0, 30.0, 10.0) == pytest.approx(1100 / 60, rel=1e-12)


def test_worst_soc_is_the_eclipse_drain_by_hand():
    # Full battery at eclipse entry, 10 W through a 36 min eclipse, eta_d = 1: 6 Wh drawn.
    # The pass is mid-dayside and the surplus refills the battery before it, so the
    # eclipse is the deepest point: 1 - 6/60 = 90 %.
    wc = worst_case_orbit(30.0, "a", 10.0, "b", 20.0, Battery(60.0, 12.0))
    assert wc.worst_soc == pytest.approx(0.9, abs=1e-12)
    # A pass right before eclipse adds its 20 W x 5 min = 1.667 Wh to the drain.
    wc2 = worst_case_orbit(30.0, "a", 10.0, "b", 20.0, Battery(60.0, 12.0), pass_offset_min=53.0)
    assert wc2.worst_soc == pytest.approx(1 - (6 + 20 * 5 / 60) / 60, abs=1e-12)


def test_cirbe_table10(capsys):
    code = main(["budget", str(MODELS / "cirbe.yaml"), "--worst-case", "--json"])
    assert code == 0
    wc = json.loads(capsys.readouterr().out)["worst_case"]
    # 28.4 W: the two bifold panels Sun-pointed (Table 10), to the paper's 0.1 W.
    assert wc["available_array_w"] == pytest.approx(AVAILABLE_W, abs=0.05)
    # 25.6 W required, to the paper's rounding (+-0.05 W).
    assert wc["required_array_w"] == pytest.approx(REQUIRED_W, abs=0.05)
    # Margin 10.8 %: the +-0.05 W rounding of the required power alone moves the margin by
    # +-0.22 percentage points (28.4/25.55 - 28.4/25.65), so that is the tolerance.  CIRBE's
    # subsystem powers are not published (Table 9 lists names only); the model's assumed
    # powers give 25.62 W and 10.86 %.
    assert wc["margin"] == pytest.approx(MARGIN, abs=0.0022)
    assert wc["margin"] == pytest.approx(wc["available_array_w"] / wc["required_array_w"] - 1, rel=1e-12)
    assert wc["power_positive"] is True
    # Worst SoC 85.93 % needs an assumption on the battery (not in the paper): with the science
    # load through the 36 min eclipse and a full battery at eclipse entry (lossless, as the
    # paper's balance), the drain is 13.70 W x 0.6 h = 8.22 Wh, so 85.93 % <=> 58.42 Wh.
    code = main(["budget", str(MODELS / "cirbe.yaml"), "--worst-case", "--json", "--capacity-wh", "58.42"])
    assert code == 0
    wc = json.loads(capsys.readouterr().out)["worst_case"]
    # Tolerance: 0.005 Wh of capacity rounding = 0.001 % SoC; 0.01 % is the paper's last digit.
    assert wc["worst_soc"] == pytest.approx(WORST_SOC, abs=1e-4)
