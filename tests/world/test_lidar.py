"""The LiDAR simulator: ray layout, hits on boxes, ground and walls, weather, determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asildrive.messages import (
    ObjectClass,
)
from asildrive.world.base import ActorState, EgoState
from asildrive.world.geometry import Obstacles
from asildrive.world.sensors.lidar import LidarSimulator
from asildrive.world.sensors.spec import LidarSpec
from asildrive.world.weather import Weather, lidar_range_m, preset
from support import EGO_LENGTH, observation

SPEC = LidarSpec()
CALM = Weather()  # no rain, no fog: no dropout
BUMPER = EGO_LENGTH / 2.0  # the ego's front bumper, from its centre


def _car(gap: float, y: float = 0.0, yaw: float = 0.0, id: str = "lead") -> ActorState:
    """A 4.5 m car whose rear is ``gap`` m ahead of the default ego's front bumper."""
    return ActorState(id, ObjectClass.VEHICLE, BUMPER + gap + 2.25, y, yaw, 0.0, 4.5, 1.8)


def _ground_rays(spec: LidarSpec, reach: float) -> int:
    """Rays of a flat, empty world that meet the ground within ``reach``."""
    sim = LidarSimulator(spec=spec)
    down = [e for e in sim.elevation if e < 0 and spec.z_m / math.sin(-e) <= reach]
    return len(down) * (spec.points_per_tick // spec.channels)


def test_the_ray_layout_is_the_specs() -> None:
    sim = LidarSimulator()
    assert sim.rays == (SPEC.points_per_tick // SPEC.channels) * SPEC.channels
    assert abs(sim.rays - SPEC.points_per_tick) < SPEC.channels  # 2,784 of 2,800
    assert math.degrees(sim.elevation[0]) == pytest.approx(SPEC.upper_fov_deg)
    assert math.degrees(sim.elevation[-1]) == pytest.approx(SPEC.lower_fov_deg)
    assert sim.azimuth[0] == 0.0  # one column looks straight ahead


def test_an_empty_flat_world_returns_its_ground_rays() -> None:
    cloud = LidarSimulator().scan(observation(), 1)
    assert cloud.dtype == np.float32 and cloud.shape[1] == 4
    assert len(cloud) == _ground_rays(SPEC, SPEC.range_m)  # the upward channels see sky
    assert np.abs(cloud[:, 2]).max() < 0.15
    assert np.hypot(cloud[:, 0], cloud[:, 1]).max() <= SPEC.range_m
    assert ((cloud[:, 3] >= 0.0) & (cloud[:, 3] <= 1.0)).all()


@pytest.mark.parametrize("gap", [5.0, 10.0, 20.0, 30.0, 40.0])
def test_a_box_ahead_is_hit_at_its_range(gap: float) -> None:
    cloud = LidarSimulator().scan(observation((_car(gap),)), 1)
    on = (cloud[:, 2] > 0.05) & (np.abs(cloud[:, 1]) < 0.9)
    assert on.sum() >= 1
    rear = BUMPER + gap
    assert abs(cloud[on, 0].min() - rear) < 0.1  # the rear face, within the range noise
    assert (cloud[on, 0] < rear + 4.5 + 0.1).all()  # the rear face and the roof
    assert cloud[on, 2].max() <= 1.5 + 0.05  # a car's height
    back = rear + 4.5
    shadow_end = back * SPEC.z_m / (SPEC.z_m - 1.5)  # rays over the roof land there
    shadow = (cloud[:, 0] > back + 0.1) & (cloud[:, 0] < shadow_end - 0.2)
    assert not (shadow & (np.abs(cloud[:, 1]) < 0.5)).any()


def test_heights_follow_the_kind() -> None:
    walker = ActorState("p", ObjectClass.PEDESTRIAN, 6.0, 0.0, 0.0, 0.0, 0.5, 0.5)
    cloud = LidarSimulator().scan(observation((walker,)), 1)
    on = (cloud[:, 2] > 0.05) & (np.abs(cloud[:, 0] - 5.75) < 0.1)
    assert on.any() and 1.5 < cloud[on, 2].max() <= 1.8 + 0.05


def test_walls_stop_the_rays_and_reflect_up_to_the_roof() -> None:
    wall = Obstacles.of([[(20.0, -30.0), (30.0, -30.0), (30.0, 30.0), (20.0, 30.0)]])
    cloud = LidarSimulator(wall).scan(observation(), 1)
    on = np.abs(cloud[:, 0] - 20.0) < 0.1
    assert on.sum() > 50 and cloud[on, 2].max() > 5.0  # the upper channels hit it too
    behind = (cloud[:, 0] > 20.2) & (np.abs(cloud[:, 1]) < cloud[:, 0])  # within its 56 deg
    assert not behind.any()


def test_a_car_hides_the_lower_part_of_the_car_behind_it() -> None:
    near, far = _car(8.0, id="near"), _car(20.0, id="far")
    cloud = LidarSimulator().scan(observation((near, far)), 1)
    lane = (np.abs(cloud[:, 1]) < 0.5) & (cloud[:, 2] > 0.05)
    far_hits = lane & (cloud[:, 0] > BUMPER + 20.0 - 0.1)
    assert far_hits.any() and (cloud[far_hits, 2] > 1.0).all()  # seen over the near car's roof
    assert not (lane & (cloud[:, 0] > BUMPER + 8.0 + 4.6) & (cloud[:, 0] < BUMPER + 19.9)).any()


def test_a_rotated_ego_sees_the_same_scene_in_its_frame() -> None:
    yaw = 1.0
    ego = EgoState(10.0, 5.0, yaw, 0.0, 0.0, 0.0, EGO_LENGTH, 2.1, "E0", 0.0)
    ahead = BUMPER + 10.0 + 2.25
    car = ActorState(
        "lead",
        ObjectClass.VEHICLE,
        10.0 + ahead * math.cos(yaw),
        5.0 + ahead * math.sin(yaw),
        yaw,
        0.0,
        4.5,
        1.8,
    )
    turned = LidarSimulator().scan(observation((car,), ego=ego), 1)
    straight = LidarSimulator().scan(observation((_car(10.0),)), 1)
    assert len(turned) == len(straight)
    assert np.abs(turned[:, :3] - straight[:, :3]).max() < 1e-3


def test_rain_and_fog_cost_points_and_range() -> None:
    sim = LidarSimulator()
    clear = sim.scan(observation(weather=preset("ClearNoon")), 1)
    rain = sim.scan(observation(weather=preset("HardRainNoon")), 1)
    storm = sim.scan(observation(weather=preset("HardRainNight")), 1)
    assert len(clear) > 0.95 * _ground_rays(SPEC, SPEC.range_m)
    assert len(rain) < 0.8 * len(clear)  # dropout
    assert len(storm) < len(rain)
    assert np.hypot(clear[:, 0], clear[:, 1]).max() > 45.0
    reach = lidar_range_m(preset("HardRainNight"))
    assert reach < 25.0 and np.hypot(storm[:, 0], storm[:, 1]).max() <= reach


def test_the_same_observation_and_seed_give_the_same_cloud() -> None:
    sim, obs = LidarSimulator(), observation((_car(12.0),), weather=preset("MidRainyNoon"), tick=7)
    a, b = sim.scan(obs, 3), sim.scan(obs, 3)
    assert np.array_equal(a, b)
    other_seed = sim.scan(obs, 4)
    other_tick = sim.scan(observation((_car(12.0),), weather=preset("MidRainyNoon"), tick=8), 3)
    assert not np.array_equal(a, other_seed) and not np.array_equal(a, other_tick)
    drawn = sim.scan(obs, np.random.default_rng(0))
    assert drawn.shape[1] == 4
