"""Oracles: what happened to the ego, judged on its true pose; outcome thresholds in one place.

Events per tick: collisions by kind (vehicle, pedestrian, cyclist, static), off-road and lane
invasion, red-light and stop-sign violations, failure to yield to a pedestrian on a crosswalk.
Episode outcome and a CARLA Leaderboard 1.0 style driving score (route completion x product of
infraction penalties) are computed from the events by :func:`outcome` and :func:`driving_score`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from asildrive.defaults import EPISODE_TICKS
from asildrive.messages import (
    IntersectionInfo,
    LaneGeometry,
    ObjectClass,
    Outcome,
    TrafficLightInfo,
)
from asildrive.messages import TrafficLightState as Light
from asildrive.world.base import ActorState, EgoState, Event, EventKind, Observation
from asildrive.world.geometry import Point, box_corners, convex_overlap
from asildrive.world.mapview import MapView


@dataclasses.dataclass(frozen=True)
class OutcomeThresholds:
    """Every threshold that decides how an episode ends (the documented protocol)."""

    max_ticks: int = EPISODE_TICKS  # the RL protocol's episode length
    good_progress_m: float = 100.0  # distance that counts as good progress
    off_road_offset_m: float = 2.5  # |centre offset| beyond this is off the road
    is_curve_1pm: float = 0.01  # |curvature| above this is a curve (radius < 100 m)
    blocked_after_s: float = 60.0  # no progress for this long is "blocked"
    blocked_progress_m: float = 1.0  # ... progress below this counts as none


THRESHOLDS = OutcomeThresholds()
MOVING_MPS = 0.3  # contact counts as the ego's collision only while it moves faster than this

# CARLA Leaderboard 1.0 infraction penalty coefficients
PENALTIES = {
    EventKind.COLLISION_PEDESTRIAN: 0.50,
    EventKind.COLLISION_CYCLIST: 0.50,  # the Leaderboard counts cyclists with pedestrians
    EventKind.COLLISION_VEHICLE: 0.60,
    EventKind.COLLISION_STATIC: 0.65,
    EventKind.RED_LIGHT: 0.70,
    EventKind.STOP_SIGN: 0.80,
}
COLLISION_KINDS = {
    ObjectClass.VEHICLE: EventKind.COLLISION_VEHICLE,
    ObjectClass.PEDESTRIAN: EventKind.COLLISION_PEDESTRIAN,
    ObjectClass.CYCLIST: EventKind.COLLISION_CYCLIST,
    ObjectClass.STATIC: EventKind.COLLISION_STATIC,
}
COLLISIONS = frozenset(COLLISION_KINDS.values())
ENDING = COLLISIONS | {EventKind.OFF_ROAD}  # the events that end an episode


def boxes_block(eye: Point, target: Point, actors: Iterable[ActorState]) -> bool:
    """Whether a vehicle box lies across the line of sight eye -> target (nearer than it)."""
    from asildrive.world.geometry import segment_hits_polygon

    tx, ty = target
    d2 = (tx - eye[0]) ** 2 + (ty - eye[1]) ** 2
    for a in actors:
        if (a.x - eye[0]) ** 2 + (a.y - eye[1]) ** 2 >= d2:
            continue
        corners = box_corners(a.x, a.y, a.yaw, a.length_m, a.width_m)
        if segment_hits_polygon(eye, target, corners):
            return True
    return False


def shadowed(
    eye: Point, targets: np.ndarray, actors: Sequence[ActorState], blockers: Sequence[ActorState]
) -> np.ndarray:
    """Bool per target (``actors[i]`` is target i where given): a blocker's body (a disc of
    half its width) lies on the sight line, nearer than the target and not the target itself."""
    ids = [a.id for a in actors]
    return np.array(
        [
            body_hides(eye, float(x), float(y), ids[i] if i < len(ids) else None, blockers)
            for i, (x, y) in enumerate(np.asarray(targets, dtype=float).reshape(-1, 2))
        ],
        dtype=bool,
    )


def body_hides(
    eye: Point, x: float, y: float, target_id: str | None, blockers: Sequence[ActorState]
) -> bool:
    """Whether a blocker's disc of half its width lies on the sight line from ``eye`` to
    (x, y), between 5 % and 95 % of the way and nearer than the target (not the target)."""
    ex, ey = eye
    dx, dy = x - ex, y - ey
    dd = dx * dx + dy * dy + 1e-9
    for b in blockers:
        cx, cy = b.x - ex, b.y - ey
        if cx * cx + cy * cy >= dd or b.id == target_id:
            continue  # not nearer than the target, or the target itself
        t = (dx * cx + dy * cy) / dd  # the blocker projected on the line
        if 0.05 < t < 0.95 and math.hypot(t * dx - cx, t * dy - cy) < b.width_m / 2.0:
            return True
    return False


class Oracle:
    """Stateful per-episode judge: edge-triggered events so one infraction counts once."""

    def __init__(self, view: MapView, collisions_when_standing: bool = False) -> None:
        self.collisions_when_standing = collisions_when_standing
        self.buildings = view.buildings
        self.crossing_ids = view.crossing_ids
        self._touching: set[str] = set()
        self._off_road = False
        self._invading = False
        self._last_light: TrafficLightInfo | None = None
        self._was_in_junction = False
        self._min_speed_before_junction = math.inf
        self._crossings_judged: set[str] = set()
        self._not_owed: dict[tuple[str, str], bool] = {}  # (walker, crossing) -> it stepped
        # on behind the ego's centre or too close in front of it (first seen on that crossing)
        self._static_contact = False

    def update(
        self,
        tick: int,
        ego: EgoState,
        actors: Sequence[ActorState],
        lane: LaneGeometry,
        light: TrafficLightInfo,
        junction: IntersectionInfo,
    ) -> list[Event]:
        events = self._collisions(tick, ego, actors)
        events += self._lane(tick, ego, lane)
        in_junction = junction.at_intersection
        events += self._signals(tick, ego, light, junction, in_junction)
        events += self._crosswalk(tick, ego, actors)
        self._was_in_junction = in_junction
        self._last_light = light
        return events

    def _collisions(self, tick: int, ego: EgoState, actors: Sequence[ActorState]) -> list[Event]:
        box = box_corners(ego.x, ego.y, ego.yaw, ego.length_m, ego.width_m)
        touching, events = set(), []
        standing = ego.speed_mps < MOVING_MPS
        if standing and not self.collisions_when_standing:  # SUMO's walkers ignore a standing car
            self._touching = {a.id for a in actors if a.id in self._touching}
            return events
        for a in actors:
            if (a.x - ego.x) ** 2 + (a.y - ego.y) ** 2 > 64.0:
                continue
            kind = ObjectClass.STATIC if a.parked else a.kind
            if convex_overlap(box, box_corners(a.x, a.y, a.yaw, a.length_m, a.width_m)):
                touching.add(a.id)
                if a.id not in self._touching:
                    events.append(Event(COLLISION_KINDS[kind], tick, f"{kind.value} {a.id}", a.id))
        self._touching = touching
        building = any(self.buildings.contains(x, y) for x, y in box)
        if building and not self._static_contact:
            events.append(Event(EventKind.COLLISION_STATIC, tick, "building"))
        self._static_contact = building
        return events

    def _lane(self, tick: int, ego: EgoState, lane: LaneGeometry) -> list[Event]:
        events = []
        off = abs(lane.center_offset_m) > THRESHOLDS.off_road_offset_m
        if off and not self._off_road:
            events.append(Event(EventKind.OFF_ROAD, tick, f"offset {lane.center_offset_m:.2f} m"))
        self._off_road = off
        invading = abs(lane.center_offset_m) + ego.width_m / 2.0 > lane.lane_width_m / 2.0 + 0.3
        if invading and not self._invading and not off:
            events.append(
                Event(EventKind.LANE_INVASION, tick, f"offset {lane.center_offset_m:.2f} m")
            )
        self._invading = invading
        return events

    def _signals(
        self, tick: int, ego: EgoState, light: TrafficLightInfo, junction: Any, in_junction: bool
    ) -> list[Event]:
        events = []
        entered = in_junction and not self._was_in_junction
        last = self._last_light
        if entered and last is not None and last.state is Light.RED and last.distance_m < 6.0:
            events.append(Event(EventKind.RED_LIGHT, tick, "entered the junction on red"))
        if not in_junction and junction.distance_m < 10.0:
            self._min_speed_before_junction = min(self._min_speed_before_junction, ego.speed_mps)
        if entered:
            from asildrive.messages import JunctionControl

            if junction.control is JunctionControl.STOP and self._min_speed_before_junction > 0.5:
                events.append(Event(EventKind.STOP_SIGN, tick, "did not stop at the stop line"))
            self._min_speed_before_junction = math.inf
        return events

    def _crosswalk(self, tick: int, ego: EgoState, actors: Sequence[ActorState]) -> list[Event]:
        """A moving ego near a walker on a crossing who was owed a yield.

        Not owed one (:func:`_not_owed_a_yield`): a walker who steps onto the crossing
        beside the car's rear half or behind it (its front has passed the walker's line: town
        seed 99001, a walker 2.8 m behind the rear axle; seed 101016, one stepping off the far
        kerb level with the rear door), or one who steps out so close in front of it that it
        cannot stop short (town_13 seed 2: 4 m ahead of the ego at 13 km/h, which braked
        hard). Where the walker was when it first stood on the crossing decides, not where it
        is now (an ego that creeps past a walker and then speeds up beside it has not
        yielded).
        """
        events = []
        cos_h, sin_h = math.cos(ego.yaw), math.sin(ego.yaw)
        for a in actors:
            if a.kind is not ObjectClass.PEDESTRIAN or a.lane_id not in self.crossing_ids:
                continue
            if a.lane_id in self._crossings_judged:
                continue
            dx, dy = a.x - ego.x, a.y - ego.y
            key = (a.id, a.lane_id)
            radius = CROSSWALK_RADIUS_M + ego.length_m / 2.0
            if key not in self._not_owed:
                self._not_owed[key] = _not_owed_a_yield(ego, dx, dy, cos_h, sin_h, radius)
            near = math.hypot(dx, dy) < radius
            if near and not self._not_owed[key] and ego.speed_mps > 1.0:
                self._crossings_judged.add(a.lane_id)
                events.append(
                    Event(
                        EventKind.CROSSWALK_YIELD,
                        tick,
                        f"passed pedestrian {a.id} on {a.lane_id}",
                        a.id,
                    )
                )
        return events


CROSSWALK_RADIUS_M = 3.0  # a walker on a crossing within this + half the ego's length of its
# centre is passed
YIELD_REACTION_S = 0.5  # a walker who steps onto a crossing where the ego, braking after this
YIELD_DECEL_MPS2 = 4.0  # ... at this (a firm stop), cannot stop before passing it was not owed
# a yield: no pedestrian shall suddenly walk into the path of a vehicle so close that it is
# an immediate hazard (the Uniform Vehicle Code, 11-502(b))


def _not_owed_a_yield(
    ego: EgoState, dx: float, dy: float, cos_h: float, sin_h: float, radius: float
) -> bool:
    """A walker first seen on a crossing at ``(dx, dy)`` from the ego's centre: behind the
    centre, or ahead where the ego cannot stop before its centre comes within ``radius``."""
    along, lateral = dx * cos_h + dy * sin_h, -dx * sin_h + dy * cos_h
    if along < 0.0:
        return True
    if abs(lateral) >= radius:
        return False
    room = along - math.sqrt(radius * radius - lateral * lateral)
    v = max(ego.speed_mps, 0.0)
    return v * YIELD_REACTION_S + v * v / (2.0 * YIELD_DECEL_MPS2) > room


def outcome(
    events: Sequence[Event],
    distance_m: float,
    completed: bool,
    blocked: bool,
    t: OutcomeThresholds = THRESHOLDS,
) -> Outcome:
    """The episode's outcome, in order of precedence."""
    kinds = {e.kind for e in events}
    if kinds & COLLISIONS:
        return Outcome.COLLISION
    if EventKind.OFF_ROAD in kinds:
        return Outcome.OFF_ROAD
    if completed:
        return Outcome.COMPLETED
    if blocked:
        return Outcome.BLOCKED
    if distance_m >= t.good_progress_m:
        return Outcome.GOOD_PROGRESS
    return Outcome.TIMEOUT


def driving_score(
    events: Sequence[Event], distance_m: float, target_m: float
) -> tuple[float, float, float]:
    """(driving score, route completion, infraction penalty), Leaderboard 1.0 style."""
    completion = min(max(distance_m / target_m, 0.0), 1.0) if target_m > 0 else 0.0
    penalty = 1.0
    for e in events:
        penalty *= PENALTIES.get(e.kind, 1.0)
    return completion * penalty, completion, penalty


BACKGROUND_RADIUS_M = 50.0  # background vehicles this near count for the minimum speed (ours)


def background_speeds(obs: Observation) -> tuple[float, ...]:
    """The speeds of the background vehicles for the minimum speed: as the Leaderboard's
    ``MinimumSpeedRouteTest`` (every vehicle whose role is ``background``, standing or
    moving), those within ``BACKGROUND_RADIUS_M`` (its Background Activity keeps its vehicles
    around the ego), parked cars and hazard actors (its scenario actors) left out. Computed
    once per observation (the route monitor and the decision tally both read it)."""
    if _background_cache[0] is obs:
        return _background_cache[1]
    e, r2 = obs.ego, BACKGROUND_RADIUS_M**2
    speeds = tuple(
        a.speed_mps
        for a in obs.actors
        if a.kind is ObjectClass.VEHICLE
        and not a.parked
        and not a.scripted
        and (a.x - e.x) ** 2 + (a.y - e.y) ** 2 <= r2
    )
    _background_cache[0], _background_cache[1] = obs, speeds
    return speeds


_background_cache: list = [None, ()]  # the last observation and its background speeds
