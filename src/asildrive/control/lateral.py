"""Lateral control: PID on the lateral error plus the curvature feed-forward -> steer [-1, 1]."""

from __future__ import annotations

import dataclasses
import math

from asildrive.control.pid import PID
from asildrive.control.vehicle import MAX_STEER_ANGLE_RAD, WHEELBASE_M, steer_from_curvature
from asildrive.messages import PerceptionState
from asildrive.numeric import clamp, finite_or


@dataclasses.dataclass(frozen=True, slots=True)
class LateralConfig:
    """Gains are steer (normalised, positive right) per unit of lateral error."""

    kp: float = 0.10  # steer per m of lateral error
    ki: float = 0.01  # steer per m*s
    kd: float = 0.02  # steer per m/s
    i_limit: float = 0.10  # steer, bound on the integral term
    lookahead_m: float = 5.0  # m, lever arm that turns heading error into lateral error
    feedforward_gain: float = 1.0  # 1 = full kinematic-bicycle curvature feed-forward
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

    def feedforward(self, state: PerceptionState) -> float:
        """Steer that holds the lane's curvature (left bend -> negative)."""
        c = self.config
        kappa = finite_or(state.lane.curvature_1pm, 0.0)
        kappa = clamp(kappa, -c.max_curvature_1pm, c.max_curvature_1pm)
        return steer_from_curvature(kappa, c.wheelbase_m, c.max_steer_angle_rad)

    def update(self, state: PerceptionState, target_offset_m: float, dt: float) -> float:
        """Steer in [-max_steer, max_steer] for this tick (``dt`` in s)."""
        return self.pid.update(self.error_m(state, target_offset_m), dt, self.feedforward(state))

    def reset(self) -> None:
        self.pid.reset()
