"""CARLA's BehaviorAgent as a driver: the published behaviour, faithful where it is bad."""

from __future__ import annotations

import dataclasses
import itertools
import math

import pytest

from asildrive.drivers.baselines.behavior import PROFILES, BehaviorDriver
from asildrive.drivers.baselines.carla_control import CarlaPid
from asildrive.errors import UserError
from asildrive.messages import (
    DetectedObject,
    IntersectionInfo,
    JunctionControl,
    LaneGeometry,
    LaneRelation,
    ObjectClass,
    PerceptionState,
    RoadInfo,
    RouteTurn,
    RouteView,
    TrafficLightInfo,
    TrafficLightState,
    Turn,
)


def straight(bend: float = 0.0, turns: tuple[RouteTurn, ...] = ()) -> RouteView:
    """A path along +x from the ego at the origin (yaw 0); ``bend`` > 0 curves it left."""
    path = tuple((2.0 * i, bend * (2.0 * i) ** 2) for i in range(1, 40))
    return RouteView(turns=turns, path=path, pose=(0.0, 0.0, 0.0))


def state(speed: float = 27.0, limit: float = 30.0, **fields) -> PerceptionState:
    return PerceptionState(ego_speed_kmh=speed, road=RoadInfo(speed_limit_kmh=limit), **fields)


def thing(kind: ObjectClass, distance: float, speed_mps: float = 0.0, **fields) -> DetectedObject:
    fields.setdefault("lane", LaneRelation.EGO_LANE)
    fields.setdefault("bearing_deg", 0.0)
    return DetectedObject(kind, 1.0, distance, 0.0, speed_mps=speed_mps, **fields)


def walker(distance: float, **fields) -> DetectedObject:
    return thing(ObjectClass.PEDESTRIAN, distance, **fields)


def red(distance: float) -> PerceptionState:
    return state(speed=20.0, traffic_light=TrafficLightInfo(TrafficLightState.RED, distance))


def run(driver: BehaviorDriver, s: PerceptionState, route: RouteView | None = None):
    return driver.step(s, route or straight())


def test_profiles_are_behavior_types() -> None:
    n = PROFILES["normal"]
    assert (n.max_speed, n.speed_lim_dist, n.speed_decrease, n.safety_time) == (50, 3, 10, 3)
    assert (n.min_proximity_threshold, n.braking_distance) == (10, 5)
    assert PROFILES["cautious"].braking_distance == 6 and PROFILES["aggressive"].max_speed == 70
    assert BehaviorDriver("aggressive").config["tailgate_counter"] == -1


def test_unknown_profile_lists_the_choices() -> None:
    with pytest.raises(UserError, match="cautious, normal, aggressive"):
        BehaviorDriver("reckless")


def test_red_light_within_5_m_of_the_centre_is_an_emergency_stop() -> None:
    decision, cmd = run(BehaviorDriver(), red(2.0))  # bumper 2 m: centre 4.35 m
    assert decision.stop and (cmd.throttle, cmd.brake, cmd.steer) == (0.0, 0.5, 0.0)
    for far in (4.0, 8.0):  # centre 6.35 m / 10.35 m: beyond the published 5 m
        decision, cmd = run(BehaviorDriver(), red(far))
        assert not decision.stop and cmd.brake == 0.0 and cmd.throttle > 0.0


def test_red_light_is_remembered_until_it_turns() -> None:
    d = BehaviorDriver()
    assert run(d, red(2.0))[0].stop
    assert run(d, red(9.0))[0].stop  # _last_traffic_light: still red, still stopping
    green = state(traffic_light=TrafficLightInfo(TrafficLightState.GREEN, 2.0))
    assert not run(d, green)[0].stop


def test_unknown_light_state_near_the_line_counts_as_red() -> None:
    unknown = state(traffic_light=TrafficLightInfo(TrafficLightState.UNKNOWN, 1.0))
    assert run(BehaviorDriver(), unknown)[0].stop


def test_pedestrian_brakes_only_inside_braking_distance() -> None:
    decision, cmd = run(BehaviorDriver(), state(objects=(walker(4.0),)))
    assert decision.stop and cmd.brake == 0.5
    for ahead in (6.0, 8.0):  # a hazard at 6 m (gap > 5 m), filtered at 8 m: no brake
        decision, cmd = run(BehaviorDriver(), state(objects=(walker(ahead),)))
        assert not decision.stop and decision.target_speed_kmh == 27.0 and cmd.brake == 0.0


def test_pedestrian_on_a_crosswalk_counts_only_in_the_ego_lane() -> None:
    on_lane = walker(3.0, lane=LaneRelation.CROSSING)
    aside = walker(3.0, lane=LaneRelation.CROSSING, bearing_deg=45.0)  # ~3.9 m to the left
    sidewalk = walker(1.0, lane=LaneRelation.SIDEWALK)
    assert run(BehaviorDriver(), state(objects=(on_lane,)))[0].stop
    assert not run(BehaviorDriver(), state(objects=(aside, sidewalk)))[0].stop


def test_vehicle_in_lane_closer_than_braking_distance_is_an_emergency_stop() -> None:
    car = thing(ObjectClass.VEHICLE, 4.0)
    assert run(BehaviorDriver(), state(objects=(car,)))[0].stop
    oncoming = dataclasses.replace(car, lane=LaneRelation.ONCOMING)
    assert not run(BehaviorDriver(), state(objects=(oncoming,)))[0].stop


@pytest.mark.parametrize(
    ("ego_kmh", "lead_kmh", "gap", "target"),
    [
        (50.0, 20.0, 10.0, 10.0),  # TTC 1.2 s < 3: lead - speed_decrease
        (30.0, 20.0, 12.0, 20.0),  # TTC 4.3 s in [3, 6): the lead's speed
        (10.0, 2.0, 12.0, 5.0),  # TTC 5.4 s, lead 2 km/h: min_speed 5
        (20.0, 20.0, 12.0, 50.0),  # dv floored at 1 m/s: TTC 12 s: cruise (max_speed 50)
    ],
)
def test_car_following_manager_ttc_branches(ego_kmh, lead_kmh, gap, target) -> None:
    lead = thing(ObjectClass.VEHICLE, gap, speed_mps=lead_kmh / 3.6)
    s = state(speed=ego_kmh, limit=60.0, objects=(lead,))  # detection range max(10, 60/3)
    decision, _ = run(BehaviorDriver(), s)
    assert not decision.stop and decision.target_speed_kmh == pytest.approx(target)


def test_vehicle_beyond_limit_over_3_is_not_followed() -> None:
    lead = thing(ObjectClass.VEHICLE, 6.0, speed_mps=0.0)  # centre 10.75 m > max(10, 30/3)
    decision, _ = run(BehaviorDriver(), state(objects=(lead,)))
    assert not decision.stop and decision.target_speed_kmh == 27.0


@pytest.mark.parametrize(
    ("profile", "limit", "target"),
    [
        ("normal", 30.0, 27.0),
        ("cautious", 30.0, 24.0),
        ("aggressive", 30.0, 29.0),
        ("normal", 90.0, 50.0),
        ("cautious", 90.0, 40.0),
        ("aggressive", 90.0, 70.0),
    ],
)
def test_cruise_is_limit_minus_speed_lim_dist_capped(profile, limit, target) -> None:
    decision, _ = run(BehaviorDriver(profile), state(limit=limit))
    assert decision.target_speed_kmh == target


def test_left_turn_at_the_junction_ahead_targets_limit_minus_5() -> None:
    near = straight(turns=(RouteTurn(Turn.LEFT, 8.0),))  # look-ahead 3 + 0.5 v + 3 x 2 m
    assert run(BehaviorDriver(), state(), near)[0].target_speed_kmh == 25.0
    far = straight(turns=(RouteTurn(Turn.LEFT, 30.0),))
    assert run(BehaviorDriver(), state(), far)[0].target_speed_kmh == 27.0
    ahead = straight(turns=(RouteTurn(Turn.STRAIGHT, 8.0),))
    assert run(BehaviorDriver(), state(), ahead)[0].target_speed_kmh == 27.0


def test_stop_sign_is_ignored() -> None:
    stop_sign = IntersectionInfo(
        approaching=True, distance_m=2.0, control=JunctionControl.STOP, at_intersection=True
    )
    decision, cmd = run(BehaviorDriver(), state(speed=20.0, intersection=stop_sign))
    assert not decision.stop and cmd.brake == 0.0 and cmd.throttle > 0.0


def test_lateral_pid_steers_toward_the_bend() -> None:
    for bend, sign in ((-0.02, 1.0), (0.02, -1.0)):
        d = BehaviorDriver()
        steers = [run(d, state(), straight(bend))[1].steer for _ in range(5)]
        assert all(sign * s > 0.0 for s in steers)
        assert steers[0] == pytest.approx(0.1 * sign)  # at most 0.1 per tick
        assert all(abs(b - a) <= 0.1 + 1e-12 for a, b in itertools.pairwise(steers))


def test_lane_geometry_fallback_without_a_pose() -> None:
    right_of_us = LaneGeometry(center_offset_m=1.0)  # we are left of the centre
    _, cmd = BehaviorDriver().step(state(lane=right_of_us), RouteView())
    assert cmd.steer > 0.0


def test_carla_pid_buffers_ten_errors() -> None:
    pid = CarlaPid(0.0, 1.0, 0.0, dt=1.0)
    outputs = [pid.step(0.05) for _ in range(16)]
    assert outputs[0] == 0.0  # one sample: no integral yet
    assert outputs[1] == pytest.approx(0.1) and outputs[-1] == pytest.approx(0.5)  # 10 kept
    assert CarlaPid(0.0, 0.05, 0.0).step(1.0) == 0.0


def test_reset_replays_the_same_commands() -> None:
    d = BehaviorDriver("cautious")
    states = [state(speed=v, objects=(walker(9.0 - 0.5 * i),)) for i, v in enumerate(range(10))]
    route = straight(-0.01)
    first = [d.step(s, route)[1] for s in states]
    d.reset(7)
    again = [d.step(s, route)[1] for s in states]
    assert first == again and len({c.steer for c in first}) > 1
    assert d.step(states[0], route)[0].tick == len(states)


def test_command_is_in_range_for_nan_everywhere() -> None:
    nan = math.nan
    ped = DetectedObject(ObjectClass.PEDESTRIAN, nan, nan, nan, nan, LaneRelation.UNKNOWN)
    car = DetectedObject(ObjectClass.VEHICLE, nan, nan, nan, nan, speed_mps=nan)
    s = PerceptionState(
        ego_speed_kmh=nan,
        objects=(ped, car),
        lane=LaneGeometry(nan, nan, nan, nan),
        traffic_light=TrafficLightInfo(TrafficLightState.GREEN, nan),
        road=RoadInfo(speed_limit_kmh=nan),
    )
    routes = (RouteView(path=((nan, nan),) * 3, pose=(nan, nan, nan)), RouteView())
    for route in routes:
        decision, cmd = BehaviorDriver().step(s, route)
        assert cmd.is_valid() and decision.stop  # a NaN pedestrian is right there
        clear = dataclasses.replace(s, objects=())
        _, cmd = BehaviorDriver().step(clear, route)
        assert cmd.is_valid()


@pytest.mark.parametrize(
    ("kind", "inside", "outside"),
    [(ObjectClass.PEDESTRIAN, 50.0, 65.0), (ObjectClass.VEHICLE, 25.0, 35.0)],
)
def test_hazard_cone_is_60_deg_for_walkers_30_for_vehicles(kind, inside, outside) -> None:
    near = thing(kind, 2.0, bearing_deg=inside)
    assert run(BehaviorDriver(), state(objects=(near,)))[0].stop
    wide = dataclasses.replace(near, bearing_deg=-outside)
    assert not run(BehaviorDriver(), state(objects=(wide,)))[0].stop


def test_drives_a_short_episode_in_town(world, tmp_path) -> None:
    from asildrive.episode import run_episode
    from asildrive.world.scenario import load_scenario

    driver = BehaviorDriver()
    result = run_episode(
        world, driver, None, load_scenario("random", 3), 3, steps=200, out_dir=tmp_path / "behavior"
    )
    s = result.summary
    assert s["steps"] == 200 and s["distance_m"] > 30.0
    assert s["collisions"]["total"] == 0 and s["off_road"] == 0
