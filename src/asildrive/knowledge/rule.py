"""The ``Rule`` model: a rule as loaded from the rule base (see ``rules.py`` for the format)."""

from __future__ import annotations

import dataclasses
import enum
from collections.abc import Mapping, Sequence
from typing import Any

from asildrive.errors import UserError
from asildrive.frozen import Label
from asildrive.knowledge.actions import Action
from asildrive.knowledge.expr import Node


@enum.unique
class Category(Label):
    TRAFFIC_SIGNALS = "traffic_signals"
    PEDESTRIANS = "pedestrians"
    CYCLISTS = "cyclists"
    WEATHER = "weather"
    NIGHT = "night"
    FOLLOWING_DISTANCE = "following_distance"
    INTERSECTIONS = "intersections"
    DEFENSIVE_DRIVING = "defensive_driving"
    SENSOR_DEGRADATION = "sensor_degradation"


@enum.unique
class Severity(Label):
    LOW = "low"
    MEDIUM = "medium"
    HIGH = "high"
    CRITICAL = "critical"

    @property
    def rank(self) -> int:
        return _SEVERITY_RANK[self]


_SEVERITY_RANK = {s: i for i, s in enumerate(Severity)}


@dataclasses.dataclass(frozen=True, slots=True)
class Provenance:
    source: str  # e.g. "llm" (generated offline) or "human"
    model: str  # the generating model, "" for a human-written rule
    reviewed: str  # who accepted it, e.g. "human"


@dataclasses.dataclass(frozen=True, slots=True)
class Rule:
    id: int
    name: str
    category: Category
    condition: str
    tree: Node
    action: Action
    severity: Severity
    rationale: str
    provenance: Provenance
    fires: tuple[Mapping[str, Any], ...]
    quiet: tuple[Mapping[str, Any], ...]
    file: str
    line: int

    @property
    def is_stop(self) -> bool:
        return self.action.is_stop

    def fields(self) -> set[str]:
        return self.tree.fields() | self.action.fields()


@dataclasses.dataclass(frozen=True, slots=True)
class RuleProblem:
    file: str
    line: int
    message: str

    def __str__(self) -> str:
        return f"{self.file}:{self.line}: {self.message}"


class RuleBaseError(UserError):
    """Raised by :func:`load_rules` when a rule base has problems."""

    def __init__(self, problems: Sequence[RuleProblem]) -> None:
        super().__init__("\n".join(str(p) for p in problems))
        self.problems = tuple(problems)
