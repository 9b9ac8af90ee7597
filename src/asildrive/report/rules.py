"""Rule texts for the report tables (the shipped rule base, loaded once)."""

from __future__ import annotations

import functools
from typing import Any


@functools.cache
def rule_texts() -> dict[int, Any]:
    """id -> Rule of the shipped base ({} if it cannot be loaded: the table says 'unknown')."""
    from asildrive.knowledge.rules import default_engine

    return {r.id: r for r in default_engine().rules}


def describe(rule_id: int) -> tuple[str, str, str]:
    """(category, action type, rationale) of a rule id; placeholders for an unknown id."""
    rule = rule_texts().get(rule_id)
    if rule is None:
        return "?", "?", "not in the shipped rule base"
    return rule.category.value, rule.action.type, rule.rationale
