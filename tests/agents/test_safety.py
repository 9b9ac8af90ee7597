"""Safety agent: the paper's TTC tiers, eq. (1) and safe-state thresholds, with hand numbers."""

from __future__ import annotations

import math

import pytest

from asildrive.agents.safety import (
    SafetyAgent,
    SafetyConfig,
    collision_risk,
    emergency_brake_distance_m,
    friction,
    holistic_risk,
    path_conflict_s,
    safe_state,
    ttc_tier,
)
from asildrive.knowledge.engine import RuleEngine
from asildrive.messages import (
    DetectedObject,
    DrivingMode,
    Environment,
    LaneRelation,
    ObjectClass,
    PerceptionState,
    RoadInfo,
    SafeState,
    SensorFault,
    SensorHealth,
    TtcSource,
    TtcTier,
)

CFG = SafetyConfig()
NO_RULES = RuleEngine([])


def _lead(distance: float, closing: float) -> DetectedObject:
    return DetectedObject(ObjectClass.VEHICLE, 0.9, distance, closing, 0.0, LaneRelation.EGO_LANE)


@pytest.mark.parametrize(
    ("ttc", "tier", "risk"),
    [
        (0.0, "emergency", 1.0),
        (1.499, "emergency", 1.0),
        (1.5, "warning", 0.7),
        (2.999, "warning", 0.7),
        (3.0, "caution", 0.4),
        (4.999, "caution", 0.4),
        (5.0, "low", 0.1),
        (math.inf, "low", 0.1),
    ],
)
def test_ttc_tier_boundaries(ttc: float, tier: str, risk: float) -> None:
    assert ttc_tier(ttc, CFG) == (TtcTier(tier), risk)


def test_friction_and_emergency_brake_distance() -> None:
    assert friction(0.0, CFG) == pytest.approx(0.9)
    assert friction(100.0, CFG) == pytest.approx(0.6)
    assert friction(50.0, CFG) == pytest.approx(0.75)
    # 10 m/s dry: 10*0.2 + 100 / (2 * 0.9 * 9.81 * 0.8) + 1 = 2 + 7.079 + 1
    assert emergency_brake_distance_m(10.0, 0.0, CFG) == pytest.approx(10.079, abs=1e-3)
    # wet roads need more room
    assert emergency_brake_distance_m(10.0, 100.0, CFG) > emergency_brake_distance_m(10.0, 0, CFG)
    assert emergency_brake_distance_m(0.0, 0.0, CFG) == pytest.approx(CFG.brake_margin_m)
    assert math.isfinite(emergency_brake_distance_m(math.nan, math.nan, CFG))


def test_distance_risk_raises_to_point_nine() -> None:
    assert collision_risk(10.0, front_m=5.0, brake_m=8.0, config=CFG) == 0.9
    assert collision_risk(10.0, front_m=9.0, brake_m=8.0, config=CFG) == 0.1
    assert collision_risk(1.0, front_m=5.0, brake_m=8.0, config=CFG) == 1.0  # max, not overwrite


def test_holistic_risk_equation() -> None:
    # 0.5*0.7 + 0.1*1 + 0.2*0.5 + 0.15 + 0.1 = 0.35 + 0.1 + 0.1 + 0.15 + 0.1
    assert holistic_risk(0.7, 1, 0.5, True, True, CFG) == pytest.approx(0.8)
    assert holistic_risk(0.1, 0, 0.0, False, False, CFG) == pytest.approx(0.05)
    assert holistic_risk(0.4, 0, 0.0, True, False, CFG) == pytest.approx(0.35)
    assert holistic_risk(1.0, 3, 1.0, True, True, CFG) == 1.0  # capped


@pytest.mark.parametrize(
    ("holistic", "r_collision", "state"),
    [
        (0.4, 0.1, SafeState.NORMAL),
        (0.4001, 0.1, SafeState.DEGRADED),
        (0.7, 0.4, SafeState.DEGRADED),
        (0.7001, 0.4, SafeState.MINIMAL_RISK),
        (1.0, 0.9, SafeState.MINIMAL_RISK),  # 0.9 is not > 0.9
        (0.5, 1.0, SafeState.SAFE_STOP),
    ],
)
def test_safe_state_thresholds(holistic: float, r_collision: float, state: SafeState) -> None:
    assert safe_state(holistic, r_collision, CFG) is state


def test_distance_rule_alone_is_a_minimal_risk_condition_at_most() -> None:
    # lead 5 m ahead, not closing, at 30 km/h: TTC inf, but inside the braking distance
    agent = SafetyAgent(engine=NO_RULES)
    faults = SensorHealth(faults=(SensorFault.CAMERA_DROPOUT,) * 3)
    state = PerceptionState(
        ego_speed_kmh=30.0, objects=(_lead(5.0, 0.0),), front_distance_m=5.0, sensors=faults
    )
    a = agent.assess(state)
    assert a.ttc_tier is TtcTier.LOW and a.r_collision == 0.9
    # 0.5 * 0.9 + 0.1 * 3 = 0.75 > 0.7
    assert a.holistic_risk == pytest.approx(0.75)
    assert a.safe_state is SafeState.MINIMAL_RISK


def test_emergency_ttc_gives_a_safe_stop() -> None:
    agent = SafetyAgent(engine=NO_RULES)
    state = PerceptionState(ego_speed_kmh=30.0, objects=(_lead(12.0, 10.0),), front_distance_m=12)
    a = agent.assess(state)
    assert a.ttc_source is TtcSource.RELATIVE_VELOCITY
    assert a.ttc_s == pytest.approx(1.2)
    assert a.r_collision == 1.0 and a.safe_state is SafeState.SAFE_STOP
    rec = agent.recommendation(state, a)
    assert rec.stop and rec.mode is DrivingMode.EMERGENCY and rec.confidence > 0.8


def test_ttc_from_consecutive_distances_then_ego_speed() -> None:
    agent = SafetyAgent(engine=NO_RULES)
    first = agent.assess(PerceptionState(timestamp_s=0.0, ego_speed_kmh=36.0, front_distance_m=40))
    assert first.ttc_source is TtcSource.EGO_SPEED
    assert first.ttc_s == pytest.approx(4.0)  # 40 m at 10 m/s
    second = agent.assess(
        PerceptionState(timestamp_s=0.1, ego_speed_kmh=36.0, front_distance_m=39.5)
    )
    assert second.ttc_source is TtcSource.DISTANCE_RATE
    assert second.closing_speed_mps == pytest.approx(5.0)
    assert second.ttc_s == pytest.approx(7.9)
    agent.reset()
    assert agent.assess(PerceptionState(timestamp_s=0.2, front_distance_m=30)).ttc_source is (
        TtcSource.EGO_SPEED
    )


def test_following_at_the_same_speed_is_not_an_emergency() -> None:
    agent = SafetyAgent(engine=NO_RULES)
    state = PerceptionState(ego_speed_kmh=30.0, objects=(_lead(16.0, 0.0),), front_distance_m=16)
    a = agent.assess(state)
    assert a.ttc_s == math.inf and a.safe_state is SafeState.NORMAL


def test_recommendation_slows_in_warning_and_degraded() -> None:
    agent = SafetyAgent(engine=NO_RULES)
    warning = PerceptionState(ego_speed_kmh=30.0, objects=(_lead(20, 10.0),), front_distance_m=20)
    rec = agent.recommend(warning)  # TTC 2 s: warning tier, holistic 0.35 normal
    assert rec.target_speed_kmh == pytest.approx(15.0)
    assert rec.mode is DrivingMode.DEFENSIVE
    degraded = PerceptionState(
        ego_speed_kmh=10.0,
        sensors=SensorHealth(faults=(SensorFault.LIDAR_DROPOUT,) * 4, perception_limitation=0.0),
    )
    rec = agent.recommend(degraded)  # 0.05 + 0.4 = 0.45: degraded
    assert rec.metrics["safe_state"] == "degraded"
    assert rec.target_speed_kmh == pytest.approx(30.0 * CFG.degraded_speed_factor)


def test_confidence_drops_with_perception_limitation() -> None:
    agent = SafetyAgent(engine=NO_RULES)
    clear = agent.recommend(PerceptionState())
    limited = agent.recommend(PerceptionState(sensors=SensorHealth(perception_limitation=1.0)))
    assert clear.confidence == pytest.approx(0.9)
    assert limited.confidence == pytest.approx(0.9 * 0.7)


def test_rules_read_the_raw_state_and_fire_on_unknown() -> None:
    agent = SafetyAgent()
    raw = PerceptionState(ego_speed_kmh=20.0, front_distance_m=math.nan)
    a = agent.assess(PerceptionState(ego_speed_kmh=20.0), rules_state=raw)
    assert any(t.on_unknown for t in a.rules.triggered)
    assert a.rules.stop


def test_heavy_rain_slows_with_rule_53() -> None:
    agent = SafetyAgent()
    rain = Environment(weather_preset="HardRainNoon", precipitation=90, wetness=100)
    rec = agent.recommend(PerceptionState(ego_speed_kmh=28.0, environment=rain))
    assert 53 in rec.metrics["triggered_rules"]
    assert rec.target_speed_kmh < 30.0 * 0.75


def test_a_jump_in_front_distance_is_a_new_object_not_a_closing_rate() -> None:
    agent = SafetyAgent(engine=NO_RULES)
    agent.assess(PerceptionState(timestamp_s=0.0, ego_speed_kmh=18.0, front_distance_m=100.0))
    a = agent.assess(PerceptionState(timestamp_s=0.05, ego_speed_kmh=18.0, front_distance_m=30))
    assert a.ttc_source is TtcSource.EGO_SPEED  # 1,400 m/s "closing" would be an absurd estimate
    assert a.ttc_s == pytest.approx(6.0)  # 30 m at 5 m/s


# --- path conflicts ---------------------------------------------------------------------------


def _mover(
    distance: float,
    bearing: float,
    heading: float | None,
    speed: float,
    kind: ObjectClass = ObjectClass.VEHICLE,
    lane: LaneRelation = LaneRelation.UNKNOWN,
) -> DetectedObject:
    return DetectedObject(
        kind, 0.9, distance, 0.0, bearing, lane, speed_mps=speed, heading_deg=heading
    )


def _conflict(*objects: DetectedObject, ego_kmh: float = 18.0) -> float:
    return path_conflict_s(PerceptionState(ego_speed_kmh=ego_kmh, objects=objects), CFG)


def test_a_car_crossing_ahead_from_the_left_is_a_path_conflict() -> None:
    # centre 12 m ahead, 8 m to the left, driving right across the ego's path at 4 m/s
    car = _mover(math.hypot(12.0, 8.0) - 2.3, math.degrees(math.atan2(8.0, 12.0)), -90.0, 4.0)
    t = _conflict(car)
    assert 0.5 < t < 3.0
    assert _conflict(car, ego_kmh=0.0) == math.inf  # standing still, the car passes in front


def test_the_car_turning_across_the_front_corner_is_an_emergency() -> None:
    """Random seed 1035, 0.8 s before the contact: centre 4.95 m ahead, 4.5 m left, heading
    -139 deg at 1.2 m/s, the ego at 15 km/h."""
    car = _mover(math.hypot(4.95, 4.5) - 2.3, math.degrees(math.atan2(4.5, 4.95)), -139.0, 1.2)
    assert _conflict(car, ego_kmh=15.0) < CFG.ttc_emergency_s


def test_traffic_that_does_not_cross_the_ego_box_is_no_conflict() -> None:
    oncoming = _mover(20.0, math.degrees(math.atan2(3.5, 22.0)), 180.0, 8.0)
    walker = _mover(6.0, math.degrees(math.atan2(-4.0, 6.0)), 0.0, 1.4, ObjectClass.PEDESTRIAN)
    unknown = _mover(5.0, 30.0, None, 4.0)  # no direction of travel: left to the TTC ahead
    lead = _mover(8.0, 0.0, 0.0, 2.0, lane=LaneRelation.EGO_LANE)  # the front TTC's job
    far = _mover(40.0, 10.0, -90.0, 8.0)
    assert _conflict(oncoming, walker, unknown, lead, far) == math.inf


def test_a_path_conflict_sets_the_ttc_when_it_is_sooner() -> None:
    car = _mover(math.hypot(4.95, 4.5) - 2.3, math.degrees(math.atan2(4.5, 4.95)), -139.0, 1.2)
    state = PerceptionState(ego_speed_kmh=15.0, objects=(car,))
    a = SafetyAgent(engine=NO_RULES).assess(state)
    assert a.ttc_source is TtcSource.PATH_CONFLICT and a.ttc_tier is TtcTier.EMERGENCY
    assert a.safe_state is SafeState.SAFE_STOP


def test_thresholds_compare_with_a_tolerance() -> None:
    """Eq. (1) is exactly 0.7 for R_c = 0.7, two faults and a red light; floating point makes
    it 0.7000000000000001, which must still be degraded (0.4 < R <= 0.7), not minimal risk."""
    from asildrive.agents.safety import SafetyConfig, holistic_risk, safe_state, ttc_tier
    from asildrive.messages import SafeState, TtcTier

    c = SafetyConfig()
    risk = holistic_risk(0.7, 2, 0.0, True, False, c)
    assert risk > 0.7  # the floating-point excess the tolerance absorbs
    assert safe_state(risk, 0.7, c) is SafeState.DEGRADED
    assert safe_state(0.7 + 1e-6, 0.7, c) is SafeState.MINIMAL_RISK
    assert safe_state(holistic_risk(0.7, 0, 0.25, False, False, c), 0.7, c) is SafeState.NORMAL
    assert (
        ttc_tier(1.5 - 1e-12, c)[0] is TtcTier.WARNING and ttc_tier(1.49, c)[0] is TtcTier.EMERGENCY
    )


# the ego half-way through a right turn, pointing 30 deg left of its path
_TURN = tuple(
    (
        2.0 * k * math.cos(math.radians(-30.0 - 3.0 * k)),
        2.0 * k * math.sin(math.radians(-30.0 - 3.0 * k)),
    )
    for k in range(1, 20)
)


def test_a_car_ahead_of_a_turning_ego_but_beside_its_path_is_no_conflict() -> None:
    # the oncoming lane runs beside the path (direction -30 deg), 3.5 m to its left; a car on it
    # 12 m down the lane drives towards the ego: across the ego's heading line, beside its path
    lane_x, lane_y = 1.75 + 12.0 * math.cos(math.radians(-30.0)), 3.03 - 6.0
    car = _mover(
        math.hypot(lane_x, lane_y) - 2.3, math.degrees(math.atan2(lane_y, lane_x)), 150.0, 3.0
    )
    straight = path_conflict_s(PerceptionState(ego_speed_kmh=10.0, objects=(car,)), CFG)
    turning = path_conflict_s(PerceptionState(ego_speed_kmh=10.0, objects=(car,), path=_TURN), CFG)
    assert straight < 5.0 and turning == math.inf


def test_a_walker_crossing_the_turns_exit_is_a_conflict_of_the_turn() -> None:
    # on the turn's path 8 m along it (5.9 m ahead, 5.4 m right), walking left at 0.5 m/s
    walker = _mover(
        math.hypot(5.9, 5.4) - 0.3,
        -math.degrees(math.atan2(5.4, 5.9)),
        90.0,
        0.5,
        ObjectClass.PEDESTRIAN,
    )
    straight = path_conflict_s(PerceptionState(ego_speed_kmh=12.0, objects=(walker,)), CFG)
    turning = path_conflict_s(
        PerceptionState(ego_speed_kmh=12.0, objects=(walker,), path=_TURN), CFG
    )
    assert turning < 3.0 and straight == math.inf


def test_a_path_conflict_in_the_caution_or_warning_tier_slows_from_the_speed_now() -> None:
    """At 14 km/h in a 30 km/h town the limit's factors (24 and 15 km/h) did nothing and the car
    braked only at TTC 1.5 s, inside the conflict zone (town_05 seed 0, an oncoming cyclist):
    the tier's factor applies to the speed now (at least the creep speed), so the car gives
    way while the conflict lasts."""
    car = _mover(math.hypot(12.0, 8.0) - 2.3, math.degrees(math.atan2(8.0, 12.0)), -90.0, 4.0)
    agent = SafetyAgent(engine=NO_RULES)
    for kmh in (14.0, 18.0):
        state = PerceptionState(ego_speed_kmh=kmh, objects=(car,), road=RoadInfo(30.0))
        a = agent.assess(state)
        assert a.ttc_source is TtcSource.PATH_CONFLICT
        assert a.ttc_tier in (TtcTier.CAUTION, TtcTier.WARNING)
        factor = (
            CFG.warning_speed_factor if a.ttc_tier is TtcTier.WARNING else CFG.caution_speed_factor
        )
        rec = agent.recommendation(state, a)
        assert rec.target_speed_kmh == pytest.approx(factor * max(kmh, CFG.yield_creep_kmh))
