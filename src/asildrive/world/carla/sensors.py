"""CARLA's own RGB camera and ray-cast LiDAR, mounted as our sensor spec says, read for the
tick's frame into a :class:`~asildrive.world.sensors.spec.SensorFrame` (sensor mode on CARLA).

In synchronous mode every sensor delivers one measurement per ``world.tick()``; the callbacks
keep the newest per sensor, and :meth:`CarlaSensors.frame` waits (up to
:data:`WAIT_S`) for the measurement of the frame the tick returned. A sensor that delivers
nothing for that frame is a dropped sensor (None), as perception expects of a fault.
"""

from __future__ import annotations

import threading
import time
from typing import Any

from asildrive.world.carla.convert import image_from_carla, lidar_from_carla
from asildrive.world.sensors.spec import CameraSpec, LidarSpec, SensorFrame

WAIT_S = 2.0


class CarlaSensors:
    """The camera and LiDAR on the ego, and their measurements by frame."""

    def __init__(self, camera: CameraSpec | None = None, lidar: LidarSpec | None = None) -> None:
        self.camera_spec, self.lidar_spec = camera or CameraSpec(), lidar or LidarSpec()
        self._latest: dict[str, Any] = {}
        self._arrived = threading.Condition()

    def attach(self, session: Any, world: Any, ego: Any) -> None:
        """Spawn both sensors on ``ego`` through ``session`` (destroyed with its actors)."""
        import carla

        library = world.get_blueprint_library()
        c, lidar = self.camera_spec, self.lidar_spec
        camera_bp = library.find("sensor.camera.rgb")
        for key, value in (
            ("image_size_x", c.width),
            ("image_size_y", c.height),
            ("fov", c.fov_deg),
        ):
            camera_bp.set_attribute(key, str(value))
        lidar_bp = library.find("sensor.lidar.ray_cast")
        for key, value in (
            ("channels", lidar.channels),
            ("points_per_second", lidar.points_per_second),
            ("rotation_frequency", lidar.rotation_hz),
            ("range", lidar.range_m),
            ("upper_fov", lidar.upper_fov_deg),
            ("lower_fov", lidar.lower_fov_deg),
        ):
            lidar_bp.set_attribute(key, str(value))
        mounts = (
            (
                "camera",
                camera_bp,
                carla.Transform(
                    carla.Location(x=c.x_m, y=-c.y_m, z=c.z_m),
                    carla.Rotation(pitch=-c.pitch_down_deg),
                ),
            ),
            (
                "lidar",
                lidar_bp,
                carla.Transform(carla.Location(x=lidar.x_m, y=-lidar.y_m, z=lidar.z_m)),
            ),
        )
        for name, blueprint, mount in mounts:
            sensor = session.spawn(blueprint, mount, attach_to=ego)
            if sensor is not None:
                sensor.listen(lambda data, name=name: self._keep(name, data))

    def _keep(self, name: str, data: Any) -> None:
        with self._arrived:
            self._latest[name] = data
            self._arrived.notify_all()

    def frame(self, tick: int, frame_id: int) -> SensorFrame:
        """The tick's camera image and LiDAR cloud (None for a sensor that did not deliver
        frame ``frame_id`` within ``WAIT_S``)."""
        deadline = time.monotonic() + WAIT_S
        with self._arrived:
            while not self._both(frame_id) and time.monotonic() < deadline:
                self._arrived.wait(max(deadline - time.monotonic(), 0.0))
            camera, lidar = self._latest.get("camera"), self._latest.get("lidar")
        image = cloud = None
        if camera is not None and camera.frame == frame_id:
            image = image_from_carla(camera.raw_data, camera.width, camera.height)
        if lidar is not None and lidar.frame == frame_id:
            spec = self.lidar_spec
            cloud = lidar_from_carla(lidar.raw_data, (spec.x_m, spec.y_m, spec.z_m))
        return SensorFrame(
            tick, image, cloud, tick, tick, camera_spec=self.camera_spec, lidar_spec=self.lidar_spec
        )

    def _both(self, frame_id: int) -> bool:
        return all(
            getattr(self._latest.get(name), "frame", None) == frame_id
            for name in ("camera", "lidar")
        )
