"""A scenario, resolved for one seed, as an OpenSCENARIO 1.3 file (``scenario export``).

A template depends on its seed (the start its hazard draws, random weather): the world is reset
once to resolve it, and the file names what the template drew. What each part becomes:

- the road network: ``RoadNetwork/LogicFile``, an ``.xodr`` beside the file written by SUMO's
  ``netconvert --opendrive-output`` (same coordinates as the SUMO network);
- the ego (``hero``) and the hazard's actors (``lead``, ``cyclist``, ``pedestrian``,
  ``obstacle``): entities with their boxes, placed by ``TeleportAction`` at a ``WorldPosition``
  (the box centre: each entity's reference point is its box centre) with their start speed;
- background traffic: one ``TrafficAreaAction`` per kind over the network's bounds (cars and
  cyclists continuous, pedestrians continuous, parked cars placed once: ``continuous=false``);
- the weather: ``EnvironmentAction`` (see :mod:`.environment`); a storm is two environment
  keyframes, the start weather at its start and the new weather at its end (we blend between);
- the hazard's events: the lead's hard brake (``SpeedAction`` to 0 at a ``rate``, by time), the
  walker's crossing (``AcquirePositionAction`` when the ego is ``trigger_m`` from the junction),
  the red light (``TrafficSignalStateAction`` on the signals of the ego's approach), the
  obstacle's removal (``DeleteEntityAction``), sensor faults (``CustomCommandAction`` of type
  ``SensorFault``: the standard has no sensor faults; its extension point is that command);
- the length: the storyboard's stop trigger (simulation time).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from asildrive.defaults import TICK_S, WHEELBASE_M
from asildrive.world.scenario import ACTOR_BOXES, ResolvedScenario, ScenarioError, load_scenario
from asildrive.world.weather import preset
from asildrive.world.xosc import require
from asildrive.world.xosc.environment import to_environment

EGO = "hero"
WALK_SPEED_MPS = 1.0  # the template's walker (hazards.WALK_SPEED_MPS)


def export_scenario(name: str, seed: int, out: Path, net: Path | None = None) -> dict[str, Any]:
    """Write scenario ``name`` for ``seed`` to ``out`` (.xosc) and its network beside it
    (.xodr); returns what was written."""
    from asildrive.world.factory import export_map, make_world

    require()
    scenario = load_scenario(name, seed)
    if scenario.route or scenario.route_hazards:
        raise ScenarioError(f"{name}: a route scenario cannot be exported (named templates only)")
    world: Any = make_world(net=net)
    try:
        resolved = world.resolve(scenario, seed)
    finally:
        world.close()
    out.parent.mkdir(parents=True, exist_ok=True)
    xodr = export_map(net, out.with_suffix(".xodr"))
    _document(resolved, xodr.name).write_xml(str(out), prettyprint=True, encoding="utf-8")
    return {"xosc": str(out), "xodr": str(xodr), "start_edge": resolved.start_edge}


def _document(resolved: ResolvedScenario, xodr: str) -> Any:
    from scenariogeneration import xosc

    scenario = resolved.scenario
    entities = xosc.Entities()
    entities.add_scenario_object(EGO, _vehicle("ego", resolved.ego_box, "car", WHEELBASE_M))
    for actor in resolved.actors:
        entities.add_scenario_object(actor.name, _actor(actor.kind, actor.box))
    init = xosc.Init()
    init.add_global_action(xosc.EnvironmentAction(to_environment(preset(resolved.weather))))
    for action in _traffic(resolved):
        init.add_global_action(action)
    init.add_init_action(EGO, xosc.TeleportAction(_position(resolved.ego_pose)))
    init.add_init_action(EGO, _speed(scenario.ego_speed_kmh / 3.6))
    for actor in resolved.actors:
        init.add_init_action(actor.name, xosc.TeleportAction(_position(actor.pose)))
        if actor.speed_mps is not None:
            init.add_init_action(actor.name, _speed(actor.speed_mps))
    board = xosc.StoryBoard(init, _at_time(scenario.steps * TICK_S, "end", "stop"))
    groups = _events(resolved)
    if groups:
        story, act = xosc.Story("hazard"), xosc.Act("hazard", _at_time(0.0))
        for group in groups:
            act.add_maneuver_group(group)
        story.add_act(act)
        board.add_story(story)
    return xosc.Scenario(
        scenario.description or scenario.name,
        "asildrive",
        xosc.ParameterDeclarations(),
        entities,
        board,
        xosc.RoadNetwork(xodr),
        xosc.Catalog(),
        osc_minor_version=3,
    )


def _vehicle(name: str, box: tuple[float, ...], category: str, wheelbase: float) -> Any:
    from scenariogeneration import xosc

    length, width, height = box
    bbox = xosc.BoundingBox(width, length, height, 0.0, 0.0, height / 2)
    front = xosc.Axle(math.radians(70), 0.7, width * 0.8, wheelbase / 2, 0.35)
    rear = xosc.Axle(0.0, 0.7, width * 0.8, -wheelbase / 2, 0.35)
    kind = getattr(xosc.VehicleCategory, category)
    return xosc.Vehicle(name, kind, bbox, front, rear, 50.0, 4.0, 9.0)


def _actor(kind: str, box: tuple[float, ...]) -> Any:
    from scenariogeneration import xosc

    length, width, height = box
    if kind in ("car", "bicycle"):
        return _vehicle(kind, box, kind, length * 0.6)
    bbox = xosc.BoundingBox(width, length, height, 0.0, 0.0, height / 2)
    if kind == "pedestrian":
        return xosc.Pedestrian("walker", 75.0, xosc.PedestrianCategory.pedestrian, bbox)
    return xosc.MiscObject("barrier", 50.0, xosc.MiscObjectCategory.obstacle, bbox)


def _traffic(resolved: ResolvedScenario) -> list[Any]:
    """The background traffic: a TrafficAreaAction per kind over the network's bounds."""
    from scenariogeneration import xosc

    x0, y0, x1, y1 = resolved.bounds
    corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    t = resolved.scenario.traffic
    kinds = (
        ("vehicles", t.vehicles, "car", True),
        ("cyclists", t.cyclists, "bicycle", True),
        ("pedestrians", t.pedestrians, "pedestrian", True),
        ("parked", t.parked, "car", False),
    )
    actions = []
    for name, count, kind, continuous in kinds:
        entities = xosc.EntityDistribution()
        entities.add_entity_distribution_entry(1.0, _actor(kind, ACTOR_BOXES[kind]))
        distribution = xosc.TrafficDistribution()
        distribution.add_traffic_distribution_entry(1.0, entities)
        area = xosc.Polygon([xosc.WorldPosition(x, y, 0.0) for x, y in corners])
        actions.append(xosc.TrafficAreaAction(continuous, count, distribution, area, name))
    return actions


def _events(resolved: ResolvedScenario) -> list[Any]:
    """A maneuver group per happening: the storm, the hazard's events, each sensor fault."""
    from scenariogeneration import xosc

    scenario = resolved.scenario
    p = scenario.hazard_params
    actors = {a.name: a for a in resolved.actors}
    groups = []
    if scenario.storm is not None:
        s = scenario.storm
        events = []
        for name, weather, t in (
            ("storm_start", resolved.weather, s.start_s),
            ("storm_end", s.to, s.start_s + s.duration_s),
        ):
            event = xosc.Event(name, xosc.Priority.parallel)
            event.add_action(name, xosc.EnvironmentAction(to_environment(preset(weather))))
            event.add_trigger(_at_time(t))
            events.append(event)
        groups.append(_group("weather", None, *events))
    if scenario.hazard == "lead_brake":
        event = xosc.Event("lead_brakes", xosc.Priority.parallel)
        rate = xosc.TransitionDynamics(
            xosc.DynamicsShapes.linear, xosc.DynamicsDimension.rate, p["decel_mps2"]
        )
        event.add_action("brake", xosc.AbsoluteSpeedAction(0.0, rate))
        event.add_trigger(_at_time(p["at_s"]))
        groups.append(_group("lead", "lead", event))
    if "pedestrian" in actors:
        event = xosc.Event("walker_crosses", xosc.Priority.parallel)
        goal = actors["pedestrian"].goal
        event.add_action("cross", xosc.AcquirePositionAction(_position(goal)))
        event.add_action("walk", _speed(WALK_SPEED_MPS))
        event.add_trigger(_near_junction(resolved.junction_pose, p["trigger_m"]))
        groups.append(_group("pedestrian", "pedestrian", event))
    if resolved.signals:
        event = xosc.Event("light_turns_red", xosc.Priority.parallel)
        for signal in resolved.signals:
            event.add_action(f"red_{signal}", xosc.TrafficSignalStateAction(signal, "red"))
        event.add_trigger(_near_junction(resolved.junction_pose, p["trigger_m"]))
        groups.append(_group("signals", None, event))
    if "obstacle" in actors:
        event = xosc.Event("obstacle_cleared", xosc.Priority.parallel)
        event.add_action("clear", xosc.DeleteEntityAction("obstacle"))
        event.add_trigger(_at_time(p["duration_s"]))
        groups.append(_group("obstacle", None, event))
    for k, fault in enumerate(scenario.faults):
        event = xosc.Event(f"fault_{k}", xosc.Priority.parallel)
        command = f"{fault.fault.value} duration_s={fault.duration_s!r}"  # exact
        custom = xosc.CustomCommandAction("SensorFault", command)
        event.add_action(fault.fault.value, xosc.UserDefinedAction(custom))
        event.add_trigger(_at_time(fault.start_s))
        groups.append(_group(f"sensors_{k}", None, event))
    return groups


def _group(name: str, actor: str | None, *events: Any) -> Any:
    """A maneuver group (of ``actor``'s, or of the world's) with one maneuver of ``events``."""
    from scenariogeneration import xosc

    group = xosc.ManeuverGroup(name)
    if actor is not None:
        group.add_actor(actor)
    maneuver = xosc.Maneuver(name)
    for event in events:
        maneuver.add_event(event)
    group.add_maneuver(maneuver)
    return group


def _position(pose: tuple[float, float, float]) -> Any:
    from scenariogeneration import xosc

    x, y, yaw = pose
    return xosc.WorldPosition(round(x, 6), round(y, 6), 0.0, round(yaw % (2 * math.pi), 9))


def _speed(mps: float) -> Any:
    from scenariogeneration import xosc

    step = xosc.TransitionDynamics(xosc.DynamicsShapes.step, xosc.DynamicsDimension.time, 0.0)
    return xosc.AbsoluteSpeedAction(round(mps, 6), step)


def _at_time(t: float, name: str = "at_time", point: str = "start") -> Any:
    from scenariogeneration import xosc

    condition = xosc.SimulationTimeCondition(t, xosc.Rule.greaterOrEqual)  # exact: a seed's times
    return xosc.ValueTrigger(name, 0.0, xosc.ConditionEdge.none, condition, point)


def _near_junction(junction: tuple[float, float, float], distance_m: float) -> Any:
    """The ego within ``distance_m`` of the junction ahead, along its road."""
    from scenariogeneration import xosc

    condition = xosc.DistanceCondition(
        distance_m,
        xosc.Rule.lessOrEqual,
        _position(junction),
        alongroute=False,
        freespace=False,
        distance_type=xosc.RelativeDistanceType.longitudinal,
        coordinate_system=xosc.CoordinateSystem.road,
    )
    return xosc.EntityTrigger("ego_near_junction", 0.0, xosc.ConditionEdge.none, condition, EGO)
