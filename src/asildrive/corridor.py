"""The corridor: the ego's planned path ahead in its own frame, and where things lie along it.

Frame: the perception state's, x forward from the front bumper and y to the left [m]. The
corridor is a polyline from the bumper ``(0, 0)`` through the planned path's points ahead of it;
without a path it is the lane's arc ``y = k x^2 / 2`` (``k`` the lane curvature, > 0 left). A
point's *station* is its distance along the polyline to the foot of its perpendicular (past the
end: along the last segment's line), its *offset* the signed distance from the line (> 0 left).

This is what "in the path" means in a turn: a car waiting in the oncoming lane is beside the
corridor even when the ego, half-way through its turn, points at it; a pedestrian on the inner
corner of the turn is on it even when it is not straight ahead.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from asildrive.messages import LaneRelation, ObjectClass, PerceptionState
from asildrive.numeric import finite_or

MIN_AHEAD_M = 1.0  # path points nearer the bumper than this are left out (the ego is there)
BODY_M = 10.0  # behind the bumper the corridor is the ego's own axis, this long (its body
# and more): a car beside the front corner is judged against the ego's sides, not against the
# line from the bumper to a path point that the ego, off its lane's centre, has yet to reach
ARC_LENGTH_M = 60.0  # the arc without a path: this long, in steps of ARC_STEP_M
ARC_STEP_M = 2.0

Points = Sequence[tuple[float, float]]


class Corridor:
    """A polyline from the bumper; :meth:`project` maps points onto it, :meth:`pose_at` back."""

    __slots__ = ("_a", "_d", "_heading", "_len", "_start", "length_m")

    def __init__(self, points: np.ndarray) -> None:
        """``points``: the polyline ahead from the bumper ``(0, 0)``; the ego's axis behind it
        (``BODY_M``) is put in front of them, and stations count from the bumper."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(pts) < 2:
            pts = np.array([[0.0, 0.0], [1.0, 0.0]])
        pts = _simplified(np.vstack(([-BODY_M, 0.0], pts)))
        self._a = pts[:-1]
        d = pts[1:] - pts[:-1]
        self._len = np.hypot(d[:, 0], d[:, 1])
        keep = self._len > 1e-9
        self._a, d, self._len = self._a[keep], d[keep], self._len[keep]
        if not len(self._len):
            self._a, d, self._len = np.zeros((1, 2)), np.array([[1.0, 0.0]]), np.ones(1)
        self._d = d / self._len[:, None]
        self._start = np.concatenate(([0.0], np.cumsum(self._len)[:-1])) - BODY_M
        self._heading = np.arctan2(self._d[:, 1], self._d[:, 0])
        self.length_m = float(self._start[-1] + self._len[-1])  # ahead of the bumper

    @classmethod
    def of(cls, path: Points, curvature_1pm: float) -> Corridor:
        """The corridor of a path in the bumper frame (points behind or at the bumper left
        out), or the lane's arc when the path is empty or not finite."""
        pts = np.asarray(path, dtype=float).reshape(-1, 2)
        if len(pts) and np.isfinite(pts).all():
            ahead = pts[pts[:, 0] >= MIN_AHEAD_M]
            if len(ahead):
                return cls(np.vstack(([0.0, 0.0], ahead)))
        return cls.arc(curvature_1pm)

    @classmethod
    def arc(cls, curvature_1pm: float) -> Corridor:
        """The lane's arc ahead (straight for an unknown curvature)."""
        k = curvature_1pm if math.isfinite(curvature_1pm) else 0.0
        x = np.arange(0.0, ARC_LENGTH_M + ARC_STEP_M / 2, ARC_STEP_M)
        return cls(np.column_stack((x, 0.5 * k * x * x)))

    @property
    def straight(self) -> bool:
        """One direction all along (a straight road ahead)."""
        return bool(np.ptp(self._heading) < 1e-6)

    def project(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Station, offset and the corridor's heading there (rad, from the ego's x axis) of
        each point (arrays of equal shape). Before the start: along the first segment's line;
        past the end: along the last one's."""
        with np.errstate(over="ignore", invalid="ignore"):  # absurd inputs: inf / NaN out
            return self._project(np.asarray(x, dtype=float), np.asarray(y, dtype=float))

    def _project(self, px: np.ndarray, py: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        shape = px.shape
        px, py = px.reshape(-1, 1), py.reshape(-1, 1)
        rx, ry = px - self._a[:, 0], py - self._a[:, 1]
        t = rx * self._d[:, 0] + ry * self._d[:, 1]  # along each segment
        n = self._d[:, 0] * ry - self._d[:, 1] * rx  # left of each segment
        last = len(self._len) - 1
        lo = np.full(len(self._len), 0.0)
        hi = self._len.copy()
        lo[0], hi[last] = -np.inf, np.inf  # the first and last segments extend their lines
        tc = np.clip(t, lo, hi)
        gap = (t - tc) ** 2 + n * n
        best = np.argmin(gap, axis=1)
        rows = np.arange(len(px))
        # the foot on the nearest segment (a vertex when the point lies past a segment's end:
        # a point beyond the corner of a turn is that far from the corner, not on the line)
        station = self._start[best] + tc[rows, best]
        side = np.where(n[rows, best] < 0.0, -1.0, 1.0)
        offset = side * np.sqrt(gap[rows, best])
        heading = self._heading[best]
        return station.reshape(shape), offset.reshape(shape), heading.reshape(shape)

    def pose_at(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The point and heading at each station (past the end: on the last segment's line)."""
        st = np.asarray(s, dtype=float)
        i = np.clip(np.searchsorted(self._start, st, side="right") - 1, 0, len(self._len) - 1)
        along = st - self._start[i]
        return (
            self._a[i, 0] + along * self._d[i, 0],
            self._a[i, 1] + along * self._d[i, 1],
            self._heading[i],
        )


def _simplified(pts: np.ndarray, tolerance_m: float = 0.02) -> np.ndarray:
    """The polyline without the inner points that lie on the line through their neighbours (a
    straight road is one segment ahead of the body's, whatever its point spacing)."""
    if len(pts) < 3:
        return pts
    a, b, c = pts[:-2], pts[1:-1], pts[2:]
    d = c - a
    length = np.hypot(d[:, 0], d[:, 1])
    with np.errstate(over="ignore", invalid="ignore"):  # an absurd arc: every point kept
        cross = np.abs(d[:, 0] * (b[:, 1] - a[:, 1]) - d[:, 1] * (b[:, 0] - a[:, 0]))
        bent = ~(cross <= tolerance_m * np.maximum(length, 1e-9))
    return pts[np.concatenate(([True], bent, [True]))]


def bumper_frame(
    points: Points, x0: float, y0: float, yaw: float
) -> tuple[tuple[float, float], ...]:
    """World points into the frame of a front bumper at ``(x0, y0)`` heading ``yaw``."""
    c, s = math.cos(yaw), math.sin(yaw)
    out = []
    for px, py in points:
        dx, dy = px - x0, py - y0
        out.append((c * dx + s * dy, -s * dx + c * dy))
    return tuple(out)


# --- road users in the path ----------------------------------------------------------------

PATH_HALF_WIDTH_M = 1.3  # the corridor's half width: the ego's half width and a margin
KERB_MARGIN_M = 1.0  # a walker or cyclist this far beside the corridor is in the path
SIDEWALK_MARGIN_M = 0.5  # ... one the map puts on a sidewalk only this far (a walker who has
# stepped off it, or a walkway the map calls one where no crosswalk is marked, as in Town02)
CROSSWALK_BAND_M = 5.0  # a walker on a crosswalk this near the path's centre line is in the
# yield zone (the crosswalk oracle judges walkers within 3 m + half the ego's length of its centre)
LOOKAHEAD_MAX_S = 3.0  # how far ahead a walker's motion towards the path is followed
_VRU = (ObjectClass.PEDESTRIAN, ObjectClass.CYCLIST)
_PATH_LANES = (
    LaneRelation.EGO_LANE,
    LaneRelation.CROSSING,
    LaneRelation.UNKNOWN,
    LaneRelation.SIDEWALK,
)
_cache: list = [None, None, None]  # the last corridor: its path, its curvature, the corridor
_vru_cache: list = [None, None]  # the last answer of vru_in_path: its key and value


def corridor_of(state: PerceptionState) -> Corridor:
    """The state's corridor (its path, else the lane's arc), built once for a path: the raw
    and the checked state of a tick share it."""
    path, k = state.path, state.lane.curvature_1pm
    if _cache[0] is path and _cache[1] == k:  # (a NaN curvature builds it again)
        return _cache[2]
    corridor = Corridor.of(path, k)
    _cache[0], _cache[1], _cache[2] = path, k, corridor
    return corridor


def vru_in_path(state: PerceptionState) -> tuple[bool, ...]:
    """Per object: a pedestrian or cyclist in the path (False for the other classes). In the
    path: ahead of the ego's rear and within the band of the corridor (``CROSSWALK_BAND_M`` on
    a crosswalk; else the corridor's half width plus ``KERB_MARGIN_M``, or plus
    ``SIDEWALK_MARGIN_M`` where the map says sidewalk) once its motion towards the path over
    the time the ego needs to get there (at most ``LOOKAHEAD_MAX_S``) is counted. A walker on
    the sidewalk beside the road is not in it, one crossing the road wherever the map calls
    its ground is; an unknown number puts it in the path (worst case)."""
    objects = state.objects
    key = (objects, state.path, state.lane.curvature_1pm, state.ego_speed_kmh)
    last = _vru_cache[0]
    if last is not None and all(a is b or a == b for a, b in zip(last, key, strict=True)):
        return _vru_cache[1]
    answer = _vru_in_path(state)
    _vru_cache[0], _vru_cache[1] = key, answer
    return answer


def _vru_in_path(state: PerceptionState) -> tuple[bool, ...]:
    objects = state.objects
    vru = [o.kind in _VRU and (o.lane in _PATH_LANES or o.on_crosswalk) for o in objects]
    if not any(vru):
        return tuple(vru)
    corridor = corridor_of(state)
    b = np.radians([o.bearing_deg for o in objects])
    r = np.array([o.distance_m for o in objects], dtype=float)
    station, offset, heading = corridor.project(r * np.cos(b), r * np.sin(b))
    v = max(finite_or(state.ego_speed_kmh, 0.0) / 3.6, 2.0)
    out = []
    for i, o in enumerate(objects):
        if not vru[i]:
            out.append(False)
            continue
        s, y = float(station[i]), float(offset[i])
        if not (math.isfinite(s) and math.isfinite(y)):
            out.append(True)
            continue
        toward = 0.0
        if o.heading_deg is not None and math.isfinite(o.heading_deg):
            lateral = o.speed_mps * math.sin(math.radians(o.heading_deg) - float(heading[i]))
            toward = max(-math.copysign(1.0, y) * lateral, 0.0) if math.isfinite(lateral) else 0.0
        lookahead = min(max(s, 0.0) / v, LOOKAHEAD_MAX_S)
        band = (
            CROSSWALK_BAND_M
            if o.on_crosswalk
            else PATH_HALF_WIDTH_M
            + (SIDEWALK_MARGIN_M if o.lane is LaneRelation.SIDEWALK else KERB_MARGIN_M)
        )
        out.append(s > -PATH_HALF_WIDTH_M and abs(y) - toward * lookahead <= band)
    return tuple(out)
