"""A rotating LiDAR rendered from the world's ground truth: one point cloud per tick.

Model (numbers in :class:`LidarModelConfig`): the rays of a :class:`LidarSpec` (``channels``
elevations evenly spread over the vertical field of view times ``points_per_tick // channels``
azimuths over a full turn, one of them straight ahead) from the mount, against

- the ground plane ``z = 0`` (the world is flat),
- the other road users as vertical boxes (their footprint from the observation, a height by
  kind: car 1.5 m, long vehicle 3.2 m, pedestrian 1.8 m, cyclist 1.7 m, static obstacle 1.0 m),
- the buildings of the map as vertical walls ``building_height_m`` high (their polygon edges).

A ray returns its nearest hit within the weather's range ``min(spec.range_m,
weather.lidar_range_m)``; rays that hit nothing return nothing (as CARLA's ray-cast LiDAR), so a
cloud holds fewer than ``points_per_tick`` points: the upward channels mostly see sky. A return
is lost with probability ``lidar_dropout(weather) * (n + 2 (1 - n) range / reach)``, ``n =
dropout_near`` (mean 1 over the range: rain and fog scatter the far returns most); its range gets
Gaussian noise that grows with precipitation, and its intensity is the material's reflectivity
attenuated with range (CARLA's ``exp(-0.004 r)`` and the weather's extinction). The same
observation and seed give the same cloud.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np

from asildrive.messages import ObjectClass
from asildrive.world.base import ActorState, Observation
from asildrive.world.geometry import Obstacles
from asildrive.world.sensors.spec import LidarSpec
from asildrive.world.weather import DEFAULT_EFFECTS, Weather, lidar_dropout, lidar_range_m

GROUND, BUILDING = 0, 1  # material codes below the actor kinds
_KIND_CODE = {kind: 2 + i for i, kind in enumerate(ObjectClass)}


@dataclasses.dataclass(frozen=True)
class LidarModelConfig:
    """Every number of the LiDAR model (design assumptions, tune freely)."""

    car_height_m: float = 1.5
    long_vehicle_height_m: float = 3.2  # trucks and buses
    long_vehicle_length_m: float = 7.0  # vehicles at least this long are long vehicles
    pedestrian_height_m: float = 1.8
    cyclist_height_m: float = 1.7
    static_height_m: float = 1.0  # barriers, roadworks
    building_height_m: float = 12.0
    ground_reflectivity: float = 0.25  # dry asphalt; wet asphalt reflects less back
    wet_ground_loss: float = 0.5  # share of the ground's reflectivity lost on a soaked road
    building_reflectivity: float = 0.45
    vehicle_reflectivity: float = 0.7  # paint, plates, lamps
    person_reflectivity: float = 0.4  # pedestrians and cyclists
    static_reflectivity: float = 0.9  # retro-reflective barriers
    attenuation_per_m: float = 0.004  # CARLA's atmosphere_attenuation_rate
    noise_m: float = 0.02  # range noise sigma, dry
    rain_noise_m: float = 0.03  # extra sigma at precipitation 100
    dropout_near: float = 0.5  # the weather's dropout x this at zero range, x (2 - this) at reach


DEFAULT_LIDAR_MODEL = LidarModelConfig()


class LidarSimulator:
    """Ray casting of one :class:`LidarSpec` against the ground, the actors and the buildings."""

    def __init__(
        self,
        buildings: Obstacles | None = None,
        spec: LidarSpec | None = None,
        config: LidarModelConfig = DEFAULT_LIDAR_MODEL,
    ) -> None:
        self.spec = spec or LidarSpec()
        self.config = config
        s = self.spec
        self.elevation = np.radians(np.linspace(s.upper_fov_deg, s.lower_fov_deg, s.channels))
        tan = np.tan(self.elevation)
        self._tan = np.where(np.abs(tan) < 1e-9, 1e-9, tan)[:, None]  # (C, 1), never 0
        self._cos = np.cos(self.elevation)[:, None]
        columns = max(s.points_per_tick // s.channels, 1)
        self.azimuth = np.arange(columns) * (2.0 * math.pi / columns)  # 0 = straight ahead
        self._dir = np.column_stack((np.cos(self.azimuth), np.sin(self.azimuth)))  # (A, 2)
        ground = np.where(self._tan < 0.0, -s.z_m / self._tan, np.inf)  # (C, 1)
        self._ground = np.broadcast_to(ground, (s.channels, columns))
        self._walls = _wall_segments(buildings.polygons if buildings else ())
        self._reflect = self._reflectivities()

    @property
    def rays(self) -> int:
        """Rays per scan (channels x azimuths)."""
        return self._ground.size

    def scan(self, obs: Observation, rng: int | np.random.Generator = 0) -> np.ndarray:
        """The point cloud of ``obs``: float32 (N, 4) x, y, z, intensity in the ego frame.

        An int ``rng`` is a seed, mixed with the tick (the same observation and seed give the
        same cloud); a Generator is drawn from as is.
        """
        if not isinstance(rng, np.random.Generator):
            rng = np.random.default_rng((int(rng) & 0xFFFFFFFF, obs.tick & 0xFFFFFFFF))
        reach = min(self.spec.range_m, lidar_range_m(obs.weather))
        t = self._ground.copy()  # horizontal distance of each ray's hit (C, A)
        material = np.zeros(t.shape, dtype=np.int8)
        self._cast_walls(obs, reach, t, material)
        self._cast_actors(obs.actors, obs, reach, t, material)
        return self._returns(t, material, reach, obs.weather, rng)

    # --- ray casting -------------------------------------------------------------------------

    def _mount(self, obs: Observation) -> tuple[float, float, float]:
        """The mount in the map frame (x, y) and the ego's yaw."""
        e, s = obs.ego, self.spec
        c, si = math.cos(e.yaw), math.sin(e.yaw)
        return e.x + c * s.x_m - si * s.y_m, e.y + si * s.x_m + c * s.y_m, e.yaw

    def _cast_walls(self, obs: Observation, reach: float, t: np.ndarray, mat: np.ndarray) -> None:
        """Nearest wall per azimuth (2D), kept per channel where the ray meets it below the roof."""
        if not len(self._walls):
            return
        mx, my, yaw = self._mount(obs)
        walls = _near(self._walls, mx, my, reach)
        if not len(walls):
            return
        c, s = math.cos(yaw), math.sin(yaw)
        d = self._dir @ np.array([[c, s], [-s, c]])  # azimuths in the map frame (A, 2)
        hit = _ray_segments(d, walls[:, :2] - (mx, my), walls[:, 2:] - walls[:, :2])  # (A,)
        z = self.spec.z_m + hit[None, :] * self._tan
        closer = (z >= 0.0) & (z <= self.config.building_height_m) & (hit[None, :] < t)
        t[closer] = np.broadcast_to(hit, t.shape)[closer]
        mat[closer] = BUILDING

    def _cast_actors(
        self,
        actors: Sequence[ActorState],
        obs: Observation,
        reach: float,
        t: np.ndarray,
        mat: np.ndarray,
    ) -> None:
        """Slab test of every ray against the actor boxes within reach."""
        boxes = self._boxes(actors, obs, reach)
        if boxes is None:
            return
        t_in, t_out = _slabs_2d(self._dir, boxes, (self.spec.x_m, self.spec.y_m), reach)
        cols, idx = np.nonzero(t_in <= t_out)  # (column, box) pairs a ray crosses, by column
        if not len(cols):
            return
        height, code = boxes[idx, 5], boxes[idx, 6]
        a = (height - self.spec.z_m)[None, :] / self._tan  # where the ray crosses the roof
        b = -self.spec.z_m / self._tan  # ... and the ground (C, 1)
        enter = np.maximum(t_in[cols, idx][None, :], np.minimum(a, b))
        exit_ = np.minimum(t_out[cols, idx][None, :], np.maximum(a, b))
        hit = np.where(enter <= exit_, enter, np.inf)  # (C, P)
        starts = np.flatnonzero(np.r_[True, cols[1:] != cols[:-1]])
        nearest = np.minimum.reduceat(hit, starts, axis=1)  # (C, U)
        is_min = hit == np.repeat(nearest, np.diff(np.r_[starts, len(cols)]), axis=1)
        kind = np.maximum.reduceat(np.where(is_min, code, -1), starts, axis=1)
        u = cols[starts]
        closer = nearest < t[:, u]
        t[:, u] = np.where(closer, nearest, t[:, u])
        mat[:, u] = np.where(closer, kind, mat[:, u])

    def _boxes(self, actors: Sequence[ActorState], obs: Observation, reach: float):
        """Actors within reach in the ego frame: (K, 7) x, y, yaw, half l, half w, height, code."""
        if not actors:
            return None
        e = obs.ego
        raw = np.array(
            [(a.x, a.y, a.yaw, a.length_m, a.width_m, _KIND_CODE[a.kind]) for a in actors],
            dtype=float,
        )
        c, s = math.cos(e.yaw), math.sin(e.yaw)
        dx, dy = raw[:, 0] - e.x, raw[:, 1] - e.y
        x, y = c * dx + s * dy, -s * dx + c * dy
        half_diag = 0.5 * np.hypot(raw[:, 3], raw[:, 4])
        keep = np.hypot(x - self.spec.x_m, y - self.spec.y_m) - half_diag <= reach
        if not keep.any():
            return None
        heights = self._heights(raw[:, 5], raw[:, 3])
        boxes = np.column_stack(
            (x, y, raw[:, 2] - e.yaw, raw[:, 3] / 2, raw[:, 4] / 2, heights, raw[:, 5])
        )
        return boxes[keep]

    def _heights(self, codes: np.ndarray, lengths: np.ndarray) -> np.ndarray:
        c = self.config
        by_kind = {
            ObjectClass.VEHICLE: c.car_height_m,
            ObjectClass.PEDESTRIAN: c.pedestrian_height_m,
            ObjectClass.CYCLIST: c.cyclist_height_m,
        }
        table = np.full(len(_KIND_CODE) + 2, c.static_height_m)
        for kind, h in by_kind.items():
            table[_KIND_CODE[kind]] = h
        heights = table[codes.astype(int)]
        long = (codes == _KIND_CODE[ObjectClass.VEHICLE]) & (lengths >= c.long_vehicle_length_m)
        return np.where(long, c.long_vehicle_height_m, heights)

    # --- returns -----------------------------------------------------------------------------

    def _reflectivities(self) -> np.ndarray:
        c = self.config
        table = np.full(len(_KIND_CODE) + 2, c.static_reflectivity)
        table[GROUND], table[BUILDING] = c.ground_reflectivity, c.building_reflectivity
        table[_KIND_CODE[ObjectClass.VEHICLE]] = c.vehicle_reflectivity
        table[_KIND_CODE[ObjectClass.PEDESTRIAN]] = c.person_reflectivity
        table[_KIND_CODE[ObjectClass.CYCLIST]] = c.person_reflectivity
        return table

    def _returns(
        self,
        t: np.ndarray,
        material: np.ndarray,
        reach: float,
        w: Weather,
        rng: np.random.Generator,
    ) -> np.ndarray:
        """Hits within reach, less dropouts, with range noise and intensity, as (N, 4)."""
        c = self.config
        r = t / self._cos  # slant range (C, A)
        ch, col = np.nonzero(r <= reach)
        r, mat = r[ch, col], material[ch, col]
        loss = lidar_dropout(w) * (c.dropout_near + (1.0 - c.dropout_near) * 2.0 * r / reach)
        keep = rng.random(len(r)) >= loss
        ch, col, r, mat = ch[keep], col[keep], r[keep], mat[keep]
        r = r + rng.normal(0.0, c.noise_m + c.rain_noise_m * w.precipitation / 100.0, len(r))
        horizontal = r * self._cos[ch, 0]
        out = np.empty((len(r), 4), dtype=np.float32)
        out[:, 0] = self.spec.x_m + horizontal * self._dir[col, 0]
        out[:, 1] = self.spec.y_m + horizontal * self._dir[col, 1]
        out[:, 2] = self.spec.z_m + horizontal * self._tan[ch, 0]
        out[:, 3] = self._intensity(r, mat, w)
        return out

    def _intensity(self, r: np.ndarray, material: np.ndarray, w: Weather) -> np.ndarray:
        """Reflectivity by material (a wet road reflects less) times the range attenuation."""
        c = self.config
        table = self._reflect.copy()
        wet = max(w.wetness, w.precipitation_deposits, w.precipitation) / 100.0
        table[GROUND] *= 1.0 - c.wet_ground_loss * wet
        extinction = DEFAULT_EFFECTS.contrast_ln * max(
            1.0 / lidar_range_m(w) - 1.0 / DEFAULT_EFFECTS.lidar_max_m, 0.0
        )
        return np.clip(table[material] * np.exp(-(c.attenuation_per_m + extinction) * r), 0, 1)


# --- geometry helpers -------------------------------------------------------------------------


def _wall_segments(polygons: Sequence[Sequence[tuple[float, float]]]) -> np.ndarray:
    """Every polygon edge as (M, 4) x1, y1, x2, y2 (map frame)."""
    segs = [
        (*poly[i], *poly[(i + 1) % len(poly)])
        for poly in polygons
        for i in range(len(poly))
        if poly[i] != poly[(i + 1) % len(poly)]
    ]
    return np.asarray(segs, dtype=float).reshape(-1, 4)


def _near(walls: np.ndarray, x: float, y: float, reach: float) -> np.ndarray:
    """Segments whose bounding box comes within ``reach`` of (x, y)."""
    lo = np.minimum(walls[:, :2], walls[:, 2:])
    hi = np.maximum(walls[:, :2], walls[:, 2:])
    gap = np.maximum(np.maximum(lo - (x, y), (x, y) - hi), 0.0)
    return walls[np.einsum("ij,ij->i", gap, gap) <= reach * reach]


def _ray_segments(d: np.ndarray, a: np.ndarray, e: np.ndarray) -> np.ndarray:
    """Distance along each unit ray d (A, 2) from the origin to the nearest segment a + u e
    (a, e: (M, 2), relative to the origin); inf where a ray meets none."""
    denom = d[:, :1] * e[:, 1] - d[:, 1:] * e[:, 0]  # (A, M)
    cross_ae = a[:, 0] * e[:, 1] - a[:, 1] * e[:, 0]  # (M,)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = cross_ae / denom
        u = (a[:, 0] * d[:, 1:] - a[:, 1] * d[:, :1]) / denom
    ok = (t > 0.0) & (u >= 0.0) & (u <= 1.0)
    return np.where(ok, t, np.inf).min(axis=1)


def _slabs_2d(
    d: np.ndarray, boxes: np.ndarray, origin: tuple[float, float], reach: float
) -> tuple[np.ndarray, np.ndarray]:
    """Entry and exit distances (A, K) of the unit rays d (A, 2) from ``origin`` through the
    oriented boxes (K, >= 5: x, y, yaw, half length, half width); entry > exit where they miss,
    and where a box is behind the origin, holds it or lies beyond ``reach``."""
    c, s = np.cos(boxes[:, 2]), np.sin(boxes[:, 2])
    ox, oy = origin[0] - boxes[:, 0], origin[1] - boxes[:, 1]
    o = np.stack((c * ox + s * oy, -s * ox + c * oy))  # origin in each box frame (2, K)
    dl = np.stack((d[:, :1] * c + d[:, 1:] * s, -d[:, :1] * s + d[:, 1:] * c))  # (2, A, K)
    dl = np.where(np.abs(dl) < 1e-12, 1e-12, dl)
    half = np.stack((boxes[:, 3], boxes[:, 4]))[:, None, :]
    t1, t2 = (-half - o[:, None, :]) / dl, (half - o[:, None, :]) / dl
    t_in = np.minimum(t1, t2).max(axis=0)
    t_out = np.maximum(t1, t2).min(axis=0)
    t_in = np.where((t_in > 0.0) & (t_in <= reach), t_in, np.inf)
    return t_in, t_out
