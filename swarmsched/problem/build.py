"""Scenario + geometry + power -> :class:`~swarmsched.problem.problem.ScheduleProblem`.

This is the one place where the YAML world (models, stations, radios) meets the
scheduler's plain arrays.  The mapping, field by field (seed 002 Sec. II-III,
docs/architecture.md Sec. 6):

* ``load_w`` (S, M): each mode's component sum times ``1 + contingency``
  (:func:`swarmsched.power.loads.mode_loads`), the transmitters of the radios it
  keys scaled by their data-rate factor, and *without* the processor when the
  processor is drawn per bit (below).
* ``solar_w`` (S, T, M): :func:`swarmsched.power.generation.mode_power_w`, the
  geometric array output of each mode's attitude profile, its mean over each step and
  (``solar_floor_w``) its lowest value inside the step, with the lowest value over the
  step's sunlit part (``solar_lit_w``) and that part's share of the step (``lit_share``),
  all sampled at 1 s where the work allows (:func:`solar_floor`; the samples at step
  starts where it does not): the optimiser plans a step that holds an eclipse entry or
  exit on the sunlit-part power less the worst the shadowed part can cost
  (:attr:`~swarmsched.problem.problem.ScheduleProblem.edge_loss_w`), so that its plans
  hold at 1 s.
* ``mode_allowed``: all True (collecting modes stay allowed everywhere; they collect
  nothing outside a target zone because ``collect_bps`` is 0 there).
* ``mode_radio`` (S, M, K): the mode holds the radio's transmitter component.
* ``visible`` (S, T, G): the share of each step ``[t_k, t_k + dt)`` inside a refined
  access window (AOS/LOS to 0.05 s from the geometry, above the station's mask),
  not the sample at ``t_k``.
* ``alpha_bpj``, ``max_rate_bps`` (S, T, G, K), only for the radios a station lists
  (a station that lists none receives every radio it can close a link with):
  a fixed rate ``r`` of the station (the RAX paper's way) gives ``alpha = r / P_tx``
  and ``max rate = r`` (seed 002 Sec. IV-C: 9600 bit/s and 115.2 kbit/s at 3.2 W);
  otherwise the link budget (:func:`swarmsched.comms.link.bits_per_joule`) at the
  slant range of each sample, per watt of RF power, turned into bits per joule of the
  transmitter's DC draw: ``alpha = alpha_rf * rf_power_w / P_tx``; the max rate is
  the radio's highest rate.  ``rates_bps[k]``: the radio's rate set plus the fixed
  rates of the stations that take it (the MILP picks one per pass).
* Data-rate factor f_dr (seed 002 Sec. V-B-2): each radio's ``f_dr`` (the model's,
  with the scenario's ``radio_overrides`` already applied at load) or, if given, the
  ``f_dr`` argument, which *replaces* every radio's factor (``--f-dr 2`` on
  ``rax-1day-fdr4`` means 2, not 8).  It scales the rates and the transmitter power
  together (alpha unchanged) and is applied here once; do not call
  ``ScheduleProblem.with_data_rate_factor`` on a built problem unless you mean to
  multiply again.
* Collection: ``collect_bps = data.collection_rate_bps`` times the share of the step
  spent inside a target zone (refined entry/exit); a scenario with no targets
  collects everywhere (in-situ science such as SWARM-EX's FIPEX and Langmuir probe).
* Processing (seed 002 Eq. 15, K_pr): ``processing_j_per_bit =
  (1 + contingency) * processing_power_w / processing_rate_bps``.  A model may also
  list the processor as a component of its processing modes (RAX: ``Processor``
  2.5 W in ``process`` *and* ``data.processing_power_w = 2.5``): the components that
  are on only in processing modes and whose power adds up to ``processing_power_w``
  are that processor, and they are taken out of those modes' loads, so the 2.5 W
  are drawn once, per bit processed.  This choice (per bit rather than per mode)
  makes Eq. 16 come out of the problem with the paper's K_pr = 2.5 W / 11.1 kbit/s.
  A model with no processing stage (``processing_rate_bps = 0``: SWARM-EX, CIRBE):
  collected bits go straight to the downlink buffer (``collect_to_downlink``).
* Collection per mode (``collect_bps`` (S, T, M)): a mode's ``science`` key gives its
  rate, always, in sunlight only or over a target, and its ``value_per_bit``
  (``collect_value``); any other collecting mode measures ``collection_rate_bps`` over
  the targets (everywhere in a scenario without targets), worth nothing on its own.
* Start state: the scenario's ``initial_soc`` fixes the start energy of a cyclic plan
  (``fix_initial_energy``), its ``backlog_raw_bits`` / ``backlog_processed_bits`` fix the
  start buffers (``fix_initial_buffers``); ``onboard_value`` per processed bit left.
* Shannon link (``conic``): assumption, the occupied bandwidth is the radio's highest
  rate (1 bit/s/Hz) times f_dr; ``c`` (SNR = c P / B) from the link budget
  (:func:`swarmsched.comms.link.shannon_snr_per_w`, per watt of DC draw), or for a fixed
  rate ``c = rate / P_tx`` so that the curve passes through the fixed operating point.
* Battery: ``capacity_wh * 3600`` (times ``(1 - degradation_per_year) ** mission_year``
  with ``eol``), floor ``min_soc * capacity``, initial ``soc0 * capacity`` (the
  scenario's ``initial_soc`` override or the model's), charge/discharge efficiencies.
* Buffers: ``data.raw_buffer_bits`` and ``downlink_buffer_bits``, empty at the start
  (seed 002 Sec. III, D_0 = 0) unless the scenario gives a backlog.
* ``eta`` (S, T, G) for the actualized model: the mean link efficiency of a pass from
  its maximum elevation, the measured Vienna figures seed 002 Sec. V-B-4 quotes (ref.
  20): just below 80 % at 10 deg rising nearly linearly to 97 % at 90 deg.  The
  topological model ignores it (``at_fidelity``); exclusivity is added by the solver.
* Set-up energy per pass: the radio's ``setup_energy_j``.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from datetime import datetime, timedelta
from typing import Any

import numpy as np

from swarmsched.comms.link import bits_per_joule, shannon_snr_per_w
from swarmsched.comms.rainfade import (
    RAIN_FADE_MIN_HZ,
    exceedance_percent,
    fade_at,
    rain_fade_curve_db,
)
from swarmsched.constants import EARTH_MU_KM3_S2, J_PER_WH
from swarmsched.errors import NO_VALUE, InputError, Problem
from swarmsched.geometry import compute_geometry
from swarmsched.geometry.precompute import propagation_failures
from swarmsched.power.generation import mode_power_w
from swarmsched.power.loads import mode_loads
from swarmsched.problem.problem import SOLAR_JUMP_SHARE, ScheduleProblem

__all__ = ["BuiltProblem", "BuildOptions", "fine_build", "build", "build_problem", "step_fractions", "pass_efficiency", "solar_floor",
           "processor_components", "LINK_EFFICIENCY_AT_10_DEG", "LINK_EFFICIENCY_AT_90_DEG"]

#: Link efficiency of a pass culminating at 10 deg / 90 deg elevation (seed 002 Sec. V-B-4,
#: quoting Cakaj et al. (ref. 20): "just below 80 %" at 10 deg, 97 % at 90 deg, nearly linear).
LINK_EFFICIENCY_AT_10_DEG = 0.80
LINK_EFFICIENCY_AT_90_DEG = 0.97


@dataclass(frozen=True)
class BuildOptions:
    """The build options a plan's physics depends on, carried from the plan's build to its
    1 s rebuild (:func:`fine_build`): ``f_dr`` every radio's data-rate factor (None: each
    radio's own), ``eol`` end-of-life array and battery, ``link_confidence`` the rain-fade
    margin's probability (None: no margin)."""

    f_dr: float | None = None
    eol: bool = False
    link_confidence: float | None = None


@dataclass
class BuiltProblem:
    """A problem with what the reports need to put it back on the clock.

    Attributes
    ----------
    problem : ScheduleProblem
    scenario : the (possibly horizon/step-overridden) Scenario it came from
    geometry : Geometry
    times_utc : list of aware datetimes, the start of every step
    f_dr : dict radio -> data-rate factor applied
    windows : list of AccessWindow (geometry.windows)
    k_pr_j_per_bit : (S,) processing energy per bit [J/bit]
    p_op_w : (S,) load of the nominal mode (lowest-load mode keying no radio) [W]
    build_seconds : wall time of the build (geometry included) [s]
    eol : whether the array and battery are at end of life (the ``eol`` build option)
    f_dr_override : the ``f_dr`` build option (None: each radio's own factor)
    link_margin : with ``link_confidence``: ``{confidence, fades: [{station, radio,
        frequency_hz, exceedance_percent, fade_db_at_mask, fade_db_at_zenith}], fade_db
        (S, T, G, K)}``
    """

    problem: ScheduleProblem
    scenario: Any
    geometry: Any
    times_utc: list
    f_dr: dict
    k_pr_j_per_bit: np.ndarray
    p_op_w: np.ndarray
    nominal_mode: list
    build_seconds: float = 0.0
    notes: list = field(default_factory=list)
    eol: bool = False
    f_dr_override: float | None = None
    link_margin: dict | None = None

    @property
    def windows(self):
        return self.geometry.windows

    @property
    def options(self) -> BuildOptions:
        """The options it was built with (what :func:`fine_build` rebuilds it with)."""
        return BuildOptions(f_dr=self.f_dr_override, eol=self.eol,
                            link_confidence=None if self.link_margin is None else self.link_margin["confidence"])


# ----------------------------------------------------------------------------- pure helpers
def step_fractions(t_s: np.ndarray, step_s: float, intervals) -> np.ndarray:
    """Share of each step ``[t_k, t_k + step_s)`` covered by the union of ``intervals``.

    Parameters
    ----------
    t_s : (T,) step starts [s]
    step_s : step length [s]
    intervals : iterable of (start_s, end_s), disjoint (access windows of one pair are)

    Returns
    -------
    (T,) fractions in [0, 1]
    """
    t_s = np.asarray(t_s, float)
    out = np.zeros(t_s.size)
    for a, b in intervals:
        if not b > a:
            continue
        k0 = max(int(np.floor(a / step_s)) - 1, 0)
        k1 = min(int(np.ceil(b / step_s)) + 1, t_s.size)
        if k1 <= k0:
            continue
        lo = t_s[k0:k1]
        out[k0:k1] += np.clip(np.minimum(b, lo + step_s) - np.maximum(a, lo), 0.0, None) / step_s
    return np.clip(out, 0.0, 1.0)


def pass_efficiency(max_elevation_deg) -> np.ndarray:
    """Mean link efficiency of a pass from its culmination (seed 002 Sec. V-B-4), in [0.80, 0.97]."""
    e = np.asarray(max_elevation_deg, float)
    f = LINK_EFFICIENCY_AT_10_DEG + (LINK_EFFICIENCY_AT_90_DEG - LINK_EFFICIENCY_AT_10_DEG) * (e - 10.0) / 80.0
    return np.clip(f, LINK_EFFICIENCY_AT_10_DEG, LINK_EFFICIENCY_AT_90_DEG)


def processor_components(model) -> list[str]:
    """Components that are the processor of ``data.processing_power_w`` (see module docstring).

    Those on in at least one processing mode and in no other mode, if their powers add up
    to ``processing_power_w`` (1e-6 W); else none (the processing power is then an extra draw).
    """
    p_pr = float(model.data.processing_power_w)
    if p_pr <= 0 or float(model.data.processing_rate_bps) <= 0:
        return []
    in_proc, in_other = set(), set()
    for m in model.modes:
        (in_proc if m.processes else in_other).update(m.components)
    only = [c.name for c in model.components if c.name in in_proc and c.name not in in_other]
    total = sum(model.component_by_name(c).power_w for c in only)
    return only if only and abs(total - p_pr) <= 1e-6 else []


def _secs(when: datetime, start: datetime) -> float:
    return (when - start).total_seconds()


# ----------------------------------------------------------------------------- the builder
def _with_horizon(scenario, horizon_s, step_s):
    upd = {}
    if horizon_s is not None:
        upd["duration_s"] = float(horizon_s)
    if step_s is not None:
        upd["step_s"] = float(step_s)
    if not upd:
        return scenario
    dur = upd.get("duration_s", float(scenario.duration_s))
    stp = upd.get("step_s", float(scenario.step_s))
    if not dur > 0:
        raise InputError.one("--horizon", "horizon", horizon_s, "a duration > 0")
    if not (0 < stp <= dur):
        raise InputError.one("--step", "step", step_s, f"seconds in (0, horizon = {dur:g} s]")
    return scenario.model_copy(update=upd)


def _visibility(geometry, sats, stations) -> tuple[np.ndarray, np.ndarray]:
    """``(visible, eta)`` (S, T, G): the share of each step in view from the refined
    windows, and the link efficiency of each pass (:func:`pass_efficiency`)."""
    grid = geometry.grid
    S, T, G, dt = len(sats), grid.n_steps, len(stations), float(grid.step_s)
    sat_index = {sc.name: s for s, sc in enumerate(sats)}
    st_index = {st.name: g for g, st in enumerate(stations)}
    start = grid.start_utc
    visible = np.zeros((S, T, G))
    eta = np.ones((S, T, G))
    for w in geometry.windows:
        s, g = sat_index[w.satellite], st_index[w.station]
        fr = step_fractions(grid.t_s, dt, [(_secs(w.aos_utc, start), _secs(w.los_utc, start))])
        visible[s, :, g] = np.clip(visible[s, :, g] + fr, 0.0, 1.0)
        eta[s, fr > 0, g] = pass_efficiency(w.max_elevation_deg)
    return visible, eta


def _rain_fades(sats, stations, geometry, radio_names, confidence) -> dict | None:
    """``{confidence, fades: [records], fade_db (S, T, G, K)}``: the rain fade each
    link-budget link holds as a margin to close with ``confidence``
    (:mod:`swarmsched.comms.rainfade`); None without a confidence."""
    S, T, G, K = len(sats), geometry.grid.n_steps, len(stations), len(radio_names)
    fade = np.zeros((S, T, G, K))
    records = []
    if confidence is None:
        return None
    curves = {}
    for s, sc in enumerate(sats):
        for r in sc.model.radios:
            if r.frequency_hz is None or r.frequency_hz < RAIN_FADE_MIN_HZ:
                continue
            k = radio_names.index(r.name)
            for g, st in enumerate(stations):
                if (st.radios and r.name not in st.radios) or r.name in st.fixed_rate_bps:
                    continue
                key = (g, float(r.frequency_hz))
                if key not in curves:
                    curves[key] = rain_fade_curve_db(st.lat_deg, st.lon_deg, st.altitude_m, r.frequency_hz, confidence)
                    records.append({"station": st.name, "radio": r.name, "frequency_hz": float(r.frequency_hz),
                                    "exceedance_percent": exceedance_percent(confidence),
                                    "fade_db_at_mask": float(fade_at(curves[key], st.min_elevation_deg)),
                                    "fade_db_at_zenith": float(fade_at(curves[key], 90.0))})
                fade[s, :, g, k] = fade_at(curves[key], geometry.elevation_deg[s, :, g])
    return {"confidence": float(confidence), "fades": records, "fade_db": fade}


def _links(sats, stations, geometry, radio_names, f_used, tx_power_w, rf_w, file, fade_db=None):
    """``(alpha, max_rate, snr_c, bandwidth, rate_sets)``: bits per joule of transmitter DC
    draw and the rate cap (S, T, G, K) of every radio-station pair (a fixed rate, or the
    link budget), the Shannon ``c`` [Hz/W] (S, T, G, K) and bandwidth (S, K) of the conic
    method, and each radio's set of rates [bit/s]."""
    S, T, G, K = len(sats), geometry.grid.n_steps, len(stations), len(radio_names)
    alpha = np.zeros((S, T, G, K))
    max_rate = np.zeros((S, T, G, K))
    snr_c = np.zeros((S, T, G, K))      # Shannon c [Hz/W of DC draw] for the conic method
    bandwidth = np.zeros((S, K))
    rate_sets: list[set] = [set() for _ in range(K)]
    for s, sc in enumerate(sats):
        model = sc.model
        for r in model.radios:
            k = radio_names.index(r.name)
            f = f_used[r.name]
            rate_sets[k].update(x * f for x in r.rates_bps)
            # assumption (conic method): occupied bandwidth = the radio's highest rate,
            # 1 bit/s/Hz, scaled with f_dr like the rate
            bandwidth[s, k] = r.max_rate_bps * f
            for g, st in enumerate(stations):
                listed = r.name in st.radios
                if st.radios and not listed:
                    continue
                if r.name in st.fixed_rate_bps:
                    rate = st.fixed_rate_bps[r.name] * f
                    if tx_power_w[s, k] > 0:
                        alpha[s, :, g, k] = rate / tx_power_w[s, k]
                    max_rate[s, :, g, k] = rate
                    rate_sets[k].add(rate)
                    # Shannon curve B log2(1 + c P / B) through the fixed operating point
                    # (P_tx, rate) with B = rate: c = rate / P_tx = alpha
                    snr_c[s, :, g, k] = alpha[s, :, g, k] * bandwidth[s, k] / rate if rate > 0 else 0.0
                    continue
                terms = dict(rf_power_w=r.rf_power_w, antenna_gain_dbi=r.antenna_gain_dbi,
                             required_ebn0_db=r.required_ebn0_db)
                gr, tn = st.rx_gain_for(r.name), st.noise_temperature_for(r.name)
                missing = [k_ for k_, v in terms.items() if v is None]
                missing += [k_ for k_, v in (("rx_gain_dbi", gr), ("system_noise_temperature_k", tn)) if v is None]
                if missing:
                    if listed:
                        raise InputError.one(file, f"ground_stations[{st.name}].fixed_rate_bps.{r.name}", None,
                                             f"a fixed rate, or the link-budget terms ({', '.join(missing)}) "
                                             f"of radio {r.name} and station {st.name}")
                    continue
                rain = 0.0 if fade_db is None else fade_db[s, :, g, k]
                a_rf = bits_per_joule(geometry.range_km[s, :, g], r.frequency_hz,
                                      tx_gain_dbi=r.antenna_gain_dbi, rx_gain_dbi=gr,
                                      line_loss_db=r.line_loss_db or 0.0, other_losses_db=rain,
                                      system_noise_temperature_k=tn, required_ebn0_db=r.required_ebn0_db)
                if tx_power_w[s, k] > 0:
                    # per joule of the transmitter's DC draw: alpha * P_tx = alpha_rf * P_rf
                    alpha[s, :, g, k] = a_rf * rf_w[s, k] / tx_power_w[s, k]
                    c_rf = shannon_snr_per_w(geometry.range_km[s, :, g], r.frequency_hz,
                                             tx_gain_dbi=r.antenna_gain_dbi, rx_gain_dbi=gr,
                                             line_loss_db=r.line_loss_db or 0.0, other_losses_db=rain,
                                             system_noise_temperature_k=tn)
                    snr_c[s, :, g, k] = c_rf * rf_w[s, k] / tx_power_w[s, k]
                max_rate[s, :, g, k] = r.max_rate_bps * f
    return alpha, max_rate, snr_c, bandwidth, rate_sets


def _zone_fractions(scenario, geometry, sats) -> np.ndarray:
    """(S, T) share of each step inside a target zone (refined entries and exits); all
    steps where the scenario has no targets."""
    grid = geometry.grid
    S, T, dt, start = len(sats), grid.n_steps, float(grid.step_s), grid.start_utc
    sat_index = {sc.name: s for s, sc in enumerate(sats)}
    if scenario.targets:
        zone = np.zeros((S, T))
        spans: dict[int, list] = {}
        for tp in geometry.target_passes:
            spans.setdefault(sat_index[tp.satellite], []).append(
                (_secs(tp.entry_utc, start), _secs(tp.exit_utc, start)))
        for s, iv in spans.items():
            iv = _union(iv)
            zone[s] = step_fractions(grid.t_s, dt, iv)
    else:
        zone = np.ones((S, T))
    return zone


def _mode_names(sats, file) -> list[str]:
    """The one mode list every spacecraft of a scenario shares (a problem has one M)."""
    mode_names = [m.name for m in sats[0].model.modes]
    for sc in sats[1:]:
        names = [m.name for m in sc.model.modes]
        if names != mode_names:
            raise InputError.one(file, f"spacecraft[{sc.name}].model", sc.model_path,
                                 f"a model with the same modes as {sats[0].name} ({', '.join(mode_names)}): "
                                 "one ScheduleProblem has one mode list")
    return mode_names


def _radio_names(sats) -> list[str]:
    """Every radio of the fleet, in order of first appearance (a problem has one K)."""
    radio_names: list[str] = []
    for sc in sats:
        for r in sc.model.radios:
            if r.name not in radio_names:
                radio_names.append(r.name)
    return radio_names


@dataclass(frozen=True)
class _Loads:
    """The mode family: loads without the per-bit processor, and what each mode does."""

    load_w: np.ndarray            # (S, M) [W], the processor of processing modes taken out
    mode_collects: np.ndarray     # (S, M) bool
    mode_processes: np.ndarray    # (S, M) bool
    processor: list               # per s: the processor components (drawn per bit)
    processor_w: np.ndarray       # (S,) their power, contingency included [W]


def _mode_loads(sats, M: int) -> _Loads:
    S = len(sats)
    load_w = np.zeros((S, M))
    collects = np.zeros((S, M), bool)
    processes = np.zeros((S, M), bool)
    parts, parts_w = [], np.zeros(S)
    for s, sc in enumerate(sats):
        model = sc.model
        loads = mode_loads(model, file=str(model.path or model.name))
        cont = float(model.contingency or 0.0)
        proc_parts = processor_components(model)
        parts.append(proc_parts)
        parts_w[s] = sum(model.component_by_name(c).power_w for c in proc_parts) * (1.0 + cont)
        for m, mode in enumerate(model.modes):
            load_w[s, m] = loads[mode.name].load_w
            collects[s, m] = bool(mode.collects)
            processes[s, m] = bool(mode.processes)
            if mode.processes and proc_parts:
                load_w[s, m] -= parts_w[s]
    return _Loads(load_w, collects, processes, parts, parts_w)


@dataclass(frozen=True)
class _Radios:
    """The radio family, with each radio's data-rate factor applied once."""

    mode_radio: np.ndarray        # (S, M, K) bool: the mode holds the radio's transmitter
    tx_power_w: np.ndarray        # (S, K) transmitter DC draw [W], times f_dr
    rf_w: np.ndarray              # (S, K) RF output [W], times f_dr
    setup_energy_j: np.ndarray    # (S, K) [J]
    setup_time_s: np.ndarray      # (S, K) [s]
    min_pass_s: np.ndarray        # (S, K) [s]
    keying_extra_w: np.ndarray    # (S, M) what f_dr adds to the loads of the keying modes [W]
    f_used: dict                  # radio -> data-rate factor applied


def _radios(sats, M: int, radio_names: list[str], f_dr: float | None) -> _Radios:
    S, K = len(sats), len(radio_names)
    mode_radio = np.zeros((S, M, K), bool)
    tx_w, rf_w = np.zeros((S, K)), np.zeros((S, K))
    setup_j, setup_s, min_pass = np.zeros((S, K)), np.zeros((S, K)), np.zeros((S, K))
    extra_w = np.zeros((S, M))
    f_used: dict[str, float] = {}
    for s, sc in enumerate(sats):
        model = sc.model
        cont = float(model.contingency or 0.0)
        for r in model.radios:
            k = radio_names.index(r.name)
            f = float(f_dr) if f_dr is not None else float(r.f_dr)
            f_used[r.name] = f
            p_tx = model.component_by_name(r.transmitter).power_w * (1.0 + cont)
            tx_w[s, k] = p_tx * f
            rf_w[s, k] = (r.rf_power_w or 0.0) * f
            setup_j[s, k], setup_s[s, k], min_pass[s, k] = r.setup_energy_j, r.setup_time_s, r.min_pass_s
            for m, mode in enumerate(model.modes):
                if r.transmitter in mode.components:
                    mode_radio[s, m, k] = True
                    extra_w[s, m] += p_tx * (f - 1.0)
    return _Radios(mode_radio, tx_w, rf_w, setup_j, setup_s, min_pass, extra_w, f_used)


@dataclass(frozen=True)
class _DataSystem:
    """The data family: processing per bit (seed 002 Eq. 15), buffers and backlogs."""

    processing_bps: np.ndarray    # (S,) [bit/s], 0 without a processing stage
    j_per_bit: np.ndarray         # (S,) K_pr [J/bit]
    collect_rate_bps: np.ndarray  # (S,) data.collection_rate_bps
    direct: np.ndarray            # (S,) bool: no processing stage, collected bits go to the downlink buffer
    raw_capacity_bits: np.ndarray
    downlink_capacity_bits: np.ndarray
    raw_initial_bits: np.ndarray
    downlink_initial_bits: np.ndarray
    fixed_buffers: np.ndarray     # (S,) bool: the scenario gives a backlog


def _data_system(sats) -> _DataSystem:
    S = len(sats)
    proc_bps, kpr, direct = np.zeros(S), np.zeros(S), np.zeros(S, bool)
    for s, sc in enumerate(sats):
        d, cont = sc.model.data, float(sc.model.contingency or 0.0)
        if d.processing_rate_bps > 0:
            proc_bps[s] = d.processing_rate_bps
            kpr[s] = (1.0 + cont) * d.processing_power_w / d.processing_rate_bps
        else:
            direct[s] = True
    return _DataSystem(
        processing_bps=proc_bps, j_per_bit=kpr, direct=direct,
        collect_rate_bps=np.array([float(sc.model.data.collection_rate_bps) for sc in sats]),
        raw_capacity_bits=np.array([float(sc.model.data.raw_buffer_bits) for sc in sats]),
        downlink_capacity_bits=np.array([float(sc.model.data.downlink_buffer_bits) for sc in sats]),
        raw_initial_bits=np.array([float(sc.backlog_raw_bits or 0.0) for sc in sats]),
        downlink_initial_bits=np.array([float(sc.backlog_processed_bits or 0.0) for sc in sats]),
        fixed_buffers=np.array([sc.backlog_raw_bits is not None or sc.backlog_processed_bits is not None
                                for sc in sats]))


def _batteries(sats, eol: bool) -> dict:
    """The battery family as ScheduleProblem fields: capacity (degraded with ``eol``),
    floor, start energy [J], efficiencies, and whether the start energy is fixed."""
    S = len(sats)
    cap_j, lo_j, e0_j, eta_c, eta_d = (np.zeros(S) for _ in range(5))
    for s, sc in enumerate(sats):
        b = sc.model.battery
        years = float(sc.mission_year or 0.0) if eol else 0.0
        cap = b.capacity_wh * J_PER_WH * (1.0 - b.degradation_per_year) ** years
        cap_j[s], lo_j[s], e0_j[s] = cap, b.min_soc * cap, sc.soc0 * cap
        eta_c[s], eta_d[s] = b.charge_efficiency, b.discharge_efficiency
    return dict(battery_capacity_j=cap_j, battery_min_j=lo_j, battery_initial_j=e0_j,
                charge_efficiency=eta_c, discharge_efficiency=eta_d,
                fix_initial_energy=np.array([sc.initial_soc is not None for sc in sats]))


def _orbit_period_s(geometry) -> float:
    """Osculating period at the first sample (vis-viva), median over the fleet [s]: the
    orbit clock of the rolling horizon."""
    r0 = np.linalg.norm(geometry.r_eci_km[:, 0], axis=-1)
    v0 = np.linalg.norm(geometry.v_eci_km_s[:, 0], axis=-1)
    sma_km = 1.0 / (2.0 / r0 - v0 ** 2 / EARTH_MU_KM3_S2)
    return float(np.median(2 * np.pi * np.sqrt(sma_km ** 3 / EARTH_MU_KM3_S2)))


def _nominal_modes(load_w, mode_radio, mode_names) -> tuple[list, np.ndarray]:
    """Per satellite the nominal mode and its load [W]: the lowest-load mode that keys no
    radio (seed 002's P_op); the lowest-load mode when every mode keys one."""
    S, M = load_w.shape
    nominal, p_op = [], np.zeros(S)
    for s in range(S):
        cand = [m for m in range(M) if not mode_radio[s, m].any()] or list(range(M))
        m = min(cand, key=lambda j: (load_w[s, j], j))
        nominal.append(mode_names[m])
        p_op[s] = load_w[s, m]
    return nominal, p_op


def _truncated(scenario, file: str):
    """The scenario cut to the last step before the first failed sample of any satellite, and its note."""
    failures = propagation_failures(scenario)
    if not failures:
        return scenario, []
    first = min(failures, key=lambda f: f.t_s)
    step = float(scenario.step_s)
    steps = math.ceil(first.t_s / step - 1e-9) - 1
    if steps < 1:
        raise InputError(Problem(
            file, f"spacecraft[{first.satellite}].orbit", NO_VALUE,
            f"{first.satellite} cannot be propagated from {first.utc} ({first.reason}): no good step to plan on"))
    note = (f"horizon truncated to {steps * step:g} s (of {float(scenario.duration_s):g} s): {first.satellite} "
            f"cannot be propagated from {first.utc} ({first.reason})")
    return scenario.model_copy(update={"duration_s": steps * step}), [note]


def build(scenario, geometry=None, *, fidelity: str = "topological", horizon_s: float | None = None,
          step_s: float | None = None, f_dr: float | None = None, eol: bool = False,
          progress: bool = False, link_confidence: float | None = None,
          truncate_at_decay: bool = False) -> BuiltProblem:
    """Build the :class:`ScheduleProblem` of a loaded scenario (see the module docstring).

    Parameters
    ----------
    scenario : Scenario (``swarmsched.scenario.load_scenario``)
    geometry : Geometry, optional; computed when None (must match the horizon and step)
    fidelity : recorded only; the fidelity is applied by ``solve`` / ``simulate``
    horizon_s, step_s : override the scenario's ``duration_s`` / ``step_s`` [s]
    f_dr : replaces every radio's data-rate factor (> 0)
    eol : end-of-life array and battery at the entries' ``mission_year``
    link_confidence : X/Ka-band links close with this probability (ITU-R P.618 rain fade
        held as a loss, :mod:`swarmsched.comms.rainfade`); None: no rain margin
    truncate_at_decay : plan to the last step sgp4 carries every satellite (in ``notes``), not refuse
    """
    t0 = time.perf_counter()
    if f_dr is not None and not (np.isfinite(f_dr) and f_dr > 0):
        raise InputError.one("--f-dr", "data-rate factor", f_dr, "a factor > 0")
    scenario = _with_horizon(scenario, horizon_s, step_s)
    file = str(scenario.path or scenario.name)
    scenario, truncation = _truncated(scenario, file) if truncate_at_decay and geometry is None else (scenario, [])
    if geometry is None:
        geometry = compute_geometry(scenario, progress=progress)
    grid = geometry.grid
    sats, stations = list(scenario.spacecraft), list(scenario.ground_stations)
    mode_names, radio_names = _mode_names(sats, file), _radio_names(sats)
    M = len(mode_names)

    solar = mode_power_w(scenario, geometry, eol=eol)
    solar_floor_w, solar_w, solar_lit_w, lit_share = solar_floor(scenario, np.stack([solar[sc.name] for sc in sats]),
                                                                 eol=eol)
    loads = _mode_loads(sats, M)
    radios = _radios(sats, M, radio_names, f_dr)
    data = _data_system(sats)
    load_w = loads.load_w + radios.keying_extra_w
    if np.any(load_w < -1e-9):
        raise InputError.one(file, "modes", "negative load", "mode loads >= 0 after the data-rate factor")
    notes = truncation + [f"{sc.name}: {', '.join(loads.processor[s])} ({loads.processor_w[s]:g} W) drawn per bit processed "
             f"(K_pr = {data.j_per_bit[s]:.6g} J/bit), not in the processing modes' loads"
             for s, sc in enumerate(sats) if loads.processor[s]]

    visible, eta = _visibility(geometry, sats, stations)
    fades = _rain_fades(sats, stations, geometry, radio_names, link_confidence)
    alpha, max_rate, snr_c, bandwidth, rate_sets = _links(sats, stations, geometry, radio_names, radios.f_used,
                                                          radios.tx_power_w, radios.rf_w, file,
                                                          None if fades is None else fades["fade_db"])
    zone = _zone_fractions(scenario, geometry, sats)
    collect_bps = _science_bps(sats, loads.mode_collects, data.collect_rate_bps, zone, geometry.sunlit_fraction,
                               grid.n_steps)
    collect_value = np.array([[m.science.value_per_bit if getattr(m, "science", None) is not None else 0.0
                               for m in sc.model.modes] for sc in sats])
    problem = ScheduleProblem(
        step_s=float(grid.step_s), solar_w=solar_w, load_w=load_w,
        mode_allowed=np.ones((len(sats), grid.n_steps, M), bool),
        mode_radio=radios.mode_radio, visible=visible, alpha_bpj=alpha, max_rate_bps=max_rate,
        tx_power_w=radios.tx_power_w, **_batteries(sats, eol),
        rates_bps=[sorted(rs) for rs in rate_sets], setup_energy_j=radios.setup_energy_j, eta=eta,
        collect_bps=collect_bps, collect_value=collect_value, mode_collects=loads.mode_collects,
        # no processing stage (in-situ science, or collected data that pass straight through):
        # collected bits go to the downlink buffer, processing is off
        mode_processes=loads.mode_processes & ~data.direct[:, None],
        processing_bps=data.processing_bps, processing_j_per_bit=data.j_per_bit,
        raw_capacity_bits=data.raw_capacity_bits, downlink_capacity_bits=data.downlink_capacity_bits,
        raw_initial_bits=data.raw_initial_bits, downlink_initial_bits=data.downlink_initial_bits,
        collect_to_downlink=data.direct, fix_initial_buffers=data.fixed_buffers,
        onboard_value=np.array([sc.onboard_value for sc in sats]), setup_time_s=radios.setup_time_s,
        min_pass_s=radios.min_pass_s, orbit_period_s=_orbit_period_s(geometry), solar_floor_w=solar_floor_w,
        solar_lit_w=solar_lit_w, lit_share=lit_share,
        shannon_bandwidth_hz=bandwidth, shannon_snr_per_w=snr_c,
        satellite_names=[sc.name for sc in sats], mode_names=mode_names,
        station_names=[st.name for st in stations], radio_names=radio_names, start_utc=grid.start_utc,
    )
    nominal, p_op = _nominal_modes(load_w, radios.mode_radio, mode_names)
    times = [grid.start_utc + timedelta(seconds=float(t)) for t in grid.t_s]
    return BuiltProblem(problem=problem, scenario=scenario, geometry=geometry, times_utc=times,
                        f_dr=radios.f_used, k_pr_j_per_bit=data.j_per_bit, p_op_w=p_op, nominal_mode=nominal,
                        build_seconds=time.perf_counter() - t0, notes=notes, eol=bool(eol),
                        f_dr_override=None if f_dr is None else float(f_dr), link_margin=fades)


def _science_bps(sats, mode_collects, collect_rate, zone, sunlit, T):
    """(S, T, M) [bit/s]: what each mode measures per step.  A mode's ``science`` key gives
    its own rate, always, in sunlight only (the step's sunlit fraction), or over a target
    (the step's share in a zone); any other collecting mode measures the data system's
    ``collection_rate_bps`` over targets (everywhere in a scenario without targets)."""
    S, M = mode_collects.shape
    out = np.zeros((S, T, M))
    for s, sc in enumerate(sats):
        for m, mode in enumerate(sc.model.modes):
            sci = getattr(mode, "science", None)
            if sci is None:
                out[s, :, m] = collect_rate[s] * zone[s] * mode_collects[s, m]
                continue
            share = {"always": np.ones(T), "dayside": sunlit[s, :T], "target": zone[s]}[sci.when]
            out[s, :, m] = sci.rate_bps * share
    return out


#: Most satellite-samples the within-step solar floor may cost: 14 days of one satellite at
#: 1 s.  Longer runs sample each step more coarsely (the sub-step is the smallest divisor
#: of the step that fits).
SOLAR_FLOOR_SAMPLES = 14 * 86400


def solar_sub_step_s(step_s: float, n_steps: int, n_sat: int) -> float:
    """Sub-step [s] at which :func:`solar_floor` samples each step: 1 s where
    :data:`SOLAR_FLOOR_SAMPLES` allows, else the smallest whole-second divisor of the step
    that fits (the step itself when none does or the step is not a whole second)."""
    whole = int(round(step_s))
    if whole < 2 or abs(step_s - whole) > 1e-9:
        return float(step_s)
    for h in range(1, whole):
        if whole % h == 0 and n_steps * (whole // h) * n_sat <= SOLAR_FLOOR_SAMPLES:
            return float(h)
    return float(step_s)


def solar_floor(scenario, solar_w: np.ndarray, *, eol: bool = False) -> tuple[np.ndarray, ...]:
    """``(floor, mean, lit, lit_share)``: the lowest and the mean array power of each mode
    inside each step (S, T, M) [W], the lowest power of each mode over the step's sunlit
    part (S, T, M) [W] and that part's share of the step (S, T) [fraction].

    The sunlit part of a step is its sub-steps at which every mode's power is at least
    :data:`~swarmsched.problem.problem.SOLAR_JUMP_SHARE` of that mode's highest power in
    the step (all of a step without a jump; the seconds outside the penumbra and the
    shadow at an eclipse entry or exit).

    The array output per mode (:func:`swarmsched.power.generation.mode_power_w`) on a grid
    of :func:`solar_sub_step_s` (1 s where the work allows), its minimum over the sub-steps
    of each step ``[t_k, t_k + step_s)``.  A plan that counts on this power at every second
    of a step holds at 1 s wherever the sub-step is 1 s (eclipse entries and exits inside
    a step, attitude changes).  ``solar_w`` (the samples at step starts) where the sub-step
    is the step.
    """
    S, T, M = solar_w.shape
    dt = float(scenario.step_s)
    h = solar_sub_step_s(dt, T, S)
    coarse = (solar_w.copy(), solar_w.copy(), solar_w.copy(), np.ones((S, T)))
    if h >= dt:
        return coarse
    n = int(round(dt / h))
    fine = scenario.model_copy(update={"step_s": h})
    try:
        geometry = compute_geometry(fine, progress=False)
    except InputError:        # the sub-sampled geometry is over the work limits: the samples
        return coarse
    power = mode_power_w(fine, geometry, eol=eol)
    low, mean, lit = np.empty_like(solar_w), np.empty_like(solar_w), np.empty_like(solar_w)
    share = np.empty((S, T))
    for s, sc in enumerate(scenario.spacecraft):
        p = power[sc.name][:T * n]
        if p.shape[0] < T * n:
            p = np.concatenate([p, np.repeat(p[-1:], T * n - p.shape[0], axis=0)])
        p = p.reshape(T, n, M)
        low[s] = p.min(axis=1)
        mean[s] = p.mean(axis=1)
        sun = (p >= SOLAR_JUMP_SHARE * p.max(axis=1, keepdims=True)).all(axis=2)       # (T, n)
        share[s] = sun.mean(axis=1)
        lit[s] = np.where(sun.any(axis=1)[:, None], np.where(sun[..., None], p, np.inf).min(axis=1), low[s])
    return low, mean, lit, share


def _union(intervals):
    iv = sorted(intervals)
    out = []
    for a, b in iv:
        if out and a <= out[-1][1]:
            out[-1] = (out[-1][0], max(out[-1][1], b))
        else:
            out.append((a, b))
    return out


def fine_build(scenario, satellite: int, options: BuildOptions, *, horizon_s: float,
               step_s: float = 1.0) -> BuiltProblem:
    """Satellite ``satellite`` of ``scenario`` alone, built on a ``step_s`` grid (1 s) over
    ``horizon_s`` with the plan's build ``options``: the one 1 s problem of both 1 s judges
    (the fine replay, :mod:`swarmsched.judge.fine`, and ``swarmsched check``,
    :mod:`swarmsched.judge.check`), so the two see the same access, power and link caps.

    Raises InputError where the 1 s geometry is above the work or memory limit."""
    one = scenario.model_copy(update={"spacecraft": [scenario.spacecraft[satellite]]})
    return build(one, horizon_s=horizon_s, step_s=step_s, f_dr=options.f_dr, eol=options.eol,
                 link_confidence=options.link_confidence)


def build_problem(scenario, geometry=None, *, fidelity: str = "topological", horizon_s: float | None = None,
                  step_s: float | None = None, f_dr: float | None = None, eol: bool = False) -> ScheduleProblem:
    """The :class:`ScheduleProblem` of a scenario (:func:`build` without the extras)."""
    return build(scenario, geometry, fidelity=fidelity, horizon_s=horizon_s, step_s=step_s, f_dr=f_dr,
                 eol=eol).problem
