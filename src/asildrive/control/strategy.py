"""Control strategies (the rows of the paper's Table 2) behind one interface.

"base" is PID only; the PPO strategies (curve, speed, hybrid) live in ``rl_strategies``; the
registry by name in ``registry``.
Whatever the strategy, its command goes through :func:`safety_clamp` last.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

from asildrive.control.lateral import LateralConfig, LateralController
from asildrive.control.longitudinal import LongitudinalConfig, LongitudinalController
from asildrive.messages import ControlCommand, Decision, PerceptionState


@runtime_checkable
class ControlStrategy(Protocol):
    """Turns a Decision into actuator commands; holds its own controller state."""

    name: str

    def control(self, decision: Decision, state: PerceptionState, dt: float) -> ControlCommand:
        """The command for this tick (``dt`` in s); finite values in range for any input."""
        ...

    def reset(self) -> None:
        """Forget controller state (new episode)."""
        ...


class BaseStrategy:
    """Table 2 "Base": PID steering on the lateral error and PID speed tracking."""

    __slots__ = ("lateral", "longitudinal", "name")

    def __init__(
        self,
        lateral: LateralConfig | None = None,
        longitudinal: LongitudinalConfig | None = None,
    ) -> None:
        self.name = "base"
        self.lateral = LateralController(lateral)
        self.longitudinal = LongitudinalController(longitudinal)

    def control(self, decision: Decision, state: PerceptionState, dt: float) -> ControlCommand:
        steer = self.lateral.update(state, decision.steering_offset_m, dt)
        throttle, brake = self.longitudinal.update(state, decision, dt)
        return ControlCommand(throttle=throttle, brake=brake, steer=steer, source=self.name)

    def reset(self) -> None:
        self.lateral.reset()
        self.longitudinal.reset()
