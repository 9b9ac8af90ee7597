"""Camera detections + LiDAR clusters -> DetectedObjects: range, bearing, lane relation, speed.

Per detection box:

- bearing from the box's centre column (pinhole model, the camera's mount);
- range from the LiDAR: of the clusters whose angular span (seen from the camera) overlaps the
  box's, the one whose near range agrees best with the ground-plane estimate (the ray through
  the box's bottom centre meets z = 0), within ``max_match_share`` of it and at least
  ``max_match_min_m`` (``max_match_m`` at most); without a match (LiDAR out, too few returns,
  a cluster of two cars merged) from the ground plane.
  Range is measured from the ego's front bumper to the object's near side, as in privileged mode;
- lane relation from the lateral position against the detected lane (centre line
  ``y(x) = -offset - heading * x + curvature * x^2 / 2`` in the ego frame): ego lane within half
  a lane width, oncoming one lane to the left, right of the lane (parked, kerb) or sidewalk for
  walkers beyond it, crossing when a tracked object moves mostly across the lane or stands on a
  crosswalk (one detected, or remembered under and behind the car: within
  ``crosswalk_half_depth_m`` of its middle along the car);
- closing speed and own speed from a tracker: detections are matched to last tick's tracks of
  the same kind by nearest map-frame position within ``gate_m`` (the ego's pose from
  localisation); velocities are smoothed with ``alpha``.

Road-user clusters no box explains (outside the camera's 90 deg view: beside and behind the car,
or missed by the detector, or all of them with the camera out) are *LiDAR-only* objects, at every
bearing (the roof LiDAR sees 360 deg), within ``lidar_only_range_m`` (30 m, the privileged
model's near field ``PrivilegedConfig.near_field_m``) of the front bumper, from a live LiDAR (a
frozen one's clusters are stale: none). Their range is from the front bumper to the nearest
point of the cluster's footprint (so a car behind is at least the ego's length away), their
bearing that of the cluster's centroid seen from the front bumper (up to +-180 deg), their lane
relation as for boxes, their confidence ``lidar_only_confidence``. Their class:

- a cluster outside the camera's view that continues a track (within ``gate_m``, of any class)
  keeps the track's class: a walker the camera saw stays a walker when it passes beside the car
  (in the view, where boxes explain what the camera sees, the size decides);
- else from its size (:func:`classify_cluster`): a footprint at least ``vehicle_min_m`` long
  is a vehicle; one at least ``cyclist_min_m`` long a cyclist; a smaller one whose top is
  higher than ``static_min_height_m`` (taller than any walker or rider: a light pole, a sign
  post) static; a smaller, lower one a pedestrian: a walker when its highest return is
  ``pedestrian_min_height_m`` up, otherwise a cluster that cannot be classified (a child, a
  partial view, a slice of a car between two of the LiDAR's columns, a bollard), read at its
  worst: as a pedestrian, the most vulnerable class, never as nothing.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from asildrive.defaults import TICK_S
from asildrive.messages import DetectedObject, LaneGeometry, LaneRelation, ObjectClass, SensorFault
from asildrive.perception.privileged import PrivilegedConfig
from asildrive.perception.sensor.detector import Detection
from asildrive.perception.sensor.lidar import LidarCluster
from asildrive.world.base import Observation
from asildrive.world.geometry import wrap_degrees
from asildrive.world.sensors.spec import CameraSpec


@dataclasses.dataclass(frozen=True)
class ObjectFusionConfig:
    max_match_m: float = 8.0  # a LiDAR cluster this far from the ground-plane guess is not it
    max_match_share: float = 0.3  # ... nor one off it by more than this share of the guess ...
    max_match_min_m: float = 2.0  # ... and this much (near the car the guess is good to a metre
    # or two; the cluster of two parked cars merged has its near range at the first one's)
    angle_margin_deg: float = 1.0  # widen the box's angular span by this for matching
    gate_m: float = 3.0  # tracker association radius (map frame)
    alpha: float = 0.5  # velocity smoothing
    crossing_ratio: float = 0.7  # lateral share of a mover's velocity that makes it "crossing"
    crossing_min_mps: float = 0.4
    crosswalk_half_depth_m: float = 3.0  # a walker this close to a detected crosswalk is on it
    lidar_only_range_m: float = PrivilegedConfig.near_field_m  # unexplained road-user clusters
    # reported this close to the front bumper, at any bearing (the near field)
    lidar_only_confidence: float = 0.5
    vehicle_min_m: float = 2.5  # a cluster's footprint this long is a vehicle ...
    cyclist_min_m: float = 1.2  # ... this long a cyclist; smaller and this tall: static (a pole)
    static_min_height_m: float = 2.2  # ... smaller and lower: a pedestrian ...
    pedestrian_min_height_m: float = 1.0  # ... this tall a walker; lower: unclassified (read as
    # a pedestrian)
    heading_min_age: int = 10  # a track's direction of travel is reported from this age ...
    heading_speed_mps: tuple[tuple[ObjectClass, float, float], ...] = (  # ... within these
        (ObjectClass.PEDESTRIAN, 0.8, 3.0),  # speeds: slower is centroid jitter (a parked car
        (ObjectClass.CYCLIST, 1.5, 10.0),  # seen from a moving ego), faster an association
        (ObjectClass.VEHICLE, 1.5, 20.0),  # jump
    )


@dataclasses.dataclass
class _Track:
    kind: ObjectClass
    x: float  # map frame
    y: float
    vx: float = 0.0
    vy: float = 0.0
    range_m: float = 0.0
    closing: float = 0.0
    age: int = 0


@dataclasses.dataclass(frozen=True, slots=True)
class FusedObject:
    """A DetectedObject with where it came from (for the trace)."""

    obj: DetectedObject
    actor_id: str
    range_source: str  # "lidar" or "ground"
    x_m: float  # ego frame
    y_m: float
    kind_source: str = "camera"  # LiDAR-only: "track", "size" or "unclassified" (module doc)


class ObjectFusion:
    """Stateful (the tracker): one per episode."""

    def __init__(self, spec: CameraSpec, config: ObjectFusionConfig | None = None) -> None:
        self.spec = spec
        self.config = config or ObjectFusionConfig()
        self._tracks: list[_Track] = []
        self._k_inv = np.linalg.inv(spec.intrinsics())
        cam = spec.ego_to_camera()
        self._cam_to_ego = np.linalg.inv(cam)

    def fuse(
        self,
        detections: tuple[Detection, ...],
        clusters: tuple[LidarCluster, ...] | None,
        lane: LaneGeometry,
        obs: Observation,
        crosswalks_m: tuple[float, ...],
        dt: float = TICK_S,
    ) -> tuple[FusedObject, ...]:
        users = [k for k in clusters if not k.structure] if clusters else []
        spans = self._cluster_spans(users)
        fused, tracks = [], []
        matched: set[int] = set()
        for det in detections:
            if det.kind is ObjectClass.TRAFFIC_LIGHT:
                continue
            placed = self._place(det, spans, obs.ego.length_m / 2.0)
            if placed is None:
                continue
            x, y, rng, source, used = placed
            matched.add(used)
            track = self._track(det.kind, x, y, rng, obs, dt)
            tracks.append(track)
            fused.append(self._object(det, track, x, y, rng, source, lane, obs, crosswalks_m))
        live = SensorFault.LIDAR_FROZEN not in obs.faults  # a frozen LiDAR's clusters are stale
        for k, cluster in enumerate(users):
            if k not in matched and live:
                lidar_only = self._lidar_object(cluster, lane, obs, dt, crosswalks_m)
                if lidar_only is not None:
                    tracks.append(lidar_only[1])
                    fused.append(lidar_only[0])
        self._tracks = tracks
        return tuple(fused)

    def _lidar_object(
        self,
        cluster: LidarCluster,
        lane: LaneGeometry,
        obs: Observation,
        dt: float,
        crosswalks_m: tuple[float, ...],
    ) -> tuple[FusedObject, _Track] | None:
        """A road-user cluster no camera box explains (outside the camera's view, or missed),
        at any bearing within the near field: reported with the class of the track it
        continues, else the one its size gives, and a lower confidence (module docstring)."""
        c = self.config
        cx, cy = cluster.centroid[0], cluster.centroid[1]
        ex, ey = cluster.extent[0], cluster.extent[1]
        front = obs.ego.length_m / 2.0
        rng = math.hypot(
            _gap(cx - ex / 2.0 - front, cx + ex / 2.0 - front), _gap(cy - ey / 2.0, cy + ey / 2.0)
        )
        if rng > c.lidar_only_range_m:
            return None
        e = obs.ego
        cos, sin = math.cos(e.yaw), math.sin(e.yaw)
        previous = None
        if abs(math.atan2(cy, cx - self.spec.x_m)) > math.radians(self.spec.fov_deg / 2.0):
            previous = self._nearest(None, e.x + cos * cx - sin * cy, e.y + sin * cx + cos * cy)
        if previous is not None:
            kind, source = previous.kind, "track"
        else:
            kind, classified = classify_cluster(cluster, c)
            source = "size" if classified else "unclassified"
        track = self._track(kind, cx, cy, rng, obs, dt)
        det = Detection(kind, c.lidar_only_confidence, (0.0, 0.0, 0.0, 0.0))
        fused = self._object(det, track, cx, cy, rng, "lidar_only", lane, obs, crosswalks_m)
        return dataclasses.replace(fused, kind_source=source), track

    # --- geometry --------------------------------------------------------------------------

    def pixel_ray(self, u: float, v: float) -> np.ndarray:
        """Unit direction (ego frame) of the ray through pixel (u, v)."""
        d_cam = self._k_inv @ np.array([u, v, 1.0])
        d = self._cam_to_ego[:3, :3] @ d_cam
        return d / np.linalg.norm(d)

    def ground_point(self, u: float, v: float) -> tuple[float, float] | None:
        """Where the ray through (u, v) meets the ground, in the ego frame (None: above the
        horizon)."""
        d = self.pixel_ray(u, v)
        if d[2] >= -1e-4:
            return None
        t = -self.spec.z_m / d[2]
        return self.spec.x_m + t * d[0], self.spec.y_m + t * d[1]

    def _angle(self, u: float) -> float:
        """Bearing [rad, > 0 left] of image column u from the camera."""
        return math.atan2(self.spec.width / 2.0 - u, self.spec.focal_px)

    def _cluster_spans(
        self, clusters: list[LidarCluster]
    ) -> list[tuple[float, float, float, float, float, LidarCluster]]:
        """(angle low, angle high, near range from the camera, x, y, cluster) per road-user
        cluster, index for index; the ones behind the camera get an empty span (no box can
        match them: they are left to the LiDAR-only objects)."""
        out = []
        for c in clusters:
            dx, dy = c.centroid[0] - self.spec.x_m, c.centroid[1] - self.spec.y_m
            r = math.hypot(dx, dy)
            if r < 0.5 or dx <= -3.0:  # behind the camera
                out.append((math.inf, -math.inf, math.inf, c.centroid[0], c.centroid[1], c))
                continue
            half = math.atan2(0.5 * math.hypot(c.extent[0], c.extent[1]), r)
            a = math.atan2(dy, dx)
            near = max(r - 0.5 * max(c.extent[0], c.extent[1]), 0.1)
            out.append((a - half, a + half, near, c.centroid[0], c.centroid[1], c))
        return out

    def _place(
        self,
        det: Detection,
        spans: list[tuple[float, float, float, float, float, LidarCluster]],
        front: float,
    ) -> tuple[float, float, float, str, int] | None:
        """Ego-frame position, range from the front bumper (``front`` m ahead of the ego
        centre), its source and the matched cluster's index (-1: none) for one box."""
        u0, _, u1, v1 = det.box
        margin = math.radians(self.config.angle_margin_deg)
        a_hi, a_lo = self._angle(u0) + margin, self._angle(u1) - margin
        ground = self.ground_point((u0 + u1) / 2.0, v1)
        guess = math.hypot(ground[0] - self.spec.x_m, ground[1]) if ground else None
        best = None  # (score, near range, index): the cluster whose near range the box's
        # ground contact agrees with best (nearest without one). Not simply the nearest: a car
        # in a row of parked cars overlaps, in bearing, the one before it, whose cluster then
        # put it at that car's range on its own bearing, inside the ego lane (sensor town_01
        # seed 0: held 180 s by "static obstacles" 2 m ahead)
        c = self.config
        tolerance = (
            min(max(c.max_match_share * guess, c.max_match_min_m), c.max_match_m)
            if guess is not None
            else math.inf
        )
        for k, (lo, hi, near, _, _, _) in enumerate(spans):
            if hi < a_lo or lo > a_hi:
                continue
            if guess is not None and abs(near - guess) > tolerance:
                continue
            score = abs(near - guess) if guess is not None else near
            if best is None or score < best[0]:
                best = (score, near, k)
        if best is not None:
            _, near, k = best
            a = self._angle((u0 + u1) / 2.0)
            x = self.spec.x_m + near * math.cos(a)
            y = self.spec.y_m + near * math.sin(a)
            return x, y, max(math.hypot(x - front, y), 0.0), "lidar", k
        if ground is None:
            return None
        x, y = ground
        if x <= front:
            return None
        return x, y, max(math.hypot(x - front, y), 0.0), "ground", -1

    # --- tracking --------------------------------------------------------------------------

    def _track(
        self, kind: ObjectClass, x: float, y: float, rng: float, obs: Observation, dt: float
    ) -> _Track:
        e = obs.ego
        c, s = math.cos(e.yaw), math.sin(e.yaw)
        mx, my = e.x + c * x - s * y, e.y + s * x + c * y
        prev = self._nearest(kind, mx, my)
        if prev is None:
            return _Track(kind, mx, my, range_m=rng)
        self._tracks.remove(prev)
        a = self.config.alpha
        vx = (1 - a) * prev.vx + a * (mx - prev.x) / dt
        vy = (1 - a) * prev.vy + a * (my - prev.y) / dt
        closing = (1 - a) * prev.closing + a * (prev.range_m - rng) / dt
        return _Track(kind, mx, my, vx, vy, rng, closing, prev.age + 1)

    def _nearest(self, kind: ObjectClass | None, x: float, y: float) -> _Track | None:
        """Last tick's nearest track of ``kind`` (None: of any kind) within the gate."""
        best, best_d = None, self.config.gate_m
        for t in self._tracks:
            if kind is not None and t.kind is not kind:
                continue
            d = math.hypot(t.x - x, t.y - y)
            if d < best_d:
                best, best_d = t, d
        return best

    # --- the message -----------------------------------------------------------------------

    def _object(
        self,
        det: Detection,
        track: _Track,
        x: float,
        y: float,
        rng: float,
        source: str,
        lane: LaneGeometry,
        obs: Observation,
        crosswalks_m: tuple[float, ...],
    ) -> FusedObject:
        front = obs.ego.length_m / 2.0
        bearing = math.degrees(math.atan2(y, x - front))
        on_crosswalk = (
            det.kind is ObjectClass.PEDESTRIAN
            and any(abs(x - m) <= self.config.crosswalk_half_depth_m for m in crosswalks_m)
            and abs(y - _lane_centre(lane, x)) <= 1.5 * lane.lane_width_m
        )
        relation = self._relation(det.kind, x, y, track, lane, obs, on_crosswalk)
        crossing = relation is LaneRelation.CROSSING
        obj = DetectedObject(
            kind=det.kind,
            confidence=det.confidence,
            distance_m=rng,
            closing_speed_mps=track.closing if track.age else 0.0,
            bearing_deg=bearing,
            lane=relation,
            on_crosswalk=on_crosswalk,
            speed_mps=math.hypot(track.vx, track.vy) if track.age else 0.0,
            heading_deg=self._heading(track, obs.ego.yaw) if crossing else None,
        )
        return FusedObject(obj, det.actor_id, source, x, y)

    def _heading(self, track: _Track, ego_yaw: float) -> float | None:
        """The track's direction of travel relative to the ego [deg]; None while the track is
        young, or its speed is outside its class's band. Reported for crossing movers only:
        the tracks' headings are 10-25 deg off for oncoming cars and walkers along the kerb,
        enough to make the Safety agent's path check see conflicts that are not there."""
        c = self.config
        band = {kind: (lo, hi) for kind, lo, hi in c.heading_speed_mps}.get(track.kind)
        if band is None or track.age < c.heading_min_age:
            return None
        if not band[0] <= math.hypot(track.vx, track.vy) <= band[1]:
            return None
        return wrap_degrees(math.degrees(math.atan2(track.vy, track.vx) - ego_yaw))

    def _relation(
        self,
        kind: ObjectClass,
        x: float,
        y: float,
        track: _Track,
        lane: LaneGeometry,
        obs: Observation,
        on_crosswalk: bool,
    ) -> LaneRelation:
        c = self.config
        if on_crosswalk:
            return LaneRelation.CROSSING
        if track.age and kind is not ObjectClass.STATIC:
            e = obs.ego
            speed = math.hypot(track.vx, track.vy)
            lateral = abs(-math.sin(e.yaw) * track.vx + math.cos(e.yaw) * track.vy)
            if speed >= c.crossing_min_mps and lateral >= c.crossing_ratio * speed:
                return LaneRelation.CROSSING
        w = lane.lane_width_m
        off = y - _lane_centre(lane, x)
        if abs(off) <= w / 2.0:
            return LaneRelation.EGO_LANE
        if kind is ObjectClass.PEDESTRIAN:
            return LaneRelation.SIDEWALK if abs(off) > 1.5 * w or off < 0 else LaneRelation.ONCOMING
        if w / 2.0 < off <= 1.5 * w:
            return LaneRelation.ONCOMING
        if off < 0:
            return LaneRelation.RIGHT_LANE
        return LaneRelation.UNKNOWN


def classify_cluster(
    cluster: LidarCluster, config: ObjectFusionConfig | None = None
) -> tuple[ObjectClass, bool]:
    """The class a cluster's footprint (x, y extent) and height (its highest return) give, and
    whether it could be told (module docstring): vehicle, cyclist, static (a pole) or
    pedestrian; a small cluster too low to be called a walker cannot be classified and is read
    as a pedestrian (False), the worst case for safety. The height is the top, not the extent:
    within about 2 m of the car the LiDAR's lowest ray passes over a walker's legs (its mount is
    2.4 m up, its lowest ray 30 deg down)."""
    c = config or ObjectFusionConfig()
    length, height = max(cluster.extent[0], cluster.extent[1]), cluster.top_m
    if length >= c.vehicle_min_m:
        return ObjectClass.VEHICLE, True
    if length >= c.cyclist_min_m:
        return ObjectClass.CYCLIST, True
    if height >= c.static_min_height_m:
        return ObjectClass.STATIC, True  # thin and taller than anyone: a pole, a sign post
    return ObjectClass.PEDESTRIAN, height >= c.pedestrian_min_height_m


def _gap(lo: float, hi: float) -> float:
    """Distance from 0 to the interval [lo, hi] (0 inside it)."""
    return lo if lo > 0.0 else -hi if hi < 0.0 else 0.0


def _lane_centre(lane: LaneGeometry, x: float) -> float:
    """Lateral position (ego frame, > 0 left) of the lane centre line x metres ahead."""
    return -lane.center_offset_m - lane.heading_error_rad * x + 0.5 * lane.curvature_1pm * x * x
