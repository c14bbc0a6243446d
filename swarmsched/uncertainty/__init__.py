"""Uncertainty: stochastic link efficiency (seed 002 Sec. V-B-4)."""
from swarmsched.uncertainty.efficiency import (
    EfficiencyDistribution,
    sample_interval_efficiency,
    solve_unknown_level,
)

__all__ = ["EfficiencyDistribution", "sample_interval_efficiency", "solve_unknown_level"]
