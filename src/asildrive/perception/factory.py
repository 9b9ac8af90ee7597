"""Which perception an episode runs: privileged (ground truth + noise) or sensor (camera and
LiDAR rendered in the world, then the paper's perception layer)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Protocol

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

    def check(self) -> PerceptionOptions:
        """Fail early, before a world starts, on a name a user got wrong."""
        if self.mode not in PERCEPTION_MODES:
            raise PerceptionModeError(
                f"unknown perception {self.mode!r}; choose one of: {', '.join(PERCEPTION_MODES)}"
            )
        from asildrive.perception.sensor.detector import check_detector

        check_detector(self.detector, self.yolo_weights)  # e.g. the YOLO extra's install hint
        return self


def make_perception(options: PerceptionOptions, world: Any, seed: int) -> Perception:
    """A fresh perception for one episode of ``world`` (seeded)."""
    if options.mode == "privileged":
        from asildrive.perception.privileged import PrivilegedPerception

        return PrivilegedPerception(seed)
    options.check()
    from asildrive.perception.sensor.fusion import SensorPerception

    return SensorPerception.for_world(world, seed, options)
