"""The simulator boundary: what a world backend (embedded SUMO, CARLA) gives the stack each tick.

A backend implements :class:`Simulator`: ``reset(scenario, seed) -> Observation``,
``step(command, turn) -> Observation`` (the ego's command and the Planning agent's turn for the
junction ahead), ``respawn``, ``close``, and gives its static map as a :class:`MapView`
(``map_view``), the files a replay needs (``map_files``) and the scenario hazard's record
(``hazard_record``). An Observation is ground truth plus events; the perception layer turns it
into the PerceptionState the agents read. Poses are in the map frame (x east, y north, metres;
yaw in radians, counter-clockwise from east).

Ids in an Observation (actors, lanes, roads, signals) are opaque: nothing outside the backend
parses them; what consumers need to know about them is a field (``ActorState.kind``,
``relations``, the MapView's lane kinds and crossing ids).

Occlusion (``occluded_ids``), lane relations (``relations``) and ``cross_traffic_observable``
stay ground truth computed by the backend, in these neutral types: they need what only the
simulator knows (the lane every actor is on, the buildings and parked cars on the sight lines,
cached per approach), a backend computes them from its own map, and privileged perception
reads them the way it reads every other true value; sensor perception does not use them.
"""

from __future__ import annotations

import dataclasses
import enum
import math
from collections.abc import Mapping
from typing import Any, Protocol

from asildrive.errors import UserError
from asildrive.frozen import Label, frozen
from asildrive.messages import (
    ControlCommand,
    IntersectionInfo,
    LaneGeometry,
    LaneRelation,
    ObjectClass,
    RoadInfo,
    RouteView,
    SensorFault,
    TrafficLightInfo,
    TrafficLightState,
    Turn,
)
from asildrive.world.mapview import MapView
from asildrive.world.sensors.spec import SensorFrame
from asildrive.world.weather import Weather


class WorldError(UserError):
    """A world input a user got wrong (a missing net, an unknown scenario): one line, exit 2."""


@enum.unique
class EventKind(Label):
    COLLISION_VEHICLE = "collision_vehicle"
    COLLISION_PEDESTRIAN = "collision_pedestrian"
    COLLISION_CYCLIST = "collision_cyclist"
    COLLISION_STATIC = "collision_static"
    OFF_ROAD = "off_road"
    LANE_INVASION = "lane_invasion"
    RED_LIGHT = "red_light"
    STOP_SIGN = "stop_sign"
    CROSSWALK_YIELD = "crosswalk_yield"


@frozen
class Event:
    kind: EventKind
    tick: int
    detail: str = ""
    other: str = ""  # id of the other actor, if any


@frozen
class ActorState:
    """A road user or parked vehicle as the world knows it (not as perceived)."""

    id: str
    kind: ObjectClass
    x: float
    y: float
    yaw: float  # [rad]
    speed_mps: float
    length_m: float
    width_m: float
    lane_id: str = ""  # the (opaque) lane or crossing it is on, when known
    parked: bool = False
    scripted: bool = False  # a scenario hazard's actor, not background traffic


@frozen
class EgoState:
    x: float
    y: float
    yaw: float  # [rad]
    speed_mps: float
    accel_mps2: float
    steer: float  # applied, [-1, 1], > 0 right
    length_m: float
    width_m: float
    road_id: str  # the (opaque) road it is on
    distance_m: float  # driven since reset

    @property
    def front_bumper(self) -> tuple[float, float]:
        half = self.length_m / 2.0
        return self.x + half * math.cos(self.yaw), self.y + half * math.sin(self.yaw)


@frozen
class SignalState:
    """One signal the replay and the camera draw: its stop-line position and state."""

    id: str  # opaque; a MapView SignalHead's key
    x: float
    y: float
    state: TrafficLightState  # RED, YELLOW, GREEN; UNKNOWN for any other signal state


@frozen
class Observation:
    """Ground truth of one tick, everything perception and the oracles need."""

    tick: int
    time_s: float
    ego: EgoState
    actors: tuple[ActorState, ...]  # within the sensing radius
    lane: LaneGeometry  # true lane geometry at the ego
    intersection: IntersectionInfo  # true junction ahead
    traffic_light: TrafficLightInfo  # true light governing the ego
    road: RoadInfo
    weather: Weather
    weather_trend: str  # WeatherTrend value
    cross_traffic_observable: bool
    occluded_ids: frozenset[str]  # actors not in line of sight
    faults: tuple[SensorFault, ...]
    lights: tuple[SignalState, ...] = ()
    path: tuple[tuple[float, float], ...] = ()  # the ego's planned path ahead
    events: tuple[Event, ...] = ()
    next_turn: Turn = Turn.LANE_FOLLOW
    relations: Mapping[str, LaneRelation] = dataclasses.field(default_factory=dict)
    route: RouteView = RouteView()  # what a driver follows: turns ahead, route path >= 50 m
    sensors: SensorFrame | None = None  # frames a backend's own sensors delivered (CARLA); None:
    # sensor perception renders them from this ground truth (the embedded world's rig)


class Simulator(Protocol):
    """A world backend. One episode: ``reset`` (or ``respawn``) then ``step`` until done."""

    @property
    def map_view(self) -> MapView:
        """The static map (built once per network)."""
        ...

    def reset(self, scenario: object, seed: int) -> Observation: ...

    def respawn(self, scenario: object, seed: int) -> Observation:
        """A new episode without reloading the simulation where the backend can (the RL
        reset); a backend that cannot implements it as ``reset``."""
        ...

    def step(self, command: ControlCommand, turn: Turn) -> Observation: ...

    def map_files(self) -> dict[str, str | None]:
        """What a replay needs to redraw the map, written into ``meta.json``; the SUMO
        backend: ``net_file``, ``poly_file``, ``add_file`` (None where it has none)."""
        ...

    def plan_route(self, route: Any) -> Any:
        """A ``world.route.Route`` resolved on this world's map: a ``RoutePlan`` (the roads,
        the route's line and length, its junctions); a ``RouteError`` where it does not fit."""
        ...

    def hazard_record(self) -> dict[str, object]:
        """The episode's scenario hazard for the summary: ``kind``, ``present``,
        ``first_tick``, ``detail`` (``{"kind": "none"}`` before any episode)."""
        ...

    def close(self) -> None: ...
