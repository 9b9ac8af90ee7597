"""Planning agent (ASIL-B): road model, target speed and turn decisions (paper, section 3.2).

Road model (memory): the lane index ``round(center_offset / lane_width)`` (0 the ego lane, > 0
left), the junction phase ``CRUISE -> APPROACHING -> IN_JUNCTION -> CRUISE`` and the number of
junctions passed.

Target speed = min of: the speed limit; the curve speed ``sqrt(a_lat_max / |curvature|)`` of
the lane here and of every bend of the planned path ahead, reached there by a comfortable
deceleration (``sqrt(v_curve^2 + 2 a s)``, a bend ``s`` metres ahead); the junction speed in a
junction (lower when turning), reached at its entry by a comfortable
deceleration on the approach (``sqrt(v_j^2 + 2 a d)``); the constant time-gap
following speed :func:`~asildrive.knowledge.following.time_gap_speed_kmh` for the nearest vehicle
ahead in the ego lane; the same law on the free space ahead (the front distance along the
planned path: a car standing across the path inside a junction is approached as a stopped lead,
not at speed until the TTC check brakes). The two gap speeds and the curve speed bind over
fusion: a bend taken faster than the tyres' lateral acceleration allows leaves the lane
whatever the other agents prefer.

Turns (rule-based, the default): the first time a junction with exits is seen, each exit scores
``w_distance * min(free_length / length_norm, 1) + exploration * U[0, 1)
- history_penalty * (times that turn was taken in the last history_len decisions)``; the best
score wins (ties by ``tie_order``) and is kept until the junction is passed (an aborted
approach keeps it; a later junction whose exits do not offer it gets a new choice). The draws
come from the agent's own ``random.Random(seed)``, one per exit in the order given, so equal
seeds and inputs give equal turns. A learned ``turn_policy`` is used only with
``learning_mode=True``; an invalid or failing answer falls back to the rules.
"""

from __future__ import annotations

import dataclasses
import enum
import itertools
import math
import random
from collections import deque
from collections.abc import Callable, Sequence

from asildrive.agents.base import speed_limit_kmh
from asildrive.defaults import UNKNOWN_SPEED_LIMIT_KMH
from asildrive.frozen import Label
from asildrive.knowledge.following import time_gap_speed_kmh
from asildrive.messages import (
    AgentName,
    Asil,
    DetectedObject,
    JunctionExit,
    LaneRelation,
    ObjectClass,
    PerceptionState,
    Recommendation,
    Turn,
)
from asildrive.numeric import clamp, finite_or, mps_to_kmh

TurnPolicy = Callable[[PerceptionState, tuple[JunctionExit, ...]], Turn]


@enum.unique
class JunctionPhase(Label):
    CRUISE = "cruise"
    APPROACHING = "approaching"
    IN_JUNCTION = "in_junction"


UNKNOWN_CURVATURE_1PM = 0.1  # 1/m, an unknown bend is read as one of 10 m radius (its worst)


@dataclasses.dataclass(frozen=True, slots=True)
class PlanningConfig:
    a_lat_max_mps2: float = 2.0  # m/s^2, lateral acceleration allowed in curves
    fallback_curvature_1pm: float = UNKNOWN_CURVATURE_1PM  # 1/m assumed when unknown
    approach_speed_kmh: float = 20.0  # km/h approaching / crossing a junction straight on
    turn_speed_kmh: float = 12.0  # km/h approaching / in a junction with a left or right turn
    approach_decel_mps2: float = 1.5  # m/s^2, the junction speed is reached at the junction by
    # braking this gently (a comfortable deceleration), not held on the whole approach; a
    # bend's curve speed at the bend likewise
    curve_chord_m: float = 4.0  # m, a path bend's curvature is measured over chords this long
    standstill_m: float = 4.0  # m, time-gap policy gap at standstill
    time_gap_s: float = 2.0  # s, time-gap policy
    follow_classes: tuple[ObjectClass, ...] = (ObjectClass.VEHICLE, ObjectClass.CYCLIST)
    ahead_half_angle_deg: float = 90.0  # deg, |bearing| below it is ahead
    w_distance: float = 1.0  # score per unit of normalised free exit length
    length_norm_m: float = 100.0  # m, free length that earns the full distance score
    exploration: float = 0.3  # score scale of the random draw
    history_penalty: float = 0.2  # score removed per recent use of the same turn
    history_len: int = 5  # decisions remembered for the penalty
    tie_order: tuple[Turn, ...] = (Turn.STRAIGHT, Turn.RIGHT, Turn.LEFT, Turn.LANE_FOLLOW)
    fallback_lane_width_m: float = 3.5  # m, used when the reported width is unknown or <= 0
    max_lane_index: int = 4  # lanes tracked either side of the start lane
    confidence_gain: float = 0.8  # confidence per unit lane confidence
    confidence_floor: float = 0.3  # [0, 1], lowest confidence
    fallback_speed_limit_kmh: float = UNKNOWN_SPEED_LIMIT_KMH
    max_speed_limit_kmh: float = 130.0  # km/h, ceiling on any reported limit
    learning_mode: bool = False  # use the learned turn policy (off: deterministic rules)

    def __post_init__(self) -> None:
        positive = (self.a_lat_max_mps2, self.time_gap_s, self.length_norm_m)
        positive += (self.fallback_lane_width_m, self.fallback_curvature_1pm)
        if not all(v > 0.0 for v in positive) or self.history_len < 0:
            raise ValueError("PlanningConfig: gains, norms and fallbacks must be > 0")
        if not (0.0 <= self.confidence_floor <= 1.0 and 0.0 <= self.confidence_gain <= 1.0):
            raise ValueError("PlanningConfig: confidence_floor and confidence_gain in [0, 1]")


# --- pure formulas -------------------------------------------------------------------------


def curve_speed_kmh(curvature_1pm: float, a_lat_max_mps2: float) -> float:
    """``sqrt(a_lat_max / |curvature|)`` in km/h; ``inf`` on a straight road (curvature 0)."""
    k = abs(curvature_1pm)
    if k == 0.0:
        return math.inf
    return mps_to_kmh(math.sqrt(a_lat_max_mps2 / k))


def path_curvatures(
    path: Sequence[tuple[float, float]], chord_m: float
) -> list[tuple[float, float]] | None:
    """(distance ahead, curvature) along a path: the curvature of the circle through the points
    ``chord_m`` before and after each point (Menger: ``4 area / (a b c)``), the distance from
    the bumper to the path's first point plus the arc length to the point. The path's points
    only: the bumper itself is no point of it (a car off its lane's centre would read the step
    to its first point as a bend). Too short a path: no bends; a non-finite point: None."""
    pts = list(path)
    if not all(math.isfinite(x) and math.isfinite(y) for x, y in pts):
        return None
    if len(pts) < 3:
        return []
    along = [math.hypot(*pts[0])]
    for (x0, y0), (x1, y1) in itertools.pairwise(pts):
        along.append(along[-1] + math.hypot(x1 - x0, y1 - y0))
    out, lo, hi = [], 0, 0
    for i, s in enumerate(along):
        while along[lo] < s - chord_m and lo < i:
            lo += 1
        hi = max(hi, i)
        while hi < len(pts) - 1 and along[hi] < s + chord_m:
            hi += 1
        if lo == i or hi == i or s - along[lo] < chord_m / 2 or along[hi] - s < chord_m / 2:
            continue
        out.append((s, _menger(pts[lo], pts[i], pts[hi])))
    return out


def _menger(a: tuple[float, float], b: tuple[float, float], c: tuple[float, float]) -> float:
    """Signed curvature of the circle through three points (> 0: a left bend)."""
    cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    sides = math.dist(a, b) * math.dist(b, c) * math.dist(a, c)
    return 2.0 * cross / sides if sides > 1e-9 else 0.0


def curve_ahead_speed_kmh(
    path: Sequence[tuple[float, float]],
    a_lat_max_mps2: float,
    decel_mps2: float,
    chord_m: float,
    unknown_curvature_1pm: float = UNKNOWN_CURVATURE_1PM,
) -> float:
    """The fastest speed now from which every bend of the path ahead is reached at its curve
    speed by braking at ``decel_mps2``: ``min_s sqrt(v_curve(s)^2 + 2 a s)`` (inf: no bend; a
    path with a non-finite point: the curve speed of ``unknown_curvature_1pm`` now)."""
    bends = path_curvatures(path, chord_m)
    if bends is None:
        return curve_speed_kmh(unknown_curvature_1pm, a_lat_max_mps2)
    best = math.inf
    for s, k in bends:
        if k != 0.0:
            at = curve_speed_kmh(k, a_lat_max_mps2)
            best = min(best, approach_speed_kmh(at, s, decel_mps2))
    return best


def approach_speed_kmh(at_kmh: float, distance_m: float, decel_mps2: float) -> float:
    """The fastest speed this far before a point from which braking at ``decel_mps2`` still
    reaches ``at_kmh`` there: ``sqrt(v_at^2 + 2 a d)`` in km/h."""
    v = at_kmh / 3.6
    return math.sqrt(v * v + 2.0 * decel_mps2 * max(distance_m, 0.0)) * 3.6


def lane_index(center_offset_m: float, lane_width_m: float, max_index: int) -> int:
    """Lanes left (> 0) or right (< 0) of the lane: ``round(offset / width)``, within +-max_index.

    ``center_offset_m`` must be finite and ``lane_width_m`` > 0.
    """
    return round(clamp(center_offset_m / lane_width_m, -max_index, max_index))


def next_phase(phase: JunctionPhase, at_intersection: bool, approaching: bool) -> JunctionPhase:
    """Junction state machine: CRUISE -> APPROACHING -> IN_JUNCTION -> CRUISE (on leaving)."""
    if at_intersection:
        return JunctionPhase.IN_JUNCTION
    if phase is JunctionPhase.IN_JUNCTION:
        return JunctionPhase.CRUISE
    return JunctionPhase.APPROACHING if approaching else JunctionPhase.CRUISE


def exit_score(
    free_length_m: float, draw: float, times_taken: int, config: PlanningConfig
) -> float:
    """``w_d * min(length / norm, 1) + exploration * draw - penalty * times_taken``.

    An unknown (non-finite) or negative free length counts as 0 m.
    """
    length = max(0.0, finite_or(free_length_m, 0.0))
    distance_term = config.w_distance * min(length / config.length_norm_m, 1.0)
    return distance_term + config.exploration * draw - config.history_penalty * times_taken


def score_exits(
    exits: Sequence[JunctionExit],
    history: Sequence[Turn],
    rng: random.Random,
    config: PlanningConfig,
) -> tuple[tuple[Turn, float], ...]:
    """(turn, score) per exit, one ``rng.random()`` draw per exit in the given order."""
    return tuple(
        (e.turn, exit_score(e.free_length_m, rng.random(), history.count(e.turn), config))
        for e in exits
    )


def best_turn(scored: Sequence[tuple[Turn, float]], tie_order: Sequence[Turn]) -> Turn:
    """The highest score; ties go to the turn earliest in ``tie_order`` (unlisted last)."""
    if not scored:
        return Turn.LANE_FOLLOW

    def key(item: tuple[Turn, float]) -> tuple[float, int]:
        turn, score = item
        rank = tie_order.index(turn) if turn in tie_order else len(tie_order)
        return (score, -rank)

    return max(scored, key=key)[0]


def choose_turn(
    exits: Sequence[JunctionExit],
    history: Sequence[Turn],
    rng: random.Random,
    config: PlanningConfig,
) -> Turn:
    """Rule-based turn for a junction; LANE_FOLLOW when it has no exits."""
    return best_turn(score_exits(exits, history, rng, config), config.tie_order)


def _is_followed(obj: DetectedObject, config: PlanningConfig) -> bool:
    """A followed class in the ego lane and ahead (an unknown bearing counts as ahead)."""
    ahead = abs(finite_or(obj.bearing_deg, 0.0)) < config.ahead_half_angle_deg
    return obj.lane is LaneRelation.EGO_LANE and obj.kind in config.follow_classes and ahead


def nearest_leader_gap_m(objects: Sequence[DetectedObject], config: PlanningConfig) -> float | None:
    """Gap (m) to the nearest followed object ahead in the ego lane; unknown distance is 0 m."""
    gaps = [max(0.0, finite_or(o.distance_m, 0.0)) for o in objects if _is_followed(o, config)]
    return min(gaps) if gaps else None


def speed_caps(
    state: PerceptionState, phase: JunctionPhase, turn: Turn, config: PlanningConfig
) -> dict[str, float]:
    """Each speed constraint (km/h) that applies now, by name; the target is their minimum."""
    curvature = finite_or(state.lane.curvature_1pm, config.fallback_curvature_1pm)
    caps = {
        "limit": speed_limit_kmh(state.road.speed_limit_kmh, config),
        "curve": curve_speed_kmh(curvature, config.a_lat_max_mps2),
    }
    ahead = curve_ahead_speed_kmh(
        state.path,
        config.a_lat_max_mps2,
        config.approach_decel_mps2,
        config.curve_chord_m,
        config.fallback_curvature_1pm,
    )
    if math.isfinite(ahead):
        caps["curve_ahead"] = ahead
    if phase is not JunctionPhase.CRUISE:
        turning = turn in (Turn.LEFT, Turn.RIGHT)
        at = config.turn_speed_kmh if turning else config.approach_speed_kmh
        ahead = finite_or(state.intersection.distance_m, 0.0)
        room = max(ahead, 0.0) if phase is JunctionPhase.APPROACHING else 0.0
        caps["junction"] = approach_speed_kmh(at, room, config.approach_decel_mps2)
    gap = nearest_leader_gap_m(state.objects, config)
    if gap is not None:
        caps["following"] = time_gap_speed_kmh(gap, config.standstill_m, config.time_gap_s)
    free = max(finite_or(state.front_distance_m, 0.0), 0.0)  # unknown: no free space
    caps["free_space"] = time_gap_speed_kmh(free, config.standstill_m, config.time_gap_s)
    return caps


HARD_CAPS = ("following", "free_space", "curve", "curve_ahead")  # bind over fusion (physics)


def hard_cap_kmh(caps: dict[str, float]) -> float:
    """The caps fusion may not exceed: the gaps to what is ahead and the bends' speeds."""
    return min(caps.get(name, math.inf) for name in HARD_CAPS)


def planning_confidence(lane_confidence: float, config: PlanningConfig) -> float:
    """``max(floor, gain * lane_confidence)``; an unknown lane confidence counts as 0."""
    lane = clamp(finite_or(lane_confidence, 0.0), 0.0, 1.0)
    return clamp(max(config.confidence_floor, config.confidence_gain * lane), 0.0, 1.0)


# --- the agent -----------------------------------------------------------------------------


class PlanningAgent:
    """Road model + speed selection + turn choice; its randomness comes only from ``seed``."""

    name = AgentName.PLANNING
    asil = Asil.B

    def __init__(
        self,
        config: PlanningConfig | None = None,
        *,
        seed: int,
        turn_policy: TurnPolicy | None = None,
    ) -> None:
        self.config = config or PlanningConfig()
        self.seed = seed
        self._policy = turn_policy
        self._rng = random.Random(seed)
        self._history: deque[Turn] = deque(maxlen=self.config.history_len)
        self.reset()

    def reset(self) -> None:
        """New episode: clear the road model and history, reseed (episodes replay exactly)."""
        self._rng.seed(self.seed)
        self._history.clear()
        self._phase = JunctionPhase.CRUISE
        self._junctions_passed = 0
        self._lane = 0
        self._turn: Turn | None = None

    @property
    def phase(self) -> JunctionPhase:
        return self._phase

    @property
    def junctions_passed(self) -> int:
        return self._junctions_passed

    @property
    def turn_history(self) -> tuple[Turn, ...]:
        return tuple(self._history)

    def _update_road_model(self, state: PerceptionState) -> None:
        cfg, lane = self.config, state.lane
        width = finite_or(lane.lane_width_m, cfg.fallback_lane_width_m)
        width = width if width > 0.0 else cfg.fallback_lane_width_m
        if math.isfinite(lane.center_offset_m):  # unknown: keep the last lane
            self._lane = lane_index(lane.center_offset_m, width, cfg.max_lane_index)
        info = state.intersection
        phase = next_phase(self._phase, info.at_intersection, info.approaching)
        if self._phase is JunctionPhase.IN_JUNCTION and phase is JunctionPhase.CRUISE:
            self._junctions_passed += 1
            self._turn = None
        self._phase = phase

    def _learned_turn(
        self, state: PerceptionState, exits: tuple[JunctionExit, ...]
    ) -> tuple[Turn | None, str]:
        """The policy's turn if it is one of the exits, else None and why."""
        if self._policy is None:
            return None, "learning mode without a turn policy: rules used"
        try:
            turn = self._policy(state, exits)
        except Exception as exc:  # a learned component must not stop the tick
            return None, f"learned turn policy failed ({type(exc).__name__}): rules used"
        if isinstance(turn, Turn) and any(e.turn is turn for e in exits):
            return turn, f"learned turn policy chose {turn.value}"
        return None, "learned turn policy gave no valid exit: rules used"

    def _decide_turn(self, state: PerceptionState, exits: tuple[JunctionExit, ...]) -> str:
        """Choose and remember the turn for this junction; a reasoning line."""
        note = ""
        if self.config.learning_mode:
            turn, note = self._learned_turn(state, exits)
            if turn is not None:
                self._turn = turn
                self._history.append(turn)
                return note
        scored = score_exits(exits, self._history, self._rng, self.config)
        self._turn = best_turn(scored, self.config.tie_order)
        self._history.append(self._turn)
        scores = ", ".join(f"{t.value} {s:.2f}" for t, s in scored)
        rules = f"turn {self._turn.value} by rules (scores {scores})"
        return f"{note}; {rules}" if note else rules

    def _turn_for(self, state: PerceptionState) -> tuple[Turn, str | None]:
        exits = state.intersection.exits
        known = self._turn is not None and any(e.turn is self._turn for e in exits)
        note = None
        if self._phase is not JunctionPhase.CRUISE and exits and not known:
            note = self._decide_turn(state, exits)
        return (self._turn or Turn.LANE_FOLLOW), note

    def recommend(self, state: PerceptionState) -> Recommendation:
        self._update_road_model(state)
        turn, turn_note = self._turn_for(state)
        caps = speed_caps(state, self._phase, turn, self.config)
        binding = min(caps, key=caps.__getitem__)
        target = max(0.0, caps[binding])
        reasoning = [
            f"lane {self._lane}, junction phase {self._phase.value}, turn {turn.value}",
            f"target {target:.1f} km/h set by {binding}",
        ]
        if turn_note:
            reasoning.append(turn_note)
        return Recommendation(
            agent=self.name,
            asil=self.asil,
            target_speed_kmh=target,
            confidence=planning_confidence(state.lane.confidence, self.config),
            reasoning=tuple(reasoning),
            turn=turn,
            speed_cap_kmh=hard_cap_kmh(caps),
            metrics=self._metrics(caps, binding, turn),
        )

    def _metrics(self, caps: dict[str, float], binding: str, turn: Turn) -> dict[str, object]:
        metrics: dict[str, object] = {
            f"{name}_speed_kmh": v for name, v in caps.items() if math.isfinite(v)
        }
        metrics.update(
            binding=binding,
            lane_index=self._lane,
            junction_phase=self._phase.value,
            junctions_passed=self._junctions_passed,
            turn=turn.value,
        )
        return metrics
