# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.8
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Three SWARM-EX satellites sharing one ground station
#
# The SWARM-EX swarm (*seed 000*) is three 3U CubeSats in one orbit plane, here ~59 km apart along track
# (`instances/swarmex-sci.yaml`), downlinking to a single station in Boulder over UHF and X-band. They reach
# the station within seconds of each other, so **a station can serve one satellite at a time** — the
# *actualized* model of *seed 002* Sec. III-C and V-B-3 (link feasibility). You will see:
#
# 1. The access windows of the three satellites: nearly simultaneous, every pass contested.
# 2. Greedy against the optimum at the nominal science rate, and **how the optimum shares the passes**.
# 3. A data-rich variant (100 × the collection rate) where exclusivity binds: the *topological* model
#    (no exclusivity) over-promises, the *actualized* one shares the station, and the simulator checks it.
# 4. **The orbital timeline table of the plan**: duty % per mode per orbit from the ascending node, beside the
#    seed 000 SCI timeline.
#
# **Horizon.** The instance is seven days at 60 s; to keep this notebook under a minute we plan the first
# **two days** (`horizon_s=2 * 86400`), and use the LP (continuous duty cycles). The full week, and the MILP,
# run from the command line: `swarmsched solve instances/swarmex-sci.yaml --fidelity actualized --method milp --time-limit 300`.

# %%
# %matplotlib inline
from pathlib import Path
import time

import numpy as np
import pandas as pd
import matplotlib.pyplot as plt

ROOT = Path.cwd() if (Path.cwd() / "instances").is_dir() else Path.cwd().parent
pd.set_option("display.float_format", "{:,.2f}".format)
pd.set_option("display.width", 140)
T0 = time.perf_counter()          # the notebook prints its own run time at the end

# %%
from swarmsched import load_scenario, simulate, solve, build, pass_rows, timeline_rows

HORIZON_S = 2 * 86400          # two of the instance's seven days (see the introduction)
swarm = load_scenario(ROOT / "instances" / "swarmex-sci.yaml")
t = time.perf_counter()
built = build(swarm, horizon_s=HORIZON_S)
geo, p = built.geometry, built.problem
print(f"{swarm.name}: {p.n_sat} satellites x {p.n_steps} steps of {p.step_s:g} s, {p.n_modes} modes, "
      f"stations {p.station_names}, radios {p.radio_names}  (build {time.perf_counter() - t:.1f} s)")

# %% [markdown]
# ## 1. Access windows: every pass is shared
#
# Grouping the windows that overlap in time gives the *passes* the three satellites compete for.

# %%
win = pd.DataFrame([{"satellite": w.satellite, "aos": w.aos_utc, "los": w.los_utc, "duration_s": w.duration_s,
                     "max_elevation_deg": w.max_elevation_deg} for w in geo.windows]).sort_values("aos")
# a new group starts when a window opens after every earlier one has closed
win["group"] = (win.aos > win.los.cummax().shift()).cumsum()
groups = win.groupby("group").agg(aos=("aos", "min"), los=("los", "max"), satellites=("satellite", "nunique"),
                                  max_elevation_deg=("max_elevation_deg", "max"))
groups["aos_spread_s"] = win.groupby("group").aos.agg(lambda a: (a.max() - a.min()).total_seconds())
print(f"{len(win)} windows in {len(groups)} passes; passes seen by all three satellites: "
      f"{(groups.satellites == 3).sum()}; AOS spread within a pass: {groups.aos_spread_s.max():.0f} s at most")

fig, ax = plt.subplots(figsize=(11, 2.4))
for y, name in enumerate(p.satellite_names):
    w = win[win.satellite == name]
    ax.broken_barh([((a - swarm.start_utc).total_seconds() / 3600, d / 3600) for a, d in zip(w.aos, w.duration_s)],
                   (y - 0.35, 0.7))
ax.set_yticks(range(p.n_sat), p.satellite_names); ax.set_xlim(0, HORIZON_S / 3600)
ax.set_xlabel(f"hours from {swarm.start_utc:%Y-%m-%d %H:%M} UTC"); ax.set_title("access windows to Boulder (10 deg mask)")
plt.tight_layout(); plt.show()
groups.head(8)

# %% [markdown]
# ## 2. Greedy against the optimum, nominal science rate
#
# `solve(problem, method, fidelity="actualized")` adds the exclusivity constraint (one satellite per station per
# instant) and the mean link efficiency of each pass from its culmination (seed 002 Sec. V-B-4: ~80 % at 10°
# to 97 % at 90°). The simulator replays each plan and checks exclusivity (`station_shared` violations).

# %%
plans = {}
for method in ("greedy", "lp"):
    t = time.perf_counter()
    s = solve(p, method, fidelity="actualized")
    plans[method] = (s, simulate(p, s), time.perf_counter() - t)

def per_satellite(plans):
    return pd.DataFrame([{"plan": k, "satellite": n, "downlinked_mbit": tr.downlinked_bits_per_satellite[i] / 1e6,
                          "min_soc": tr.soc[i].min(), "final_soc": tr.soc[i, -1], "violations": len(tr.violations),
                          "status": s.status, "seconds": sec}
                         for k, (s, tr, sec) in plans.items() for i, n in enumerate(p.satellite_names)]).set_index(["plan", "satellite"])
per_satellite(plans)


# %% [markdown]
# How each pass is shared: transmit seconds per satellite in every contested pass (from `pass_rows`, the
# `passes.csv` of `swarmsched solve --out`). Greedy (seed 002 Sec. IV-A, with exclusivity) lets the first
# satellite that transmits to the station keep it until its pass ends, and the others wait — with passes only
# seconds apart, one satellite takes the whole pass and another may never get a turn. The optimum gives each
# satellite just the seconds it needs to empty its buffer (X-band at about 5 Mbit/s against a 2 kbit/s science
# rate), so every satellite downlinks everything it measured.

# %%
def sharing(plan):
    s, tr, _ = plans[plan] if isinstance(plan, str) else plan
    rows = pd.DataFrame(pass_rows(built, s, tr))      # one row per window, in geometry.windows order
    rows["group"] = win.sort_index().group.to_numpy()
    return rows.pivot_table(index="group", columns="satellite", values="tx_s", aggfunc="sum").fillna(0.0)

share = pd.concat({f"{k} tx_s": sharing(k) for k in plans}, axis=1)
share.head(8)

# %% [markdown]
# ## 3. When exclusivity binds: a data-rich swarm
#
# At 2 kbit/s a few seconds of X-band empty a satellite's buffer, so the station is never the bottleneck. Raise
# the science rate a hundredfold (200 kbit/s, an override of `data.collection_rate_bps` through the same dotted-path
# machinery as `swarmsched sweep`) and the passes become the limit. The **topological** model lets every satellite
# use the whole pass at once — it over-promises, and the simulator flags the station serving several satellites at
# once. The **actualized** plan shares it.

# %%
import tempfile
from swarmsched import apply_overrides, load_overridden, read_docs

docs = apply_overrides(read_docs(ROOT / "instances" / "swarmex-sci.yaml"),
                       {"data.collection_rate_bps": 200_000.0, "duration_s": HORIZON_S})
with tempfile.TemporaryDirectory() as tmp:
    _, rich = load_overridden(docs, tmp, label="collection x100")
p_rich = build(rich, geometry=geo).problem          # same orbits: reuse the geometry

rich_plans = {}
for fidelity in ("topological", "actualized"):
    t = time.perf_counter()
    s = solve(p_rich, "lp", fidelity=fidelity)
    rich_plans[fidelity] = (s, simulate(p_rich, s), simulate(p_rich, s, exclusive=True), time.perf_counter() - t)
pd.DataFrame([{"fidelity": k, "planned_gbit": s.objective_bits / 1e9, "replayed_gbit": tr.downlinked_bits / 1e9,
               "station_shared_violations": sum(v.kind == "station_shared" for v in trx.violations),
               **{f"{n}_gbit": tr.downlinked_bits_per_satellite[i] / 1e9 for i, n in enumerate(p.satellite_names)},
               "seconds": sec} for k, (s, tr, trx, sec) in rich_plans.items()]).set_index("fidelity")

# %% [markdown]
# The station's time over one contested pass, per satellite (fraction of each 60-s step spent transmitting to
# Boulder, summed over its radios): in the actualized plan the shares of all satellites and radios add up to at
# most 1 at every step; without exclusivity each satellite uses the pass as if alone, on both radios at once.

# %%
s_act = rich_plans["actualized"][0]
s_top = rich_plans["topological"][0]
g = int((groups.los - groups.aos).idxmax())                             # the longest contested pass
k0 = int((groups.aos[g] - swarm.start_utc).total_seconds() // p.step_s) - 1
k1 = int((groups.los[g] - swarm.start_utc).total_seconds() // p.step_s) + 2
minutes = (np.arange(k0, k1) - k0) * p.step_s / 60
fig, axes = plt.subplots(1, 2, figsize=(12, 3.5), sharey=True)
for ax, (title, s) in zip(axes, (("topological (no exclusivity)", s_top), ("actualized (one satellite at a time)", s_act))):
    tx = np.minimum(np.clip(s.tx_time, 0, None), p_rich.visible[..., None]).sum(axis=3)[:, k0:k1, 0]   # (S, steps)
    ax.stackplot(minutes, tx, labels=p.satellite_names, step="post")
    ax.axhline(1.0, color="k", lw=0.8, ls="--")
    ax.set_title(title, fontsize=10); ax.set_xlabel(f"minutes from {groups.aos[g]:%m-%d %H:%M} UTC")
axes[0].set_ylabel("Boulder's time, share of the step"); axes[0].legend(fontsize=8, loc="upper left")
plt.tight_layout(); plt.show()

# %% [markdown]
# ## 4. The orbital timeline table of the plan
#
# `timeline_rows` cuts the replayed plan into orbits from the ascending node: duty % per mode, energy generated and
# used, bits downlinked and the SoC at the end of each orbit — the `timeline.csv` of `swarmsched solve --out`, and the
# plan-side counterpart of seed 000 Fig. 4. Modes the plan never flies are dropped.

# %%
s_lp, tr_lp, _ = plans["lp"]
tl = pd.DataFrame(timeline_rows(built, s_lp, tr_lp))
duty_cols = [c for c in tl.columns if c.startswith("duty_pct.") and tl[c].max() > 0.05]
tl1 = tl[(tl.satellite == p.satellite_names[0]) & tl.full_orbit].set_index("orbit")
tl1 = tl1[duty_cols + ["generated_wh", "used_wh", "bits", "soc_end"]].rename(columns=lambda c: c.replace("duty_pct.", ""))
tl1.assign(bits=tl1.bits / 1e6).rename(columns={"bits": "mbit"}).head(10)

# %%
paper_sci = {"FPX1": 24, "FPX3": 6, "SP1": 64, "SP2": 5, "PROP OPS": 1}    # seed 000 Fig. 17 [%]
model = swarm.spacecraft[0].model
mean_duty = 100 * s_lp.duty[0].mean(axis=0)
cmp = pd.DataFrame({"plan_mean_duty_pct": dict(zip(p.mode_names, mean_duty)),
                    "seed000_sci_timeline_pct": paper_sci,
                    "collects": {m.name: m.collects for m in model.modes},
                    "load_w": dict(zip(p.mode_names, p.load_w[0]))}).fillna({"seed000_sci_timeline_pct": 0})
cmp[(cmp.plan_mean_duty_pct > 0.05) | (cmp.seed000_sci_timeline_pct > 0)]

# %% [markdown]
# **Why the plan's timeline is not seed 000's.** The objective counts downlinked bits only, and in the model file
# every mode that `collects` measures at the same 2 kbit/s. So the optimiser flies the cheapest collecting mode
# (SP1, the Langmuir-probe-only mode at 12.25 W) instead of FPX1 (FIPEX on, 25.5 W), keys the radio only for the few
# seconds each pass needs, and keeps the battery high. Seed 000's SCI timeline is a science requirement (FIPEX on for
# 24 % of the orbit), not a data-volume optimum; to plan it, give FPX1 its own, higher collection rate in the model,
# or restrict `mode_allowed` in the problem.

# %%
print(f"notebook run time {time.perf_counter() - T0:.1f} s")
