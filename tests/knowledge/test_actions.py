"""Rule actions: parsing (with defaults and checks) and compiled effects (hand-computed)."""

from __future__ import annotations

import math
from typing import Any

import pytest

from asildrive.defaults import UNKNOWN_SPEED_LIMIT_KMH
from asildrive.knowledge.actions import (
    ACTIONS,
    Action,
    Effect,
    compile_action,
    parse_action,
)
from asildrive.messages import DrivingMode


def parsed(raw: Any) -> Action:
    action, problems = parse_action(raw)
    assert problems == []
    assert action is not None
    return action


def problems_of(raw: Any) -> list[str]:
    action, problems = parse_action(raw)
    assert action is None
    assert problems
    return problems


def effect(raw: Any, **facts: Any) -> Effect:
    """Compile ``raw`` over a facts vector holding exactly the fields the action reads."""
    action = parsed(raw)
    names = sorted(action.fields())
    index = {name: i for i, name in enumerate(names)}
    values = {"speed_limit_kmh": 30.0, **facts}
    return compile_action(action, index)([values[name] for name in names])


# --- parse_action --------------------------------------------------------------------------------


def test_bare_type_name() -> None:
    action = parsed("stop")
    assert action.type == "stop"
    assert action.params == {}
    assert action.mode is DrivingMode.DEFENSIVE
    assert action.is_stop


def test_emergency_stop_defaults() -> None:
    action = parsed({"type": "emergency_stop"})
    assert action.mode is DrivingMode.EMERGENCY
    assert action.is_stop


def test_stop_before_defaults_filled() -> None:
    action = parsed({"type": "stop_before", "distance": "light_distance_m"})
    assert action.params == {"distance": "light_distance_m", "margin_m": 2.0, "decel_mps2": 2.5}
    assert action.mode is DrivingMode.DEFENSIVE
    assert action.is_stop
    assert action.fields() == {"speed_limit_kmh", "light_distance_m"}


def test_stop_before_overrides() -> None:
    action = parsed({"type": "stop_before", "distance": "crosswalk_distance_m", "margin_m": 3})
    assert action.params["margin_m"] == 3
    assert action.params["decel_mps2"] == 2.5


@pytest.mark.parametrize("distance", ["ego_speed_kmh", "ttc_s", "no_such_field", 12, None])
def test_stop_before_distance_must_be_a_distance_field(distance: Any) -> None:
    problems = problems_of({"type": "stop_before", "distance": distance})
    assert any("distance" in p for p in problems)


def test_speed_factor() -> None:
    action = parsed({"type": "speed_factor", "factor": 0.5})
    assert action.params == {"factor": 0.5}
    assert action.mode is DrivingMode.CAUTIOUS
    assert not action.is_stop
    assert action.fields() == {"speed_limit_kmh"}


def test_speed_factor_one_is_allowed() -> None:
    assert parsed({"type": "speed_factor", "factor": 1}).params["factor"] == 1


def test_speed_factor_required() -> None:
    assert problems_of({"type": "speed_factor"}) == ["action 'speed_factor' needs 'factor'"]


@pytest.mark.parametrize("factor", [1.5, 0, -0.5, math.nan, math.inf, True, "0.5"])
def test_bad_factor(factor: Any) -> None:
    problems = problems_of({"type": "speed_factor", "factor": factor})
    assert any("'factor' must" in p for p in problems)


def test_factor_above_one_message() -> None:
    assert problems_of({"type": "speed_factor", "factor": 1.5}) == ["'factor' must be in (0, 1]"]


def test_speed_cap() -> None:
    assert parsed({"type": "speed_cap", "kmh": 20}).params == {"kmh": 20}
    assert problems_of({"type": "speed_cap"}) == ["action 'speed_cap' needs 'kmh'"]
    assert problems_of({"type": "speed_cap", "kmh": -5}) == ["'kmh' must be a positive number"]


def test_time_gap_defaults() -> None:
    action = parsed({"type": "time_gap", "time_gap_s": 2.0})
    assert action.params == {"time_gap_s": 2.0, "standstill_m": 4.0}
    assert action.mode is DrivingMode.DEFENSIVE
    assert action.fields() == {"speed_limit_kmh", "lead_distance_m"}
    assert problems_of({"type": "time_gap"}) == ["action 'time_gap' needs 'time_gap_s'"]


def test_yield_defaults() -> None:
    action = parsed("yield")
    assert action.params == {"speed_kmh": 10.0}
    assert action.mode is DrivingMode.DEFENSIVE


def test_lateral_offset() -> None:
    action = parsed({"type": "lateral_offset", "offset_m": -0.5})
    assert action.params == {"offset_m": -0.5, "factor": 1.0}
    assert problems_of({"type": "lateral_offset"}) == ["action 'lateral_offset' needs 'offset_m'"]
    assert any("[-1.5, 1.5]" in p for p in problems_of({"type": "lateral_offset", "offset_m": 2}))


def test_unknown_parameter() -> None:
    problems = problems_of({"type": "speed_factor", "factor": 0.5, "colour": "red"})
    assert problems == ["action 'speed_factor' has no parameter 'colour' (takes: factor)"]


def test_unknown_parameter_for_an_action_without_parameters() -> None:
    assert problems_of({"type": "stop", "factor": 0.5}) == [
        "action 'stop' has no parameter 'factor' (takes: -)"
    ]


def test_mode_override() -> None:
    action = parsed({"type": "speed_factor", "factor": 0.5, "mode": "minimal_risk"})
    assert action.mode is DrivingMode.MINIMAL_RISK
    assert parsed({"type": "stop", "mode": "emergency"}).mode is DrivingMode.EMERGENCY


def test_unknown_mode() -> None:
    problems = problems_of({"type": "stop", "mode": "panic"})
    assert len(problems) == 1
    assert "unknown mode 'panic'" in problems[0]
    for mode in DrivingMode:
        assert mode.value in problems[0]


@pytest.mark.parametrize("kind", ["horn", "flash_lights", "honk", "hazard_lights"])
def test_unsupported_actions_are_rejected(kind: str) -> None:
    for raw in (kind, {"type": kind}):
        problems = problems_of(raw)
        assert len(problems) == 1
        assert "unsupported" in problems[0]
        assert repr(kind) in problems[0]
        for supported in ACTIONS:
            assert supported in problems[0]


def test_unknown_action_type() -> None:
    problems = problems_of({"type": "teleport"})
    assert "unknown action type 'teleport'" in problems[0]
    assert "speed_factor" in problems[0]
    assert "unsupported" not in problems[0]


@pytest.mark.parametrize("raw", [42, None, [], {"factor": 0.5}, {"type": 3}])
def test_action_must_be_a_mapping_with_a_type(raw: Any) -> None:
    assert problems_of(raw) == ["action must be a mapping with a 'type'"]


def test_several_problems_are_all_reported() -> None:
    problems = problems_of({"type": "speed_factor", "factor": 2, "x": 1, "mode": "zzz"})
    assert len(problems) == 3


def test_canonical_depends_on_params_and_mode() -> None:
    a = parsed({"type": "speed_factor", "factor": 0.5})
    assert a.canonical() == parsed({"factor": 0.5, "type": "speed_factor"}).canonical()
    assert a.canonical() != parsed({"type": "speed_factor", "factor": 0.6}).canonical()
    assert (
        a.canonical()
        != parsed({"type": "speed_factor", "factor": 0.5, "mode": "normal"}).canonical()
    )


# --- compile_action ------------------------------------------------------------------------------


def test_speed_factor_times_the_limit() -> None:
    assert effect({"type": "speed_factor", "factor": 0.5}) == Effect(15.0)
    assert (
        effect({"type": "speed_factor", "factor": 0.5}, speed_limit_kmh=50.0).target_speed_kmh == 25
    )


@pytest.mark.parametrize("limit", [None, math.inf])
def test_unknown_limit_uses_the_default(limit: Any) -> None:
    e = effect({"type": "speed_factor", "factor": 0.5}, speed_limit_kmh=limit)
    assert e.target_speed_kmh == pytest.approx(0.5 * UNKNOWN_SPEED_LIMIT_KMH)


@pytest.mark.parametrize(("kmh", "limit", "target"), [(50, 30, 30), (20, 30, 20), (20, 10, 10)])
def test_speed_cap_never_above_the_limit(kmh: float, limit: float, target: float) -> None:
    e = effect({"type": "speed_cap", "kmh": kmh}, speed_limit_kmh=limit)
    assert e.target_speed_kmh == target
    assert not e.stop
    assert e.mode is DrivingMode.CAUTIOUS


def test_stop_and_emergency_stop_effects() -> None:
    assert effect("stop") == Effect(0.0, stop=True, mode=DrivingMode.DEFENSIVE)
    e = effect("emergency_stop")
    assert e == Effect(0.0, stop=True, emergency=True, mode=DrivingMode.EMERGENCY)


def test_stop_before_profile_hand_computed() -> None:
    # sqrt(2 * 2.5 m/s^2 * (22 m - 2 m)) = 10 m/s = 36 km/h
    raw = {"type": "stop_before", "distance": "light_distance_m"}
    e = effect(raw, light_distance_m=22.0)
    assert e.target_speed_kmh == pytest.approx(math.sqrt(2 * 2.5 * 20) * 3.6)
    assert e.target_speed_kmh == pytest.approx(36.0)
    assert not e.stop
    assert e.mode is DrivingMode.DEFENSIVE


def test_stop_before_profile_uses_its_parameters() -> None:
    # sqrt(2 * 4 * (12 - 4)) = 8 m/s = 28.8 km/h
    raw = {"type": "stop_before", "distance": "light_distance_m", "margin_m": 4, "decel_mps2": 4}
    assert effect(raw, light_distance_m=12.0).target_speed_kmh == pytest.approx(28.8)


def test_stop_before_profile_decreases_towards_the_line() -> None:
    raw = {"type": "stop_before", "distance": "light_distance_m"}
    speeds = [effect(raw, light_distance_m=d).target_speed_kmh for d in (40.0, 20.0, 10.0, 5.0)]
    assert speeds == sorted(speeds, reverse=True)


@pytest.mark.parametrize("distance", [2.0, 1.0, 0.0, -3.0, 2.001])
def test_stop_before_at_or_below_the_margin_is_a_stop(distance: float) -> None:
    raw = {"type": "stop_before", "distance": "light_distance_m"}
    e = effect(raw, light_distance_m=distance)
    assert e.stop
    assert e.target_speed_kmh == 0.0
    assert not e.emergency


def test_stop_before_unknown_distance_is_a_stop() -> None:
    raw = {"type": "stop_before", "distance": "crosswalk_distance_m"}
    e = effect(raw, crosswalk_distance_m=None)
    assert e.stop
    assert e.target_speed_kmh == 0.0


def test_time_gap_law_capped_by_the_limit() -> None:
    # (24 m - 4 m) / 2 s = 10 m/s = 36 km/h
    raw = {"type": "time_gap", "time_gap_s": 2.0}
    assert effect(raw, lead_distance_m=24.0, speed_limit_kmh=50.0).target_speed_kmh == (
        pytest.approx(36.0)
    )
    assert effect(raw, lead_distance_m=24.0, speed_limit_kmh=30.0).target_speed_kmh == 30.0
    e = effect(raw, lead_distance_m=3.0, speed_limit_kmh=50.0)
    assert e.target_speed_kmh == 0.0
    assert e.mode is DrivingMode.DEFENSIVE


def test_time_gap_standstill_parameter() -> None:
    # (24 m - 9 m) / 1.5 s = 10 m/s = 36 km/h
    raw = {"type": "time_gap", "time_gap_s": 1.5, "standstill_m": 9}
    e = effect(raw, lead_distance_m=24.0, speed_limit_kmh=50.0)
    assert e.target_speed_kmh == pytest.approx(36.0)


def test_time_gap_without_lead_is_the_limit() -> None:
    raw = {"type": "time_gap", "time_gap_s": 2.0}
    assert effect(raw, lead_distance_m=math.inf, speed_limit_kmh=50.0).target_speed_kmh == 50.0


def test_time_gap_unknown_lead_is_half_the_limit() -> None:
    raw = {"type": "time_gap", "time_gap_s": 2.0}
    assert effect(raw, lead_distance_m=None, speed_limit_kmh=50.0).target_speed_kmh == 25.0
    assert effect(raw, lead_distance_m=None, speed_limit_kmh=None).target_speed_kmh == 15.0


def test_yield_creeps_at_most_at_the_limit() -> None:
    assert effect("yield").target_speed_kmh == 10.0
    assert effect({"type": "yield", "speed_kmh": 5}).target_speed_kmh == 5.0
    assert effect("yield", speed_limit_kmh=6.0).target_speed_kmh == 6.0


def test_lateral_offset_carries_offset_and_factor() -> None:
    e = effect({"type": "lateral_offset", "offset_m": 0.5})
    assert e == Effect(30.0, offset_m=0.5, mode=DrivingMode.CAUTIOUS)
    e = effect({"type": "lateral_offset", "offset_m": -0.8, "factor": 0.5}, speed_limit_kmh=50.0)
    assert e.offset_m == -0.8
    assert e.target_speed_kmh == 25.0


def test_compiled_action_reads_the_slot_of_its_field() -> None:
    action = parsed({"type": "stop_before", "distance": "light_distance_m"})
    f = compile_action(action, {"speed_limit_kmh": 0, "light_distance_m": 2, "other": 1})
    assert f([30.0, 0.0, 22.0]).target_speed_kmh == pytest.approx(36.0)
    assert f([30.0, 22.0, 0.0]).stop


def test_effect_mode_follows_the_override() -> None:
    e = effect({"type": "speed_factor", "factor": 0.5, "mode": "defensive"})
    assert e.mode is DrivingMode.DEFENSIVE


# --- approach ------------------------------------------------------------------------------------


def test_approach_reaches_its_speed_at_the_point_and_never_stops() -> None:
    raw = {"type": "approach", "distance": "intersection_distance_m", "factor": 0.5}
    at = effect(raw, intersection_distance_m=0.0)
    assert at.target_speed_kmh == pytest.approx(15.0) and not at.stop
    # 10 m before it: sqrt((15 / 3.6)^2 + 2 * 2 * 10) m/s = 7.6 m/s = 27.5 km/h
    near = effect(raw, intersection_distance_m=10.0).target_speed_kmh
    assert near == pytest.approx(math.sqrt((15 / 3.6) ** 2 + 40.0) * 3.6)
    assert effect(raw, intersection_distance_m=40.0).target_speed_kmh == pytest.approx(30.0)


def test_approach_with_an_unknown_distance_is_at_the_point() -> None:
    raw = {"type": "approach", "distance": "intersection_distance_m", "factor": 0.5}
    assert effect(raw, intersection_distance_m=None).target_speed_kmh == pytest.approx(15.0)
