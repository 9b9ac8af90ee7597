"""Behavior agent (ASIL-A): driving quality and comfort (paper, section 3.2).

Quality is judged from the lane-keeping smoothness over a sliding window of the last
``window_ticks`` centre offsets (running sums, O(1) per tick)::

    variance = sum(x^2) / n - (sum(x) / n)^2        (population variance, m^2)
    quality  = exp(-variance / variance_scale)       in (0, 1]

Poor quality (below ``poor_quality_threshold``) or an unknown offset this tick -> COMFORT mode
at ``comfort_speed_factor * limit`` with a modest confidence. In any mode the target is also
capped by a comfort curve speed ``sqrt(a_lat_comfort / |curvature|)`` when the curvature is known.
"""

from __future__ import annotations

import dataclasses
import math
from collections import deque
from collections.abc import Iterable

from asildrive.agents.base import speed_limit_kmh
from asildrive.agents.planning import curve_speed_kmh
from asildrive.defaults import UNKNOWN_SPEED_LIMIT_KMH
from asildrive.messages import AgentName, Asil, DrivingMode, PerceptionState, Recommendation
from asildrive.numeric import clamp, finite_or


@dataclasses.dataclass(frozen=True, slots=True)
class BehaviorConfig:
    window_ticks: int = 40  # ticks in the sliding window (2 s at 20 Hz)
    variance_scale_m2: float = 0.05  # m^2; quality = exp(-variance / scale)
    poor_quality_threshold: float = 0.5  # [0, 1], quality below it is poor
    comfort_speed_factor: float = 0.8  # fraction of the limit when quality is poor
    comfort_confidence: float = 0.5  # [0, 1], advice when quality is poor
    normal_confidence: float = 0.6  # [0, 1], advice otherwise
    max_abs_offset_m: float = 5.0  # m, offsets clipped to +- this before entering the sums
    a_lat_comfort_mps2: float = 1.5  # m/s^2, comfortable lateral acceleration in curves
    fallback_speed_limit_kmh: float = UNKNOWN_SPEED_LIMIT_KMH
    max_speed_limit_kmh: float = 130.0  # km/h, ceiling on any reported limit

    def __post_init__(self) -> None:
        fractions = (self.poor_quality_threshold, self.comfort_speed_factor)
        fractions += (self.comfort_confidence, self.normal_confidence)
        if not all(0.0 <= f <= 1.0 for f in fractions):
            raise ValueError("BehaviorConfig: thresholds, factors and confidences in [0, 1]")
        positive = (self.variance_scale_m2, self.max_abs_offset_m, self.a_lat_comfort_mps2)
        if self.window_ticks < 1 or not all(v > 0.0 for v in positive):
            raise ValueError("BehaviorConfig: window_ticks >= 1 and scales > 0 required")


def offset_variance(offsets: Iterable[float]) -> float:
    """Population variance (m^2) of the offsets; 0 for fewer than two."""
    values = list(offsets)
    if len(values) < 2:
        return 0.0
    mean = sum(values) / len(values)
    return sum((v - mean) ** 2 for v in values) / len(values)


def driving_quality(variance_m2: float, variance_scale_m2: float) -> float:
    """``exp(-variance / scale)`` in [0, 1]; an unknown variance gives 0 (poor)."""
    variance = max(0.0, finite_or(variance_m2, math.inf))
    return clamp(math.exp(-variance / variance_scale_m2), 0.0, 1.0)


class SlidingVariance:
    """Population variance of the last ``size`` samples, O(1) per push.

    The running sums are recomputed from the window once every ``size`` pushes, so rounding
    errors cannot accumulate over a long episode (amortised O(1)).
    """

    def __init__(self, size: int) -> None:
        self._values: deque[float] = deque(maxlen=size)
        self.clear()

    def clear(self) -> None:
        self._values.clear()
        self._sum = 0.0
        self._sum_sq = 0.0
        self._pushes = 0

    def __len__(self) -> int:
        return len(self._values)

    def push(self, value: float) -> None:
        """Add a finite sample (the caller filters unknown ones)."""
        values = self._values
        if len(values) == values.maxlen:
            old = values[0]
            self._sum -= old
            self._sum_sq -= old * old
        values.append(value)
        self._sum += value
        self._sum_sq += value * value
        self._pushes += 1
        if self._pushes >= (values.maxlen or 1):
            self._pushes = 0
            self._sum = math.fsum(values)
            self._sum_sq = math.fsum(v * v for v in values)

    @property
    def variance(self) -> float:
        n = len(self._values)
        if n < 2:
            return 0.0
        mean = self._sum / n
        return max(0.0, self._sum_sq / n - mean * mean)


def comfort_target_kmh(
    limit_kmh: float, poor: bool, curvature_1pm: float, config: BehaviorConfig
) -> float:
    """min(limit or comfort_factor * limit when poor, comfort curve speed if curvature known)."""
    target = limit_kmh * (config.comfort_speed_factor if poor else 1.0)
    if math.isfinite(curvature_1pm):
        target = min(target, curve_speed_kmh(curvature_1pm, config.a_lat_comfort_mps2))
    return max(0.0, target)


class BehaviorAgent:
    """Comfort advisor; its memory is the sliding window of centre offsets."""

    name = AgentName.BEHAVIOR
    asil = Asil.A

    def __init__(self, config: BehaviorConfig | None = None) -> None:
        self.config = config or BehaviorConfig()
        self._window = SlidingVariance(self.config.window_ticks)

    def reset(self) -> None:
        self._window.clear()

    def _observe(self, offset_m: float) -> bool:
        """Push a known offset (clipped); False when it is unknown."""
        if not math.isfinite(offset_m):
            return False
        bound = self.config.max_abs_offset_m
        self._window.push(clamp(offset_m, -bound, bound))
        return True

    def recommend(self, state: PerceptionState) -> Recommendation:
        cfg = self.config
        known = self._observe(state.lane.center_offset_m)
        variance = self._window.variance
        quality = driving_quality(variance, cfg.variance_scale_m2)
        poor = not known or quality < cfg.poor_quality_threshold
        limit = speed_limit_kmh(state.road.speed_limit_kmh, cfg)
        target = comfort_target_kmh(limit, poor, state.lane.curvature_1pm, cfg)
        verdict = "centre offset unknown" if not known else ("poor" if poor else "good")
        reasoning = (
            f"lane keeping {verdict}: offset variance {variance:.4f} m^2, quality {quality:.2f}",
            f"comfort target {target:.1f} km/h" if poor else f"target {target:.1f} km/h",
        )
        return Recommendation(
            agent=self.name,
            asil=self.asil,
            target_speed_kmh=target,
            mode=DrivingMode.COMFORT if poor else DrivingMode.NORMAL,
            confidence=cfg.comfort_confidence if poor else cfg.normal_confidence,
            reasoning=reasoning,
            metrics={
                "offset_variance": variance,
                "quality": quality,
                "window_samples": len(self._window),
                "offset_known": known,
            },
        )
