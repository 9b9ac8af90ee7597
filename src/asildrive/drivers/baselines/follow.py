"""Path following from a :class:`RouteView`, shared by the PDM-Lite and IDM baselines.

Frames: the *ego frame* has its origin at the ego's centre, x forward, y left (ISO 8855); yaw is
counter-clockwise. :func:`ego_frame_path` puts the route's map-frame path there (through
``route.pose``); without a usable pose or path it falls back to the lane geometry of the
perception state (a circular arc from the lateral offset, heading error and curvature).

:class:`LateralPid` reimplements PDM-Lite's lateral controller, ``LateralPIDController.step``
in ``team_code/lateral_controller.py`` of ``autonomousvision/carla_garage`` (branch
``leaderboard_2``, commit 0f1cd25d91ff54f58657826ebb33153b12af8387), gains from
``team_code/config.py`` of that commit: heading error to a look-ahead point on the route,
normalised by 90 deg, PID over a 6-sample window (derivative = last difference, integral =
window mean), clipped to [-1, 1]. The source's route points lie 10 cm apart and its look-ahead
is an index (``0.9755 * v_kmh + 1.9153`` points, clipped to [24, 105]); here that is the same
arc length in metres (/ 10, so [2.4, 10.5] m) measured along the path from the point nearest
the ego. CARLA's frame is left-handed (yaw clockwise), so its positive heading error is a
target to the right; ours is counter-clockwise, so the error's sign is flipped to keep
positive steer = right.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from asildrive.messages import PerceptionState, RouteView
from asildrive.numeric import clamp, finite_or

Point = tuple[float, float]

KP, KD, KI = 3.118357247806046, 1.3782508892109167, 0.6406067986034124  # config.lateral_pid_*
SPEED_SCALE, SPEED_OFFSET = 0.9755321901954155, 1.9152884533402488  # route points per km/h, points
POINTS_PER_M = 10.0  # config.points_per_meter
MIN_LOOKAHEAD_M, MAX_LOOKAHEAD_M = 2.4, 10.5  # config: 2.4 and 10.5 * points_per_meter
WINDOW = 6  # config.lateral_pid_window_size
FALLBACK_LENGTH_M, FALLBACK_STEP_M = 60.0, 2.0  # the lane-geometry path


def ego_frame_path(state: PerceptionState, route: RouteView) -> list[Point]:
    """The route ahead in the ego frame (finite points only); the lane's arc as a fallback."""
    pose = route.pose
    if pose is not None and len(route.path) >= 2 and all(math.isfinite(v) for v in pose):
        x0, y0, yaw = pose
        c, s = math.cos(yaw), math.sin(yaw)
        pts = [
            (c * (x - x0) + s * (y - y0), -s * (x - x0) + c * (y - y0))
            for x, y in route.path
            if math.isfinite(x) and math.isfinite(y)
        ]
        if len(pts) >= 2:
            return pts
    return lane_arc(state)


def lane_arc(state: PerceptionState) -> list[Point]:
    """The lane centre ahead from the lane geometry: it starts ``center_offset`` to the right
    (the ego is left of the centre when > 0), points ``-heading_error`` and bends by the
    lane's curvature (> 0 left)."""
    lane = state.lane
    y, heading = -finite_or(lane.center_offset_m, 0.0), -finite_or(lane.heading_error_rad, 0.0)
    kappa = clamp(finite_or(lane.curvature_1pm, 0.0), -0.2, 0.2)
    x, pts = 0.0, [(0.0, y)]
    for _ in range(int(FALLBACK_LENGTH_M / FALLBACK_STEP_M)):
        x += FALLBACK_STEP_M * math.cos(heading)
        y += FALLBACK_STEP_M * math.sin(heading)
        heading += kappa * FALLBACK_STEP_M
        pts.append((x, y))
    return pts


def _project(path: Sequence[Point], x: float, y: float) -> tuple[int, float]:
    """Segment index and fraction of the point of ``path`` nearest to (x, y)."""
    best, best_i, best_t = math.inf, 0, 0.0
    for i in range(len(path) - 1):
        (ax, ay), (bx, by) = path[i], path[i + 1]
        dx, dy = bx - ax, by - ay
        den = dx * dx + dy * dy
        t = clamp(((x - ax) * dx + (y - ay) * dy) / den, 0.0, 1.0) if den > 0 else 0.0
        d = math.hypot(ax + t * dx - x, ay + t * dy - y)
        if d < best:
            best, best_i, best_t = d, i, t
    return best_i, best_t


def distance_to_path(path: Sequence[Point], x: float, y: float) -> float:
    """Distance from (x, y) to the polyline ``path``."""
    if len(path) < 2:
        return math.inf
    i, t = _project(path, x, y)
    (ax, ay), (bx, by) = path[i], path[i + 1]
    return math.hypot(ax + t * (bx - ax) - x, ay + t * (by - ay) - y)


def path_heading_near(path: Sequence[Point], x: float, y: float) -> float:
    """Direction (rad, CCW) of the path's segment nearest to (x, y)."""
    i, _ = _project(path, x, y)
    (ax, ay), (bx, by) = path[i], path[i + 1]
    return math.atan2(by - ay, bx - ax)


def point_ahead(path: Sequence[Point], x: float, y: float, distance: float) -> Point:
    """The point ``distance`` metres along ``path`` from its point nearest to (x, y); the
    path's end (extended along its last segment) where it is shorter."""
    i, t = _project(path, x, y)
    (ax, ay), (bx, by) = path[i], path[i + 1]
    px, py, left = ax + t * (bx - ax), ay + t * (by - ay), distance
    for j in range(i, len(path) - 1):
        bx, by = path[j + 1]
        seg = math.hypot(bx - px, by - py)
        if seg >= left and seg > 0:
            return px + (bx - px) * left / seg, py + (by - py) * left / seg
        left -= seg
        px, py = bx, by
    (ax, ay), (bx, by) = path[-2], path[-1]
    seg = math.hypot(bx - ax, by - ay) or 1.0
    return bx + (bx - ax) * left / seg, by + (by - ay) * left / seg


def resample(path: Sequence[Point], x: float, y: float, length: float, step: float) -> list[Point]:
    """Points every ``step`` m along ``path`` from its point nearest to (x, y) over ``length``
    m (the path's last segment extended where it is shorter)."""
    i, t = _project(path, x, y)
    (ax, ay), (bx, by) = path[i], path[i + 1]
    px, py = ax + t * (bx - ax), ay + t * (by - ay)
    out, carry, j = [(px, py)], step, i
    while len(out) * step <= length:
        if j < len(path) - 1:
            bx, by = path[j + 1]
        seg = math.hypot(bx - px, by - py)
        if j < len(path) - 1 and seg < carry:
            carry -= seg
            px, py, j = bx, by, j + 1
            continue
        if seg <= 0.0:  # the path's end: extend along its last segment
            (ax, ay), (bx, by) = path[-2], path[-1]
            seg = math.hypot(bx - ax, by - ay) or 1.0
            px, py = px + (bx - ax) * carry / seg, py + (by - ay) * carry / seg
        else:
            px, py = px + (bx - px) * carry / seg, py + (by - py) * carry / seg
        out.append((px, py))
        carry = step
    return out


def lookahead_m(speed_mps: float) -> float:
    """PDM-Lite's speed-dependent look-ahead, as metres of route."""
    points = SPEED_SCALE * speed_mps * 3.6 + SPEED_OFFSET
    return clamp(points / POINTS_PER_M, MIN_LOOKAHEAD_M, MAX_LOOKAHEAD_M)


class LateralPid:
    """PDM-Lite's lateral PID on the heading error to the look-ahead point (steer > 0 right)."""

    def __init__(self) -> None:
        self.history: list[float] = []

    def reset(self) -> None:
        self.history = []

    def copy(self, path: Sequence[Point]) -> Callable[[float, float, float, float], float]:
        """A probe on ``path`` with this controller's state, for forecasts: the source saves
        and restores the controller around its forecast, so the real one is left as it is."""
        probe = LateralPid()
        probe.history = list(self.history)
        return lambda x, y, yaw, speed: probe.step(path, x, y, yaw, speed)

    def step(
        self, path: Sequence[Point], x: float, y: float, yaw: float, speed_mps: float
    ) -> float:
        """Steer in [-1, 1] for an ego at (x, y, yaw) in the frame of ``path``."""
        if len(path) < 2:
            return 0.0
        tx, ty = point_ahead(path, x, y, lookahead_m(max(finite_or(speed_mps, 0.0), 0.0)))
        error_ccw = (math.atan2(ty - y, tx - x) - yaw + math.pi) % (2.0 * math.pi) - math.pi
        error = -math.degrees(error_ccw) / 90.0  # CARLA's sign: > 0 = target to the right
        self.history = [*self.history, error][-WINDOW:]
        derivative = self.history[-1] - self.history[-2] if len(self.history) > 1 else 0.0
        integral = sum(self.history) / len(self.history)
        return clamp(KP * error + KD * derivative + KI * integral, -1.0, 1.0)
