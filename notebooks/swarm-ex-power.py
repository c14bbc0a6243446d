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
# # SWARM-EX power: from the model file to a verdict
#
# This notebook walks the power side of **swarmsched** on the SWARM-EX 3U CubeSat of
# *seed 000* (Fitzpatrick et al., "Maximizing Mission Utility within Operational Constraints
# for the SWARM-EX CubeSat Mission"). You will see:
#
# 1. **The model file** (`models/swarm-ex.yaml`): components → the 21 mode loads (seed 000 Fig. 3: FPX1/2/3 = 25.51/40.49/56.24 W).
# 2. **The beta-angle history** over real ephemeris (sgp4 + DE421), seed 000 **Fig. 5** (beta between 0° and ≈ 73.5°, |beta| period ≈ 30 days).
# 3. **Power per attitude profile** over one orbit at beta min and max, beside seed 000 **Table 7** (and the ratios of Tables 3–6).
# 4. **The 13 orbital timelines** (seed 000 Fig. 4) with their orbit-average load, generation and power-positive verdict at beta min and max (Sec. VII).
# 5. **A three-orbit SoC budget** in the style of seed 000 **Fig. 18**.
#
# Everything goes through the public Python API; the same numbers come from the command line with
# `swarmsched modes | beta | power | timelines | budget`.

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
# ## 1. The model file: components → mode loads
#
# A scenario (`instances/swarmex-sci.yaml`) names spacecraft models, orbits and ground stations.
# `load_scenario` validates everything and gives pydantic objects; each spacecraft entry carries its
# loaded model. A mode's load is the sum of the components that are on in it (times 1 + contingency).

# %%
from swarmsched import load_scenario, mode_loads

scenario = load_scenario(ROOT / "instances" / "swarmex-sci.yaml")
model = scenario.spacecraft[0].model
loads = mode_loads(model)
print(f"{scenario.name}: {len(scenario.spacecraft)} spacecraft, model {model.name}: "
      f"{len(model.components)} components, {len(model.modes)} modes, {len(model.timelines)} timelines")

modes = pd.DataFrame([{"mode": m, "load_w": ml.load_w, "attitude": ml.profile,
                       "options": ml.profile_options or "", "components": len(ml.components)}
                      for m, ml in loads.items()]).set_index("mode")
modes

# %% [markdown]
# Seed 000 Fig. 3 gives the three science modes' totals. Ours are the sums of the printed component
# powers; the paper's totals are 0.01 W higher, i.e. the paper summed unrounded component values.

# %%
paper_fig3 = {"FPX1": 25.51, "FPX2": 40.49, "FPX3": 56.24}     # seed 000 Fig. 3 [W]
pd.DataFrame({"ours_w": {m: loads[m].load_w for m in paper_fig3}, "paper_w": paper_fig3}).assign(
    diff_w=lambda d: d.ours_w - d.paper_w)

# %% [markdown]
# ## 2. Beta history over real ephemeris (seed 000 Fig. 5)
#
# The orbit is seed 000 Eq. 2 (a = 6798.14 km, e = 0.001, i = 52°, RAAN 45°). We propagate it with
# sgp4 for a year from the scenario's start and take the Sun from the DE421 ephemeris shipped with
# `skyfield-data` (no download). Beta changes by well under a degree per hour, so a 30-min step is plenty.
# The beta period is fitted from the rate of the node relative to the Sun (`beta_period_days`).

# %%
from swarmsched import beta_history, beta_period_days

one = scenario.model_copy(update={"spacecraft": scenario.spacecraft[:1]})   # the three share an orbit plane
t_s, names, beta_deg, geo_year = beta_history(one, days=365, step_s=1800.0)
b = beta_deg[0]
period_d, abs_period_d = beta_period_days(t_s, geo_year.r_eci_km[0], geo_year.v_eci_km_s[0], geo_year.sun_eci_km)

fig, ax = plt.subplots(figsize=(10, 3.5))
ax.plot(t_s / 86400, b, lw=1)
k = int(np.argmax(np.abs(b)))
ax.annotate(f"|beta| max {abs(b[k]):.1f} deg", (t_s[k] / 86400, b[k]), textcoords="offset points",
            xytext=(12, 0), va="center")
ax.axhline(0, color="0.6", lw=0.8)
ax.set_xlabel(f"days from {scenario.start_utc:%Y-%m-%d} UTC"); ax.set_ylabel("beta [deg]")
ax.set_title("SWARM-EX beta angle over one year (seed 000 Fig. 5 style)")
plt.show()

pd.DataFrame({"ours": [np.abs(b).min(), np.abs(b).max(), abs_period_d],
              "paper (seed 000 Sec. V-A)": [0.0, 73.5, 30.0]},
             index=["|beta| min [deg]", "|beta| max [deg]", "|beta| period [day]"])

# %% [markdown]
# The year's extreme |beta| is a little above the paper's ≈ 73.5°: beta can reach
# i + 23.44° = 75.4° when the node lines up with the solstice Sun, and the paper's figure covers a
# shorter span (its epoch is not given; ours is an assumption, see the scenario file). The rest of
# the notebook uses the paper's two design points, **beta 0° and 73.5°**.
#
# ## 3. Power per attitude profile at beta min and max (seed 000 Table 7)
#
# `circular_orbit` builds one circular orbit with the Sun placed at a chosen
# beta (fixed over the orbit, conical shadow). `profile_power_w` flies an attitude profile over it and
# returns the array output per step.
#
# **Which array peak?** Table 7's Sun-pointing value at beta ≈ 73.5° is 44.10 W. At that beta the
# orbit never enters eclipse and a Sun-pointing array is always at normal incidence, so **44.10 W is the
# array peak STK used**. Seed 000 Table 2 gives 34 cells × 1.18 W = 40.12 W, and Eq. 4 taken literally
# (scaling the STK reference array by the efficiency ratio 0.322/0.28 = 1.15) gives 46.14 W — neither
# is 44.10 W. So for the comparison we calibrate this one number (peak = 44.10 W) and test
# everything else — the attitude geometry and the shadow — against the paper
# (`tests/test_power_reference.py`; `python benchmarks/power.py --table7` prints the same table).
# The model file keeps the literal Eq. 4 peak (46.14 W) for the budget.
#
# Profiles as the paper ran them: ram and psi-cone with the Eq. 18 "no roll" limit (Sec. V-G says it
# was in place before the power analysis); SCI and OGNC with generation zeroed during the ~6 % downlink.

# %%
from swarmsched import profile_power_w, circular_orbit, SolarArray, make_panel

PEAK_W = 44.10                                  # seed 000 Table 7: P_Sun at beta ~73.5 deg
A_KM, INC_DEG = 6798.14, 52.0                   # seed 000 Eq. 2
table7_array = SolarArray((make_panel("7-7-6-7-7", [0, -1, 0], PEAK_W, cells=34),))

PROFILES = {                                    # Table 7 column -> (profile, options)
    "Ram": ("ram", {"no_roll": True}),
    "Sun": ("sun", {}),
    "psi=30": ("psi-cone", {"psi_deg": 30, "no_roll": True}),
    "phi=30": ("phi-cone", {"phi_deg": 30}),
    "SCI": ("sci", {"downlink_zero": True}),
    "OGNC": ("ognc", {"downlink_zero": True}),
}
TABLE7 = {0.0: [14.55, 27.87, 21.95, 21.95, 18.75, 18.75],          # seed 000 Table 7 [W]
          73.5: [43.19, 44.10, 44.10, 21.60, 41.01, 19.37]}

orbits, curves, rows = {}, {}, []
for beta in (0.0, 73.5):
    o = orbits[beta] = circular_orbit(A_KM, INC_DEG, beta, n_steps=1000)
    for (label, (prof, opts)), paper in zip(PROFILES.items(), TABLE7[beta]):
        p = curves[beta, label] = profile_power_w(prof, table7_array, o.r_eci_km, o.v_eci_km_s,
                                                  o.sun_eci_km, o.sunlit_fraction, opts)
        rows.append({"beta_deg": beta, "profile": label, "ours_w": p.mean(), "paper_w": paper})
t7 = pd.DataFrame(rows).assign(diff_w=lambda d: d.ours_w - d.paper_w,
                               diff_pct=lambda d: 100 * (d.ours_w / d.paper_w - 1))
print(f"sunlit fraction: beta 0 -> {orbits[0.0].sunlit_fraction.mean():.3f} (Table 1: 62 %), "
      f"beta 73.5 -> {orbits[73.5].sunlit_fraction.mean():.3f} (Table 1: 100 %)")
t7.pivot(index="profile", columns="beta_deg", values=["ours_w", "paper_w", "diff_pct"]).loc[list(PROFILES)]

# %% [markdown]
# **Reading the table.** At beta 73.5° (no eclipse) only the attitude geometry enters, and ram,
# psi-cone and phi-cone agree to 0.01 W. SCI/OGNC are 1–1.6 % high: the Table 7 − Table 3 differences
# imply that STK zeroed 7 % of the orbit rather than the "~6 %" in the text — with 7 % they agree to
# 0.01 W (below). At beta 0 ram, Sun, psi and phi, Sun-pointing included, are a common ≈ 3.1–3.5 % below STK
# (SCI/OGNC 1.1 % below with the 6 % window, 3.5 % with the 7 % one).
# Sun-pointing depends only on the peak × the sunlit time, so this is a factor outside the attitude
# geometry (the solar flux at the beta-min epoch varies ±3.4 % over a year with the Sun's distance, or
# STK's Earth/shadow model). Normalised by Sun-pointing, the factor cancels and the geometry lands
# within 0.5 %, as do the paper's improvement ratios (Tables 3–6):

# %%
sci7 = {}
for beta in (0.0, 73.5):
    o = orbits[beta]
    for label, prof in (("SCI", "sci"), ("OGNC", "ognc"), ("Ram w/ X-band", "ram")):
        opts = {"downlink_zero": True, "downlink_fraction": 0.07} | ({"no_roll": True} if prof == "ram" else {})
        sci7[beta, label] = profile_power_w(prof, table7_array, o.r_eci_km, o.v_eci_km_s, o.sun_eci_km,
                                            o.sunlit_fraction, opts).mean()
print("7 % downlink window at beta 73.5: "
      + ", ".join(f"{k} {sci7[73.5, k]:.2f} W" for k in ("SCI", "OGNC", "Ram w/ X-band"))
      + "   (paper: SCI 41.01, OGNC 19.37, Table 4 Ram 40.11)")

m = {k: v.mean() for k, v in curves.items()}
ratios = [  # (source, ratio, beta, ours, paper) - improvements in %
    ("Table 3", "Ram -> psi=30 [%]", 0.0, m[0.0, "psi=30"] / m[0.0, "Ram"] - 1, 0.509),
    ("Table 3", "Ram -> psi=30 [%]", 73.5, m[73.5, "psi=30"] / m[73.5, "Ram"] - 1, 0.021),
    ("Table 5", "Ram -> phi=30 [%]", 0.0, m[0.0, "phi=30"] / m[0.0, "Ram"] - 1, 0.509),
    ("Table 5", "Ram -> phi=30 [%]", 73.5, m[73.5, "phi=30"] / m[73.5, "Ram"] - 1, -0.500),
    ("Table 7", "Ram / Sun [%]", 0.0, m[0.0, "Ram"] / m[0.0, "Sun"], 14.55 / 27.87),
    ("Table 7", "psi=30 / Sun [%]", 0.0, m[0.0, "psi=30"] / m[0.0, "Sun"], 21.95 / 27.87),
]
pd.DataFrame(ratios, columns=["source", "ratio", "beta_deg", "ours", "paper"]).assign(
    ours=lambda d: 100 * d.ours, paper=lambda d: 100 * d.paper, diff_points=lambda d: d.ours - d.paper)

# %% [markdown]
# What the profiles promise can be checked on the attitude itself: `attitude(profile, ...)` returns the body →
# inertial rotation at every step. The psi-cone keeps the instrument axis (−Z, FIPEX) within ψ = 30° of ram
# while it turns the −Y array as far toward the Sun as that allows; Sun-pointing puts the array normal on the Sun.

# %%
from swarmsched import attitude, body_frame_from

bf = body_frame_from(model.body_frame)
for beta in (0.0, 73.5):
    o = orbits[beta]
    R_psi = attitude("psi-cone", o.r_eci_km, o.v_eci_km_s, o.sun_eci_km, o.sunlit_fraction,
                     options={"psi_deg": 30, "no_roll": True}, body_frame=bf)
    R_sun = attitude("sun", o.r_eci_km, o.v_eci_km_s, o.sun_eci_km, o.sunlit_fraction, body_frame=bf)
    inst = R_psi @ np.asarray(bf.instrument_axis, float)                    # (n, 3) in inertial axes
    ram = o.v_eci_km_s / np.linalg.norm(o.v_eci_km_s, axis=1, keepdims=True)
    sun = o.sun_eci_km - o.r_eci_km                                          # satellite -> Sun
    sun /= np.linalg.norm(sun, axis=1, keepdims=True)
    off_ram = np.degrees(np.arccos(np.clip((inst * ram).sum(axis=1), -1, 1)))
    arr_sun = np.degrees(np.arccos(np.clip(((R_sun @ np.asarray(bf.array_normal, float)) * sun).sum(axis=1), -1, 1)))
    print(f"beta {beta:4.1f}: psi-cone instrument off ram at most {off_ram.max():.2f} deg (limit 30); "
          f"sun-pointing array off the Sun at most {arr_sun.max():.1e} deg")

# %% [markdown]
# Power over the orbit for each profile (seed 000 Figs. 6, 7, 10, 12, 15, 16 style). The orbit starts at
# the ascending node; grey is eclipse. Psi-cone follows the Sun while the Sun lies within 30° of the
# plane normal to ram, then is dragged along by the cone; phi-cone keeps the instrument near zenith and
# loses half the Sun-pointing power at beta max.

# %%
fig, axes = plt.subplots(1, 2, figsize=(12, 4), sharey=True)
for ax, beta in zip(axes, (0.0, 73.5)):
    o = orbits[beta]
    x = o.t_s / o.period_s
    for label in PROFILES:
        ax.plot(x, curves[beta, label], lw=1.2, label=f"{label} ({curves[beta, label].mean():.2f} W)")
    ax.fill_between(x, 0, 1, where=o.sunlit_fraction < 0.5, transform=ax.get_xaxis_transform(), color="0.88")
    ax.set_title(f"beta = {beta:g} deg, peak {PEAK_W} W"); ax.set_xlabel("orbit fraction from the ascending node")
    ax.set_xlim(0, 1); ax.legend(fontsize=7, loc="lower left")
axes[0].set_ylabel("array power [W]")
plt.tight_layout(); plt.show()

# %% [markdown]
# ## 4. The 13 orbital timelines and their verdicts (seed 000 Fig. 4, Sec. VII)
#
# An orbital timeline is an ordered list of (mode, duty %) segments over one orbit; each segment flies
# its mode's attitude profile, so generation follows from section 3 (now with the model's own array,
# 46.14 W peak, and generation zeroed during X-band downlinks — the paper's worst case).
# `budget(model, [timeline], BudgetSettings(beta_deg=...), timelines)` steps the battery at 1 % of an
# orbit and repeats the orbit until the SoC is periodic (power-positive) or the battery reaches its
# floor (then the time to depletion). This is the table of `swarmsched timelines INSTANCE`.

# %%
from swarmsched import BudgetSettings, budget, orbit_average_load_w, timelines_from_model

tls = timelines_from_model(model)
rows = []
for name, tl in tls.items():
    row = {"timeline": name, "modes": " ".join(f"{s.mode} {s.duty_pct:g}%" for s in tl.segments),
           "load_w": orbit_average_load_w(loads, tl.duty_by_mode_pct)}
    for beta in (0.0, 73.5):
        run = budget(model, [name], BudgetSettings(beta_deg=beta), tls, n_orbits=1)
        v = run.verdict
        row[f"gen_w@{beta:g}"] = run.orbits[0].generated_wh / (run.settings["period_s"] / 3600)
        row[f"min_soc@{beta:g}"] = 100 * v.steady_min_soc
        row[f"verdict@{beta:g}"] = ("power-positive" if v.power_positive
                                    else f"depleted in {v.hours_to_depletion:.1f} h")
    rows.append(row)
timeline_table = pd.DataFrame(rows).set_index("timeline")
timeline_table.drop(columns="modes")

# %%
n_pos = {b: (timeline_table[f"verdict@{b:g}"] == "power-positive").sum() for b in (0.0, 73.5)}
print(f"power-positive: {n_pos[0.0]}/13 at beta 0, {n_pos[73.5]}/13 at beta 73.5  "
      f"(seed 000 Sec. VII: all 13)")
print(timeline_table.loc["UHF Commissioning Orbit", "modes"])

# %% [markdown]
# **Where we differ from the paper.** Seed 000 says all thirteen timelines are power-positive. We find
# 12 of 13 at beta 0: the *UHF Commissioning Orbit* depletes. The paper does not say how the spacecraft
# is oriented during UHF commissioning; the model file assumes it is uncontrolled (`tumble`: a flat,
# one-sided array averages a quarter of its peak in sunlight) while drawing the ADCS's 5.45 W:
# 0.25 × 46.14 W × 61 % sunlit = 7.1 W cannot carry the 8.8 W orbit-average load. At beta 73.5 (no
# eclipse, 11.5 W) it can. With any controlled attitude, e.g. Sun-pointing, it would be power-positive —
# a modelling assumption, not a disagreement in physics (`tests/test_budget.py` asserts exactly this).
#
# ## 5. A three-orbit SoC budget (seed 000 Fig. 18 style)
#
# Fig. 18 shows three Safe Mode orbits at beta min. We run that (left), a mixed sequence — a SCI
# orbit with an X-band pass on the dayside, an OGNC orbit and the UHF commissioning orbit — where the
# other two orbits make up for the commissioning orbit's deficit (middle), and UHF commissioning on its
# own, which drains (right). Six orbits are drawn; the verdict is taken on the whole sequence repeated
# until the SoC is periodic or the battery reaches its floor.

# %%
sequences = {
    "Safe Mode x 3 (Fig. 18)": ["Safe Mode Orbit"] * 3,
    "SCI / OGNC / UHF commissioning": ["SCI Orbit w/ X-Band (GS dayside)", "OGNC Orbit w/ X-Band",
                                       "UHF Commissioning Orbit"],
    "UHF commissioning x 3": ["UHF Commissioning Orbit"] * 3,
}
runs = {t: budget(model, seq, BudgetSettings(beta_deg=0.0), tls, n_orbits=6) for t, seq in sequences.items()}
fig, axes = plt.subplots(1, 3, figsize=(14, 3.8), sharey=True)
for ax, (title, run) in zip(axes, runs.items()):
    soc = 100 * run.trace.soc
    ax.plot(np.arange(soc.size) / run.steps_per_orbit, soc)
    ax.axhline(100 * run.trace.floor_wh / run.trace.capacity_wh, color="r", ls="--", lw=1, label="floor (min SoC)")
    for k in range(len(run.orbits) + 1):
        ax.axvline(k, color="0.85", lw=0.8)
    v = run.verdict
    ax.set_title(title + ", beta 0" + ("\npower-positive" if v.power_positive else f"\nNOT power-positive: depleted in {v.hours_to_depletion:.1f} h"),
                 fontsize=9)
    ax.set_xlabel("orbit"); ax.set_ylim(0, 105); ax.legend(loc="lower left", fontsize=8)
axes[0].set_ylabel("battery SoC [%]")
plt.tight_layout(); plt.show()

pd.DataFrame([{"sequence": t, "orbit": o.orbit, "timeline": o.timeline, "generated_wh": o.generated_wh,
               "used_wh": o.used_wh, "curtailed_wh": o.curtailed_wh, "min_soc_pct": 100 * o.min_soc,
               "end_soc_pct": 100 * o.end_soc}
              for t, run in runs.items() for o in run.orbits[:3]]).set_index(["sequence", "orbit"])

# %% [markdown]
# The Safe Mode orbits dip in eclipse and return to 100 % every orbit, the paper's criterion for a
# stable power state. In the mixed sequence the SCI and OGNC orbits dip deepest (their X-band passes
# generate nothing), the UHF commissioning orbit loses energy, and the next SCI orbit refills the battery.
# UHF commissioning alone loses energy every orbit, and the budget gives the time until the battery
# reaches its 20 % floor. Any of the configurable items of
# Sec. VII (panels, cells, capacity, degradation, temperature, EOL year, contingency) is a field of
# `BudgetSettings`, e.g. end of life after three years:

# %%
eol = budget(model, ["SCI Orbit w/ X-Band (GS dayside)"], BudgetSettings(beta_deg=0.0, year=3.0), tls, n_orbits=3)
bol = budget(model, ["SCI Orbit w/ X-Band (GS dayside)"], BudgetSettings(beta_deg=0.0), tls, n_orbits=3)
for label, r in (("BOL", bol), ("EOL year 3", eol)):
    print(f"{label:10s}: array peak {r.settings['array_peak_w']:.2f} W, battery {r.settings['capacity_wh']:.1f} Wh, "
          f"steady min SoC {100 * r.verdict.steady_min_soc:.1f} %, "
          f"{'power-positive' if r.verdict.power_positive else 'NOT power-positive'}")

# %%
print(f"notebook run time {time.perf_counter() - T0:.1f} s")
