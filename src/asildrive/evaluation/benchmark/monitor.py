"""The route episode's judge: the Leaderboard's criteria fed from each tick's observation.

It decides when a route ends (goal reached, deviation > 30 m, blocked 180 s, route timeout, as
Leaderboard 2.0 defines them; collisions do not end a route) and writes the summary's
``route`` record: completion, every infraction (collisions deduplicated as the Leaderboard
does, each labelled at fault or not), the minimum-speed checkpoints with the background speeds,
outside-lanes percentage, both penalties, comfort and time with TTC < 1.5 s.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from asildrive.defaults import TICK_S
from asildrive.evaluation.leaderboard.collisions import at_fault
from asildrive.evaluation.leaderboard.criteria import (
    Blocked,
    CollisionLog,
    InRoute,
    MinimumSpeed,
    OutsideRouteLanes,
    RouteCompletion,
    RouteTimeout,
)
from asildrive.evaluation.leaderboard.score import driving_score, penalty_20, penalty_21, success
from asildrive.messages import LaneRelation
from asildrive.world.base import EventKind, Observation
from asildrive.world.oracles import background_speeds
from asildrive.world.route import RoutePlan

TTC_LIMIT_S = 1.5
_COLLISION = {
    EventKind.COLLISION_VEHICLE: "vehicle",
    EventKind.COLLISION_CYCLIST: "cyclist",
    EventKind.COLLISION_PEDESTRIAN: "pedestrian",
    EventKind.COLLISION_STATIC: "static",
}


class RouteMonitor:
    """One route episode's Leaderboard criteria (``Episode``'s ``monitor``)."""

    def __init__(self, plan: RoutePlan) -> None:
        points = np.asarray(plan.points, dtype=float)
        self.plan = plan
        self.completion = RouteCompletion(points)
        self.in_route = InRoute(points)
        self.outside = OutsideRouteLanes()
        self.min_speed = MinimumSpeed(plan.length_m)
        self.blocked = Blocked()
        self.timeout = RouteTimeout(points)
        self.collisions = CollisionLog()
        self.collision_records: list[dict[str, Any]] = []
        self.counts = {"red_light": 0, "stop_sign": 0}
        self._ids: dict[str, int] = {}
        self.t: list[float] = []
        self.x: list[float] = []
        self.y: list[float] = []
        self.yaw: list[float] = []
        self.speed: list[float] = []
        self.ttc_ticks = 0
        self.status = "running"
        self._distance = 0.0

    def update(self, obs: Observation) -> bool:
        """Judge one tick; True when the route is over."""
        e, t = obs.ego, obs.time_s
        self.t.append(t)
        self.x.append(e.x)
        self.y.append(e.y)
        self.yaw.append(e.yaw)
        self.speed.append(e.speed_mps)
        self.collisions.update(t, e.x, e.y)
        self._events(obs)
        self.completion.update(e.x, e.y)
        deviated = self.in_route.update(e.x, e.y)
        step, self._distance = e.distance_m - self._distance, e.distance_m
        self.outside.update(step, self._outside(obs))
        self.min_speed.update(self.completion.passed_m, e.speed_mps, background_speeds(obs))
        self.ttc_ticks += self._ttc(obs) < TTC_LIMIT_S
        timed_out = self.timeout.update(t, e.x, e.y, obs.road.speed_limit_kmh / 3.6)
        for status, ended in (
            ("completed", self.completion.completed),
            ("route_deviation", deviated),
            ("blocked", self.blocked.update(t, e.speed_mps)),
            ("route_timeout", timed_out),
        ):
            if ended:
                self.status = status
                return True
        return False

    def _events(self, obs: Observation) -> None:
        e = obs.ego
        for ev in obs.events:
            if ev.kind is EventKind.RED_LIGHT:
                self.counts["red_light"] += 1
            elif ev.kind is EventKind.STOP_SIGN:
                self.counts["stop_sign"] += 1
            elif ev.kind in _COLLISION:
                actor = self._ids.setdefault(ev.other or f"@{ev.tick}", len(self._ids) + 1)
                kind = _COLLISION[ev.kind]
                if self.collisions.add(obs.time_s, actor, kind, e.x, e.y):
                    self.collision_records.append(self._collision(obs, ev.other, kind))

    def _collision(self, obs: Observation, other: str, kind: str) -> dict[str, Any]:
        e = obs.ego
        a = next((a for a in obs.actors if a.id == other), None)
        ax, ay = (a.x, a.y) if a is not None else (e.x, e.y)
        forward = (ax - e.x) * math.cos(e.yaw) + (ay - e.y) * math.sin(e.yaw)
        fault = at_fault(self.t, self.speed, obs.time_s, forward, e.length_m)
        return {
            "tick": obs.tick,
            "kind": "vehicle" if kind == "cyclist" else kind,
            "other": kind,
            "ego_speed_mps": round(e.speed_mps, 3),
            "at_fault": fault,
        }

    @staticmethod
    def _outside(obs: Observation) -> bool:
        """Outside the route's lanes: over the lane's edge (the other lane or off the road)."""
        lane = obs.lane
        return abs(lane.center_offset_m) > lane.lane_width_m / 2.0

    @staticmethod
    def _ttc(obs: Observation) -> float:
        """Ground-truth time to collision with the nearest road user ahead in the ego's lane."""
        e, best = obs.ego, math.inf
        c, s = math.cos(e.yaw), math.sin(e.yaw)
        for a in obs.actors:
            if obs.relations.get(a.id) is not LaneRelation.EGO_LANE:
                continue
            ahead = (a.x - e.x) * c + (a.y - e.y) * s
            gap = ahead - (e.length_m + a.length_m) / 2.0
            closing = e.speed_mps - a.speed_mps * math.cos(a.yaw - e.yaw)
            if ahead > 0 and closing > 0:
                best = min(best, max(gap, 0.0) / closing)
        return best

    def summary(self) -> dict[str, Any]:
        """The ``route`` record and the summary keys it decides (outcome, score, completion)."""
        self.min_speed.finish()
        if self.status == "running":  # the tick limit (the longest timeout the route can have)
            self.status = "route_timeout"
        counts = {**self.collisions.counts, **self.counts}
        counts["route_deviation"] = int(self.status == "route_deviation")
        counts["blocked"] = int(self.status == "blocked")
        counts["route_timeout"] = int(self.status == "route_timeout")
        pct = self.completion.percentage
        outside = self.outside.percentage
        checkpoints = self.min_speed.checkpoint_percentages
        p20 = penalty_20(counts, outside, checkpoints)
        p21 = penalty_21(counts, outside, checkpoints)
        record = {
            "length_m": round(self.plan.length_m, 3),
            "status": self.status,
            "completion_pct": round(pct, 4),
            "infractions": counts,
            "collisions": self.collision_records,
            "outside_lanes_pct": round(outside, 4),
            "min_speed_pct": checkpoints,
            "min_speed_background_mps": [
                None if s is None else [round(s[0], 3), round(s[1], 3)]
                for s in self.min_speed.checkpoint_speeds
            ],
            "penalty_20": round(p20, 6),
            "penalty_21": round(p21, 6),
            "driving_score_20": round(driving_score(pct, p20), 4),
            "driving_score_21": round(driving_score(pct, p21), 4),
            "success": success(pct, counts, outside),
            "mean_speed_mps": round(float(np.mean(self.speed)), 4) if self.speed else 0.0,
            "ttc_below_1_5_s": round(self.ttc_ticks * TICK_S, 3),
            "comfort": self._comfort(),
        }
        return {
            "route": record,
            "outcome": self.status,
            "driving_score": round(driving_score(pct, p20) / 100.0, 4),
            "route_completion": round(pct / 100.0, 4),
            "infraction_penalty": round(p20, 4),
        }

    def _comfort(self) -> float | None:
        from asildrive.evaluation.leaderboard.comfort import comfort

        arrays = (np.asarray(v, dtype=float) for v in (self.t, self.x, self.y, self.yaw))
        share = comfort(*arrays).share
        return None if math.isnan(share) else round(float(share), 4)
