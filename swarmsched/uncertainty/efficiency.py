"""Discrete stochastic link efficiency (seed 002 Sec. V-B-4, Eqs. 17-18).

The link efficiency eta takes one of a few discrete levels in [0, 1] with
known probabilities.  Often all but one level is known together with the mean
efficiency; Eqs. 17-18 then fix the unknown level and its probability:

    sum_k p_k = 1                 (Eq. 17)
    sum_k eta_k p_k = eta_mean    (Eq. 18)

Samples are drawn by inverting the CDF: the smallest level eta_k with
u <= P(eta <= eta_k) for a uniform u (the paper's MATLAB ``rand`` recipe).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarmsched.errors import InputError

_TOL = 1e-12


@dataclass(frozen=True)
class EfficiencyDistribution:
    """Discrete efficiency levels [-] and their probabilities [-], sorted by level."""

    levels: tuple[float, ...]
    probabilities: tuple[float, ...]

    def __post_init__(self) -> None:
        levels = np.asarray(self.levels, dtype=float)
        probs = np.asarray(self.probabilities, dtype=float)
        if levels.shape != probs.shape or levels.ndim != 1 or levels.size == 0:
            raise InputError.one("efficiency", "levels", list(self.levels),
                                 "as many levels as probabilities (at least one)")
        if np.any((levels < 0) | (levels > 1)):
            raise InputError.one("efficiency", "levels", list(self.levels), "levels in [0, 1]")
        if np.any(probs < -_TOL) or abs(probs.sum() - 1.0) > 1e-9:
            raise InputError.one("efficiency", "probabilities", list(self.probabilities),
                                 "non-negative probabilities summing to 1 (seed 002 Eq. 17)")
        order = np.argsort(levels, kind="stable")
        object.__setattr__(self, "levels", tuple(float(x) for x in levels[order]))
        object.__setattr__(self, "probabilities", tuple(float(max(p, 0.0)) for p in probs[order]))

    @property
    def mean(self) -> float:
        """Mean efficiency [-] (seed 002 Eq. 18)."""
        return float(np.dot(self.levels, self.probabilities))

    def cdf(self) -> np.ndarray:
        """P(eta <= eta_k) per level [-]."""
        cdf = np.cumsum(self.probabilities)
        cdf[-1] = 1.0  # guard against round-off leaving u = 1 - 1e-17 unmapped
        return cdf

    def sample(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """``n`` efficiency samples [-] by inverse-CDF sampling."""
        u = rng.random(n)
        index = np.searchsorted(self.cdf(), u, side="left")
        return np.asarray(self.levels)[index]


def solve_unknown_level(
    known_levels: list[float], known_probabilities: list[float], mean: float
) -> EfficiencyDistribution:
    """Solve Eqs. 17-18 for the one unknown level and its probability.

    Parameters
    ----------
    known_levels : list of float
        The efficiency levels whose probabilities are known [-].
    known_probabilities : list of float
        Their probabilities [-].
    mean : float
        The known mean efficiency eta_av [-].

    Returns
    -------
    EfficiencyDistribution
        The known levels plus the solved one.  The paper's example,
        ``solve_unknown_level([0, 1], [0.05, 0.05], 0.7)``, gives the level
        0.7222 (printed 0.72) with probability 0.9.

    Raises
    ------
    InputError
        When no level in [0, 1] with a probability in (0, 1] satisfies both equations.
    """
    levels = np.asarray(known_levels, dtype=float)
    probs = np.asarray(known_probabilities, dtype=float)
    if levels.shape != probs.shape:
        raise InputError.one("efficiency", "known levels", list(known_levels),
                             f"one probability per level, got {len(known_probabilities)}")
    if not 0.0 <= mean <= 1.0:
        raise InputError.one("efficiency", "mean", mean, "a mean efficiency in [0, 1]")
    p_unknown = 1.0 - probs.sum()
    if p_unknown <= _TOL or p_unknown > 1.0:
        raise InputError.one("efficiency", "known probabilities", list(known_probabilities),
                             "probabilities summing to less than 1, leaving some for the unknown level (Eq. 17)")
    level = (mean - float(np.dot(levels, probs))) / p_unknown
    if not -_TOL <= level <= 1.0 + _TOL:
        raise InputError.one(
            "efficiency", "mean", mean,
            f"a mean reachable with these levels: Eq. 18 gives the unknown level {level:.4g}, outside [0, 1]")
    level = min(max(level, 0.0), 1.0)
    return EfficiencyDistribution(tuple(levels) + (level,), tuple(probs) + (p_unknown,))


def sample_interval_efficiency(
    distribution: EfficiencyDistribution, n_intervals: int, seed: int
) -> np.ndarray:
    """One efficiency per interval [-] from a seed (the paper uses 39 intervals a day)."""
    if n_intervals <= 0:
        raise InputError.one("efficiency", "intervals", n_intervals, "a positive number of intervals")
    return distribution.sample(n_intervals, np.random.default_rng(seed))
