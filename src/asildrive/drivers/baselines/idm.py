"""nuPlan's IDM planner on our route: IDM along the route's centre line behind the nearest
object in the ego's expanded path, red lights as stop-line obstacles.

Source: ``motional/nuplan-devkit`` commit e9241677997dd86bfc0bcd44817ab04fe631405b:
``nuplan/planning/simulation/planner/idm_planner.py`` (``IDMPlanner``),
``abstract_idm_planner.py`` (``_get_expanded_ego_path``, ``_get_leading_object``,
``_get_leading_idm_agent``, ``_get_red_light_leading_idm_state``, ``_propagate``,
``_get_planned_trajectory``), ``nuplan/planning/simulation/observation/idm/idm_policy.py``
(``IDMPolicy.idm_model``, ``solve_forward_euler_idm_policy``) and the config
``nuplan/planning/script/config/simulation/planner/idm_planner.yaml``: target_velocity 10 m/s,
min_gap_to_lead_agent 1.0 m, headway_time 1.5 s, accel_max 1.0 m/s^2, decel_max 3.0 m/s^2,
16 samples x 0.5 s, occupancy_map_radius 40 m; the exponent 4 is fixed in ``idm_model``.
Reimplemented, not copied.

As nuPlan: the desired speed is the speed limit of the lane (``route_plan[0].speed_limit_mps``),
the config's 10 m/s where there is none; the expanded path is the route from the ego over
``v0 x 8 s``, widened by half the ego's width, united with the ego's footprint; of the objects
within 40 m whose box touches it, and of a RED light's stop line (nuPlan adds red lane
connectors of the route to the occupancy map; yellow and unknown are not red there), the nearest
is the lead: gap = its distance from the ego's footprint (our ``distance_m``, bumper to near
side), speed = its speed projected on the ego's heading (0 for a standing or static object and
for the light); ``s = max(gap - progress, s0)``; forward Euler over 0.5 s with the acceleration
clipped to [-decel_max, accel_max]; the lead is re-selected at every sample from the
propagated ego against obstacles held where they are now. nuPlan's IDM planner has no stop
signs: a stop-controlled junction is driven through like any other.

Deviations: nuPlan reads the limit once at initialisation (and raises it to the ego's speed);
here it is read every tick. Without a lead nuPlan brakes for the end of its route (the goal);
our ``RouteView.path`` is a moving window, so the free road has no lead. Object boxes are
class-typical (``forecast.HALF_EXTENTS``). Control: nuPlan's LQR tracker is replaced by a
proportional speed tracker, ``a = (v_plan(0.5 s) - v) / 0.5 s`` (the planned acceleration),
mapped to pedals by a nominal car (full throttle 3.5 m/s^2, full brake 0.8 g), with a full brake
to hold the car at a planned standstill; lateral: the route's centre line followed with
PDM-Lite's lateral PID (``follow.LateralPid``), not nuPlan's tracker.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

from asildrive.defaults import EGO_LENGTH_M, EGO_WIDTH_M
from asildrive.drivers.base import driver_decision
from asildrive.drivers.baselines import forecast as fc
from asildrive.drivers.baselines.follow import LateralPid, Point, ego_frame_path, resample
from asildrive.messages import (
    ControlCommand,
    Decision,
    ObjectClass,
    PerceptionState,
    RouteView,
    TrafficLightState,
)
from asildrive.numeric import GRAVITY_MPS2, clamp, finite_or

CONFIG: dict[str, Any] = {
    "source": "motional/nuplan-devkit@e9241677997dd86bfc0bcd44817ab04fe631405b",
    "target_velocity_mps": 10.0,
    "min_gap_to_lead_agent_m": 1.0,
    "headway_time_s": 1.5,
    "accel_max_mps2": 1.0,
    "decel_max_mps2": 3.0,
    "acceleration_exponent": 4,
    "planned_trajectory_samples": 16,
    "planned_trajectory_sample_interval_s": 0.5,
    "occupancy_map_radius_m": 40.0,
    "path_sample_m": 0.5,
    "tracker_horizon_s": 0.5,
    "full_throttle_mps2": 3.5,
    "full_brake_mps2": 0.8 * GRAVITY_MPS2,
    "hold_speed_mps": 0.3,
}
_HALF_L, _HALF_W = EGO_LENGTH_M / 2.0, EGO_WIDTH_M / 2.0


class Lead(NamedTuple):
    """An obstacle in the path: gap from the ego's footprint now [m], speed along the path."""

    gap: float
    speed: float
    label: str


def idm_acceleration(v: float, v0: float, gap: float, v_lead: float) -> float:
    """nuPlan's ``idm_model`` acceleration (no clipping) for the configured parameters."""
    c = CONFIG
    s0, headway, a, b = (
        c[k]
        for k in ("min_gap_to_lead_agent_m", "headway_time_s", "accel_max_mps2", "decel_max_mps2")
    )
    s_star = s0 + v * headway + v * (v - v_lead) / (2.0 * math.sqrt(a * b))
    s_alpha = max(gap, s0)
    return a * (1.0 - (v / max(v0, 1e-3)) ** c["acceleration_exponent"] - (s_star / s_alpha) ** 2)


def euler_step(v: float, v0: float, lead: Lead | None, gap: float, dt: float) -> float:
    """``solve_forward_euler_idm_policy``: the speed after ``dt`` (>= 0)."""
    c = CONFIG
    acc = idm_acceleration(v, v0, gap, lead.speed) if lead else idm_acceleration(v, v0, math.inf, 0)
    return max(v + dt * clamp(acc, -c["decel_max_mps2"], c["accel_max_mps2"]), 0.0)


def _touching(box: fc.Box | None, samples: list[Point], step: float) -> list[float] | None:
    """Arc lengths of the path samples within half the ego's width of ``box``: where the
    expanded path touches it. ``None`` for a stop line on the route, always in the path
    (once passed the ego is in the junction's red connector)."""
    if box is None:
        return None
    return [
        k * step for k, (x, y) in enumerate(samples) if fc.point_box_distance(box, x, y) <= _HALF_W
    ]


def _in_window(arcs: list[float] | None, start: float, reach: float) -> bool:
    """Does the expanded path from ``start`` over ``reach`` m (square caps) touch it?"""
    return arcs is None or any(start - _HALF_W <= s <= start + reach + _HALF_W for s in arcs)


def obstacles(state: PerceptionState) -> list[tuple[fc.Box | None, Lead]]:
    """Objects within the occupancy radius and a red light's stop line, with their leads."""
    found: list[tuple[fc.Box | None, Lead]] = []
    for obj in state.objects:
        p = fc.object_pose(obj)
        if math.hypot(p.x, p.y) > CONFIG["occupancy_map_radius_m"]:
            continue
        hl, hw = fc.half_extents(obj.kind)
        moving = obj.heading_deg is not None and obj.kind is not ObjectClass.STATIC
        speed = p.speed * math.cos(p.yaw) if moving else 0.0
        gap = max(finite_or(obj.distance_m, 0.0), 0.0)
        found.append((fc.Box(p.x, p.y, p.yaw, hl, hw), Lead(gap, speed, obj.kind.value)))
    light = state.traffic_light
    if light.state is TrafficLightState.RED:
        gap = max(finite_or(light.distance_m, 0.0), 0.0)
        found.append((None, Lead(gap, 0.0, "red light")))
    return found


class IdmDriver:
    """nuPlan's IDM planner behind the driver slot (see the module docstring)."""

    name = "idm"

    def __init__(self) -> None:
        self.config: dict[str, Any] = CONFIG
        self._pid = LateralPid()
        self.reset(0)

    def reset(self, seed: int) -> None:
        self._tick = 0
        self._pid.reset()

    def step(self, state: PerceptionState, route: RouteView) -> tuple[Decision, ControlCommand]:
        known = math.isfinite(state.ego_speed_kmh)
        v = max(state.ego_speed_kmh, 0.0) / 3.6 if known else 0.0
        v0 = self.desired_speed(state)
        path = ego_frame_path(state, route)
        speeds, lead = self.plan(state, path, v, v0)
        target = speeds[1]  # the plan at 0.5 s: the tracker's reference
        reasons = [f"v0 {v0 * 3.6:.1f} km/h (lane speed limit)"]
        reasons.append(f"lead {lead.label} gap {lead.gap:.1f} m" if lead else "free road")
        stop = not known or (target < 0.05 and v < CONFIG["hold_speed_mps"])
        if not known:
            reasons.append("ego speed unknown: brake")
        throttle, brake = self.pedals(v, target, stop)
        steer = self._pid.step(path, 0.0, 0.0, 0.0, v)
        decision = driver_decision(
            self.name,
            state,
            self._tick,
            target_speed_kmh=target * 3.6,
            stop=stop,
            reasoning=tuple(reasons),
        )
        self._tick += 1
        return decision, ControlCommand(throttle, brake, clamp(steer, -1.0, 1.0), source=self.name)

    @staticmethod
    def desired_speed(state: PerceptionState) -> float:
        limit = state.road.speed_limit_kmh
        ok = math.isfinite(limit) and limit > 0.0
        return limit / 3.6 if ok else CONFIG["target_velocity_mps"]

    @staticmethod
    def plan(
        state: PerceptionState, path: list[Point], v: float, v0: float
    ) -> tuple[list[float], Lead | None]:
        """The planned speeds at 0, 0.5, ... 8 s and the lead of the first sample."""
        c = CONFIG
        interval, n = c["planned_trajectory_sample_interval_s"], c["planned_trajectory_samples"]
        reach = abs(v0) * n * interval
        step = c["path_sample_m"]
        samples = resample(path, 0.0, 0.0, 2.0 * reach + v * n * interval, step)
        ego = fc.Box(0.0, 0.0, 0.0, _HALF_L, _HALF_W)
        found = [
            (_touching(box, samples, step), box is not None and fc.boxes_overlap(ego, box), lead)
            for box, lead in obstacles(state)
        ]
        progress, speeds, first = 0.0, [v], None
        for k in range(n):
            hits = [
                lead
                for arcs, on_ego, lead in found
                if _in_window(arcs, progress, reach) or (k == 0 and on_ego)
            ]
            lead = min(hits, key=lambda h: h.gap) if hits else None
            first = lead if k == 0 else first
            gap = lead.gap - progress if lead else math.inf
            progress += interval * speeds[-1]
            speeds.append(euler_step(speeds[-1], v0, lead, gap, interval))
        return speeds, first

    @staticmethod
    def pedals(v: float, target: float, stop: bool) -> tuple[float, float]:
        """Proportional speed tracker -> (throttle, brake)."""
        if stop:
            return 0.0, 1.0
        acc = (target - v) / CONFIG["tracker_horizon_s"]
        if acc >= 0.0:
            return clamp(acc / CONFIG["full_throttle_mps2"], 0.0, 1.0), 0.0
        return 0.0, clamp(-acc / CONFIG["full_brake_mps2"], 0.0, 1.0)
