"""Where to point the antenna and how much link is left: look angles and margin of each pass.

* :func:`window_look_angles`: azimuth and elevation at AOS, at culmination and at LOS of every
  access window, from a fresh sgp4 propagation of the pass on a 1 s grid (plus its two ends)
  through the same TEME -> Earth-fixed rotation and station frame as the geometry
  (:mod:`swarmsched.geometry`), so the elevation at AOS and LOS is the station's mask and the
  maximum is the window's ``max_elevation_deg`` to the refinement tolerance.
* :func:`pass_margin_db`: the Eb/N0 margin of the link at the rate flown,
  ``10 log10(alpha P_tx / r)`` (seed 002 Eq. 8-9: the link closes at ``alpha P_tx``), the
  lowest over the steps of the pass that transmit.
"""
from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime

import numpy as np

from swarmsched.constants import SECONDS_PER_DAY
from swarmsched.geometry.frames import gmst_rad, teme_to_ecef
from swarmsched.geometry.propagate import propagate_one
from swarmsched.geometry.stations import look_angles
from swarmsched.geometry.sun import dut1_s

__all__ = ["LookAngles", "window_look_angles", "pass_margin_db", "LOOK_STEP_S"]

#: Sampling of a pass between AOS and LOS for the culmination [s].
LOOK_STEP_S = 1.0


@dataclass(frozen=True)
class LookAngles:
    """Antenna pointing of one pass [deg] and the time of culmination."""

    aos_azimuth_deg: float
    aos_elevation_deg: float
    max_utc: datetime
    max_azimuth_deg: float
    max_elevation_deg: float
    los_azimuth_deg: float
    los_elevation_deg: float


def _station_angles(geometry, sat_index: int, station_index: int, t_s: np.ndarray):
    """Elevation and azimuth [deg] of one satellite from one station at offsets ``t_s`` [s]."""
    grid = geometry.grid
    jd, fr = grid.julian(t_s)
    _, r_teme, _ = propagate_one(geometry.satrecs[sat_index], jd, fr)
    # UT1 - UTC changes by milliseconds a day: one value per pass is enough
    dut1 = float(dut1_s(grid.start_utc, t_s[:1])[0])
    theta, theta_dot = gmst_rad(jd, fr + dut1 / SECONDS_PER_DAY)
    r_ecef, _ = teme_to_ecef(r_teme, None, theta, theta_dot)
    st = geometry.stations[station_index]
    el, az, _ = look_angles(r_ecef, [st.lat_deg], [st.lon_deg], [st.altitude_m])
    return el[:, 0], az[:, 0]


def window_look_angles(geometry, window) -> LookAngles:
    """Azimuth and elevation at AOS, culmination and LOS of one :class:`AccessWindow`."""
    start = geometry.grid.start_utc
    a = (window.aos_utc - start).total_seconds()
    b = (window.los_utc - start).total_seconds()
    inner = np.arange(np.floor(a) + LOOK_STEP_S, b, LOOK_STEP_S)
    t_s = np.concatenate([[a], inner, [b]])
    el, az = _station_angles(geometry, geometry.satellite_names.index(window.satellite),
                             geometry.station_names.index(window.station), t_s)
    k = int(np.nanargmax(el))
    return LookAngles(aos_azimuth_deg=float(az[0]), aos_elevation_deg=float(el[0]),
                      max_utc=geometry.grid.utc_at(float(t_s[k])), max_azimuth_deg=float(az[k]),
                      max_elevation_deg=float(el[k]), los_azimuth_deg=float(az[-1]),
                      los_elevation_deg=float(el[-1]))


def pass_margin_db(problem, sat: int, station: int, steps: slice, bits: np.ndarray, tx: np.ndarray,
                   fixed_rate: np.ndarray) -> float | None:
    """Lowest Eb/N0 margin [dB] of a pass over its transmitting steps; None if it carries nothing.

    Parameters
    ----------
    problem : ScheduleProblem (at the plan's fidelity)
    sat, station : indices of the satellite and the station
    steps : the steps of the pass
    bits : (T, K) bits sent to the station per step and radio [bit]
    tx : (T, K) transmit share of each step [-]
    fixed_rate : (K,) bool, the station's rate for that radio is fixed (no link budget)

    The rate flown is ``bits / (eta tx dt)`` (the link efficiency ``eta`` of the actualized model
    reduces data, not the link), the rate the link closes at ``alpha P_tx``; a fixed-rate radio
    has no link budget and no margin.
    """
    dt = problem.step_s
    eta = problem.eta[sat, steps, station][:, None]
    on = (tx[steps] > 0) & (bits[steps] > 1.0) & ~fixed_rate[None, :]
    if not on.any():
        return None
    rate = bits[steps] / np.where(on, eta * tx[steps] * dt, 1.0)
    closes = problem.alpha_bpj[sat, steps, station, :] * problem.tx_power_w[sat][None, :]
    margin = 10.0 * np.log10(np.where(on, closes, 1.0) / np.where(on, rate, 1.0))
    return float(margin[on].min())
