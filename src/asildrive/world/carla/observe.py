"""A CARLA tick read into our neutral observation types (what ``CarlaWorld`` observes).

Each function reads the server's actors, traffic lights and the map's waypoints and converts
them to our frame (:mod:`.convert`); ids are CARLA's actor ids and our ``road:section:lane``
lane keys (:func:`.mapview.lane_key`).
"""

from __future__ import annotations

import math
from typing import Any

from asildrive.defaults import TICK_S
from asildrive.messages import (
    IntersectionInfo,
    JunctionControl,
    LaneGeometry,
    LaneRelation,
    ObjectClass,
    RouteTurn,
    TrafficLightInfo,
    TrafficLightState,
    Turn,
)
from asildrive.world.base import ActorState, EgoState, SignalState
from asildrive.world.carla.convert import transform_from_carla, velocity_from_carla
from asildrive.world.carla.mapview import lane_key
from asildrive.world.carla.route import LaneRoute
from asildrive.world.geometry import wrap_angle

SENSING_RADIUS_M = 80.0
CURVE_THRESHOLD_1PM = 0.01
CURVATURE_LOOKAHEAD_STEPS = 6  # waypoints (1 m apart) the lane curvature is averaged over
APPROACH_M = 50.0
LIGHT_RANGE_M = 150.0  # the governing light is reported from this far (the SUMO world's)
LIGHT_STATES = {
    "Red": TrafficLightState.RED,
    "Yellow": TrafficLightState.YELLOW,
    "Green": TrafficLightState.GREEN,
}


def ego_state(ego: Any, carla_map: Any, distance_m: float, previous_mps: float) -> EgoState:
    """The ego actor as our EgoState (``distance_m`` driven so far, ``previous_mps`` last
    tick's speed for the acceleration)."""
    x, y, yaw = transform_from_carla(ego.get_transform())
    vx, vy = velocity_from_carla(ego.get_velocity())
    speed = math.hypot(vx, vy)
    extent = ego.bounding_box.extent
    waypoint = carla_map.get_waypoint(ego.get_transform().location)
    return EgoState(
        x,
        y,
        yaw,
        speed,
        (speed - previous_mps) / TICK_S,
        float(ego.get_control().steer),
        2.0 * extent.x,
        2.0 * extent.y,
        lane_key(waypoint),
        distance_m,
    )


def actors(everyone: Any, ego_id: int, ego: EgoState, carla_map: Any) -> tuple[ActorState, ...]:
    """Vehicles, cyclists and walkers of the server's actor list within the sensing radius,
    by id."""
    out = []
    for actor in everyone:
        type_id = actor.type_id
        if actor.id == ego_id or not type_id.startswith(("vehicle.", "walker.")):
            continue
        x, y, yaw = transform_from_carla(actor.get_transform())
        if (x - ego.x) ** 2 + (y - ego.y) ** 2 > SENSING_RADIUS_M**2:
            continue
        vx, vy = velocity_from_carla(actor.get_velocity())
        extent = actor.bounding_box.extent
        kind = ObjectClass.PEDESTRIAN if type_id.startswith("walker.") else ObjectClass.VEHICLE
        if kind is ObjectClass.VEHICLE and actor.attributes.get("number_of_wheels") == "2":
            kind = ObjectClass.CYCLIST
        # no projection: a walker on the pavement is on no lane (get_waypoint projects by default)
        lane = carla_map.get_waypoint(actor.get_transform().location, project_to_road=False)
        speed = math.hypot(vx, vy)
        key = lane_key(lane) if lane is not None else ""
        out.append(
            ActorState(str(actor.id), kind, x, y, yaw, speed, 2 * extent.x, 2 * extent.y, key)
        )
    return tuple(sorted(out, key=lambda a: a.id))


def lane_geometry(ego: EgoState, waypoint: Any, path: list[Any]) -> LaneGeometry:
    """The ego's offset (> 0 left) and heading error to its lane, the curvature ahead."""
    cx, cy, heading = transform_from_carla(waypoint.transform)
    offset = -math.sin(heading) * (ego.x - cx) + math.cos(heading) * (ego.y - cy)
    ahead = path[: CURVATURE_LOOKAHEAD_STEPS + 1]
    curvature = 0.0
    if len(ahead) >= 2:
        h0 = transform_from_carla(ahead[0].transform)[2]
        h1 = transform_from_carla(ahead[-1].transform)[2]
        curvature = wrap_angle(h1 - h0) / (len(ahead) - 1)
    return LaneGeometry(
        offset,
        curvature,
        wrap_angle(ego.yaw - heading),
        float(waypoint.lane_width),
        abs(curvature) > CURVE_THRESHOLD_1PM,
        1.0,
    )


def junction(
    route: LaneRoute, path: list[Any], ego: EgoState, signalled: bool
) -> tuple[IntersectionInfo, tuple[RouteTurn, ...]]:
    """The junction ahead on ``path`` (the route's waypoints from the ego's: distance from the
    front bumper, its exits, its control) and the route's turn there."""
    waypoint = path[0]
    distance, exits = route.junction_ahead(waypoint, path)
    distance = max(distance - ego.length_m / 2.0, 0.0)
    at = bool(waypoint.is_junction)
    control = JunctionControl.TRAFFIC_LIGHT if signalled else JunctionControl.PRIORITY
    approaching = not at and distance <= APPROACH_M and len(exits) > 1
    turn = route.turn_ahead(waypoint, path) or Turn.STRAIGHT  # the branch the path takes there
    turns = (RouteTurn(turn, distance),) if math.isfinite(distance) else ()
    info = IntersectionInfo(
        at_intersection=at,
        approaching=approaching,
        distance_m=min(distance, 100.0),
        control=control if exits else JunctionControl.NONE,
        exits=exits if approaching else (),
    )
    return info, turns


def light_ahead(
    world: Any, heads: dict[str, str], path: list[Any], front_m: float
) -> tuple[Any, TrafficLightInfo]:
    """The traffic light at the end of the ego's lane, from the map (``heads``: a signalled
    lane's OpenDRIVE signal id), and the distance from the front bumper to its stop line (the
    junction's entry along the path); (None, no light) inside a junction or on a lane without
    one. CARLA's ``Vehicle.get_traffic_light`` knows a light only in its trigger box at the
    stop line, and never a green one: no look-ahead."""
    if not path or path[0].is_junction:
        return None, TrafficLightInfo()
    for k, wp in enumerate(path[1:], start=1):
        if not wp.is_junction:
            continue
        signal = heads.get(lane_key(path[k - 1]))
        light = world.get_traffic_light_from_opendrive_id(signal) if signal else None
        if light is None:
            return None, TrafficLightInfo()
        state = LIGHT_STATES.get(str(light.get_state()), TrafficLightState.UNKNOWN)
        distance = max(k * LaneRoute.step_m - front_m, 0.0)
        return light, TrafficLightInfo(state, min(distance, 100.0))
    return None, TrafficLightInfo()


def signal_states(everyone: Any) -> tuple[SignalState, ...]:
    """Every traffic light of the server's actor list, its state at each of its stop lines
    (keys: OpenDRIVE ids)."""
    out = []
    for light in everyone.filter("traffic.traffic_light"):
        state = LIGHT_STATES.get(str(light.get_state()), TrafficLightState.UNKNOWN)
        for stop in light.get_stop_waypoints():
            x, y, _ = transform_from_carla(stop.transform)
            out.append(SignalState(str(light.get_opendrive_id()), x, y, state))
    return tuple(out)


def relation(actor: ActorState, waypoint: Any) -> LaneRelation:
    """Where an actor is relative to the ego's lane (its own lane, the oncoming one)."""
    if actor.kind is ObjectClass.PEDESTRIAN:
        return LaneRelation.SIDEWALK if not actor.lane_id else LaneRelation.CROSSING
    own = lane_key(waypoint)
    if actor.lane_id == own:
        return LaneRelation.EGO_LANE
    road, section, lane = own.split(":")
    if actor.lane_id == f"{road}:{section}:{-int(lane)}":
        return LaneRelation.ONCOMING
    return LaneRelation.UNKNOWN
