"""Orbits to sgp4 ``Satrec`` objects: from a TLE, OMM fields or Keplerian mean elements.

Mean elements are turned into a satellite record with ``Satrec.sgp4init`` on the WGS-72
constants (the ones TLEs are fitted with), so the exported TLE (:func:`tle_lines`)
reproduces the same propagation in any other SGP4 tool.

The semi-major axis of a mean-element set is read as the SGP4 (Kozai) mean semi-major
axis: mean motion ``n = sqrt(mu / a^3)`` with mu of WGS-72.  The Kozai/Brouwer difference
(a few km in ``a``, ~1e-3 in ``n``) is well below what power and access care about.
"""
from __future__ import annotations

import math
from datetime import datetime, timezone
from typing import Any, Mapping, Sequence

from sgp4 import exporter, omm
from sgp4.api import WGS72, Satrec

from swarmsched.constants import EARTH_MU_KM3_S2, EARTH_RADIUS_KM
from swarmsched.geometry.timegrid import as_utc, split_julian

#: sgp4init's epoch is counted in days from 1949-12-31 00:00 UTC (JD 2433281.5).
_SGP4_EPOCH_JD = 2433281.5


def satrec_from_tle(line1: str, line2: str) -> Satrec:
    """Satellite record from the two lines of a TLE."""
    return Satrec.twoline2rv(line1.rstrip(), line2.rstrip(), WGS72)


def satrec_from_omm(fields: Mapping[str, Any]) -> Satrec:
    """Satellite record from CCSDS OMM fields (the keys of a CelesTrak OMM JSON/CSV row)."""
    sat = Satrec()
    defaults = {"OBJECT_ID": "", "CLASSIFICATION_TYPE": "U", "NORAD_CAT_ID": 0,
                "ELEMENT_SET_NO": 999, "REV_AT_EPOCH": 0, "BSTAR": 0.0,
                "MEAN_MOTION_DOT": 0.0, "MEAN_MOTION_DDOT": 0.0, "EPHEMERIS_TYPE": 0}
    row = {**defaults, **{k: v for k, v in fields.items() if v is not None}}
    epoch = row["EPOCH"]
    if isinstance(epoch, datetime):
        row["EPOCH"] = as_utc(epoch).strftime("%Y-%m-%dT%H:%M:%S.%f")
    else:
        row["EPOCH"] = str(epoch).rstrip("Z")
    row = {k: (str(v) if k in ("EPOCH", "OBJECT_ID", "CLASSIFICATION_TYPE") else v)
           for k, v in row.items()}
    omm.initialize(sat, row)
    return sat


def satrec_from_elements(
    epoch_utc: datetime | str,
    eccentricity: float,
    inclination_deg: float,
    raan_deg: float,
    arg_perigee_deg: float,
    mean_anomaly_deg: float,
    *,
    semi_major_axis_km: float | None = None,
    altitude_km: float | None = None,
    bstar: float = 0.0,
    satnum: int = 99999,
) -> Satrec:
    """Satellite record from Keplerian mean elements through ``sgp4init`` (WGS-72).

    Parameters
    ----------
    epoch_utc : datetime or str
        Element epoch (UTC).
    semi_major_axis_km, altitude_km : float
        Mean semi-major axis [km], or altitude above the WGS-72 equatorial radius [km]
        (``a = 6378.135 + altitude_km``); exactly one.
    eccentricity : float
        Mean eccentricity, in [0, 1).
    inclination_deg, raan_deg, arg_perigee_deg, mean_anomaly_deg : float
        Angles [deg].
    bstar : float
        SGP4 drag term [1/earth radii].
    """
    if (semi_major_axis_km is None) == (altitude_km is None):
        raise ValueError("give exactly one of semi_major_axis_km and altitude_km")
    a_km = semi_major_axis_km if semi_major_axis_km is not None else EARTH_RADIUS_KM + altitude_km
    n_rad_min = math.sqrt(EARTH_MU_KM3_S2 / a_km**3) * 60.0
    jd, fr = split_julian(as_utc(epoch_utc))
    sat = Satrec()
    sat.sgp4init(
        WGS72, "i", int(satnum), (jd - _SGP4_EPOCH_JD) + fr, float(bstar), 0.0, 0.0,
        float(eccentricity), math.radians(arg_perigee_deg), math.radians(inclination_deg),
        math.radians(mean_anomaly_deg), n_rad_min, math.radians(raan_deg),
    )
    return sat


def satrec_from_orbit(orbit: Any, satnum: int = 99999) -> Satrec:
    """Satellite record from a scenario ``orbit`` (attributes ``tle`` | ``omm`` | ``elements``)."""
    tle = _get(orbit, "tle")
    if tle:
        return satrec_from_tle(tle[-2], tle[-1])      # [name,] line1, line2
    fields = _get(orbit, "omm")
    if fields:
        if not isinstance(fields, Mapping):
            fields = fields.model_dump() if hasattr(fields, "model_dump") else vars(fields)
        fields = {k: v for k, v in fields.items()}
        if not fields.get("NORAD_CAT_ID"):       # 0 / missing: give it our catalogue number
            fields["NORAD_CAT_ID"] = satnum
        return satrec_from_omm(fields)
    el = _get(orbit, "elements")
    if el is None:
        raise ValueError("orbit has none of tle / omm / elements")
    return satrec_from_elements(
        _get(el, "epoch_utc"), _get(el, "eccentricity"), _get(el, "inclination_deg"),
        _get(el, "raan_deg"), _get(el, "arg_perigee_deg"), _get(el, "mean_anomaly_deg"),
        semi_major_axis_km=_get(el, "semi_major_axis_km"), altitude_km=_get(el, "altitude_km"),
        bstar=_get(el, "bstar") or 0.0, satnum=satnum,
    )


def orbit_tle(orbit: Any, satnum: int = 99999) -> tuple[str, str]:
    """The TLE that represents a scenario orbit: the given lines, or the export of the
    record built from OMM fields / elements.  Propagating *this* TLE (rather than the
    unrounded record) lets any other SGP4 tool reproduce our results exactly."""
    tle = _get(orbit, "tle")
    if tle:
        return tle[-2].rstrip(), tle[-1].rstrip()
    return tle_lines(satrec_from_orbit(orbit, satnum))


def tle_lines(sat: Satrec) -> tuple[str, str]:
    """The two TLE lines of a record (sgp4's exporter; checksums included)."""
    line1, line2 = exporter.export_tle(sat)
    return line1, line2


def epoch_utc(sat: Satrec) -> datetime:
    """Epoch of a record as an aware UTC datetime."""
    from datetime import timedelta
    days = (sat.jdsatepoch - 2440587.5) + sat.jdsatepochF  # JD 2440587.5 = 1970-01-01
    return datetime(1970, 1, 1, tzinfo=timezone.utc) + timedelta(days=days)


def period_s(sat: Satrec) -> float:
    """Anomalistic period from the SGP4 mean motion [s]."""
    return 2.0 * math.pi / sat.no_kozai * 60.0


def _get(obj: Any, name: str) -> Any:
    if isinstance(obj, Mapping):
        return obj.get(name)
    return getattr(obj, name, None)


def satrecs_from_tles(tles: Sequence[Sequence[str]]) -> list[Satrec]:
    """Records for a list of ``(line1, line2)``."""
    return [satrec_from_tle(a, b) for a, b in tles]
