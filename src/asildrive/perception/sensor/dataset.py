"""``asildrive perception dataset``: camera frames with YOLO-format labels from the embedded world.

The paper trained its YOLOv11 on CARLA frames; this exports the same kind of data here so a user
can train YOLO11 (``yolo detect train data=DIR/data.yaml model=yolo11n.pt``) and drive with
``--detector yolo --yolo-weights best.pt``. Episodes are driven by the stack (privileged
perception); every ``every``-th tick the forward camera is rendered and every road user and
traffic-light head in view (in line of sight, at least ``min_box_px`` tall and wide, at least
``min_share`` inside the image) is labelled ``class cx cy w h`` (normalised). Every fifth frame
goes to ``val``.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from asildrive.messages import ObjectClass
from asildrive.world.base import Observation
from asildrive.world.sensors.camera import CameraRenderer
from asildrive.world.sensors.scene import LightHead, StaticScene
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


@dataclasses.dataclass
class DatasetResult:
    out_dir: Path
    frames: int
    labels: dict[str, int]  # class name -> boxes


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


def export_dataset(
    out_dir: Path,
    scenario: str = "random",
    seed: int = 0,
    episodes: int = 1,
    steps: int = 400,
    every: int = 10,
    config: DatasetConfig | None = None,
) -> DatasetResult:
    """Drive ``episodes`` seeds and write ``images/``, ``labels/`` and ``data.yaml``."""
    from asildrive.episode import Episode
    from asildrive.world.factory import make_world
    from asildrive.world.scenario import load_scenario

    c = config or DatasetConfig()
    load_scenario(scenario, seed)  # a wrong name fails before SUMO starts
    world = make_world()
    scene = StaticScene.from_map(world.map_view)
    renderer = CameraRenderer(scene, CameraSpec())
    for split in ("train", "val"):
        (out_dir / "images" / split).mkdir(parents=True, exist_ok=True)
        (out_dir / "labels" / split).mkdir(parents=True, exist_ok=True)
    counts = dict.fromkeys(CLASSES, 0)
    frames = 0
    for k in range(episodes):
        s = seed + k
        episode = Episode(world, load_scenario(scenario, s).with_overrides(steps=steps), s)
        episode.reset()
        done = False
        while not done:
            obs = episode.obs
            if obs.tick % every == 0:
                labels = labels_for(obs, renderer.spec, scene.lights, world.map_view.buildings, c)
                split = "val" if frames % c.val_every == c.val_every - 1 else "train"
                _write_frame(
                    out_dir,
                    split,
                    f"s{s}_t{obs.tick:05d}",
                    renderer.render(obs, s),
                    labels,
                    renderer.spec,
                )
                for cls, _ in labels:
                    counts[CLASSES[cls]] += 1
                frames += 1
            decision, command = episode.decide()
            done = episode.act(command, decision)
        episode.finish()
    _write_yaml(out_dir)
    return DatasetResult(out_dir, frames, counts)


def _write_frame(
    out_dir: Path,
    split: str,
    name: str,
    image: np.ndarray,
    labels: list[tuple[int, tuple[float, float, float, float]]],
    spec: CameraSpec,
) -> None:
    cv2.imwrite(str(out_dir / "images" / split / f"{name}.png"), image[:, :, ::-1])
    text = "".join(yolo_line(cls, box, spec) + "\n" for cls, box in labels)
    (out_dir / "labels" / split / f"{name}.txt").write_text(text)


def _write_yaml(out_dir: Path) -> None:
    names = "".join(f"  {i}: {n}\n" for i, n in enumerate(CLASSES))
    (out_dir / "data.yaml").write_text(
        f"# asildrive camera frames (YOLO format)\npath: {out_dir.resolve()}\n"
        f"train: images/train\nval: images/val\nnames:\n{names}"
    )
