"""Beta angle: the Sun's elevation above the orbit plane."""
from __future__ import annotations

import numpy as np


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
