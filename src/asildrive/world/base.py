"""The simulator boundary: what a world backend (embedded SUMO, CARLA) gives the stack each tick.

A backend implements :class:`Simulator`: ``reset(scenario, seed) -> Observation`` and
``step(command, decision) -> Observation``. An Observation is ground truth plus events; the
perception layer turns it into the PerceptionState the agents read. Poses are in the map frame
(x east, y north, metres; yaw in radians, counter-clockwise from east).
"""

from __future__ import annotations

import dataclasses
import enum
import math
from collections.abc import Mapping
from typing import Protocol

from asildrive.errors import UserError
from asildrive.frozen import Label, frozen
from asildrive.messages import (
    ControlCommand,
    Decision,
    IntersectionInfo,
    LaneGeometry,
    LaneRelation,
    ObjectClass,
    RoadInfo,
    SensorFault,
    TrafficLightInfo,
    Turn,
)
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
    lane_id: str = ""  # SUMO lane / crossing id when known
    parked: bool = False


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
    edge_id: str
    distance_m: float  # driven since reset

    @property
    def front_bumper(self) -> tuple[float, float]:
        half = self.length_m / 2.0
        return self.x + half * math.cos(self.yaw), self.y + half * math.sin(self.yaw)


@frozen
class SignalState:
    """One signal the replay can draw: its stop-line position and state."""

    id: str
    x: float
    y: float
    state: str  # "r", "y", "g" as SUMO's link states, lower-cased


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


class Simulator(Protocol):
    """A world backend. One episode: ``reset`` then ``step`` until done."""

    def reset(self, scenario: object, seed: int) -> Observation: ...

    def step(self, command: ControlCommand, decision: Decision) -> Observation: ...

    def close(self) -> None: ...
