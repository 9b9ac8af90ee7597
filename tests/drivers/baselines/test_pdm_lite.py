"""PDM-Lite baseline: forecast-box braking, 0.72 x limit cruise, IDM to red lights and stop
signs (stop, then go), lateral PID sign, determinism and NaN safety."""

from __future__ import annotations

import dataclasses
import math

from asildrive.defaults import EGO_LENGTH_M, TICK_S
from asildrive.drivers.baselines.forecast import HALF_EXTENTS
from asildrive.drivers.baselines.pdm_lite import PdmLiteDriver, idm_target_speed
from asildrive.messages import (
    ControlCommand,
    DetectedObject,
    IntersectionInfo,
    JunctionControl,
    LaneGeometry,
    ObjectClass,
    PerceptionState,
    RoadInfo,
    RouteView,
    TrafficLightInfo,
    TrafficLightState,
)

STRAIGHT = RouteView(path=tuple((2.0 * i, 0.0) for i in range(60)), pose=(0.0, 0.0, 0.0))


def state(speed_kmh: float, **fields: object) -> PerceptionState:
    return PerceptionState(ego_speed_kmh=speed_kmh, road=RoadInfo(speed_limit_kmh=50.0), **fields)


def obj_at(
    kind: ObjectClass, x: float, y: float, speed: float, heading_deg: float | None
) -> DetectedObject:
    """An object whose centre is at (x, y) of the ego frame (origin at the ego's centre)."""
    bx, by = x - EGO_LENGTH_M / 2.0, y  # from the front bumper
    centre = math.hypot(bx, by)
    return DetectedObject(
        kind=kind,
        confidence=1.0,
        distance_m=centre - HALF_EXTENTS[kind][0],
        closing_speed_mps=0.0,
        bearing_deg=math.degrees(math.atan2(by, bx)),
        speed_mps=speed,
        heading_deg=heading_deg,
    )


def drive(driver: PdmLiteDriver, make, v: float, ticks: int) -> tuple[list[float], float]:
    """A point-mass ego under the driver's command (3.5 m/s^2 full throttle, 7.85 full brake,
    0.03 1/s drag); ``make(x, v)`` builds the state at position x. Speeds, final x."""
    x, speeds = 0.0, []
    for _ in range(ticks):
        _, cmd = driver.step(make(x, v), STRAIGHT)
        a = 3.5 * cmd.throttle - 7.85 * cmd.brake - 0.03 * v
        v = max(v + a * TICK_S, 0.0)
        x += v * TICK_S
        speeds.append(v)
    return speeds, x


def test_brakes_when_a_crossing_vehicles_forecast_overlaps_and_not_when_it_passes_clear() -> None:
    d = PdmLiteDriver()
    v = 30.0  # km/h: 8.3 m/s, the ego covers ~17 m in the 2 s forecast
    crossing = obj_at(ObjectClass.VEHICLE, 20.0, -10.0, 5.0, 90.0)  # from the right, heading left
    dec, cmd = d.step(state(v, objects=(crossing,)), STRAIGHT)
    assert dec.stop and cmd.brake == 1.0 and cmd.throttle == 0.0
    d.reset(0)
    leaving = obj_at(ObjectClass.VEHICLE, 20.0, -10.0, 5.0, -90.0)  # driving away to the right
    dec, cmd = d.step(state(v, objects=(leaving,)), STRAIGHT)
    assert not dec.stop and cmd.brake == 0.0 and cmd.throttle > 0.0
    d.reset(0)
    walker = obj_at(ObjectClass.PEDESTRIAN, 14.0, -4.0, 1.4, 90.0)  # crossing from the right
    dec, _ = d.step(state(v, objects=(walker,)), STRAIGHT)
    assert dec.target_speed_kmh < v and any(
        "pedestrian" in r for r in dec.recommendations[0].reasoning
    )


def test_cruises_toward_0_72_of_the_limit_and_64_near_a_junction() -> None:
    d = PdmLiteDriver()
    dec, _ = d.step(state(0.0), STRAIGHT)
    assert math.isclose(dec.target_speed_kmh, 36.0)
    fast = dataclasses.replace(state(0.0), road=RoadInfo(speed_limit_kmh=120.0))
    assert math.isclose(d.step(fast, STRAIGHT)[0].target_speed_kmh, 0.72 * 120.0)
    near = dataclasses.replace(fast, intersection=IntersectionInfo(distance_m=20.0))
    assert math.isclose(d.step(near, STRAIGHT)[0].target_speed_kmh, 64.0)
    d.reset(0)
    speeds, _ = drive(d, lambda x, v: state(v * 3.6), 0.0, 600)
    assert abs(speeds[-1] * 3.6 - 36.0) < 3.0


def test_stops_for_a_red_light_with_the_idm_gap() -> None:
    d = PdmLiteDriver()
    line = 40.0  # m from the front bumper at x = 0

    def make(x: float, v: float) -> PerceptionState:
        light = TrafficLightInfo(TrafficLightState.RED, line - x)
        return state(v * 3.6, traffic_light=light)

    speeds, x = drive(d, make, 30.0 / 3.6, 400)
    gap = line - x  # bumper to line; the source's 6 m is from the ego's centre
    assert speeds[-1] < 0.05
    assert 0.0 < gap < 6.0 - EGO_LENGTH_M / 2.0 + 1.0


def test_stops_at_a_stop_sign_then_proceeds() -> None:
    d = PdmLiteDriver()
    line = 25.0

    def make(x: float, v: float) -> PerceptionState:
        dist = line - x
        junction = IntersectionInfo(
            at_intersection=dist < 0.0, distance_m=max(dist, 0.0), control=JunctionControl.STOP
        )
        return state(v * 3.6, intersection=junction)

    speeds, x = drive(d, make, 20.0 / 3.6, 600)
    stopped = [i for i, v in enumerate(speeds) if v < 0.1]
    assert stopped, "never stopped"
    assert speeds[-1] > 3.0 and x > line  # cleared, then drove on over the line
    d.reset(0)
    speeds, x = drive(d, make, 20.0 / 3.6, stopped[0] + 1)
    assert 0.0 < line - x < 3.0  # stopped within the source's clearing distance


def test_idm_target_is_the_ego_speed_after_0_05_s_of_idm() -> None:
    free = idm_target_speed(10.0, 0.0, 5.0, 0.0, math.inf, 4.0, 0.25)
    assert math.isclose(free, 5.0 + 0.05 * 24.0 * (1 - 0.5**4), rel_tol=0.02)
    assert idm_target_speed(10.0, 4.5, 8.0, 0.0, 6.0, 4.0, 0.25) == 0.0


def test_steers_right_toward_a_path_that_bends_right() -> None:
    bend = RouteView(path=tuple((x, -0.03 * x * x) for x in range(0, 40, 2)), pose=(0.0, 0.0, 0.0))
    _, cmd = PdmLiteDriver().step(state(30.0), bend)
    assert cmd.steer > 0.05
    left = RouteView(path=tuple((x, 0.03 * x * x) for x in range(0, 40, 2)), pose=(0.0, 0.0, 0.0))
    assert PdmLiteDriver().step(state(30.0), left)[1].steer < -0.05
    lane = state(30.0, lane=LaneGeometry(curvature_1pm=-0.05))  # no pose: the lane's arc
    assert PdmLiteDriver().step(lane, RouteView())[1].steer > 0.05


def test_reset_replays_exactly() -> None:
    d = PdmLiteDriver()
    crossing = obj_at(ObjectClass.PEDESTRIAN, 15.0, -4.0, 1.2, 90.0)

    def run(seed: int) -> list[ControlCommand]:
        d.reset(seed)
        return [d.step(state(20.0 + i, objects=(crossing,)), STRAIGHT)[1] for i in range(30)]

    assert run(3) == run(3)
    assert run(3) != run(4)  # the seeded steer noise


def test_command_in_range_for_a_nan_state() -> None:
    nan = float("nan")
    junk = DetectedObject(ObjectClass.VEHICLE, nan, nan, nan, nan, speed_mps=nan, heading_deg=nan)
    s = PerceptionState(
        timestamp_s=nan,
        ego_speed_kmh=nan,
        objects=(junk, dataclasses.replace(junk, kind=ObjectClass.PEDESTRIAN)),
        lane=LaneGeometry(nan, nan, nan, nan),
        intersection=IntersectionInfo(distance_m=nan, control=JunctionControl.STOP),
        traffic_light=TrafficLightInfo(TrafficLightState.RED, nan),
        road=RoadInfo(speed_limit_kmh=nan),
    )
    d = PdmLiteDriver()
    for route in (RouteView(path=((nan, nan), (1.0, nan)), pose=(nan, 0.0, nan)), RouteView()):
        dec, cmd = d.step(s, route)
        assert cmd.is_valid() and cmd.brake == 1.0 and dec.stop


def test_drives_a_short_episode_in_our_town(world) -> None:
    from asildrive.episode import run_episode
    from asildrive.world.scenario import load_scenario

    result = run_episode(
        world, PdmLiteDriver(), None, load_scenario("random", 3), 3, steps=200, trace=False
    )
    assert result.summary["outcome"] not in ("collision", "off_road")
    assert result.summary["distance_m"] > 20.0
