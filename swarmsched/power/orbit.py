"""A synthetic circular orbit with the Sun placed at a chosen beta angle.

For ``swarmsched power`` and the seed 000 Table 7 reference tests: one orbit of a circular
orbit (semi-major axis, inclination), the Sun fixed in inertial space over that orbit (it
moves ~1 deg/day, 0.06 deg per 93-min orbit) at 1 AU, placed so that
``asin(h_hat . S_hat) = beta``; its projection on the orbit plane points at the ascending node,
where the orbit starts.  The shadow is the geometry package's conical umbra/penumbra model
(:func:`swarmsched.geometry.sun.sunlit_fraction`, spherical Earth of 6378.135 km), or its
cylindrical model on request.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarmsched.constants import AU_KM, EARTH_MU_KM3_S2
from swarmsched.errors import InputError
from swarmsched.geometry.sun import sunlit_fraction as _sunlit_fraction

#: Default number of steps per orbit (~5.6 s for a 93-min orbit).
STEPS_PER_ORBIT = 1000


@dataclass(frozen=True)
class SyntheticOrbit:
    """One orbit: ``t_s (n,)``, ``r_eci_km, v_eci_km_s, sun_eci_km (n, 3)``,
    ``sunlit_fraction (n,)``, ``period_s``, ``beta_deg``, ``step_s``."""

    t_s: np.ndarray
    r_eci_km: np.ndarray
    v_eci_km_s: np.ndarray
    sun_eci_km: np.ndarray
    sunlit_fraction: np.ndarray
    period_s: float
    beta_deg: float
    step_s: float


def circular_orbit(semi_major_axis_km: float, inclination_deg: float, beta_deg: float, *,
                   n_steps: int = STEPS_PER_ORBIT, shadow_model: str = "conical",
                   mu_km3_s2: float = EARTH_MU_KM3_S2) -> SyntheticOrbit:
    """One circular orbit sampled at ``n_steps`` equal steps, Sun at ``beta_deg``.

    Parameters
    ----------
    semi_major_axis_km : float
        Orbit radius [km] (> Earth radius).
    inclination_deg : float
        Inclination [deg] (does not change the power on a spherical Earth; kept for realism).
    beta_deg : float
        Sun elevation above the orbit plane, in [-90, 90] [deg].
    n_steps : int
        Steps per orbit; samples at ``k T / n`` (a periodic Riemann sum: the mean is exact
        for trigonometric integrands far beyond the step).
    """
    if not np.isfinite(beta_deg) or not -90.0 <= beta_deg <= 90.0:
        raise InputError.one("--beta", "beta_deg", beta_deg, "an angle in [-90, 90] deg")
    if not semi_major_axis_km > 6378.135:
        raise InputError.one("orbit", "semi_major_axis_km", semi_major_axis_km, "more than the Earth radius 6378.135 km")
    period = 2.0 * np.pi * np.sqrt(semi_major_axis_km**3 / mu_km3_s2)
    step = period / n_steps
    t = np.arange(n_steps) * step
    u = 2.0 * np.pi * t / period
    inc = np.radians(inclination_deg)
    p_hat = np.array([1.0, 0.0, 0.0])                      # ascending node
    q_hat = np.array([0.0, np.cos(inc), np.sin(inc)])
    h_hat = np.cross(p_hat, q_hat)
    cu, su = np.cos(u)[:, None], np.sin(u)[:, None]
    r = semi_major_axis_km * (cu * p_hat + su * q_hat)
    v = np.sqrt(mu_km3_s2 / semi_major_axis_km) * (-su * p_hat + cu * q_hat)
    b = np.radians(beta_deg)
    s_hat = np.cos(b) * p_hat + np.sin(b) * h_hat
    sun = np.broadcast_to(AU_KM * s_hat, r.shape).copy()
    lit = _sunlit_fraction(r, sun, shadow_model)
    return SyntheticOrbit(t, r, v, sun, lit, float(period), float(beta_deg), float(step))
