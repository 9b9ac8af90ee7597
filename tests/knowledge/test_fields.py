"""The field registry and the object-derived scene facts, on hand-built states."""

from __future__ import annotations

import enum
import math
from typing import Any

import pytest

from asildrive.knowledge.fields import (
    BOOL,
    ENUM,
    FIELDS,
    NUMBER,
    scene_facts,
    valid_choices,
)
from asildrive.messages import (
    DetectedObject,
    Environment,
    LaneRelation,
    ObjectClass,
    PerceptionState,
    SensorFault,
    SensorHealth,
    TrafficLightInfo,
    TrafficLightState,
)

V, P, C, S = ObjectClass.VEHICLE, ObjectClass.PEDESTRIAN, ObjectClass.CYCLIST, ObjectClass.STATIC
EGO = LaneRelation.EGO_LANE


def obj(
    kind: ObjectClass,
    distance: float,
    bearing: float = 0.0,
    lane: LaneRelation = EGO,
    closing: float = 0.0,
    speed: float = 0.0,
    confidence: float = 0.9,
    on_crosswalk: bool = False,
) -> DetectedObject:
    return DetectedObject(kind, confidence, distance, closing, bearing, lane, on_crosswalk, speed)


def scene(*objects: DetectedObject, ego_kmh: float = 36.0, **kw: Any) -> dict[str, Any]:
    return scene_facts(PerceptionState(ego_speed_kmh=ego_kmh, objects=objects, **kw))


def read(name: str, state: PerceptionState) -> Any:
    return FIELDS[name].read(state, scene_facts(state))


# --- the registry --------------------------------------------------------------------------------


def test_every_field_reads_the_default_state() -> None:
    state = PerceptionState()
    facts = scene_facts(state)
    for name, field in FIELDS.items():
        assert field.name == name
        value = field.read(state, facts)
        if field.kind == NUMBER:
            assert isinstance(value, (int, float)) and not isinstance(value, bool), name
            assert value == value, name  # not NaN
        elif field.kind == BOOL:
            assert isinstance(value, bool), name
        else:
            assert field.kind == ENUM, name
            assert field.enum is not None, name
            assert isinstance(value, field.enum), name


def test_enum_fields_have_an_enum_and_others_do_not() -> None:
    for field in FIELDS.values():
        if field.kind == ENUM:
            assert isinstance(field.enum, type) and issubclass(field.enum, enum.Enum)
            assert valid_choices(field) == tuple(m.value for m in field.enum)
        else:
            assert field.enum is None
        assert field.doc


def test_number_fields_carry_a_unit() -> None:
    for field in FIELDS.values():
        assert (field.unit != "") == (field.kind == NUMBER), field.name


def test_valid_choices_of_light_state() -> None:
    assert valid_choices(FIELDS["light_state"]) == ("none", "red", "yellow", "green", "unknown")


def test_plain_fields_read_their_state_values() -> None:
    state = PerceptionState(
        ego_speed_kmh=45.0,
        environment=Environment(precipitation=70.0, is_night=True),
        traffic_light=TrafficLightInfo(TrafficLightState.RED, 12.0),
        sensors=SensorHealth(faults=(SensorFault.CAMERA_FROZEN, SensorFault.DELAYED_DATA)),
    )
    assert read("ego_speed_kmh", state) == 45.0
    assert read("speed_over_limit_kmh", state) == 15.0
    assert read("precipitation", state) == 70.0
    assert read("is_night", state) is True
    assert read("light_state", state) is TrafficLightState.RED
    assert read("light_distance_m", state) == 12.0
    assert read("fault_count", state) == 2.0
    assert read("camera_fault", state) is True
    assert read("lidar_fault", state) is False
    assert read("data_delayed", state) is True


# --- the lead vehicle ----------------------------------------------------------------------------


def test_no_objects_gives_inf_and_zero_counts() -> None:
    facts = scene()
    for name in (
        "lead_distance_m",
        "lead_speed_kmh",
        "time_gap_s",
        "ttc_s",
        "crossing_vehicle_distance_m",
        "oncoming_vehicle_distance_m",
        "pedestrian_distance_m",
        "cyclist_distance_m",
        "static_obstacle_distance_m",
    ):
        assert facts[name] == math.inf, name
    for name in ("vehicle_count", "pedestrian_count", "cyclist_count"):
        assert facts[name] == 0.0, name
    for name in ("pedestrian_in_path", "pedestrian_on_crosswalk", "cyclist_in_lane"):
        assert facts[name] is False, name
    assert facts["min_object_confidence"] == 1.0
    assert facts["lead_closing_speed_mps"] == 0.0


def test_lead_is_the_nearest_vehicle_ahead_in_the_ego_lane() -> None:
    facts = scene(
        obj(V, 30.0, closing=1.0, speed=5.0),
        obj(V, 12.0, bearing=10.0, closing=2.0, speed=8.0),
        obj(V, 5.0, bearing=180.0),  # behind
        obj(V, 6.0, bearing=75.0),  # |bearing| > 60
        obj(V, 7.0, bearing=-61.0),
        obj(V, 4.0, lane=LaneRelation.LEFT_LANE),  # other lane
        obj(V, 3.0, lane=LaneRelation.UNKNOWN),
    )
    assert facts["lead_distance_m"] == 12.0
    assert facts["lead_closing_speed_mps"] == 2.0
    assert facts["lead_speed_kmh"] == pytest.approx(28.8)


def test_lead_at_the_edge_of_ahead() -> None:
    assert scene(obj(V, 10.0, bearing=60.0))["lead_distance_m"] == 10.0
    assert scene(obj(V, 10.0, bearing=-60.0))["lead_distance_m"] == 10.0
    assert scene(obj(V, 10.0, bearing=60.5))["lead_distance_m"] == math.inf


def test_time_gap_is_lead_distance_over_ego_speed() -> None:
    # 20 m at 36 km/h = 10 m/s -> 2 s
    assert scene(obj(V, 20.0), ego_kmh=36.0)["time_gap_s"] == pytest.approx(2.0)
    assert scene(obj(V, 15.0), ego_kmh=54.0)["time_gap_s"] == pytest.approx(1.0)


def test_time_gap_standing_or_without_lead_is_inf() -> None:
    assert scene(obj(V, 20.0), ego_kmh=0.0)["time_gap_s"] == math.inf
    assert scene(obj(V, 20.0, lane=LaneRelation.RIGHT_LANE))["time_gap_s"] == math.inf


def test_ttc_is_front_distance_over_closing_speed() -> None:
    # lead 20 m closing at 5 m/s -> 4 s
    assert scene(obj(V, 20.0, closing=5.0))["ttc_s"] == pytest.approx(4.0)
    # a nearer free-space return (10 m) is what is hit first -> 2 s
    assert scene(obj(V, 20.0, closing=5.0), front_distance_m=10.0)["ttc_s"] == pytest.approx(2.0)


def test_ttc_not_closing_or_without_lead_is_inf() -> None:
    assert scene(obj(V, 20.0, closing=0.0))["ttc_s"] == math.inf
    assert scene(obj(V, 20.0, closing=-3.0))["ttc_s"] == math.inf
    assert scene(front_distance_m=5.0)["ttc_s"] == math.inf


def test_crossing_and_oncoming_vehicles() -> None:
    facts = scene(
        obj(V, 25.0, bearing=40.0, lane=LaneRelation.CROSSING),
        obj(V, 18.0, bearing=-30.0, lane=LaneRelation.CROSSING),
        obj(V, 40.0, bearing=5.0, lane=LaneRelation.ONCOMING),
    )
    assert facts["crossing_vehicle_distance_m"] == 18.0
    assert facts["oncoming_vehicle_distance_m"] == 40.0
    assert facts["lead_distance_m"] == math.inf


def test_vehicle_count_within_50_m_in_any_direction() -> None:
    facts = scene(
        obj(V, 10.0),
        obj(V, 50.0, bearing=170.0, lane=LaneRelation.LEFT_LANE),
        obj(V, 50.1),
        obj(V, 80.0),
    )
    assert facts["vehicle_count"] == 2.0


# --- vulnerable road users and obstacles ---------------------------------------------------------


def test_pedestrian_on_crosswalk_within_30_m_ahead() -> None:
    on = {"on_crosswalk": True, "lane": LaneRelation.CROSSING}
    assert scene(obj(P, 25.0, **on))["pedestrian_on_crosswalk"] is True
    assert scene(obj(P, 30.0, **on))["pedestrian_on_crosswalk"] is True
    assert scene(obj(P, 35.0, **on))["pedestrian_on_crosswalk"] is False
    assert scene(obj(P, 10.0, bearing=120.0, **on))["pedestrian_on_crosswalk"] is False
    assert scene(obj(P, 10.0, lane=LaneRelation.SIDEWALK))["pedestrian_on_crosswalk"] is False


@pytest.mark.parametrize(
    ("lane", "in_path"),
    [
        (LaneRelation.EGO_LANE, True),
        (LaneRelation.CROSSING, True),
        (LaneRelation.SIDEWALK, True),  # on the path's line: off the kerb, whatever the map says
        (LaneRelation.LEFT_LANE, False),
        (LaneRelation.UNKNOWN, True),  # no known lane, on the path's line: read at its worst
    ],
)
def test_pedestrian_in_path(lane: LaneRelation, in_path: bool) -> None:
    assert scene(obj(P, 40.0, lane=lane))["pedestrian_in_path"] is in_path


@pytest.mark.parametrize(("offset", "in_path"), [(0.0, True), (2.2, True), (3.0, False)])
def test_a_walker_beside_the_corridor_is_not_in_the_path(offset: float, in_path: bool) -> None:
    # 20 m ahead, standing in the ego lane, ``offset`` m left of the straight corridor's line
    bearing = math.degrees(math.atan2(offset, 20.0))
    walker = obj(P, math.hypot(20.0, offset), bearing=bearing, lane=LaneRelation.EGO_LANE)
    assert scene(walker)["pedestrian_in_path"] is in_path


def test_a_crosswalk_walker_counts_in_the_yield_band_of_a_turning_path() -> None:
    # the path turns right 10 m ahead; a walker on the crosswalk of the exit road, 4 m to the
    # right of the straight line's continuation, is on the path's line: in the yield band
    ahead = tuple((float(x), 0.0) for x in range(1, 11))
    path = ahead + tuple((10.0, -float(y)) for y in range(1, 20))
    bearing = -math.degrees(math.atan2(8.0, 10.0))
    on = obj(P, math.hypot(10.0, 8.0), bearing, LaneRelation.CROSSING, on_crosswalk=True)
    straight = scene(on)
    turning = scene(on, path=path)
    assert not straight["pedestrian_on_crosswalk"]  # 8 m right of a straight path: not its way
    assert turning["pedestrian_on_crosswalk"] and turning["pedestrian_in_path"]


def test_pedestrian_behind_is_not_in_path() -> None:
    facts = scene(obj(P, 5.0, bearing=-150.0))
    assert facts["pedestrian_in_path"] is False
    assert facts["pedestrian_distance_m"] == math.inf
    assert facts["pedestrian_count"] == 0.0  # one behind the car is no crowd it drives into
    assert scene(obj(P, 5.0, bearing=30.0))["pedestrian_count"] == 1.0


def test_pedestrian_near_road_and_distance() -> None:
    facts = scene(
        obj(P, 20.0, lane=LaneRelation.SIDEWALK),
        obj(P, 14.0, bearing=-20.0, lane=LaneRelation.SIDEWALK),
        obj(P, 45.0, lane=LaneRelation.SIDEWALK),
    )
    assert facts["pedestrian_near_road"] is True
    assert facts["pedestrian_distance_m"] == 14.0
    assert facts["pedestrian_count"] == 2.0
    assert scene(obj(P, 31.0, lane=LaneRelation.SIDEWALK))["pedestrian_near_road"] is False


def test_cyclist_in_lane() -> None:
    facts = scene(obj(C, 15.0), obj(C, 8.0, lane=LaneRelation.RIGHT_LANE), obj(C, 60.0))
    assert facts["cyclist_in_lane"] is True
    assert facts["cyclist_distance_m"] == 8.0
    assert facts["cyclist_count"] == 2.0
    assert scene(obj(C, 8.0, lane=LaneRelation.RIGHT_LANE))["cyclist_in_lane"] is False
    assert scene(obj(C, 8.0, bearing=100.0))["cyclist_in_lane"] is False


def test_static_obstacle_in_the_ego_lane_ahead() -> None:
    facts = scene(
        obj(S, 30.0), obj(S, 12.0, lane=LaneRelation.LEFT_LANE), obj(S, 5.0, bearing=90.0)
    )
    assert facts["static_obstacle_distance_m"] == 30.0
    assert facts["lead_distance_m"] == math.inf  # a static obstacle is no lead vehicle


def test_min_object_confidence_ahead_only() -> None:
    facts = scene(
        obj(V, 20.0, confidence=0.8),
        obj(P, 10.0, confidence=0.4, bearing=150.0),
        obj(C, 9.0, confidence=0.6),
    )
    assert facts["min_object_confidence"] == 0.6


def test_objects_with_nan_distance_and_traffic_lights_are_skipped() -> None:
    facts = scene(obj(V, math.nan), obj(ObjectClass.TRAFFIC_LIGHT, 10.0, confidence=0.1))
    assert facts["lead_distance_m"] == math.inf
    assert facts["vehicle_count"] == 0.0
    assert facts["min_object_confidence"] == 1.0  # skipped objects count for nothing


def test_scene_fields_read_scene_facts() -> None:
    state = PerceptionState(ego_speed_kmh=36.0, objects=(obj(V, 20.0, closing=5.0),))
    assert read("lead_distance_m", state) == 20.0
    assert read("time_gap_s", state) == pytest.approx(2.0)
    assert read("ttc_s", state) == pytest.approx(4.0)


# --- unknown inputs must not look safe -----------------------------------------------------------


def _unknown(value: Any) -> bool:
    return value is None or value != value


def test_time_gap_with_unknown_ego_speed_is_unknown() -> None:
    assert _unknown(scene(obj(V, 5.0), ego_kmh=math.nan)["time_gap_s"])


def test_ttc_with_unknown_closing_speed_is_unknown() -> None:
    assert _unknown(scene(obj(V, 5.0, closing=math.nan))["ttc_s"])


def test_unknown_lead_closing_speed_itself_is_unknown() -> None:
    assert _unknown(scene(obj(V, 5.0, closing=math.nan))["lead_closing_speed_mps"])


def test_unknown_front_distance_gives_unknown_ttc() -> None:
    facts = scene(obj(V, 20.0, closing=5.0), front_distance_m=math.nan)
    assert _unknown(facts["ttc_s"])


def test_a_walker_in_the_path_beside_the_bumper_is_ahead_whatever_its_bearing() -> None:
    """On the crosswalk just in front of the bumper, 75 deg off the heading (walking across):
    it was not "ahead" (+-60 deg) and released rule 20 (town_01 seed 1)."""
    on = {"on_crosswalk": True, "lane": LaneRelation.CROSSING, "speed": 1.4}
    facts = scene(obj(P, 4.0, bearing=-75.0, **on), ego_kmh=0.0)
    assert facts["pedestrian_on_crosswalk"] is True and facts["pedestrian_in_path"] is True
    assert facts["pedestrian_path_distance_m"] == 4.0


def test_the_in_path_distance_is_the_walker_in_the_path_not_the_nearest_one() -> None:
    on_sidewalk = obj(P, 5.0, bearing=-40.0, lane=LaneRelation.SIDEWALK)  # 3.2 m right: beside
    in_lane = obj(P, 30.0)
    facts = scene(on_sidewalk, in_lane)
    assert facts["pedestrian_distance_m"] == 5.0
    assert facts["pedestrian_path_distance_m"] == 30.0
