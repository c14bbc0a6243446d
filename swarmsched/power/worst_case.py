"""Worst-case orbit power analysis (seed 000 Sec. VIII, CIRBE, Table 10).

One orbit of ``orbit_min`` minutes at beta 0: ``eclipse_min`` minutes of
eclipse and, on the dayside, a ground-station pass of ``pass_min`` minutes
with no generation (the array turned away: conservative).  The array
generates only for ``orbit_min - eclipse_min - pass_min`` minutes (53 of 94),
so, losses ignored as in the paper's spreadsheet,

    required array power = orbit energy used / generating time,
    margin = available / required - 1,

and the worst SoC comes from stepping the battery through the orbit, started
full and repeated until periodic (:mod:`swarmsched.power.budget`).  The orbit
starts at eclipse entry; the pass starts ``pass_offset_min`` after eclipse
exit (default: centred in the dayside, the paper does not say where).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarmsched.errors import InputError
from swarmsched.power.battery import Battery, step_battery
from swarmsched.power.budget import verdict

#: Seed 000 Sec. VIII: a 94 min orbit, ~36 min eclipse at beta 0, a 5 min dayside pass.
ORBIT_MIN = 94.0
ECLIPSE_MIN = 36.0
PASS_MIN = 5.0
#: Worst-case stepping [min]: the paper's durations are whole minutes.
STEP_MIN = 0.1


@dataclass(frozen=True)
class WorstCase:
    """Result of :func:`worst_case_orbit` (powers [W], energies [Wh], SoC fractions)."""

    orbit_min: float
    eclipse_min: float
    pass_min: float
    generating_min: float
    base_mode: str
    pass_mode: str
    base_load_w: float
    pass_load_w: float
    orbit_average_load_w: float
    orbit_energy_wh: float
    required_array_w: float
    available_array_w: float
    margin: float
    capacity_wh: float
    worst_soc: float
    end_soc: float
    power_positive: bool
    capacity_for_worst_soc_wh: float | None = None  # capacity that gives `target_worst_soc`

    def as_dict(self) -> dict:
        return dict(self.__dict__)


def required_array_power_w(base_load_w: float, pass_load_w: float, orbit_min: float,
                           eclipse_min: float, pass_min: float) -> float:
    """Array power that balances one worst-case orbit, losses ignored [W].

    ``(base_load * (orbit - pass) + pass_load * pass) / (orbit - eclipse - pass)``.
    """
    gen_min = orbit_min - eclipse_min - pass_min
    if gen_min <= 0:
        raise ValueError("no generating time left in the orbit")
    return (base_load_w * (orbit_min - pass_min) + pass_load_w * pass_min) / gen_min


def worst_case_profile(available_w: float, base_load_w: float, pass_load_w: float, *,
                       orbit_min: float = ORBIT_MIN, eclipse_min: float = ECLIPSE_MIN,
                       pass_min: float = PASS_MIN, pass_offset_min: float | None = None,
                       step_min: float = STEP_MIN) -> tuple[np.ndarray, np.ndarray, float]:
    """Generation and load per step over the worst-case orbit.

    The orbit starts at eclipse entry.  Returns ``(generation_w, load_w, step_s)``.
    """
    day_min = orbit_min - eclipse_min
    if pass_offset_min is None:
        pass_offset_min = (day_min - pass_min) / 2.0
    if not 0 <= pass_offset_min <= day_min - pass_min:
        raise InputError.one("--pass-offset-min", "pass start after eclipse exit", pass_offset_min,
                             f"a time in [0, {day_min - pass_min:g}] min (the pass on the dayside)")
    n = int(round(orbit_min / step_min))
    mid = (np.arange(n) + 0.5) * orbit_min / n  # step midpoints [min]
    in_ecl = mid < eclipse_min
    t_pass0 = eclipse_min + pass_offset_min
    in_pass = (mid >= t_pass0) & (mid < t_pass0 + pass_min)
    gen = np.where(in_ecl | in_pass, 0.0, available_w)
    load = np.where(in_pass, pass_load_w, base_load_w)
    return gen, load, orbit_min * 60.0 / n


def worst_case_orbit(
    available_w: float,
    base_mode: str,
    base_load_w: float,
    pass_mode: str,
    pass_load_w: float,
    battery: Battery,
    *,
    orbit_min: float = ORBIT_MIN,
    eclipse_min: float = ECLIPSE_MIN,
    pass_min: float = PASS_MIN,
    pass_offset_min: float | None = None,
    step_min: float = STEP_MIN,
    target_worst_soc: float | None = None,
) -> WorstCase:
    """Seed 000 Sec. VIII worst-case orbit for one spacecraft.

    Parameters
    ----------
    available_w : float
        Array power when generating (Sun-pointed, full Sun) [W].
    base_mode, base_load_w : the mode flown outside the pass and its load [W].
    pass_mode, pass_load_w : the mode flown during the pass and its load [W].
    battery : Battery
    target_worst_soc : float, optional
        If given, also back-solve the capacity that gives this worst SoC (losses as in
        ``battery``, deepest drain of this orbit).
    """
    required = required_array_power_w(base_load_w, pass_load_w, orbit_min, eclipse_min, pass_min)
    gen, load, step_s = worst_case_profile(available_w, base_load_w, pass_load_w, orbit_min=orbit_min,
                                           eclipse_min=eclipse_min, pass_min=pass_min,
                                           pass_offset_min=pass_offset_min, step_min=step_min)
    v = verdict({"wc": (gen, load)}, ["wc"], step_s, battery, battery.capacity_wh)
    # Worst SoC: the minimum over the periodic orbit (the verdict's last repeat).
    worst = float(v.steady_min_soc)
    cap_for_target = None
    if target_worst_soc is not None:
        # Deepest drain of an unbounded-capacity battery started full: stored - min stored.
        big = Battery(1e9, 0.0, battery.charge_efficiency, battery.discharge_efficiency)
        tr_big = step_battery(gen, load, step_s, big, big.capacity_wh)
        drain = float(big.capacity_wh - tr_big.stored_wh.min())
        cap_for_target = drain / (1.0 - target_worst_soc)
    orbit_wh = float((load * step_s).sum() / 3600.0)
    return WorstCase(
        orbit_min=orbit_min, eclipse_min=eclipse_min, pass_min=pass_min,
        generating_min=orbit_min - eclipse_min - pass_min,
        base_mode=base_mode, pass_mode=pass_mode, base_load_w=base_load_w, pass_load_w=pass_load_w,
        orbit_average_load_w=orbit_wh / (orbit_min / 60.0), orbit_energy_wh=orbit_wh,
        required_array_w=required, available_array_w=available_w,
        margin=available_w / required - 1.0,
        capacity_wh=battery.capacity_wh, worst_soc=worst, end_soc=float(v.steady_end_soc), power_positive=v.power_positive,
        capacity_for_worst_soc_wh=cap_for_target,
    )
