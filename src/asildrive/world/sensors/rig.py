"""The embedded world's sensor rig: one camera image and one LiDAR cloud per tick, with faults.

Faults act here, where a real sensor would fail: a dropped sensor delivers nothing (``None``),
a frozen one repeats its last frame (its ``*_tick`` stays behind), delayed data is handled by
perception (the timestamp). Rendering is timed separately from perception (``render_ms``).
"""

from __future__ import annotations

import time

import numpy as np

from asildrive.messages import SensorFault
from asildrive.world.base import Observation
from asildrive.world.mapview import MapView
from asildrive.world.sensors.camera import CameraRenderer
from asildrive.world.sensors.lidar import LidarSimulator
from asildrive.world.sensors.scene import StaticScene
from asildrive.world.sensors.spec import CameraSpec, LidarSpec, SensorFrame


class SensorRig:
    """Renders the sensors of one ego (seeded: the same observations give the same frames)."""

    def __init__(
        self,
        camera: CameraRenderer,
        lidar: LidarSimulator,
        seed: int,
    ) -> None:
        self.camera, self.lidar, self.seed = camera, lidar, seed
        self._last_image: np.ndarray | None = None
        self._last_cloud: np.ndarray | None = None
        self._image_tick = self._cloud_tick = -1
        self.render_ms = 0.0  # wall time of the last capture (not part of any trace)

    @classmethod
    def for_map(
        cls,
        view: MapView,
        seed: int,
        camera_spec: CameraSpec | None = None,
        lidar_spec: LidarSpec | None = None,
    ) -> SensorRig:
        scene = StaticScene.from_map(view)
        return cls(
            CameraRenderer(scene, camera_spec or CameraSpec()),
            LidarSimulator(view.buildings, lidar_spec or LidarSpec()),
            seed,
        )

    @property
    def camera_spec(self) -> CameraSpec:
        return self.camera.spec

    def capture(self, obs: Observation) -> SensorFrame:
        t0 = time.perf_counter()
        faults = set(obs.faults)
        image = self._image(obs, faults)
        cloud = self._cloud(obs, faults)
        self.render_ms = (time.perf_counter() - t0) * 1000.0
        return SensorFrame(
            obs.tick,
            image,
            cloud,
            self._image_tick,
            self._cloud_tick,
            self.camera.spec,
            self.lidar.spec,
        )

    def _image(self, obs: Observation, faults: set[SensorFault]) -> np.ndarray | None:
        if SensorFault.CAMERA_DROPOUT in faults:
            return None
        if SensorFault.CAMERA_FROZEN in faults and self._last_image is not None:
            return self._last_image
        self._last_image = self.camera.render(obs, self.seed)
        self._image_tick = obs.tick
        return self._last_image

    def _cloud(self, obs: Observation, faults: set[SensorFault]) -> np.ndarray | None:
        if SensorFault.LIDAR_DROPOUT in faults:
            return None
        if SensorFault.LIDAR_FROZEN in faults and self._last_cloud is not None:
            return self._last_cloud
        self._last_cloud = self.lidar.scan(obs, self.seed)
        self._cloud_tick = obs.tick
        return self._last_cloud
