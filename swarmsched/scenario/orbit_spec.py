"""Sanity checks of an orbit as written (TLE, OMM, elements).  Building the
sgp4 ``Satrec`` is the geometry package's job; here we only refuse orbits that
cannot be right, each with a clear reason."""
from __future__ import annotations

import math

from swarmsched.constants import EARTH_MU_KM3_S2, EARTH_RADIUS_KM
from swarmsched.errors import Problem
from swarmsched.geometry.orbits import epoch_utc
from swarmsched.geometry.timegrid import iso_utc

__all__ = ["EARTH_RADIUS_KM", "tle_checksum", "check_tle", "check_elements", "check_omm",
           "sma_from_mean_motion_km", "ELEMENT_SET_WARN_AGE_DAYS", "ELEMENT_SET_MAX_AGE_DAYS",
           "StaleElementsWarning", "check_element_age", "element_set_epoch", "allow_stale_default"]


def tle_checksum(line: str) -> int:
    """Modulo-10 checksum of the first 68 characters: digits count, '-' counts 1."""
    return sum(int(c) if c.isdigit() else 1 if c == "-" else 0 for c in line[:68]) % 10


def sma_from_mean_motion_km(mean_motion_rev_day: float) -> float:
    """Semi-major axis from the mean motion by Kepler's third law [km] (WGS-72 mu, as sgp4)."""
    n_rad_s = mean_motion_rev_day * 2.0 * math.pi / 86400.0
    return (EARTH_MU_KM3_S2 / n_rad_s**2) ** (1.0 / 3.0)


def _perigee(file, field, a_km, e):
    perigee_km = a_km * (1.0 - e)
    if perigee_km <= EARTH_RADIUS_KM:
        return [Problem(file, field, round(perigee_km - EARTH_RADIUS_KM, 3),
                        f"perigee altitude a*(1-e) - {EARTH_RADIUS_KM} km > 0 km (the perigee is below the Earth's surface)")]
    return []


def _char_name(char: str, index: int) -> str:
    """``U+2212 MINUS SIGN at column 54`` (columns counted from 1, as in the TLE format)."""
    import unicodedata

    return f"U+{ord(char):04X} {unicodedata.name(char, 'control character')} at column {index + 1}"


def check_tle(file: str, field: str, lines: list[str]) -> list[Problem]:
    """Line length (69), line numbers, checksums, matching catalogue numbers, eccentricity, perigee."""
    problems: list[Problem] = []
    # Trailing blanks / line ends are harmless (a line ends with its checksum digit).
    l1, l2 = lines[-2].rstrip(), lines[-1].rstrip()
    for i, line in enumerate((l1, l2)):
        bad = next((k for k, c in enumerate(line) if not (" " <= c <= "~")), None)
        if bad is not None:
            problems.append(Problem(file, f"{field}[{len(lines) - 2 + i}]", _char_name(line[bad], bad),
                                    "ASCII text (a TLE is plain ASCII: '-' for a minus sign, "
                                    "blanks rather than tabs)"))
    if problems:
        return problems
    for i, (line, number) in enumerate(((l1, "1"), (l2, "2"))):
        at = f"{field}[{len(lines) - 2 + i}]"
        if len(line) != 69:
            problems.append(Problem(file, at, f"{len(line)} characters", "a TLE line of exactly 69 characters"))
            continue
        if line[0] != number or line[1] != " ":
            problems.append(Problem(file, at, line[:2], f"a line starting with '{number} '"))
            continue
        if not line[68].isdigit() or int(line[68]) != tle_checksum(line):
            problems.append(Problem(file, at, f"checksum {line[68]}",
                                    f"checksum {tle_checksum(line)} (mod-10 sum of digits, '-' = 1)"))
    if problems:
        return problems
    if l1[2:7] != l2[2:7]:
        problems.append(Problem(file, f"{field}[{len(lines) - 1}]", l2[2:7].strip(),
                                f"the catalogue number of line 1 ({l1[2:7].strip()})"))
    try:
        e = float("0." + l2[26:33].strip())
        n = float(l2[52:63])
    except ValueError:
        return problems + [Problem(file, f"{field}[{len(lines) - 1}]", l2[26:63], "numeric eccentricity and mean motion")]
    if n <= 0:
        return problems + [Problem(file, f"{field}[{len(lines) - 1}]", n, "a mean motion > 0 rev/day")]
    try:
        from sgp4.api import Satrec
        Satrec.twoline2rv(l1, l2)
    except Exception as error:  # sgp4 raises ValueError with its own text
        problems.append(Problem(file, field, str(error)[:60], "a TLE sgp4 can read"))
    return problems + _perigee(file, field, sma_from_mean_motion_km(n), e)


def check_elements(file: str, field: str, el) -> list[Problem]:
    problems: list[Problem] = []
    given = [k for k in ("semi_major_axis_km", "altitude_km") if getattr(el, k) is not None]
    if len(given) != 1:
        problems.append(Problem(file, field, given or "neither",
                                "exactly one of semi_major_axis_km and altitude_km"))
        return problems
    return _perigee(file, f"{field}.{given[0]}", el.sma_km, el.eccentricity)


def check_omm(file: str, field: str, omm) -> list[Problem]:
    return _perigee(file, f"{field}.MEAN_MOTION", sma_from_mean_motion_km(omm.MEAN_MOTION), omm.ECCENTRICITY)


# --------------------------------------------------------------------------- element-set age
#: Age of a TLE / OMM at the start of the horizon above which loading warns [day].
#: A LEO element set predicts the position to about a kilometre at its epoch, and the error
#: grows by one to a few kilometres a day, mostly along track, from the drag SGP4 cannot
#: know (Kelso, "Validation of SGP4 and IS-GPS-200D against GPS precision ephemerides",
#: AAS 07-127, 2007).  Past three days that is some ten kilometres, a second or more of
#: pass timing, and growing: good enough for power, worth a fresh element set for a pass plan.
ELEMENT_SET_WARN_AGE_DAYS = 3.0
#: Age above which an element set is refused unless the user allows it (``--allow-stale``)
#: [day].  After two weeks the along-track error of a LEO element set reaches tens to
#: hundreds of kilometres (a minute of pass timing and more; a CubeSat may have decayed),
#: so the passes a plan counts on are not the ones the satellite will fly.
ELEMENT_SET_MAX_AGE_DAYS = 14.0
#: Environment variable that lifts the refusal (set by the command line's ``--allow-stale``,
#: and read by every process that loads the scenario, Dask workers included).
ALLOW_STALE_ENV = "SWARMSCHED_ALLOW_STALE"


class StaleElementsWarning(UserWarning):
    """An element set older than :data:`ELEMENT_SET_WARN_AGE_DAYS` at the start of the horizon."""


def allow_stale_default() -> bool:
    """Whether stale element sets are allowed when the caller does not say (the environment)."""
    import os

    return os.environ.get(ALLOW_STALE_ENV, "") not in ("", "0")


def element_set_epoch(orbit):
    """Epoch (aware UTC datetime) of a TLE or OMM orbit; None for mean elements (a design orbit)."""
    from datetime import timezone

    if orbit.tle is not None:
        from sgp4.api import Satrec

        return epoch_utc(Satrec.twoline2rv(orbit.tle[-2].rstrip(), orbit.tle[-1].rstrip()))
    if orbit.omm is not None:
        epoch = orbit.omm.EPOCH
        return epoch.replace(tzinfo=timezone.utc) if epoch.tzinfo is None else epoch.astimezone(timezone.utc)
    return None


def check_element_age(file: str, field: str, orbit, start_utc, allow_stale: bool) -> tuple[list[Problem], list[str]]:
    """``(problems, warnings)`` of the age of a TLE / OMM at ``start_utc``.

    The age is ``|start_utc - epoch|``: propagating backwards is no more accurate than
    forwards.  Refused above :data:`ELEMENT_SET_MAX_AGE_DAYS` (unless ``allow_stale``),
    a warning above :data:`ELEMENT_SET_WARN_AGE_DAYS`.
    """
    epoch = element_set_epoch(orbit)
    if epoch is None:
        return [], []
    age_days = (start_utc - epoch).total_seconds() / 86400.0
    where = f"{field} ({orbit.from_file})" if orbit.from_file else field
    said = f"epoch {iso_utc(epoch)}, {abs(age_days):.1f} days {'before' if age_days >= 0 else 'after'} start_utc"
    if abs(age_days) > ELEMENT_SET_MAX_AGE_DAYS and not allow_stale:
        return [Problem(file, where, said,
                        f"an element set at most {ELEMENT_SET_MAX_AGE_DAYS:g} days from start_utc "
                        "(SGP4 errors grow by km per day; fetch a fresh one, or --allow-stale to fly it anyway)")], []
    if abs(age_days) > ELEMENT_SET_WARN_AGE_DAYS:
        return [], [f"{file}: {where}: element set {said}; its position error grows by km per day "
                    f"(warned above {ELEMENT_SET_WARN_AGE_DAYS:g} days, refused above {ELEMENT_SET_MAX_AGE_DAYS:g})"]
    return [], []
