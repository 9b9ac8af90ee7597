"""Control strategies (the rows of the paper's Table 2) behind one interface, and their registry.

"base" is PID only; the PPO strategies (curve, speed, hybrid) live in ``rl_strategies``.
Whatever the strategy, its command goes through :func:`safety_clamp` last.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol, runtime_checkable

from asildrive.control.lateral import LateralConfig, LateralController
from asildrive.control.longitudinal import LongitudinalConfig, LongitudinalController
from asildrive.errors import UserError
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


STRATEGIES: dict[str, Callable[..., ControlStrategy]] = {"base": BaseStrategy}


class UnknownStrategyError(UserError):
    """A strategy name that is not in :data:`STRATEGIES`."""

    def __init__(self, name: str) -> None:
        self.name = name
        super().__init__(f"unknown strategy {name!r} (choose from: {', '.join(STRATEGIES)})")


def make_strategy(name: str, **options: object) -> ControlStrategy:
    """A fresh strategy by its registry name (``base``, ``curve``, ``speed``, ``hybrid``);
    the RL ones take ``policies=`` (the folder of ``asildrive train`` outputs)."""
    factory = STRATEGIES.get(name)
    if factory is None:
        raise UnknownStrategyError(name)
    return factory(**options) if name != "base" else factory()


def _register_rl() -> None:
    from asildrive.control import rl_strategies as rl

    STRATEGIES.update(
        {"curve": rl.curve_strategy, "speed": rl.speed_strategy, "hybrid": rl.hybrid_strategy}
    )


_register_rl()
