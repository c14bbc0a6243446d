"""The beta angle over a long span (seed 000 Fig. 5): the geometry at a coarse step."""
from __future__ import annotations

from swarmsched.geometry.beta import BETA_STEP_S
from swarmsched.geometry.orbits import satrec_from_orbit
from swarmsched.geometry.precompute import compute_geometry_for
from swarmsched.geometry.timegrid import TimeGrid

__all__ = ["beta_history"]


def beta_history(scenario, days: float, step_s: float = BETA_STEP_S):
    """``(t_s (n,), names, beta_deg (n_sat, n), geometry)`` over ``days`` from the scenario start."""
    grid = TimeGrid.from_horizon(scenario.start_utc, days * 86400.0, step_s)
    sats = [satrec_from_orbit(e.orbit) for e in scenario.spacecraft]
    geo = compute_geometry_for(sats, grid, names=[e.name for e in scenario.spacecraft],
                               shadow_model=scenario.shadow_model)
    return grid.t_s, [e.name for e in scenario.spacecraft], geo.beta_deg, geo
