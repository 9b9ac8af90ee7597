"""Forecasting for the baselines: oriented boxes, their overlap test, PDM-Lite's kinematic
bicycle model and where a detected object is in the ego frame.

Reimplemented after ``autonomousvision/carla_garage`` (branch ``leaderboard_2``, commit
0f1cd25d91ff54f58657826ebb33153b12af8387): ``team_code/kinematic_bicycle_model.py``
(``forecast_ego_vehicle``, ``forecast_other_vehicles``) with the constants of
``team_code/config.py`` (World-on-Rails fit: front wheel base -0.090769015 m, rear wheel base
1.4178275 m, steering gain 0.36848336 rad per unit steer, brake -4.952399 m/s^2, throttle
0.5633837 m/s^2 per unit throttle, the ego's speed polynomials and the 0.3 throttle threshold);
``check_obb_intersection`` of ``team_code/autopilot.py`` is a 3-D separating-axis test of
CARLA boxes; on a flat road with boxes at one height it reduces to the 2-D test here.

Frames: ego frame (origin at the ego's centre, x forward, y left, yaw counter-clockwise). The
source's steer is CARLA's (> 0 right, which in CARLA's left-handed frame turns the yaw
positive); here a positive steer turns the yaw negative (clockwise), the same physical turn.

Object sizes are not perceived: :data:`HALF_EXTENTS` are class-typical CARLA half extents (a
mid-size car 2.25 x 0.95 m, a bicycle 0.9 x 0.4 m, a walker 0.25 x 0.25 m). A DetectedObject's
``distance_m`` is from the ego's front bumper to the object's near side (its centre range less
half its length) and its bearing is seen from the bumper, so the centre is
``half_length_ego + (distance + half_length_obj) * (cos b, sin b)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

from asildrive.defaults import EGO_LENGTH_M
from asildrive.messages import DetectedObject, ObjectClass
from asildrive.numeric import clamp, finite_or

FRONT_WHEEL_BASE_M = -0.090769015
REAR_WHEEL_BASE_M = 1.4178275
STEERING_GAIN = 0.36848336
BRAKE_ACCEL = -4.952399
THROTTLE_ACCEL = 0.5633837
THROTTLE_THRESHOLD = 0.3
# fmt: off
THROTTLE_VALUES = (
    9.63873001e-01, 4.37535692e-04, -3.80192912e-01, 1.74950069e00,
    9.16787414e-02, -7.05461530e-02, -1.05996152e-03, 6.71079346e-04,
)
BRAKE_VALUES = (
    9.31711370e-03, 8.20967431e-02, -2.83832427e-03, 5.06587474e-05,
    -4.90357228e-07, 2.44419284e-09, -4.91381935e-12,
)
# fmt: on

HALF_EXTENTS: dict[ObjectClass, tuple[float, float]] = {
    ObjectClass.VEHICLE: (2.25, 0.95),
    ObjectClass.STATIC: (2.25, 0.95),  # a parked car, the world's usual static obstacle
    ObjectClass.CYCLIST: (0.9, 0.4),
    ObjectClass.PEDESTRIAN: (0.25, 0.25),
    ObjectClass.TRAFFIC_LIGHT: (0.25, 0.25),
}


class Box(NamedTuple):
    """An oriented rectangle: centre, yaw (rad, CCW) and half extents (m)."""

    x: float
    y: float
    yaw: float
    half_length: float
    half_width: float


class Pose(NamedTuple):
    x: float
    y: float
    yaw: float
    speed: float


def _axes(b: Box) -> tuple[tuple[float, float], tuple[float, float]]:
    c, s = math.cos(b.yaw), math.sin(b.yaw)
    return (c, s), (-s, c)


def _radius(b: Box, axis: tuple[float, float]) -> float:
    (fx, fy), (lx, ly) = _axes(b)
    return b.half_length * abs(fx * axis[0] + fy * axis[1]) + b.half_width * abs(
        lx * axis[0] + ly * axis[1]
    )


def boxes_overlap(a: Box, b: Box) -> bool:
    """Separating-axis test of two oriented rectangles (touching counts as overlap)."""
    dx, dy = b.x - a.x, b.y - a.y
    for axis in (*_axes(a), *_axes(b)):
        if abs(dx * axis[0] + dy * axis[1]) > _radius(a, axis) + _radius(b, axis):
            return False
    return True


def _slip(steer: float) -> float:
    wheel = -STEERING_GAIN * steer  # > 0 steer = right = clockwise here
    ratio = REAR_WHEEL_BASE_M / (FRONT_WHEEL_BASE_M + REAR_WHEEL_BASE_M)
    return math.atan(ratio * math.tan(wheel))


def bicycle_move(p: Pose, steer: float, dt: float) -> tuple[float, float, float]:
    """Position and yaw after ``dt`` on the source's kinematic bicycle model."""
    slip = _slip(steer)
    return (
        p.x + p.speed * math.cos(p.yaw + slip) * dt,
        p.y + p.speed * math.sin(p.yaw + slip) * dt,
        p.yaw + p.speed / REAR_WHEEL_BASE_M * math.sin(slip) * dt,
    )


def ego_next_speed(speed: float, throttle: float, brake: bool) -> float:
    """The source's ego speed model (one 20 Hz frame): polynomials in km/h."""
    kmh = speed * 3.6
    if brake:
        nxt = sum(c * kmh ** (i + 1) for i, c in enumerate(BRAKE_VALUES))
    else:
        t = clamp(throttle, 0.0, 1.0)
        if t < THROTTLE_THRESHOLD:
            return max(speed, 0.0)
        feats = (kmh, kmh**2, t, t**2, kmh * t, kmh * t**2, kmh**2 * t, kmh**2 * t**2)
        nxt = sum(c * f for c, f in zip(THROTTLE_VALUES, feats, strict=True))
    return max(nxt / 3.6, 0.0)


def other_next_speed(speed: float, throttle: float, brake: bool, dt: float) -> float:
    """The source's speed model of other vehicles."""
    return max(speed + dt * (BRAKE_ACCEL if brake else throttle * THROTTLE_ACCEL), 0.0)


def half_extents(kind: ObjectClass) -> tuple[float, float]:
    return HALF_EXTENTS.get(kind, HALF_EXTENTS[ObjectClass.VEHICLE])


def object_pose(obj: DetectedObject) -> Pose:
    """The object's centre, direction of travel and speed in the ego frame. Unknown values
    at their worst: range 0, bearing dead ahead, speed 0; a mover of unknown direction heads
    across the ego's path (toward the x axis)."""
    half_len, _ = half_extents(obj.kind)
    rng = max(finite_or(obj.distance_m, 0.0), 0.0) + half_len
    bearing = math.radians(finite_or(obj.bearing_deg, 0.0))
    x = EGO_LENGTH_M / 2.0 + rng * math.cos(bearing)
    y = rng * math.sin(bearing)
    speed = max(finite_or(obj.speed_mps, 0.0), 0.0)
    heading = obj.heading_deg
    if heading is not None and math.isfinite(heading):
        yaw = math.radians(heading)
    else:
        yaw = -math.copysign(math.pi / 2.0, y) if speed > 0.0 else 0.0
    return Pose(x, y, yaw, speed)


def point_box_distance(b: Box, x: float, y: float) -> float:
    """Distance from (x, y) to the rectangle ``b`` (0 inside)."""
    c, s = math.cos(b.yaw), math.sin(b.yaw)
    dx, dy = x - b.x, y - b.y
    along, across = c * dx + s * dy, -s * dx + c * dy
    return math.hypot(max(abs(along) - b.half_length, 0.0), max(abs(across) - b.half_width, 0.0))


FORECAST_S, FRAME_RATE_HZ = 2.0, 20  # config.default_forecast_length, bicycle_frame_rate
FRAMES = int(FORECAST_S * FRAME_RATE_HZ)
FRAME_S = 1.0 / FRAME_RATE_HZ  # config.time_step
# config: extent_ego_bbs_speed_threshold, high_speed_extent_factor_ego_x / _y
EGO_INFLATION = {"threshold_mps": 5.0, "x": 1.3, "y": 1.2}
# config: extent_other_vehicles_bbs_speed_threshold, high_speed_min_extent_x_other_vehicle,
# high_speed_min_extent_y_other_vehicle, high_speed_extent_y_factor_other_vehicle
OTHER_INFLATION = {"threshold_mps": 1.0, "min_x": 1.2, "min_y": 1.0, "y": 1.3}
WALKER = {  # config: min_walker_speed, pedestrian_minimum_extent
    "min_speed_mps": 0.5,
    # The source's pedestrian_minimum_extent is 1.5 m. CARLA's walkers keep to sidewalks 3 m
    # and more from the lane centre; ours walk 2.1 m from it, where a 1.5 m half extent overlaps
    # the ego's own lane and every walker beside the road stops the ego: 0.75 m here.
    "min_half_extent_m": 0.75,
    "source_min_half_extent_m": 1.5,
}


def forecast_ego(
    half_length: float,
    half_width: float,
    speed: float,
    steer: Callable[[float, float, float, float], float],
    throttle: Callable[[float], float],
) -> list[Box]:
    """``forecast_ego_agent``: the ego's boxes over the horizon, driving from the origin with
    ``steer(x, y, yaw, speed)`` and ``throttle(speed)`` (never braking); boxes inflated when
    the ego is fast now."""
    f = EGO_INFLATION
    fast = speed >= f["threshold_mps"]
    hl, hw = half_length * (f["x"] if fast else 1.0), half_width * (f["y"] if fast else 1.0)
    p = Pose(0.0, 0.0, 0.0, speed)
    action = (steer(0.0, 0.0, 0.0, speed), throttle(speed))
    boxes = []
    for _ in range(FRAMES):
        x, y, yaw = bicycle_move(p, action[0], FRAME_S)
        p = Pose(x, y, yaw, ego_next_speed(p.speed, action[1], False))
        action = (steer(x, y, yaw, p.speed), throttle(p.speed))
        boxes.append(Box(x, y, yaw, hl, hw))
    return boxes


def forecast_vehicle(p: Pose, kind: ObjectClass) -> list[Box]:
    """``predict_other_actors_bounding_boxes`` with steer 0 and no throttle or brake (their
    last control is not perceived): boxes grow with the frame index once moving."""
    f = OTHER_INFLATION
    hl, hw = half_extents(kind)
    boxes = []
    for i in range(FRAMES):
        x, y, yaw = bicycle_move(p, 0.0, FRAME_S)
        p = Pose(x, y, yaw, other_next_speed(p.speed, 0.0, False, FRAME_S))
        slow = p.speed < f["threshold_mps"]
        # the source scales x by max(1.2, 1.2 * i / N): always 1.2 (its 1.5 factor is unused)
        fx = 1.0 if slow else max(f["min_x"], f["min_x"] * i / FRAMES)
        fy = 1.0 if slow else max(f["min_y"], f["y"] * i / FRAMES)
        boxes.append(Box(x, y, yaw, hl * fx, hw * fy))
    return boxes


def forecast_walker(p: Pose, moving: bool) -> list[Box]:
    """``forecast_walkers``: constant velocity (at least 0.5 m/s), half extents >= 0.75 m; a
    standing walker (``moving`` False: no direction known) stays."""
    speed = max(p.speed, WALKER["min_speed_mps"]) if moving else 0.0
    half = max(WALKER["min_half_extent_m"], half_extents(ObjectClass.PEDESTRIAN)[0])
    dx, dy = speed * math.cos(p.yaw) * FRAME_S, speed * math.sin(p.yaw) * FRAME_S
    return [Box(p.x + j * dx, p.y + j * dy, p.yaw, half, half) for j in range(1, FRAMES + 1)]


def overlaps(ego: list[Box], other: list[Box]) -> bool:
    """Does any forecast frame of ``ego`` overlap the same frame of ``other``?"""
    return any(boxes_overlap(a, b) for a, b in zip(ego, other, strict=True))
