"""Link budget: bits per joule alpha(t), rates, Shannon form (seed 002 Eq. 8-9).

The link equation (Eq. 8, SMAD): Eb/N0 = P G_t G_r L_l L_s L_a / (k T_s r).  Holding
the required Eb/N0 gives the highest rate per watt of transmit power

    alpha = G_t G_r L_l L_s L_a / (Eb/N0_req k T_s)      [bit/J]        (Eq. 9: r <= alpha P)

with the free-space loss L_s = (c / (4 pi d f))^2 from the slant range d.  A fixed
rate per station and radio (the RAX paper's way) is alpha = r / P_tx.  All
functions are vectorised (numpy broadcasting over time, stations, radios).
"""
from __future__ import annotations

import numpy as np

from swarmsched.constants import BOLTZMANN_J_K, SPEED_OF_LIGHT_M_S

__all__ = [
    "db_to_linear", "linear_to_db", "free_space_loss_db", "bits_per_joule",
    "fixed_rate_bits_per_joule", "snr_limited_rate_bps", "discrete_rate_bps",
    "shannon_snr_per_w", "shannon_rate_bps", "scale_data_rate",
]


def db_to_linear(db):
    return 10.0 ** (np.asarray(db, float) / 10.0)


def linear_to_db(x):
    return 10.0 * np.log10(np.asarray(x, float))


def free_space_loss_db(range_km, frequency_hz):
    """Free-space path loss, a positive number of dB: 20 log10(4 pi d f / c)."""
    d_m = np.asarray(range_km, float) * 1e3
    return 20.0 * np.log10(4.0 * np.pi * d_m * np.asarray(frequency_hz, float) / SPEED_OF_LIGHT_M_S)


def _gain_over_noise_db(range_km, frequency_hz, tx_gain_dbi, rx_gain_dbi, line_loss_db,
                        other_losses_db, system_noise_temperature_k):
    """G_t G_r L_l L_s L_a / (k T_s) in dB(Hz/W)."""
    return (np.asarray(tx_gain_dbi, float) + np.asarray(rx_gain_dbi, float)
            - np.asarray(line_loss_db, float) - free_space_loss_db(range_km, frequency_hz)
            - np.asarray(other_losses_db, float)
            - linear_to_db(BOLTZMANN_J_K * np.asarray(system_noise_temperature_k, float)))


def bits_per_joule(range_km, frequency_hz, *, tx_gain_dbi, rx_gain_dbi, line_loss_db=0.0,
                   other_losses_db=0.0, system_noise_temperature_k, required_ebn0_db, margin_db=0.0):
    """alpha(t) [bit/J] from the link budget (Eq. 8-9); losses are positive dB.

    ``other_losses_db`` is L_a (atmosphere, polarisation, pointing); ``margin_db`` is
    held in reserve on top of the required Eb/N0.  NaN ranges (no geometry) give 0.
    """
    g = _gain_over_noise_db(range_km, frequency_hz, tx_gain_dbi, rx_gain_dbi, line_loss_db,
                            other_losses_db, system_noise_temperature_k)
    a = db_to_linear(g - np.asarray(required_ebn0_db, float) - np.asarray(margin_db, float))
    return np.where(np.isfinite(a), a, 0.0)


def fixed_rate_bits_per_joule(rate_bps, tx_power_w):
    """alpha for a fixed rate at a fixed transmit power: r / P [bit/J] (RAX: 9600 / 3.2)."""
    rate = np.asarray(rate_bps, float)
    power = np.asarray(tx_power_w, float)
    return np.where(power > 0, rate / np.where(power > 0, power, 1.0), 0.0)


def snr_limited_rate_bps(alpha_bpj, tx_power_w, max_rate_bps=np.inf):
    """The rate the link closes at: min(alpha P, max rate) [bit/s]."""
    return np.minimum(np.asarray(alpha_bpj, float) * np.asarray(tx_power_w, float), max_rate_bps)


def discrete_rate_bps(alpha_bpj, tx_power_w, rates_bps):
    """The highest rate of a discrete set that the link closes at (0 if none) [bit/s]."""
    rates = np.sort(np.asarray(rates_bps, float))
    cap = np.asarray(alpha_bpj, float) * np.asarray(tx_power_w, float)
    if rates.size == 0:
        return cap
    i = np.searchsorted(rates, cap * (1 + 1e-12), side="right") - 1
    return np.where(i >= 0, rates[np.clip(i, 0, None)], 0.0)


def shannon_snr_per_w(range_km, frequency_hz, *, tx_gain_dbi, rx_gain_dbi, line_loss_db=0.0,
                      other_losses_db=0.0, system_noise_temperature_k, implementation_loss_db=0.0):
    """c [Hz/W] of the Shannon form: SNR = c P / B, so r <= B log2(1 + c P / B).

    c = G_t G_r L_l L_s L_a / (k T_s) (the received power over the noise density per
    watt transmitted), less an implementation loss.  With c = alpha * Eb/N0_req the
    linear model is r = c P / Eb/N0_req.
    """
    g = _gain_over_noise_db(range_km, frequency_hz, tx_gain_dbi, rx_gain_dbi, line_loss_db,
                            other_losses_db, system_noise_temperature_k)
    c = db_to_linear(g - np.asarray(implementation_loss_db, float))
    return np.where(np.isfinite(c), c, 0.0)


def shannon_rate_bps(power_w, bandwidth_hz, snr_per_w):
    """B log2(1 + c P / B) [bit/s] - concave in P (conic method)."""
    B = np.asarray(bandwidth_hz, float)
    return B * np.log2(1.0 + np.asarray(snr_per_w, float) * np.asarray(power_w, float) / B)


def scale_data_rate(f_dr, *, rate_bps, tx_power_w):
    """The data-rate factor of seed 002 Sec. V-B-2: rate and power scale together.

    Returns (rate * f_dr, power * f_dr); alpha = rate / power is unchanged.
    """
    if not np.all(np.asarray(f_dr) > 0):
        raise ValueError(f"f_dr: got {f_dr!r}; expected a positive factor")
    return np.asarray(rate_bps, float) * f_dr, np.asarray(tx_power_w, float) * f_dr
