"""A deterministic analyzer of the summary that answers in the critique schema. Not an LLM.

It scores five problems from the summary (curve oscillation rate, steering change per step,
lane error, share of runs without progress, collision share), names the worst, moves the worst
group's weight up by :data:`STEP` and the weights of groups without a problem down by half a
step, and lists fixes as notes. The same summary always gives the same answer. It is the
default provider when no API key is configured, so the loop runs end to end without a network.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

from asildrive.refinement.critique import WEIGHT_RANGE
from asildrive.refinement.errors import ProviderError
from asildrive.refinement.providers.base import Answer, Request
from asildrive.rl.rewards.terms import GROUPS

STEP = 0.15
# the value of each problem's measure that counts as "as bad as it gets" (score 1)
REFERENCE = {
    "curve_tracking": 0.2,  # curve steer sign changes per curve step
    "smoothness": 0.1,  # mean |steer change| per step
    "lane_keeping": 0.5,  # mean |lane error|, m
    "progress": 1.0,  # share of runs ending without good progress or completion
    "safety": 0.1,  # collision share
}
FIXES = {
    "curve_tracking": "Penalise steering sign changes while is_curve (bounded rate) and reward "
    "heading alignment with the bend (structural: needs a term)",
    "smoothness": "Penalise the steering change per step harder, or add a jerk term on the second "
    "difference of steer (structural: needs a term)",
    "lane_keeping": "Make the lane penalty grow faster away from the centre (quadratic or a hinge "
    "near the lane edge)",
    "progress": "Reward progress through curves so that early failure does not pay",
    "safety": "Keep the terminal penalty for collisions and leaving the road dominant",
}


class OfflineAnalyzer:
    name = "offline"
    model = "offline-analyzer/1 (deterministic, not an LLM)"

    def complete(self, request: Request) -> Answer:
        if request.task != "reward":
            raise ProviderError(
                "the offline analyzer only critiques reward summaries; for rules use "
                "--provider replay (a recorded answer) or an LLM provider",
                retryable=False,
            )
        answer = analyze(request.context["summary"], request.context["groups"])
        return Answer(json.dumps(answer), self.model)


def scores(summary: Mapping[str, Any]) -> dict[str, float]:
    """Each group's problem in units of its reference (0 fine, >= 1 bad)."""
    outcomes = summary.get("outcomes") or {}
    n = max(sum(outcomes.values()), 1)
    good = outcomes.get("good_progress", 0) + outcomes.get("completed", 0)
    curve_steps = max(_mean(summary, "curve_steps"), 1.0)
    measures = {
        "curve_tracking": _mean(summary, "curve_steering_oscillations") / curve_steps,
        "smoothness": _mean(summary, "steering_smoothness"),
        "lane_keeping": _mean(summary, "avg_lane_error"),
        "progress": 1.0 - good / n,
        "safety": outcomes.get("collision", 0) / n,
    }
    return {g: round(measures[g] / REFERENCE[g], 4) for g in GROUPS}


def analyze(summary: Mapping[str, Any], groups: Mapping[str, float]) -> dict[str, Any]:
    """The critique of ``summary`` for a version with group weights ``groups``."""
    score = scores(summary)
    worst = max(GROUPS, key=lambda g: (score[g], -GROUPS.index(g)))
    weights = {g: _adjust(g, float(groups[g]), score[g], g == worst) for g in GROUPS}
    problems = [g for g in sorted(GROUPS, key=lambda g: -score[g]) if score[g] >= 0.5]
    fixes = [FIXES[g] + f" ({g} score {score[g]:.2f})" for g in problems] or [
        "No measure is past half its reference; train longer before changing the reward"
    ]
    text = ", ".join(f"{g} {score[g]:.2f}" for g in GROUPS)
    return {
        "worst_problem": worst,
        "root_cause": "",
        "reward_adjustments": weights,
        "parameter_adjustments": {},
        "priority_fixes": fixes,
        "summary": (
            "Deterministic offline analyzer, not an LLM: scores (1 = reference bad) "
            f"{text}; raised {worst} by {STEP}, eased groups scoring below 0.5."
        ),
    }


def _adjust(group: str, weight: float, score: float, worst: bool) -> float:
    if worst:
        weight += STEP
    elif score < 0.5 and group != "safety":
        weight -= STEP / 2
    if group == "safety":
        weight = max(weight, 1.0)
    low, high = WEIGHT_RANGE
    return round(min(max(weight, low), high), 2)


def _mean(summary: Mapping[str, Any], key: str) -> float:
    value = summary.get(key)
    if isinstance(value, Mapping):
        value = value.get("mean")
    return float(value) if isinstance(value, (int, float)) else 0.0
