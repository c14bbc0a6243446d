"""Battery stepper: stored energy per step from net bus power.

The array feeds the bus directly; only the net power (generation − load) goes
through the battery: a surplus charges it through the charge efficiency, a
deficit discharges it through the discharge efficiency.  The battery never
rises above its capacity (the surplus that does not fit is *curtailed*, i.e.
the array is walked off its maximum power point) and never falls below its
floor (the load that cannot be served is *unserved*: an EPS low-voltage
cut-off sheds it).

Per step of length ``step_s`` with net power ``p`` [W] the unclipped change of
stored energy is ``eta_c * p * step_s`` (p > 0) or ``p * step_s / eta_d``
(p < 0).  The bounds turn the cumulative sum into a doubly reflected walk.
The upper reflection alone is the Skorokhod map
``E_t = S_t - max(0, max_{k<=t}(S_k - cap))``, vectorised with
``np.maximum.accumulate``; each floor contact restarts that map from the
floor, so the only Python loop is over floor contacts, never over steps.

Energy bookkeeping holds exactly per step (see :class:`BatteryTrace`):
``generated - used - curtailed - losses = delta stored``, where ``used`` is
the load energy actually served (``demand - unserved``).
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


def _upper_reflected(start_wh: float, delta_wh: np.ndarray, cap_wh: float) -> np.ndarray:
    """Stored energy after each step with only the capacity bound (Skorokhod map)."""
    s = start_wh + np.cumsum(delta_wh)
    excess = np.maximum.accumulate(np.maximum(s - cap_wh, 0.0))
    return s - excess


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
    # Unclipped change of stored energy per step.
    delta = np.where(net_wh > 0, eta_c * net_wh, net_wh / eta_d)

    stored = np.empty(gen.size + 1)
    stored[0] = min(max(initial_wh, floor), cap)
    i = 0
    while i < gen.size:
        run = _upper_reflected(stored[i], delta[i:], cap)
        below = np.flatnonzero(run < floor)
        if below.size == 0:
            stored[i + 1:] = run
            break
        j = below[0]  # first step of this run that would go below the floor
        stored[i + 1:i + 1 + j] = run[:j]
        stored[i + 1 + j] = floor
        i = i + j + 1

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
