"""Link budget against independent textbook forms (SMAD / ITU dB formulas)."""
import numpy as np
import pytest

from swarmsched.comms import (bits_per_joule, discrete_rate_bps, fixed_rate_bits_per_joule,
                              free_space_loss_db, scale_data_rate, shannon_rate_bps, shannon_snr_per_w,
                              snr_limited_rate_bps)


def test_free_space_loss_matches_db_formula():
    # ITU-R P.525: L = 32.45 + 20 log10(f / MHz) + 20 log10(d / km)
    for d_km, f_hz in ((1000.0, 2.4e9), (550.0, 437e6), (2500.0, 8.4e9)):
        expect = 32.45 + 20 * np.log10(f_hz / 1e6) + 20 * np.log10(d_km)
        # 32.45 is rounded (32.4478): 0.003 dB
        assert free_space_loss_db(d_km, f_hz) == pytest.approx(expect, abs=0.003)


def test_bits_per_joule_from_db_link_budget():
    # UHF 437 MHz, 1000 km, Gt 0 dBi, Gr 18 dBi, 1 dB line loss, 500 K, Eb/N0 10 dB.
    # C/N0 per watt = Gt + Gr - Ll - Ls - 10 log10(k T)   [dBHz/W], rate = C/N0 - Eb/N0
    ls = 32.4478 + 20 * np.log10(437.0) + 20 * np.log10(1000.0)
    k_t_db = 10 * np.log10(1.380649e-23 * 500.0)
    rate_db = 0 + 18 - 1 - ls - k_t_db - 10
    a = bits_per_joule(1000.0, 437e6, tx_gain_dbi=0.0, rx_gain_dbi=18.0, line_loss_db=1.0,
                       system_noise_temperature_k=500.0, required_ebn0_db=10.0)
    assert 10 * np.log10(a) == pytest.approx(rate_db, abs=1e-3)
    # alpha falls with range squared (L_s ~ 1/d^2)
    a2 = bits_per_joule(2000.0, 437e6, tx_gain_dbi=0.0, rx_gain_dbi=18.0, line_loss_db=1.0,
                        system_noise_temperature_k=500.0, required_ebn0_db=10.0)
    assert a / a2 == pytest.approx(4.0, rel=1e-12)
    # vectorised over time and NaN-safe
    out = bits_per_joule(np.array([1000.0, np.nan]), 437e6, tx_gain_dbi=0.0, rx_gain_dbi=18.0,
                         system_noise_temperature_k=500.0, required_ebn0_db=10.0)
    assert out.shape == (2,) and out[1] == 0.0


def test_fixed_rate_alpha_rax():
    # seed 002 Sec. IV-C: 9600 bit/s and 115.2 kbit/s at 3.2 W
    assert fixed_rate_bits_per_joule(9600.0, 3.2) == pytest.approx(3000.0)
    assert fixed_rate_bits_per_joule([9600.0, 115200.0], 3.2) == pytest.approx([3000.0, 36000.0])


def test_rates():
    assert snr_limited_rate_bps(3000.0, 3.2, 5000.0) == 5000.0
    assert snr_limited_rate_bps(1000.0, 3.2, 5000.0) == pytest.approx(3200.0)
    r = discrete_rate_bps(np.array([100.0, 1000.0, 3000.0, 1e5]), 3.2, [1200.0, 9600.0, 115200.0])
    # caps 320, 3200, 9600, 320000
    assert r.tolist() == [0.0, 1200.0, 9600.0, 115200.0]


def test_shannon():
    assert shannon_rate_bps(1.0, 1e4, 1e4) == pytest.approx(1e4)      # SNR 1 -> B bit/s
    # low-SNR limit: c P / ln 2
    assert shannon_rate_bps(1e-6, 1e4, 1e3) == pytest.approx(1e-3 / np.log(2.0), rel=1e-6)
    # c from the budget = alpha * Eb/N0
    kw = dict(tx_gain_dbi=0.0, rx_gain_dbi=18.0, line_loss_db=1.0, system_noise_temperature_k=500.0)
    c = shannon_snr_per_w(1000.0, 437e6, **kw)
    a = bits_per_joule(1000.0, 437e6, required_ebn0_db=10.0, **kw)
    assert c / a == pytest.approx(10.0, rel=1e-12)


def test_data_rate_factor_keeps_alpha():
    r, p = scale_data_rate(4.0, rate_bps=9600.0, tx_power_w=3.2)
    assert (r, p) == (38400.0, 12.8)
    assert fixed_rate_bits_per_joule(r, p) == pytest.approx(3000.0)
    with pytest.raises(ValueError, match="f_dr"):
        scale_data_rate(0.0, rate_bps=1.0, tx_power_w=1.0)
