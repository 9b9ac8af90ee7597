"""An OpenSCENARIO 1.x file read into our scenario model (``scenario import``).

The file is parsed with ``lxml`` and validated against the OpenSCENARIO schema of its
``revMinor`` (the XSD files ``scenariogeneration`` ships). Only standard elements are read (no
``Properties``, no header description, no comments); what falls outside :data:`SUBSET` is a
one-line :class:`XoscError` naming the file, the line and the element, never a silent loss.

Our scenario model is a template with at most one hazard, placed by the world relative to the
ego's route; the file's actors are mapped onto those templates:

- a car ahead of the ego on its road: ``close_lead`` (its gap), ``lead_brake`` when it has a
  ``SpeedAction`` to 0 at a ``rate`` (time and deceleration), ``sensor_fault`` with fault
  windows;
- a bicycle ahead: ``cyclist_ahead`` (gap, its speed); a pedestrian: ``pedestrian_crossing``
  (when the ego is ``trigger_m`` from the junction, from a ``DistanceCondition``); a
  ``MiscObject`` ahead: ``blocked_lane`` (gap; a ``DeleteEntityAction`` clears it); a
  ``TrafficSignalStateAction`` to red: ``red_light``.

Where the model keeps less than the file says, a note says so (the lead keeps the ego's pace;
the walker walks the crossing the template finds). The category is read from the content
(:func:`category_of`), or given.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

from asildrive.defaults import EPISODE_TICKS, TICK_S
from asildrive.world.scenario import ScenarioError
from asildrive.world.xosc import require
from asildrive.world.xosc.environment import nearest_preset

SUBSET = (
    "RoadNetwork/LogicFile (an .xodr; ours recognised by content)",
    "Entities: Vehicle (car, bicycle), Pedestrian, MiscObject; the ego named hero or ego",
    "Init: EnvironmentAction, TrafficAreaAction / TrafficSwarmAction, TeleportAction to a "
    "WorldPosition, AbsoluteTargetSpeed",
    "Events: EnvironmentAction, SpeedAction, AcquirePositionAction, TrafficSignalStateAction, "
    "DeleteEntityAction, CustomCommandAction SensorFault; triggered by SimulationTimeCondition "
    "or DistanceCondition",
    "StopTrigger: SimulationTimeCondition",
)
EGO_NAMES = ("hero", "ego", "ego_vehicle")
ACTOR_KINDS = {"car": "car", "bicycle": "bicycle"}  # vehicleCategory -> our actor kind


class XoscError(ScenarioError):
    """An OpenSCENARIO file that cannot be read: one line naming file, line and element."""


@functools.cache
def _schema(minor: int) -> Any:
    import scenariogeneration
    from lxml import etree

    name = "OpenSCENARIO_1_3_1.xsd" if minor == 3 else f"OpenSCENARIO_1_{minor}.xsd"
    folder = Path(scenariogeneration.__file__).resolve().parents[1] / "schemas"
    return etree.XMLSchema(etree.parse(str(folder / name)))


def _local(tag: Any) -> str:
    return tag.split("}", 1)[-1] if isinstance(tag, str) else ""


class _Reader:
    """One file's elements, read into the fields of our scenario YAML."""

    def __init__(self, path: Path, root: Any) -> None:
        self.path, self.root = path, root
        self.notes: list[str] = []

    def fail(self, element: Any, message: str) -> XoscError:
        return XoscError(f"{self.path}:{element.sourceline}: <{_local(element.tag)}>: {message}")

    def one(self, element: Any, path: str) -> Any:
        found = element.find(path)
        if found is None:
            raise self.fail(element, f"needs {path}")
        return found

    def number(self, element: Any, attribute: str) -> float:
        raw = element.get(attribute)
        try:
            value = float(raw)
        except (TypeError, ValueError):
            raise self.fail(element, f"{attribute}={raw!r} is not a number") from None
        if raw.startswith("$") or not math.isfinite(value):
            raise self.fail(element, f"{attribute}={raw!r} is not a finite number")
        return value

    def outside(self, element: Any, what: str = "") -> XoscError:
        detail = f" ({what})" if what else ""
        return self.fail(
            element, f"outside the subset asildrive reads{detail}; it reads: " + "; ".join(SUBSET)
        )


def read_xosc(path: Path) -> Any:
    """The parsed, schema-valid document (lxml), or a one-line XoscError."""
    require()
    from lxml import etree

    if not path.is_file():
        raise XoscError(f"no such OpenSCENARIO file: {path}")
    parser = etree.XMLParser(remove_comments=True, resolve_entities=False, no_network=True)
    try:
        tree = etree.parse(str(path), parser)
    except etree.XMLSyntaxError as exc:
        line = exc.lineno or 1
        raise XoscError(f"{path}:{line}: malformed XML: {exc.msg}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise XoscError(f"{path}: cannot read: {exc}") from None
    root = tree.getroot()
    header = root.find("FileHeader")
    if _local(root.tag) != "OpenSCENARIO" or header is None:
        raise XoscError(
            f"{path}:{root.sourceline}: <{_local(root.tag)}>: not an OpenSCENARIO file "
            "(the root must be <OpenSCENARIO> with a <FileHeader>)"
        )
    major, minor = header.get("revMajor"), header.get("revMinor")
    if major != "1" or minor not in ("0", "1", "2", "3"):
        raise XoscError(
            f"{path}:{header.sourceline}: <FileHeader>: OpenSCENARIO {major}.{minor} is not "
            "supported (1.0 to 1.3)"
        )
    schema = _schema(int(minor))
    if not schema.validate(tree):
        error = schema.error_log[0]
        element = _element_at(tree, error.line)
        raise XoscError(
            f"{path}:{error.line}: <{element}>: not valid OpenSCENARIO 1.{minor}: "
            f"{_short(error.message)}"
        )
    return root


def _element_at(tree: Any, line: int) -> str:
    for element in tree.iter():
        if element.sourceline == line and isinstance(element.tag, str):
            return _local(element.tag)
    return "?"


def _short(message: str) -> str:
    return re.sub(r"\{[^}]*\}", "", message).replace("\n", " ").strip()


def import_scenario(path: Path, category: str | None = None) -> tuple[dict[str, Any], list[str]]:
    """Our scenario YAML (as a mapping) of the OpenSCENARIO file ``path``, and the notes on
    what our model keeps of it."""
    root = read_xosc(path)
    r = _Reader(path, root)
    entities = _entities(r, root)
    ego = next((n for n in entities if n.lower() in EGO_NAMES), None)
    if ego is None:
        raise r.fail(
            r.one(root, "Entities"),
            f"no ego: name its ScenarioObject one of {', '.join(EGO_NAMES)} (found: "
            f"{', '.join(entities) or 'none'})",
        )
    init = _init(r, root, entities)
    events = _events(r, root, entities)
    network, world = _network(r, root)

    def locate(x: float, y: float, h: float) -> tuple[str, float]:
        try:
            return world.locate(x, y, h)
        except ScenarioError:
            raise
        except Exception as exc:  # a WorldError: no lane there
            raise XoscError(f"{path}: a position is off the road network: {exc}") from None

    data: dict[str, Any] = {"name": path.stem, "description": f"imported from {path.name}"}
    if network is not None:
        data["network"] = network
    pose = init["poses"].get(ego)
    if pose is None:
        raise r.fail(r.one(root, "Storyboard/Init"), f"the ego {ego!r} has no TeleportAction")
    start_edge, ego_s = locate(*_centre(pose, entities[ego]))
    ours = world.ego_start_s(start_edge) - entities[ego]["length"] / 2
    if abs(ego_s - ours) > 1.0:
        r.notes.append(
            f"the ego starts {ours:.1f} m along {start_edge} (the file: {ego_s:.1f} m); our "
            "model starts it at the beginning of its road"
        )
    steps = _steps(r, root)
    weather, storm = _weather(r, init, events)
    data.update(
        {
            "weather": weather,
            "traffic": init["traffic"],
            "ego": {
                "speed_kmh": round(init["speeds"].get(ego, 0.0) * 3.6, 3),
                "start_edge": start_edge,
            },
            "steps": steps,
        }
    )
    if storm:
        data["storm"] = storm
    faults = events["faults"]
    if faults:
        data["faults"] = faults
    hazard = _hazard(r, root, ego, entities, init, events, locate, (start_edge, ego_s))
    if hazard["kind"] == "none" and start_edge in world.hazard_starts("occluded_junction"):
        hazard = {"kind": "occluded_junction"}  # a start before a junction buildings hide
    data["hazard"] = hazard
    data["category"] = category or category_of(data)
    return data, r.notes


# --- entities and init ----------------------------------------------------------------------


def _entities(r: _Reader, root: Any) -> dict[str, dict[str, Any]]:
    """name -> kind (car, bicycle, pedestrian, obstacle), box length and centre offset."""
    out = {}
    for obj in r.one(root, "Entities").findall("ScenarioObject"):
        name = obj.get("name")
        body = next((c for c in obj if isinstance(c.tag, str)), None)
        tag = _local(body.tag) if body is not None else ""
        if tag == "Vehicle":
            category = body.get("vehicleCategory")
            if category not in ACTOR_KINDS:
                raise r.outside(body, f"vehicleCategory {category!r}; cars and bicycles")
            kind = ACTOR_KINDS[category]
        elif tag == "Pedestrian":
            kind = "pedestrian"
        elif tag == "MiscObject":
            kind = "obstacle"
        else:
            raise r.outside(body if body is not None else obj, "entities by catalog reference")
        box = r.one(body, "BoundingBox")
        out[name] = {
            "kind": kind,
            "length": r.number(r.one(box, "Dimensions"), "length"),
            "centre_x": r.number(r.one(box, "Center"), "x"),
            "centre_y": r.number(r.one(box, "Center"), "y"),
        }
    for obj in r.one(root, "Entities"):
        if isinstance(obj.tag, str) and _local(obj.tag) != "ScenarioObject":
            raise r.outside(obj, "entity selections")
    return out


def _centre(pose: tuple[float, float, float], entity: dict[str, Any]) -> tuple[float, float, float]:
    """The box centre of an entity whose reference point is at ``pose``."""
    x, y, h = pose
    cx, cy = entity["centre_x"], entity["centre_y"]
    return x + cx * math.cos(h) - cy * math.sin(h), y + cx * math.sin(h) + cy * math.cos(h), h


def _init(r: _Reader, root: Any, entities: dict[str, Any]) -> dict[str, Any]:
    actions = r.one(root, "Storyboard/Init/Actions")
    init: dict[str, Any] = {
        "environment": None,
        "traffic": {"vehicles": 0, "pedestrians": 0, "cyclists": 0, "parked": 0},
        "poses": {},
        "speeds": {},
    }
    for action in actions:
        tag = _local(action.tag)
        if tag == "GlobalAction":
            _init_global(r, action, init)
        elif tag == "Private":
            name = action.get("entityRef")
            if name not in entities:
                raise r.fail(action, f"entityRef {name!r} is not an entity")
            for private in action.findall("PrivateAction"):
                _init_private(r, private, name, init)
        elif tag:
            raise r.outside(action)
    return init


def _init_global(r: _Reader, action: Any, init: dict[str, Any]) -> None:
    environment = action.find("EnvironmentAction")
    traffic = action.find("TrafficAction")
    if environment is not None:
        init["environment"] = (_environment(r, environment), environment)
    elif traffic is not None and traffic.find("TrafficAreaAction") is not None:
        area = traffic.find("TrafficAreaAction")
        count = int(r.number(area, "numberOfEntities"))
        continuous = area.get("continuous") in ("true", "1")
        kinds = {
            _template_kind(r, t) for t in area.iter() if _local(t.tag) == "ScenarioObjectTemplate"
        }
        if len(kinds) != 1:
            raise r.outside(area, "one kind of entity per TrafficAreaAction")
        kind = kinds.pop()
        key = {
            ("car", True): "vehicles",
            ("car", False): "parked",
            ("bicycle", True): "cyclists",
            ("pedestrian", True): "pedestrians",
        }.get((kind, continuous))
        if key is None:
            raise r.outside(area, f"{kind}s placed once (continuous=false)")
        init["traffic"][key] += count
    elif traffic is not None and traffic.find("TrafficSwarmAction") is not None:
        swarm = traffic.find("TrafficSwarmAction")
        init["traffic"]["vehicles"] += int(r.number(swarm, "numberOfVehicles"))
        r.notes.append("TrafficSwarmAction: its vehicles drive anywhere on the network")
    else:
        raise r.outside(next((c for c in action if isinstance(c.tag, str)), action))


def _template_kind(r: _Reader, template: Any) -> str:
    body = next((c for c in template if isinstance(c.tag, str)), None)
    tag = _local(body.tag) if body is not None else ""
    if tag == "Vehicle" and body.get("vehicleCategory") in ACTOR_KINDS:
        return ACTOR_KINDS[body.get("vehicleCategory")]
    if tag == "Pedestrian":
        return "pedestrian"
    raise r.outside(body if body is not None else template, "traffic of cars, bicycles, walkers")


def _init_private(r: _Reader, private: Any, name: str, init: dict[str, Any]) -> None:
    teleport = private.find("TeleportAction")
    speed = private.find("LongitudinalAction/SpeedAction")
    if teleport is not None:
        init["poses"][name] = _world_position(r, r.one(teleport, "Position"))
    elif speed is not None:
        target = speed.find("SpeedActionTarget/AbsoluteTargetSpeed")
        if target is None:
            raise r.outside(speed, "relative target speeds")
        init["speeds"][name] = r.number(target, "value")
    else:
        raise r.outside(next((c for c in private if isinstance(c.tag, str)), private))


def _world_position(r: _Reader, position: Any) -> tuple[float, float, float]:
    world = position.find("WorldPosition")
    if world is None:
        child = next((c for c in position if isinstance(c.tag, str)), position)
        raise r.outside(child, "positions other than WorldPosition")
    h = r.number(world, "h") if world.get("h") is not None else 0.0
    return r.number(world, "x"), r.number(world, "y"), h


def _environment(r: _Reader, action: Any) -> str:
    """The preset nearest the environment (a note when it is not exact)."""
    env = action.find("Environment")
    if env is None:
        raise r.outside(next((c for c in action if isinstance(c.tag, str)), action))
    values: dict[str, Any] = {}
    weather = env.find("Weather")
    if weather is not None:
        cover = weather.get("fractionalCloudCover")
        values["cloud_cover"] = cover
        sun = weather.find("Sun")
        if sun is not None:
            values["sun_elevation"] = r.number(sun, "elevation")
            lux = sun.get("illuminance") or sun.get("intensity")
            values["sun_illuminance"] = float(lux) if lux else None
        fog = weather.find("Fog")
        if fog is not None:
            values["fog_visual_range"] = r.number(fog, "visualRange")
        rain = weather.find("Precipitation")
        if rain is not None:
            values["precipitation"] = "rain" if rain.get("precipitationType") != "dry" else "dry"
            if rain.get("precipitationIntensity") is not None:
                values["precipitation_mmh"] = r.number(rain, "precipitationIntensity")
            elif rain.get("intensity") is not None:  # 1.0: a fraction of heavy rain
                values["precipitation_mmh"] = r.number(rain, "intensity") * 10.0
        wind = weather.find("Wind")
        if wind is not None:
            values["wind_speed"] = r.number(wind, "speed")
    road = env.find("RoadCondition")
    if road is not None:
        values["friction_scale"] = r.number(road, "frictionScaleFactor")
        if road.get("wetness"):
            values["wetness"] = road.get("wetness")
    name, exact = nearest_preset(values)
    if not exact:
        r.notes.append(f"line {env.sourceline}: the environment reads as the preset {name}")
    return name


# --- the storyboard's events ----------------------------------------------------------------


def _events(r: _Reader, root: Any, entities: dict[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {
        "environments": [],  # (t, preset)
        "brakes": {},  # actor -> (t, rate)
        "walks": {},  # actor -> trigger distance
        "red": None,  # trigger distance
        "deletes": {},  # actor -> t
        "faults": [],
    }
    for story in root.findall("Storyboard/Story"):
        for act in story.findall("Act"):
            offset = _act_start(r, act)
            for group in act.findall("ManeuverGroup"):
                actors = [e.get("entityRef") for e in group.findall("Actors/EntityRef")]
                for maneuver in group.findall("Maneuver"):
                    for event in maneuver.findall("Event"):
                        _event(r, event, actors, entities, offset, out)
        for child in story:
            if isinstance(child.tag, str) and _local(child.tag) not in ("Act", *_META):
                raise r.outside(child)
    return out


_META = ("ParameterDeclarations",)


def _act_start(r: _Reader, act: Any) -> float:
    trigger = act.find("StartTrigger")
    if trigger is None:
        return 0.0
    kind, value, element = _condition(r, trigger)
    if kind != "time":
        raise r.outside(element, "an Act started other than by simulation time")
    return value


def _condition(r: _Reader, trigger: Any) -> tuple[str, float, Any]:
    """A trigger of one condition: ("time", t) or ("distance", d)."""
    conditions = trigger.findall("ConditionGroup/Condition")
    if len(conditions) != 1:
        raise r.outside(trigger, "a trigger of exactly one condition")
    condition = conditions[0]
    time = condition.find("ByValueCondition/SimulationTimeCondition")
    distance = condition.find("ByEntityCondition/EntityCondition/DistanceCondition")
    if time is not None:
        if time.get("rule") not in ("greaterThan", "greaterOrEqual", "equalTo"):
            raise r.outside(time, f"rule {time.get('rule')!r}")
        return "time", r.number(time, "value"), time
    if distance is not None:
        if distance.get("rule") not in ("lessThan", "lessOrEqual"):
            raise r.outside(distance, f"rule {distance.get('rule')!r}")
        return "distance", r.number(distance, "value"), distance
    deepest = [c for c in condition.iter() if _local(c.tag).endswith("Condition")]
    raise r.outside(deepest[-1] if deepest else condition)


def _event(
    r: _Reader,
    event: Any,
    actors: list[str],
    entities: dict[str, Any],
    offset: float,
    out: dict[str, Any],
) -> None:
    trigger = event.find("StartTrigger")
    if trigger is None:
        raise r.fail(event, "an event needs a StartTrigger")
    kind, value, element = _condition(r, trigger)
    at = value + offset if kind == "time" else value
    for action in event.findall("Action"):
        handler = _action_handler(r, action)
        handler(r, action, actors, entities, (kind, at, element), out)


def _action_handler(r: _Reader, action: Any) -> Callable[..., None]:
    for path, handler in _HANDLERS:
        if action.find(path) is not None:
            return handler
    deepest = action
    while True:
        child = next((c for c in deepest if isinstance(c.tag, str)), None)
        if child is None or _local(child.tag) in ("Environment", "Position"):
            break
        deepest = child
    raise r.outside(deepest)


def _needs(r: _Reader, trigger: tuple[str, float, Any], kind: str, what: str) -> float:
    if trigger[0] != kind:
        by = "simulation time" if kind == "time" else "the ego's distance"
        raise r.outside(trigger[2], f"{what} triggered other than by {by}")
    return trigger[1]


def _on_environment(r: _Reader, action: Any, actors: Any, entities: Any, trigger: Any, out: Any):
    t = _needs(r, trigger, "time", "an environment change")
    out["environments"].append((t, _environment(r, action.find("GlobalAction/EnvironmentAction"))))


def _on_speed(r: _Reader, action: Any, actors: list[str], entities: Any, trigger: Any, out: Any):
    speed = action.find("PrivateAction/LongitudinalAction/SpeedAction")
    for name in actors:
        kind = entities.get(name, {}).get("kind")
        if kind == "pedestrian":  # the walker starts walking
            out["walks"][name] = _needs(r, trigger, "distance", "a walker's start")
            continue
        target = speed.find("SpeedActionTarget/AbsoluteTargetSpeed")
        dynamics = speed.find("SpeedActionDynamics")
        if (
            kind != "car"
            or target is None
            or r.number(target, "value") != 0.0
            or dynamics is None
            or dynamics.get("dynamicsDimension") != "rate"
        ):
            raise r.outside(speed, "a car's stop at a rate is the speed change it reads")
        t = _needs(r, trigger, "time", "a brake")
        out["brakes"][name] = (t, abs(r.number(dynamics, "value")))


def _on_position(r: _Reader, action: Any, actors: list[str], entities: Any, trigger: Any, out):
    for name in actors:
        if entities.get(name, {}).get("kind") != "pedestrian":
            raise r.outside(action.find("PrivateAction"), "a walker's crossing is the move read")
        out["walks"][name] = _needs(r, trigger, "distance", "a walker's start")


def _on_signal(r: _Reader, action: Any, actors: Any, entities: Any, trigger: Any, out: Any):
    state = action.find(".//TrafficSignalStateAction")
    if "red" not in (state.get("state") or "").lower():
        raise r.outside(state, f"signal state {state.get('state')!r}; a light turning red")
    out["red"] = _needs(r, trigger, "distance", "a red light")


def _on_delete(r: _Reader, action: Any, actors: Any, entities: Any, trigger: Any, out: Any):
    entity = action.find("GlobalAction/EntityAction")
    name = entity.get("entityRef")
    if entities.get(name, {}).get("kind") != "obstacle":
        raise r.outside(entity, "removing an entity other than an obstacle")
    out["deletes"][name] = _needs(r, trigger, "time", "removing the obstacle")


_FAULT = re.compile(r"^\s*([a-z_]+)\s+duration_s=([0-9.eE+-]+)\s*$")


def _on_custom(r: _Reader, action: Any, actors: Any, entities: Any, trigger: Any, out: Any):
    from asildrive.messages import SensorFault

    command = action.find("UserDefinedAction/CustomCommandAction")
    if command.get("type") != "SensorFault":
        raise r.outside(command, f"custom command type {command.get('type')!r}")
    match = _FAULT.match(command.text or "")
    faults = [f.value for f in SensorFault]
    if match is None or match.group(1) not in faults:
        raise r.fail(
            command,
            f"SensorFault content {command.text!r}: give 'FAULT duration_s=SECONDS' with FAULT "
            f"one of {', '.join(faults)}",
        )
    t = _needs(r, trigger, "time", "a sensor fault")
    out["faults"].append(
        {"fault": match.group(1), "start_s": t, "duration_s": float(match.group(2))}
    )


_HANDLERS: tuple[tuple[str, Callable[..., None]], ...] = (
    ("GlobalAction/EnvironmentAction", _on_environment),
    ("PrivateAction/LongitudinalAction/SpeedAction", _on_speed),
    ("PrivateAction/RoutingAction/AcquirePositionAction", _on_position),
    ("GlobalAction/InfrastructureAction/TrafficSignalAction/TrafficSignalStateAction", _on_signal),
    ("GlobalAction/EntityAction/DeleteEntityAction", _on_delete),
    ("UserDefinedAction/CustomCommandAction", _on_custom),
)


# --- what the events and actors become ------------------------------------------------------


def _steps(r: _Reader, root: Any) -> int:
    stop = root.find("Storyboard/StopTrigger")
    if stop is None or not stop.findall("ConditionGroup/Condition"):
        r.notes.append(f"no stop trigger: {EPISODE_TICKS} ticks")
        return EPISODE_TICKS
    kind, value, element = _condition(r, stop)
    if kind != "time":
        raise r.outside(element, "a stop other than by simulation time")
    return max(1, round(value / TICK_S))


def _weather(
    r: _Reader, init: dict[str, Any], events: dict[str, Any]
) -> tuple[str, dict[str, Any] | None]:
    """The start preset and a storm: the environment keyframes (the start weather held until
    the first, then a blend to the last)."""
    start = init["environment"][0] if init["environment"] else "ClearNoon"
    if init["environment"] is None:
        r.notes.append("no EnvironmentAction in Init: ClearNoon")
    frames = sorted(events["environments"])
    if not frames:
        return start, None
    if len(frames) > 2 or (len(frames) == 2 and frames[0][1] != start):
        r.notes.append("environment changes: one blend kept, from the first change to the last")
    (t0, _), (t1, end) = frames[0], frames[-1]
    duration = max(t1 - t0, TICK_S * 2)  # a single change: a blend of two ticks
    return start, {"to": end, "start_s": t0, "duration_s": duration}


def _hazard(
    r: _Reader,
    root: Any,
    ego: str,
    entities: dict[str, Any],
    init: dict[str, Any],
    events: dict[str, Any],
    locate: Callable[..., tuple[str, float]],
    ego_at: tuple[str, float],
) -> dict[str, Any]:
    others = [n for n in entities if n != ego]
    if len(others) > 1:
        raise r.outside(r.one(root, "Entities"), "one actor besides the ego (one hazard)")
    if events["red"] is not None:
        if others:
            raise r.outside(r.one(root, "Entities"), "a red light with another actor")
        return {"kind": "red_light", "trigger_m": round(events["red"], 3)}
    if not others:
        return {"kind": "none"}
    name = others[0]
    entity = entities[name]
    kind = entity["kind"]
    if kind == "pedestrian":
        trigger = events["walks"].get(name)
        if trigger is None:
            raise r.fail(r.one(root, "Storyboard"), f"the walker {name!r} never starts walking")
        r.notes.append("the walker crosses at the crossing the template finds ahead of the ego")
        return {"kind": "pedestrian_crossing", "trigger_m": round(trigger, 3)}
    pose = init["poses"].get(name)
    if pose is None:
        raise r.fail(r.one(root, "Storyboard/Init"), f"{name!r} has no TeleportAction")
    edge, s = locate(*_centre(pose, entity))
    ego_edge, ego_s = ego_at
    if edge != ego_edge or s <= ego_s:
        raise r.outside(
            r.one(root, "Entities"), f"{name!r} must be ahead of the ego on its road ({edge})"
        )
    return _ahead(r, name, entity, s - ego_s - entities[ego]["length"] / 2, init, events)


def _ahead(
    r: _Reader,
    name: str,
    entity: dict[str, Any],
    clear_m: float,
    init: dict[str, Any],
    events: dict[str, Any],
) -> dict[str, Any]:
    """The hazard of an actor ``clear_m`` ahead of the ego's front bumper (to its centre)."""
    kind = entity["kind"]
    if kind == "obstacle":
        hazard: dict[str, Any] = {"kind": "blocked_lane", "gap_m": round(clear_m, 2)}
        if name in events["deletes"]:
            hazard["duration_s"] = events["deletes"][name]
        return hazard
    gap = round(clear_m - entity["length"] / 2, 2)
    if kind == "bicycle":
        return {"kind": "cyclist_ahead", "gap_m": gap, "speed_mps": init["speeds"].get(name, 4.0)}
    r.notes.append("the lead keeps the ego's pace (at least 5 m/s), as the template's lead does")
    if name in events["brakes"]:
        at_s, rate = events["brakes"][name]
        return {"kind": "lead_brake", "gap_m": gap, "at_s": at_s, "decel_mps2": rate}
    if events["faults"]:
        return {"kind": "sensor_fault", "lead_gap_m": gap}
    return {"kind": "close_lead", "gap_m": gap}


def category_of(data: dict[str, Any]) -> str:
    """The scenario category the content says (the first that applies): sensor faults ->
    sensor_degradation; a lead's hard brake -> emergency; a walker or cyclist ->
    vulnerable_road_users; rain, wet roads, fog or a storm -> adverse_weather; a start before a
    junction whose cross traffic buildings hide (``occluded_junction``) -> intersection; else
    nominal."""
    from asildrive.world.weather import preset

    kind = data["hazard"]["kind"]
    if data.get("faults"):
        return "sensor_degradation"
    if kind == "lead_brake":
        return "emergency"
    if kind in ("pedestrian_crossing", "cyclist_ahead"):
        return "vulnerable_road_users"
    w = preset(data["weather"])
    if (
        w.precipitation > 0
        or w.precipitation_deposits > 0
        or w.fog_density > 10
        or data.get("storm")
    ):
        return "adverse_weather"
    if kind == "occluded_junction":
        return "intersection"
    return "nominal"


# --- the road network -----------------------------------------------------------------------


def _network(r: _Reader, root: Any) -> tuple[str | None, Any]:
    """The network the scenario names (None: our town, recognised by content) and a world on
    it (not started: its map only)."""
    from asildrive.world.factory import make_world, network_for_xodr

    logic = root.find("RoadNetwork/LogicFile")
    if logic is None or not logic.get("filepath"):
        raise r.fail(r.one(root, "RoadNetwork"), "needs a LogicFile (the .xodr road network)")
    xodr = (r.path.parent / logic.get("filepath")).resolve()
    if not xodr.is_file():
        raise r.fail(logic, f"no such OpenDRIVE file: {xodr}")
    network, net = network_for_xodr(xodr)
    return network, make_world(net=net)
