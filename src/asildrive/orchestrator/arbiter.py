"""The decision arbiter, top to bottom as the paper describes it (section 3.3).

1. Emergency checks: emergency TTC or a front distance below the distance needed to stop
   behind what it measures (closing-aware: a lead driving away needs less than a wall); anything
   in the path inside the standstill clearance (2.5 m: the car holds, standing included); a red
   light inside the stopping distance (while a stop before the line is still possible at full
   braking); a pedestrian or cyclist in the path within the stopping distance, or any within
   2 m of the front; more sensor faults than the ODD allows. (Invalid or stale input is the
   watchdog's, see ``watchdog.py``.) Every stop carries the distance it must stand still
   within (:func:`stop_distance_m`), and control brakes as hard as that distance needs.
2. Veto: an ASIL-D or ASIL-C agent recommending a stop with confidence above the threshold
   forces a stop, whatever the others say.
3. Fusion: ``w_i = w_base,i * m_ASIL,i * c_i * b_conflict,i``; the fused target speed and
   steering offset are the weighted means of the recommendations (a stop counts as 0 km/h).

Conflict: two agents conflict when one recommends a stop and the other does not, or their target
speeds differ by more than ``conflict_speed_kmh``. The winner of a conflict is the agent with the
higher ASIL; every agent that wins at least one conflict gets ``b_conflict = 1.3``, all others
1.0. After fusion the target never exceeds the Safety agent's speed envelope (its triggered
rules and safe state): fusion may slow the car below it, never push it above.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence

from asildrive.agents.base import SafetyAssessment
from asildrive.agents.roster import DEFAULT_AGENTS, base_weights
from asildrive.corridor import (
    SMALL_SIZE_M,
    STANDING_MPS,
    TYPICAL_SIZE_M,
    body_sweep_clearance_m,
    corridor_of,
    vru_in_path,
)
from asildrive.frozen import frozen
from asildrive.messages import (
    AgentWeight,
    Asil,
    DetectedObject,
    DrivingMode,
    JunctionControl,
    LaneRelation,
    ObjectClass,
    PerceptionState,
    Recommendation,
    TrafficLightState,
    TtcTier,
    Veto,
)
from asildrive.numeric import clamp, kmh_to_mps

BESIDE_CLEARANCE_M = 0.5  # [m] a road user standing beside the body that its sweep passes this
# far off (body to body: past half its typical width) does not hold the car (more than the
# 0.4 m within which the world's walkers wait beside a moving car, giveway.FLANK_MARGIN_M)


def _default_base() -> dict[str, float]:
    return base_weights(DEFAULT_AGENTS)  # the paper's, from the agents' roster


def _default_asil() -> dict[Asil, float]:
    # paper 3.3: ASIL multipliers
    return {Asil.D: 2.0, Asil.C: 1.5, Asil.B: 1.2, Asil.A: 1.0}


@dataclasses.dataclass(frozen=True)
class ArbiterConfig:
    # w_base by agent name; the orchestrator fills it from its configured agents
    base_weights: Mapping[str, float] = dataclasses.field(default_factory=_default_base)
    asil_multipliers: Mapping[Asil, float] = dataclasses.field(default_factory=_default_asil)
    conflict_bonus: float = 1.3  # paper 3.3: b_conflict for the winner(s)
    conflict_speed_kmh: float = 5.0  # [km/h] target speeds further apart than this conflict
    veto_threshold: float = 0.8  # confidence above which an ASIL-D/C stop is a veto
    veto_levels: tuple[Asil, ...] = (Asil.D, Asil.C)
    comfort_decel_mps2: float = 3.0  # [m/s^2] for the stopping distance of the checks
    stop_margin_m: float = 3.0  # [m] added to stopping distances
    max_sensor_faults: int = 1  # ODD allowance; more is an emergency
    vru_clearance_m: float = 2.0  # [m] a pedestrian/cyclist this close to the front: hold
    standstill_clearance_m: float = 2.5  # [m] anything in the path this close: hold (no throttle)
    path_half_width_m: float = 1.3  # [m] |y| of the path ahead (ego half width + margin)
    stop_buffer_m: float = 1.0  # [m] a stop stands this far short of an obstacle or road user
    line_buffer_m: float = 0.5  # [m] ... and this far short of a stop line
    brake_margin_m: float = 1.0  # [m] the Safety agent's margin at standstill (SafetyConfig)


@frozen
class Emergency:
    reason: str
    mode: DrivingMode  # EMERGENCY = full brake, otherwise a controlled stop


def stopping_distance_m(speed_mps: float, decel_mps2: float, margin_m: float) -> float:
    """Distance to stop at a constant deceleration, plus a margin: ``v^2 / 2a + margin``."""
    return speed_mps * speed_mps / (2.0 * decel_mps2) + margin_m


def emergency_checks(
    state: PerceptionState,
    safety: SafetyAssessment,
    config: ArbiterConfig,
    committed: bool = False,
    raw: PerceptionState | None = None,
) -> list[Emergency]:
    """Step 1 of the cascade; an empty list means no emergency. ``committed``: the previous
    tick already stopped for this light's line (it stays a stop point while braking for it,
    even when the idealised full-brake distance says it is marginal). ``raw``: the state as
    perceived, before the input checks read its bad numbers at their worst (``state`` is
    then the checked one): an object they repaired gets no exception from the clearance."""
    found = []
    if safety.ttc_tier is TtcTier.EMERGENCY:
        found.append(Emergency(f"emergency TTC {safety.ttc_s:.2f} s", DrivingMode.EMERGENCY))
    if state.front_distance_m < safety.closing_brake_distance_m:
        found.append(
            Emergency(
                f"front distance {state.front_distance_m:.1f} m below the braking distance "
                f"{safety.closing_brake_distance_m:.1f} m",
                DrivingMode.EMERGENCY,
            )
        )
    else:
        hold = path_distance_m(state, config.standstill_clearance_m, config.path_half_width_m)
        if hold < config.standstill_clearance_m:
            found.append(
                Emergency(
                    f"{hold:.1f} m free in the path, inside the standstill clearance of "
                    f"{config.standstill_clearance_m:.1f} m: hold",
                    DrivingMode.DEFENSIVE,
                )
            )
    v = kmh_to_mps(state.ego_speed_kmh)
    stopping = stopping_distance_m(v, config.comfort_decel_mps2, config.stop_margin_m)
    light = state.traffic_light
    if (
        light.state is TrafficLightState.RED
        and light.distance_m <= stopping
        and (committed or _line_makeable(light.distance_m, safety, config))
    ):
        found.append(
            Emergency(
                f"red light {light.distance_m:.1f} m ahead, inside stopping "
                f"distance {stopping:.1f} m",
                DrivingMode.DEFENSIVE,
            )
        )
    vru = _vulnerable_in_path(state, stopping)
    if vru is not None:
        near = vru[1] < safety.emergency_brake_distance_m + config.stop_margin_m
        found.append(
            Emergency(
                f"{vru[0]} in path {vru[1]:.1f} m ahead",
                DrivingMode.EMERGENCY if near else DrivingMode.DEFENSIVE,
            )
        )
    close = _vulnerable_close(state, config.vru_clearance_m, raw)
    if close is not None:
        found.append(
            Emergency(
                f"{close[0]} {close[1]:.1f} m from the front, inside the "
                f"clearance of {config.vru_clearance_m:.1f} m",
                DrivingMode.DEFENSIVE,
            )
        )
    if state.sensors.fault_count > config.max_sensor_faults:
        found.append(
            Emergency(
                f"{state.sensors.fault_count} sensor faults > ODD allowance "
                f"{config.max_sensor_faults}",
                DrivingMode.MINIMAL_RISK,
            )
        )
    return found


# (start, contained, kind) of each reason :func:`emergency_checks` writes, in its order; a
# reworded reason must change its row here (``tests/orchestrator/test_emergency_kind.py``)
EMERGENCY_KINDS = (
    ("emergency TTC ", "", "ttc"),
    ("front distance ", " below the braking distance ", "front_distance"),
    ("", " free in the path, inside the standstill clearance ", "standstill_hold"),
    ("red light ", " inside stopping distance ", "red_light"),
    ("", " in path ", "vru_in_path"),
    ("", " from the front, inside the clearance ", "vru_close"),
    ("", " sensor faults > ODD allowance ", "sensor_faults"),
)


def emergency_kind(reason: str) -> str:
    """The stable key of an emergency reason (``front_distance``, ``standstill_hold``,
    ``red_light``, ``vru_in_path``, ``vru_close``, ``ttc``, ``sensor_faults``); ``other``
    for a reason the checks do not write."""
    for start, contained, kind in EMERGENCY_KINDS:
        if reason.startswith(start) and contained in reason:
            return kind
    return "other"


def _line_makeable(distance_m: float, safety: SafetyAssessment, config: ArbiterConfig) -> bool:
    """A stop before a line this far ahead is still possible at full braking (the Safety
    agent's braking distance less the margin it keeps at standstill)."""
    return distance_m >= safety.emergency_brake_distance_m - config.brake_margin_m


def path_distance_m(state: PerceptionState, within_m: float, half_width_m: float) -> float:
    """The free space in the path: the front distance, or a detected object (any class but a
    light) nearer than ``within_m`` in the ego lane or in no known lane, ahead (within +-60
    deg of its centre) and over the corridor (the planned path, ``asildrive.corridor``: a
    turn's too): its centre, ``distance + half its typical length`` along its bearing, within
    ``half_width_m`` plus half its typical width of the corridor's line. (The range is to its
    nearest point, the bearing to its centre: the point at that range on that bearing is not
    on the object, and for a car beside the bumper it lies in front of it.) An object in a
    known other lane (a parked car, the next lane) is the front distance's to judge."""
    nearest = state.front_distance_m
    objects = state.objects
    near = [
        i
        for i, o in enumerate(objects)
        if o.distance_m < min(within_m, nearest)
        and o.kind is not ObjectClass.TRAFFIC_LIGHT
        and o.lane in _OWN_LANE
        and abs(o.bearing_deg) <= _AHEAD_DEG
    ]
    if not near:
        return nearest
    _, offset, _ = corridor_of(state).placed(objects).centre
    for i in near:
        o = objects[i]
        width = TYPICAL_SIZE_M.get(o.kind, SMALL_SIZE_M)[1]
        if not abs(offset[i]) > half_width_m + width / 2.0:  # NaN: in the path
            nearest = min(nearest, o.distance_m)
    return nearest


_AHEAD_DEG = 60.0
_OWN_LANE = (LaneRelation.EGO_LANE, LaneRelation.UNKNOWN)


def stop_distance_m(
    state: PerceptionState,
    safety: SafetyAssessment,
    config: ArbiterConfig,
    committed: bool = False,
) -> float:
    """The distance ahead within which a stop must stand still: the nearest of the obstacle in
    the path, a pedestrian or cyclist in the path, and the stop line of a red or yellow light
    or a stop sign that a stop at full braking can still make (one it cannot is no stop point:
    the car does not stand in the junction for it). Never negative."""
    points = [path_distance_m(state, math.inf, config.path_half_width_m) - config.stop_buffer_m]
    vru = _vulnerable_in_path(state, math.inf)
    if vru is not None:
        points.append(vru[1] - config.stop_buffer_m)
    light = state.traffic_light
    if line_stop(state, safety, config, committed):
        points.append(light.distance_m - config.line_buffer_m)
    junction = state.intersection
    if (
        junction.control is JunctionControl.STOP
        and junction.approaching
        and not junction.at_intersection
        and _line_makeable(junction.distance_m, safety, config)
    ):
        points.append(junction.distance_m - config.line_buffer_m)
    return max(min(points), 0.0)


def line_stop(
    state: PerceptionState, safety: SafetyAssessment, config: ArbiterConfig, committed: bool
) -> bool:
    """A red or yellow light whose line is a stop point: still makeable at full braking, or
    already being stopped for (``committed``)."""
    light = state.traffic_light
    return light.state in (TrafficLightState.RED, TrafficLightState.YELLOW) and (
        committed or _line_makeable(light.distance_m, safety, config)
    )


_VRU = (ObjectClass.PEDESTRIAN, ObjectClass.CYCLIST)


def _vulnerable_in_path(state: PerceptionState, within_m: float) -> tuple[str, float] | None:
    """The nearest pedestrian or cyclist in the path (``corridor.vru_in_path``: the swept path
    of a turn too) within ``within_m``, ahead of the ego's side (+-90 deg)."""
    nearest = None
    for obj, in_path in zip(state.objects, vru_in_path(state), strict=True):
        if (
            in_path
            and abs(obj.bearing_deg) <= 90.0
            and obj.distance_m <= within_m
            and (nearest is None or obj.distance_m < nearest[1])
        ):
            nearest = (obj.kind.value, obj.distance_m)
    return nearest


def _vulnerable_close(
    state: PerceptionState, clearance_m: float, raw: PerceptionState | None = None
) -> tuple[str, float] | None:
    """A pedestrian or cyclist at the front or beside the front corners (any bearing: one at
    the side can be 1 m from the bumper's centre and touch the body): do not move off. Not a
    pedestrian who stands beside the body, behind the bumper line, whom the body's sweep along
    the path passes ``BESIDE_CLEARANCE_M`` off (a car on a crossing with a walker waiting
    beside its front corner for it to clear drives on: Town02 route 15 seed 2 stood 150 s, the
    walker waiting for the car, the car for the walker); nor is a cyclist ever (a vehicle
    about to move, longer than its typical place says), nor an object whose numbers the input
    checks repaired (``raw``: a NaN speed they read as standing)."""
    perceived = raw.objects if raw is not None else state.objects
    if len(perceived) != len(state.objects):
        perceived = (None,) * len(state.objects)  # not the same objects: none is exempt
    near = [
        (o.kind.value, o.distance_m)
        for o, p in zip(state.objects, perceived, strict=True)
        if o.kind in _VRU
        and not o.distance_m >= clearance_m  # an unknown range: close
        and not (p is o and _passed_beside(state, o))
    ]
    return min(near, key=lambda n: n[1]) if near else None


def _passed_beside(state: PerceptionState, o: DetectedObject) -> bool:
    """A pedestrian standing beside the body (behind the bumper line) whose centre the body's
    sweep (``corridor.body_sweep_clearance_m``) passes by half its typical width and
    ``BESIDE_CLEARANCE_M``; an unknown speed or place is not (the worst)."""
    if o.kind is not ObjectClass.PEDESTRIAN:
        return False
    if not (math.isfinite(o.speed_mps) and o.speed_mps < STANDING_MPS):
        return False
    bearing = math.radians(o.bearing_deg)
    if not math.isfinite(bearing) or abs(bearing) <= math.pi / 2.0:
        return False
    length, width = TYPICAL_SIZE_M[ObjectClass.PEDESTRIAN]
    r = o.distance_m + length / 2.0
    clearance = body_sweep_clearance_m(state, r * math.cos(bearing), r * math.sin(bearing))
    return clearance >= width / 2.0 + BESIDE_CLEARANCE_M


def find_veto(recommendations: Sequence[Recommendation], config: ArbiterConfig) -> Veto | None:
    """Step 2: the highest-ASIL stop above the confidence threshold, if any."""
    candidates = [
        r
        for r in recommendations
        if r.stop and r.asil in config.veto_levels and r.confidence > config.veto_threshold
    ]
    if not candidates:
        return None
    r = max(candidates, key=lambda rec: (rec.asil.rank, rec.confidence))
    reason = r.reasoning[-1] if r.reasoning else "stop recommended"
    return Veto(r.agent, r.asil, r.confidence, reason)


def _conflict(a: Recommendation, b: Recommendation, config: ArbiterConfig) -> bool:
    if a.stop != b.stop:
        return True
    return not a.stop and abs(a.target_speed_kmh - b.target_speed_kmh) > config.conflict_speed_kmh


def conflicts(
    recommendations: Sequence[Recommendation], config: ArbiterConfig
) -> tuple[list[str], set[str]]:
    """Conflicting pairs (as text) and the set of agents that win at least one."""
    texts, winners = [], set()
    recs = list(recommendations)
    for i, a in enumerate(recs):
        for b in recs[i + 1 :]:
            if _conflict(a, b, config):
                win, lose = (a, b) if a.asil.rank >= b.asil.rank else (b, a)
                winners.add(win.agent)
                texts.append(f"{win.agent} over {lose.agent}")
    return texts, winners


def fusion_weights(
    recommendations: Sequence[Recommendation], winners: set[str], config: ArbiterConfig
) -> list[AgentWeight]:
    """``w_i = w_base,i * m_ASIL,i * c_i * b_conflict,i`` and each weight's share."""
    raw = []
    for r in recommendations:
        base = config.base_weights[r.agent]
        mult = config.asil_multipliers[r.asil]
        conf = clamp(r.confidence, 0.0, 1.0)
        bonus = config.conflict_bonus if r.agent in winners else 1.0
        raw.append((r.agent, base, mult, conf, bonus, base * mult * conf * bonus))
    total = sum(w[-1] for w in raw)
    return [AgentWeight(*w, share=w[-1] / total if total > 0 else 0.0) for w in raw]


@frozen
class Fused:
    target_speed_kmh: float
    steering_offset_m: float
    mode: DrivingMode
    weights: tuple[AgentWeight, ...]
    conflicts: tuple[str, ...]


def fuse(recommendations: Sequence[Recommendation], config: ArbiterConfig) -> Fused:
    """Step 3: ASIL-weighted fusion of target speed, steering offset and mode."""
    texts, winners = conflicts(recommendations, config)
    weights = fusion_weights(recommendations, winners, config)
    total = sum(w.weight for w in weights)
    if total <= 0.0:  # every confidence 0: take the most cautious advice
        slowest = min(recommendations, key=_speed)
        return Fused(
            _speed(slowest), slowest.steering_offset_m, slowest.mode, tuple(weights), tuple(texts)
        )
    target = sum(w.weight * _speed(r) for w, r in zip(weights, recommendations, strict=True))
    offset = sum(
        w.weight * r.steering_offset_m for w, r in zip(weights, recommendations, strict=True)
    )
    leader = max(zip(weights, recommendations, strict=True), key=lambda wr: wr[0].weight)[1]
    return Fused(target / total, offset / total, leader.mode, tuple(weights), tuple(texts))


def _speed(r: Recommendation) -> float:
    v = r.target_speed_kmh
    return 0.0 if r.stop or not math.isfinite(v) else max(v, 0.0)
