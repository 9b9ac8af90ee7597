"""Route monitors against hand-worked cases of the Leaderboard 2.0 criteria."""

from __future__ import annotations

import numpy as np
import pytest

from asildrive.evaluation.leaderboard.criteria import (
    Blocked,
    InRoute,
    MinimumSpeed,
    OutsideRouteLanes,
    RouteCompletion,
    RouteTimeout,
    route_timeout_s,
)


def l_route() -> np.ndarray:
    """(0,0) -> (10,0) -> (10,10), points 1 m apart: 21 points, 20 m."""
    east = [(float(i), 0.0) for i in range(11)]
    north = [(10.0, float(j)) for j in range(1, 11)]
    return np.array(east + north)


def straight(length: int, spacing: float = 1.0) -> np.ndarray:
    n = round(length / spacing) + 1
    return np.stack([np.linspace(0.0, length, n), np.zeros(n)], axis=1)


def drive(monitor: RouteCompletion, path: list[tuple[float, float]]) -> float:
    for x, y in path:
        monitor.update(x, y)
    return monitor.percentage


def along_l(until_y: float) -> list[tuple[float, float]]:
    east = [(x, 0.0) for x in np.arange(0.5, 10.0, 0.5)]
    north = [(10.0, y) for y in np.arange(0.5, until_y + 1e-9, 0.5)]
    return east + north


def test_route_completion_on_an_l_shaped_route_is_the_share_of_route_length_passed() -> None:
    rc = RouteCompletion(l_route())
    # (10, 4.5): passed the corner (10, 0) and (10, 1) .. (10, 4): 14 m of 20 m. The straight
    # distance from the start (10.97 m, 54.8 %) is not it.
    assert drive(rc, along_l(4.5)) == 70.0
    assert rc.passed_m == 14.0
    assert not rc.completed
    assert rc.distance_from_route(12.0, 5.0) == pytest.approx(2.0)


def test_route_completion_only_looks_two_points_ahead() -> None:
    rc = RouteCompletion(l_route())
    # A jump from the start to (10, 9.5) passes points 0, 1, 2 of the window only: 2 m of 20.
    assert rc.update(10.0, 9.5) == 10.0


def test_route_is_completed_only_within_10_m_of_the_goal() -> None:
    route = straight(100, spacing=0.5)
    near = RouteCompletion(route)
    drive(near, [(x, 0.0) for x in np.arange(0.2, 99.71, 0.5)])
    assert near.completed and near.percentage == 100.0  # 99.5 % > 99 and 0.3 m from the goal

    far = RouteCompletion(route)
    drive(far, [(x, 12.0) for x in np.arange(0.2, 99.71, 0.5)])
    assert not far.completed and far.percentage == 99.5  # 12 m from the goal
    # Passing the last point 12 m aside gives the last point's share, 100, as the source
    # does, but the route is not completed (no success: it goes on).
    far.update(100.5, 12.0)
    assert far.percentage == 100.0 and not far.completed


def test_in_route_deviates_at_30_m() -> None:
    ir = InRoute(straight(100))
    assert not ir.update(0.5, 29.9)
    assert ir.update(0.5, 30.0)


def test_in_route_deviates_after_30_percent_of_the_route_driven_15_m_aside() -> None:
    ir = InRoute(straight(100))
    results = [ir.update(float(x), 20.0) for x in range(1, 40)]
    # 15 m or more aside: each advance counts; 31 m > 30 % of 100 m first at x = 31.
    assert results.index(True) == 30
    assert ir.out_route_m == 31.0


def test_outside_lanes_percentage_is_of_the_route_driven_not_of_the_route() -> None:
    ol = OutsideRouteLanes()
    for outside in [False] * 8 + [True] * 2:
        ol.update(1.0, outside)
    assert ol.percentage == pytest.approx(20.0)  # 2 m of 10 m driven (of a 100 m route)


def test_outside_lanes_is_zero_without_any_outside_metre() -> None:
    ol = OutsideRouteLanes()
    ol.update(5.0, False)
    assert ol.percentage == 0.0


def test_minimum_speed_checkpoints() -> None:
    ms = MinimumSpeed(100.0, checkpoints=4)
    for p in range(101):
        background = [] if 26 <= p < 52 else [8.0, 12.0]
        ms.update(float(p), 5.0, background)
    ms.finish()
    # Closed at 26, 52, 78 (more than 25 m past the last close) and at the end (> 95 %).
    assert ms.checkpoint_percentages == [50.0, 100.0, 50.0, 50.0]
    assert ms.checkpoint_speeds[0] == (5.0, 10.0) and ms.checkpoint_speeds[1] is None
    assert ms.infraction_percentages == [50.0, 50.0, 50.0]


def test_minimum_speed_is_not_capped_and_above_100_is_no_infraction() -> None:
    ms = MinimumSpeed(100.0, checkpoints=1)
    for p in range(101):
        ms.update(float(p), 12.0, [10.0])
    ms.finish()
    assert ms.checkpoint_percentages == [120.0]
    assert ms.infraction_percentages == []


def test_minimum_speed_last_checkpoint_needs_95_percent_of_the_route() -> None:
    ms = MinimumSpeed(100.0, checkpoints=4)
    for p in range(95):
        ms.update(float(p), 5.0, [10.0])
    ms.finish()
    assert len(ms.checkpoint_percentages) == 3


def standing(t0: float, until: float) -> dict[float, bool]:
    b = Blocked()
    times = np.round(np.arange(t0, until + 1e-9, 0.05), 2)
    return {float(t): b.update(float(t), 0.05) for t in times}


def test_blocked_after_180_s_below_0_1_mps() -> None:
    status = standing(10.0, 190.1)
    assert not status[189.0]
    assert not status[190.0]  # the source's test is strict: more than 180 s
    assert status[190.05]


def test_blocked_clock_starting_at_0_starts_a_tick_late_as_the_source() -> None:
    status = standing(0.0, 180.1)
    assert not status[179.0]
    assert not status[180.05]  # the last valid time 0.0 is falsy: the clock starts at 0.05
    assert status[180.1]


def test_blocked_restarts_when_the_ego_moves() -> None:
    b = Blocked()
    b.update(0.0, 0.0)
    b.update(100.0, 0.2)
    assert not b.update(279.0, 0.0)
    assert b.update(280.5, 0.0)


def test_route_timeout_formula() -> None:
    # 300 s + 100 m at 10 % of 10 m/s + 50 m at 10 % of 5 m/s = 300 + 100 + 100.
    assert route_timeout_s([100.0, 50.0], [10.0, 5.0]) == pytest.approx(500.0)
    assert route_timeout_s([], []) == 300.0


def test_route_timeout_grows_as_the_ego_advances() -> None:
    rt = RouteTimeout(straight(100))
    for i, x in enumerate(np.arange(0.5, 101.0, 0.5)):
        rt.update(i * 0.05, float(x), 0.0, speed_limit_mps=10.0)
    assert rt.timeout_s == pytest.approx(400.0)  # 300 + 100 m / 1 m/s
    assert not rt.update(400.0, 100.5, 0.0, 10.0)
    assert rt.update(400.05, 100.5, 0.0, 10.0)
