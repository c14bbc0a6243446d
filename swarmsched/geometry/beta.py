"""Beta angle: the Sun's elevation above the orbit plane, its history and its period."""
from __future__ import annotations

import numpy as np

__all__ = ["beta_deg", "beta_period_days", "BETA_STEP_S"]

#: Step of a beta survey [s] (beta moves < 0.05 deg in 10 min).
BETA_STEP_S = 600.0


def beta_deg(r_km: np.ndarray, v_km_s: np.ndarray, sun_km: np.ndarray) -> np.ndarray:
    """``asin(h_hat . s_hat)`` per step [deg], ``h = r x v`` the osculating orbit normal.

    Parameters
    ----------
    r_km, v_km_s : ndarray, shape (..., n, 3)
        Inertial position [km] and velocity [km/s].
    sun_km : ndarray, shape (n, 3)
        Geocentric Sun in the same frame [km].
    """
    h = np.cross(r_km, v_km_s)
    h /= np.linalg.norm(h, axis=-1, keepdims=True)
    s = sun_km / np.linalg.norm(sun_km, axis=-1, keepdims=True)
    return np.degrees(np.arcsin(np.clip(np.einsum("...i,...i->...", h, s), -1.0, 1.0)))


def beta_period_days(t_s: np.ndarray, r_eci_km: np.ndarray, v_eci_km_s: np.ndarray,
                     sun_eci_km: np.ndarray) -> tuple[float | None, float | None]:
    """Period of beta and of |beta| [day].

    Beta goes through one cycle per turn of the orbit node relative to the Sun, so the period
    is ``360 deg / |d(RA of h - RA of Sun)/dt|``, the rate fitted (least squares) over the
    horizon; |beta| has half of it (seed 000 Fig. 5's "~30 days").  Zero crossings of beta
    are not used: the Sun's declination makes them unevenly spaced.  None below one day.
    """
    if t_s[-1] - t_s[0] < 86400.0:
        return None, None
    h = np.cross(r_eci_km, v_eci_km_s)
    phase = np.unwrap(np.arctan2(h[:, 1], h[:, 0]) - np.arctan2(sun_eci_km[:, 1], sun_eci_km[:, 0]))
    rate = np.polyfit(t_s, phase, 1)[0]                      # [rad/s]
    if abs(rate) < 1e-12:
        return None, None
    period = 2.0 * np.pi / abs(rate) / 86400.0
    return float(period), float(period / 2.0)
