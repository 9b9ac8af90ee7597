"""Privileged perception: ground truth -> PerceptionState through a documented noise and miss model.

Model (numbers in :class:`PrivilegedConfig`):

- An actor is *seen* when it is within the camera range of the weather and within 100 deg of the
  heading (a front camera with side coverage), not occluded (line of
  sight from the ego's front bumper blocked by a building or a parked / standing vehicle), and
  a draw succeeds with the weather's detection probability at its distance
  (``asildrive.world.weather.detection_probability``: falls with distance, rain, fog, night).
- Once seen, an object is *tracked*: it stays reported for ``track_hold_ticks`` while it is in
  range and in line of sight, without new detection draws (then it must be re-acquired), as a
  tracker behind a detector would hold it.
- A seen object's range, bearing and closing speed get Gaussian noise whose size grows with
  distance and with the perception limitation of the weather; its confidence is the detection
  probability, jittered.
- Free space ahead (front / front-left / front-right) is LiDAR-like: the nearest actor body in
  each sector of the ego frame (the sectors bent along the lane's curvature ahead), parked cars
  always and moving actors when in line of sight, within the LiDAR range of the weather;
  nothing there reads as that range.
- Faults: camera dropout or a frozen camera removes object detections, reads the light as
  unknown and halves lane confidence; LiDAR dropout leaves free space to the camera (3x noise);
  delayed data ages the timestamp by ``delay_s``. Each active fault adds to the perception
  limitation.
- The perception limitation ``L_perception`` is the weather's plus ``occlusion_weight`` times the
  share of nearby actors hidden, plus ``fault_limitation`` per fault, capped at 1.
"""

from __future__ import annotations

import dataclasses
import math
import random

import numpy as np

from asildrive.messages import (
    DetectedObject,
    LaneRelation,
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
from asildrive.world.actors import columns, front_bumper
from asildrive.world.base import ActorState, Observation
from asildrive.world.weather import (
    camera_range_m,
    detection_probability,
    lidar_range_m,
    perception_limitation,
    visibility_range_m,
)

CAMERA_FAULTS = (SensorFault.CAMERA_DROPOUT, SensorFault.CAMERA_FROZEN)
LIDAR_FAULTS = (SensorFault.LIDAR_DROPOUT, SensorFault.LIDAR_FROZEN)


@dataclasses.dataclass(frozen=True)
class PrivilegedConfig:
    distance_noise_frac: float = 0.01  # sigma = frac * d (clear weather) ...
    distance_noise_floor_m: float = 0.05  # ... + floor
    noise_limitation_gain: float = 3.0  # sigma *= 1 + gain * L_perception
    bearing_noise_deg: float = 0.5
    speed_noise_mps: float = 0.15
    confidence_jitter: float = 0.03
    corridor_half_width_m: float = 1.3  # |y| of the front sector (ego half width + margin)
    side_sector_width_m: float = 3.5  # lateral extent of the front-left / front-right sectors
    side_sector_range_m: float = 30.0
    occlusion_weight: float = 0.3  # L_perception added at 100 % of nearby actors hidden
    fault_limitation: float = 0.35  # L_perception added per active fault
    delay_s: float = 0.2  # delayed-data fault: age of the data
    near_m: float = 40.0  # actors this close count for the occlusion share
    track_hold_ticks: int = 20  # a detected object stays tracked this long while in view
    camera_fov_half_deg: float = 100.0  # objects beyond this bearing are not reported


class PrivilegedPerception:
    """Seeded: the same observation sequence and seed give the same states."""

    def __init__(self, seed: int, config: PrivilegedConfig | None = None) -> None:
        self.config = config or PrivilegedConfig()
        self.rng = random.Random(f"perception-{seed}")
        self._frozen: tuple[DetectedObject, ...] = ()
        self._tracks: dict[str, int] = {}  # actor id -> tick it was (re)acquired
        self.seen_ids: tuple[str, ...] = ()  # ground-truth ids behind the last detections

    def perceive(self, obs: Observation) -> PerceptionState:
        c, w = self.config, obs.weather
        faults = obs.faults
        camera_ok = not any(f in faults for f in CAMERA_FAULTS)
        self.seen_ids = ()
        objects = self._detect(obs) if camera_ok else ()
        if SensorFault.CAMERA_FROZEN in faults:
            objects = self._frozen
        elif camera_ok:
            self._frozen = objects
        lidar_ok = not any(f in faults for f in LIDAR_FAULTS)
        front = self._free_space(obs, lidar_ok or camera_ok, 1.0 if lidar_ok else 3.0)
        limitation = self._limitation(obs)
        lane = dataclasses.replace(
            obs.lane,
            confidence=obs.lane.confidence * (1.0 if camera_ok else 0.5) * (1.0 - 0.5 * limitation),
        )
        light = (
            obs.traffic_light
            if camera_ok
            else TrafficLightInfo(TrafficLightState.UNKNOWN, obs.traffic_light.distance_m)
        )
        delay = c.delay_s if SensorFault.DELAYED_DATA in faults else 0.0
        return PerceptionState(
            timestamp_s=max(obs.time_s - delay, 0.0),
            ego_speed_kmh=obs.ego.speed_mps * 3.6,
            objects=objects,
            front_distance_m=front[0],
            front_left_distance_m=front[1],
            front_right_distance_m=front[2],
            lane=lane,
            intersection=obs.intersection,
            traffic_light=light,
            environment=w.to_environment(WeatherTrend(obs.weather_trend)),
            visibility=Visibility(visibility_range_m(w), obs.cross_traffic_observable),
            road=obs.road,
            sensors=SensorHealth(tuple(faults), limitation),
        )

    # --- objects ---------------------------------------------------------------------------

    def _detect(self, obs: Observation) -> tuple[DetectedObject, ...]:
        w = obs.weather
        rel = _relative(obs)
        candidates = np.flatnonzero(
            (rel.distance <= camera_range_m(w))
            & (np.abs(rel.bearing) <= self.config.camera_fov_half_deg)
            & ~rel.occluded
        )
        sigma_gain = 1.0 + self.config.noise_limitation_gain * perception_limitation(w)
        found, tracks = [], {}
        for i in candidates.tolist():
            actor = obs.actors[i]
            distance = float(rel.distance[i])
            p = detection_probability(w, distance)
            acquired = self._tracks.get(actor.id)
            if acquired is not None and obs.tick - acquired <= self.config.track_hold_ticks:
                tracks[actor.id] = acquired  # still tracked
            elif self.rng.random() < p:
                tracks[actor.id] = obs.tick  # (re-)acquired by the detector
            else:
                continue
            found.append(self._noisy(actor, rel, i, p, sigma_gain, obs))
        self._tracks = tracks  # out of view or missed: the track is lost
        self.seen_ids = tuple(tracks)
        return tuple(found)

    def _noisy(
        self,
        actor: ActorState,
        rel: _Relative,
        i: int,
        p: float,
        gain: float,
        obs: Observation,
    ) -> DetectedObject:
        c, g = self.config, self.rng.gauss
        distance, bearing, closing = (float(v[i]) for v in (rel.distance, rel.bearing, rel.closing))
        sigma = (c.distance_noise_frac * distance + c.distance_noise_floor_m) * gain
        lane = obs.relations.get(actor.id, LaneRelation.UNKNOWN)
        return DetectedObject(
            kind=ObjectClass.STATIC if actor.parked else actor.kind,
            confidence=clamp(p + g(0.0, c.confidence_jitter), 0.05, 1.0),
            distance_m=max(distance + g(0.0, sigma), 0.0),
            closing_speed_mps=closing + g(0.0, c.speed_noise_mps * gain),
            bearing_deg=clamp(bearing + g(0.0, c.bearing_noise_deg * gain), -180.0, 180.0),
            lane=lane,
            on_crosswalk=lane is LaneRelation.CROSSING and actor.kind is ObjectClass.PEDESTRIAN,
            speed_mps=max(actor.speed_mps + g(0.0, c.speed_noise_mps), 0.0),
        )

    # --- free space ------------------------------------------------------------------------

    def _free_space(
        self, obs: Observation, any_sensor: bool, noise: float
    ) -> tuple[float, float, float]:
        reach = lidar_range_m(obs.weather)
        if not any_sensor:
            return reach, reach, reach  # blind: the watchdog and faults take over
        front, left, right = sector_distances(obs, self.config, reach)
        sigma = 0.03 * noise
        return tuple(
            clamp(v + self.rng.gauss(0.0, sigma), 0.0, reach) if v < reach else reach
            for v in (front, left, right)
        )  # type: ignore[return-value]

    def _limitation(self, obs: Observation) -> float:
        c = self.config
        rel = _relative(obs)
        near = rel.centre_range <= c.near_m
        count = int(near.sum())
        hidden = int((near & rel.occluded).sum()) / count if count else 0.0
        total = (
            perception_limitation(obs.weather)
            + c.occlusion_weight * hidden
            + c.fault_limitation * len(obs.faults)
        )
        return clamp(total, 0.0, 1.0)


def sector_distances(
    obs: Observation, config: PrivilegedConfig, reach: float
) -> tuple[float, float, float]:
    """True nearest body ahead in the front / front-left / front-right sectors (from the front
    bumper; the sectors bent along the lane's arc ahead); ``reach`` where a sector is empty.
    Parked cars count always, moving actors when in line of sight."""
    if not obs.actors:
        return reach, reach, reach
    rel = _relative(obs)
    x, y, half_w = _ego_frame(obs)
    counted = (~rel.occluded | columns(obs.actors).parked) & (x > 0.0)
    y = y - 0.5 * obs.lane.curvature_1pm * x * x
    c = config
    ahead = counted & (np.abs(y) <= c.corridor_half_width_m + half_w)
    side = counted & ~ahead & (x <= c.side_sector_range_m)
    width = c.side_sector_width_m + 1.3
    left = side & (y - half_w > 0) & (y - half_w <= width)
    right = side & ~left & (-y - half_w > 0) & (-y - half_w <= width)
    radial = np.hypot(x, y)
    return (
        min(reach, float(x[ahead].min())) if ahead.any() else reach,
        min(reach, float(radial[left].min())) if left.any() else reach,
        min(reach, float(radial[right].min())) if right.any() else reach,
    )


@dataclasses.dataclass(frozen=True)
class _Relative:
    """Every actor of one observation relative to the ego's front bumper (arrays)."""

    distance: np.ndarray  # from the front bumper to the actor's nearest extent (approx.)
    centre_range: np.ndarray  # from the front bumper to the actor's centre
    bearing: np.ndarray  # [deg], > 0 left
    closing: np.ndarray  # [m/s], > 0 approaching
    occluded: np.ndarray  # bool: not in line of sight


_relative_cache: list = [None, None]  # the last observation's: read by detection and free space


def _relative(obs: Observation) -> _Relative:
    if _relative_cache[0] is obs:
        return _relative_cache[1]
    e, cols = obs.ego, columns(obs.actors)
    fx, fy = front_bumper(e)
    dx, dy = cols.x - fx, cols.y - fy
    rng = np.hypot(dx, dy)
    bearing = np.degrees(np.arctan2(dy, dx) - e.yaw)
    bearing = (bearing + 180.0) % 360.0 - 180.0
    rvx = cols.speed * np.cos(cols.yaw) - e.speed_mps * math.cos(e.yaw)
    rvy = cols.speed * np.sin(cols.yaw) - e.speed_mps * math.sin(e.yaw)
    safe = np.where(rng > 1e-6, rng, 1.0)
    closing = np.where(rng > 1e-6, -(dx * rvx + dy * rvy) / safe, 0.0)
    occluded = np.array([a.id in obs.occluded_ids for a in obs.actors], dtype=bool)
    rel = _Relative(np.maximum(rng - cols.length / 2.0, 0.0), rng, bearing, closing, occluded)
    _relative_cache[0], _relative_cache[1] = obs, rel
    return rel


def _ego_frame(obs: Observation) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Actors' nearest x ahead of the front bumper, their lateral y, and half widths there."""
    e, cols = obs.ego, columns(obs.actors)
    fx, fy = front_bumper(e)
    dx, dy = cols.x - fx, cols.y - fy
    c, s = math.cos(e.yaw), math.sin(e.yaw)
    x, y = c * dx + s * dy, -s * dx + c * dy
    rel_yaw = cols.yaw - e.yaw
    ac, as_ = np.abs(np.cos(rel_yaw)), np.abs(np.sin(rel_yaw))
    half_l = (ac * cols.length + as_ * cols.width) / 2
    half_w = (as_ * cols.length + ac * cols.width) / 2
    return x - half_l, y, half_w
