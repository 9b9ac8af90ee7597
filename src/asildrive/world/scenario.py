"""Scenarios as data: the shipped templates (``scenarios/*.yaml``), user files, and ``random``.

A scenario file::

    name: heavy_rain
    description: One line.
    weather: HardRainNoon            # a preset, or "random"
    storm: {to: HardRainNoon, start_s: 4, duration_s: 12}   # optional: weather rolls in
    traffic: {vehicles: 30, pedestrians: 30, cyclists: 4, parked: 6}
    ego: {speed_kmh: 20}             # start_edge / route optional (else drawn from the seed)
    steps: 600
    hazard: {kind: lead_brake, ...}  # optional, see HAZARDS
    faults: [{fault: camera_dropout, start_s: 3, duration_s: 5}]
    category: adverse_weather        # ScenarioCategory
    target_distance_m: 250           # route completion reference (default: 15 km/h x duration)
    network: town.xodr               # optional: the road network (.net.xml or .xodr, relative
                                     # to the file; default: the world's, our town)

Every problem is a :class:`ScenarioError` naming the file, line and valid choices.
"""

from __future__ import annotations

import dataclasses
import random
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from asildrive.defaults import CYCLIST_MAX_SPEED_MPS, EPISODE_TICKS, TICK_S
from asildrive.messages import ScenarioCategory, SensorFault
from asildrive.serialization import read_text
from asildrive.world.base import WorldError
from asildrive.world.weather import UnknownPresetError, WeatherSchedule, preset, preset_names

RANDOM_FAULT_PROBABILITY = 0.2  # share of random episodes with one injected sensor fault
REFERENCE_SPEED_MPS = 4.17  # half the 30 km/h limit: the driving score's reference progress
HAZARDS = {
    "none": {},
    "lead_brake": {"gap_m": 22.0, "at_s": 8.0, "decel_mps2": 7.0},
    "pedestrian_crossing": {"trigger_m": 30.0},
    "red_light": {"trigger_m": 60.0},
    "occluded_junction": {"trigger_m": 45.0},
    "cyclist_ahead": {"gap_m": 35.0, "speed_mps": 4.0},
    "close_lead": {"gap_m": 10.0},
    "sensor_fault": {"lead_gap_m": 0.0, "duration_s": 5.0},  # duration: of a route's dropout
    "blocked_lane": {"gap_m": 45.0, "duration_s": 1e4},  # on routes the works clear after a while
}
# hazard parameters with a tighter upper bound than 1e4
HAZARD_MAXIMA = {("cyclist_ahead", "speed_mps"): CYCLIST_MAX_SPEED_MPS}
KEYS = (
    "name",
    "description",
    "weather",
    "storm",
    "traffic",
    "ego",
    "steps",
    "hazard",
    "faults",
    "category",
    "target_distance_m",
    "network",
)
TRAFFIC_KEYS = ("vehicles", "pedestrians", "cyclists", "parked")
EGO_KEYS = ("speed_kmh", "start_edge", "route")


class ScenarioError(WorldError):
    """A scenario that cannot be used; the message names file, line and the choices."""


@dataclasses.dataclass(frozen=True)
class Storm:
    to: str
    start_s: float
    duration_s: float


@dataclasses.dataclass(frozen=True)
class Traffic:
    vehicles: int = 25
    pedestrians: int = 25
    cyclists: int = 3
    parked: int = 6


@dataclasses.dataclass(frozen=True)
class FaultWindow:
    fault: SensorFault
    start_s: float
    duration_s: float

    def active(self, time_s: float) -> bool:
        return self.start_s <= time_s < self.start_s + self.duration_s


@dataclasses.dataclass(frozen=True)
class Scenario:
    name: str
    description: str = ""
    weather: str = "ClearNoon"
    storm: Storm | None = None
    traffic: Traffic = dataclasses.field(default_factory=Traffic)
    ego_speed_kmh: float = 0.0
    start_edge: str | None = None
    route: tuple[str, ...] = ()
    steps: int = EPISODE_TICKS
    hazard: str = "none"
    hazard_params: Mapping[str, float] = dataclasses.field(default_factory=dict)
    faults: tuple[FaultWindow, ...] = ()
    category: ScenarioCategory = ScenarioCategory.NOMINAL
    target_distance_m: float | None = None  # default: REFERENCE_SPEED_MPS x duration
    source: str = ""
    route_hazards: tuple[tuple[str, str, Mapping[str, float]], ...] = ()  # (kind, road, params):
    # on a route, each armed when the ego enters its road (``hazard`` is then "none")
    network: str | None = None  # a network file (absolute path) the scenario names
    collisions_when_standing: bool = False  # count contacts while the ego stands (routes: the
    # Leaderboard counts every collision; roaming episodes ignore walkers brushing a standing car)

    def reference_distance_m(self, steps: int | None = None) -> float:
        """Route-completion reference: the explicit target, else half the limit x duration."""
        if self.target_distance_m:
            return self.target_distance_m
        return REFERENCE_SPEED_MPS * (steps or self.steps) * TICK_S

    def with_overrides(self, *, weather: str | None = None, steps: int | None = None) -> Scenario:
        changes: dict[str, Any] = {}
        if weather is not None:
            _check_preset(weather, "--weather")
            changes["weather"] = weather
        if steps is not None:
            changes["steps"] = steps
        return dataclasses.replace(self, **changes)


# the boxes (length, width, height) of a hazard's actors: SUMO's default car and bicycle, a
# walker, roadworks barriers (``BlockedLane``)
ACTOR_BOXES = {
    "car": (5.0, 1.8, 1.5),
    "bicycle": (1.6, 0.65, 1.7),
    "pedestrian": (0.5, 0.5, 1.8),
    "obstacle": (1.5, 2.4, 1.0),
}


@dataclasses.dataclass(frozen=True)
class ResolvedActor:
    """A hazard's actor as its template placed it for a seed (poses: box centre x, y, yaw)."""

    name: str
    kind: str  # car, bicycle, pedestrian, obstacle
    pose: tuple[float, float, float]
    box: tuple[float, float, float]  # length, width, height [m]
    speed_mps: float | None  # None: it stands
    goal: tuple[float, float, float] | None = None  # a walker: the crossing's far end


@dataclasses.dataclass(frozen=True)
class ResolvedScenario:
    """A scenario as one seed resolved it on a network (``scenario export`` writes this)."""

    scenario: Scenario
    start_edge: str
    ego_pose: tuple[float, float, float]  # box centre x, y, yaw
    ego_box: tuple[float, float, float]
    weather: str  # the start preset ("random" drawn)
    junction_pose: tuple[float, float, float]  # the end of the start road
    bounds: tuple[float, ...]  # x0, y0, x1, y1 of the network
    actors: tuple[ResolvedActor, ...] = ()
    signals: tuple[str, ...] = ()  # the signals of the ego's approach (red_light)


def scenario_dir() -> Path:
    return Path(str(resources.files("asildrive.world") / "scenarios"))


def scenario_names() -> list[str]:
    return ["random", *sorted(p.stem for p in scenario_dir().glob("*.yaml"))]


def load_scenario(name_or_path: str, seed: int = 0) -> Scenario:
    """A shipped template by name, ``random`` (drawn from ``seed``), or a YAML file path."""
    if name_or_path == "random":
        return random_scenario(seed)
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") or path.exists():
        if not path.exists():
            raise ScenarioError(f"no such scenario file: {path}")
        return parse_scenario_file(path)
    shipped = scenario_dir() / f"{name_or_path}.yaml"
    if not shipped.exists():
        raise ScenarioError(
            f"unknown scenario {name_or_path!r} "
            f"(choose from: {', '.join(scenario_names())}, or a .yaml file)"
        )
    return parse_scenario_file(shipped)


def parse_scenario_file(path: Path) -> Scenario:
    return parse_scenario_text(read_text(path, ScenarioError), str(path))


def parse_scenario_text(text: str, path: str) -> Scenario:
    """A scenario from YAML ``text`` (``path``: the file it is, for messages and relative
    network paths)."""
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f":{mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or "malformed YAML"
        raise ScenarioError(f"{path}{line}: malformed YAML: {problem}") from None
    if not isinstance(data, Mapping):
        empty = "empty file; " if data is None else ""
        raise ScenarioError(
            f"{path}: {empty}a scenario must be a mapping with keys: {', '.join(KEYS)}"
        )
    try:
        return _scenario(data, str(path))
    except ScenarioError as exc:
        raise ScenarioError(f"{path}: {exc}") from None


def _scenario(d: Mapping[str, Any], source: str) -> Scenario:
    _known(d, KEYS, "scenario")
    weather = str(d.get("weather", "ClearNoon"))
    if weather != "random":
        _check_preset(weather, "weather")
    hazard = d.get("hazard") or {"kind": "none"}
    kind, params = _hazard(hazard)
    ego = _section(d, "ego", Mapping, {})
    _known(ego, EGO_KEYS, "ego")
    route = ego.get("route") or []
    if not isinstance(route, list) or not all(isinstance(e, str) for e in route):
        raise ScenarioError("ego.route must be a list of edge ids")
    return Scenario(
        name=str(d.get("name", Path(source).stem)),
        description=str(d.get("description", "")),
        weather=weather,
        storm=_storm(d.get("storm")),
        traffic=_traffic(_section(d, "traffic", Mapping, {})),
        ego_speed_kmh=_number(ego, "speed_kmh", 0.0, 0.0, 60.0),
        start_edge=None if ego.get("start_edge") is None else str(ego["start_edge"]),
        route=tuple(route),
        steps=_integer(d, "steps", EPISODE_TICKS, 1, 100_000),
        hazard=kind,
        hazard_params=params,
        faults=tuple(_fault(f) for f in _section(d, "faults", list, [])),
        category=_enum(ScenarioCategory, d.get("category", "nominal"), "category"),
        target_distance_m=_number(d, "target_distance_m", 0.0, 1.0, 1e5)
        if "target_distance_m" in d
        else None,
        source=source,
        network=_network(d.get("network"), source),
    )


def _network(raw: Any, source: str) -> str | None:
    """The scenario's network file, relative to the scenario file; it must exist."""
    if raw is None:
        return None
    if not isinstance(raw, str) or not raw.endswith((".net.xml", ".xodr")):
        raise ScenarioError(f"network must be a .net.xml or .xodr file, got {raw!r}")
    path = Path(raw)
    if not path.is_absolute():
        path = Path(source).parent / path
    if not path.is_file():
        raise ScenarioError(f"network: no such file: {path}")
    return str(path.resolve())


def _section(d: Mapping[str, Any], key: str, kind: type, default: Any) -> Any:
    value = d.get(key)
    if value is None:
        return default
    if not isinstance(value, kind):
        shape = "a mapping" if kind is Mapping else "a list"
        raise ScenarioError(f"{key} must be {shape}, got {value!r}")
    return value


def _known(d: Mapping[str, Any], keys: tuple[str, ...], what: str) -> None:
    for key in d:
        if key not in keys:
            raise ScenarioError(f"unknown {what} key {key!r} (valid: {', '.join(keys)})")


def _number(d: Mapping[str, Any], key: str, default: float, lo: float, hi: float) -> float:
    value = d.get(key, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not lo <= value <= hi:
        raise ScenarioError(f"{key} must be a number in [{lo}, {hi}], got {value!r}")
    return float(value)


def _integer(d: Mapping[str, Any], key: str, default: int, lo: int, hi: int) -> int:
    value = d.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise ScenarioError(f"{key} must be an integer in [{lo}, {hi}], got {value!r}")
    return value


def _enum(cls: type, value: Any, what: str) -> Any:
    for member in cls:
        if member.value == value:
            return member
    raise ScenarioError(
        f"unknown {what} {value!r} (choose from: {', '.join(m.value for m in cls)})"
    )


def _check_preset(name: str, what: str) -> None:
    try:
        preset(name)
    except UnknownPresetError:
        raise ScenarioError(
            f"unknown {what} preset {name!r} (choose from: {', '.join(preset_names())})"
        ) from None


def _storm(raw: Any) -> Storm | None:
    if raw is None:
        return None
    if not isinstance(raw, Mapping):
        raise ScenarioError("storm must be a mapping with to, start_s, duration_s")
    _known(raw, ("to", "start_s", "duration_s"), "storm")
    _check_preset(str(raw.get("to")), "storm")
    return Storm(
        str(raw["to"]),
        _number(raw, "start_s", 0.0, 0.0, 1e4),
        _number(raw, "duration_s", 10.0, 0.1, 1e4),
    )


def _traffic(raw: Any) -> Traffic:
    if not isinstance(raw, Mapping):
        raise ScenarioError("traffic must be a mapping")
    _known(raw, TRAFFIC_KEYS, "traffic")
    defaults = Traffic()
    return Traffic(**{k: _integer(raw, k, getattr(defaults, k), 0, 400) for k in TRAFFIC_KEYS})


def _hazard(raw: Any) -> tuple[str, dict[str, float]]:
    if not isinstance(raw, Mapping) or raw.get("kind") not in HAZARDS:
        kind = raw.get("kind") if isinstance(raw, Mapping) else raw
        raise ScenarioError(f"unknown hazard {kind!r} (choose from: {', '.join(HAZARDS)})")
    kind = raw["kind"]
    defaults = HAZARDS[kind]
    _known(raw, ("kind", *defaults), f"{kind} hazard")
    return kind, {
        k: _number(raw, k, v, 0.0, HAZARD_MAXIMA.get((kind, k), 1e4)) for k, v in defaults.items()
    }


def _fault(raw: Any) -> FaultWindow:
    if not isinstance(raw, Mapping):
        raise ScenarioError("each fault must be a mapping with fault, start_s, duration_s")
    _known(raw, ("fault", "start_s", "duration_s"), "fault")
    return FaultWindow(
        _enum(SensorFault, raw.get("fault"), "fault"),
        _number(raw, "start_s", 0.0, 0.0, 1e4),
        _number(raw, "duration_s", 1e4, 0.0, 1e5),
    )


def random_scenario(seed: int) -> Scenario:
    """Weather, light, traffic, pedestrians, cyclists, spawn and sensor faults from ``seed``."""
    rng = random.Random(f"scenario-{seed}")
    weather = rng.choice(preset_names())
    storm = None
    if rng.random() < 0.25:  # weather that changes: a storm rolling in, or rain clearing
        to = rng.choice(
            ("MidRainyNoon", "HardRainNoon", "HardRainSunset", "ClearNoon", "CloudySunset")
        )
        storm = Storm(to, rng.uniform(2.0, 10.0), rng.uniform(8.0, 20.0))
    traffic = Traffic(
        vehicles=rng.randint(5, 45),
        pedestrians=rng.randint(5, 60),
        cyclists=rng.randint(0, 8),
        parked=rng.randint(0, 10),
    )
    return Scenario(
        name="random",
        description=f"randomised world from seed {seed}",
        weather=weather,
        storm=storm,
        traffic=traffic,
        ego_speed_kmh=rng.choice((0.0, 10.0, 20.0)),
        steps=EPISODE_TICKS,
        faults=_random_faults(rng),
        category=ScenarioCategory.NOMINAL,
        source="random",
    )


def _random_faults(rng: random.Random) -> tuple[FaultWindow, ...]:
    if rng.random() >= RANDOM_FAULT_PROBABILITY:
        return ()
    fault = rng.choice(list(SensorFault))
    return (FaultWindow(fault, rng.uniform(3.0, 20.0), rng.uniform(1.0, 6.0)),)


def weather_schedule(scenario: Scenario, rng: random.Random) -> WeatherSchedule:
    """The episode's weather: the scenario's preset (``random``: drawn from ``rng``), and its
    storm as a ramp to the storm's preset."""
    name = scenario.weather
    if name == "random":
        name = rng.choice(preset_names())
    start = preset(name)
    storm = scenario.storm
    if storm is None:
        return WeatherSchedule.constant(start)
    return WeatherSchedule.storm(start, preset(storm.to), storm.start_s, storm.duration_s)
