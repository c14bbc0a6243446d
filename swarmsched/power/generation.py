"""Solar power per step per operational mode: attitude profile x solar array.

``profile_power_w`` is the pure function (arrays in, watts out); ``mode_power_w`` applies
it to every mode of every satellite of a scenario, computing each distinct
(profile, options) attitude once per satellite.
"""
from __future__ import annotations

import json
from typing import Any, Mapping, Sequence

import numpy as np

from swarmsched.errors import InputError
from swarmsched.geometry.stations import geodetic_to_ecef_km
from swarmsched.power.attitude import (
    DOWNLINK_MIN_ELEVATION_DEG,
    BodyFrame,
    Frame,
    StationView,
    attitude_object,
    body_frame_from,
    check_profile,
    unit,
)
from swarmsched.power.solar import (
    SolarArray,
    power_from_cosines_w,
    solar_array_from_model,
    tumble_power_w,
)

#: Share of an orbit the paper zeroes for an X-band downlink (seed 000 Sec. V-H, "~6 %").
DOWNLINK_FRACTION_DEFAULT = 0.06


def sun_in_body(R: np.ndarray, r_eci_km: np.ndarray, sun_eci_km: np.ndarray) -> np.ndarray:
    """Unit satellite->Sun vector in the body frame, ``R^T s`` (n, 3)."""
    s = unit(np.asarray(sun_eci_km, float) - np.asarray(r_eci_km, float))
    return np.einsum("nji,nj->ni", R, s)


def _downlink_mask(profile: str, opts: Mapping, stations: StationView | None, power_w: np.ndarray) -> np.ndarray:
    """Steps whose generation the paper sets to zero (``downlink_zero: true``).

    With station geometry: every step with a station above ``min_elevation_deg`` (5 deg).
    Without (the one-orbit ``swarmsched power`` run): the paper's worst case, a contiguous
    ``downlink_fraction`` (6 %) of the orbit centred on the peak generation.
    """
    n = power_w.shape[0]
    if stations is not None:
        vis, _ = stations.nearest(float(opts.get("min_elevation_deg", DOWNLINK_MIN_ELEVATION_DEG)))
        return vis
    frac = float(opts.get("downlink_fraction", DOWNLINK_FRACTION_DEFAULT))
    k = int(round(frac * n))
    mask = np.zeros(n, bool)
    if k == 0 or n == 0:
        return mask
    # Centre of the window: the start offset whose k-step circular window holds the most energy.
    csum = np.concatenate([[0.0], np.cumsum(np.concatenate([power_w, power_w]))])
    window = csum[k:k + n] - csum[:n]
    start = int(np.argmax(window))
    mask[(start + np.arange(k)) % n] = True
    return mask


def profile_power_w(profile: str, array: SolarArray, r_eci_km: np.ndarray, v_eci_km_s: np.ndarray,
                    sun_eci_km: np.ndarray, sunlit_fraction: np.ndarray, options: Mapping | None = None,
                    *, stations: StationView | None = None, body_frame: BodyFrame | None = None,
                    frame: Frame | None = None) -> np.ndarray:
    """Array output per step [W] flying ``profile`` with ``options``.

    Parameters
    ----------
    profile : str
        An attitude profile name (:data:`swarmsched.power.attitude.PROFILES`).
    array : SolarArray
    r_eci_km, v_eci_km_s, sun_eci_km : ndarray, shape (n, 3)
        Inertial position [km], velocity [km/s], geocentric Sun [km].
    sunlit_fraction : ndarray, shape (n,)
    options : mapping
        The mode's ``attitude_options``; ``downlink_zero: true`` (``sci``, ``ognc``) sets the
        generation to zero while downlinking, as seed 000 Tables 4, 6, 7 do.
    stations : StationView, optional
    body_frame : BodyFrame, optional
    frame : Frame, optional
        ``Frame.of(r, v, sun)`` when the caller reuses it across profiles.

    Returns
    -------
    power_w : ndarray, shape (n,)
    """
    opts = check_profile(profile, options)
    lit = np.asarray(sunlit_fraction, float)
    if profile == "none":
        return np.zeros(lit.shape)
    if profile == "tumble":
        return tumble_power_w(array, lit)
    f = frame if frame is not None else Frame.of(r_eci_km, v_eci_km_s, sun_eci_km)
    att = attitude_object(profile, r_eci_km, v_eci_km_s, sun_eci_km, lit, options=opts, stations=stations,
                          body_frame=body_frame, frame=f)
    normals, _ = array.grouped()
    p = power_from_cosines_w(array, att.cosines(f.s, normals), lit)
    if opts.get("downlink_zero") in (True, "true", "True", "yes"):
        p = np.where(_downlink_mask(profile, opts, stations, p), 0.0, p)
    return p


# ----------------------------------------------------------------------------- scenario level
def _get(obj: Any, key: str, default: Any = None) -> Any:
    if isinstance(obj, Mapping):
        return obj.get(key, default)
    return getattr(obj, key, default)


def pointing_radio(model: Any, options: Mapping) -> Any | None:
    """The radio a station-pointing profile aims: ``options['radio']``, else the model's X-band
    radio, else its first radio with a boresight, else None."""
    radios = list(_get(model, "radios", []) or [])
    name = options.get("radio")
    if name is None and isinstance(options.get("axis"), str):
        name = options["axis"]                   # ``axis: xband`` names the radio
    if name is not None:
        for r in radios:
            if _get(r, "name") == name:
                return r
        raise InputError.one(str(_get(model, "name", "model")), "attitude_options.radio", name,
                             "a radio of the model: " + ", ".join(str(_get(r, "name")) for r in radios))
    for r in radios:
        if str(_get(r, "band", "") or "").upper().startswith("X"):
            return r
    for r in radios:
        if _get(r, "boresight_body") is not None:
            return r
    return None


def station_view(geometry: Any, sat: int, station_idx: Sequence[int] | None = None) -> StationView:
    """Satellite ``sat`` -> station unit vectors in the inertial frame, from ``geometry``.

    Station ECEF positions come from WGS-84 coordinates; ECEF -> inertial is the rotation about
    z that maps the satellite's ``r_ecef_km`` onto its ``r_eci_km`` at each step (the geometry
    package's TEME -> PEF is exactly such a rotation, by GMST).
    """
    sts = list(_get(geometry, "stations", []) or [])
    idx = list(range(len(sts))) if station_idx is None else list(station_idx)
    r_eci = geometry.r_eci_km[sat]
    r_ecef = geometry.r_ecef_km[sat]
    n = r_eci.shape[0]
    if not idx:
        return StationView(np.zeros((n, 0, 3)), np.zeros((n, 0)), np.zeros((n, 0)), np.zeros(0))
    st = geodetic_to_ecef_km([sts[k].lat_deg for k in idx], [sts[k].lon_deg for k in idx],
                             [sts[k].altitude_m for k in idx])              # (m, 3)
    d = st[None, :, :] - r_ecef[:, None, :]                                 # (n, m, 3) ECEF
    th = np.arctan2(r_eci[:, 1], r_eci[:, 0]) - np.arctan2(r_ecef[:, 1], r_ecef[:, 0])
    c, s = np.cos(th)[:, None], np.sin(th)[:, None]
    d_eci = np.stack([c * d[..., 0] - s * d[..., 1], s * d[..., 0] + c * d[..., 1], d[..., 2]], axis=-1)
    return StationView(unit(d_eci), geometry.elevation_deg[sat][:, idx], geometry.range_km[sat][:, idx],
                       np.array([sts[k].min_elevation_deg for k in idx], float))


def _stations_for_radio(scenario: Any, geometry: Any, radio: Any | None) -> list[int]:
    names = list(_get(geometry, "station_names", []) or [])
    if radio is None:
        return list(range(len(names)))
    rname = _get(radio, "name")
    by_name = {_get(g, "name"): g for g in (_get(scenario, "ground_stations", []) or [])}
    out = []
    for k, nm in enumerate(names):
        g = by_name.get(nm)
        radios = list(_get(g, "radios", []) or []) if g is not None else []
        if not radios or rname in radios:
            out.append(k)
    return out


def mode_power_w(scenario: Any, geometry: Any, *, eol: bool = False) -> dict[str, np.ndarray]:
    """Solar power per step per mode for every satellite [W].

    Parameters
    ----------
    scenario : Scenario
        ``scenario.spacecraft[i].model`` the loaded model (modes with ``attitude`` and
        ``attitude_options``, ``solar_array``, ``body_frame``, ``radios``).
    geometry : Geometry
        From :func:`swarmsched.geometry.compute_geometry`; satellites in scenario order.
    eol : bool
        Apply the array degradation for the entry's ``mission_year`` (BOL otherwise).

    Returns
    -------
    dict
        ``{satellite_name: ndarray (n_steps, n_modes)}``, modes in model order.
    """
    out: dict[str, np.ndarray] = {}
    for i, entry in enumerate(scenario.spacecraft):
        model = entry.model
        array = solar_array_from_model(model, eol=eol, year=float(_get(entry, "mission_year", 0.0) or 0.0))
        modes = list(model.modes)
        n = geometry.r_eci_km.shape[1]
        result = np.zeros((n, len(modes)))
        cache: dict[tuple, np.ndarray] = {}
        views: dict[Any, StationView] = {}
        frame = Frame.of(geometry.r_eci_km[i], geometry.v_eci_km_s[i], geometry.sun_eci_km)
        for j, mode in enumerate(modes):
            opts = dict(_get(mode, "attitude_options", {}) or {})
            key = (mode.attitude, json.dumps(opts, sort_keys=True, default=str))
            if key not in cache:
                cache[key] = _one_profile(scenario, geometry, i, model, array, mode.attitude, opts, views, frame)
            result[:, j] = cache[key]
        out[entry.name] = result
    return out


def _one_profile(scenario, geometry, i, model, array, profile, opts, views, frame) -> np.ndarray:
    uses_station = profile in ("gs-track", "sci", "ognc") or opts.get("target") == "station"
    radio = pointing_radio(model, opts) if (uses_station or isinstance(opts.get("axis"), str)) else None
    bore = _get(radio, "boresight_body") if radio is not None else None
    bf = body_frame_from(_get(model, "body_frame"), xband_axis=bore)
    stations = None
    if uses_station:
        rkey = _get(radio, "name") if radio is not None else None
        if rkey not in views:
            views[rkey] = station_view(geometry, i, _stations_for_radio(scenario, geometry, radio))
        stations = views[rkey]
    return profile_power_w(profile, array, geometry.r_eci_km[i], geometry.v_eci_km_s[i], geometry.sun_eci_km,
                           geometry.sunlit_fraction[i], opts, stations=stations, body_frame=bf, frame=frame)
