"""Which perception an episode runs: privileged (ground truth + noise) or sensor (camera and
LiDAR rendered in the world, then the paper's perception layer)."""

from __future__ import annotations

from typing import Any

from asildrive.perception.base import (
    PERCEPTION_MODES,
    Perception,
    PerceptionModeError,
    PerceptionOptions,
)

__all__ = [
    "PERCEPTION_MODES",
    "PerceptionModeError",
    "PerceptionOptions",
    "check_options",
    "make_perception",
]


def check_options(options: PerceptionOptions) -> PerceptionOptions:
    """Fail early, before a world starts, on a name a user got wrong."""
    if options.mode not in PERCEPTION_MODES:
        raise PerceptionModeError(
            f"unknown perception {options.mode!r}; choose one of: {', '.join(PERCEPTION_MODES)}"
        )
    if options.record_sensors and options.mode != "sensor":
        raise PerceptionModeError(
            "--record-sensors records the camera and the LiDAR: it needs --perception sensor"
        )
    if options.detector != "simulated" and options.mode != "sensor":
        raise PerceptionModeError(
            f"--detector {options.detector} detects in camera frames: it needs --perception sensor"
        )
    from asildrive.perception.sensor.detector import check_detector

    check_detector(options.detector, options.yolo_weights)  # e.g. the YOLO extra's install hint
    return options


def make_perception(options: PerceptionOptions, world: Any, seed: int) -> Perception:
    """A fresh perception for one episode of ``world`` (seeded)."""
    if options.mode == "privileged":
        from asildrive.perception.privileged import PrivilegedPerception

        return PrivilegedPerception(seed)
    check_options(options)
    from asildrive.perception.sensor.fusion import SensorPerception

    return SensorPerception.for_world(world, seed, options)
