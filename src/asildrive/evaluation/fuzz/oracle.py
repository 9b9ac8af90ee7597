"""What the fuzzer looks for: the Leaderboard's infractions as oracles, each with the junction
it happened at, and the driving-quality badness that guides the search.

:class:`FuzzMonitor` rides along an episode (``run_episode(monitor=...)``): it ends the episode
exactly as the roaming rules do (a collision or leaving the road; no progress for a minute), so
an episode replayed by ``asildrive run`` is the same episode, and it records per tick

- the minimum time to collision with an actor in the ego's path (same-direction corridor
  ahead, closing speed > 0.1 m/s), capped at :data:`TTC_CAP_S`;
- hard-braking ticks: longitudinal acceleration below :data:`HARD_BRAKE_MPS2` (nuPlan's comfort
  bound on deceleration, -4.05 m/s^2, rounded) while the ego moves;
- the largest lane-centre error;
- every oracle event with the junction the ego was in, approaching (within
  :data:`JUNCTION_AHEAD_M`) or had just left (within :data:`JUNCTION_BEHIND_M`), else ``none``.

The failure kinds are the Leaderboard's infraction names (``collisions_pedestrian`` counts
cyclists too, as the Leaderboard does; ``crosswalk_yield`` is ours; ``outside_route_lanes`` is
the ego leaving the road; ``vehicle_blocked`` an episode that ended blocked). A lane invasion is
no infraction.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any

from asildrive.defaults import TICK_S
from asildrive.world import oracles
from asildrive.world.base import EventKind, Observation

TTC_CAP_S = 10.0
HARD_BRAKE_MPS2 = -4.0
MOVING_MPS = 0.5  # hard braking counts only while the ego moves (braking at rest is no event)
JUNCTION_AHEAD_M = 30.0
JUNCTION_BEHIND_M = 20.0
NO_JUNCTION = "none"
KINDS = {
    EventKind.COLLISION_PEDESTRIAN.value: "collisions_pedestrian",
    EventKind.COLLISION_CYCLIST.value: "collisions_pedestrian",
    EventKind.COLLISION_VEHICLE.value: "collisions_vehicle",
    EventKind.COLLISION_STATIC.value: "collisions_layout",
    EventKind.RED_LIGHT.value: "red_light",
    EventKind.STOP_SIGN.value: "stop_infraction",
    EventKind.CROSSWALK_YIELD.value: "crosswalk_yield",
    EventKind.OFF_ROAD.value: "outside_route_lanes",
}
BLOCKED = "vehicle_blocked"


class FuzzMonitor:
    """Ends the episode as the roaming rules do and measures what the fuzzer needs."""

    def __init__(self, network: Any = None) -> None:
        self.network = network  # a RoadNetwork (junction ids), or None: every junction "none"
        self.min_ttc_s = TTC_CAP_S
        self.hard_brake_ticks = 0
        self.max_lane_error_m = 0.0
        self.events: list[dict[str, Any]] = []
        self._progress_tick, self._progress_m = 0, 0.0
        self._ahead: str | None = None
        self._inside: str | None = None
        self._left: tuple[str, float] | None = None

    def update(self, obs: Observation) -> bool:
        ego = obs.ego
        self.min_ttc_s = min(self.min_ttc_s, time_to_collision(obs))
        self.hard_brake_ticks += ego.accel_mps2 < HARD_BRAKE_MPS2 and ego.speed_mps > MOVING_MPS
        self.max_lane_error_m = max(self.max_lane_error_m, abs(obs.lane.center_offset_m))
        junction = self._junction(obs)
        for e in obs.events:
            self.events.append(
                {"kind": e.kind.value, "tick": e.tick, "junction": junction, "detail": e.detail}
            )
        if ego.distance_m - self._progress_m >= oracles.THRESHOLDS.blocked_progress_m:
            self._progress_tick, self._progress_m = obs.tick, ego.distance_m
        blocked = (obs.tick - self._progress_tick) * TICK_S >= oracles.THRESHOLDS.blocked_after_s
        return bool({e.kind for e in obs.events} & oracles.ENDING) or blocked

    def _junction(self, obs: Observation) -> str:
        inter, ego = obs.intersection, obs.ego
        if inter.at_intersection:
            if self._inside is None:
                self._inside = self._ahead or self._junction_of(ego.road_id)
            self._left = None
            return self._inside or NO_JUNCTION
        if self._inside is not None:  # just left it
            self._left, self._inside = (self._inside, ego.distance_m), None
        self._ahead = None
        if inter.distance_m <= JUNCTION_AHEAD_M:
            self._ahead = self._junction_of(ego.road_id)
            if self._ahead is not None:
                return self._ahead
        if self._left is not None and ego.distance_m - self._left[1] <= JUNCTION_BEHIND_M:
            return self._left[0]
        return NO_JUNCTION

    def _junction_of(self, road_id: str) -> str | None:
        """The junction at the end of ``road_id`` if it is a real one (three legs or more)."""
        if self.network is None or not road_id:
            return None
        try:
            if road_id.startswith(":"):
                return road_id[1:].rsplit("_", 1)[0]
            if not self.network.is_real_junction(road_id):
                return None
            return str(self.network.junction_of(road_id))
        except (KeyError, AttributeError, TypeError):
            return None

    def summary(self) -> dict[str, Any]:
        return {
            "fuzz": {
                "min_ttc_s": round(self.min_ttc_s, 3),
                "hard_brake_ticks": self.hard_brake_ticks,
                "max_lane_error_m": round(self.max_lane_error_m, 3),
                "events": self.events,
            }
        }


def time_to_collision(obs: Observation) -> float:
    """The smallest TTC to an actor ahead in the ego's corridor (capped at TTC_CAP_S)."""
    ego = obs.ego
    c, s = math.cos(ego.yaw), math.sin(ego.yaw)
    best = TTC_CAP_S
    for a in obs.actors:
        dx, dy = a.x - ego.x, a.y - ego.y
        lon = c * dx + s * dy
        if lon <= 0.0 or lon > 60.0:
            continue
        if abs(-s * dx + c * dy) > (ego.width_m + a.width_m) / 2.0 + 0.3:
            continue
        closing = ego.speed_mps - a.speed_mps * math.cos(a.yaw - ego.yaw)
        if closing <= 0.1:
            continue
        gap = max(lon - (ego.length_m + a.length_m) / 2.0, 0.0)
        best = min(best, gap / closing)
    return best


def failures(summary: Mapping[str, Any], template: str) -> list[str]:
    """The distinct failure keys ``kind__template__junction`` of an episode, sorted."""
    if summary.get("outcome") == "error":
        return []
    keys = {
        failure_key(KINDS[e["kind"]], template, e.get("junction") or NO_JUNCTION)
        for e in (summary.get("fuzz") or {}).get("events", [])
        if e["kind"] in KINDS
    }
    if summary.get("outcome") == "blocked":
        keys.add(failure_key(BLOCKED, template, NO_JUNCTION))
    return sorted(keys)


def failure_key(kind: str, template: str, junction: str) -> str:
    return f"{kind}__{template}__{junction}"


def badness(summary: Mapping[str, Any]) -> float:
    """Driving-quality badness in [0, 3] (higher: closer to a failure): the minimum TTC's
    shortfall below the cap (squared), hard-braking ticks (20 or more: 1) and the largest lane
    error as a share of the off-road offset, each in [0, 1]."""
    if summary.get("outcome") == "error":
        return 0.0
    q = summary.get("fuzz") or {}
    ttc = (TTC_CAP_S - min(q.get("min_ttc_s", TTC_CAP_S), TTC_CAP_S)) / TTC_CAP_S
    braking = min(q.get("hard_brake_ticks", 0) / 20.0, 1.0)
    lane = min(q.get("max_lane_error_m", 0.0) / oracles.THRESHOLDS.off_road_offset_m, 1.0)
    return round(ttc**2 + braking + lane, 4)


def count_kinds(keys: Iterable[str]) -> dict[str, int]:
    counts: dict[str, int] = {}
    for key in keys:
        kind = key.split("__", 1)[0]
        counts[kind] = counts.get(kind, 0) + 1
    return dict(sorted(counts.items()))
