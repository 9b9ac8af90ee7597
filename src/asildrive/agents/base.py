"""What every agent is: a pure function of (PerceptionState, its own memory, its config), and
the typed assessments the arbiter reads from the agents that hold a role in its cascade."""

from __future__ import annotations

from typing import Protocol

from asildrive.frozen import frozen
from asildrive.knowledge.engine import RuleEvaluation
from asildrive.messages import (
    Asil,
    OddStatus,
    PerceptionState,
    Recommendation,
    SafeState,
    TtcSource,
    TtcTier,
)
from asildrive.numeric import clamp, finite_or


class Agent(Protocol):
    """An agent owns its config and a small memory; ``recommend`` is called once per tick.
    ``name`` is its key in the fusion weights and the trace; ``asil`` its level, which the
    orchestrator sets from the agent's entry in its config."""

    name: str
    asil: Asil

    def recommend(self, state: PerceptionState) -> Recommendation:
        """Advice for this tick. Must return finite numbers for any input, NaN included."""
        ...

    def reset(self) -> None:
        """Forget the memory (new episode)."""
        ...


@frozen
class SafetyAssessment:
    """What the Safety role computed this tick: the arbiter's emergency checks, the speed
    envelope and the safe state read these typed fields."""

    ttc_s: float
    ttc_source: TtcSource
    closing_speed_mps: float
    ttc_tier: TtcTier
    emergency_brake_distance_m: float
    r_collision: float
    holistic_risk: float
    safe_state: SafeState
    rules: RuleEvaluation
    # the free space ahead needed to stop behind what the front distance measures, at full
    # braking: ``v t_r + max(0, v^2 - v_front^2) / (2 mu g eta) + margin`` (v_front: its speed
    # over ground, 0 for a standing obstacle); the paper's distance risk uses the ego-only
    # ``emergency_brake_distance_m``, the arbiter's emergency check this one
    closing_brake_distance_m: float = 0.0


class SafetyRole(Agent, Protocol):
    """The agent whose assessment drives the emergency checks and the speed envelope (Safety).
    ``rules_state`` is the raw input, so unknown values still reach the stop rules."""

    def assess(
        self, state: PerceptionState, rules_state: PerceptionState | None = None
    ) -> SafetyAssessment: ...

    def recommendation(self, state: PerceptionState, a: SafetyAssessment) -> Recommendation: ...


class OddRole(Agent, Protocol):
    """The agent whose ODD class the decision reports (Situation): valid after ``recommend``."""

    @property
    def odd_status(self) -> OddStatus: ...


class LimitConfig(Protocol):
    fallback_speed_limit_kmh: float
    max_speed_limit_kmh: float


def speed_limit_kmh(raw_kmh: float, config: LimitConfig) -> float:
    """The reported limit (km/h), the fallback when unknown, within [0, max_speed_limit_kmh]."""
    return clamp(
        finite_or(raw_kmh, config.fallback_speed_limit_kmh), 0.0, config.max_speed_limit_kmh
    )
