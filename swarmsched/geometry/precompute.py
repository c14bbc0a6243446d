"""The geometry pipeline: orbits -> states -> frames -> Sun/shadow/beta -> look angles -> events.

:func:`compute_geometry` takes a loaded scenario; :func:`compute_geometry_for` takes
plain inputs (Satrecs, station and target tuples) and is what tests and benchmarks call.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np
from sgp4.api import Satrec

from swarmsched.constants import SECONDS_PER_DAY
from swarmsched.errors import NO_VALUE, InputError, Problem
from swarmsched.geometry.access import (
    AccessWindow,
    Eclipse,
    TargetPass,
    find_intervals,
    refine_maximum,
)
from swarmsched.geometry.beta import beta_deg as _beta_deg
from swarmsched.geometry.frames import gmst_rad, teme_to_ecef
from swarmsched.geometry.orbits import orbit_tle, satrec_from_tle, tle_lines
from swarmsched.geometry.propagate import COARSE_STEP_S, first_failures, propagate, propagate_one
from swarmsched.geometry.stations import (
    geodetic_from_ecef,
    geodetic_latlon_deg,
    ground_distance_km,
    look_angles,
    target_distance_km,
)
from swarmsched.geometry.sun import (
    SUN_NODE_STEP_S,
    SunInterpolator,
    dut1_s,
    shadow_angles,
    shadow_function_km,
    sun_teme_exact_km,
    visible_disk_fraction,
)
from swarmsched.geometry.sun import sunlit_fraction as _sunlit_fraction
from swarmsched.geometry.timegrid import TimeGrid, iso_utc, iso_utc_many
from swarmsched.workload import check_workload


@dataclass(frozen=True)
class Station:
    """A ground station: WGS-84 geodetic position and elevation mask."""

    name: str
    lat_deg: float
    lon_deg: float
    altitude_m: float = 0.0
    min_elevation_deg: float = 0.0


@dataclass(frozen=True)
class Target:
    """A target zone: a ground circle."""

    name: str
    lat_deg: float
    lon_deg: float
    radius_km: float


@dataclass
class Geometry:
    """Per-step geometry of every satellite (see docs/architecture.md Sec. 7.2, "Geometry")."""

    grid: TimeGrid
    satellite_names: list[str]
    station_names: list[str]
    target_names: list[str]
    r_eci_km: np.ndarray            # (n_sat, n, 3) TEME
    v_eci_km_s: np.ndarray          # (n_sat, n, 3) TEME
    r_ecef_km: np.ndarray           # (n_sat, n, 3)
    v_ecef_km_s: np.ndarray         # (n_sat, n, 3) Earth-relative
    sun_eci_km: np.ndarray          # (n, 3) TEME
    sunlit_fraction: np.ndarray     # (n_sat, n) 1 full Sun, 0 umbra
    beta_deg: np.ndarray            # (n_sat, n)
    elevation_deg: np.ndarray       # (n_sat, n, n_station)
    azimuth_deg: np.ndarray         # (n_sat, n, n_station)
    range_km: np.ndarray            # (n_sat, n, n_station)
    in_target: np.ndarray           # (n_sat, n, n_target) bool
    target_distance_km: np.ndarray  # (n_sat, n, n_target)
    error_code: np.ndarray          # (n_sat, n) int, 0 = ok
    windows: list[AccessWindow]
    eclipses: list[Eclipse]
    target_passes: list[TargetPass]
    satrecs: list[Satrec]
    stations: list[Station]
    targets: list[Target]
    shadow_model: str = "conical"
    tles: list[tuple[str, str]] = field(default_factory=list)
    timings_s: dict[str, float] = field(default_factory=dict)


class _Progress:
    """A rich progress bar on stderr that only appears once the work has taken > 1 s."""

    def __init__(self, enabled: bool, total: int):
        self.enabled, self.total = enabled, total
        self.t0 = time.perf_counter()
        self.bar = None
        self.done = 0
        self.task = None

    def advance(self, label: str) -> None:
        self.done += 1
        if not self.enabled:
            return
        if self.bar is None and time.perf_counter() - self.t0 > 1.0:
            from rich.console import Console
            from rich.progress import Progress

            self.bar = Progress(console=Console(stderr=True), transient=True)
            self.bar.start()
            self.task = self.bar.add_task("geometry", total=self.total, completed=self.done)
        if self.bar is not None:
            self.bar.update(self.task, completed=self.done, description=f"geometry: {label}")

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


class _Clock:
    """Earth rotation angle and Sun at arbitrary offsets of a horizon."""

    def __init__(self, grid: TimeGrid, t_end_s: float):
        self.grid = grid
        # UT1 - UTC on the grid (and the end), linearly interpolated in between.
        self.t_nodes = np.append(grid.t_s, t_end_s) if t_end_s > grid.t_s[-1] else grid.t_s
        self.dut1 = dut1_s(grid.start_utc, self.t_nodes)
        if grid.step_s >= SUN_NODE_STEP_S:
            # Coarse grids (beta surveys): exact evaluation is cheaper than hourly nodes.
            self.sun = lambda t_s: sun_teme_exact_km(grid.start_utc, t_s)
        else:
            self.sun = SunInterpolator(grid.start_utc, 0.0, t_end_s)

    def gmst(self, t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        jd, fr = self.grid.julian(t_s)
        return gmst_rad(jd, fr + np.interp(t_s, self.t_nodes, self.dut1) / SECONDS_PER_DAY)


def _max_elevation_brackets(spans, el_sat: np.ndarray, t_ext: np.ndarray, step_s: float):
    """Per window (flattened over stations): ``(row, lo_s, hi_s)`` around its highest sample."""
    rows, lo, hi = [], [], []
    for j, row_spans in enumerate(spans):
        for a, b in row_spans:
            k0 = int(np.searchsorted(t_ext, a, side="left"))      # samples with a <= t <= b
            k1 = int(np.searchsorted(t_ext, b, side="right"))
            if k1 > k0:
                k = k0 + int(np.nanargmax(el_sat[k0:k1, j]))
                lo.append(max(a, t_ext[k] - step_s))
                hi.append(min(b, t_ext[k] + step_s))
            else:
                lo.append(a)
                hi.append(b)
            rows.append(j)
    return np.array(rows, dtype=int), np.array(lo, dtype=float), np.array(hi, dtype=float)


def _sunlit_share(a_s: float, b_s: float, dark: list[tuple[float, float]]) -> float:
    """Share of ``[a_s, b_s]`` outside the eclipse intervals ``dark`` [fraction]."""
    shade = sum(max(0.0, min(b_s, d) - max(a_s, c)) for c, d in dark)
    return 1.0 - shade / (b_s - a_s) if b_s > a_s else float(not any(c <= a_s <= d for c, d in dark))


def _station_windows(satellite: str, stations, spans, el_sat: np.ndarray, t_ext: np.ndarray, grid: TimeGrid,
                     elev_g, ecef_at, dark: list[tuple[float, float]], tol_s: float) -> list[AccessWindow]:
    """The access windows of one satellite from its refined ``spans`` per station.

    Maximum elevation by golden-section search; azimuths at AOS, LOS and the maximum from the
    satellite re-propagated at those times; sunlight from the refined eclipse intervals.
    """
    rows, lo, hi = _max_elevation_brackets(spans, el_sat, t_ext, grid.step_s)
    t_max, g_max = refine_maximum(elev_g, rows, lo, hi, tol_s)
    flat = [(j, a, b) for j, row_spans in enumerate(spans) for a, b in row_spans]
    if not flat:
        return []
    aos = np.array([a for _, a, _ in flat])
    los = np.array([b for _, _, b in flat])
    _, r_ecef = ecef_at(np.concatenate([aos, los, t_max]))
    lat = np.array([s.lat_deg for s in stations], dtype=float)
    lon = np.array([s.lon_deg for s in stations], dtype=float)
    alt = np.array([s.altitude_m for s in stations], dtype=float)
    _, az, _ = look_angles(r_ecef, lat, lon, alt)                     # (3 m, n_station)
    m = len(flat)
    az_at = az[np.arange(3 * m), np.tile(rows, 3)].reshape(3, m)
    out = []
    for k, ((j, a, b), gm, tm) in enumerate(zip(flat, g_max, t_max)):
        out.append(AccessWindow(
            satellite, stations[j].name, grid.utc_at(a), grid.utc_at(b), b - a,
            float(gm + stations[j].min_elevation_deg),
            aos_azimuth_deg=float(az_at[0, k]), los_azimuth_deg=float(az_at[1, k]),
            max_elevation_azimuth_deg=float(az_at[2, k]), max_elevation_utc=grid.utc_at(tm),
            sunlit_fraction=_sunlit_share(a, b, dark), sunlit=not any(c <= tm <= d for c, d in dark)))
    return out


def _shadow(r_teme: np.ndarray, sun: np.ndarray, shadow_model: str) -> tuple[np.ndarray, np.ndarray]:
    """``(sunlit fraction, shadow function [km])`` (n_sat, n_ext); one set of disk angles
    serves both in the conical model."""
    if shadow_model == "conical":
        a_sun, b_earth, c_sep = shadow_angles(r_teme, sun)
        return visible_disk_fraction(a_sun, b_earth, c_sep), c_sep - b_earth
    return _sunlit_fraction(r_teme, sun, shadow_model), shadow_function_km(r_teme, sun, shadow_model)


@dataclass(frozen=True)
class _Look:
    """Where the stations and targets are, and how the fleet sees them on the event grid."""

    lat: np.ndarray      # (n_station,) [deg]
    lon: np.ndarray      # (n_station,) [deg]
    alt: np.ndarray      # (n_station,) [m]
    mask: np.ndarray     # (n_station,) elevation mask [deg]
    el: np.ndarray       # (n_sat, n_ext, n_station) [deg]
    az: np.ndarray       # (n_sat, n_ext, n_station) [deg]
    rng: np.ndarray      # (n_sat, n_ext, n_station) [km]
    t_lat: np.ndarray    # (n_target,) [deg]
    t_lon: np.ndarray    # (n_target,) [deg]
    t_rad: np.ndarray    # (n_target,) zone radius [km]
    dist: np.ndarray     # (n_sat, n_ext, n_target) ground distance [km]


def _look(r_ecef: np.ndarray, stations: list, targets: list) -> _Look:
    n_sat, n_ext = r_ecef.shape[:2]
    lat = np.array([s.lat_deg for s in stations], dtype=float)
    lon = np.array([s.lon_deg for s in stations], dtype=float)
    alt = np.array([s.altitude_m for s in stations], dtype=float)
    mask = np.array([s.min_elevation_deg for s in stations], dtype=float)
    if stations:
        el, az, rng = look_angles(r_ecef, lat, lon, alt)
    else:
        el = az = rng = np.zeros((n_sat, n_ext, 0))
    t_lat = np.array([t.lat_deg for t in targets], dtype=float)
    t_lon = np.array([t.lon_deg for t in targets], dtype=float)
    t_rad = np.array([t.radius_km for t in targets], dtype=float)
    dist = target_distance_km(r_ecef, t_lat, t_lon) if targets else np.zeros((n_sat, n_ext, 0))
    return _Look(lat, lon, alt, mask, el, az, rng, t_lat, t_lon, t_rad, dist)


def _satellite_events(i: int, name: str, sat: Satrec, grid: TimeGrid, clock: _Clock, t_ext: np.ndarray,
                      shadow_g: np.ndarray, look: _Look, stations: list, targets: list, shadow_model: str,
                      tol_s: float) -> tuple[list, list, list]:
    """``(windows, eclipses, target passes)`` of satellite ``i``: each sampled crossing
    refined to ``tol_s`` on the satellite's own propagation."""
    def ecef_at(t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        _, r, _ = propagate_one(sat, *grid.julian(t_s))
        th, thd = clock.gmst(t_s)
        return r, teme_to_ecef(r, None, th, thd)[0]

    def elev_g(rows: np.ndarray, t_s: np.ndarray) -> np.ndarray:
        _, re = ecef_at(t_s)
        e, _, _ = look_angles(re, look.lat, look.lon, look.alt)          # (m, n_station)
        return e[np.arange(len(rows)), rows] - look.mask[rows]

    def shadow_neg(rows: np.ndarray, t_s: np.ndarray) -> np.ndarray:
        r, _ = ecef_at(t_s)
        return -shadow_function_km(r, clock.sun(t_s), shadow_model)

    def target_g(rows: np.ndarray, t_s: np.ndarray) -> np.ndarray:
        # one distance per crossing, to its own target: memory linear in the crossings
        _, re = ecef_at(t_s)
        la, lo = geodetic_latlon_deg(re)
        return look.t_rad[rows] - ground_distance_km(la, lo, look.t_lat[rows], look.t_lon[rows])

    dark = find_intervals(-shadow_g[None, :], t_ext, shadow_neg, tol_s)[0]
    eclipses = [Eclipse(name, grid.utc_at(a), grid.utc_at(b)) for a, b in dark]
    windows: list[AccessWindow] = []
    if stations:
        spans = find_intervals((look.el[i] - look.mask).T, t_ext, elev_g, tol_s)
        windows = _station_windows(name, stations, spans, look.el[i], t_ext, grid, elev_g, ecef_at, dark, tol_s)
    passes: list[TargetPass] = []
    if targets:
        g = (look.t_rad - look.dist[i]).T
        for k, row_spans in enumerate(find_intervals(g, t_ext, target_g, tol_s)):
            passes += [TargetPass(name, targets[k].name, grid.utc_at(a), grid.utc_at(b)) for a, b in row_spans]
    return windows, eclipses, passes


def compute_geometry_for(
    satrecs: Sequence[Satrec],
    grid: TimeGrid,
    stations: Sequence[Station] = (),
    targets: Sequence[Target] = (),
    *,
    names: Sequence[str] | None = None,
    shadow_model: str = "conical",
    progress: bool = False,
    tol_s: float = 0.05,
) -> Geometry:
    """Geometry of ``satrecs`` on ``grid`` (see :class:`Geometry`).

    Events (windows, eclipses, target passes) cover ``[start, start + duration_s]``: the
    sampled arrays have ``grid.n_steps`` samples, the event search one more sample at the
    end of the horizon.
    """
    timings: dict[str, float] = {}
    tick = time.perf_counter()

    def lap(name: str) -> None:
        nonlocal tick
        now = time.perf_counter()
        timings[name] = timings.get(name, 0.0) + now - tick
        tick = now

    satrecs = list(satrecs)
    names = list(names) if names is not None else [f"sat{i}" for i in range(len(satrecs))]
    stations, targets = list(stations), list(targets)
    bar = _Progress(progress, total=6)

    # Event search grid = the samples plus the horizon end.
    t_end = grid.duration_s
    t_ext = np.append(grid.t_s, t_end) if t_end > grid.t_s[-1] + 1e-9 else grid.t_s
    clock = _Clock(grid, t_end)
    lap("sun+ut1")

    jd, fr = grid.julian(t_ext)
    err, r_teme, v_teme = propagate(satrecs, jd, fr)
    lap("propagate")
    bar.advance("propagated")

    theta, theta_dot = clock.gmst(t_ext)
    r_ecef, v_ecef = teme_to_ecef(r_teme, v_teme, theta, theta_dot)
    lap("frames")
    bar.advance("frames")

    sun = clock.sun(t_ext)
    frac, shadow_g = _shadow(r_teme, sun, shadow_model)
    beta = _beta_deg(r_teme, v_teme, sun)
    lap("sun/shadow/beta")
    bar.advance("sun, shadow, beta")

    look = _look(r_ecef, stations, targets)
    lap("look angles")
    bar.advance("look angles")

    windows: list[AccessWindow] = []
    eclipses: list[Eclipse] = []
    passes: list[TargetPass] = []
    for i, sat in enumerate(satrecs):
        w, e, p = _satellite_events(i, names[i], sat, grid, clock, t_ext, shadow_g[i], look, stations, targets,
                                    shadow_model, tol_s)
        windows += w
        eclipses += e
        passes += p
    windows.sort(key=lambda w: (w.aos_utc, w.satellite, w.station))
    lap("events")
    bar.advance("events")

    s = slice(0, grid.n_steps)
    geo = Geometry(
        grid=grid, satellite_names=names, station_names=[st.name for st in stations],
        target_names=[t.name for t in targets],
        r_eci_km=r_teme[:, s], v_eci_km_s=v_teme[:, s], r_ecef_km=r_ecef[:, s],
        v_ecef_km_s=v_ecef[:, s], sun_eci_km=sun[s], sunlit_fraction=frac[:, s],
        beta_deg=beta[:, s], elevation_deg=look.el[:, s], azimuth_deg=look.az[:, s], range_km=look.rng[:, s],
        in_target=(look.dist[:, s] <= look.t_rad), target_distance_km=look.dist[:, s], error_code=err[:, s],
        windows=windows, eclipses=eclipses, target_passes=passes, satrecs=satrecs,
        stations=stations, targets=targets, shadow_model=shadow_model,
        tles=[tle_lines(x) for x in satrecs], timings_s=timings,
    )
    bar.advance("done")
    bar.close()
    return geo


def scenario_satrecs(scenario: Any) -> tuple[list[tuple[str, str]], list[Satrec]]:
    """The TLE of every spacecraft (given, or exported from OMM / elements) and its record.

    Satellites given by elements or OMM are propagated from their exported TLE, so the TLE
    that ``swarmsched access --json`` prints is exactly the one propagated.
    """
    tles = [orbit_tle(sc.orbit, satnum=90000 + i) for i, sc in enumerate(scenario.spacecraft)]
    return tles, [satrec_from_tle(*lines) for lines in tles]


@dataclass(frozen=True)
class PropagationFailure:
    """The first sample of one satellite's horizon that cannot be planned on."""

    satellite: str
    t_s: float          #: offset of the failed sample from the start [s]
    utc: str            #: its UTC (ISO 8601)
    reason: str         #: sgp4's words, or the height the satellite fell to

    def problem(self, file: str) -> Problem:
        """One line naming the satellite, the UTC and the reason."""
        return Problem(file, f"spacecraft[{self.satellite}].orbit", NO_VALUE,
                       f"{self.satellite} cannot be propagated from {self.utc} ({self.reason}); expected an orbit "
                       "that holds over the horizon (a shorter --horizon, a fresh element set, or "
                       "--truncate-at-decay to plan up to the last good step)")


def propagation_failures(scenario: Any, step_s: float | None = None,
                         duration_s: float | None = None) -> list[PropagationFailure]:
    """Every satellite of ``scenario`` that sgp4 cannot carry over the horizon, at ``step_s``.

    Parameters
    ----------
    scenario : Scenario
    step_s : float, optional
        Sample spacing [s]; default the scenario's ``step_s`` (``validate`` passes
        :data:`~swarmsched.geometry.propagate.COARSE_STEP_S` or the step when that is coarser).
    duration_s : float, optional
        Horizon [s]; default the scenario's ``duration_s``.  The end of the horizon is sampled too.
    """
    duration = float(scenario.duration_s if duration_s is None else duration_s)
    step = float(scenario.step_s if step_s is None else step_s)
    names = [sc.name for sc in scenario.spacecraft]
    _, sats = scenario_satrecs(scenario)
    grid = TimeGrid.from_horizon(scenario.start_utc, duration, min(step, duration))
    t = np.append(grid.t_s, duration) if duration > grid.t_s[-1] + 1e-9 else grid.t_s
    jd, fr = grid.julian(t)
    return [PropagationFailure(names[i], float(t[k]), iso_utc(grid.utc_at(float(t[k]))), reason)
            for i, k, reason in first_failures(sats, jd, fr)]


def check_propagation(scenario: Any, coarse: bool = False) -> list[Problem]:
    """Problems of the satellites that fail inside the horizon (coarse: at >= 60 s, for ``validate``)."""
    step = max(float(scenario.step_s), COARSE_STEP_S) if coarse else None
    file = str(getattr(scenario, "path", None) or scenario.name)
    return [f.problem(file) for f in propagation_failures(scenario, step)]


def compute_geometry(scenario: Any, progress: bool = True) -> Geometry:
    """Geometry of a loaded scenario (``swarmsched.scenario.load_scenario``).

    Uses ``scenario.start_utc, duration_s, step_s, shadow_model``, each
    ``spacecraft[i].name`` and ``.orbit`` (tle | omm | elements), ``ground_stations`` and
    ``targets`` (see docs/architecture.md Sec. 7.1).
    """
    check_workload(scenario, phases=("geometry", "build"))   # refuse geometry that cannot finish before allocating
    grid = TimeGrid.from_horizon(scenario.start_utc, float(scenario.duration_s),
                                 float(scenario.step_s))
    problems = check_propagation(scenario)
    if problems:
        raise InputError(problems)
    tles, sats = scenario_satrecs(scenario)
    stations = [Station(st.name, float(st.lat_deg), float(st.lon_deg),
                        float(getattr(st, "altitude_m", 0.0) or 0.0),
                        float(getattr(st, "min_elevation_deg", 0.0) or 0.0))
                for st in (getattr(scenario, "ground_stations", None) or [])]
    targets = [Target(t.name, float(t.lat_deg), float(t.lon_deg), float(t.radius_km))
               for t in (getattr(scenario, "targets", None) or [])]
    model = str(getattr(scenario, "shadow_model", "conical") or "conical")
    model = getattr(model, "value", model)
    geo = compute_geometry_for(sats, grid, stations, targets,
                               names=[sc.name for sc in scenario.spacecraft],
                               shadow_model=model, progress=progress)
    geo.tles = tles
    return geo


def geometry_frame(geometry: Geometry):
    """Long per-step table: one row per (satellite, step), station/target columns suffixed.

    Columns: ``time_utc`` (ISO 8601 UTC with ``Z``), ``t_s, satellite, error_code, r_eci_{x,y,z}_km, v_eci_{x,y,z}_km_s,
    r_ecef_{x,y,z}_km, sun_eci_{x,y,z}_km, lat_deg, lon_deg, alt_km`` (the ground track: WGS-84
    geodetic latitude, longitude and height of the satellite), ``sunlit_fraction, beta_deg``, then per station
    ``elevation_deg.<station>, azimuth_deg.<station>, range_km.<station>`` and per target
    ``in_target.<target>, target_distance_km.<target>``.
    """
    import pandas as pd

    g = geometry
    n = g.grid.n_steps
    times = iso_utc_many(g.grid.start_utc, g.grid.t_s)
    frames = []
    for i, name in enumerate(g.satellite_names):
        cols: dict[str, Any] = {"time_utc": times, "t_s": g.grid.t_s,
                                "satellite": np.full(n, name, dtype=object),
                                "error_code": g.error_code[i]}
        for label, arr, unit in (("r_eci", g.r_eci_km, "km"), ("v_eci", g.v_eci_km_s, "km_s"),
                                 ("r_ecef", g.r_ecef_km, "km")):
            for k, axis in enumerate("xyz"):
                cols[f"{label}_{axis}_{unit}"] = arr[i, :, k]
        for k, axis in enumerate("xyz"):
            cols[f"sun_eci_{axis}_km"] = g.sun_eci_km[:, k]
        cols["lat_deg"], cols["lon_deg"], cols["alt_km"] = geodetic_from_ecef(g.r_ecef_km[i])
        cols["sunlit_fraction"] = g.sunlit_fraction[i]
        cols["beta_deg"] = g.beta_deg[i]
        for j, st in enumerate(g.station_names):
            cols[f"elevation_deg.{st}"] = g.elevation_deg[i, :, j]
            cols[f"azimuth_deg.{st}"] = g.azimuth_deg[i, :, j]
            cols[f"range_km.{st}"] = g.range_km[i, :, j]
        for k, tg in enumerate(g.target_names):
            cols[f"in_target.{tg}"] = g.in_target[i, :, k]
            cols[f"target_distance_km.{tg}"] = g.target_distance_km[i, :, k]
        frames.append(pd.DataFrame(cols))
    return pd.concat(frames, ignore_index=True)
