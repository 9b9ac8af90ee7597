"""Seeded NPC traffic in SUMO: vehicles and cyclists on random routes, pedestrians walking between
random sidewalks (crossing at crosswalks), parked cars at the kerb (static, ours).

Vehicles that arrive are replaced, so the density holds over an episode.
"""

from __future__ import annotations

import dataclasses
import math
import random
from typing import Any

from asildrive.defaults import CYCLIST_MAX_SPEED_MPS, EGO_LENGTH_M, EGO_WIDTH_M
from asildrive.messages import ObjectClass
from asildrive.world.base import ActorState
from asildrive.world.geometry import point_along
from asildrive.world.sumo.network import RoadNetwork

CAR_TYPE = "npc_car"
BIKE_TYPE = "npc_bike"
EGO_TYPE = "ego_car"
PARKED_LENGTH_M = 4.5
PARKED_WIDTH_M = 1.9


def define_types(ls: Any) -> None:
    """Vehicle types: NPC cars, cyclists and the ego (SUMO's Krauss model for NPCs)."""
    ls.vehicletype.copy("DEFAULT_VEHTYPE", CAR_TYPE)
    ls.vehicletype.setSpeedFactor(CAR_TYPE, 1.0)
    ls.vehicletype.copy("DEFAULT_BIKETYPE", BIKE_TYPE)
    ls.vehicletype.setMaxSpeed(BIKE_TYPE, CYCLIST_MAX_SPEED_MPS)
    ls.vehicletype.copy("DEFAULT_VEHTYPE", EGO_TYPE)
    ls.vehicletype.setLength(EGO_TYPE, EGO_LENGTH_M)
    ls.vehicletype.setWidth(EGO_TYPE, EGO_WIDTH_M)
    ls.vehicletype.setMinGap(EGO_TYPE, 1.0)


@dataclasses.dataclass
class Traffic:
    network: RoadNetwork
    rng: random.Random
    vehicles: int
    cyclists: int
    pedestrians: int
    avoid_edge: str = ""
    _serial: int = 0
    parked: tuple[ActorState, ...] = ()

    def populate(self, ls: Any, parked: int) -> None:
        for _ in range(self.vehicles):
            self.add_vehicle(ls, CAR_TYPE, "v")
        for _ in range(self.cyclists):
            self.add_vehicle(ls, BIKE_TYPE, "b")
        for _ in range(self.pedestrians):
            self.add_person(ls)
        self.parked = self._parked(parked)

    def _id(self, prefix: str) -> str:
        self._serial += 1
        return f"{prefix}{self._serial}"

    def _random_route(self, ls: Any, vclass: str) -> list[str]:
        edges = self.network.road_edges
        for _ in range(10):
            a, b = self.rng.sample(edges, 2)
            if a == self.avoid_edge:
                continue
            route = ls.simulation.findRoute(a, b, vType=vclass).edges
            if len(route) >= 2:
                return list(route)
        return []

    def add_vehicle(self, ls: Any, vtype: str, prefix: str) -> str | None:
        route = self._random_route(ls, vtype)
        if not route:
            return None
        vid = self._id(prefix)
        ls.route.add(f"r_{vid}", route)
        pos = self.rng.uniform(0.0, max(self.network.edge_length(route[0]) - 5.0, 0.0))
        ls.vehicle.add(
            vid,
            f"r_{vid}",
            typeID=vtype,
            departPos=f"{pos:.1f}",
            departSpeed="desired",
            departLane="best",
        )
        return vid

    def add_person(self, ls: Any) -> str | None:
        edges = self.network.road_edges
        a, b = self.rng.sample(edges, 2)
        stages = ls.simulation.findIntermodalRoute(a, b, modes="")
        if not stages:
            return None
        pid = self._id("p")
        ls.person.add(pid, a, self.rng.uniform(0.0, self.network.edge_length(a)))
        for stage in stages:
            ls.person.appendStage(pid, stage)
        return pid

    def replenish(self, ls: Any, arrived_vehicles: int, arrived_persons: int) -> None:
        """Replace what arrived, keeping the mix of cars and cyclists."""
        for _ in range(arrived_vehicles):
            bike = self.rng.random() < self.cyclists / max(self.vehicles + self.cyclists, 1)
            self.add_vehicle(ls, BIKE_TYPE if bike else CAR_TYPE, "b" if bike else "v")
        for _ in range(arrived_persons):
            self.add_person(ls)

    def _parked(self, count: int) -> tuple[ActorState, ...]:
        spots = list(self.network.parking)
        cars = []
        for spot in spots:
            shape = self.network.lane_shape(spot.lane_id)
            width = self.network.lane_width(spot.lane_id)
            for k in range(spot.capacity):
                if len(cars) >= count or self.rng.random() < 0.3:
                    continue
                along = spot.start_m + (k + 0.5) * (PARKED_LENGTH_M + 1.0)
                if along > spot.end_m:
                    break
                x, y, yaw = point_along(shape, along)
                off = width / 2.0 + PARKED_WIDTH_M / 2.0 + 0.2  # beside the lane, on the right
                cars.append(
                    ActorState(
                        f"parked_{spot.id}_{k}",
                        ObjectClass.VEHICLE,
                        x + off * math.sin(yaw),
                        y - off * math.cos(yaw),
                        yaw,
                        0.0,
                        PARKED_LENGTH_M,
                        PARKED_WIDTH_M,
                        spot.lane_id,
                        True,
                    )
                )
        return tuple(cars)
