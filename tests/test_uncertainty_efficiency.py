"""Stochastic link efficiency against seed 002 Sec. V-B-4 and hand algebra."""
import numpy as np
import pytest

from swarmsched.errors import InputError
from swarmsched.uncertainty import EfficiencyDistribution, sample_interval_efficiency, solve_unknown_level


def test_paper_example_gives_072_with_probability_09():
    # seed 002 "Example Stochastic Scenario": p(0) = p(1) = 0.05, mean 0.7 -> eta_2 = 0.72, p = 0.9
    dist = solve_unknown_level([0.0, 1.0], [0.05, 0.05], 0.7)
    assert dist.levels == pytest.approx((0.0, 0.65 / 0.9, 1.0), abs=1e-12)
    assert round(dist.levels[1], 2) == 0.72
    assert dist.probabilities[1] == pytest.approx(0.9, abs=1e-12)
    assert dist.mean == pytest.approx(0.7, abs=1e-12)


@pytest.mark.parametrize(
    "levels, probs, mean",
    [
        ([0.0, 1.0], [0.05, 0.05], 0.99),   # would need eta_2 = 1.044 > 1
        ([0.0, 1.0], [0.05, 0.90], 0.01),   # would need eta_2 < 0
        ([0.0, 1.0], [0.5, 0.5], 0.5),      # nothing left for the unknown level
        ([0.0], [0.2], 1.5),                # mean outside [0, 1]
    ],
)
def test_unsolvable_inputs_are_rejected_with_one_line(levels, probs, mean):
    with pytest.raises(InputError) as info:
        solve_unknown_level(levels, probs, mean)
    assert "\n" not in str(info.value)


def test_sampling_is_reproducible_and_matches_the_distribution():
    dist = solve_unknown_level([0.0, 1.0], [0.05, 0.05], 0.7)
    a = sample_interval_efficiency(dist, 39, seed=7)
    b = sample_interval_efficiency(dist, 39, seed=7)
    np.testing.assert_array_equal(a, b)
    assert set(np.unique(a)) <= set(dist.levels)
    # Law of large numbers: 200k samples put the mean within 5 standard errors of 0.7.
    big = sample_interval_efficiency(dist, 200_000, seed=1)
    std = np.sqrt(np.dot(np.square(np.asarray(dist.levels) - 0.7), dist.probabilities))
    assert abs(big.mean() - 0.7) < 5 * std / np.sqrt(big.size)
    for level, p in zip(dist.levels, dist.probabilities):
        assert np.mean(big == level) == pytest.approx(p, abs=5 * np.sqrt(p * (1 - p) / big.size))


def test_distribution_rejects_probabilities_not_summing_to_one():
    with pytest.raises(InputError):
        EfficiencyDistribution((0.0, 1.0), (0.3, 0.3))
