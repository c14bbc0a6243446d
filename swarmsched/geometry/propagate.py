"""SGP4 propagation of several satellites at once, with per-sample error codes.

``SatrecArray.sgp4`` runs the C++ SGP4 over satellites x times in one call.  A sample
that sgp4 cannot compute (decayed, eccentricity out of range, ...) keeps its error code
(see ``sgp4.api.SGP4_ERRORS``) and NaN position/velocity; the rest of the run goes on.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np
from sgp4.api import Satrec, SatrecArray


def propagate(satrecs: Sequence[Satrec], jd: np.ndarray, fr: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """TEME position and velocity of every satellite at every time.

    Parameters
    ----------
    satrecs : sequence of Satrec
    jd, fr : ndarray, shape (n,)
        Split Julian date (UTC).

    Returns
    -------
    error_code : ndarray of int, shape (n_sat, n)
        0 = ok; else the sgp4 error code.
    r_teme_km : ndarray, shape (n_sat, n, 3)
        Position [km], NaN where ``error_code != 0``.
    v_teme_km_s : ndarray, shape (n_sat, n, 3)
        Velocity [km/s], NaN where ``error_code != 0``.
    """
    jd = np.ascontiguousarray(jd, dtype=float)
    fr = np.ascontiguousarray(fr, dtype=float)
    e, r, v = SatrecArray(list(satrecs)).sgp4(jd, fr)
    e = e.astype(int)
    # A decayed sample can still carry a finite (meaningless) state: blank it.
    bad = e != 0
    r[bad] = np.nan
    v[bad] = np.nan
    return e, r, v


def propagate_one(satrec: Satrec, jd: np.ndarray, fr: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One satellite at arbitrary times (for event refinement): shapes (n,), (n,3), (n,3)."""
    e, r, v = satrec.sgp4_array(np.ascontiguousarray(jd, dtype=float),
                                np.ascontiguousarray(fr, dtype=float))
    e = e.astype(int)
    r[e != 0] = np.nan
    v[e != 0] = np.nan
    return e, r, v


#: Below this geodetic height a satellite has re-entered, whatever sgp4 still returns [km]
#: (the Karman line; sgp4 itself stopped flagging "underground" states, its old error 5).
MIN_ALTITUDE_KM = 100.0
#: WGS-84 equatorial radius [km] and flattening, for the height of a propagated state.
_WGS84_A_KM, _WGS84_F = 6378.137, 1.0 / 298.257223563
#: Step of the coarse propagation ``validate`` runs over a scenario's horizon [s].
COARSE_STEP_S = 60.0


def altitude_km(r_km: np.ndarray) -> np.ndarray:
    """Height above the WGS-84 ellipsoid of inertial or Earth-fixed positions [km], to ~0.1 km.

    The ellipsoid radius at the geocentric latitude is ``a (1 - f sin^2 phi)`` to first order
    in the flattening, which is ample for a re-entry threshold.
    """
    norm = np.linalg.norm(r_km, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        sin_lat = np.where(norm > 0, r_km[..., 2] / np.where(norm > 0, norm, 1.0), 0.0)
    return norm - _WGS84_A_KM * (1.0 - _WGS84_F * sin_lat**2)


def failed_samples(error_code: np.ndarray, r_km: np.ndarray) -> np.ndarray:
    """Samples that cannot be planned on: an sgp4 error, a non-finite state, or a height below
    :data:`MIN_ALTITUDE_KM` (shape of ``error_code``)."""
    finite = np.all(np.isfinite(r_km), axis=-1)
    with np.errstate(invalid="ignore"):
        low = altitude_km(np.where(finite[..., None], r_km, _WGS84_A_KM)) < MIN_ALTITUDE_KM
    return (error_code != 0) | ~finite | low


def failure_reason(error_code: int, r_km: np.ndarray) -> str:
    """sgp4's own words for one failed sample (``sgp4.api.SGP4_ERRORS``), or the height it fell to."""
    from sgp4.api import SGP4_ERRORS

    if error_code:
        return f"sgp4 error {int(error_code)}: {SGP4_ERRORS.get(int(error_code), 'unknown error')}"
    if not np.all(np.isfinite(r_km)):
        return "sgp4 returned a non-finite position"
    return (f"height {float(altitude_km(np.asarray(r_km))):.1f} km, below {MIN_ALTITUDE_KM:g} km: "
            "the satellite has re-entered")


def first_failures(satrecs: Sequence[Satrec], jd: np.ndarray, fr: np.ndarray
                   ) -> list[tuple[int, int, str]]:
    """``(satellite index, first failed sample, reason)`` of each satellite that fails somewhere.

    A satellite whose record sgp4 could not even initialise (``Satrec.error``) fails at sample 0.
    """
    out = []
    good = []
    for i, sat in enumerate(satrecs):
        if getattr(sat, "error", 0):
            out.append((i, 0, failure_reason(int(sat.error), np.zeros(3))))
        else:
            good.append(i)
    if good:
        e, r, _ = propagate([satrecs[i] for i in good], jd, fr)
        bad = failed_samples(e, r)
        for row, i in enumerate(good):
            hits = np.flatnonzero(bad[row])
            if hits.size:
                k = int(hits[0])
                out.append((i, k, failure_reason(int(e[row, k]), r[row, k])))
    return sorted(out)
