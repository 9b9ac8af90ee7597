"""Which agents the orchestrator runs: each with its name, ASIL and base weight (paper 3.3).

Adding an agent is a module in ``agents/`` with a class that follows the ``Agent`` protocol,
and an :class:`AgentSpec` in the orchestrator's config (``OrchestratorConfig(agents=...)``);
the orchestrator, the arbiter and the reports handle any number of agents.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence

from asildrive.agents.base import Agent
from asildrive.agents.behavior import BehaviorAgent
from asildrive.agents.planning import PlanningAgent
from asildrive.agents.safety import SafetyAgent
from asildrive.agents.situation import SituationAgent
from asildrive.knowledge.engine import RuleEngine
from asildrive.messages import AgentName, Asil


@dataclasses.dataclass(frozen=True)
class AgentContext:
    """What an agent may be built from: the episode seed and the rule base (None: shipped)."""

    seed: int = 0
    rules: RuleEngine | None = None


@dataclasses.dataclass(frozen=True)
class AgentSpec:
    """One agent of the orchestrator. ``build`` makes the agent from the context; the spec's
    ``asil`` is the level the agent advises at (its ASIL multiplier in the fusion)."""

    name: str
    asil: Asil
    base_weight: float  # w_base of the fusion
    build: Callable[[AgentContext], Agent]

    def make(self, context: AgentContext) -> Agent:
        agent = self.build(context)
        agent.name, agent.asil = self.name, self.asil
        return agent


def _safety(context: AgentContext) -> Agent:
    return SafetyAgent(engine=context.rules)


def _situation(context: AgentContext) -> Agent:
    return SituationAgent()


def _planning(context: AgentContext) -> Agent:
    return PlanningAgent(seed=context.seed)


def _behavior(context: AgentContext) -> Agent:
    return BehaviorAgent()


# paper 3.3: base agent weights (Safety 2.5, Situation 1.5, Planning 1.2, Behavior 0.8) and
# the agents' ASILs (D, C, B, A)
DEFAULT_AGENTS: tuple[AgentSpec, ...] = (
    AgentSpec(AgentName.SAFETY, Asil.D, 2.5, _safety),
    AgentSpec(AgentName.SITUATION, Asil.C, 1.5, _situation),
    AgentSpec(AgentName.PLANNING, Asil.B, 1.2, _planning),
    AgentSpec(AgentName.BEHAVIOR, Asil.A, 0.8, _behavior),
)


def base_weights(specs: Sequence[AgentSpec]) -> dict[str, float]:
    """``w_base`` by agent name."""
    return {s.name: s.base_weight for s in specs}


def check_roster(specs: Sequence[AgentSpec], roles: Sequence[str]) -> None:
    """Names are unique and every role is held by a configured agent."""
    names = [s.name for s in specs]
    if len(set(names)) != len(names):
        raise ValueError(f"agent names must be unique: {names}")
    missing = [r for r in roles if r not in names]
    if missing:
        raise ValueError(f"no configured agent for role(s) {missing} (agents: {names})")
