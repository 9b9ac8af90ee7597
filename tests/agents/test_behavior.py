from __future__ import annotations

import dataclasses
import math
import random

import pytest
from hypothesis import given
from hypothesis import strategies as st

from asildrive.agents.behavior import (
    BehaviorAgent,
    BehaviorConfig,
    SlidingVariance,
    comfort_target_kmh,
    driving_quality,
    offset_variance,
)
from asildrive.messages import AgentName, Asil, DrivingMode, LaneGeometry, PerceptionState

CFG = BehaviorConfig()


def _offset(offset_m: float, curvature_1pm: float = 0.0) -> PerceptionState:
    lane = LaneGeometry(center_offset_m=offset_m, curvature_1pm=curvature_1pm)
    return dataclasses.replace(PerceptionState(), lane=lane)


def test_offset_variance_hand_computed() -> None:
    assert offset_variance([0.1, -0.1, 0.1, -0.1]) == pytest.approx(0.01)
    # [1, 2, 3]: mean 2, ((1 + 0 + 1) / 3)
    assert offset_variance([1.0, 2.0, 3.0]) == pytest.approx(2.0 / 3.0)
    assert offset_variance([5.0]) == 0.0
    assert offset_variance([]) == 0.0


def test_driving_quality_hand_computed() -> None:
    assert driving_quality(0.0, 0.05) == 1.0
    assert driving_quality(0.05, 0.05) == pytest.approx(math.exp(-1.0))  # 0.368
    assert driving_quality(0.09, 0.05) == pytest.approx(math.exp(-1.8))  # 0.165
    assert driving_quality(math.nan, 0.05) == 0.0


def test_sliding_variance_on_a_known_sequence() -> None:
    window = SlidingVariance(3)
    for x in (1.0, 2.0, 3.0):
        window.push(x)
    assert window.variance == pytest.approx(2.0 / 3.0)
    window.push(4.0)  # [2, 3, 4]
    assert window.variance == pytest.approx(2.0 / 3.0)
    window.push(10.0)  # [3, 4, 10]: mean 17/3, squares 64/9 + 25/9 + 169/9 = 258/9
    assert window.variance == pytest.approx(258.0 / 27.0)
    assert len(window) == 3


def test_sliding_variance_matches_the_direct_formula_on_a_long_run() -> None:
    rng = random.Random(0)
    window = SlidingVariance(40)
    samples = [rng.uniform(-1.5, 1.5) + 0.2 * math.sin(i / 7) for i in range(5000)]
    for x in samples:
        window.push(x)
    assert window.variance == pytest.approx(offset_variance(samples[-40:]), rel=1e-9)


def test_steady_driving_is_normal() -> None:
    agent = BehaviorAgent()
    for _ in range(40):
        rec = agent.recommend(_offset(0.2))
    assert rec.metrics["offset_variance"] == pytest.approx(0.0, abs=1e-12)
    assert rec.metrics["quality"] == pytest.approx(1.0)
    assert rec.mode is DrivingMode.NORMAL
    assert rec.target_speed_kmh == pytest.approx(30.0)
    assert rec.confidence == pytest.approx(0.6)
    assert (rec.agent, rec.asil) == (AgentName.BEHAVIOR, Asil.A)


def test_weaving_asks_for_comfort() -> None:
    agent = BehaviorAgent()
    for i in range(40):
        rec = agent.recommend(_offset(0.3 if i % 2 else -0.3))
    # variance 0.09 m^2 -> quality exp(-0.09 / 0.05) = 0.165 < 0.5
    assert rec.metrics["offset_variance"] == pytest.approx(0.09)
    assert rec.metrics["quality"] == pytest.approx(math.exp(-1.8))
    assert rec.mode is DrivingMode.COMFORT
    assert rec.target_speed_kmh == pytest.approx(24.0)  # 0.8 * 30 km/h
    assert rec.confidence == pytest.approx(0.5)


def test_window_forgets_old_weaving() -> None:
    agent = BehaviorAgent(BehaviorConfig(window_ticks=4))
    for x in (0.5, -0.5, 0.5, -0.5):
        agent.recommend(_offset(x))
    for _ in range(4):
        rec = agent.recommend(_offset(0.1))
    assert rec.mode is DrivingMode.NORMAL
    assert rec.metrics["window_samples"] == 4


def test_unknown_offset_is_poor_and_not_stored() -> None:
    agent = BehaviorAgent()
    agent.recommend(_offset(0.0))
    rec = agent.recommend(_offset(math.nan))
    assert rec.mode is DrivingMode.COMFORT
    assert rec.metrics["window_samples"] == 1
    assert not rec.metrics["offset_known"]


def test_comfort_curve_limit() -> None:
    # sqrt(1.5 m/s^2 / 0.015 1/m) = 10 m/s = 36 km/h
    assert comfort_target_kmh(50.0, False, 0.015, CFG) == pytest.approx(36.0)
    assert comfort_target_kmh(50.0, True, 0.0, CFG) == pytest.approx(40.0)
    assert comfort_target_kmh(50.0, False, math.nan, CFG) == pytest.approx(50.0)


def test_reset_clears_the_window() -> None:
    agent = BehaviorAgent()
    for i in range(10):
        agent.recommend(_offset(0.4 * (-1) ** i))
    agent.reset()
    assert agent.recommend(_offset(0.0)).metrics["window_samples"] == 1


@given(st.lists(st.from_type(PerceptionState), min_size=1, max_size=6))
def test_any_state_gives_a_sane_recommendation(states: list[PerceptionState]) -> None:
    # st.from_type fills every float field with st.floats(): NaN and +-inf included
    agent = BehaviorAgent(BehaviorConfig(window_ticks=3))
    for state in states:
        rec = agent.recommend(state)
        assert math.isfinite(rec.target_speed_kmh) and rec.target_speed_kmh >= 0.0
        assert math.isfinite(rec.steering_offset_m)
        assert 0.0 <= rec.confidence <= 1.0
        assert math.isfinite(rec.metrics["offset_variance"])
        assert 0.0 <= rec.metrics["quality"] <= 1.0
