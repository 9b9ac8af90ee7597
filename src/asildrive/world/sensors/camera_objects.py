"""Road users and traffic lights in the image: 3D boxes (vehicles: body + cabin; cyclists:
bike + rider; pedestrians: body + head; lights: pole + housing) and their lamps, projected and
filled far-to-near, clipped at the near plane, hidden in the columns where a wall is nearer.
Surfaces are lit by the daylight and by where they stand in the ego's low-beam cone."""

from __future__ import annotations

import dataclasses
import math
import zlib

import cv2
import numpy as np

from asildrive.messages import ObjectClass
from asildrive.world.base import ActorState, Observation
from asildrive.world.sensors.camera_geometry import (
    FACE_INDEX,
    NEAR_M,
    CameraGeometry,
    box_corners_3d,
    clip_near,
)
from asildrive.world.sensors.camera_lights import Lamps, Source, TrafficLightHeads, headlight
from asildrive.world.sensors.camera_look import Look

MAX_RANGE_M = 120.0  # road users and lights farther than this are not drawn
SUN_EGO = np.array([-0.45, 0.55])  # light direction that shades vertical faces (ego frame)
VEHICLE_COLORS = (
    (168, 20, 26),
    (30, 60, 140),
    (200, 200, 204),
    (28, 28, 30),
    (120, 124, 130),
    (230, 230, 226),
    (40, 100, 60),
    (210, 150, 30),
)


@dataclasses.dataclass(frozen=True)
class Boxes:
    """Boxes of a frame (map frame), each belonging to one drawn item."""

    corners: np.ndarray  # (B, 8, 3)
    color: np.ndarray  # (B, 3) float32
    item: np.ndarray  # (B,) int


class ObjectRenderer:
    """Draws an observation's road users (items 0..A-1) and the scene's traffic lights."""

    def __init__(self, geometry: CameraGeometry, heads: TrafficLightHeads) -> None:
        self.geometry = geometry
        self.heads = heads

    def draw(
        self, img: np.ndarray, obs: Observation, pose: np.ndarray, wall_t: np.ndarray, look: Look
    ) -> list[Source]:
        """Draws road users and traffic lights far-to-near; returns the lit lamps (camera
        point, colour, pixel radius) for the glow."""
        boxes, lamps, centers = self._frame_objects(obs, look)
        if not len(centers):
            return []
        to_cam = self.geometry.map_to_camera(pose)
        order, dist = self._item_order(centers, to_cam)
        if not len(order):
            return []
        faces = self._box_faces(boxes, to_cam, look)
        lamp_px = self._lamp_pixels(lamps, to_cam, look)
        sources: list = []
        for item in order:
            sources += self._draw_item(img, item, dist[item], faces, lamp_px, wall_t)
        return sources

    def _frame_objects(self, obs: Observation, look: Look) -> tuple[Boxes, Lamps, np.ndarray]:
        """Boxes and lamps of this frame, and every item's centre (map x, y)."""
        rows, colors, items = [], [], []
        for k, a in enumerate(obs.actors):
            color = actor_color(a)
            c, s = math.cos(a.yaw), math.sin(a.yaw)
            for dx, length, width, z0, z1, shade in actor_parts(a):
                rows.append((a.x + dx * c, a.y + dx * s, a.yaw, length, width, z0, z1))
                colors.append(tuple(v * shade for v in color))
                items.append(k)
        heads = self.heads
        if rows:
            corners = np.concatenate((box_corners_3d(*np.array(rows).T), heads.corners))
        else:
            corners = heads.corners
        color = np.concatenate((np.array(colors, np.float32).reshape(-1, 3), heads.colors))
        head_item = len(obs.actors) + np.arange(len(heads))
        item = np.concatenate((np.array(items, int), np.repeat(head_item, 2)))
        vehicle_on = look.night > 0.5 or look.rain > 0.5
        lamps = heads.frame_lamps(obs, vehicle_on, head_item)
        actor_xy = np.array([(a.x, a.y) for a in obs.actors]).reshape(-1, 2)
        return Boxes(corners, color, item), lamps, np.concatenate((actor_xy, heads.xy))

    def _item_order(self, centers: np.ndarray, to_cam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Items that may be in view, far to near, and every item's horizontal distance."""
        spec = self.geometry.spec
        cam = centers @ to_cam[:3, :2].T + to_cam[:3, 3]
        dist = np.hypot(cam[:, 0], cam[:, 2])
        half = spec.width / (2.0 * spec.focal_px)
        margin = 3.5  # [m] half the size of the largest road user, and more
        ahead = cam[:, 2] > -margin
        inside = np.abs(cam[:, 0]) - margin <= np.maximum(cam[:, 2], 0.0) * half + margin
        keep = np.nonzero(ahead & inside & (dist < MAX_RANGE_M))[0]
        return keep[np.argsort(-dist[keep], kind="stable")], dist

    def _box_faces(self, boxes: Boxes, to_cam: np.ndarray, look: Look) -> dict:
        """Visible faces of all boxes: item -> list of (int32 pixel polygon, colour)."""
        geo = self.geometry
        cam = boxes.corners @ to_cam[:3, :3].T + to_cam[:3, 3]  # (B, 8, 3)
        quads = cam[:, FACE_INDEX]  # (B, 5, 4, 3)
        center = cam.mean(axis=1)
        fc = quads.mean(axis=2)
        normal = fc - center[:, None]
        front = np.einsum("bfi,bfi->bf", normal, fc) < 0.0
        front &= (quads[..., 2] >= NEAR_M).any(axis=2)
        col = _face_colors(geo, boxes, look, center, normal)
        px = geo.pixels(quads.reshape(-1, 3)).reshape((*quads.shape[:-1], 2))
        px = np.round(np.clip(px, -1e6, 1e6) * 4.0).astype(np.int32)
        needs_clip = (cam[..., 2] < NEAR_M).any(axis=1)
        out: dict = {}
        for b, f in zip(*np.nonzero(front), strict=True):
            poly = px[b, f]
            if needs_clip[b]:
                clipped = clip_near(quads[b, f])
                if clipped is None:
                    continue
                poly = np.round(geo.pixels(clipped) * 4.0).astype(np.int32)
            c = col[b, f]
            out.setdefault(int(boxes.item[b]), []).append((poly, (c[0], c[1], c[2])))
        return out

    def _lamp_pixels(self, lamps: Lamps, to_cam: np.ndarray, look: Look) -> dict:
        """Visible lamps: item -> list of (u, v, pixel radius, colour, on, camera point)."""
        cam = lamps.pos @ to_cam[:3, :3].T + to_cam[:3, 3]
        facing = lamps.facing @ to_cam[:3, :3].T
        seen = (cam[:, 2] > NEAR_M) & (np.einsum("ij,ij->i", facing, cam) < 0.0)
        idx = np.nonzero(seen)[0]
        if not len(idx):
            return {}
        cam, on = cam[idx], lamps.on[idx]
        uv = self.geometry.pixels(cam)
        radius = self.geometry.spec.focal_px * lamps.radius_m[idx] / cam[:, 2]
        trans = look.transmittance(cam[:, 2])
        trans = np.where(on, np.maximum(trans, 0.4), trans)  # an emitter punches through haze
        base = np.where(
            on[:, None], lamps.color[idx], lamps.color[idx] * (0.2 + 0.8 * look.ambient)
        )
        col = np.clip(base * trans[:, None] + look.air * (1.0 - trans)[:, None], 0, 255)
        out: dict = {}
        for k, i in enumerate(idx):
            c = col[k]
            entry = (
                uv[k, 0],
                uv[k, 1],
                radius[k],
                (int(c[0]), int(c[1]), int(c[2])),
                on[k],
                cam[k],
            )
            out.setdefault(int(lamps.item[i]), []).append(entry)
        return out

    def _draw_item(
        self,
        img: np.ndarray,
        item: int,
        dist: float,
        faces: dict,
        lamp_px: dict,
        wall_t: np.ndarray,
    ) -> list[Source]:
        """Draws one item's faces and lamps, then restores the columns where a wall nearer
        than ``dist`` hides it; returns its lit lamps."""
        polys, lamps = faces.get(item, []), lamp_px.get(item, [])
        if not polys and not lamps:
            return []
        width = self.geometry.spec.width
        us = [p[:, 0] for p, _ in polys] + [np.array([4.0 * lp[0] for lp in lamps])]
        allu = np.concatenate(us) / 4.0
        u0 = int(np.clip(np.floor(allu.min()) - 2, 0, width))
        u1 = int(np.clip(np.ceil(allu.max()) + 3, 0, width))
        if u1 <= u0:
            return []
        hidden = wall_t[u0:u1] < dist
        saved = img[:, u0:u1][:, hidden].copy() if hidden.any() else None
        for poly, color in polys:
            cv2.fillConvexPoly(img, poly, color, cv2.LINE_AA, shift=2)
        sources = self._draw_lamps(img, lamps, u0, hidden)
        if saved is not None:
            view = img[:, u0:u1]
            view[:, hidden] = saved
        return sources

    def _draw_lamps(
        self, img: np.ndarray, lamps: list, u0: int, hidden: np.ndarray
    ) -> list[Source]:
        """Draws an item's lamps (not in the ``hidden`` columns from ``u0`` on); returns the
        lit ones."""
        width = self.geometry.spec.width
        sources = []
        for u, v, radius, color, on, p in lamps:
            col = int(u) - u0
            if not 0 <= u < width or (0 <= col < len(hidden) and hidden[col]):
                continue
            center = (round(u * 4), round(v * 4))
            cv2.circle(img, center, max(round(radius * 4), 2), color, -1, cv2.LINE_AA, shift=2)
            if on:
                sources.append((p, color, max(radius, 0.7)))
        return sources


def _face_colors(
    geo: CameraGeometry, boxes: Boxes, look: Look, center: np.ndarray, normal: np.ndarray
) -> np.ndarray:
    """(B, 5, 3) colours of the box faces (camera-frame centres and face normals): daylight and
    low beams at the box, sun shading of the sides, fog."""
    ego = (center - geo.trans) @ geo.rot
    light = look.ambient + look.night * headlight(ego[:, 0], ego[:, 1])
    trans = look.transmittance(np.linalg.norm(center, axis=1))
    n_ego = normal @ geo.rot
    n_ego /= np.maximum(np.linalg.norm(n_ego, axis=2), 1e-9)[..., None]
    side = 0.62 + 0.33 * np.clip(n_ego[..., :2] @ SUN_EGO, 0.0, 1.0)
    shade = np.where(n_ego[..., 2] > 0.5, 1.0, side)  # (B, 5)
    base = boxes.color * (light * trans)[:, None]
    col = base[:, None, :] * shade[..., None] + (look.air * (1.0 - trans)[:, None])[:, None]
    return np.clip(col, 0, 255)


def actor_parts(a: ActorState) -> list[tuple[float, float, float, float, float, float]]:
    """Boxes of a road user: (offset along its heading, length, width, z0, z1, shade)."""
    length, width = a.length_m, a.width_m
    if a.kind is ObjectClass.PEDESTRIAN:
        return [(0.0, 0.3, 0.45, 0.0, 1.45, 1.0), (0.0, 0.22, 0.22, 1.45, 1.75, 1.0)]
    if a.kind is ObjectClass.CYCLIST:
        return [(0.0, length, 0.12, 0.0, 0.95, 0.35), (-0.1, 0.45, 0.42, 0.95, 1.7, 1.0)]
    return [
        (0.0, length, width, 0.25, 0.95, 1.0),
        (-0.1 * length, 0.5 * length, 0.86 * width, 0.95, 1.48, 0.55),
    ]


def actor_color(a: ActorState) -> tuple[float, float, float]:
    """A road user's colour, fixed by its id."""
    h = zlib.crc32(a.id.encode())
    if a.kind is ObjectClass.PEDESTRIAN:
        return ((60 + h % 140), (50 + (h >> 8) % 120), (60 + (h >> 16) % 140))
    if a.kind is ObjectClass.CYCLIST:
        return (40.0, 150.0, 200.0) if h % 2 else (220.0, 120.0, 30.0)
    return tuple(float(c) for c in VEHICLE_COLORS[h % len(VEHICLE_COLORS)])
