"""Orbital timelines: ordered (mode, duty %) segments over one orbit.

A timeline (seed 000 Sec. IV, Fig. 4) is flown over one orbit in its listed
order.  **The orbit starts at the ascending node** (argument of latitude 0),
so a segment's place in the orbit is fixed: the first segment starts at the
node (or ``start_offset_pct`` of an orbit after it) and each next segment
follows directly, wrapping around the orbit.  A mode may appear in several
segments (SP1 20 % ... SP1 38 %).

On a grid of ``steps_per_orbit`` equal steps (seed 000 Sec. VII: 1 % of an
orbit), :func:`occupancy` gives the fraction of every step spent in every
mode, exactly (duty cycles need not fall on step boundaries), and
:func:`step_mode_index` the dominant mode per step.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from swarmsched.errors import InputError

#: How far the duty cycles of a timeline may sum away from 100 % [percentage
#: points]: float round-off of typed percentages only; 99 % is an error.
DUTY_SUM_TOLERANCE_PCT = 1e-6


@dataclass(frozen=True)
class Segment:
    """One segment of a timeline: a mode flown for ``duty_pct`` of the orbit.

    ``attitude`` / ``attitude_options`` override the mode's attitude profile
    for this segment only (OGNC timelines fly the SP modes in the phi-cone);
    ``None`` = the mode's own profile.
    """

    mode: str
    duty_pct: float
    attitude: str | None = None
    attitude_options: dict | None = None


@dataclass(frozen=True)
class Timeline:
    """An ordered orbital timeline (segments sum to 100 %)."""

    name: str
    segments: tuple[Segment, ...]

    @property
    def duty_by_mode_pct(self) -> dict[str, float]:
        """Total duty per mode [%], in order of first appearance."""
        out: dict[str, float] = {}
        for seg in self.segments:
            out[seg.mode] = out.get(seg.mode, 0.0) + seg.duty_pct
        return out


def make_timeline(
    name: str,
    segments: Iterable,
    mode_names: Sequence[str],
    *,
    file: str = "timeline",
    field: str | None = None,
) -> Timeline:
    """Build and check a :class:`Timeline`.

    Parameters
    ----------
    name : str
    segments : iterable of (mode, duty_pct) pairs, mappings with those keys,
        or objects with ``mode`` and ``duty_pct`` attributes.
    mode_names : sequence of str
        The modes of the spacecraft model.
    file, field : str
        Where the timeline came from, for the error message.

    Raises
    ------
    InputError
        Unknown mode, a duty cycle outside [0, 100], or a sum other than 100 %.
    """
    where = field or f"timelines[{name}]"
    known = set(mode_names)
    segs: list[Segment] = []
    for i, raw in enumerate(segments):
        att, opts = None, None
        if isinstance(raw, dict):
            mode, duty = raw.get("mode"), raw.get("duty_pct")
            att, opts = raw.get("attitude"), raw.get("attitude_options")
        elif isinstance(raw, (tuple, list)):
            mode, duty = raw
        else:  # a Segment of this module or of the scenario schema
            mode, duty = getattr(raw, "mode"), getattr(raw, "duty_pct")
            att, opts = getattr(raw, "attitude", None), getattr(raw, "attitude_options", None)
        if mode not in known:
            raise InputError.one(file, f"{where}.segments[{i}].mode", mode,
                                 f"one of the model's modes ({', '.join(sorted(known))})")
        try:
            duty = float(duty)
        except (TypeError, ValueError):
            raise InputError.one(file, f"{where}.segments[{i}].duty_pct", duty, "a number in [0, 100]")
        if not 0 <= duty <= 100:
            raise InputError.one(file, f"{where}.segments[{i}].duty_pct", duty, "a number in [0, 100]")
        segs.append(Segment(str(mode), duty, att if att else None, dict(opts) if opts else None))
    if not segs:
        raise InputError.one(file, f"{where}.segments", [], "at least one segment")
    total = sum(s.duty_pct for s in segs)
    if abs(total - 100.0) > DUTY_SUM_TOLERANCE_PCT:
        raise InputError.one(file, f"{where}.segments", f"duty cycles summing to {total:g} %",
                             "duty cycles summing to 100 %")
    return Timeline(str(name), tuple(segs))


def segment_occupancy(
    timeline: Timeline,
    steps_per_orbit: int = 100,
    start_offset_pct: float = 0.0,
) -> np.ndarray:
    """Fraction of every step spent in every segment over one orbit.

    Parameters
    ----------
    timeline : Timeline
    steps_per_orbit : int
        Equal steps per orbit (100 = 1 % of an orbit, seed 000 Sec. VII).
    start_offset_pct : float
        Where the first segment starts [% of an orbit after the ascending node].

    Returns
    -------
    (steps_per_orbit, n_segments) array
        Rows sum to 1; column sums times ``100 / steps_per_orbit`` are the
        segments' duty cycles [%].
    """
    if steps_per_orbit < 1:
        raise ValueError("steps_per_orbit must be >= 1")
    # Work in units of steps, so duty cycles on step edges give exact 0/1 rows.
    pct = np.array([s.duty_pct for s in timeline.segments], dtype=float)
    seg_end = np.cumsum(pct) * steps_per_orbit / pct.sum()
    seg_end[-1] = steps_per_orbit  # exact partition of the orbit
    seg_start = np.r_[0.0, seg_end[:-1]]
    # Step edges measured from the first segment's start.
    offset = ((start_offset_pct / 100.0) % 1.0) * steps_per_orbit
    edges = np.arange(steps_per_orbit + 1) - offset
    lo, hi = edges[:-1, None], edges[1:, None]
    out = np.zeros((steps_per_orbit, len(timeline.segments)))
    # A step may straddle the wrap point of the timeline: shift the segments by
    # -1, 0, +1 orbit and sum the overlaps.
    for shift in (-steps_per_orbit, 0.0, steps_per_orbit):
        out += np.clip(np.minimum(hi, seg_end + shift) - np.maximum(lo, seg_start + shift), 0.0, None)
    return out


def occupancy(
    timeline: Timeline,
    mode_names: Sequence[str],
    steps_per_orbit: int = 100,
    start_offset_pct: float = 0.0,
) -> np.ndarray:
    """Fraction of every step spent in every mode, ``(steps_per_orbit, n_modes)``.

    Columns follow ``mode_names``; see :func:`segment_occupancy`.
    """
    seg = segment_occupancy(timeline, steps_per_orbit, start_offset_pct)
    col = {m: k for k, m in enumerate(mode_names)}
    to_mode = np.zeros((len(timeline.segments), len(mode_names)))
    for j, s in enumerate(timeline.segments):
        to_mode[j, col[s.mode]] = 1.0
    return seg @ to_mode


def step_mode_index(occ: np.ndarray) -> np.ndarray:
    """Dominant mode per step (column index of the largest occupancy), shape ``(n_steps,)``."""
    return np.argmax(occ, axis=1)


def timelines_from_model(model, *, file: str = "model") -> dict[str, Timeline]:
    """Every timeline of a spacecraft model, checked against its modes."""
    mode_names = [m.name for m in model.modes]
    out: dict[str, Timeline] = {}
    for i, tl in enumerate(getattr(model, "timelines", None) or []):
        out[tl.name] = make_timeline(tl.name, tl.segments, mode_names, file=file, field=f"timelines[{i}]")
    return out
