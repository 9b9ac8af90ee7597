"""Background traffic on a CARLA server: vehicles and cyclists on the map's spawn points
(Traffic Manager autopilot) and walkers with AI controllers, from the episode's seed. Parked
cars are not modelled on CARLA."""

from __future__ import annotations

import random
from typing import Any

from asildrive.world.scenario import Traffic


def spawn_traffic(
    session: Any, world: Any, carla_map: Any, traffic: Traffic, rng: random.Random
) -> None:
    """The scenario's vehicles (four wheels), cyclists (two) and walkers, by ``rng``."""
    library = world.get_blueprint_library()
    every = sorted(library.filter("vehicle.*"), key=lambda b: b.id)
    wheels = {b.id: _wheels(b) for b in every}
    cars = [b for b in every if wheels[b.id] == 4] or every
    bikes = [b for b in every if wheels[b.id] == 2] or cars
    points = list(carla_map.get_spawn_points())
    rng.shuffle(points)
    port = session.traffic_manager.get_port()
    kinds = [cars] * traffic.vehicles + [bikes] * traffic.cyclists
    for point, kind in zip(points, kinds, strict=False):
        vehicle = session.spawn(rng.choice(kind), point)
        if vehicle is not None:
            vehicle.set_autopilot(True, port)
    _spawn_walkers(session, world, traffic.pedestrians, rng)


def _spawn_walkers(session: Any, world: Any, count: int, rng: random.Random) -> None:
    """Walkers on the navigation mesh, each with an AI controller that is started after a
    tick (as CARLA's own traffic script does in synchronous mode)."""
    import carla

    library = world.get_blueprint_library()
    walkers = sorted(library.filter("walker.pedestrian.*"), key=lambda b: b.id)
    controller = library.find("controller.ai.walker")
    brains = []
    for _ in range(count if walkers else 0):
        location = world.get_random_location_from_navigation()
        walker = None
        if location is not None:
            walker = session.spawn(rng.choice(walkers), carla.Transform(location))
        if walker is not None:
            brain = session.spawn(controller, carla.Transform(), attach_to=walker)
            brains.extend([brain] if brain is not None else [])
    world.tick()
    for brain in brains:
        brain.start()
        target = world.get_random_location_from_navigation()
        if target is not None:  # None off the navigation mesh: the walker stands
            brain.go_to_location(target)
        brain.set_max_speed(1.0 + rng.random())


def _wheels(blueprint: Any) -> int:
    """A vehicle blueprint's ``number_of_wheels`` (4 where it does not say)."""
    if not blueprint.has_attribute("number_of_wheels"):
        return 4
    return int(blueprint.get_attribute("number_of_wheels").as_int())
