"""LiDAR processing: ground removal, clusters, structures, sector distances, and the issue's
acceptance (front distance within 0.5 m of the true gap up to 40 m), synthetic and in SUMO."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from asildrive.messages import (
    LaneGeometry,
    ObjectClass,
)
from asildrive.perception.privileged import PrivilegedPerception
from asildrive.perception.sensor.lidar import LidarProcessor, LidarResult
from asildrive.world.base import ActorState, Observation
from asildrive.world.geometry import Obstacles, box_corners
from asildrive.world.scenario import Traffic, load_scenario
from asildrive.world.sensors.lidar import LidarSimulator
from asildrive.world.sensors.spec import LidarSpec
from asildrive.world.weather import Weather, preset
from support import EGO_LENGTH, observation

CALM = Weather()
BUMPER = EGO_LENGTH / 2.0
GAPS = (5.0, 10.0, 20.0, 30.0, 40.0)
EMPTY = Traffic(vehicles=0, pedestrians=0, cyclists=0, parked=0)


def _car(x: float, y: float = 0.0, yaw: float = 0.0, id: str = "car") -> ActorState:
    return ActorState(id, ObjectClass.VEHICLE, x, y, yaw, 0.0, 4.5, 1.8)


def _lead(gap: float, y: float = 0.0, yaw: float = 0.0) -> ActorState:
    """A car whose rear is ``gap`` m ahead of the ego's front bumper."""
    return _car(BUMPER + gap + 2.25, y, yaw, "lead")


def _process(obs: Observation, buildings: Obstacles | None = None, seed: int = 1) -> LidarResult:
    cloud = LidarSimulator(buildings).scan(obs, seed)
    return LidarProcessor().process(cloud, obs.lane.curvature_1pm)


def _true_gap(obs: Observation, actor: ActorState, half_width: float = 1.3) -> float:
    """Exact distance from the ego's front bumper to the part of the actor's box inside the
    (bent) front corridor: its outline, finely sampled, in the bumper frame."""
    e = obs.ego
    c, s = math.cos(e.yaw), math.sin(e.yaw)
    fx, fy = e.x + BUMPER * c, e.y + BUMPER * s
    k = np.array(box_corners(actor.x, actor.y, actor.yaw, actor.length_m, actor.width_m))
    u = np.linspace(0.0, 1.0, 400, endpoint=False)[:, None]
    outline = np.concatenate([k[i] + u * (k[(i + 1) % 4] - k[i]) for i in range(4)])
    dx, dy = outline[:, 0] - fx, outline[:, 1] - fy
    x, y = c * dx + s * dy, -s * dx + c * dy
    y = y - 0.5 * obs.lane.curvature_1pm * x * x
    inside = (x > 0.0) & (np.abs(y) <= half_width)
    return float(x[inside].min()) if inside.any() else math.inf


# --- steps --------------------------------------------------------------------------------------


def test_an_empty_world_is_all_ground_and_free() -> None:
    r = _process(observation())
    assert r.obstacle_points == 0 and r.clusters == () and r.ground_points > 1800
    assert r.front_distance_m == r.front_left_distance_m == r.front_right_distance_m == 50.0
    assert r.range_m == LidarSpec().range_m


def test_the_ground_plane_is_fitted_not_assumed() -> None:
    cloud = LidarSimulator().scan(observation((_lead(10.0),)), 1)
    tilted = cloud.copy()
    tilted[:, 2] += 0.03 * tilted[:, 0] + 0.01 * tilted[:, 1]  # a 3 % slope, a 1 % camber
    flat, sloped = LidarProcessor().process(cloud), LidarProcessor().process(tilted)
    assert sloped.ground_points == pytest.approx(flat.ground_points, abs=5)
    assert sloped.front_distance_m == pytest.approx(flat.front_distance_m, abs=0.05)


def test_own_body_returns_are_dropped() -> None:
    cloud = LidarSimulator().scan(observation(), 1)
    body = np.array([[1.0, 0.5, 1.2, 0.5], [-2.0, -0.8, 1.0, 0.5]], dtype=np.float32)
    r = LidarProcessor().process(np.vstack((cloud, body)))
    assert r.obstacle_points == 0 and r.front_distance_m == 50.0


def test_two_separated_boxes_are_two_clusters() -> None:
    r = _process(observation((_car(12.0, 2.5, id="a"), _car(12.0, -2.5, id="b"))))
    assert len(r.clusters) == 2
    ys = sorted(c.centroid[1] for c in r.clusters)
    assert ys[0] == pytest.approx(-2.0, abs=0.6) and ys[1] == pytest.approx(2.0, abs=0.6)
    for c in r.clusters:
        assert 8.0 < c.centroid[0] < 14.5 and c.n_points >= 10 and not c.structure
        assert c.extent[0] <= 4.6 and c.extent[1] <= 1.9 and c.extent[2] <= 1.5


def test_a_building_is_a_structure_not_a_road_user() -> None:
    wall = Obstacles.of([[(25.0, -30.0), (35.0, -30.0), (35.0, 30.0), (25.0, 30.0)]])
    parked = _car(12.0, -2.6, id="parked")  # beside the corridor
    r = _process(observation((parked,)), wall)
    assert r.front_distance_m == 50.0  # as the privileged model: buildings are no actors
    assert r.front_structure_m == pytest.approx(25.0 - BUMPER, abs=0.1)
    assert r.front_right_distance_m < 15.0
    assert any(c.structure for c in r.clusters) and any(not c.structure for c in r.clusters)


def test_a_wall_along_the_road_is_no_side_obstacle_but_a_car_before_it_is() -> None:
    wall = Obstacles.of([[(-20.0, -4.5), (60.0, -4.5), (60.0, -15.0), (-20.0, -15.0)]])
    alone = _process(observation(), wall)
    assert alone.front_right_distance_m == alone.range_m  # too close to see its top: still a wall
    assert all(c.structure for c in alone.clusters)
    parked = _car(15.0, -2.6, id="parked")  # its right side 1 m from the wall
    r = _process(observation((parked,)), wall)
    near_x, near_y = 15.0 - 2.25 - BUMPER, 2.6 - 0.9
    assert r.front_right_distance_m == pytest.approx(math.hypot(near_x, near_y), abs=0.6)
    assert any(abs(c.centroid[1] + 2.2) < 0.8 and not c.structure for c in r.clusters)


def test_a_wall_close_ahead_is_an_obstacle() -> None:
    wall = Obstacles.of([[(8.0, -20.0), (18.0, -20.0), (18.0, 20.0), (8.0, 20.0)]])
    r = _process(observation(), wall)
    assert r.front_distance_m == pytest.approx(8.0 - BUMPER, abs=0.1)  # its top is out of view


def test_one_body_holds_one_sector() -> None:
    half_in = _car(12.0, 1.4, id="half_in")  # in the corridor and in the left band
    r = _process(observation((half_in,)))
    assert r.front_distance_m == pytest.approx(12.0 - 2.25 - BUMPER, abs=0.3)
    assert r.front_left_distance_m == r.range_m
    alongside = _car(2.0, 3.5, id="alongside")  # from beside the ego to ahead of its bumper
    assert _process(observation((alongside,))).front_left_distance_m == 50.0


def test_side_sectors_and_the_bend() -> None:
    left, right = _car(14.0, 3.6, id="l"), _car(20.0, -3.6, id="r")
    r = _process(observation((left, right)))
    assert r.front_distance_m == 50.0
    assert r.front_left_distance_m == pytest.approx(math.hypot(14.0 - 2.25 - BUMPER, 2.7), abs=0.6)
    assert r.front_right_distance_m == pytest.approx(math.hypot(20 - 2.25 - BUMPER, 2.7), abs=0.6)
    kappa = 0.02  # a left bend of radius 50 m: a car on the arc 25 m ahead is in front
    x = 25.0
    on_arc = _car(BUMPER + x + 2.25, 0.5 * kappa * x * x, math.atan(kappa * x), "arc")
    assert _process(
        observation((on_arc,), lane=LaneGeometry(curvature_1pm=kappa))
    ).front_distance_m == pytest.approx(x, abs=1.0)  # measured along the arc: a little more
    assert _process(observation((on_arc,))).front_distance_m == 50.0  # not with a straight corridor


def test_the_sectors_mean_what_the_privileged_ones_mean() -> None:
    for actors in ((_lead(12.0),), (_car(16.0, 3.4, id="l"),), (_car(16.0, -3.4, id="r"),)):
        obs = observation(actors)
        truth = PrivilegedPerception(1).perceive(obs)
        r = _process(obs)
        sensed = (r.front_distance_m, r.front_left_distance_m, r.front_right_distance_m)
        known = (truth.front_distance_m, truth.front_left_distance_m, truth.front_right_distance_m)
        for mine, theirs in zip(sensed, known, strict=True):
            assert (mine == r.range_m) == (theirs > r.range_m)  # the same sector is occupied
            if mine < r.range_m:
                assert mine == pytest.approx(theirs, abs=0.6)


def test_a_short_range_in_fog_reads_as_the_range() -> None:
    r = _process(observation((_lead(30.0),), weather=preset("HardRainNight")))
    assert r.range_m < 25.0 and r.front_distance_m == r.range_m  # the lead is beyond it
    near = _process(observation((_lead(10.0),), weather=preset("HardRainNight")))
    assert near.front_distance_m == pytest.approx(10.0, abs=0.5)


def test_no_returns_mean_nothing_is_known_free() -> None:
    r = LidarProcessor().process(np.zeros((0, 4), dtype=np.float32))
    assert r.range_m == 0.0 and r.front_distance_m == 0.0


# --- acceptance: front distance within 0.5 m up to 40 m -----------------------------------------


@pytest.mark.parametrize("gap", GAPS)
@pytest.mark.parametrize(("y", "yaw"), [(0.0, 0.0), (0.4, 0.05), (-0.4, -0.05)])
def test_front_distance_within_half_a_metre(gap: float, y: float, yaw: float) -> None:
    obs = observation((_lead(gap, y, yaw),), weather=preset("ClearNoon"))
    truth = _true_gap(obs, obs.actors[0])
    errors = [_process(obs, seed=seed).front_distance_m - truth for seed in range(5)]
    assert max(abs(e) for e in errors) <= 0.5


@pytest.mark.parametrize("gap", GAPS)
def test_in_heavy_rain_a_far_lead_may_be_missed_but_never_misread(gap: float) -> None:
    """Rain drops all the few returns of a far lead in some ticks (about 4 % at 20 m, 15 % at
    40 m): the sector then reads as empty (the range), never as a wrong distance."""
    obs = observation((_lead(gap, -0.3, 0.03),), weather=preset("HardRainNoon"))
    truth = _true_gap(obs, obs.actors[0])
    readings = np.array([_process(obs, seed=seed).front_distance_m for seed in range(20)])
    hits = readings < 50.0
    assert hits.mean() >= (1.0 if gap <= 10.0 else 0.7)
    assert np.abs(readings[hits] - truth).max() <= 0.5


def test_front_distance_to_a_real_lead_in_sumo(world) -> None:
    """The lead_vehicle_emergency_brake hazard places the lead ``gap_m`` ahead on the town's
    roads (with its buildings): the LiDAR front distance is the true gap to its rear."""
    base = load_scenario("lead_vehicle_emergency_brake")
    sim, proc = LidarSimulator(world.map_view.buildings), LidarProcessor()
    for gap in GAPS:
        params = {**base.hazard_params, "gap_m": gap}
        obs = world.reset(dataclasses.replace(base, traffic=EMPTY, hazard_params=params), seed=2)
        lead = next(a for a in obs.actors if a.id == "hazard_lead")
        truth = _true_gap(obs, lead)
        assert truth == pytest.approx(gap, abs=3.0)  # the hazard put it there
        result = proc.process(sim.scan(obs, 1), obs.lane.curvature_1pm)
        assert abs(result.front_distance_m - truth) <= 0.5, (gap, truth, result)


def test_the_front_sector_follows_the_planned_path() -> None:
    # a car 12 m straight ahead; the planned path turns right before it: beside the path
    car = _car(BUMPER + 12.0 + 2.25, 0.0, math.pi / 2, "waiting")
    cloud = LidarSimulator(None).scan(observation((car,)), 1)
    turn = tuple((float(x), 0.0) for x in range(1, 6)) + tuple(
        (5.0, -float(y)) for y in range(1, 30)
    )
    straight = LidarProcessor().process(cloud, 0.0)
    turning = LidarProcessor().process(cloud, 0.0, turn)
    assert straight.front_distance_m < 14.0  # its near side, 13.35 m ahead
    assert turning.front_distance_m == pytest.approx(turning.range_m)
