"""Per-tick route monitors of the CARLA Leaderboard 2.0, fed plain numbers.

Each class mirrors one criterion of ``carla-simulator/scenario_runner``, branch leaderboard-2.0,
commit ``d7bcaf0dee05fdfd720bda45740b8c9f11ee478a``, file
``srunner/scenariomanager/scenarioatomics/atomic_criteria.py`` (called ``atomic_criteria.py``
below), with the arguments ``leaderboard/scenarios/route_scenario.py`` of ``carla-simulator/
leaderboard``, branch leaderboard-2.0, commit ``a87a3419e9d2e0d36deb25f1f26c17edee2d1420``, gives
it (``_create_test_criteria``). Positions are 2-D, in metres, in any fixed map frame.

A route point counts as passed when the ego lies ahead of it: ``(ego - point) . forward > 0``,
the test every route criterion of the source uses, over a window of the next few points. The
source takes ``forward`` from the route waypoint's rotation (its lane's direction); given only
points, we take the direction to the next point (the last point keeps the previous one), or the
``route_yaw`` the caller gives (ours).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from asildrive.evaluation.leaderboard.collisions import CollisionLog, at_fault

__all__ = [
    "Blocked",
    "CollisionLog",
    "InRoute",
    "MinimumSpeed",
    "OutsideRouteLanes",
    "RouteCompletion",
    "RouteTimeout",
    "at_fault",
    "route_timeout_s",
]


class _Route:
    """Route points, their forward unit vectors and accumulated metres."""

    def __init__(self, route_xy: np.ndarray, route_yaw: np.ndarray | None = None) -> None:
        pts = np.asarray(route_xy, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 2:
            raise ValueError("route_xy must be an (n, 2) array with n >= 2")
        self.pts = pts
        steps = np.hypot(*np.diff(pts, axis=0).T)
        self.accum_m = np.concatenate([[0.0], np.cumsum(steps)])
        if self.accum_m[-1] <= 0.0:
            raise ValueError("route has zero length")
        self.fwd = self._forward(pts, route_yaw)

    @staticmethod
    def _forward(pts: np.ndarray, route_yaw: np.ndarray | None) -> np.ndarray:
        if route_yaw is not None:
            yaw = np.asarray(route_yaw, dtype=float)
            return np.stack([np.cos(yaw), np.sin(yaw)], axis=1)
        d = np.diff(pts, axis=0)
        d = np.vstack([d, d[-1:]])
        norm = np.hypot(d[:, 0], d[:, 1])
        norm[norm == 0.0] = 1.0
        return d / norm[:, None]

    @property
    def length_m(self) -> float:
        return float(self.accum_m[-1])

    def advance(self, index: int, window: int, x: float, y: float) -> int:
        """The last point passed in ``index ..= index + window`` (else ``index``)."""
        new = index
        for i in range(index, min(index + window + 1, len(self.pts))):
            if (x - self.pts[i, 0]) * self.fwd[i, 0] + (y - self.pts[i, 1]) * self.fwd[i, 1] > 0:
                new = i
        return new

    def distance(self, x: float, y: float) -> float:
        """Distance from (x, y) to the route's polyline (ours: the source has no such helper)."""
        a, b = self.pts[:-1], self.pts[1:]
        ab = b - a
        den = np.maximum((ab**2).sum(axis=1), 1e-12)
        t = np.clip(((np.array([x, y]) - a) * ab).sum(axis=1) / den, 0.0, 1.0)
        closest = a + t[:, None] * ab
        return float(np.min(np.hypot(closest[:, 0] - x, closest[:, 1] - y)))


class RouteCompletion:
    """``RouteCompletionTest`` (atomic_criteria.py): the share of the route up to the last point
    passed, in the source's window of 2 points ahead (``WINDOWS_SIZE = 2``), rounded to 2 digits.

    The route is completed (``completed``, the source's SUCCESS, which ends the route;
    ``percentage`` becomes 100 and stops changing) once the percentage exceeds
    ``PERCENTAGE_THRESHOLD = 99`` and the ego is within ``DISTANCE_THRESHOLD = 10.0`` m of the
    last route point. Passing the last point farther than 10 m from it also gives 100 (its
    share), without completion; the source's statistics then still count the target reached
    (``score_route >= 100``, statistics_manager.py).
    """

    WINDOW = 2
    PERCENTAGE_THRESHOLD = 99.0
    DISTANCE_THRESHOLD_M = 10.0

    def __init__(self, route_xy: np.ndarray, route_yaw: np.ndarray | None = None) -> None:
        self._route = _Route(route_xy, route_yaw)
        self._accum_pct = self._route.accum_m / self._route.length_m * 100.0
        self.index = 0
        self.percentage = 0.0
        self.completed = False

    @property
    def route_length_m(self) -> float:
        return self._route.length_m

    @property
    def passed_m(self) -> float:
        """Route metres up to the last point passed (what MinimumSpeed needs)."""
        return float(self._route.accum_m[self.index])

    def update(self, x: float, y: float) -> float:
        if self.completed:
            return self.percentage
        # The source sets the value only when a point is passed, to that point's share; with
        # none passed it keeps the last one, the same share once rounded.
        self.index = self._route.advance(self.index, self.WINDOW, x, y)
        self.percentage = round(float(self._accum_pct[self.index]), 2)
        goal = self._route.pts[-1]
        near_goal = np.hypot(x - goal[0], y - goal[1]) < self.DISTANCE_THRESHOLD_M
        if self.percentage > self.PERCENTAGE_THRESHOLD and near_goal:
            self.completed = True
            self.percentage = 100.0
        return self.percentage

    def distance_from_route(self, x: float, y: float) -> float:
        return self._route.distance(x, y)


class InRoute:
    """``InRouteTest`` (atomic_criteria.py) with ``offroad_max=30`` (route_scenario.py): fails,
    ending the route, when the nearest of the next 6 route points (``WINDOWS_SIZE = 5``) is
    ``offroad_max`` m away or more, or when the route metres advanced while ``offroad_max / 2`` m
    or more away exceed ``MAX_ROUTE_PERCENTAGE = 30`` % of the route length.
    """

    WINDOW = 5
    MAX_ROUTE_PERCENTAGE = 30.0

    def __init__(self, route_xy: np.ndarray, offroad_max_m: float = 30.0) -> None:
        self._route = _Route(route_xy)
        self.offroad_max_m = offroad_max_m
        self.offroad_min_m = offroad_max_m / 2
        self.index = 0
        self.out_route_m = 0.0
        self.deviated = False
        self._in_safe_route = True

    def update(self, x: float, y: float) -> bool:
        """Whether the ego has deviated from the route (stays True once it has)."""
        if self.deviated:
            return True
        stop = min(self.index + self.WINDOW + 1, len(self._route.pts))
        d = np.hypot(*(self._route.pts[self.index : stop] - (x, y)).T)
        closest = self.index + int(len(d) - 1 - np.argmin(d[::-1]))  # ties: the later point
        off_route = True
        if d.min() < self.offroad_max_m:
            off_route = False
            self._in_safe_route = bool(d.min() < self.offroad_min_m)
        if closest != self.index:
            if not self._in_safe_route:
                self.out_route_m += self._route.accum_m[closest] - self._route.accum_m[self.index]
                if 100 * self.out_route_m / self._route.length_m > self.MAX_ROUTE_PERCENTAGE:
                    off_route = True
            self.index = closest
        self.deviated = off_route
        return off_route


class OutsideRouteLanes:
    """``OutsideRouteLanesTest`` (atomic_criteria.py): the route metres advanced while outside
    the route's lanes, as a percentage of the route metres advanced so far (the completed
    route, not the whole route: ``_set_traffic_event``). The caller decides ``outside`` (the
    source: off the driving or parking lane by more than half its width + 0.5 m, or in a lane of
    the wrong direction) and passes the route metres advanced this tick.
    """

    def __init__(self) -> None:
        self.total_m = 0.0
        self.outside_m = 0.0

    def update(self, step_m: float, outside: bool) -> None:
        self.total_m += step_m
        if outside:
            self.outside_m += step_m

    @property
    def percentage(self) -> float:
        """0 until a metre has been driven outside (the source then has no event)."""
        if self.outside_m == 0.0 or self.total_m == 0.0:
            return 0.0
        return self.outside_m / self.total_m * 100.0


class MinimumSpeed:
    """``MinimumSpeedRouteTest`` (atomic_criteria.py) with ``checkpoints=4`` (route_scenario.py).

    The route is cut in ``checkpoints`` equal lengths; a checkpoint closes on the first tick the
    route position is more than a checkpoint length past the previous close. Its value is the
    ego's mean speed over the mean of the per-tick mean background speed, x 100, rounded to 2
    digits, over the ticks that had background vehicles; 100 where it had none. Values are not
    capped: one of 100 or more is a success and no infraction (only values below 100 make an
    event and a penalty). :meth:`finish` closes the last checkpoint when the ego has passed 95 %
    of the route, as the source's ``terminate`` does.
    """

    def __init__(self, route_length_m: float, checkpoints: int = 4) -> None:
        if route_length_m <= 0 or checkpoints < 1:
            raise ValueError("route_length_m must be > 0 and checkpoints >= 1")
        self.route_length_m = float(route_length_m)
        self.checkpoint_m = self.route_length_m / checkpoints
        self.checkpoint_percentages: list[float] = []
        self.checkpoint_speeds: list[tuple[float, float] | None] = []
        self._closed_at_m = 0.0
        self._position_m = 0.0
        self._ego_sum = self._bg_sum = 0.0
        self._points = 0

    def update(
        self, route_position_m: float, ego_speed_mps: float, background_speeds_mps: Sequence[float]
    ) -> None:
        """``route_position_m``: route metres up to the last point passed
        (:attr:`RouteCompletion.passed_m`)."""
        self._position_m = route_position_m
        if route_position_m - self._closed_at_m > self.checkpoint_m:
            self._close()
            self._closed_at_m = route_position_m
        if len(background_speeds_mps) > 0:
            self._bg_sum += float(np.mean(background_speeds_mps))
            self._ego_sum += ego_speed_mps
            self._points += 1

    def finish(self) -> None:
        """Route end: close the last checkpoint if the ego passed 95 % of the route."""
        if self._position_m / self.route_length_m > 0.95:
            self._close()

    @property
    def infraction_percentages(self) -> list[float]:
        """The checkpoint values below 100: the source's ``MIN_SPEED_INFRACTION`` events."""
        return [p for p in self.checkpoint_percentages if p < 100.0]

    def _close(self) -> None:
        if self._points > 0 and self._bg_sum:
            ego, bg = self._ego_sum / self._points, self._bg_sum / self._points
            self.checkpoint_percentages.append(round(ego / bg * 100.0, 2))
            self.checkpoint_speeds.append((ego, bg))
        else:
            self.checkpoint_percentages.append(100.0)
            self.checkpoint_speeds.append(None)
        self._ego_sum = self._bg_sum = 0.0
        self._points = 0


class Blocked:
    """``ActorBlockedTest`` (atomic_criteria.py) with ``min_speed=0.1``, ``max_time=180.0``
    (route_scenario.py): blocked once the speed has stayed below ``min_speed`` for more than
    ``max_time`` seconds since the last tick at or above it (or the first tick).

    As the source, the last valid time is tested for truth (``and self._time_last_valid_state``):
    a first tick at exactly 0.0 s is overwritten by the next tick's time.
    """

    def __init__(self, min_speed_mps: float = 0.1, max_time_s: float = 180.0) -> None:
        self.min_speed_mps = min_speed_mps
        self.max_time_s = max_time_s
        self.blocked = False
        self._last_valid_s: float | None = None

    def update(self, time_s: float, speed_mps: float) -> bool:
        if speed_mps < self.min_speed_mps and self._last_valid_s:
            if time_s - self._last_valid_s > self.max_time_s:
                self.blocked = True
        else:
            self._last_valid_s = time_s
        return self.blocked


# RouteTimeoutBehavior, srunner/scenariomanager/timer.py (scenario_runner, leaderboard-2.0,
# d7bcaf0dee05fdfd720bda45740b8c9f11ee478a): MIN_TIMEOUT = 300, TIMEOUT_ROUTE_PERC = 10.
MIN_TIMEOUT_S = 300.0
TIMEOUT_ROUTE_PERC = 10.0


def route_timeout_s(advanced_m: Sequence[float], speed_limits_mps: Sequence[float]) -> float:
    """The route timeout after advancing ``advanced_m[i]`` metres at speed limit
    ``speed_limits_mps[i]`` (the ego's lane's limit when it advanced): 300 s plus each advance
    over 10 % of its speed limit. Not a function of the whole route's length: the source's
    timeout grows as the ego advances (``RouteTimeoutBehavior.update``). CARLA's
    ``get_speed_limit`` is in km/h, converted by the source with ``/ 3.6``; here it is m/s."""
    d = np.asarray(advanced_m, dtype=float)
    v = np.asarray(speed_limits_mps, dtype=float)
    return MIN_TIMEOUT_S + float(np.sum(d / (v * TIMEOUT_ROUTE_PERC / 100.0)))


class RouteTimeout:
    """``RouteTimeoutBehavior`` (timer.py): the route passes points in a window of 3 ahead
    (``_wsize = 3``); each advance adds its metres over 10 % of the current speed limit to the
    timeout, which starts at 300 s; timed out once the elapsed time exceeds it."""

    WINDOW = 3

    def __init__(self, route_xy: np.ndarray, route_yaw: np.ndarray | None = None) -> None:
        self._route = _Route(route_xy, route_yaw)
        self.index = 0
        self.timeout_s = MIN_TIMEOUT_S
        self.timed_out = False
        self._start_s: float | None = None

    def update(self, time_s: float, x: float, y: float, speed_limit_mps: float) -> bool:
        if self._start_s is None:
            self._start_s = time_s
        new = self._route.advance(self.index, self.WINDOW, x, y)
        if new > self.index:
            dist = self._route.accum_m[new] - self._route.accum_m[self.index]
            self.timeout_s += float(dist / (speed_limit_mps * TIMEOUT_ROUTE_PERC / 100.0))
            self.index = new
        if time_s - self._start_s > self.timeout_s:
            self.timed_out = True
        return self.timed_out
