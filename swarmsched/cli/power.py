"""``swarmsched power`` (orbit-average generation per attitude profile at a beta angle) and
``swarmsched beta`` (beta history over real ephemeris)."""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, List, Optional

import numpy as np
import typer

from swarmsched.cli.app import app
from swarmsched.errors import InputError
from swarmsched.files import check_output_path, save_figure
from swarmsched.geometry.beta import BETA_STEP_S, beta_period_days
from swarmsched.geometry.history import beta_history
from swarmsched.geometry.orbits import satrec_from_orbit
from swarmsched.geometry.timegrid import iso_utc
from swarmsched.jsonout import dumps
from swarmsched.power.attitude import body_frame_from, check_profile
from swarmsched.power.generation import pointing_radio, profile_power_w
from swarmsched.power.orbit import circular_orbit
from swarmsched.power.solar import solar_array_from_model
from swarmsched.scenario import load_scenario


def parse_profile(text: str) -> tuple[str, dict]:
    """``NAME`` or ``NAME:key=value,key=value`` (values parsed as YAML scalars)."""
    import yaml

    name, _, rest = text.partition(":")
    opts: dict[str, Any] = {}
    if rest.strip():
        for item in rest.split(","):
            key, eq, value = item.partition("=")
            if not eq or not key.strip():
                raise InputError.one("--profile", text, item, "key=value options after NAME:")
            try:
                opts[key.strip()] = yaml.safe_load(value)
            except yaml.YAMLError:
                opts[key.strip()] = value
    return name.strip(), check_profile(name.strip(), opts, where="--profile")


def profile_label(name: str, opts: dict) -> str:
    if not opts:
        return name
    return name + ":" + ",".join(f"{k}={json.dumps(v) if not isinstance(v, str) else v}" for k, v in sorted(opts.items()))


def _orbit_a_i(entry: Any) -> tuple[float, float]:
    """Semi-major axis [km] and inclination [deg] of a scenario spacecraft entry."""
    el = getattr(entry.orbit, "elements", None)
    if el is not None:
        a = el.semi_major_axis_km if el.semi_major_axis_km is not None else 6378.135 + el.altitude_km
        return float(a), float(el.inclination_deg)

    sat = satrec_from_orbit(entry.orbit)
    return float(sat.a * sat.radiusearthkm), math.degrees(sat.inclo)


def _check_plot_path(plot: Optional[str]) -> None:
    if plot is None:
        return
    check_output_path("--plot", plot)
    if Path(plot).suffix.lower() not in (".png", ".pdf", ".svg", ".jpg", ".jpeg"):
        raise InputError.one("--plot", "suffix", Path(plot).suffix, ".png, .pdf, .svg or .jpg")


@app.command()
def power(
    instance: str = typer.Argument(..., help="scenario YAML; its first spacecraft is used"),
    beta: float = typer.Option(..., "--beta", help="Sun elevation above the orbit plane [deg], in [-90, 90]"),
    profile: Optional[List[str]] = typer.Option(None, "--profile",
                                                help="profile NAME or NAME:key=value,...; repeatable "
                                                     "(default: the model's mode profiles plus sun and ram)"),
    eol: bool = typer.Option(False, "--eol", help="end of life: apply the array degradation"),
    year: Optional[float] = typer.Option(None, "--year", help="mission year for the degradation with --eol [yr] "
                                         "(default: the spacecraft's mission_year, or 1 if that is 0)"),
    as_json: bool = typer.Option(False, "--json", help="print one JSON object (docs/json-schema/power.json)"),
    plot: Optional[str] = typer.Option(None, "--plot", help="write power over the orbit per profile to FILE (.png, .pdf, .svg, .jpg)"),
    steps: int = typer.Option(1000, "--steps", help="steps per orbit [count]"),
) -> None:
    """Orbit-average generated power and energy per attitude profile on a circular orbit at BETA.

    The orbit has the instance's first spacecraft's semi-major axis and inclination; the Sun
    is fixed in inertial space over the orbit; the shadow is the scenario's model (conical
    umbra/penumbra by default). Station-pointing parts of gs-track/sci/ognc are inactive
    (no stations on a synthetic orbit); downlink_zero=true zeroes the paper's 6 % window.
    """
    if not math.isfinite(beta) or not -90.0 <= beta <= 90.0:
        raise InputError.one("--beta", "beta_deg", beta, "an angle in [-90, 90] deg")
    if steps < 10:
        raise InputError.one("--steps", "steps", steps, "at least 10")
    if year is not None and not (math.isfinite(year) and year >= 0):
        raise InputError.one("--year", "mission year", year, "a number of years >= 0")
    _check_plot_path(plot)
    requested = [parse_profile(p) for p in (profile or [])]
    scenario = load_scenario(instance)
    entry = scenario.spacecraft[0]
    model = entry.model
    yrs = year if year is not None else (entry.mission_year or 1.0)
    array = solar_array_from_model(model, eol=eol, year=yrs, file=f"{instance}: {entry.name}.model.solar_array")
    if not requested:
        seen = []
        for name, opts in [("sun", {}), ("ram", {})] + [(m.attitude, dict(m.attitude_options or {})) for m in model.modes]:
            if (name, opts) not in seen:
                seen.append((name, opts))
        requested = [(n, o) for n, o in seen]
    a_km, inc_deg = _orbit_a_i(entry)
    orbit = circular_orbit(a_km, inc_deg, beta, n_steps=steps, shadow_model=scenario.shadow_model)
    curves: dict[str, np.ndarray] = {}
    for name, opts in requested:
        radio = (pointing_radio(model, opts)
                 if name in ("gs-track", "sci", "ognc") or isinstance(opts.get("axis"), str) else None)
        bf = body_frame_from(model.body_frame, xband_axis=getattr(radio, "boresight_body", None))
        curves[profile_label(name, opts)] = profile_power_w(
            name, array, orbit.r_eci_km, orbit.v_eci_km_s, orbit.sun_eci_km, orbit.sunlit_fraction, opts,
            body_frame=bf)
    hours = orbit.period_s / 3600.0
    out = {"beta_deg": float(beta), "sunlit_fraction": float(orbit.sunlit_fraction.mean()),
           "peak_w": float(array.peak_w), "period_s": float(orbit.period_s),
           "profiles": {k: {"mean_w": float(p.mean()), "energy_wh": float(p.mean() * hours),
                            "min_w": float(p.min()), "max_w": float(p.max())} for k, p in curves.items()}}
    if plot is not None:
        _plot_power(plot, orbit, curves, f"{entry.name}: a = {a_km:.2f} km, i = {inc_deg:.1f} deg, "
                                         f"beta = {beta:.1f} deg")
    if as_json:
        print(dumps(out))
        return
    print(f"{entry.name}: a = {a_km:.2f} km, i = {inc_deg:.2f} deg, beta = {beta:.2f} deg, "
          f"period = {orbit.period_s / 60:.2f} min, sunlit = {100 * out['sunlit_fraction']:.1f} %, "
          f"peak = {array.peak_w:.2f} W{' (EOL, %.1f yr)' % yrs if eol else ''}")
    width = max(len(k) for k in curves)
    print(f"{'profile':<{width}}  {'mean_w':>8}  {'energy_wh':>9}  {'min_w':>7}  {'max_w':>7}")
    for k, v in out["profiles"].items():
        print(f"{k:<{width}}  {v['mean_w']:8.2f}  {v['energy_wh']:9.2f}  {v['min_w']:7.2f}  {v['max_w']:7.2f}")


def _plot_power(path: str, orbit, curves: dict, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.5))
    x = orbit.t_s / orbit.period_s
    for k, p in curves.items():
        ax.plot(x, p, label=f"{k} (mean {p.mean():.2f} W)")
    dark = orbit.sunlit_fraction < 0.5
    if dark.any():
        ax.fill_between(x, 0, 1, where=dark, transform=ax.get_xaxis_transform(), color="0.85", label="eclipse")
    ax.set_xlabel("orbit fraction from the ascending node")
    ax.set_ylabel("array power [W]")
    ax.set_title(title, fontsize=9)
    ax.set_xlim(0, 1)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7, loc="upper center", ncol=2, framealpha=0.9)
    fig.tight_layout()
    save_figure(fig, path)


@app.command()
def beta(
    instance: str = typer.Argument(..., help="scenario YAML"),
    days: float = typer.Option(..., "--days", help="length of the history [day] (> 0)"),
    as_json: bool = typer.Option(False, "--json", help="print one JSON object (docs/json-schema/beta.json)"),
    plot: Optional[str] = typer.Option(None, "--plot", help="write beta over time to FILE (.png, .pdf, .svg, .jpg)"),
) -> None:
    """Beta angle history of every satellite (sgp4 + DE421) with its min, max and period."""
    if not math.isfinite(days) or days <= 0 or days > 3650:
        raise InputError.one("--days", "days", days, "a number of days in (0, 3650]")
    _check_plot_path(plot)
    scenario = load_scenario(instance)
    t_s, names, b, geo = beta_history(scenario, days)
    out = {"step_s": BETA_STEP_S, "days": days, "satellites": {}}
    for k, name in enumerate(names):
        p, pa = beta_period_days(t_s, geo.r_eci_km[k], geo.v_eci_km_s[k], geo.sun_eci_km)
        out["satellites"][name] = {"min_deg": float(np.min(b[k])), "max_deg": float(np.max(b[k])),
                                   "min_abs_deg": float(np.min(np.abs(b[k]))),
                                   "max_abs_deg": float(np.max(np.abs(b[k]))),
                                   "period_days": p, "abs_period_days": pa}
    if plot is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(8, 4))
        for k, name in enumerate(names):
            ax.plot(t_s / 86400.0, b[k], label=name)
        ax.set_xlabel(f"days from {iso_utc(scenario.start_utc)}")
        ax.set_ylabel("beta [deg]")
        ax.axhline(0, color="0.6", lw=0.8)
        ax.legend(fontsize=8)
        fig.tight_layout()
        save_figure(fig, plot)
    if as_json:
        print(dumps(out))
        return
    print(f"beta over {days:g} days from {iso_utc(scenario.start_utc)} (step {BETA_STEP_S:.0f} s)")
    for name, v in out["satellites"].items():
        per = f"{v['period_days']:.1f} d (|beta| {v['abs_period_days']:.1f} d)" if v["period_days"] else "n/a (horizon too short)"
        print(f"{name}: min {v['min_deg']:.2f} deg, max {v['max_deg']:.2f} deg, "
              f"|beta| in [{v['min_abs_deg']:.2f}, {v['max_abs_deg']:.2f}] deg, period {per}")
