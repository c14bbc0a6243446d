"""Benchmark: our geometry precompute against skyfield's per-object path, side by side.

    python benchmarks/precompute.py            # 3 satellites x 7 days at 10 s x 5 stations

Ours: ``compute_geometry_for`` (sgp4 SatrecArray, GMST rotation, interpolated DE421 Sun,
conical shadow, beta, look angles, windows refined by bisection).  Reference: skyfield's
``EarthSatellite.at()`` (TEME -> GCRS with full precession-nutation per time),
``is_sunlit``, ``(sat - topos).at(t).altaz()`` and ``find_events``, computing the same
quantities.  Prints one table: stage, wall time ours / skyfield, ratio, max difference.

To add a row (e.g. "power per mode" once ``swarmsched.power`` exists), append a function
to ``EXTRA_ROWS`` below: it gets the context dict and returns a :class:`Row`.
"""
from __future__ import annotations

import argparse
import time
import warnings
from dataclasses import dataclass
from typing import Callable

import numpy as np

from swarmsched.geometry import Station, TimeGrid, compute_geometry_for
from swarmsched.geometry.orbits import satrec_from_elements, tle_lines
from swarmsched.geometry.sun import skyfield_context, skyfield_times

EPOCH = "2024-03-20T00:00:00Z"
STATIONS = [
    Station("boulder", 40.015, -105.27, 1655.0, 5.0),
    Station("ann-arbor", 42.17, -83.45, 280.0, 10.0),
    Station("sri", 37.25, -122.9, 0.0, 10.0),
    Station("fairbanks", 64.86, -147.85, 150.0, 10.0),
    Station("svalbard", 78.23, 15.39, 500.0, 5.0),
]


def satellites():
    """SWARM-EX (seed 000 Eq. 2), RAX-like (72 deg, 675 km), CIRBE (97 deg, 500 km)."""
    return [
        satrec_from_elements(EPOCH, 0.001, 52.0, 45.0, 90.0, 0.0, semi_major_axis_km=6798.14),
        satrec_from_elements(EPOCH, 0.003545, 72.0, 100.0, 0.0, 0.0, semi_major_axis_km=7053.135),
        satrec_from_elements(EPOCH, 0.0, 97.0, 180.0, 0.0, 0.0, altitude_km=500.0),
    ]


@dataclass
class Row:
    stage: str
    ours_s: float | None
    reference_s: float | None
    difference: str

    def cells(self) -> list[str]:
        ratio = (f"{self.reference_s / self.ours_s:,.0f}x" if self.ours_s and self.reference_s
                 else "-")
        fmt = lambda x: "-" if x is None else f"{x:.3f}"
        return [self.stage, fmt(self.ours_s), fmt(self.reference_s), ratio, self.difference]


#: Extra rows: functions ``ctx -> Row``.  ``ctx`` holds "geometry" (our Geometry),
#: "grid", "satrecs", "stations", "skyfield" (dict of skyfield results).  Add e.g. a
#: "power per mode" row here.
EXTRA_ROWS: list[Callable[[dict], Row]] = []


def power_per_mode_row(ctx: dict) -> Row:
    """Solar power per mode for all 21 SWARM-EX modes, 3 satellites, same grid.

    The geometry of ``instances/swarmex-sci.yaml`` is computed at this run's step and
    horizon (not timed here: it is the "total" row's work); the row times
    ``mode_power_w`` alone, best of 3, on top of it.
    """
    from pathlib import Path

    from swarmsched.geometry import compute_geometry
    from swarmsched.power.generation import mode_power_w
    from swarmsched.scenario import load_scenario

    grid = ctx["grid"]
    path = Path(__file__).resolve().parents[1] / "instances" / "swarmex-sci.yaml"
    scenario = load_scenario(path).model_copy(
        update={"step_s": grid.step_s, "duration_s": grid.n_steps * grid.step_s})
    geometry = compute_geometry(scenario, progress=False)
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        power = mode_power_w(scenario, geometry)
        best = min(best, time.perf_counter() - t0)
    n_modes = next(iter(power.values())).shape[1]
    return Row(f"power per mode ({n_modes} SWARM-EX modes)", best, None,
               f"{len(power)} sat x {geometry.grid.n_steps} steps; goal < 0.5 s")


EXTRA_ROWS.append(power_per_mode_row)


def run(days: float, step_s: float) -> list[Row]:
    warnings.simplefilter("ignore")
    from skyfield.api import EarthSatellite, wgs84

    ts, eph = skyfield_context()
    sats = satellites()
    grid = TimeGrid.from_horizon(EPOCH, days * 86400.0, step_s)
    compute_geometry_for(sats[:1], TimeGrid.from_horizon(EPOCH, 600.0, 60.0), STATIONS[:1])  # warm-up (imports, ephemeris)

    # Ours: best of 3 runs (as timeit does: the minimum is the least disturbed by other load
    # on the machine); skyfield's path runs once (it takes ~10 s).
    runs = []
    for _ in range(3):
        t0 = time.perf_counter()
        geo = compute_geometry_for(sats, grid, STATIONS)
        runs.append((time.perf_counter() - t0, geo))
    ours_total, geo = min(runs, key=lambda x: x[0])
    tm = geo.timings_s

    # ---- skyfield path ------------------------------------------------------------
    sky: dict = {}
    t = skyfield_times(grid.start_utc, grid.t_s)
    esats = [EarthSatellite(*tle_lines(s), f"sat{i}", ts) for i, s in enumerate(sats)]
    c = time.perf_counter()
    pos = [e.at(t) for e in esats]
    sky["propagate+frames"] = time.perf_counter() - c
    c = time.perf_counter()
    sun = (eph["sun"] - eph["earth"]).at(t).position.km
    lit = [p.is_sunlit(eph) for p in pos]
    beta = []
    for p in pos:
        h = np.cross(p.position.km.T, p.velocity.km_per_s.T)
        h /= np.linalg.norm(h, axis=1, keepdims=True)
        s = (sun / np.linalg.norm(sun, axis=0)).T
        beta.append(np.degrees(np.arcsin(np.sum(h * s, axis=1))))
    sky["sun+shadow+beta"] = time.perf_counter() - c
    c = time.perf_counter()
    tops = [wgs84.latlon(st.lat_deg, st.lon_deg, st.altitude_m) for st in STATIONS]
    el = np.empty(geo.elevation_deg.shape)
    for i, e in enumerate(esats):
        for j, top in enumerate(tops):
            el[i, :, j] = (e - top).at(t).altaz()[0].degrees
    sky["look angles"] = time.perf_counter() - c
    c = time.perf_counter()
    t_end = ts.from_datetime(grid.end_utc)
    events = {}
    for i, e in enumerate(esats):
        for j, top in enumerate(tops):
            tt, ev = e.find_events(top, t[0], t_end, altitude_degrees=STATIONS[j].min_elevation_deg)
            events[i, j] = (np.array([x.timestamp() for x in tt.utc_datetime()]), ev)
    sky["windows"] = time.perf_counter() - c
    sky_total = sum(sky.values())

    # ---- differences --------------------------------------------------------------
    d_el = float(np.nanmax(np.abs(el - geo.elevation_deg)))
    d_beta = float(np.nanmax(np.abs(np.array(beta) - geo.beta_deg)))
    lit_disagree = sum(int(np.sum(l != (f >= 0.5))) for l, f in zip(lit, geo.sunlit_fraction))
    d_win, n_win, n_unmatched = 0.0, 0, 0
    for (i, j), (when, ev) in events.items():
        ours = [w for w in geo.windows if w.satellite == f"sat{i}" and w.station == STATIONS[j].name]
        for kind, attr in ((0, "aos_utc"), (2, "los_utc")):
            ref = when[ev == kind]
            mine = np.array([getattr(w, attr).timestamp() for w in ours])
            # skip passes cut by the horizon edges (find_events reports no event there)
            mine = mine[(mine > grid.start_utc.timestamp() + 1) & (mine < grid.end_utc.timestamp() - 1)]
            if len(ref) != len(mine):
                n_unmatched += abs(len(ref) - len(mine))
                continue
            if len(ref):
                d_win = max(d_win, float(np.max(np.abs(ref - mine))))
                n_win += len(ref)
    n_samples = lit[0].size * len(lit)
    rows = [
        Row("propagation + TEME->Earth-fixed", tm["propagate"] + tm["frames"],
            sky["propagate+frames"], "(skyfield: TEME->GCRS->ITRS per time)"),
        Row("Sun + shadow + beta", tm["sun+ut1"] + tm["sun/shadow/beta"], sky["sun+shadow+beta"],
            f"beta {d_beta:.1e} deg; sunlit differs on {lit_disagree}/{n_samples} samples"),
        Row("station look angles", tm["look angles"], sky["look angles"],
            f"elevation {d_el:.1e} deg"),
        Row("windows (AOS/LOS/max el)", tm["events"], sky["windows"],
            f"{n_win} AOS+LOS times, max {d_win:.2f} s; {n_unmatched} unmatched"),
        Row("total", ours_total, sky_total,
            f"{len(sats)} sat x {grid.n_steps} steps x {len(STATIONS)} stations"),
    ]
    ctx = {"geometry": geo, "grid": grid, "satrecs": sats, "stations": STATIONS, "skyfield": sky}
    rows += [f(ctx) for f in EXTRA_ROWS]
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--days", type=float, default=7.0)
    ap.add_argument("--step-s", type=float, default=10.0)
    args = ap.parse_args()
    rows = run(args.days, args.step_s)
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"Geometry precompute: 3 satellites x {args.days:g} days at "
                        f"{args.step_s:g} s x {len(STATIONS)} stations")
    for col in ("stage", "ours [s]", "skyfield [s]", "ratio", "max difference"):
        table.add_column(col.replace("[", "\\["))
    for r in rows:
        table.add_row(*r.cells())
    Console(width=140).print(table)
    import os
    print(f"ours: best of 3 runs; skyfield: one run.  load average {os.getloadavg()[0]:.2f} "
          f"on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
