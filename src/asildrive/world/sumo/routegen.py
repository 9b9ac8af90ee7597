"""``asildrive routes generate``: seeded routes for any SUMO network.

Random walks from seeded starts, a random turn at every junction with a choice (never a road
twice), kept when they are 300 m - 2 km long and cross at least 3 junctions with a choice.
The set is chosen greedily so that together the routes cross every light-controlled and every
stop-controlled junction of the network; each route gets one named hazard on a road that suits
it (the kinds in turn, so the set covers every kind the network can host) and a weather preset
of the clear, rain and night families in turn. Routes alternate between the ``dev`` and
``test`` splits.
"""

from __future__ import annotations

import dataclasses
import random
from collections.abc import Callable
from typing import Any

from asildrive.messages import JunctionControl, Turn
from asildrive.world.route import Route, RouteError, RouteHazard, cover
from asildrive.world.scenario import HAZARDS
from asildrive.world.sumo.network import RoadNetwork
from asildrive.world.sumo.routeplan import plan_route
from asildrive.world.weather import WEATHER_FAMILIES, preset_names, weather_family

MIN_LENGTH_M, MAX_LENGTH_M = 300.0, 2000.0
MIN_JUNCTIONS = 3
TARGET_MAX_M = (
    1200.0  # walks aim at 300 m - 1.2 km (a benchmark of 3 seeds x 8 drivers fits a session)
)
CANDIDATES_PER_ROUTE = 60
ROUTE_HAZARDS = tuple(k for k in HAZARDS if k != "none")


def generate_routes(
    network: RoadNetwork, count: int, seed: int, network_name: str, prefix: str = "r"
) -> list[Route]:
    """``count`` routes on ``network`` from ``seed`` (the same seed, the same routes)."""
    rng = random.Random(f"routes-{seed}")
    candidates = _candidates(network, rng, count * CANDIDATES_PER_ROUTE, network_name)
    if len(candidates) < count:
        raise RouteError(
            f"only {len(candidates)} distinct routes of {MIN_LENGTH_M:.0f} m - "
            f"{MAX_LENGTH_M:.0f} m with >= {MIN_JUNCTIONS} junctions fit this network "
            f"({count} asked)"
        )
    chosen = cover([(c, _controls(network, *c)) for c in candidates], count, rng)
    weathers = _weathers(rng, count)
    routes = []
    for i, (start, turns) in enumerate(chosen):
        route = Route(f"{prefix}{i:02d}", network_name, SPLIT[i % 2], start, turns, weathers[i])
        routes.append(_with_hazard(network, route, i // 2))
    return routes


SPLIT = ("dev", "test")


def _candidates(
    network: RoadNetwork, rng: random.Random, tries: int, network_name: str
) -> list[tuple[str, tuple[Turn, ...]]]:
    starts = sorted(e for e in network.road_edges if network.exits(e))
    found: dict[tuple[str, tuple[Turn, ...]], None] = {}
    for _ in range(tries):
        walk = _walk(network, rng.choice(starts), rng)
        if walk is not None and walk not in found and _fits(network, *walk):
            found.setdefault(walk)
    return list(found)


def _fits(network: RoadNetwork, start: str, turns: tuple[Turn, ...]) -> bool:
    """The route the walk names is 300 m - 2 km, crosses >= 3 junctions, no road twice."""
    plan = plan_route(network, Route("c", "", "dev", start, turns, "ClearNoon"))
    unique = len(set(plan.roads)) == len(plan.roads)
    return (
        unique and len(turns) >= MIN_JUNCTIONS and (MIN_LENGTH_M <= plan.length_m <= MAX_LENGTH_M)
    )


def _walk(
    network: RoadNetwork, start: str, rng: random.Random
) -> tuple[str, tuple[Turn, ...]] | None:
    """A random walk with a target length drawn in [300 m, 2 km]; None if it does not fit."""
    target = rng.uniform(MIN_LENGTH_M, TARGET_MAX_M)
    roads, turns, length = [start], [], network.edge_length(start)
    while length < target:
        exits = [e for e in network.exits(roads[-1]) if e.to_edge not in roads]
        if not exits:
            break
        if len(network.exits(roads[-1])) > 1:
            pick = rng.choice(exits)
            turns.append(pick.turn)
        elif exits:
            pick = exits[0]
        roads.append(pick.to_edge)
        length += network.exit_length(pick) + network.edge_length(pick.to_edge)
    if len(turns) < MIN_JUNCTIONS or any(t is Turn.LANE_FOLLOW for t in turns):
        return None
    return start, tuple(turns)


def _controls(network: RoadNetwork, start: str, turns: tuple[Turn, ...]) -> set[str]:
    plan = plan_route(network, Route("c", "", "dev", start, turns, "ClearNoon"))
    controlled = (JunctionControl.TRAFFIC_LIGHT.value, JunctionControl.STOP.value)
    return {j for j, control, _ in plan.junctions if control in controlled}


def _weathers(rng: random.Random, count: int) -> list[str]:
    by_family = {f: [n for n in preset_names() if weather_family(n) == f] for f in WEATHER_FAMILIES}
    return [rng.choice(by_family[WEATHER_FAMILIES[i % 3]]) for i in range(count)]


def _with_hazard(network: RoadNetwork, route: Route, turn: int) -> Route:
    """``route`` with one hazard: the kind whose turn it is (a dev and a test route share a
    turn, so both halves get every kind), else the next kind that fits, on the first road of
    the route after its start that suits it."""
    plan = plan_route(network, route)
    n = len(ROUTE_HAZARDS)
    for kind in (ROUTE_HAZARDS[(turn + k) % n] for k in range(n)):
        for i, road in enumerate(plan.roads[1:-1], start=1):
            nxt = plan.roads[i + 1]
            exit_ = next(e for e in network.exits(road) if e.to_edge == nxt)
            if _SUITS[kind](network, road, exit_):
                params = dict(HAZARDS[kind])
                if kind == "blocked_lane":
                    params["duration_s"] = 20.0  # the works clear: a route must stay drivable
                return _replace_hazards(route, (RouteHazard(kind, road, params),))
    return route


def _replace_hazards(route: Route, hazards: tuple[RouteHazard, ...]) -> Route:
    return dataclasses.replace(route, hazards=hazards)


def _long(min_m: float) -> Callable[[RoadNetwork, str, Any], bool]:
    return lambda net, road, exit_: net.edge_length(road) >= min_m


def _crossing(net: RoadNetwork, road: str, exit_: Any) -> bool:
    crossings = net.crossings_at(net.junction_of(road))
    return not exit_.tls_id and any(road in c.crossed_edges for c in crossings)


_SUITS: dict[str, Callable[[RoadNetwork, str, Any], bool]] = {
    "lead_brake": _long(60.0),
    "close_lead": _long(45.0),
    "cyclist_ahead": _long(70.0),
    "red_light": lambda net, road, exit_: bool(exit_.tls_id) and net.edge_length(road) >= 40.0,
    "pedestrian_crossing": lambda net, road, exit_: (
        _crossing(net, road, exit_) and net.edge_length(road) >= 45.0
    ),
    "occluded_junction": lambda net, road, exit_: not exit_.tls_id and net.is_real_junction(road),
    "sensor_fault": _long(30.0),
    "blocked_lane": _long(70.0),
}
