"""Routes as data: a start, the turns at the junctions after it, the hazards along it, weather.

A route set file (``routes/*.yaml``; the shipped sets ``town`` and ``town02``)::

    schema: asildrive.routes/1
    network: town            # town (ours), town02 (CARLA's, imported from --town02), or a path
    routes:
      - name: town_r00
        split: dev           # dev (tune on it) or test (report on it)
        start: e_c1_c2       # the start road
        turns: [straight, left, right]    # one per junction with a choice, in order
        weather: WetNoon     # a weather preset
        hazards:             # optional; each armed when the ego enters its road on the route
          - {kind: pedestrian_crossing, road: e_n2_n1}
        traffic: {vehicles: 25, pedestrians: 25, cyclists: 3, parked: 6}   # optional

Seeds are not in the file: ``--seeds N`` runs seeds 0..N-1 of every route. A backend resolves a
route onto its network (the roads driven, the route's line and length); everything here is
plain data. Every problem is a :class:`RouteError` naming the file, line and valid choices.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from asildrive.messages import Turn
from asildrive.serialization import read_text
from asildrive.world.base import WorldError
from asildrive.world.scenario import HAZARDS, TRAFFIC_KEYS, Scenario, Traffic
from asildrive.world.weather import preset_names

SCHEMA = "asildrive.routes/1"
SPLITS = ("dev", "test")
TURNS = {"left": Turn.LEFT, "right": Turn.RIGHT, "straight": Turn.STRAIGHT}
ROUTE_KEYS = ("name", "split", "start", "turns", "weather", "hazards", "traffic")
NETWORKS = ("town", "town02")  # by name; any other network is a path to a .net.xml
CARLA_PREFIX = "carla:"  # a CARLA map by name (carla:Town02): routes generate --world carla
TOWN02_ENV = "ASILDRIVE_TOWN02"


class RouteError(WorldError):
    """A route file or route set that cannot be used (file, line, the valid choices)."""


@dataclasses.dataclass(frozen=True)
class RouteHazard:
    kind: str
    road: str  # armed when the ego enters this road of the route
    params: Mapping[str, float] = dataclasses.field(default_factory=dict)


@dataclasses.dataclass(frozen=True)
class Route:
    name: str
    network: str  # a name in NETWORKS or a path
    split: str
    start: str
    turns: tuple[Turn, ...]
    weather: str
    hazards: tuple[RouteHazard, ...] = ()
    traffic: Traffic = dataclasses.field(default_factory=Traffic)
    source: str = ""  # file:line

    @property
    def key(self) -> str:
        return self.name


@dataclasses.dataclass(frozen=True)
class RoutePlan:
    """A route resolved on a network by its backend: the roads in order, the route's line
    (the driving lanes' centre lines, junctions included, ~1 m apart), its length, the
    junctions it crosses (id, control, turn; those without a choice too) and the speed limit
    along it."""

    roads: tuple[str, ...]
    points: tuple[tuple[float, float], ...]
    length_m: float
    junctions: tuple[tuple[str, str, str], ...]  # (junction id, JunctionControl, Turn) values
    speed_limit_mps: float


@dataclasses.dataclass(frozen=True)
class RouteSet:
    name: str
    network: str
    routes: tuple[Route, ...]
    path: Path

    def split(self, which: str | None) -> tuple[Route, ...]:
        return tuple(r for r in self.routes if which is None or r.split == which)


def routes_dir() -> Path:
    return Path(str(resources.files("asildrive.world") / "routes"))


def route_set_names() -> list[str]:
    return sorted(p.stem for p in routes_dir().glob("*.yaml"))


def select_routes(specs: Sequence[str]) -> list[Route]:
    """``town``, ``town02:test``, ``FILE.yaml`` or ``FILE.yaml:dev``, several at once
    (comma-separated or repeated); the routes in the order given, names unique."""
    chosen: list[Route] = []
    for spec in (s.strip() for raw in specs for s in raw.split(",")):
        if not spec:
            continue
        name, _, split = spec.partition(":")
        if split and split not in SPLITS:
            raise RouteError(f"unknown split {split!r} in {spec!r} (choose from: dev, test)")
        chosen += load_route_set(name).split(split or None)
    names = [r.name for r in chosen]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise RouteError(f"route names given twice: {', '.join(twice)}")
    if not chosen:
        raise RouteError("no routes selected (--routes town, town02, town:dev, or FILE.yaml)")
    return chosen


def load_route_set(name_or_path: str) -> RouteSet:
    """A shipped set by name or a route file."""
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml") and not path.exists():
        shipped = routes_dir() / f"{name_or_path}.yaml"
        if not shipped.exists():
            raise RouteError(
                f"unknown route set {name_or_path!r} "
                f"(choose from: {', '.join(route_set_names())}, or a .yaml file)"
            )
        path = shipped
    if not path.is_file():
        raise RouteError(f"no such route file: {path}")
    return parse_route_file(path)


def parse_route_file(path: Path) -> RouteSet:
    text = read_text(path, RouteError)
    try:
        data = yaml.compose(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f":{mark.line + 1}" if mark is not None else ""
        raise RouteError(f"{path}{line}: malformed YAML: {getattr(exc, 'problem', '')}") from None
    if not isinstance(data, yaml.MappingNode):
        empty = "empty file; " if data is None else ""
        raise RouteError(f"{path}: {empty}a route file is a mapping with schema, network, routes")
    doc = yaml.safe_load(text)
    lines = _route_lines(data)
    if doc.get("schema") != SCHEMA:
        raise RouteError(f"{path}: schema must be {SCHEMA!r}, got {doc.get('schema')!r}")
    network = doc.get("network")
    if not isinstance(network, str) or not network:
        raise RouteError(f"{path}: network must be {', '.join(NETWORKS)} or a .net.xml path")
    raw = doc.get("routes")
    if not isinstance(raw, list) or not raw:
        raise RouteError(f"{path}: routes must be a non-empty list")
    named = network in NETWORKS or network.startswith(CARLA_PREFIX)
    if not named and not Path(network).is_absolute():
        network = str((path.parent / network).resolve())  # relative to the route file
    routes = []
    for i, item in enumerate(raw):
        where = f"{path}:{lines[i] if i < len(lines) else 1}"
        try:
            routes.append(_route(item, network, where))
        except RouteError as exc:
            raise RouteError(f"{where}: {exc}") from None
    names = [r.name for r in routes]
    if len(set(names)) != len(names):
        raise RouteError(f"{path}: route names must be unique")
    return RouteSet(path.stem, network, tuple(routes), path)


def _route_lines(node: yaml.MappingNode) -> list[int]:
    for key, value in node.value:
        if key.value == "routes" and isinstance(value, yaml.SequenceNode):
            return [item.start_mark.line + 1 for item in value.value]
    return []


def _route(d: Any, network: str, where: str) -> Route:
    if not isinstance(d, Mapping):
        raise RouteError(f"a route is a mapping with keys: {', '.join(ROUTE_KEYS)}")
    for key in d:
        if key not in ROUTE_KEYS:
            raise RouteError(f"unknown route key {key!r} (valid: {', '.join(ROUTE_KEYS)})")
    for key in ("name", "split", "start", "turns", "weather"):
        if key not in d:
            raise RouteError(f"route without {key!r}")
    if d["split"] not in SPLITS:
        raise RouteError(f"unknown split {d['split']!r} (choose from: {', '.join(SPLITS)})")
    turns = d["turns"]
    if not isinstance(turns, list) or any(t not in TURNS for t in turns):
        raise RouteError(f"turns must be a list of {', '.join(TURNS)}, got {turns!r}")
    if d["weather"] not in preset_names():
        raise RouteError(
            f"unknown weather preset {d['weather']!r} (choose from: {', '.join(preset_names())})"
        )
    return Route(
        name=str(d["name"]),
        network=network,
        split=d["split"],
        start=str(d["start"]),
        turns=tuple(TURNS[t] for t in turns),
        weather=d["weather"],
        hazards=tuple(_hazard(h) for h in d.get("hazards") or ()),
        traffic=_traffic(d.get("traffic")),
        source=where,
    )


def _hazard(h: Any) -> RouteHazard:
    if not isinstance(h, Mapping) or h.get("kind") not in HAZARDS or h.get("kind") == "none":
        kind = h.get("kind") if isinstance(h, Mapping) else h
        choices = ", ".join(k for k in HAZARDS if k != "none")
        raise RouteError(f"unknown hazard {kind!r} (choose from: {choices})")
    kind, defaults = h["kind"], HAZARDS[h["kind"]]
    if "road" not in h:
        raise RouteError(f"hazard {kind} needs the road of the route it is armed on")
    params = {}
    for key, value in h.items():
        if key in ("kind", "road"):
            continue
        if key not in defaults:
            raise RouteError(
                f"unknown {kind} hazard key {key!r} (valid: road, {', '.join(defaults)})"
            )
        if isinstance(value, bool) or not isinstance(value, (int, float)) or value < 0:
            raise RouteError(f"hazard {kind} {key} must be a number >= 0, got {value!r}")
        params[key] = float(value)
    return RouteHazard(kind, str(h["road"]), {**defaults, **params})


def _traffic(raw: Any) -> Traffic:
    if raw is None:
        return Traffic()
    if not isinstance(raw, Mapping) or any(k not in TRAFFIC_KEYS for k in raw):
        raise RouteError(f"traffic must be a mapping with keys: {', '.join(TRAFFIC_KEYS)}")
    for k, v in raw.items():
        if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v <= 400:
            raise RouteError(f"traffic {k} must be an integer in [0, 400], got {v!r}")
    return dataclasses.replace(Traffic(), **raw)


def route_scenario(route: Route, plan: RoutePlan, steps: int) -> Scenario:
    """The episode of a route: its start, its roads fixed, its weather, traffic and hazards,
    ``steps`` ticks at most, every collision counted."""
    return Scenario(
        name=route.name,
        description=f"route {route.name} ({plan.length_m:.0f} m, {len(plan.junctions)} junctions)",
        weather=route.weather,
        traffic=route.traffic,
        start_edge=plan.roads[0],
        route=plan.roads,
        steps=steps,
        target_distance_m=plan.length_m,
        source=route.source,
        route_hazards=tuple((h.kind, h.road, dict(h.params)) for h in route.hazards),
        collisions_when_standing=True,
    )


_NAMES = {v: k for k, v in TURNS.items()}


def routes_document(routes: list[Route], network_name: str, command: str) -> dict[str, Any]:
    """The YAML document of a route set (``schema``, ``network``, ``routes``)."""
    return {
        "schema": SCHEMA,
        "network": network_name,
        "generated_by": command,
        "routes": [
            {
                "name": r.name,
                "split": r.split,
                "start": r.start,
                "turns": [_NAMES[t] for t in r.turns],
                "weather": r.weather,
                **(
                    {"hazards": [{"kind": h.kind, "road": h.road, **_own(h)} for h in r.hazards]}
                    if r.hazards
                    else {}
                ),
            }
            for r in routes
        ],
    }


def _own(h: RouteHazard) -> dict[str, float]:
    """The hazard's parameters that differ from the kind's defaults."""
    return {k: v for k, v in h.params.items() if HAZARDS[h.kind].get(k) != v}


def cover(
    candidates: Sequence[tuple[Any, frozenset[str] | set[str]]], count: int, rng: Any
) -> list[Any]:
    """``count`` of the candidates (a route and the controlled junctions it passes), greedily:
    the one passing the most junctions not yet passed, until all are, then the rest in an
    order ``rng`` shuffles (both route generators use it)."""
    pool, seen, chosen = list(candidates), set(), []
    while pool and len(chosen) < count:
        best = max(range(len(pool)), key=lambda i: (len(pool[i][1] - seen), -i))
        if not pool[best][1] - seen:
            break
        route, controls = pool.pop(best)
        chosen.append(route)
        seen |= controls
    rng.shuffle(pool)
    return chosen + [route for route, _ in pool[: count - len(chosen)]]
