"""Safety agent (ASIL-D): TTC tiers, distance risk, the rule base, holistic risk and safe states.

Paper, section 3.2. Formulas as pure functions (tested with the paper's numbers):

- TTC = front distance / closing speed, the closing speed being the relative velocity of the
  object detected ahead in the ego lane, else the rate of consecutive front-distance
  measurements (unless it jumps faster than 30 m/s: a new object entered the sector), else the
  ego speed (static-obstacle estimate). Not closing: TTC = inf. A moving object outside the
  ego lane whose box would meet the ego's within 5 s (both at constant velocity, typical sizes
  per class) gives its time to that conflict when it is sooner (``path_conflict``).
- Tiers: emergency < 1.5 s, warning < 3.0 s, caution < 5.0 s, else low; R_collision 1.0 / 0.7 /
  0.4 / 0.1 (the per-tier risks are a design assumption the paper leaves open).
- Distance risk: ``R_collision = max(R_collision, 0.9)`` when the front distance is below the
  emergency braking distance ``v t_r + v^2 / (2 mu(wetness) g eta) + margin``.
- Holistic risk, eq. (1): ``min(0.5 R_c + 0.1 N_faults + 0.2 L_perception + R_traffic +
  R_intersection, 1)``, R_traffic = 0.15 on red, R_intersection = 0.1 at an intersection.
- Safe state: normal <= 0.4 < degraded <= 0.7 < minimal-risk condition; safe stop when
  R_collision > 0.9 (strictly: the distance rule alone gives 0.9, so at most a minimal-risk
  condition; an emergency TTC gives 1.0 and a safe stop).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Any

import numpy as np

from asildrive.agents.base import SafetyAssessment
from asildrive.corridor import TYPICAL_SIZE_M, corridor_of
from asildrive.defaults import EGO_LENGTH_M, EGO_WIDTH_M, TICK_S
from asildrive.knowledge.engine import QUIET, RuleEngine
from asildrive.knowledge.rules import default_engine
from asildrive.messages import (
    AgentName,
    Asil,
    DrivingMode,
    LaneRelation,
    ObjectClass,
    PerceptionState,
    Recommendation,
    SafeState,
    TrafficLightState,
    TtcSource,
    TtcTier,
)
from asildrive.numeric import GRAVITY_MPS2, below, clamp, exceeds, finite_or, kmh_to_mps


@dataclasses.dataclass(frozen=True, slots=True)
class SafetyConfig:
    # TTC tiers, paper 3.2 [s]
    ttc_emergency_s: float = 1.5
    ttc_warning_s: float = 3.0
    ttc_caution_s: float = 5.0
    # R_collision per tier: a design assumption (the paper leaves the values open)
    risk_emergency: float = 1.0
    risk_warning: float = 0.7
    risk_caution: float = 0.4
    risk_low: float = 0.1
    distance_risk: float = 0.9  # paper 3.2: max(R, 0.9) below the emergency braking distance
    # holistic risk, paper eq. (1)
    w_collision: float = 0.5
    w_fault: float = 0.1
    w_perception: float = 0.2
    r_traffic_red: float = 0.15
    r_intersection: float = 0.1
    # safe states, paper 3.2
    normal_max_risk: float = 0.4
    degraded_max_risk: float = 0.7
    safe_stop_collision: float = 0.9  # strictly greater
    # emergency braking distance
    reaction_time_s: float = 0.2  # [s] one tick plus actuator delay
    brake_margin_m: float = 1.0  # [m] kept at standstill
    mu_dry: float = 0.9  # [-] tyre-road friction, dry asphalt
    mu_wet: float = 0.6  # [-] fully wet asphalt (wetness 100)
    brake_efficiency: float = 0.8  # [-] share of mu*g the brakes achieve
    # TTC estimation
    min_closing_mps: float = 0.1  # [m/s] below this nothing is approaching
    max_rate_dt_s: float = 0.5  # [s] consecutive distances older than this are not differenced
    lead_match_m: float = 2.0  # [m] a lead this close to the front distance is what it measures
    max_closing_mps: float = 30.0  # [m/s] a faster distance rate is a jump to a new object
    # path conflict: a moving object whose box meets the ego's, both at constant velocity
    path_horizon_s: float = 5.0  # [s] how far ahead the paths are followed
    path_range_m: float = 30.0  # [m] objects beyond this are left to the TTC ahead
    path_margin_m: float = 0.2  # [m] added around the ego's box
    path_step_s: float = 2 * TICK_S  # [s] the boxes are compared this often (two ticks)
    ego_length_m: float = EGO_LENGTH_M  # [m] the ego's box (the perception state does not carry it)
    ego_width_m: float = EGO_WIDTH_M
    # recommendations
    caution_speed_factor: float = 0.8  # of the speed limit (of the speed now for a path
    warning_speed_factor: float = 0.5  # conflict with a mover: the car gives way)
    degraded_speed_factor: float = 0.7
    yield_creep_kmh: float = 5.0  # ... of at least this: a car that gave way creeps on
    stop_confidence: float = 0.95
    nominal_confidence: float = 0.9
    perception_confidence_loss: float = 0.3  # confidence *= 1 - loss * L_perception


def friction(wetness: float, config: SafetyConfig) -> float:
    """Tyre-road friction, linear from dry to fully wet (wetness in [0, 100])."""
    share = clamp(finite_or(wetness, 100.0), 0.0, 100.0) / 100.0
    return config.mu_dry - (config.mu_dry - config.mu_wet) * share


def full_brake_decel_mps2(wetness: float, config: SafetyConfig) -> float:
    """Deceleration at full braking on this road: ``mu(wetness) g eta``."""
    return friction(wetness, config) * GRAVITY_MPS2 * config.brake_efficiency


def emergency_brake_distance_m(speed_mps: float, wetness: float, config: SafetyConfig) -> float:
    """Distance to stand still under full braking: ``v t_r + v^2 / (2 mu g eta) + margin``."""
    return closing_brake_distance_m(speed_mps, 0.0, wetness, config)


def closing_brake_distance_m(
    speed_mps: float, front_speed_mps: float, wetness: float, config: SafetyConfig
) -> float:
    """Free space needed to stop behind something moving at ``front_speed_mps`` (0: standing)
    that brakes as hard as the ego: ``v t_r + max(0, v^2 - v_f^2) / (2 mu g eta) + margin``."""
    v = max(finite_or(speed_mps, 0.0), 0.0)
    front = clamp(finite_or(front_speed_mps, 0.0), 0.0, v)
    decel = full_brake_decel_mps2(wetness, config)
    return (
        v * config.reaction_time_s + (v * v - front * front) / (2.0 * decel) + config.brake_margin_m
    )


def ttc_tier(ttc_s: float, config: SafetyConfig) -> tuple[TtcTier, float]:
    """The paper's TTC tier and its R_collision (thresholds with ``numeric``'s tolerance)."""
    if below(ttc_s, config.ttc_emergency_s):
        return TtcTier.EMERGENCY, config.risk_emergency
    if below(ttc_s, config.ttc_warning_s):
        return TtcTier.WARNING, config.risk_warning
    if below(ttc_s, config.ttc_caution_s):
        return TtcTier.CAUTION, config.risk_caution
    return TtcTier.LOW, config.risk_low


def collision_risk(ttc_s: float, front_m: float, brake_m: float, config: SafetyConfig) -> float:
    """R_collision: the TTC tier's risk, raised to 0.9 below the emergency braking distance."""
    _, risk = ttc_tier(ttc_s, config)
    return max(risk, config.distance_risk) if front_m < brake_m else risk


def holistic_risk(
    r_collision: float,
    n_faults: int,
    l_perception: float,
    red_light: bool,
    at_intersection: bool,
    config: SafetyConfig,
) -> float:
    """Paper eq. (1)."""
    risk = (
        config.w_collision * r_collision
        + config.w_fault * n_faults
        + config.w_perception * l_perception
        + (config.r_traffic_red if red_light else 0.0)
        + (config.r_intersection if at_intersection else 0.0)
    )
    return min(risk, 1.0)


def safe_state(holistic: float, r_collision: float, config: SafetyConfig) -> SafeState:
    """Paper 3.2: safe stop when R_collision > 0.9, else by holistic-risk thresholds. The
    comparisons use ``numeric``'s tolerance: a risk that is 0.7 in exact arithmetic but
    0.7000000000000001 in floating point is degraded, not a minimal-risk condition."""
    if exceeds(r_collision, config.safe_stop_collision):
        return SafeState.SAFE_STOP
    if exceeds(holistic, config.degraded_max_risk):
        return SafeState.MINIMAL_RISK
    if exceeds(holistic, config.normal_max_risk):
        return SafeState.DEGRADED
    return SafeState.NORMAL


_YIELD_TIERS = (TtcTier.WARNING, TtcTier.CAUTION)


def path_conflict_s(state: PerceptionState, config: SafetyConfig) -> float:
    """Earliest time at which a moving object's box meets the ego's box (inf: none within the
    horizon): the object at constant velocity, the ego at its speed along its planned path
    (``asildrive.corridor``: the swept path of a turn, the lane's arc without a path). On a
    straight corridor both drive straight and the times come in closed form; on a bent one
    the boxes are sampled every ``path_step_s`` (separating axes). Objects in the ego lane are
    left to the TTC ahead. This is what sees a car turning across the ego's front corner, which
    the front sector reaches only at contact, and what keeps a car waiting in the oncoming lane
    out of a turn's path even while the ego, half-way through the turn, points at it."""
    movers = _movers(state, config)
    if not movers:
        return math.inf
    c = config
    v = max(kmh_to_mps(finite_or(state.ego_speed_kmh, 0.0)), 0.0)
    corridor = corridor_of(state)
    if corridor.straight:
        return min(_straight_conflict_s(m, v, c) for m in movers)
    t = _samples(c.path_horizon_s, c.path_step_s)
    ez, eu = corridor.pose_at(v * t)  # the ego's bumper and heading (complex) at each sample
    ec = ez - (c.ego_length_m / 2.0) * eu  # its centre
    half_l, half_w = c.ego_length_m / 2.0 + c.path_margin_m, c.ego_width_m / 2.0 + c.path_margin_m
    m = np.array(movers)  # (M, 6): x, y, heading, speed, length, width
    p0 = (m[:, 0] + 1j * m[:, 1])[:, None]
    uh = np.exp(1j * m[:, 2:3])  # its heading
    dz = p0 + (m[:, 3:4] * uh) * t - ec  # (M, T): its centre less the ego's
    # boxes overlap only where their circumcircles do: the exact test runs on those movers
    reach = math.hypot(half_l, half_w) + np.hypot(m[:, 4:5], m[:, 5:6]) / 2.0
    near = np.abs(dz) <= reach
    rows = np.flatnonzero(near.any(axis=1))
    if not len(rows):
        return math.inf
    m, uh, dz = m[rows], uh[rows], dz[rows]
    hit = near[rows] & _overlap(dz, eu, uh, (half_l, half_w), m[:, 4:5] / 2.0, m[:, 5:6] / 2.0)
    first = np.where(hit.any(axis=1), hit.argmax(axis=1), -1)
    times = [float(t[k]) for k in first if k >= 0]
    return min(times, default=math.inf)


@functools.lru_cache(maxsize=8)
def _samples(horizon_s: float, step_s: float) -> np.ndarray:
    """The sample times of the swept path, 0 to the horizon."""
    t = np.arange(0.0, horizon_s + step_s / 2, step_s)
    t.flags.writeable = False
    return t


def _straight_conflict_s(mover: tuple[float, ...], v: float, c: SafetyConfig) -> float:
    """The first time a mover's box meets the ego's, both driving straight (closed form: the
    intervals in which the boxes overlap along and across the ego's axis)."""
    x, y, h, speed, length, width = mover
    ch, sh = math.cos(h), math.sin(h)
    half_x = (abs(ch) * length + abs(sh) * width) / 2.0  # its extent along the ego's axes
    half_y = (abs(sh) * length + abs(ch) * width) / 2.0
    reach_y = c.ego_width_m / 2.0 + half_y + c.path_margin_m
    lo_y, hi_y = _inside(y, speed * sh, -reach_y, reach_y)
    lo_x, hi_x = _inside(x, speed * ch - v, -c.ego_length_m - half_x, half_x + c.path_margin_m)
    start, end = max(lo_y, lo_x, 0.0), min(hi_y, hi_x, c.path_horizon_s)
    return start if start <= end else math.inf


def _inside(p: float, rate: float, lo: float, hi: float) -> tuple[float, float]:
    """The times at which ``p + rate t`` lies in [lo, hi] (an empty interval: start > end)."""
    if abs(rate) < 1e-9:
        return (-math.inf, math.inf) if lo <= p <= hi else (math.inf, -math.inf)
    a, b = (lo - p) / rate, (hi - p) / rate
    return (a, b) if a <= b else (b, a)


def _movers(state: PerceptionState, c: SafetyConfig) -> list[tuple[float, ...]]:
    """The moving objects a path conflict is judged for: (x, y of the centre from the front
    bumper, heading rad, speed, length, width)."""
    out = []
    for obj in state.objects:
        size = TYPICAL_SIZE_M.get(obj.kind)
        h = obj.heading_deg
        if size is None or h is None or obj.lane is LaneRelation.EGO_LANE:
            continue
        if not (math.isfinite(h) and obj.distance_m <= c.path_range_m):
            continue
        length, width = size
        b, r = math.radians(obj.bearing_deg), obj.distance_m + length / 2.0
        x, y = r * math.cos(b), r * math.sin(b)
        if x < -c.ego_length_m / 2.0:
            continue  # beside or behind the ego's rear half: braking would not help
        out.append((x, y, math.radians(h), max(finite_or(obj.speed_mps, 0.0), 0.0), length, width))
    return out


def _overlap(
    dz: np.ndarray,
    ego_heading: np.ndarray,
    heading: np.ndarray,
    ego_half: tuple[float, float],
    half_length: np.ndarray,
    half_width: np.ndarray,
) -> np.ndarray:
    """(M, T) bool: mover m's box overlaps the ego's at sample t (separating axes: the two
    boxes' own axes). ``dz`` (M, T): the mover's centre less the ego's (complex ``x + iy``);
    ``ego_heading`` (T,) and ``heading`` (M, 1): unit headings (complex); ``half_length``,
    ``half_width`` (M, 1)."""
    rel = heading * ego_heading.conj()  # the mover's heading in the ego's axes
    c, s = np.abs(rel.real), np.abs(rel.imag)
    ego = dz * ego_heading.conj()  # the offset in the ego's axes: along, across
    own = dz * heading.conj()  # ... in the mover's
    hl, hw = ego_half
    return (
        (np.abs(ego.real) <= hl + half_length * c + half_width * s)
        & (np.abs(ego.imag) <= hw + half_length * s + half_width * c)
        & (np.abs(own.real) <= half_length + hl * c + hw * s)
        & (np.abs(own.imag) <= half_width + hl * s + hw * c)
    )


def _lead_closing_speed(state: PerceptionState, match_m: float) -> float | None:
    """Closing speed of the object ahead in the ego lane that the front distance measures."""
    best_d, closing = math.inf, None
    for obj in state.objects:
        if obj.lane is not LaneRelation.EGO_LANE or obj.kind is ObjectClass.TRAFFIC_LIGHT:
            continue
        ahead = abs(obj.bearing_deg) <= 90.0
        if ahead and obj.distance_m < best_d and math.isfinite(obj.closing_speed_mps):
            best_d, closing = obj.distance_m, obj.closing_speed_mps
    return closing if abs(best_d - state.front_distance_m) <= match_m else None


def failed_assessment(state: PerceptionState, config: SafetyConfig) -> SafetyAssessment:
    """What the arbiter reads when the Safety agent failed this tick: no TTC known, the braking
    distances of the physics, no rules, a minimal-risk condition (the orchestrator stops)."""
    v = kmh_to_mps(finite_or(state.ego_speed_kmh, 0.0))
    brake = emergency_brake_distance_m(v, state.environment.wetness, config)
    return SafetyAssessment(
        math.inf,
        TtcSource.EGO_SPEED,
        v,
        TtcTier.LOW,
        brake,
        config.risk_low,
        1.0,
        SafeState.MINIMAL_RISK,
        QUIET,
        brake,
    )


class SafetyAgent:
    """ASIL-D guardian. Memory: the previous front distance and its timestamp."""

    name = AgentName.SAFETY
    asil = Asil.D

    def __init__(
        self, config: SafetyConfig | None = None, engine: RuleEngine | None = None
    ) -> None:
        self.config = config or SafetyConfig()
        self.engine = default_engine() if engine is None else engine
        self.reset()

    def reset(self) -> None:
        self._previous: tuple[float, float] | None = None  # (timestamp_s, front_distance_m)

    def closing_speed(self, state: PerceptionState) -> tuple[float, TtcSource]:
        """Closing speed [m/s] and where it came from (see module docstring)."""
        c = self.config
        lead = _lead_closing_speed(state, c.lead_match_m)
        if lead is not None:  # a detected object ahead: its relative velocity
            return lead, TtcSource.RELATIVE_VELOCITY
        if self._previous is not None:
            t0, d0 = self._previous
            dt = state.timestamp_s - t0
            if 0.0 < dt <= c.max_rate_dt_s:
                rate = (d0 - state.front_distance_m) / dt
                if abs(rate) <= c.max_closing_mps:  # else a new object entered the sector
                    return rate, TtcSource.DISTANCE_RATE
        return kmh_to_mps(state.ego_speed_kmh), TtcSource.EGO_SPEED

    def assess(
        self, state: PerceptionState, rules_state: PerceptionState | None = None
    ) -> SafetyAssessment:
        """Risk of this tick. ``rules_state`` (default ``state``) is what the rules read: the
        orchestrator passes the raw input there, so unknown values reach the stop rules."""
        c = self.config
        closing, source = self.closing_speed(state)
        front = state.front_distance_m
        ttc = front / closing if closing > c.min_closing_mps else math.inf
        conflict = path_conflict_s(state, c)
        if conflict < ttc:
            ttc, source = conflict, TtcSource.PATH_CONFLICT
        self._previous = (state.timestamp_s, front)
        v = kmh_to_mps(state.ego_speed_kmh)
        wetness = state.environment.wetness
        brake = emergency_brake_distance_m(v, wetness, c)
        front_speed = 0.0 if source is TtcSource.EGO_SPEED else v - closing
        closing_brake = closing_brake_distance_m(v, front_speed, wetness, c)
        tier, _ = ttc_tier(ttc, c)
        r_col = collision_risk(ttc, front, brake, c)
        red = state.traffic_light.state is TrafficLightState.RED
        holistic = holistic_risk(
            r_col,
            state.sensors.fault_count,
            state.sensors.perception_limitation,
            red,
            state.intersection.at_intersection,
            c,
        )
        rules = self.engine.evaluate(rules_state if rules_state is not None else state)
        return SafetyAssessment(
            ttc,
            source,
            closing,
            tier,
            brake,
            r_col,
            holistic,
            safe_state(holistic, r_col, c),
            rules,
            closing_brake,
        )

    def recommend(self, state: PerceptionState) -> Recommendation:
        return self.recommendation(state, self.assess(state))

    def recommendation(self, state: PerceptionState, a: SafetyAssessment) -> Recommendation:
        """The advice that follows from an assessment."""
        c = self.config
        stop = a.rules.stop or a.safe_state in (SafeState.SAFE_STOP, SafeState.MINIMAL_RISK)
        limit = max(finite_or(state.road.speed_limit_kmh, 0.0), 0.0)
        base = limit
        if a.ttc_source is TtcSource.PATH_CONFLICT and a.ttc_tier in _YIELD_TIERS:
            # a mover crossing the swept path: the tier's factor of the speed now, so that the
            # car keeps slowing while the conflict lasts (gives way before the conflict zone)
            # instead of holding a town speed below the limit's factor until the TTC check
            # brakes it inside the zone
            base = min(limit, max(finite_or(state.ego_speed_kmh, 0.0), c.yield_creep_kmh))
        target = 0.0 if stop else min(base * self._speed_factor(a), a.rules.speed_envelope_kmh)
        confidence = (
            c.stop_confidence
            if stop
            else c.nominal_confidence
            * (1.0 - c.perception_confidence_loss * state.sensors.perception_limitation)
        )
        return Recommendation(
            agent=self.name,
            asil=self.asil,
            target_speed_kmh=max(target, 0.0),
            steering_offset_m=a.rules.offset_m,
            stop=stop,
            mode=self._mode(a),
            confidence=clamp(confidence, 0.0, 1.0),
            reasoning=self._reasoning(a),
            metrics=_metrics(a),
        )

    def _speed_factor(self, a: SafetyAssessment) -> float:
        c = self.config
        factor = {
            TtcTier.WARNING: c.warning_speed_factor,
            TtcTier.CAUTION: c.caution_speed_factor,
        }.get(a.ttc_tier, 1.0)
        if a.safe_state is SafeState.DEGRADED:
            factor = min(factor, c.degraded_speed_factor)
        return factor

    @staticmethod
    def _mode(a: SafetyAssessment) -> DrivingMode:
        by_state = {
            SafeState.SAFE_STOP: DrivingMode.EMERGENCY,
            SafeState.MINIMAL_RISK: DrivingMode.MINIMAL_RISK,
            SafeState.DEGRADED: DrivingMode.CAUTIOUS,
        }.get(a.safe_state, DrivingMode.NORMAL)
        by_tier = {
            TtcTier.EMERGENCY: DrivingMode.EMERGENCY,
            TtcTier.WARNING: DrivingMode.DEFENSIVE,
            TtcTier.CAUTION: DrivingMode.CAUTIOUS,
        }.get(a.ttc_tier, DrivingMode.NORMAL)
        rules = DrivingMode.EMERGENCY if a.rules.emergency else a.rules.mode
        return max(by_state, by_tier, rules, key=lambda m: m.rank)

    @staticmethod
    def _reasoning(a: SafetyAssessment) -> tuple[str, ...]:
        lines = [
            f"TTC {a.ttc_s:.2f} s ({a.ttc_source.value}) -> {a.ttc_tier.value}, "
            f"R_collision {a.r_collision:.2f}",
            f"holistic risk {a.holistic_risk:.2f} -> {a.safe_state.value}",
        ]
        g = a.rules.governing
        if g is not None:
            unknown = " (on unknown input)" if g.on_unknown else ""
            lines.append(f"rule {g.rule_id}{unknown}: {g.rationale}")
        return tuple(lines)


def _metrics(a: SafetyAssessment) -> dict[str, Any]:
    g = a.rules.governing
    return {
        "ttc_s": a.ttc_s,
        "ttc_source": a.ttc_source,
        "ttc_tier": a.ttc_tier,
        "closing_speed_mps": a.closing_speed_mps,
        "emergency_brake_distance_m": a.emergency_brake_distance_m,
        "r_collision": a.r_collision,
        "holistic_risk": a.holistic_risk,
        "safe_state": a.safe_state.value,
        "triggered_rules": list(a.rules.rule_ids),
        "governing_rule": None if g is None else g.rule_id,
        "rule_speed_envelope_kmh": a.rules.speed_envelope_kmh,
    }
