"""Leaderboard 2.0 / 2.1 penalties, driving score, success and infractions per km."""

from __future__ import annotations

import pytest

from asildrive.evaluation.leaderboard.score import (
    PENALTIES_20,
    WEIGHTS_21,
    driving_score,
    infractions_per_km,
    km_driven,
    penalty_20,
    penalty_21,
    success,
)


@pytest.mark.parametrize(
    ("kind", "factor"),
    [
        ("pedestrian", 0.50),
        ("vehicle", 0.60),
        ("static", 0.65),
        ("red_light", 0.70),
        ("stop_sign", 0.80),
        ("scenario_timeout", 0.70),
        ("yield_emergency", 0.70),
    ],
)
def test_each_2_0_penalty(kind: str, factor: float) -> None:
    assert PENALTIES_20[kind] == factor
    assert penalty_20({kind: 1}) == pytest.approx(factor)
    assert penalty_20({kind: 2}) == pytest.approx(factor * factor)


def test_2_0_penalties_multiply() -> None:
    assert penalty_20({"vehicle": 1, "red_light": 1}) == pytest.approx(0.42)
    assert penalty_20({}) == 1.0
    # Counted, not penalised: blocked, route deviation, route timeout.
    assert penalty_20({"blocked": 1, "route_deviation": 1, "route_timeout": 1}) == 1.0


def test_2_0_outside_route_lanes() -> None:
    assert penalty_20({}, outside_lanes_pct=10.0) == pytest.approx(0.9)


def test_2_0_published_minimum_speed_case() -> None:
    p = penalty_20({}, min_speed_pcts=[89.22, 79.46])
    # (1 - 0.3 * 0.1078) * (1 - 0.3 * 0.2054) = 0.96766 * 0.93838
    assert round(p, 6) == 0.908033


def test_minimum_speed_checkpoints_at_or_above_100_are_no_penalty() -> None:
    assert penalty_20({}, min_speed_pcts=[100.0, 140.0]) == 1.0
    assert penalty_21({}, min_speed_pcts=[100.0, 140.0]) == 1.0


def test_2_1_additive_penalty_on_a_mixed_case() -> None:
    counts = {"vehicle": 1, "red_light": 2, "stop_sign": 1, "blocked": 1}
    p = penalty_21(counts, outside_lanes_pct=10.0, min_speed_pcts=[80.0])
    # 0.9 / (1 + 0.7 + 2 * 0.4 + 0.25 + 0.4 * (1 - 0.8)) = 0.9 / 2.83
    assert p == pytest.approx(0.9 / 2.83)
    assert penalty_21({"pedestrian": 1}) == pytest.approx(0.5)
    assert WEIGHTS_21["static"] == 0.6 and WEIGHTS_21["scenario_timeout"] == 0.4


def test_driving_score() -> None:
    assert driving_score(80.0, 0.5) == 40.0
    assert driving_score(100.0, penalty_20({"vehicle": 1})) == pytest.approx(60.0)


def test_unknown_kind_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown"):
        penalty_20({"collision": 1})


def test_success_allows_minimum_speed_only() -> None:
    assert success(100.0, {"min_speed": 2})
    assert not success(99.5, {})
    assert not success(100.0, {"red_light": 1})
    assert not success(100.0, {"route_timeout": 1})
    assert not success(100.0, {}, outside_lanes_pct=1.0)


def test_infractions_per_km() -> None:
    km = km_driven([2000.0, 1000.0], [50.0, 100.0])  # 1 km + 1 km
    assert km == pytest.approx(2.0)
    rates = infractions_per_km({"vehicle": 3, "red_light": 1}, km)
    assert rates["vehicle"] == pytest.approx(1.5) and rates["red_light"] == pytest.approx(0.5)
    assert rates["pedestrian"] == 0.0
    assert infractions_per_km({"vehicle": 1}, 0.0)["vehicle"] == pytest.approx(1000.0)
