"""The work estimate beside the measured run, phase by phase.

    python benchmarks/estimates.py                         # the default cases below
    python benchmarks/estimates.py instances/cirbe.yaml:1d  # some cases only (FILE:HORIZON[:METHOD])

Each case runs in a fresh interpreter, one at a time, so that the peak resident memory is the
case's own.  The phases are those of ``swarmsched solve`` with its defaults (method ``milp``,
rule ``sustain``): geometry (:func:`swarmsched.geometry.compute_geometry`), build (the
problem's arrays from it), solve, the step replay and the 1 s replay (the fine judge).  For
each the table prints the estimate of :func:`swarmsched.workload.estimate_workload` beside the
measured wall time [s] and the peak resident memory at the phase's end [MB], and the ratio
(the build is timed as ``solve`` runs it, geometry included, less the geometry's time).
"""
from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = ["instances/cubesat-3u-day.yaml:1d", "instances/cubesat-3u-day.yaml:3d",
           "instances/cubesat-3u-day.yaml:7d", "instances/rax-1day.yaml:1d", "instances/cirbe.yaml:1d",
           "instances/swarmex-sci.yaml:1d", "instances/tle-fleet.yaml:1d"]
PHASES = ("geometry", "build", "solve", "step judge", "fine judge")
_UNIT_S = {"s": 1.0, "m": 60.0, "h": 3600.0, "d": 86400.0}


def _seconds(text: str) -> float:
    return float(text[:-1]) * _UNIT_S[text[-1]] if text[-1] in _UNIT_S else float(text)


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def measure(path: str, horizon_s: float, method: str) -> dict:
    """Wall time [s] and peak resident memory [MB] at the end of each phase of one case."""
    from swarmsched.geometry import compute_geometry
    from swarmsched.judge.fine import fine_replay
    from swarmsched.judge.simulate import simulate
    from swarmsched.problem.build import build
    from swarmsched.scenario import load_scenario
    from swarmsched.solvers import solve
    from swarmsched.workload import estimate_workload

    scenario = load_scenario(ROOT / path)
    scenario = scenario.model_copy(update={"duration_s": horizon_s})
    work = estimate_workload(scenario, judge="fine")
    out = {"case": f"{Path(path).stem} {horizon_s / 86400:g} d {method}", "base_mb": _peak_mb(),
           "estimate": {ph.name: [ph.seconds, ph.memory_bytes / 1e6] for ph in work.phases}}
    t = time.perf_counter()
    del_geometry = compute_geometry(scenario, progress=False)
    geometry_s = time.perf_counter() - t
    out["geometry"] = [geometry_s, _peak_mb()]
    del del_geometry
    t = time.perf_counter()
    built = build(scenario)          # as solve runs it: the geometry again, then the arrays
    out["build"] = [time.perf_counter() - t - geometry_s, _peak_mb()]
    t = time.perf_counter()
    schedule = solve(built.problem, method)
    out["solve"] = [time.perf_counter() - t, _peak_mb()]
    t = time.perf_counter()
    simulate(built.problem, schedule)
    out["step judge"] = [time.perf_counter() - t, _peak_mb()]
    t = time.perf_counter()
    fine_replay(built, schedule, max_samples=10 ** 12)
    out["fine judge"] = [time.perf_counter() - t, _peak_mb()]
    out["status"] = schedule.status
    return out


def _table(rows: list[dict]) -> str:
    lines = [f"{'case':32s} {'phase':10s} {'est s':>9s} {'real s':>9s} {'ratio':>6s}   "
             f"{'est MB':>8s} {'peak MB':>8s} {'ratio':>6s}"]
    for r in rows:
        for ph in PHASES:
            est_s, est_mb = r["estimate"][ph]
            real_s, real_mb = r[ph]
            lines.append(f"{r['case']:32s} {ph:10s} {est_s:9.2f} {real_s:9.2f} {est_s / max(real_s, 1e-3):6.2f}   "
                         f"{est_mb:8.0f} {real_mb:8.0f} {est_mb / max(real_mb, 1.0):6.2f}")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cases", nargs="*", default=DEFAULT, help="FILE:HORIZON[:METHOD] (default method milp)")
    ap.add_argument("--one", help=argparse.SUPPRESS)
    ap.add_argument("--json", dest="as_json", action="store_true", help="print the rows as JSON lines")
    args = ap.parse_args()
    if args.one:
        path, horizon, method = (args.one.split(":") + ["milp"])[:3]
        print(json.dumps(measure(path, _seconds(horizon), method)))
        return
    rows = []
    for case in args.cases:
        done = subprocess.run([sys.executable, __file__, "--one", case], capture_output=True, text=True)
        if done.returncode != 0:
            print(f"{case}: failed: {done.stderr.strip().splitlines()[-1:]}", file=sys.stderr)
            continue
        rows.append(json.loads(done.stdout.strip().splitlines()[-1]))
        if args.as_json:
            print(json.dumps(rows[-1]), flush=True)
    if not args.as_json:
        print(_table(rows))


if __name__ == "__main__":
    main()
