"""Summary statistics: the median over seeds or the mean over instances with a 90 % bootstrap
confidence interval, and quartiles over seeds."""

from __future__ import annotations

import numpy as np

CONFIDENCE = 0.90


def median_ci(values: np.ndarray, resamples: int = 2000, seed: int = 0) -> tuple[float, float, float]:
    """(median, low, high) of `values` (one per seed) with a percentile-bootstrap 90 % interval."""
    return _bootstrap(np.median, values, resamples, seed)


def mean_ci(values: np.ndarray, resamples: int = 2000, seed: int = 0) -> tuple[float, float, float]:
    """(mean, low, high) of `values` (e.g. one policy's 0/1 successes, one per instance) with a
    percentile-bootstrap 90 % interval."""
    return _bootstrap(np.mean, values, resamples, seed)


def _bootstrap(statistic, values, resamples: int, seed: int) -> tuple[float, float, float]:
    values = np.asarray(values, dtype=float)
    rng = np.random.default_rng(seed)
    resampled = statistic(rng.choice(values, size=(resamples, len(values)), replace=True), axis=1)
    alpha = (1.0 - CONFIDENCE) / 2.0
    low, high = np.quantile(resampled, [alpha, 1.0 - alpha])
    return float(statistic(values)), float(low), float(high)


def median_ci_rows(rates: np.ndarray, resamples: int = 2000) -> np.ndarray:
    """`median_ci` of each row of rates [C, S] → [C, 3]."""
    return np.array([median_ci(row, resamples) for row in rates])


def quartiles(rates: np.ndarray) -> np.ndarray:
    """(median, q25, q75) of each row of rates [C, S] → [C, 3]."""
    rates = np.asarray(rates, dtype=float)
    return np.stack([np.median(rates, axis=1), np.quantile(rates, 0.25, axis=1), np.quantile(rates, 0.75, axis=1)], 1)
