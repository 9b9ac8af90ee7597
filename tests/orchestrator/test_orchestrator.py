"""Orchestrator: the cascade order, watchdog, deadline with a fake clock, input checks."""

from __future__ import annotations

import dataclasses
import math

from asildrive.messages import (
    DecidedBy,
    DetectedObject,
    DrivingMode,
    LaneRelation,
    ObjectClass,
    PerceptionState,
    SafeState,
    SensorFault,
    SensorHealth,
    TrafficLightInfo,
    TrafficLightState,
    WatchdogState,
)
from asildrive.orchestrator.orchestrator import Orchestrator, OrchestratorConfig
from asildrive.orchestrator.validation import problems_of, sanitize


class FakeClock:
    """Each call advances by the next step (seconds)."""

    def __init__(self, steps: list[float]) -> None:
        self.now, self.steps = 0.0, list(steps)

    def __call__(self) -> float:
        self.now += self.steps.pop(0) if self.steps else 0.0
        return self.now


def _ticks(orch: Orchestrator, states: list[PerceptionState]):
    return [orch.tick(s) for s in states]


def _cruise(t: float, **changes) -> PerceptionState:
    return dataclasses.replace(PerceptionState(timestamp_s=t, ego_speed_kmh=25.0), **changes)


def test_nominal_cruise_is_fused() -> None:
    d = Orchestrator().tick(_cruise(0.0))
    assert d.decided_by is DecidedBy.FUSION and not d.stop
    assert d.safe_state is SafeState.NORMAL and d.watchdog is WatchdogState.OK
    assert 20.0 < d.target_speed_kmh <= 30.0
    assert len(d.recommendations) == 4 and len(d.weights) == 4


def test_emergency_precedes_veto() -> None:
    lead = DetectedObject(ObjectClass.VEHICLE, 0.9, 6.0, 9.0, 0.0, LaneRelation.EGO_LANE)
    d = Orchestrator().tick(_cruise(0.0, objects=(lead,), front_distance_m=6.0))
    assert d.decided_by is DecidedBy.EMERGENCY and d.stop and d.mode is DrivingMode.EMERGENCY
    assert any("TTC" in e for e in d.emergency)


def test_red_light_inside_stopping_distance_stops() -> None:
    light = TrafficLightInfo(TrafficLightState.RED, 10.0)  # stopping distance at 25 km/h: 11 m
    d = Orchestrator().tick(_cruise(0.0, traffic_light=light))
    assert d.stop and any("red light" in e for e in d.emergency)
    far = Orchestrator().tick(
        _cruise(0.0, traffic_light=TrafficLightInfo(TrafficLightState.RED, 60))
    )
    assert not far.stop


def test_pedestrian_in_path_stops() -> None:
    ped = DetectedObject(ObjectClass.PEDESTRIAN, 0.9, 9.0, 6.9, 0.0, LaneRelation.CROSSING, True)
    d = Orchestrator().tick(_cruise(0.0, objects=(ped,)))
    assert d.stop and any("pedestrian in path" in e for e in d.emergency)


def test_too_many_faults_is_an_emergency_minimal_risk_stop() -> None:
    faults = SensorHealth(faults=(SensorFault.CAMERA_DROPOUT, SensorFault.LIDAR_DROPOUT))
    d = Orchestrator().tick(_cruise(0.0, sensors=faults))
    assert d.stop and d.mode is DrivingMode.MINIMAL_RISK


def test_watchdog_degrades_then_minimal_risk_stop() -> None:
    orch = Orchestrator(OrchestratorConfig(watchdog_ticks=5))
    good = orch.tick(_cruise(0.0))
    bad = [orch.tick(_cruise(0.05 * (i + 1), ego_speed_kmh=math.nan)) for i in range(5)]
    assert good.watchdog is WatchdogState.OK
    assert [d.watchdog for d in bad] == [WatchdogState.DEGRADED] * 4 + [WatchdogState.MINIMAL_RISK]
    assert all(d.safe_state.rank >= SafeState.DEGRADED.rank for d in bad)
    assert all(d.target_speed_kmh <= 15.0 for d in bad)  # half the 30 km/h limit
    assert bad[-1].stop and bad[-1].decided_by is DecidedBy.WATCHDOG
    assert "ego_speed_kmh=nan" in bad[0].input_problems
    # the bad ticks leave the 20-tick window one by one: minimal risk until fewer than 5
    # remain, degraded until none does, then normal driving again (1 s after the last bad tick)
    after = [orch.tick(_cruise(0.3 + 0.05 * i)).watchdog for i in range(16)]
    assert after == [WatchdogState.MINIMAL_RISK] * 15 + [WatchdogState.DEGRADED]
    recovered = [orch.tick(_cruise(1.1 + 0.05 * i)) for i in range(5)]
    assert [d.watchdog for d in recovered][-1] is WatchdogState.OK and not recovered[-1].stop


def test_stale_input_feeds_the_watchdog() -> None:
    orch = Orchestrator()
    orch.tick(_cruise(1.0))
    d = orch.tick(_cruise(1.0))
    assert d.watchdog is WatchdogState.DEGRADED and any("stale" in p for p in d.input_problems)


def test_deadline_overrun_counted_but_not_watchdog_by_default() -> None:
    clock = FakeClock([0.0, 0.010, 0.0, 0.080, 0.0, 0.020])  # start/end pairs: 10, 80, 20 ms
    orch = Orchestrator(clock=clock)
    ds = _ticks(orch, [_cruise(0.0), _cruise(0.05), _cruise(0.1)])
    assert [d.deadline_overrun for d in ds] == [False, True, False]
    assert [round(d.latency_ms) for d in ds] == [10, 80, 20]
    assert ds[-1].overruns_total == 1
    assert all(d.watchdog is WatchdogState.OK for d in ds)


def test_deadline_overrun_triggers_watchdog_when_enabled() -> None:
    clock = FakeClock([0.0, 0.080] * 3)
    orch = Orchestrator(
        OrchestratorConfig(overrun_triggers_watchdog=True, watchdog_ticks=2), clock=clock
    )
    ds = _ticks(orch, [_cruise(0.0), _cruise(0.05), _cruise(0.1)])
    assert [d.watchdog for d in ds] == [
        WatchdogState.OK,
        WatchdogState.DEGRADED,
        WatchdogState.MINIMAL_RISK,
    ]
    assert "deadline overrun on the previous tick" in ds[1].input_problems


def test_sanitize_reads_bad_values_at_their_worst() -> None:
    good = _cruise(0.0, front_distance_m=42.0)
    bad = _cruise(0.05, front_distance_m=math.inf, ego_speed_kmh=-3.0)
    clean, problems = sanitize(bad, good)
    assert problems == ["ego_speed_kmh=-3.0", "front_distance_m=inf"]
    # an unknown distance is 0 m; the ego speed keeps the last good value (control withholds
    # throttle while the raw one is unknown)
    assert clean.front_distance_m == 0.0 and clean.ego_speed_kmh == 25.0
    assert clean.timestamp_s == 0.05
    ghost = DetectedObject(ObjectClass.VEHICLE, math.nan, 5.0, 0.0, 0.0)
    clean, problems = sanitize(_cruise(0.1, objects=(ghost,)), None)
    assert problems == ["objects[0].confidence=nan"]
    assert clean.objects == (dataclasses.replace(ghost, confidence=1.0),)  # kept, certain
    assert problems_of(PerceptionState()) == []


def test_decision_carries_the_trace() -> None:
    d = Orchestrator().tick(_cruise(0.0))
    assert {r.agent for r in d.recommendations} == {
        "safety",
        "situation",
        "planning",
        "behavior",
    }
    assert all(r.reasoning for r in d.recommendations)
    assert d.tick == 1 and d.turn is not None
