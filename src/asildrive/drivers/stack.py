"""The decision stack as a driver: the paper's agents, orchestrator and a control strategy,
built from a :class:`StackConfig` (strategy, rules on or off, rule files, agents)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

from asildrive.control.registry import make_strategy
from asildrive.knowledge.engine import RuleEngine
from asildrive.knowledge.rules import load_rules
from asildrive.messages import ControlCommand, Decision, PerceptionState, RouteView
from asildrive.orchestrator.orchestrator import Orchestrator, OrchestratorConfig
from asildrive.stack import DecisionStack


@dataclasses.dataclass(frozen=True)
class StackConfig:
    """``strategy``: a row of the paper's Table 2 (base, curve, speed, hybrid); ``rules``: the
    common-sense rule base on or off; ``rule_files``: another rule base (default: the shipped
    one); ``policies``: the PPO checkpoints of the RL strategies; ``orchestrator``: its config,
    agents included (a fifth agent is an entry in ``orchestrator.agents``)."""

    strategy: str = "base"
    rules: bool = True
    rule_files: tuple[Path, ...] = ()
    policies: Any = None
    orchestrator: OrchestratorConfig = dataclasses.field(default_factory=OrchestratorConfig)

    def check(self) -> None:
        """Fail early on a mistake a user made (an unknown strategy), before any SUMO starts."""
        make_strategy(self.strategy)


class StackDriver:
    """The orchestrated stack behind the driver slot."""

    def __init__(self, config: StackConfig | None = None, name: str = "stack") -> None:
        self.name = name
        self.stack_config = c = config or StackConfig()
        c.check()
        self.config: dict[str, Any] = {
            "strategy": c.strategy,
            "rules": c.rules,
            "rule_files": [str(p) for p in c.rule_files],
            "agents": [
                {"name": str(s.name), "asil": s.asil.value, "base_weight": s.base_weight}
                for s in c.orchestrator.agents
            ],
        }
        self._engine = self._rules(c)
        self._seed: int | None = None
        self.stack: DecisionStack | None = None

    @staticmethod
    def _rules(c: StackConfig) -> RuleEngine | None:
        if not c.rules:
            return RuleEngine([])
        return RuleEngine(load_rules(c.rule_files)) if c.rule_files else None

    def reset(self, seed: int) -> None:
        if self.stack is None or seed != self._seed:
            c = self.stack_config
            options = {} if c.strategy == "base" else {"policies": c.policies}
            orchestrator = Orchestrator(c.orchestrator, seed=seed, rules=self._engine)
            strategy = make_strategy(c.strategy, **options)
            self.stack, self._seed = DecisionStack(orchestrator, strategy), seed
        self.stack.reset()

    def step(self, state: PerceptionState, route: RouteView) -> tuple[Decision, ControlCommand]:
        assert self.stack is not None, "call reset(seed) first"
        return self.stack.step(state)
