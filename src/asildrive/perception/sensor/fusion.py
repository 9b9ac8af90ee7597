"""Sensor-mode perception: the camera image and the LiDAR cloud -> the same PerceptionState.

Per tick (Section 3.1 of the paper):

1. lanes: edges + a 2nd-order fit on the bird's-eye view (``lanes.LaneDetector``) give centre
   offset, curvature, heading and a confidence. Fallback where no markings are found (junction
   interiors, a dropped camera): the map's lane geometry at the localised pose (what a map +
   localisation stack would give), its confidence capped at ``map_lane_confidence``; the trace
   says which source was used;
2. markings (``markings.MarkingDetector``): crosswalk and stop line ahead and their distances,
   the lane width; the junction's topology (approach, control, exits) is the map's. The
   crosswalks seen are remembered at their place (``CrosswalkMemory``) while the car drives
   over and past them, out of the camera's view, so that a walker on one beside or behind the
   front is still on a crosswalk for the objects;
3. objects: the detector's boxes (simulated or YOLO11) with ranges from LiDAR clusters, lane
   relations against the detected lane, speeds from a tracker (``objects.ObjectFusion``); the
   road-user clusters no box explains, at every bearing within the 30 m near field (beside and
   behind the car too), as LiDAR-only objects classed by their track or their size;
4. traffic light: the colour read inside the detected light's box (``lights.classify_light``);
   which light governs the ego and its stop line are the map's; without a readable light the
   state is unknown (the rules treat that with caution);
5. free space: LiDAR ground removal, clustering and the front / front-left / front-right
   sector distances (``lidar.LidarProcessor``); with the LiDAR out, from the camera objects;
6. health: faults as the rig delivered them, and ``L_perception`` = the weather's + the missing
   lane evidence (``lane_limitation_weight * (1 - lane confidence)``) + ``fault_limitation`` per
   fault, capped at 1.
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any, ClassVar

from asildrive.messages import (
    IntersectionInfo,
    LaneGeometry,
    ObjectClass,
    PerceptionState,
    SensorFault,
    SensorHealth,
    TrafficLightInfo,
    TrafficLightState,
    Visibility,
    WeatherTrend,
)
from asildrive.numeric import clamp
from asildrive.perception.base import PerceptionOptions, planned_path
from asildrive.perception.privileged import PrivilegedConfig
from asildrive.perception.sensor.detector import Detection, Detector, make_detector
from asildrive.perception.sensor.lanes import LaneDetector
from asildrive.perception.sensor.lidar import LidarProcessor, LidarResult
from asildrive.perception.sensor.lights import classify_light
from asildrive.perception.sensor.markings import MarkingDetector
from asildrive.perception.sensor.objects import FusedObject, ObjectFusion
from asildrive.world.base import Observation
from asildrive.world.sensors.rig import SensorRig
from asildrive.world.sensors.spec import SensorFrame
from asildrive.world.weather import lidar_range_m, perception_limitation, visibility_range_m


@dataclasses.dataclass(frozen=True)
class SensorFusionConfig:
    min_lane_confidence: float = 0.35  # below: the map's lane geometry is used
    map_lane_confidence: float = 0.5  # the confidence reported for the map fallback
    lane_limitation_weight: float = 0.3
    fault_limitation: float = PrivilegedConfig.fault_limitation  # as in privileged mode
    delay_s: float = PrivilegedConfig.delay_s  # delayed-data fault: age of the data
    camera_range_m: float = 80.0  # free space from camera objects when the LiDAR is out
    light_range_m: float = 60.0  # a governing light farther than this is not read
    light_hold_ticks: int = 30  # a definite colour is kept this long while the head is unread
    crosswalk_behind_m: float = 6.0  # a remembered crosswalk is forgotten this far behind the
    # ego's centre (the crosswalk oracle judges walkers within 3 m + half a car's length of it)
    crosswalk_aside_m: float = 15.0  # ... or this far to its side (the car turned away)


@dataclasses.dataclass
class CrosswalkMemory:
    """The crosswalks the camera saw, each kept at its place in the world while the car drives
    over and past it (the camera sees a crosswalk only ahead of the bumper; entering a junction
    the far crosswalk comes into view while the near one is under the car)."""

    behind_m: float = SensorFusionConfig.crosswalk_behind_m
    aside_m: float = SensorFusionConfig.crosswalk_aside_m
    points: list[tuple[float, float]] = dataclasses.field(default_factory=list)

    SAME_M: ClassVar[float] = 4.0  # a sighting this near a remembered crosswalk is that one
    KEPT: ClassVar[int] = 4  # at most this many (the arms of a junction)

    def update(self, seen_m: float | None, x: float, y: float, yaw: float) -> tuple[float, ...]:
        """The middles of the crosswalks seen and remembered, along the ego's heading from its
        centre (negative: behind it), nearest first; ``seen_m``: the one seen now, if any."""
        c, s = math.cos(yaw), math.sin(yaw)
        if seen_m is not None and math.isfinite(seen_m):
            px, py = x + seen_m * c, y + seen_m * s
            kept = [p for p in self.points if math.hypot(p[0] - px, p[1] - py) > self.SAME_M]
            self.points = [*kept, (px, py)][-self.KEPT :]
        out, kept = [], []
        for px, py in self.points:
            dx, dy = px - x, py - y
            along, aside = dx * c + dy * s, -dx * s + dy * c
            if along >= -self.behind_m and abs(aside) <= self.aside_m:  # NaN: forgotten too
                kept.append((px, py))
                out.append(along)
        self.points = kept
        return tuple(sorted(out, key=abs))


class SensorPerception:
    """One per episode; seeded through its rig and detector."""

    def __init__(
        self,
        rig: SensorRig,
        detector: Detector,
        config: SensorFusionConfig | None = None,
    ) -> None:
        self.rig, self.detector = rig, detector
        self.config = config or SensorFusionConfig()
        spec = rig.camera_spec
        self.lanes = LaneDetector(spec)
        self.markings = MarkingDetector(spec)
        self.lidar = LidarProcessor(rig.lidar.spec)
        self.objects = ObjectFusion(spec)
        self.seen_ids: tuple[str, ...] = ()
        self.last_trace: dict[str, Any] | None = None
        self.last_frame: SensorFrame | None = None
        self.perception_ms = 0.0  # wall time of the last perceive() after the capture
        self.stage_ms: dict[str, float] = {}  # ... and of its stages
        self._light_hold: tuple[TrafficLightState, int] | None = None  # last colour, its tick
        c = self.config
        self.crosswalks = CrosswalkMemory(c.crosswalk_behind_m, c.crosswalk_aside_m)

    @classmethod
    def for_world(cls, world: Any, seed: int, options: PerceptionOptions) -> SensorPerception:
        rig = SensorRig.for_map(world.map_view, seed)
        detector = make_detector(
            options.detector,
            rig.camera_spec,
            seed,
            options.yolo_weights,
            heads=rig.camera.scene.lights,
            buildings=world.map_view.buildings,
        )
        return cls(rig, detector)

    def perceive(self, obs: Observation) -> PerceptionState:
        """The backend's own frame when it delivers one, else the rig's rendering of ``obs``."""
        frame = obs.sensors if obs.sensors is not None else self.rig.capture(obs)
        self.last_frame = frame  # what the sensors delivered this tick (--record-sensors)
        t0 = time.perf_counter()
        state = self.process(frame, obs)
        self.perception_ms = (time.perf_counter() - t0) * 1000.0
        return state

    def process(self, frame: SensorFrame, obs: Observation) -> PerceptionState:
        """Perception proper: everything after the sensors delivered ``frame``."""
        c, w = self.config, obs.weather
        faults = tuple(obs.faults)
        image = frame.camera
        clock = _Clock()
        lane, lane_source, lane_raw = self._lane(image, obs)
        clock.lap("lanes")
        marks = self.markings.detect(image, lane_raw) if image is not None else None
        clock.lap("markings")
        cloud = frame.lidar
        path = planned_path(obs)
        lidar = self.lidar.process(cloud, lane.curvature_1pm, path) if cloud is not None else None
        clock.lap("lidar")
        detections = self.detector.detect(image, obs) if image is not None else ()
        clock.lap("detector")
        crosswalk = _crosswalk_distance(marks)
        e = obs.ego
        known = self.crosswalks.update(crosswalk, e.x, e.y, e.yaw)  # also those under the car
        fused = self.objects.fuse(detections, lidar.clusters if lidar else None, lane, obs, known)
        self.seen_ids = tuple(sorted({f.actor_id for f in fused if f.actor_id}))
        light, light_trace = self._light(image, detections, obs, marks)
        front = self._free_space(lidar, fused, obs)
        limitation = clamp(
            perception_limitation(w)
            + c.lane_limitation_weight * (1.0 - lane.confidence)
            + c.fault_limitation * len(faults),
            0.0,
            1.0,
        )
        delay = c.delay_s if SensorFault.DELAYED_DATA in faults else 0.0
        self.last_trace = _trace(
            lane_source, lane_raw, marks, lidar, fused, detections, light_trace
        )
        state = PerceptionState(
            timestamp_s=max(obs.time_s - delay, 0.0),
            ego_speed_kmh=obs.ego.speed_mps * 3.6,
            objects=tuple(f.obj for f in fused),
            front_distance_m=front[0],
            front_left_distance_m=front[1],
            front_right_distance_m=front[2],
            lane=lane,
            intersection=self._intersection(obs, marks, crosswalk),
            traffic_light=light,
            environment=w.to_environment(WeatherTrend(obs.weather_trend)),
            visibility=Visibility(visibility_range_m(w), obs.cross_traffic_observable),
            road=obs.road,
            sensors=SensorHealth(faults, limitation),
            path=path,
        )
        clock.lap("lights_fusion")
        self.stage_ms = clock.laps
        return state

    # --- parts -----------------------------------------------------------------------------

    def _lane(self, image: Any, obs: Observation) -> tuple[LaneGeometry, str, Any]:
        c = self.config
        estimate = self.lanes.detect(image) if image is not None else None
        if estimate is not None and estimate.confidence >= c.min_lane_confidence:
            return estimate.to_geometry(), "camera", estimate
        prior = obs.lane
        geometry = dataclasses.replace(
            prior, confidence=min(prior.confidence, c.map_lane_confidence)
        )
        return geometry, "map", estimate

    def _light(
        self,
        image: Any,
        detections: tuple[Detection, ...],
        obs: Observation,
        marks: Any,
    ) -> tuple[TrafficLightInfo, dict[str, Any]]:
        """The governing light's colour from the image; a definite colour is held for
        ``light_hold_ticks`` while the head goes unread (a missed detection, rain, the head
        leaving the image's top edge near the line)."""
        governing = obs.traffic_light  # the map: which light, and its stop line
        if (
            governing.state is TrafficLightState.NONE
            or governing.distance_m > self.config.light_range_m
        ):
            self._light_hold = None
            return TrafficLightInfo(), {"read": "none"}
        distance = governing.distance_m
        seen = _stop_distance(marks, obs)
        if seen is not None and abs(seen - distance) < 5.0:
            distance = seen  # the painted line, measured
        state, trace = self._read_light(image, detections, obs)
        if state not in (TrafficLightState.UNKNOWN, TrafficLightState.NONE):
            self._light_hold = (state, obs.tick)
        elif self._light_hold and obs.tick - self._light_hold[1] <= self.config.light_hold_ticks:
            state = self._light_hold[0]
            trace["held_from_tick"] = self._light_hold[1]
        return TrafficLightInfo(state, distance), trace

    def _read_light(
        self, image: Any, detections: tuple[Detection, ...], obs: Observation
    ) -> tuple[TrafficLightState, dict[str, Any]]:
        lights = [d for d in detections if d.kind is ObjectClass.TRAFFIC_LIGHT]
        if image is None or not lights:
            return TrafficLightState.UNKNOWN, {"read": "unseen"}
        target = _governing_box(lights, obs)
        reading = classify_light(image, target.box)
        trace = {
            "read": reading.state.value,
            "confidence": round(reading.confidence, 3),
            "votes": list(reading.votes),
            "box": [round(v, 1) for v in target.box],
        }
        return reading.state, trace

    def _free_space(
        self, lidar: LidarResult | None, fused: tuple[FusedObject, ...], obs: Observation
    ) -> tuple[float, float, float]:
        if lidar is not None:
            return lidar.front_distance_m, lidar.front_left_distance_m, lidar.front_right_distance_m
        reach = min(lidar_range_m(obs.weather), self.config.camera_range_m)
        front = left = right = reach
        corridor = self.lidar.config.sectors.corridor_half_width_m  # the privileged sectors'
        side = corridor + self.lidar.config.sectors.side_sector_width_m
        for f in fused:  # the camera's objects stand in, coarsely
            if abs(f.y_m) <= corridor:
                front = min(front, f.obj.distance_m)
            elif 0 < f.y_m <= side:
                left = min(left, f.obj.distance_m)
            elif -side <= f.y_m < 0:
                right = min(right, f.obj.distance_m)
        return front, left, right

    def _intersection(
        self, obs: Observation, marks: Any, crosswalk: float | None
    ) -> IntersectionInfo:
        prior = obs.intersection  # the map: approach, control, exits
        distance = prior.distance_m
        seen = _stop_distance(marks, obs) if prior.approaching else None
        if seen is not None and abs(seen - distance) < 5.0:
            distance = seen
        return dataclasses.replace(
            prior,
            distance_m=distance,
            crosswalk_ahead=crosswalk is not None,
            crosswalk_distance_m=100.0
            if crosswalk is None
            else min(_crosswalk_near(marks, obs), 100.0),
        )


class _Clock:
    """Wall time per perception stage (bench figures; never written to the trace)."""

    def __init__(self) -> None:
        self.laps: dict[str, float] = {}
        self._t = time.perf_counter()

    def lap(self, name: str) -> None:
        now = time.perf_counter()
        self.laps[name] = (now - self._t) * 1000.0
        self._t = now


def _stop_distance(marks: Any, obs: Observation) -> float | None:
    """The detected stop line's distance in the world's convention (front bumper to the lane
    end), None when none was seen."""
    if marks is None or not marks.stop_line:
        return None
    return max(marks.stop_distance_m(obs.ego.length_m / 2.0), 0.0)


def _crosswalk_near(marks: Any, obs: Observation) -> float:
    """The seen crosswalk's near edge in the world's convention (from the front bumper; 0 on
    it): ``IntersectionInfo.crosswalk_distance_m``."""
    return max(marks.crosswalk_near_m - obs.ego.length_m / 2.0, 0.0)


def _crosswalk_distance(marks: Any) -> float | None:
    """The seen crosswalk's middle from the ego origin (the objects' on-crosswalk test)."""
    if marks is None or not marks.crosswalk:
        return None
    return float(marks.crosswalk_m)


def _governing_box(lights: list[Detection], obs: Observation) -> Detection:
    """The detected head the ego obeys. The map links lights to lanes: the head whose stop
    line is nearest to the point of the planned path at the governing light's distance; a
    detector without map links (YOLO) gives the largest box right of the image centre."""
    keyed = {li.id: (li.x, li.y) for li in obs.lights}
    linked = [d for d in lights if d.actor_id in keyed]
    if linked and obs.path:
        tx, ty = _path_point(obs, obs.traffic_light.distance_m + obs.ego.length_m / 2.0)
        return min(
            linked,
            key=lambda d: (keyed[d.actor_id][0] - tx) ** 2 + (keyed[d.actor_id][1] - ty) ** 2,
        )
    return max(lights, key=lambda d: (d.box[2] - d.box[0]) * (d.box[3] - d.box[1]))


def _path_point(obs: Observation, along_m: float) -> tuple[float, float]:
    """The planned path's point ``along_m`` ahead of the ego centre (its end if shorter)."""
    px, py = obs.ego.x, obs.ego.y
    travelled = 0.0
    for x, y in obs.path:
        travelled += math.hypot(x - px, y - py)
        px, py = x, y
        if travelled >= along_m:
            break
    return px, py


def _trace(
    lane_source: str,
    lane_raw: Any,
    marks: Any,
    lidar: LidarResult | None,
    fused: tuple[FusedObject, ...],
    detections: tuple[Detection, ...],
    light: dict[str, Any],
) -> dict[str, Any]:
    """What each module measured this tick (the ``sensor`` key of the trace line)."""
    return {
        "lane": {
            "source": lane_source,
            "camera": None if lane_raw is None else lane_raw.to_trace(),
        },
        "markings": None if marks is None else marks.to_trace(),
        "lidar": None
        if lidar is None
        else {
            "front_m": round(lidar.front_distance_m, 2),
            "front_left_m": round(lidar.front_left_distance_m, 2),
            "front_right_m": round(lidar.front_right_distance_m, 2),
            "range_m": round(lidar.range_m, 1),
            "clusters": len(lidar.clusters),
            "obstacle_points": lidar.obstacle_points,
        },
        "detections": len(detections),
        "objects": [
            {
                "id": f.actor_id,
                "range_source": f.range_source,
                "x": round(f.x_m, 2),
                "y": round(f.y_m, 2),
                **({} if f.range_source != "lidar_only" else {"kind_source": f.kind_source}),
            }
            for f in fused
        ],
        "light": light,
    }
