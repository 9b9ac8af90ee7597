"""The camera's fixed geometry: the pinhole projection, the ground homography, per-pixel rays.

Frames as in :mod:`asildrive.world.sensors.spec` (map, ego, camera); poses are 3 x 3 planar
homogeneous transforms, boxes (B, 8, 3) map-frame corners. Everything here is fixed per camera
(:class:`CameraGeometry`) or a pure function of its arguments.
"""

from __future__ import annotations

import math

import numpy as np

from asildrive.world.sensors.spec import CameraSpec

NEAR_M = 0.2  # near clipping plane (camera depth)

# faces of a box from box_corners_3d: top, then the four sides (corner indices)
FACE_INDEX = np.array(((4, 5, 6, 7), (0, 3, 7, 4), (3, 2, 6, 7), (2, 1, 5, 6), (1, 0, 4, 5)))


class CameraGeometry:
    """Projection and the per-pixel maps of one :class:`CameraSpec`: the ground homography
    (image pixel <-> ego ground plane), the horizon row, every pixel's ray elevation, every
    column's horizontal direction and every ground pixel's ground point and depth."""

    def __init__(self, spec: CameraSpec) -> None:
        self.spec = spec
        k = spec.intrinsics()
        e = spec.ego_to_camera()
        self.rot, self.trans = e[:3, :3], e[:3, 3]
        hg = k @ np.column_stack((self.rot[:, 0], self.rot[:, 1], self.trans))
        self.hg_inv = np.linalg.inv(hg)
        self.v_horizon = spec.height / 2.0 - spec.focal_px * math.tan(
            math.radians(spec.pitch_down_deg)
        )
        self.v_ground = max(math.floor(self.v_horizon + 0.5) + 1, 0)  # first ground row
        u, v = np.meshgrid(np.arange(spec.width, dtype=float), np.arange(spec.height, dtype=float))
        pix = np.stack((u, v, np.ones_like(u)), axis=-1)
        self._rays(pix @ np.linalg.inv(k).T @ self.rot)  # ego-frame ray per pixel
        self._ground(pix[self.v_ground :])

    def _rays(self, rays: np.ndarray) -> None:
        spec = self.spec
        self.tan_elev = (rays[..., 2] / np.hypot(rays[..., 0], rays[..., 1])).astype(np.float32)
        mid = rays[int(np.clip(round(self.v_horizon), 0, spec.height - 1))]
        self.col_dir = mid[:, :2] / np.hypot(mid[:, 0], mid[:, 1])[:, None]  # (W, 2) ego

    def _ground(self, pix: np.ndarray) -> None:
        spec = self.spec
        g = pix @ self.hg_inv.T
        self.ground_x, self.ground_y = g[..., 0] / g[..., 2], g[..., 1] / g[..., 2]  # ego
        self.ground_depth = np.sqrt(
            (self.ground_x - spec.x_m) ** 2 + (self.ground_y - spec.y_m) ** 2 + spec.z_m**2
        ).astype(np.float32)

    def ground_at(self, u: float, v: float) -> tuple[float, float]:
        """The ego ground point (x, y) that image point (u, v) sees."""
        g = self.hg_inv @ np.array([u, v, 1.0])
        return g[0] / g[2], g[1] / g[2]

    def pixels(self, cam: np.ndarray) -> np.ndarray:
        """(N, 2) image points (u, v) of (N, 3) camera-frame points (depth floored at 1e-6)."""
        z = np.maximum(cam[:, 2], 1e-6)
        f = self.spec.focal_px
        return np.column_stack(
            (cam[:, 0] / z * f + self.spec.width / 2.0, cam[:, 1] / z * f + self.spec.height / 2.0)
        )

    def cam_to_ego(self, p: np.ndarray) -> np.ndarray:
        return self.rot.T @ (p - self.trans)

    def ego_to_cam(self, p: np.ndarray) -> np.ndarray:
        return self.rot @ p + self.trans

    def map_to_camera(self, pose: np.ndarray) -> np.ndarray:
        """4 x 4: map (x, y, z, 1) -> camera frame, for the ego at ``pose`` (ego -> map)."""
        ego_from_map = np.eye(4)
        inv = np.linalg.inv(pose)
        ego_from_map[:2, :2], ego_from_map[:2, 3] = inv[:2, :2], inv[:2, 2]
        return self.spec.ego_to_camera() @ ego_from_map


def ego_to_map(x: float, y: float, yaw: float) -> np.ndarray:
    """3 x 3 planar pose: ego (x, y, 1) -> map, for the ego at (x, y) heading ``yaw``."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, x], [s, c, y], [0.0, 0.0, 1.0]])


def box_corners_3d(
    x: np.ndarray,
    y: np.ndarray,
    yaw: np.ndarray,
    length: np.ndarray,
    width: np.ndarray,
    z0: np.ndarray,
    z1: np.ndarray,
) -> np.ndarray:
    """(B, 8, 3) corners of oriented boxes (map frame): bottom (front-left, rear-left,
    rear-right, front-right), then the same on top."""
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    dx = np.outer(length / 2.0, [1.0, -1.0, -1.0, 1.0])
    dy = np.outer(width / 2.0, [1.0, 1.0, -1.0, -1.0])
    px, py = x[:, None] + c * dx - s * dy, y[:, None] + s * dx + c * dy
    bottom = np.stack((px, py, np.broadcast_to(z0[:, None], px.shape)), axis=-1)
    top = np.stack((px, py, np.broadcast_to(z1[:, None], px.shape)), axis=-1)
    return np.concatenate((bottom, top), axis=1)


def clip_near(poly: np.ndarray) -> np.ndarray | None:
    """Sutherland-Hodgman clip of a camera-frame polygon against ``z >= NEAR_M``."""
    z = poly[:, 2]
    if (z >= NEAR_M).all():
        return poly
    if (z < NEAR_M).all():
        return None
    out = []
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        ina, inb = a[2] >= NEAR_M, b[2] >= NEAR_M
        if ina:
            out.append(a)
        if ina != inb:
            t = (NEAR_M - a[2]) / (b[2] - a[2])
            out.append(a + t * (b - a))
    return np.array(out) if len(out) >= 3 else None
