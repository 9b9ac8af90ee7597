"""The rule base as data: loading, validation and the ``Rule`` model.

A rule file is YAML with a top-level ``rules:`` list. Each rule::

    - id: 53                        # sparse original numbering, 1..999
      name: heavy_rain_slow_down
      category: weather             # one of Category
      condition: "precipitation >= 60 and ego_speed_kmh > 15"
      action: {type: speed_factor, factor: 0.5}
      severity: high                # critical | high | medium | low
      rationale: One line saying why.
      provenance: {source: llm, model: claude-sonnet, reviewed: human}
      examples:
        fires: [{precipitation: 80, ego_speed_kmh: 30}]
        quiet: [{precipitation: 10, ego_speed_kmh: 30}]

Examples give values of registry fields (see :mod:`asildrive.knowledge.fields`); a field an
example leaves out takes its value in the default ``PerceptionState``; ``.nan`` means unknown.
Every problem is reported as ``file:line: message``; nothing in a file is ever executed.
"""

from __future__ import annotations

import dataclasses
import enum
import math
from collections.abc import Iterable, Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from asildrive.errors import UserError
from asildrive.frozen import Label
from asildrive.knowledge.actions import Action, parse_action
from asildrive.knowledge.expr import ConditionError, Node, parse_condition
from asildrive.knowledge.fields import BOOL, ENUM, FIELDS, NUMBER, valid_choices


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


REQUIRED_KEYS = (
    "id",
    "category",
    "condition",
    "action",
    "severity",
    "rationale",
    "provenance",
    "examples",
)
OPTIONAL_KEYS = ("name",)
MAX_RULE_ID = 999


class _LineDict(dict):
    """A mapping that remembers the line of itself and of each key's value."""

    line: int = 0
    key_lines: dict[str, int]


class _LineList(list):
    """A list that remembers the line of each item."""

    item_lines: list[int]


class _LineLoader(yaml.SafeLoader):
    def construct_sequence(self, node: yaml.SequenceNode, deep: bool = False) -> _LineList:
        items = _LineList(super().construct_sequence(node, deep=True))
        items.item_lines = [item.start_mark.line + 1 for item in node.value]
        return items

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> _LineDict:
        mapping = _LineDict(super().construct_mapping(node, deep=True))
        mapping.line = node.start_mark.line + 1
        mapping.key_lines = {
            str(k.value): v.start_mark.line + 1
            for k, v in node.value
            if isinstance(k, yaml.ScalarNode)
        }
        return mapping


_LineLoader.add_constructor(
    yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _LineLoader.construct_mapping
)
_LineLoader.add_constructor(
    yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _LineLoader.construct_sequence
)


def default_rule_files() -> list[Path]:
    """The shipped rule base, one YAML file per category."""
    folder = resources.files("asildrive.knowledge") / "rules"
    return sorted(Path(str(p)) for p in folder.iterdir() if str(p).endswith(".yaml"))


def _read_yaml(path: Path) -> tuple[Any, list[RuleProblem]]:
    name = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        return None, [RuleProblem(name, 1, f"cannot read file: {exc}")]
    try:
        return yaml.load(text, Loader=_LineLoader), []
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        line = mark.line + 1 if mark is not None else 1
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        return None, [RuleProblem(name, line, f"malformed YAML: {problem}")]


def check_rule_files(paths: Iterable[Path]) -> tuple[list[Rule], list[RuleProblem]]:
    """Parse and validate rule files; returns the good rules and every problem found."""
    rules: list[Rule] = []
    problems: list[RuleProblem] = []
    for path in paths:
        data, read_problems = _read_yaml(path)
        problems += read_problems
        if not read_problems:
            file_rules, file_problems = _rules_of(str(path), data)
            rules += file_rules
            problems += file_problems
    problems += _cross_checks(rules)
    return rules, problems


def load_rules(paths: Iterable[Path] | None = None) -> list[Rule]:
    """The validated rules of ``paths`` (default: the shipped base); raises on any problem."""
    rules, problems = check_rule_files(default_rule_files() if paths is None else paths)
    if problems:
        raise RuleBaseError(problems)
    return rules


def _rules_of(file: str, data: Any) -> tuple[list[Rule], list[RuleProblem]]:
    items = data.get("rules") if isinstance(data, Mapping) else None
    if not isinstance(items, list):
        line = getattr(data, "line", 1)
        return [], [RuleProblem(file, line, "expected a top-level 'rules:' list")]
    rules, problems = [], []
    lines = getattr(items, "item_lines", [1] * len(items))
    for item, line in zip(items, lines, strict=True):
        rule, item_problems = _rule_of(file, item, line)
        problems += item_problems
        if rule is not None:
            rules.append(rule)
    return rules, problems


def _rule_of(file: str, raw: Any, line: int) -> tuple[Rule | None, list[RuleProblem]]:
    if not isinstance(raw, _LineDict):
        return None, [RuleProblem(file, line, "each rule must be a mapping")]
    at = _Locator(file, raw)
    label = f"rule {raw.get('id', '?')}"
    msgs = [at.key(k, f"{label}: missing key {k!r}") for k in REQUIRED_KEYS if k not in raw]
    msgs += [
        at.key(k, f"{label}: unknown key {k!r} (allowed: {', '.join(REQUIRED_KEYS)}, name)")
        for k in raw
        if k not in REQUIRED_KEYS + OPTIONAL_KEYS
    ]
    if msgs:
        return None, msgs
    fields = _Fields(at, label)
    rule_id = fields.rule_id(raw["id"])
    category = fields.enum("category", Category)
    severity = fields.enum("severity", Severity)
    tree = fields.condition(raw["condition"])
    action = fields.action(raw["action"])
    rationale = fields.rationale(raw["rationale"])
    provenance = fields.provenance(raw["provenance"])
    fires, quiet = fields.examples(raw["examples"])
    if fields.problems:
        return None, fields.problems
    rule = Rule(
        rule_id,
        str(raw.get("name", f"rule_{rule_id}")),
        category,
        raw["condition"],
        tree,
        action,
        severity,
        rationale,
        provenance,
        fires,
        quiet,
        file,
        raw.line,
    )
    return rule, _example_problems(rule, at)


class _Locator:
    """Makes problems that point at the line of a rule or of one of its keys."""

    def __init__(self, file: str, raw: _LineDict) -> None:
        self.file, self.raw = file, raw

    def key(self, key: str, message: str) -> RuleProblem:
        return RuleProblem(self.file, self.raw.key_lines.get(key, self.raw.line), message)

    def example_line(self, key: str, n: int) -> int:
        """The line of example ``n`` of ``fires`` / ``quiet`` (else of ``examples:``)."""
        items = self.raw["examples"].get(key)
        lines = getattr(items, "item_lines", None)
        return lines[n] if lines else self.raw.key_lines.get("examples", self.raw.line)


class _Fields:
    """Validates one rule's fields, collecting problems."""

    def __init__(self, at: _Locator, label: str) -> None:
        self.at, self.label = at, label
        self.problems: list[RuleProblem] = []

    def fail(self, key: str, message: str) -> None:
        self.problems.append(self.at.key(key, f"{self.label}: {message}"))

    def rule_id(self, value: Any) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= MAX_RULE_ID:
            self.fail("id", f"id must be an integer in 1..{MAX_RULE_ID}")
            return 0
        return value

    def enum(self, key: str, cls: type[enum.Enum]) -> Any:
        value = self.at.raw[key]
        for member in cls:
            if member.value == value:
                return member
        self.fail(key, f"unknown {key} {value!r} (choose from: {', '.join(m.value for m in cls)})")
        return None

    def condition(self, text: Any) -> Node | None:
        try:
            return parse_condition(text if isinstance(text, str) else "")
        except ConditionError as exc:
            self.fail("condition", f"condition {exc}")
            return None

    def action(self, raw: Any) -> Action | None:
        action, problems = parse_action(raw)
        for problem in problems:
            self.fail("action", problem)
        return action

    def rationale(self, value: Any) -> str:
        if not isinstance(value, str) or not value.strip() or "\n" in value.strip():
            self.fail("rationale", "rationale must be one non-empty line")
            return ""
        return value.strip()

    def provenance(self, raw: Any) -> Provenance | None:
        if not isinstance(raw, Mapping) or not all(
            isinstance(raw.get(k), str) for k in ("source", "reviewed")
        ):
            self.fail("provenance", "provenance needs 'source' and 'reviewed' strings")
            return None
        return Provenance(raw["source"], str(raw.get("model", "")), raw["reviewed"])

    def examples(self, raw: Any) -> tuple[tuple, tuple]:
        if not isinstance(raw, Mapping):
            self.fail("examples", "examples must be a mapping with 'fires' and 'quiet' lists")
            return (), ()
        lists = []
        for key in ("fires", "quiet"):
            items = raw.get(key)
            if not isinstance(items, list) or not items:
                self.fail("examples", f"examples need at least one '{key}' state")
                items = []
            lists.append(tuple(self.example(item) for item in items))
        return lists[0], lists[1]

    def example(self, item: Any) -> Mapping[str, Any]:
        if not isinstance(item, Mapping):
            self.fail("examples", "an example must be a mapping of field: value")
            return {}
        return {name: self.example_value(name, value) for name, value in item.items()}

    def example_value(self, name: str, value: Any) -> Any:
        field = FIELDS.get(name)
        if field is None:
            self.fail("examples", f"example names unknown field {name!r}")
            return None
        if isinstance(value, float) and math.isnan(value):
            return None
        if field.kind == ENUM:
            return self._enum_value(field, name, value)
        ok = (
            isinstance(value, bool)
            if field.kind == BOOL
            else (isinstance(value, (int, float)) and not isinstance(value, bool))
        )
        if not ok:
            self.fail("examples", f"example value {value!r} for {name!r} must be {field.kind}")
            return None
        return float(value) if field.kind == NUMBER else value

    def _enum_value(self, field: Any, name: str, value: Any) -> Any:
        for member in field.enum:
            if member.value == value:
                return member
        self.fail(
            "examples",
            f"example value {value!r} for {name!r} is not one of {', '.join(valid_choices(field))}",
        )
        return None


def _example_problems(rule: Rule, at: _Locator) -> list[RuleProblem]:
    from asildrive.knowledge.engine import fires_on_facts  # engine imports this module

    problems = []
    for expected, key in ((True, "fires"), (False, "quiet")):
        for n, example in enumerate(getattr(rule, key)):
            if fires_on_facts(rule, example) != expected:
                verb = "did not fire" if expected else "fired"
                message = f"rule {rule.id}: example {key}[{n}] {verb}"
                problems.append(RuleProblem(at.file, at.example_line(key, n), message))
    return problems


def _cross_checks(rules: Sequence[Rule]) -> list[RuleProblem]:
    problems = []
    by_id: dict[int, Rule] = {}
    by_meaning: dict[str, Rule] = {}
    for rule in rules:
        first = by_id.setdefault(rule.id, rule)
        if first is not rule:
            problems.append(
                RuleProblem(
                    rule.file,
                    rule.line,
                    f"duplicate id {rule.id} (first defined at {first.file}:{first.line})",
                )
            )
        meaning = rule.tree.canonical() + "|" + rule.action.canonical()
        twin = by_meaning.setdefault(meaning, rule)
        if twin is not rule:
            problems.append(
                RuleProblem(
                    rule.file,
                    rule.line,
                    f"rule {rule.id} has the same condition and action as rule {twin.id}",
                )
            )
    return problems
