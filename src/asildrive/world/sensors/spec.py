"""Sensor mounts and the per-tick sensor frame: the contract between the world and perception.

Frames: the *ego frame* has its origin on the ground under the ego's centre, x forward, y left,
z up (metres). The *camera frame* is OpenCV's: x right, y down, z along the optical axis. An
image is RGB ``uint8`` of shape ``(height, width, 3)``. A point cloud is ``float32`` of shape
``(N, 4)``: x, y, z in the ego frame and intensity in [0, 1].
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np


@dataclasses.dataclass(frozen=True)
class CameraSpec:
    """A pinhole forward camera, mounted like CARLA's hood camera (x 1.6 m, z 1.7 m)."""

    width: int = 320
    height: int = 180
    fov_deg: float = 90.0  # horizontal, as CARLA's ``fov`` attribute
    x_m: float = 1.6  # mount in the ego frame
    y_m: float = 0.0
    z_m: float = 1.7
    pitch_down_deg: float = 4.0  # > 0 tilts the optical axis down

    @property
    def focal_px(self) -> float:
        return self.width / (2.0 * math.tan(math.radians(self.fov_deg) / 2.0))

    def intrinsics(self) -> np.ndarray:
        """K, 3 x 3."""
        f = self.focal_px
        return np.array([[f, 0.0, self.width / 2.0], [0.0, f, self.height / 2.0], [0.0, 0.0, 1.0]])

    def ego_to_camera(self) -> np.ndarray:
        """4 x 4 rigid transform taking ego-frame points to the camera frame."""
        p = math.radians(self.pitch_down_deg)
        # axes of the camera frame expressed in the ego frame (pitched down by p about y)
        forward = np.array([math.cos(p), 0.0, -math.sin(p)])
        right = np.array([0.0, -1.0, 0.0])
        down = np.cross(forward, right)
        rot = np.stack([right, down, forward])  # rows: camera axes in ego coordinates
        t = -rot @ np.array([self.x_m, self.y_m, self.z_m])
        m = np.eye(4)
        m[:3, :3], m[:3, 3] = rot, t
        return m

    def project(self, points_ego: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pixel coordinates (N, 2) of ego-frame points (N, 3) and their depth (N,) in metres;
        points behind the camera get depth <= 0 (callers drop them)."""
        m = self.ego_to_camera()
        cam = points_ego @ m[:3, :3].T + m[:3, 3]
        depth = cam[:, 2]
        safe = np.where(depth > 1e-6, depth, 1e-6)
        uv = (cam[:, :2] / safe[:, None]) * self.focal_px + np.array(
            [self.width / 2.0, self.height / 2.0]
        )
        return uv, depth


@dataclasses.dataclass(frozen=True)
class LidarSpec:
    """A rotating LiDAR like CARLA's ``sensor.lidar.ray_cast`` defaults (32 channels,
    56,000 points/s); one full turn per 20 Hz tick."""

    channels: int = 32
    points_per_second: int = 56_000
    rotation_hz: float = 20.0
    range_m: float = 50.0
    upper_fov_deg: float = 10.0
    lower_fov_deg: float = -30.0
    x_m: float = 0.0
    y_m: float = 0.0
    z_m: float = 2.4

    @property
    def points_per_tick(self) -> int:
        return int(self.points_per_second / self.rotation_hz)


@dataclasses.dataclass(frozen=True)
class SensorFrame:
    """What the sensors delivered this tick. ``None`` marks a dropped sensor; a frozen sensor
    repeats an old frame (its ``*_tick`` stays behind ``tick``)."""

    tick: int
    camera: np.ndarray | None
    lidar: np.ndarray | None
    camera_tick: int
    lidar_tick: int
    camera_spec: CameraSpec = dataclasses.field(default_factory=CameraSpec)
    lidar_spec: LidarSpec = dataclasses.field(default_factory=LidarSpec)
