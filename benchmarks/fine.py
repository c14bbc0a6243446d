"""Time and size the fine replay (the 1 s judge) against the step replay.

    python benchmarks/fine.py                       # rax-1day, cirbe, swarmex-sci (1 day)
    python benchmarks/fine.py instances/cirbe.yaml  # some scenarios only

For each scenario: the greedy and the LP plan (perpetuity off), the step replay's and the
fine replay's downlinked bits, lowest and final state of charge, the fine replay's
violations by kind, its work (fine steps x satellites x modes), wall time and time per
sample.  The peak resident memory of the process is printed at the end.
"""
from __future__ import annotations

import argparse
import inspect
import resource
import time
from pathlib import Path

from swarmsched.solvers import solve
from swarmsched.problem.build import build
from swarmsched.judge.fine import MAX_FINE_SAMPLES, fine_replay
from swarmsched.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = [ROOT / "instances" / "rax-1day.yaml", ROOT / "instances" / "cirbe.yaml",
           ROOT / "instances" / "swarmex-sci.yaml"]


def _perpetual_off():
    """``solve``'s "no perpetuity" argument (a string in newer versions, a bool before)."""
    default = inspect.signature(solve).parameters["perpetual"].default
    return "off" if isinstance(default, str) else False


def _row(name, method, fine) -> str:
    st = fine.step
    kinds = fine.summary()["violations_by_kind"]
    return (f"{name:12s} {method:6s} step {st['bits'] / 1e6:9.3f} Mbit  fine {fine.downlinked_bits / 1e6:9.3f} Mbit  "
            f"min SoC {100 * min(st['min_soc']):6.2f} / {100 * min(fine.min_soc):6.2f} %  "
            f"final SoC {100 * min(st['final_soc']):6.2f} / {100 * min(fine.final_soc):6.2f} %  "
            f"{fine.samples:>10d} samples {fine.seconds:6.2f} s ({1e6 * fine.seconds / fine.samples:.2f} us)  "
            f"{kinds or 'no violations'}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenarios", nargs="*", type=Path, default=DEFAULT)
    ap.add_argument("--horizon-s", type=float, default=86400.0)
    args = ap.parse_args()
    print(f"limit: {MAX_FINE_SAMPLES:.4g} samples")
    for path in args.scenarios:
        built = build(load_scenario(path), horizon_s=args.horizon_s)
        for method in ("greedy", "lp"):
            kw = {} if method == "greedy" else {"perpetual": _perpetual_off()}
            t0 = time.perf_counter()
            sched = solve(built.problem, method, **kw)
            plan_s = time.perf_counter() - t0
            fine = fine_replay(built, sched, max_samples=max(MAX_FINE_SAMPLES, 10 ** 9))
            print(_row(path.stem, method, fine) + f"  (plan {plan_s:.2f} s)")
    print(f"peak resident memory {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")


if __name__ == "__main__":
    main()
