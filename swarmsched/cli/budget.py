"""``swarmsched modes``, ``swarmsched timelines`` and ``swarmsched budget`` (seed 000 Sec. IV, VII, VIII).

INSTANCE is a scenario file (``instances/*.yaml``: its spacecraft, their orbits and mission
years) or a spacecraft model file (``models/*.yaml``: then the synthetic orbit defaults to
seed 000 Eq. 2, a = 6798.14 km, i = 52 deg; change it with ``--sma-km``).
"""
from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import List, Optional

import typer

from swarmsched.cli.app import app
from swarmsched.constants import EARTH_MU_KM3_S2
from swarmsched.errors import InputError
from swarmsched.files import check_output_path, save_figure, write_atomic
from swarmsched.geometry.orbits import satrec_from_orbit
from swarmsched.jsonout import dumps
from swarmsched.power.loads import check_contingency, mode_loads, orbit_average_load_w
from swarmsched.power.timelines import timelines_from_model
from swarmsched.scenario import load_model, load_scenario
from swarmsched.scenario.load import file_kind
from swarmsched.scenario.yamlio import read_yaml

# --------------------------------------------------------------------------- loading


class _Craft:
    """One spacecraft of an INSTANCE: name, model, orbit radius, inclination, mission year."""

    def __init__(self, name, model, sma_km, inclination_deg, year, shadow_model, file):
        self.name, self.model, self.sma_km = name, model, sma_km
        self.inclination_deg, self.year, self.shadow_model, self.file = inclination_deg, year, shadow_model, file


def _orbit_sma_inc(orbit) -> tuple[float, float]:
    """Mean semi-major axis [km] and inclination [deg] of a scenario orbit (via sgp4)."""
    sat = satrec_from_orbit(orbit)
    n_rad_s = sat.no_kozai / 60.0
    return (EARTH_MU_KM3_S2 / n_rad_s ** 2) ** (1.0 / 3.0), math.degrees(sat.inclo)


def _load_instance(instance: str, sma_km: Optional[float], inclination_deg: Optional[float]) -> list[_Craft]:
    from swarmsched.power.budget import SEED000_INCLINATION_DEG, SEED000_SMA_KM

    if not Path(instance).is_file():
        raise InputError.one(instance, "", instance, "an existing scenario or model YAML file")
    raw, problems = read_yaml(instance)
    if problems:
        raise InputError(problems)
    if file_kind(raw) == "model":
        model = load_model(instance)
        return [_Craft(model.name, model, sma_km or SEED000_SMA_KM,
                       SEED000_INCLINATION_DEG if inclination_deg is None else inclination_deg,
                       0.0, "conical", instance)]
    sc = load_scenario(instance)
    out = []
    for entry in sc.spacecraft:
        a, i = _orbit_sma_inc(entry.orbit)
        out.append(_Craft(entry.name, entry.model, sma_km or a, i if inclination_deg is None else inclination_deg,
                          float(entry.mission_year or 0.0), sc.shadow_model, str(entry.model.path or instance)))
    return out


def _pick(crafts: list[_Craft], name: Optional[str]) -> _Craft:
    if name is None:
        return crafts[0]
    for c in crafts:
        if c.name == name:
            return c
    raise InputError.one("--spacecraft", "spacecraft", name, "one of " + ", ".join(c.name for c in crafts))


# --------------------------------------------------------------------------- modes


@app.command()
def modes(
    instance: str = typer.Argument(..., help="scenario or model YAML file"),
    json_out: bool = typer.Option(False, "--json", help="print JSON instead of a table (docs/json-schema/modes.json)"),
    contingency: Optional[float] = typer.Option(None, "--contingency", help="fraction added to every load [fraction] (default: the model's)"),
) -> None:
    """Every operational mode: components, load (W, per voltage line) and attitude profile."""
    crafts = _load_instance(instance, None, None)
    data = {}
    for c in crafts:
        loads = mode_loads(c.model, contingency, file=c.file)
        data[c.name] = loads
    if json_out:
        print(dumps({"spacecraft": {name: {"modes": {m: {
            "load_w": ml.load_w, "profile": ml.profile, "components": ml.components,
            "by_voltage_w": ml.by_voltage_w, "profile_options": ml.profile_options}
            for m, ml in loads.items()}} for name, loads in data.items()}}, indent=2))
        return
    for name, loads in data.items():
        print(f"{name}: {len(loads)} modes")
        for m, ml in loads.items():
            lines = ", ".join(f"{k} {w:.2f}" for k, w in ml.by_voltage_w.items())
            opts = f" {ml.profile_options}" if ml.profile_options else ""
            print(f"  {m:12s} {ml.load_w:7.2f} W  [{lines}]  attitude {ml.profile}{opts}")
            print(f"  {'':12s} components: {', '.join(ml.components)}")


# --------------------------------------------------------------------------- shared options


def _settings(c: _Craft, beta: float, eol: bool, year, contingency, capacity_wh, battery_degradation,
              initial_soc, cell_temperature_c, cell_peak_power_w, cell_efficiency, solar_degradation,
              wing_panels, body_panels, cells_per_wing, cells_per_body, start_offset_pct, downlink_generation):
    from swarmsched.power.budget import BudgetSettings, check_year

    if year is None:
        year = c.year
        if eol and year <= 0:
            raise InputError.one("--eol", "mission year", year,
                                 "--year N with --eol (the scenario gives no mission_year > 0)")
    year = check_year(year)
    if contingency is not None:
        contingency = check_contingency(contingency)
    for opt, val in (("--wing-panels", wing_panels), ("--body-panels", body_panels)):
        if val is not None and val < 0:
            raise InputError.one(opt, "panels", val, "a count >= 0")
    for opt, val in (("--cells-per-wing", cells_per_wing), ("--cells-per-body", cells_per_body)):
        if val is not None and val < 1:
            raise InputError.one(opt, "cells", val, "a count >= 1")
    if cell_efficiency is not None and not 0 < cell_efficiency <= 1:
        raise InputError.one("--cell-efficiency", "cell efficiency", cell_efficiency, "a fraction in (0, 1]")
    if cell_peak_power_w is not None and not cell_peak_power_w > 0:
        raise InputError.one("--cell-peak-power-w", "cell peak power", cell_peak_power_w, "a power > 0 W")
    if solar_degradation is not None and not 0 <= solar_degradation < 1:
        raise InputError.one("--solar-degradation", "array degradation per year", solar_degradation, "a fraction in [0, 1)")
    if not -90 <= beta <= 90:
        raise InputError.one("--beta", "beta", beta, "an angle in [-90, 90] deg")
    return BudgetSettings(
        beta_deg=beta, year=year, contingency=contingency, capacity_wh=capacity_wh,
        battery_degradation_per_year=battery_degradation, initial_soc=initial_soc,
        cell_temperature_c=cell_temperature_c, cell_peak_power_w=cell_peak_power_w,
        cell_efficiency=cell_efficiency, solar_degradation_per_year=solar_degradation,
        wing_panels=wing_panels, body_panels=body_panels, cells_per_wing=cells_per_wing,
        cells_per_body=cells_per_body, start_offset_pct=start_offset_pct,
        downlink_generation=downlink_generation, sma_km=c.sma_km, inclination_deg=c.inclination_deg,
        shadow_model=c.shadow_model)


def _timelines_of(c: _Craft) -> dict:
    return timelines_from_model(c.model, file=c.file)


def _sequence(names: str, timelines: dict) -> list[str]:
    seq = [n.strip() for n in names.split(",") if n.strip()]
    if not seq:
        raise InputError.one("--timelines", "timelines", names, "one or more timeline names, comma-separated")
    for n in seq:
        if n not in timelines:
            raise InputError.one("--timelines", "timeline", n, "one of: " + "; ".join(timelines))
    return seq


def _fmt_hours(h) -> str:
    return "-" if h is None else f"{h:.1f} h"


# --------------------------------------------------------------------------- timelines


@app.command()
def timelines(
    instance: str = typer.Argument(..., help="scenario or model YAML file"),
    beta: List[float] = typer.Option([0.0, 73.5], "--beta", help="beta angles [deg] (repeat; default 0 and 73.5, seed 000 Table 1)"),
    markdown: bool = typer.Option(False, "--markdown", help="print Markdown tables"),
    csv_file: Optional[str] = typer.Option(None, "--csv", help="write one CSV row per (timeline, mode) here"),
    spacecraft: Optional[str] = typer.Option(None, "--spacecraft", help="spacecraft of a scenario (default: the first)"),
    eol: bool = typer.Option(False, "--eol", help="end-of-life array and battery (at --year)"),
    year: Optional[float] = typer.Option(None, "--year", help="mission year for degradation [yr], in [0, 30]"),
    contingency: Optional[float] = typer.Option(None, "--contingency", help="fraction added to every load [fraction]"),
    downlink_generation: str = typer.Option("zero", "--downlink-generation", help="zero (seed 000 worst case) or profile"),
    orbit: str = typer.Option("beta", "--orbit", help="beta: synthetic orbits at --beta; real: each timeline on the first real orbit that flies it"),
    days: float = typer.Option(1.0, "--days", help="--orbit real: days searched [days]"),
) -> None:
    """Orbital timeline tables (seed 000 Fig. 4) with loads, generation per beta and verdicts."""
    from swarmsched.power.budget import budget

    if orbit not in ("beta", "real"):
        raise InputError.one("--orbit", "orbit", orbit, "beta or real")
    if orbit == "real":
        _real_timelines(instance, spacecraft, days)
        return

    if markdown and csv_file:
        raise InputError.one("--markdown/--csv", "output", "both", "one of --markdown or --csv")
    if csv_file:
        check_output_path("--csv", csv_file)
    c = _pick(_load_instance(instance, None, None), spacecraft)
    tls = _timelines_of(c)
    if not tls:
        raise InputError.one(c.file, "timelines", [], "at least one timeline in the model")
    settings = [_settings(c, b, eol, year, contingency, None, None, None, None, None, None, None,
                          None, None, None, None, 0.0, downlink_generation) for b in beta]
    loads = mode_loads(c.model, settings[0].contingency, file=c.file)
    rows = []    # one per timeline
    for name, tl in tls.items():
        per_beta = []
        for s in settings:
            run = budget(c.model, [name], s, tls, n_orbits=1)
            o = run.orbits[0]
            hours_per_orbit = run.settings["period_s"] / 3600.0
            per_beta.append({"beta_deg": s.beta_deg, "generation_w": o.generated_wh / hours_per_orbit,
                             "power_positive": run.verdict.power_positive,
                             "min_soc": run.verdict.steady_min_soc,
                             "hours_to_depletion": run.verdict.hours_to_depletion})
        rows.append({"timeline": name, "tl": tl,
                     "average_load_w": orbit_average_load_w(loads, tl.duty_by_mode_pct), "betas": per_beta})

    if csv_file:
        buf = io.StringIO()
        w = csv.writer(buf)
        head = ["timeline", "segment", "mode", "duty_pct", "load_w", "attitude", "orbit_average_load_w"]
        for s in settings:
            b = f"{s.beta_deg:g}"
            head += [f"generation_w_beta{b}", f"power_positive_beta{b}", f"min_soc_beta{b}", f"hours_to_depletion_beta{b}"]
        w.writerow(head)
        for r in rows:
            for j, seg in enumerate(r["tl"].segments):
                att = seg.attitude or loads[seg.mode].profile
                line = [r["timeline"], j + 1, seg.mode, seg.duty_pct, f"{loads[seg.mode].load_w:.4f}", att,
                        f"{r['average_load_w']:.4f}"]
                for pb in r["betas"]:
                    line += [f"{pb['generation_w']:.4f}", pb["power_positive"], f"{pb['min_soc']:.4f}",
                             "" if pb["hours_to_depletion"] is None else f"{pb['hours_to_depletion']:.3f}"]
                w.writerow(line)
        write_atomic(csv_file, buf.getvalue())
        print(f"wrote {csv_file}: {sum(len(r['tl'].segments) for r in rows)} rows, {len(rows)} timelines")
        return

    cond = (f"{c.name}: a = {c.sma_km:.2f} km, i = {c.inclination_deg:.1f} deg, "
            f"{'EOL year ' + format(settings[0].year, 'g') if settings[0].year > 0 else 'BOL'}, "
            f"contingency {settings[0].contingency if settings[0].contingency is not None else c.model.contingency:g}, "
            f"downlink generation {downlink_generation}")
    print(("_" + cond + "_") if markdown else cond)
    for r in rows:
        tl = r["tl"]
        if markdown:
            print(f"\n### {r['timeline']}\n")
            print("| mode | duty | load [W] | attitude |")
            print("|---|---:|---:|---|")
            for seg in tl.segments:
                print(f"| {seg.mode} | {seg.duty_pct:g} % | {loads[seg.mode].load_w:.2f} | {seg.attitude or loads[seg.mode].profile} |")
            print(f"| **orbit average** | 100 % | **{r['average_load_w']:.2f}** | |")
            print()
            print("| beta [deg] | generation [W] | margin [W] | min SoC | verdict |")
            print("|---:|---:|---:|---:|---|")
            for pb in r["betas"]:
                v = "power-positive" if pb["power_positive"] else f"NOT power-positive (depleted in {_fmt_hours(pb['hours_to_depletion'])})"
                print(f"| {pb['beta_deg']:g} | {pb['generation_w']:.2f} | {pb['generation_w'] - r['average_load_w']:+.2f} | "
                      f"{100 * pb['min_soc']:.1f} % | {v} |")
        else:
            print(f"\n{r['timeline']}")
            for seg in tl.segments:
                print(f"  {seg.mode:12s} {seg.duty_pct:5g} %  {loads[seg.mode].load_w:7.2f} W  {seg.attitude or loads[seg.mode].profile}")
            print(f"  {'orbit average':12s} {'':7s} {r['average_load_w']:7.2f} W")
            for pb in r["betas"]:
                v = "power-positive" if pb["power_positive"] else f"NOT power-positive, depleted in {_fmt_hours(pb['hours_to_depletion'])}"
                print(f"  beta {pb['beta_deg']:5g}: generation {pb['generation_w']:6.2f} W, margin "
                      f"{pb['generation_w'] - r['average_load_w']:+6.2f} W, min SoC {100 * pb['min_soc']:5.1f} %, {v}")


def _real_timelines(instance, spacecraft, days) -> None:
    """``timelines --orbit real``: each timeline on the first real orbit that flies it (replayed)."""
    from swarmsched.conops.planner import real_budget

    sc = load_scenario(instance)
    entry = sc.spacecraft[0] if spacecraft is None else sc.spacecraft_by_name(spacecraft)
    print(f"{entry.name}: each timeline on the first orbit (from its ascending node) that flies it, replayed")
    print("| timeline | node (UTC) | eclipse [min] | passes | generated [Wh] | used [Wh] | min SoC [%] | end SoC [%] |")
    print("|---|---|---:|---|---:|---:|---:|---:|")
    for tl in entry.model.timelines:
        cp, result = real_budget(sc, [tl.name], spacecraft=entry.name, days=days)
        if not result.figures:
            print(f"| {tl.name} | refused: {result.reason} | | | | | | |")
            continue
        from swarmsched.conops import orbit_rows
        r = orbit_rows(cp, result)[0]
        passes = "; ".join(f"{x['station']} {x['minutes']:.1f} min" for x in r["passes"]) or "-"
        print(f"| {tl.name} | {r['node_utc']} | {r['eclipse_min']:.1f} | {passes} | {r['generated_wh']:.2f} | "
              f"{r['used_wh']:.2f} | {r['min_soc_pct']:.1f} | {r['end_soc_pct']:.1f} |")


# --------------------------------------------------------------------------- budget


def _plot(path: str, run, title: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    soc = 100 * run.trace.soc
    x = np.arange(soc.size) / run.steps_per_orbit
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(x, soc, lw=1.5)
    ax.axhline(100 * run.trace.floor_wh / run.trace.capacity_wh, color="r", ls="--", lw=1, label="floor")
    # Orbits labelled T1..Tn (the sequence's timelines), names listed under the axes.
    tag = {name: f"T{k + 1}" for k, name in enumerate(dict.fromkeys(run.timelines))}
    for k, o in enumerate(run.orbits):
        ax.axvline(k, color="0.8", lw=0.8)
        ax.text(k + 0.5, 101, tag[o.timeline], ha="center", va="bottom", fontsize=7, clip_on=False)
    fig.text(0.01, 0.01, "   ".join(f"{t} = {name}" for name, t in tag.items()), fontsize=7, va="bottom")
    ax.set_xlabel("orbit")
    ax.set_ylabel("battery SoC [%]")
    ax.set_ylim(0, 105)
    ax.set_xlim(0, len(run.orbits))
    ax.set_title(title, fontsize=9, pad=16)
    ax.legend(loc="lower left", fontsize=8)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    save_figure(fig, path)


@app.command()
def budget(
    instance: str = typer.Argument(..., help="scenario or model YAML file"),
    timelines_opt: Optional[str] = typer.Option(None, "--timelines", help="timeline names, comma-separated, one per orbit (repeated)"),
    beta: float = typer.Option(0.0, "--beta", help="beta angle [deg]"),
    eol: bool = typer.Option(False, "--eol", help="end-of-life array and battery (at --year, or the scenario's mission_year)"),
    year: Optional[float] = typer.Option(None, "--year", help="mission year [yr], in [0, 30] (degradation applied when > 0)"),
    orbits: Optional[int] = typer.Option(None, "--orbits", help="orbits to simulate and print [count] (default: 3 repeats of the sequence)"),
    json_out: bool = typer.Option(False, "--json", help="print JSON (docs/json-schema/budget.json; budget-worst-case.json with --worst-case)"),
    plot: Optional[str] = typer.Option(None, "--plot", help="write the SoC plot (PNG/PDF/SVG) here"),
    spacecraft: Optional[str] = typer.Option(None, "--spacecraft", help="spacecraft of a scenario (default: the first)"),
    contingency: Optional[float] = typer.Option(None, "--contingency", help="fraction added to every load [fraction] (default: the model's)"),
    capacity_wh: Optional[float] = typer.Option(None, "--capacity-wh", help="battery capacity at BOL [Wh]"),
    battery_degradation: Optional[float] = typer.Option(None, "--battery-degradation", help="battery capacity loss per year [fraction]"),
    initial_soc: Optional[float] = typer.Option(None, "--initial-soc", help="SoC at the start [fraction]"),
    cell_temperature_c: Optional[float] = typer.Option(None, "--cell-temperature-c", help="solar cell temperature [deg C]"),
    cell_peak_power_w: Optional[float] = typer.Option(None, "--cell-peak-power-w", help="cell peak power [W]"),
    cell_efficiency: Optional[float] = typer.Option(None, "--cell-efficiency", help="cell efficiency [fraction]"),
    solar_degradation: Optional[float] = typer.Option(None, "--solar-degradation", help="array power loss per year [fraction]"),
    wing_panels: Optional[int] = typer.Option(None, "--wing-panels", help="number of wing panels [count]"),
    body_panels: Optional[int] = typer.Option(None, "--body-panels", help="number of body panels [count]"),
    cells_per_wing: Optional[int] = typer.Option(None, "--cells-per-wing", help="cells per wing panel [count]"),
    cells_per_body: Optional[int] = typer.Option(None, "--cells-per-body", help="cells per body panel [count]"),
    start_offset_pct: float = typer.Option(0.0, "--start-offset-pct", help="timeline start after the ascending node [% of an orbit]"),
    downlink_generation: str = typer.Option("zero", "--downlink-generation", help="zero (seed 000 worst case) or profile"),
    worst_case: bool = typer.Option(False, "--worst-case", help="seed 000 Sec. VIII worst-case orbit instead"),
    orbit_min: float = typer.Option(94.0, "--orbit-min", help="worst case: orbit period [min]"),
    eclipse_min: float = typer.Option(36.0, "--eclipse-min", help="worst case: eclipse [min]"),
    pass_min: float = typer.Option(5.0, "--pass-min", help="worst case: dayside pass with no generation [min]"),
    pass_offset_min: Optional[float] = typer.Option(None, "--pass-offset-min", help="worst case: pass start after eclipse exit [min] (default: mid-dayside)"),
    target_worst_soc: Optional[float] = typer.Option(None, "--target-worst-soc", help="worst case: back-solve the capacity giving this worst SoC [fraction]"),
    orbit: str = typer.Option("beta", "--orbit", help="beta: synthetic circular orbit at --beta; real: the scenario's own orbit, dates and passes"),
    days: float = typer.Option(1.0, "--days", help="--orbit real: days searched for orbits that fly the sequence [days]"),
    xlsx: Optional[str] = typer.Option(None, "--xlsx", help="write the power-budget workbook (components x modes, timelines, SoC chart, verdict) here"),
) -> None:
    """SoC power budget over a sequence of orbital timelines (seed 000 Sec. VII, Fig. 18)."""
    if plot:
        check_output_path("--plot", plot)
    if xlsx:
        check_output_path("--xlsx", xlsx)
    if orbit not in ("beta", "real"):
        raise InputError.one("--orbit", "orbit", orbit, "beta or real")
    if orbit == "real":
        _real_budget(instance, timelines_opt, spacecraft, days, json_out, xlsx)
        return
    c = _pick(_load_instance(instance, None, None), spacecraft)
    s = _settings(c, beta, eol, year, contingency, capacity_wh, battery_degradation, initial_soc,
                  cell_temperature_c, cell_peak_power_w, cell_efficiency, solar_degradation, wing_panels,
                  body_panels, cells_per_wing, cells_per_body, start_offset_pct, downlink_generation)
    tls = _timelines_of(c)
    if worst_case:
        _worst_case(c, s, tls, timelines_opt, json_out, orbit_min, eclipse_min, pass_min, pass_offset_min,
                    target_worst_soc)
        return
    if timelines_opt is None:
        raise InputError.one("--timelines", "timelines", None, "one or more timeline names, comma-separated: "
                             + "; ".join(tls))
    seq = _sequence(timelines_opt, tls)
    if orbits is not None and orbits < 1:
        raise InputError.one("--orbits", "orbits", orbits, "a count >= 1")
    from swarmsched.power.budget import budget as run_budget_for

    run = run_budget_for(c.model, seq, s, tls, n_orbits=orbits)
    v = run.verdict
    if xlsx:
        from swarmsched.report.workbook import budget_workbook
        budget_workbook(xlsx, c.model, run, tls, s, title=c.name)
    if plot:
        _plot(plot, run, f"{c.name}, beta {beta:g} deg, {'EOL year ' + format(s.year, 'g') if s.year else 'BOL'}: "
              + ("power-positive" if v.power_positive else f"depleted in {_fmt_hours(v.hours_to_depletion)}"))
    if json_out:
        print(dumps({
            "spacecraft": c.name, "beta_deg": beta, "year": s.year,
            "orbits": [{"timeline": o.timeline, "generated_wh": o.generated_wh, "used_wh": o.used_wh,
                        "demand_wh": o.demand_wh, "curtailed_wh": o.curtailed_wh, "losses_wh": o.losses_wh,
                        "unserved_wh": o.unserved_wh, "margin_wh": o.margin_wh,
                        "min_soc": o.min_soc, "end_soc": o.end_soc} for o in run.orbits],
            "min_soc": run.min_soc, "final_soc": run.final_soc,
            "depth_of_discharge": run.trace.depth_of_discharge,
            "power_positive": v.power_positive, "hours_to_depletion": v.hours_to_depletion,
            "depletion_basis": v.depletion_basis, "verdict_reason": v.reason, "verdict_repeats": v.repeats,
            "deficit_wh_per_sequence": v.deficit_wh_per_sequence, "steady_min_soc": v.steady_min_soc,
            "capacity_wh": run.settings["capacity_wh"], "floor_wh": run.settings["floor_wh"],
            "array_peak_w": run.settings["array_peak_w"], "period_s": run.settings["period_s"],
        }, indent=2))
        return
    print(f"{c.name}: beta {beta:g} deg, {'EOL year ' + format(s.year, 'g') if s.year else 'BOL'}, "
          f"battery {run.settings['capacity_wh']:.2f} Wh (floor {run.settings['floor_wh']:.2f} Wh), "
          f"array peak {run.settings['array_peak_w']:.2f} W, orbit {run.settings['period_s'] / 60:.2f} min "
          f"in {s.steps_per_orbit} steps")
    print(f"{'orbit':>5}  {'timeline':45s} {'gen Wh':>8} {'used Wh':>8} {'margin Wh':>9} {'min SoC':>8} {'end SoC':>8}")
    for o in run.orbits:
        print(f"{o.orbit:5d}  {o.timeline[:45]:45s} {o.generated_wh:8.2f} {o.used_wh:8.2f} {o.margin_wh:+9.2f} "
              f"{100 * o.min_soc:7.2f}% {100 * o.end_soc:7.2f}%")
    print(f"min SoC {100 * run.min_soc:.2f} %, final SoC {100 * run.final_soc:.2f} %, "
          f"depth of discharge {100 * run.trace.depth_of_discharge:.2f} %")
    if v.power_positive:
        print(f"verdict: POWER-POSITIVE ({v.reason}, after {v.repeats} repeat(s) of the sequence)")
    else:
        print(f"verdict: NOT power-positive ({v.reason}); time to depletion {_fmt_hours(v.hours_to_depletion)} "
              f"({v.depletion_basis}; {v.deficit_wh_per_sequence:.3f} Wh lost per sequence)")
    if plot:
        print(f"wrote {plot}")
    if xlsx:
        print(f"wrote {xlsx}")


def _real_budget(instance, timelines_opt, spacecraft, days, json_out, xlsx) -> None:
    """``budget --orbit real``: the sequence on the scenario's own orbit (swarmsched.conops)."""
    from swarmsched.conops import orbit_rows, summary_rows, to_markdown
    from swarmsched.conops.planner import real_budget

    if timelines_opt is None:
        raise InputError.one("--timelines", "timelines", None, "one or more timeline names, comma-separated")
    seq = [n.strip() for n in timelines_opt.split(",") if n.strip()]
    cp, result = real_budget(load_scenario(instance), seq, spacecraft=spacecraft, days=days)
    if not result.figures:
        print(dumps({"status": result.status, "reason": result.reason})
              if json_out else f"{result.status}: {result.reason}")
        raise typer.Exit(code=1)
    rows = orbit_rows(cp, result)
    totals = summary_rows(rows)
    f = result.figures
    positive = f["power_positive"]
    if xlsx:
        from swarmsched.report.workbook import real_budget_workbook
        real_budget_workbook(xlsx, cp, result)
    if json_out:
        print(dumps({"orbit": "real", "status": result.status, "figures": f,
                     "power_positive": positive, "orbits": rows, "totals": totals}, indent=2, default=str))
        if not positive or f["data_rules_broken"]:
            raise typer.Exit(code=1)
        return
    print(to_markdown(rows, totals))
    power, data = f["power_rules_broken"], f["data_rules_broken"]
    print(f"verdict: {'POWER-POSITIVE' if positive else 'NOT power-positive'} on the real orbit "
          f"(replay: min SoC {100 * min(f['min_soc']):.1f} %, end SoC {100 * f['end_soc'][0]:.1f} %"
          + (f"; power rules broken: {', '.join(power)}" if power else "") + ")")
    print(f"data rules: {'none broken' if not data else 'broken: ' + ', '.join(data)} "
          f"({f['violations']} replay violations in all)")
    if xlsx:
        print(f"wrote {xlsx}")
    if not positive or data:
        raise typer.Exit(code=1)


def _worst_case(c, s, tls, timelines_opt, json_out, orbit_min, eclipse_min, pass_min, pass_offset_min,
                target_worst_soc) -> None:
    from swarmsched.power.budget import array_for, battery_for
    from swarmsched.power.worst_case import worst_case_orbit

    loads = mode_loads(c.model, s.contingency, file=c.file)
    if timelines_opt is not None:
        seq = _sequence(timelines_opt, tls)
        if len(seq) != 1:
            raise InputError.one("--timelines", "timelines", timelines_opt, "one timeline with --worst-case")
        tl = tls[seq[0]]
    elif len(tls) == 1:
        tl = next(iter(tls.values()))
    else:
        raise InputError.one("--timelines", "timelines", None, "one timeline with --worst-case: " + "; ".join(tls))
    by_mode = tl.duty_by_mode_pct
    if len(by_mode) != 2:
        raise InputError.one("--timelines", "timeline", tl.name,
                             "a timeline of two modes (base and pass) for --worst-case")
    base, pas = sorted(by_mode, key=lambda m: -by_mode[m])
    for opt, val in (("--orbit-min", orbit_min), ("--eclipse-min", eclipse_min), ("--pass-min", pass_min)):
        if not val >= 0 or not math.isfinite(val):
            raise InputError.one(opt, "duration", val, "a duration >= 0 min")
    if not orbit_min - eclipse_min - pass_min > 0:
        raise InputError.one("--eclipse-min/--pass-min", "durations", [orbit_min, eclipse_min, pass_min],
                             "eclipse + pass shorter than the orbit")
    if target_worst_soc is not None and not 0 <= target_worst_soc < 1:
        raise InputError.one("--target-worst-soc", "worst SoC", target_worst_soc, "a fraction in [0, 1)")
    array = array_for(c.model, s)
    bat, _ = battery_for(c.model, s)
    wc = worst_case_orbit(float(array.peak_w), base, loads[base].load_w, pas, loads[pas].load_w, bat,
                          orbit_min=orbit_min, eclipse_min=eclipse_min, pass_min=pass_min,
                          pass_offset_min=pass_offset_min, target_worst_soc=target_worst_soc)
    if json_out:
        print(dumps({"spacecraft": c.name, "worst_case": wc.as_dict()}, indent=2))
        return
    print(f"{c.name} worst-case orbit (seed 000 Sec. VIII): {orbit_min:g} min, {eclipse_min:g} min eclipse, "
          f"{pass_min:g} min dayside pass with no generation -> {wc.generating_min:g} min generating")
    print(f"  {base}: {wc.base_load_w:.2f} W, {pas} (pass): {wc.pass_load_w:.2f} W, "
          f"orbit average {wc.orbit_average_load_w:.2f} W ({wc.orbit_energy_wh:.2f} Wh per orbit)")
    print(f"  required solar array power {wc.required_array_w:.2f} W")
    print(f"  system solar array power   {wc.available_array_w:.2f} W")
    print(f"  system power margin        {100 * wc.margin:.2f} %")
    print(f"  battery worst-case SoC     {100 * wc.worst_soc:.2f} % (capacity {wc.capacity_wh:.2f} Wh)")
    if wc.capacity_for_worst_soc_wh is not None:
        print(f"  capacity for a worst SoC of {100 * target_worst_soc:.2f} %: {wc.capacity_for_worst_soc_wh:.2f} Wh")
    print(f"  verdict: {'POWER-POSITIVE' if wc.power_positive else 'NOT power-positive'}")
