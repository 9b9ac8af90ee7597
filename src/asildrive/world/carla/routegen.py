"""``asildrive routes generate --world carla``: seeded routes on a CARLA map's topology.

The same rules as the SUMO generator (:mod:`asildrive.world.sumo.routegen`): random walks from
seeded starts, a random branch at every junction with a choice, never a road twice, kept when
300 m - 2 km long with at least 3 junctions with a choice; chosen greedily so that together they
pass every signalled junction, then at random; weather presets of the clear, rain and night
families in turn; the ``dev`` and ``test`` splits alternate. Roads are our lane keys
(``road:section:lane``), the junction graph is the map's (``Waypoint.next`` through each
junction); works on a server's map or one built from OpenDRIVE text. No hazards: hazards are
not built on CARLA yet.
"""

from __future__ import annotations

import dataclasses
import random
from typing import Any

from asildrive.messages import Turn
from asildrive.world.carla.mapview import SPACING_M, lane_key, map_view_of
from asildrive.world.carla.route import turn_of
from asildrive.world.mapview import MapView
from asildrive.world.route import Route, RouteError, cover
from asildrive.world.weather import WEATHER_FAMILIES, preset_names, weather_family

MIN_LENGTH_M, MAX_LENGTH_M, TARGET_MAX_M = 300.0, 2000.0, 1200.0
MIN_JUNCTIONS = 3
CANDIDATES_PER_ROUTE = 60
SPLITS = ("dev", "test")


@dataclasses.dataclass(frozen=True)
class Exit:
    turn: Turn
    to_road: str
    junction: int
    length_m: float  # through the junction


def junction_graph(carla_map: Any, view: MapView) -> dict[str, tuple[Exit, ...]]:
    """Every road's exits: the branch into each junction at its end, followed out of it."""
    roads = {r.id for r in view.roads}
    waypoints: dict[str, Any] = {}
    for wp in carla_map.generate_waypoints(SPACING_M):
        key = lane_key(wp)
        if key in roads and (key not in waypoints or _later(wp, waypoints[key])):
            waypoints[key] = wp
    graph: dict[str, tuple[Exit, ...]] = {}
    for road, end in waypoints.items():
        exits: dict[tuple[Turn, str], Exit] = {}
        for branch in end.next(SPACING_M * 2):
            exit_ = _through(end, branch, roads)
            if exit_ is not None:
                exits.setdefault((exit_.turn, exit_.to_road), exit_)
        graph[road] = tuple(sorted(exits.values(), key=lambda e: (e.turn.value, e.to_road)))
    return graph


def _later(a: Any, b: Any) -> bool:
    """Whether waypoint ``a`` lies further along its lane's driving direction than ``b``."""
    return a.s < b.s if a.lane_id > 0 else a.s > b.s


def _through(entry: Any, branch: Any, roads: set[str]) -> Exit | None:
    """The road a branch leads to past its junction (None: it leads nowhere we drive)."""
    if not branch.is_junction:
        key = lane_key(branch)
        return (
            Exit(Turn.STRAIGHT, key, -1, 0.0) if key in roads and key != lane_key(entry) else None
        )
    junction, wp, length = branch.junction_id, branch, 0.0
    while wp.is_junction and length < 80.0:
        ahead = wp.next(SPACING_M)
        if not ahead:
            return None
        wp, length = ahead[0], length + SPACING_M
    key = lane_key(wp)
    return Exit(turn_of(entry, wp), key, junction, length) if key in roads else None


def generate_routes(
    carla_map: Any, count: int, seed: int, network_name: str, prefix: str = "r"
) -> list[Route]:
    """``count`` routes on ``carla_map`` from ``seed`` (the same seed, the same routes)."""
    view = map_view_of(carla_map)
    graph = junction_graph(carla_map, view)
    lengths = {r.id: r.length_m for r in view.roads}
    signalled = {r.id for r in view.roads if r.stop_line}
    rng = random.Random(f"routes-{seed}")
    found: dict[tuple[str, tuple[Turn, ...]], frozenset[str]] = {}
    starts = sorted(r for r in graph if graph[r])
    for _ in range(count * CANDIDATES_PER_ROUTE):
        walk = _walk(graph, lengths, signalled, rng.choice(starts), rng)
        if walk is not None:
            found.setdefault(walk[0], walk[1])
    if len(found) < count:
        raise RouteError(
            f"only {len(found)} distinct routes of {MIN_LENGTH_M:.0f} m - {MAX_LENGTH_M:.0f} m "
            f"with >= {MIN_JUNCTIONS} junctions fit this map ({count} asked)"
        )
    chosen = cover(list(found.items()), count, rng)
    families = {f: [n for n in preset_names() if weather_family(n) == f] for f in WEATHER_FAMILIES}
    return [
        Route(
            f"{prefix}{i:02d}",
            network_name,
            SPLITS[i % 2],
            start,
            turns,
            rng.choice(families[WEATHER_FAMILIES[i % 3]]),
        )
        for i, (start, turns) in enumerate(chosen)
    ]


def _walk(
    graph: dict[str, tuple[Exit, ...]],
    lengths: dict[str, float],
    signalled: set[str],
    start: str,
    rng: random.Random,
) -> tuple[tuple[str, tuple[Turn, ...]], frozenset[str]] | None:
    """A random walk to a length drawn in [300 m, 1.2 km]; the route and the signalled
    junctions it passes, or None where it does not fit."""
    target = rng.uniform(MIN_LENGTH_M, TARGET_MAX_M)
    roads, turns, length, lights = [start], [], lengths[start], set()
    while length < target:
        exits = [e for e in graph.get(roads[-1], ()) if e.to_road not in roads]
        if not exits:
            break
        pick = rng.choice(exits)
        if len({(e.turn, e.to_road) for e in graph[roads[-1]]}) > 1:
            turns.append(pick.turn)
        if roads[-1] in signalled:
            lights.add(str(pick.junction))
        roads.append(pick.to_road)
        length += pick.length_m + lengths[pick.to_road]
    fits = len(turns) >= MIN_JUNCTIONS and MIN_LENGTH_M <= length <= MAX_LENGTH_M
    return ((start, tuple(turns)), frozenset(lights)) if fits else None
