"""Sun vector (DE421 via skyfield-data, offline) and the Earth's shadow.

The Sun is taken from DE421 (geometric Earth->Sun vector, no light-time/aberration: the
~20 arcsec aberration is ~1e-4 rad, a fraction of a second at a shadow edge) and rotated
into TEME with skyfield's TEME frame, so it sits in the same frame as the sgp4 states
(using the GCRS vector directly would be off by precession since J2000, ~0.13 deg in 2009,
about 2 s of shadow timing).  Skyfield's per-time matrices cost ~80 us per time, so the
vector is evaluated on hourly nodes and interpolated with piecewise-cubic Lagrange
polynomials; the interpolation error is below 1e-9 rad (tested against the full
evaluation to < 1e-6 rad).
"""
from __future__ import annotations

import functools
import math
import warnings

import numpy as np

from swarmsched.constants import EARTH_RADIUS_KM, SUN_RADIUS_KM

#: Spacing of the Sun interpolation nodes [s].
SUN_NODE_STEP_S = 3600.0


@functools.lru_cache(maxsize=1)
def skyfield_context():
    """``(timescale, ephemeris)`` from skyfield-data's bundled files (never downloads)."""
    import skyfield_data
    from skyfield.api import Loader

    with warnings.catch_warnings():
        # skyfield-data warns that its bundled IERS table "expired"; its built-in table is
        # only used for UT1 - UTC (< 0.9 s), and never downloaded.
        warnings.simplefilter("ignore")
        load = Loader(skyfield_data.get_skyfield_data_path(), expire=False, verbose=False)
        return load.timescale(builtin=True), load("de421.bsp")


def skyfield_times(start_utc, t_s: np.ndarray):
    """skyfield ``Time`` array of UTC offsets ``t_s`` [s] from ``start_utc``."""
    ts, _ = skyfield_context()
    sec = start_utc.second + start_utc.microsecond * 1e-6
    return ts.utc(start_utc.year, start_utc.month, start_utc.day, start_utc.hour,
                  start_utc.minute, sec + np.asarray(t_s, dtype=float))


def dut1_s(start_utc, t_s: np.ndarray) -> np.ndarray:
    """UT1 - UTC [s] at offsets ``t_s`` from skyfield's built-in IERS table."""
    return np.asarray(skyfield_times(start_utc, t_s).dut1, dtype=float)


def sun_teme_exact_km(start_utc, t_s: np.ndarray) -> np.ndarray:
    """Geocentric Sun in TEME [km], shape (n, 3), one skyfield evaluation per time (slow)."""
    from skyfield.sgp4lib import TEME

    _, eph = skyfield_context()
    t = skyfield_times(start_utc, t_s)
    return np.asarray((eph["sun"] - eph["earth"]).at(t).frame_xyz(TEME).km).T


class SunInterpolator:
    """Sun vector in TEME on ``[t0_s, t1_s]`` from hourly nodes, cubic Lagrange between them."""

    def __init__(self, start_utc, t0_s: float, t1_s: float, node_step_s: float = SUN_NODE_STEP_S):
        self.h = float(node_step_s)
        # One extra node each side so every interval has a centred 4-point stencil.
        k0 = math.floor(t0_s / self.h) - 1
        k1 = math.ceil(t1_s / self.h) + 2
        self.k0 = k0
        self.nodes_s = np.arange(k0, k1 + 1) * self.h
        self.values_km = sun_teme_exact_km(start_utc, self.nodes_s)

    def __call__(self, t_s: np.ndarray) -> np.ndarray:
        """Sun in TEME [km] at offsets ``t_s`` [s], shape (n, 3)."""
        t_s = np.asarray(t_s, dtype=float)
        u = t_s / self.h - self.k0
        i = np.clip(np.floor(u).astype(int), 1, len(self.nodes_s) - 3)
        x = (u - i)[:, None]                    # in [0, 1) between nodes i and i+1
        p0, p1, p2, p3 = (self.values_km[i + j] for j in (-1, 0, 1, 2))
        # Lagrange basis on nodes -1, 0, 1, 2.
        return (p0 * (-x * (x - 1) * (x - 2) / 6) + p1 * ((x + 1) * (x - 1) * (x - 2) / 2)
                + p2 * (-(x + 1) * x * (x - 2) / 2) + p3 * ((x + 1) * x * (x - 1) / 6))


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def shadow_angles(r_km: np.ndarray, sun_km: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Apparent radii of Sun and Earth and their separation, seen from the satellite.

    Parameters
    ----------
    r_km : ndarray, shape (..., n, 3)
        Satellite positions (geocentric) [km].
    sun_km : ndarray, shape (n, 3)
        Geocentric Sun [km] in the same frame.

    Returns
    -------
    sun_radius_rad, earth_radius_rad, separation_rad : ndarray, shape (..., n)
    """
    to_sun = sun_km - r_km
    d_sun = np.linalg.norm(to_sun, axis=-1)
    d_earth = np.linalg.norm(r_km, axis=-1)
    a = np.arcsin(SUN_RADIUS_KM / d_sun)
    with np.errstate(invalid="ignore"):
        b = np.arcsin(np.minimum(EARTH_RADIUS_KM / d_earth, 1.0))
    cos_c = np.einsum("...i,...i->...", to_sun, -r_km) / (d_sun * d_earth)
    c = np.arccos(np.clip(cos_c, -1.0, 1.0))
    return a, b, c


def visible_disk_fraction(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Fraction of a disk of radius ``a`` not covered by a disk of radius ``b`` at distance ``c``.

    Flat overlapping-circles area (Montenbruck & Gill, *Satellite Orbits*, Sec. 3.4.2):
    ``A = a^2 acos(x/a) + b^2 acos((c - x)/b) - c y`` with ``x = (c^2 + a^2 - b^2)/(2c)``,
    ``y = sqrt(a^2 - x^2)``.  All angles [rad].
    """
    a, b, c = np.broadcast_arrays(*(np.asarray(z, dtype=float) for z in (a, b, c)))
    out = np.ones(a.shape)
    out[c <= b - a] = 0.0                                      # umbra
    annular = c <= a - b                                       # Earth inside the Sun's disk
    out[annular] = 1.0 - (b[annular] / a[annular]) ** 2
    part = (c < a + b) & (c > np.abs(a - b))
    aa, bb, cc = a[part], b[part], c[part]
    x = (cc**2 + aa**2 - bb**2) / (2 * cc)
    y = np.sqrt(np.maximum(aa**2 - x**2, 0.0))
    area = (aa**2 * np.arccos(np.clip(x / aa, -1, 1))
            + bb**2 * np.arccos(np.clip((cc - x) / bb, -1, 1)) - cc * y)
    out[part] = 1.0 - area / (math.pi * aa**2)
    out[np.isnan(a) | np.isnan(b) | np.isnan(c)] = np.nan
    return out


def sunlit_fraction(r_km: np.ndarray, sun_km: np.ndarray, model: str = "conical") -> np.ndarray:
    """Fraction of the solar disk visible from the satellite (1 = full Sun, 0 = umbra).

    ``conical``: umbra/penumbra from the apparent disks (spherical Earth of radius
    6378.135 km, no atmosphere).  ``cylindrical``: 0 or 1, shadow = the cylinder of
    Earth radius behind the Earth.
    """
    if model == "conical":
        return visible_disk_fraction(*shadow_angles(r_km, sun_km))
    if model == "cylindrical":
        g = shadow_function_km(r_km, sun_km, "cylindrical")
        return np.where(np.isnan(g), np.nan, (g >= 0).astype(float))
    raise ValueError(f"shadow model {model!r}; expected 'conical' or 'cylindrical'")


def shadow_function_km(r_km: np.ndarray, sun_km: np.ndarray, model: str = "conical") -> np.ndarray:
    """A continuous function whose zeros are eclipse entry/exit (> 0 sunlit).

    ``conical``: (separation - Earth apparent radius) [rad]: zero when the Sun's centre
    touches the Earth's limb (mid-penumbra; the same boundary as skyfield's ``is_sunlit``).
    ``cylindrical``: distance from the shadow axis - Earth radius on the night side [km].
    """
    if model == "conical":
        _, b, c = shadow_angles(r_km, sun_km)
        return c - b
    s = _unit(sun_km)
    along = np.einsum("...i,...i->...", r_km, s)
    perp = np.linalg.norm(r_km - along[..., None] * s, axis=-1)
    # At along = 0, perp = |r|: both branches agree, so g is continuous.
    return np.where(along >= 0, np.linalg.norm(r_km, axis=-1), perp) - EARTH_RADIUS_KM
