"""What every perception is (``Perception``) and the options that choose one."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Protocol

from asildrive.corridor import bumper_frame
from asildrive.errors import UserError
from asildrive.messages import PerceptionState
from asildrive.world.base import Observation

PERCEPTION_MODES = ("privileged", "sensor")


class PerceptionModeError(UserError):
    """An unknown perception mode or detector: one line with the valid choices."""


class Perception(Protocol):
    seen_ids: tuple[str, ...]  # ground-truth ids behind the last detections (for the trace)

    def perceive(self, obs: Observation) -> PerceptionState: ...


@dataclasses.dataclass(frozen=True)
class PerceptionOptions:
    mode: str = "privileged"
    detector: str = "simulated"  # sensor mode only: simulated | yolo
    yolo_weights: Path | None = None
    record_sensors: bool = False  # sensor mode only: each tick's camera frame and LiDAR cloud
    # kept in the run folder (``sensors/``; ``asildrive export`` reads them)


PATH_REACH_M = 50.0  # the planned path reported in the perception state, this far ahead
_path_cache: list = [None, ()]  # the last observation's planned path in the bumper frame


def planned_path(obs: Observation) -> tuple[tuple[float, float], ...]:
    """The observation's planned path ahead in the bumper frame (cm steps, ``PATH_REACH_M``
    far; points behind the bumper left out), computed once per observation."""
    if _path_cache[0] is obs:
        return _path_cache[1]
    fx, fy = obs.ego.front_bumper
    out = []
    for x, y in bumper_frame(obs.path, fx, fy, obs.ego.yaw):
        if x > 0.0 and math.hypot(x, y) <= PATH_REACH_M:
            out.append((round(x, 2), round(y, 2)))
    path = tuple(out)
    _path_cache[0], _path_cache[1] = obs, path
    return path
