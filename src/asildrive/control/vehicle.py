"""The kinematic-bicycle steering feed-forward (the vehicle constants live in ``defaults``)."""

from __future__ import annotations

import math

from asildrive.defaults import MAX_STEER_ANGLE_RAD, WHEELBASE_M

__all__ = ["MAX_STEER_ANGLE_RAD", "WHEELBASE_M", "steer_from_curvature"]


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
