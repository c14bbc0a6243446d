"""Fidelity levels of seed 002 Sec. III as transformations of a `ScheduleProblem`.

* ``topological`` (Sec. III-B): the problem as built (real geometry), link
  efficiency 1, no station exclusivity.
* ``actualized`` (Sec. III-C): plus the link efficiency ``eta`` and exclusivity
  (a station serves one satellite at a time) - exclusivity is a constraint of the
  program and a check of the simulator, not a change of arrays.
* ``maximum`` (Sec. III-A and V-A): always in view, average power, ideal battery:
  visibility 1, solar power per mode replaced by its time mean, alpha per
  (station, radio) by its mean over in-view samples, efficiencies 1, battery floor 0
  and capacity large enough never to bind, unlimited data on board (the raw buffer is
  fixed at its start: a cyclic plan need not refill it).  Its LP optimum
  with perpetuity is the Eq. 16 bound (`swarmsched.problem.bound`).
"""
from __future__ import annotations

import copy

import numpy as np

from swarmsched.problem.problem import ScheduleProblem

__all__ = ["FIDELITIES", "at_fidelity", "maximum_model", "is_exclusive"]

FIDELITIES = ("maximum", "topological", "actualized")


def is_exclusive(fidelity: str) -> bool:
    return fidelity == "actualized"


def maximum_model(problem: ScheduleProblem) -> ScheduleProblem:
    """The maximum-model problem (see module docstring)."""
    p = problem
    S, T = p.n_sat, p.n_steps
    vis = p.visible > 0
    # alpha: the mean over in-view samples (constant path length, Sec. III-A)
    n_in = vis.sum(axis=1)[..., None]  # (S, G, 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        alpha_mean = np.where(n_in > 0, (p.alpha_bpj * vis[..., None]).sum(axis=1) / np.maximum(n_in, 1), 0.0)
        rate_mean = np.where(n_in > 0, (p.max_rate_bps * vis[..., None]).sum(axis=1) / np.maximum(n_in, 1), 0.0)
    solar_mean = p.solar_w.mean(axis=1, keepdims=True)
    allowed_any = p.mode_allowed.any(axis=1, keepdims=True)
    horizon_j = (np.abs(p.solar_w).max() + np.abs(p.load_stm_w).max() + 1.0) * p.horizon_s
    big_j = np.full(S, 4.0 * horizon_j)
    # "unlimited data on board": as much raw data as processing can ever take; without a
    # processing stage, as much processed data as the fastest link can ever carry
    big_bits = np.maximum(p.processing_bps * p.horizon_s, 1.0) * 2.0
    link_bits = np.maximum(p.max_rate_bps.max(axis=(1, 2, 3)) * p.horizon_s, 1.0) * 2.0
    no_stage = p.collect_to_downlink | (p.processing_bps <= 0)
    return p.copy(
        solar_w=np.repeat(solar_mean, T, axis=1),
        solar_floor_w=None,
        load_w=np.repeat(p.load_stm_w.mean(axis=1, keepdims=True), T, axis=1),
        mode_allowed=np.repeat(allowed_any, T, axis=1),
        visible=np.ones_like(p.visible),
        alpha_bpj=np.repeat(alpha_mean[:, None], T, axis=1),
        max_rate_bps=np.repeat(rate_mean[:, None], T, axis=1),
        eta=np.ones_like(p.eta),
        charge_efficiency=np.ones(S),
        discharge_efficiency=np.ones(S),
        battery_capacity_j=big_j,
        battery_min_j=np.zeros(S),
        battery_initial_j=big_j / 2,
        raw_capacity_bits=big_bits,
        downlink_capacity_bits=np.full(S, np.inf),
        raw_initial_bits=big_bits / 2,
        downlink_initial_bits=np.where(no_stage, link_bits, 0.0),
        fix_initial_buffers=np.ones(S, bool),
        collect_bps=np.zeros((S, T)),
        setup_energy_j=np.zeros_like(p.setup_energy_j),
        shannon_snr_per_w=None if p.shannon_snr_per_w is None
        else np.repeat(p.shannon_snr_per_w.mean(axis=1, keepdims=True), T, axis=1),
    )


def at_fidelity(problem: ScheduleProblem, fidelity: str) -> ScheduleProblem:
    """The problem as seen at a fidelity level (see module docstring)."""
    if fidelity not in FIDELITIES:
        raise ValueError(f"fidelity: got {fidelity!r}; expected one of {', '.join(FIDELITIES)}")
    if fidelity == "maximum":
        return maximum_model(problem)
    if fidelity == "topological":
        if np.all(problem.eta == 1.0):
            return problem
        # the other arrays are shared, not copied (nothing writes into a problem's arrays)
        out = copy.copy(problem)
        out.eta = np.ones_like(problem.eta)
        return out
    return problem
