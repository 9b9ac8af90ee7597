"""Plane geometry the world needs every tick: paths, projections, boxes and line of sight."""

from __future__ import annotations

import bisect
import dataclasses
import functools
import itertools
import math
from collections.abc import Sequence

import numpy as np

Point = tuple[float, float]


@dataclasses.dataclass(frozen=True)
class Path:
    """A polyline resampled at ``spacing_m``, with arc length, heading and curvature per point."""

    xy: np.ndarray  # (N, 2)
    s: np.ndarray  # (N,) arc length [m]
    heading: np.ndarray  # (N,) [rad], counter-clockwise from east
    curvature: np.ndarray  # (N,) [1/m], > 0 left

    @classmethod
    def from_points(cls, points: Sequence[Point], spacing_m: float = 1.0) -> Path:
        pts = _dedupe(np.asarray(points, dtype=float))
        seg = np.hypot(*np.diff(pts, axis=0).T)
        s_in = np.concatenate(([0.0], np.cumsum(seg)))
        n = max(int(s_in[-1] / spacing_m) + 1, 2)
        s = np.linspace(0.0, s_in[-1], n)
        xy = np.column_stack((np.interp(s, s_in, pts[:, 0]), np.interp(s, s_in, pts[:, 1])))
        d = np.gradient(xy, s, axis=0) if n > 2 else np.diff(xy, axis=0).repeat(2, axis=0)
        heading = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
        curvature = _smooth(np.gradient(heading, s), 5) if n > 2 else np.zeros(n)
        return cls(xy, s, heading, curvature)

    @property
    def length(self) -> float:
        return float(self.s[-1])

    @functools.cached_property
    def points(self) -> list[Point]:
        """The points as Python floats (the per-tick code reads them one at a time)."""
        return [(float(x), float(y)) for x, y in self.xy]

    @functools.cached_property
    def s_list(self) -> list[float]:
        return self.s.tolist()

    @functools.cached_property
    def heading_list(self) -> list[float]:
        return self.heading.tolist()

    @functools.cached_property
    def curvature_list(self) -> list[float]:
        return self.curvature.tolist()

    def mean_curvature(self, i: int, j: int) -> float:
        """Mean curvature over points ``i..j`` (inclusive), summed in order."""
        total = 0.0
        for k in self.curvature_list[i : j + 1]:
            total += k
        return total / (j + 1 - i)

    def project(self, x: float, y: float, hint: int = 0, window: int = 60) -> tuple[int, float]:
        """Index of the nearest point near ``hint`` and the signed lateral offset (> 0 left)."""
        lo, hi = max(hint - window, 0), min(hint + window, len(self.s))
        pts = self.points
        if hi - lo > 256:  # a whole-path search (a new route): vectorised
            d = self.xy[lo:hi] - (x, y)
            i = lo + int(np.argmin(np.einsum("ij,ij->i", d, d)))
        else:  # the tracking window, every tick: in the tick loop a plain scan is faster
            i, best = lo, math.inf
            for k in range(lo, hi):
                px, py = pts[k]
                dx, dy = px - x, py - y
                d2 = dx * dx + dy * dy
                if d2 < best:
                    i, best = k, d2
        px, py = pts[i]
        h = self.heading_list[i]
        return i, -math.sin(h) * (x - px) + math.cos(h) * (y - py)

    def ahead(self, index: int, distance_m: float, step: int = 2) -> list[Point]:
        """Points of the path from ``index`` over the next ``distance_m``."""
        end = bisect.bisect_left(self.s_list, self.s_list[index] + distance_m)
        return self.points[index : end + 1 : step]


def _dedupe(pts: np.ndarray) -> np.ndarray:
    keep = np.concatenate(([True], np.hypot(*np.diff(pts, axis=0).T) > 1e-6))
    pts = pts[keep]
    return pts if len(pts) >= 2 else np.vstack((pts, pts + np.array([1e-3, 0.0])))


def _smooth(values: np.ndarray, width: int) -> np.ndarray:
    kernel = np.ones(width) / width
    padded = np.pad(values, width // 2, mode="edge")
    return np.convolve(padded, kernel, mode="valid")[: len(values)]


def wrap_angle(angle: float) -> float:
    """``angle`` in [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def wrap_degrees(angle: float) -> float:
    """``angle`` [deg] in [-180, 180)."""
    return (angle + 180.0) % 360.0 - 180.0


def point_along(shape: Sequence[Point], along: float) -> tuple[float, float, float]:
    """(x, y, heading) ``along`` metres along a polyline (its end beyond its length)."""
    for (x1, y1), (x2, y2) in itertools.pairwise(shape):
        seg = math.hypot(x2 - x1, y2 - y1)
        if along <= seg or (x2, y2) == tuple(shape[-1]):
            t = min(along / seg, 1.0) if seg > 0 else 0.0
            return x1 + t * (x2 - x1), y1 + t * (y2 - y1), math.atan2(y2 - y1, x2 - x1)
        along -= seg
    x, y = shape[-1]
    return x, y, 0.0


def point_from_end(shape: Sequence[Point], back_m: float) -> tuple[float, float, float]:
    """(x, y, heading) ``back_m`` metres before the end of a polyline."""
    total = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in itertools.pairwise(shape))
    return point_along(shape, max(total - back_m, 0.0))


def box_corners(x: float, y: float, yaw: float, length: float, width: float) -> list[Point]:
    """Corners of an oriented rectangle centred at (x, y)."""
    c, s = math.cos(yaw), math.sin(yaw)
    hl, hw = length / 2.0, width / 2.0
    return [
        (x + c * dx - s * dy, y + s * dx + c * dy)
        for dx, dy in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))
    ]


def _axes(poly: Sequence[Point]) -> list[Point]:
    n = len(poly)
    return [
        (-(poly[(i + 1) % n][1] - poly[i][1]), poly[(i + 1) % n][0] - poly[i][0]) for i in range(n)
    ]


def convex_overlap(a: Sequence[Point], b: Sequence[Point]) -> bool:
    """Separating-axis test for two convex polygons."""
    for ax, ay in _axes(a) + _axes(b):
        pa = [ax * x + ay * y for x, y in a]
        pb = [ax * x + ay * y for x, y in b]
        if max(pa) < min(pb) or max(pb) < min(pa):
            return False
    return True


def _segments_cross(p: Point, q: Point, a: Point, b: Point) -> bool:
    def orient(u: Point, v: Point, w: Point) -> float:
        return (v[0] - u[0]) * (w[1] - u[1]) - (v[1] - u[1]) * (w[0] - u[0])

    d1, d2 = orient(a, b, p), orient(a, b, q)
    d3, d4 = orient(p, q, a), orient(p, q, b)
    return d1 * d2 < 0.0 and d3 * d4 < 0.0


def segment_hits_polygon(p: Point, q: Point, poly: Sequence[Point]) -> bool:
    """Whether segment p-q crosses an edge of ``poly`` (line of sight blocked)."""
    n = len(poly)
    return any(_segments_cross(p, q, poly[i], poly[(i + 1) % n]) for i in range(n))


def point_in_polygon(x: float, y: float, poly: Sequence[Point]) -> bool:
    inside = False
    n = len(poly)
    for i in range(n):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % n]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


GRID_M = 0.5  # [m] resolution of the occlusion raster
SIGHT_STEP_M = 2.0  # [m] sample spacing along a sight line (buildings are >= 10 m deep)
CLEARANCE_CAP = 40  # [cells] the clearance raster counts up to this (20 m)


@dataclasses.dataclass(frozen=True)
class Obstacles:
    """Static occluders (building footprints), rasterised once for fast line-of-sight tests.

    A sight line is blocked when any sample along it (every ``SIGHT_STEP_M``) falls in a building
    cell; :meth:`sight_clear` marches the samples, skipping those the clearance raster proves
    empty.
    """

    polygons: tuple[tuple[Point, ...], ...]
    origin: tuple[float, float]
    grid: np.ndarray  # (H, W) bool, True inside a building

    @classmethod
    def of(cls, polygons: Sequence[Sequence[Point]]) -> Obstacles:
        polys = tuple(tuple((float(x), float(y)) for x, y in p) for p in polygons)
        if not polys:
            return cls((), (0.0, 0.0), np.zeros((1, 1), dtype=bool))
        xs = [x for p in polys for x, _ in p]
        ys = [y for p in polys for _, y in p]
        origin = (min(xs) - 1.0, min(ys) - 1.0)
        w = int((max(xs) - origin[0]) / GRID_M) + 2
        h = int((max(ys) - origin[1]) / GRID_M) + 2
        grid = np.zeros((h, w), dtype=bool)
        cx = origin[0] + (np.arange(w) + 0.5) * GRID_M
        cy = origin[1] + (np.arange(h) + 0.5) * GRID_M
        gx, gy = np.meshgrid(cx, cy)
        for poly in polys:
            grid |= _inside(gx, gy, np.asarray(poly))
        return cls(polys, origin, grid)

    def visible(self, eye: Point, targets: np.ndarray) -> np.ndarray:
        """Bool per target (N, 2): True when no building lies on the sight line."""
        points = [(float(x), float(y)) for x, y in np.asarray(targets, dtype=float).reshape(-1, 2)]
        return np.array(self.sight_clear(eye, points), dtype=bool)

    def sight_clear(self, eye: Point, targets: Sequence[Point]) -> list[bool]:
        """Per target: no building cell on the sight line from ``eye``.

        The line is sampled at ``steps`` evenly spaced points (every ``SIGHT_STEP_M`` or closer
        over the longest line of the call). Samples whose cell lies farther from every building
        than the march to them are skipped, using the raster's Chebyshev clearance, so open
        street costs a few lookups; the answer is the same as testing every sample."""
        if not self.polygons or not targets:
            return [True] * len(targets)
        ox, oy = self.origin
        sx, sy = (eye[0] - ox) / GRID_M, (eye[1] - oy) / GRID_M  # in cells
        deltas = [((x - ox) / GRID_M - sx, (y - oy) / GRID_M - sy) for x, y in targets]
        longest = max(dx * dx + dy * dy for dx, dy in deltas)
        steps = int(math.sqrt(longest) * GRID_M / SIGHT_STEP_M) + 2
        fractions = _fraction_list(steps)
        return [self._clear(sx, sy, dx, dy, fractions) for dx, dy in deltas]

    def _clear(self, sx: float, sy: float, dx: float, dy: float, fractions: list[float]) -> bool:
        h, w = self.grid.shape
        clearance = self._clearance
        steps = len(fractions)
        spacing = math.hypot(dx, dy) / (steps - 1)  # cells between samples
        per_cell = 1.0 / spacing if spacing > 0.0 else 0.0
        k = 0
        while k < steps:
            f = fractions[k]
            ix, iy = int(sx + dx * f), int(sy + dy * f)
            if 0 <= ix < w and 0 <= iy < h:
                c = clearance[iy * w + ix]
                if c == 0:
                    return False
                # a sample L cells on lands within floor(L) + 1 cells per axis: clear if < c
                jump = int((c - 1.5) * per_cell) + 1 if per_cell else steps
                k += jump if jump > 1 else 1
            else:
                k += 1  # outside the raster (its border is empty): clear
        return True

    @functools.cached_property
    def _clearance(self) -> list[int]:
        """Per cell (row-major), the Chebyshev distance in cells to the nearest building cell,
        capped at ``CLEARANCE_CAP`` (0 inside a building)."""
        reached = self.grid.copy()
        distance = np.where(reached, 0, CLEARANCE_CAP).astype(np.int32)
        for r in range(1, CLEARANCE_CAP):
            grown = reached.copy()
            grown[1:, :] |= reached[:-1, :]
            grown[:-1, :] |= reached[1:, :]
            wide = grown.copy()
            wide[:, 1:] |= grown[:, :-1]
            wide[:, :-1] |= grown[:, 1:]
            distance[wide & ~reached] = r
            reached = wide
        return distance.ravel().tolist()

    def occupied(self, points: np.ndarray) -> np.ndarray:
        """Bool per point (N, 2): inside a building."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        return np.array([self.contains(float(x), float(y)) for x, y in pts], dtype=bool)

    def contains(self, x: float, y: float) -> bool:
        """Whether the point lies inside a building (one point of :meth:`occupied`)."""
        if not self.polygons:
            return False
        ix, iy = int((x - self.origin[0]) / GRID_M), int((y - self.origin[1]) / GRID_M)
        h, w = self.grid.shape
        return 0 <= ix < w and 0 <= iy < h and bool(self._cells[iy * w + ix])

    @functools.cached_property
    def _cells(self) -> bytes:
        return self.grid.astype(np.uint8).tobytes()

    def blocks(self, p: Point, q: Point) -> bool:
        """Whether a building blocks the line of sight from p to q."""
        return not bool(self.visible(p, np.asarray([q], dtype=float))[0])


@functools.cache
def _fraction_list(steps: int) -> list[float]:
    return np.linspace(0.0, 1.0, steps).tolist()


def _inside(gx: np.ndarray, gy: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd point-in-polygon over a grid of points."""
    inside = np.zeros(gx.shape, dtype=bool)
    x1, y1 = poly[:, 0], poly[:, 1]
    x2, y2 = np.roll(x1, -1), np.roll(y1, -1)
    for a, b, c, e in zip(x1, y1, x2, y2, strict=True):
        if b == e:
            continue
        crosses = ((b > gy) != (e > gy)) & (gx < a + (gy - b) * (c - a) / (e - b))
        inside ^= crosses
    return inside
