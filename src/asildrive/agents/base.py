"""What every agent is: a pure function of (PerceptionState, its own memory, its config)."""

from __future__ import annotations

from typing import Protocol

from asildrive.messages import AgentName, Asil, PerceptionState, Recommendation


class Agent(Protocol):
    """An agent owns its config and a small memory; ``recommend`` is called once per tick."""

    name: AgentName
    asil: Asil

    def recommend(self, state: PerceptionState) -> Recommendation:
        """Advice for this tick. Must return finite numbers for any input, NaN included."""
        ...

    def reset(self) -> None:
        """Forget the memory (new episode)."""
        ...
