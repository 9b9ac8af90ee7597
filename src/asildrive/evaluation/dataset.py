"""``asildrive perception dataset``: camera frames with YOLO-format labels from the embedded world.

The paper trained its YOLOv11 on CARLA frames; this exports the same kind of data here so a user
can train YOLO11 (``yolo detect train data=DIR/data.yaml model=yolo11n.pt``) and drive with
``--detector yolo --yolo-weights best.pt``. Episodes are driven by the stack (privileged
perception); every ``every``-th tick the forward camera is rendered and labelled
(``perception/sensor/dataset.py``). Every fifth frame goes to ``val``.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import cv2
import numpy as np

from asildrive.drivers.stack import StackDriver
from asildrive.episode import Episode
from asildrive.perception.sensor.dataset import CLASSES, DatasetConfig, labels_for, yolo_line
from asildrive.world.sensors.camera import CameraRenderer
from asildrive.world.sensors.scene import StaticScene
from asildrive.world.sensors.spec import CameraSpec


@dataclasses.dataclass
class DatasetResult:
    out_dir: Path
    frames: int
    labels: dict[str, int]  # class name -> boxes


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
        sc = load_scenario(scenario, s).with_overrides(steps=steps)
        episode = Episode(world, StackDriver(), None, sc, s)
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
