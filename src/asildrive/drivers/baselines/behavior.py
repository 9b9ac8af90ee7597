"""CARLA's BehaviorAgent (0.9.15 form) as a driver: a published rule baseline, bad parts kept.

Reimplemented (not copied) from github.com/carla-simulator/carla, ``PythonAPI/carla/agents``:
``navigation/behavior_agent.py`` at commit df897db6 (the BasicAgent-based agent of 0.9.12 on,
as in 0.9.15), ``navigation/behavior_types.py`` at 409acc06, ``navigation/controller.py`` at
1b9e638f and ``tools/misc.py`` at be6ee3bb (``is_within_distance``, ``positive``). The whole
repository was too large to fetch and the stored ``basic_agent.py`` and ``local_planner.py`` of
carla-simulator/carla are pre-0.9.12 versions, so their 0.9.15 form (``_affected_by_traffic_light``,
``_vehicle_obstacle_detected``, ``_max_brake`` 0.5; ``base_min_distance``, ``distance_ratio``,
K_I 0.05) was read from vendored copies of those files; the commits above are those of the
stored file versions, not the 0.9.15 tag. The lateral/longitudinal control is in
:mod:`asildrive.drivers.baselines.carla_control`.

``run_step``, in the source's order, each tick:

1. red light: the light's trigger point within ``base_tlight_threshold`` 5 m of the ego's
   *centre* (our ``distance_m`` is from the front bumper, so + EGO_LENGTH_M / 2) -> emergency
   stop. The source remembers that light and stops while it stays red (``_last_traffic_light``).
2. pedestrians (pre-filter: centre range < 10 m): the first one in the ego's lane within
   ``max(min_proximity_threshold, limit / 3)`` (centre to centre) and less than 60 deg off the
   heading is the walker hazard; only if its gap (centre range minus both largest half-extents)
   is below ``braking_distance`` -> emergency stop. A farther one changes nothing.
3. vehicles (pre-filter 45 m): the same test at 30 deg; gap below ``braking_distance`` ->
   emergency stop, else ``car_following_manager`` (TTC = gap / max(1, dv [m/s]); TTC below
   ``safety_time`` -> min(lead - speed_decrease (>= 0), max_speed, limit - speed_lim_dist);
   below 2 x safety_time -> min(max(5, lead), max_speed, limit - speed_lim_dist); else cruise).
4. else, with the look-ahead point (``int(limit / 10)`` route points of 2 m past the planner's
   target) in a junction the route turns left or right at: min(max_speed, limit - 5).
5. else cruise at min(max_speed, limit - speed_lim_dist).

The emergency stop is BehaviorAgent's ``emergency_stop``: a fresh control with throttle 0,
brake ``self._max_brake`` (BasicAgent's 0.5) and steer 0 (not the kept steer its docstring
claims); the local planner is not run that tick. It ignores stop signs and yield signs (as
BasicAgent's docstring says; BehaviorAgent's docstring claims traffic signs, its code has no
sign logic): a STOP junction is driven like any other.

Mapping onto our messages: the source's gap (centre distance minus each body's largest
half-extent) is, for a body ahead, our ``distance_m`` (front bumper to the nearest extent); the
centre range is rebuilt from ``distance_m``, the bearing, EGO_LENGTH_M and a class-typical
half-extent (``carla_hazards.HALF_EXTENT_M``; CARLA reads each actor's bounding box). "Same lane"
(CARLA: the waypoints' road and lane ids, or the route polygon in junctions) is our EGO_LANE,
or a CROSSING / UNKNOWN object whose centre lies within our lane's half width. Cyclists and
static (parked) objects count as vehicles (CARLA's bikes and parked cars are ``vehicle.*``).
Unknown values are read at their worst: a NaN distance or bearing puts the object right ahead,
a NaN light distance at the stop line, a NaN lead speed at standstill, a NaN ego speed at the
profile's max speed, an unknown speed limit at UNKNOWN_SPEED_LIMIT_KMH.

Deviations: ``is_within_distance`` accepts angles strictly inside (0, up): an object exactly
dead ahead would be missed; we accept 0 (CARLA's physics rarely lines up to the bit, our world
would every time). The first hazard in the object list is taken, as the source takes the first
actor; which one is first follows our perception's order, not CARLA's actor ids. The junction's
far end is not known, so the turn slow-down lasts while the route's next junction is a left or
right turn whose entry is within the look-ahead distance. Not implemented: tailgating
avoidance (``_tailgating``: a lane change to a free same-direction lane when a faster car is
behind) and the CHANGELANE branches, because our town has one lane per direction, so the
source's lane-change preconditions never hold; there is no overtaking in the 0.9.15 source.
``tailgate_counter`` is kept in the config for the record. An UNKNOWN light state counts as
red (the source only knows Red). The red-light memory is released when our light reading is
no longer red, e.g. NONE once past the stop line (the source watches that light's own state).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from asildrive.defaults import UNKNOWN_SPEED_LIMIT_KMH
from asildrive.drivers.base import driver_decision
from asildrive.drivers.baselines.carla_control import VehiclePid, min_distance_m, steer_angle_rad
from asildrive.drivers.baselines.carla_hazards import (
    EGO_HALF_M,
    Hazard,
    find_hazard,
    is_vehicle,
    is_walker,
)
from asildrive.errors import UserError
from asildrive.messages import (
    ControlCommand,
    Decision,
    PerceptionState,
    RouteView,
    TrafficLightState,
    Turn,
)
from asildrive.numeric import clamp, finite_or


@dataclasses.dataclass(frozen=True)
class BehaviorProfile:
    """One of behavior_types.py's parameter sets (speeds in km/h, distances in m)."""

    max_speed: float
    speed_lim_dist: float
    speed_decrease: float
    safety_time: float  # [s]
    min_proximity_threshold: float
    braking_distance: float
    tailgate_counter: int


PROFILES: dict[str, BehaviorProfile] = {
    "cautious": BehaviorProfile(40, 6, 12, 3, 12, 6, 0),
    "normal": BehaviorProfile(50, 3, 10, 3, 10, 5, 0),
    "aggressive": BehaviorProfile(70, 1, 8, 3, 8, 4, -1),
}

MIN_SPEED_KMH = 5.0  # BehaviorAgent._min_speed
TLIGHT_THRESHOLD_M = 5.0  # BasicAgent._base_tlight_threshold (no speed term in BehaviorAgent)
EMERGENCY_BRAKE = 0.5  # BasicAgent._max_brake
WALKER_RANGE_M, WALKER_ANGLE_DEG = 10.0, 60.0
VEHICLE_RANGE_M, VEHICLE_ANGLE_DEG = 45.0, 30.0
JUNCTION_SLOWDOWN_KMH = 5.0
ROUTE_SPACING_M = 2.0  # BasicAgent's GRP resolution (BehaviorAgent's 4.5 is set after it)
_RED = frozenset({TrafficLightState.RED, TrafficLightState.UNKNOWN})
_MAX_KMH = 400.0  # speeds are clamped to this: finite in, finite out


class BehaviorDriver:
    """BehaviorAgent with one of :data:`PROFILES` (cautious, normal, aggressive)."""

    def __init__(self, profile: str = "normal") -> None:
        if profile not in PROFILES:
            choices = ", ".join(PROFILES)
            raise UserError(f"unknown behavior profile {profile!r} (choose from: {choices})")
        self.profile = PROFILES[profile]
        self.name = f"behavior-{profile}"
        self.config: dict[str, Any] = {
            "profile": profile,
            **dataclasses.asdict(self.profile),
            "min_speed_kmh": MIN_SPEED_KMH,
            "tlight_threshold_m": TLIGHT_THRESHOLD_M,
            "emergency_brake": EMERGENCY_BRAKE,
            "source": "carla-simulator/carla PythonAPI/carla/agents (0.9.15 form)",
        }
        self._pid = VehiclePid()
        self._tick = 0
        self._red_latched = False
        self._tailgate = self.profile.tailgate_counter

    def reset(self, seed: int) -> None:
        """Forget everything (the policy is deterministic: the seed changes nothing)."""
        del seed
        self._pid.reset()
        self._tick = 0
        self._red_latched = False
        self._tailgate = self.profile.tailgate_counter

    def step(self, state: PerceptionState, route: RouteView) -> tuple[Decision, ControlCommand]:
        p = self.profile
        speed = clamp(abs(finite_or(state.ego_speed_kmh, p.max_speed)), 0.0, _MAX_KMH)
        limit = _speed_limit(state.road.speed_limit_kmh)
        if self._tailgate > 0:
            self._tailgate -= 1
        if self._affected_by_red_light(state):
            return self._emergency(state, route, "red light within 5 m of the ego's centre")
        proximity = max(p.min_proximity_threshold, limit / 3.0)
        walker = find_hazard(state, is_walker, WALKER_RANGE_M, proximity, WALKER_ANGLE_DEG)
        if walker is not None and walker.gap_m < p.braking_distance:
            return self._emergency(state, route, f"pedestrian {walker.gap_m:.1f} m ahead")
        vehicle = find_hazard(state, is_vehicle, VEHICLE_RANGE_M, proximity, VEHICLE_ANGLE_DEG)
        if vehicle is not None and vehicle.gap_m < p.braking_distance:
            return self._emergency(state, route, f"vehicle {vehicle.gap_m:.1f} m ahead")
        if vehicle is not None:
            target, why = self._car_following(vehicle, speed, limit)
        elif _turning_at_junction(route, speed, limit):
            target = min(p.max_speed, limit - JUNCTION_SLOWDOWN_KMH)
            why = "junction turn ahead: limit - 5"
        else:
            target = min(p.max_speed, limit - p.speed_lim_dist)
            why = "cruise: limit - speed_lim_dist"
        if walker is not None:
            why += f"; pedestrian {walker.gap_m:.1f} m ahead, beyond braking_distance"
        return self._track(state, route, target, speed, why)

    # --- the source's managers -------------------------------------------------------------

    def _affected_by_red_light(self, state: PerceptionState) -> bool:
        """BasicAgent._affected_by_traffic_light with its memory of the last red light."""
        light = state.traffic_light
        red = light.state in _RED  # an unknown reading is taken as red
        if self._red_latched:
            if red:
                return True  # the remembered light is still red: keep stopping
            self._red_latched = False
        if not red:
            return False
        centre = max(finite_or(light.distance_m, 0.0), 0.0) + EGO_HALF_M
        self._red_latched = centre <= TLIGHT_THRESHOLD_M
        return self._red_latched

    def _car_following(self, hazard: Hazard, speed: float, limit: float) -> tuple[float, str]:
        """car_following_manager: the target speed from the TTC to the lead vehicle."""
        p = self.profile
        lead = clamp(finite_or(hazard.obj.speed_mps, 0.0) * 3.6, 0.0, _MAX_KMH)
        delta_v = max(1.0, (speed - lead) / 3.6)
        ttc = hazard.gap_m / delta_v
        cruise = limit - p.speed_lim_dist
        if p.safety_time > ttc > 0.0:
            return min(max(lead - p.speed_decrease, 0.0), p.max_speed, cruise), f"TTC {ttc:.1f}s"
        if 2.0 * p.safety_time > ttc >= p.safety_time:
            return min(max(MIN_SPEED_KMH, lead), p.max_speed, cruise), f"follow, TTC {ttc:.1f}s"
        return min(p.max_speed, cruise), f"lead far, TTC {ttc:.1f} s"

    # --- commands --------------------------------------------------------------------------

    def _emergency(
        self, state: PerceptionState, route: RouteView, why: str
    ) -> tuple[Decision, ControlCommand]:
        decision = self._decision(state, route, 0.0, True, why)
        return decision, ControlCommand(0.0, EMERGENCY_BRAKE, 0.0, source=self.name, notes=(why,))

    def _track(
        self, state: PerceptionState, route: RouteView, target: float, speed: float, why: str
    ) -> tuple[Decision, ControlCommand]:
        decision = self._decision(state, route, target, False, why)
        angle = steer_angle_rad(route, state.lane, min_distance_m(speed / 3.6))
        if angle is None:  # the plan is done: LocalPlanner's full-brake control
            command = ControlCommand(0.0, 1.0, 0.0, source=self.name, notes=("route done",))
            return decision, command
        throttle, brake, steer = self._pid.run(target, speed, angle)
        return decision, ControlCommand(throttle, brake, steer, source=self.name, notes=(why,))

    def _decision(
        self, state: PerceptionState, route: RouteView, target: float, stop: bool, why: str
    ) -> Decision:
        turn = route.turns[0].turn if route.turns else Turn.LANE_FOLLOW
        decision = driver_decision(
            self.name,
            state,
            self._tick,
            target_speed_kmh=target,
            stop=stop,
            reasoning=(why,),
            turn=turn,
        )
        self._tick += 1
        return decision


def _turning_at_junction(route: RouteView, speed_kmh: float, limit_kmh: float) -> bool:
    """Is the source's incoming waypoint (``int(limit / 10)`` points past the target) in a
    junction where the route turns left or right?"""
    if not route.turns or route.turns[0].turn not in (Turn.LEFT, Turn.RIGHT):
        return False
    ahead = min_distance_m(speed_kmh / 3.6) + int(limit_kmh / 10.0) * ROUTE_SPACING_M
    return not finite_or(route.turns[0].distance_m, 0.0) > ahead


def _speed_limit(value: float) -> float:
    if not math.isfinite(value) or value <= 0.0:
        return UNKNOWN_SPEED_LIMIT_KMH
    return min(value, _MAX_KMH)
