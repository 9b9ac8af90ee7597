"""Privileged perception: detection and miss model, tracking, faults, free space, determinism."""

from __future__ import annotations

import dataclasses
import functools
import math
import random

import pytest

from asildrive.messages import (
    IntersectionInfo,
    ObjectClass,
    PerceptionState,
    RoadInfo,
    SensorFault,
    TrafficLightInfo,
    TrafficLightState,
)
from asildrive.perception.privileged import PrivilegedConfig, PrivilegedPerception
from asildrive.world.base import ActorState, Observation
from asildrive.world.weather import lidar_range_m, preset, visibility_range_m
from support import EGO_LENGTH, ego_state, observation

CLEAR = preset("ClearNoon")
STORM_NIGHT = preset("HardRainNight")
CAR_LENGTH = 4.5
RED_AT_30 = TrafficLightInfo(TrafficLightState.RED, 30.0)
_obs = functools.partial(observation, weather=CLEAR, light=RED_AT_30)  # this module's world


def _car_at_gap(gap: float, id: str = "lead", y: float = 0.0, **kw: object) -> ActorState:
    """A car ahead of the default ego whose rear bumper is ``gap`` m from the ego's front."""
    x = EGO_LENGTH / 2.0 + gap + CAR_LENGTH / 2.0
    return ActorState(id, ObjectClass.VEHICLE, x, y, 0.0, 0.0, CAR_LENGTH, 1.8, **kw)  # type: ignore[arg-type]


def _detections(obs: Observation, seeds: range = range(20)) -> int:
    return sum(1 for seed in seeds if PrivilegedPerception(seed).perceive(obs).objects)


class ScriptedRng:
    """``random()`` answers from a script (then 1.0: every detection draw misses); real gauss."""

    def __init__(self, script: list[float]) -> None:
        self.script = list(script)
        self.draws = 0
        self._gauss = random.Random(0).gauss

    def random(self) -> float:
        self.draws += 1
        return self.script.pop(0) if self.script else 1.0

    def gauss(self, mu: float, sigma: float) -> float:
        return self._gauss(mu, sigma)


# --- detection ----------------------------------------------------------------------------


def test_a_car_20_m_ahead_in_clear_noon_is_detected() -> None:
    obs = _obs((_car_at_gap(20.0),))
    assert _detections(obs) >= 18  # P = 0.975 per draw


def test_detected_object_fields() -> None:
    state = PrivilegedPerception(1).perceive(_obs((_car_at_gap(20.0),), ego=ego_state(speed=10.0)))
    (obj,) = state.objects
    assert obj.kind is ObjectClass.VEHICLE
    assert obj.distance_m == pytest.approx(20.0, abs=1.0)  # sigma (0.01 d + 0.05) = 0.25 m
    assert obj.bearing_deg == pytest.approx(0.0, abs=2.0)
    assert obj.closing_speed_mps == pytest.approx(10.0, abs=0.75)  # a standing car
    assert obj.confidence == pytest.approx(0.975, abs=0.1)
    assert state.ego_speed_kmh == pytest.approx(36.0)


def test_bearing_is_positive_to_the_left() -> None:
    left = _car_at_gap(20.0, "left", y=5.0)
    right = _car_at_gap(20.0, "right", y=-5.0)
    state = PrivilegedPerception(2).perceive(_obs((left, right)))
    bearings = sorted(o.bearing_deg for o in state.objects)
    expected = math.degrees(math.atan2(5.0, 20.0 + CAR_LENGTH / 2.0))  # 12.7 deg
    assert bearings == [pytest.approx(-expected, abs=2.0), pytest.approx(expected, abs=2.0)]


def test_a_parked_car_is_reported_as_static() -> None:
    state = PrivilegedPerception(3).perceive(_obs((_car_at_gap(15.0, parked=True),)))
    assert [o.kind for o in state.objects] == [ObjectClass.STATIC]


def test_an_occluded_actor_is_never_detected() -> None:
    obs = _obs((_car_at_gap(20.0),), occluded=frozenset({"lead"}))
    assert _detections(obs, range(50)) == 0


def test_hard_rain_night_at_60_m_is_rarer_than_clear_noon_at_20_m() -> None:
    far_in_storm = _detections(_obs((_car_at_gap(60.0),), weather=STORM_NIGHT), range(40))
    near_in_clear = _detections(_obs((_car_at_gap(20.0),), weather=CLEAR), range(40))
    assert far_in_storm < near_in_clear
    assert far_in_storm <= 2  # beyond the 12 m camera range of HardRainNight: never
    assert near_in_clear >= 36


def test_detection_falls_with_weather_at_the_same_distance() -> None:
    clear = _detections(_obs((_car_at_gap(8.0),), weather=CLEAR), range(60))
    storm = _detections(_obs((_car_at_gap(8.0),), weather=STORM_NIGHT), range(60))
    assert storm < clear


def test_actor_beyond_the_camera_range_is_not_detected() -> None:
    assert _detections(_obs((_car_at_gap(160.0),)), range(20)) == 0  # ClearNoon camera: 150 m


# --- tracking -----------------------------------------------------------------------------


def test_a_tracked_object_is_held_for_track_hold_ticks_without_new_draws() -> None:
    hold = PrivilegedConfig().track_hold_ticks
    perception = PrivilegedPerception(0)
    rng = ScriptedRng([0.0])  # the first draw detects, every later draw misses
    perception.rng = rng  # type: ignore[assignment]
    car = (_car_at_gap(20.0),)
    seen = [bool(perception.perceive(_obs(car, tick=t)).objects) for t in range(hold + 3)]
    assert seen[: hold + 1] == [True] * (hold + 1)  # ticks 0..hold: held by the tracker
    assert rng.draws == 3  # tick 0 (acquired), then one miss each at ticks hold + 1, hold + 2
    assert seen[hold + 1 :] == [False, False]  # lost, and every new draw misses


def test_an_expired_track_is_reacquired_by_a_new_draw() -> None:
    hold = PrivilegedConfig().track_hold_ticks
    perception = PrivilegedPerception(0)
    perception.rng = ScriptedRng([0.0, 0.0])  # type: ignore[assignment]
    car = (_car_at_gap(20.0),)
    seen = [bool(perception.perceive(_obs(car, tick=t)).objects) for t in range(2 * hold + 4)]
    assert all(seen[: 2 * hold + 2])  # acquired at 0, re-acquired at hold + 1, held again
    assert not seen[2 * hold + 2]


def test_a_track_is_lost_when_the_object_is_hidden() -> None:
    perception = PrivilegedPerception(0)
    perception.rng = ScriptedRng([0.0])  # type: ignore[assignment]
    car = (_car_at_gap(20.0),)
    assert perception.perceive(_obs(car, tick=0)).objects
    assert not perception.perceive(_obs(car, tick=1, occluded=frozenset({"lead"}))).objects
    assert not perception.perceive(_obs(car, tick=2)).objects  # must be re-acquired: a miss


def test_a_track_is_lost_when_the_object_leaves_the_observation() -> None:
    perception = PrivilegedPerception(0)
    perception.rng = ScriptedRng([0.0])  # type: ignore[assignment]
    car = (_car_at_gap(20.0),)
    assert perception.perceive(_obs(car, tick=0)).objects
    assert not perception.perceive(_obs((), tick=1)).objects
    assert not perception.perceive(_obs(car, tick=2)).objects


# --- faults -------------------------------------------------------------------------------


def test_camera_dropout_removes_objects_light_and_halves_lane_confidence() -> None:
    car = (_car_at_gap(40.0),)  # beyond the LiDAR's near field: only the camera reports it
    healthy = PrivilegedPerception(4).perceive(_obs(car))
    blind = PrivilegedPerception(4).perceive(_obs(car, faults=(SensorFault.CAMERA_DROPOUT,)))
    assert healthy.objects and blind.objects == ()
    assert healthy.traffic_light == RED_AT_30
    assert blind.traffic_light == TrafficLightInfo(TrafficLightState.UNKNOWN, 30.0)
    assert healthy.lane.confidence == pytest.approx(1.0)  # clear weather, no occlusion
    # 0.5 for the camera, times (1 - 0.5 L) with L = 0.35 for one fault
    assert blind.lane.confidence == pytest.approx(0.5 * (1.0 - 0.5 * 0.35))
    assert blind.sensors.faults == (SensorFault.CAMERA_DROPOUT,)
    assert blind.sensors.perception_limitation == pytest.approx(0.35)
    assert blind.front_distance_m == pytest.approx(40.0, abs=0.5)  # the LiDAR still sees it


def test_with_the_camera_out_the_lidar_still_reports_its_near_field() -> None:
    faults = (SensorFault.CAMERA_DROPOUT,)
    obs = _obs((_car_at_gap(20.0),), faults=faults)
    assert _detections(obs) >= 18  # P = 0.98 (1 - 0.015) per draw
    state = PrivilegedPerception(4).perceive(obs)
    assert [o.kind for o in state.objects] == [ObjectClass.VEHICLE]
    assert state.objects[0].distance_m == pytest.approx(20.0, abs=1.0)


def test_lidar_and_camera_dropout_are_faults_and_limit_perception() -> None:
    car = (_car_at_gap(20.0),)
    faults = (SensorFault.CAMERA_DROPOUT, SensorFault.LIDAR_DROPOUT)
    healthy = PrivilegedPerception(5).perceive(_obs(car))
    blind = PrivilegedPerception(5).perceive(_obs(car, faults=faults))
    assert healthy.sensors.faults == () and healthy.sensors.perception_limitation == 0.0
    assert blind.sensors.faults == faults
    assert blind.sensors.fault_count == 2
    assert blind.sensors.perception_limitation == pytest.approx(0.7)
    assert blind.sensors.perception_limitation > healthy.sensors.perception_limitation
    assert blind.objects == ()
    reach = lidar_range_m(CLEAR)
    assert (blind.front_distance_m, blind.front_left_distance_m) == (reach, reach)


def test_perception_limitation_is_capped_at_one() -> None:
    faults = (
        SensorFault.CAMERA_DROPOUT,
        SensorFault.LIDAR_DROPOUT,
        SensorFault.DELAYED_DATA,
        SensorFault.LOCALIZATION,
    )
    state = PrivilegedPerception(0).perceive(_obs(weather=STORM_NIGHT, faults=faults))
    assert state.sensors.perception_limitation == 1.0


def test_lidar_dropout_leaves_free_space_to_the_camera() -> None:
    state = PrivilegedPerception(6).perceive(
        _obs((_car_at_gap(20.0),), faults=(SensorFault.LIDAR_DROPOUT,))
    )
    assert state.front_distance_m == pytest.approx(20.0, abs=0.5)  # 3x noise: sigma 0.09 m
    assert state.objects  # the camera works


def test_frozen_camera_repeats_the_last_objects() -> None:
    perception = PrivilegedPerception(7)
    first = perception.perceive(_obs((_car_at_gap(20.0),), tick=0))
    frozen = perception.perceive(_obs((), tick=1, faults=(SensorFault.CAMERA_FROZEN,)))
    assert first.objects
    assert frozen.objects == first.objects
    assert frozen.traffic_light.state is TrafficLightState.UNKNOWN


def test_delayed_data_ages_the_timestamp() -> None:
    on_time = PrivilegedPerception(0).perceive(_obs(tick=100))
    late = PrivilegedPerception(0).perceive(_obs(tick=100, faults=(SensorFault.DELAYED_DATA,)))
    assert on_time.timestamp_s == pytest.approx(5.0)
    assert late.timestamp_s == pytest.approx(4.8)
    early = PrivilegedPerception(0).perceive(_obs(tick=1, faults=(SensorFault.DELAYED_DATA,)))
    assert early.timestamp_s == 0.0  # never negative


def test_occlusion_share_adds_to_the_limitation() -> None:
    actors = (_car_at_gap(10.0, "a"), _car_at_gap(10.0, "b", y=10.0))
    state = PrivilegedPerception(0).perceive(_obs(actors, occluded=frozenset({"b"})))
    assert state.sensors.perception_limitation == pytest.approx(0.3 * 0.5)


# --- the LiDAR's near field (360 deg) -------------------------------------------------------


def _walker(x: float, y: float, id: str = "p", speed: float = 0.0) -> ActorState:
    return ActorState(id, ObjectClass.PEDESTRIAN, x, y, math.pi / 2, speed, 0.5, 0.5)


def _from_bumper(x: float, y: float, length: float = 0.5) -> tuple[float, float]:
    """(distance, bearing) of an actor centred at (x, y) as the module defines them: from the
    default ego's front bumper to its centre less half its length, and the centre's bearing."""
    dx, dy = x - EGO_LENGTH / 2.0, y
    return math.hypot(dx, dy) - length / 2.0, math.degrees(math.atan2(dy, dx))


@pytest.mark.parametrize(("x", "y"), [(1.0, 1.9), (1.5, -1.6), (-0.5, 2.2), (0.8, -2.8)])
def test_a_walker_beside_the_front_corner_is_reported(x: float, y: float) -> None:
    """Issue 16: a walker beside the car's front corner (bearing 100-150 deg, 1-3 m from the
    bumper) while the ego turns; the camera does not see it, the roof LiDAR does."""
    distance, bearing = _from_bumper(x, y)
    assert 100.0 < abs(bearing) < 150.0 and 1.0 < distance < 3.5  # where the walker was
    obs = _obs((_walker(x, y),))
    assert _detections(obs) >= 18
    (obj,) = PrivilegedPerception(1).perceive(obs).objects
    assert obj.kind is ObjectClass.PEDESTRIAN
    assert obj.distance_m == pytest.approx(distance, abs=0.3)
    assert obj.bearing_deg == pytest.approx(bearing, abs=3.0)
    camera_only = PrivilegedConfig(near_field_m=0.0)  # the model before the near field
    assert not PrivilegedPerception(1, camera_only).perceive(obs).objects


def test_a_car_behind_keeps_its_bearing_and_its_distance_from_the_front_bumper() -> None:
    behind = ActorState("behind", ObjectClass.VEHICLE, -12.0, 0.0, 0.0, 3.0, CAR_LENGTH, 1.8)
    obs = _obs((behind,))
    assert _detections(obs) >= 18
    for seed in range(10):
        objects = PrivilegedPerception(seed).perceive(obs).objects
        for obj in objects:
            assert abs(obj.bearing_deg) >= 175.0  # straight behind: +-180, wrapped not clamped
            assert -180.0 <= obj.bearing_deg <= 180.0
            # front bumper (2.35) to the car's centre (-12) less its half length: 12.1 m
            assert obj.distance_m == pytest.approx(14.35 - CAR_LENGTH / 2.0, abs=0.5)
            assert obj.closing_speed_mps == pytest.approx(3.0, abs=0.75)  # it closes in
    state = PrivilegedPerception(0).perceive(obs)
    assert state.front_distance_m == lidar_range_m(CLEAR)  # not in the front sector


def test_outside_the_camera_view_nothing_beyond_the_near_field_is_reported() -> None:
    near = PrivilegedConfig().near_field_m
    far_behind = _walker(-(near + 5.0), 0.0, "behind")
    far_beside = _walker(-20.0, near, "beside")  # bearing about 125 deg, 38 m
    ahead = _car_at_gap(near + 10.0, "ahead")  # the camera's: reported
    assert _from_bumper(far_beside.x, far_beside.y)[0] > near
    obs = _obs((far_behind, far_beside, ahead))
    ids = set()
    for seed in range(20):
        perception = PrivilegedPerception(seed)
        perception.perceive(obs)
        ids.update(perception.seen_ids)
    assert ids == {"ahead"}


def test_the_weather_cuts_the_near_field_to_the_lidar_range() -> None:
    reach = lidar_range_m(STORM_NIGHT)  # 23.7 m
    assert reach < PrivilegedConfig().near_field_m
    just_beyond = _obs((_walker(-(reach + 2.35 + 1.0), 0.0),), weather=STORM_NIGHT)
    assert _detections(just_beyond, range(40)) == 0
    within = _obs((_walker(-10.0, 0.0),), weather=STORM_NIGHT)
    assert _detections(within, range(40)) >= 12  # P = 0.98 (1 - 0.46) = 0.53: rain scatters


@pytest.mark.parametrize("fault", [SensorFault.LIDAR_DROPOUT, SensorFault.LIDAR_FROZEN])
def test_with_the_lidar_out_the_near_field_beyond_the_camera_view_is_gone(
    fault: SensorFault,
) -> None:
    beside, ahead = _walker(1.0, 1.9, "beside"), _car_at_gap(20.0, "ahead")
    seen: dict[str, list[set[str]]] = {"healthy": [], "faulty": []}
    for seed in range(20):
        for key, faults in (("healthy", ()), ("faulty", (fault,))):
            perception = PrivilegedPerception(seed)
            perception.perceive(_obs((beside, ahead), faults=faults))
            seen[key].append(set(perception.seen_ids))
    assert sum("beside" in ids for ids in seen["healthy"]) >= 18
    assert not any("beside" in ids for ids in seen["faulty"])
    assert sum("ahead" in ids for ids in seen["faulty"]) >= 18  # the camera still sees ahead


def test_a_standing_car_beside_hides_a_walker_behind_it_from_the_lidar() -> None:
    parked = ActorState("parked", ObjectClass.VEHICLE, 0.0, 3.0, 0.0, 0.0, 4.5, 1.8, parked=True)
    walker = _walker(0.0, 5.0, "walker")  # bearing 115 deg from the bumper, behind the car
    for seed in range(20):
        perception = PrivilegedPerception(seed)
        perception.perceive(_obs((parked, walker)))
        assert "walker" not in perception.seen_ids
    assert _detections(_obs((walker,))) >= 18  # in plain view without the car


def test_a_frozen_camera_repeats_its_objects_while_the_lidar_reports_live() -> None:
    perception = PrivilegedPerception(7)
    first = perception.perceive(_obs((_car_at_gap(40.0),), tick=0))
    frozen = perception.perceive(
        _obs((_walker(1.0, 1.9),), tick=1, faults=(SensorFault.CAMERA_FROZEN,))
    )
    assert len(first.objects) == 1
    kinds = sorted(o.kind.value for o in frozen.objects)
    assert kinds == ["pedestrian", "vehicle"]  # the camera's stale car, the LiDAR's walker


# --- free space ---------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(5))
def test_front_distance_is_the_gap_to_the_lead_vehicle(seed: int) -> None:
    state = PrivilegedPerception(seed).perceive(_obs((_car_at_gap(25.4),)))
    assert state.front_distance_m == pytest.approx(25.4, abs=0.3)
    assert state.front_left_distance_m == lidar_range_m(CLEAR)
    assert state.front_right_distance_m == lidar_range_m(CLEAR)


def test_front_distance_when_heading_north() -> None:
    ego = ego_state(100.0, 50.0, yaw=math.pi / 2.0)
    lead = ActorState("lead", ObjectClass.VEHICLE, 100.0, 80.0, math.pi / 2.0, 0.0, 4.5, 1.8)
    state = PrivilegedPerception(0).perceive(_obs((lead,), ego=ego))
    assert state.front_distance_m == pytest.approx(30.0 - 2.35 - 2.25, abs=0.3)


def test_empty_road_reads_the_sensor_range() -> None:
    for weather in (CLEAR, STORM_NIGHT):
        state = PrivilegedPerception(0).perceive(_obs(weather=weather))
        reach = lidar_range_m(weather)
        assert state.front_distance_m == reach
        assert state.front_left_distance_m == reach
        assert state.front_right_distance_m == reach
        assert math.isfinite(reach)
    assert lidar_range_m(CLEAR) == pytest.approx(100.0)


def test_a_vehicle_beyond_the_lidar_range_reads_as_the_range() -> None:
    state = PrivilegedPerception(0).perceive(_obs((_car_at_gap(25.4),), weather=STORM_NIGHT))
    assert state.front_distance_m == lidar_range_m(STORM_NIGHT)  # 23.7 m < 25.4 m


def test_vehicles_beside_and_behind_are_not_in_front() -> None:
    left = _car_at_gap(20.0, "left", y=3.5)
    right = _car_at_gap(20.0, "right", y=-3.5)
    behind = ActorState("behind", ObjectClass.VEHICLE, -10.0, 0.0, 0.0, 0.0, 4.5, 1.8)
    state = PrivilegedPerception(0).perceive(_obs((left, right, behind)))
    assert state.front_distance_m == lidar_range_m(CLEAR)
    assert state.front_left_distance_m == pytest.approx(math.hypot(20.0, 3.5), abs=0.3)
    assert state.front_right_distance_m == pytest.approx(math.hypot(20.0, 3.5), abs=0.3)


def test_a_body_across_the_front_corner_reads_as_zero_free_space() -> None:
    """A car turning across the ego's front-left corner, its centre behind the bumper line but
    its body over the corridor there (random seed 1035), is at distance 0; a car alongside in
    the next lane is not in front at all."""
    across = ActorState("across", ObjectClass.VEHICLE, 2.0, 2.2, -2.55, 1.0, 4.5, 1.8)
    alongside = ActorState("alongside", ObjectClass.VEHICLE, 2.0, 3.5, 0.0, 5.0, 4.5, 1.8)
    assert PrivilegedPerception(0).perceive(_obs((across,))).front_distance_m < 0.1
    state = PrivilegedPerception(0).perceive(_obs((alongside,)))
    assert state.front_distance_m == lidar_range_m(CLEAR)


def test_a_walker_passing_the_front_corner_reads_as_zero_free_space() -> None:
    """Random seed 1015: a pedestrian walking past the standing ego's front-right corner, just
    behind the bumper line and outside the camera's field of view; the ego must not start."""
    at_corner = ActorState("p", ObjectClass.PEDESTRIAN, 2.0, -1.4, -2.97, 1.2, 0.5, 0.5)
    further_back = ActorState("q", ObjectClass.PEDESTRIAN, 0.6, -1.4, -2.97, 1.2, 0.5, 0.5)
    assert PrivilegedPerception(0).perceive(_obs((at_corner,))).front_distance_m < 0.1
    state = PrivilegedPerception(0).perceive(_obs((further_back,)))
    assert state.front_distance_m == lidar_range_m(CLEAR)


def test_an_occluded_moving_vehicle_is_not_in_free_space_but_a_parked_one_is() -> None:
    moving = PrivilegedPerception(0).perceive(
        _obs((_car_at_gap(20.0),), occluded=frozenset({"lead"}))
    )
    parked = PrivilegedPerception(0).perceive(
        _obs((_car_at_gap(20.0, parked=True),), occluded=frozenset({"lead"}))
    )
    assert moving.front_distance_m == lidar_range_m(CLEAR)
    assert parked.front_distance_m == pytest.approx(20.0, abs=0.3)


def test_other_fields_pass_through() -> None:
    state = PrivilegedPerception(0).perceive(_obs(weather=STORM_NIGHT))
    assert state.environment.weather_preset == "HardRainNight"
    assert state.environment.is_night
    assert state.visibility.range_m == pytest.approx(visibility_range_m(STORM_NIGHT))
    assert state.road == RoadInfo()
    assert state.intersection == IntersectionInfo()


# --- determinism --------------------------------------------------------------------------


def _episode(seed: int) -> list[PerceptionState]:
    perception = PrivilegedPerception(seed)
    states = []
    for tick in range(40):
        lead = dataclasses.replace(_car_at_gap(30.0 - 0.3 * tick), speed_mps=2.0)
        walker = ActorState(
            "walker", ObjectClass.PEDESTRIAN, 25.0, 8.0 - 0.2 * tick, -math.pi / 2, 1.4, 0.5, 0.5
        )
        weather = CLEAR if tick < 20 else preset("MidRainyNoon")
        states.append(perception.perceive(_obs((lead, walker), tick=tick, weather=weather)))
    return states


def test_same_seed_same_states() -> None:
    assert _episode(11) == _episode(11)


def test_different_seed_different_noise() -> None:
    a, b = _episode(11), _episode(12)
    assert a != b
    distances_a = [o.distance_m for s in a for o in s.objects]
    distances_b = [o.distance_m for s in b for o in s.objects]
    assert distances_a and distances_b
    assert distances_a != distances_b
