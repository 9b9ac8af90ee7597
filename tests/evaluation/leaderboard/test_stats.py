"""Percentile bootstrap over routes."""

from __future__ import annotations

import pytest

from asildrive.evaluation.leaderboard.stats import bootstrap_ci, paired_bootstrap_ci

SCORES = [12.0, 55.0, 80.0, 91.0, 100.0, 34.0, 67.0, 0.0]


def test_bootstrap_interval_contains_the_mean_and_is_deterministic() -> None:
    mean, lo, hi = bootstrap_ci(SCORES)
    assert mean == pytest.approx(sum(SCORES) / len(SCORES))
    assert lo < mean < hi
    assert bootstrap_ci(SCORES) == (mean, lo, hi)
    assert bootstrap_ci(SCORES, seed=1) != (mean, lo, hi)
    _, lo90, hi90 = bootstrap_ci(SCORES, level=0.90)
    assert lo <= lo90 and hi90 <= hi


def test_paired_bootstrap_of_a_constant_difference() -> None:
    b = [0.25, 0.5, 0.125, 0.75]
    a = [v + 0.125 for v in b]  # exact in binary
    assert paired_bootstrap_ci(a, b) == (0.125, 0.125, 0.125)
    a = [v + 0.1 for v in SCORES]
    mean, lo, hi = paired_bootstrap_ci(a, SCORES)
    assert (mean, lo, hi) == pytest.approx((0.1, 0.1, 0.1), abs=1e-12)


def test_paired_needs_pairs() -> None:
    with pytest.raises(ValueError, match="paired"):
        paired_bootstrap_ci([1.0, 2.0], [1.0])
