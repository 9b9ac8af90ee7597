"""Every reason the emergency checks write maps to its stable key (``emergency_kind``), so a
reworded reason fails here instead of turning into ``other`` in the benchmark's breakdown."""

from __future__ import annotations

import math

import pytest

from asildrive.agents.base import SafetyAssessment
from asildrive.knowledge.engine import QUIET
from asildrive.messages import (
    DetectedObject,
    LaneRelation,
    ObjectClass,
    PerceptionState,
    SafeState,
    SensorFault,
    SensorHealth,
    TrafficLightInfo,
    TrafficLightState,
    TtcSource,
    TtcTier,
)
from asildrive.orchestrator.arbiter import (
    EMERGENCY_KINDS,
    ArbiterConfig,
    emergency_checks,
    emergency_kind,
)


def _safety(**fields) -> SafetyAssessment:
    base = dict(
        ttc_s=math.inf,
        ttc_source=TtcSource.EGO_SPEED,
        closing_speed_mps=0.0,
        ttc_tier=TtcTier.LOW,
        emergency_brake_distance_m=0.0,
        r_collision=0.0,
        holistic_risk=0.0,
        safe_state=SafeState.NORMAL,
        rules=QUIET,
        closing_brake_distance_m=0.0,
    )
    return SafetyAssessment(**{**base, **fields})


def _walker(kind: ObjectClass, distance: float, bearing: float, lane: LaneRelation):
    return DetectedObject(kind, 0.9, distance, 0.0, bearing, lane=lane)


RED = TrafficLightInfo(TrafficLightState.RED, 5.0)
# (state, assessment, the one reason's start, its kind): each check firing alone
CASES = {
    "ttc": (PerceptionState(), _safety(ttc_s=1.2, ttc_tier=TtcTier.EMERGENCY), "emergency TTC"),
    "front_distance": (
        PerceptionState(front_distance_m=3.1),
        _safety(closing_brake_distance_m=5.0),
        "front distance 3.1 m below the braking distance 5.0 m",
    ),
    "standstill_hold": (
        PerceptionState(front_distance_m=2.1),
        _safety(),
        "2.1 m free in the path, inside the standstill clearance of 2.5 m: hold",
    ),
    "red_light": (
        PerceptionState(ego_speed_kmh=30.0, traffic_light=RED),
        _safety(),
        "red light 5.0 m ahead, inside stopping distance",
    ),
    "vru_in_path": (
        PerceptionState(
            ego_speed_kmh=30.0,
            objects=(_walker(ObjectClass.PEDESTRIAN, 8.0, 0.0, LaneRelation.EGO_LANE),),
        ),
        _safety(),
        "pedestrian in path 8.0 m ahead",
    ),
    "vru_in_path (cyclist)": (
        PerceptionState(
            ego_speed_kmh=30.0,
            objects=(_walker(ObjectClass.CYCLIST, 9.0, 10.0, LaneRelation.CROSSING),),
        ),
        _safety(),
        "cyclist in path 9.0 m ahead",
    ),
    "vru_close": (
        PerceptionState(
            objects=(_walker(ObjectClass.PEDESTRIAN, 1.5, 95.0, LaneRelation.SIDEWALK),),
        ),
        _safety(),
        "pedestrian 1.5 m from the front, inside the clearance of 2.0 m",
    ),
    "sensor_faults": (
        PerceptionState(
            sensors=SensorHealth((SensorFault.CAMERA_DROPOUT, SensorFault.LIDAR_DROPOUT))
        ),
        _safety(),
        "2 sensor faults > ODD allowance 1",
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_each_emergency_reason_maps_to_its_kind(case: str) -> None:
    state, safety, start = CASES[case]
    found = emergency_checks(state, safety, ArbiterConfig())
    assert len(found) == 1, [e.reason for e in found]
    reason = found[0].reason
    assert reason.startswith(start), reason
    assert emergency_kind(reason) == case.split(" ")[0]


def test_every_kind_is_produced_and_unknown_reasons_are_other() -> None:
    assert {kind for *_, kind in EMERGENCY_KINDS} == {c.split(" ")[0] for c in CASES}
    assert emergency_kind("something new") == "other"
    assert emergency_kind("") == "other"
    # the first check that fires decides, whatever follows in the list
    both = emergency_checks(
        PerceptionState(front_distance_m=3.0, traffic_light=RED, ego_speed_kmh=30.0),
        _safety(ttc_s=0.5, ttc_tier=TtcTier.EMERGENCY, closing_brake_distance_m=6.0),
        ArbiterConfig(),
    )
    kinds = [emergency_kind(e.reason) for e in both]
    assert kinds == ["ttc", "front_distance", "red_light"]
