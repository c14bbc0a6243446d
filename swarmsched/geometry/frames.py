"""TEME (sgp4's inertial frame) to Earth-fixed, vectorised.

ECEF here is the pseudo-Earth-fixed frame PEF of Vallado et al. (AIAA 2006-6753, App. C):
a rotation of TEME about z by the Greenwich mean sidereal time of IAU 1982 evaluated in
UT1.  **Polar motion is ignored** (|x_p|, |y_p| < 0.5 arcsec, i.e. < 15 m at the Earth's
surface, < 17 m at LEO altitude): irrelevant for power and for access to ~1 s.  This is
the same GMST skyfield uses in its TEME frame, so the only difference to skyfield's ITRS
is polar motion (zero in skyfield's built-in timescale unless a table is loaded).
"""
from __future__ import annotations

import math

import numpy as np

from swarmsched.constants import SECONDS_PER_DAY

#: J2000.0 as a Julian date (TT; used here with UT1 as in the IAU 1982 GMST expression).
_J2000_JD = 2451545.0


def gmst_rad(jd_ut1: np.ndarray, fr_ut1: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Greenwich mean sidereal time, IAU 1982 (Vallado, *Fundamentals of Astrodynamics*, Eq. 3-47).

    Parameters
    ----------
    jd_ut1, fr_ut1 : ndarray
        Split Julian date in UT1 [day].

    Returns
    -------
    theta_rad : ndarray
        GMST in [0, 2 pi) [rad].
    theta_dot_rad_s : ndarray
        Its rate [rad/s] (Earth rotation rate, ~7.2921158e-5).
    """
    jd_ut1 = np.asarray(jd_ut1, dtype=float)
    fr_ut1 = np.asarray(fr_ut1, dtype=float)
    t = (jd_ut1 - _J2000_JD + fr_ut1) / 36525.0
    # 67310.54841 s + (876600 h + 8640184.812866 s) T + ...: the 876600 h term is a whole
    # number of days per century, i.e. the day fraction below; kept out to save precision.
    g = 67310.54841 + (8640184.812866 + (0.093104 + (-6.2e-6) * t) * t) * t
    dg = 8640184.812866 + (2.0 * 0.093104 + (3.0 * -6.2e-6) * t) * t
    theta = np.mod(np.mod(jd_ut1, 1.0) + fr_ut1 + g / SECONDS_PER_DAY, 1.0) * (2.0 * math.pi)
    theta_dot = (1.0 + dg / (SECONDS_PER_DAY * 36525.0)) * (2.0 * math.pi) / SECONDS_PER_DAY
    return theta, theta_dot


def teme_to_ecef(r_teme_km: np.ndarray, v_teme_km_s: np.ndarray | None,
                 theta_rad: np.ndarray, theta_dot_rad_s: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray | None]:
    """Rotate TEME states into the Earth-fixed frame.

    Parameters
    ----------
    r_teme_km : ndarray, shape (..., n, 3)
        Positions [km]; the time axis is the second-last one.
    v_teme_km_s : ndarray, shape (..., n, 3) or None
        Velocities [km/s] (inertial); returned Earth-relative.
    theta_rad, theta_dot_rad_s : ndarray, shape (n,)
        GMST [rad] and its rate [rad/s] (:func:`gmst_rad`).

    Returns
    -------
    r_ecef_km, v_ecef_km_s : ndarray, shape (..., n, 3)
    """
    c, s = np.cos(theta_rad), np.sin(theta_rad)
    x, y, z = r_teme_km[..., 0], r_teme_km[..., 1], r_teme_km[..., 2]
    xe = c * x + s * y
    ye = -s * x + c * y
    r_ecef = np.stack([xe, ye, z], axis=-1)
    if v_teme_km_s is None:
        return r_ecef, None
    vx, vy, vz = v_teme_km_s[..., 0], v_teme_km_s[..., 1], v_teme_km_s[..., 2]
    # v_ecef = R v - omega x r_ecef,  omega = (0, 0, theta_dot)
    v_ecef = np.stack([c * vx + s * vy + theta_dot_rad_s * ye,
                       -s * vx + c * vy - theta_dot_rad_s * xe, vz], axis=-1)
    return r_ecef, v_ecef
