"""The corridor: stations and offsets along the planned path, and road users in it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asildrive.corridor import Corridor, bumper_frame, vru_in_path
from asildrive.messages import DetectedObject, LaneRelation, ObjectClass, PerceptionState

# straight 10 m, then a right turn onto a road heading -y (the ego's right)
RIGHT_TURN = tuple((float(x), 0.0) for x in range(1, 11)) + tuple(
    (10.0, -float(y)) for y in range(1, 30)
)


def test_a_straight_corridor_is_the_ego_frame() -> None:
    c = Corridor.of((), 0.0)
    s, y, h = c.project(np.array([5.0, 20.0, -3.0]), np.array([1.0, -2.0, 0.5]))
    assert np.allclose(s, [5.0, 20.0, -3.0]) and np.allclose(y, [1.0, -2.0, 0.5])
    assert np.allclose(h, 0.0) and c.straight


def test_stations_follow_a_turn() -> None:
    c = Corridor.of(RIGHT_TURN, 0.0)
    s, y, h = c.project(np.array([10.0, 11.5]), np.array([-8.0, -8.0]))
    assert s[0] == pytest.approx(18.0) and y[0] == pytest.approx(0.0)
    assert y[1] == pytest.approx(1.5)  # left of the exit road's line (its direction is -y)
    assert h[0] == pytest.approx(-math.pi / 2) and not c.straight
    x, yy, _ = c.pose_at(np.array([5.0, 18.0, 60.0]))
    assert np.allclose(x, [5.0, 10.0, 10.0]) and np.allclose(yy, [0.0, -8.0, -50.0])


def test_an_arc_bends_with_the_curvature() -> None:
    c = Corridor.of((), 0.02)  # a left bend of 50 m radius
    s, y, _ = c.project(np.array([20.0]), np.array([0.5 * 0.02 * 400.0]))
    assert abs(y[0]) < 0.05 and s[0] == pytest.approx(20.5, abs=0.1)  # the length along it


def test_a_bad_path_falls_back_to_the_arc() -> None:
    c = Corridor.of(((1.0, math.nan), (5.0, 0.0)), 0.0)
    assert c.straight and c.length_m >= 50.0
    assert Corridor.of(((-3.0, 0.0),), 0.0).straight  # only points behind the bumper


def test_bumper_frame_turns_world_points_into_the_ego_frame() -> None:
    pts = bumper_frame(((10.0, 5.0), (10.0, 7.0)), 10.0, 2.0, math.pi / 2)
    assert np.allclose(pts, ((3.0, 0.0), (5.0, 0.0)))


def _walker(
    x: float, y: float, *, crosswalk: bool, heading: float | None = None, speed: float = 0.0
) -> DetectedObject:
    lane = LaneRelation.CROSSING if crosswalk else LaneRelation.EGO_LANE
    return DetectedObject(
        ObjectClass.PEDESTRIAN,
        0.9,
        math.hypot(x, y),
        0.0,
        math.degrees(math.atan2(y, x)),
        lane,
        crosswalk,
        speed,
        heading,
    )


@pytest.mark.parametrize(
    ("y", "crosswalk", "expected"),
    [(4.5, True, True), (6.0, True, False), (2.0, False, True), (3.0, False, False)],
)
def test_the_band_of_the_path(y: float, crosswalk: bool, expected: bool) -> None:
    state = PerceptionState(ego_speed_kmh=20.0, objects=(_walker(15.0, y, crosswalk=crosswalk),))
    assert vru_in_path(state) == (expected,)


def test_a_walker_heading_for_the_path_is_in_it_early() -> None:
    # 7 m left of the path, 10 m ahead, walking right at 1.4 m/s; the ego at 18 km/h needs 2 s
    towards = _walker(10.0, 7.0, crosswalk=True, heading=-90.0, speed=1.4)
    away = _walker(10.0, 7.0, crosswalk=True, heading=90.0, speed=1.4)
    state = PerceptionState(ego_speed_kmh=18.0, objects=(towards, away))
    assert vru_in_path(state) == (True, False)


def test_a_turn_moves_the_path_to_the_walkers_on_the_exit() -> None:
    exit_walker = _walker(9.0, -10.0, crosswalk=True)  # on the exit road's crosswalk
    straight = PerceptionState(ego_speed_kmh=10.0, objects=(exit_walker,))
    turning = PerceptionState(ego_speed_kmh=10.0, objects=(exit_walker,), path=RIGHT_TURN)
    assert vru_in_path(straight) == (False,) and vru_in_path(turning) == (True,)


def test_an_unknown_number_puts_a_walker_in_the_path() -> None:
    bad = DetectedObject(
        ObjectClass.PEDESTRIAN, 0.9, math.nan, 0.0, 30.0, LaneRelation.CROSSING, True
    )
    assert vru_in_path(PerceptionState(objects=(bad,))) == (True,)


def test_other_classes_are_never_in_it_and_the_sidewalk_only_off_the_kerb() -> None:
    car = DetectedObject(ObjectClass.VEHICLE, 0.9, 5.0, 0.0, 0.0, LaneRelation.EGO_LANE)
    kerb = DetectedObject(
        ObjectClass.PEDESTRIAN, 0.9, math.hypot(5.0, 2.2), 0.0, 23.7, LaneRelation.SIDEWALK
    )
    # a walker the map puts on a walkway, in the middle of the road (Town02 marks no crossings)
    road = DetectedObject(ObjectClass.PEDESTRIAN, 0.9, 5.0, 0.0, 0.0, LaneRelation.SIDEWALK)
    state = PerceptionState(objects=(car, kerb, road))
    assert vru_in_path(state) == (False, False, True)
