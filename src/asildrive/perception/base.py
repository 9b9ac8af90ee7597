"""What every perception is (``Perception``) and the options that choose one."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Protocol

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
