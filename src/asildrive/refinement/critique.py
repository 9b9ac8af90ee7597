"""The structured answer a reward critique must give, and its validation.

An answer is one JSON object::

    {"worst_problem": "curve_tracking",            # and/or "root_cause": "..."
     "reward_adjustments": {"lane_keeping": 0.75, "smoothness": 0.80, "curve_tracking": 0.85,
                            "safety": 1.00, "progress": 0.25},
     "parameter_adjustments": {"progress": {"per_m": 1.0}},   # optional, the parent's terms only
     "priority_fixes": ["...", "..."],
     "summary": "..."}                                         # optional

Every group weight must be given and lie in :data:`WEIGHT_RANGE`; a parameter must belong to a
term of the parent version and lie in :data:`PARAM_RANGE`. Anything else (unknown keys or
names, a missing weight, a string for a number, malformed or truncated JSON) raises
:class:`AnswerError` naming the first reason; such an answer is never applied.
"""

from __future__ import annotations

import dataclasses
import inspect
import json
import math
import re
from collections.abc import Mapping
from typing import Any

from asildrive.refinement.errors import AnswerError
from asildrive.rl.rewards.terms import GROUPS, TERMS
from asildrive.rl.rewards.version import RewardVersion

WEIGHT_RANGE = (0.0, 2.0)
PARAM_RANGE = (0.0, 100.0)
MAX_FIXES = 10
MAX_TEXT = 4000
KEYS = (
    "worst_problem",
    "root_cause",
    "reward_adjustments",
    "parameter_adjustments",
    "priority_fixes",
    "summary",
)
_FENCE = re.compile(r"^\s*```(?:json)?\s*\n(.*?)\n?```\s*$", re.DOTALL)


@dataclasses.dataclass(frozen=True)
class Critique:
    """A validated answer."""

    worst_problem: str
    root_cause: str
    weights: Mapping[str, float]
    params: Mapping[str, Mapping[str, float]]
    priority_fixes: tuple[str, ...]
    summary: str

    def to_data(self) -> dict[str, Any]:
        """The answer as plain data, in the schema's key order."""
        return {
            "worst_problem": self.worst_problem,
            "root_cause": self.root_cause,
            "reward_adjustments": dict(self.weights),
            "parameter_adjustments": {t: dict(p) for t, p in self.params.items()},
            "priority_fixes": list(self.priority_fixes),
            "summary": self.summary,
        }


def parse_answer(text: str, parent: RewardVersion) -> Critique:
    """The validated critique in ``text``; raises :class:`AnswerError` with the reason."""
    return validate(load_json(text), parent)


def load_json(text: str) -> Any:
    """JSON from an answer (a fenced ```json block is accepted)."""
    if not isinstance(text, str) or not text.strip():
        raise AnswerError("empty answer")
    fenced = _FENCE.match(text)
    body = fenced.group(1) if fenced else text.strip()
    try:
        return json.loads(body)
    except json.JSONDecodeError as exc:
        cut = body.startswith(("{", "[")) and not body.rstrip().endswith(("}", "]"))
        hint = " (truncated?)" if cut else ""
        raise AnswerError(f"malformed JSON at character {exc.pos}: {exc.msg}{hint}") from None


def validate(data: Any, parent: RewardVersion) -> Critique:
    """A :class:`Critique` from parsed JSON, checked against ``parent``'s terms."""
    if not isinstance(data, Mapping):
        raise AnswerError("the answer must be one JSON object")
    unknown = [k for k in data if k not in KEYS]
    if unknown:
        raise AnswerError(f"unknown key {unknown[0]!r} (allowed: {', '.join(KEYS)})")
    worst, cause = _text(data, "worst_problem"), _text(data, "root_cause")
    if not (worst or cause):
        raise AnswerError("the answer names neither a 'worst_problem' nor a 'root_cause'")
    if "priority_fixes" not in data:
        raise AnswerError("missing key 'priority_fixes'")
    return Critique(
        worst,
        cause,
        weights(data.get("reward_adjustments")),
        params(data.get("parameter_adjustments") or {}, parent),
        _fixes(data["priority_fixes"]),
        _text(data, "summary"),
    )


def weights(raw: Any) -> dict[str, float]:
    """The five group weights, each in :data:`WEIGHT_RANGE`."""
    if not isinstance(raw, Mapping):
        raise AnswerError(f"'reward_adjustments' must map each of {', '.join(GROUPS)} to a weight")
    for name in raw:
        if name not in GROUPS:
            raise AnswerError(f"unknown reward group {name!r} (known: {', '.join(GROUPS)})")
    missing = [g for g in GROUPS if g not in raw]
    if missing:
        raise AnswerError(f"'reward_adjustments' misses a weight for {missing[0]!r}")
    return {g: _number(raw[g], f"weight {g}", WEIGHT_RANGE) for g in GROUPS}


def params(raw: Any, parent: RewardVersion) -> dict[str, dict[str, float]]:
    """Parameter changes of ``parent``'s terms, each in :data:`PARAM_RANGE`."""
    if not isinstance(raw, Mapping):
        raise AnswerError("'parameter_adjustments' must map term names to {parameter: value}")
    own = [t.name for t in parent.terms]
    result: dict[str, dict[str, float]] = {}
    for term, values in raw.items():
        if term not in TERMS:
            raise AnswerError(f"unknown reward term {term!r} (known: {', '.join(sorted(TERMS))})")
        if term not in own:
            raise AnswerError(
                f"term {term!r} is not in {parent.name} (its terms: {', '.join(own)}); "
                "adding a term is a structural change for a priority fix"
            )
        if not isinstance(values, Mapping) or not values:
            raise AnswerError(f"'parameter_adjustments.{term}' must map parameters to numbers")
        allowed = [p for p in inspect.signature(TERMS[term][1]).parameters if p != "c"]
        for key in values:
            if key not in allowed:
                raise AnswerError(
                    f"term {term!r} has no parameter {key!r} (takes: {', '.join(allowed) or '-'})"
                )
        result[term] = {k: _number(v, f"{term}.{k}", PARAM_RANGE) for k, v in values.items()}
    return result


def _number(value: Any, what: str, bounds: tuple[float, float]) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise AnswerError(f"{what} must be a number, got {value!r}")
    low, high = bounds
    if not low <= value <= high:
        raise AnswerError(f"{what} = {value} is out of range [{low}, {high}]")
    return float(value)


def _text(data: Mapping[str, Any], key: str) -> str:
    value = data.get(key, "")
    if value is None:
        return ""
    if not isinstance(value, str) or len(value) > MAX_TEXT:
        raise AnswerError(f"{key!r} must be a string of at most {MAX_TEXT} characters")
    return value.strip()


def _fixes(raw: Any) -> tuple[str, ...]:
    ok = isinstance(raw, list) and all(isinstance(f, str) and f.strip() for f in raw)
    if not ok or len(raw) > MAX_FIXES or any(len(f) > MAX_TEXT for f in raw):
        raise AnswerError(f"'priority_fixes' must be a list of at most {MAX_FIXES} short strings")
    return tuple(f.strip() for f in raw)
