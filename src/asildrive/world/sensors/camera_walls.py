"""Buildings in the image: one ray per image column against the scene's wall segments (ray
casting). The nearest wall gives the column's wall distance; the rows between its foot and top
get a window pattern (lit windows at night), lit by the sun and the low beams and fogged per
column. The distances hide road users behind the walls."""

from __future__ import annotations

import math

import cv2
import numpy as np

from asildrive.world.sensors.camera_geometry import CameraGeometry
from asildrive.world.sensors.camera_lights import headlight
from asildrive.world.sensors.camera_look import Look
from asildrive.world.sensors.scene import Walls

GLASS = np.array([70, 84, 100], np.float32)
LIT_WINDOW = np.array([255, 214, 150], np.float32)
FLOOR_M, BAY_M = 3.2, 3.0  # window grid of the walls
SUN_MAP = np.array([0.6, -0.8])  # horizontal light direction that shades walls (map frame)


class WallRenderer:
    """Draws the nearest wall of every image column."""

    def __init__(self, geometry: CameraGeometry, walls: Walls) -> None:
        self.geometry = geometry
        self.walls = walls

    def draw(self, img: np.ndarray, pose: np.ndarray, yaw: float, look: Look) -> np.ndarray:
        """Draws the nearest wall of each column into ``img``; returns its distance (W,)."""
        walls, spec = self.walls, self.geometry.spec
        w = spec.width
        if not len(walls.p):
            return np.full(w, np.inf)
        cam = pose @ np.array([spec.x_m, spec.y_m, 1.0])
        idx, e, t, u = self._cast(cam[:2], yaw)
        j = np.argmin(t, axis=1)
        cols = np.arange(w)
        dist = t[cols, j]
        hit = np.isfinite(dist)
        if not hit.any():
            return dist
        seg = idx[j]
        along = walls.along_m[seg] + u[cols, j] * np.hypot(e[j, 0], e[j, 1])
        along = np.where(hit, along, 0.0)  # columns without a wall: no window pattern
        self._paint(img, dist, hit, seg, along, look)
        return dist

    def _cast(self, cam: np.ndarray, yaw: float) -> tuple[np.ndarray, ...]:
        """Rays of the columns from the camera at map point ``cam`` against the walls facing
        it: their indices, edge vectors, and per column and wall the ray length ``t`` (inf if
        missed) and the hit's fraction ``u`` along the wall."""
        walls = self.walls
        c, s = math.cos(yaw), math.sin(yaw)
        d = self.geometry.col_dir @ np.array([[c, s], [-s, c]])  # (W, 2) map frame
        facing = np.einsum("ij,ij->i", walls.normal, cam - walls.p) > 0.0
        idx = np.nonzero(facing)[0]
        p, e = walls.p[idx], walls.q[idx] - walls.p[idx]
        wv = p - cam
        denom = d[:, :1] * e[None, :, 1] - d[:, 1:] * e[None, :, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (wv[None, :, 0] * e[None, :, 1] - wv[None, :, 1] * e[None, :, 0]) / denom
            u = (wv[None, :, 0] * d[:, 1:] - wv[None, :, 1] * d[:, :1]) / denom
        t = np.where((np.abs(denom) > 1e-9) & (t > 0.05) & (u >= 0.0) & (u <= 1.0), t, np.inf)
        return idx, e, t, u

    def _paint(
        self,
        img: np.ndarray,
        dist: np.ndarray,
        hit: np.ndarray,
        seg: np.ndarray,
        along: np.ndarray,
        look: Look,
    ) -> None:
        """Per column a palette (wall, window, lit window; light and fog are per column), per
        pixel an index into it from the wall height the pixel's ray reaches."""
        walls, spec = self.walls, self.geometry.spec
        reach = np.where(hit, dist, 1e4)
        z = spec.z_m + reach.astype(np.float32)[None, :] * self.geometry.tan_elev
        height = np.where(hit, walls.height_m[seg], -1.0).astype(np.float32)
        mask = (z >= 0.0) & (z <= height[None, :])
        rows = np.nonzero(mask.any(axis=1))[0]
        if not len(rows):
            return
        r0, r1 = int(rows[0]), int(rows[-1]) + 1
        z, mask = z[r0:r1], mask[r0:r1]
        index = _window_index(z, along, seg, look.night > 0.5)
        palette = self._palette(reach, seg, look)  # (W, 3, 3) uint8
        cols = np.arange(spec.width)[None, :]
        out = palette.reshape(-1, 3)[cols * 3 + index]
        cv2.copyTo(out, mask.astype(np.uint8), img[r0:r1])

    def _palette(self, reach: np.ndarray, seg: np.ndarray, look: Look) -> np.ndarray:
        walls, spec, col_dir = self.walls, self.geometry.spec, self.geometry.col_dir
        shade = 0.62 + 0.38 * np.clip(walls.normal[seg] @ SUN_MAP, 0.0, 1.0)
        head = headlight(spec.x_m + reach * col_dir[:, 0], reach * col_dir[:, 1])
        light = look.ambient + 0.7 * look.night * head
        trans = look.transmittance(reach)[:, None]
        haze = look.air[None, :] * (1.0 - trans)
        wall = walls.color[seg] * (shade * light)[:, None]
        glass = (GLASS * (0.55 + 0.45 * look.ambient))[None, :] * (0.9 * light)[:, None]
        lit = np.broadcast_to(LIT_WINDOW * 0.8, wall.shape)
        palette = np.stack((wall, glass, lit), axis=1) * trans[:, None] + haze[:, None]
        return np.clip(palette, 0, 255).astype(np.uint8)


def _window_index(z: np.ndarray, along: np.ndarray, seg: np.ndarray, night: bool) -> np.ndarray:
    """Palette index per pixel (wall 0, window 1, lit window 2 at ``night``) from the height
    ``z`` its ray reaches on the wall, the columns' distance ``along`` it and wall ``seg``."""
    floor = z * (1.0 / FLOOR_M)
    frac = floor - np.floor(floor)
    bay = along * (1.0 / BAY_M)
    in_bay = (bay - np.floor(bay)) > 0.25
    win = in_bay[None, :] & (frac > 0.32) & (frac < 0.72) & (floor > 1.0)
    index = win.astype(np.intp)
    if night:
        key = np.floor(floor) * 7919.0 + (np.floor(bay) * 104729.0 + seg * 31.0)[None, :]
        index += win & (key % 97 < 25)
    return index
