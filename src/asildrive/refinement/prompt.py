"""The paper's reward-critique prompt (Appendix B, "Prompt for V0"), filled in.

The prompt is the V0 prompt word for word, then the current reward version (group weights and
terms with their parameters), then the summary of the logged episodes, then the answer format
of :mod:`asildrive.refinement.critique`. Its SHA-256 goes into the proposal's provenance.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from collections.abc import Mapping
from typing import Any

from asildrive.refinement.critique import MAX_FIXES, PARAM_RANGE, WEIGHT_RANGE
from asildrive.rl.rewards.terms import GROUPS
from asildrive.rl.rewards.version import RewardVersion

SYSTEM = (
    "You are a reinforcement-learning reward designer. You answer with one JSON object and "
    "nothing else."
)

V0_PROMPT = """\
You are evaluating SUMMARIZED curve steering episodes for RL reward.
This is ONLY for CURVE STEERING RL (not speed control).

- Focus on: steering quality, lane_error, smoothness, and curve tracking.
- Ignore: speed metrics (handled by separate RL model).

Key Metrics:
- steering_oscillations: number of steering sign changes (higher = more oscillatory).
- steering_smoothness: average |steering change| per step (lower = smoother).
- curve_steering_oscillations: steering sign changes only during is_curve=True.
- avg_lane_error: average absolute lane deviation.
- outcome: collision, off_road, good_progress, or completed."""

ANSWER_FORMAT = f"""\
Answer with one JSON object with exactly these keys:
- "worst_problem": the worst problem, one of {", ".join(GROUPS)} or a short phrase.
- "root_cause": one or two sentences on the root cause ("" if none).
- "reward_adjustments": a weight for each of {", ".join(GROUPS)}, each a number in \
[{WEIGHT_RANGE[0]}, {WEIGHT_RANGE[1]}].
- "parameter_adjustments": optional, {{term: {{parameter: value}}}} for terms of the current \
version only, each value in [{PARAM_RANGE[0]}, {PARAM_RANGE[1]}]; {{}} for none.
- "priority_fixes": up to {MAX_FIXES} short strings, the most important first (structural \
changes such as new terms go here).
- "summary": a short paragraph comparing the outcome with the previous version."""


@dataclasses.dataclass(frozen=True)
class Prompt:
    system: str
    user: str

    @property
    def sha256(self) -> str:
        return hashlib.sha256(f"{self.system}\n\n{self.user}".encode()).hexdigest()


def reward_prompt(summary: Mapping[str, Any], version: RewardVersion) -> Prompt:
    """The critique prompt for ``summary`` of a run trained with ``version``."""
    shown = {k: v for k, v in summary.items() if k not in ("train_dir", "reward_file")}
    parts = (
        V0_PROMPT,
        f"Current reward version ({version.name}):\n{describe_version(version)}",
        f"Summary of the last {summary.get('episodes', '?')} training episodes:\n"
        + json.dumps(shown, indent=2, sort_keys=True),
        ANSWER_FORMAT,
    )
    return Prompt(SYSTEM, "\n\n".join(parts))


def describe_version(version: RewardVersion) -> str:
    """Group weights and terms of ``version``, one line each."""
    lines = ["group weights: " + ", ".join(f"{g}={w:.2f}" for g, w in version.groups.items())]
    for t in version.terms:
        params = ", ".join(f"{k}={v:g}" for k, v in t.params.items())
        lines.append(
            f"term {t.name} ({t.group}, weight {t.weight:g}){': ' if params else ''}{params}"
        )
    return "\n".join(lines)
