"""Object detectors on the camera image, behind one interface.

- :class:`SimulatedDetector` (default): the ground-truth road users' 3D boxes projected into the
  image, with a miss model (the weather's detection probability at the object's distance, which
  falls with distance, rain, fog and darkness; occluded objects are never found; objects cut
  off by the image border are found with a probability scaled by their visible share), box
  jitter, confidence jitter and false positives (a Poisson number per frame, rate rising with
  rain and darkness, low confidence, placed on the road ahead).
- :class:`YoloDetector`: an ultralytics YOLO11 model with user-supplied weights (the optional
  extra ``asildrive[yolo]``), mapping COCO or our own dataset's class names to ObjectClass.

Both return :class:`Detection` boxes in pixels; the fusion turns them into DetectedObjects with
distances from the LiDAR (or the ground-plane geometry when the LiDAR is out).
"""

from __future__ import annotations

import dataclasses
import math
import random
from collections.abc import Sequence
from pathlib import Path
from typing import Protocol

import numpy as np

from asildrive.messages import ObjectClass
from asildrive.perception.base import PerceptionModeError
from asildrive.world.base import ActorState, Observation
from asildrive.world.geometry import Obstacles
from asildrive.world.sensors.scene import LIGHT_HEAD_M, LIGHT_POLE_M, LightHead
from asildrive.world.sensors.spec import CameraSpec
from asildrive.world.weather import daylight, detection_probability

HEIGHT_M = {  # box heights of the kinds of road user, as CARLA's blueprints roughly are
    ObjectClass.VEHICLE: 1.5,
    ObjectClass.PEDESTRIAN: 1.8,
    ObjectClass.CYCLIST: 1.7,
    ObjectClass.STATIC: 1.5,
}

DETECTOR_NAMES = ("simulated", "yolo")
YOLO_INSTALL_HINT = (
    "the YOLO detector needs the optional extra: pip install 'asildrive[yolo]' "
    "(ultralytics; then pass --yolo-weights FILE.pt)"
)


class DetectorError(PerceptionModeError):
    """A detector a user asked for cannot run (unknown name, extra missing, weights missing)."""


@dataclasses.dataclass(frozen=True, slots=True)
class Detection:
    kind: ObjectClass
    confidence: float  # [0, 1]
    box: tuple[float, float, float, float]  # u0, v0, u1, v1 [px]
    actor_id: str = ""  # ground truth behind a simulated detection ("" for YOLO and false ones)


class Detector(Protocol):
    def detect(self, image: np.ndarray, obs: Observation) -> tuple[Detection, ...]: ...


@dataclasses.dataclass(frozen=True)
class SimulatedDetectorConfig:
    range_m: float = 80.0
    min_box_px: float = 3.0  # smaller boxes are not detected
    box_jitter_frac: float = 0.04  # sigma of each box edge as a share of the box size
    confidence_jitter: float = 0.05
    false_positive_rate: float = 0.02  # per frame in clear daylight ...
    false_positive_weather_gain: float = 4.0  # ... times (1 + gain * (rain + darkness))


class SimulatedDetector:
    """Projected ground-truth boxes through a miss and false-positive model (seeded)."""

    def __init__(
        self,
        spec: CameraSpec,
        seed: int,
        config: SimulatedDetectorConfig | None = None,
        heads: Sequence[LightHead] = (),
        buildings: Obstacles | None = None,
    ) -> None:
        self.spec = spec
        self.config = config or SimulatedDetectorConfig()
        self.rng = random.Random(f"detector-{seed}")
        self.heads, self.buildings = tuple(heads), buildings
        self._head_xy = np.array([(h.x, h.y) for h in self.heads], dtype=float).reshape(-1, 2)

    def detect(self, image: np.ndarray, obs: Observation) -> tuple[Detection, ...]:
        found = []
        for actor in obs.actors:
            if actor.id in obs.occluded_ids:
                continue
            det = self._detect_one(actor, obs)
            if det is not None:
                found.append(det)
        found += self._lights(obs)
        found += self._false_positives(obs)
        return tuple(found)

    def _lights(self, obs: Observation) -> list[Detection]:
        """Heads facing the ego in range and in line of sight."""
        if not self.heads:
            return []
        e = obs.ego
        d2 = (self._head_xy[:, 0] - e.x) ** 2 + (self._head_xy[:, 1] - e.y) ** 2
        out = []
        for k in np.flatnonzero(d2 <= self.config.range_m**2).tolist():
            head = self.heads[k]
            if head_in_view(head, obs, self.buildings):
                det = self._detect_head(head, obs)
                if det is not None:
                    out.append(det)
        return out

    def _detect_head(self, head: LightHead, obs: Observation) -> Detection | None:
        projected = project_head(self.spec, obs, head)
        if projected is None:
            return None
        rect, share, distance = projected
        if min(rect[2] - rect[0], rect[3] - rect[1]) < 1.0:
            return None
        p = detection_probability(obs.weather, distance) * share
        if self.rng.random() >= p:
            return None
        confidence = min(max(p + self.rng.gauss(0.0, self.config.confidence_jitter), 0.05), 1.0)
        return Detection(ObjectClass.TRAFFIC_LIGHT, confidence, rect, head.key)

    def _detect_one(self, actor: ActorState, obs: Observation) -> Detection | None:
        c = self.config
        projected = project_box(self.spec, obs, actor)
        if projected is None:
            return None
        box, share, distance = projected
        if distance > c.range_m or min(box[2] - box[0], box[3] - box[1]) < c.min_box_px:
            return None
        p = detection_probability(obs.weather, distance) * share
        if self.rng.random() >= p:
            return None
        kind = ObjectClass.STATIC if actor.parked else actor.kind
        confidence = min(max(p + self.rng.gauss(0.0, c.confidence_jitter), 0.05), 1.0)
        return Detection(kind, confidence, self._jitter(box), actor.id)

    def _jitter(self, box: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
        s = self.config.box_jitter_frac
        w, h = box[2] - box[0], box[3] - box[1]
        g = self.rng.gauss
        u0, v0 = box[0] + g(0.0, s * w), box[1] + g(0.0, s * h)
        u1, v1 = box[2] + g(0.0, s * w), box[3] + g(0.0, s * h)
        return _clip_box((min(u0, u1), min(v0, v1), max(u0, u1), max(v0, v1)), self.spec)

    def _false_positives(self, obs: Observation) -> list[Detection]:
        c, w = self.config, obs.weather
        rate = c.false_positive_rate * (
            1.0 + c.false_positive_weather_gain * (w.precipitation / 100.0 + 1.0 - daylight(w))
        )
        out = []
        while self.rng.random() < rate and len(out) < 3:
            distance = self.rng.uniform(8.0, 40.0)
            lateral = self.rng.uniform(-4.0, 4.0)
            size = self.rng.uniform(0.6, 1.8)
            box = _ground_box(self.spec, distance, lateral, size)
            if box is not None:
                kind = self.rng.choice((ObjectClass.VEHICLE, ObjectClass.PEDESTRIAN))
                out.append(Detection(kind, self.rng.uniform(0.05, 0.35), box))
        return out


def to_ego(obs: Observation, x: float, y: float) -> tuple[float, float]:
    """Map-frame point in the ego frame (x forward, y left, origin under the ego centre)."""
    e = obs.ego
    dx, dy = x - e.x, y - e.y
    c, s = math.cos(e.yaw), math.sin(e.yaw)
    return c * dx + s * dy, -s * dx + c * dy


def box_points(
    obs: Observation, actor: ActorState, z0: float = 0.0, z1: float | None = None
) -> np.ndarray:
    """The 8 corners (8, 3) of an actor's 3D box in the ego frame (from z0 to z1, default its
    kind's height)."""
    x, y = to_ego(obs, actor.x, actor.y)
    yaw = actor.yaw - obs.ego.yaw
    c, s = math.cos(yaw), math.sin(yaw)
    hl, hw = actor.length_m / 2.0, actor.width_m / 2.0
    top = (
        HEIGHT_M.get(ObjectClass.STATIC if actor.parked else actor.kind, 1.5) if z1 is None else z1
    )
    corners = []
    for a, b in ((hl, hw), (hl, -hw), (-hl, -hw), (-hl, hw)):
        px, py = x + c * a - s * b, y + s * a + c * b
        corners += [(px, py, z0), (px, py, top)]
    return np.array(corners)


def project_box(
    spec: CameraSpec, obs: Observation, actor: ActorState, z0: float = 0.0, z1: float | None = None
) -> tuple[tuple[float, float, float, float], float, float] | None:
    """The actor's image box, the share of it inside the image, and its range from the camera;
    None when it is behind the camera or wholly outside the image."""
    pts = box_points(obs, actor, z0, z1)
    uv, depth = spec.project(pts)
    if (depth <= 0.3).any():
        return None
    raw = (
        float(uv[:, 0].min()),
        float(uv[:, 1].min()),
        float(uv[:, 0].max()),
        float(uv[:, 1].max()),
    )
    clipped = _clip_box(raw, spec)
    area = (raw[2] - raw[0]) * (raw[3] - raw[1])
    inside = (clipped[2] - clipped[0]) * (clipped[3] - clipped[1])
    if area <= 0.0 or inside <= 0.0:
        return None
    centre = pts.mean(axis=0)
    distance = math.hypot(centre[0] - spec.x_m, centre[1] - spec.y_m)
    return clipped, inside / area, distance


def head_in_view(head: LightHead, obs: Observation, buildings: Obstacles | None = None) -> bool:
    """Whether a light head's lamps face the ego (within 60 deg) and no building hides it."""
    e = obs.ego
    if math.cos(head.yaw - e.yaw - math.pi) < 0.5:
        return False  # its lamps face another approach
    return buildings is None or not buildings.blocks((e.x, e.y), (head.x, head.y))


def project_head(
    spec: CameraSpec, obs: Observation, head: LightHead
) -> tuple[tuple[float, float, float, float], float, float] | None:
    """:func:`project_box` of a traffic-light head's housing."""
    depth, width, height = LIGHT_HEAD_M
    box = ActorState(
        head.key, ObjectClass.TRAFFIC_LIGHT, head.x, head.y, head.yaw, 0.0, depth, width
    )
    return project_box(spec, obs, box, LIGHT_POLE_M - height, LIGHT_POLE_M)


def _ground_box(
    spec: CameraSpec, distance: float, lateral: float, size: float
) -> tuple[float, float, float, float] | None:
    pts = np.array(
        [(distance, lateral - size / 2, 0.0), (distance, lateral + size / 2, 1.5 * size)]
    )
    uv, depth = spec.project(pts)
    if (depth <= 0.3).any():
        return None
    box = _clip_box(
        (
            float(uv[:, 0].min()),
            float(uv[:, 1].min()),
            float(uv[:, 0].max()),
            float(uv[:, 1].max()),
        ),
        spec,
    )
    return box if box[2] > box[0] and box[3] > box[1] else None


def _clip_box(
    box: tuple[float, float, float, float], spec: CameraSpec
) -> tuple[float, float, float, float]:
    w, h = float(spec.width), float(spec.height)
    return (
        min(max(box[0], 0.0), w),
        min(max(box[1], 0.0), h),
        min(max(box[2], 0.0), w),
        min(max(box[3], 0.0), h),
    )


# --- YOLO11 -------------------------------------------------------------------------------

_YOLO_CLASSES = {  # COCO names and the names `asildrive perception dataset` writes
    "car": ObjectClass.VEHICLE,
    "truck": ObjectClass.VEHICLE,
    "bus": ObjectClass.VEHICLE,
    "motorcycle": ObjectClass.CYCLIST,
    "vehicle": ObjectClass.VEHICLE,
    "person": ObjectClass.PEDESTRIAN,
    "pedestrian": ObjectClass.PEDESTRIAN,
    "bicycle": ObjectClass.CYCLIST,
    "cyclist": ObjectClass.CYCLIST,
    "traffic light": ObjectClass.TRAFFIC_LIGHT,
    "traffic_light": ObjectClass.TRAFFIC_LIGHT,
}


class YoloDetector:
    """Ultralytics YOLO11 on the camera image (CPU), user-supplied weights."""

    def __init__(self, weights: Path, min_confidence: float = 0.25) -> None:
        check_detector("yolo", weights)
        from ultralytics import YOLO  # optional extra, imported only when asked for

        self.model = YOLO(str(weights))
        self.min_confidence = min_confidence

    def detect(self, image: np.ndarray, obs: Observation) -> tuple[Detection, ...]:
        result = self.model.predict(image[:, :, ::-1], verbose=False, conf=self.min_confidence)[0]
        names = result.names
        out = []
        for xyxy, conf, cls in zip(
            result.boxes.xyxy.tolist(),
            result.boxes.conf.tolist(),
            result.boxes.cls.tolist(),
            strict=True,
        ):
            kind = _YOLO_CLASSES.get(str(names[int(cls)]).lower())
            if kind is not None:
                out.append(Detection(kind, float(conf), tuple(float(v) for v in xyxy)))
        return tuple(out)


def check_detector(name: str, weights: Path | None = None) -> None:
    """Raise :class:`DetectorError` with one line when ``name`` cannot run here: an unknown
    name, the YOLO extra not installed, its weights not given or missing. Loads nothing."""
    if name not in DETECTOR_NAMES:
        raise DetectorError(
            f"unknown detector {name!r}; choose one of: {', '.join(DETECTOR_NAMES)}"
        )
    if name != "yolo":
        return
    try:
        import ultralytics  # noqa: F401
    except ImportError as exc:
        raise DetectorError(YOLO_INSTALL_HINT) from exc
    if weights is None:
        raise DetectorError("the YOLO detector needs --yolo-weights FILE.pt")
    if not weights.is_file():
        raise DetectorError(f"no such YOLO weights file: {weights}")


def make_detector(
    name: str,
    spec: CameraSpec,
    seed: int,
    weights: Path | None = None,
    heads: Sequence[LightHead] = (),
    buildings: Obstacles | None = None,
) -> Detector:
    """The detector called ``name`` (one of :data:`DETECTOR_NAMES`); the simulated one needs
    the scene's light heads and buildings to find traffic lights."""
    check_detector(name, weights)
    if name == "simulated":
        return SimulatedDetector(spec, seed, heads=heads, buildings=buildings)
    return YoloDetector(weights)  # type: ignore[arg-type]  # check_detector: weights given
