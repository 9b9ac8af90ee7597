"""The embedded world: SUMO traffic (libsumo, in-process) around our own ego vehicle.

Each tick: the Planning agent's turn is applied to the ego's route, our bicycle model integrates
the command, its pose is pushed into SUMO so NPCs react to it, SUMO steps, and the ground truth
around the ego is read through context subscriptions (never per-object getters). Collisions,
lane offset and the oracles use our true pose, not SUMO's snapped copy.

:class:`SumoWorld` composes the parts: spawning (:mod:`.spawn`, :mod:`.traffic`), syncing
(:mod:`.sync`), observing (:mod:`.observe`), sight lines (:mod:`.sight`) and the scenario's
hazard (:mod:`.hazards`, through the narrow :class:`HazardSide`).
"""

from __future__ import annotations

import dataclasses
import random
import time
from pathlib import Path
from typing import Any

from asildrive.defaults import TICK_S
from asildrive.messages import ControlCommand, RoadInfo, RoadType, RouteTurn, RouteView, Turn
from asildrive.world import oracles
from asildrive.world.base import EgoState, Event, Observation, WorldError
from asildrive.world.ego import EgoVehicle
from asildrive.world.geometry import Point
from asildrive.world.route import Route, RoutePlan
from asildrive.world.scenario import HAZARDS, ResolvedScenario, Scenario, weather_schedule
from asildrive.world.sumo import session, spawn
from asildrive.world.sumo.egoroute import EgoRoute
from asildrive.world.sumo.giveway import GiveWay, Gone
from asildrive.world.sumo.hazards import Hazard, make_hazard
from asildrive.world.sumo.jams import clear_jams
from asildrive.world.sumo.mapbuild import map_view
from asildrive.world.sumo.netbuild import (
    polygons_beside,
    town_additionals,
    town_net,
    town_polygons,
)
from asildrive.world.sumo.network import RoadNetwork, load_network
from asildrive.world.sumo.observe import Observer
from asildrive.world.sumo.resolve import resolve
from asildrive.world.sumo.routeplan import plan_route
from asildrive.world.sumo.sight import SightLines
from asildrive.world.sumo.spawn import EGO_ID
from asildrive.world.sumo.sync import EgoTrack
from asildrive.world.sumo.traffic import Traffic, define_types
from asildrive.world.weather import road_friction


@dataclasses.dataclass(frozen=True)
class WorldConfig:
    sensing_radius_m: float = 80.0  # actors reported around the ego (and in the trace)
    approach_distance_m: float = 50.0  # a junction closer than this is "approaching"
    curve_threshold_1pm: float = 0.01  # |curvature| above this is a curve (radius < 100 m)
    curvature_lookahead_m: float = 6.0  # lane curvature is averaged over this much path ahead
    cross_traffic_probe_m: float = 25.0  # probe points this far up the cross roads
    path_preview_m: float = 40.0  # length of the planned path kept in the observation (trace)
    route_preview_m: float = 60.0  # length of the route path a driver gets (RouteView)
    light_range_m: float = 150.0  # the governing light is reported from this far
    jam_vehicles: int = 25  # moving vehicles within the sensing radius that make density 1
    camera_fov_half_deg: float = 100.0  # occlusion is judged inside this half angle (front camera
    # plus the side coverage of a production rig); perception reports nothing outside it
    give_way: bool = True  # background drivers and walkers brake for the ego's true box
    # (world.sumo.giveway: as CARLA's Traffic Manager does); False: SUMO's own model only


class SumoWorld:
    """A :class:`asildrive.world.base.Simulator` over SUMO."""

    def __init__(self, net: Path | None = None, config: WorldConfig | None = None) -> None:
        self.config = c = config or WorldConfig()
        own = net is None
        self.net_file = town_net() if own else net
        beside = None if own else polygons_beside(net)  # an OSM import's buildings
        self.poly_file = town_polygons() if own else (beside if beside.is_file() else None)
        self.add_file = town_additionals() if own else None
        if not self.net_file.exists():
            raise WorldError(f"no such SUMO network: {self.net_file}")
        self.network: RoadNetwork = load_network(
            str(self.net_file),
            str(self.poly_file) if self.poly_file else None,
            str(self.add_file) if self.add_file else None,
        )
        self.map_view = map_view(self.network)
        self.observer = Observer(self.network, c)
        self.sight = SightLines(
            self.network, c.cross_traffic_probe_m, c.approach_distance_m, c.camera_fov_half_deg
        )
        self.ls: Any = None
        self.hazard: Hazard | None = None
        self.track: EgoTrack | None = None
        self._respawns = 0
        self.give_way = GiveWay()
        self._actors: tuple = ()  # the last observation's actors (the give-way reads them)

    # --- what the stack reads besides observations ----------------------------------------

    def map_files(self) -> dict[str, str | None]:
        """The network, polygon and additional files (``meta.json``: the replay's map)."""
        files = {"net_file": self.net_file, "poly_file": self.poly_file, "add_file": self.add_file}
        return {k: str(v) if v else None for k, v in files.items()}

    def plan_route(self, route: Route) -> RoutePlan:
        """``route`` resolved on this network (the roads, line, length, junctions)."""
        return plan_route(self.network, route)

    def resolve(self, scenario: Scenario, seed: int) -> ResolvedScenario:
        """``scenario`` as ``seed`` resolves it here (the start its template draws, its
        weather, where its actors stand): one reset, read back."""
        self.reset(scenario, seed)
        return resolve(self, scenario)

    def locate(self, x: float, y: float, heading: float) -> tuple[str, float]:
        """The road whose driving lane passes nearest a pose, and the arc length there."""
        return self.network.locate(x, y, heading)

    def ego_start_s(self, edge: str) -> float:
        """Where the ego's front bumper starts on ``edge`` (m along its driving lane)."""
        return spawn.ego_start_s(self.network, edge)

    def hazard_starts(self, kind: str) -> tuple[str, ...]:
        """Every road a hazard of ``kind`` may start the ego on (empty: it has no rule)."""
        probe = Scenario("probe", hazard=kind, hazard_params=dict(HAZARDS.get(kind, {})))
        hazard = make_hazard(probe, HazardSide(self))
        return hazard.start_candidates()

    def hazard_record(self) -> dict[str, Any]:
        return self.hazard.record() if self.hazard is not None else {"kind": "none"}

    def bare_steps_per_s(self, steps: int) -> float:
        """SUMO alone: simulation steps per second from the current state (``bench sim``'s
        reference), nothing read or synced."""
        ls = self.ls
        t0 = time.perf_counter()
        for _ in range(steps):
            ls.simulationStep()
        return steps / (time.perf_counter() - t0)

    @property
    def ego(self) -> EgoVehicle:
        return self.track.ego

    @ego.setter
    def ego(self, ego: EgoVehicle) -> None:  # tests place the ego
        self.track.ego = ego

    @property
    def route(self) -> EgoRoute:
        return self.track.route

    # --- episode ---------------------------------------------------------------------------

    def _start(self, scenario: Scenario, seed: int) -> None:
        self.rng = random.Random(seed)
        self.scenario = scenario
        self.tick, self.time_s = 0, 0.0
        # "random" weather from its own stream: a given preset draws the same traffic
        self.weather = weather_schedule(scenario, random.Random(f"weather-{seed}"))

    def reset(self, scenario: Scenario, seed: int) -> Observation:
        self.ls = ls = session.load(self.net_file, seed, self.add_file)
        self._start(scenario, seed)
        define_types(ls)
        self.hazard = make_hazard(scenario, HazardSide(self))
        net = self.network
        start = self._start_edge(scenario, seed)
        route = EgoRoute(net, start, fixed_route=scenario.route)
        t = scenario.traffic
        self.traffic = Traffic(net, self.rng, t.vehicles, t.cyclists, t.pedestrians, start)
        ego = spawn.add_ego(ls, net, route, scenario.ego_speed_kmh / 3.6)
        self.track = EgoTrack(ls, route, ego)
        self.traffic.populate(ls, t.parked)
        self.hazard.setup()
        ls.simulationStep()
        self.observer.subscribe(ls)
        spawn.shuffle_signals(ls, self.rng)
        self._oracle = oracles.Oracle(self.map_view, scenario.collisions_when_standing)
        self._respawns = 0
        self.sight.new_episode()  # parked cars differ
        self.give_way.reset()
        return self._observe(())

    def _start_edge(self, scenario: Scenario, seed: int) -> str:
        """The scenario's start, else its hazard's, else one drawn: from a stream of its own,
        so that the same seed gives the same traffic whether the start is given or drawn (an
        exported scenario names the start its template drew)."""
        if scenario.start_edge:
            return scenario.start_edge
        rng = random.Random(f"start-{seed}")
        return self.hazard.start_edge(rng) or spawn.random_start(self.network, rng)

    def respawn(self, scenario: Scenario, seed: int) -> Observation:
        """A new episode in the running simulation: the ego is removed and added again at a
        spawn drawn from ``seed`` with the scenario's weather, while SUMO's traffic goes on
        (the RL reset: no reload of SUMO). The first call of a process does a full reset."""
        if self.ls is None or not session.is_started():
            return self.reset(scenario, seed)
        ls, net = self.ls, self.network
        self.give_way.release_all(ls)
        self._actors = ()
        spawn.remove_ego(ls, self.config.sensing_radius_m)
        ls.simulationStep()
        self._start(scenario, seed)
        self.hazard = make_hazard(scenario, HazardSide(self))
        for attempt in range(10):  # the spawn may be taken by traffic: draw another
            fixed = scenario.start_edge and not attempt
            start = scenario.start_edge if fixed else spawn.free_start(net, ls, self.rng)
            route = EgoRoute(net, start, fixed_route=scenario.route)
            self._respawns += 1
            route_id = f"ego_route_{self._respawns}"
            ego = spawn.add_ego(ls, net, route, scenario.ego_speed_kmh / 3.6, route_id)
            ls.simulationStep()
            if EGO_ID in ls.vehicle.getIDList():
                break
            ls.vehicle.remove(EGO_ID)  # still waiting for insertion
        self.track = EgoTrack(ls, route, ego)
        self.traffic.avoid_edge = start
        self.observer.subscribe(ls)
        self._oracle = oracles.Oracle(self.map_view)
        return self._observe(())

    # --- one tick --------------------------------------------------------------------------

    def step(self, command: ControlCommand, turn: Turn | None = None) -> Observation:
        """One tick; ``turn`` is the Planning agent's turn for the junction ahead (None: the
        route's own)."""
        ls, track = self.ls, self.track
        if turn is not None:
            track.route.choose(turn)
        w = self.weather.at(self.time_s)
        track.ego.step(command, TICK_S, road_friction(w))
        track.sync()
        self.hazard.tick()
        gone = Gone(0, 0)
        if self.config.give_way:
            gone = self.give_way.apply(ls, track.ego, self._actors)
        ls.simulationStep()
        track.check_in_sumo()
        self.tick += 1
        self.time_s = self.tick * TICK_S
        sensed = self.observer.sensed(track)  # the results keep a removed vehicle this tick
        clear_jams(ls, sensed)  # SUMO counts these as arrived this step
        self.traffic.replenish(
            ls,
            ls.simulation.getArrivedNumber() + gone.vehicles,  # the jams' removals after the
            # step are in it already, the give-way's before it are not
            ls.simulation.getArrivedPersonNumber() + gone.walkers,
        )
        return self._observe((), sensed)

    def _observe(
        self, events: tuple[Event, ...], sensed: dict[str, dict[int, Any]] | None = None
    ) -> Observation:
        track, observer, net = self.track, self.observer, self.network
        route = track.route
        path = route.path
        i, offset = track.project(hint=track.s_index)
        track.s_index = i
        s = path.s_list[i]
        sensed = observer.sensed(track) if sensed is None else sensed
        actors = observer.actors(track, self.traffic.parked, self.hazard.extra_actors(), sensed)
        self._actors = actors
        w = self.weather.at(self.time_s)
        lane = observer.lane_geometry(track, i, offset, s)
        junction = observer.junction(track, s)
        light = observer.light(track)
        ego = observer.ego_state(track)
        events = self._oracle.update(self.tick, ego, actors, lane, light, junction)
        obs = Observation(
            tick=self.tick,
            time_s=self.time_s,
            ego=ego,
            actors=actors,
            lane=lane,
            intersection=junction,
            traffic_light=light,
            road=RoadInfo(
                RoadType.URBAN,
                net.lane_speed(net.driving_lane(route.current)) * 3.6,
                observer.density(actors),
                self.scenario.category,
            ),
            weather=w,
            weather_trend=self.weather.trend(self.time_s).value,
            cross_traffic_observable=self.sight.cross_traffic_observable(
                junction, route.current, self.traffic.parked
            ),
            occluded_ids=self.sight.occluded(actors, track.ego),
            faults=tuple(f.fault for f in self.scenario.faults if f.active(self.time_s))
            + self.hazard.faults(self.time_s),
            lights=observer.lights(track),
            path=tuple(path.ahead(i, self.config.path_preview_m)),
            events=tuple(events),
            next_turn=route.exit.turn if route.exit else Turn.LANE_FOLLOW,
            relations=observer.relations(route, actors),
            route=self._route_view(i, s, ego),
        )
        self.hazard.observe(obs)
        return obs

    def _route_view(self, index: int, s: float, ego: EgoState) -> RouteView:
        """The junction turns ahead (a fixed route's next ones; the roaming route knows one),
        the route path ahead and the ego's pose."""
        route = self.route
        turns = tuple(RouteTurn(turn, d) for turn, d in route.turns_ahead(s))
        path = tuple(route.path.ahead(index, self.config.route_preview_m))
        return RouteView(turns, path, (ego.x, ego.y, ego.yaw))

    def close(self) -> None:
        session.close()


class HazardSide:
    """What a scenario hazard may use of the world (:class:`.hazards.HazardSite`): the clock,
    the ego's pose and route, the network and SUMO's handle."""

    def __init__(self, world: SumoWorld) -> None:
        self._world = world
        self.network = world.network

    @property
    def ls(self) -> Any:
        return self._world.ls

    @property
    def tick(self) -> int:
        return self._world.tick

    @property
    def time_s(self) -> float:
        return self._world.time_s

    @property
    def route(self) -> EgoRoute:
        return self._world.track.route

    @property
    def route_s(self) -> float:
        """The ego's arc length on its route's path."""
        return self._world.track.s

    def ego_pose(self) -> tuple[float, float, float]:
        """The ego's centre and heading: x, y, yaw."""
        ego = self._world.track.ego
        cx, cy = ego.center
        return cx, cy, ego.yaw

    def follow(self, edges: list[str]) -> None:
        """Fix the ego's route to ``edges`` (from its current edge), in SUMO too."""
        track = self._world.track
        track.route = EgoRoute(self.network, track.route.current, fixed_route=tuple(edges))
        self.ls.vehicle.setRoute(EGO_ID, track.route.sumo_route())

    def cross_probe(self, edge: str) -> Point | None:
        """The sight lines' probe point up ``edge`` (None for an edge under 5 m)."""
        return self._world.sight.probe(edge)
