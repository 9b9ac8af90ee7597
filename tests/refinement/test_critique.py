"""Answer validation: the schema, weights in range, known names; anything else is rejected."""

from __future__ import annotations

import json
from typing import Any

import pytest

from asildrive.refinement.critique import WEIGHT_RANGE, parse_answer
from asildrive.refinement.errors import AnswerError
from asildrive.rl.rewards.version import load_version

V0 = load_version("v0")
GOOD: dict[str, Any] = {
    "worst_problem": "curve_tracking",
    "root_cause": "",
    "reward_adjustments": {
        "lane_keeping": 0.75,
        "smoothness": 0.8,
        "curve_tracking": 0.85,
        "safety": 1.0,
        "progress": 0.25,
    },
    "parameter_adjustments": {"progress": {"per_m": 1.5}},
    "priority_fixes": ["Penalise oscillation in curves."],
    "summary": "short",
}


def _with(**changes: Any) -> str:
    data = json.loads(json.dumps(GOOD))
    for key, value in changes.items():
        if value is None:
            data.pop(key)
        else:
            data[key] = value
    return json.dumps(data)


def test_a_good_answer_is_accepted() -> None:
    c = parse_answer(json.dumps(GOOD), V0)
    assert c.weights["progress"] == 0.25 and c.params == {"progress": {"per_m": 1.5}}
    assert c.priority_fixes == ("Penalise oscillation in curves.",)
    assert parse_answer("```json\n" + json.dumps(GOOD) + "\n```", V0) == c


def test_root_cause_instead_of_worst_problem_and_no_summary() -> None:
    c = parse_answer(_with(worst_problem=None, root_cause="scale", summary=None), V0)
    assert c.root_cause == "scale" and c.summary == ""


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("", "empty answer"),
        ("not json at all", "malformed JSON"),
        (json.dumps(GOOD)[:-40], "truncated?"),
        ("[1, 2]", "one JSON object"),
        (_with(extra=1), "unknown key 'extra'"),
        (_with(worst_problem="", root_cause=""), "neither"),
        (_with(priority_fixes=None), "missing key 'priority_fixes'"),
        (_with(priority_fixes="fix it"), "'priority_fixes' must be a list"),
    ],
)
def test_malformed_answers_are_rejected(text: str, reason: str) -> None:
    with pytest.raises(AnswerError, match=reason.replace("?", r"\?").replace("(", r"\(")):
        parse_answer(text, V0)


def _weights(**changes: Any) -> dict[str, Any]:
    weights: dict[str, Any] = dict(GOOD["reward_adjustments"])
    for key, value in changes.items():
        if value is None:
            weights.pop(key)
        else:
            weights[key] = value
    return weights


@pytest.mark.parametrize(
    ("weights", "reason"),
    [
        (_weights(progress=WEIGHT_RANGE[1] + 0.5), "out of range"),
        (_weights(safety=-0.1), "out of range"),
        (_weights(progress="0.25"), "must be a number"),
        (_weights(progress=True), "must be a number"),
        (_weights(progress=float("nan")), "must be a number"),
        (_weights(progress=None), "misses a weight for 'progress'"),
        (_weights(comfort=0.5), "unknown reward group 'comfort'"),
        ("0.5", "must map each"),
    ],
)
def test_weights_out_of_range_or_unknown_are_rejected(weights: Any, reason: str) -> None:
    with pytest.raises(AnswerError, match=reason):
        parse_answer(_with(reward_adjustments=weights), V0)


@pytest.mark.parametrize(
    ("params", "reason"),
    [
        ({"no_such_term": {"k": 1}}, "unknown reward term 'no_such_term'"),
        ({"jerk_capped": {"max_jerk": 0.5}}, "not in v0"),
        ({"progress": {"speed": 1.0}}, "has no parameter 'speed'"),
        ({"progress": {"per_m": 1e6}}, "out of range"),
        ({"progress": 2}, "must map parameters"),
    ],
)
def test_parameters_of_unknown_terms_are_rejected(params: Any, reason: str) -> None:
    with pytest.raises(AnswerError, match=reason):
        parse_answer(_with(parameter_adjustments=params), V0)
