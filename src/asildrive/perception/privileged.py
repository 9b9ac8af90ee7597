"""Privileged perception: ground truth -> PerceptionState through a documented noise and miss model.

Model (numbers in :class:`PrivilegedConfig`):

- An actor is *seen* by the camera when it is within the camera range of the weather and within
  ``camera_fov_half_deg`` (100 deg) of the heading (a front camera with side coverage), not
  occluded (line of sight from the ego's front bumper blocked by a building or a parked /
  standing vehicle), and a draw succeeds with the weather's detection probability at its
  distance (``asildrive.world.weather.detection_probability``: falls with distance, rain, fog,
  night).
- The roof LiDAR (360 deg, :class:`asildrive.world.sensors.spec.LidarSpec`) adds a *near field*:
  an actor at any bearing within ``near_field_m`` (30 m, measured as ``distance_m``: from the
  front bumper, i.e. about 25 m behind the rear bumper) and within the LiDAR range of the
  weather is seen when it is not occluded and a draw succeeds with the LiDAR's detection
  probability ``lidar_detection_base * (1 - lidar_dropout(weather))`` (an active sensor: no
  night penalty, but rain and fog scatter its returns), from draws of its own (the camera's
  objects get the same draws and noise as without the near field). Inside the camera's view
  and range the camera's rule and probability hold; the near field covers the rest (beside,
  behind, and ahead beyond the camera's range in a storm). The world judges occlusion only
  inside the camera's field of view (``WorldConfig.camera_fov_half_deg``); beyond it an actor
  is occluded when a standing vehicle's body is on the line from the LiDAR mount (buildings
  are not judged there: within 30 m beside and behind the car they rarely stand between it and
  a road user).
  30 m is the sensor mode's LiDAR-only range (``ObjectFusionConfig.lidar_only_range_m``): both
  modes report the same near field. A car returns points at every bearing within it; a walker,
  with the LiDAR's 4.1 deg azimuth step, is hit in every scan only within about 7 m (in some
  scans beyond), which the detection draw and the tracker stand in for. Reporting all 50 m of
  the LiDAR's reach behind the car would add followers and walkers far behind, which no
  decision needs.
- Bearing and distance keep their convention at every bearing: the bearing is that of the
  actor's centre seen from the ego's front bumper (> 0 left, up to +-180: straight behind is
  180), the distance is from the front bumper to the actor's centre less half the actor's
  length (its nearest extent for an actor in line with the bumper, an approximation beside
  the car); an actor behind is thus at least the ego's length away.
- Once seen, an object is *tracked*: it stays reported for ``track_hold_ticks`` while it is in
  range and in line of sight, without new detection draws (then it must be re-acquired), as a
  tracker behind a detector would hold it.
- A seen object's range, bearing and closing speed get Gaussian noise whose size grows with
  distance and with the perception limitation of the weather; its confidence is the detection
  probability, jittered. A moving object's direction of travel (relative to the ego) is
  reported with 3 deg noise; a standing one's is unknown (None).
- Free space ahead (front / front-left / front-right) is LiDAR-like: the nearest actor body in
  each sector along the planned path (``asildrive.corridor``: the front sector is the corridor
  the ego will drive, through a turn too; the lane's arc without a path), parked cars
  always and moving actors when in line of sight, within the LiDAR range of the weather;
  nothing there reads as that range. A body over the front corridor at the front corner (past
  the bumper line, or within ``corner_band_m`` behind it: a car turning across the corner, a
  walker passing beside it) reads as front distance 0.
- Faults: camera dropout or a frozen camera removes the camera's object detections (a frozen
  camera repeats its last ones; the LiDAR's near-field objects stay live), reads the light as
  unknown and halves lane confidence; a LiDAR fault (dropout or frozen) removes the near field
  (only the camera's objects remain) and leaves free space to the camera (3x noise);
  delayed data ages the timestamp by ``delay_s``. Each active fault adds to the perception
  limitation.
- The perception limitation ``L_perception`` is the weather's plus ``occlusion_weight`` times the
  share of nearby actors hidden, plus ``fault_limitation`` per fault, capped at 1.
"""

from __future__ import annotations

import dataclasses
import math
import random
from typing import NamedTuple

import numpy as np

from asildrive.corridor import Corridor
from asildrive.messages import (
    DetectedObject,
    LaneGeometry,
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
from asildrive.perception.base import planned_path
from asildrive.world.base import ActorState, Observation
from asildrive.world.geometry import box_corners, wrap_degrees
from asildrive.world.oracles import body_hides
from asildrive.world.weather import (
    camera_range_m,
    detection_probability,
    lidar_dropout,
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
    heading_noise_deg: float = 3.0  # on the direction of travel of a moving object ...
    moving_mps: float = 0.3  # ... reported when it moves faster than this (else None)
    confidence_jitter: float = 0.03
    corridor_half_width_m: float = 1.3  # |y| of the front sector (ego half width + margin)
    side_sector_width_m: float = 3.5  # lateral extent of the front-left / front-right sectors
    side_sector_range_m: float = 30.0
    corner_band_m: float = 1.0  # a body over the corridor this close behind the bumper line: 0 m
    occlusion_weight: float = 0.3  # L_perception added at 100 % of nearby actors hidden
    fault_limitation: float = 0.35  # L_perception added per active fault
    delay_s: float = 0.2  # delayed-data fault: age of the data
    near_m: float = 40.0  # actors this close count for the occlusion share
    track_hold_ticks: int = 20  # a detected object stays tracked this long while in view
    camera_fov_half_deg: float = 100.0  # beyond this bearing only the LiDAR's near field reports
    near_field_m: float = 30.0  # the LiDAR reports objects at any bearing this close (distance_m)
    lidar_detection_base: float = 0.98  # LiDAR detection probability, clear weather


class GaussianStream:
    """Seeded normal draws, taken from blocks of numpy's generator: ``g(mu, sigma)``.

    Drawn a block at a time because the per-object noise needs some forty draws a tick, and one
    numpy call per 4,096 draws costs far less than forty calls of ``random.gauss``."""

    BLOCK = 4096

    def __init__(self, seed: int) -> None:
        self._generator = np.random.default_rng([seed, 0x6E6F697365])  # "noise"
        self._block: list[float] = []
        self._next = 0

    def __call__(self, mu: float, sigma: float) -> float:
        if self._next == len(self._block):
            self._block = self._generator.standard_normal(self.BLOCK).tolist()
            self._next = 0
        z = self._block[self._next]
        self._next += 1
        return mu + sigma * z


class PrivilegedPerception:
    """Seeded: the same observation sequence and seed give the same states."""

    def __init__(self, seed: int, config: PrivilegedConfig | None = None) -> None:
        self.config = config or PrivilegedConfig()
        self.rng = random.Random(f"perception-{seed}")  # detection draws
        self.gauss = GaussianStream(seed)  # measurement noise
        # the LiDAR near field's own draws: the camera's objects get the noise they got before
        # the near field, whatever it adds
        self.lidar_rng = random.Random(f"perception-lidar-{seed}")
        self.lidar_gauss = GaussianStream(seed + 0x4C494441)  # "LIDA"
        self._frozen: tuple[tuple[str, DetectedObject], ...] = ()  # (actor id, object)
        self._tracks: dict[str, int] = {}  # actor id -> tick it was (re)acquired
        self.seen_ids: tuple[str, ...] = ()  # ground-truth ids behind the last detections

    def perceive(self, obs: Observation) -> PerceptionState:
        c, w = self.config, obs.weather
        faults = obs.faults
        camera_ok = not any(f in faults for f in CAMERA_FAULTS)
        lidar_ok = not any(f in faults for f in LIDAR_FAULTS)
        found = self._detect(obs, camera_ok, lidar_ok)
        self.seen_ids = tuple(found)
        objects = tuple(found.values())
        if SensorFault.CAMERA_FROZEN in faults:  # the camera's last objects, the LiDAR's live
            objects = tuple(o for i, o in self._frozen if i not in found) + objects
        elif camera_ok:
            self._frozen = tuple(found.items())
        front = self._free_space(obs, lidar_ok or camera_ok, 1.0 if lidar_ok else 3.0)
        limitation = self._limitation(obs)
        true_lane = obs.lane
        lane = LaneGeometry(
            true_lane.center_offset_m,
            true_lane.curvature_1pm,
            true_lane.heading_error_rad,
            true_lane.lane_width_m,
            true_lane.is_curve,
            true_lane.confidence * (1.0 if camera_ok else 0.5) * (1.0 - 0.5 * limitation),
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
            path=planned_path(obs),
        )

    # --- objects ---------------------------------------------------------------------------

    def _detect(self, obs: Observation, camera: bool, lidar: bool) -> dict[str, DetectedObject]:
        """The objects the working sensors see, by actor id (module docstring): the camera's
        field of view and range, and the LiDAR's near field at every bearing."""
        c, w = self.config, obs.weather
        reach, fov = camera_range_m(w), c.camera_fov_half_deg
        near = min(c.near_field_m, lidar_range_m(w)) if lidar else -1.0
        p_lidar = c.lidar_detection_base * (1.0 - lidar_dropout(w))
        sigma_gain = 1.0 + c.noise_limitation_gain * perception_limitation(w)
        found, tracks = {}, {}
        blockers: list[ActorState] | None = None  # standing vehicles, when first needed
        for actor, rel in zip(obs.actors, _relative(obs), strict=True):
            in_view = abs(rel.bearing) <= fov
            if camera and in_view and rel.distance <= reach:
                p, rng, gauss = detection_probability(w, rel.distance), self.rng, self.gauss
            elif rel.distance <= near:  # the LiDAR's near field
                p, rng, gauss = p_lidar, self.lidar_rng, self.lidar_gauss
            else:
                continue
            if rel.occluded:
                continue
            if not in_view:
                blockers = _standing_vehicles(obs) if blockers is None else blockers
                if _hidden_from_lidar(obs, actor, blockers):
                    continue
            acquired = self._tracks.get(actor.id)
            if acquired is not None and obs.tick - acquired <= c.track_hold_ticks:
                tracks[actor.id] = acquired  # still tracked
            elif rng.random() < p:
                tracks[actor.id] = obs.tick  # (re-)acquired by the detector
            else:
                continue
            found[actor.id] = self._noisy(actor, rel, p, sigma_gain, obs, gauss)
        self._tracks = tracks  # out of view or missed: the track is lost
        return found

    def _noisy(
        self,
        actor: ActorState,
        rel: _Relative,
        p: float,
        gain: float,
        obs: Observation,
        g: GaussianStream,
    ) -> DetectedObject:
        c = self.config
        distance, bearing, closing = rel.distance, rel.bearing, rel.closing
        sigma = (c.distance_noise_frac * distance + c.distance_noise_floor_m) * gain
        lane = obs.relations.get(actor.id, LaneRelation.UNKNOWN)
        return DetectedObject(
            kind=ObjectClass.STATIC if actor.parked else actor.kind,
            confidence=clamp(p + g(0.0, c.confidence_jitter), 0.05, 1.0),
            distance_m=max(distance + g(0.0, sigma), 0.0),
            closing_speed_mps=closing + g(0.0, c.speed_noise_mps * gain),
            bearing_deg=wrap_degrees(bearing + g(0.0, c.bearing_noise_deg * gain)),
            lane=lane,
            on_crosswalk=lane is LaneRelation.CROSSING and actor.kind is ObjectClass.PEDESTRIAN,
            speed_mps=max(actor.speed_mps + g(0.0, c.speed_noise_mps), 0.0),
            heading_deg=self._heading(actor, obs, gain, g),
        )

    def _heading(
        self, actor: ActorState, obs: Observation, gain: float, g: GaussianStream
    ) -> float | None:
        """Direction of travel relative to the ego (noisy), None for a standing actor."""
        c = self.config
        if actor.parked or actor.speed_mps < c.moving_mps:
            return None
        relative = math.degrees(actor.yaw - obs.ego.yaw) + g(0.0, c.heading_noise_deg * gain)
        return (relative + 180.0) % 360.0 - 180.0

    # --- free space ------------------------------------------------------------------------

    def _free_space(
        self, obs: Observation, any_sensor: bool, noise: float
    ) -> tuple[float, float, float]:
        reach = lidar_range_m(obs.weather)
        if not any_sensor:
            return reach, reach, reach  # blind: the watchdog and faults take over
        front, left, right = sector_distances(obs, self.config, reach)
        sigma = 0.03 * noise
        # three draws whatever the sectors hold: the noise of the objects that follow does not
        # shift when a change to the corridor moves a body into or out of a sector
        draws = (self.gauss(0.0, sigma), self.gauss(0.0, sigma), self.gauss(0.0, sigma))
        return tuple(
            clamp(v + e, 0.0, reach) if v < reach else reach
            for v, e in zip((front, left, right), draws, strict=True)
        )  # type: ignore[return-value]

    def _limitation(self, obs: Observation) -> float:
        c = self.config
        near = [r.occluded for r in _relative(obs) if r.centre_range <= c.near_m]
        hidden = sum(near) / len(near) if near else 0.0
        total = (
            perception_limitation(obs.weather)
            + c.occlusion_weight * hidden
            + c.fault_limitation * len(obs.faults)
        )
        return clamp(total, 0.0, 1.0)


def _hidden_from_lidar(obs: Observation, actor: ActorState, blockers: list[ActorState]) -> bool:
    """Whether a standing vehicle's body (of ``blockers``) is on the line from the LiDAR mount
    (the ego's centre) to ``actor``: the occlusion the world does not judge beyond the camera's
    field of view (buildings are not judged there)."""
    return body_hides((obs.ego.x, obs.ego.y), actor.x, actor.y, actor.id, blockers)


def _standing_vehicles(obs: Observation) -> list[ActorState]:
    return [
        a for a in obs.actors if a.kind is ObjectClass.VEHICLE and (a.parked or a.speed_mps < 0.5)
    ]


def sector_distances(
    obs: Observation, config: PrivilegedConfig, reach: float
) -> tuple[float, float, float]:
    """True nearest body ahead in the front / front-left / front-right sectors, along the
    planned path's corridor from the front bumper (``asildrive.corridor``); ``reach`` where a
    sector is empty. Each body is its box's four corners on the corridor: over the corridor's
    band (the corridor's half width either side of the path) it is in front, at its nearest
    corner's station (0 when it reaches back past the bumper: contact is imminent); beside the
    band, within ``side_sector_range_m``, it is front-left or front-right. A body beside the
    front corner that the path turns away from is beside the path, not in front of it. Parked
    cars count always, moving actors when in line of sight."""
    c = config
    front = left = right = reach
    corridor, width = c.corridor_half_width_m, c.side_sector_width_m + 1.3
    rels = _relative(obs)
    keep = [
        i
        for i, (actor, rel) in enumerate(zip(obs.actors, rels, strict=True))
        if rel.x_far > -c.corner_band_m and not (rel.occluded and not actor.parked)
    ]
    if not keep:
        return front, left, right
    e = obs.ego
    fx, fy = e.front_bumper
    cs, sn = math.cos(e.yaw), math.sin(e.yaw)
    xs, ys = [], []
    for i in keep:
        a = obs.actors[i]
        for x, y in box_corners(a.x, a.y, a.yaw, a.length_m, a.width_m):
            dx, dy = x - fx, y - fy
            xs.append(cs * dx + sn * dy)
            ys.append(-sn * dx + cs * dy)
    lane = Corridor.of(planned_path(obs), obs.lane.curvature_1pm)
    stations, offsets, _ = lane.project(np.array(xs), np.array(ys))
    stations, offsets = stations.reshape(-1, 4), offsets.reshape(-1, 4)
    for station, offset in zip(stations, offsets, strict=True):
        lo, hi = float(offset.min()), float(offset.max())
        near = max(float(station.min()), 0.0)
        if lo <= corridor and hi >= -corridor:
            front = min(front, near)
        elif near <= c.side_sector_range_m:
            if 0.0 < lo <= width:
                left = min(left, math.hypot(near, lo))
            elif 0.0 < -hi <= width:
                right = min(right, math.hypot(near, hi))
    return front, left, right


class _Relative(NamedTuple):
    """One actor relative to the ego's front bumper."""

    distance: float  # from the front bumper to the actor's centre less half its length
    centre_range: float  # from the front bumper to the actor's centre
    bearing: float  # [deg], > 0 left
    closing: float  # [m/s], > 0 approaching
    occluded: bool  # not in line of sight
    x_far: float  # its farthest x ahead of the front bumper, in the ego frame


_relative_cache: list = [None, None]  # the last observation's: read by detection and free space


def _relative(obs: Observation) -> list[_Relative]:
    """Every actor of ``obs`` relative to the ego (computed once per observation)."""
    if _relative_cache[0] is obs:
        return _relative_cache[1]
    e = obs.ego
    fx, fy = e.front_bumper
    c, s = math.cos(e.yaw), math.sin(e.yaw)
    evx, evy = e.speed_mps * c, e.speed_mps * s
    hidden = obs.occluded_ids
    out = []
    for a in obs.actors:
        dx, dy = a.x - fx, a.y - fy
        rng = math.hypot(dx, dy)
        bearing = wrap_degrees(math.degrees(math.atan2(dy, dx) - e.yaw))
        closing = 0.0
        if rng > 1e-6:
            rvx = a.speed_mps * math.cos(a.yaw) - evx
            rvy = a.speed_mps * math.sin(a.yaw) - evy
            closing = -(dx * rvx + dy * rvy) / rng
        rel_yaw = a.yaw - e.yaw
        ac, as_ = abs(math.cos(rel_yaw)), abs(math.sin(rel_yaw))
        along, half_length = c * dx + s * dy, (ac * a.length_m + as_ * a.width_m) / 2
        out.append(
            _Relative(  # positional, in field order
                max(rng - a.length_m / 2.0, 0.0),
                rng,
                bearing,
                closing,
                a.id in hidden,
                along + half_length,
            )
        )
    _relative_cache[0], _relative_cache[1] = obs, out
    return out
