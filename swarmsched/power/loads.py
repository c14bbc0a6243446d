"""Component → operational-mode loads (seed 000 Sec. IV, Fig. 3).

A mode's load is the sum of the powers of the components that are on in that
mode, per voltage line and in total, times ``1 + contingency``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from swarmsched.errors import InputError


@dataclass(frozen=True)
class ModeLoad:
    """The load of one operational mode.

    Attributes
    ----------
    name : str
    load_w : float
        Total load including contingency [W].
    by_voltage_w : dict[str, float]
        Load per voltage line (key: the line, e.g. ``"3.3 V"``; ``"unspecified"``
        when a component gives no voltage) including contingency [W].
    components : list[str]
        Components on in this mode, in model order.
    profile : str
        Attitude profile the mode flies.
    profile_options : dict
    """

    name: str
    load_w: float
    by_voltage_w: dict[str, float]
    components: list[str]
    profile: str
    profile_options: dict = field(default_factory=dict)


def mode_load_w(component_power_w: np.ndarray, on: np.ndarray, contingency: float = 0.0) -> np.ndarray:
    """Mode loads from a component/mode membership matrix.

    Parameters
    ----------
    component_power_w : (n_components,) array
        Power of each component when on [W].
    on : (n_modes, n_components) bool array
        ``on[m, c]``: component c is on in mode m.
    contingency : float
        Fraction added to every load (>= 0).

    Returns
    -------
    (n_modes,) array
        Mode loads [W].
    """
    if contingency < 0:
        raise ValueError(f"contingency must be >= 0, got {contingency}")
    return (np.asarray(on, dtype=float) @ np.asarray(component_power_w, dtype=float)) * (1.0 + contingency)


def voltage_label(voltage_v) -> str:
    """Key of a voltage line: ``"3.3 V"``, or ``"unspecified"``."""
    if voltage_v is None:
        return "unspecified"
    return f"{float(voltage_v):g} V"


def check_contingency(contingency, *, file: str = "--contingency", field: str = "contingency") -> float:
    """Contingency as a float >= 0, or an InputError naming where it came from."""
    try:
        value = float(contingency)
    except (TypeError, ValueError):
        raise InputError.one(file, field, contingency, "a fraction >= 0 (e.g. 0.1 for 10 %)")
    if not value >= 0 or not np.isfinite(value):
        raise InputError.one(file, field, contingency, "a fraction >= 0 (e.g. 0.1 for 10 %)")
    return value


def mode_loads(model, contingency: float | None = None, *, file: str = "model") -> dict[str, ModeLoad]:
    """Every mode's load for a spacecraft model.

    Parameters
    ----------
    model : SpacecraftModel
        ``components`` (``name``, ``power_w``, ``voltage_v``), ``modes``
        (``name``, ``components``, ``attitude``, ``attitude_options``) and
        ``contingency``.
    contingency : float, optional
        Overrides the model's contingency (fraction >= 0).

    Returns
    -------
    dict mode name -> ModeLoad, in model order.
    """
    if contingency is None:
        contingency = check_contingency(getattr(model, "contingency", 0.0) or 0.0,
                                        file=file, field="contingency")
    else:
        contingency = check_contingency(contingency)
    comps = list(model.components)
    index = {c.name: k for k, c in enumerate(comps)}
    power = np.array([float(c.power_w) for c in comps])
    labels = [voltage_label(getattr(c, "voltage_v", None)) for c in comps]
    out: dict[str, ModeLoad] = {}
    for i, mode in enumerate(model.modes):
        on = np.zeros(len(comps), dtype=bool)
        for j, name in enumerate(mode.components):
            if name not in index:
                raise InputError.one(file, f"modes[{i}].components[{j}]", name, "a component of the model")
            on[index[name]] = True
        total = float(mode_load_w(power, on[None, :], contingency)[0])
        by_line: dict[str, float] = {}
        for k in np.flatnonzero(on):
            by_line[labels[k]] = by_line.get(labels[k], 0.0) + power[k] * (1.0 + contingency)
        out[mode.name] = ModeLoad(
            name=mode.name,
            load_w=total,
            by_voltage_w=by_line,
            components=[comps[k].name for k in np.flatnonzero(on)],
            profile=str(getattr(mode, "attitude", "") or ""),
            profile_options=dict(getattr(mode, "attitude_options", None) or {}),
        )
    return out


def orbit_average_load_w(loads: dict[str, ModeLoad], duty_by_mode_pct: dict[str, float]) -> float:
    """Duty-weighted average load over an orbit [W]."""
    return float(sum(loads[m].load_w * d / 100.0 for m, d in duty_by_mode_pct.items()))


def step_load_w(occ: np.ndarray, loads: dict[str, ModeLoad], mode_names: Sequence[str]) -> np.ndarray:
    """Load per step [W] from an occupancy matrix ``(n_steps, n_modes)``."""
    return np.asarray(occ) @ np.array([loads[m].load_w for m in mode_names])
