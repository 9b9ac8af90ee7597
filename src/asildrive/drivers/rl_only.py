"""``rl-only``: the PPO curve and speed policies alone, no agents and no rules (a baseline).

The policies drive toward the speed limit on the route's lane (the Hybrid strategy of the
paper's Table 2, fed a plain target instead of the orchestrator's decision); the safety clamp
still runs last, as it does for the stack. Without checkpoints it falls back to PID and says
so in every command's notes.
"""

from __future__ import annotations

from typing import Any

from asildrive.control.clamp import safety_clamp
from asildrive.control.rl_strategies import hybrid_strategy
from asildrive.defaults import TICK_S, UNKNOWN_SPEED_LIMIT_KMH
from asildrive.drivers.base import driver_decision
from asildrive.messages import ControlCommand, Decision, PerceptionState, RouteView
from asildrive.numeric import finite_or


class RlOnlyDriver:
    """Hybrid PPO control toward the speed limit; nothing decides but the policies."""

    def __init__(self, policies: Any = None, name: str = "rl-only") -> None:
        self.name = name
        self.config: dict[str, Any] = {"strategy": "hybrid", "agents": [], "rules": False}
        self.strategy = hybrid_strategy(policies)
        self.config["warnings"] = list(self.strategy.warnings)
        self._tick = 0

    def reset(self, seed: int) -> None:
        self.strategy.reset()
        self._tick = 0

    def step(self, state: PerceptionState, route: RouteView) -> tuple[Decision, ControlCommand]:
        limit = finite_or(state.road.speed_limit_kmh, UNKNOWN_SPEED_LIMIT_KMH)
        decision = driver_decision(
            self.name,
            state,
            self._tick,
            target_speed_kmh=max(limit, 0.0),
            stop=False,
            reasoning=(f"policies toward the limit {limit:.0f} km/h",),
        )
        self._tick += 1
        command = self.strategy.control(decision, state, TICK_S)
        return decision, safety_clamp(command, decision, state.ego_speed_kmh)
