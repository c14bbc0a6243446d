"""Orbital timelines flown on the scenario's own orbit and dates.

Orbits.  Each satellite's orbits start at its ascending nodes (the inertial z of the
position crossing zero upward), rounded to the nearest step of the problem's grid
(``step_s``, 60 s for ``swarmex-sci``: a node is placed within half a step).  The steps
before the first node and after the last are partial orbits: they fly the corresponding
part of a timeline laid over a full orbit of the median length.

Timelines.  A timeline is laid over its orbit from the node
(:func:`swarmsched.power.timelines.occupancy`, exact fractions of steps), each segment in
the attitude it names: a segment whose attitude differs from its mode's becomes a mode of
its own in the problem (``"SP1 [phi-cone]"``: same components, its own solar column), so
that the one :class:`~swarmsched.problem.problem.ScheduleProblem` carries every attitude a
timeline flies.  A timeline *needs a pass* when one of its segments keys a radio: it is
rotated in its orbit (its order kept, wrapping at the node) so that the centre of its first
radio segment falls on the centre of the longest pass of a station that receives that radio
in the orbit; an orbit without such a pass refuses it, with the reason.  A timeline *needs a
dayside pass* when it is named for one ("GS dayside", seed 000 Fig. 4: the distinction exists
because the FIPEX measures only in sunlight, footnote 3) or its radio segment measures
``when: dayside`` science: only passes at least half in sunlight (the visibility-weighted
sunlit share, :func:`dayside_pass`) count, and an orbit whose passes are all in eclipse refuses
it, with the reason.

Science per mode (model key ``modes[].science``: ``rate_bps``, ``value_per_bit``,
``when`` = ``always`` | ``dayside`` | ``target``): a mode measures ``rate_bps`` times its
share of the step, times the sunlit fraction (``dayside``, seed 000 footnote 3: the FIPEX
"only takes valuable measurements on the dayside") or the in-zone share (``target``).
A collecting mode without a ``science`` key measures ``data.collection_rate_bps`` always,
at value 1.

The plan of fixed timelines becomes a :class:`~swarmsched.problem.schedule.Schedule` (duty per
step and mode, the measured bits as the collected bits of in-situ science, transmission to
the station in view while a keyed mode is on, at the link's rate, within the downlink
buffer); :func:`swarmsched.judge.simulate` replays it.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from datetime import timedelta

import numpy as np

from swarmsched.constants import EARTH_MU_KM3_S2
from swarmsched.errors import InputError
from swarmsched.power.timelines import (
    Segment,
    Timeline,
    occupancy,
    timelines_from_model,
)
from swarmsched.problem.build import build, step_fractions
from swarmsched.problem.schedule import Schedule

__all__ = ["expand_model", "RealOrbits", "real_orbits", "find_nodes", "Placement", "place",
           "mode_science", "ConopsProblem", "conops_problem", "assemble", "fixed_schedule", "first_flyable",
           "FIDELITY", "needs_dayside_pass", "DAYSIDE_PASS_SUNLIT"]

#: A pass is on the dayside when at least this share of its time in view is in sunlight.
DAYSIDE_PASS_SUNLIT = 0.5

#: Fidelity of every ConOps replay: link efficiency and station exclusivity (seed 002 Sec. III-C).
FIDELITY = "actualized"


# ----------------------------------------------------------------------------- attitude variants
def _variant_name(seg: Segment) -> str:
    opts = ", ".join(f"{k}={v}" for k, v in sorted((seg.attitude_options or {}).items()))
    return f"{seg.mode} [{seg.attitude}{' ' + opts if opts else ''}]"


def expand_model(model, *, file: str = "model"):
    """The model with a mode per (mode, attitude override) its timelines fly, and its timelines
    rewritten onto those modes.

    Returns
    -------
    (model copy, {timeline name: Timeline})
    """
    tls = timelines_from_model(model, file=file)
    modes = list(model.modes)
    known = {m.name for m in modes}
    out: dict[str, Timeline] = {}
    for name, tl in tls.items():
        segs = []
        for seg in tl.segments:
            base = model.mode_by_name(seg.mode)
            same = (seg.attitude in (None, base.attitude)
                    and (seg.attitude_options is None or dict(seg.attitude_options) == dict(base.attitude_options)))
            if same:
                segs.append(Segment(seg.mode, seg.duty_pct))
                continue
            vname = _variant_name(seg)
            if vname not in known:
                modes.append(base.model_copy(update={
                    "name": vname, "attitude": seg.attitude or base.attitude,
                    "attitude_options": dict(seg.attitude_options or base.attitude_options)}))
                known.add(vname)
            segs.append(Segment(vname, seg.duty_pct))
        out[name] = Timeline(name, tuple(segs))
    copy = model.model_copy(update={"modes": modes})
    copy._path = model.path
    return copy, out


# ----------------------------------------------------------------------------- orbits
def find_nodes(r_eci_km: np.ndarray, t_s: np.ndarray) -> np.ndarray:
    """Times of the ascending nodes [s from the grid start], linearly interpolated (k,)."""
    z = np.asarray(r_eci_km, float)[:, 2]
    k = np.flatnonzero((z[:-1] < 0.0) & (z[1:] >= 0.0))
    frac = -z[k] / (z[k + 1] - z[k])
    return t_s[k] + frac * (t_s[k + 1] - t_s[k])


@dataclass(frozen=True)
class RealOrbits:
    """Orbits of one satellite on the step grid.

    ``first`` (O,) the step index where the full orbit would start (negative for a
    partial first orbit), ``length`` (O,) its steps, ``start``/``stop`` (O,) the steps of
    the orbit inside the horizon (stop exclusive), ``node_s`` (O,) its node time [s].
    """

    first: np.ndarray
    length: np.ndarray
    start: np.ndarray
    stop: np.ndarray
    node_s: np.ndarray

    def __len__(self) -> int:
        return int(self.start.size)


def _period_steps(r_eci_km: np.ndarray, v_eci_km_s: np.ndarray, step_s: float) -> int:
    """Keplerian period from the first sample (vis-viva semi-major axis) [steps]."""
    r, v = np.linalg.norm(r_eci_km[0]), np.linalg.norm(v_eci_km_s[0])
    a = 1.0 / (2.0 / r - v * v / EARTH_MU_KM3_S2)
    return int(round(2.0 * np.pi * np.sqrt(a ** 3 / EARTH_MU_KM3_S2) / step_s))


def real_orbits(r_eci_km: np.ndarray, v_eci_km_s: np.ndarray, t_s: np.ndarray, step_s: float) -> RealOrbits:
    """Orbits from the ascending nodes of one satellite (module docstring).

    A horizon that starts on a node (within half a step, z rising) starts its first orbit
    there; the period of the partial orbits is the median node spacing, or the Keplerian
    period when the horizon holds fewer than two nodes.
    """
    T = t_s.size
    nodes_s = find_nodes(r_eci_km, t_s)
    z0, vz0 = float(r_eci_km[0, 2]), float(v_eci_km_s[0, 2])
    if vz0 > 0 and abs(z0) <= 0.5 * vz0 * step_s and not (nodes_s.size and nodes_s[0] < 0.5 * step_s):
        nodes_s = np.r_[t_s[0] - z0 / vz0, nodes_s]
    if nodes_s.size == 0:
        raise InputError.one("--days", "horizon", f"{T * step_s / 3600:.3g} h",
                             "a horizon holding at least one ascending node (about one orbit)")
    b = np.rint(nodes_s / step_s).astype(int)
    period = int(np.median(np.diff(b))) if b.size >= 2 else _period_steps(r_eci_km, v_eci_km_s, step_s)
    first = np.r_[b[0] - period, b]
    length = np.r_[period, np.diff(b), period]
    node = np.r_[nodes_s[0] - period * step_s, nodes_s]
    if b[0] <= 0:  # the horizon starts on a node: no partial first orbit
        first, length, node = first[1:], length[1:], node[1:]
    start = np.clip(first, 0, T)
    stop = np.clip(first + length, 0, T)
    keep = stop > start
    return RealOrbits(first[keep], length[keep], start[keep], stop[keep], node[keep])


# ----------------------------------------------------------------------------- science
def mode_science(model, collection_rate_bps: float):
    """Per mode ``(rate_bps, value_per_bit, when)``: the ``science`` key, else the data system's
    rate for a collecting mode (value 1, always), else nothing."""
    out = []
    for m in model.modes:
        sci = getattr(m, "science", None)
        if sci is not None:
            out.append((float(sci.rate_bps), float(sci.value_per_bit), sci.when))
        elif m.collects:
            out.append((float(collection_rate_bps), 1.0, "always"))
        else:
            out.append((0.0, 0.0, "always"))
    return out


def _check_science(model) -> None:
    """A mode's science must fit the data system the builder models: a collecting mode, at
    most ``data.collection_rate_bps``."""
    file = str(model.path or model.name)
    cap = float(model.data.collection_rate_bps)
    for m in model.modes:
        sci = getattr(m, "science", None)
        if sci is None:
            continue
        if not m.collects:
            raise InputError.one(file, f"modes[{m.name}].collects", False, "true for a mode with science")
        if sci.rate_bps > cap + 1e-9:
            raise InputError.one(file, f"modes[{m.name}].science.rate_bps", sci.rate_bps,
                                 f"at most data.collection_rate_bps ({cap:g} bit/s)")


# ----------------------------------------------------------------------------- the problem
@dataclass
class ConopsProblem:
    """A scenario on its real orbit, ready for timeline plans.

    ``problem`` the ScheduleProblem (the expanded modes), ``timelines`` name -> Timeline on
    those modes, ``orbits`` one :class:`RealOrbits` per satellite, ``science_bps`` (S, T, M)
    and ``value_per_bit`` (S, M) the per-mode science of :func:`mode_science`,
    ``sunlit`` (S, T) share of each step outside the shadow (refined eclipse edges).
    """

    built: object
    problem: object
    timelines: dict
    orbits: list
    science_bps: np.ndarray
    value_per_bit: np.ndarray
    sunlit: np.ndarray
    build_seconds: float = 0.0
    notes: list = field(default_factory=list)
    placements: dict = field(default_factory=dict)
    rate_cap_bps: np.ndarray | None = None     # caches of the problem's link arrays
    top_rate_bps: np.ndarray | None = None
    fixed_start: bool = False                  # the start energy is given (telemetry), not chosen

    @property
    def start_utc(self):
        return self.built.times_utc[0]

    def node_utc(self, s: int, o: int):
        return self.start_utc + timedelta(seconds=float(self.orbits[s].node_s[o]))


def _sunlit_share(built, T: int) -> np.ndarray:
    """Share of each step outside the Earth's shadow (S, T), from the refined eclipse edges
    (the Sun's centre on the limb, :mod:`swarmsched.geometry.access`)."""
    geo, p = built.geometry, built.problem
    start = built.times_utc[0]
    t_s = np.asarray(geo.grid.t_s)[:T]
    out = np.ones((p.n_sat, T))
    for s, name in enumerate(p.satellite_names):
        spans = [((e.entry_utc - start).total_seconds(), (e.exit_utc - start).total_seconds())
                 for e in geo.eclipses if e.satellite == name]
        if spans:
            out[s] = 1.0 - step_fractions(t_s, p.step_s, spans)
    return out


def _step_mean(x: np.ndarray, T: int) -> np.ndarray:
    return np.asarray(x, float)[..., :T]


def conops_problem(scenario, *, days: float | None = None, file: str | None = None) -> ConopsProblem:
    """Build the ConOps problem of a loaded scenario (its models' timelines on its orbit).

    Parameters
    ----------
    scenario : Scenario (``swarmsched.scenario.load_scenario``)
    days : horizon [days] (default the scenario's ``duration_s``)
    """
    t0 = time.perf_counter()
    file = file or str(scenario.path or scenario.name)
    if days is not None and not (np.isfinite(days) and days > 0):
        raise InputError.one("--days", "days", days, "a horizon > 0 days")
    entries, tl_sets = [], []
    for sc in scenario.spacecraft:
        model, tls = expand_model(sc.model, file=str(sc.model.path or file))
        if not tls:
            raise InputError.one(str(sc.model.path or file), "timelines", [], "at least one orbital timeline")
        entries.append(sc.model_copy(update={"model": model}))
        tl_sets.append(tls)
    if any(list(t) != list(tl_sets[0]) for t in tl_sets[1:]):
        raise InputError.one(file, "spacecraft", "models with different timelines", "one timeline list for the swarm")
    scen = scenario.model_copy(update={"spacecraft": entries})
    built = build(scen, horizon_s=None if days is None else days * 86400.0)
    p = built.problem
    geo = built.geometry
    T = p.n_steps
    orbits = [real_orbits(geo.r_eci_km[s, :T], geo.v_eci_km_s[s, :T], np.asarray(geo.grid.t_s)[:T], p.step_s)
              for s in range(p.n_sat)]
    sunlit = _sunlit_share(built, T)
    zone = np.ones((p.n_sat, T))
    if scenario.targets:
        zone = _step_mean(geo.in_target.any(axis=2).astype(float), T)
    for sc in entries:
        _check_science(sc.model)
    science = np.zeros((p.n_sat, T, p.n_modes))
    value = np.zeros((p.n_sat, p.n_modes))
    notes = []
    for s, sc in enumerate(entries):
        for m, (rate, v, when) in enumerate(mode_science(sc.model, sc.model.data.collection_rate_bps)):
            gate = sunlit[s] if when == "dayside" else zone[s] if when == "target" else 1.0
            science[s, :, m] = rate * gate
            value[s, m] = v
            mode = sc.model.modes[m]
            if mode.collects and getattr(mode, "science", None) is None and rate > 0:
                # a duty-cycle budget: the mode measures whenever its segment flies, and the
                # replay's problem says so too (solve's plans gate it by the targets)
                p.collect_bps[s, :, m] = rate
                if scenario.targets:
                    notes.append(f"{sc.name}: {mode.name} measures {rate / 1e3:g} kbit/s whenever its timeline segment "
                                 "flies (a ConOps duty-cycle budget; solve gates it by the scenario's targets)")
    return ConopsProblem(built, p, tl_sets[0], orbits, science, value, sunlit,
                         build_seconds=time.perf_counter() - t0, notes=notes)


# ----------------------------------------------------------------------------- placement
@dataclass(frozen=True)
class Placement:
    """A timeline on one orbit: ``duty`` (n, M) for the orbit's in-horizon steps, the keyed
    radios' stations ``links`` [(g, k)], or ``reason`` why the orbit refuses it."""

    duty: np.ndarray | None
    links: tuple = ()
    reason: str = ""
    offset_pct: float = 0.0

    @property
    def ok(self) -> bool:
        return self.duty is not None


def _keyed_radio(cp: ConopsProblem, s: int, tl: Timeline):
    """(segment index, radio index) of the timeline's first segment keying a radio, or None;
    the radio is the fastest that segment keys."""
    p = cp.problem
    if cp.top_rate_bps is None:
        cp.top_rate_bps = p.max_rate_bps.max(axis=(1, 2))        # (S, K)
    top_rate = cp.top_rate_bps[s]
    for j, seg in enumerate(tl.segments):
        m = p.mode_names.index(seg.mode)
        ks = np.flatnonzero(p.mode_radio[s, m])
        if ks.size and seg.duty_pct > 0:
            # a station serves one radio of one satellite at a time: the fastest keyed radio
            return j, int(ks[np.argmax(top_rate[ks])])
    return None


def needs_dayside_pass(cp: ConopsProblem, s: int, tl: Timeline, j: int) -> bool:
    """Whether timeline ``tl`` (radio segment ``j``) must fly its pass on the dayside (module
    docstring): named "GS dayside" (seed 000 Fig. 4), or segment ``j`` measures dayside-only
    science (seed 000 footnote 3)."""
    if "gs dayside" in tl.name.lower():
        return True
    sci = getattr(cp.built.scenario.spacecraft[s].model.mode_by_name(tl.segments[j].mode), "science", None)
    return sci is not None and sci.when == "dayside"


def _best_pass(cp: ConopsProblem, s: int, k: int, a: int, b: int, *, dayside: bool = False):
    """(station, centre step) of the longest pass of radio k within steps [a, b), or None;
    with ``dayside`` only passes at least :data:`DAYSIDE_PASS_SUNLIT` in sunlight."""
    p = cp.problem
    if cp.rate_cap_bps is None:
        cp.rate_cap_bps = p.rate_cap_bps(with_eta=False)
    cap = cp.rate_cap_bps[s, a:b, :, k]                          # (n, G)
    best = None
    for g in range(p.n_stations):
        on = (cap[:, g] > 0) & (p.visible[s, a:b, g] > 0)
        if not on.any():
            continue
        # maximal runs of in-view steps
        edges = np.diff(np.r_[0, on.astype(int), 0])
        starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
        for u, w in zip(starts, stops):
            weight = float(p.visible[s, a + u:a + w, g].sum())
            lit = float(p.visible[s, a + u:a + w, g] @ cp.sunlit[s, a + u:a + w]) / max(weight, 1e-12)
            if dayside and lit < DAYSIDE_PASS_SUNLIT:
                continue
            if best is None or weight > best[0]:
                centre = (np.arange(u, w) + 0.5) @ p.visible[s, a + u:a + w, g] / max(weight, 1e-12)
                best = (weight, g, float(centre))
    return None if best is None else best[1:]


def place(cp: ConopsProblem, s: int, o: int, name: str) -> Placement:
    """Lay timeline ``name`` over orbit ``o`` of satellite ``s`` (module docstring); memoised
    on ``cp``."""
    key = (s, o, name)
    if key not in cp.placements:
        cp.placements[key] = _place(cp, s, o, name)
    return cp.placements[key]


def _place(cp: ConopsProblem, s: int, o: int, name: str) -> Placement:
    p = cp.problem
    tl = cp.timelines[name]
    orb = cp.orbits[s]
    first, n, a, b = int(orb.first[o]), int(orb.length[o]), int(orb.start[o]), int(orb.stop[o])
    offset_pct = 0.0
    links: tuple = ()
    keyed = _keyed_radio(cp, s, tl)
    if keyed is not None:
        j, k = keyed
        dayside = needs_dayside_pass(cp, s, tl, j)
        found = _best_pass(cp, s, k, a, b, dayside=dayside)
        if found is None:
            if dayside and _best_pass(cp, s, k, a, b) is not None:
                return Placement(None, reason=f"every pass of radio {p.radio_names[k]} in this orbit is in "
                                              f"eclipse ({name!r} needs a dayside pass for {tl.segments[j].mode})")
            return Placement(None, reason=f"no pass of radio {p.radio_names[k]} in this orbit "
                                          f"({name!r} keys it in {tl.segments[j].mode})")
        g, centre = found
        pct = np.array([sg.duty_pct for sg in tl.segments])
        seg_centre = (pct[:j].sum() + pct[j] / 2.0) / pct.sum()
        offset_pct = 100.0 * (((a - first) + centre) / n - seg_centre) % 100.0
        links = ((g, k),)
    occ = occupancy(tl, p.mode_names, n, offset_pct)
    return Placement(occ[a - first:b - first], links, "", offset_pct)


def first_flyable(cp: ConopsProblem, s: int, sequence: list[str]):
    """First orbit from which ``sequence`` can be flown in consecutive orbits, or (None, reason)."""
    last_reason = ""
    for o0 in range(len(cp.orbits[s]) - len(sequence) + 1):
        ok = True
        for i, name in enumerate(sequence):
            pl = place(cp, s, o0 + i, name)
            if not pl.ok:
                ok, last_reason = False, f"orbit {o0 + i}: {pl.reason}"
                break
        if ok:
            return o0, ""
    return None, last_reason or "the horizon is shorter than the sequence"


# ----------------------------------------------------------------------------- the schedule
def _empty(p):
    S, T, M, G, K = p.n_sat, p.n_steps, p.n_modes, p.n_stations, p.n_radios
    return np.zeros((S, T, M)), np.zeros((S, T, G, K))


def assemble(cp: ConopsProblem, plan: list[list], *, strict: bool = True):
    """Duty (S, T, M) and transmit time (S, T, G, K) of one timeline per orbit per satellite.

    ``plan[s][o]`` is a timeline name, or None (the orbit is left empty: only for the
    per-timeline constants of the planner, never for a plan).  ``strict``: a timeline on an
    orbit that refuses it raises an InputError naming satellite, orbit and UTC; otherwise the
    orbit is left empty.
    """
    p = cp.problem
    duty, tx = _empty(p)
    for s, names in enumerate(plan):
        orb = cp.orbits[s]
        for o, name in enumerate(names):
            if name is None:
                continue
            pl = place(cp, s, o, name)
            if not pl.ok:
                if not strict:
                    continue
                raise InputError.one("--sequence", f"{p.satellite_names[s]} orbit {o} "
                                     f"({cp.node_utc(s, o):%Y-%m-%dT%H:%M:%SZ})", name,
                                     f"a timeline it can fly: {pl.reason}")
            a, b = int(orb.start[o]), int(orb.stop[o])
            duty[s, a:b] = pl.duty
            for g, k in pl.links:
                keyed = duty[s, a:b] @ p.mode_radio[s, :, k].astype(float)
                tx[s, a:b, g, k] = np.minimum(keyed, p.visible[s, a:b, g])
    return duty, _after_setup(p, tx)


def _after_setup(p, tx: np.ndarray) -> np.ndarray:
    """``tx`` without the set-up of each pass it uses (the radio's set-up at AOS carries no
    data, seed 002's set-up time): at most ``visible - setup_share`` of each step, the set-up
    of the passes of :attr:`~swarmsched.problem.problem.ScheduleProblem.link_passes` that the
    program and both judges count."""
    if not np.any(p.setup_time_s > 0):
        return tx
    return np.minimum(tx, np.clip(p.visible[..., None] - p.setup_share, 0.0, None))


def fixed_schedule(cp: ConopsProblem, plan: list[list], method: str = "fixed", *, strict: bool = True):
    """The :class:`~swarmsched.problem.schedule.Schedule` of one timeline per orbit per satellite.

    Parameters
    ----------
    plan : per satellite, the timeline name of every orbit (``len(cp.orbits[s])`` each)
    method : recorded on the schedule
    strict : see :func:`assemble`
    """
    p = cp.problem
    duty, tx = assemble(cp, plan, strict=strict)
    # the measured science is collected in each mode's slice; in-situ science goes straight to
    # the downlink buffer, a model with a processing stage processes it in its processing slices
    mode_collected = duty * cp.science_bps * p.step_s
    mode_processed = _processing(p, duty, mode_collected)
    collected = mode_collected.sum(axis=2)
    processed = mode_processed.sum(axis=2)
    inflow = np.where(p.collect_to_downlink[:, None], collected, processed)
    bits = _downlink_bits(p, tx, inflow)
    return Schedule(duty=duty, tx_time=tx, bits=bits, processed_bits=processed,
                    collected_bits=collected, mode_collected_bits=mode_collected,
                    mode_processed_bits=mode_processed, pass_used=_pass_starts(tx), method=method,
                    status="heuristic", fidelity=FIDELITY)


def _processing(p, duty: np.ndarray, mode_collected: np.ndarray) -> np.ndarray:
    """Bits processed per mode slice (S, T, M): each processing slice takes what its rate
    allows of the raw buffer (the step's collection included), oldest first; zero for
    satellites without a processing stage."""
    S, T, M = duty.shape
    out = np.zeros((S, T, M))
    cap = p.processing_bps[:, None, None] * p.step_s * duty * p.mode_processes[:, None, :]   # (S, T, M)
    for s in range(S):
        if p.collect_to_downlink[s] or not cap[s].any():
            continue
        raw = float(p.raw_initial_bits[s])
        col = mode_collected[s].sum(axis=1)
        for t in range(T):
            raw = min(raw + col[t], float(p.raw_capacity_bits[s]))
            want = cap[s, t].sum()
            if want <= 0 or raw <= 0:
                continue
            take = min(raw, want)
            out[s, t] = cap[s, t] * (take / want)
            raw -= take
    return out


def _downlink_bits(p, tx: np.ndarray, processed: np.ndarray) -> np.ndarray:
    """Bits per (s, t, g, k): the link's rate x transmit time, within the downlink buffer."""
    cap = p.rate_cap_bps(with_eta=True) * tx * p.step_s          # (S, T, G, K)
    want = cap.sum(axis=(2, 3))
    bits = np.zeros_like(cap)
    for s in range(p.n_sat):
        d = float(p.downlink_initial_bits[s])
        # sequential buffer: only the steps with a transmission need a look
        buf = d + np.cumsum(processed[s])
        sent = 0.0
        for t in np.flatnonzero(want[s] > 0):
            room = max(0.0, buf[t] - sent)
            take = min(room, want[s, t])
            if want[s, t] > 0:
                bits[s, t] = cap[s, t] * (take / want[s, t])
            sent += take
    return bits


def _pass_starts(tx: np.ndarray) -> np.ndarray:
    """True at the first transmitting step of each run (set-up energy is paid there)."""
    on = tx > 0
    prev = np.zeros_like(on)
    prev[:, 1:] = on[:, :-1]
    return on & ~prev
