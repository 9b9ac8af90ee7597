"""Routes on a CARLA map: a start road and the turns at its junctions -> the roads driven.

The SUMO backend's rule (:mod:`asildrive.world.sumo.routeplan`) on the map's junction graph
(:func:`.routegen.junction_graph`): a turn is taken at every junction with a choice; where there
is one way on, the route takes it while turns remain; it ends at the end of the road its last
turn enters. The line is the roads' lane centre lines and the junction connections between
them, ~1 m apart, in our frame.
"""

from __future__ import annotations

import itertools
import math

from asildrive.world.carla.mapview import SPACING_M, TOWN_LIMIT_MPS
from asildrive.world.carla.routegen import Exit
from asildrive.world.mapview import MapView
from asildrive.world.route import Route, RouteError, RoutePlan

MAX_ROADS = 200


def plan_route(view: MapView, graph: dict[str, tuple[Exit, ...]], route: Route) -> RoutePlan:
    """``route`` resolved on the map; a RouteError naming the route, the road and the choices
    where a turn or the start does not exist."""
    if route.start not in graph:
        raise RouteError(f"{route.source}: route {route.name}: no road {route.start!r} here")
    roads, junctions, turns = [route.start], [], list(route.turns)
    while len(roads) < MAX_ROADS:
        exits = graph.get(roads[-1], ())
        if not exits or (len(exits) == 1 and not turns):
            break
        if len(exits) == 1:
            pick = exits[0]
        else:
            if not turns:
                break
            turn = turns.pop(0)
            pick = next((e for e in exits if e.turn is turn), None)
            if pick is None:
                choices = ", ".join(sorted({e.turn.value for e in exits}))
                raise RouteError(
                    f"{route.source}: route {route.name}: no {turn.value} turn at the end of "
                    f"road {roads[-1]} (choose from: {choices})"
                )
        control = "traffic_light" if _stop_line(view, roads[-1]) else "priority"
        junctions.append((str(pick.junction), control, pick.turn.value))
        roads.append(pick.to_road)
    if turns:
        raise RouteError(
            f"{route.source}: route {route.name}: the roads end after "
            f"{len(route.turns) - len(turns)} of {len(route.turns)} turns (at road {roads[-1]})"
        )
    points = _line(view, roads)
    length = sum(math.dist(a, b) for a, b in itertools.pairwise(points))
    return RoutePlan(tuple(roads), points, length, tuple(junctions), TOWN_LIMIT_MPS)


def _stop_line(view: MapView, road: str) -> bool:
    return any(r.id == road and r.stop_line for r in view.roads)


def _line(view: MapView, roads: list[str]) -> tuple[tuple[float, float], ...]:
    """The roads' centre lines joined (a junction's connection is the straight gap between)."""
    points: list[tuple[float, float]] = []
    for road in roads:
        for p in view.lane(road).shape:
            if not points or math.dist(points[-1], p) >= SPACING_M * 0.5:
                points.append(p)
    return tuple(points)
