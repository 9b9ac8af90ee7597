"""Routes on a SUMO network: a start road and the turns at its junctions -> the roads driven.

A turn is taken at every junction with a choice (more than one way on for a car); where there
is only one way on, the route takes it while turns remain. The route ends at the end of the
road its last turn enters.
"""

from __future__ import annotations

from asildrive.world.route import Route, RouteError, RoutePlan
from asildrive.world.sumo.network import RoadNetwork

MAX_ROADS = 200  # a route longer than this is a loop, not a route


def plan_route(network: RoadNetwork, route: Route) -> RoutePlan:
    """``route`` resolved on ``network``; a :class:`RouteError` naming the route, the road and
    the choices where a turn or the start does not exist."""
    if route.start not in network.road_edges:
        raise RouteError(f"{route.source}: route {route.name}: no road {route.start!r} here")
    roads, junctions = [route.start], []
    turns = list(route.turns)
    while len(roads) < MAX_ROADS:
        exits = network.exits(roads[-1])
        if not exits:
            break
        if len(exits) == 1:
            if not turns:
                break
            only = exits[0]
            junctions.append((network.junction_of(roads[-1]), only.control.value, only.turn.value))
            roads.append(only.to_edge)
            continue
        if not turns:
            break
        turn = turns.pop(0)
        match = next((e for e in exits if e.turn is turn), None)
        if match is None:
            choices = ", ".join(sorted({e.turn.value for e in exits}))
            raise RouteError(
                f"{route.source}: route {route.name}: no {turn.value} turn at the end of road "
                f"{roads[-1]} (choose from: {choices})"
            )
        junctions.append((network.junction_of(roads[-1]), match.control.value, turn.value))
        roads.append(match.to_edge)
    if turns:
        raise RouteError(
            f"{route.source}: route {route.name}: the roads end after "
            f"{len(route.turns) - len(turns)} of {len(route.turns)} turns (at road {roads[-1]})"
        )
    path = network.route_path(roads, 1.0)
    limits = [network.lane_speed(network.driving_lane(r)) for r in roads]
    return RoutePlan(
        roads=tuple(roads),
        points=tuple(path.points),
        length_m=path.length,
        junctions=tuple(junctions),
        speed_limit_mps=max(limits),
    )
