"""nuPlan IDM baseline: the acceleration law, the equilibrium gap behind a steady lead, the lead
taken from the expanded path only, a red light's stop line, determinism and NaN safety."""

from __future__ import annotations

import dataclasses
import math

from asildrive.defaults import TICK_S
from asildrive.drivers.baselines.idm import CONFIG, IdmDriver, idm_acceleration
from asildrive.messages import (
    ControlCommand,
    DetectedObject,
    IntersectionInfo,
    LaneGeometry,
    ObjectClass,
    PerceptionState,
    RoadInfo,
    RouteView,
    TrafficLightInfo,
    TrafficLightState,
)

STRAIGHT = RouteView(path=tuple((2.0 * i, 0.0) for i in range(60)), pose=(0.0, 0.0, 0.0))


def state(speed_kmh: float, limit_kmh: float = 50.0, **fields: object) -> PerceptionState:
    return PerceptionState(
        ego_speed_kmh=speed_kmh, road=RoadInfo(speed_limit_kmh=limit_kmh), **fields
    )


def lead(gap: float, speed: float, lateral_deg: float = 0.0) -> DetectedObject:
    return DetectedObject(
        kind=ObjectClass.VEHICLE,
        confidence=1.0,
        distance_m=gap,
        closing_speed_mps=0.0,
        bearing_deg=lateral_deg,
        speed_mps=speed,
        heading_deg=0.0 if speed > 0.0 else None,
    )


def drive(driver: IdmDriver, make, v: float, ticks: int) -> tuple[list[float], float]:
    """A point-mass ego under the command, on the driver's nominal pedal map (so it tracks the
    plan); ``make(t, x, v)`` builds the state at time t and position x. Speeds, final x."""
    x, speeds = 0.0, []
    for k in range(ticks):
        _, cmd = driver.step(make(k * TICK_S, x, v), STRAIGHT)
        a = CONFIG["full_throttle_mps2"] * cmd.throttle - CONFIG["full_brake_mps2"] * cmd.brake
        v = max(v + a * TICK_S, 0.0)
        x += v * TICK_S
        speeds.append(v)
    return speeds, x


def test_idm_acceleration_matches_a_hand_worked_value() -> None:
    # v 10, v0 15, gap 20, lead 8 m/s: s* = 1 + 10 * 1.5 + 10 * 2 / (2 * sqrt(1 * 3)) = 21.7735
    # a = 1 * (1 - (10/15)^4 - (21.7735/20)^2) = 1 - 0.197531 - 1.185213 = -0.382744
    assert math.isclose(idm_acceleration(10.0, 15.0, 20.0, 8.0), -0.382744, abs_tol=1e-5)
    # free road at v0/2: 1 - 1/16; a gap below s0 counts as s0
    assert math.isclose(idm_acceleration(5.0, 10.0, math.inf, 0.0), 0.9375)
    assert idm_acceleration(0.0, 10.0, 0.2, 0.0) == idm_acceleration(0.0, 10.0, 1.0, 0.0) == 0.0


def test_settles_at_the_equilibrium_gap_behind_a_steady_lead() -> None:
    v_lead, v0 = 8.0, 50.0 / 3.6
    s0, headway, delta = 1.0, 1.5, 4
    expected = (s0 + v_lead * headway) / math.sqrt(1.0 - (v_lead / v0) ** delta)
    gap0, ticks = 30.0, 1200  # 60 s

    def make(t: float, x: float, v: float) -> PerceptionState:
        return state(v * 3.6, objects=(lead(gap0 + v_lead * t - x, v_lead),))

    speeds, x = drive(IdmDriver(), make, v_lead, ticks)
    gap, v = gap0 + v_lead * ticks * TICK_S - x, speeds[-1]
    assert abs(gap - expected) < 0.5 and abs(v - v_lead) < 0.1


def test_lead_is_taken_from_the_expanded_path_only() -> None:
    d = IdmDriver()
    beside = lead(15.0, 0.0, lateral_deg=14.0)  # ~3.7 m left at 15 m: the next lane
    dec, cmd = d.step(state(30.0, objects=(beside,)), STRAIGHT)
    assert "free road" in dec.recommendations[0].reasoning and cmd.throttle > 0.0
    ahead = lead(15.0, 0.0)
    dec, cmd = d.step(state(30.0, objects=(beside, ahead)), STRAIGHT)
    assert any("lead vehicle" in r for r in dec.recommendations[0].reasoning)
    assert cmd.brake > 0.0 and cmd.throttle == 0.0


def test_stops_before_a_red_lights_line_and_ignores_yellow() -> None:
    line = 40.0

    def make(t: float, x: float, v: float) -> PerceptionState:
        return state(v * 3.6, traffic_light=TrafficLightInfo(TrafficLightState.RED, line - x))

    speeds, x = drive(IdmDriver(), make, 30.0 / 3.6, 600)
    assert speeds[-1] < 0.05 and 0.0 < line - x < 3.0
    yellow = TrafficLightInfo(TrafficLightState.YELLOW, 10.0)
    dec, _ = IdmDriver().step(state(30.0, traffic_light=yellow), STRAIGHT)
    assert "free road" in dec.recommendations[0].reasoning  # nuPlan: only red is an obstacle


def test_desired_speed_is_the_lane_limit() -> None:
    d = IdmDriver()
    assert math.isclose(d.desired_speed(state(0.0, limit_kmh=72.0)), 20.0)
    assert d.desired_speed(state(0.0, limit_kmh=float("nan"))) == CONFIG["target_velocity_mps"]


def test_reset_replays_exactly() -> None:
    d = IdmDriver()

    def run(seed: int) -> list[ControlCommand]:
        d.reset(seed)
        return [
            d.step(state(20.0 + i, objects=(lead(20.0 - i, 3.0),)), STRAIGHT)[1] for i in range(20)
        ]

    assert run(5) == run(5)


def test_command_in_range_for_a_nan_state() -> None:
    nan = float("nan")
    junk = DetectedObject(ObjectClass.VEHICLE, nan, nan, nan, nan, speed_mps=nan, heading_deg=nan)
    s = PerceptionState(
        timestamp_s=nan,
        ego_speed_kmh=nan,
        objects=(junk, dataclasses.replace(junk, kind=ObjectClass.STATIC)),
        lane=LaneGeometry(nan, nan, nan, nan),
        intersection=IntersectionInfo(distance_m=nan),
        traffic_light=TrafficLightInfo(TrafficLightState.RED, nan),
        road=RoadInfo(speed_limit_kmh=nan),
    )
    d = IdmDriver()
    for route in (RouteView(path=((nan, nan), (1.0, nan)), pose=(nan, 0.0, nan)), RouteView()):
        dec, cmd = d.step(s, route)
        assert cmd.is_valid() and cmd.brake == 1.0 and dec.stop


def test_drives_a_short_episode_in_our_town(world) -> None:
    from asildrive.episode import run_episode
    from asildrive.world.scenario import load_scenario

    result = run_episode(
        world, IdmDriver(), None, load_scenario("random", 3), 3, steps=200, trace=False
    )
    assert result.summary["outcome"] not in ("collision", "off_road")
    assert result.summary["distance_m"] > 20.0
