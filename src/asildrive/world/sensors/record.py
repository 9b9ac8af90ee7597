"""What the sensors delivered, kept in a run folder (``run --record-sensors``): per tick the
camera frame as JPEG and the LiDAR cloud compressed, for ``asildrive export`` (MCAP) and for
anyone who wants the raw data of an episode.

``RUN/sensors/camera/<tick>.jpg`` (the RGB frame, JPEG quality 90) and
``RUN/sensors/lidar/<tick>.npz`` (``points``: float32 (N, 4) x, y, z, intensity in the ego
frame). A dropped sensor writes nothing that tick; a frozen one writes the frame it repeats.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from asildrive.world.sensors.spec import SensorFrame

SENSORS_DIR = "sensors"
JPEG_QUALITY = 90


def record_frame(run_dir: Path, frame: SensorFrame) -> None:
    """Write ``frame`` (its tick's camera image and LiDAR cloud) under ``run_dir``."""
    import cv2

    root = Path(run_dir) / SENSORS_DIR
    if frame.camera is not None:
        (root / "camera").mkdir(parents=True, exist_ok=True)
        bgr = cv2.cvtColor(frame.camera, cv2.COLOR_RGB2BGR)
        cv2.imwrite(
            str(root / "camera" / f"{frame.tick:06d}.jpg"),
            bgr,
            [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY],
        )
    if frame.lidar is not None:
        (root / "lidar").mkdir(parents=True, exist_ok=True)
        points = np.asarray(frame.lidar, dtype=np.float32)
        np.savez_compressed(root / "lidar" / f"{frame.tick:06d}.npz", points=points)


def recorded(run_dir: Path) -> tuple[dict[int, Path], dict[int, Path]]:
    """The recorded camera frames and LiDAR clouds of a run, by tick."""
    root = Path(run_dir) / SENSORS_DIR
    camera = {int(p.stem): p for p in sorted((root / "camera").glob("*.jpg")) if p.stem.isdigit()}
    lidar = {int(p.stem): p for p in sorted((root / "lidar").glob("*.npz")) if p.stem.isdigit()}
    return camera, lidar
