"""The network-design benchmark: swarmex-sci (3 satellites) with the 30-station X-band
catalogue, the max-data selection at a budget and the cost-vs-data front.

    python benchmarks/network.py                          # 1 d and 7 d selections, the 1 d front
    python benchmarks/network.py --rows 1d --time-limit 120
    python benchmarks/network.py --rows 1d,7d --no-start  # without the MIP start (for comparison)
    python benchmarks/network.py --rows front-1d --pareto 5

Each row: the case, the selection MILP's binaries, its status, its gap (HiGHS's, on the
objective, against the bound of the full problem: every candidate, the real energy and data
model), its seconds (the start's greedy plan included; for the front the whole front's wall
time, plans flown and replayed), and the 1-minute load average when it ended (the machine
is shared: a load over the core count stretches every time).
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from swarmsched.network.design import build_all, load_network, pareto_front  # noqa: E402
from swarmsched.network.select import NetworkOptions, select_network  # noqa: E402

SCENARIO = ROOT / "instances" / "swarmex-sci.yaml"
CATALOGUE = ROOT / "instances" / "catalogues" / "x-band-30.geojson"
COSTS = ROOT / "instances" / "catalogues" / "x-band-30-costs.yaml"
BUDGET_USD = 150000.0
HORIZON_S = {"1d": 86400.0, "7d": 7 * 86400.0}


def _problem(horizon: str):
    inputs = load_network(str(SCENARIO), str(CATALOGUE), str(COSTS), horizon_s=HORIZON_S[horizon])
    return inputs, build_all(inputs).problem


def _load() -> str:
    return f"{os.getloadavg()[0]:.1f}"


def select_row(horizon: str, opts: NetworkOptions) -> list:
    """One selection at the budget: case, binaries, status, gap, seconds, load, chosen."""
    inputs, problem = _problem(horizon)
    sel = select_network(problem, inputs.candidates, inputs.costs, replace(opts, budget_usd=BUDGET_USD))
    gap = "-" if sel.mip_gap is None else f"{100 * sel.mip_gap:.2f} %"
    case = f"{horizon}, budget {BUDGET_USD:g} USD, stop at gap {opts.mip_gap:g}" + ("" if opts.mip_start else ", no start")
    mbit = lambda x: "-" if x is None else f"{x / 1e6:.1f}"
    return [case, sel.n_binaries, sel.status, gap, f"{sel.seconds:.0f}", _load(),
            f"{', '.join(sel.chosen) or '(owned)'}; planned {mbit(sel.planned_bits)} Mbit, bound {mbit(sel.bound_bits)} Mbit"]


def front_row(horizon: str, opts: NetworkOptions, n: int) -> list:
    """The ``n``-point front: its wall time and each point's status and gap."""
    inputs, problem = _problem(horizon)
    t0 = time.perf_counter()
    points = pareto_front(problem, inputs, opts, n)
    wall = time.perf_counter() - t0
    status = "; ".join(f"{p['status']}" for p in points)
    gaps = "; ".join("-" if p.get("mip_gap") is None else f"{100 * p['mip_gap']:.2f} %" for p in points)
    data = "; ".join("-" if p.get("downlinked_bits") is None else f"{p['downlinked_bits'] / 1e6:.1f} Mbit" for p in points)
    return [f"front {horizon}, {n} points", "-", status, gaps, f"{wall:.0f}", _load(), data]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", default="1d,7d,front-1d", help="comma-separated: 1d, 7d, front-1d, front-7d")
    ap.add_argument("--time-limit", type=float, default=300.0, help="time limit of each selection MILP [s]")
    ap.add_argument("--pareto", type=int, default=5, help="points of the front")
    ap.add_argument("--mip-gap", type=float, default=0.01, help="relative gap at which a selection stops")
    ap.add_argument("--no-start", action="store_true", help="no MIP start (the selection as before)")
    args = ap.parse_args(argv)
    opts = NetworkOptions(objective="max-data", time_limit_s=args.time_limit, mip_gap=args.mip_gap, mip_start=not args.no_start)
    print("| case | binaries | status | gap | seconds | load avg (1 min) | chosen, planned and bound / front data |")
    print("|---|---|---|---|---|---|---|")
    for row in args.rows.split(","):
        horizon = row.split("-")[-1]
        cells = front_row(horizon, opts, args.pareto) if row.startswith("front") else select_row(horizon, opts)
        print("| " + " | ".join(str(c) for c in cells) + " |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
