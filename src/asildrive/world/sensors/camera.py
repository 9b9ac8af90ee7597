"""The forward camera: an RGB image of the embedded world, rendered with numpy and OpenCV.

One frame, in order:

1. *Sky*: a vertical gradient from the weather (clear blue, overcast grey, night), hazed by fog.
2. *Ground*: the :class:`StaticScene` texture sampled through the ground homography
   image pixel -> ego ground plane (fixed per camera) -> map (the ego pose) -> texel, in bands
   of rows that pick a mip level by the pixel's lateral footprint and average ``k`` samples
   down the pixel's (long) depth footprint: thin markings far away fade instead of flickering.
   Water darkens the dark asphalt more than paint; lighting, the wet sheen (sky and low beams
   reflected at grazing angles) and fog are one multiply-add with per-pixel maps precomputed
   per camera and weather (the ground's depth per pixel is fixed).
3. *Buildings*: one ray per image column against the wall segments (ray casting): the nearest
   wall gives the column's wall distance, the rows between its foot and top, a window pattern.
4. *Road users and traffic lights*: 3D boxes (vehicles: body + cabin; cyclists: bike + rider;
   pedestrians: body + head; lights: pole + head with three lamps, the lit one from
   ``obs.lights``) projected and filled far-to-near, clipped at the near plane, hidden in the
   columns where a wall is nearer.
5. *Effects*: lamp glow and wet-road reflections of lamps at night, rain streaks and lens
   droplets, sensor noise. Fog and rain extinction follow :mod:`asildrive.world.weather`
   (Koschmieder, same coefficients); night keeps a little ambient light plus the ego's low-beam
   cone (ground map precomputed; objects lit by their position in it).

Deterministic: the same observation and seed give the same image.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import zlib

import cv2
import numpy as np

from asildrive.messages import ObjectClass, TrafficLightState
from asildrive.world.base import ActorState, Observation
from asildrive.world.sensors.scene import (
    GRASS,
    LIGHT_HEAD_M,
    LIGHT_POLE_M,
    StaticScene,
)
from asildrive.world.sensors.spec import CameraSpec
from asildrive.world.weather import DEFAULT_EFFECTS, Weather, daylight

MAX_SAMPLES_PER_ROW = 16  # depth supersampling cap of one image row
DEPTH_STRIDE = 2.5  # [texels] largest spacing of the depth samples before a coarser level
NEAR_M = 0.2  # near clipping plane (camera depth)
MAX_RANGE_M = 120.0  # road users and lights farther than this are not drawn
LAMP_RADIUS_M = 0.11
HEADLAMP_X_M = 2.3  # ego low beams: ahead of the ego centre
LAYERS = 4  # precomputed rain / droplet layers
STREAK_ALPHA = 0.3  # opacity of a rain streak's core at precipitation 100
WET_DARKENING = 0.5  # a wet road's dark asphalt loses up to this share of its brightness

SKY_CLEAR = ((92, 138, 206), (178, 204, 232))  # top, horizon (RGB)
SKY_OVERCAST = ((142, 146, 154), (186, 189, 194))
SKY_NIGHT = ((6, 8, 16), (18, 20, 30))
AIR_DAY = np.array([196, 200, 206], np.float32)
AIR_NIGHT = np.array([16, 17, 22], np.float32)
GLASS = np.array([70, 84, 100], np.float32)
LIT_WINDOW = np.array([255, 214, 150], np.float32)
LAMP_ON = {"r": (255, 36, 24), "y": (255, 186, 0), "g": (40, 255, 110)}
LAMP_OFF = (44, 40, 38)
LAMP_STATES = (TrafficLightState.RED, TrafficLightState.YELLOW, TrafficLightState.GREEN)  # "ryg"
HEADLAMP = (255, 246, 222)
TAIL_LAMP = (215, 24, 18)
POLE = (96.0, 98.0, 100.0)
HOUSING = (36.0, 38.0, 38.0)
FLOOR_M, BAY_M = 3.2, 3.0  # window grid of the walls
BEAM_SHEEN = np.array([200.0, 196.0, 180.0])  # low beams reflected by a wet road
BEAM_AIR = np.array([70.0, 70.0, 64.0])  # low beams scattered back by fog and rain
SUN_MAP = np.array([0.6, -0.8])  # horizontal light direction that shades walls (map frame)
SUN_EGO = np.array([-0.45, 0.55])  # light direction that shades vertical faces (ego frame)
VEHICLE_COLORS = (
    (168, 20, 26),
    (30, 60, 140),
    (200, 200, 204),
    (28, 28, 30),
    (120, 124, 130),
    (230, 230, 226),
    (40, 100, 60),
    (210, 150, 30),
)


@dataclasses.dataclass(frozen=True)
class _Band:
    v0: int  # first image row
    rows: int
    level: int  # mip level sampled
    k: int  # samples per row
    pre: np.ndarray  # 3 x 3: band pixel (u, j, 1) -> ego ground (x, y, 1)


@dataclasses.dataclass(frozen=True)
class _Look:
    """Per-weather constants of a frame."""

    ambient: float  # light on surfaces, 0.05 at night .. 1 on a clear day
    night: float  # 1 - daylight: weight of the ego's headlights and of lamp glow
    wet: float  # 0..1 road wetness
    rain: float  # 0..1 precipitation
    wind: float  # 0..1
    beta_rain: float  # extinction coefficients [1/m]
    beta_fog: float
    fog_start_m: float
    air: np.ndarray  # (3,) airlight colour
    sky: np.ndarray  # (H, W, 3) float32
    ground_mul: np.ndarray  # (Hg, W, 1) float32
    ground_add: np.ndarray  # (Hg, W, 3) float32
    noise_sigma: float

    def transmittance(self, d: np.ndarray | float) -> np.ndarray:
        return _transmittance(d, self.beta_rain, self.beta_fog, self.fog_start_m)


@dataclasses.dataclass(frozen=True)
class _Boxes:
    """Boxes of a frame (map frame), each belonging to one drawn item."""

    corners: np.ndarray  # (B, 8, 3)
    color: np.ndarray  # (B, 3) float32
    item: np.ndarray  # (B,) int


@dataclasses.dataclass(frozen=True)
class _Lamps:
    pos: np.ndarray  # (N, 3) map frame
    facing: np.ndarray  # (N, 3) map-frame direction it shines to
    color: np.ndarray  # (N, 3) float32
    on: np.ndarray  # (N,) bool
    radius_m: np.ndarray  # (N,)
    item: np.ndarray  # (N,) int


class CameraRenderer:
    """Renders :class:`CameraSpec` images of a :class:`StaticScene` plus an observation."""

    def __init__(self, scene: StaticScene, spec: CameraSpec | None = None) -> None:
        self.scene = scene
        self.spec = spec or CameraSpec()
        self._geometry()
        self._bands = _bands(self.spec, self._hg_inv, self._v_ground, scene.ground.m_per_px)
        self._effects_layers()
        self._static_lights()

    # --- fixed per camera -----------------------------------------------------------------

    def _geometry(self) -> None:
        spec = self.spec
        self._k = spec.intrinsics()
        e = spec.ego_to_camera()
        self._rot, self._trans = e[:3, :3], e[:3, 3]
        hg = self._k @ np.column_stack((self._rot[:, 0], self._rot[:, 1], self._trans))
        self._hg_inv = np.linalg.inv(hg)
        self._v_horizon = spec.height / 2.0 - spec.focal_px * math.tan(
            math.radians(spec.pitch_down_deg)
        )
        self._v_ground = max(math.floor(self._v_horizon + 0.5) + 1, 0)
        u, v = np.meshgrid(np.arange(spec.width, dtype=float), np.arange(spec.height, dtype=float))
        pix = np.stack((u, v, np.ones_like(u)), axis=-1)
        rays = pix @ np.linalg.inv(self._k).T @ self._rot  # ego-frame ray per pixel
        self._tan_elev = (rays[..., 2] / np.hypot(rays[..., 0], rays[..., 1])).astype(np.float32)
        mid = rays[int(np.clip(round(self._v_horizon), 0, spec.height - 1))]
        self._col_dir = mid[:, :2] / np.hypot(mid[:, 0], mid[:, 1])[:, None]  # (W, 2) ego
        g = pix[self._v_ground :] @ self._hg_inv.T
        gx, gy = g[..., 0] / g[..., 2], g[..., 1] / g[..., 2]
        self._ground_xy = np.stack((gx, gy), axis=-1)
        self._ground_depth = np.sqrt(
            (gx - spec.x_m) ** 2 + (gy - spec.y_m) ** 2 + spec.z_m**2
        ).astype(np.float32)
        self._ground_head = _headlight(gx, gy).astype(np.float32)[..., None]
        cos_i = spec.z_m / self._ground_depth  # incidence from the normal
        self._fresnel = (0.04 + 0.96 * (1.0 - cos_i) ** 5).astype(np.float32)[..., None]

    def _effects_layers(self) -> None:
        h, w = self.spec.height, self.spec.width
        rng = np.random.default_rng(11)
        self._noise = rng.normal(0.0, 1.0, size=(2 * h, 2 * w, 3)).astype(np.float32)
        self._beam = np.zeros((h, w), np.float32)  # headlight backscatter in fog, lower centre
        yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
        self._beam[:] = np.exp(
            -(((xx - w / 2) / (0.28 * w)) ** 2)
            - ((yy - (self._v_horizon + 0.25 * h)) / (0.22 * h)) ** 2
        )
        self._drops = [_droplets(h, w, rng) for _ in range(LAYERS)]

    @functools.lru_cache(maxsize=16)  # noqa: B019 - a handful of weathers per renderer
    def _streaks(self, slant_deg: int) -> tuple[np.ndarray, ...]:
        rng = np.random.default_rng(13 + slant_deg)
        return tuple(
            _rain_layer(self.spec.height, self.spec.width, slant_deg, rng) for _ in range(LAYERS)
        )

    @functools.lru_cache(maxsize=64)  # noqa: B019
    def _look(self, w: Weather) -> _Look:
        """Per-weather constants: light, extinction (the weather model's Koschmieder
        coefficients), the sky, and the ground's multiply-add maps."""
        cfg = DEFAULT_EFFECTS
        day, cloud, rain = daylight(w), w.cloudiness / 100.0, w.precipitation / 100.0
        beta_rain = cfg.contrast_ln / cfg.rain_visibility_full_m * rain**cfg.rain_exponent
        beta_fog = cfg.contrast_ln / cfg.fog_visibility_full_m * w.fog_density / 100.0
        air = AIR_DAY * (0.35 + 0.65 * (1.0 - 0.3 * cloud)) * day + AIR_NIGHT * (1.0 - day)
        ambient = 0.05 + 0.95 * day * (1.0 - 0.35 * cloud)
        wet = max(w.wetness, w.precipitation_deposits, w.precipitation) / 100.0
        sky = _sky(self.spec, self._v_horizon, day, cloud, air, beta_rain + beta_fog)
        trans = _transmittance(self._ground_depth, beta_rain, beta_fog, w.fog_distance)
        mul, add = self._ground_maps(day, ambient, wet, air, sky, trans[..., None])
        return _Look(
            ambient=ambient,
            night=1.0 - day,
            wet=wet,
            rain=rain,
            wind=w.wind_intensity / 100.0,
            beta_rain=beta_rain,
            beta_fog=beta_fog,
            fog_start_m=w.fog_distance,
            air=air.astype(np.float32),
            sky=sky,
            ground_mul=mul,
            ground_add=add,
            noise_sigma=1.5 + 2.5 * rain + 4.0 * (1.0 - day),
        )

    def _ground_maps(
        self,
        day: float,
        ambient: float,
        wet: float,
        air: np.ndarray,
        sky: np.ndarray,
        trans: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """ground * mul + add: daylight and the ego's low beams, the wet sheen (the sky and
        the beams reflected at grazing angles), fog towards the airlight (lit by the beams)."""
        f32 = np.float32
        night, ambient, wet = f32(1.0 - day), f32(ambient), f32(wet)
        trans = trans.astype(f32, copy=False)
        head = self._ground_head
        mul = (ambient + night * f32(1.1) * head) * trans
        horizon = sky[int(max(self._v_horizon, 0)), 0].astype(f32)
        sheen = (
            self._fresnel * wet * (horizon * f32(0.7) * ambient + night * head * f32(BEAM_SHEEN))
        )
        beam = self._beam[self._v_ground :, :, None] * (night * f32(BEAM_AIR))
        add = sheen * trans + (air.astype(f32) + beam) * (f32(1.0) - trans)
        return mul, add.astype(f32, copy=False)

    # --- one frame ------------------------------------------------------------------------

    def render(self, obs: Observation, rng: int | np.random.Generator = 0) -> np.ndarray:
        """The RGB image (H, W, 3) uint8 of ``obs``; ``rng`` (a seed, mixed with the tick, or a
        generator) draws rain, droplets and noise."""
        gen = (
            rng if isinstance(rng, np.random.Generator) else np.random.default_rng((rng, obs.tick))
        )
        look = self._look(_quantised(obs.weather))
        pose = _ego_to_map(obs.ego.x, obs.ego.y, obs.ego.yaw)
        img = look.sky.copy()
        ground = self._ground(pose)
        if look.wet > 0.0:  # water darkens porous asphalt more than paint or stone
            k = WET_DARKENING * look.wet
            ground *= (1.0 - k) + (k / 255.0) * ground
        ground = ground * look.ground_mul + look.ground_add
        np.clip(ground, 0.0, 255.0, out=ground)
        img[self._v_ground :] = ground
        img = img.astype(np.uint8)
        wall_t = self._walls(img, pose, obs.ego.yaw, look)
        sources = self._objects(img, obs, pose, wall_t, look)
        return self._post(img, sources, look, gen)

    def _ground(self, pose: np.ndarray) -> np.ndarray:
        tex = self.scene.ground
        parts = []
        for band in self._bands:
            m = tex.map_to_texel(band.level) @ pose @ band.pre
            size = (self.spec.width, band.rows * band.k)
            flags = cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP
            s = cv2.warpPerspective(tex.levels[band.level], m, size, flags=flags, borderValue=GRASS)
            if band.k > 1:
                s = s.reshape(band.rows, band.k, self.spec.width, 3).sum(axis=1, dtype=np.uint16)
                parts.append(s.astype(np.float32) * (1.0 / band.k))
            else:
                parts.append(s.astype(np.float32))
        return np.concatenate(parts, axis=0)

    def _walls(self, img: np.ndarray, pose: np.ndarray, yaw: float, look: _Look) -> np.ndarray:
        """Draws the nearest wall of each column into ``img``; returns its distance (W,)."""
        walls, spec = self.scene.walls, self.spec
        w = spec.width
        if not len(walls.p):
            return np.full(w, np.inf)
        cam = pose @ np.array([spec.x_m, spec.y_m, 1.0])
        c, s = math.cos(yaw), math.sin(yaw)
        d = self._col_dir @ np.array([[c, s], [-s, c]])  # (W, 2) map frame
        facing = np.einsum("ij,ij->i", walls.normal, cam[:2] - walls.p) > 0.0
        idx = np.nonzero(facing)[0]
        p, e = walls.p[idx], walls.q[idx] - walls.p[idx]
        wv = p - cam[:2]
        denom = d[:, :1] * e[None, :, 1] - d[:, 1:] * e[None, :, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (wv[None, :, 0] * e[None, :, 1] - wv[None, :, 1] * e[None, :, 0]) / denom
            u = (wv[None, :, 0] * d[:, 1:] - wv[None, :, 1] * d[:, :1]) / denom
        t = np.where((np.abs(denom) > 1e-9) & (t > 0.05) & (u >= 0.0) & (u <= 1.0), t, np.inf)
        j = np.argmin(t, axis=1)
        cols = np.arange(w)
        dist = t[cols, j]
        hit = np.isfinite(dist)
        if not hit.any():
            return dist
        seg = idx[j]
        along = walls.along_m[seg] + u[cols, j] * np.hypot(e[j, 0], e[j, 1])
        along = np.where(hit, along, 0.0)  # columns without a wall: no window pattern
        self._paint_walls(img, dist, hit, seg, along, look)
        return dist

    def _paint_walls(
        self,
        img: np.ndarray,
        dist: np.ndarray,
        hit: np.ndarray,
        seg: np.ndarray,
        along: np.ndarray,
        look: _Look,
    ) -> None:
        """Per column a palette (wall, window, lit window; light and fog are per column), per
        pixel an index into it from the wall height the pixel's ray reaches."""
        walls, spec = self.scene.walls, self.spec
        reach = np.where(hit, dist, 1e4)
        z = spec.z_m + reach.astype(np.float32)[None, :] * self._tan_elev
        height = np.where(hit, walls.height_m[seg], -1.0).astype(np.float32)
        mask = (z >= 0.0) & (z <= height[None, :])
        rows = np.nonzero(mask.any(axis=1))[0]
        if not len(rows):
            return
        r0, r1 = int(rows[0]), int(rows[-1]) + 1
        z, mask = z[r0:r1], mask[r0:r1]
        floor = z * (1.0 / FLOOR_M)
        frac = floor - np.floor(floor)
        bay = along * (1.0 / BAY_M)
        in_bay = (bay - np.floor(bay)) > 0.25
        win = in_bay[None, :] & (frac > 0.32) & (frac < 0.72) & (floor > 1.0)
        index = win.astype(np.intp)
        if look.night > 0.5:
            key = np.floor(floor) * 7919.0 + (np.floor(bay) * 104729.0 + seg * 31.0)[None, :]
            index += win & (key % 97 < 25)
        palette = self._wall_palette(reach, seg, look)  # (W, 3, 3) uint8
        cols = np.arange(spec.width)[None, :]
        out = palette.reshape(-1, 3)[cols * 3 + index]
        cv2.copyTo(out, mask.astype(np.uint8), img[r0:r1])

    def _wall_palette(self, reach: np.ndarray, seg: np.ndarray, look: _Look) -> np.ndarray:
        walls, spec = self.scene.walls, self.spec
        shade = 0.62 + 0.38 * np.clip(walls.normal[seg] @ SUN_MAP, 0.0, 1.0)
        head = _headlight(spec.x_m + reach * self._col_dir[:, 0], reach * self._col_dir[:, 1])
        light = look.ambient + 0.7 * look.night * head
        trans = look.transmittance(reach)[:, None]
        haze = look.air[None, :] * (1.0 - trans)
        wall = walls.color[seg] * (shade * light)[:, None]
        glass = (GLASS * (0.55 + 0.45 * look.ambient))[None, :] * (0.9 * light)[:, None]
        lit = np.broadcast_to(LIT_WINDOW * 0.8, wall.shape)
        palette = np.stack((wall, glass, lit), axis=1) * trans[:, None] + haze[:, None]
        return np.clip(palette, 0, 255).astype(np.uint8)

    # --- road users and lights ------------------------------------------------------------

    def _static_lights(self) -> None:
        """Pole and housing boxes and lamp positions of every traffic-light head (fixed)."""
        heads = self.scene.lights
        n = len(heads)
        x = np.array([h.x for h in heads]).reshape(n)
        y = np.array([h.y for h in heads]).reshape(n)
        yaw = np.array([h.yaw for h in heads]).reshape(n)
        d, w, h = LIGHT_HEAD_M
        top = LIGHT_POLE_M
        one = np.ones(n)
        pole = _corners(x, y, yaw, 0.14 * one, 0.14 * one, 0.0 * one, top * one)
        body = _corners(x, y, yaw, d * one, w * one, (top - h) * one, top * one)
        self._light_corners = np.stack((pole, body), axis=1).reshape(-1, 8, 3)
        self._light_colors = np.tile(np.array([POLE, HOUSING], np.float32), (n, 1))
        c, s = np.cos(yaw), np.sin(yaw)
        z = top - 0.2 - 0.3 * np.arange(3)
        lx = x[:, None] + c[:, None] * (d / 2 + 0.01) + 0.0 * z
        ly = y[:, None] + s[:, None] * (d / 2 + 0.01) + 0.0 * z
        self._lamp_pos = np.stack((lx, ly, np.broadcast_to(z, lx.shape)), axis=-1).reshape(-1, 3)
        self._lamp_facing = np.repeat(np.column_stack((c, s, 0.0 * c)), 3, axis=0)
        self._light_xy = np.column_stack((x, y))

    def _objects(
        self, img: np.ndarray, obs: Observation, pose: np.ndarray, wall_t: np.ndarray, look: _Look
    ) -> list[tuple[np.ndarray, tuple[int, int, int], float]]:
        """Draws road users and traffic lights far-to-near; returns the lit lamps (camera
        point, colour, pixel radius) for the glow."""
        boxes, lamps, centers = self._frame_objects(obs, look)
        if not len(centers):
            return []
        to_cam = self._map_to_camera(pose)
        order, dist = self._item_order(centers, to_cam)
        if not len(order):
            return []
        faces = self._box_faces(boxes, to_cam, look, dist)
        lamp_px = self._lamp_pixels(lamps, to_cam, look)
        sources: list = []
        for item in order:
            sources += self._draw_item(img, item, dist[item], faces, lamp_px, wall_t)
        return sources

    def _frame_objects(self, obs: Observation, look: _Look) -> tuple[_Boxes, _Lamps, np.ndarray]:
        """Boxes and lamps of this frame: road users (items 0..A-1), then the lights."""
        rows, colors, items = [], [], []
        for k, a in enumerate(obs.actors):
            color = _actor_color(a)
            c, s = math.cos(a.yaw), math.sin(a.yaw)
            for dx, length, width, z0, z1, shade in _parts(a):
                rows.append((a.x + dx * c, a.y + dx * s, a.yaw, length, width, z0, z1))
                colors.append(tuple(v * shade for v in color))
                items.append(k)
        n_act = len(obs.actors)
        if rows:
            r = np.array(rows).T
            corners = np.concatenate((_corners(*r), self._light_corners))
        else:
            corners = self._light_corners
        color = np.concatenate((np.array(colors, np.float32).reshape(-1, 3), self._light_colors))
        head_item = n_act + np.arange(len(self.scene.lights))
        item = np.concatenate((np.array(items, int), np.repeat(head_item, 2)))
        boxes = _Boxes(corners, color, item)
        lamps = self._frame_lamps(obs, look, head_item)
        actor_xy = np.array([(a.x, a.y) for a in obs.actors]).reshape(-1, 2)
        return boxes, lamps, np.concatenate((actor_xy, self._light_xy))

    def _frame_lamps(self, obs: Observation, look: _Look, head_item: np.ndarray) -> _Lamps:
        states = {s.id: s.state for s in obs.lights}
        shown = [states.get(h.key) for h in self.scene.lights]
        on = np.array([st is lamp for st in shown for lamp in LAMP_STATES], dtype=bool)
        lit = np.array([LAMP_ON[name] for _ in shown for name in "ryg"], np.float32).reshape(-1, 3)
        color = np.where(on[:, None], lit, np.array(LAMP_OFF, np.float32))
        vehicles = [(k, a) for k, a in enumerate(obs.actors) if a.kind is ObjectClass.VEHICLE]
        v_pos, v_face, v_col, v_item = _vehicle_lamps(vehicles)
        vehicle_on = look.night > 0.5 or look.rain > 0.5
        return _Lamps(
            np.concatenate((v_pos, self._lamp_pos)),
            np.concatenate((v_face, self._lamp_facing)),
            np.concatenate((v_col, color)).astype(np.float32),
            np.concatenate((np.full(len(v_pos), vehicle_on), on)),
            np.concatenate((np.full(len(v_pos), 0.08), np.full(len(on), LAMP_RADIUS_M))),
            np.concatenate((v_item, np.repeat(head_item, 3))),
        )

    def _map_to_camera(self, pose: np.ndarray) -> np.ndarray:
        """4 x 4: map (x, y, z, 1) -> camera frame."""
        ego_from_map = np.eye(4)
        inv = np.linalg.inv(pose)
        ego_from_map[:2, :2], ego_from_map[:2, 3] = inv[:2, :2], inv[:2, 2]
        return self.spec.ego_to_camera() @ ego_from_map

    def _item_order(self, centers: np.ndarray, to_cam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Items that may be in view, far to near, and every item's horizontal distance."""
        cam = centers @ to_cam[:3, :2].T + to_cam[:3, 3]
        dist = np.hypot(cam[:, 0], cam[:, 2])
        half = self.spec.width / (2.0 * self.spec.focal_px)
        margin = 3.5  # [m] half the size of the largest road user, and more
        ahead = cam[:, 2] > -margin
        inside = np.abs(cam[:, 0]) - margin <= np.maximum(cam[:, 2], 0.0) * half + margin
        keep = np.nonzero(ahead & inside & (dist < MAX_RANGE_M))[0]
        return keep[np.argsort(-dist[keep], kind="stable")], dist

    def _box_faces(self, boxes: _Boxes, to_cam: np.ndarray, look: _Look, dist: np.ndarray) -> dict:
        """Visible faces of all boxes: item -> list of (int32 pixel polygon, colour)."""
        cam = boxes.corners @ to_cam[:3, :3].T + to_cam[:3, 3]  # (B, 8, 3)
        quads = cam[:, _FACE_INDEX]  # (B, 5, 4, 3)
        center = cam.mean(axis=1)
        fc = quads.mean(axis=2)
        normal = fc - center[:, None]
        front = np.einsum("bfi,bfi->bf", normal, fc) < 0.0
        front &= (quads[..., 2] >= NEAR_M).any(axis=2)
        ego = (center - self._trans) @ self._rot
        light = look.ambient + look.night * _headlight(ego[:, 0], ego[:, 1])
        trans = look.transmittance(np.linalg.norm(center, axis=1))
        n_ego = normal @ self._rot
        n_ego /= np.maximum(np.linalg.norm(n_ego, axis=2), 1e-9)[..., None]
        side = 0.62 + 0.33 * np.clip(n_ego[..., :2] @ SUN_EGO, 0.0, 1.0)
        shade = np.where(n_ego[..., 2] > 0.5, 1.0, side)  # (B, 5)
        base = boxes.color * (light * trans)[:, None]
        col = base[:, None, :] * shade[..., None] + (look.air * (1.0 - trans)[:, None])[:, None]
        col = np.clip(col, 0, 255)
        px = self._pixels(quads.reshape(-1, 3)).reshape((*quads.shape[:-1], 2))
        px = np.round(np.clip(px, -1e6, 1e6) * 4.0).astype(np.int32)
        needs_clip = (cam[..., 2] < NEAR_M).any(axis=1)
        out: dict = {}
        for b, f in zip(*np.nonzero(front), strict=True):
            poly = px[b, f]
            if needs_clip[b]:
                clipped = _clip_near(quads[b, f])
                if clipped is None:
                    continue
                poly = np.round(self._pixels(clipped) * 4.0).astype(np.int32)
            c = col[b, f]
            out.setdefault(int(boxes.item[b]), []).append((poly, (c[0], c[1], c[2])))
        return out

    def _lamp_pixels(self, lamps: _Lamps, to_cam: np.ndarray, look: _Look) -> dict:
        """Visible lamps: item -> list of (u, v, pixel radius, colour, on, camera point)."""
        cam = lamps.pos @ to_cam[:3, :3].T + to_cam[:3, 3]
        facing = lamps.facing @ to_cam[:3, :3].T
        seen = (cam[:, 2] > NEAR_M) & (np.einsum("ij,ij->i", facing, cam) < 0.0)
        idx = np.nonzero(seen)[0]
        if not len(idx):
            return {}
        cam, on = cam[idx], lamps.on[idx]
        uv = self._pixels(cam)
        radius = self.spec.focal_px * lamps.radius_m[idx] / cam[:, 2]
        trans = look.transmittance(cam[:, 2])
        trans = np.where(on, np.maximum(trans, 0.4), trans)  # an emitter punches through haze
        base = np.where(
            on[:, None], lamps.color[idx], lamps.color[idx] * (0.2 + 0.8 * look.ambient)
        )
        col = np.clip(base * trans[:, None] + look.air * (1.0 - trans)[:, None], 0, 255)
        out: dict = {}
        for k, i in enumerate(idx):
            c = col[k]
            entry = (
                uv[k, 0],
                uv[k, 1],
                radius[k],
                (int(c[0]), int(c[1]), int(c[2])),
                on[k],
                cam[k],
            )
            out.setdefault(int(lamps.item[i]), []).append(entry)
        return out

    def _draw_item(
        self,
        img: np.ndarray,
        item: int,
        dist: float,
        faces: dict,
        lamp_px: dict,
        wall_t: np.ndarray,
    ) -> list:
        polys, lamps = faces.get(item, []), lamp_px.get(item, [])
        if not polys and not lamps:
            return []
        us = [p[:, 0] for p, _ in polys] + [np.array([4.0 * lp[0] for lp in lamps])]
        allu = np.concatenate(us) / 4.0
        u0 = int(np.clip(np.floor(allu.min()) - 2, 0, self.spec.width))
        u1 = int(np.clip(np.ceil(allu.max()) + 3, 0, self.spec.width))
        if u1 <= u0:
            return []
        hidden = wall_t[u0:u1] < dist
        saved = img[:, u0:u1][:, hidden].copy() if hidden.any() else None
        for poly, color in polys:
            cv2.fillConvexPoly(img, poly, color, cv2.LINE_AA, shift=2)
        sources = []
        for u, v, radius, color, on, p in lamps:
            col = int(u) - u0
            if not 0 <= u < self.spec.width or (0 <= col < len(hidden) and hidden[col]):
                continue
            center = (round(u * 4), round(v * 4))
            cv2.circle(img, center, max(round(radius * 4), 2), color, -1, cv2.LINE_AA, shift=2)
            if on:
                sources.append((p, color, max(radius, 0.7)))
        if saved is not None:
            view = img[:, u0:u1]
            view[:, hidden] = saved
        return sources

    def _cam_to_ego(self, p: np.ndarray) -> np.ndarray:
        return self._rot.T @ (p - self._trans)

    def _ego_to_cam(self, p: np.ndarray) -> np.ndarray:
        return self._rot @ p + self._trans

    def _pixels(self, cam: np.ndarray) -> np.ndarray:
        z = np.maximum(cam[:, 2], 1e-6)
        f = self.spec.focal_px
        return np.column_stack(
            (cam[:, 0] / z * f + self.spec.width / 2.0, cam[:, 1] / z * f + self.spec.height / 2.0)
        )

    # --- effects --------------------------------------------------------------------------

    def _post(
        self, img: np.ndarray, sources: list, look: _Look, gen: np.random.Generator
    ) -> np.ndarray:
        h, w = self.spec.height, self.spec.width
        f = img.astype(np.float32)
        if sources and (look.night > 0.3 or look.wet > 0.2 or look.beta_fog > 0.02):
            f += self._glow(sources, look)
        if look.rain > 0.02:
            layers = self._streaks(round(8 + 25 * look.wind))
            layer = layers[int(gen.integers(LAYERS))]
            oy, ox = int(gen.integers(h)), int(gen.integers(w))
            alpha = layer[oy : oy + h, ox : ox + w, None] * (STREAK_ALPHA * look.rain)
            streak = 70.0 + 150.0 * look.ambient + 110.0 * look.night * self._beam[..., None]
            f += alpha * (streak - f)
            drops = self._drops[int(gen.integers(LAYERS))][..., None] * min(1.0, 1.3 * look.rain)
            blurred = cv2.blur(f, (9, 9)) * 1.04 + 4.0
            f += drops * (blurred - f)
        oy, ox = int(gen.integers(h)), int(gen.integers(w))
        f += self._noise[oy : oy + h, ox : ox + w] * look.noise_sigma
        return np.clip(f, 0, 255).astype(np.uint8)

    def _glow(self, sources: list, look: _Look) -> np.ndarray:
        """Halos of lit lamps (night, fog) and their streaky reflections on a wet road."""
        glow = np.zeros((self.spec.height, self.spec.width, 3), np.float32)
        halo = 0.5 * look.night + min(1.0, look.beta_fog * 10.0) * 0.4
        for p, color, radius in sources:
            u, v = self._pixels(p[None])[0]
            col = np.asarray(color, np.float32)
            if halo > 0.05:
                r = max(round(radius * 3.0), 2)
                cv2.circle(glow, (int(u), int(v)), r, tuple(float(c) for c in col * halo), -1)
            if look.wet > 0.2:
                mirror = self._cam_to_ego(p) * np.array([1.0, 1.0, -1.0])
                mu, mv = self._pixels(self._ego_to_cam(mirror)[None])[0]
                if self._v_horizon < mv < self.spec.height + 20:
                    axes = (max(round(radius * 1.2), 1), max(round(radius * 8.0), 3))
                    strength = look.wet * (0.25 + 0.5 * look.night)
                    cv2.ellipse(
                        glow,
                        (int(mu), int(mv)),
                        axes,
                        0,
                        0,
                        360,
                        tuple(float(c) for c in col * strength),
                        -1,
                    )
        return cv2.GaussianBlur(glow, (0, 0), 1.6)


# --- helpers ----------------------------------------------------------------------------------

# faces of a box from _box: top, then the four sides (corner indices)
_FACE_INDEX = np.array(((4, 5, 6, 7), (0, 3, 7, 4), (3, 2, 6, 7), (2, 1, 5, 6), (1, 0, 4, 5)))


def _corners(
    x: np.ndarray,
    y: np.ndarray,
    yaw: np.ndarray,
    length: np.ndarray,
    width: np.ndarray,
    z0: np.ndarray,
    z1: np.ndarray,
) -> np.ndarray:
    """(B, 8, 3) corners of oriented boxes (map frame): bottom (front-left, rear-left,
    rear-right, front-right), then the same on top."""
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    dx = np.outer(length / 2.0, [1.0, -1.0, -1.0, 1.0])
    dy = np.outer(width / 2.0, [1.0, 1.0, -1.0, -1.0])
    px, py = x[:, None] + c * dx - s * dy, y[:, None] + s * dx + c * dy
    bottom = np.stack((px, py, np.broadcast_to(z0[:, None], px.shape)), axis=-1)
    top = np.stack((px, py, np.broadcast_to(z1[:, None], px.shape)), axis=-1)
    return np.concatenate((bottom, top), axis=1)


def _vehicle_lamps(vehicles: list[tuple[int, ActorState]]) -> tuple[np.ndarray, ...]:
    """Head- and tail-lamp positions, facings, colours and items of vehicles (4 each)."""
    if not vehicles:
        z = np.zeros((0, 3))
        return z, z, z.astype(np.float32), np.zeros(0, int)
    item = np.array([k for k, _ in vehicles])
    a = np.array([(v.x, v.y, v.yaw, v.length_m, v.width_m) for _, v in vehicles])
    c, s = np.cos(a[:, 2]), np.sin(a[:, 2])
    sign = np.array([1.0, 1.0, -1.0, -1.0])
    side = np.array([-1.0, 1.0, -1.0, 1.0])
    lx = np.outer(a[:, 3] / 2.0 + 0.02, sign)
    ly = np.outer(a[:, 4] / 2.0 - 0.3, side)
    px = a[:, :1] + c[:, None] * lx - s[:, None] * ly
    py = a[:, 1:2] + s[:, None] * lx + c[:, None] * ly
    pz = np.broadcast_to(np.array([0.7, 0.7, 0.85, 0.85]), px.shape)
    pos = np.stack((px, py, pz), axis=-1).reshape(-1, 3)
    face = np.stack((c[:, None] * sign, s[:, None] * sign, 0.0 * px), axis=-1).reshape(-1, 3)
    color = np.tile(np.array([HEADLAMP, HEADLAMP, TAIL_LAMP, TAIL_LAMP], np.float32), (len(a), 1))
    return pos, face, color, np.repeat(item, 4)


def _clip_near(poly: np.ndarray) -> np.ndarray | None:
    """Sutherland-Hodgman clip of a camera-frame polygon against ``z >= NEAR_M``."""
    z = poly[:, 2]
    if (z >= NEAR_M).all():
        return poly
    if (z < NEAR_M).all():
        return None
    out = []
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        ina, inb = a[2] >= NEAR_M, b[2] >= NEAR_M
        if ina:
            out.append(a)
        if ina != inb:
            t = (NEAR_M - a[2]) / (b[2] - a[2])
            out.append(a + t * (b - a))
    return np.array(out) if len(out) >= 3 else None


def _parts(a: ActorState) -> list[tuple[float, float, float, float, float, float]]:
    """Boxes of a road user: (offset along its heading, length, width, z0, z1, shade)."""
    length, width = a.length_m, a.width_m
    if a.kind is ObjectClass.PEDESTRIAN:
        return [(0.0, 0.3, 0.45, 0.0, 1.45, 1.0), (0.0, 0.22, 0.22, 1.45, 1.75, 1.0)]
    if a.kind is ObjectClass.CYCLIST:
        return [(0.0, length, 0.12, 0.0, 0.95, 0.35), (-0.1, 0.45, 0.42, 0.95, 1.7, 1.0)]
    return [
        (0.0, length, width, 0.25, 0.95, 1.0),
        (-0.1 * length, 0.5 * length, 0.86 * width, 0.95, 1.48, 0.55),
    ]


def _actor_color(a: ActorState) -> tuple[float, float, float]:
    h = zlib.crc32(a.id.encode())
    if a.kind is ObjectClass.PEDESTRIAN:
        return ((60 + h % 140), (50 + (h >> 8) % 120), (60 + (h >> 16) % 140))
    if a.kind is ObjectClass.CYCLIST:
        return (40.0, 150.0, 200.0) if h % 2 else (220.0, 120.0, 30.0)
    return tuple(float(c) for c in VEHICLE_COLORS[h % len(VEHICLE_COLORS)])


def _quantised(w: Weather) -> Weather:
    """The weather for the look cache: a steady weather (whole-numbered fields, as every preset)
    as it is; one in transition in 2-unit steps of each 0-100 field and 2 deg of sun, so a storm
    rolling in or a dawn changes the look every few seconds instead of every tick."""

    def q(v: float) -> float:
        return float(v) if float(v).is_integer() else float(2 * round(v / 2))

    return dataclasses.replace(
        w,
        cloudiness=q(w.cloudiness),
        precipitation=q(w.precipitation),
        precipitation_deposits=q(w.precipitation_deposits),
        wind_intensity=q(w.wind_intensity),
        sun_azimuth_angle=q(w.sun_azimuth_angle),
        sun_altitude_angle=q(w.sun_altitude_angle),
        fog_density=q(w.fog_density),
        fog_distance=float(round(w.fog_distance)),
        wetness=q(w.wetness),
    )


def _ego_to_map(x: float, y: float, yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, x], [s, c, y], [0.0, 0.0, 1.0]])


def _headlight(x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
    """Low-beam illumination (0..~1.3) of a ground point (ego frame)."""
    dx = np.maximum(np.asarray(x, dtype=float) - HEADLAMP_X_M, 0.05)
    r = np.hypot(dx, y)
    spread = np.exp(-((np.arctan2(np.abs(y), dx) / 0.42) ** 2))
    falloff = np.minimum((10.0 / r) ** 1.1, 1.3) / (1.0 + (r / 45.0) ** 4)
    return np.where(np.asarray(x) > HEADLAMP_X_M, spread * falloff, 0.0)


def _bands(spec: CameraSpec, hg_inv: np.ndarray, v_ground: int, res: float) -> tuple[_Band, ...]:
    """Row bands of the ground with their mip level and depth samples per row."""
    rows = []
    for v in range(v_ground, spec.height):
        near = _ground_at(hg_inv, spec.width / 2.0, v + 0.5)
        far = _ground_at(hg_inv, spec.width / 2.0, v - 0.5)
        side = _ground_at(hg_inv, spec.width / 2.0 + 1.0, v)
        lateral = abs(side[1] - _ground_at(hg_inv, spec.width / 2.0, v)[1])
        depth = abs(far[0] - near[0]) if far[0] > 0 else 1e3
        level = int(np.clip(math.floor(math.log2(max(lateral / res, 1.0))), 0, 4))
        # depth samples may be up to DEPTH_STRIDE texels apart: coarser levels only far away
        spacing = depth / (res * MAX_SAMPLES_PER_ROW * DEPTH_STRIDE)
        level = max(level, int(np.clip(math.ceil(math.log2(max(spacing, 1.0))), 0, 4)))
        k = int(np.clip(math.ceil(depth / (res * 2**level)), 1, MAX_SAMPLES_PER_ROW))
        k = min(2 ** math.ceil(math.log2(k)), MAX_SAMPLES_PER_ROW)  # few bands: powers of 2
        rows.append((v, level, k))
    bands = []
    i = 0
    while i < len(rows):
        j = i
        while j + 1 < len(rows) and rows[j + 1][1:] == rows[i][1:]:
            j += 1
        v0, level, k = rows[i]
        n = j - i + 1
        s = np.array([[1.0, 0.0, 0.0], [0.0, 1.0 / k, v0 - 0.5 + 0.5 / k], [0.0, 0.0, 1.0]])
        bands.append(_Band(v0, n, level, k, hg_inv @ s))
        i = j + 1
    return tuple(bands)


def _ground_at(hg_inv: np.ndarray, u: float, v: float) -> tuple[float, float]:
    g = hg_inv @ np.array([u, v, 1.0])
    return g[0] / g[2], g[1] / g[2]


def _transmittance(
    d: np.ndarray | float, beta_rain: float, beta_fog: float, fog_start_m: float
) -> np.ndarray:
    """Share of light over ``d`` metres: rain everywhere, fog beyond its start."""
    d = np.asarray(d, dtype=np.float32)
    return np.exp(-beta_rain * d - beta_fog * np.maximum(d - fog_start_m, 0.0))


def _sky(
    spec: CameraSpec, v_horizon: float, day: float, cloud: float, air: np.ndarray, beta: float
) -> np.ndarray:
    top = np.array(SKY_CLEAR[0]) * (1 - cloud) + np.array(SKY_OVERCAST[0]) * cloud
    hor = np.array(SKY_CLEAR[1]) * (1 - cloud) + np.array(SKY_OVERCAST[1]) * cloud
    top = top * day + np.array(SKY_NIGHT[0]) * (1 - day)
    hor = hor * day + np.array(SKY_NIGHT[1]) * (1 - day)
    v = np.arange(spec.height, dtype=np.float32)
    t = np.clip(v / max(v_horizon, 1.0), 0.0, 1.0)[:, None] ** 1.5
    col = top[None, :] * (1 - t) + hor[None, :] * t
    haze = 1.0 - math.exp(-beta * 150.0)
    col = col * (1 - haze) + air[None, :] * haze
    return np.repeat(col[:, None, :], spec.width, axis=1).astype(np.float32)


def _rain_layer(h: int, w: int, slant_deg: int, rng: np.random.Generator) -> np.ndarray:
    """Streak alpha (2H, 2W) in [0, 1]: short slanted antialiased lines."""
    canvas = np.zeros((2 * h, 2 * w), np.uint8)
    n = int(0.012 * h * w)
    scale = w / 320.0
    a = math.radians(slant_deg)
    for _ in range(n):
        x, y = rng.uniform(0, 2 * w), rng.uniform(0, 2 * h)
        length = rng.uniform(10, 28) * scale
        x2, y2 = x + math.sin(a) * length, y + math.cos(a) * length
        level = int(rng.uniform(90, 255))
        cv2.line(
            canvas,
            (int(x * 4), int(y * 4)),
            (int(x2 * 4), int(y2 * 4)),
            level,
            1,
            cv2.LINE_AA,
            shift=2,
        )
    return cv2.GaussianBlur(canvas, (0, 0), 0.6).astype(np.float32) / 255.0


def _droplets(h: int, w: int, rng: np.random.Generator) -> np.ndarray:
    """Lens-droplet mask (H, W) in [0, 1]: soft discs."""
    canvas = np.zeros((h, w), np.float32)
    scale = w / 320.0
    for _ in range(14):
        x, y = rng.uniform(0, w), rng.uniform(0, h)
        r = rng.uniform(3, 9) * scale
        cv2.circle(canvas, (int(x), int(y)), int(r), 1.0, -1)
    return cv2.GaussianBlur(canvas, (0, 0), 1.5 * scale)
