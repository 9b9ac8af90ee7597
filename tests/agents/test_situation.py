from __future__ import annotations

import dataclasses
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from asildrive.agents.situation import (
    OddConfig,
    SituationAgent,
    SituationConfig,
    classify_odd,
    collision_probability,
    odd_violations,
    situation_risk,
)
from asildrive.messages import (
    AgentName,
    Asil,
    DrivingMode,
    Environment,
    OddStatus,
    PerceptionState,
    RoadInfo,
    RoadType,
    ScenarioCategory,
    SensorFault,
    SensorHealth,
    Visibility,
)

ODD = OddConfig()
CFG = SituationConfig()


def _state(**changes: object) -> PerceptionState:
    return dataclasses.replace(PerceptionState(), **changes)


@pytest.mark.parametrize(
    ("n", "status"),
    [
        (0, OddStatus.NORMAL),
        (1, OddStatus.EDGE_CASE),
        (2, OddStatus.DEGRADED),
        (3, OddStatus.OUT_OF_ODD),
        (8, OddStatus.OUT_OF_ODD),
    ],
)
def test_classify_odd_boundaries(n: int, status: OddStatus) -> None:
    assert classify_odd(n, ODD) is status


def test_classify_odd_uses_config_thresholds() -> None:
    strict = OddConfig(edge_case_violations=1, degraded_violations=1, out_of_odd_violations=2)
    assert classify_odd(1, strict) is OddStatus.DEGRADED
    assert classify_odd(2, strict) is OddStatus.OUT_OF_ODD


def test_bad_thresholds_rejected() -> None:
    with pytest.raises(ValueError):
        OddConfig(degraded_violations=4)


def test_default_state_is_inside_the_odd() -> None:
    assert odd_violations(PerceptionState(), ODD) == ()


@pytest.mark.parametrize(
    ("changes", "name"),
    [
        ({"ego_speed_kmh": 35.1}, "speed"),  # limit 30 + tolerance 5
        ({"environment": Environment(precipitation=50.1)}, "weather"),
        ({"environment": Environment(fog_density=40.1)}, "weather"),
        ({"environment": Environment(fog_density=90.0, fog_distance_m=20.0)}, "weather"),
        ({"visibility": Visibility(range_m=49.9)}, "weather"),
        ({"environment": Environment(is_night=True)}, "lighting"),
        ({"environment": Environment(sun_altitude_deg=-0.1)}, "lighting"),
        ({"road": RoadInfo(road_type=RoadType.HIGHWAY)}, "road_type"),
        ({"sensors": SensorHealth(faults=(SensorFault.LIDAR_DROPOUT,))}, "sensor_health"),
        ({"road": RoadInfo(traffic_density=0.71)}, "traffic_density"),
    ],
)
def test_each_violation(changes: dict[str, object], name: str) -> None:
    assert odd_violations(_state(**changes), ODD) == (name,)


def test_fog_that_starts_beyond_50_m_is_no_weather_violation() -> None:
    # CARLA's ClearNight: density 60 from 75 m on (its 70 m headlight range is the visibility)
    env = Environment(fog_density=60.0, fog_distance_m=75.0, is_night=True)
    assert odd_violations(_state(environment=env), ODD) == ("lighting",)


def test_the_perception_limitation_is_not_a_sensor_fault() -> None:
    # the weather's share of L_perception is the weather factor's; sensor health is the faults
    assert odd_violations(_state(sensors=SensorHealth(perception_limitation=1.0)), ODD) == ()


def test_values_at_the_thresholds_are_inside() -> None:
    state = _state(
        ego_speed_kmh=35.0,
        environment=Environment(precipitation=50.0, fog_density=40.0, sun_altitude_deg=0.0),
        visibility=Visibility(range_m=50.0),
        road=RoadInfo(road_type=RoadType.RESIDENTIAL, traffic_density=0.7),
        sensors=SensorHealth(perception_limitation=0.9),
    )
    assert odd_violations(state, ODD) == ()


def test_unknown_values_count_as_violations() -> None:
    state = _state(
        ego_speed_kmh=math.nan,
        environment=Environment(precipitation=math.nan, fog_density=math.inf),
        visibility=Visibility(range_m=math.nan),
        road=RoadInfo(traffic_density=math.nan),
    )
    assert odd_violations(state, ODD) == (
        "speed",
        "weather",
        "traffic_density",
    )
    assert odd_violations(_state(road=RoadInfo(speed_limit_kmh=math.nan)), ODD) == ("speed",)


def test_collision_probability_hand_computed() -> None:
    # 36 km/h = 10 m/s, 20 m -> ttc 2 s; horizon 5 s -> p = 1 - 2/5 = 0.6
    assert collision_probability(20.0, 36.0, 5.0) == pytest.approx(0.6)
    assert collision_probability(100.0, 36.0, 5.0) == 0.0  # ttc 10 s beyond the horizon
    assert collision_probability(0.0, 36.0, 5.0) == 1.0
    assert collision_probability(-3.0, 36.0, 5.0) == 1.0
    assert collision_probability(20.0, 0.0, 5.0) == 0.0  # standing
    assert collision_probability(20.0, -10.0, 5.0) == 0.0  # reversing
    assert collision_probability(math.nan, 36.0, 5.0) == 1.0
    assert collision_probability(20.0, math.inf, 5.0) == 1.0


def test_situation_risk_hand_computed() -> None:
    # 0.5 * 0.6 + 0.15 * 1 + 0.1 + 0.1 * 0.2 = 0.3 + 0.15 + 0.1 + 0.02
    assert situation_risk(0.6, 1, 0.1, 0.2, CFG) == pytest.approx(0.57)
    assert situation_risk(0.0, 0, 0.0, 0.0, CFG) == 0.0
    assert situation_risk(1.0, 5, 0.3, 1.0, CFG) == 1.0  # capped
    # unknown inputs at their worst: 0.5 * 1 + 0 + 0 + 0.1 * 1
    assert situation_risk(math.nan, 0, 0.0, math.nan, CFG) == pytest.approx(0.6)


def test_agent_hand_computed_edge_case() -> None:
    state = _state(
        ego_speed_kmh=36.0,
        front_distance_m=20.0,
        environment=Environment(precipitation=60.0),
        road=RoadInfo(
            speed_limit_kmh=50.0, traffic_density=0.2, scenario=ScenarioCategory.INTERSECTION
        ),
    )
    rec = SituationAgent().recommend(state)
    # p = 0.6, one violation, intersection 0.1, density 0.2 -> risk 0.57 (as above)
    assert rec.metrics["situation_risk"] == pytest.approx(0.57)
    assert rec.metrics["odd_status"] == "edge_case"
    assert rec.metrics["violations"] == "weather"
    # 50 km/h * min(0.8, 1 - 0.5 * 0.57 = 0.715)
    assert rec.target_speed_kmh == pytest.approx(35.75)
    assert rec.mode is DrivingMode.CAUTIOUS
    assert not rec.stop
    assert rec.confidence == pytest.approx(0.85)
    assert (rec.agent, rec.asil) == (AgentName.SITUATION, Asil.C)


def test_degraded_uses_the_class_factor() -> None:
    state = _state(environment=Environment(precipitation=80.0, is_night=True))
    rec = SituationAgent().recommend(state)
    # risk = 0.15 * 2 + 0.1 * 0.2 = 0.32 -> min(0.6, 1 - 0.16) = 0.6 -> 0.6 * 30 km/h
    assert rec.metrics["odd_status"] == "degraded"
    assert rec.metrics["situation_risk"] == pytest.approx(0.32)
    assert rec.target_speed_kmh == pytest.approx(18.0)
    assert rec.mode is DrivingMode.CAUTIOUS


def test_normal_reduces_the_limit_by_the_risk() -> None:
    rec = SituationAgent().recommend(PerceptionState())
    # risk = 0.1 * 0.2 = 0.02 -> 30 km/h * (1 - 0.5 * 0.02)
    assert rec.metrics["odd_status"] == "normal"
    assert rec.target_speed_kmh == pytest.approx(29.7)
    assert rec.mode is DrivingMode.NORMAL


def test_weather_is_one_odd_factor() -> None:
    state = _state(
        environment=Environment(precipitation=80.0, fog_density=80.0),
        visibility=Visibility(range_m=20.0),
    )
    assert odd_violations(state, ODD) == ("weather",)


def test_out_of_odd_stops_with_veto_confidence() -> None:
    state = _state(
        environment=Environment(precipitation=80.0, fog_density=80.0, is_night=True),
        sensors=SensorHealth(faults=(SensorFault.CAMERA_DROPOUT,)),
    )
    rec = SituationAgent().recommend(state)
    assert rec.metrics["odd_status"] == "out_of_odd"
    assert rec.metrics["n_violations"] == 3
    assert rec.stop
    assert rec.confidence > 0.8
    assert rec.target_speed_kmh == 0.0
    assert rec.mode is DrivingMode.MINIMAL_RISK


def test_memory_tracks_the_class_and_resets() -> None:
    agent = SituationAgent()
    rainy = _state(environment=Environment(precipitation=80.0))
    assert agent.recommend(PerceptionState()).metrics["ticks_in_status"] == 1
    assert agent.recommend(PerceptionState()).metrics["ticks_in_status"] == 2
    rec = agent.recommend(rainy)
    assert rec.metrics["ticks_in_status"] == 1
    assert any("normal -> edge_case" in line for line in rec.reasoning)
    agent.reset()
    assert agent.recommend(PerceptionState()).metrics["ticks_in_status"] == 1


@given(st.lists(st.from_type(PerceptionState), min_size=1, max_size=4))
def test_any_state_gives_a_sane_recommendation(states: list[PerceptionState]) -> None:
    # st.from_type fills every float field with st.floats(): NaN and +-inf included
    agent = SituationAgent()
    for state in states:
        rec = agent.recommend(state)
        assert math.isfinite(rec.target_speed_kmh) and rec.target_speed_kmh >= 0.0
        assert math.isfinite(rec.steering_offset_m)
        assert 0.0 <= rec.confidence <= 1.0
        assert 0.0 <= rec.metrics["situation_risk"] <= 1.0
        assert rec.stop == (rec.metrics["odd_status"] == "out_of_odd")
