"""The weather's look: per-weather constants of a frame (light, extinction, the sky, the
ground's multiply-add maps), cached per camera.

Fog and rain extinction follow :mod:`asildrive.world.weather` (Koschmieder, same
coefficients); night keeps a little ambient light plus the ego's low-beam cone. Weathers in
transition are quantised (:func:`quantised`) so the cache holds a handful of looks.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from asildrive.world.sensors.camera_geometry import CameraGeometry
from asildrive.world.sensors.camera_lights import headlight
from asildrive.world.sensors.spec import CameraSpec
from asildrive.world.weather import DEFAULT_EFFECTS, Weather, daylight

SKY_CLEAR = ((92, 138, 206), (178, 204, 232))  # top, horizon (RGB)
SKY_OVERCAST = ((142, 146, 154), (186, 189, 194))
SKY_NIGHT = ((6, 8, 16), (18, 20, 30))
AIR_DAY = np.array([196, 200, 206], np.float32)
AIR_NIGHT = np.array([16, 17, 22], np.float32)
BEAM_SHEEN = np.array([200.0, 196.0, 180.0])  # low beams reflected by a wet road
BEAM_AIR = np.array([70.0, 70.0, 64.0])  # low beams scattered back by fog and rain


@dataclasses.dataclass(frozen=True)
class Look:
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
        return transmittance(d, self.beta_rain, self.beta_fog, self.fog_start_m)


class LookTable:
    """The looks of one camera, built on demand and cached per (quantised) weather."""

    def __init__(self, geometry: CameraGeometry, beam: np.ndarray) -> None:
        self.geometry = geometry
        self._beam = beam  # (H, W) low-beam backscatter (camera_lights.beam_backscatter)
        self._ground_head = headlight(geometry.ground_x, geometry.ground_y).astype(np.float32)[
            ..., None
        ]
        cos_i = geometry.spec.z_m / geometry.ground_depth  # incidence from the normal
        self._fresnel = (0.04 + 0.96 * (1.0 - cos_i) ** 5).astype(np.float32)[..., None]

    def __call__(self, weather: Weather) -> Look:
        """The look of ``weather`` (quantised first)."""
        return self._look(quantised(weather))

    @functools.lru_cache(maxsize=64)  # noqa: B019 - a handful of weathers per camera
    def _look(self, w: Weather) -> Look:
        """Per-weather constants: light, extinction (the weather model's Koschmieder
        coefficients), the sky, and the ground's multiply-add maps."""
        cfg, geo = DEFAULT_EFFECTS, self.geometry
        day, cloud, rain = daylight(w), w.cloudiness / 100.0, w.precipitation / 100.0
        beta_rain = cfg.contrast_ln / cfg.rain_visibility_full_m * rain**cfg.rain_exponent
        beta_fog = cfg.contrast_ln / cfg.fog_visibility_full_m * w.fog_density / 100.0
        air = AIR_DAY * (0.35 + 0.65 * (1.0 - 0.3 * cloud)) * day + AIR_NIGHT * (1.0 - day)
        ambient = 0.05 + 0.95 * day * (1.0 - 0.35 * cloud)
        wet = max(w.wetness, w.precipitation_deposits, w.precipitation) / 100.0
        sky = sky_gradient(geo.spec, geo.v_horizon, day, cloud, air, beta_rain + beta_fog)
        trans = transmittance(geo.ground_depth, beta_rain, beta_fog, w.fog_distance)
        mul, add = self._ground_maps(day, ambient, wet, air, sky, trans[..., None])
        return Look(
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
        horizon = sky[int(max(self.geometry.v_horizon, 0)), 0].astype(f32)
        sheen = (
            self._fresnel * wet * (horizon * f32(0.7) * ambient + night * head * f32(BEAM_SHEEN))
        )
        beam = self._beam[self.geometry.v_ground :, :, None] * (night * f32(BEAM_AIR))
        add = sheen * trans + (air.astype(f32) + beam) * (f32(1.0) - trans)
        return mul, add.astype(f32, copy=False)


def quantised(w: Weather) -> Weather:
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


def transmittance(
    d: np.ndarray | float, beta_rain: float, beta_fog: float, fog_start_m: float
) -> np.ndarray:
    """Share of light over ``d`` metres: rain everywhere, fog beyond its start."""
    d = np.asarray(d, dtype=np.float32)
    return np.exp(-beta_rain * d - beta_fog * np.maximum(d - fog_start_m, 0.0))


def sky_gradient(
    spec: CameraSpec, v_horizon: float, day: float, cloud: float, air: np.ndarray, beta: float
) -> np.ndarray:
    """(H, W, 3) float32 sky: clear blue / overcast grey / night, top to horizon, hazed."""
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
