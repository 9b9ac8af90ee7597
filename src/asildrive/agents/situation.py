"""Situation agent (ASIL-C): ODD compliance and situation risk (paper, section 3.2).

ODD check: each failed condition is one named violation (an unknown, non-finite value fails
its condition, the conservative reading). The count gives the class::

    0 -> NORMAL, 1 -> EDGE_CASE, 2 -> DEGRADED, >= 3 -> OUT_OF_ODD   (thresholds in OddConfig)

Situation risk::

    p    = clamp(1 - ttc / ttc_horizon, 0, 1),  ttc = front_distance / v_ego   (0 when v_ego <= 0)
    risk = min(1, w_collision * p + w_violation * n_violations
                  + category_risk[scenario] + w_density * traffic_density)

Advice: OUT_OF_ODD -> stop (confidence above the orchestrator's veto threshold), MINIMAL_RISK;
otherwise ``target = limit * min(class_factor, 1 - risk_speed_gain * risk)``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from types import MappingProxyType
from typing import NamedTuple

from asildrive.agents.base import speed_limit_kmh
from asildrive.defaults import UNKNOWN_SPEED_LIMIT_KMH
from asildrive.messages import (
    AgentName,
    Asil,
    DrivingMode,
    OddStatus,
    PerceptionState,
    Recommendation,
    RoadType,
    ScenarioCategory,
)
from asildrive.numeric import clamp, finite_or, kmh_to_mps

_DEFAULT_CATEGORY_RISK: Mapping[ScenarioCategory, float] = MappingProxyType(
    {
        ScenarioCategory.NOMINAL: 0.0,
        ScenarioCategory.INTERSECTION: 0.1,
        ScenarioCategory.ADVERSE_WEATHER: 0.15,
        ScenarioCategory.VULNERABLE_ROAD_USERS: 0.2,
        ScenarioCategory.DENSE_TRAFFIC: 0.1,
        ScenarioCategory.SENSOR_DEGRADATION: 0.15,
        ScenarioCategory.EMERGENCY: 0.3,
    }
)  # risk in [0, 1] added per scenario category


@dataclasses.dataclass(frozen=True, slots=True)
class OddConfig:
    """The operational design domain and the class thresholds on the violation count."""

    speed_tolerance_kmh: float = 5.0  # km/h allowed above the speed limit
    max_precipitation: float = 50.0  # [0, 100] CARLA scale
    max_fog_density: float = 40.0  # [0, 100] CARLA scale
    min_visibility_m: float = 50.0  # m
    min_sun_altitude_deg: float = 0.0  # deg; below it counts as night
    allowed_road_types: tuple[RoadType, ...] = (RoadType.URBAN, RoadType.RESIDENTIAL)
    max_traffic_density: float = 0.7  # [0, 1]
    edge_case_violations: int = 1  # count at or above which the class is EDGE_CASE
    degraded_violations: int = 2  # ... DEGRADED
    out_of_odd_violations: int = 3  # ... OUT_OF_ODD

    def __post_init__(self) -> None:
        counts = (self.edge_case_violations, self.degraded_violations, self.out_of_odd_violations)
        if not 0 < counts[0] <= counts[1] <= counts[2]:
            raise ValueError(
                f"OddConfig: class thresholds must be 0 < edge <= degraded <= out: {counts}"
            )


@dataclasses.dataclass(frozen=True, slots=True)
class SituationConfig:
    odd: OddConfig = dataclasses.field(default_factory=OddConfig)
    ttc_horizon_s: float = 5.0  # s; time-to-reach at or beyond it gives p = 0
    w_collision: float = 0.5  # risk per unit collision probability
    w_violation: float = 0.15  # risk per ODD violation
    w_density: float = 0.1  # risk per unit traffic density
    category_risk: Mapping[ScenarioCategory, float] = dataclasses.field(
        default_factory=lambda: _DEFAULT_CATEGORY_RISK
    )
    risk_speed_gain: float = 0.5  # fraction of the limit removed at risk 1
    edge_case_speed_factor: float = 0.8  # fraction of the limit
    degraded_speed_factor: float = 0.6  # fraction of the limit
    confidence: float = 0.85  # [0, 1] of an in-ODD assessment
    out_of_odd_confidence: float = 0.95  # [0, 1], above the veto threshold (0.8)
    fallback_speed_limit_kmh: float = UNKNOWN_SPEED_LIMIT_KMH
    max_speed_limit_kmh: float = 130.0  # km/h, ceiling on any reported limit

    def __post_init__(self) -> None:
        fractions = (
            self.risk_speed_gain,
            self.edge_case_speed_factor,
            self.degraded_speed_factor,
            self.confidence,
            self.out_of_odd_confidence,
        )
        if not all(0.0 <= f <= 1.0 for f in fractions):
            raise ValueError("SituationConfig: gains, factors and confidences must be in [0, 1]")
        if not (self.ttc_horizon_s > 0.0 and self.fallback_speed_limit_kmh >= 0.0):
            raise ValueError("SituationConfig: ttc_horizon_s must be > 0, limits >= 0")


def _exceeds(value: float, limit: float) -> bool:
    """``value > limit``; an unknown (non-finite) value counts as exceeding."""
    return not (math.isfinite(value) and value <= limit)


def _below(value: float, limit: float) -> bool:
    """``value < limit``; an unknown (non-finite) value counts as below."""
    return not (math.isfinite(value) and value >= limit)


def _speeding(ego_kmh: float, limit_kmh: float, tolerance_kmh: float) -> bool:
    """Ego above limit + tolerance; an unknown speed or limit counts as speeding."""
    return not math.isfinite(limit_kmh) or _exceeds(ego_kmh, limit_kmh + tolerance_kmh)


def odd_violations(state: PerceptionState, config: OddConfig) -> tuple[str, ...]:
    """Names of the failed ODD conditions, in a fixed order; unknown values fail."""
    env, road, sensors = state.environment, state.road, state.sensors
    speeding = _speeding(state.ego_speed_kmh, road.speed_limit_kmh, config.speed_tolerance_kmh)
    checks = (
        ("speed", speeding),
        (
            "weather",  # one ODD factor: rain, fog or the visibility they leave
            _exceeds(env.precipitation, config.max_precipitation)
            or _exceeds(env.fog_density_near, config.max_fog_density)  # near the car
            or _below(state.visibility.range_m, config.min_visibility_m),
        ),
        ("lighting", env.is_night or _below(env.sun_altitude_deg, config.min_sun_altitude_deg)),
        ("road_type", road.road_type not in config.allowed_road_types),
        # the sensors' own faults: L_perception is the weather's (the weather factor) plus the
        # occlusion of the scene, and counting it here counted the weather twice (a hard-rain
        # night was out of the ODD at every junction); it weighs in eq. (1) and rule 125
        ("sensor_health", bool(sensors.faults)),
        ("traffic_density", _exceeds(road.traffic_density, config.max_traffic_density)),
    )
    return tuple(name for name, failed in checks if failed)


def classify_odd(n_violations: int, config: OddConfig) -> OddStatus:
    """ODD class from the violation count (thresholds in ``config``)."""
    if n_violations >= config.out_of_odd_violations:
        return OddStatus.OUT_OF_ODD
    if n_violations >= config.degraded_violations:
        return OddStatus.DEGRADED
    if n_violations >= config.edge_case_violations:
        return OddStatus.EDGE_CASE
    return OddStatus.NORMAL


def collision_probability(front_distance_m: float, ego_speed_kmh: float, horizon_s: float) -> float:
    """``clamp(1 - ttc / horizon, 0, 1)`` with the ego-speed time-to-reach ``ttc = d / v``.

    0 when the ego stands or reverses; 1 when the distance or the speed is unknown (non-finite).
    """
    if not (math.isfinite(front_distance_m) and math.isfinite(ego_speed_kmh)):
        return 1.0
    speed_mps = kmh_to_mps(ego_speed_kmh)
    if speed_mps <= 0.0:
        return 0.0
    ttc_s = max(0.0, front_distance_m) / speed_mps
    return clamp(1.0 - ttc_s / horizon_s, 0.0, 1.0)


def situation_risk(
    collision_p: float,
    n_violations: int,
    category_risk: float,
    traffic_density: float,
    config: SituationConfig,
) -> float:
    """``min(1, w_c * p + w_v * n + category_risk + w_d * density)``, in [0, 1].

    Unknown (NaN) inputs are read at their worst: p = 1, density = 1, category risk = 1.
    """
    p = clamp(finite_or(collision_p, 1.0), 0.0, 1.0)
    density = clamp(finite_or(traffic_density, 1.0), 0.0, 1.0)
    category = clamp(finite_or(category_risk, 1.0), 0.0, 1.0)
    total = (
        config.w_collision * p
        + config.w_violation * max(0, n_violations)
        + category
        + config.w_density * density
    )
    return clamp(total, 0.0, 1.0)


def scenario_risk(category: ScenarioCategory, config: SituationConfig) -> float:
    """Risk of the scenario category; a category missing from the table gets the table's max."""
    table = config.category_risk
    return table.get(category, max(table.values(), default=1.0))


def class_speed_factor(status: OddStatus, config: SituationConfig) -> float:
    """Fraction of the limit allowed by the ODD class alone (0 out of ODD)."""
    if status is OddStatus.OUT_OF_ODD:
        return 0.0
    if status is OddStatus.DEGRADED:
        return config.degraded_speed_factor
    if status is OddStatus.EDGE_CASE:
        return config.edge_case_speed_factor
    return 1.0


def speed_factor(status: OddStatus, risk: float, config: SituationConfig) -> float:
    """Fraction of the limit to drive at: ``min(class_factor, 1 - risk_speed_gain * risk)``."""
    risk_factor = 1.0 - config.risk_speed_gain * clamp(risk, 0.0, 1.0)
    return clamp(min(class_speed_factor(status, config), risk_factor), 0.0, 1.0)


_MODES = {
    OddStatus.NORMAL: DrivingMode.NORMAL,
    OddStatus.EDGE_CASE: DrivingMode.CAUTIOUS,
    OddStatus.DEGRADED: DrivingMode.CAUTIOUS,
    OddStatus.OUT_OF_ODD: DrivingMode.MINIMAL_RISK,
}


class SituationAssessment(NamedTuple):
    """The numbers behind one tick's advice."""

    limit_kmh: float
    violations: tuple[str, ...]
    status: OddStatus
    collision_p: float
    category_risk: float
    risk: float


def assess(state: PerceptionState, config: SituationConfig) -> SituationAssessment:
    """All of the agent's numbers for one state (pure)."""
    violations = odd_violations(state, config.odd)
    p = collision_probability(state.front_distance_m, state.ego_speed_kmh, config.ttc_horizon_s)
    cat = scenario_risk(state.road.scenario, config)
    risk = situation_risk(p, len(violations), cat, state.road.traffic_density, config)
    limit = speed_limit_kmh(state.road.speed_limit_kmh, config)
    return SituationAssessment(
        limit, violations, classify_odd(len(violations), config.odd), p, cat, risk
    )


def _reasoning(a: SituationAssessment, state: PerceptionState, target_kmh: float) -> list[str]:
    out = a.status is OddStatus.OUT_OF_ODD
    names = ", ".join(a.violations) or "none"
    return [
        f"ODD {a.status.value}: {len(a.violations)} violation(s): {names}",
        f"situation risk {a.risk:.2f} (collision p {a.collision_p:.2f}, "
        f"scenario {state.road.scenario.value})",
        "out of ODD: minimal-risk stop"
        if out
        else f"target {target_kmh:.1f} km/h of limit {a.limit_kmh:.1f} km/h",
    ]


def _metrics(a: SituationAssessment) -> dict[str, float | str | bool]:
    return {
        "odd_status": a.status.value,
        "violations": ",".join(a.violations),
        "n_violations": len(a.violations),
        "situation_risk": a.risk,
        "collision_probability": a.collision_p,
        "category_risk": a.category_risk,
    }


class SituationAgent:
    """ODD monitor; remembers the last class and how many ticks it has held."""

    name = AgentName.SITUATION
    asil = Asil.C

    def __init__(self, config: SituationConfig | None = None) -> None:
        self.config = config or SituationConfig()
        self._status = OddStatus.NORMAL
        self._ticks_in_status = 0

    def reset(self) -> None:
        self._status = OddStatus.NORMAL
        self._ticks_in_status = 0

    @property
    def odd_status(self) -> OddStatus:
        """The ODD class of the last ``recommend``."""
        return self._status

    def _track(self, status: OddStatus) -> str | None:
        """Update the memory; a note when the class changed."""
        previous, self._status = self._status, status
        if status is previous:
            self._ticks_in_status += 1
            return None
        self._ticks_in_status = 1
        return f"ODD class changed {previous.value} -> {status.value}"

    def recommend(self, state: PerceptionState) -> Recommendation:
        cfg = self.config
        a = assess(state, cfg)
        out = a.status is OddStatus.OUT_OF_ODD
        target = a.limit_kmh * speed_factor(a.status, a.risk, cfg)
        reasoning = _reasoning(a, state, target)
        change = self._track(a.status)
        if change:
            reasoning.append(change)
        metrics = _metrics(a)
        metrics["ticks_in_status"] = self._ticks_in_status
        return Recommendation(
            agent=self.name,
            asil=self.asil,
            target_speed_kmh=target,
            stop=out,
            mode=_MODES[a.status],
            confidence=cfg.out_of_odd_confidence if out else cfg.confidence,
            reasoning=tuple(reasoning),
            metrics=metrics,
        )
