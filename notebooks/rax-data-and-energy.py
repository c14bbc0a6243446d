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
# # RAX: one day of data and energy, bound, greedy against optimal, trade studies
#
# This notebook runs the scheduler of **swarmsched** on the RAX CubeSat day of *seed 002*
# (Spangelo & Cutler, the RAX energy and data model, Sec. IV-C and V; `instances/rax-1day.yaml`).
# You will see:
#
# 1. **Access windows** to Ann Arbor (UHF, 9600 bit/s) and SRI (S-band, 115.2 kbit/s), the
#    Poker Flat science zone and the eclipses over the day (seed 002 Fig. 4 style).
# 2. **The Eq. 16 upper bound** per radio (seed 002 Sec. V-A: 303 vs 670 Mbit/day, ratio ≈ 2.2), and the
#    maximum-fidelity LP that equals it.
# 3. **Greedy against optimal** on the same problem, judged by the independent simulator:
#    energy and buffers over the day (seed 002 **Figs. 2–3**).
# 4. **The data-rate sweep** f_dr = 0.5 / 1 / 2 / 4 (seed 002 **Fig. 5**), also through the sweep machinery.
# 5. **The link-efficiency Monte Carlo**, mean efficiency 0.1 / 0.5 / 0.7 / 0.9 (seed 002 **Fig. 8**).
#
# Every reported figure comes from `simulate` (the replay), never from a solver's own
# count. The command-line equivalents are `swarmsched access | bound | solve | compare | sweep | montecarlo`.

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

# %% [markdown]
# ## 1. The day: access windows, science zone, eclipses
#
# `build(scenario)` propagates the orbit (sgp4), finds the refined access windows and zone passes,
# computes the array power of every mode's attitude and puts it all into one `ScheduleProblem`
# (plain arrays per satellite, step, mode, station and radio). The RAX orbit is an assumption (the
# paper gives none; see the comments in the instance file).

# %%
from swarmsched import load_scenario, build

rax = load_scenario(ROOT / "instances" / "rax-1day.yaml")
t = time.perf_counter()
built = build(rax)
geo, p = built.geometry, built.problem
print(f"{rax.name}: {p.n_steps} steps of {p.step_s:g} s, modes {p.mode_names}, stations {p.station_names}, "
      f"radios {p.radio_names}  (build {time.perf_counter() - t:.1f} s)")
for note in built.notes:
    print("note:", note)

windows = pd.DataFrame([{"station": w.station, "aos_utc": f"{w.aos_utc:%H:%M:%S}", "los_utc": f"{w.los_utc:%H:%M:%S}",
                         "duration_min": w.duration_s / 60, "max_elevation_deg": w.max_elevation_deg}
                        for w in geo.windows])
windows


# %%
def hours(dt):
    return (dt - rax.start_utc).total_seconds() / 3600

fig, ax = plt.subplots(figsize=(11, 2.8))
rows = {"eclipse": [(hours(e.entry_utc), hours(e.exit_utc)) for e in geo.eclipses],
        "Poker Flat zone": [(hours(z.entry_utc), hours(z.exit_utc)) for z in geo.target_passes]}
for st in p.station_names:
    rows[st] = [(hours(w.aos_utc), hours(w.los_utc)) for w in geo.windows if w.station == st]
colours = {"eclipse": "0.4", "Poker Flat zone": "tab:green", "ann-arbor": "tab:blue", "sri": "tab:orange"}
for y, (label, spans) in enumerate(rows.items()):
    ax.broken_barh([(a, b - a) for a, b in spans], (y - 0.35, 0.7), color=colours.get(label, "k"))
ax.set_yticks(range(len(rows)), list(rows)); ax.set_xlim(0, 24); ax.set_xlabel("hours from 2009-05-28 00:00 UTC")
ax.set_title("RAX, one day: access windows (10 deg mask), science zone and eclipses")
plt.tight_layout(); plt.show()
print(f"{len(geo.windows)} passes: " + ", ".join(f"{st} {sum(w.station == st for w in geo.windows)}" for st in p.station_names)
      + f"; total contact {sum(w.duration_s for w in geo.windows) / 60:.1f} min")

# %% [markdown]
# ## 2. The Eq. 16 upper bound (seed 002 Sec. V-A)
#
# $C_{max} = (\eta_{sol} P_{sol} - P_{op})\,T / (K_{pr} + 1/\alpha)$ with $\alpha = r / P_{dl}$: every joule left
# after nominal operations goes either to processing ($K_{pr}$ = 2.5 W / 11.1 kbit/s per bit) or to
# transmitting ($1/\alpha$ per bit). `cmax_bits(problem)` evaluates it from the problem's arrays; the
# **maximum** fidelity LP (always in view, average power, ideal battery) must reach exactly the same number.
#
# The *ratio* of the two radios depends only on Table 1 ($K_{pr}$, $P_{dl}$ and the two rates), so it is the
# test of the model: 2.2 in the paper. The absolute values also depend on $\eta_{sol}P_{sol}$, the mean
# array power over the day, which depends on the orbit and attitude the paper does not give; the last
# column shows the net power each figure implies.

# %%
from swarmsched import cmax_bits, implied_net_power_w, simulate, solve

cm = cmax_bits(p)
K_PR = 2.5 / 11100                                  # seed 002 Table 1: P_pr / R_pr [J/bit]
ALPHA = {"uhf": 9600 / 3.2, "sband": 115200 / 3.2}  # seed 002 Sec. IV-C: r / P_dl [bit/J]
PAPER = {"uhf": 303e6, "sband": 670e6}              # seed 002 Sec. V-A [bit/day]
bound = pd.DataFrame({
    "ours_mbit": {r: cm["radios"][r][0] / 1e6 for r in PAPER},
    "paper_mbit": {r: PAPER[r] / 1e6 for r in PAPER},
    "ours_net_power_w": {r: float(cm["net_power_w"][0]) for r in PAPER},
    "paper_implied_net_power_w": {r: float(implied_net_power_w(PAPER[r], 86400, K_PR, ALPHA[r])) for r in PAPER},
})
print(f"S-band / UHF: ours {bound.ours_mbit['sband'] / bound.ours_mbit['uhf']:.3f}, "
      f"paper {670 / 303:.3f}, by hand from Table 1 {(K_PR + 1 / ALPHA['uhf']) / (K_PR + 1 / ALPHA['sband']):.3f}")

s_max = solve(p, "lp", fidelity="maximum")
print(f"maximum-fidelity LP optimum {s_max.objective_bits / 1e6:.3f} Mbit = Eq. 16 S-band bound "
      f"{cm['radios']['sband'][0] / 1e6:.3f} Mbit (relative difference "
      f"{abs(s_max.objective_bits / cm['radios']['sband'][0] - 1):.1e})")
bound

# %% [markdown]
# ## 3. Greedy against optimal (seed 002 Figs. 2–3)
#
# The paper's schedule is **greedy** (Sec. IV-A): downlink at every opportunity, at the feasible rate, until
# the battery floor (80 % here, 94 kJ of 117.22 kJ). `solve(problem, "greedy")` does that; `"lp"` (continuous
# duty cycles) and `"milp"` (HiGHS, one rate per pass, passes used or not) maximise the downlinked data under
# the same energy, battery, link and buffer constraints. For a fair comparison the optimisers must end the
# day with at least the energy greedy's replay ended with (greedy knows nothing of perpetuity), so greedy's
# plan is feasible for them and lp ≥ milp ≥ greedy holds by construction. `simulate` replays every plan
# from its decisions alone and reports any violated bound.

# %%
from swarmsched import pass_rows

plans = {}
t = time.perf_counter(); g = solve(p, "greedy"); plans["greedy"] = (g, simulate(p, g), time.perf_counter() - t)
end_j = plans["greedy"][1].final_energy_j
for name, method in (("lp", "lp"), ("milp", "milp")):
    t = time.perf_counter(); s = solve(p, method, perpetual="off", end_energy_j=end_j)
    plans[name] = (s, simulate(p, s), time.perf_counter() - t)
t = time.perf_counter(); s = solve(p, "milp", perpetual="cyclic")
plans["milp cyclic"] = (s, simulate(p, s), time.perf_counter() - t)

g_bits = plans["greedy"][1].downlinked_bits
table = pd.DataFrame([{
    "plan": k, "status": s.status, "downlinked_mbit": tr.downlinked_bits / 1e6,
    "gain_over_greedy_pct": 100 * (tr.downlinked_bits / g_bits - 1) if g_bits > 0 else np.nan,
    "min_soc": tr.soc.min(), "final_soc": tr.soc[0, -1],
    "passes_used": sum(r["used"] for r in pass_rows(built, s, tr)), "violations": len(tr.violations),
    "seconds": sec} for k, (s, tr, sec) in plans.items()]).set_index("plan")
for k, (s, tr, sec) in plans.items():
    if s.reason:
        print(f"{k}: {s.status}: {s.reason}")
print("seed 002 Sec. V-A: greedy downlinks 'just over 300 Mbits' with four S-band and two UHF passes")
# An independent figure for the optimum: every pass after the first science-zone entry, full at the fixed rate.
first_zone = min(z.entry_utc for z in geo.target_passes)
RATE = {st.name: max(st.fixed_rate_bps.values()) for st in rax.ground_stations}   # 9600 / 115200 bit/s
access_bits = sum(RATE[w.station] * w.duration_s for w in geo.windows if w.aos_utc > first_zone)
print(f"access limit (passes after {first_zone:%H:%M} UTC x station rate): {access_bits / 1e6:.2f} Mbit")
table

# %% [markdown]
# **Comparing with the paper.** Our RAX day is not exactly the paper's: the paper gives no orbit, so the instance
# assumes one (its plane chosen so that the day-mean array power is the one the paper's Eq. 16 figures imply, its
# phase for the paper's count of S-band and UHF passes; see the comments in `instances/rax-1day.yaml`), and the
# array output is the average over a tumbling attitude of four 212.8 cm² faces. So absolute Mbit differ; what
# must agree are the relations — Eq. 16's radio ratio, the optimum against its bound, the shape of Fig. 5. At
# f_dr = 1 this day is limited by access: no plan can do better than filling every pass after the first
# science-zone crossing at the station's fixed rate (the "access limit" printed above), and with the paper's
# rates that is below the paper's ~300 Mbit — so here greedy, which downlinks at every opportunity, is already
# optimal. The optimum pulls ahead where energy binds (f_dr = 2 and 4, section 4).
#
# Energy, data rate and buffers over the day, greedy against the optimum (the layout of seed 002 Fig. 2:
# energy and downlink rate; Fig. 3: stored energy and data). The grey bands are eclipses.

# %%
h = np.arange(p.n_steps + 1) * p.step_s / 3600
fig, axes = plt.subplots(2, 2, figsize=(12, 6.5), sharex=True)
for k, style in (("greedy", dict(color="tab:red")), ("milp", dict(color="tab:blue", ls="--"))):
    s, tr, _ = plans[k]
    axes[0, 0].plot(h, tr.energy_j[0] / 1e3, label=k, **style)
    axes[0, 1].step(h[:-1], tr.bits_per_step[0] / p.step_s / 1e3, where="post", label=k, **style)
    axes[1, 0].plot(h, tr.raw_bits[0] / 1e9, label=k, **style)
    axes[1, 1].plot(h, np.concatenate([[0], np.cumsum(tr.bits_per_step[0])]) / 1e6, label=k, **style)
axes[0, 0].axhline(p.battery_min_j[0] / 1e3, color="k", lw=0.8, ls=":", label="floor")
axes[0, 0].set_ylabel("battery energy [kJ]"); axes[0, 1].set_ylabel("downlink rate [kbit/s]")
axes[1, 0].set_ylabel("raw (unprocessed) data [Gbit]"); axes[1, 1].set_ylabel("downlinked so far [Mbit]")
for ax in axes.flat:
    for e in geo.eclipses:
        ax.axvspan(hours(e.entry_utc), hours(e.exit_utc), color="0.92", lw=0)
    ax.legend(fontsize=8); ax.set_xlim(0, 24)
for ax in axes[1]:
    ax.set_xlabel("hours from 2009-05-28 00:00 UTC")
plt.tight_layout(); plt.show()

# %% [markdown]
# ## 4. The data-rate factor (seed 002 Fig. 5)
#
# $f_{dr}$ scales the radios' rates and transmit power together (Sec. V-B-2). `build(scenario, geometry=..., f_dr=f)`
# reuses the geometry. The paper's runs are greedy: about 150 / 300 / 600 Mbit for f_dr 0.5 / 1 / 2, "just over
# 30 %" more at 4, with the battery ending near 100 / 100 / 92 / 84 %. The optimum beside it ends with at least
# greedy's energy.

# %%
F_DR = (0.5, 1.0, 2.0, 4.0)
PAPER_FIG5 = {0.5: (150, 1.00), 1.0: (300, 1.00), 2.0: (600, 0.92), 4.0: (600 * 1.3, 0.84)}   # Mbit, end SoC
fdr_runs, rows = {}, []
for f in F_DR:
    bf = build(rax, geometry=geo, f_dr=f).problem
    sg = solve(bf, "greedy"); tg = simulate(bf, sg)
    so = solve(bf, "lp", perpetual="off", end_energy_j=tg.final_energy_j); to = simulate(bf, so)
    fdr_runs[f] = (tg, to)
    rows.append({"f_dr": f, "greedy_mbit": tg.downlinked_bits / 1e6, "paper_mbit": PAPER_FIG5[f][0],
                 "greedy_end_soc": tg.soc[0, -1], "paper_end_soc": PAPER_FIG5[f][1],
                 "optimum_mbit": to.downlinked_bits / 1e6, "optimum_end_soc": to.soc[0, -1],
                 "violations": len(tg.violations) + len(to.violations)})
fig5 = pd.DataFrame(rows).set_index("f_dr")

fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4))
for f, (tg, to) in fdr_runs.items():
    line, = a.plot(h, 100 * tg.soc[0], label=f"f_dr {f:g}")
    b.plot(h, np.concatenate([[0], np.cumsum(tg.bits_per_step[0])]) / 1e6, color=line.get_color(), label=f"greedy f_dr {f:g}")
    b.plot(h, np.concatenate([[0], np.cumsum(to.bits_per_step[0])]) / 1e6, color=line.get_color(), ls="--")
a.set_ylabel("battery SoC [%] (greedy)"); b.set_ylabel("downlinked [Mbit] (solid greedy, dashed optimum)")
for ax in (a, b):
    ax.set_xlabel("hours"); ax.set_xlim(0, 24); ax.legend(fontsize=8)
a.set_title("a) energy stored (seed 002 Fig. 5a)"); b.set_title("b) data downlinked (Fig. 5b)")
plt.tight_layout(); plt.show()
fig5

# %% [markdown]
# The same four cases through the trade-study machinery: `run_sweep` overrides a dotted path of the scenario
# (here each spacecraft entry's `radio_overrides`, so both radios scale together), validates every case,
# and evaluates them — serially with `workers=0`, or on a Dask `LocalCluster` / an existing scheduler with
# `workers=N` / `scheduler_address=...` (`swarmsched sweep` on the command line, resumable with `--out`).
# Each case is built from scratch, so the greedy figures must equal the ones above.

# %%
from functools import partial
from swarmsched import evaluate_case, run_sweep

t = time.perf_counter()
sweep = run_sweep(ROOT / "instances" / "rax-1day.yaml",
                  {"spacecraft.RAX.radio_overrides": [{"uhf": {"f_dr": f}, "sband": {"f_dr": f}} for f in F_DR]},
                  partial(evaluate_case, method="greedy"), workers=0, progress=False)
sweep.insert(0, "f_dr", F_DR)
print(f"{len(sweep)} cases in {time.perf_counter() - t:.1f} s; greedy bits equal to section 4: "
      f"{np.allclose(sweep.downlinked_bits.to_numpy(float), fig5.greedy_mbit.to_numpy() * 1e6, rtol=1e-9)}")
sweep[["f_dr", "downlinked_bits", "min_soc", "final_soc", "perpetual", "violations", "status"]]

# %% [markdown]
# ## 5. Random link efficiency (seed 002 Sec. V-B-4, Fig. 8)
#
# The link works with an efficiency drawn from discrete levels. Given p(0) = p(1) = 0.05 and the mean, Eqs. 17–18
# fix the third level and its probability (the paper's example: mean 0.7 → 0.72 with p = 0.9).
# `run_montecarlo` replays a fixed plan (greedy, as in the paper) under N sampled efficiency histories; the
# efficiency multiplies the data rate, not the energy spent. We draw one efficiency per pass
# (the paper draws 39 intervals a day; with a link only in view during passes, per-pass is what matters).

# %%
from swarmsched import solve_unknown_level, pass_efficiency_builder, run_montecarlo, trace_metrics

d = solve_unknown_level([0.0, 1.0], [0.05, 0.05], 0.7)
print(f"Eqs. 17-18, paper's example: levels {np.round(d.levels, 4)}, probabilities {np.round(d.probabilities, 4)} "
      f"(paper: 0.72 with p = 0.9)")

RUNS, SEED = 40, 2009
# Plans are made at the actualized fidelity (the level at which link efficiencies count).
plan = solve(p, "greedy", fidelity="actualized")
plan_opt = solve(p, "lp", fidelity="actualized", perpetual="off", end_energy_j=simulate(p, plan).final_energy_j)
replay = lambda prob, sched: trace_metrics(simulate(prob, sched), sched)
mc, mc_opt = {}, {}
for mean in (0.1, 0.5, 0.7, 0.9):
    dist = solve_unknown_level([0.0, 1.0], [0.05, 0.05], mean)
    mc[mean] = run_montecarlo(pass_efficiency_builder(p, dist), plan, replay, runs=RUNS, seed=SEED)
    mc_opt[mean] = run_montecarlo(pass_efficiency_builder(p, dist), plan_opt, replay, runs=RUNS, seed=SEED)

PAPER_FIG8 = {0.1: 1.0, 0.5: 5.5, 0.7: 8.0, 0.9: 8.5}      # seed 002 Sec. V-B-4: data relative to mean 0.1
base = mc[0.1].summary["downlinked_bits"]["mean"]
fig8 = pd.DataFrame([{"mean_efficiency": m, "mean_mbit": r.summary["downlinked_bits"]["mean"] / 1e6,
                      "p5_mbit": r.summary["downlinked_bits"]["p5"] / 1e6, "p95_mbit": r.summary["downlinked_bits"]["p95"] / 1e6,
                      "ratio_to_0.1": r.summary["downlinked_bits"]["mean"] / base if base > 0 else np.nan,
                      "paper_ratio": PAPER_FIG8[m],
                      "optimum_plan_mean_mbit": mc_opt[m].summary["downlinked_bits"]["mean"] / 1e6}
                     for m, r in mc.items()]).set_index("mean_efficiency")

fig, ax = plt.subplots(figsize=(7, 3.5))
ax.boxplot([r.runs.downlinked_bits / 1e6 for r in mc.values()])
ax.set_xticks(range(1, len(mc) + 1), [f"{m:g}" for m in mc])
ax.set_xlabel("mean link efficiency"); ax.set_ylabel("downlinked [Mbit]")
ax.set_title(f"greedy plan replayed under {RUNS} efficiency histories per mean (seed {SEED})")
plt.tight_layout(); plt.show()
fig8

# %% [markdown]
# The value of knowing the link in advance: re-optimise on each sample (`replan=True`) instead of replaying
# one plan — here at mean efficiency 0.7, on fewer runs since every run is an LP solve. When the optimal day is
# access-limited (every pass already filled), knowing the link in advance cannot win anything back; it can when
# energy binds and the energy of a failing pass could go to another.

# %%
dist07 = solve_unknown_level([0.0, 1.0], [0.05, 0.05], 0.7)
t = time.perf_counter()
replanned = run_montecarlo(pass_efficiency_builder(p, dist07), plan_opt, replay, runs=10, seed=SEED, replan=True,
                           solve=lambda prob: solve(prob, "lp", fidelity="actualized", perpetual="off",
                                                    end_energy_j=simulate(p, plan).final_energy_j))
fixed10 = run_montecarlo(pass_efficiency_builder(p, dist07), plan_opt, replay, runs=10, seed=SEED)
print(f"f_dr 1, mean efficiency 0.7, 10 runs (same samples): fixed optimal plan "
      f"{fixed10.summary['downlinked_bits']['mean'] / 1e6:.2f} Mbit, replanned "
      f"{replanned.summary['downlinked_bits']['mean'] / 1e6:.2f} Mbit ({time.perf_counter() - t:.1f} s)")

# The same at f_dr = 4, where energy binds (section 4): a pass that fails wastes its energy.
p4 = build(rax, geometry=geo, f_dr=4.0).problem
g4 = simulate(p4, solve(p4, "greedy", fidelity="actualized")).final_energy_j
solve4 = lambda prob: solve(prob, "lp", fidelity="actualized", perpetual="off", end_energy_j=g4)
plan4 = solve4(p4)
fixed4 = run_montecarlo(pass_efficiency_builder(p4, dist07), plan4, replay, runs=10, seed=SEED)
replan4 = run_montecarlo(pass_efficiency_builder(p4, dist07), plan4, replay, runs=10, seed=SEED, replan=True, solve=solve4)
print(f"f_dr 4, mean efficiency 0.7, 10 runs: fixed optimal plan {fixed4.summary['downlinked_bits']['mean'] / 1e6:.2f} Mbit, "
      f"replanned {replan4.summary['downlinked_bits']['mean'] / 1e6:.2f} Mbit")

# %% [markdown]
# **Reading the ratios.** With a fixed plan the efficiency only scales the bits of each pass it uses, so the
# mean data scale about linearly with the mean efficiency (the solved middle level is 0.056 / 0.5 / 0.72 / 0.94,
# so about 1 : 5 : 7 : 9 in the means). The paper's 1 : 5.5 : 8 : 8.5 saturates at high efficiency because its
# greedy day runs into the energy limit. Re-optimising on each sample (`run_montecarlo(..., replan=True,
# solve=...)`, `swarmsched montecarlo --replan`) gives the value of knowing the link in advance (above).

# %%
print(f"notebook run time {time.perf_counter() - T0:.1f} s")
