"""Lateral control: PID on the lateral error plus a feed-forward -> steer [-1, 1].

The feed-forward is the pure-pursuit curvature to the point of the planned path (the
perception state's ``path``, in the bumper frame) one look-ahead distance from the rear axle
(``max(pursuit_min_m, pursuit_time_s * v)``), the target offset added to it; without a path it
is the lane's curvature. (The lane's mean curvature 6 m ahead of the body's centre steers into a
bend several metres early and out of it early: on a 90 deg turn of 8 m radius it left the path
by 1.0 m at any speed, the pursuit point by 0.26 m.)
"""

from __future__ import annotations

import dataclasses
import math

from asildrive.control.pid import PID
from asildrive.control.vehicle import MAX_STEER_ANGLE_RAD, WHEELBASE_M, steer_from_curvature
from asildrive.defaults import AXLE_TO_BUMPER_M, PURSUIT_MIN_M
from asildrive.messages import PerceptionState
from asildrive.numeric import clamp, finite_or


@dataclasses.dataclass(frozen=True, slots=True)
class LateralConfig:
    """Gains are steer (normalised, positive right) per unit of lateral error."""

    kp: float = 0.10  # steer per m of lateral error
    ki: float = 0.01  # steer per m*s
    kd: float = 0.02  # steer per m/s
    i_limit: float = 0.10  # steer, bound on the integral term
    lookahead_m: float = 2.0  # m, lever arm that turns heading error into lateral error (with
    # the pursuit feed-forward: 5 m left 0.31 m on an 8 m turn, 2 m 0.26 m, p90 0.21 -> 0.12)
    feedforward_gain: float = 1.0  # 1 = full kinematic-bicycle curvature feed-forward
    pursuit_min_m: float = PURSUIT_MIN_M  # m, shortest look-ahead from the rear axle
    pursuit_time_s: float = 0.5  # s, look-ahead per m/s of speed
    rear_axle_m: float = AXLE_TO_BUMPER_M  # m, the rear axle behind the bumper
    max_error_m: float = 3.5  # m, |lateral error| is clipped here (about one lane width)
    max_curvature_1pm: float = 0.2  # 1/m (5 m radius), bound on the feed-forward curvature
    max_steer: float = 1.0  # normalised steer limit, (0, 1]
    wheelbase_m: float = WHEELBASE_M  # m
    max_steer_angle_rad: float = MAX_STEER_ANGLE_RAD  # rad of wheel angle at steer = 1

    def __post_init__(self) -> None:
        if not 0.0 < self.max_steer <= 1.0:
            raise ValueError(f"max_steer must be in (0, 1], got {self.max_steer!r}")
        if not (self.max_error_m > 0.0 and self.max_curvature_1pm >= 0.0):
            raise ValueError("max_error_m must be > 0 and max_curvature_1pm >= 0")


class LateralController:
    """``e = (center_offset - target_offset) + lookahead * sin(heading_error)``, > 0 = ego
    left of where it should be -> positive (right) steer. Non-finite inputs count as 0."""

    __slots__ = ("config", "pid")

    def __init__(self, config: LateralConfig | None = None) -> None:
        self.config = config or LateralConfig()
        c = self.config
        self.pid = PID(
            c.kp,
            c.ki,
            c.kd,
            kf=c.feedforward_gain,
            pos_limit=c.max_steer,
            neg_limit=-c.max_steer,
            i_limit=c.i_limit,
        )

    def error_m(self, state: PerceptionState, target_offset_m: float) -> float:
        """Lateral error in m, clipped to ``max_error_m``; never NaN."""
        lane = state.lane
        offset = finite_or(lane.center_offset_m, 0.0) - finite_or(target_offset_m, 0.0)
        heading = finite_or(lane.heading_error_rad, 0.0)
        error = offset + self.config.lookahead_m * math.sin(heading)
        limit = self.config.max_error_m
        return 0.0 if error != error else clamp(error, -limit, limit)

    def feedforward(self, state: PerceptionState, target_offset_m: float = 0.0) -> float:
        """Steer that drives the rear axle on the arc to the pursuit point (left -> negative);
        the lane's curvature without a path."""
        c = self.config
        kappa = pursuit_curvature(state, finite_or(target_offset_m, 0.0), c)
        if kappa is None:
            kappa = finite_or(state.lane.curvature_1pm, 0.0)
        kappa = clamp(kappa, -c.max_curvature_1pm, c.max_curvature_1pm)
        return steer_from_curvature(kappa, c.wheelbase_m, c.max_steer_angle_rad)

    def update(self, state: PerceptionState, target_offset_m: float, dt: float) -> float:
        """Steer in [-max_steer, max_steer] for this tick (``dt`` in s)."""
        error = self.error_m(state, target_offset_m)
        return self.pid.update(error, dt, self.feedforward(state, target_offset_m))

    def reset(self) -> None:
        self.pid.reset()


def pursuit_curvature(
    state: PerceptionState, target_offset_m: float, config: LateralConfig
) -> float | None:
    """``2 sin(alpha) / d`` to the path point one look-ahead from the rear axle (shifted
    ``target_offset_m`` to the left): the arc the rear axle drives to reach it (> 0 left).
    None without a usable path (no finite point)."""
    path = state.path
    if not path:
        return None
    v = max(finite_or(state.ego_speed_kmh, 0.0), 0.0) / 3.6
    reach = max(config.pursuit_min_m, config.pursuit_time_s * v)
    back = config.rear_axle_m
    target = None
    for x, y in path:  # the first point at least ``reach`` from the rear axle, else the last
        if not (math.isfinite(x) and math.isfinite(y)):
            return None
        target = (x + back, y + target_offset_m)
        if math.hypot(*target) >= reach:
            break
    assert target is not None
    d = math.hypot(*target)
    if d < 1e-6:
        return None
    return 2.0 * target[1] / (d * d)  # 2 sin(alpha) / d, sin(alpha) = y / d
