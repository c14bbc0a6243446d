"""Attitude profiles: body -> inertial rotation per step, vectorised.

Every profile is STK's *aligned and constrained* attitude: a primary body axis exactly on a
primary direction, and a secondary body axis as close as the primary allows to a secondary
direction (:func:`aligned_constrained`).  The profiles of seed 000 Sec. V (SWARM-EX body
frame: instruments on -Z, array normal and GNSS patch on -Y, X-band patch on +Y):

``sun``       array normal -> Sun; instrument (or ``secondary_axis``) toward ``secondary_target``:
              ``velocity`` (default), ``nadir`` or ``zenith`` (STK's "Sun alignment with nadir
              constraint").
``ram``       instrument -> velocity; array normal toward the Sun.
``nadir``     ``axis`` (default instrument) -> -r; array normal toward the Sun.
``zenith``    ``axis`` (default GNSS, else array normal) -> r; instrument toward velocity.
``gs-track``  ``axis`` (a body vector or a radio name; default the X-band boresight, +Y) ->
              nearest station above its mask; array toward the Sun (instrument toward
              velocity when the array is opposite the axis); ``sun`` while none is visible.
``psi-cone``  Eq. 5-17: instrument within ``psi_deg`` (30) of ram, in the Sun-velocity plane and
              as close to 90 deg from the Sun as the cone allows; array normal toward the Sun.
              ``no_roll: true`` adds the Eq. 18 limit (below), ``target: station`` replaces the
              Sun by the anti-station vector when a station is above ``min_elevation_deg``.
``phi-cone``  Eq. 19-20: array/GNSS normal within ``phi_deg`` (30) of zenith, as close to the Sun
              as the cone allows; instrument on ram (``lp_on: true``, default) or on z x S.
``sci``       Algorithms 1-2: X-band station pointing above 5 deg (psi-cone with S -> -G), else
              ram/zenith in eclipse, else psi-cone with the no-roll limit.
``ognc``      Algorithms 3-4: the same with the phi-cone.
``tumble``    uncontrolled; power is the orbit average over uniformly random attitudes
              (:mod:`swarmsched.power.generation`); the matrix returned is the identity.
``none``      no attitude (array not generating, e.g. stowed); identity, zero power.

Geometry notes (derived here, tested in ``tests/test_attitude.py``):

* psi-cone.  Let ``a = angle(S, v)`` and rotate v in the (v, S) plane toward the Sun by
  ``delta = clip(a - 90, -psi, psi)``.  Then ``angle(L, S) = a - delta`` and the array
  incidence is ``theta = max(0, |a - 90| - psi)``: zero in cases II-III
  (``90 - psi <= a < 90 + psi``), ``(90 - psi) - a`` in case I and ``a - (90 + psi)`` in case IV
  (``cos theta`` = ``sin(a + psi)`` resp. ``sin(a - psi)``, the denominators of Eq. 6 and 15).
  In the paper's form ``L = v - x S`` this is ``x = +x_I`` (case I, away from the Sun),
  ``x = cos a`` (II and III) and ``x = -x_IV`` (case IV, toward the Sun).  The printed Eq. 13
  and 16 (and Eq. 17 rows III-IV) carry ``-`` where the geometry needs ``+``:
  ``L_III = v + sin(a - 90) S`` and ``L_IV = v + [sin psi / sin(a - psi)] S``; with the printed
  signs L would move away from 90 deg off the Sun in cases III-IV.
* Eq. 18.  By the law of sines ``S + [sin(SZ - 60)/sin 60] z`` is the Sun direction rotated
  toward zenith until it is exactly 60 deg from zenith: the Sun's "shadow" clamped to a
  60 deg cone about zenith (and only meaningful for ``SZ > 60``, the condition of
  Algorithm 2).  We use that clamped vector in place of S for *both* the cone vector L and
  the array constraint; then the spacecraft never flips when the Sun crosses the horizon
  (with S itself, L jumps by 2 psi and the array by 180 - 2 psi as S passes through -v).  This
  reproduces the paper's psi-cone = phi-cone at beta 0 (Table 7, 21.95 W both), which it
  states was computed with this limit on.
* Eq. 19 is the Sun direction clamped to a phi-cone about zenith,
  ``zeta = z + [sin phi / sin(SZ - phi)] S`` (the "``z - x S``" of the statements before it has
  the opposite sign of the equation; the equation is right).
* X-band pointing (Alg. 1 and 3): the Sun is replaced by ``-G`` (G = unit vector to the
  station) in the cone vector *and* in the array constraint, as the text says ("identical
  solution ... with the Sun vector replaced by -G", maximising X-band alignment).  Algorithm 2
  as printed keeps -Y on the Sun (day) or zenith (night) during a pass, which would not aim the
  +Y patch at the station; we follow the text.  For OGNC with the LP off the secondary is
  ``z x (-G)`` during a pass (Alg. 4 names only ``z x S``).  The paper writes the angle as ``angle(G, V)``; the geometry needs
  ``angle(-G, V) = 180 - angle(G, V)`` (as it writes for Alg. 3), which the vector construction
  uses automatically.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from swarmsched.errors import InputError

#: Profile names (same list as ``swarmsched.scenario.ATTITUDE_PROFILES``).
PROFILES = ("sun", "ram", "nadir", "zenith", "gs-track", "psi-cone", "phi-cone",
            "sci", "ognc", "tumble", "none")

#: Default psi (FIPEX cone off ram) and phi (GNSS cone off zenith) [deg] (seed 000 Sec. V-E, V-I).
PSI_DEFAULT_DEG = 30.0
PHI_DEFAULT_DEG = 30.0
#: X-band pointing above this station elevation [deg] (seed 000 Sec. V-G, Alg. 1).
DOWNLINK_MIN_ELEVATION_DEG = 5.0
#: No-roll limit: below this |beta| and above this Sun-zenith angle [deg] (seed 000 Eq. 18).
NO_ROLL_BETA_DEG = 20.0
NO_ROLL_SZA_DEG = 60.0
#: Directions the secondary axis of ``sun`` can be constrained toward.
SUN_SECONDARY_TARGETS = ("velocity", "nadir", "zenith")

_EPS = 1e-9


@dataclass(frozen=True)
class BodyFrame:
    """Body axes (unit vectors) the profiles point; SWARM-EX defaults (seed 000 Fig. 1)."""

    instrument_axis: tuple = (0.0, 0.0, -1.0)
    array_normal: tuple = (0.0, -1.0, 0.0)
    gnss_axis: tuple = (0.0, -1.0, 0.0)
    xband_axis: tuple = (0.0, 1.0, 0.0)

    def axis(self, name: str) -> np.ndarray:
        return _unit_body(getattr(self, name), f"body_frame.{name}")


def body_frame_from(obj: Any = None, xband_axis: Any = None) -> BodyFrame:
    """A :class:`BodyFrame` from a model's ``body_frame`` (duck-typed), or the SWARM-EX default."""
    if obj is None:
        base = BodyFrame()
    elif isinstance(obj, BodyFrame):
        base = obj
    else:
        get = (lambda k: obj.get(k)) if isinstance(obj, Mapping) else (lambda k: getattr(obj, k, None))
        inst = get("instrument_axis") or BodyFrame.instrument_axis
        arr = get("array_normal") or BodyFrame.array_normal
        gnss = get("gnss_axis") or arr
        base = BodyFrame(tuple(inst), tuple(arr), tuple(gnss), tuple(-np.asarray(arr, float)))
    if xband_axis is not None:
        base = BodyFrame(base.instrument_axis, base.array_normal, base.gnss_axis, tuple(xband_axis))
    return base


# ----------------------------------------------------------------------------- vector helpers
def _unit_body(v: Any, field: str) -> np.ndarray:
    a = np.asarray(v, dtype=float).reshape(3)
    n = np.linalg.norm(a)
    if not np.isfinite(n) or n < _EPS:
        raise InputError.one("attitude", field, list(a), "a non-zero 3-vector")
    return a / n


def unit(v: np.ndarray) -> np.ndarray:
    """Rows of ``v`` normalised (zero rows stay zero) [-], shape of ``v``."""
    v = np.asarray(v, dtype=float)
    n = np.sqrt(np.einsum("...i,...i->...", v, v))[..., None]
    return v / np.where(n < _EPS, 1.0, n)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("...i,...i->...", a, b)


def _angle_rad(a: np.ndarray, b: np.ndarray, *, units: bool = False) -> np.ndarray:
    if not units:
        a, b = unit(a), unit(b)
    return np.arccos(np.clip(_dot(a, b), -1.0, 1.0))


def _perp_toward(axis: np.ndarray, target: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    """Unit vector perpendicular to unit ``axis`` in the (axis, target) plane toward ``target``;
    ``fallback``'s perpendicular part where target is (anti)parallel to axis."""
    e = target - _dot(target, axis)[..., None] * axis
    bad = _dot(e, e) < 1e-14
    if np.any(bad):
        f = fallback - _dot(fallback, axis)[..., None] * axis
        e = np.where(bad[..., None], f, e)
    return unit(e)


def rotate_toward(axis: np.ndarray, target: np.ndarray, angle_rad: np.ndarray,
                  fallback: np.ndarray) -> np.ndarray:
    """Unit ``axis`` rotated by ``angle_rad`` (signed, + toward ``target``) in their plane."""
    e = _perp_toward(axis, target, fallback)
    ang = np.asarray(angle_rad)[..., None]
    return np.cos(ang) * axis + np.sin(ang) * e


def clamp_to_cone(center: np.ndarray, target: np.ndarray, half_angle_rad: float,
                  fallback: np.ndarray) -> np.ndarray:
    """``target`` where it lies within ``half_angle_rad`` of ``center``, else the cone edge
    nearest to it (``center`` rotated toward ``target`` by the half angle): seed 000 Eq. 19
    (phi-cone off zenith) and Eq. 18 (the 60 deg "shadow" of the Sun)."""
    cos_ang = _dot(center, target)
    out = unit(target)
    # Only the rows outside the cone need the rotation (cheaper than computing all and masking).
    idx = np.nonzero(cos_ang < np.cos(half_angle_rad))[0]
    if idx.size:
        fb = np.broadcast_to(fallback, center.shape)
        out[idx] = rotate_toward(center[idx], target[idx], np.full(idx.size, half_angle_rad), fb[idx])
    return out


def psi_cone_vector(v_hat: np.ndarray, target: np.ndarray, psi_rad: float,
                    fallback: np.ndarray) -> np.ndarray:
    """Seed 000 Eq. 17 built geometrically: the unit vector L within ``psi_rad`` of ``v_hat``,
    in the (v, target) plane, as close to 90 deg from ``target`` as the cone allows."""
    a = _angle_rad(v_hat, target, units=True)
    delta = np.clip(a - np.pi / 2, -psi_rad, psi_rad)
    return rotate_toward(v_hat, target, delta, fallback)


@dataclass
class Triad:
    """An aligned-and-constrained attitude kept as its two triads: ``R = [p i2 i3] body^T``.

    ``body (3, 3)`` columns b1 = primary, b2 = primary x secondary (unit), b3 = b1 x b2;
    ``p, i2, i3 (n, 3)`` the inertial triad.  Keeping the factors (instead of the (n, 3, 3)
    product) makes inertial -> body of one vector three dot products.
    """

    body: np.ndarray
    p: np.ndarray
    i2: np.ndarray
    i3: np.ndarray

    def matrix(self) -> np.ndarray:
        """Body -> inertial rotation matrices (n, 3, 3)."""
        inertial = np.stack([self.p, self.i2, self.i3], axis=-1)
        return np.einsum("nij,kj->nik", inertial, self.body)

    def to_body(self, vec: np.ndarray) -> np.ndarray:
        """Inertial vectors (n, 3) in the body frame, ``R^T vec``."""
        d = np.stack([_dot(vec, self.p), _dot(vec, self.i2), _dot(vec, self.i3)], axis=-1)
        return d @ self.body.T

    def cosines(self, vec: np.ndarray, axes_body: np.ndarray) -> np.ndarray:
        """``(R a_k) . vec`` for body axes ``a_k`` (k, 3): (n, k), without forming R."""
        e = np.asarray(axes_body, float) @ self.body          # (k, 3): a_k in the b1 b2 b3 basis
        d0, d1, d2 = _dot(vec, self.p), _dot(vec, self.i2), _dot(vec, self.i3)
        return d0[:, None] * e[:, 0] + d1[:, None] * e[:, 1] + d2[:, None] * e[:, 2]


@dataclass
class Blend:
    """``first`` where ``mask`` else ``second`` (e.g. station tracking, else Sun pointing)."""

    mask: np.ndarray
    first: Any
    second: Any

    def matrix(self) -> np.ndarray:
        return np.where(self.mask[:, None, None], self.first.matrix(), self.second.matrix())

    def to_body(self, vec: np.ndarray) -> np.ndarray:
        return np.where(self.mask[:, None], self.first.to_body(vec), self.second.to_body(vec))

    def cosines(self, vec: np.ndarray, axes_body: np.ndarray) -> np.ndarray:
        return np.where(self.mask[:, None], self.first.cosines(vec, axes_body), self.second.cosines(vec, axes_body))


@dataclass
class Identity:
    """Body = inertial (``tumble``, ``none``)."""

    n: int

    def matrix(self) -> np.ndarray:
        return np.broadcast_to(np.eye(3), (self.n, 3, 3)).copy()

    def to_body(self, vec: np.ndarray) -> np.ndarray:
        return np.asarray(vec, float).copy()

    def cosines(self, vec: np.ndarray, axes_body: np.ndarray) -> np.ndarray:
        return np.asarray(vec, float) @ np.asarray(axes_body, float).T


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def triad(primary_body: Any, primary_dir: np.ndarray, secondary_body: Any,
          secondary_dir: np.ndarray, fallback_dir: np.ndarray | None = None) -> Triad:
    """The :class:`Triad` of :func:`aligned_constrained` (same arguments)."""
    pb = _unit_body(primary_body, "primary_body")
    sb = _unit_body(secondary_body, "secondary_body")
    b2 = np.cross(pb, sb)
    if np.linalg.norm(b2) < 1e-9:
        raise InputError.one("attitude", "secondary_body", list(sb), "a body axis not parallel to the primary axis")
    b2 /= np.linalg.norm(b2)
    b3 = np.cross(pb, b2)
    body = np.stack([pb, b2, b3], axis=1)                       # columns b1 b2 b3

    p = unit(np.asarray(primary_dir, dtype=float))
    s = np.asarray(secondary_dir, dtype=float)
    i2 = _cross(p, s)
    n2 = np.sqrt(_dot(i2, i2))
    bad = n2 < 1e-9 * np.maximum(np.sqrt(_dot(s, s)), 1.0)
    if np.any(bad):
        fb = fallback_dir if fallback_dir is not None else _any_perp(p)
        i2_fb = _cross(p, np.broadcast_to(fb, p.shape))
        bad_fb = np.sqrt(_dot(i2_fb, i2_fb)) < 1e-9
        if np.any(bad & bad_fb):
            i2_fb = np.where(bad_fb[..., None], _cross(p, _any_perp(p)), i2_fb)
        i2 = np.where(bad[..., None], i2_fb, i2)
    i2 = unit(i2)
    return Triad(body, p, i2, _cross(p, i2))


def aligned_constrained(primary_body: Any, primary_dir: np.ndarray, secondary_body: Any,
                        secondary_dir: np.ndarray, fallback_dir: np.ndarray | None = None) -> np.ndarray:
    """Body -> inertial rotation matrices, STK's aligned-and-constrained attitude (TRIAD).

    Parameters
    ----------
    primary_body, secondary_body : array_like, shape (3,)
        Body axes (normalised here; must not be parallel).
    primary_dir, secondary_dir : ndarray, shape (n, 3)
        Inertial directions (any length > 0).  The primary body axis lands exactly on
        ``primary_dir``; the secondary body axis lies in the plane of ``primary_dir`` and
        ``secondary_dir``, on the side of ``secondary_dir`` (as close as possible to it).
    fallback_dir : ndarray, shape (n, 3), optional
        Secondary direction used where ``secondary_dir`` is parallel to ``primary_dir``.

    Returns
    -------
    R : ndarray, shape (n, 3, 3)
        Orthonormal, det +1, ``R @ b_body = b_inertial``.
    """
    return triad(primary_body, primary_dir, secondary_body, secondary_dir, fallback_dir).matrix()


def _any_perp(p: np.ndarray) -> np.ndarray:
    """A vector not parallel to each row of ``p`` (the axis of its smallest component)."""
    idx = np.argmin(np.abs(p), axis=-1)
    return np.eye(3)[idx]


# ----------------------------------------------------------------------------- options
def _opt_angle(options: Mapping, key: str, default: float) -> float:
    value = options.get(key, default)
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InputError.one("attitude_options", key, value, "an angle in [0, 90] deg") from None
    if not (0.0 <= x <= 90.0):
        raise InputError.one("attitude_options", key, value, "an angle in [0, 90] deg")
    return x


def _opt_bool(options: Mapping, key: str, default: bool) -> bool:
    value = options.get(key, default)
    if isinstance(value, bool):
        return value
    if isinstance(value, str) and value.lower() in ("true", "false", "yes", "no", "1", "0"):
        return value.lower() in ("true", "yes", "1")
    raise InputError.one("attitude_options", key, value, "true or false")


_KNOWN_OPTIONS = {
    "sun": {"secondary_axis", "secondary_target"}, "ram": {"no_roll", "no_roll_beta_deg", "no_roll_sza_deg"},
    "nadir": {"axis"}, "zenith": {"axis"},
    "gs-track": {"axis", "radio", "min_elevation_deg"},
    "psi-cone": {"psi_deg", "lambda_deg", "no_roll", "target", "min_elevation_deg", "radio",
                 "no_roll_beta_deg", "no_roll_sza_deg"},
    "phi-cone": {"phi_deg", "lp_on", "target", "min_elevation_deg", "radio"},
    "sci": {"psi_deg", "lambda_deg", "no_roll", "downlink", "downlink_zero", "downlink_fraction",
            "min_elevation_deg", "radio", "no_roll_beta_deg", "no_roll_sza_deg"},
    "ognc": {"phi_deg", "lp_on", "downlink", "downlink_zero", "downlink_fraction", "min_elevation_deg", "radio"},
    "tumble": set(), "none": set(),
}


#: Options of :func:`swarmsched.power.generation.profile_power_w` valid with every controlled profile.
_POWER_OPTIONS = {"downlink_zero", "downlink_fraction", "min_elevation_deg"}


def check_profile(profile: str, options: Mapping | None = None, where: str = "attitude") -> dict:
    """Validate a profile name and its options; returns the options as a plain dict."""
    if profile not in PROFILES:
        raise InputError.one(where, "attitude", profile, "one of " + ", ".join(PROFILES))
    opts = dict(options or {})
    allowed = _KNOWN_OPTIONS[profile] | (_POWER_OPTIONS if profile not in ("tumble", "none") else set())
    unknown = set(opts) - allowed
    if unknown:
        key = sorted(unknown)[0]
        raise InputError.one(where, f"attitude_options.{key}", opts[key],
                             f"an option of {profile}: " + (", ".join(sorted(allowed)) or "none"))
    for key in ("psi_deg", "lambda_deg", "phi_deg", "no_roll_sza_deg"):
        if key in opts:
            _opt_angle(opts, key, 0.0)
    for key in ("min_elevation_deg", "no_roll_beta_deg"):
        if key in opts:
            _opt_angle(opts, key, 0.0)
    for key in ("no_roll", "lp_on", "downlink", "downlink_zero"):
        if key in opts:
            _opt_bool(opts, key, False)
    if "secondary_target" in opts and opts["secondary_target"] not in SUN_SECONDARY_TARGETS:
        raise InputError.one(where, "attitude_options.secondary_target", opts["secondary_target"],
                             " or ".join(SUN_SECONDARY_TARGETS))
    if "target" in opts and opts["target"] not in ("sun", "station"):
        raise InputError.one(where, "attitude_options.target", opts["target"], "sun or station")
    if "downlink_fraction" in opts:
        f = opts["downlink_fraction"]
        if not isinstance(f, (int, float)) or not 0.0 <= float(f) <= 1.0:
            raise InputError.one(where, "attitude_options.downlink_fraction", f, "a fraction in [0, 1]")
    # ``axis`` is a body 3-vector, or a radio name (its boresight; resolved by generation.py).
    if "axis" in opts and not isinstance(opts["axis"], str):
        _unit_body(opts["axis"], "attitude_options.axis")
    return opts


# ----------------------------------------------------------------------------- stations
@dataclass
class StationView:
    """Satellite -> station geometry for one satellite, in the inertial frame.

    ``direction_eci (n, n_station, 3)`` unit vectors from the satellite to each station,
    ``elevation_deg (n, n_station)``, ``range_km (n, n_station)``,
    ``min_elevation_deg (n_station,)`` each station's mask.
    """

    direction_eci: np.ndarray
    elevation_deg: np.ndarray
    range_km: np.ndarray
    min_elevation_deg: np.ndarray

    def nearest(self, min_elevation_deg: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``(visible (n,), direction (n, 3))`` of the nearest station above its mask (or above
        ``min_elevation_deg`` when given); direction is zero where none is visible."""
        mask = self.min_elevation_deg[None, :] if min_elevation_deg is None else min_elevation_deg
        vis = self.elevation_deg > mask
        if vis.shape[1] == 0:
            n = vis.shape[0]
            return np.zeros(n, bool), np.zeros((n, 3))
        rng = np.where(vis, self.range_km, np.inf)
        k = np.argmin(rng, axis=1)
        any_vis = vis.any(axis=1)
        d = np.take_along_axis(self.direction_eci, k[:, None, None], axis=1)[:, 0, :]
        return any_vis, np.where(any_vis[:, None], d, 0.0)


# ----------------------------------------------------------------------------- profiles
@dataclass
class Frame:
    """Per-step local directions (unit, inertial): zenith z, velocity v, Sun S."""

    z: np.ndarray
    v: np.ndarray
    s: np.ndarray
    beta_deg: np.ndarray

    @classmethod
    def of(cls, r_eci_km, v_eci_km_s, sun_eci_km) -> "Frame":
        r = np.asarray(r_eci_km, float)
        v = np.asarray(v_eci_km_s, float)
        sun = np.asarray(sun_eci_km, float)
        s = unit(sun - r)                                   # satellite -> Sun (parallax < 3e-5 rad)
        h = unit(_cross(r, v))
        beta = np.degrees(np.arcsin(np.clip(_dot(h, s), -1, 1)))
        return cls(unit(r), unit(v), s, beta)


def attitude_object(profile: str, r_eci_km: np.ndarray, v_eci_km_s: np.ndarray, sun_eci_km: np.ndarray,
                    sunlit_fraction: np.ndarray, *, options: Mapping | None = None,
                    stations: StationView | None = None, body_frame: BodyFrame | None = None,
                    frame: "Frame | None" = None):
    """Body -> inertial rotation per step for ``profile`` (see the module docstring).

    Parameters
    ----------
    r_eci_km, v_eci_km_s : ndarray, shape (n, 3)
        Satellite position [km] and velocity [km/s], inertial (TEME).
    sun_eci_km : ndarray, shape (n, 3)
        Geocentric Sun [km], same frame.
    sunlit_fraction : ndarray, shape (n,)
        1 = full Sun, 0 = umbra; "nightside" of Algorithms 1-4 is ``sunlit_fraction == 0``.
    options : mapping
        The mode's ``attitude_options``.
    stations : StationView, optional
        Station geometry for ``gs-track``, ``sci``, ``ognc`` and ``target: station``.
    body_frame : BodyFrame, optional
        Defaults to SWARM-EX's.
    frame : Frame, optional
        ``Frame.of(r, v, sun)``, when reused across profiles.

    Returns
    -------
    Triad | Blend | Identity
        ``.matrix()`` the (n, 3, 3) body -> inertial rotations, ``.to_body(vec)`` R^T vec.
    """
    opts = check_profile(profile, options)
    bf = body_frame or BodyFrame()
    f = frame if frame is not None else Frame.of(r_eci_km, v_eci_km_s, sun_eci_km)
    n = f.z.shape[0]
    lit = np.asarray(sunlit_fraction, float).reshape(n) > 0.0
    inst, arr, gnss = bf.axis("instrument_axis"), bf.axis("array_normal"), bf.axis("gnss_axis")

    if profile in ("tumble", "none"):
        return Identity(n)
    if profile == "sun":
        sec = _unit_body(opts["secondary_axis"], "attitude_options.secondary_axis") if "secondary_axis" in opts else inst
        target = opts.get("secondary_target", "velocity")
        sec_dir = {"velocity": f.v, "nadir": -f.z, "zenith": f.z}[target]
        return triad(arr, f.s, sec, sec_dir, fallback_dir=f.z if target == "velocity" else f.v)
    if profile == "ram":
        sun_t = no_roll_sun(f, opts) if _opt_bool(opts, "no_roll", False) else f.s
        return triad(inst, f.v, arr, sun_t, fallback_dir=f.z)
    if profile == "nadir":
        ax = _axis_opt(opts, bf, inst)
        sec = arr if abs(ax @ arr) < 1 - 1e-9 else inst
        return triad(ax, -f.z, sec, f.s, fallback_dir=f.v)
    if profile == "zenith":
        ax = _axis_opt(opts, bf, gnss)
        sec = inst if abs(ax @ inst) < 1 - 1e-9 else arr
        return triad(ax, f.z, sec, f.v, fallback_dir=f.s)
    if profile == "gs-track":
        ax = (_unit_body(opts["axis"], "attitude_options.axis") if "axis" in opts and not isinstance(opts["axis"], str)
              else bf.axis("xband_axis"))
        sun_r = triad(arr, f.s, inst, f.v, fallback_dir=f.z)
        if stations is None:
            return sun_r
        vis, g = stations.nearest(opts.get("min_elevation_deg"))
        if not vis.any():
            return sun_r
        # Secondary: the array toward the Sun when it is not (anti)parallel to the pointed axis
        # (CIRBE: "then maximise Sun alignment"); else the instrument toward ram (SWARM-EX, whose
        # X-band patch is opposite the array).
        if abs(ax @ arr) < 1 - 1e-6:
            sec, sec_dir = arr, f.s
        else:
            sec, sec_dir = (inst, f.v) if abs(ax @ inst) < 1 - 1e-6 else (gnss, f.v)
        gs_r = triad(ax, np.where(vis[:, None], g, f.z), sec, sec_dir, fallback_dir=f.v)
        return Blend(vis, gs_r, sun_r)
    if profile in ("psi-cone", "sci"):
        return _psi_family(profile, f, lit, opts, stations, inst, arr)
    if profile in ("phi-cone", "ognc"):
        return _phi_family(profile, f, lit, opts, stations, inst, gnss)
    raise AssertionError(profile)  # pragma: no cover - check_profile rejects the rest


def attitude(profile: str, r_eci_km: np.ndarray, v_eci_km_s: np.ndarray, sun_eci_km: np.ndarray,
             sunlit_fraction: np.ndarray, *, options: Mapping | None = None,
             stations: StationView | None = None, body_frame: BodyFrame | None = None) -> np.ndarray:
    """Body -> inertial rotation per step (n, 3, 3) for ``profile``; arguments as
    :func:`attitude_object` (see the module docstring for the profiles)."""
    return attitude_object(profile, r_eci_km, v_eci_km_s, sun_eci_km, sunlit_fraction, options=options,
                           stations=stations, body_frame=body_frame).matrix()


def _axis_opt(opts: Mapping, bf: BodyFrame, default: np.ndarray) -> np.ndarray:
    """``axis`` option: a body vector, a radio name (-> the radio boresight), or ``default``."""
    if "axis" not in opts:
        return default
    if isinstance(opts["axis"], str):
        return bf.axis("xband_axis")
    return _unit_body(opts["axis"], "attitude_options.axis")


def no_roll_sun(f: Frame, opts: Mapping) -> np.ndarray:
    """Seed 000 Eq. 18: the Sun clamped to ``no_roll_sza_deg`` (60) off zenith while
    ``|beta| < no_roll_beta_deg`` (20); the Sun itself otherwise."""
    beta_lim = _opt_angle(opts, "no_roll_beta_deg", NO_ROLL_BETA_DEG)
    sza = np.radians(_opt_angle(opts, "no_roll_sza_deg", NO_ROLL_SZA_DEG))
    out = f.s.copy()
    idx = np.nonzero(np.abs(f.beta_deg) < beta_lim)[0]
    if idx.size:
        out[idx] = clamp_to_cone(f.z[idx], f.s[idx], sza, fallback=f.v[idx])
    return out


def _station(opts: Mapping, stations: StationView | None, n: int, default_el: float):
    """``(on (n,), direction (n, 3))``: X-band pointing steps (``downlink: false`` disables it)."""
    if stations is None or not _opt_bool(opts, "downlink", True):
        return np.zeros(n, bool), np.zeros((n, 3))
    el = float(opts.get("min_elevation_deg", default_el))
    return stations.nearest(el)


def _psi_family(profile, f: Frame, lit, opts, stations, inst, arr) -> np.ndarray:
    psi = np.radians(_opt_angle(opts, "psi_deg", _opt_angle(opts, "lambda_deg", PSI_DEFAULT_DEG)))
    no_roll = _opt_bool(opts, "no_roll", profile == "sci")
    sun_t = no_roll_sun(f, opts) if no_roll else f.s
    # Day: psi-cone about ram toward the (possibly clamped) Sun; -Y toward the same vector.
    prim = psi_cone_vector(f.v, sun_t, psi, fallback=f.z)
    sec = sun_t
    if profile == "sci" or opts.get("target") == "station":
        gs_on, g = _station(opts, stations, f.z.shape[0], DOWNLINK_MIN_ELEVATION_DEG)
        sec = sec.copy()
        if profile == "sci":
            # Alg. 1 line 5 / Alg. 2 line 2: nightside without a station: -Z on ram, -Y on zenith.
            night = ~lit & ~gs_on
            prim[night] = f.v[night]
            sec[night] = f.z[night]
        k = np.nonzero(gs_on)[0]
        if k.size:
            # Alg. 1 lines 3, 9: the same cone with the Sun replaced by the anti-station vector.
            prim[k] = psi_cone_vector(f.v[k], -g[k], psi, fallback=f.z[k])
            sec[k] = -g[k]
    return triad(inst, prim, arr, sec, fallback_dir=f.z)


def _phi_family(profile, f: Frame, lit, opts, stations, inst, gnss) -> np.ndarray:
    phi = np.radians(_opt_angle(opts, "phi_deg", PHI_DEFAULT_DEG))
    lp_on = _opt_bool(opts, "lp_on", True)
    target = f.s
    if profile == "ognc" or opts.get("target") == "station":
        gs_on, g = _station(opts, stations, f.z.shape[0], DOWNLINK_MIN_ELEVATION_DEG)
        target = target.copy()
        target[gs_on] = -g[gs_on]                          # Alg. 3 lines 3, 9: S -> -G
        if profile == "ognc":
            night = ~lit & ~gs_on
            target[night] = f.z[night]                     # Alg. 3 line 5: -Y on zenith
    prim = clamp_to_cone(f.z, target, phi, fallback=f.v)  # Eq. 19
    # Eq. 20 / Alg. 4: -Z on ram (LP on) or on z x S (LP off); fallback ram where z || S.
    sec = f.v if lp_on else _cross(f.z, target)
    return triad(gnss, prim, inst, sec, fallback_dir=f.v)
