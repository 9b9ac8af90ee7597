"""Sight lines: which actors the ego cannot see, and whether it can see the cross traffic of
the junction ahead (buildings from the map, standing vehicles from the tick)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from asildrive.messages import IntersectionInfo, ObjectClass
from asildrive.world import oracles
from asildrive.world.base import ActorState
from asildrive.world.ego import EgoVehicle
from asildrive.world.geometry import Point, point_along, point_from_end
from asildrive.world.sumo.network import RoadNetwork


class SightLines:
    """One per world: the probes are per network, the sight profiles per episode (parked cars
    differ; a respawn keeps them)."""

    def __init__(
        self, network: RoadNetwork, probe_m: float, approach_m: float, fov_half_deg: float
    ) -> None:
        self.network = network
        self.probe_m, self.approach_m = probe_m, approach_m
        self._fov_cos = math.cos(math.radians(fov_half_deg))
        self._probes: dict[tuple[str, str], np.ndarray] = {}
        self._profiles: dict[tuple[str, str], np.ndarray] = {}

    def new_episode(self) -> None:
        self._profiles = {}

    def cross_traffic_observable(
        self, junction: IntersectionInfo, approach: str, parked: Sequence[ActorState]
    ) -> bool:
        """False when buildings or parked cars hide a cross road of the junction ahead.

        Buildings and parked cars do not move during an episode, so the answer depends only on
        where the ego is on its approach: it is computed once per approach (every metre of the
        last 60 m of the lane, the ego's front on the lane centre) and looked up."""
        if not (junction.approaching or junction.at_intersection):
            return True
        node = self.network.junction_of(approach)
        key = (node, approach)
        profile = self._profiles.get(key)
        if profile is None:
            profile = self._profiles[key] = self._compute(node, approach, parked)
        return bool(profile[min(round(junction.distance_m), len(profile) - 1)])

    def _compute(self, node: str, approach: str, parked: Sequence[ActorState]) -> np.ndarray:
        probes = self.probes(node, approach)
        steps = int(self.approach_m) + 11
        if not len(probes):
            return np.ones(steps, dtype=bool)
        net = self.network
        shape = net.lane_shape(net.driving_lane(approach))
        length = net.edge_length(approach)
        seen = []
        for d in range(steps):
            eye = point_along(shape, max(length - d, 0.0))[:2]
            ok = bool(net.buildings.visible(eye, probes).all())
            if ok and parked:
                ok = not oracles.shadowed(eye, probes, (), parked).any()
            seen.append(ok)
        return np.array(seen, dtype=bool)

    def probes(self, node: str, approach: str) -> np.ndarray:
        """(N, 2) probe points up the other incoming roads of ``node``."""
        key = (node, approach)
        found = self._probes.get(key)
        if found is None:
            incoming = self.network.incoming_edges(node)
            points = [self.probe(e) for e in incoming if e != approach]
            found = np.array([p for p in points if p is not None], dtype=float).reshape(-1, 2)
            self._probes[key] = found
        return found

    def probe(self, edge: str) -> Point | None:
        """A point ``probe_m`` up ``edge`` from its end (None for an edge under 5 m)."""
        net = self.network
        shape = net.lane_shape(net.driving_lane(edge))
        length = net.edge_length(edge)
        if length < 5.0:
            return None
        x, y, _ = point_from_end(shape, min(self.probe_m, length - 1.0))
        return x, y

    def occluded(self, actors: tuple[ActorState, ...], ego: EgoVehicle) -> frozenset[str]:
        """Actors in the camera's field of view whose centre is out of sight: behind a building
        or a standing vehicle (actors outside the field of view are not judged)."""
        eye = ex, ey = ego.front
        c, s = math.cos(ego.yaw), math.sin(ego.yaw)
        limit = self._fov_cos
        judged = []
        for a in actors:
            dx, dy = a.x - ex, a.y - ey
            d = math.hypot(dx, dy)
            if d > 1e-6 and c * dx + s * dy >= limit * d:
                judged.append(a)
        if not judged:
            return frozenset()
        clear = self.network.buildings.sight_clear(eye, [(a.x, a.y) for a in judged])
        blockers = [
            a for a in actors if a.kind is ObjectClass.VEHICLE and (a.parked or a.speed_mps < 0.5)
        ]
        return frozenset(
            a.id
            for a, ok in zip(judged, clear, strict=True)
            if not ok or oracles.body_hides(eye, a.x, a.y, a.id, blockers)
        )
