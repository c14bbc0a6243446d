"""Cases per minute of a 16-case RAX sweep: serial, embedded 2-worker LocalCluster, existing cluster.

    python benchmarks/sweep.py [--instance instances/rax-1day.yaml] [--evaluator access|scheduler]

The grid is ``ground_stations.ann-arbor.min_elevation_deg`` in {0, 5, 10, 15} times
``spacecraft.RAX.radios.uhf.f_dr`` in {0.5, 1, 2, 4}.  The evaluator is the
scheduler (``swarmsched.uncertainty.sweep.evaluate_case``, greedy) or, with ``--evaluator
access``, the geometry precompute (``evaluate_access``: propagation, access windows,
eclipses); the output says which.
"Embedded" includes starting and stopping the LocalCluster; "existing" runs on a
2-worker cluster started beforehand (``--scheduler tcp://...``): "cold" is its first
sweep (each worker imports the scheduler, cvxpy and the ephemeris), "warm" the same
sweep again, the steady-state rate.
"""
from __future__ import annotations

import argparse
import logging
import os
import sys
import tempfile
import time
from functools import partial
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from swarmsched.uncertainty.sweep import evaluate_access, evaluate_case, run_sweep  # noqa: E402

PARAMS = {"ground_stations.ann-arbor.min_elevation_deg": [0, 5, 10, 15],
          "spacecraft.RAX.radios.uhf.f_dr": [0.5, 1, 2, 4]}


def _choose(kind: str):
    if kind in ("auto", "scheduler"):
        return partial(evaluate_case, method="greedy"), "scheduler (evaluate_case, greedy)"
    return evaluate_access, "geometry precompute (evaluate_access)"


def _time(label, instance, evaluate, **kwargs):
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        frame = run_sweep(instance, PARAMS, evaluate, out_path=Path(tmp) / "out.csv", progress=False, **kwargs)
        wall = time.perf_counter() - t0
    return label, len(frame), int((frame["status"] == "ok").sum()), wall, frame


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--instance", default="instances/rax-1day.yaml")
    parser.add_argument("--evaluator", choices=["auto", "access", "scheduler"], default="auto")
    args = parser.parse_args()
    evaluate, note = _choose(args.evaluator)

    from distributed import LocalCluster

    rows = [_time("serial (workers=0)", args.instance, evaluate, workers=0),
            _time("LocalCluster 2 workers, embedded", args.instance, evaluate, workers=2)]
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster:
        rows.append(_time("existing 2-worker cluster, cold", args.instance, evaluate,
                          scheduler_address=cluster.scheduler_address))
        # the same sweep again: the workers have imported the scheduler and loaded DE421
        rows.append(_time("existing 2-worker cluster, warm", args.instance, evaluate,
                          scheduler_address=cluster.scheduler_address))
    same = all(r[4].equals(rows[0][4]) for r in rows[1:])

    print(f"instance: {args.instance}; 16 cases; evaluator: {note}; cores: {os.cpu_count()}")
    print(f"{'run':<36}{'cases':>6}{'ok':>5}{'wall s':>9}{'cases/min':>11}")
    for label, n, ok, wall, _ in rows:
        print(f"{label:<36}{n:>6}{ok:>5}{wall:>9.2f}{60.0 * n / wall:>11.1f}")
    print(f"tables identical across runs: {same}")


if __name__ == "__main__":
    main()
