"""Control: strategies that turn a Decision into a ControlCommand, and the safety clamp."""

from __future__ import annotations

from asildrive.control.clamp import EMERGENCY_BRAKE, MIN_STOP_BRAKE, safety_clamp
from asildrive.control.lateral import LateralConfig, LateralController
from asildrive.control.longitudinal import LongitudinalConfig, LongitudinalController
from asildrive.control.pid import PID
from asildrive.control.registry import STRATEGIES, UnknownStrategyError, make_strategy
from asildrive.control.strategy import BaseStrategy, ControlStrategy
from asildrive.control.vehicle import MAX_STEER_ANGLE_RAD, WHEELBASE_M, steer_from_curvature

__all__ = [
    "EMERGENCY_BRAKE",
    "MAX_STEER_ANGLE_RAD",
    "MIN_STOP_BRAKE",
    "PID",
    "STRATEGIES",
    "WHEELBASE_M",
    "BaseStrategy",
    "ControlStrategy",
    "LateralConfig",
    "LateralController",
    "LongitudinalConfig",
    "LongitudinalController",
    "UnknownStrategyError",
    "make_strategy",
    "safety_clamp",
    "steer_from_curvature",
]
