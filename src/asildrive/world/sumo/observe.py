"""Observing: the ground truth around the ego from SUMO's context subscriptions (never
per-object getters), its lane geometry, the junction and light ahead, the signals in range and
every actor's lane relation to the ego's path."""

from __future__ import annotations

import math
import operator
from typing import Any

from asildrive.messages import (
    IntersectionInfo,
    JunctionControl,
    JunctionExit,
    LaneGeometry,
    LaneRelation,
    ObjectClass,
    TrafficLightInfo,
    TrafficLightState,
)
from asildrive.world.base import ActorState, EgoState, SignalState
from asildrive.world.geometry import Point, wrap_angle
from asildrive.world.sumo.egoroute import EgoRoute
from asildrive.world.sumo.network import RoadNetwork
from asildrive.world.sumo.spawn import EGO_ID
from asildrive.world.sumo.sync import EgoTrack
from asildrive.world.sumo.traffic import BIKE_TYPE

_DIMS = {BIKE_TYPE: (1.6, 0.65)}
_LIGHT = {
    "r": TrafficLightState.RED,
    "y": TrafficLightState.YELLOW,
    "u": TrafficLightState.YELLOW,
    "g": TrafficLightState.GREEN,
}
_SIGNAL = {  # a signal's link state, lower-cased (red-yellow and the rest are not drawn)
    "r": TrafficLightState.RED,
    "y": TrafficLightState.YELLOW,
    "g": TrafficLightState.GREEN,
}


MOVING_MPS = 0.5  # [m/s] a vehicle slower than this is waiting (density counts the moving)


class Observer:
    """One per world; :meth:`subscribe` starts each episode (SUMO's handle and subscriptions)."""

    def __init__(self, network: RoadNetwork, config: Any) -> None:
        self.network, self.config = network, config
        self.crossing_ids = frozenset(c.id for c in network.crossings)
        self.ls: Any = None

    def subscribe(self, ls: Any) -> None:
        self.ls, tc = ls, ls.constants
        r = self.config.sensing_radius_m
        ls.vehicle.subscribeContext(
            EGO_ID,
            tc.CMD_GET_VEHICLE_VARIABLE,
            r,
            [
                tc.VAR_POSITION,
                tc.VAR_ANGLE,
                tc.VAR_SPEED,
                tc.VAR_TYPE,
                tc.VAR_LANE_ID,
                tc.VAR_LANEPOSITION,  # these two for the jams around the ego (.jams)
                tc.VAR_WAITING_TIME,
            ],
        )
        ls.vehicle.subscribeContext(
            EGO_ID,
            tc.CMD_GET_PERSON_VARIABLE,
            r,
            [tc.VAR_POSITION, tc.VAR_ANGLE, tc.VAR_SPEED, tc.VAR_ROAD_ID],
        )
        for tl in ls.trafficlight.getIDList():
            ls.trafficlight.subscribe(tl, [tc.TL_RED_YELLOW_GREEN_STATE])
        stop_lines = [
            (tl, index, x, y)
            for tl in ls.trafficlight.getIDList()
            for index, (x, y) in _stop_lines(ls, tl)
        ]
        self._signals: dict[tuple[str, int, str], SignalState] = {}
        self._signal_groups = _group_stop_lines(stop_lines)
        self._crossings_cache: tuple[object, tuple[tuple[float, float], ...]] = (None, ())

    # --- actors ----------------------------------------------------------------------------

    def sensed(self, track: EgoTrack) -> dict[str, dict[int, Any]]:
        """The vehicles around the ego this tick, by id: its context subscription's results
        (read once a tick: building them is a good part of it)."""
        return {} if track.lost else self.ls.vehicle.getContextSubscriptionResults(EGO_ID)

    def actors(
        self, track: EgoTrack, parked: list, extra: list, sensed: dict[str, dict[int, Any]]
    ) -> tuple[ActorState, ...]:
        """``sensed`` (:meth:`sensed`), the parked cars within the sensing radius and the
        hazards' ``extra`` actors, in id order."""
        tc = self.ls.constants
        actors = []
        for aid, values in sensed.items():
            if aid == EGO_ID:
                continue
            actors.append(_actor(aid, values, tc))
        cx, cy = track.ego.center
        r2 = self.config.sensing_radius_m**2
        actors += [p for p in parked if (p.x - cx) ** 2 + (p.y - cy) ** 2 <= r2]
        actors += extra
        actors.sort(key=_actor_id)
        return tuple(actors)

    def density(self, actors: tuple[ActorState, ...]) -> float:
        """Traffic density in [0, 1]: moving road vehicles (not parked, not walkers, not
        waiting: a queue at a red light is not dense traffic) around the ego."""
        vehicles = sum(
            1
            for a in actors
            if a.kind is not ObjectClass.PEDESTRIAN and not a.parked and a.speed_mps > MOVING_MPS
        )
        return min(vehicles / self.config.jam_vehicles, 1.0)

    def relations(self, route: EgoRoute, actors: tuple[ActorState, ...]) -> dict:
        """Ground-truth lane relation of every actor to the ego's path."""
        net = self.network
        own = route.path_lanes()
        node = net.junction_of(route.current)
        edges = [route.current] + ([route.exit.to_edge] if route.exit else [])
        oncoming = {net.driving_lane(o) for o in (net.opposite_edge(e) for e in edges) if o}
        crossing = {net.driving_lane(e) for e in net.incoming_edges(node) if e != route.current}
        crosswalks, prefix = self.crossing_ids, f":{node}_"
        return {a.id: _relation(a, own, oncoming, crossing, crosswalks, prefix) for a in actors}

    # --- the ego ---------------------------------------------------------------------------

    def ego_state(self, track: EgoTrack) -> EgoState:
        e = track.ego
        cx, cy = e.center
        return EgoState(
            cx,
            cy,
            e.yaw,
            e.speed_mps,
            e.accel_mps2,
            e.steer,
            e.params.length_m,
            e.params.width_m,
            track.route.current,
            e.distance_m,
        )

    def lane_geometry(self, track: EgoTrack, i: int, offset: float, s: float) -> LaneGeometry:
        path, c = track.route.path, self.config
        heading_error = wrap_angle(track.ego.yaw - path.heading_list[i])
        j = int(min(i + c.curvature_lookahead_m, len(path.s) - 1))
        curvature = path.mean_curvature(i, j)
        piece = track.route.piece_at(s)
        width = self.network.lane_width(piece.lane_id) if piece.edge_id else 3.5
        return LaneGeometry(
            offset, curvature, heading_error, width, abs(curvature) > c.curve_threshold_1pm, 1.0
        )

    # --- ahead -----------------------------------------------------------------------------

    def junction(self, track: EgoTrack, s: float) -> IntersectionInfo:
        route = track.route
        in_junction = route.in_junction(s)
        front = track.ego.params.length_m / 2.0  # measured from the front bumper
        distance = 0.0 if in_junction else max(route.distance_to_junction(s) - front, 0.0)
        real = self.network.is_real_junction(route.current)
        approaching = real and not in_junction and distance <= self.config.approach_distance_m
        exits = route.exits() if approaching else ()
        control = route.exit.control if route.exit else JunctionControl.NONE
        crosswalk = self._crosswalk_distance(route, s + front)
        return IntersectionInfo(
            at_intersection=in_junction,
            approaching=approaching,
            distance_m=min(distance, 100.0),
            control=control if real else JunctionControl.NONE,
            crosswalk_ahead=crosswalk is not None,
            crosswalk_distance_m=100.0 if crosswalk is None else min(crosswalk, 100.0),
            exits=tuple(JunctionExit(e.turn, e.to_length_m) for e in exits),
        )

    def _crosswalk_distance(self, route: EgoRoute, s: float) -> float | None:
        """Distance along the path from ``s`` (the front bumper) to the near edge of the
        nearest crosswalk it crosses whose far edge lies ahead (within 60 m; 0 on it)."""
        ahead = [
            max(near - s, 0.0)
            for near, far in self._crossing_s(route)
            if far >= s and near - s <= 60.0
        ]
        return min(ahead) if ahead else None

    def _crossing_s(self, route: EgoRoute) -> tuple[tuple[float, float], ...]:
        """Arc lengths of the near and far edges of the crosswalks on the current path
        (cached per path)."""
        path = route.path
        if self._crossings_cache[0] is path:
            return self._crossings_cache[1]
        found = []
        for crossing in self.network.crossings_at(self.network.junction_of(route.current)):
            i, lateral = path.project(*_midpoint(crossing.shape), hint=0, window=10_000)
            if abs(lateral) < 4.0:
                centre = path.s_list[i]
                found.append((centre - crossing.width_m / 2.0, centre + crossing.width_m / 2.0))
        self._crossings_cache = (path, tuple(found))
        return self._crossings_cache[1]

    def light(self, track: EgoTrack) -> TrafficLightInfo:
        if track.lost:
            return TrafficLightInfo()
        upcoming = self.ls.vehicle.getNextTLS(EGO_ID)  # one getter, for the ego only
        if not upcoming:
            return TrafficLightInfo()
        _tl, _link, distance, state = upcoming[0]
        if distance > self.config.light_range_m:
            return TrafficLightInfo()
        return TrafficLightInfo(
            _LIGHT.get(state.lower(), TrafficLightState.UNKNOWN), max(distance, 0.0)
        )

    def lights(self, track: EgoTrack) -> tuple[SignalState, ...]:
        """Signals within the sensing radius, for the replay and the camera (one SignalState
        per signal and state, reused while it holds)."""
        if not self._signal_groups:
            return ()
        tc = self.ls.constants
        cx, cy = track.ego.center
        radius = self.config.sensing_radius_m
        r2 = radius**2
        out = []
        for tl, (mx, my, spread), lines in self._signal_groups:
            if math.hypot(mx - cx, my - cy) > radius + spread:
                continue  # every stop line of this junction is out of range
            state = None  # read once per signal, when one of its lines is in range
            for index, x, y in lines:
                if (x - cx) ** 2 + (y - cy) ** 2 > r2:
                    continue
                if state is None:
                    state = self.ls.trafficlight.getSubscriptionResults(tl).get(
                        tc.TL_RED_YELLOW_GREEN_STATE, ""
                    )
                if index < len(state):
                    key = (tl, index, state[index])
                    signal = self._signals.get(key)
                    if signal is None:
                        shown = _SIGNAL.get(key[2].lower(), TrafficLightState.UNKNOWN)
                        signal = SignalState(f"{tl}:{index}", x, y, shown)
                        self._signals[key] = signal
                    out.append(signal)
        return tuple(out)


def _relation(
    a: ActorState,
    own: frozenset[str],
    oncoming: set[str],
    crossing: set[str],
    crosswalks: frozenset[str],
    junction_prefix: str,
) -> LaneRelation:
    """``crosswalks``: the network's crossing edges (a walker's lane id is its road id). A
    walker on a junction's walking area (the corner where it waits for its signal, or walks
    round to the next crossing) is on the sidewalk: the junction's id may hold "_c" too
    (town junction ``n_c1``: its walking area ``:n_c1_w0`` read as a crossing held the ego 58 s
    at a green light for a walker waiting at the kerb, town_07 seed 1)."""
    if a.parked:
        return LaneRelation.RIGHT_LANE
    lane = a.lane_id
    if a.kind is ObjectClass.PEDESTRIAN:
        if lane in crosswalks:
            return LaneRelation.CROSSING
        return LaneRelation.SIDEWALK if lane else LaneRelation.UNKNOWN
    if lane in own:
        return LaneRelation.EGO_LANE
    if lane in oncoming:
        return LaneRelation.ONCOMING
    if lane in crossing or lane.startswith(junction_prefix):
        return LaneRelation.CROSSING
    return LaneRelation.UNKNOWN


_actor_id = operator.attrgetter("id")


HAZARD_PREFIX = "hazard_"  # the ids of scenario hazards' own actors (see .hazards)


def _actor(aid: str, values: dict, tc: Any) -> ActorState:
    x, y = values[tc.VAR_POSITION]
    yaw = math.radians(90.0 - values[tc.VAR_ANGLE])
    speed = float(values[tc.VAR_SPEED])
    if tc.VAR_TYPE in values:
        vtype = values[tc.VAR_TYPE]
        kind = ObjectClass.CYCLIST if vtype == BIKE_TYPE else ObjectClass.VEHICLE
        length, width = _DIMS.get(vtype, (5.0, 1.8))
        cx, cy = x - length / 2.0 * math.cos(yaw), y - length / 2.0 * math.sin(yaw)
        lane = values[tc.VAR_LANE_ID]
        scripted = aid.startswith(HAZARD_PREFIX)
        return ActorState(aid, kind, cx, cy, yaw, speed, length, width, lane, scripted=scripted)
    return ActorState(
        aid, ObjectClass.PEDESTRIAN, x, y, yaw, speed, 0.5, 0.5, values.get(tc.VAR_ROAD_ID, "")
    )


def _stop_lines(ls: Any, tl: str) -> list[tuple[int, Point]]:
    lines = []
    for index, links in enumerate(ls.trafficlight.getControlledLinks(tl)):
        if links:
            shape = ls.lane.getShape(links[0][0])
            lines.append((index, (float(shape[-1][0]), float(shape[-1][1]))))
    return lines


def _group_stop_lines(
    stop_lines: list[tuple[str, int, float, float]],
) -> list[tuple[str, tuple[float, float, float], list[tuple[int, float, float]]]]:
    """Stop lines per signal, in their order, with the group's centre and spread (the farthest
    line from it), so a whole junction out of range is skipped with one distance."""
    groups: dict[str, list[tuple[int, float, float]]] = {}
    for tl, index, x, y in stop_lines:
        groups.setdefault(tl, []).append((index, x, y))
    out = []
    for tl, lines in groups.items():
        mx = sum(x for _, x, _ in lines) / len(lines)
        my = sum(y for _, _, y in lines) / len(lines)
        spread = max(math.hypot(x - mx, y - my) for _, x, y in lines)
        out.append((tl, (mx, my, spread + 1e-6), lines))
    return out


def _midpoint(shape: tuple[Point, ...]) -> Point:
    (x1, y1), (x2, y2) = shape[0], shape[-1]
    return (x1 + x2) / 2.0, (y1 + y2) / 2.0
