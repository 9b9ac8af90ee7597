"""What every agent is: a pure function of (PerceptionState, its own memory, its config)."""

from __future__ import annotations

from typing import Protocol

from asildrive.messages import AgentName, Asil, PerceptionState, Recommendation
from asildrive.numeric import clamp, finite_or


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


class LimitConfig(Protocol):
    fallback_speed_limit_kmh: float
    max_speed_limit_kmh: float


def speed_limit_kmh(raw_kmh: float, config: LimitConfig) -> float:
    """The reported limit (km/h), the fallback when unknown, within [0, max_speed_limit_kmh]."""
    return clamp(
        finite_or(raw_kmh, config.fallback_speed_limit_kmh), 0.0, config.max_speed_limit_kmh
    )
