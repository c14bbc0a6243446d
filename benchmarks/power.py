"""Time solar power per mode: all SWARM-EX modes, 3 satellites x 7 days at 10 s.

    python benchmarks/power.py [--step 10] [--repeat 3]
    python benchmarks/power.py --table7      # seed 000 Table 7: ours, paper, difference

Geometry comes from ``compute_geometry`` on ``instances/swarmex-sci.yaml`` with the step
overridden; the power timing (best of ``--repeat``) is on top of it.  Goal: < 0.5 s.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from swarmsched.geometry import compute_geometry
from swarmsched.power.generation import mode_power_w
from swarmsched.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--instance", default=str(ROOT / "instances" / "swarmex-sci.yaml"))
    ap.add_argument("--step", type=float, default=10.0, help="step [s]")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--table7", action="store_true", help="print the seed 000 Table 7 comparison instead")
    args = ap.parse_args()
    if args.table7:
        table7()
        return

    sc = load_scenario(args.instance)
    sc = sc.model_copy(update={"step_s": args.step})
    t0 = time.perf_counter()
    geo = compute_geometry(sc, progress=False)
    t_geo = time.perf_counter() - t0
    times, cpu = [], []
    for _ in range(max(1, args.repeat)):
        t0, c0 = time.perf_counter(), time.process_time()
        out = mode_power_w(sc, geo)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    n_sat, n = geo.r_eci_km.shape[:2]
    model = sc.spacecraft[0].model
    profiles = {(m.attitude, str(sorted((m.attitude_options or {}).items()))) for m in model.modes}
    print(f"instance {Path(args.instance).name}: {n_sat} satellites x {n} steps ({args.step:g} s, "
          f"{sc.duration_s / 86400:g} days), {len(model.modes)} modes, {len(profiles)} distinct attitudes")
    print(f"{'mode':<12} {'attitude':<10} {'options':<40} " + " ".join(f"{s[:12]:>12}" for s in out))
    for j, m in enumerate(model.modes):
        opts = ",".join(f"{k}={v}" for k, v in (m.attitude_options or {}).items())
        print(f"{m.name:<12} {m.attitude:<10} {opts:<40} "
              + " ".join(f"{out[s][:, j].mean():12.2f}" for s in out))
    print("(columns: mean generated power over the horizon [W])")
    print(f"{'stage':<28} {'time_s':>8}")
    print(f"{'geometry (compute_geometry)':<28} {t_geo:8.3f}")
    print(f"{'power per mode (best)':<28} {min(times):8.3f}")
    print(f"{'power per mode (median)':<28} {float(np.median(times)):8.3f}")
    print(f"{'power per mode (best CPU)':<28} {min(cpu):8.3f}")
    # CPU time is shown because the wall time grows with other load on a shared machine.
    print(f"goal: power < 0.5 s on top of the geometry -> {'met' if min(times) < 0.5 else 'NOT met'} "
          f"(wall), {'met' if min(cpu) < 0.5 else 'NOT met'} (CPU); load average {_load()}")


def table7() -> None:
    """Seed 000 Table 7 with the peak calibrated to 44.10 W (see tests/test_power_reference.py)."""
    from swarmsched.power.generation import profile_power_w
    from swarmsched.power.orbit import circular_orbit
    from swarmsched.power.solar import SolarArray, make_panel

    paper = {0.0: [14.55, 27.87, 21.95, 21.95, 18.75, 18.75], 73.5: [43.19, 44.10, 44.10, 21.60, 41.01, 19.37]}
    rows = [("ram", "ram", {"no_roll": True}), ("sun", "sun", {}), ("psi=30", "psi-cone", {"no_roll": True}),
            ("phi=30", "phi-cone", {}), ("SCI", "sci", {"downlink_zero": True}),
            ("OGNC", "ognc", {"downlink_zero": True}),
            ("SCI 7%", "sci", {"downlink_zero": True, "downlink_fraction": 0.07}),
            ("OGNC 7%", "ognc", {"downlink_zero": True, "downlink_fraction": 0.07}),
            ("ram (rolls)", "ram", {}), ("psi (rolls)", "psi-cone", {})]
    arr = SolarArray((make_panel("7-7-6-7-7", [0, -1, 0], 44.10, cells=34),))
    print("seed 000 Table 7, a = 6798.14 km, i = 52 deg, peak 44.10 W, conical shadow, 1000 steps/orbit")
    print(f"{'profile':<12} {'beta':>5} {'ours_w':>8} {'paper_w':>8} {'diff_w':>7} {'diff_%':>7}")
    for beta in (0.0, 73.5):
        o = circular_orbit(6798.14, 52.0, beta, n_steps=1000)
        for k, (label, prof, opts) in enumerate(rows):
            ours = profile_power_w(prof, arr, o.r_eci_km, o.v_eci_km_s, o.sun_eci_km, o.sunlit_fraction, opts).mean()
            ref = paper[beta][k if k < 6 else (4 + (k - 6)) if k < 8 else (0 if k == 8 else 2)]
            print(f"{label:<12} {beta:5.1f} {ours:8.2f} {ref:8.2f} {ours - ref:+7.2f} {100 * (ours / ref - 1):+7.1f}")
        print(f"{'sunlit':<12} {beta:5.1f} {o.sunlit_fraction.mean():8.4f} {(0.62 if beta == 0 else 1.0):8.2f}")


def _load() -> str:
    try:
        import os
        return "%.2f" % os.getloadavg()[0]
    except (OSError, AttributeError):
        return "n/a"


if __name__ == "__main__":
    main()
