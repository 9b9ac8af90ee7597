"""``CarlaWorld``: a :class:`~asildrive.world.base.Simulator` over a CARLA 0.9.16 server.

One episode: :meth:`reset` loads the map (``Town02`` by default) in synchronous mode at 50 ms
with the Traffic Manager synchronous and seeded, spawns the ego (``vehicle.lincoln.mkz_2020``,
role ``hero``) where the scenario or the seed says, background vehicles (the map's spawn points,
autopilot) and walkers (AI controllers, ``world.set_pedestrians_seed``) from the seed, the weather
by preset name; every :meth:`step` applies our command as a ``carla.VehicleControl`` and ticks.
The observation is built from the world's actors, the traffic lights and the map's waypoints
into the same neutral types the SUMO world returns; collisions come from CARLA's collision
sensor and from the same box oracle the SUMO world uses. What the SUMO world computes from its
own geometry and CARLA does not expose cheaply stays conservative here: cross traffic is read as
unobservable at a junction without a light (the stack then slows, as rule 75 asks), nothing is
reported occluded, and relations are the lane's.

Not yet run against a server (none can run on the machines this was written on): the names it
uses are checked against the real wheel, the conversions and the map view are tested with the
real classes; the conformance suite runs on it when ``CARLA_HOST`` is set.
"""

from __future__ import annotations

import dataclasses
import random
from pathlib import Path
from typing import Any

from asildrive.defaults import TICK_S
from asildrive.messages import ControlCommand, RoadInfo, RoadType, RouteView, Turn
from asildrive.world import oracles
from asildrive.world.base import Event, EventKind, Observation, WorldError
from asildrive.world.carla import observe
from asildrive.world.carla.client import DEFAULT_HOST, DEFAULT_PORT, SyncSession, connect
from asildrive.world.carla.convert import (
    control_to_carla,
    transform_from_carla,
    transform_to_carla,
    weather_to_carla,
)
from asildrive.world.carla.hazards import CarlaHazard
from asildrive.world.carla.mapview import TOWN_LIMIT_MPS, lane_key, map_view_of
from asildrive.world.carla.route import LOOKAHEAD_M, LaneRoute
from asildrive.world.carla.sensors import CarlaSensors
from asildrive.world.carla.traffic import spawn_traffic
from asildrive.world.scenario import Scenario, weather_schedule

EGO_BLUEPRINT = "vehicle.lincoln.mkz_2020"


class CarlaWorld:
    """The world interface over a CARLA server (see the module docstring)."""

    backend = "carla"

    def __init__(
        self,
        host: str = DEFAULT_HOST,
        port: int = DEFAULT_PORT,
        map_name: str = "Town02",
        ego_blueprint: str = EGO_BLUEPRINT,
        timeout_s: float = 5.0,
        sensors: bool = False,
    ) -> None:
        self.client = connect(host, port, timeout_s)
        self.sensors = CarlaSensors() if sensors else None  # sensor mode: CARLA's own
        self.session = SyncSession(self.client, map_name)
        self.map_name, self.ego_blueprint = map_name, ego_blueprint
        world = self.session.start(0)
        self.carla_map = world.get_map()
        self.map_view = map_view_of(self.carla_map)
        self._heads = {h.lane_id: h.key for h in self.map_view.signal_heads}
        self._xodr = self._save_map()
        self.ego: Any = None
        self.scenario: Scenario | None = None
        self.hazards: list[CarlaHazard] = []
        self._contacts: list[tuple[int, Event]] = []  # (frame, contact) from the sensor's thread
        self._frame = 0

    def _save_map(self) -> Path:
        """The server's OpenDRIVE, cached (a run copies it: replay needs no server)."""
        from asildrive.world.cache import network_cache

        path = network_cache() / f"carla-{self.map_name}.xodr"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(self.carla_map.to_opendrive(), encoding="utf-8")
        return path

    def map_files(self) -> dict[str, str | None]:
        return {"backend": "carla", "map": self.map_name, "xodr": str(self._xodr)}

    def plan_route(self, route: Any) -> Any:
        """``route`` resolved on this map (the roads, line, length, junctions)."""
        from asildrive.world.carla.routegen import junction_graph
        from asildrive.world.carla.routeplan import plan_route

        if getattr(self, "_graph", None) is None:
            self._graph = junction_graph(self.carla_map, self.map_view)
        return plan_route(self.map_view, self._graph, route)

    def hazard_record(self) -> dict[str, Any]:
        records = [h.record() for h in self.hazards]
        if not records:
            return {"kind": "none", "present": False, "first_tick": None, "detail": ""}
        first = min(
            (r for r in records if r["present"]),
            key=lambda r: r["first_tick"] or 0,
            default=records[0],
        )
        return {**first, "hazards": records} if len(records) > 1 else first

    # --- episode ---------------------------------------------------------------------------

    def reset(self, scenario: Scenario, seed: int) -> Observation:
        self.session.destroy_actors()
        self.world = world = self.session.start(seed)
        self.scenario, self.tick, self.time_s = scenario, 0, 0.0
        self.rng = random.Random(seed)
        self.weather = weather_schedule(scenario, random.Random(f"weather-{seed}"))
        world.set_weather(weather_to_carla(self.weather.at(0.0)))
        start = self._start(scenario, random.Random(f"start-{seed}"))
        first = lane_key(start)  # a route scenario's roads begin with its start
        fixed = (first, *(r for r in scenario.route if r != first)) if scenario.route else ()
        self.route = LaneRoute(start, fixed)
        self.ego = self._spawn_ego(start)
        self.hazards = [CarlaHazard(scenario, self)] if scenario.hazard != "none" else []
        for hazard in self.hazards:
            hazard.setup(start)
        self._waiting = list(scenario.route_hazards)  # a route's: armed on reaching their road
        self._junction_m = 100.0
        spawn_traffic(self.session, self.world, self.carla_map, scenario.traffic, self.rng)
        self._attach_sensors()
        self._oracle = oracles.Oracle(self.map_view, scenario.collisions_when_standing)
        self._distance, self._last_speed = 0.0, 0.0
        self._path, self._light = [], None
        return self._observe(world.tick())

    def respawn(self, scenario: Scenario, seed: int) -> Observation:
        return self.reset(scenario, seed)

    def _start(self, scenario: Scenario, rng: random.Random) -> Any:
        """The start waypoint: the scenario's road (our lane key), else a long road by seed."""
        roads = [r for r in self.map_view.roads if r.length_m >= 30.0] or list(self.map_view.roads)
        key = scenario.start_edge or rng.choice(sorted(r.id for r in roads))
        lane_view = self.map_view.lanes_by_id.get(key)
        if lane_view is None:
            raise WorldError(f"no road {key!r} on {self.map_name} (roads are road:section:lane)")
        x, y = lane_view.shape[min(8, len(lane_view.shape) - 1)]
        return self.carla_map.get_waypoint(transform_to_carla(x, y, 0.0).location)

    def _spawn_ego(self, start: Any) -> Any:
        library = self.world.get_blueprint_library()
        blueprint = library.find(self.ego_blueprint)
        if blueprint.has_attribute("role_name"):
            blueprint.set_attribute("role_name", "hero")
        import carla

        for waypoint in [start, *start.next(5.0), *start.next(10.0)]:
            t = waypoint.transform  # 0.5 m above the road, where it is
            spot = carla.Transform(
                carla.Location(x=t.location.x, y=t.location.y, z=t.location.z + 0.5), t.rotation
            )
            ego = self.session.spawn(blueprint, spot)
            if ego is not None:
                return ego
        raise WorldError(f"the ego could not be spawned on {self.map_name} (the spot is taken)")

    def _attach_sensors(self) -> None:
        """CARLA's own collision sensor on the ego: each contact becomes an event."""
        import carla

        library = self.world.get_blueprint_library()
        sensor = self.session.spawn(
            library.find("sensor.other.collision"), carla.Transform(), attach_to=self.ego
        )
        self._contacts = []
        if sensor is not None:
            sensor.listen(self._on_collision)
        invasion = self.session.spawn(
            library.find("sensor.other.lane_invasion"), carla.Transform(), attach_to=self.ego
        )
        if invasion is not None:
            invasion.listen(self._on_invasion)
        if self.sensors is not None:
            self.sensors.attach(self.session, self.world, self.ego)

    def _on_invasion(self, event: Any) -> None:
        """CARLA's lane-invasion sensor: a crossed marking becomes a lane-invasion event."""
        marks = ", ".join(str(m.type) for m in event.crossed_lane_markings)
        tick = self.tick - max(self._frame - event.frame, 0)
        self._contacts.append((event.frame, Event(EventKind.LANE_INVASION, tick, f"carla {marks}")))

    def _on_collision(self, event: Any) -> None:
        other = event.other_actor
        kind = EventKind.COLLISION_STATIC
        if other.type_id.startswith("walker."):
            kind = EventKind.COLLISION_PEDESTRIAN
        elif other.type_id.startswith("vehicle."):
            kind = EventKind.COLLISION_VEHICLE
        # the sensor's thread may report after the tick returned: its frame says which tick
        event_tick = self.tick - max(self._frame - event.frame, 0)
        contact = Event(kind, event_tick, f"carla {other.type_id}", str(other.id))
        self._contacts.append((event.frame, contact))

    # --- one tick --------------------------------------------------------------------------

    def step(self, command: ControlCommand, turn: Turn | None = None) -> Observation:
        if turn is not None:
            self.route.choose(turn)
        self.ego.apply_control(control_to_carla(command))
        self._arm_route_hazards()
        for hazard in self.hazards:
            hazard.tick(self.time_s, self._junction_m)
        self.tick += 1
        self.time_s = self.tick * TICK_S
        if self.scenario is not None and self.scenario.storm is not None:
            self.world.set_weather(weather_to_carla(self.weather.at(self.time_s)))
        return self._observe(self.world.tick())

    def _on_path(self, waypoint: Any, ego: Any) -> Any:
        """Inside a junction the connections overlap, and the map's projection may pick
        another one than the ego drives: there the waypoint of last tick's path nearest the ego
        (within 3 m) is taken."""
        previous = getattr(self, "_path", None)
        if not waypoint.is_junction or not previous:
            return waypoint

        def gap(wp: Any) -> float:
            x, y, _ = transform_from_carla(wp.transform)
            return (x - ego.x) ** 2 + (y - ego.y) ** 2

        nearest = min(previous[:20], key=gap)
        return nearest if gap(nearest) <= 9.0 else waypoint

    def light_ahead(self) -> Any:
        """The traffic-light actor at the end of the ego's lane (the last tick's), or None."""
        return getattr(self, "_light", None)

    def _arm_route_hazards(self) -> None:
        """A route's hazards, each set up when the ego enters its road."""
        here = lane_key(self.carla_map.get_waypoint(self.ego.get_transform().location))
        for entry in [w for w in self._waiting if w[1] == here]:
            kind, _, params = entry
            self._waiting.remove(entry)
            hazard = CarlaHazard(
                dataclasses.replace(self.scenario, hazard=kind, hazard_params=params), self
            )
            hazard.setup(self.carla_map.get_waypoint(self.ego.get_transform().location))
            self.hazards.append(hazard)

    def _observe(self, frame_id: int) -> Observation:
        carla_map, scenario = self.carla_map, self.scenario
        self._frame = frame_id
        ego = observe.ego_state(self.ego, carla_map, self._distance, self._last_speed)
        self._last_speed = ego.speed_mps
        self._distance += ego.speed_mps * TICK_S
        waypoint = self._on_path(carla_map.get_waypoint(self.ego.get_transform().location), ego)
        far = self.route.ahead(waypoint, observe.LIGHT_RANGE_M)  # the light is known that far
        path = self._path = far[: int(LOOKAHEAD_M / self.route.step_m)]
        everyone = self.world.get_actors()  # one round trip a tick: actors and lights
        actors = observe.actors(everyone, self.ego.id, ego, carla_map)
        lane = observe.lane_geometry(ego, waypoint, path)
        self._light, light = observe.light_ahead(self.world, self._heads, far, ego.length_m / 2)
        signalled = self._light is not None
        junction, turns = observe.junction(self.route, path, ego, signalled)
        self._junction_m = junction.distance_m
        events = self._oracle.update(self.tick, ego, actors, lane, light, junction)
        seen = {e.other for e in events if e.other}  # the box oracle's, by the other actor
        seen |= {e.kind for e in events if e.kind is EventKind.LANE_INVASION}
        events += [
            c for f, c in self._contacts if f <= frame_id and (c.other or c.kind) not in seen
        ]
        self._contacts = [(f, c) for f, c in self._contacts if f > frame_id]
        points = tuple(transform_from_carla(p.transform)[:2] for p in path)
        density = min(len(actors) / 25.0, 1.0)
        return Observation(
            tick=self.tick,
            time_s=self.time_s,
            ego=ego,
            actors=actors,
            lane=lane,
            intersection=junction,
            traffic_light=light,
            road=RoadInfo(RoadType.URBAN, TOWN_LIMIT_MPS * 3.6, density, scenario.category),
            weather=self.weather.at(self.time_s),
            weather_trend=self.weather.trend(self.time_s).value,
            cross_traffic_observable=signalled or not junction.approaching,
            occluded_ids=frozenset(),
            faults=tuple(f.fault for f in scenario.faults if f.active(self.time_s)),
            lights=observe.signal_states(everyone),
            path=points[::2],
            events=tuple(events),
            next_turn=turns[0].turn if turns else Turn.LANE_FOLLOW,
            relations={a.id: observe.relation(a, waypoint) for a in actors},
            route=RouteView(turns, points, (ego.x, ego.y, ego.yaw)),
            sensors=None if self.sensors is None else self.sensors.frame(self.tick, frame_id),
        )

    def close(self) -> None:
        self.session.restore()
