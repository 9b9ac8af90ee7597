"""Switching between PID and RL steering at curve entry and exit: hysteresis on ``is_curve`` and
a rate-limited blend factor, the same object in training (the curve environment) and at run time
(the Curve and Hybrid strategies), so the steering command never jumps at a curve boundary."""

from __future__ import annotations

import dataclasses


@dataclasses.dataclass(frozen=True)
class BlendConfig:
    enter_ticks: int = 2  # consecutive curve ticks before RL takes over (0.1 s)
    exit_ticks: int = 10  # consecutive straight ticks before PID takes back (0.5 s)
    rate_per_tick: float = 0.1  # blend change per tick: a full handover takes 0.5 s
    straight_share: float = 0.0  # RL share on straights (Hybrid uses 0.3: PID + RL)


class CurveBlend:
    """``alpha`` in [straight_share, 1]: the share of the RL steer in the command."""

    def __init__(self, config: BlendConfig | None = None) -> None:
        self.config = config or BlendConfig()
        self.reset()

    def reset(self) -> None:
        self.in_curve = False
        self._streak = 0
        self.alpha = self.config.straight_share

    def update(self, is_curve: bool) -> float:
        c = self.config
        self._streak = self._streak + 1 if is_curve != self.in_curve else 0
        if self._streak >= (c.enter_ticks if is_curve else c.exit_ticks):
            self.in_curve, self._streak = is_curve, 0
        goal = 1.0 if self.in_curve else c.straight_share
        step = max(min(goal - self.alpha, c.rate_per_tick), -c.rate_per_tick)
        self.alpha += step
        return self.alpha

    def mix(self, pid_steer: float, rl_steer: float) -> float:
        return (1.0 - self.alpha) * pid_steer + self.alpha * rl_steer
