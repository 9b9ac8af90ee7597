"""Evaluate every rule against a PerceptionState and pick the most critical one.

Each condition is parsed once and typed; the whole rule base is compiled into one function over
a facts vector (one slot per registry field the rule base reads), called once a tick. A NaN fact
is *unknown*: a rule whose condition comes out unknown fires if its action is a stop (unknown
never silences a stop rule) and stays quiet otherwise. Criticality orders triggered rules by
(emergency stop, stop, severity, lower target speed, lower id); the Safety agent acts on the
first. The speed envelope of the tick is the tightest target of *all* triggered rules, so no
triggered rule is ever silenced by another.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from asildrive.frozen import frozen
from asildrive.knowledge.actions import Effect, compile_action
from asildrive.knowledge.expr import compile_rule_base
from asildrive.knowledge.fields import BOOL, FIELDS, NUMBER, scene_facts
from asildrive.knowledge.rule import Rule, Severity
from asildrive.messages import DrivingMode, PerceptionState


@frozen
class Triggered:
    """One rule that fired this tick."""

    rule_id: int
    severity: Severity
    effect: Effect
    on_unknown: bool  # fired because its condition was unknown (fail-safe)
    rationale: str

    def criticality(self) -> tuple:
        e = self.effect
        return (e.emergency, e.stop, self.severity.rank, -e.target_speed_kmh, -self.rule_id)


@frozen
class RuleEvaluation:
    triggered: tuple[Triggered, ...]
    governing: Triggered | None
    speed_envelope_kmh: float  # tightest target of all triggered rules (inf: none)
    stop: bool
    emergency: bool
    offset_m: float
    mode: DrivingMode

    @property
    def rule_ids(self) -> tuple[int, ...]:
        return tuple(t.rule_id for t in self.triggered)


# no rule fired
QUIET = RuleEvaluation((), None, math.inf, False, False, 0.0, DrivingMode.NORMAL)


@dataclasses.dataclass(frozen=True, slots=True)
class _Compiled:
    rule: Rule
    effect: Callable[[Sequence[Any]], Effect]


class RuleEngine:
    """A compiled rule base; ``evaluate`` is the per-tick entry point."""

    def __init__(self, rules: Sequence[Rule]) -> None:
        names = sorted(set().union(*(r.fields() for r in rules)) if rules else {"speed_limit_kmh"})
        self.rules = tuple(rules)
        self.field_names = tuple(names)
        self._index = {name: i for i, name in enumerate(names)}
        self._readers = tuple(FIELDS[name].read for name in names)
        self._kinds = tuple(FIELDS[name].kind for name in names)
        self._compiled = tuple(_Compiled(r, compile_action(r.action, self._index)) for r in rules)
        self._rule_base = compile_rule_base(
            [r.tree for r in rules], [r.is_stop for r in rules], self._index
        )

    def facts(self, state: PerceptionState) -> list[Any]:
        """The facts vector of ``state``: Python floats and bools, NaN becomes ``None``."""
        scene = scene_facts(state)
        values = []
        for read, kind in zip(self._readers, self._kinds, strict=True):
            try:
                v = read(state, scene)
                if v is None or v != v:
                    v = None  # NaN -> unknown
                elif kind == NUMBER:
                    v = float(v)  # a numpy scalar's comparisons give numpy bools, not True
                elif kind == BOOL:
                    v = bool(v)
            except (TypeError, ValueError, AttributeError):
                v = None
            values.append(v)
        return values

    def facts_from_mapping(self, values: Mapping[str, Any]) -> list[Any]:
        """A facts vector from field values over the default state (rule examples, tests)."""
        base = self.facts(PerceptionState())
        for name, value in values.items():
            if name in self._index:
                base[self._index[name]] = value
        return base

    def evaluate(self, state: PerceptionState) -> RuleEvaluation:
        return self.evaluate_facts(self.facts(state))

    def evaluate_facts(self, facts: Sequence[Any]) -> RuleEvaluation:
        triggered = []
        for i, unknown in self._rule_base(facts):
            c = self._compiled[i]
            r = c.rule
            triggered.append(Triggered(r.id, r.severity, c.effect(facts), unknown, r.rationale))
        return _summarise(triggered) if triggered else QUIET


def _summarise(triggered: list[Triggered]) -> RuleEvaluation:
    governing = max(triggered, key=Triggered.criticality)
    effects = [t.effect for t in triggered]
    offset = max((e.offset_m for e in effects), key=abs)
    mode = max((e.mode for e in effects), key=lambda m: m.rank)
    return RuleEvaluation(
        triggered=tuple(triggered),
        governing=governing,
        speed_envelope_kmh=min(e.target_speed_kmh for e in effects),
        stop=any(e.stop for e in effects),
        emergency=any(e.emergency for e in effects),
        offset_m=offset,
        mode=mode,
    )


def fires_on_facts(rule: Rule, values: Mapping[str, Any]) -> bool:
    """Whether ``rule`` fires on a state given as field values (used for rule examples)."""
    engine = RuleEngine([rule])
    return bool(engine.evaluate_facts(engine.facts_from_mapping(values)).triggered)
