"""Percentile bootstrap intervals over routes (ours: the Leaderboard reports a mean and a
sample standard deviation, ``compute_global_statistics``, and no interval)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def _percentile_ci(
    values: np.ndarray, n: int, seed: int, level: float
) -> tuple[float, float, float]:
    if values.ndim != 1 or values.size == 0:
        raise ValueError("need a non-empty 1-D sequence of values")
    if not 0.0 < level < 1.0 or n < 1:
        raise ValueError("level must be in (0, 1) and n >= 1")
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, values.size, size=(n, values.size))
    means = values[idx].mean(axis=1)
    alpha = (1.0 - level) / 2.0
    lo, hi = np.quantile(means, [alpha, 1.0 - alpha])
    return float(values.mean()), float(lo), float(hi)


def bootstrap_ci(
    values: Sequence[float], n: int = 10_000, seed: int = 0, level: float = 0.95
) -> tuple[float, float, float]:
    """(mean, lo, hi): the sample mean and the percentile bootstrap interval of the mean, from
    ``n`` resamples of the routes drawn by ``numpy.random.default_rng(seed)``."""
    return _percentile_ci(np.asarray(values, dtype=float), n, seed, level)


def paired_bootstrap_ci(
    a: Sequence[float],
    b: Sequence[float],
    n: int = 10_000,
    seed: int = 0,
    level: float = 0.95,
) -> tuple[float, float, float]:
    """(mean, lo, hi) of the mean of ``a[i] - b[i]``, resampling the pairs (route i run by both
    a and b)."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.shape != y.shape:
        raise ValueError("a and b must be paired: the same length")
    return _percentile_ci(x - y, n, seed, level)
