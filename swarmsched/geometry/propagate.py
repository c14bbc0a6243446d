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
