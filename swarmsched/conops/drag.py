"""Differential drag (seed 000 Sec. VI): ballistic coefficient per attitude, dB per pair.

The outer shape is a list of flat faces (``drag.faces`` of the model: a body box is six
faces, a thin wing two, front and back).  The area a face presents to the flow is
``area_m2 * max(0, n . v_hat)`` with ``n`` its outward normal and ``v_hat`` the velocity,
both in the body frame; the projected area is the sum over the faces (faces that shade one
another are counted twice: an upper bound, exact for a convex body).  Then

    B = C_D A / m,      dB = |B_HD - B_LD| / B_LD          (seed 000 Eq. 21)

A timeline's area per step is the occupancy-weighted area of the attitude each segment
flies (:func:`swarmsched.power.budget.segment_profile`), on the synthetic circular orbit at
a chosen beta (:func:`swarmsched.power.budget.synthetic_orbit`), one orbit from the
ascending node.  Table 8 gives "dB_avg over an orbital period": :func:`differential_drag`
reports the orbit average of the per-step dB and, beside it, dB of the orbit-average B.
"""
from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np

from swarmsched.conops.realorbit import place
from swarmsched.errors import InputError
from swarmsched.power.attitude import attitude_object, body_frame_from
from swarmsched.power.budget import BudgetSettings, segment_profile, synthetic_orbit
from swarmsched.power.generation import pointing_radio
from swarmsched.power.timelines import segment_occupancy

__all__ = ["resolve_timeline", "projected_area_m2", "timeline_area_m2", "ballistic_coefficient_m2_kg", "differential_drag",
           "DragResult", "drag_spec", "mode_area_m2", "orbit_b_m2_kg", "TABLE8_DELTA_B_PCT",
           "DELTA_B_REQUIREMENT_PCT"]


def drag_spec(model, *, file: str = "model"):
    """The model's ``drag`` section, or an InputError naming the missing key."""
    spec = getattr(model, "drag", None)
    if spec is None:
        raise InputError.one(file, "drag", None,
                             "a drag section (drag_coefficient, mass_kg, faces) for the differential-drag analysis")
    return spec


def resolve_timeline(model, timelines: dict, name: str, option: str) -> str:
    """A timeline name, or a group of the model's ``mission_rules.groups`` standing for the
    group's first timeline (``SCI`` -> "SCI Orbit w/ X-Band (GS dayside)", the timeline of seed
    000 Fig. 17); an InputError naming ``option`` otherwise."""
    if name in timelines:
        return name
    rules = getattr(model, "mission_rules", None)
    groups = {g.lower(): members for g, members in (rules.groups.items() if rules is not None else ())}
    members = [m for m in groups.get(name.lower(), []) if m in timelines]
    if members:
        return members[0]
    raise InputError.one(option, "timeline", name, "one of the model's timelines: " + ", ".join(timelines)
                         + (" (or a group: " + ", ".join(rules.groups) + ")" if groups else ""))


def projected_area_m2(faces, v_body: np.ndarray) -> np.ndarray:
    """Area presented to the flow per step [m^2].

    Parameters
    ----------
    faces : sequence of objects with ``normal_body`` (3,) and ``area_m2``
    v_body : (n, 3) velocity direction in the body frame (normalised here)
    """
    v = np.asarray(v_body, float)
    v = v / np.linalg.norm(v, axis=1, keepdims=True)
    normals = np.array([np.asarray(f.normal_body, float) / np.linalg.norm(f.normal_body) for f in faces])
    areas = np.array([float(f.area_m2) for f in faces])
    return np.clip(v @ normals.T, 0.0, None) @ areas


def ballistic_coefficient_m2_kg(area_m2, drag_coefficient: float, mass_kg: float):
    """Seed 000 Eq. 21: B = C_D A / m [m^2/kg]."""
    return float(drag_coefficient) * np.asarray(area_m2, float) / float(mass_kg)


def _profile_area_m2(model, profile: str, options: dict, orbit) -> np.ndarray:
    """Projected area per sample of one attitude profile over the orbit (n,) [m^2]."""
    opts = {k: v for k, v in options.items() if k not in ("downlink_zero", "downlink_fraction")}
    bore = None
    if profile in ("gs-track", "sci", "ognc"):
        radio = pointing_radio(model, opts)
        bore = radio.boresight_body if radio is not None else None
    bf = body_frame_from(model.body_frame, xband_axis=bore)
    att = attitude_object(profile, orbit.r_eci_km, orbit.v_eci_km_s, orbit.sun_eci_km, orbit.sunlit_fraction,
                          options=opts, body_frame=bf)
    faces = drag_spec(model).faces
    if profile in ("tumble", "none"):
        # uncontrolled: the mean over random attitudes, a quarter of the total face area
        # (Cauchy's formula for a convex body; one-sided faces summed over all directions)
        return np.full(orbit.t_s.shape[0], 0.25 * sum(f.area_m2 for f in faces))
    return projected_area_m2(faces, att.to_body(orbit.v_eci_km_s))


def timeline_area_m2(model, timeline, orbit, steps_per_orbit: int, start_offset_pct: float = 0.0) -> np.ndarray:
    """Projected area per step of one orbit flying ``timeline`` (steps_per_orbit,) [m^2]."""
    n_samples = orbit.t_s.shape[0]
    if n_samples % steps_per_orbit:
        raise ValueError("orbit samples must be a multiple of steps_per_orbit")
    occ = segment_occupancy(timeline, steps_per_orbit, start_offset_pct)
    cache: dict[tuple, np.ndarray] = {}
    out = np.zeros(steps_per_orbit)
    for j, seg in enumerate(timeline.segments):
        profile, opts = segment_profile(model, seg)
        key = (profile, json.dumps(opts, sort_keys=True, default=str))
        if key not in cache:
            cache[key] = _profile_area_m2(model, profile, opts, orbit).reshape(steps_per_orbit, -1).mean(axis=1)
        out += occ[:, j] * cache[key]
    return out


@dataclass(frozen=True)
class DragResult:
    """Seed 000 Table 8 entry: one (low, high) pair at one beta."""

    low: str
    high: str
    beta_deg: float
    low_area_m2: float            # orbit average
    high_area_m2: float
    low_b_m2_kg: float
    high_b_m2_kg: float
    delta_b_avg_pct: float        # orbit average of the per-step dB (Table 8)
    delta_b_of_avg_pct: float     # dB of the orbit-average B
    delta_b_min_pct: float        # lowest per-step dB over the orbit
    requirement_pct: float

    @property
    def meets_requirement(self) -> bool:
        return self.delta_b_avg_pct >= self.requirement_pct

    def as_dict(self) -> dict:
        d = dict(self.__dict__)
        d["meets_requirement"] = self.meets_requirement
        return d


#: Seed 000 Sec. VI: "dB between the spacecraft must be at least 200 %".
DELTA_B_REQUIREMENT_PCT = 200.0
#: Seed 000 Table 8 [%]: dB_avg of SCI (low drag) vs Safe Mode (high drag) at beta_min (0 deg)
#: and beta_max (73.5 deg, Fig. 5).
TABLE8_DELTA_B_PCT = {0.0: 354.3, 73.5: 200.0}


def differential_drag(model, timelines: dict, low: str, high: str, beta_deg: float, *,
                      steps_per_orbit: int = 100, subsamples: int = 10,
                      requirement_pct: float = DELTA_B_REQUIREMENT_PCT) -> DragResult:
    """B of two timelines and their dB (Eq. 21) over one synthetic orbit at ``beta_deg``.

    Parameters
    ----------
    model : SpacecraftModel with a ``drag`` section
    timelines : name -> :class:`~swarmsched.power.timelines.Timeline`
    low, high : timeline names (or mission-rules groups, :func:`resolve_timeline`) of the
        low-drag and high-drag spacecraft
    beta_deg : beta angle of the orbit [deg]
    """
    spec = drag_spec(model, file=str(getattr(model, "path", None) or model.name))
    low = resolve_timeline(model, timelines, low, "--low")
    high = resolve_timeline(model, timelines, high, "--high")
    settings = BudgetSettings(beta_deg=float(beta_deg), steps_per_orbit=steps_per_orbit)
    orbit = synthetic_orbit(settings)
    a_lo = timeline_area_m2(model, timelines[low], orbit, steps_per_orbit)
    a_hi = timeline_area_m2(model, timelines[high], orbit, steps_per_orbit)
    b_lo = ballistic_coefficient_m2_kg(a_lo, spec.drag_coefficient, spec.mass_kg)
    b_hi = ballistic_coefficient_m2_kg(a_hi, spec.drag_coefficient, spec.mass_kg)
    per_step = 100.0 * np.abs(b_hi - b_lo) / b_lo
    return DragResult(low=low, high=high, beta_deg=float(beta_deg),
                      low_area_m2=float(a_lo.mean()), high_area_m2=float(a_hi.mean()),
                      low_b_m2_kg=float(b_lo.mean()), high_b_m2_kg=float(b_hi.mean()),
                      delta_b_avg_pct=float(per_step.mean()),
                      delta_b_of_avg_pct=float(100.0 * abs(b_hi.mean() - b_lo.mean()) / b_lo.mean()),
                      delta_b_min_pct=float(per_step.min()), requirement_pct=float(requirement_pct))


def mode_area_m2(cp, s: int, modes: list[int]) -> dict:
    """Projected area per step (T,) [m^2] of each listed mode of the ConOps problem on the real
    orbit of satellite ``s`` (each mode in its own attitude; station pointing is not applied:
    the few pass minutes of an orbit)."""
    model = cp.built.scenario.spacecraft[s].model
    geo = cp.built.geometry
    T = cp.problem.n_steps

    class _Orbit:  # the fields _profile_area_m2 reads
        r_eci_km, v_eci_km_s = geo.r_eci_km[s, :T], geo.v_eci_km_s[s, :T]
        sun_eci_km, sunlit_fraction, t_s = geo.sun_eci_km[:T], geo.sunlit_fraction[s, :T], np.asarray(geo.grid.t_s)[:T]

    out = {}
    for m in modes:
        mode = model.mode_by_name(cp.problem.mode_names[m])
        out[m] = _profile_area_m2(model, mode.attitude, dict(mode.attitude_options or {}), _Orbit)
    return out


def orbit_b_m2_kg(cp, s: int, o: int, name: str, areas: dict) -> float:
    """Orbit-average ballistic coefficient (Eq. 21) of timeline ``name`` on orbit ``o`` of
    satellite ``s`` on the real orbit [m^2/kg]; ``areas`` from :func:`mode_area_m2`."""
    spec = drag_spec(cp.built.scenario.spacecraft[s].model)
    pl = place(cp, s, o, name)
    a, b = int(cp.orbits[s].start[o]), int(cp.orbits[s].stop[o])
    area = sum(pl.duty[:, m] * areas[m][a:b] for m in areas)
    return float(ballistic_coefficient_m2_kg(np.mean(area), spec.drag_coefficient, spec.mass_kg))
