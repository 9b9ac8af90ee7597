"""CARLA's local planner and PID controllers, reimplemented on our messages.

After ``PythonAPI/carla/agents/navigation/controller.py`` (``VehiclePIDController``,
``PIDLongitudinalController``, ``PIDLateralController``, read at commit 1b9e638f of
github.com/carla-simulator/carla) and ``local_planner.py`` (``LocalPlanner.run_step``, the 0.9.15
form: ``base_min_distance`` 3 m, ``distance_ratio`` 0.5, gains and limits as below).

- PID: CARLA's form, not :mod:`asildrive.control.pid`: the error goes into a 10-sample buffer;
  ``de = (e[-1] - e[-2]) / dt`` and ``ie = sum(buffer) * dt`` (both 0 with fewer than two
  samples); ``u = clip(kp e + kd de + ki ie, -1, 1)``.
- Longitudinal: the error is in km/h (target - current); ``u >= 0`` -> throttle
  ``min(u, 0.75)``, else brake ``min(|u|, 0.3)``.
- Lateral: the error is the unsigned angle [rad] between the ego's heading and the vector from
  its centre to the target waypoint, made negative when the target is to the left (CARLA's
  left-handed frame has the cross product's z > 0 for a target on the right; in our
  right-handed map frame that is z < 0). Positive steer = right, as CARLA.
- Steer regulation: at most 0.1 change per tick from the last command, then +-0.8.
- Target waypoint: the first route point farther than ``3 + 0.5 v`` [m, v in m/s] from the
  ego's centre (the planner pops points closer than that off the front of its queue); the last
  point is only dropped within 1 m; no point left -> CARLA's "plan done" control (brake 1).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence

from asildrive.messages import LaneGeometry, RouteView
from asildrive.numeric import clamp, finite_or

DT_S = 1.0 / 20.0  # the planner's dt
LATERAL_GAINS = (1.95, 0.05, 0.2)  # K_P, K_I, K_D: local_planner.py args_lateral_dict
LONGITUDINAL_GAINS = (1.0, 0.05, 0.0)  # K_P, K_I, K_D: args_longitudinal_dict
MAX_THROTTLE = 0.75
MAX_BRAKE = 0.3  # the planner's tracking brake (BasicAgent's emergency brake is 0.5)
MAX_STEER = 0.8
STEER_STEP = 0.1  # per tick, VehiclePIDController.run_step
BASE_MIN_DISTANCE_M = 3.0
DISTANCE_RATIO_S = 0.5  # [s]: times the speed in m/s
LAST_POINT_M = 1.0  # "don't remove the last waypoint until very close by"


class CarlaPid:
    """CARLA's PID: a 10-sample error buffer for the derivative and the integral."""

    def __init__(self, kp: float, ki: float, kd: float, dt: float = DT_S) -> None:
        self.kp, self.ki, self.kd, self.dt = kp, ki, kd, dt
        self._errors: deque[float] = deque(maxlen=10)

    def reset(self) -> None:
        self._errors.clear()

    def step(self, error: float) -> float:
        self._errors.append(error)
        if len(self._errors) >= 2:
            de = (self._errors[-1] - self._errors[-2]) / self.dt
            ie = sum(self._errors) * self.dt
        else:
            de = ie = 0.0
        return clamp(self.kp * error + self.kd * de + self.ki * ie, -1.0, 1.0)


class VehiclePid:
    """``VehiclePIDController``: longitudinal + lateral PID, throttle/brake split, steer rate."""

    def __init__(self) -> None:
        self.lon = CarlaPid(*LONGITUDINAL_GAINS)
        self.lat = CarlaPid(*LATERAL_GAINS)
        self.past_steer = 0.0

    def reset(self) -> None:
        self.lon.reset()
        self.lat.reset()
        self.past_steer = 0.0  # CARLA reads the vehicle's last control: 0 at spawn

    def run(
        self, target_kmh: float, speed_kmh: float, angle_rad: float
    ) -> tuple[float, float, float]:
        """(throttle, brake, steer) toward ``target_kmh`` and a target at ``angle_rad``."""
        u = self.lon.step(target_kmh - speed_kmh)
        throttle, brake = (min(u, MAX_THROTTLE), 0.0) if u >= 0.0 else (0.0, min(-u, MAX_BRAKE))
        steer = self.lat.step(angle_rad)
        steer = clamp(steer, self.past_steer - STEER_STEP, self.past_steer + STEER_STEP)
        steer = clamp(steer, -MAX_STEER, MAX_STEER)
        self.past_steer = steer
        return throttle, brake, steer


def min_distance_m(speed_mps: float) -> float:
    """The planner's purge radius ``base_min_distance + distance_ratio * v``."""
    return BASE_MIN_DISTANCE_M + DISTANCE_RATIO_S * speed_mps


def target_point(
    path: Sequence[tuple[float, float]], x: float, y: float, radius_m: float
) -> tuple[float, float] | None:
    """The first path point not purged: farther than ``radius_m`` (1 m for the last one)."""
    for i, (px, py) in enumerate(path):
        limit = LAST_POINT_M if i == len(path) - 1 else radius_m
        if not math.hypot(px - x, py - y) < limit:  # a NaN point is kept, as CARLA's `<`
            return px, py
    return None


def steer_angle_rad(route: RouteView, lane: LaneGeometry, radius_m: float) -> float | None:
    """CARLA's lateral error toward the target point (> 0 right); None when the plan is done.

    Without a pose the target is taken on the lane centre ``radius_m`` ahead (from the lane
    geometry: offset, heading error and curvature), which is where the route point would be.
    """
    if route.pose is not None and route.path:
        x, y, yaw = route.pose
        point = target_point(route.path, x, y, radius_m)
        if point is None:
            return None
        dx, dy = point[0] - x, point[1] - y
        # ego frame: forward along yaw, left positive
        fwd = math.cos(yaw) * dx + math.sin(yaw) * dy
        left = -math.sin(yaw) * dx + math.cos(yaw) * dy
    else:
        fwd, left = _lane_target(lane, radius_m)
    if not (math.isfinite(fwd) and math.isfinite(left)):
        return 0.0  # CARLA: a zero-length vector gives no steering error either
    if fwd == 0.0 and left == 0.0:
        return 1.0  # CARLA's quirk: `_dot = 1` when the norm product is zero
    return -math.atan2(left, fwd)  # |angle| = acos(dot); sign: right positive


def _lane_target(lane: LaneGeometry, ahead_m: float) -> tuple[float, float]:
    """A lane-centre point ``ahead_m`` along the lane, in the ego frame (forward, left)."""
    offset = finite_or(lane.center_offset_m, 0.0)
    heading = finite_or(lane.heading_error_rad, 0.0)
    curvature = finite_or(lane.curvature_1pm, 0.0)
    along, side = ahead_m, 0.5 * curvature * ahead_m * ahead_m - offset
    c, s = math.cos(-heading), math.sin(-heading)  # lane frame -> ego frame
    return c * along - s * side, s * along + c * side
