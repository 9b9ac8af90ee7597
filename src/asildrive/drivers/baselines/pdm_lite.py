"""PDM-Lite, the rule-based expert of the CARLA Leaderboard 2.0, on our perception and route.

Source: J. Beißwenger, "PDM-Lite: A Rule-Based Planner for CARLA Leaderboard 2.0" (report,
2024); code ``autonomousvision/carla_garage`` branch ``leaderboard_2`` (not ``main``, the
Leaderboard 1.0 expert, nor the copy in OpenDriveLab/DriveLM's DriveLM-CARLA branch), commit
0f1cd25d91ff54f58657826ebb33153b12af8387: ``team_code/autopilot.py`` (``_get_control``,
``get_brake_and_target_speed``, ``forecast_ego_agent``, ``predict_other_actors_bounding_boxes``,
``forecast_walkers``, ``compute_target_speed*``, ``ego_agent_affected_by_*``,
``_compute_target_speed_idm``), ``team_code/longitudinal_controller.py``
(``LongitudinalLinearRegressionController``, the one ``autopilot.py`` uses), constants from
``team_code/config.py`` (the post-report values; ``config_report.py`` is not followed).
Reimplemented, not copied; the forecasting lives in ``forecast.py``, the lateral PID in
``follow.py``.

Per tick, as the source: target = 0.72 x speed limit (``ratio_target_speed_limit``: CARLA's
background traffic drives at about 70 % of the limit, so the expert drives a bit faster),
capped at 64 km/h within 30 m of a junction (``max_speed_in_junction``; the source has no
72 km/h cap). Ego and others are forecast 2.0 s (``default_forecast_length``) in 40 frames of
0.05 s (``bicycle_frame_rate`` 20). The target is the minimum of: IDM behind a leading vehicle
(on the route within 2.5 m, heading within 35 deg; s0 4 m, T 0.25 s, its length subtracted);
0 for any other vehicle whose forecast box overlaps the ego's; IDM for an overlapping bicycle
(4 m, 0.25 s) or pedestrian (4 m, 0.25 s: config.py says 0.25, not 0.1; length 0.5 m + ego half
length); IDM to a light that is not green (6 m, 0.1 s) and to a stop sign (2 m, 0.1 s) until
it is cleared: standing (< 0.1 m/s) within 3 m clears it, farther than 10 m un-clears it (no
stop timer in the source). IDM (a 24, b 8.7 below 6.02 m/s else 3.72, delta 4) integrated over
0.05 s. Brake when the target is 0; throttle from the linear-regression controller; brake at
zero throttle below 0.5 m/s; full throttle after 170 blocked ticks; steer noise 1e-3 (seeded).

Deviations (our interfaces): other vehicles are forecast with steer 0 at constant speed (their
last control is not perceived); a walker's direction is its heading, standing (heading None)
walkers stay, and their minimum half extent is 0.75 m, not 1.5 m (our sidewalks lie 2.1 m
from the lane centre, CARLA's farther: 1.5 m stops the ego for every walker beside the road);
object sizes are class-typical (``forecast.HALF_EXTENTS``); no lane-change
forecast (1.1 s) or route-obstacle scenario logic; trailing vehicles are those behind the ego
centre within 3 m laterally; the source's distances are from the ego centre and ours from the
bumper, so half the ego length is added, except for the stop sign, whose trigger volume lies
before the junction: its distance is taken from the bumper to our stop line; IDM is integrated
by fixed-step RK4 (the source: scipy RK45).
"""

from __future__ import annotations

import math
import random
from typing import Any

from asildrive.defaults import EGO_LENGTH_M, EGO_WIDTH_M, UNKNOWN_SPEED_LIMIT_KMH
from asildrive.drivers.base import driver_decision
from asildrive.drivers.baselines import forecast as fc
from asildrive.drivers.baselines.follow import (
    LateralPid,
    Point,
    distance_to_path,
    ego_frame_path,
)
from asildrive.drivers.baselines.follow import path_heading_near as path_heading
from asildrive.messages import (
    ControlCommand,
    Decision,
    JunctionControl,
    ObjectClass,
    PerceptionState,
    RouteView,
    TrafficLightState,
)
from asildrive.numeric import clamp, finite_or

# config.longitudinal_linear_regression_params (six feature weights, then the brake ratio)
# fmt: off
REGRESSION_PARAMS = (1.1990342347353184, -0.8057602384167799, 1.710818710950062,
                     0.921890257450335, 1.556497522998393, -0.7013479734904027, 1.031266635497984)
# fmt: on
CONFIG: dict[str, Any] = {
    "source": "autonomousvision/carla_garage@0f1cd25d91ff54f58657826ebb33153b12af8387",
    "ratio_target_speed_limit": 0.72,
    "max_speed_in_junction_kmh": 64.0,
    "junction_lookahead_m": 30.0,
    "forecast_s": fc.FORECAST_S,
    "frame_rate_hz": fc.FRAME_RATE_HZ,
    "detection_radius_m": 50.0,
    "idm": {"a": 24.0, "b_low": 8.7, "b_high": 3.72, "b_threshold_mps": 6.02, "delta": 4.0},
    "idm_t_bound_s": 0.05,
    "gaps": {  # hazard: (minimum distance s0 [m], time headway T [s])
        "leading_vehicle": (4.0, 0.25),
        "bicycle": (4.0, 0.25),
        "pedestrian": (4.0, 0.25),
        "red_light": (6.0, 0.1),
        "stop_sign": (2.0, 0.1),
    },
    "leading_route_distance_m": 2.5,
    "leading_angle_deg": 35.0,
    "leading_radius_m": 80.0,
    "trailing_route_distance_m": 3.0,
    "stop_sign_clear_m": 3.0,
    "stop_sign_unclear_m": 10.0,
    "stop_speed_mps": 0.1,
    "ego_extent_factor": fc.EGO_INFLATION,
    "other_extent_factor": fc.OTHER_INFLATION,
    "walker": fc.WALKER,
    "regression": {
        "params": REGRESSION_PARAMS,
        "min_target_mps": 0.278,
        "max_accel_kmh": 1.89,
        "max_decel_kmh": -4.82,
    },
    "rollback_speed_mps": 0.5,
    "max_blocked_ticks": 170,
    "steer_noise": 1e-3,
}
_HALF_L, _HALF_W = EGO_LENGTH_M / 2.0, EGO_WIDTH_M / 2.0
IDM_STEPS = 10  # fixed RK4 steps over idm_t_bound_s


def idm_target_speed(
    v0: float, lead_len: float, v: float, v_lead: float, dist: float, s0: float, headway: float
) -> float:
    """The source's IDM target: the ego's speed after 0.05 s of IDM toward a lead ``dist`` m
    (centre to centre) ahead moving at ``v_lead`` (RK4; 0 once the speed reaches 0: the IDM is
    stiff near the lead, where the source's adaptive RK45 takes small steps and clips to 0)."""
    p = CONFIG["idm"]
    a, delta = p["a"], p["delta"]
    b = p["b_high"] if v > p["b_threshold_mps"] else p["b_low"]
    v0 = max(v0, 1e-3)

    def dvdt(t: float, x: float, u: float) -> float:
        s_star = s0 + u * headway + u * (u - v_lead) / (2.0 * math.sqrt(a * b))
        s = max(0.1, dist + t * v_lead - x - lead_len)
        return a * (1.0 - (u / v0) ** delta - (s_star / s) ** 2)

    x, u, h = 0.0, v, CONFIG["idm_t_bound_s"] / IDM_STEPS
    for k in range(IDM_STEPS):
        t = k * h
        k1x, k1v = u, dvdt(t, x, u)
        k2x, k2v = u + h / 2 * k1v, dvdt(t + h / 2, x + h / 2 * k1x, u + h / 2 * k1v)
        k3x, k3v = u + h / 2 * k2v, dvdt(t + h / 2, x + h / 2 * k2x, u + h / 2 * k2v)
        k4x, k4v = u + h * k3v, dvdt(t + h, x + h * k3x, u + h * k3v)
        x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        u += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        if not u > 0.0:  # stopped within the bound (or NaN): the source clips to 0
            return 0.0
    return u


def _regression(speed_kmh: float, error_kmh: float) -> float:
    p = CONFIG["regression"]["params"]
    v, e = speed_kmh / 100.0, max(error_kmh, 0.0) / 100.0
    feats = (v, v * v, 100.0 * e, e * e, v * e, v * v * e)
    return clamp(sum(c * f for c, f in zip(p[:-1], feats, strict=True)), 0.0, 1.0)


def throttle_and_brake(hazard: bool, target: float, speed: float) -> tuple[float, bool]:
    """``LongitudinalLinearRegressionController.get_throttle_and_brake`` (m/s in)."""
    r = CONFIG["regression"]
    if target < 1e-5 or hazard:
        return 0.0, True
    target = max(target, r["min_target_mps"])
    error = (target - speed) * 3.6
    if error > r["max_accel_kmh"]:
        return 1.0, False
    if speed / target > r["params"][-1]:
        return 0.0, True
    return _regression(speed * 3.6, error), False


def throttle_extrapolation(target: float, speed: float) -> float:
    """``get_throttle_extrapolation``: the throttle assumed in the ego's forecast."""
    r = CONFIG["regression"]
    error = (target - speed) * 3.6
    if error > r["max_accel_kmh"]:
        return 1.0
    if error < r["max_decel_kmh"] or target * 3.6 < 0.1 or speed / target > r["params"][-1]:
        return 0.0
    return _regression(speed * 3.6, error)


def _is_leading(path: list[Point], p: fc.Pose) -> bool:
    c = CONFIG
    if p.x <= 0.0 or math.hypot(p.x, p.y) > c["leading_radius_m"]:
        return False
    if distance_to_path(path, p.x, p.y) >= c["leading_route_distance_m"]:
        return False
    diff = abs((p.yaw - path_heading(path, p.x, p.y) + math.pi) % (2 * math.pi) - math.pi)
    return math.degrees(diff) < c["leading_angle_deg"]


class PdmLiteDriver:
    """PDM-Lite behind the driver slot (see the module docstring for source and deviations)."""

    name = "pdm-lite"

    def __init__(self) -> None:
        self.config: dict[str, Any] = CONFIG
        self._pid = LateralPid()
        self.reset(0)

    def reset(self, seed: int) -> None:
        self._tick, self._blocked, self._cleared = 0, 0, False
        self._pid.reset()
        self._rng = random.Random(seed)

    def step(self, state: PerceptionState, route: RouteView) -> tuple[Decision, ControlCommand]:
        raw_speed = state.ego_speed_kmh
        known = math.isfinite(raw_speed)
        v = max(raw_speed, 0.0) / 3.6 if known else 0.0
        path = ego_frame_path(state, route)
        initial = self._initial_target(state)
        reasons: list[str] = [f"target {initial * 3.6:.1f} km/h (0.72 x limit)"]
        target = min(
            self._actors_target(state, path, v, initial, reasons),
            self._light_target(state, v, initial, reasons),
            self._stop_sign_target(state, v, initial, reasons),
        )
        if not known:
            target = 0.0
            reasons.append("ego speed unknown: brake")
        hazard = target == 0.0
        throttle, control_brake = throttle_and_brake(hazard, target, v)
        steer = round(self._pid.step(path, 0.0, 0.0, 0.0, v), 3)
        steer = clamp(steer + CONFIG["steer_noise"] * self._rng.gauss(0.0, 1.0), -1.0, 1.0)
        brake = 1.0 if hazard or control_brake else 0.0
        if throttle == 0.0 and v < CONFIG["rollback_speed_mps"]:
            brake = 1.0
        self._blocked = self._blocked + 1 if known and v < 0.1 else 0
        if self._blocked >= CONFIG["max_blocked_ticks"]:
            throttle, brake = 1.0, 0.0
            reasons.append("blocked: unblock throttle")
        decision = driver_decision(
            self.name,
            state,
            self._tick,
            target_speed_kmh=target * 3.6,
            stop=hazard,
            reasoning=tuple(reasons),
        )
        self._tick += 1
        return decision, ControlCommand(throttle, brake, steer, source=self.name)

    def _initial_target(self, state: PerceptionState) -> float:
        limit = finite_or(state.road.speed_limit_kmh, UNKNOWN_SPEED_LIMIT_KMH)
        target = max(limit, 0.0) * CONFIG["ratio_target_speed_limit"]
        near = finite_or(state.intersection.distance_m, 0.0) <= CONFIG["junction_lookahead_m"]
        if state.intersection.at_intersection or near:
            target = min(target, CONFIG["max_speed_in_junction_kmh"])
        return target / 3.6

    def _actors_target(
        self,
        state: PerceptionState,
        path: list[Point],
        v: float,
        initial: float,
        reasons: list[str],
    ) -> float:
        gaps, target = CONFIG["gaps"], initial
        ego = fc.forecast_ego(
            _HALF_L, _HALF_W, v, self._pid.copy(path), lambda u: throttle_extrapolation(initial, u)
        )
        for obj in state.objects:
            p = fc.object_pose(obj)
            centre = math.hypot(p.x, p.y)
            if centre > CONFIG["detection_radius_m"] or obj.kind is ObjectClass.TRAFFIC_LIGHT:
                continue
            if obj.kind is ObjectClass.PEDESTRIAN:
                if fc.overlaps(ego, fc.forecast_walker(p, obj.heading_deg is not None)):
                    s0, t = gaps["pedestrian"]
                    target = min(
                        target, idm_target_speed(initial, 0.5 + _HALF_L, v, 0.0, centre, s0, t)
                    )
                    reasons.append(f"pedestrian forecast overlaps at {centre:.1f} m")
                continue
            length = 2.0 * fc.half_extents(obj.kind)[0]
            if _is_leading(path, p):
                s0, t = gaps["leading_vehicle"]
                target = min(target, idm_target_speed(initial, length, v, p.speed, centre, s0, t))
                reasons.append(f"leading {obj.kind.value} at {centre:.1f} m: IDM")
            elif p.x < 0.0 and abs(p.y) <= CONFIG["trailing_route_distance_m"]:
                continue  # trailing vehicle: not checked, as the source
            elif fc.overlaps(ego, fc.forecast_vehicle(p, obj.kind)):
                if obj.kind is ObjectClass.CYCLIST:
                    s0, t = gaps["bicycle"]
                    target = min(
                        target, idm_target_speed(initial, length, v, p.speed, centre, s0, t)
                    )
                else:
                    target = 0.0
                reasons.append(f"{obj.kind.value} forecast overlaps at {centre:.1f} m")
        return target

    def _light_target(
        self, state: PerceptionState, v: float, initial: float, reasons: list[str]
    ) -> float:
        light = state.traffic_light
        if light.state in (TrafficLightState.NONE, TrafficLightState.GREEN):
            return initial
        dist = max(finite_or(light.distance_m, 0.0), 0.0) + _HALF_L
        s0, t = CONFIG["gaps"]["red_light"]
        target = idm_target_speed(initial, 0.0, v, 0.0, dist, s0, t)
        reasons.append(f"{light.state.value} light, line {dist - _HALF_L:.1f} m: IDM")
        return target

    def _stop_sign_target(
        self, state: PerceptionState, v: float, initial: float, reasons: list[str]
    ) -> float:
        junction = state.intersection
        if junction.control is not JunctionControl.STOP or junction.at_intersection:
            return initial
        dist = max(finite_or(junction.distance_m, 0.0), 0.0)
        if dist > CONFIG["stop_sign_unclear_m"]:
            self._cleared = False
        elif v < CONFIG["stop_speed_mps"] and dist < CONFIG["stop_sign_clear_m"]:
            self._cleared = True
        s0, t = CONFIG["gaps"]["stop_sign"]
        target = idm_target_speed(initial, 0.0, v, 0.0, math.inf if self._cleared else dist, s0, t)
        reasons.append(f"stop sign {dist:.1f} m, {'cleared' if self._cleared else 'stop'}")
        return target
