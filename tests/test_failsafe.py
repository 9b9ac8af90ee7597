"""Fail-safe semantics of the decision stack (docs/safety.md), with hand-built perception states
and a simple closed loop around the stack (our ego's longitudinal model, no simulator)."""

from __future__ import annotations

import dataclasses
import itertools
import math
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from asildrive.agents.roster import DEFAULT_AGENTS, AgentSpec
from asildrive.agents.safety import SafetyConfig, friction
from asildrive.messages import (
    DecidedBy,
    DetectedObject,
    DrivingMode,
    Environment,
    IntersectionInfo,
    JunctionControl,
    LaneRelation,
    ObjectClass,
    PerceptionState,
    Recommendation,
    RoadInfo,
    TrafficLightInfo,
    TrafficLightState,
    WatchdogState,
)
from asildrive.orchestrator.orchestrator import Orchestrator, OrchestratorConfig
from asildrive.orchestrator.validation import OBJECT_RANGES, RANGES, _replace_path
from asildrive.stack import DecisionStack
from asildrive.world.ego import EgoVehicle

TICK = 0.05
SAFETY = SafetyConfig()


def _bad(low: float, high: float) -> tuple[object, ...]:
    """Every bad-value kind for a number valid in [low, high]."""
    return (math.nan, math.inf, -math.inf, low - 1.0, high + 1.0, None, "1")


STATE_BOUNDS = {path: (low, high) for path, low, high, _ in RANGES}


def _full_brake_distance(v_mps: float, wetness: float) -> float:
    decel = friction(wetness, SAFETY) * 9.81 * SAFETY.brake_efficiency
    return v_mps * SAFETY.reaction_time_s + v_mps * v_mps / (2.0 * decel)


def _drive_to(
    line_m: float, v0_kmh: float, wetness: float, *, obstacle: bool, ticks: int = 300
) -> tuple[float, float]:
    """Closed loop towards a red light's line (or a standing obstacle) ``line_m`` ahead of the
    front bumper: (distance left at the end, speed when the line was crossed, 0 if never)."""
    stack = DecisionStack()
    ego = EgoVehicle(0.0, 0.0, 0.0, v0_kmh / 3.6)
    mu = friction(wetness, SAFETY)
    env = Environment(precipitation=wetness, wetness=wetness)
    for k in range(ticks):
        left = line_m - ego.distance_m
        if left <= 0.0:
            return left, ego.speed_mps * 3.6
        if obstacle:
            extra = {"front_distance_m": left}
        else:
            extra = {"traffic_light": TrafficLightInfo(TrafficLightState.RED, left)}
        state = PerceptionState(
            timestamp_s=k * TICK,
            ego_speed_kmh=ego.speed_mps * 3.6,
            environment=env,
            road=RoadInfo(speed_limit_kmh=50.0),
            **extra,
        )
        _, command = stack.step(state)
        ego.step(command, TICK, mu)
    return line_m - ego.distance_m, 0.0


# --- braking authority ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("v0_kmh", "line_m", "wetness"), [(50.0, 30.0, 100.0), (50.0, 25.0, 0.0), (30.0, 8.0, 0.0)]
)
def test_the_cases_that_crossed_on_red_now_stop_before_the_line(
    v0_kmh: float, line_m: float, wetness: float
) -> None:
    # before: 24.9, 15.8 and 15.4 km/h over the line (a fixed brake pedal of 0.5)
    left, crossed_at = _drive_to(line_m, v0_kmh, wetness, obstacle=False)
    assert crossed_at == 0.0 and left > 0.0


@settings(max_examples=40, deadline=None)
@given(
    v0_kmh=st.floats(10.0, 60.0),
    slack_m=st.floats(0.5, 40.0),
    wetness=st.floats(0.0, 100.0),
    obstacle=st.booleans(),
)
def test_a_stop_never_crosses_a_line_or_an_obstacle_it_can_stop_for(
    v0_kmh: float, slack_m: float, wetness: float, obstacle: bool
) -> None:
    """Wherever full braking can stop short of it, the line (the obstacle) is not crossed."""
    line_m = _full_brake_distance(v0_kmh / 3.6, wetness) + slack_m
    left, crossed_at = _drive_to(line_m, v0_kmh, wetness, obstacle=obstacle)
    assert crossed_at == 0.0 and left > 0.0, (left, crossed_at)


def test_a_stop_brakes_as_hard_as_its_distance_needs() -> None:
    stack = DecisionStack()
    light = TrafficLightInfo(TrafficLightState.RED, 14.0)  # inside 14.6 m at 3 m/s^2
    _, far = stack.step(PerceptionState(ego_speed_kmh=30.0, traffic_light=light))
    stack.reset()
    near = TrafficLightInfo(TrafficLightState.RED, 9.0)
    decision, close = stack.step(PerceptionState(ego_speed_kmh=30.0, traffic_light=near))
    assert decision.stop and decision.stop_distance_m == pytest.approx(8.5)
    assert close.brake > far.brake >= 0.5 and close.throttle == 0.0


# --- standstill: no throttle with anything inside the stopping envelope ----------------------


@pytest.mark.parametrize("speed_kmh", [0.0, 3.0])
@pytest.mark.parametrize("front_m", [0.0, 0.5, 1.0, 1.5, 2.0, 2.4])
def test_no_throttle_with_an_obstacle_inside_the_clearance(
    speed_kmh: float, front_m: float
) -> None:
    state = PerceptionState(timestamp_s=1.0, ego_speed_kmh=speed_kmh, front_distance_m=front_m)
    decision, command = DecisionStack().step(state)
    assert decision.stop and command.throttle == 0.0 and command.brake > 0.0


@pytest.mark.parametrize("kind", [ObjectClass.VEHICLE, ObjectClass.STATIC, ObjectClass.PEDESTRIAN])
@pytest.mark.parametrize("bearing_deg", [0.0, 20.0, -30.0])
def test_no_throttle_with_an_object_in_the_path_inside_the_clearance(
    kind: ObjectClass, bearing_deg: float
) -> None:
    obj = DetectedObject(kind, 0.9, 1.5, 0.0, bearing_deg)  # lane unknown, 1.5 m ahead
    state = PerceptionState(timestamp_s=1.0, objects=(obj,))
    decision, command = DecisionStack().step(state)
    assert decision.stop and command.throttle == 0.0


def test_it_pulls_away_once_the_path_is_clear() -> None:
    """Past the standstill clearance (2.5 m) the hold ends; the Planning agent's time-gap law
    on the free space (issue 16) lets the car close in only beyond its 4 m standstill gap."""
    near = PerceptionState(timestamp_s=1.0, front_distance_m=3.0)
    decision, command = DecisionStack().step(near)
    assert not decision.emergency and command.throttle == 0.0
    clear = PerceptionState(timestamp_s=1.0, front_distance_m=6.0)
    decision, command = DecisionStack().step(clear)
    assert not decision.stop and command.throttle > 0.0


# --- unknowns at their worst ------------------------------------------------------------------

PEDESTRIAN = DetectedObject(
    ObjectClass.PEDESTRIAN, 0.9, 1.0, 0.0, 0.0, LaneRelation.EGO_LANE, speed_mps=0.0
)
OBJECT_BAD = [(name, v) for name, low, high, _ in OBJECT_RANGES for v in _bad(low, high)]


@pytest.mark.parametrize("speed_kmh", [0.0, 10.0])
@pytest.mark.parametrize(("field", "value"), OBJECT_BAD)
def test_an_object_with_a_bad_number_still_stops_the_car(
    speed_kmh: float, field: str, value: object
) -> None:
    """The issue's case (a pedestrian 1 m ahead whose bearing is NaN got throttle 0.75) and
    every other bad-value kind on every number of the object, standing and moving."""
    obj = dataclasses.replace(PEDESTRIAN, **{field: value})
    state = PerceptionState(timestamp_s=1.0, ego_speed_kmh=speed_kmh, objects=(obj,))
    decision, command = DecisionStack().step(state)
    assert decision.stop and command.throttle == 0.0, (decision.emergency, command)
    assert decision.input_problems


# (path, speeds, a state whose stop needs that number): an unknown value must still stop the
# car. A car standing at a stop sign may go once it has stopped, so that case is moving only.
RED = {"traffic_light": TrafficLightInfo(TrafficLightState.RED, 5.0)}
STOP_SIGN = {
    "intersection": IntersectionInfo(approaching=True, distance_m=5.0, control=JunctionControl.STOP)
}
STOP_FIELDS = [
    (path, speed, context)
    for path, speeds, context in (
        ("front_distance_m", (0.0, 20.0), {}),
        ("front_distance_m", (0.0, 20.0), RED),
        ("traffic_light.distance_m", (0.0, 20.0), RED),
        ("intersection.distance_m", (20.0,), STOP_SIGN),
    )
    for speed in speeds
]


@pytest.mark.parametrize(("path", "speed_kmh", "context"), STOP_FIELDS)
@pytest.mark.parametrize("kind", range(7))
def test_an_unknown_distance_the_stop_reads_is_no_throttle(
    path: str, speed_kmh: float, context: dict, kind: int
) -> None:
    value = _bad(*STATE_BOUNDS[path])[kind]
    state = PerceptionState(timestamp_s=1.0, ego_speed_kmh=speed_kmh, **context)
    state = _replace_path(state, path, value)
    decision, command = DecisionStack().step(state)
    assert command.throttle == 0.0, (path, value, decision.emergency, command)
    assert decision.input_problems


@pytest.mark.parametrize("value", _bad(*STATE_BOUNDS["ego_speed_kmh"]))
def test_an_unknown_ego_speed_is_no_throttle(value: object) -> None:
    state = PerceptionState(timestamp_s=1.0, ego_speed_kmh=value)  # type: ignore[arg-type]
    decision, command = DecisionStack().step(state)
    assert command.throttle == 0.0 and command.brake > 0.0 and decision.input_problems


def test_a_front_distance_nan_every_other_tick_trips_the_watchdog_within_1_s() -> None:
    stack = DecisionStack()
    first_stop = None
    for k in range(40):
        bad = k % 2 == 1
        front = math.nan if bad else 100.0
        state = PerceptionState(timestamp_s=k * TICK, ego_speed_kmh=30.0, front_distance_m=front)
        decision, command = stack.step(state)
        if bad:
            assert command.throttle == 0.0  # read as 0 m: full brake on every NaN tick
        if decision.watchdog is WatchdogState.MINIMAL_RISK and first_stop is None:
            first_stop = k
    assert first_stop is not None and first_stop * TICK <= 1.0


def test_one_bad_timestamp_costs_two_ticks_not_the_rest_of_the_drive() -> None:
    orch = Orchestrator()
    stamps = [1.0, 1.05, 1.1, 1e6, 1.2, 1.25] + [1.25 + 0.05 * i for i in range(1, 30)]
    decisions = [orch.tick(PerceptionState(timestamp_s=t, ego_speed_kmh=20.0)) for t in stamps]
    bad = [i for i, d in enumerate(decisions) if d.input_problems]
    assert bad == [3, 4]
    assert all(d.watchdog is not WatchdogState.MINIMAL_RISK for d in decisions)
    assert decisions[-1].watchdog is WatchdogState.OK and not decisions[-1].stop


# --- fusion and following ---------------------------------------------------------------------


def _lead(gap_m: float, ego_mps: float, lead_mps: float) -> DetectedObject:
    heading = 0.0 if lead_mps > 0.3 else None
    return DetectedObject(
        ObjectClass.VEHICLE,
        0.95,
        gap_m,
        ego_mps - lead_mps,
        0.0,
        LaneRelation.EGO_LANE,
        speed_mps=lead_mps,
        heading_deg=heading,
    )


def test_a_lead_pulling_away_gives_one_smooth_start_not_a_toggle() -> None:
    stack = DecisionStack()
    ego = EgoVehicle(0.0, 0.0, 0.0, 0.0)
    lead_x, lead_v, pedals = 3.0, 0.0, []
    for k in range(80):
        lead_v = min(lead_v + TICK, 8.0)
        lead_x += lead_v * TICK
        gap = lead_x - ego.distance_m
        state = PerceptionState(
            timestamp_s=k * TICK,
            ego_speed_kmh=ego.speed_mps * 3.6,
            objects=(_lead(gap, ego.speed_mps, lead_v),),
            front_distance_m=gap,
        )
        decision, command = stack.step(state)
        assert decision.target_speed_kmh <= (decision.recommendations[2].speed_cap_kmh or 1e9)
        ego.step(command, TICK, 0.9)
        pedals.append("t" if command.throttle > 0 else "b")
    switches = sum(a != b for a, b in itertools.pairwise(pedals))
    assert switches <= 2 and pedals[-1] == "t", "".join(pedals)


def test_a_lead_at_the_same_speed_is_followed_not_braked_for_at_full() -> None:
    v = 50.0 / 3.6
    state = PerceptionState(
        timestamp_s=1.0,
        ego_speed_kmh=50.0,
        objects=(_lead(20.0, v, v),),
        front_distance_m=20.0,
        road=RoadInfo(speed_limit_kmh=50.0),
    )
    decision, command = DecisionStack().step(state)
    assert not decision.stop and decision.mode is not DrivingMode.EMERGENCY
    assert command.brake < 1.0 and 142 not in decision.triggered_rules


def test_the_following_cap_binds_over_fusion() -> None:
    state = PerceptionState(timestamp_s=1.0, objects=(_lead(3.5, 0.0, 0.5),), front_distance_m=3.5)
    decision = Orchestrator().tick(state)
    planning = next(r for r in decision.recommendations if r.agent == "planning")
    assert planning.speed_cap_kmh == 0.0 and decision.target_speed_kmh == 0.0


# --- failing agents ---------------------------------------------------------------------------


class _Faulty:
    """Wraps a real agent and misbehaves: raise, NaN advice or a hang (on its first
    ``times`` calls, then it behaves)."""

    def __init__(self, agent: object, how: str, times: int = 1_000_000) -> None:
        self._agent, self.how, self.times = agent, how, times
        self.name, self.asil = agent.name, agent.asil  # type: ignore[attr-defined]

    def __getattr__(self, name: str) -> object:
        return getattr(self._agent, name)

    def _misbehave(self, rec: Recommendation) -> Recommendation:
        self.times -= 1
        if self.times < 0:
            return rec
        if self.how == "raise":
            raise RuntimeError("boom")
        if self.how == "hang":
            time.sleep(1.0)
        return dataclasses.replace(rec, target_speed_kmh=math.nan)

    def recommend(self, state: PerceptionState) -> Recommendation:
        return self._misbehave(self._agent.recommend(state))  # type: ignore[attr-defined]

    def recommendation(self, state: PerceptionState, a: object) -> Recommendation:
        rec = self._agent.recommendation(state, a)  # type: ignore[attr-defined]
        return self._misbehave(rec)

    def reset(self) -> None:
        self._agent.reset()  # type: ignore[attr-defined]


def _orchestrator(
    victim: str, how: str, timeout_s: float | None = None, times: int = 1_000_000
) -> Orchestrator:
    specs = tuple(
        AgentSpec(s.name, s.asil, s.base_weight, lambda c, s=s: _Faulty(s.make(c), how, times))
        if s.name == victim
        else s
        for s in DEFAULT_AGENTS
    )
    return Orchestrator(OrchestratorConfig(agents=specs, agent_timeout_s=timeout_s))


CRUISE = PerceptionState(timestamp_s=1.0, ego_speed_kmh=20.0)


@pytest.mark.parametrize("how", ["raise", "nan"])
@pytest.mark.parametrize("victim", ["situation", "planning", "behavior"])
def test_a_failing_agent_is_left_out_and_the_others_decide(victim: str, how: str) -> None:
    decision = _orchestrator(victim, how).tick(CRUISE)
    assert decision.failed_agents == (victim,)
    assert not decision.stop and math.isfinite(decision.target_speed_kmh)
    assert victim not in {w.agent for w in decision.weights}
    failed = next(r for r in decision.recommendations if r.agent == victim)
    assert failed.confidence == 0.0 and failed.reasoning[0].startswith("failed: ")


@pytest.mark.parametrize("how", ["raise", "nan"])
def test_a_failing_safety_agent_forces_a_minimal_risk_stop(how: str) -> None:
    decision = _orchestrator("safety", how).tick(CRUISE)
    assert decision.failed_agents == ("safety",)
    assert decision.stop and decision.mode is DrivingMode.MINIMAL_RISK
    assert decision.decided_by is DecidedBy.WATCHDOG


@pytest.mark.parametrize("victim", ["safety", "behavior"])
def test_a_hung_agent_cannot_hold_the_tick(victim: str) -> None:
    """The ticks return while the agent still hangs (its 1 s sleep), with it marked failed. The
    latency itself (<= 2x the deadline) is measured by the fault suite, not asserted here."""
    orch = _orchestrator(victim, "hang", timeout_s=0.04)
    try:
        start = time.perf_counter()
        for k in range(3):  # the hung agent is still busy on the later ticks
            decision = orch.tick(dataclasses.replace(CRUISE, timestamp_s=1.0 + k * TICK))
            assert decision.failed_agents == (victim,)
            assert decision.stop is (victim == "safety")
        assert time.perf_counter() - start < 1.0  # three ticks did not wait for the hang
    finally:
        orch.close()


def test_a_hung_agent_is_asked_again_once_it_has_returned() -> None:
    orch = _orchestrator("behavior", "hang", timeout_s=0.04, times=1)  # hangs 1 s, once
    try:
        first = orch.tick(CRUISE)
        assert first.failed_agents == ("behavior",)
        time.sleep(1.1)  # it returns; its late answer is dropped
        later = [
            orch.tick(dataclasses.replace(CRUISE, timestamp_s=2.0 + k * TICK)) for k in range(2)
        ]
        assert later[0].failed_agents == () and later[1].failed_agents == ()
    finally:
        orch.close()
