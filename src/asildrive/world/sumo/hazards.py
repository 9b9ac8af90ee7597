"""Scenario hazards: each template makes its hazard happen around the ego and records it.

Hazards are placed relative to the ego's route (never by hard-coded map ids), so the templates
run on any network with the features they need (a crossing, a traffic light, a long edge).
``record()`` gives the summary's ``hazard``: kind, whether it was present, its first tick.
A hazard sees the world only through a :class:`HazardSite`, which the world passes in.
"""

from __future__ import annotations

import dataclasses
import math
import random
from typing import Any, Protocol

from asildrive.defaults import TICK_S
from asildrive.messages import ObjectClass, Turn
from asildrive.world.base import ActorState, Observation
from asildrive.world.geometry import Point, point_along
from asildrive.world.scenario import Scenario
from asildrive.world.sumo.egoroute import EgoRoute
from asildrive.world.sumo.network import RoadNetwork
from asildrive.world.sumo.traffic import BIKE_TYPE, CAR_TYPE

WALK_SPEED_MPS = 1.0  # [m/s] an unhurried walker, so the crossing lasts ~9 s


class HazardSite(Protocol):
    """What a hazard may use of the world (the world's ``HazardSide``)."""

    network: RoadNetwork

    @property
    def ls(self) -> Any:
        """SUMO's handle (libsumo): a hazard adds and steers its own actors there."""
        ...

    @property
    def tick(self) -> int: ...

    @property
    def time_s(self) -> float: ...

    @property
    def route(self) -> EgoRoute:
        """The ego's route (current edge, the exit ahead, the distance to the junction)."""
        ...

    @property
    def route_s(self) -> float:
        """The ego's arc length on its route's path."""
        ...

    def ego_pose(self) -> tuple[float, float, float]:
        """The ego's centre and heading: x, y, yaw."""
        ...

    def follow(self, edges: list[str]) -> None:
        """Fix the ego's route to ``edges``, from its current edge."""
        ...

    def cross_probe(self, edge: str) -> Point | None:
        """The sight lines' cross-traffic probe point up ``edge``."""
        ...


class Hazard:
    """No hazard: a plain drive. Subclasses override what they need."""

    kind = "none"

    def __init__(self, scenario: Scenario, site: HazardSite) -> None:
        self.scenario, self.site = scenario, site
        self.params = dict(scenario.hazard_params)
        self.first_tick: int | None = None
        self.detail = ""
        self.armed_s = 0.0  # when it was set up (a route's hazard: when the ego reached its road)
        self.on_route = False

    def start_edge(self, rng: random.Random) -> str | None:
        """Where the ego starts for this hazard, drawn from ``rng`` (None: anywhere)."""
        candidates = self.start_candidates()
        return rng.choice(sorted(candidates)) if candidates else None

    def start_candidates(self) -> tuple[str, ...]:
        """The roads this hazard may start the ego on (empty: anywhere)."""
        return ()

    def setup(self) -> None: ...

    def tick(self) -> None: ...

    def observe(self, obs: Observation) -> None:
        """Record the hazard from the tick's observation (first tick it is present)."""

    def extra_actors(self) -> list[ActorState]:
        return []

    def faults(self, time_s: float) -> tuple[Any, ...]:
        """Sensor faults this hazard injects now (beyond the scenario's own fault windows)."""
        return ()

    def mark(self, detail: str) -> None:
        if self.first_tick is None:
            self.first_tick, self.detail = self.site.tick, detail

    def record(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "present": self.first_tick is not None,
            "first_tick": self.first_tick,
            "detail": self.detail,
        }

    # helpers
    def long_edges(self, min_length: float) -> list[str]:
        net = self.site.network
        edges = [e for e in net.road_edges if net.edge_length(e) >= min_length and net.exits(e)]
        return edges or list(net.road_edges)

    def ahead_of_ego(self, actors: tuple[ActorState, ...], aid: str) -> float | None:
        cx, cy, yaw = self.site.ego_pose()
        for a in actors:
            if a.id == aid:
                dx, dy = a.x - cx, a.y - cy
                if dx * math.cos(yaw) + dy * math.sin(yaw) > 0:
                    return math.hypot(dx, dy)
        return None


class _Lead(Hazard):
    """A vehicle ahead on the ego's own route (the ego's route is fixed to follow it)."""

    gap_key = "gap_m"
    vtype = CAR_TYPE
    lead_id = "hazard_lead"

    def start_candidates(self) -> tuple[str, ...]:
        """A long edge, preferably not ending at a light (a red would stop the lead)."""
        net = self.site.network
        edges = self.long_edges(self.params[self.gap_key] + 30.0)
        free = [e for e in edges if not any(x.tls_id for x in net.exits(e))]
        return tuple(free or edges)

    def setup(self) -> None:
        site = self.site
        ls, edge = site.ls, site.route.current
        if site.route.fixed:  # a route: the lead drives the rest of it
            far = [edge, *site.route.fixed]
        else:
            far = self._far_route(edge)
            site.follow(far)
        ls.route.add(f"{self.lead_id}_route", far)
        length = 1.6 if self.vtype == BIKE_TYPE else 5.0  # SUMO positions are front bumpers
        pos = min(8.0, site.network.edge_length(edge) * 0.3) + self.params[self.gap_key] + length
        ls.vehicle.add(
            self.lead_id,
            f"{self.lead_id}_route",
            typeID=self.vtype,
            departPos=f"{pos:.1f}",
            departSpeed=f"{self._speed():.2f}",
            departLane="best",
        )
        ls.vehicle.setMaxSpeed(self.lead_id, self._speed())  # it keeps the ego's pace

    def _speed(self) -> float:
        return max(self.scenario.ego_speed_kmh / 3.6, 5.0)

    def _far_route(self, edge: str) -> list[str]:
        net, route = self.site.network, [edge]
        while len(route) < 8:
            exits = net.exits(route[-1])
            straight = [e for e in exits if e.turn is Turn.STRAIGHT] or list(exits)
            if not straight:
                break
            route.append(straight[0].to_edge)
        return route


class LeadBrake(_Lead):
    """Lead vehicle brakes hard (>= 6 m/s^2) at the first tick after ``at_s`` that it drives
    at least ``MOVING_MPS`` (not while it waits at a light)."""

    kind = "lead_brake"
    MOVING_MPS = 4.0

    def tick(self) -> None:
        ls, t = self.site.ls, self.site.time_s
        if self.lead_id not in ls.vehicle.getIDList():
            return
        release = getattr(self, "_release_s", None)
        if release is None and t >= self.armed_s + self.params["at_s"]:
            v = ls.vehicle.getSpeed(self.lead_id)
            if v >= self.MOVING_MPS:
                self._release_s = t + v / self.params["decel_mps2"] + 2.0
                ls.vehicle.setSpeedMode(self.lead_id, 0)
                ls.vehicle.slowDown(self.lead_id, 0.0, v / self.params["decel_mps2"])
        elif release is not None and t >= release and not getattr(self, "_released", False):
            self._released = True
            ls.vehicle.setSpeedMode(self.lead_id, 31)  # back to SUMO's safe driving
            ls.vehicle.setSpeed(self.lead_id, -1.0)

    def observe(self, obs: Observation) -> None:
        lead = next((a for a in obs.actors if a.id == self.lead_id), None)
        if lead is None:
            return
        previous = getattr(self, "_v_prev", None)
        self._v_prev = lead.speed_mps
        if previous is not None:
            decel = (previous - lead.speed_mps) / TICK_S
            if decel >= 6.0:
                self.mark(f"lead braking at {decel:.1f} m/s^2")


class CloseLead(_Lead):
    """A lead close ahead at the ego's speed (following distance, e.g. before a storm)."""

    kind = "close_lead"

    def observe(self, obs: Observation) -> None:
        gap = self.ahead_of_ego(obs.actors, self.lead_id)
        if gap is not None and gap < 20.0:
            self.mark(f"lead {gap:.1f} m ahead")


class CyclistAhead(_Lead):
    kind = "cyclist_ahead"
    vtype = BIKE_TYPE
    lead_id = "hazard_cyclist"

    def _speed(self) -> float:
        return self.params["speed_mps"]

    def observe(self, obs: Observation) -> None:
        gap = self.ahead_of_ego(obs.actors, self.lead_id)
        if gap is not None and gap < 40.0:
            self.mark(f"cyclist {gap:.1f} m ahead")


class RedLight(Hazard):
    """The light of the ego's link turns red as it approaches and stays red 20 s."""

    kind = "red_light"

    def start_candidates(self) -> tuple[str, ...]:
        net = self.site.network
        edges = [e for e in self.long_edges(40.0) if any(x.tls_id for x in net.exits(e))]
        return tuple(edges)

    def tick(self) -> None:
        route = self.site.route
        ex = route.exit
        if ex is None or not ex.tls_id or getattr(self, "_forced", False):
            return
        if route.distance_to_junction(self.site.route_s) <= self.params["trigger_m"]:
            self._force_red(ex.tls_id, ex.link_index)

    def _force_red(self, tls: str, link: int) -> None:
        ls = self.site.ls
        logic = ls.trafficlight.getAllProgramLogics(tls)[0]
        for index, phase in enumerate(logic.phases):
            if link < len(phase.state) and phase.state[link] in "rR":
                ls.trafficlight.setPhase(tls, index)
                ls.trafficlight.setPhaseDuration(tls, 20.0)
                self._forced = True
                return

    def observe(self, obs: Observation) -> None:
        from asildrive.messages import TrafficLightState

        light = obs.traffic_light
        if light.state is TrafficLightState.RED and light.distance_m <= 40.0:
            self.mark(f"red light {light.distance_m:.1f} m ahead")


class PedestrianCrossing(Hazard):
    """A pedestrian steps onto the crosswalk at the end of the ego's edge as it approaches."""

    kind = "pedestrian_crossing"
    pid = "hazard_pedestrian"

    def start_candidates(self) -> tuple[str, ...]:
        net = self.site.network
        edges = [
            e
            for e in self.long_edges(45.0)
            if self._crossing_over(e) is not None and not any(x.tls_id for x in net.exits(e))
        ]
        return tuple(edges)

    def _crossing_over(self, edge: str) -> Any:
        net = self.site.network
        return next(
            (c for c in net.crossings_at(net.junction_of(edge)) if edge in c.crossed_edges), None
        )

    def setup(self) -> None:
        self.crossing = self._crossing_over(self.site.route.current)
        self.walk_s: float | None = None

    def tick(self) -> None:
        if self.crossing is None:
            return
        distance = self.site.route.distance_to_junction(self.site.route_s)
        if self.walk_s is None and distance <= self.params["trigger_m"]:
            self.walk_s = 0.0
        if self.walk_s is not None:
            self.walk_s += WALK_SPEED_MPS * TICK_S

    def extra_actors(self) -> list[ActorState]:
        if self.crossing is None or self.walk_s is None:
            return []
        (x1, y1), (x2, y2) = self.crossing.shape[0], self.crossing.shape[-1]
        length = math.hypot(x2 - x1, y2 - y1)
        t = min(self.walk_s / length, 1.0) if length > 0 else 1.0
        yaw = math.atan2(y2 - y1, x2 - x1)
        if t >= 1.0:
            return []
        return [
            ActorState(
                self.pid,
                ObjectClass.PEDESTRIAN,
                x1 + t * (x2 - x1),
                y1 + t * (y2 - y1),
                yaw,
                WALK_SPEED_MPS,
                0.5,
                0.5,
                self.crossing.id,
                scripted=True,
            )
        ]

    def observe(self, obs: Observation) -> None:
        ped = next((a for a in obs.actors if a.id == self.pid), None)
        if ped is not None:
            cx, cy, _ = self.site.ego_pose()
            d = math.hypot(ped.x - cx, ped.y - cy)
            if d <= 30.0:
                self.mark(f"pedestrian on the crosswalk {d:.1f} m away")


class OccludedJunction(Hazard):
    """A junction whose cross traffic is hidden by buildings until the ego is close."""

    kind = "occluded_junction"

    def start_candidates(self) -> tuple[str, ...]:
        net = self.site.network
        edges = [
            e
            for e in self.long_edges(45.0)
            if net.is_real_junction(e)
            and not any(x.tls_id for x in net.exits(e))
            and self._occluded_from(e)
        ]
        return tuple(edges)

    def _occluded_from(self, edge: str) -> bool:
        net = self.site.network
        shape = net.lane_shape(net.driving_lane(edge))
        length = net.edge_length(edge)
        eye = point_along(shape, max(length - 25.0, 0.0))[:2]
        node = net.junction_of(edge)
        for other in net.incoming_edges(node):
            probe = self.site.cross_probe(other) if other != edge else None
            if probe is not None and net.buildings.blocks(eye, probe):
                return True
        return False

    def observe(self, obs: Observation) -> None:
        junction = obs.intersection
        if junction.approaching and not obs.cross_traffic_observable:
            self.mark(f"cross traffic hidden {junction.distance_m:.1f} m before the junction")


class BlockedLane(Hazard):
    """Debris or roadworks barriers in the ego's lane ahead: the ego must stop short of them."""

    kind = "blocked_lane"
    obstacle_id = "hazard_obstacle"

    def start_candidates(self) -> tuple[str, ...]:
        return tuple(self.long_edges(self.params["gap_m"] + 20.0))

    def setup(self) -> None:
        net, edge = self.site.network, self.site.route.current
        lane = net.driving_lane(edge)
        along = min(8.0, net.edge_length(edge) * 0.3)
        x, y, yaw = point_along(net.lane_shape(lane), along + self.params["gap_m"])
        self.obstacle = ActorState(
            self.obstacle_id, ObjectClass.STATIC, x, y, yaw, 0.0, 1.5, 2.4, lane, scripted=True
        )

    def extra_actors(self) -> list[ActorState]:
        cleared = self.site.time_s >= self.armed_s + self.params.get("duration_s", 1e4)
        return [] if cleared else [self.obstacle]

    def observe(self, obs: Observation) -> None:
        gap = self.ahead_of_ego(obs.actors, self.obstacle_id)
        if gap is not None and gap < 40.0:
            self.mark(f"obstacle {gap:.1f} m ahead in the lane")


class SensorFault(_Lead):
    """Sensor faults (the scenario's fault windows) while following a lead ``lead_gap_m`` ahead
    (no lead when 0): the dangerous case, when the free space ahead matters."""

    kind = "sensor_fault"
    gap_key = "lead_gap_m"
    lead_id = "hazard_lead"

    def start_candidates(self) -> tuple[str, ...]:
        return super().start_candidates() if self.params[self.gap_key] > 0 else ()

    def setup(self) -> None:
        if self.params[self.gap_key] > 0:
            super().setup()

    def faults(self, time_s: float) -> tuple[Any, ...]:
        """On a route: a camera dropout of ``duration_s`` from when the hazard is armed."""
        if not self.on_route or not 0.0 <= time_s - self.armed_s < self.params["duration_s"]:
            return ()
        from asildrive.messages import SensorFault as Fault

        return (Fault.CAMERA_DROPOUT,)

    def observe(self, obs: Observation) -> None:
        if obs.faults:
            self.mark(", ".join(f.value for f in obs.faults))


_HAZARDS: dict[str, type[Hazard]] = {
    h.kind: h
    for h in (
        Hazard,
        LeadBrake,
        CloseLead,
        CyclistAhead,
        RedLight,
        PedestrianCrossing,
        OccludedJunction,
        SensorFault,
        BlockedLane,
    )
}


def make_hazard(scenario: Scenario, site: HazardSite) -> Hazard:
    if scenario.route_hazards:
        return RouteHazards(scenario, site)
    return _HAZARDS[scenario.hazard](scenario, site)


class RouteHazards(Hazard):
    """A route's hazards: each set up when the ego enters its road, then ticked and observed
    like a scenario's one; the record lists them all (``hazards``), the first present first."""

    kind = "route"

    def __init__(self, scenario: Scenario, site: HazardSite) -> None:
        super().__init__(scenario, site)
        self.waiting: list[tuple[str, Hazard]] = []
        for kind, road, params in scenario.route_hazards:
            hazard = _HAZARDS[kind](dataclasses.replace(scenario, hazard_params=params), site)
            hazard.on_route = True
            self.waiting.append((road, hazard))
        self.armed: list[Hazard] = []

    def setup(self) -> None:
        self._arm()

    def _arm(self) -> None:
        current = self.site.route.current
        for road, hazard in [w for w in self.waiting if w[0] == current]:
            self.waiting.remove((road, hazard))
            hazard.armed_s = self.site.time_s
            hazard.setup()
            self.armed.append(hazard)

    def tick(self) -> None:
        self._arm()
        for hazard in self.armed:
            hazard.tick()

    def observe(self, obs: Observation) -> None:
        for hazard in self.armed:
            hazard.observe(obs)

    def extra_actors(self) -> list[ActorState]:
        return [a for hazard in self.armed for a in hazard.extra_actors()]

    def faults(self, time_s: float) -> tuple[Any, ...]:
        return tuple(f for hazard in self.armed for f in hazard.faults(time_s))

    def record(self) -> dict[str, Any]:
        records = [h.record() for h in self.armed] + [
            {"kind": h.kind, "present": False, "first_tick": None, "detail": "not reached"}
            for _, h in self.waiting
        ]
        present = [r for r in records if r["present"]]
        first = min(present, key=lambda r: r["first_tick"]) if present else None
        return {
            "kind": "+".join(r["kind"] for r in records),
            "present": bool(present),
            "first_tick": first["first_tick"] if first else None,
            "detail": "; ".join(f"{r['kind']}: {r['detail']}" for r in records),
            "hazards": records,
        }
