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

import dataclasses
import math
from collections.abc import Sequence

import numpy as np

from asildrive.defaults import AXLE_TO_BUMPER_M, EGO_REAR_OVERHANG_M, EGO_WIDTH_M, PURSUIT_MIN_M
from asildrive.messages import DetectedObject, LaneRelation, ObjectClass, PerceptionState
from asildrive.numeric import finite_or

MIN_AHEAD_M = 1.0  # path points nearer the bumper than this are left out (the ego is there)
BODY_M = 10.0  # behind the bumper the corridor is the ego's own axis, this long (its body
# and more): a car beside the front corner is judged against the ego's sides, not against the
# line from the bumper to a path point that the ego, off its lane's centre, has yet to reach
JOIN_M = 6.0  # the corridor joins the planned path from the ego's own axis over this length
ARC_LENGTH_M = 60.0  # the arc without a path: this long, in steps of ARC_STEP_M
ARC_STEP_M = 2.0
STRAIGHT_TOLERANCE_M = 0.02  # a corridor no point of which lies further off the ego's axis
# (and that ends along it) is straight
_ARC_X = np.arange(0.0, ARC_LENGTH_M + ARC_STEP_M / 2, ARC_STEP_M)
_ARC_HALF_X2 = 0.5 * _ARC_X * _ARC_X
_BODY = np.array([[-BODY_M, 0.0]])
_ORIGIN = np.zeros((1, 2))
_UNIT = np.array([[0.0, 0.0], [1.0, 0.0]])

# typical (length, width) per class [m]: the perception message has no object size
TYPICAL_SIZE_M = {
    ObjectClass.VEHICLE: (4.6, 1.9),
    ObjectClass.CYCLIST: (1.8, 0.7),
    ObjectClass.PEDESTRIAN: (0.6, 0.6),
}
SMALL_SIZE_M = (0.6, 0.6)  # the typical size of an object of no listed class (a static one)

Points = Sequence[tuple[float, float]]


class Corridor:
    """A polyline from the bumper; :meth:`project` maps points onto it, :meth:`pose_at` back."""

    __slots__ = (
        "_a",
        "_d",
        "_heading",
        "_hi",
        "_len",
        "_lo",
        "_placed",
        "_start",
        "_u",
        "_z",
        "length_m",
    )

    def __init__(self, points: np.ndarray) -> None:
        """``points``: the polyline ahead from the bumper ``(0, 0)``; the ego's axis behind it
        (``BODY_M``) is put in front of them, and stations count from the bumper. Every point
        is kept (a chord of a turn's points is no corridor); repeated points are left out."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(pts) < 2:
            pts = _UNIT
        with np.errstate(over="ignore", invalid="ignore"):  # absurd inputs: inf / NaN kept
            self._build(np.concatenate((_BODY, pts)))

    def _build(self, pts: np.ndarray) -> None:
        d = pts[1:] - pts[:-1]
        length = np.hypot(d[:, 0], d[:, 1])
        keep = length > 1e-9
        a = pts[:-1]
        if not keep.all():
            a, d, length = a[keep], d[keep], length[keep]
            if not len(length):
                a, d, length = _BODY, _UNIT[1:], np.ones(1)
        self._a, self._len = a, length
        self._d = d / length[:, None]
        start = np.cumsum(length) - length - BODY_M
        self._start = start
        self._heading = np.arctan2(self._d[:, 1], self._d[:, 0])
        self._z = a[:, 0] + 1j * a[:, 1]  # the segments' starts and directions as complex
        self._u = self._d[:, 0] + 1j * self._d[:, 1]
        self._lo = np.zeros(len(length))
        self._hi = length.copy()
        self._lo[0], self._hi[-1] = -np.inf, np.inf  # the end segments extend their lines
        self.length_m = float(start[-1] + length[-1])  # ahead of the bumper
        self._placed: tuple = (None, None)

    @classmethod
    def of(cls, path: Points, curvature_1pm: float) -> Corridor:
        """The corridor of a path in the bumper frame (points behind or at the bumper left
        out), or the lane's arc when the path is empty or not finite."""
        pts = np.asarray(path, dtype=float).reshape(-1, 2)
        if len(pts) and np.isfinite(pts).all():
            ahead = pts[pts[:, 0] >= MIN_AHEAD_M]
            if len(ahead):
                return cls(_joined(ahead))
        return cls.arc(curvature_1pm)

    @classmethod
    def arc(cls, curvature_1pm: float) -> Corridor:
        """The lane's arc ahead (straight for an unknown curvature)."""
        k = curvature_1pm if math.isfinite(curvature_1pm) else 0.0
        with np.errstate(over="ignore", invalid="ignore"):  # an absurd curvature: inf kept
            return cls(np.column_stack((_ARC_X, k * _ARC_HALF_X2)))

    @property
    def straight(self) -> bool:
        """The ego's own axis all along (a straight road ahead, the ego on its line): no
        point further than ``STRAIGHT_TOLERANCE_M`` off it."""
        end_y = self._a[-1, 1] + self._d[-1, 1] * self._len[-1]
        return bool(np.abs(self._a[:, 1]).max() <= STRAIGHT_TOLERANCE_M) and bool(
            abs(end_y) <= STRAIGHT_TOLERANCE_M
        )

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
        dx, dy = self._d[:, 0], self._d[:, 1]
        t = rx * dx + ry * dy  # along each segment
        n = dx * ry - dy * rx  # left of each segment
        tc = np.minimum(np.maximum(t, self._lo), self._hi)
        gap = (t - tc) ** 2 + n * n
        best = np.argmin(gap, axis=1)
        rows = np.arange(len(px))
        # the foot on the nearest segment (a vertex when the point lies past a segment's end:
        # a point beyond the corner of a turn is that far from the corner, not on the line)
        station = self._start[best] + tc[rows, best]
        offset = np.where(n[rows, best] < 0.0, -1.0, 1.0) * np.sqrt(gap[rows, best])
        heading = self._heading[best]
        return station.reshape(shape), offset.reshape(shape), heading.reshape(shape)

    def placed(self, objects: Sequence[DetectedObject]) -> Placement:
        """Where each object's nearest point (its range along its bearing) and its centre (the
        range plus half its class's typical length) lie on the corridor: one projection per
        tick, however many ask (the last objects' answer is kept)."""
        if self._placed[0] is objects:
            return self._placed[1]
        xs, ys = [], []
        # (an infinite bearing is no direction: NaN, which the judges read at its worst)
        bearings = [
            math.radians(b) if math.isfinite(b) else math.nan
            for b in (o.bearing_deg for o in objects)
        ]
        for o, b in zip(objects, bearings, strict=True):
            xs.append(o.distance_m * math.cos(b))
            ys.append(o.distance_m * math.sin(b))
        for o, b in zip(objects, bearings, strict=True):
            r = o.distance_m + TYPICAL_SIZE_M.get(o.kind, SMALL_SIZE_M)[0] / 2.0
            xs.append(r * math.cos(b))
            ys.append(r * math.sin(b))
        n = len(objects)
        station, offset, heading = self.project(np.array(xs), np.array(ys))
        answer = Placement(
            (station[:n], offset[:n], heading[:n]), (station[n:], offset[n:], heading[n:])
        )
        self._placed = (objects, answer)
        return answer

    def pose_at(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The point (complex ``x + iy``) and the unit heading (complex) at each station (past
        the end: on the last segment's line; before the start: on the first one's)."""
        st = np.asarray(s, dtype=float)
        i = np.searchsorted(self._start, st, side="right") - 1
        i[i < 0] = 0
        return self._z[i] + (st - self._start[i]) * self._u[i], self._u[i]


@dataclasses.dataclass(frozen=True, slots=True)
class Placement:
    """Per object, the (station, offset, corridor heading) arrays of its nearest point and of
    its centre (:meth:`Corridor.placed`)."""

    nearest: tuple[np.ndarray, np.ndarray, np.ndarray]
    centre: tuple[np.ndarray, np.ndarray, np.ndarray]


def _joined(pts: np.ndarray) -> np.ndarray:
    """The path ahead (``pts``: its points past the bumper) as the car can drive it from where
    it is: it leaves the bumper along its own axis and joins the path over ``JOIN_M``. A point
    at arc length ``s`` moves by ``(1 - min(s / JOIN_M, 1))`` x (the ego's axis at ``s`` less
    the path's first tangent line at ``s``): nothing for a car on its path and pointing along
    it (a turn keeps its bend), the car's own line at first for one off its path or pointing
    away from it, which drives on where it points before its steering brings it back (what
    stands there is in its path)."""
    p1 = pts[0]
    with np.errstate(over="ignore", invalid="ignore"):  # absurd points: NaN, read at its worst
        step = np.hypot(*np.diff(pts, axis=0).T)
        along = math.hypot(p1[0], p1[1]) + np.concatenate(([0.0], np.cumsum(step)))
        chord = pts[1] - p1 if len(pts) > 1 else p1
        norm = math.hypot(chord[0], chord[1])
        tangent = chord / norm if norm > 1e-9 else np.array([1.0, 0.0])
        line = p1 + (along - along[0])[:, None] * tangent
        axis = np.column_stack((along, np.zeros(len(along))))
        keep = 1.0 - np.minimum(along / JOIN_M, 1.0)
        return np.concatenate((_ORIGIN, pts + keep[:, None] * (axis - line)))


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
STANDING_MPS = 0.3  # a walker slower than this stands: on a crosswalk its band is the kerb's
# (one waiting at the crosswalk's end beside the lane has not stepped into the path)
CROSSWALK_PASS_M = 5.5  # the crosswalk oracle's radius: 3 m + half a car's length (its centre)
EGO_HALF_LENGTH_M = 2.3  # the ego's centre this far behind the bumper (a car's)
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
    and the checked state of a tick share it, and so do the ticks of a car standing still."""
    path, k = state.path, state.lane.curvature_1pm
    last = _cache[0]
    if (last is path or last == path) and _cache[1] == k:  # (a NaN curvature builds it again)
        return _cache[2]
    corridor = Corridor.of(path, k)
    _cache[0], _cache[1], _cache[2] = path, k, corridor
    return corridor


def vru_in_path(state: PerceptionState) -> tuple[bool, ...]:
    """Per object: a pedestrian or cyclist in the path (False for the other classes). In the
    path: ahead of the ego's rear and within the band of the corridor (``CROSSWALK_BAND_M`` on
    a crosswalk, the kerb's for a walker standing on one; else the corridor's half width plus
    ``KERB_MARGIN_M``, or plus ``SIDEWALK_MARGIN_M`` where the map says sidewalk) once its
    motion towards the path over the time the ego needs to get past it (its rear; at most
    ``LOOKAHEAD_MAX_S``) is counted. A walker on the sidewalk beside the road is not in it,
    one crossing the road wherever the map calls its ground is; an unknown number puts it in
    the path (worst case)."""
    return _judged(state)[0]


def crosswalk_pass_m(state: PerceptionState) -> float:
    """How far the bumper may go before the ego passes within ``CROSSWALK_PASS_M`` of a
    pedestrian on a crosswalk, in the path or not (inf: none that near its path; 0: now)."""
    return _judged(state)[1]


def _judged(state: PerceptionState) -> tuple[tuple[bool, ...], float]:
    objects = state.objects
    key = (objects, state.path, state.lane.curvature_1pm, state.ego_speed_kmh)
    last = _vru_cache[0]
    if last is not None and all(a is b or a == b for a, b in zip(last, key, strict=True)):
        return _vru_cache[1]
    answer = _vru_in_path(state)
    _vru_cache[0], _vru_cache[1] = key, answer
    return answer


def _vru_in_path(state: PerceptionState) -> tuple[tuple[bool, ...], float]:
    objects = state.objects
    vru = [o.kind in _VRU and (o.lane in _PATH_LANES or o.on_crosswalk) for o in objects]
    room = math.inf
    if not any(vru):
        return tuple(vru), room
    stations, offsets, headings = corridor_of(state).placed(objects).nearest
    v = max(finite_or(state.ego_speed_kmh, 0.0) / 3.6, 2.0)
    out = []
    for i, o in enumerate(objects):
        if not vru[i]:
            out.append(False)
            continue
        s, y = float(stations[i]), float(offsets[i])
        if not (math.isfinite(s) and math.isfinite(y)):
            out.append(True)
            room = 0.0 if o.on_crosswalk else room
            continue
        toward = 0.0
        if o.heading_deg is not None and math.isfinite(o.heading_deg):
            lateral = o.speed_mps * math.sin(math.radians(o.heading_deg) - float(headings[i]))
            toward = max(-math.copysign(1.0, y) * lateral, 0.0) if math.isfinite(lateral) else 0.0
        # until the ego's rear has passed it: one walking into the car's flank is in its path
        lookahead = min((max(s, 0.0) + 2.0 * EGO_HALF_LENGTH_M) / v, LOOKAHEAD_MAX_S)
        standing = math.isfinite(o.speed_mps) and o.speed_mps < STANDING_MPS
        if o.on_crosswalk:
            band = PATH_HALF_WIDTH_M + SIDEWALK_MARGIN_M if standing else CROSSWALK_BAND_M
            room = min(room, _pass_room(s, y))
        else:
            sidewalk = o.lane is LaneRelation.SIDEWALK
            band = PATH_HALF_WIDTH_M + (SIDEWALK_MARGIN_M if sidewalk else KERB_MARGIN_M)
        out.append(s > -PATH_HALF_WIDTH_M and abs(y) - toward * lookahead <= band)
    return tuple(out), room


def _pass_room(station: float, offset: float) -> float:
    """How far the bumper may go before the ego's centre comes within ``CROSSWALK_PASS_M`` of
    a walker at ``station, offset`` (0: it is within; inf: the ego passes it farther off, or
    has passed it)."""
    if abs(offset) >= CROSSWALK_PASS_M:
        return math.inf
    reach = math.sqrt(CROSSWALK_PASS_M**2 - offset * offset)
    if station + reach < -EGO_HALF_LENGTH_M:
        return math.inf  # its centre is past it
    return max(station - reach + EGO_HALF_LENGTH_M, 0.0)


# --- the body's sweep past a road user beside it ------------------------------------------

SWEEP_M = 6.0  # [m] how far the body's sweep is followed: its rear passes a road user beside
# the front corner (a car's length and a metre)
SWEEP_STEP_M = 0.25
SWEEP_LOOKAHEAD_M = PURSUIT_MIN_M  # the lateral controller's pure-pursuit look-ahead at low speed
_HALF_WIDTH_M = EGO_WIDTH_M / 2.0


def body_sweep_clearance_m(state: PerceptionState, x: float, y: float) -> float:
    """The least distance between a point (bumper frame) and the ego's body while its rear axle
    follows the planned path for ``SWEEP_M`` by pure pursuit (as the lateral controller steers,
    without its curvature bound and error terms: the inner rear cuts a turn's corner at least
    as much as the car does), the body as it stands included; the lane's arc without a path.
    0 (the worst) for an unknown point, path or curvature, or a path it cannot follow. The
    body is a car's (``asildrive.defaults``), which the perception state does not carry."""
    pts = _pursuit_points(state)
    if pts is None or not (math.isfinite(x) and math.isfinite(y)):
        return 0.0
    ax, ay, th, least, first = -AXLE_TO_BUMPER_M, 0.0, 0.0, math.inf, 0
    for _ in range(int(SWEEP_M / SWEEP_STEP_M) + 1):
        c, s = math.cos(th), math.sin(th)
        along, lateral = (x - ax) * c + (y - ay) * s, -(x - ax) * s + (y - ay) * c
        gap_x = max(-EGO_REAR_OVERHANG_M - along, 0.0, along - AXLE_TO_BUMPER_M)
        least = min(least, math.hypot(gap_x, max(abs(lateral) - _HALF_WIDTH_M, 0.0)))
        rel = pts[first:] - (ax, ay)
        ahead = (np.hypot(rel[:, 0], rel[:, 1]) >= SWEEP_LOOKAHEAD_M) & (rel @ (c, s) > 0.0)
        if not ahead.any():
            return 0.0  # a path that turns back on itself: no pursuit point ahead
        first += int(np.argmax(ahead))  # the first path point a look-ahead away
        tx, ty = pts[first] - (ax, ay)
        th += 2.0 * math.sin(math.atan2(ty, tx) - th) / SWEEP_LOOKAHEAD_M * SWEEP_STEP_M
        ax, ay = ax + SWEEP_STEP_M * math.cos(th), ay + SWEEP_STEP_M * math.sin(th)
    return least


def _pursuit_points(state: PerceptionState) -> np.ndarray | None:
    """The planned path as the controller pursues it (its points behind the bumper too: a car
    in a turn stands with its rear axle on it), the lane's arc without one, extended along its
    last segment well past where the sweep reaches; None for a path with an unknown point or,
    without a path, an unknown curvature."""
    pts = np.asarray(state.path, dtype=float).reshape(-1, 2)
    if len(pts) and not np.isfinite(pts).all():
        return None
    if len(pts) < 2:
        k = state.lane.curvature_1pm
        if not math.isfinite(k):
            return None
        pts = np.column_stack((_ARC_X, k * _ARC_HALF_X2))
    d = pts[-1] - pts[-2]
    n = math.hypot(d[0], d[1])
    unit = d / n if n > 1e-9 else np.array([1.0, 0.0])
    return np.vstack((pts, pts[-1] + 100.0 * unit))
