"""greedy, lp and milp at the three fidelities on the shipped instances (replayed).

    python benchmarks/fidelities.py                 # rax-1day, rax-1day-fdr4, cirbe, swarmex-sci (12 h)
    python benchmarks/fidelities.py --time-limits   # swarmex-sci actualized MILP at 1, 3, 10, 30 s

Every row is the step replay of the plan (``swarmsched.solvers.compare.plan``): bits and the
number of violations; lp and milp start where greedy does and end with at least its
energy, so lp >= milp >= greedy must hold at every fidelity.  ``--time-limits`` prints the
MILP's replayed bits, bound, gap and wall time (program build + solve + replay; the
geometry is built before the clock starts) per limit.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from swarmsched.problem.build import build
from swarmsched.solvers.compare import plan
from swarmsched.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1] / "instances"
CASES = (("rax-1day.yaml", None), ("rax-1day-fdr4.yaml", None), ("cirbe.yaml", None), ("swarmex-sci.yaml", 43200.0))


def fidelities() -> None:
    print(f"{'instance':<22}{'fidelity':<13}" + "".join(f"{m + ' Mbit':>14}{'viol':>6}" for m in ("greedy", "lp", "milp"))
          + f"{'lp>=milp>=greedy':>18}")
    for name, horizon in CASES:
        sc = load_scenario(ROOT / name)
        for fid in ("maximum", "topological", "actualized"):
            p = build(sc, horizon_s=horizon, fidelity=fid).problem
            g, tg = plan(p, "greedy", fidelity=fid)
            end = tg.final_energy_j
            out = {"greedy": tg}
            for m in ("lp", "milp"):
                _, out[m] = plan(p, m, fidelity=fid, perpetual="off", end_energy_j=end)
            b = {k: t.downlinked_bits for k, t in out.items()}
            ok = b["lp"] >= b["milp"] * (1 - 1e-9) - 1 and b["milp"] >= b["greedy"] * (1 - 1e-4) - 1
            print(f"{name:<22}{fid:<13}" + "".join(f"{b[m] / 1e6:>14.2f}{len(out[m].violations):>6}"
                                                  for m in ("greedy", "lp", "milp")) + f"{str(ok):>18}")
            sys.stdout.flush()


def time_limits() -> None:
    sc = load_scenario(ROOT / "swarmex-sci.yaml")
    print(f"{'limit s':>8}{'status':>12}{'Mbit':>12}{'bound Mbit':>12}{'gap %':>8}{'wall s':>8}")
    p = build(sc, fidelity="actualized").problem      # geometry and power: before the clock
    for limit in (1.0, 3.0, 10.0, 30.0):
        t0 = time.perf_counter()
        s, tr = plan(p, "milp", fidelity="actualized", time_limit_s=limit)
        wall = time.perf_counter() - t0
        bound = f"{s.bound_bits / 1e6:.2f}" if s.bound_bits is not None else "-"
        gap = f"{100 * s.mip_gap:.3f}" if s.mip_gap is not None else "-"
        print(f"{limit:>8.0f}{s.status:>12}{tr.downlinked_bits / 1e6:>12.2f}{bound:>12}{gap:>8}{wall:>8.1f}")
        sys.stdout.flush()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--time-limits", action="store_true")
    args = ap.parse_args(argv)
    time_limits() if args.time_limits else fidelities()
    return 0


if __name__ == "__main__":
    sys.exit(main())
