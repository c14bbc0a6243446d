"""Time and size the scheduler: build (cvxpy compile included) and solve seconds per method.

    python benchmarks/solve.py            # 1 sat x 1, 3, 7 days; 3 and 12 sats x 7 days; 60 s steps
    python benchmarks/solve.py --quick    # 1 sat x 1 day and 3 sats x 1 day
    python benchmarks/solve.py --methods conic --cases 1x3,1x7   # some rows only
    python benchmarks/solve.py --baselines  # per shipped instance: every heuristic, lp, milp

The problems are synthetic but built from realistic arrays (the scenario builder
comes later): a 95-minute orbit with a 35 % eclipse (sinusoidal sunlit pattern,
solar power per mode from a cosine of a per-mode pointing offset), about six
passes a day of about eight minutes at two stations (UHF fixed rate; S-band with a
slant-range-like rate profile and the discrete rate set {38.4, 76.8, 115.2} kbit/s,
5 J set-up), two target crossings a day, RAX-like loads (P_op 3.47 W, 3.2 W per
transmitter, K_pr = 2.5 W / 11.1 kbit/s).  Several satellites are phased a few
minutes apart, so their passes overlap (the actualized model's exclusivity bites).

Goals: 1 sat x 7 days lp < 2 s total; 3 sats x 7 days milp within 0.5 %
gap < 60 s; build under a fifth of the total (LP/MILP go to HiGHS directly, cvxpy only
for the conic method).

``--baselines`` runs ``swarmsched.solvers.compare_plans`` on the shipped instances: each
heuristic's replayed Mbit and seconds, the LP bound and the MILP from the heuristics'
start (ending with at least their lowest end energy), and the MILP's gain over the best
heuristic.
"""
from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from swarmsched import ScheduleProblem, simulate, solve
from swarmsched.judge.status import has_plan

DAY_S = 86400.0


def synthetic(n_sat: int, days: float, step_s: float = 60.0, seed: int = 0) -> ScheduleProblem:
    rng = np.random.default_rng(seed)
    T = int(round(days * DAY_S / step_s))
    t = np.arange(T) * step_s
    period = 95 * 60.0
    S, M, G, K = n_sat, 5, 2, 2          # modes: idle, collect, process, uhf, sband
    phase = np.arange(S)[:, None] * 4 * 60.0 + rng.uniform(0, 60, (S, 1))
    u = 2 * np.pi * ((t[None, :] + phase) % period) / period
    sunlit = (np.cos(u) > np.cos(np.pi * 0.65)).astype(float)          # 35 % eclipse
    offs = np.array([0.0, 0.6, 0.3, 0.9, 0.9])                          # pointing per mode [rad]
    solar = 9.0 * sunlit[..., None] * np.clip(np.cos(u[..., None] * 0 + offs), 0, None) \
        * (0.85 + 0.15 * np.cos(u[..., None]))
    load = np.tile([3.47, 3.47 + 1.0, 3.47, 3.47 + 3.2, 3.47 + 3.2], (S, 1))
    mr = np.zeros((S, M, K), bool)
    mr[:, 3, 0] = True
    mr[:, 4, 1] = True
    vis = np.zeros((S, T, G))
    n_pass = int(round(6 * days))
    pass_len = int(round(8 * 60 / step_s))
    starts = np.sort(rng.choice(np.arange(0, T - pass_len, max(1, T // (n_pass * 2))), n_pass, replace=False))
    for i, a in enumerate(starts):
        g = i % G
        for s in range(S):
            off = int(round(s * 2 * 60 / step_s))   # next satellite 2 min later: overlaps
            b = min(T, a + off + pass_len)
            vis[s, a + off:b, g] = 1.0
    # slant-range-like profile over each pass: alpha ~ 1/range^2
    prof = np.zeros((S, T, G))
    for s in range(S):
        for g in range(G):
            on = vis[s, :, g] > 0
            idx = np.flatnonzero(on)
            if idx.size:
                runs = np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
                for r in runs:
                    x = np.linspace(-1, 1, r.size)
                    prof[s, r, g] = 1.0 / (0.2 + x ** 2) * 0.2
    alpha = np.zeros((S, T, G, K))
    maxr = np.zeros((S, T, G, K))
    alpha[:, :, 0, 0] = 9600.0 / 3.2             # UHF station: fixed rate (RAX style)
    maxr[:, :, 0, 0] = 9600.0
    alpha[:, :, 1, 1] = 115200.0 / 3.2 * 1.5 * prof[:, :, 1]
    maxr[:, :, 1, 1] = 115200.0
    collect = np.zeros((S, T))
    for a in rng.choice(T - 5, int(round(2 * days)), replace=False):
        collect[:, a:a + 5] = 32e6
    cap = 1e5
    return ScheduleProblem(
        step_s=step_s, solar_w=solar, load_w=load, mode_allowed=np.ones((S, T, M), bool), mode_radio=mr,
        visible=vis, alpha_bpj=alpha, max_rate_bps=maxr, tx_power_w=np.full((S, K), 3.2),
        battery_capacity_j=cap, battery_min_j=0.2 * cap, battery_initial_j=0.9 * cap,
        charge_efficiency=0.9, discharge_efficiency=0.9, rates_bps=[[], [38400.0, 76800.0, 115200.0]],
        setup_energy_j=np.tile([0.0, 5.0], (S, 1)), eta=np.full((S, T, G), 0.9), collect_bps=collect,
        mode_collects=np.tile([False, True, False, False, False], (S, 1)),
        mode_processes=np.tile([False, False, True, False, False], (S, 1)),
        processing_bps=11100.0, processing_j_per_bit=2.5 / 11100.0, raw_capacity_bits=8e9,
        downlink_capacity_bits=8e9, raw_initial_bits=1e8, downlink_initial_bits=0.0,
        mode_names=["idle", "collect", "process", "uhf", "sband"], station_names=["uhf-gs", "sband-gs"],
        radio_names=["uhf", "sband"])


BASELINE_INSTANCES = ("rax-1day.yaml", "rax-1day-fdr4.yaml", "rax-1day-overheads.yaml", "cirbe.yaml",
                      "cubesat-3u-day.yaml")


def baselines(time_limit_s: float) -> None:
    """The baselines table: per instance, each heuristic, lp and milp (replayed)."""
    from pathlib import Path
    from swarmsched.problem.build import build
    from swarmsched.solvers.compare import compare_plans
    from swarmsched.scenario import load_scenario
    root = Path(__file__).resolve().parents[1] / "instances"
    names = ("greedy", "energy-aware", "rolling", "lp", "milp")
    head = f"{'instance':<26}" + "".join(f"{n + ' Mbit':>18}{'s':>7}" for n in names) + f"{'milp/best heur':>16}{'viol':>6}"
    print(head)
    print("-" * len(head))
    for inst in BASELINE_INSTANCES:
        p = build(load_scenario(root / inst)).problem
        rows = {r.name: r for r in compare_plans(p, methods=list(names), time_limit_s=time_limit_s)}
        best = max(rows[n].trace.downlinked_bits for n in ("greedy", "energy-aware", "rolling"))
        line = f"{inst:<26}" + "".join(f"{rows[n].trace.downlinked_bits / 1e6:>18.2f}{rows[n].seconds:>7.1f}" for n in names)
        viol = sum(len(r.trace.violations) for r in rows.values())
        print(line + f"{100 * (rows['milp'].trace.downlinked_bits / best - 1):>+15.1f}%{viol:>6}")
        sys.stdout.flush()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--baselines", action="store_true", help="the baselines table on the shipped instances")
    ap.add_argument("--methods", default="greedy,lp,milp,conic")
    ap.add_argument("--time-limit", type=float, default=120.0)
    ap.add_argument("--cases", default=None,
                    help="comma-separated SATSxDAYS, e.g. 1x3,1x7 (default: the full list)")
    args = ap.parse_args(argv)
    if args.baselines:
        baselines(args.time_limit)
        return 0
    cases = [(1, 1), (3, 1)] if args.quick else [(1, 1), (1, 3), (1, 7), (3, 7), (12, 7)]
    if args.cases:
        cases = [(int(a), float(b) if "." in b else int(b))
                 for a, b in (c.split("x") for c in args.cases.split(","))]
    methods = args.methods.split(",")
    head = (f"{'case':<14}{'method':<8}{'fidelity':<12}{'status':<11}{'vars':>9}{'cons':>9}{'bin':>7}"
            f"{'build s':>9}{'solve s':>9}{'total s':>9}{'build %':>8}{'Mbit':>10}{'gap %':>8}{'viol':>6}"
            f"{'rel dev':>9}  solver")
    print(head)
    print("-" * len(head))
    rows = []
    for n_sat, days in cases:
        t0 = time.perf_counter()
        p = synthetic(n_sat, days)
        gen_s = time.perf_counter() - t0
        fid = "actualized" if n_sat > 1 else "topological"
        for m in methods:
            if m == "conic":
                # the conic method needs a Shannon link: B = 1.5 x max rate, c tangent to alpha
                pm = p.copy(shannon_bandwidth_hz=np.tile([15e3, 180e3], (p.n_sat, 1)))
                if n_sat > 3:
                    continue  # interior point on 12 sats x 7 days: skipped (minutes)
            else:
                pm = p
            t1 = time.perf_counter()
            s = solve(pm, m, fidelity=fid, perpetual="from-start", time_limit_s=args.time_limit, mip_gap=0.005)
            wall = time.perf_counter() - t1
            tr = simulate(pm, s)
            info = s.info or {}
            build = s.build_seconds if m != "greedy" else 0.0
            solve_s = s.solve_seconds
            gap = f"{100 * s.mip_gap:.3f}" if s.mip_gap is not None else "-"
            # replayed bits against the method's own objective (held to 1e-6 relative)
            dev = (f"{abs(tr.downlinked_bits - s.objective_bits) / s.objective_bits:.1e}"
                   if has_plan(s) and s.objective_bits > 0 else "-")
            solver = info.get("solver", "-")
            if len(info.get("attempts", ())) > 1:
                solver += f" (attempt {len(info['attempts'])})"
            case = f"{n_sat} sat x {days} d"
            print(f"{case:<14}{m:<8}{fid:<12}{s.status:<11}{info.get('n_variables', 0):>9}"
                  f"{info.get('n_constraints', 0):>9}{info.get('n_binaries', 0):>7}{build:>9.2f}{solve_s:>9.2f}"
                  f"{wall:>9.2f}{(100 * build / wall if wall > 0 else 0):>8.1f}{tr.downlinked_bits / 1e6:>10.2f}"
                  f"{gap:>8}{len(tr.violations):>6}{dev:>9}  {solver}")
            sys.stdout.flush()
            rows.append((n_sat, days, m, wall))
    # growth with horizon for one satellite
    print()
    for m in methods:
        pts = [(d, w) for (n, d, mm, w) in rows if n == 1 and mm == m]
        if len(pts) >= 2:
            d = np.log([x for x, _ in pts])
            w = np.log([max(y, 1e-4) for _, y in pts])
            slope = np.polyfit(d, w, 1)[0]
            print(f"1 satellite, {m}: time ~ horizon^{slope:.2f} over {', '.join(f'{x:g} d' for x, _ in pts)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
