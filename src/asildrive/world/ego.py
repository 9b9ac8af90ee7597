"""Our own ego vehicle: a kinematic bicycle with actuator limits and wet-road friction.

The true pose lives here, not in SUMO (SUMO gets a copy every tick so its traffic reacts).
Reference point: the rear axle. ``steer`` in [-1, 1] maps to a front-wheel angle of
``steer * max_steer_angle`` with positive steer turning *right* (CARLA's convention), i.e. a
negative yaw rate. Longitudinal: ``a = throttle * a_throttle(v) - brake * mu g eta - drag``;
the lateral acceleration is capped at ``mu g`` (the tyres slide beyond it: the effective
curvature is limited, which is what makes a too-fast bend end off the road).
"""

from __future__ import annotations

import dataclasses
import math

from asildrive.defaults import (
    EGO_LENGTH_M,
    EGO_REAR_OVERHANG_M,
    EGO_WIDTH_M,
    MAX_STEER_ANGLE_RAD,
    WHEELBASE_M,
)
from asildrive.messages import ControlCommand
from asildrive.numeric import GRAVITY_MPS2, clamp, finite_or
from asildrive.world.geometry import wrap_angle


@dataclasses.dataclass(frozen=True, slots=True)
class EgoParams:
    length_m: float = EGO_LENGTH_M
    width_m: float = EGO_WIDTH_M
    wheelbase_m: float = WHEELBASE_M
    rear_overhang_m: float = EGO_REAR_OVERHANG_M  # rear axle to rear bumper
    max_steer_angle_rad: float = MAX_STEER_ANGLE_RAD
    max_steer_rate_per_s: float = 2.5  # [1/s] of normalised steer (full lock in 0.4 s)
    max_accel_mps2: float = 3.5  # [m/s^2] at full throttle, low speed
    power_speed_mps: float = 15.0  # [m/s] above this full-throttle acceleration falls off
    brake_efficiency: float = 0.8  # share of mu*g at full brake
    drag_per_mps: float = 0.02  # [1/s] rolling + air drag as a linear term
    pedal_time_constant_s: float = 0.15  # [s] first-order lag of throttle and brake
    max_speed_mps: float = 25.0


@dataclasses.dataclass(slots=True)
class EgoVehicle:
    """Mutable state of the ego; ``step`` integrates one tick."""

    x: float
    y: float
    yaw: float
    speed_mps: float = 0.0
    params: EgoParams = dataclasses.field(default_factory=EgoParams)
    steer: float = 0.0  # applied (rate limited)
    throttle: float = 0.0  # applied (lagged)
    brake: float = 0.0
    accel_mps2: float = 0.0
    distance_m: float = 0.0

    def step(self, command: ControlCommand, dt: float, friction: float) -> None:
        """Advance ``dt`` seconds under ``command`` on a road with tyre-road ``friction``."""
        p = self.params
        self._actuate(command, dt)
        mu = clamp(finite_or(friction, 0.5), 0.05, 1.2)
        self.accel_mps2 = self._longitudinal(mu)
        v0 = self.speed_mps
        v1 = clamp(v0 + self.accel_mps2 * dt, 0.0, p.max_speed_mps)
        v = 0.5 * (v0 + v1)
        curvature = self._curvature(v, mu)
        self.yaw = wrap_angle(self.yaw + v * curvature * dt)
        self.x += v * math.cos(self.yaw) * dt
        self.y += v * math.sin(self.yaw) * dt
        self.speed_mps = v1
        self.distance_m += v * dt

    def _actuate(self, command: ControlCommand, dt: float) -> None:
        p = self.params
        target = clamp(finite_or(command.steer, 0.0), -1.0, 1.0)
        max_change = p.max_steer_rate_per_s * dt
        self.steer += clamp(target - self.steer, -max_change, max_change)
        alpha = dt / (p.pedal_time_constant_s + dt)
        self.throttle += alpha * (clamp(finite_or(command.throttle, 0.0), 0.0, 1.0) - self.throttle)
        self.brake += alpha * (clamp(finite_or(command.brake, 1.0), 0.0, 1.0) - self.brake)

    def _longitudinal(self, mu: float) -> float:
        p = self.params
        v = self.speed_mps
        power = p.max_accel_mps2 * min(1.0, p.power_speed_mps / max(v, 1e-3))
        drive = self.throttle * min(power, mu * GRAVITY_MPS2)
        braking = self.brake * mu * GRAVITY_MPS2 * p.brake_efficiency if v > 0.0 else 0.0
        return drive - braking - p.drag_per_mps * v

    def _curvature(self, speed_mps: float, mu: float) -> float:
        """Path curvature [1/m] from the wheel angle, limited by the friction circle."""
        p = self.params
        wheel = -self.steer * p.max_steer_angle_rad  # positive steer is right: negative yaw
        curvature = math.tan(clamp(wheel, -1.2, 1.2)) / p.wheelbase_m
        if speed_mps > 0.5:
            limit = mu * GRAVITY_MPS2 / (speed_mps * speed_mps)
            curvature = clamp(curvature, -limit, limit)
        return curvature

    @property
    def center(self) -> tuple[float, float]:
        """Geometric centre of the body (for collision boxes and SUMO's front-bumper frame)."""
        offset = self.params.length_m / 2.0 - self.params.rear_overhang_m
        return self.x + offset * math.cos(self.yaw), self.y + offset * math.sin(self.yaw)

    @property
    def front(self) -> tuple[float, float]:
        """Front bumper position (SUMO's vehicle position convention)."""
        offset = self.params.length_m - self.params.rear_overhang_m
        return self.x + offset * math.cos(self.yaw), self.y + offset * math.sin(self.yaw)

    @classmethod
    def at_front(
        cls, x: float, y: float, yaw: float, speed_mps: float, params: EgoParams | None = None
    ) -> EgoVehicle:
        """An ego whose front bumper is at (x, y)."""
        params = params or EgoParams()
        offset = params.length_m - params.rear_overhang_m
        return cls(x - offset * math.cos(yaw), y - offset * math.sin(yaw), yaw, speed_mps, params)
