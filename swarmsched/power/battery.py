"""The one energy law: stored energy of a battery through time slices [J].

Every code path that steps a battery uses this module: the optimiser writes its
linear form, the greedy heuristic, the infeasibility check, the ConOps budget and
the plan replay (``swarmsched.judge.simulate``) call it.  See
``docs/architecture.md`` (the energy law).

* A step is made of time slices (the share of the step spent in each mode, with the
  processing and transmit energy that slice spends).  Each slice charges at
  ``eta_c * net`` or discharges at ``net / eta_d`` on its own (seed 002 Eq. 4); slices
  are never netted against each other.
* Inside a step the consuming slices come first: that is the step's lowest point, so
  a floor that holds there holds whatever the order of the slices.
* Above capacity the surplus is curtailed (the array is walked off its maximum power
  point); below the lowest allowed level the load is shed (an EPS low-voltage
  cut-off), which the budget uses with the battery floor.

The bounds make the cumulative sum a doubly reflected walk over half-steps (draw,
then gain), vectorised with the Skorokhod map; the only Python loop is over floor
contacts.  :func:`step_battery` is the ConOps budget's view in Wh with exact
bookkeeping: ``generated - used - curtailed - losses = delta stored``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarmsched.constants import J_PER_WH


@dataclass(frozen=True)
class Battery:
    """A battery for the stepper.

    Parameters
    ----------
    capacity_wh : float
        Usable capacity [Wh] (> 0), already degraded if end of life.
    floor_wh : float
        Lowest stored energy allowed [Wh], ``0 <= floor_wh < capacity_wh``.
    charge_efficiency, discharge_efficiency : float
        In (0, 1]: stored = eta_c * charge input; delivered = eta_d * drawn.
    """

    capacity_wh: float
    floor_wh: float = 0.0
    charge_efficiency: float = 1.0
    discharge_efficiency: float = 1.0

    def __post_init__(self) -> None:
        if not self.capacity_wh > 0:
            raise ValueError(f"capacity_wh must be > 0, got {self.capacity_wh}")
        if not 0 <= self.floor_wh < self.capacity_wh:
            raise ValueError(f"floor_wh must be in [0, capacity_wh), got {self.floor_wh}")
        for name in ("charge_efficiency", "discharge_efficiency"):
            value = getattr(self, name)
            if not 0 < value <= 1:
                raise ValueError(f"{name} must be in (0, 1], got {value}")


@dataclass(frozen=True)
class BatteryTrace:
    """Result of :func:`step_battery`; energies per step [Wh], shape ``(n_steps,)``.

    ``stored_wh`` has ``n_steps + 1`` entries (the state before every step and
    after the last).  Per step, exactly:
    ``generated_wh - used_wh - curtailed_wh - losses_wh = diff(stored_wh)``.
    """

    stored_wh: np.ndarray
    generated_wh: np.ndarray
    demand_wh: np.ndarray
    used_wh: np.ndarray
    unserved_wh: np.ndarray
    curtailed_wh: np.ndarray
    losses_wh: np.ndarray
    capacity_wh: float
    floor_wh: float

    @property
    def soc(self) -> np.ndarray:
        """State of charge [fraction of capacity], shape ``(n_steps + 1,)``."""
        return self.stored_wh / self.capacity_wh

    @property
    def depth_of_discharge(self) -> float:
        """Largest drop below capacity over the run [fraction of capacity]."""
        return float(1.0 - self.stored_wh.min() / self.capacity_wh)

    def bookkeeping_residual_wh(self) -> float:
        """``|sum(generated - used - curtailed - losses) - (E_end - E_start)|`` [Wh]."""
        flows = (self.generated_wh - self.used_wh - self.curtailed_wh - self.losses_wh).sum()
        return float(abs(flows - (self.stored_wh[-1] - self.stored_wh[0])))


def stored_change_j(net_j, *, charge_efficiency, discharge_efficiency):
    """Change of stored energy of one time slice with net bus energy ``net_j`` [J].

    A surplus charges the battery through the charge efficiency, a deficit
    discharges it through the discharge efficiency (seed 002 Eq. 4):
    ``eta_c * net`` for ``net >= 0``, ``net / eta_d`` otherwise.  Elementwise;
    the efficiencies broadcast against ``net_j``.  A Python ``float`` in gives a
    ``float`` out without touching numpy (the greedy heuristic's inner loop calls it
    once per slice).
    """
    if isinstance(net_j, float):
        return charge_efficiency * net_j if net_j >= 0 else net_j / discharge_efficiency
    net = np.asarray(net_j, dtype=float)
    return np.where(net >= 0, charge_efficiency * net, net / discharge_efficiency)


def slice_changes_j(slice_net_j, *, charge_efficiency, discharge_efficiency):
    """Split the slices of each step into ``(draw_j, gain_j)`` [J] (last axis summed).

    ``slice_net_j`` is (..., n_slices): the net bus energy of each time slice of a
    step (a mode's share of the step, its processing and transmit energy included).
    Slices are never netted against each other: a sunlit idle slice cannot power a
    downlink slice without the round trip through the battery.  ``draw_j <= 0`` is
    what the consuming slices take out, ``gain_j >= 0`` what the charging slices put
    in; the efficiencies broadcast against ``slice_net_j[..., 0]``.
    """
    net = np.asarray(slice_net_j, dtype=float)
    ec = np.asarray(charge_efficiency, dtype=float)[..., None]
    ed = np.asarray(discharge_efficiency, dtype=float)[..., None]
    d = stored_change_j(net, charge_efficiency=ec, discharge_efficiency=ed)
    return np.minimum(d, 0.0).sum(axis=-1), np.maximum(d, 0.0).sum(axis=-1)


def _reflected_walk(start_j: float, delta_j: np.ndarray, floor_j: float, cap_j: float) -> np.ndarray:
    """Stored energy after each increment of a walk reflected at ``floor_j`` and ``cap_j``.

    The upper reflection alone is the Skorokhod map
    ``E_t = S_t - max(0, max_{k<=t}(S_k - cap))``; each floor contact restarts that
    map from the floor, so the only Python loop is over floor contacts.
    """
    out = np.empty(delta_j.size)
    e, i = start_j, 0
    while i < delta_j.size:
        s = e + np.cumsum(delta_j[i:])
        run = s - np.maximum.accumulate(np.maximum(s - cap_j, 0.0))
        below = np.flatnonzero(run < floor_j)
        if below.size == 0:
            out[i:] = run
            break
        j = below[0]
        out[i:i + j] = run[:j]
        out[i + j] = floor_j
        e, i = floor_j, i + j + 1
    return out


@dataclass(frozen=True)
class EnergyReplay:
    """The battery through a run of steps [J]; see :func:`replay_energy`.

    ``energy_j`` (..., T+1) at step boundaries; ``lowest_j`` (..., T) the lowest
    point inside each step (after its consuming slices); ``curtailed_j`` (..., T)
    surplus bus energy that did not fit; ``unserved_j`` (..., T) bus energy the
    consuming slices asked for below the lowest allowed level (shed load).
    """

    energy_j: np.ndarray
    lowest_j: np.ndarray
    curtailed_j: np.ndarray
    unserved_j: np.ndarray


def replay_energy(initial_j, draw_j, gain_j, capacity_j, lowest_allowed_j, *, charge_efficiency,
                  discharge_efficiency) -> EnergyReplay:
    """Step a battery through steps of consuming then charging slices (the one law).

    Parameters
    ----------
    initial_j : (S,) or scalar, stored energy before the first step [J]
    draw_j, gain_j : (S, T) or (T,), from :func:`slice_changes_j` [J of stored energy]
    capacity_j : (S,) or scalar [J]; above it the surplus is curtailed
    lowest_allowed_j : (S,) or scalar [J]; the energy never goes below it (the load
        that would take it lower is shed: ``unserved_j``).  The budget uses the
        battery floor; the plan replay uses 0 and reports every step below the floor.
    charge_efficiency, discharge_efficiency : (S,) or scalar, keyword-only [-]
        The same pair, in the same order, as :func:`slice_changes_j` takes; here they
        only convert the clipped energy back to bus energy (``curtailed_j``,
        ``unserved_j``).

    In each step the consuming slices come first (the lowest point of the step, which
    makes the floor hold whatever the order of the slices), then the charging slices,
    clipped at capacity: ``E[t+1] = min(cap, max(lo, E[t] + draw[t]) + gain[t])``.
    """
    draw = np.atleast_2d(np.asarray(draw_j, dtype=float))
    gain = np.atleast_2d(np.asarray(gain_j, dtype=float))
    S, T = draw.shape
    e0 = np.broadcast_to(np.asarray(initial_j, dtype=float), (S,))
    cap = np.broadcast_to(np.asarray(capacity_j, dtype=float), (S,))
    lo = np.broadcast_to(np.asarray(lowest_allowed_j, dtype=float), (S,))
    ec = np.broadcast_to(np.asarray(charge_efficiency, dtype=float), (S,))
    ed = np.broadcast_to(np.asarray(discharge_efficiency, dtype=float), (S,))
    half = np.empty((S, 2 * T))
    half[:, 0::2], half[:, 1::2] = draw, gain
    walk = np.empty((S, 2 * T))
    for s in range(S):
        walk[s] = _reflected_walk(min(max(float(e0[s]), float(lo[s])), float(cap[s])), half[s],
                                  float(lo[s]), float(cap[s]))
    energy = np.concatenate([np.minimum(np.maximum(e0, lo), cap)[:, None], walk[:, 1::2]], axis=1)
    lowest = walk[:, 0::2]
    unserved = np.maximum(lowest - (energy[:, :-1] + draw), 0.0) * ed[:, None]
    curtailed = np.maximum(lowest + gain - energy[:, 1:], 0.0) / ec[:, None]
    tiny = 1e-12 * cap[:, None]
    unserved = np.where(np.abs(unserved) > tiny, unserved, 0.0)
    curtailed = np.where(np.abs(curtailed) > tiny, curtailed, 0.0)
    if np.ndim(draw_j) == 1:
        return EnergyReplay(energy[0], lowest[0], curtailed[0], unserved[0])
    return EnergyReplay(energy, lowest, curtailed, unserved)


def step_battery(
    generation_w: np.ndarray,
    load_w: np.ndarray,
    step_s: float | np.ndarray,
    battery: Battery,
    initial_wh: float,
) -> BatteryTrace:
    """Step the battery through a run of net bus power.

    Parameters
    ----------
    generation_w : (n_steps,) array
        Array power delivered to the bus in each step [W] (>= 0).
    load_w : (n_steps,) array
        Load power demanded in each step [W] (>= 0).
    step_s : float or (n_steps,) array
        Step length [s].
    battery : Battery
    initial_wh : float
        Stored energy before the first step [Wh], within [floor, capacity].

    Returns
    -------
    BatteryTrace
    """
    gen = np.asarray(generation_w, dtype=float)
    load = np.asarray(load_w, dtype=float)
    if gen.shape != load.shape or gen.ndim != 1:
        raise ValueError(f"generation_w {gen.shape} and load_w {load.shape} must be equal 1-D shapes")
    if not battery.floor_wh - 1e-12 <= initial_wh <= battery.capacity_wh + 1e-12:
        raise ValueError(f"initial_wh {initial_wh} outside [{battery.floor_wh}, {battery.capacity_wh}]")
    dt_h = np.broadcast_to(np.asarray(step_s, dtype=float), gen.shape) / J_PER_WH
    eta_c, eta_d = battery.charge_efficiency, battery.discharge_efficiency
    cap, floor = battery.capacity_wh, battery.floor_wh

    net_wh = (gen - load) * dt_h
    draw, gain = slice_changes_j(net_wh[:, None], charge_efficiency=eta_c, discharge_efficiency=eta_d)
    stored = replay_energy(initial_wh, draw, gain, cap, floor, charge_efficiency=eta_c,
                           discharge_efficiency=eta_d).energy_j

    actual = np.diff(stored)  # realised change of stored energy per step
    charging = net_wh > 0
    # Charging step: `actual` stored out of `actual/eta_c` input; rest curtailed.
    charge_in = np.where(charging, actual / eta_c, 0.0)
    curtailed = np.where(charging, net_wh - charge_in, 0.0)
    # Discharging step: `-actual` drawn, `eta_d * (-actual)` delivered; rest unserved.
    drawn = np.where(charging, 0.0, -actual)
    delivered = eta_d * drawn
    unserved = np.where(charging, 0.0, -net_wh - delivered)
    losses = charge_in - np.where(charging, actual, 0.0) + (drawn - delivered)

    # Round-off of the clipping arithmetic leaves ~1e-17 Wh where no bound was
    # touched; those are zeros (a verdict tests "any load unserved?").
    tiny = 1e-12 * cap
    curtailed = np.where(np.abs(curtailed) > tiny, curtailed, 0.0)
    unserved = np.where(np.abs(unserved) > tiny, unserved, 0.0)

    demand = load * dt_h
    return BatteryTrace(
        stored_wh=stored,
        generated_wh=gen * dt_h,
        demand_wh=demand,
        used_wh=demand - unserved,
        unserved_wh=unserved,
        curtailed_wh=curtailed,
        losses_wh=losses,
        capacity_wh=cap,
        floor_wh=floor,
    )
