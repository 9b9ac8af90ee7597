"""Knowledge test helpers: small rule files in tmp_path (never the shipped base)."""

from __future__ import annotations

import itertools
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml

from asildrive.knowledge.rules import Rule, load_rules

DEFAULTS: dict[str, Any] = {
    "category": "weather",
    "severity": "medium",
    "rationale": "A test rule.",
    "provenance": {"source": "human", "model": "", "reviewed": "human"},
}


@pytest.fixture
def make_rules(tmp_path: Path) -> Callable[..., list[Rule]]:
    """``make_rules(rule, ...)``: write the rules (defaults filled) to one file and load them."""
    counter = itertools.count()

    def make(*specs: dict[str, Any]) -> list[Rule]:
        path = tmp_path / f"rules_{next(counter)}.yaml"
        rules = [{**DEFAULTS, **spec} for spec in specs]
        path.write_text(yaml.safe_dump({"rules": rules}, sort_keys=False), encoding="utf-8")
        return load_rules([path])

    return make
