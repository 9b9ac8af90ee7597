"""The forward camera: geometry of the rendered ground, lights, road users, weather, determinism."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from asildrive.messages import ControlCommand, ObjectClass, TrafficLightState
from asildrive.world.base import ActorState, SignalState
from asildrive.world.ego import EgoParams, EgoVehicle
from asildrive.world.geometry import point_along
from asildrive.world.scenario import Scenario, Traffic
from asildrive.world.sensors.scene import LIGHT_HEAD_M, LIGHT_POLE_M
from asildrive.world.weather import preset

EMPTY = Traffic(vehicles=0, pedestrians=0, cyclists=0, parked=0)
BRAKE = ControlCommand(brake=1.0)
EDGE = "e_n1_c1"  # straight, southbound, 73 m, into the traffic light of n_c1


def place(world, along: float):
    """The ego centred on EDGE's lane ``along`` m down it, in clear noon and an empty town
    (moved in hops of at most 40 m so the world's path projection follows)."""
    world.reset(Scenario("t", traffic=EMPTY, start_edge=EDGE, weather="ClearNoon"), seed=1)
    shape = world.network.lane_shape(world.network.driving_lane(EDGE))
    back = EgoParams().length_m / 2.0 - EgoParams().rear_overhang_m
    obs = None
    for s in [*np.arange(48.0, along, 40.0), along]:
        x, y, yaw = point_along(shape, float(s))
        world.ego = EgoVehicle(x - back * math.cos(yaw), y - back * math.sin(yaw), yaw)
        obs = world.step(BRAKE, None)
    return obs


@pytest.fixture(scope="module")
def obs(world):
    """Mid-block, 30 m down the lane."""
    return place(world, 30.0)


@pytest.fixture(scope="module")
def near(world):
    """The front bumper 8 m before the stop line (its lane's end)."""
    shape = np.asarray(world.network.lane_shape(world.network.driving_lane(EDGE)))
    length = float(np.hypot(*np.diff(shape, axis=0).T).sum())
    return place(world, length - EgoParams().length_m / 2.0 - 8.0)


def pixel(camera, ego_points) -> list[tuple[int, int]]:
    uv, depth = camera.spec.project(np.asarray(ego_points, dtype=float))
    assert (depth > 0).all()
    return [(round(u), round(v)) for u, v in uv]


def to_map(obs, x: float, y: float) -> tuple[float, float]:
    c, s = math.cos(obs.ego.yaw), math.sin(obs.ego.yaw)
    return obs.ego.x + c * x - s * y, obs.ego.y + s * x + c * y


def white(img: np.ndarray, uv: tuple[int, int]) -> int:
    u, v = uv
    return int(img[v, u].min())


def test_image_format_and_determinism(camera, obs) -> None:
    rainy = dataclasses.replace(obs, weather=preset("HardRainNoon"))
    a, b = camera.render(rainy, 7), camera.render(rainy, 7)
    assert a.dtype == np.uint8 and a.shape == (camera.spec.height, camera.spec.width, 3)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, camera.render(rainy, 8))  # rain and noise follow the seed
    assert not np.array_equal(a, camera.render(dataclasses.replace(rainy, tick=obs.tick + 1), 7))


def test_lane_lines_appear_where_the_pinhole_model_puts_them(camera, obs) -> None:
    img = camera.render(obs, 0)
    line, asphalt = pixel(camera, [(8.0, -1.75, 0.0), (8.0, -0.9, 0.0)])
    assert white(img, line) > white(img, asphalt) + 60  # the solid right edge line
    left = [white(img, p) for p in pixel(camera, [(x, 1.75, 0.0) for x in np.arange(5, 11, 0.25)])]
    assert max(left) > white(img, asphalt) + 60  # a dash of the centre line
    assert min(left) < white(img, asphalt) + 15  # ... and a gap


def test_stop_line_and_zebra_at_the_junction(world, camera, near) -> None:
    end = world.network.lane_shape(world.network.driving_lane(EDGE))[-1]
    ahead = _ego_point(near, end[0], end[1], 0.0)[0]  # the lane's end: the bar's far edge
    img = camera.render(near, 0)
    bar, before = pixel(camera, [(ahead - 0.25, -0.5, 0.0), (ahead - 2.0, -0.5, 0.0)])
    assert white(img, bar) > white(img, before) + 60
    stripes = [
        white(img, p)
        for p in pixel(camera, [(ahead + 2.0, y, 0.0) for y in np.arange(-1.5, 1.5, 0.1)])
    ]
    assert max(stripes) > white(img, before) + 60 and min(stripes) < white(img, before) + 20


def test_red_and_green_lamps(world, camera, near) -> None:
    """The head at the stop line shows the state of obs.lights; lamps: red on top, green at
    the bottom of the head, on its face towards the approach."""
    end = world.network.lane_shape(world.network.driving_lane(EDGE))[-1]
    head = min(camera.scene.lights, key=lambda h: math.hypot(h.x - end[0], h.y - end[1]))
    facing = (math.cos(head.yaw), math.sin(head.yaw))
    d = LIGHT_HEAD_M[0] / 2.0 + 0.01
    ego = np.array(
        [
            _ego_point(near, head.x + facing[0] * d, head.y + facing[1] * d, z)
            for z in (LIGHT_POLE_M - 0.2, LIGHT_POLE_M - 0.8)
        ]
    )
    red_uv, green_uv = pixel(camera, ego)
    red, green = TrafficLightState.RED, TrafficLightState.GREEN
    for state, lit, dark in ((red, red_uv, green_uv), (green, green_uv, red_uv)):
        frame = dataclasses.replace(near, lights=(SignalState(head.key, end[0], end[1], state),))
        img = camera.render(frame, 0).astype(int)
        r, g, _ = img[lit[1], lit[0]]
        if state is red:
            assert r > 150 and r > 2 * g, img[lit[1], lit[0]]
        else:
            assert g > 150 and g > 2 * r, img[lit[1], lit[0]]
        assert img[dark[1], dark[0]].max() < 90  # the other lamps are off


def _ego_point(obs, x: float, y: float, z: float) -> tuple[float, float, float]:
    dx, dy = x - obs.ego.x, y - obs.ego.y
    c, s = math.cos(obs.ego.yaw), math.sin(obs.ego.yaw)
    return c * dx + s * dy, -s * dx + c * dy, z


def test_road_users_drawn_and_hidden_behind_buildings(camera, obs) -> None:
    empty = camera.render(obs, 0)
    car = ActorState(
        "car-1", ObjectClass.VEHICLE, *to_map(obs, 15.0, 0.0), obs.ego.yaw, 0.0, 4.5, 1.8
    )
    walker = ActorState("p-1", ObjectClass.PEDESTRIAN, *to_map(obs, 9.0, -3.0), 0.0, 0.0, 0.5, 0.5)
    with_users = camera.render(dataclasses.replace(obs, actors=(car, walker)), 0)
    for x, y, z in ((15.0 - 2.25, 0.0, 0.6), (9.0, -3.0, 1.0)):
        ((u, v),) = pixel(camera, [(x, y, z)])
        assert np.abs(with_users[v, u].astype(int) - empty[v, u]).max() > 20
    # behind the block left of the road (its wall runs 8.75 m to the left): not drawn
    hidden = dataclasses.replace(car, x=to_map(obs, 30.0, 14.0)[0], y=to_map(obs, 30.0, 14.0)[1])
    assert np.array_equal(camera.render(dataclasses.replace(obs, actors=(hidden,)), 0), empty)


def test_night_dark_except_the_headlight_cone(camera, obs) -> None:
    day = camera.render(obs, 0).astype(float)
    night = camera.render(dataclasses.replace(obs, weather=preset("ClearNight")), 0).astype(float)
    horizon = round(camera.spec.height / 2 - camera.spec.focal_px * math.tan(math.radians(4.0)))
    assert night[: horizon - 5].mean() < 25 < day[: horizon - 5].mean()  # the sky
    (u_lit, v_lit), (u_off, v_off) = pixel(camera, [(10.0, 0.0, 0.0), (10.0, -5.5, 0.0)])
    assert night[v_lit, u_lit].mean() > 2.0 * night[v_off, u_off].mean()  # beam vs. roadside
    assert night.mean() < 0.4 * day.mean()


def test_rain_lowers_far_contrast_and_streaks_the_sky(camera, obs) -> None:
    dry = camera.render(obs, 0).astype(int)
    wet_obs = dataclasses.replace(obs, weather=preset("HardRainNoon"))
    wet = camera.render(wet_obs, 0).astype(int)
    line, asphalt = pixel(camera, [(20.0, -1.75, 0.0), (20.0, -0.9, 0.0)])
    dry_contrast = dry[line[1], line[0]].min() - dry[asphalt[1], asphalt[0]].min()
    wet_contrast = wet[line[1], line[0]].min() - wet[asphalt[1], asphalt[0]].min()
    assert wet_contrast < 0.6 * dry_contrast
    calm = camera.render(dataclasses.replace(wet_obs, weather=preset("CloudyNoon")), 0)
    assert np.abs(wet[:40].astype(int) - calm[:40]).mean() > 2.0  # streaks and haze up high
