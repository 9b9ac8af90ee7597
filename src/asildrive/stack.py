"""The runtime decision stack: PerceptionState -> Decision -> ControlCommand, safety clamp last.

This is the part of a tick that does not depend on a simulator; the episode loop of a world
backend calls :meth:`DecisionStack.step` once per tick.
"""

from __future__ import annotations

from asildrive.control.clamp import safety_clamp
from asildrive.control.registry import make_strategy
from asildrive.control.strategy import ControlStrategy
from asildrive.defaults import TICK_S
from asildrive.messages import ControlCommand, Decision, PerceptionState
from asildrive.orchestrator.orchestrator import Orchestrator


class DecisionStack:
    def __init__(
        self,
        orchestrator: Orchestrator | None = None,
        strategy: ControlStrategy | str = "base",
        *,
        seed: int = 0,
    ) -> None:
        self.orchestrator = orchestrator or Orchestrator(seed=seed)
        self.strategy = make_strategy(strategy) if isinstance(strategy, str) else strategy

    def step(self, state: PerceptionState, dt: float = TICK_S) -> tuple[Decision, ControlCommand]:
        """One full tick: decide, control, clamp."""
        decision = self.orchestrator.tick(state)
        command = self.strategy.control(decision, state, dt)
        return decision, safety_clamp(command, decision, state.ego_speed_kmh)

    def reset(self) -> None:
        self.orchestrator.reset()
        self.strategy.reset()
