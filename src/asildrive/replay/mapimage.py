"""The static map layer of a replay, drawn once per map (a :class:`MapView`) with OpenCV and cached.

Roads (driving and junction lanes), sidewalks, crosswalks (zebra stripes), lane centre markings,
stop lines at junction entries, buildings and kerbside parking, rasterised north-up at a fixed
scale. Frames crop it around the ego and draw the moving parts on top.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import cv2
import numpy as np

from asildrive.world.mapview import LaneKind, MapView

PX_PER_M = 10.0  # 800 px show 80 m
MARGIN_M = 60.0  # around the network, so a crop near the edge stays inside the image

GRASS = (96, 122, 104)  # BGR
ROAD = (70, 70, 70)
SIDEWALK = (165, 165, 160)
MARKING = (235, 235, 235)
BUILDING = (120, 150, 182)
PARKING = (95, 95, 95)


@dataclasses.dataclass(frozen=True)
class MapImage:
    image: np.ndarray  # (H, W, 3) uint8 BGR
    origin: tuple[float, float]  # world (x, y) of pixel column 0 / row H
    scale: float  # px per m

    def to_px(self, points: np.ndarray) -> np.ndarray:
        """World (N, 2) -> pixel (N, 2) float; y grows downwards in the image."""
        px = (points[:, 0] - self.origin[0]) * self.scale
        py = self.image.shape[0] - (points[:, 1] - self.origin[1]) * self.scale
        return np.column_stack((px, py))


def _poly(m: MapImage, shape: list[tuple[float, float]]) -> np.ndarray:
    return np.round(m.to_px(np.asarray(shape, dtype=float)) * 4).astype(np.int32)  # 2 bits sub-px


def _line(img: np.ndarray, pts: np.ndarray, color: tuple, width_px: float) -> None:
    cv2.polylines(img, [pts], False, color, max(round(width_px), 1), cv2.LINE_AA, shift=2)


def _offset(shape: list[tuple[float, float]], distance: float) -> list[tuple[float, float]]:
    """The polyline shifted ``distance`` to its left."""
    pts = np.asarray(shape, dtype=float)
    d = np.gradient(pts, axis=0) if len(pts) > 2 else np.diff(pts, axis=0).repeat(2, axis=0)
    n = np.column_stack((-d[:, 1], d[:, 0]))
    n /= np.maximum(np.hypot(n[:, 0], n[:, 1]), 1e-9)[:, None]
    return [tuple(p) for p in pts + distance * n]


def _dashed(
    img: np.ndarray,
    m: MapImage,
    shape: list,
    color: tuple,
    width_m: float,
    dash_m: float,
    gap_m: float,
) -> None:
    pts = np.asarray(shape, dtype=float)
    seg = np.hypot(*np.diff(pts, axis=0).T)
    s = np.concatenate(([0.0], np.cumsum(seg)))
    t = 0.0
    while t < s[-1]:
        a, b = t, min(t + dash_m, s[-1])
        piece = np.column_stack((np.interp([a, b], s, pts[:, 0]), np.interp([a, b], s, pts[:, 1])))
        _line(img, _poly(m, piece.tolist()), color, width_m * m.scale)
        t += dash_m + gap_m


def _draw_lanes(img: np.ndarray, m: MapImage, net: MapView) -> None:
    for lane in net.walk_lanes():  # sidewalks and walking areas under the road
        if lane.kind is LaneKind.WALKING_AREA:
            cv2.fillPoly(img, [_poly(m, list(lane.shape))], SIDEWALK, cv2.LINE_AA, shift=2)
        else:
            _line(img, _poly(m, list(lane.shape)), SIDEWALK, lane.width_m * m.scale)
    for lane in net.road_lanes():
        _line(img, _poly(m, list(lane.shape)), ROAD, (lane.width_m + 0.2) * m.scale)


def _draw_markings(img: np.ndarray, m: MapImage, net: MapView) -> None:
    for road in net.roads:
        lane = net.lane(road.lane_id)
        shape = list(lane.shape)
        if road.opposite:
            _dashed(img, m, _offset(shape, lane.width_m / 2.0), MARKING, 0.15, 3.0, 3.0)
        if road.real_junction:
            _stop_line(img, m, shape, lane.width_m)


def _stop_line(img: np.ndarray, m: MapImage, shape: list, width: float) -> None:
    (x1, y1), (x2, y2) = shape[-2], shape[-1]
    h = math.atan2(y2 - y1, x2 - x1)
    nx, ny = -math.sin(h) * width / 2.0, math.cos(h) * width / 2.0
    _line(img, _poly(m, [(x2 - nx, y2 - ny), (x2 + nx, y2 + ny)]), MARKING, 0.4 * m.scale)


def _draw_crossings(img: np.ndarray, m: MapImage, net: MapView) -> None:
    """Zebra stripes: 0.5 m bars across the walking direction, 0.5 m apart."""
    for c in net.crossings:
        (x1, y1), (x2, y2) = c.shape[0], c.shape[-1]
        length = math.hypot(x2 - x1, y2 - y1)
        if length < 0.5:
            continue
        ux, uy = (x2 - x1) / length, (y2 - y1) / length
        nx, ny = -uy * c.width_m * 0.45, ux * c.width_m * 0.45
        along = 0.25
        while along + 0.5 <= length:
            ax, ay = x1 + ux * along, y1 + uy * along
            bx, by = ax + ux * 0.5, ay + uy * 0.5
            bar = [(ax + nx, ay + ny), (bx + nx, by + ny), (bx - nx, by - ny), (ax - nx, ay - ny)]
            cv2.fillPoly(img, [_poly(m, bar)], MARKING, cv2.LINE_AA, shift=2)
            along += 1.0


def _draw_static(img: np.ndarray, m: MapImage, net: MapView) -> None:
    for spot in net.parking:
        lane = net.lane(spot.lane_id)
        kerb = _offset(list(lane.shape), -(lane.width_m / 2.0 + 1.1))
        _dashed(img, m, kerb, PARKING, 2.2, spot.end_m - spot.start_m, 1e6)
    for poly in net.buildings.polygons:
        cv2.fillPoly(img, [_poly(m, list(poly))], BUILDING, cv2.LINE_AA, shift=2)


def render_map(net: MapView, scale: float = PX_PER_M) -> MapImage:
    xmin, ymin, xmax, ymax = net.boundary
    origin = (xmin - MARGIN_M, ymin - MARGIN_M)
    w = int((xmax - xmin + 2 * MARGIN_M) * scale)
    h = int((ymax - ymin + 2 * MARGIN_M) * scale)
    image = np.empty((h, w, 3), dtype=np.uint8)
    image[:] = GRASS
    m = MapImage(image, origin, scale)
    _draw_lanes(image, m, net)
    _draw_crossings(image, m, net)
    _draw_markings(image, m, net)
    _draw_static(image, m, net)
    return m


@functools.cache
def map_image(view: MapView, scale: float = PX_PER_M) -> MapImage:
    """The cached layer of one map (drawn on first use, then reused for every frame)."""
    return render_map(view, scale)


def map_for_meta(meta: dict) -> MapImage:
    """The map layer a run's ``meta.json`` names (our town when it names none), read without
    a simulator."""
    from asildrive.replay.run import ReplayError
    from asildrive.world.base import WorldError
    from asildrive.world.factory import load_map_view

    try:
        view = load_map_view(meta)
    except WorldError as e:
        raise ReplayError(str(e)) from None
    return map_image(view)
