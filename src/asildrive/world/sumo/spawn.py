"""Spawning: where the ego starts, putting it into SUMO and the lights at the
start of an episode. The ego is SUMO vehicle :data:`EGO_ID`; traffic is :mod:`.traffic`."""

from __future__ import annotations

import random
from typing import Any

from asildrive.world.ego import EgoVehicle
from asildrive.world.geometry import point_along
from asildrive.world.sumo.egoroute import EgoRoute
from asildrive.world.sumo.network import RoadNetwork
from asildrive.world.sumo.traffic import EGO_TYPE

EGO_ID = "ego"


def random_start(network: RoadNetwork, rng: random.Random) -> str:
    candidates = [
        e for e in network.road_edges if network.edge_length(e) >= 30.0 and network.exits(e)
    ]
    return rng.choice(candidates or list(network.road_edges))


def free_start(network: RoadNetwork, ls: Any, rng: random.Random) -> str:
    """A random start edge whose first 20 m hold no vehicle (the ego is inserted there)."""
    candidates = sorted(
        e for e in network.road_edges if network.edge_length(e) >= 30.0 and network.exits(e)
    )
    occupied = {
        ls.vehicle.getRoadID(v)
        for v in ls.vehicle.getIDList()
        if ls.vehicle.getLanePosition(v) < 25.0
    }
    free = [e for e in candidates if e not in occupied]
    return rng.choice(free or candidates)


def ego_start_s(network: RoadNetwork, edge: str) -> float:
    """Where the ego's front bumper starts on ``edge``'s driving lane (m from its start)."""
    return min(8.0, network.edge_length(edge) * 0.3)


def add_ego(
    ls: Any,
    network: RoadNetwork,
    route: EgoRoute,
    speed_mps: float,
    route_id: str = "ego_route",
) -> EgoVehicle:
    """Insert the ego at the start of ``route`` and return our model of it, placed there."""
    edge = route.current
    ls.route.add(route_id, route.sumo_route())
    lane = network.driving_lane(edge)
    pos = ego_start_s(network, edge)
    # inserted standing (so a close lead passes SUMO's insertion checks); our model has the
    # scenario's speed and SUMO is told it from the first tick on
    ls.vehicle.add(
        EGO_ID,
        route_id,
        typeID=EGO_TYPE,
        departPos=f"{pos:.1f}",
        departSpeed="0",
        departLane=lane.rsplit("_", 1)[1],
    )
    ls.vehicle.setSpeedMode(EGO_ID, 0)
    ls.vehicle.setLaneChangeMode(EGO_ID, 0)
    route.changed = False
    x, y, yaw = point_along(network.lane_shape(lane), pos)
    return EgoVehicle.at_front(x, y, yaw, speed_mps)


def remove_ego(ls: Any, radius_m: float) -> None:
    """Take the ego and its context subscriptions out of SUMO (if it is still there)."""
    tc = ls.constants
    if EGO_ID in ls.vehicle.getIDList():
        for domain in (tc.CMD_GET_VEHICLE_VARIABLE, tc.CMD_GET_PERSON_VARIABLE):
            ls.vehicle.unsubscribeContext(EGO_ID, domain, radius_m)
        ls.vehicle.remove(EGO_ID)


def shuffle_signals(ls: Any, rng: random.Random) -> None:
    """Start every light at a seeded point of its cycle (SUMO starts them all at phase 0,
    so short episodes would never see a yellow)."""
    for tl in sorted(ls.trafficlight.getIDList()):
        phases = ls.trafficlight.getAllProgramLogics(tl)[0].phases
        k = rng.randrange(len(phases))
        ls.trafficlight.setPhase(tl, k)
        ls.trafficlight.setPhaseDuration(tl, rng.uniform(0.5, phases[k].duration))
