"""The corridor: stations and offsets along the planned path, and road users in it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from asildrive.corridor import Corridor, bumper_frame, crosswalk_pass_m, vru_in_path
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
    z, u = c.pose_at(np.array([5.0, 18.0, 60.0]))
    assert np.allclose(z.real, [5.0, 10.0, 10.0]) and np.allclose(z.imag, [0.0, -8.0, -50.0])
    assert np.allclose(u, [1.0, -1j, -1j])


def test_a_densely_sampled_turn_keeps_its_shape() -> None:
    """Points 0.5 m apart on a 10 m radius each lie near the line through their neighbours;
    the corridor still follows the arc, not its chord."""
    a = np.arange(0.0, math.pi / 2, 0.05)
    c = Corridor.of(tuple(zip(10.0 * np.sin(a), 10.0 - 10.0 * np.cos(a), strict=True)), 0.0)
    mid = math.pi / 4
    s, y, h = c.project(np.array([10.0 * math.sin(mid)]), np.array([10.0 - 10.0 * math.cos(mid)]))
    assert abs(y[0]) < 0.02 and s[0] == pytest.approx(10.0 * mid, abs=0.1)  # (the join: 8 cm)
    assert h[0] == pytest.approx(mid, abs=0.05) and not c.straight


def test_a_car_off_its_path_drives_on_where_it_points_before_it_joins_it() -> None:
    """The path 1.5 m left of the bumper, the car pointing straight on: a walker 4 m straight
    ahead is in its corridor (it gets there before its steering brings it onto the path); one
    on the path 20 m on is too, and a walker 2 m right of the path that far is not."""
    path = tuple((x, 1.5) for x in np.arange(2.0, 40.0, 2.0))
    ahead = _walker(4.0, 0.0, crosswalk=False, heading=180.0, speed=1.2)
    far_on_path = _walker(20.0, 1.5, crosswalk=False)
    far_beside = _walker(20.0, -1.0, crosswalk=False)
    state = PerceptionState(ego_speed_kmh=20.0, objects=(ahead, far_on_path, far_beside), path=path)
    assert vru_in_path(state) == (True, True, False)
    c = Corridor.of(path, 0.0)
    _, y, _ = c.project(np.array([3.0, 10.0]), np.array([0.0, 1.5]))
    assert abs(y[0]) < 0.9 and abs(y[1]) < 0.01  # near its axis at first, on the path after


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
    walker = _walker(15.0, y, crosswalk=crosswalk, heading=0.0, speed=1.0)  # walking along
    state = PerceptionState(ego_speed_kmh=20.0, objects=(walker,))
    assert vru_in_path(state) == (expected,)


@pytest.mark.parametrize(("y", "expected"), [(1.5, True), (2.5, False), (-2.5, False)])
def test_a_walker_standing_on_a_crosswalk_has_the_kerbs_band(y: float, expected: bool) -> None:
    """One waiting at the crosswalk's end beside the lane has not stepped into the path; the
    ego still passes it at walking pace (``crosswalk_pass_m``)."""
    state = PerceptionState(ego_speed_kmh=20.0, objects=(_walker(4.0, y, crosswalk=True),))
    assert vru_in_path(state) == (expected,)


def test_the_pass_room_ends_where_the_ego_comes_within_the_oracles_radius() -> None:
    def room(x: float, y: float, crosswalk: bool = True) -> float:
        state = PerceptionState(objects=(_walker(x, y, crosswalk=crosswalk),))
        return crosswalk_pass_m(state)

    # 4 m beside the path, 20 m ahead: the centre (2.3 m behind the bumper) comes within
    # 5.5 m once it is sqrt(5.5^2 - 4^2) = 3.77 m short of it
    assert room(20.0, 4.0) == pytest.approx(20.0 - math.sqrt(5.5**2 - 16.0) + 2.3, abs=0.01)
    assert room(1.0, 4.0) == 0.0  # beside the car now
    assert room(20.0, 6.0) == math.inf  # passed farther off than the radius
    assert room(-9.0, 2.0) == math.inf  # behind the ego's centre by more than the radius
    assert room(20.0, 4.0, crosswalk=False) == math.inf  # not on a crosswalk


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


def test_an_infinite_bearing_is_read_at_its_worst_not_raised() -> None:
    walker = DetectedObject(
        ObjectClass.PEDESTRIAN, 0.9, 5.0, 0.0, math.inf, LaneRelation.EGO_LANE, speed_mps=0.0
    )
    assert vru_in_path(PerceptionState(objects=(walker,))) == (True,)
