"""The static scene the camera sees, built once per map (a :class:`MapView`).

Ground layers (grass, sidewalks, asphalt, lane markings, zebra crossings, stop lines) are
rasterised into a north-up RGB texture of the map with a mip pyramid, so that a frame samples
the ground with a few ``cv2.warpPerspective`` calls. Buildings become vertical wall segments
(extruded footprints) and traffic lights become 3D heads beside the stop lines, keyed by the
map's signal-head key, the id of the :class:`asildrive.world.base.SignalState` they show.

Marking layout (metres): lane edge lines 0.15 wide, solid, centred on the outer lane boundary;
the centre line between the two directions 0.15 wide, dashed 3 on / 3 off; stop lines
``STOP_LINE_M`` deep across the lane, ending at the lane end, at traffic-light and stop
junctions; zebra bars 0.5 wide every 1.0 along the crossing, 90 % of its width long.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import zlib
from collections.abc import Sequence

import cv2
import numpy as np

from asildrive.world.mapview import LaneKind, MapView

Point = tuple[float, float]

TEXTURE_M_PER_PX = 0.05  # finest ground texel
MAX_TEXTURE_PX = 8192  # per side; larger maps get coarser texels
MARGIN_M = 12.0  # around the network's boundary; beyond it the ground is grass
MIP_LEVELS = 5  # 0.05 .. 0.8 m texels

GRASS = (84, 110, 66)  # RGB
ASPHALT = (80, 80, 83)
SIDEWALK = (150, 147, 140)
MARKING = (226, 226, 220)
FOOTPRINT = (125, 118, 110)
PARKING = (70, 70, 74)

LINE_M = 0.15  # lane line width
DASH_M, GAP_M = 3.0, 3.0  # centre line
STOP_LINE_M = 0.5  # depth of a stop line
ZEBRA_BAR_M, ZEBRA_PERIOD_M, ZEBRA_FILL = 0.5, 1.0, 0.9

LIGHT_POLE_M = 3.4  # traffic-light pole height; the head hangs from its top
LIGHT_HEAD_M = (0.3, 0.36, 1.0)  # depth, width, height of a head
LIGHT_SIDE_M = 1.0  # head beside the lane's outer boundary


@dataclasses.dataclass(frozen=True)
class Walls:
    """Vertical building walls: segments ``p -> q`` (map frame), one height and colour each."""

    p: np.ndarray  # (N, 2)
    q: np.ndarray  # (N, 2)
    height_m: np.ndarray  # (N,)
    color: np.ndarray  # (N, 3) float32 RGB 0-255
    along_m: np.ndarray  # (N,) arc length of ``p`` around its building (window pattern)
    building: np.ndarray  # (N,) int index of the building

    @property
    def normal(self) -> np.ndarray:
        """Unit outward normals (N, 2) for counter-clockwise footprints."""
        d = self.q - self.p
        n = np.column_stack((d[:, 1], -d[:, 0]))
        return n / np.maximum(np.hypot(n[:, 0], n[:, 1]), 1e-9)[:, None]


@dataclasses.dataclass(frozen=True)
class LightHead:
    """A vehicle traffic-light head beside the stop line of one incoming lane."""

    key: str  # the (opaque) id of the SignalState whose state it shows
    x: float
    y: float
    yaw: float  # direction the lamps face (towards the approaching traffic)


@dataclasses.dataclass(frozen=True)
class StopLine:
    lane_id: str
    start: Point  # on the lane's inner (centre-line) side
    end: Point  # on its outer side
    heading: float  # driving direction at the line


@dataclasses.dataclass(frozen=True)
class GroundTexture:
    """North-up RGB texture pyramid of the ground (texels of ``m_per_px * 2**k`` at level k)."""

    levels: tuple[np.ndarray, ...]
    origin: Point  # map (x, y) of the centre of texel (0, 0), the top-left one
    m_per_px: float

    def map_to_texel(self, level: int = 0) -> np.ndarray:
        """3 x 3 affine: map (x, y, 1) -> texel (col, row, 1) of ``level``, in the coordinates the
        texture was drawn with (cv2: integer coordinates at texel centres, the origin at the
        centre of texel 0); ``cv2.pyrDown`` puts level-k texel i at level-0 texel 2^k i."""
        s = 1.0 / self.m_per_px
        x0, y_top = self.origin
        base = np.array([[s, 0.0, -x0 * s], [0.0, -s, y_top * s], [0.0, 0.0, 1.0]])
        return np.diag([0.5**level, 0.5**level, 1.0]) @ base


@dataclasses.dataclass(frozen=True)
class StaticScene:
    ground: GroundTexture
    walls: Walls
    lights: tuple[LightHead, ...]
    stop_lines: tuple[StopLine, ...]

    @classmethod
    def from_map(cls, view: MapView) -> StaticScene:
        """The scene of ``view`` (cached: one per map)."""
        return _scene(view)


@functools.cache
def _scene(view: MapView) -> StaticScene:
    stops = _stop_lines(view)
    return StaticScene(
        _ground(view, stops),
        _walls(view.buildings.polygons),
        tuple(_head(view, h.lane_id, h.key) for h in view.signal_heads),
        stops,
    )


# --- ground texture ---------------------------------------------------------------------------


class _Canvas:
    """A texture being drawn: map metres -> sub-pixel (shift 2) cv2 coordinates."""

    def __init__(self, boundary: tuple[float, float, float, float]) -> None:
        xmin, ymin, xmax, ymax = boundary
        span = max(xmax - xmin, ymax - ymin) + 2 * MARGIN_M
        self.res = max(TEXTURE_M_PER_PX, span / MAX_TEXTURE_PX)
        self.origin = (xmin - MARGIN_M, ymax + MARGIN_M)
        w = math.ceil((xmax - xmin + 2 * MARGIN_M) / self.res)
        h = math.ceil((ymax - ymin + 2 * MARGIN_M) / self.res)
        w, h = _round_up(w, 2 ** (MIP_LEVELS - 1)), _round_up(h, 2 ** (MIP_LEVELS - 1))
        self.img = np.empty((h, w, 3), dtype=np.uint8)
        self.img[:] = GRASS

    def px(self, pts: Sequence[Point]) -> np.ndarray:
        a = np.asarray(pts, dtype=float)
        col = (a[:, 0] - self.origin[0]) / self.res
        row = (self.origin[1] - a[:, 1]) / self.res
        return np.round(np.column_stack((col, row)) * 4.0).astype(np.int32)

    def fill(self, pts: Sequence[Point], color: tuple[int, int, int]) -> None:
        if len(pts) >= 3:
            cv2.fillPoly(self.img, [self.px(pts)], color, cv2.LINE_AA, shift=2)

    def line(self, pts: Sequence[Point], color: tuple[int, int, int], width_m: float) -> None:
        if len(pts) >= 2:
            thick = max(round(width_m / self.res), 1)
            cv2.polylines(self.img, [self.px(pts)], False, color, thick, cv2.LINE_AA, shift=2)

    def strip(self, pts: Sequence[Point], color: tuple[int, int, int], width_m: float) -> None:
        """A polyline of ``width_m`` with square ends, as one polygon."""
        if len(pts) >= 2:
            left = offset_polyline(pts, width_m / 2.0)
            right = offset_polyline(pts, -width_m / 2.0)
            self.fill(left + right[::-1], color)


def _round_up(n: int, k: int) -> int:
    return (n + k - 1) // k * k


def offset_polyline(shape: Sequence[Point], distance: float) -> list[Point]:
    """``shape`` shifted ``distance`` to its left (mitred at the vertices)."""
    pts = np.asarray(shape, dtype=float)
    d = np.diff(pts, axis=0)
    d /= np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-9)[:, None]
    seg_n = np.column_stack((-d[:, 1], d[:, 0]))
    n = np.vstack((seg_n[:1], seg_n[:-1] + seg_n[1:], seg_n[-1:]))
    n /= np.maximum(np.hypot(n[:, 0], n[:, 1]), 1e-9)[:, None]
    cos_half = np.ones(len(pts))
    cos_half[1:-1] = np.einsum("ij,ij->i", n[1:-1], seg_n[1:])
    n /= np.maximum(cos_half, 0.5)[:, None]
    return [(float(x), float(y)) for x, y in pts + distance * n]


def sub_polyline(shape: Sequence[Point], start_m: float, end_m: float) -> list[Point]:
    """The piece of ``shape`` between arc lengths ``start_m`` and ``end_m``."""
    pts = np.asarray(shape, dtype=float)
    s = np.concatenate(([0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))))
    a, b = max(start_m, 0.0), min(end_m, float(s[-1]))
    keep = [a, *(float(v) for v in s if a < v < b), b]
    return [(float(np.interp(v, s, pts[:, 0])), float(np.interp(v, s, pts[:, 1]))) for v in keep]


def polyline_length(shape: Sequence[Point]) -> float:
    return float(np.hypot(*np.diff(np.asarray(shape, dtype=float), axis=0).T).sum())


def dashes(shape: Sequence[Point], on_m: float, off_m: float) -> list[list[Point]]:
    """Pieces of ``shape``: ``on_m`` drawn, ``off_m`` skipped, from its start."""
    total = polyline_length(shape)
    starts = np.arange(0.0, total, on_m + off_m)
    return [sub_polyline(shape, a, a + on_m) for a in starts]


def _ground(net: MapView, stops: tuple[StopLine, ...]) -> GroundTexture:
    canvas = _Canvas(net.boundary)
    _draw_surfaces(canvas, net)
    _draw_markings(canvas, net, stops)
    for poly in net.buildings.polygons:
        canvas.fill(list(poly), FOOTPRINT)
    _add_grain(canvas.img)
    levels = [canvas.img]
    for _ in range(MIP_LEVELS - 1):
        levels.append(cv2.pyrDown(levels[-1]))
    return GroundTexture(tuple(levels), canvas.origin, canvas.res)


def _draw_surfaces(c: _Canvas, net: MapView) -> None:
    for junction in net.junctions:
        c.fill(list(junction.outline), ASPHALT)
    for lane in net.walk_lanes():
        shape = list(lane.shape)
        if lane.kind is LaneKind.WALKING_AREA:
            c.fill(shape, SIDEWALK)
        else:
            c.strip(shape, SIDEWALK, lane.width_m)
    for lane in net.road_lanes():
        shape = list(lane.shape)
        c.strip(shape, ASPHALT, lane.width_m + 0.02)
        if lane.kind is LaneKind.JUNCTION:
            c.line(shape, ASPHALT, lane.width_m)  # round joins inside junctions
    for spot in net.parking:
        lane = net.lane(spot.lane_id)
        kerb = offset_polyline(list(lane.shape), -(lane.width_m / 2.0 + 1.1))
        c.strip(sub_polyline(kerb, spot.start_m, spot.end_m), PARKING, 2.2)


def _draw_markings(c: _Canvas, net: MapView, stops: tuple[StopLine, ...]) -> None:
    for road in net.roads:
        lane = net.lane(road.lane_id)
        shape, width = list(lane.shape), lane.width_m
        c.strip(offset_polyline(shape, -width / 2.0), MARKING, LINE_M)
        opposite = road.opposite
        if opposite is not None and road.id < opposite:
            for piece in dashes(offset_polyline(shape, width / 2.0), DASH_M, GAP_M):
                c.strip(piece, MARKING, LINE_M)
    for line in stops:
        back = (-math.cos(line.heading) * STOP_LINE_M, -math.sin(line.heading) * STOP_LINE_M)
        (ax, ay), (bx, by) = line.start, line.end
        c.fill(
            [(ax, ay), (bx, by), (bx + back[0], by + back[1]), (ax + back[0], ay + back[1])],
            MARKING,
        )
    for crossing in net.crossings:
        for bar in zebra_bars(crossing.shape, crossing.width_m):
            c.fill(bar, MARKING)


def zebra_bars(shape: Sequence[Point], width_m: float) -> list[list[Point]]:
    """Zebra bars of a crossing with centre line ``shape`` (its first and last point)."""
    (x1, y1), (x2, y2) = shape[0][:2], shape[-1][:2]
    length = math.hypot(x2 - x1, y2 - y1)
    if length < ZEBRA_BAR_M:
        return []
    ux, uy = (x2 - x1) / length, (y2 - y1) / length
    nx, ny = -uy * width_m * ZEBRA_FILL / 2.0, ux * width_m * ZEBRA_FILL / 2.0
    n_bars = int((length - ZEBRA_BAR_M) / ZEBRA_PERIOD_M) + 1
    start = (length - (n_bars - 1) * ZEBRA_PERIOD_M - ZEBRA_BAR_M) / 2.0
    bars = []
    for k in range(n_bars):
        a = start + k * ZEBRA_PERIOD_M
        ax, ay = x1 + ux * a, y1 + uy * a
        bx, by = ax + ux * ZEBRA_BAR_M, ay + uy * ZEBRA_BAR_M
        bars.append(
            [(ax + nx, ay + ny), (bx + nx, by + ny), (bx - nx, by - ny), (ax - nx, ay - ny)]
        )
    return bars


def _add_grain(img: np.ndarray) -> None:
    """Asphalt grain and large low-contrast patches (deterministic), in place."""
    rng = np.random.default_rng(7)
    h, w = img.shape[:2]
    fine = rng.integers(-5, 6, size=(h, w), dtype=np.int16)
    coarse = rng.normal(0.0, 1.0, size=(h // 64 + 2, w // 64 + 2)).astype(np.float32)
    coarse = cv2.resize(
        cv2.GaussianBlur(coarse, (0, 0), 1.0), (w, h), interpolation=cv2.INTER_LINEAR
    )
    delta = fine + np.clip(coarse * 6.0, -9, 9).astype(np.int16)
    for ch in range(3):
        img[:, :, ch] = np.clip(img[:, :, ch].astype(np.int16) + delta, 0, 255).astype(np.uint8)


# --- stop lines and traffic lights ------------------------------------------------------------


def _stop_lines(net: MapView) -> tuple[StopLine, ...]:
    """Stop lines at the end of the driving lanes of traffic-light and stop approaches."""
    found = []
    for road in net.roads:
        if not road.stop_line:
            continue
        lane = net.lane(road.lane_id)
        shape, width = lane.shape, lane.width_m
        (x1, y1), (x2, y2) = shape[-2], shape[-1]
        h = math.atan2(y2 - y1, x2 - x1)
        nx, ny = -math.sin(h) * width / 2.0, math.cos(h) * width / 2.0
        found.append(StopLine(lane.id, (x2 + nx, y2 + ny), (x2 - nx, y2 - ny), h))
    return tuple(sorted(found, key=lambda s: s.lane_id))


def _head(net: MapView, lane_id: str, key: str) -> LightHead:
    lane = net.lane(lane_id)
    shape, width = lane.shape, lane.width_m
    (x1, y1), (x2, y2) = shape[-2], shape[-1]
    h = math.atan2(y2 - y1, x2 - x1)
    side = width / 2.0 + LIGHT_SIDE_M
    x = x2 + math.sin(h) * side - math.cos(h) * 0.3
    y = y2 - math.cos(h) * side - math.sin(h) * 0.3
    return LightHead(key, x, y, h + math.pi)


# --- buildings --------------------------------------------------------------------------------


def _walls(polygons: Sequence[Sequence[Point]]) -> Walls:
    p, q, height, color, along, building = [], [], [], [], [], []
    for k, poly in enumerate(polygons):
        pts = [tuple(v) for v in poly]
        if pts[0] == pts[-1]:
            pts = pts[:-1]
        if _signed_area(pts) < 0:
            pts = pts[::-1]
        seed = zlib.crc32(repr(pts[:3]).encode())
        h = 9.0 + (seed % 9)
        base = np.array([178, 160, 140], dtype=np.float32) * (
            0.85 + 0.3 * ((seed >> 8) % 100) / 100
        )
        s = 0.0
        for a, b in zip(pts, pts[1:] + pts[:1], strict=True):
            p.append(a), q.append(b), height.append(h), color.append(base)
            along.append(s), building.append(k)
            s += math.hypot(b[0] - a[0], b[1] - a[1])
    if not p:
        z2, z = np.zeros((0, 2)), np.zeros(0)
        return Walls(z2, z2, z, np.zeros((0, 3), np.float32), z, np.zeros(0, int))
    return Walls(
        np.asarray(p, float),
        np.asarray(q, float),
        np.asarray(height, float),
        np.clip(np.asarray(color, np.float32), 0, 255),
        np.asarray(along, float),
        np.asarray(building, int),
    )


def _signed_area(pts: Sequence[Point]) -> float:
    return 0.5 * sum(
        a[0] * b[1] - b[0] * a[1] for a, b in zip(pts, list(pts[1:]) + list(pts[:1]), strict=True)
    )
