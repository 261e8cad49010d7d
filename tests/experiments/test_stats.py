"""Median or mean with a bootstrap confidence interval, and quartiles over seeds."""

import numpy as np

from experiments.stats import mean_ci, median_ci, quartiles


def test_interval_brackets_the_median_and_narrows_with_more_seeds():
    rng = np.random.default_rng(0)
    few, many = rng.uniform(0.3, 0.7, 5), rng.uniform(0.3, 0.7, 200)
    for values in (few, many):
        m, lo, hi = median_ci(values)
        assert lo <= m <= hi
        assert m == np.median(values)
    assert np.subtract(*median_ci(many)[2:0:-1]) < np.subtract(*median_ci(few)[2:0:-1])


def test_equal_seeds_have_no_spread():
    assert median_ci(np.full(20, 0.55)) == (0.55, 0.55, 0.55)
    np.testing.assert_allclose(quartiles(np.array([[0.0, 0.25, 0.5, 0.75, 1.0]])), [[0.5, 0.25, 0.75]])


def test_a_success_rate_over_instances_is_their_mean_not_their_median():
    successes = np.r_[np.ones(81), np.zeros(19)]  # the median of 0/1 outcomes would say 100 %
    rate, lo, hi = mean_ci(successes)
    assert rate == 0.81
    assert 0.7 < lo < rate < hi < 0.9
