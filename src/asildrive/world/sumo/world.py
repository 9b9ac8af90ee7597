"""The embedded world: SUMO traffic (libsumo, in-process) around our own ego vehicle.

Each tick: the Planning agent's turn is applied to the ego's route, our bicycle model integrates
the command, its pose is pushed into SUMO (``moveToXY`` with ``keepRoute=1`` and
``setPreviousSpeed``) so NPCs react to it, SUMO steps, and the ground truth around the ego is
read through context subscriptions (never per-object getters). Collisions, lane offset and the
oracles use our true pose, not SUMO's snapped copy.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import operator
import random
import time
from pathlib import Path
from typing import Any

import numpy as np

from asildrive.defaults import TICK_S
from asildrive.messages import (
    ControlCommand,
    IntersectionInfo,
    JunctionControl,
    JunctionExit,
    LaneGeometry,
    LaneRelation,
    ObjectClass,
    RoadInfo,
    RoadType,
    TrafficLightInfo,
    TrafficLightState,
    Turn,
)
from asildrive.world import oracles
from asildrive.world.base import ActorState, EgoState, Event, Observation, SignalState, WorldError
from asildrive.world.ego import EgoVehicle
from asildrive.world.geometry import Point, point_along, point_from_end, wrap_angle
from asildrive.world.scenario import Scenario
from asildrive.world.sumo import session
from asildrive.world.sumo.egoroute import EgoRoute
from asildrive.world.sumo.hazards import Hazard, make_hazard
from asildrive.world.sumo.mapbuild import map_view
from asildrive.world.sumo.netbuild import town_additionals, town_net, town_polygons
from asildrive.world.sumo.network import RoadNetwork, load_network
from asildrive.world.sumo.traffic import BIKE_TYPE, EGO_TYPE, Traffic, define_types
from asildrive.world.weather import WeatherSchedule, preset, road_friction

EGO_ID = "ego"


@dataclasses.dataclass(frozen=True)
class WorldConfig:
    sensing_radius_m: float = 80.0  # actors reported around the ego (and in the trace)
    approach_distance_m: float = 50.0  # a junction closer than this is "approaching"
    curve_threshold_1pm: float = 0.01  # |curvature| above this is a curve (radius < 100 m)
    curvature_lookahead_m: float = 6.0  # lane curvature is averaged over this much path ahead
    cross_traffic_probe_m: float = 25.0  # probe points this far up the cross roads
    path_preview_m: float = 40.0  # length of the planned path kept in the observation
    light_range_m: float = 150.0  # the governing light is reported from this far
    jam_vehicles: int = 25  # moving vehicles within the sensing radius that make density 1
    camera_fov_half_deg: float = 100.0  # occlusion is judged inside this half angle (front camera
    # plus the side coverage of a production rig); perception reports nothing outside it


_DIMS = {BIKE_TYPE: (1.6, 0.65)}
_SIGNAL = {  # a signal's link state, lower-cased (red-yellow and the rest are not drawn)
    "r": TrafficLightState.RED,
    "y": TrafficLightState.YELLOW,
    "g": TrafficLightState.GREEN,
}
_LIGHT = {
    "r": TrafficLightState.RED,
    "y": TrafficLightState.YELLOW,
    "u": TrafficLightState.YELLOW,
    "g": TrafficLightState.GREEN,
}


class SumoWorld:
    """A :class:`asildrive.world.base.Simulator` over SUMO."""

    def __init__(self, net: Path | None = None, config: WorldConfig | None = None) -> None:
        self.config = config or WorldConfig()
        own = net is None
        self.net_file = town_net() if own else net
        poly = town_polygons() if own else None
        self.poly_file = poly
        self.add_file = town_additionals() if own else None
        if not self.net_file.exists():
            raise WorldError(f"no such SUMO network: {self.net_file}")
        self.network: RoadNetwork = load_network(
            str(self.net_file),
            str(poly) if poly else None,
            str(self.add_file) if self.add_file else None,
        )
        self.map_view = map_view(self.network)
        self.ls: Any = None
        self.hazard: Hazard | None = None

    def map_files(self) -> dict[str, str | None]:
        """The network, polygon and additional files (``meta.json``: the replay's map)."""
        return {
            "net_file": str(self.net_file) if self.net_file else None,
            "poly_file": str(self.poly_file) if self.poly_file else None,
            "add_file": str(self.add_file) if self.add_file else None,
        }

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

    # --- episode ---------------------------------------------------------------------------

    def reset(self, scenario: Scenario, seed: int) -> Observation:
        self.ls = ls = session.load(self.net_file, seed, self.add_file)
        self.rng = random.Random(seed)
        self.scenario = scenario
        self.tick, self.time_s = 0, 0.0
        self.weather = self._weather_schedule(scenario)
        define_types(ls)
        self.hazard = make_hazard(scenario, self)
        start = self.hazard.start_edge() or scenario.start_edge or self._random_start()
        self.route = EgoRoute(self.network, start, fixed_route=scenario.route)
        self.traffic = Traffic(
            self.network,
            self.rng,
            scenario.traffic.vehicles,
            scenario.traffic.cyclists,
            scenario.traffic.pedestrians,
            start,
        )
        self._add_ego(start, scenario.ego_speed_kmh / 3.6)
        self.traffic.populate(ls, scenario.traffic.parked)
        self.hazard.setup()
        ls.simulationStep()
        self._subscribe()
        self._shuffle_signals()
        self._oracle = oracles.Oracle(self.map_view)
        self._ego_lost = False
        self._respawns = 0
        self._sight: dict[tuple[str, str], np.ndarray] = {}  # per episode: parked cars differ
        self._s_index = 0
        self._projection: tuple = (None, None, None)
        return self._observe(())

    def respawn(self, scenario: Scenario, seed: int) -> Observation:
        """A new episode in the running simulation: the ego is removed and added again at a
        spawn drawn from ``seed`` with the scenario's weather, while SUMO's traffic goes on
        (the RL reset: no reload of SUMO). The first call of a process does a full reset."""
        if self.ls is None or not session.is_started():
            return self.reset(scenario, seed)
        ls, tc = self.ls, self.ls.constants
        if EGO_ID in ls.vehicle.getIDList():
            for domain in (tc.CMD_GET_VEHICLE_VARIABLE, tc.CMD_GET_PERSON_VARIABLE):
                ls.vehicle.unsubscribeContext(EGO_ID, domain, self.config.sensing_radius_m)
            ls.vehicle.remove(EGO_ID)
        ls.simulationStep()
        self.rng = random.Random(seed)
        self.scenario = scenario
        self.tick, self.time_s = 0, 0.0
        self.weather = self._weather_schedule(scenario)
        self.hazard = make_hazard(scenario, self)
        for attempt in range(10):  # the spawn may be taken by traffic: draw another
            start = (
                scenario.start_edge if scenario.start_edge and not attempt else (self._free_start())
            )
            self.route = EgoRoute(self.network, start, fixed_route=scenario.route)
            self._respawns += 1
            self._add_ego(
                start, scenario.ego_speed_kmh / 3.6, route_id=f"ego_route_{self._respawns}"
            )
            ls.simulationStep()
            if EGO_ID in ls.vehicle.getIDList():
                break
            ls.vehicle.remove(EGO_ID)  # still waiting for insertion
        self.traffic.avoid_edge = start
        self._subscribe()
        self._oracle = oracles.Oracle(self.map_view)
        self._ego_lost = False
        self._s_index = 0
        self._projection: tuple = (None, None, None)
        return self._observe(())

    def _free_start(self) -> str:
        """A random start edge whose first 20 m hold no vehicle (the ego is inserted there)."""
        candidates = sorted(
            e
            for e in self.network.road_edges
            if self.network.edge_length(e) >= 30.0 and self.network.exits(e)
        )
        occupied = {
            self.ls.vehicle.getRoadID(v)
            for v in self.ls.vehicle.getIDList()
            if self.ls.vehicle.getLanePosition(v) < 25.0
        }
        free = [e for e in candidates if e not in occupied]
        return self.rng.choice(free or candidates)

    def _weather_schedule(self, scenario: Scenario) -> WeatherSchedule:
        name = scenario.weather
        if name == "random":
            from asildrive.world.weather import preset_names

            name = self.rng.choice(preset_names())
        start = preset(name)
        storm = scenario.storm
        if storm is None:
            return WeatherSchedule.constant(start)
        return WeatherSchedule.storm(start, preset(storm.to), storm.start_s, storm.duration_s)

    def _random_start(self) -> str:
        candidates = [
            e
            for e in self.network.road_edges
            if self.network.edge_length(e) >= 30.0 and self.network.exits(e)
        ]
        return self.rng.choice(candidates or list(self.network.road_edges))

    def _add_ego(self, edge: str, speed_mps: float, route_id: str = "ego_route") -> None:
        ls = self.ls
        ls.route.add(route_id, self.route.sumo_route())
        lane = self.network.driving_lane(edge)
        pos = min(8.0, self.network.edge_length(edge) * 0.3)
        # inserted standing (so a close lead passes SUMO's insertion checks); our model has the
        # scenario's speed and SUMO is told it from the first tick on
        ls.vehicle.add(
            EGO_ID,
            route_id,
            typeID=EGO_TYPE,
            departPos=f"{pos:.1f}",
            departSpeed="0",
            departLane=lane.rsplit("_", 1)[1],
        )
        ls.vehicle.setSpeedMode(EGO_ID, 0)
        ls.vehicle.setLaneChangeMode(EGO_ID, 0)
        self.route.changed = False
        x, y, yaw = self._lane_pose(lane, pos)
        self.ego = EgoVehicle.at_front(x, y, yaw, speed_mps)

    def _lane_pose(self, lane: str, along: float) -> tuple[float, float, float]:
        return point_along(self.network.lane_shape(lane), along)

    def _shuffle_signals(self) -> None:
        """Start every light at a seeded point of its cycle (SUMO starts them all at phase 0,
        so short episodes would never see a yellow)."""
        ls = self.ls
        for tl in sorted(ls.trafficlight.getIDList()):
            phases = ls.trafficlight.getAllProgramLogics(tl)[0].phases
            k = self.rng.randrange(len(phases))
            ls.trafficlight.setPhase(tl, k)
            ls.trafficlight.setPhaseDuration(tl, self.rng.uniform(0.5, phases[k].duration))

    def _subscribe(self) -> None:
        ls, tc = self.ls, self.ls.constants
        r = self.config.sensing_radius_m
        ls.vehicle.subscribeContext(
            EGO_ID,
            tc.CMD_GET_VEHICLE_VARIABLE,
            r,
            [tc.VAR_POSITION, tc.VAR_ANGLE, tc.VAR_SPEED, tc.VAR_TYPE, tc.VAR_LANE_ID],
        )
        ls.vehicle.subscribeContext(
            EGO_ID,
            tc.CMD_GET_PERSON_VARIABLE,
            r,
            [tc.VAR_POSITION, tc.VAR_ANGLE, tc.VAR_SPEED, tc.VAR_ROAD_ID],
        )
        for tl in ls.trafficlight.getIDList():
            ls.trafficlight.subscribe(tl, [tc.TL_RED_YELLOW_GREEN_STATE])
        self._stop_lines = [
            (tl, index, x, y)
            for tl in ls.trafficlight.getIDList()
            for index, (x, y) in _stop_lines(ls, tl)
        ]
        self._signals: dict[tuple[str, int, str], SignalState] = {}
        self._signal_groups = _group_stop_lines(self._stop_lines)
        self._crossings_cache: tuple[object, tuple[float, ...]] = (None, ())

    # --- one tick --------------------------------------------------------------------------

    def step(self, command: ControlCommand, turn: Turn | None = None) -> Observation:
        """One tick; ``turn`` is the Planning agent's turn for the junction ahead (None: the
        route's own)."""
        ls = self.ls
        if turn is not None:
            self.route.choose(turn)
        w = self.weather.at(self.time_s)
        self.ego.step(command, TICK_S, road_friction(w))
        self._sync_ego()
        self.hazard.tick()
        ls.simulationStep()
        self._ego_in_sumo()
        self.tick += 1
        self.time_s = self.tick * TICK_S
        self.traffic.replenish(
            ls, ls.simulation.getArrivedNumber(), ls.simulation.getArrivedPersonNumber()
        )
        return self._observe(())

    def _sync_ego(self) -> None:
        ls = self.ls
        if self._ego_lost:  # checked after the last SUMO step; nothing has changed since
            return
        s_index, _ = self._project(hint=self._s_index)
        self._s_index = s_index
        if self.route.update(self.route.path.s_list[s_index]):
            self._s_index, _ = self._project(hint=0, window=10_000)
            self.route.changed = True
        if self.route.changed:
            try:
                ls.vehicle.setRoute(EGO_ID, self.route.sumo_route())
                self.route.changed = False
            except ls.TraCIException:
                pass  # SUMO's ego is still inside the junction: retry next tick
        fx, fy = self.ego.front
        angle = 90.0 - math.degrees(self.ego.yaw)
        try:
            ls.vehicle.moveToXY(EGO_ID, "", -1, fx, fy, angle, keepRoute=1)
            ls.vehicle.setPreviousSpeed(EGO_ID, self.ego.speed_mps)
        except ls.TraCIException:
            pass  # far off its route: our model keeps the truth, the oracles end the episode

    def _project(self, hint: int, window: int = 60) -> tuple[int, float]:
        """The ego's centre on its path: (index, lateral offset). The world asks twice a tick
        for the same pose (to update the route, then to observe); the second answer is reused."""
        path, centre = self.route.path, self.ego.center
        last_path, last_centre, last = self._projection
        if last_path is path and last_centre == centre:
            return last
        result = path.project(*centre, hint=hint, window=window)
        self._projection = (path, centre, result)
        return result

    def _ego_in_sumo(self) -> bool:
        """Whether SUMO still has the ego (it drops a vehicle that it cannot place any more,
        e.g. far off the road); our model keeps driving and the oracles judge it."""
        if not self._ego_lost and EGO_ID not in self.ls.vehicle.getIDList():
            self._ego_lost = True
        return not self._ego_lost

    # --- observation -----------------------------------------------------------------------

    def _observe(self, events: tuple[Event, ...]) -> Observation:
        path = self.route.path
        i, offset = self._project(hint=self._s_index)
        self._s_index = i
        s = path.s_list[i]
        actors = self._actors()
        w = self.weather.at(self.time_s)
        lane = self._lane_geometry(i, offset, s)
        junction = self._junction(s)
        light = self._light()
        ego = self._ego_state()
        events = self._oracle.update(
            self.tick, ego, actors, lane, light, junction, self.route, s, self.network
        )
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
                self.network.lane_speed(self.network.driving_lane(self.route.current)) * 3.6,
                self._density(actors),
                self.scenario.category,
            ),
            weather=w,
            weather_trend=self.weather.trend(self.time_s).value,
            cross_traffic_observable=self._cross_traffic_observable(junction),
            occluded_ids=self._occluded(actors),
            faults=self._faults(),
            lights=self._lights(),
            path=tuple(path.ahead(i, self.config.path_preview_m)),
            events=tuple(events),
            next_turn=self.route.exit.turn if self.route.exit else Turn.LANE_FOLLOW,
            relations=self._relations(actors),
        )
        self.hazard.observe(obs)
        return obs

    def _relations(self, actors: tuple[ActorState, ...]) -> dict[str, LaneRelation]:
        """Ground-truth lane relation of every actor to the ego's path."""
        net, route = self.network, self.route
        own = route.path_lanes()
        node = net.junction_of(route.current)
        edges = [route.current] + ([route.exit.to_edge] if route.exit else [])
        oncoming = {net.driving_lane(o) for o in (net.opposite_edge(e) for e in edges) if o}
        crossing = {net.driving_lane(e) for e in net.incoming_edges(node) if e != route.current}
        return {a.id: _relation(a, own, oncoming, crossing, f":{node}_") for a in actors}

    def _density(self, actors: tuple[ActorState, ...]) -> float:
        """Traffic density in [0, 1]: road vehicles (not parked, not walkers) around the ego."""
        vehicles = sum(1 for a in actors if a.kind is not ObjectClass.PEDESTRIAN and not a.parked)
        return min(vehicles / self.config.jam_vehicles, 1.0)

    def _ego_state(self) -> EgoState:
        e = self.ego
        cx, cy = e.center
        return EgoState(
            cx,
            cy,
            e.yaw,
            e.speed_mps,
            e.accel_mps2,
            e.steer,
            e.params.length_m,
            e.params.width_m,
            self.route.current,
            e.distance_m,
        )

    def _actors(self) -> tuple[ActorState, ...]:
        ls, tc = self.ls, self.ls.constants
        results = {} if self._ego_lost else ls.vehicle.getContextSubscriptionResults(EGO_ID)
        actors = []
        for aid, values in results.items():
            if aid == EGO_ID:
                continue
            actors.append(_actor(aid, values, tc))
        cx, cy = self.ego.center
        r2 = self.config.sensing_radius_m**2
        actors += [p for p in self.traffic.parked if (p.x - cx) ** 2 + (p.y - cy) ** 2 <= r2]
        actors += self.hazard.extra_actors()
        actors.sort(key=_actor_id)
        return tuple(actors)

    def _lane_geometry(self, i: int, offset: float, s: float) -> LaneGeometry:
        path = self.route.path
        heading_error = wrap_angle(self.ego.yaw - path.heading_list[i])
        j = int(min(i + self.config.curvature_lookahead_m, len(path.s) - 1))
        curvature = path.mean_curvature(i, j)
        piece = self.route.piece_at(s)
        width = self.network.lane_width(piece.lane_id) if piece.edge_id else 3.5
        return LaneGeometry(
            offset,
            curvature,
            heading_error,
            width,
            abs(curvature) > self.config.curve_threshold_1pm,
            1.0,
        )

    def _junction(self, s: float) -> IntersectionInfo:
        route = self.route
        in_junction = route.in_junction(s)
        front = self.ego.params.length_m / 2.0  # measured from the front bumper
        distance = 0.0 if in_junction else max(route.distance_to_junction(s) - front, 0.0)
        real = self.network.is_real_junction(route.current)
        approaching = real and not in_junction and distance <= self.config.approach_distance_m
        exits = route.exits() if approaching else ()
        control = route.exit.control if route.exit else JunctionControl.NONE
        crosswalk = self._crosswalk_distance(s)
        return IntersectionInfo(
            at_intersection=in_junction,
            approaching=approaching,
            distance_m=min(distance, 100.0),
            control=control if real else JunctionControl.NONE,
            crosswalk_ahead=crosswalk is not None,
            crosswalk_distance_m=100.0 if crosswalk is None else min(crosswalk, 100.0),
            exits=tuple(JunctionExit(e.turn, e.to_length_m) for e in exits),
        )

    def _crosswalk_distance(self, s: float) -> float | None:
        """Distance along the path to the nearest crosswalk it crosses ahead (within 60 m)."""
        ahead = [c - s for c in self._crossing_s() if 0.0 <= c - s <= 60.0]
        return min(ahead) if ahead else None

    def _crossing_s(self) -> tuple[float, ...]:
        """Arc lengths of the crosswalks on the current path (cached per path)."""
        path = self.route.path
        if self._crossings_cache[0] is path:
            return self._crossings_cache[1]
        found = []
        for crossing in self.network.crossings_at(self.network.junction_of(self.route.current)):
            i, lateral = path.project(*_midpoint(crossing.shape), hint=0, window=10_000)
            if abs(lateral) < 4.0:
                found.append(path.s_list[i])
        self._crossings_cache = (path, tuple(found))
        return self._crossings_cache[1]

    def _light(self) -> TrafficLightInfo:
        if self._ego_lost:
            return TrafficLightInfo()
        upcoming = self.ls.vehicle.getNextTLS(EGO_ID)  # one getter, for the ego only
        if not upcoming:
            return TrafficLightInfo()
        _tl, _link, distance, state = upcoming[0]
        if distance > self.config.light_range_m:
            return TrafficLightInfo()
        return TrafficLightInfo(
            _LIGHT.get(state.lower(), TrafficLightState.UNKNOWN), max(distance, 0.0)
        )

    def _lights(self) -> tuple[SignalState, ...]:
        """Signals within the sensing radius, for the replay (one SignalState per signal and
        state, reused while it holds)."""
        if not self._stop_lines:
            return ()
        tc = self.ls.constants
        cx, cy = self.ego.center
        radius = self.config.sensing_radius_m
        r2 = radius**2
        out = []
        for tl, (mx, my, spread), lines in self._signal_groups:
            if math.hypot(mx - cx, my - cy) > radius + spread:
                continue  # every stop line of this junction is out of range
            state = None  # read once per signal, when one of its lines is in range
            for index, x, y in lines:
                if (x - cx) ** 2 + (y - cy) ** 2 > r2:
                    continue
                if state is None:
                    state = self.ls.trafficlight.getSubscriptionResults(tl).get(
                        tc.TL_RED_YELLOW_GREEN_STATE, ""
                    )
                if index < len(state):
                    key = (tl, index, state[index])
                    signal = self._signals.get(key)
                    if signal is None:
                        state_of = _SIGNAL.get(key[2].lower(), TrafficLightState.UNKNOWN)
                        signal = SignalState(f"{tl}:{index}", x, y, state_of)
                        self._signals[key] = signal
                    out.append(signal)
        return tuple(out)

    def _cross_traffic_observable(self, junction: IntersectionInfo) -> bool:
        """False when buildings or parked cars hide a cross road of the junction ahead.

        Buildings and parked cars do not move during an episode, so the answer depends only on
        where the ego is on its approach: it is computed once per approach (every metre of the
        last 60 m of the lane, the ego's front on the lane centre) and looked up."""
        if not (junction.approaching or junction.at_intersection):
            return True
        node = self.network.junction_of(self.route.current)
        profile = self._sight_profile(node, self.route.current)
        return bool(profile[min(round(junction.distance_m), len(profile) - 1)])

    def _sight_profile(self, node: str, approach: str) -> np.ndarray:
        key = (node, approach)
        if key not in self._sight:
            self._sight[key] = self._compute_sight(node, approach)
        return self._sight[key]

    def _compute_sight(self, node: str, approach: str) -> np.ndarray:
        probes = self._probes(node, approach)
        steps = int(self.config.approach_distance_m) + 11
        if not len(probes):
            return np.ones(steps, dtype=bool)
        shape = self.network.lane_shape(self.network.driving_lane(approach))
        length = self.network.edge_length(approach)
        parked = self.traffic.parked
        seen = []
        for d in range(steps):
            eye = point_along(shape, max(length - d, 0.0))[:2]
            ok = bool(self.network.buildings.visible(eye, probes).all())
            if ok and parked:
                ok = not oracles.shadowed(eye, probes, (), parked).any()
            seen.append(ok)
        return np.array(seen, dtype=bool)

    @functools.cache  # noqa: B019 - one world object lives for the process
    def _probes(self, node: str, approach: str) -> np.ndarray:
        points = [self._probe(e) for e in self.network.incoming_edges(node) if e != approach]
        return np.array([p for p in points if p is not None], dtype=float).reshape(-1, 2)

    def _probe(self, edge: str) -> Point | None:
        shape = self.network.lane_shape(self.network.driving_lane(edge))
        length = self.network.edge_length(edge)
        if length < 5.0:
            return None
        x, y, _ = point_from_end(shape, min(self.config.cross_traffic_probe_m, length - 1.0))
        return x, y

    def _occluded(self, actors: tuple[ActorState, ...]) -> frozenset[str]:
        """Actors in the camera's field of view whose centre is out of sight: behind a building
        or a standing vehicle (actors outside the field of view are not judged)."""
        eye = ex, ey = self.ego.front
        c, s = math.cos(self.ego.yaw), math.sin(self.ego.yaw)
        limit = math.cos(math.radians(self.config.camera_fov_half_deg))
        judged = []
        for a in actors:
            dx, dy = a.x - ex, a.y - ey
            d = math.hypot(dx, dy)
            if d > 1e-6 and c * dx + s * dy >= limit * d:
                judged.append(a)
        if not judged:
            return frozenset()
        clear = self.network.buildings.sight_clear(eye, [(a.x, a.y) for a in judged])
        blockers = [
            a for a in actors if a.kind is ObjectClass.VEHICLE and (a.parked or a.speed_mps < 0.5)
        ]
        return frozenset(
            a.id
            for a, ok in zip(judged, clear, strict=True)
            if not ok or oracles.body_hides(eye, a.x, a.y, a.id, blockers)
        )

    def _faults(self) -> tuple:
        return tuple(f.fault for f in self.scenario.faults if f.active(self.time_s))

    def close(self) -> None:
        session.close()


def _relation(
    a: ActorState, own: frozenset[str], oncoming: set[str], crossing: set[str], junction_prefix: str
) -> LaneRelation:
    if a.parked:
        return LaneRelation.RIGHT_LANE
    lane = a.lane_id
    if a.kind is ObjectClass.PEDESTRIAN:
        if lane.startswith(":") and "_c" in lane:
            return LaneRelation.CROSSING
        return LaneRelation.SIDEWALK if lane else LaneRelation.UNKNOWN
    if lane in own:
        return LaneRelation.EGO_LANE
    if lane in oncoming:
        return LaneRelation.ONCOMING
    if lane in crossing or lane.startswith(junction_prefix):
        return LaneRelation.CROSSING
    return LaneRelation.UNKNOWN


_actor_id = operator.attrgetter("id")


def _actor(aid: str, values: dict, tc: Any) -> ActorState:
    x, y = values[tc.VAR_POSITION]
    yaw = math.radians(90.0 - values[tc.VAR_ANGLE])
    speed = float(values[tc.VAR_SPEED])
    if tc.VAR_TYPE in values:
        vtype = values[tc.VAR_TYPE]
        kind = ObjectClass.CYCLIST if vtype == BIKE_TYPE else ObjectClass.VEHICLE
        length, width = _DIMS.get(vtype, (5.0, 1.8))
        cx, cy = x - length / 2.0 * math.cos(yaw), y - length / 2.0 * math.sin(yaw)
        return ActorState(aid, kind, cx, cy, yaw, speed, length, width, values[tc.VAR_LANE_ID])
    return ActorState(
        aid, ObjectClass.PEDESTRIAN, x, y, yaw, speed, 0.5, 0.5, values.get(tc.VAR_ROAD_ID, "")
    )


def _stop_lines(ls: Any, tl: str) -> list[tuple[int, Point]]:
    lines = []
    for index, links in enumerate(ls.trafficlight.getControlledLinks(tl)):
        if links:
            shape = ls.lane.getShape(links[0][0])
            lines.append((index, (float(shape[-1][0]), float(shape[-1][1]))))
    return lines


def _group_stop_lines(
    stop_lines: list[tuple[str, int, float, float]],
) -> list[tuple[str, tuple[float, float, float], list[tuple[int, float, float]]]]:
    """Stop lines per signal, in their order, with the group's centre and spread (the farthest
    line from it), so a whole junction out of range is skipped with one distance."""
    groups: dict[str, list[tuple[int, float, float]]] = {}
    for tl, index, x, y in stop_lines:
        groups.setdefault(tl, []).append((index, x, y))
    out = []
    for tl, lines in groups.items():
        mx = sum(x for _, x, _ in lines) / len(lines)
        my = sum(y for _, _, y in lines) / len(lines)
        spread = max(math.hypot(x - mx, y - my) for _, x, y in lines)
        out.append((tl, (mx, my, spread + 1e-6), lines))
    return out


def _midpoint(shape: tuple[Point, ...]) -> Point:
    (x1, y1), (x2, y2) = shape[0], shape[-1]
    return (x1 + x2) / 2.0, (y1 + y2) / 2.0
