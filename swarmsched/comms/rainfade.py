"""Rain fade of an Earth-space link (ITU-R P.618-13 Sec. 2.2.1.1, through the ``itur``
package) and the link-confidence margin.

A link "closes with confidence c" when its rate holds in all but a fraction ``1 - c`` of
the time: the rate is computed with the rain attenuation exceeded ``100 (1 - c)`` % of
an average year held as a loss (a chance constraint on the margin, turned into a
deterministic margin by the attenuation's exceedance curve).  The station's climate
comes from its location: the rain rate exceeded 0.01 % of the year (ITU-R P.837), the
rain height (ITU-R P.839) and the specific attenuation (ITU-R P.838) at the carrier and
the elevation of each step; circular polarisation (tilt 45 deg).  ``itur`` ships its
climate maps, so nothing is downloaded.

Which links: X band and above (carrier >= :data:`RAIN_FADE_MIN_HZ`); below, rain fade is
a few hundredths of a dB at these availabilities and the link budgets here hold a
larger margin.  P.618's method holds for 1-55 GHz, exceedances 0.001-5 % and elevations
of 5 deg and more: confidences in [0.95, 0.99999]; steps below 5 deg take the 5 deg fade.
"""
from __future__ import annotations

import numpy as np

__all__ = ["rain_fade_db", "rain_fade_curve_db", "fade_at", "exceedance_percent", "RAIN_FADE_MIN_HZ", "CONFIDENCE_RANGE", "ELEVATION_GRID_DEG"]

#: Carriers [Hz] at and above which the rain fade is held as a margin (X band and up).
RAIN_FADE_MIN_HZ = 7.0e9
#: Link confidences P.618's exceedance range (0.001-5 %) allows.
CONFIDENCE_RANGE = (0.95, 0.99999)
#: Elevations [deg] the fade is computed at; a step's fade is interpolated in between.
ELEVATION_GRID_DEG = np.arange(5.0, 90.0 + 1e-9, 1.0)


def exceedance_percent(confidence: float) -> float:
    """Percentage of the year the fade may exceed the margin: ``100 (1 - confidence)``."""
    lo, hi = CONFIDENCE_RANGE
    if not lo <= float(confidence) <= hi:
        raise ValueError(f"link confidence: got {confidence!r}; expected a probability in [{lo:g}, {hi:g}] "
                         "(ITU-R P.618 holds for exceedances of 0.001-5 %)")
    return round(100.0 * (1.0 - float(confidence)), 9)


def rain_fade_curve_db(lat_deg: float, lon_deg: float, altitude_m: float, frequency_hz: float,
                       confidence: float) -> np.ndarray:
    """Rain attenuation [dB] exceeded ``100 (1 - confidence)`` % of the year on the slant
    path from a station at (lat, lon, altitude) at each elevation of
    :data:`ELEVATION_GRID_DEG` (ITU-R P.618-13 Sec. 2.2.1.1, steps 1-10)."""
    import itur.models.itu618 as p618

    p = exceedance_percent(confidence)
    fade = p618.rain_attenuation(float(lat_deg), float(lon_deg), float(frequency_hz) / 1e9, ELEVATION_GRID_DEG,
                                 hs=float(altitude_m) / 1e3, p=p, tau=45.0)
    return np.asarray(getattr(fade, "value", fade), float).reshape(ELEVATION_GRID_DEG.shape)


def fade_at(curve_db: np.ndarray, elevation_deg) -> np.ndarray:
    """The fade [dB] of a :func:`rain_fade_curve_db` curve at each elevation (below 5 deg:
    the 5 deg value; no geometry (NaN): the zenith value)."""
    el = np.nan_to_num(np.asarray(elevation_deg, float), nan=90.0)
    return np.interp(np.clip(el, ELEVATION_GRID_DEG[0], ELEVATION_GRID_DEG[-1]), ELEVATION_GRID_DEG, curve_db)


def rain_fade_db(lat_deg: float, lon_deg: float, altitude_m: float, frequency_hz: float, elevation_deg,
                 confidence: float) -> np.ndarray:
    """Rain attenuation [dB] exceeded ``100 (1 - confidence)`` % of the year at each elevation."""
    return fade_at(rain_fade_curve_db(lat_deg, lon_deg, altitude_m, frequency_hz, confidence), elevation_deg)
