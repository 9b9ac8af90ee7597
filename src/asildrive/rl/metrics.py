"""Per-episode metrics of the curve controller, as the paper's LLM prompt defines them.

``steering_oscillations``: steer sign changes; ``steering_oscillation_rate``: those over
``steps - 1`` (the rate the paper reports); ``steering_smoothness``: mean |steer change| per
step; ``curve_steering_oscillations``: sign changes while ``is_curve``; ``avg_lane_error``: mean
|centre offset|; ``curve_steps``: steps in curves (curve exposure); ``curve_oscillation_rate``:
curve sign changes per curve step (over many episodes the paper's rate is their sum over the
sum of curve steps, see ``rl.experiment``); ``curve_lane_error`` and
``curve_steering_smoothness``: the lane error and the steer change inside curves only (a change
counts in a curve when it lands on a curve step); ``progress_m``; ``outcome``.
"""

from __future__ import annotations

import dataclasses
from itertools import pairwise
from typing import Any


@dataclasses.dataclass
class EpisodeMetrics:
    steers: list[float] = dataclasses.field(default_factory=list)
    lane_errors: list[float] = dataclasses.field(default_factory=list)
    curves: list[bool] = dataclasses.field(default_factory=list)
    progress_m: float = 0.0

    def add(self, steer: float, lane_error: float, is_curve: bool, progress_m: float) -> None:
        self.steers.append(steer)
        self.lane_errors.append(lane_error)
        self.curves.append(is_curve)
        self.progress_m += progress_m

    def summary(self, outcome: str) -> dict[str, Any]:
        s = self.steers
        changes = [a * b < 0.0 for a, b in pairwise(s)]
        deltas = [abs(b - a) for a, b in pairwise(s)]
        in_curve = [c and curve for c, curve in zip(changes, self.curves[1:], strict=False)]
        curve_deltas = [d for d, curve in zip(deltas, self.curves[1:], strict=False) if curve]
        curve_errors = [e for e, curve in zip(self.lane_errors, self.curves, strict=True) if curve]
        curve_steps = sum(self.curves)
        return {
            "steps": len(s),
            "steering_oscillations": sum(changes),
            "steering_oscillation_rate": sum(changes) / len(changes) if changes else 0.0,
            "steering_smoothness": sum(deltas) / len(deltas) if deltas else 0.0,
            "curve_steering_oscillations": sum(in_curve),
            "curve_steps": curve_steps,
            "curve_oscillation_rate": sum(in_curve) / curve_steps if curve_steps else 0.0,
            "avg_lane_error": sum(self.lane_errors) / len(self.lane_errors)
            if self.lane_errors
            else 0.0,
            "curve_lane_error": sum(curve_errors) / len(curve_errors) if curve_errors else 0.0,
            "curve_steering_smoothness": sum(curve_deltas) / len(curve_deltas)
            if curve_deltas
            else 0.0,
            "progress_m": self.progress_m,
            "outcome": outcome,
        }
