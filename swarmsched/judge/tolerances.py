"""Every tolerance of the judges and of the solvers' own acceptance tests, with its reason.

A judge records a violation only beyond these; a solver that checks its own plan (a
fallback, a kept plan) uses the same ones, so nothing is accepted by one side and refused
by the other.  Units are in the names (``_S``, ``_J``, ``_BITS``); ``REL_TOL`` and the
shares are fractions.
"""
from __future__ import annotations

from swarmsched.geometry.access import EVENT_TOL_S

__all__ = ["REL_TOL", "ABS_TOL_BITS", "ABS_TOL_J", "SHARE_TOL", "TX_USED_SHARE", "WINDOW_TOL_S",
           "FILE_TIME_S", "COMMAND_TIME_TOL_S", "RATE_REL_TOL", "energy_tol_j"]

#: Relative tolerance on decisions before a violation is recorded.  HiGHS and Clarabel meet
#: constraints to ~1e-7 in the scaled units (Mbit, kJ), i.e. 0.1 bit and 0.1 mJ; 1e-6 of the
#: bound (plus an absolute floor) is well above that and far below anything physical (1e-6
#: of a 100 kJ battery is 0.1 J).
REL_TOL = 1e-6
#: Absolute floor of a bit check [bit]: one bit, above the solvers' 0.1 bit.
ABS_TOL_BITS = 1.0
#: Absolute floor of an energy check [J]: 10 mJ, above the solvers' 0.1 mJ.
ABS_TOL_J = 1e-2
#: Tolerance on a share of a step (duty, transmit time, visibility) [fraction]: the solvers'
#: feasibility tolerance in a fraction of one step.
SHARE_TOL = 1e-6
#: Transmit share of a step below which a pass is not used [fraction]: solver round-off, not
#: a keyed radio.
TX_USED_SHARE = 1e-9
#: Time tolerance between the step model's access windows and the 1 s judges' [s]: both
#: are refined independently, each edge to ``EVENT_TOL_S``.
WINDOW_TOL_S = 2.0 * EVENT_TOL_S
#: Resolution of the times of ``commands.csv`` [s]: the millisecond it is written to.
FILE_TIME_S = 1e-3
#: Time tolerance of ``swarmsched check`` [s]: the file's millisecond plus both edges of a
#: refined window.
COMMAND_TIME_TOL_S = FILE_TIME_S + WINDOW_TOL_S
#: Relative tolerance of a commanded rate against its listed value (the file's float
#: round-off).
RATE_REL_TOL = 1e-6


def energy_tol_j(capacity_j):
    """Energy tolerance of a battery of ``capacity_j`` [J]: ``REL_TOL`` of it plus ``ABS_TOL_J``."""
    return REL_TOL * capacity_j + ABS_TOL_J
