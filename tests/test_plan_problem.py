"""ScheduleProblem shapes, passes and the data-rate factor."""
import numpy as np
import pytest

from swarmsched.problem import ScheduleProblem, find_passes, overlap_segments


def test_shape_errors_name_the_field():
    p = ScheduleProblem.tiny(solar_w=[0.0, 1.0], visible=[1.0, 0.0])
    with pytest.raises(ValueError, match=r"ScheduleProblem.visible: got shape \(1, 3, 1\); expected \(1, 2, G\)"):
        p.copy(visible=np.zeros((1, 3, 1)))
    with pytest.raises(ValueError, match=r"ScheduleProblem.mode_radio"):
        p.copy(mode_radio=np.zeros((1, 3, 1), bool))
    with pytest.raises(ValueError, match=r"ScheduleProblem.load_w"):
        p.copy(load_w=np.zeros((1, 5)))
    with pytest.raises(ValueError, match=r"ScheduleProblem.visible: expected values in \[0, 1\]"):
        p.copy(visible=np.full((1, 2, 1), 2.0))
    with pytest.raises(ValueError, match="battery_min_j"):
        p.copy(battery_min_j=2e4)
    with pytest.raises(ValueError, match="rates_bps"):
        p.copy(rates_bps=[[], []])
    with pytest.raises(ValueError, match="mode_allowed"):
        p.copy(mode_allowed=np.zeros((1, 2, 2), bool))


def test_scalars_broadcast_and_names_default():
    p = ScheduleProblem.tiny(solar_w=[0.0, 1.0], visible=[1.0, 0.0])
    assert p.battery_capacity_j.shape == (1,) and p.eta.shape == (1, 2, 1)
    assert p.satellite_names == ["sat0"] and p.radio_names == ["radio0"]
    assert p.load_stm_w.shape == (1, 2, 2)


def test_find_passes_and_overlaps():
    vis = np.zeros((2, 8, 1))
    vis[0, [0, 1, 4, 5, 6], 0] = 1.0
    vis[1, [5, 6, 7], 0] = 0.5
    ps = find_passes(vis)
    assert ps.satellite.tolist() == [0, 0, 1]
    assert ps.start.tolist() == [0, 4, 5] and ps.stop.tolist() == [2, 7, 8]
    assert ps.index[0, :, 0].tolist() == [0, 0, -1, -1, 1, 1, 1, -1]
    seg = overlap_segments(vis)
    assert seg[:, 0].tolist() == [-1, -1, -1, -1, -1, 0, 0, -1]


def test_data_rate_factor_scales_rate_power_and_load():
    p = ScheduleProblem.tiny(solar_w=[0.0], visible=[1.0], idle_load_w=1.0, tx_power_w=3.2, rate_bps=9600.0,
                             rates_bps=[[9600.0]])
    q = p.with_data_rate_factor(2.0)
    assert q.tx_power_w[0, 0] == pytest.approx(6.4)
    assert q.max_rate_bps[0, 0, 0, 0] == pytest.approx(19200.0)
    assert q.rates_bps == [[19200.0]]
    assert q.load_w[0].tolist() == pytest.approx([1.0, 1.0 + 6.4])
    assert q.alpha_bpj[0, 0, 0, 0] == pytest.approx(3000.0)   # alpha unchanged
    assert q.rate_cap_bps()[0, 0, 0, 0] == pytest.approx(19200.0)
