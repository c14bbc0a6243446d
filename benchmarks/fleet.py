"""A QB50-class fleet: scenario generator and the fleet-scale benchmark.

    python benchmarks/fleet.py generate --sats 50 --stations 50 --days 1 --out instances/qb50-1day.yaml
    python benchmarks/fleet.py bench                  # the benchmark table (all rows)
    python benchmarks/fleet.py bench --rows qb50      # some rows only: qb50, week, scaling, cluster

Release model (stated, not flown): the fleet is the QB50 split between an ISS-like orbit
(400 km, 51.6 deg, 72 % of the satellites, the QB50 ISS deployment of May 2017) and a
sun-synchronous group (505 km, 97.44 deg, the PSLV-C38 ride of June 2017).  Every
satellite of a group starts in one orbit plane; deployers release them in pairs (ISS:
one pair a day over the campaign; SSO: pairs a minute apart) with a separation speed
``dv`` of 0.5 - 2.0 m/s along track.  A radial-free along-track impulse changes the
semi-major axis by ``2 dv / n`` and makes the satellite drift along track by ``3 dv``
per second relative to the deployer (Clohessy-Wiltshire secular term), so at the
scenario epoch, ``t`` after its release, satellite ``i`` leads by ``3 dv_i t`` (an
along-track angle ``3 dv_i t / a``, added to the mean anomaly; the small semi-major
axis change itself is left out, differential drag too).  ``dv`` is drawn from a fixed
seed, so the instance is reproducible.

Stations: ``instances/qb50-stations.csv`` (50 university-class UHF stations, ten also
S-band; locations approximate, the campus area of each named university, +-0.5 deg);
``--stations G`` keeps G of them spread through the list.  Spacecraft: seed 002's RAX
model (``models/rax.yaml``: 3U, UHF 9600 bit/s and S-band 115.2 kbit/s), an assumption
standing in for the QB50 2U units; no target zones, so every satellite collects
everywhere (an in-situ science payload, as QB50's FIPEX / INMS).
"""
from __future__ import annotations

import argparse
import math
import sys
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
STATIONS_CSV = ROOT / "instances" / "qb50-stations.csv"
EARTH_RADIUS_KM = 6378.135
MU_KM3_S2 = 398600.4418
#: Scenario start (the QB50 deployments of May - June 2017 a month or so before).
START_UTC = datetime(2017, 6, 30, tzinfo=timezone.utc)
#: (group, share of the fleet, altitude km, inclination deg, RAAN deg, release of the
#: first pair before START_UTC [s], time between pairs [s]).  RAANs are assumptions
#: (the SSO one a 09:30 local-time descending node in late June).
GROUPS = (
    ("iss", 0.72, 400.0, 51.6, 120.0, 45 * 86400.0, 86400.0),
    ("sso", 0.28, 505.0, 97.44, 226.5, 8 * 86400.0, 60.0),
)
DV_RANGE_M_S = (0.5, 2.0)
SEED = 50


def group_sizes(n_sats: int) -> list[int]:
    """Satellites per group: the ISS share rounded, the rest sun-synchronous."""
    n_iss = int(round(GROUPS[0][1] * n_sats)) if n_sats > 1 else 1
    return [n_iss, n_sats - n_iss]


def release_elements(n_sats: int, seed: int = SEED) -> list[dict]:
    """Mean elements of each satellite at START_UTC under the release model above."""
    rng = np.random.default_rng(seed)
    out = []
    for (name, _, alt_km, inc_deg, raan_deg, first_s, gap_s), n in zip(GROUPS, group_sizes(n_sats)):
        a_km = EARTH_RADIUS_KM + alt_km
        dv = rng.uniform(*DV_RANGE_M_S, n)
        for i in range(n):
            since_release_s = first_s - (i // 2) * gap_s
            lead_rad = 3.0 * dv[i] / 1000.0 * since_release_s / a_km
            out.append(dict(group=name, altitude_km=alt_km, inclination_deg=inc_deg, raan_deg=raan_deg,
                            mean_anomaly_deg=math.degrees(lead_rad) % 360.0, dv_m_s=float(dv[i])))
    return out


def _csv_rows() -> list[str]:
    return STATIONS_CSV.read_text().strip().splitlines()[1:]


def station_rows(n_stations: int) -> list[str]:
    """``n_stations`` rows of the shipped CSV (evenly spread through it), header first."""
    lines = STATIONS_CSV.read_text().strip().splitlines()
    header, rows = lines[0], lines[1:]
    if not 1 <= n_stations <= len(rows):
        raise SystemExit(f"--stations: got {n_stations}; expected 1..{len(rows)} (rows of {STATIONS_CSV.name})")
    keep = np.unique(np.linspace(0, len(rows) - 1, n_stations).round().astype(int))
    return [header] + [rows[i] for i in keep]


def scenario_yaml(n_sats: int, n_stations: int, days: float, stations_file: str, model: str) -> str:
    """The scenario text (YAML) of a fleet."""
    els = release_elements(n_sats)
    lines = [
        f"# QB50-class fleet: {n_sats} CubeSats, {n_stations} stations, {days:g} day(s).",
        "# Written by benchmarks/fleet.py (release model and station sources in its docstring):",
        f"#   python benchmarks/fleet.py generate --sats {n_sats} --stations {n_stations} --days {days:g}",
        f"name: qb50-{n_sats}x{n_stations}-{days:g}d",
        f"description: {n_sats} CubeSats (ISS-like and sun-synchronous release), {n_stations} university stations",
        f'start_utc: "{START_UTC.strftime("%Y-%m-%dT%H:%M:%SZ")}"',
        f"duration_s: {int(round(days * 86400))}",
        "step_s: 60                          # as rax-1day",
        "shadow_model: conical",
        "spacecraft:",
    ]
    for i, e in enumerate(els):
        lines += [
            f"  - name: QB{i + 1:02d}-{e['group']}",
            f"    model: {model}",
            "    orbit:",
            "      elements:",
            f'        epoch_utc: "{START_UTC.strftime("%Y-%m-%dT%H:%M:%SZ")}"',
            f"        altitude_km: {e['altitude_km']:.1f}",
            "        eccentricity: 0.0005",
            f"        inclination_deg: {e['inclination_deg']}",
            f"        raan_deg: {e['raan_deg']}",
            "        arg_perigee_deg: 0.0",
            f"        mean_anomaly_deg: {e['mean_anomaly_deg']:.4f}    # release dv {e['dv_m_s']:.3f} m/s",
            "        bstar: 0.0",
        ]
    lines.append(f"ground_stations_file: {stations_file}")
    return "\n".join(lines) + "\n"


def generate(n_sats: int, n_stations: int, days: float, out: Path) -> Path:
    """Write the scenario (and, unless all 50 stations are kept, its stations CSV) to ``out``."""
    if n_sats < 1 or days <= 0:
        raise SystemExit(f"--sats {n_sats} --days {days}: expected at least one satellite and days > 0")
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    rows = station_rows(n_stations)
    if n_stations == len(_csv_rows()):
        stations_file = _relpath(STATIONS_CSV, out.parent)
    else:
        csv = out.with_name(out.stem + "-stations.csv")
        csv.write_text("\n".join(rows) + "\n")
        stations_file = csv.name
    model = _relpath(ROOT / "models" / "rax.yaml", out.parent)
    out.write_text(scenario_yaml(n_sats, n_stations, days, stations_file, model))
    return out


def _relpath(target: Path, start: Path) -> str:
    import os
    return os.path.relpath(target.resolve(), start.resolve())

# ---------------------------------------------------------------------- benchmark
#: Targets: the QB50 day within 1 % of its bound in 300 s on 2 cores, the
#: 12 x 7-day synthetic week of benchmarks/solve.py within 0.5 % in 120 s.
QB50_TARGET_GAP, WEEK_TARGET_GAP = 0.01, 0.005
SCALING_SATS = (5, 10, 25, 50)


def fleet_problem(path: Path, horizon_s: float | None = None):
    """The actualized ScheduleProblem of a fleet scenario (geometry and power built)."""
    from swarmsched.problem.build import build
    from swarmsched.scenario import load_scenario
    return build(load_scenario(path), fidelity="actualized", horizon_s=horizon_s).problem


def _row(case, name, problem, method, seconds_budget, **kw) -> dict:
    """Plan, replay, and one table row (every figure from the replay)."""
    import time as _time
    from swarmsched import simulate, solve
    t0 = _time.perf_counter()
    sched = solve(problem, method, fidelity="actualized", time_limit_s=seconds_budget, **kw)
    wall = _time.perf_counter() - t0
    tr = simulate(problem, sched)
    bound = sched.bound_bits
    return dict(case=case, plan=name, status=sched.status, seconds=wall, mbit=tr.downlinked_bits / 1e6,
                bound_mbit=None if bound is None else bound / 1e6, violations=len(tr.violations),
                gap=None if bound is None else (bound - tr.utility) / bound,
                iterations=sched.info.get("iterations"), final_energy_j=tr.final_energy_j)


def _print_rows(rows) -> None:
    """The table; "vs best bound" is each row's distance to the lowest bound of its case."""
    best = {}
    for r in rows:
        if r["bound_mbit"] is not None:
            best[r["case"]] = min(best.get(r["case"], np.inf), r["bound_mbit"])
    head = (f"{'case':<24}{'plan':<26}{'status':<11}{'seconds':>9}{'Mbit (replay)':>15}{'bound Mbit':>12}"
            f"{'gap %':>8}{'vs best bound %':>17}{'viol':>6}{'iter':>6}")
    print(head)
    print("-" * len(head))
    for r in rows:
        b = best.get(r["case"])
        vs = "-" if not b else f"{100 * (b - r['mbit']) / b:.2f}"
        print(f"{r['case']:<24}{r['plan']:<26}{r['status']:<11}{r['seconds']:>9.1f}{r['mbit']:>15.2f}"
              f"{'-' if r['bound_mbit'] is None else format(r['bound_mbit'], '.2f'):>12}"
              f"{'-' if r['gap'] is None else format(100 * r['gap'], '.3f'):>8}{vs:>17}{r['violations']:>6}"
              f"{'-' if r['iterations'] is None else r['iterations']:>6}", flush=True)


def _fleet_rows(case, p, time_limit_s, heuristics, gap, with_milp=True) -> list[dict]:
    """Heuristics, then decomposition and (``with_milp``) the monolithic MILP at the same
    budget, both held to end with the energy the heuristics' replays end with."""
    rows = [_row(case, h, p, h, None) for h in heuristics]
    end = np.min([r["final_energy_j"] for r in rows], axis=0)
    rows.append(_row(case, "decompose (2 workers)", p, "decompose", time_limit_s, perpetual="off",
                     end_energy_j=end, mip_gap=gap, workers=2))
    if with_milp:
        rows.append(_row(case, "milp (monolithic)", p, "milp", time_limit_s, perpetual="off",
                         end_energy_j=end, mip_gap=1e-4))
    return rows


def bench_qb50(time_limit_s: float, with_milp: bool = True) -> list[dict]:
    """The QB50 day: greedy, energy-aware, decomposition and the monolithic MILP."""
    p = fleet_problem(ROOT / "instances" / "qb50-1day.yaml")
    return _fleet_rows(f"qb50 {p.n_sat}x{p.n_stations}x1d", p, time_limit_s, ("greedy", "energy-aware"),
                       QB50_TARGET_GAP / 4, with_milp)


def bench_week(time_limit_s: float = 120.0) -> list[dict]:
    """benchmarks/solve.py's 12 satellites x 7 days (two shared stations)."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from solve import synthetic
    return _fleet_rows("synthetic 12x2x7d", synthetic(12, 7), time_limit_s, ("greedy",), WEEK_TARGET_GAP / 2)


def bench_scaling(time_limit_s: float) -> list[dict]:
    """Decomposition time to a 1 % gap against fleet size (subsets of the QB50 day)."""
    p = fleet_problem(ROOT / "instances" / "qb50-1day.yaml")
    rows = []
    for n in SCALING_SATS:
        sub = p.select(np.unique(np.linspace(0, p.n_sat - 1, n).round().astype(int)))
        rows.append(_row(f"scaling {sub.n_sat} sats", "decompose (2 workers)", sub, "decompose", time_limit_s,
                         perpetual="off", mip_gap=QB50_TARGET_GAP, workers=2))
    n = np.array([float(r["case"].split()[1]) for r in rows])
    t = np.array([r["seconds"] for r in rows])
    slope = np.polyfit(np.log(n), np.log(t), 1)[0]
    print(f"fitted exponent: seconds ~ sats^{slope:.2f} over {', '.join(str(int(x)) for x in n)} satellites")
    return rows


def bench_cluster(time_limit_s: float, n_sats: int = 10) -> list[dict]:
    """The same decomposition on a 2-worker LocalCluster and on a dask-scheduler with two
    dask-worker processes started here."""
    import subprocess
    import tempfile
    import time as _time
    p = fleet_problem(ROOT / "instances" / "qb50-1day.yaml")
    sub = p.select(np.unique(np.linspace(0, p.n_sat - 1, n_sats).round().astype(int)))
    case = f"cluster {sub.n_sat} sats"
    rows = [_row(case, "LocalCluster 2 workers", sub, "decompose", time_limit_s, perpetual="off",
                 mip_gap=QB50_TARGET_GAP, workers=2)]
    env = dict(__import__("os").environ, PYTHONPATH=str(ROOT))
    with tempfile.TemporaryDirectory() as tmp:
        sched_file = Path(tmp) / "scheduler.json"
        procs = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--port", "0",
                                   "--dashboard-address", ":0", "--scheduler-file", str(sched_file)],
                                  env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
        try:
            for _ in range(100):
                if sched_file.exists() and sched_file.stat().st_size:
                    break
                _time.sleep(0.2)
            import json
            address = json.loads(sched_file.read_text())["address"]
            procs += [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
                                        "--nworkers", "1", "--no-dashboard"], env=env,
                                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for _ in range(2)]
            from distributed import Client
            with Client(address) as c:
                c.wait_for_workers(2, timeout=60)
            rows.append(_row(case, "dask-scheduler 2 workers", sub, "decompose", time_limit_s, perpetual="off",
                             mip_gap=QB50_TARGET_GAP, scheduler_address=address))
        finally:
            for pr in procs[::-1]:
                pr.terminate()
                pr.wait(timeout=30)
    return rows


def bench(which: list[str], time_limit_s: float, scaling_s: float = 300.0) -> int:
    import os
    os.environ["PYTHONPATH"] = str(ROOT)     # the Dask workers import this tree's package
    sys.path.insert(0, str(ROOT))
    rows = []
    runs = {"qb50": lambda: bench_qb50(time_limit_s), "qb50-decompose": lambda: bench_qb50(time_limit_s, with_milp=False),
            "week": lambda: bench_week(120.0),
            "scaling": lambda: bench_scaling(scaling_s), "cluster": lambda: bench_cluster(scaling_s)}
    for name in which:
        if name not in runs:
            raise SystemExit(f"--rows: got {name!r}; expected names among {', '.join(runs)}")
        out = runs[name]()
        print()
        _print_rows(out)
        rows += out
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("generate", help="write a fleet scenario")
    g.add_argument("--sats", type=int, default=50)
    g.add_argument("--stations", type=int, default=50)
    g.add_argument("--days", type=float, default=1.0)
    g.add_argument("--out", type=Path, default=None)
    b = sub.add_parser("bench", help="print the benchmark table")
    b.add_argument("--rows", default="qb50,week,scaling,cluster")
    b.add_argument("--time-limit", type=float, default=300.0)
    b.add_argument("--scaling-time-limit", type=float, default=300.0)
    args = ap.parse_args(argv)
    if args.cmd == "generate":
        out = args.out or ROOT / "instances" / f"qb50-{args.sats}x{args.stations}-{args.days:g}d.yaml"
        print(generate(args.sats, args.stations, args.days, out))
        return 0
    return bench(args.rows.split(","), args.time_limit, args.scaling_time_limit)


if __name__ == "__main__":
    sys.exit(main())
