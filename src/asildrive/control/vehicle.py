"""Ego vehicle constants (SI units) and the kinematic-bicycle steering feed-forward."""

from __future__ import annotations

import math

# Tesla Model 3 (CARLA blueprint ``vehicle.tesla.model3``): 2875 mm wheelbase, maker's data.
WHEELBASE_M = 2.875  # m
# CARLA 0.9.x default front-wheel ``max_steer_angle`` (carla.WheelPhysicsControl, 70 deg in
# LibCarla/source/carla/rpc/WheelPhysicsControl.h): steer = +-1 maps to +-70 deg of wheel angle.
# (CARLA 0.10 / UE5 defaults to 60 deg; read it from the vehicle's physics control when known.)
MAX_STEER_ANGLE_RAD = math.radians(70.0)  # rad


def steer_from_curvature(
    curvature_1pm: float,
    wheelbase_m: float = WHEELBASE_M,
    max_steer_angle_rad: float = MAX_STEER_ANGLE_RAD,
) -> float:
    """Normalised steer in [-1, 1] that holds the path curvature (1/m, > 0 left bend).

    Kinematic bicycle: wheel angle = atan(L * kappa). Positive steer turns right, so a left
    bend gives a negative steer. Non-finite input gives 0.
    """
    if not math.isfinite(curvature_1pm):
        return 0.0
    steer = -math.atan(wheelbase_m * curvature_1pm) / max_steer_angle_rad
    return -1.0 if steer < -1.0 else 1.0 if steer > 1.0 else steer
