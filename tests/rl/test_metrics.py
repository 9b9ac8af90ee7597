"""The paper's curve metrics on hand-made steering traces."""

from __future__ import annotations

import pytest

from asildrive.rl.metrics import EpisodeMetrics


def _episode(steers: list[float], curves: list[bool], errors: list[float]) -> dict:
    m = EpisodeMetrics()
    for steer, curve, error in zip(steers, curves, errors, strict=True):
        m.add(steer, error, curve, 0.5)
    return m.summary("completed")


def test_oscillations_smoothness_and_lane_error_by_hand() -> None:
    steers = [0.1, -0.1, -0.2, 0.2, 0.3, -0.3]
    curves = [False, False, True, True, True, False]
    errors = [0.1, 0.2, 0.3, 0.5, 0.1, 0.4]
    m = _episode(steers, curves, errors)
    # sign changes: 0.1->-0.1, -0.2->0.2, 0.3->-0.3: 3 of 5 step pairs
    assert m["steering_oscillations"] == 3
    assert m["steering_oscillation_rate"] == pytest.approx(3 / 5)
    # |changes| 0.2, 0.1, 0.4, 0.1, 0.6: mean 0.28
    assert m["steering_smoothness"] == pytest.approx(0.28)
    # a change counts in a curve when it lands on a curve step (-0.2, 0.2, 0.3): only -0.2->0.2
    assert m["curve_steering_oscillations"] == 1 and m["curve_steps"] == 3
    assert m["curve_oscillation_rate"] == pytest.approx(1 / 3)
    assert m["avg_lane_error"] == pytest.approx(1.6 / 6)
    assert m["curve_lane_error"] == pytest.approx(0.9 / 3)
    assert m["curve_steering_smoothness"] == pytest.approx((0.1 + 0.4 + 0.1) / 3)
    assert m["progress_m"] == pytest.approx(3.0) and m["outcome"] == "completed"


def test_a_straight_episode_has_no_curve_figures() -> None:
    m = _episode([0.0, 0.0], [False, False], [0.0, 0.0])
    assert m["curve_steps"] == 0 and m["curve_oscillation_rate"] == 0.0
    assert m["curve_lane_error"] == 0.0 and m["curve_steering_smoothness"] == 0.0
