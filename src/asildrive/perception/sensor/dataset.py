"""YOLO-format labels of a camera frame: every road user and traffic-light head in view (in line
of sight, at least ``min_box_px`` tall and wide, at least ``min_share`` inside the image) as
``class cx cy w h`` (normalised). ``evaluation/dataset.py`` drives the episodes and writes the
dataset (``asildrive perception dataset``)."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from asildrive.messages import ObjectClass
from asildrive.world.base import Observation
from asildrive.world.sensors.scene import LightHead
from asildrive.world.sensors.spec import CameraSpec

CLASSES = ("vehicle", "pedestrian", "cyclist", "traffic_light")
_CLASS_OF = {
    ObjectClass.VEHICLE: 0,
    ObjectClass.STATIC: 0,
    ObjectClass.PEDESTRIAN: 1,
    ObjectClass.CYCLIST: 2,
    ObjectClass.TRAFFIC_LIGHT: 3,
}


@dataclasses.dataclass(frozen=True)
class DatasetConfig:
    range_m: float = 80.0
    min_box_px: float = 3.0
    min_share: float = 0.3
    val_every: int = 5


def labels_for(
    obs: Observation,
    spec: CameraSpec,
    heads: tuple[LightHead, ...],
    buildings: Any = None,
    config: DatasetConfig | None = None,
) -> list[tuple[int, tuple[float, float, float, float]]]:
    """(class index, pixel box) of everything labelled in ``obs``'s camera frame."""
    from asildrive.perception.sensor.detector import head_in_view, project_box, project_head

    c = config or DatasetConfig()
    out = []
    for a in obs.actors:
        if a.id in obs.occluded_ids:
            continue
        box = _usable(project_box(spec, obs, a), c)
        if box is not None:
            out.append((_CLASS_OF[a.kind], box))
    e = obs.ego
    for h in heads:
        if math.hypot(h.x - e.x, h.y - e.y) > c.range_m or not head_in_view(h, obs, buildings):
            continue
        box = _usable(project_head(spec, obs, h), dataclasses.replace(c, min_box_px=1.0))
        if box is not None:
            out.append((3, box))
    return out


def _usable(projected: Any, c: DatasetConfig) -> tuple[float, float, float, float] | None:
    if projected is None:
        return None
    box, share, distance = projected
    if distance > c.range_m or share < c.min_share:
        return None
    if min(box[2] - box[0], box[3] - box[1]) < c.min_box_px:
        return None
    return box


def yolo_line(cls: int, box: tuple[float, float, float, float], spec: CameraSpec) -> str:
    u0, v0, u1, v1 = box
    w, h = float(spec.width), float(spec.height)
    return (
        f"{cls} {(u0 + u1) / 2 / w:.6f} {(v0 + v1) / 2 / h:.6f} "
        f"{(u1 - u0) / w:.6f} {(v1 - v0) / h:.6f}"
    )
