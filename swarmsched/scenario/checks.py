"""Checks that relate fields: names that must exist, no duplicates, duty sums,
orbit sanity, non-zero vectors.  Each returns a list of Problems (all of them)."""
from __future__ import annotations

import math
from collections import Counter
from datetime import datetime, timezone

from swarmsched.errors import InputError, Problem
from swarmsched.power.attitude import check_profile
from swarmsched.scenario.orbit_spec import check_elements, check_omm, check_tle
from swarmsched.scenario.schema import Scenario, SpacecraftModel

#: The span of the planetary ephemeris the Sun comes from (JPL DE421 as skyfield-data ships
#: it: 1899-07-29 to 2053-10-09 TDB), a day inside each end for the time-scale offsets.
EPHEMERIS_RANGE_UTC = (datetime(1899, 7, 30, tzinfo=timezone.utc), datetime(2053, 10, 8, tzinfo=timezone.utc))

#: Tolerance on the sum of a timeline's duty cycles [percentage points]: float round-off only.
DUTY_SUM_TOL_PCT = 1e-6


def _duplicates(file, field, items, what):
    counts = Counter(i.name for i in items)
    return [Problem(file, f"{field}[{n}]", n, f"unique {what} names (given {k} times)")
            for n, k in counts.items() if k > 1]


def _nonzero(file, field, vec):
    if math.fsum(v * v for v in vec) == 0.0:
        return [Problem(file, field, vec, "a non-zero vector")]
    return []


#: Cone half-angle options of the cone profiles (seed 000 Sec. V: psi, lambda, phi in [0, 90] deg).
_CONE_OPTIONS = {"psi-cone": "psi_deg", "sci": "psi_deg", "phi-cone": "phi_deg", "ognc": "phi_deg"}


def _attitude_options(file, at, attitude, options, radios) -> list[Problem]:
    """The profile's own option check (names, angles, flags), then cone angles and the tracking axis."""
    p: list[Problem] = []
    try:
        check_profile(attitude, options, where=file)
    except InputError as error:
        field = error.problems[0].field
        field = field if field.startswith("attitude") else f"attitude_options.{field}"
        return [Problem(file, f"{at}.{field}", error.problems[0].value, error.problems[0].expected)]
    key = _CONE_OPTIONS.get(attitude)
    if key is not None and key in options:
        value = options[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 <= value <= 90.0:
            p.append(Problem(file, f"{at}.attitude_options.{key}", value, "a cone half-angle in [0, 90] deg"))
    if "axis" in options:
        axis = options["axis"]
        if axis not in radios or radios[axis].boresight_body is None:
            names = [r for r, radio in radios.items() if radio.boresight_body is not None]
            p.append(Problem(file, f"{at}.attitude_options.axis", axis,
                             f"a radio with a boresight_body ({', '.join(names) or 'none'})"))
    return p


def _station_at(file: str, gs) -> tuple[str, str]:
    """``(file, field)`` of a station: its CSV row when it came from ``ground_stations_file``."""
    return gs.origin if gs.origin is not None else (file, f"ground_stations[{gs.name}]")


def check_model(file: str, m: SpacecraftModel) -> list[Problem]:
    p: list[Problem] = []
    p += _duplicates(file, "components", m.components, "component")
    p += _duplicates(file, "modes", m.modes, "mode")
    p += _duplicates(file, "timelines", m.timelines, "timeline")
    p += _duplicates(file, "radios", m.radios, "radio")
    p += _duplicates(file, "solar_array.panels", m.solar_array.panels, "panel")
    components = {c.name for c in m.components}
    modes = {x.name for x in m.modes}
    radios = {r.name: r for r in m.radios}
    for mode in m.modes:
        for j, c in enumerate(mode.components):
            if c not in components:
                p.append(Problem(file, f"modes[{mode.name}].components[{j}]", c, "a component name of components"))
        dup = [c for c, k in Counter(mode.components).items() if k > 1]
        for c in dup:
            p.append(Problem(file, f"modes[{mode.name}].components", c, "each component listed once"))
    for mode in m.modes:
        p += _attitude_options(file, f"modes[{mode.name}]", mode.attitude, mode.attitude_options, radios)
    for t in m.timelines:
        for j, s in enumerate(t.segments):
            if s.mode not in modes:
                p.append(Problem(file, f"timelines[{t.name}].segments[{j}].mode", s.mode, "a mode name of modes"))
            elif s.attitude is not None or s.attitude_options is not None:
                mode = m.mode_by_name(s.mode)
                p += _attitude_options(file, f"timelines[{t.name}].segments[{j}]", s.attitude or mode.attitude,
                                       s.attitude_options if s.attitude_options is not None else mode.attitude_options,
                                       radios)
        total = math.fsum(s.duty_pct for s in t.segments)
        if abs(total - 100.0) > DUTY_SUM_TOL_PCT:
            p.append(Problem(file, f"timelines[{t.name}].segments", f"duty_pct sum {total:g}", "duty cycles summing to 100 %"))
    for c in m.components:
        if c.radio is not None:
            if c.radio not in radios:
                p.append(Problem(file, f"components[{c.name}].radio", c.radio, "a radio name of radios"))
            elif radios[c.radio].transmitter in components and radios[c.radio].transmitter != c.name:
                p.append(Problem(file, f"components[{c.name}].radio", c.radio,
                                 f"a radio whose transmitter is this component (it is {radios[c.radio].transmitter!r})"))
    for r in m.radios:
        if r.transmitter not in components:
            p.append(Problem(file, f"radios[{r.name}].transmitter", r.transmitter, "a component name of components"))
        if r.boresight_body is not None:
            p += _nonzero(file, f"radios[{r.name}].boresight_body", r.boresight_body)
    for key in ("instrument_axis", "array_normal", "gnss_axis"):
        vec = getattr(m.body_frame, key)
        if vec is not None:
            p += _nonzero(file, f"body_frame.{key}", vec)
    sa = m.solar_array
    for panel in sa.panels:
        at = f"solar_array.panels[{panel.name}]"
        p += _nonzero(file, f"{at}.normal_body", panel.normal_body)
        if (panel.cells is None) == (panel.area_m2 is None):
            p.append(Problem(file, at, "both" if panel.cells else "neither", "exactly one of cells and area_m2"))
        elif panel.cells is not None and sa.cell_peak_power_w is None:
            p.append(Problem(file, "solar_array.cell_peak_power_w", None,
                             f"a cell power > 0 W (panel {panel.name} counts cells)"))
    b = m.battery
    if b.min_soc > b.initial_soc:
        p.append(Problem(file, "battery.min_soc", b.min_soc, f"at most initial_soc ({b.initial_soc})"))
    return p


def _ephemeris_range(file: str, s: Scenario) -> list[Problem]:
    """Start and end of the horizon inside :data:`EPHEMERIS_RANGE_UTC`."""
    lo, hi = EPHEMERIS_RANGE_UTC
    span = f"a time the Sun ephemeris (JPL DE421) covers, {lo:%Y-%m-%d} to {hi:%Y-%m-%d} UTC"
    start = s.start_utc.astimezone(timezone.utc)
    if not lo <= start <= hi:
        return [Problem(file, "start_utc", start.strftime("%Y-%m-%dT%H:%M:%SZ"), span)]
    try:
        end = s.end_utc
    except OverflowError:
        end = datetime.max.replace(tzinfo=timezone.utc)
    if end > hi:
        return [Problem(file, "duration_s", s.duration_s,
                        f"a horizon that ends by {hi:%Y-%m-%d} UTC (the end of JPL DE421; it ends "
                        f"{end:%Y-%m-%d})")]
    return []


def check_scenario(file: str, s: Scenario) -> list[Problem]:
    """Checks within the scenario file (models are checked by the loader)."""
    p: list[Problem] = []
    if s.step_s > s.duration_s:
        p.append(Problem(file, "step_s", s.step_s, f"a step at most duration_s ({s.duration_s:g} s)"))
    p += _ephemeris_range(file, s)
    p += _duplicates(file, "spacecraft", s.spacecraft, "spacecraft")
    p += _duplicates(file, "ground_stations", s.ground_stations, "ground station")
    p += _duplicates(file, "targets", s.targets, "target")
    for sc in s.spacecraft:
        at = f"spacecraft[{sc.name}].orbit"
        o = sc.orbit
        if o.tle_file is not None or o.omm_file is not None:
            continue  # a file the loader could not read: reported by scenario.load.resolve_sources
        given = [k for k in ("tle", "omm", "elements") if getattr(o, k) is not None]
        if len(given) != 1:
            p.append(Problem(file, at, given or "none", "exactly one of tle, omm, elements"))
            continue
        if o.tle is not None:
            p += check_tle(file, f"{at}.tle", o.tle)
        elif o.omm is not None:
            p += check_omm(file, f"{at}.omm", o.omm)
        else:
            p += check_elements(file, f"{at}.elements", o.elements)
    return p


def check_scenario_models(file: str, s: Scenario) -> list[Problem]:
    """Checks between the scenario and its (loaded) models."""
    p: list[Problem] = []
    all_radios = set()
    for sc in s.spacecraft:
        m = sc.model
        names = {r.name for r in m.radios}
        all_radios |= names
        for r in sc.radio_overrides:
            if r not in names:
                p.append(Problem(file, f"spacecraft[{sc.name}].radio_overrides.{r}", r,
                                 f"a radio of model {m.name} ({', '.join(sorted(names)) or 'none'})"))
        soc0 = sc.initial_soc if sc.initial_soc is not None else m.battery.initial_soc
        if soc0 < m.battery.min_soc:
            p.append(Problem(file, f"spacecraft[{sc.name}].initial_soc", soc0,
                             f"at least the model's battery.min_soc ({m.battery.min_soc:g})"))
    for gs in s.ground_stations:
        where, at = _station_at(file, gs)
        for j, r in enumerate(gs.radios):
            if r not in all_radios:
                p.append(Problem(where, f"{at}.radios[{j}]", r,
                                 f"a radio of the spacecraft models ({', '.join(sorted(all_radios)) or 'none'})"))
    p += _link_terms(file, s)
    for gs in s.ground_stations:   # after the station's radios themselves, so a misspelt radio is named first
        where, at = _station_at(file, gs)
        for key in ("fixed_rate_bps", "rx_gain_dbi_by_radio", "system_noise_temperature_k_by_radio"):
            for r in getattr(gs, key):
                if r not in gs.radios:
                    p.append(Problem(where, f"{at}.{key}.{r}", r,
                                     f"a radio listed in this station's radios ({', '.join(gs.radios) or 'none'})"))
    return p


def _link_terms(file: str, s: Scenario) -> list[Problem]:
    """A station receiving a radio needs its fixed rate, or every link-budget term (as the builder does)."""
    p: list[Problem] = []
    seen: set[tuple[str, str]] = set()
    for sc in s.spacecraft:
        for r in sc.model.radios:
            for gs in s.ground_stations:
                if r.name not in gs.radios or r.name in gs.fixed_rate_bps or (gs.name, r.name) in seen:
                    continue
                if set(gs.fixed_rate_bps) - set(gs.radios):
                    continue   # a misspelt fixed-rate key: reported as such below
                terms = {"rf_power_w": r.rf_power_w, "antenna_gain_dbi": r.antenna_gain_dbi,
                         "required_ebn0_db": r.required_ebn0_db, "rx_gain_dbi": gs.rx_gain_for(r.name),
                         "system_noise_temperature_k": gs.noise_temperature_for(r.name)}
                missing = [k for k, v in terms.items() if v is None]
                if missing:
                    seen.add((gs.name, r.name))
                    p.append(Problem(file, f"ground_stations[{gs.name}].fixed_rate_bps.{r.name}", None,
                                     f"a fixed rate, or the link-budget terms ({', '.join(missing)}) "
                                     f"of radio {r.name} (model {sc.model.name}) and this station"))
    return p
