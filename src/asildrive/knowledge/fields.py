"""The facts a rule condition may name: each a typed, unit-carrying view of PerceptionState.

Rule conditions are typed against this registry at parse time, so a condition can only read the
fields declared here, compare numbers with numbers and Enum fields with their own values.
Object-derived facts (nearest lead, pedestrian, cyclist ...) are computed once per state by
:func:`scene_facts`; ``inf`` means "no such object", ``None`` (from NaN) means "unknown".
"""

from __future__ import annotations

import dataclasses
import enum
import math
from collections.abc import Callable, Mapping
from typing import Any

from asildrive.corridor import crosswalk_pass_m, vru_in_path
from asildrive.messages import (
    JunctionControl,
    LaneRelation,
    ObjectClass,
    PerceptionState,
    RoadType,
    ScenarioCategory,
    SensorFault,
    TrafficLightState,
    WeatherTrend,
)
from asildrive.numeric import kmh_to_mps

NUMBER = "number"
BOOL = "bool"
ENUM = "enum"

INF = math.inf
NAN = math.nan
LEAD_MATCH_M = 2.0  # [m] a lead this close to the front distance is what it measures
AHEAD_BEARING_DEG = 60.0  # objects within +-60 deg of the heading count as "ahead"
NEAR_RANGE_M = 30.0  # pedestrians/cyclists ahead counted as "near" within this range
VEHICLE_COUNT_RANGE_M = 50.0
MOVING_MPS = 0.5  # [m/s] a crossing vehicle slower than this is waiting, not arriving
ARRIVING_MPS = 0.3  # [m/s] ... and one closing slower than this is not coming towards the ego
CROSSWALK_RANGE_M = 30.0  # a pedestrian on a crosswalk within this range matters


@dataclasses.dataclass(frozen=True, slots=True)
class Field:
    """One fact: its name in conditions, type, unit and how to read it."""

    name: str
    kind: str  # NUMBER, BOOL or ENUM
    unit: str
    doc: str
    read: Callable[[PerceptionState, Mapping[str, Any]], Any]
    enum: type[enum.Enum] | None = None


def _num(name: str, unit: str, doc: str, read: Callable[..., Any]) -> Field:
    return Field(name, NUMBER, unit, doc, read)


def _bool(name: str, doc: str, read: Callable[..., Any]) -> Field:
    return Field(name, BOOL, "", doc, read)


def _enum(name: str, cls: type[enum.Enum], doc: str, read: Callable[..., Any]) -> Field:
    return Field(name, ENUM, "", doc, read, cls)


def _scene(key: str) -> Callable[[PerceptionState, Mapping[str, Any]], Any]:
    return lambda _s, scene: scene[key]


def _has_fault(*faults: SensorFault) -> Callable[[PerceptionState, Mapping[str, Any]], bool]:
    return lambda s, _scene: any(f in faults for f in s.sensors.faults)


_FIELDS: tuple[Field, ...] = (
    # ego and road
    _num("ego_speed_kmh", "km/h", "ego speed", lambda s, _: s.ego_speed_kmh),
    _num("speed_limit_kmh", "km/h", "legal limit", lambda s, _: s.road.speed_limit_kmh),
    _num(
        "speed_over_limit_kmh",
        "km/h",
        "ego speed minus limit",
        lambda s, _: s.ego_speed_kmh - s.road.speed_limit_kmh,
    ),
    _enum("road_type", RoadType, "road class", lambda s, _: s.road.road_type),
    _num("traffic_density", "1", "0 empty .. 1 jammed", lambda s, _: s.road.traffic_density),
    _enum("scenario", ScenarioCategory, "scenario category", lambda s, _: s.road.scenario),
    # free space
    _num("front_distance_m", "m", "nearest obstacle ahead", lambda s, _: s.front_distance_m),
    _num("front_left_distance_m", "m", "front-left sector", lambda s, _: s.front_left_distance_m),
    _num(
        "front_right_distance_m", "m", "front-right sector", lambda s, _: s.front_right_distance_m
    ),
    # lane geometry
    _num("center_offset_m", "m", "> 0 left of centre", lambda s, _: s.lane.center_offset_m),
    _num("curvature_1pm", "1/m", "> 0 left bend", lambda s, _: s.lane.curvature_1pm),
    _num("heading_error_rad", "rad", "> 0 pointing left", lambda s, _: s.lane.heading_error_rad),
    _num("lane_width_m", "m", "lane width", lambda s, _: s.lane.lane_width_m),
    _bool("is_curve", "lane is a bend", lambda s, _: s.lane.is_curve),
    _num("lane_confidence", "1", "lane detection confidence", lambda s, _: s.lane.confidence),
    # junctions
    _bool("at_intersection", "inside a junction", lambda s, _: s.intersection.at_intersection),
    _bool("approaching_intersection", "junction ahead", lambda s, _: s.intersection.approaching),
    _num(
        "intersection_distance_m",
        "m",
        "to the junction entry",
        lambda s, _: s.intersection.distance_m,
    ),
    _enum(
        "junction_control",
        JunctionControl,
        "how the junction ahead is controlled",
        lambda s, _: s.intersection.control,
    ),
    _bool("crosswalk_ahead", "crosswalk ahead", lambda s, _: s.intersection.crosswalk_ahead),
    _num(
        "crosswalk_distance_m",
        "m",
        "to the crosswalk",
        lambda s, _: s.intersection.crosswalk_distance_m,
    ),
    _enum(
        "light_state",
        TrafficLightState,
        "light governing the ego",
        lambda s, _: s.traffic_light.state,
    ),
    _num(
        "light_distance_m", "m", "to the light's stop line", lambda s, _: s.traffic_light.distance_m
    ),
    # environment
    _num("precipitation", "%", "0..100", lambda s, _: s.environment.precipitation),
    _num("fog_density", "%", "0..100", lambda s, _: s.environment.fog_density),
    _num(
        "fog_density_near",
        "%",
        "0..100, the fog within 50 m (none where it starts further off)",
        lambda s, _: s.environment.fog_density_near,
    ),
    _num("wetness", "%", "0..100", lambda s, _: s.environment.wetness),
    _num("cloudiness", "%", "0..100", lambda s, _: s.environment.cloudiness),
    _num("sun_altitude_deg", "deg", "-90..90", lambda s, _: s.environment.sun_altitude_deg),
    _bool("is_night", "night", lambda s, _: s.environment.is_night),
    _enum(
        "weather_trend",
        WeatherTrend,
        "e.g. worsening before a storm",
        lambda s, _: s.environment.trend,
    ),
    _num("visibility_m", "m", "visibility range", lambda s, _: s.visibility.range_m),
    _bool(
        "cross_traffic_observable",
        "cross traffic at the junction ahead can be seen",
        lambda s, _: s.visibility.cross_traffic_observable,
    ),
    # sensor health
    _num("fault_count", "1", "active sensor faults", lambda s, _: float(s.sensors.fault_count)),
    _bool(
        "camera_fault",
        "camera dropout or frozen",
        _has_fault(SensorFault.CAMERA_DROPOUT, SensorFault.CAMERA_FROZEN),
    ),
    _bool(
        "lidar_fault",
        "LiDAR dropout or frozen",
        _has_fault(SensorFault.LIDAR_DROPOUT, SensorFault.LIDAR_FROZEN),
    ),
    _bool("data_delayed", "delayed sensor data", _has_fault(SensorFault.DELAYED_DATA)),
    _num(
        "perception_limitation",
        "1",
        "L_perception 0..1",
        lambda s, _: s.sensors.perception_limitation,
    ),
    # objects (derived by scene_facts)
    _num(
        "lead_distance_m",
        "m",
        "nearest vehicle ahead in the ego lane (inf: none)",
        _scene("lead_distance_m"),
    ),
    _num(
        "lead_closing_speed_mps",
        "m/s",
        "> 0 when the gap to the lead shrinks",
        _scene("lead_closing_speed_mps"),
    ),
    _num("lead_speed_kmh", "km/h", "the lead's own speed", _scene("lead_speed_kmh")),
    _num(
        "front_speed_kmh",
        "km/h",
        "own speed of what the front distance measures (0: a standing obstacle, none seen)",
        _scene("front_speed_kmh"),
    ),
    _num(
        "time_gap_s",
        "s",
        "lead distance over ego speed (inf: none or standing)",
        _scene("time_gap_s"),
    ),
    _num(
        "ttc_s",
        "s",
        "front distance over the lead's closing speed (inf: not closing)",
        _scene("ttc_s"),
    ),
    _num("vehicle_count", "1", "vehicles within 50 m", _scene("vehicle_count")),
    _num(
        "crossing_vehicle_distance_m",
        "m",
        "nearest vehicle crossing the ego's path",
        _scene("crossing_vehicle_distance_m"),
    ),
    _num(
        "crossing_vehicle_arrival_s",
        "s",
        "soonest a moving crossing vehicle closes its distance to the ego (inf: none coming)",
        _scene("crossing_vehicle_arrival_s"),
    ),
    _num(
        "oncoming_vehicle_distance_m",
        "m",
        "nearest oncoming vehicle",
        _scene("oncoming_vehicle_distance_m"),
    ),
    _num("pedestrian_distance_m", "m", "nearest pedestrian ahead", _scene("pedestrian_distance_m")),
    _num(
        "pedestrian_path_distance_m",
        "m",
        "nearest pedestrian in the path (asildrive.corridor.vru_in_path; inf: none)",
        _scene("pedestrian_path_distance_m"),
    ),
    _bool(
        "pedestrian_in_path",
        "a pedestrian ahead in the path's band (asildrive.corridor.vru_in_path)",
        _scene("pedestrian_in_path"),
    ),
    _bool(
        "pedestrian_on_crosswalk",
        "a pedestrian on a crosswalk within 30 m ahead, in the path's yield band",
        _scene("pedestrian_on_crosswalk"),
    ),
    _num(
        "crosswalk_pedestrian_pass_m",
        "m",
        "bumper travel until the ego passes within 5.5 m of a pedestrian on a crosswalk, in "
        "the path or beside it (asildrive.corridor.crosswalk_pass_m; inf: none)",
        lambda s, _: crosswalk_pass_m(s),
    ),
    _bool(
        "pedestrian_near_road",
        "a pedestrian on the sidewalk within 30 m ahead",
        _scene("pedestrian_near_road"),
    ),
    _num("pedestrian_count", "1", "pedestrians within 30 m ahead", _scene("pedestrian_count")),
    _num("cyclist_distance_m", "m", "nearest cyclist ahead", _scene("cyclist_distance_m")),
    _bool("cyclist_in_lane", "a cyclist ahead in the ego lane", _scene("cyclist_in_lane")),
    _num("cyclist_count", "1", "cyclists within 30 m ahead", _scene("cyclist_count")),
    _num(
        "static_obstacle_distance_m",
        "m",
        "nearest static obstacle ahead in the ego lane",
        _scene("static_obstacle_distance_m"),
    ),
    _num(
        "min_object_confidence",
        "1",
        "lowest detection confidence ahead (1: none)",
        _scene("min_object_confidence"),
    ),
)

FIELDS: dict[str, Field] = {f.name: f for f in _FIELDS}


def _empty_scene() -> dict[str, Any]:
    return {
        "lead_distance_m": INF,
        "lead_closing_speed_mps": 0.0,
        "lead_speed_kmh": INF,
        "vehicle_count": 0.0,
        "crossing_vehicle_distance_m": INF,
        "crossing_vehicle_arrival_s": INF,
        "oncoming_vehicle_distance_m": INF,
        "pedestrian_distance_m": INF,
        "pedestrian_path_distance_m": INF,
        "pedestrian_in_path": False,
        "pedestrian_on_crosswalk": False,
        "pedestrian_near_road": False,
        "pedestrian_count": 0.0,
        "cyclist_distance_m": INF,
        "cyclist_in_lane": False,
        "cyclist_count": 0.0,
        "static_obstacle_distance_m": INF,
        "min_object_confidence": 1.0,
    }


def _note_vehicle(scene: dict[str, Any], obj: Any, ahead: bool, in_path: bool) -> None:
    d = obj.distance_m
    if d <= VEHICLE_COUNT_RANGE_M:
        scene["vehicle_count"] += 1.0
    if obj.lane is LaneRelation.EGO_LANE and ahead and d < scene["lead_distance_m"]:
        scene["lead_distance_m"] = d
        scene["lead_closing_speed_mps"] = obj.closing_speed_mps
        scene["lead_speed_kmh"] = obj.speed_mps * 3.6
    elif obj.lane is LaneRelation.CROSSING:
        scene["crossing_vehicle_distance_m"] = min(scene["crossing_vehicle_distance_m"], d)
        arrival = _arrival_s(d, obj.speed_mps, obj.closing_speed_mps)
        if not arrival >= scene["crossing_vehicle_arrival_s"]:  # NaN (unknown) wins
            scene["crossing_vehicle_arrival_s"] = arrival
    elif obj.lane is LaneRelation.ONCOMING and d < scene["oncoming_vehicle_distance_m"]:
        scene["oncoming_vehicle_distance_m"] = d


def _arrival_s(distance: float, speed: float, closing: float) -> float:
    """Time a crossing vehicle needs to close ``distance``: inf when it waits (slower than
    ``MOVING_MPS``) or is not coming towards the ego; NaN when a number is unknown."""
    if distance != distance or speed != speed or closing != closing:
        return NAN
    if speed < MOVING_MPS or closing < ARRIVING_MPS:
        return INF
    return distance / closing


def _note_pedestrian(scene: dict[str, Any], obj: Any, ahead: bool, in_path: bool) -> None:
    d = obj.distance_m
    if not ahead:  # one behind or beside the car does not cross its way (the path counts
        return  # one walking into its flank as ahead)
    if d <= NEAR_RANGE_M:
        scene["pedestrian_count"] += 1.0
    scene["pedestrian_distance_m"] = min(scene["pedestrian_distance_m"], d)
    if in_path:
        scene["pedestrian_in_path"] = True
        scene["pedestrian_path_distance_m"] = min(scene["pedestrian_path_distance_m"], d)
        if obj.on_crosswalk and d <= CROSSWALK_RANGE_M:
            scene["pedestrian_on_crosswalk"] = True
    if obj.lane is LaneRelation.SIDEWALK and d <= NEAR_RANGE_M:
        scene["pedestrian_near_road"] = True


def _note_cyclist(scene: dict[str, Any], obj: Any, ahead: bool, in_path: bool) -> None:
    if not ahead:  # as a pedestrian: one behind the car does not cross its way
        return
    if obj.distance_m <= NEAR_RANGE_M:
        scene["cyclist_count"] += 1.0
    scene["cyclist_distance_m"] = min(scene["cyclist_distance_m"], obj.distance_m)
    if obj.lane is LaneRelation.EGO_LANE and in_path:
        scene["cyclist_in_lane"] = True


def _note_static(scene: dict[str, Any], obj: Any, ahead: bool, in_path: bool) -> None:
    if ahead and obj.lane is LaneRelation.EGO_LANE:
        d = min(scene["static_obstacle_distance_m"], obj.distance_m)
        scene["static_obstacle_distance_m"] = d


_NOTERS = {
    ObjectClass.VEHICLE: _note_vehicle,
    ObjectClass.PEDESTRIAN: _note_pedestrian,
    ObjectClass.CYCLIST: _note_cyclist,
    ObjectClass.STATIC: _note_static,
}


def scene_facts(state: PerceptionState) -> dict[str, Any]:
    """Object-derived facts, one pass over the detected objects."""
    scene = _empty_scene()
    in_path = vru_in_path(state)
    for obj, path in zip(state.objects, in_path, strict=True):
        noter = _NOTERS.get(obj.kind)
        if noter is None or obj.distance_m != obj.distance_m:  # skip NaN distances
            continue
        # ahead: within +-60 deg of the heading, or (a walker or cyclist) in the path: one on
        # the crosswalk just in front of the bumper is 60-90 deg off the heading
        ahead = abs(obj.bearing_deg) <= AHEAD_BEARING_DEG or path
        noter(scene, obj, ahead, path)
        if ahead and obj.confidence < scene["min_object_confidence"]:
            scene["min_object_confidence"] = obj.confidence
    _add_gaps(scene, state)
    return scene


def _add_gaps(scene: dict[str, Any], state: PerceptionState) -> None:
    """Time gap and TTC to the lead: inf when there is none, NaN (unknown) on unknown inputs."""
    lead = scene["lead_distance_m"]
    front = state.front_distance_m
    matched = abs(lead - front) <= LEAD_MATCH_M  # the front distance measures the lead
    unknown = front != front
    scene["front_speed_kmh"] = scene["lead_speed_kmh"] if matched else NAN if unknown else 0.0
    if lead == INF:
        scene["time_gap_s"] = scene["ttc_s"] = INF
        return
    ego_mps = kmh_to_mps(state.ego_speed_kmh)
    scene["time_gap_s"] = _ratio(lead, ego_mps)
    nearest = front if front < lead else lead if front == front else front  # NaN stays NaN
    scene["ttc_s"] = _ratio(nearest, scene["lead_closing_speed_mps"])


def _ratio(distance: float, speed: float, min_speed: float = 0.1) -> float:
    """distance / speed; inf when not moving towards it; NaN when either is unknown."""
    if distance != distance or speed != speed:
        return math.nan
    return distance / speed if speed > min_speed else INF


def valid_choices(field: Field) -> tuple[str, ...]:
    """Literal values an ENUM field accepts in a condition."""
    assert field.enum is not None
    return tuple(m.value for m in field.enum)
