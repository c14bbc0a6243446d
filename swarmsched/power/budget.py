"""The SoC power budget (seed 000 Sec. VII, Eq. 22, Fig. 18).

A sequence of orbits, each flying one orbital timeline, is stepped at 1 % of
an orbit per step through the battery (:mod:`swarmsched.power.battery`).  The
load of a step is its modes' loads (:mod:`~swarmsched.power.loads`); its
generation is the array power of the attitude profile of the mode being flown
(:mod:`~swarmsched.power.generation` on the synthetic circular orbit at the
chosen beta).

Verdict, precisely (:func:`verdict`): let ``E_k`` be the stored energy at the
start of repeat ``k`` of the whole sequence, ``E_0`` the initial SoC times the
capacity.  The sequence is repeated until

* ``|E_{k+1} - E_k| <= PERIODIC_TOL * capacity`` (a periodic steady state):
  **power-positive** iff that last repeat served every load (never at the
  floor);
* or the battery reaches its floor: **not** power-positive, and the time to
  depletion is the simulated time of the first step at the floor;
* or ``max_repeats`` repeats: power-positive iff the last repeat gained energy
  (``E_K >= E_{K-1}``: still filling, it will reach the periodic state);
  otherwise the time to depletion is extrapolated from the slope of the SoC,
  ``t_K + (E_K - floor) / (E_{K-1} - E_K) * T_sequence``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from swarmsched.errors import InputError
from swarmsched.power.attitude import body_frame_from
from swarmsched.power.battery import Battery, BatteryTrace, step_battery
from swarmsched.power.generation import pointing_radio, profile_power_w
from swarmsched.power.loads import mode_loads
from swarmsched.power.orbit import circular_orbit
from swarmsched.power.solar import solar_array_from_model
from swarmsched.power.timelines import segment_occupancy

#: Periodic steady state: repeat-to-repeat change of stored energy below this
#: fraction of capacity (1e-9 of a 77 Wh battery is 0.3 mJ: float round-off).
PERIODIC_TOL = 1e-9
#: Range of mission years over which the linear-in-rate compound degradation
#: model ``(1 - rate) ** year`` is used [years].  Small-satellite design lives
#: are far shorter; beyond 30 years the yearly rates of datasheets mean nothing.
YEAR_RANGE = (0.0, 30.0)
#: Default steps per orbit: 1 % of an orbit (seed 000 Sec. VII).
STEPS_PER_ORBIT = 100


def check_year(year, *, option: str = "--year") -> float:
    """Mission year as a float in :data:`YEAR_RANGE`, else an InputError."""
    try:
        value = float(year)
    except (TypeError, ValueError):
        value = float("nan")
    lo, hi = YEAR_RANGE
    if not lo <= value <= hi:
        raise InputError.one(option, "mission year", year,
                             f"a number of years in [{lo:g}, {hi:g}] (the degradation model's range)")
    return value


def degraded(value: float, rate_per_year: float, year: float) -> float:
    """A quantity after ``year`` years of compound yearly degradation: ``value * (1 - rate) ** year``."""
    return float(value) * (1.0 - float(rate_per_year)) ** float(year)


@dataclass(frozen=True)
class OrbitEnergy:
    """Energy of one orbit of a budget run [Wh]; SoC as fractions."""

    orbit: int
    timeline: str
    generated_wh: float
    demand_wh: float
    used_wh: float
    curtailed_wh: float
    losses_wh: float
    unserved_wh: float
    min_soc: float
    end_soc: float

    @property
    def margin_wh(self) -> float:
        """Generated minus demanded energy over the orbit [Wh]."""
        return self.generated_wh - self.demand_wh


@dataclass(frozen=True)
class Verdict:
    """Outcome of :func:`verdict` (see the module docstring for the rule)."""

    power_positive: bool
    reason: str
    repeats: int
    hours_to_depletion: float | None
    depletion_basis: str | None  # "simulated" | "extrapolated" | None
    deficit_wh_per_sequence: float  # E_{K-1} - E_K of the last repeat (> 0: draining)
    steady_min_soc: float  # min SoC over the last repeat
    steady_end_soc: float


@dataclass
class BudgetRun:
    """A budget run: the battery trace plus per-orbit energies."""

    timelines: list[str]
    step_s: float
    steps_per_orbit: int
    trace: BatteryTrace
    orbits: list[OrbitEnergy]
    verdict: Verdict
    beta_deg: float | None = None
    settings: dict = field(default_factory=dict)

    @property
    def min_soc(self) -> float:
        return float(self.trace.soc.min())

    @property
    def final_soc(self) -> float:
        return float(self.trace.soc[-1])


def _sequence_power(orbit_power: dict[str, tuple[np.ndarray, np.ndarray]], sequence: Sequence[str]):
    gen = np.concatenate([orbit_power[name][0] for name in sequence])
    load = np.concatenate([orbit_power[name][1] for name in sequence])
    return gen, load


def per_orbit(trace: BatteryTrace, sequence: Sequence[str], steps_per_orbit: int) -> list[OrbitEnergy]:
    """Split a trace into orbits of ``steps_per_orbit`` steps."""
    out = []
    soc = trace.soc
    for k, name in enumerate(sequence):
        a, b = k * steps_per_orbit, (k + 1) * steps_per_orbit
        out.append(OrbitEnergy(
            orbit=k + 1, timeline=name,
            generated_wh=float(trace.generated_wh[a:b].sum()),
            demand_wh=float(trace.demand_wh[a:b].sum()),
            used_wh=float(trace.used_wh[a:b].sum()),
            curtailed_wh=float(trace.curtailed_wh[a:b].sum()),
            losses_wh=float(trace.losses_wh[a:b].sum()),
            unserved_wh=float(trace.unserved_wh[a:b].sum()),
            min_soc=float(soc[a:b + 1].min()),
            end_soc=float(soc[b]),
        ))
    return out


def verdict(
    orbit_power: dict[str, tuple[np.ndarray, np.ndarray]],
    sequence: Sequence[str],
    step_s: float,
    battery: Battery,
    initial_wh: float,
    max_repeats: int = 2000,
) -> Verdict:
    """Repeat the sequence until periodic, depleted, or ``max_repeats`` (module docstring).

    Parameters
    ----------
    orbit_power : dict timeline -> (generation_w, load_w), each ``(steps_per_orbit,)``
    sequence : timeline names, one per orbit
    step_s : float
        Step length [s].
    battery : Battery
    initial_wh : float
        Stored energy at the start [Wh].
    """
    gen, load = _sequence_power(orbit_power, sequence)
    seq_h = gen.size * step_s / 3600.0
    tol = PERIODIC_TOL * battery.capacity_wh
    e_prev = float(initial_wh)
    for k in range(1, max_repeats + 1):
        tr = step_battery(gen, load, step_s, battery, e_prev)
        e_next = float(tr.stored_wh[-1])
        soc_min, soc_end = float(tr.soc.min()), float(tr.soc[-1])
        if tr.unserved_wh.sum() > 0.0:
            # Depleted: the first step that ends at the floor (load is shed from there on).
            at_floor = np.flatnonzero(tr.stored_wh[1:] <= battery.floor_wh + tol)
            j = int(at_floor[0]) if at_floor.size else int(np.flatnonzero(tr.unserved_wh > 0.0)[0])
            hours = (k - 1) * seq_h + (j + 1) * step_s / 3600.0
            return Verdict(False, "battery reaches its floor", k, hours, "simulated",
                           e_prev - e_next, soc_min, soc_end)
        if abs(e_next - e_prev) <= tol:
            return Verdict(True, "periodic steady state, every load served", k, None, None,
                           e_prev - e_next, soc_min, soc_end)
        if k == max_repeats:
            deficit = e_prev - e_next
            if deficit <= 0:
                return Verdict(True, "still filling after the last repeat", k, None, None,
                               deficit, soc_min, soc_end)
            hours = k * seq_h + (e_next - battery.floor_wh) / deficit * seq_h
            return Verdict(False, "draining (extrapolated from the SoC slope)", k, hours,
                           "extrapolated", deficit, soc_min, soc_end)
        e_prev = e_next
    raise AssertionError("unreachable")  # pragma: no cover


def run_budget(
    orbit_power: dict[str, tuple[np.ndarray, np.ndarray]],
    timelines: Sequence[str],
    step_s: float,
    battery: Battery,
    initial_soc: float,
    n_orbits: int | None = None,
    steps_per_orbit: int = STEPS_PER_ORBIT,
    max_repeats: int = 2000,
) -> BudgetRun:
    """Simulate ``n_orbits`` orbits cycling through ``timelines`` and judge the sequence.

    Parameters
    ----------
    orbit_power : dict timeline -> (generation_w, load_w), each ``(steps_per_orbit,)`` [W]
    timelines : the sequence of timelines, one per orbit (cycled to ``n_orbits``)
    step_s : step length [s]
    battery : Battery
    initial_soc : SoC at the start [fraction]
    n_orbits : orbits to simulate for the table (default 3 repeats of the sequence)
    """
    timelines = list(timelines)
    if n_orbits is None:
        n_orbits = 3 * len(timelines)
    shown = [timelines[k % len(timelines)] for k in range(n_orbits)]
    gen, load = _sequence_power(orbit_power, shown)
    e0 = initial_soc * battery.capacity_wh
    trace = step_battery(gen, load, step_s, battery, e0)
    v = verdict(orbit_power, timelines, step_s, battery, e0, max_repeats=max_repeats)
    return BudgetRun(timelines=timelines, step_s=step_s, steps_per_orbit=steps_per_orbit,
                     trace=trace, orbits=per_orbit(trace, shown, steps_per_orbit), verdict=v)


# ----------------------------------------------------------------------------- the pipeline
# From a spacecraft model and settings to per-orbit generation and load, then the run.

#: Samples per budget step for the step-average array power (10 per 1 % step).
SUBSAMPLES = 10
#: Seed 000 Eq. 2: the SWARM-EX orbit (a, i), used when a model file is given without an orbit.
SEED000_SMA_KM = 6798.14
SEED000_INCLINATION_DEG = 52.0


@dataclass(frozen=True)
class BudgetSettings:
    """Configurable items of the seed 000 Sec. VII budget; ``None`` = the model's value.

    Powers [W], energies [Wh], temperatures [deg C], angles [deg], years [yr].
    """

    beta_deg: float = 0.0
    year: float = 0.0                      # mission year: degradation of array and battery
    contingency: float | None = None
    capacity_wh: float | None = None       # BOL capacity
    battery_degradation_per_year: float | None = None
    initial_soc: float | None = None
    cell_temperature_c: float | None = None
    cell_peak_power_w: float | None = None
    cell_efficiency: float | None = None
    solar_degradation_per_year: float | None = None
    wing_panels: int | None = None
    body_panels: int | None = None
    cells_per_wing: int | None = None
    cells_per_body: int | None = None
    steps_per_orbit: int = STEPS_PER_ORBIT
    start_offset_pct: float = 0.0
    downlink_generation: str = "zero"      # "zero" (seed 000 Sec. V-H) | "profile"
    sma_km: float = SEED000_SMA_KM
    inclination_deg: float = SEED000_INCLINATION_DEG
    shadow_model: str = "conical"


def _dump(obj):
    return obj.model_dump() if hasattr(obj, "model_dump") else dict(obj)


def _panels_with_counts(panels: list[dict], kind: str, n_panels, cells) -> list[dict]:
    """The model's panels of one kind, resized to ``n_panels`` copies of its first panel
    (same normal) with ``cells`` cells each; unchanged when both are None."""
    mine = [p for p in panels if p.get("kind", "body") == kind]
    if n_panels is None and cells is None:
        return mine
    if not mine:
        if n_panels:
            raise InputError.one(f"--{kind}-panels", f"{kind} panels", n_panels,
                                 f"0: the model has no {kind} panel to copy the orientation of")
        return []
    n = len(mine) if n_panels is None else int(n_panels)
    out = []
    for k in range(n):
        p = dict(mine[k] if k < len(mine) else mine[0])
        p["name"] = f"{kind}-{k + 1}" if k >= len(mine) else p["name"]
        if cells is not None:
            p["cells"] = int(cells)
        out.append(p)
    return out


def array_for(model, s: BudgetSettings):
    """The model's solar array with the settings' overrides and degradation to ``s.year``."""
    spec = _dump(model.solar_array)
    for key, val in (("cell_temperature_c", s.cell_temperature_c), ("cell_peak_power_w", s.cell_peak_power_w),
                     ("cell_efficiency", s.cell_efficiency),
                     ("degradation_per_year", s.solar_degradation_per_year)):
        if val is not None:
            spec[key] = val
    panels = list(spec["panels"])
    spec["panels"] = (_panels_with_counts(panels, "wing", s.wing_panels, s.cells_per_wing)
                      + _panels_with_counts(panels, "body", s.body_panels, s.cells_per_body))
    if not spec["panels"]:
        raise InputError.one("--wing-panels/--body-panels", "panels", 0, "at least one solar panel")
    return solar_array_from_model({"name": model.name, "solar_array": spec}, eol=s.year > 0, year=s.year)


def battery_for(model, s: BudgetSettings) -> tuple[Battery, float]:
    """``(Battery, initial stored energy [Wh])`` with capacity degraded to ``s.year``."""
    b = model.battery
    cap0 = b.capacity_wh if s.capacity_wh is None else s.capacity_wh
    rate = b.degradation_per_year if s.battery_degradation_per_year is None else s.battery_degradation_per_year
    if not cap0 > 0:
        raise InputError.one("--capacity-wh", "battery capacity", cap0, "a capacity > 0 Wh")
    if not 0 <= rate < 1:
        raise InputError.one("--battery-degradation", "battery degradation per year", rate, "a fraction in [0, 1)")
    cap = degraded(cap0, rate, s.year)
    soc0 = b.initial_soc if s.initial_soc is None else s.initial_soc
    if not b.min_soc <= soc0 <= 1:
        raise InputError.one("--initial-soc", "initial SoC", soc0, f"a fraction in [{b.min_soc:g}, 1]")
    bat = Battery(cap, b.min_soc * cap, b.charge_efficiency, b.discharge_efficiency)
    return bat, soc0 * cap


def _directional_radios(model) -> set[str]:
    """Transmitter components of radios that must point (have a boresight)."""
    return {r.transmitter for r in (getattr(model, "radios", None) or []) if r.boresight_body is not None}


def segment_profile(model, seg) -> tuple[str, dict]:
    """The attitude profile and options a segment flies (its override, else its mode's)."""
    mode = model.mode_by_name(seg.mode)
    if seg.attitude:
        return seg.attitude, dict(seg.attitude_options or {})
    return mode.attitude, dict(mode.attitude_options or {})


def is_downlink(model, seg) -> bool:
    """A segment that points a directional radio at a ground station: its mode turns on the
    transmitter of a radio with a boresight, or it flies ``gs-track``."""
    profile, _ = segment_profile(model, seg)
    on = set(model.mode_by_name(seg.mode).components)
    return profile == "gs-track" or bool(on & _directional_radios(model))


def synthetic_orbit(s: BudgetSettings):
    """The circular orbit at ``s.beta_deg``, ``s.steps_per_orbit * SUBSAMPLES`` samples."""
    return circular_orbit(s.sma_km, s.inclination_deg, s.beta_deg,
                          n_steps=s.steps_per_orbit * SUBSAMPLES, shadow_model=s.shadow_model)


def profile_step_power_w(model, profile: str, options: dict, orbit, array, steps_per_orbit: int) -> np.ndarray:
    """Step-average array power [W] of one profile over the synthetic orbit, ``(steps_per_orbit,)``."""
    bore = None
    if profile in ("gs-track", "sci", "ognc") or options.get("target") == "station":
        radio = pointing_radio(model, options)
        bore = radio.boresight_body if radio is not None else None
    bf = body_frame_from(model.body_frame, xband_axis=bore)
    p = profile_power_w(profile, array, orbit.r_eci_km, orbit.v_eci_km_s, orbit.sun_eci_km,
                        orbit.sunlit_fraction, options, stations=None, body_frame=bf)
    return p.reshape(steps_per_orbit, -1).mean(axis=1)


@dataclass
class OrbitPower:
    """Per-step power of every timeline over one orbit of the synthetic orbit."""

    step_s: float
    period_s: float
    sunlit_fraction: np.ndarray                 # (steps,) step average
    by_timeline: dict[str, tuple[np.ndarray, np.ndarray]]  # name -> (generation_w, load_w)
    profile_w: dict[tuple, np.ndarray]          # (profile, options json) -> (steps,)


def orbit_power(model, timelines: dict, s: BudgetSettings, loads: dict | None = None) -> OrbitPower:
    """Generation and load per step for each timeline (one orbit from the ascending node).

    Each segment flies its profile, so a step's generation is the occupancy-weighted
    profile power; downlink segments generate nothing when ``s.downlink_generation ==
    "zero"`` (seed 000 Sec. V-H: the array turned away toward the station, worst case).
    """
    import json

    if s.downlink_generation not in ("zero", "profile"):
        raise InputError.one("--downlink-generation", "downlink generation", s.downlink_generation, "zero or profile")
    loads = loads if loads is not None else mode_loads(model, s.contingency)
    array = array_for(model, s)
    orbit = synthetic_orbit(s)
    n = s.steps_per_orbit
    cache: dict[tuple, np.ndarray] = {}
    out: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for name, tl in timelines.items():
        occ = segment_occupancy(tl, n, s.start_offset_pct)          # (n, n_seg)
        gen = np.zeros(n)
        load = np.zeros(n)
        for j, seg in enumerate(tl.segments):
            load += occ[:, j] * loads[seg.mode].load_w
            if s.downlink_generation == "zero" and is_downlink(model, seg):
                continue
            profile, opts = segment_profile(model, seg)
            key = (profile, json.dumps(opts, sort_keys=True, default=str))
            if key not in cache:
                cache[key] = profile_step_power_w(model, profile, opts, orbit, array, n)
            gen += occ[:, j] * cache[key]
        out[name] = (gen, load)
    lit = np.asarray(orbit.sunlit_fraction, float).reshape(n, -1).mean(axis=1)
    return OrbitPower(orbit.period_s / n, orbit.period_s, lit, out, cache)


def budget(model, sequence: Sequence[str], s: BudgetSettings, timelines: dict,
           n_orbits: int | None = None) -> BudgetRun:
    """Seed 000 Sec. VII power budget of ``sequence`` (timeline names, one per orbit)."""
    used = {name: timelines[name] for name in dict.fromkeys(sequence)}
    op = orbit_power(model, used, s)
    bat, e0 = battery_for(model, s)
    run = run_budget(op.by_timeline, sequence, op.step_s, bat, e0 / bat.capacity_wh,
                     n_orbits=n_orbits, steps_per_orbit=s.steps_per_orbit)
    run.beta_deg = s.beta_deg
    run.settings = {"capacity_wh": bat.capacity_wh, "floor_wh": bat.floor_wh, "year": s.year,
                    "array_peak_w": float(array_for(model, s).peak_w), "period_s": op.period_s,
                    "step_s": op.step_s}
    return run
