"""Weather by CARLA preset name, weather that changes during an episode, and its effects.

The presets (``weather_presets.yaml``) carry CARLA's real ``carla.WeatherParameters`` values,
so a scenario written for CARLA ("HardRainNight") means the same here. CARLA itself renders
weather for the RGB camera only; our world (SUMO + our sensor models) needs numbers instead, so
the effects model below turns a :class:`Weather` into tyre-road friction, sensor ranges, LiDAR
point loss, a detection probability and the paper's ``L_perception``. Every number of that model
lives in :class:`WeatherEffectsConfig`. All functions are pure, cheap (a few ``math`` calls;
they run every 50 ms tick) and return finite values.

Units: CARLA's: cloudiness, precipitation, precipitation_deposits, wind_intensity, fog_density
and wetness in [0, 100]; sun angles in degrees; fog_distance (where fog starts) in metres;
ranges in metres; time in seconds.
"""

from __future__ import annotations

import bisect
import dataclasses
import functools
import math
from collections.abc import Mapping, Sequence
from importlib import resources
from typing import Any

import yaml

from asildrive.errors import UserError
from asildrive.messages import Environment, WeatherTrend

NIGHT_SUN_ALTITUDE_DEG = 0.0  # is_night: the sun is below the horizon
CUSTOM_NAME = "Custom"  # name of a weather that is no preset

# field -> (low, high), inclusive, in CARLA's units
FIELD_RANGES: dict[str, tuple[float, float]] = {
    "cloudiness": (0.0, 100.0),
    "precipitation": (0.0, 100.0),
    "precipitation_deposits": (0.0, 100.0),
    "wind_intensity": (0.0, 100.0),
    "sun_azimuth_angle": (-360.0, 360.0),  # CARLA's presets use -1
    "sun_altitude_angle": (-90.0, 90.0),
    "fog_density": (0.0, 100.0),
    "fog_distance": (0.0, 1.0e6),  # m; CARLA allows [0, inf), we want finite
    "wetness": (0.0, 100.0),
}
NUMERIC_FIELDS: tuple[str, ...] = tuple(FIELD_RANGES)


class UnknownPresetError(UserError):
    """A weather preset name that CARLA does not have."""


@dataclasses.dataclass(frozen=True, slots=True)
class Weather:
    """One weather state, field for field as ``carla.WeatherParameters`` (validated)."""

    cloudiness: float = 0.0  # [0, 100]
    precipitation: float = 0.0  # [0, 100] rain intensity
    precipitation_deposits: float = 0.0  # [0, 100] puddles / water on the road
    wind_intensity: float = 0.0  # [0, 100]
    sun_azimuth_angle: float = 0.0  # deg
    sun_altitude_angle: float = 45.0  # deg, [-90, 90]; < 0 is night
    fog_density: float = 0.0  # [0, 100]
    fog_distance: float = 0.0  # m, where the fog starts
    wetness: float = 0.0  # [0, 100] (in CARLA: the camera's wet look only)
    name: str = CUSTOM_NAME
    _hash: int = dataclasses.field(default=0, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for field, (low, high) in FIELD_RANGES.items():
            value = getattr(self, field)
            if not (isinstance(value, (int, float)) and low <= value <= high):
                raise ValueError(f"weather {self.name!r}: {field}={value!r} not in [{low}, {high}]")
        fields = tuple(getattr(self, f) for f in (*NUMERIC_FIELDS, "name"))
        object.__setattr__(self, "_hash", hash(fields))

    def __hash__(self) -> int:  # the effect functions are cached per weather, called every tick
        return self._hash

    @property
    def is_night(self) -> bool:
        """True when the sun is below ``NIGHT_SUN_ALTITUDE_DEG`` (0 deg, the horizon)."""
        return self.sun_altitude_angle < NIGHT_SUN_ALTITUDE_DEG

    def to_environment(self, trend: WeatherTrend = WeatherTrend.STABLE) -> Environment:
        """The perception message's view of this weather.

        ``Environment.wetness`` is the road-surface wetness
        ``max(wetness, precipitation_deposits, precipitation)``: CARLA's own ``wetness`` is a
        camera shader value and is 0 in e.g. HardRainNoon, whose road is anything but dry.
        """
        return Environment(
            weather_preset=self.name,
            precipitation=self.precipitation,
            fog_density=self.fog_density,
            wetness=max(self.wetness, self.precipitation_deposits, self.precipitation),
            cloudiness=self.cloudiness,
            sun_altitude_deg=self.sun_altitude_angle,
            is_night=self.is_night,
            trend=trend,
            fog_distance_m=self.fog_distance,
        )


# --- presets ----------------------------------------------------------------------------------


def _parse_presets(data: Any) -> dict[str, Weather]:
    """Presets from the YAML document ``{presets: {Name: {field: value, ...}}}``; strict."""
    presets = data.get("presets") if isinstance(data, Mapping) else None
    if not isinstance(presets, Mapping) or not presets:
        raise ValueError("weather presets: expected a non-empty 'presets' mapping")
    parsed: dict[str, Weather] = {}
    for name, fields in presets.items():
        if not isinstance(fields, Mapping) or set(fields) != set(NUMERIC_FIELDS):
            keys = sorted(fields) if isinstance(fields, Mapping) else fields
            raise ValueError(f"weather preset {name!r}: fields {keys} != {sorted(NUMERIC_FIELDS)}")
        if any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in fields.values()):
            raise ValueError(f"weather preset {name!r}: every field must be a number")
        parsed[str(name)] = Weather(name=str(name), **{k: float(v) for k, v in fields.items()})
    return parsed


@functools.cache
def _presets() -> dict[str, Weather]:
    text = (resources.files("asildrive.world") / "weather_presets.yaml").read_text("utf-8")
    return _parse_presets(yaml.safe_load(text))


def preset_names() -> tuple[str, ...]:
    """CARLA's preset names, in the YAML's order (Noon, Sunset, Night)."""
    return tuple(_presets())


def preset(name: str) -> Weather:
    """The CARLA preset ``name`` (exact spelling); :class:`UnknownPresetError` otherwise."""
    try:
        return _presets()[name]
    except KeyError:
        choices = ", ".join(preset_names())
        raise UnknownPresetError(
            f"unknown weather preset {name!r} (choose from: {choices})"
        ) from None


# --- effects ----------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True, slots=True)
class WeatherEffectsConfig:
    """Every number of the effects model, the trend and the severity index.

    Physics / literature: dry-asphalt friction ~0.9 and wet ~0.7 (tyre-road handbooks);
    Koschmieder visibility ``V = ln(1/eps) / sigma`` with the 2 % contrast threshold
    (``ln 50 = 3.912``); rain extinction growing as a power ~0.67 of the rain rate (empirical
    power laws); low-beam headlights reaching ~60-80 m. *Design assumptions* (tune freely): the
    friction drop of puddles, the fog and rain visibilities at full CARLA intensity, the sensor
    maxima, the camera lens-rain loss, the LiDAR extinction scales and dropout law, the
    detection-probability shape and penalties, the ``L_perception`` weights and dead band, the
    severity weights and the trend threshold.
    """

    # road friction (coefficient, -)
    mu_dry: float = 0.9  # dry asphalt
    mu_wet: float = 0.7  # wet asphalt, thin water film
    mu_puddle_drop: float = 0.12  # extra loss at full deposits (puddles): floor 0.58
    # visibility (m)
    visibility_max_m: float = 150.0  # the stack's sensing horizon: clear-day cap
    headlight_range_m: float = 70.0  # night range with low beams
    twilight_low_deg: float = -6.0  # sun altitude of full darkness (civil twilight)
    twilight_high_deg: float = 6.0  # sun altitude of full daylight
    contrast_ln: float = 3.912  # ln(1/0.02): Koschmieder, 2 % contrast
    fog_visibility_full_m: float = 20.0  # visibility inside fog of density 100
    rain_visibility_full_m: float = 60.0  # visibility in rain of precipitation 100
    rain_exponent: float = 0.67  # extinction ~ intensity ** 0.67
    # camera
    camera_max_m: float = 150.0
    camera_lens_rain_loss: float = 0.2  # range fraction lost to drops on the lens at 100
    # lidar (active, 905 nm: unaffected by daylight, scatters less in rain than the camera)
    lidar_max_m: float = 100.0
    lidar_rain_scale: float = 0.5  # lidar extinction / camera extinction, rain
    lidar_fog_scale: float = 0.7  # lidar extinction / camera extinction, fog
    dropout_max: float = 0.5  # fraction of points lost at the worst
    dropout_rain_k: float = 1.0  # per unit precipitation (0..1)
    dropout_fog_k: float = 1.5  # per unit near fog (0..1)
    # camera detector
    detection_base: float = 0.98  # clear day, close range
    detection_half_range: float = 0.8  # P halves at this fraction of the camera range
    detection_exponent: float = 4.0  # steepness of the fall with distance
    detection_rain_penalty: float = 0.2  # at precipitation 100
    detection_fog_penalty: float = 0.2  # at near-fog density 100
    detection_night_penalty: float = 0.15  # in full darkness
    # L_perception
    limitation_camera_weight: float = 0.6
    limitation_lidar_weight: float = 0.25
    limitation_dropout_weight: float = 0.15
    limitation_deadband: float = 0.02  # raw values below this count as clear (0)
    # severity index and trend
    severity_precipitation_weight: float = 0.5
    severity_fog_weight: float = 0.3
    severity_cloudiness_weight: float = 0.2
    trend_threshold_per_s: float = 0.2  # severity points / s (1 point over a 5 s window)

    def __post_init__(self) -> None:
        if not 0.0 < self.mu_wet - self.mu_puddle_drop < self.mu_wet <= self.mu_dry:
            raise ValueError("WeatherEffectsConfig: need 0 < mu_wet - mu_puddle_drop < mu_dry")
        positive = ("visibility_max_m", "headlight_range_m", "camera_max_m", "lidar_max_m")
        if any(getattr(self, f) <= 0.0 for f in positive):
            raise ValueError(f"WeatherEffectsConfig: {positive} must be > 0")
        if self.twilight_high_deg <= self.twilight_low_deg:
            raise ValueError("WeatherEffectsConfig: twilight_high_deg must exceed twilight_low_deg")


DEFAULT_EFFECTS = WeatherEffectsConfig()


def _clamp01(x: float) -> float:
    return 0.0 if x < 0.0 else 1.0 if x > 1.0 else x


@functools.lru_cache(maxsize=256)  # called every tick with the same few weathers
def daylight(w: Weather, cfg: WeatherEffectsConfig = DEFAULT_EFFECTS) -> float:
    """Ambient light in [0, 1]: 0 below ``twilight_low_deg``, 1 above ``twilight_high_deg``."""
    span = cfg.twilight_high_deg - cfg.twilight_low_deg
    return _clamp01((w.sun_altitude_angle - cfg.twilight_low_deg) / span)


@functools.lru_cache(maxsize=256)  # called every tick with the same few weathers
def road_friction(w: Weather, cfg: WeatherEffectsConfig = DEFAULT_EFFECTS) -> float:
    """Tyre-road friction coefficient (-): ``mu_dry`` dry, down to ``mu_wet - mu_puddle_drop``.

    ``film = 1 - (1-wetness)(1-precipitation)(1-deposits)`` (fractions) takes friction from
    ``mu_dry`` to ``mu_wet``; puddles (deposits) take up to ``mu_puddle_drop`` more.
    Non-increasing in wetness, precipitation and deposits.
    """
    deposits = w.precipitation_deposits / 100.0
    dry = (1.0 - w.wetness / 100.0) * (1.0 - w.precipitation / 100.0) * (1.0 - deposits)
    return cfg.mu_dry - (cfg.mu_dry - cfg.mu_wet) * (1.0 - dry) - cfg.mu_puddle_drop * deposits


def _rain_extinction(w: Weather, cfg: WeatherEffectsConfig) -> float:
    """Rain extinction coefficient (1/m) for the camera / the eye."""
    intensity = w.precipitation / 100.0
    return cfg.contrast_ln / cfg.rain_visibility_full_m * intensity**cfg.rain_exponent


def _fog_extinction(w: Weather, cfg: WeatherEffectsConfig) -> float:
    """Fog extinction coefficient (1/m) beyond ``fog_distance``, linear in density."""
    return cfg.contrast_ln / cfg.fog_visibility_full_m * w.fog_density / 100.0


def _extinction_range(rain: float, fog: float, fog_start_m: float, contrast_ln: float) -> float:
    """Distance (m) where ``rain*d + fog*max(0, d - fog_start)`` reaches ``contrast_ln``."""
    if rain * fog_start_m >= contrast_ln:
        return contrast_ln / rain
    total = rain + fog
    return math.inf if total <= 0.0 else (contrast_ln + fog * fog_start_m) / total


@functools.lru_cache(maxsize=256)  # called every tick with the same few weathers
def visibility_range_m(w: Weather, cfg: WeatherEffectsConfig = DEFAULT_EFFECTS) -> float:
    """Visual range (m): min of the Koschmieder range in rain + fog and the light range.

    The light range is ``headlight_range_m`` in darkness, rising with :func:`daylight` to
    ``visibility_max_m`` (the cap, reached on a clear day).
    """
    light = cfg.headlight_range_m + (cfg.visibility_max_m - cfg.headlight_range_m) * daylight(
        w, cfg
    )
    rain, fog = _rain_extinction(w, cfg), _fog_extinction(w, cfg)
    return min(
        cfg.visibility_max_m, light, _extinction_range(rain, fog, w.fog_distance, cfg.contrast_ln)
    )


@functools.lru_cache(maxsize=256)  # called every tick with the same few weathers
def camera_range_m(w: Weather, cfg: WeatherEffectsConfig = DEFAULT_EFFECTS) -> float:
    """Camera range (m): the visibility (capped at ``camera_max_m``) less the lens-rain loss."""
    lens = 1.0 - cfg.camera_lens_rain_loss * w.precipitation / 100.0
    return min(cfg.camera_max_m, visibility_range_m(w, cfg)) * lens


@functools.lru_cache(maxsize=256)  # called every tick with the same few weathers
def lidar_range_m(w: Weather, cfg: WeatherEffectsConfig = DEFAULT_EFFECTS) -> float:
    """LiDAR range (m): the extinction range with the camera's coefficients scaled by
    ``lidar_rain_scale`` / ``lidar_fog_scale`` (< 1: degrades less), capped at ``lidar_max_m``;
    independent of daylight (active sensor)."""
    rain = cfg.lidar_rain_scale * _rain_extinction(w, cfg)
    fog = cfg.lidar_fog_scale * _fog_extinction(w, cfg)
    return min(cfg.lidar_max_m, _extinction_range(rain, fog, w.fog_distance, cfg.contrast_ln))


def _near_fog(w: Weather, range_m: float) -> float:
    """Fog density (0..1) weighted by how much of ``range_m`` lies inside the fog."""
    return w.fog_density / 100.0 * _clamp01(1.0 - w.fog_distance / range_m)


@functools.lru_cache(maxsize=256)  # called every tick with the same few weathers
def lidar_dropout(w: Weather, cfg: WeatherEffectsConfig = DEFAULT_EFFECTS) -> float:
    """Fraction of LiDAR points lost, in [0, dropout_max]:
    ``dropout_max * (1 - exp(-(k_rain * precipitation + k_fog * near_fog)))`` (fractions)."""
    load = cfg.dropout_rain_k * w.precipitation / 100.0
    load += cfg.dropout_fog_k * _near_fog(w, cfg.lidar_max_m)
    return cfg.dropout_max * (1.0 - math.exp(-load))


def detection_probability(
    w: Weather,
    distance_m: float,
    base: float = DEFAULT_EFFECTS.detection_base,
    cfg: WeatherEffectsConfig = DEFAULT_EFFECTS,
) -> float:
    """Probability in [0, 1] that the camera detector sees an object at ``distance_m``.

    ``base * 1/(1 + (d / (half_range * camera_range))**n) * (1 - rain - fog - night penalties)``;
    non-increasing in distance, precipitation, near fog and darkness.
    """
    d50, clear = _detection_terms(w, cfg)
    falloff = 1.0 / (1.0 + (max(distance_m, 0.0) / d50) ** cfg.detection_exponent)
    return _clamp01(base * falloff * clear)


@functools.lru_cache(maxsize=256)
def _detection_terms(w: Weather, cfg: WeatherEffectsConfig) -> tuple[float, float]:
    """(half-probability distance, 1 - weather penalties) of :func:`detection_probability`."""
    d50 = cfg.detection_half_range * camera_range_m(w, cfg)
    penalty = cfg.detection_rain_penalty * w.precipitation / 100.0
    penalty += cfg.detection_fog_penalty * _near_fog(w, cfg.camera_max_m)
    penalty += cfg.detection_night_penalty * (1.0 - daylight(w, cfg))
    return d50, 1.0 - penalty


@functools.lru_cache(maxsize=256)  # called every tick with the same few weathers
def perception_limitation(w: Weather, cfg: WeatherEffectsConfig = DEFAULT_EFFECTS) -> float:
    """The paper's ``L_perception`` in [0, 1]: 0 in clear daylight, ~0.9 in HardRainNight.

    ``raw = w_cam (1 - camera/camera_max) + w_lidar (1 - lidar/lidar_max)
    + w_drop dropout/dropout_max``, then ``clamp01((raw - deadband) / (1 - deadband))``.
    """
    raw = cfg.limitation_camera_weight * (1.0 - camera_range_m(w, cfg) / cfg.camera_max_m)
    raw += cfg.limitation_lidar_weight * (1.0 - lidar_range_m(w, cfg) / cfg.lidar_max_m)
    if cfg.dropout_max > 0.0:
        raw += cfg.limitation_dropout_weight * lidar_dropout(w, cfg) / cfg.dropout_max
    return _clamp01((raw - cfg.limitation_deadband) / (1.0 - cfg.limitation_deadband))


def severity(w: Weather, cfg: WeatherEffectsConfig = DEFAULT_EFFECTS) -> float:
    """Combined severity index in [0, 100]: weighted precipitation, fog density, cloudiness."""
    return (
        cfg.severity_precipitation_weight * w.precipitation
        + cfg.severity_fog_weight * w.fog_density
        + cfg.severity_cloudiness_weight * w.cloudiness
    )


# --- weather over time ------------------------------------------------------------------------


def _lerp(a: float, b: float, t: float) -> float:
    value = a + (b - a) * t
    return min(max(value, min(a, b)), max(a, b))  # no rounding past the keyframes


def interpolate(a: Weather, b: Weather, t: float, name: str | None = None) -> Weather:
    """Every numeric field linearly from ``a`` (t=0) to ``b`` (t=1); name ``a.name`` by default."""
    t = _clamp01(t)
    values = {f: _lerp(getattr(a, f), getattr(b, f), t) for f in NUMERIC_FIELDS}
    return Weather(name=a.name if name is None else name, **values)


class WeatherSchedule:
    """Keyframes ``(time_s, Weather)`` with linear interpolation in between.

    Before the first keyframe the first weather holds, after the last the last. Between two
    keyframes the numbers blend and the name is the previous keyframe's (the preset the episode
    is "in" until the next keyframe is reached; a :class:`Weather` built by hand is "Custom").
    """

    __slots__ = ("_times", "_weathers")

    def __init__(self, keyframes: Sequence[tuple[float, Weather]]) -> None:
        frames = sorted(((float(t), w) for t, w in keyframes), key=lambda frame: frame[0])
        if not frames:
            raise ValueError("WeatherSchedule needs at least one keyframe")
        times = [t for t, _ in frames]
        if not all(math.isfinite(t) for t in times) or len(set(times)) != len(times):
            raise ValueError(
                f"WeatherSchedule: keyframe times must be finite and distinct: {times}"
            )
        self._times = tuple(times)
        self._weathers = tuple(w for _, w in frames)

    @classmethod
    def constant(cls, weather: Weather) -> WeatherSchedule:
        return cls([(0.0, weather)])

    @classmethod
    def storm(
        cls, start: Weather, end: Weather, start_s: float, duration_s: float
    ) -> WeatherSchedule:
        """``start`` until ``start_s``, ramping linearly to ``end`` over ``duration_s`` (s)."""
        if not duration_s > 0.0:
            raise ValueError(f"storm duration_s must be > 0, got {duration_s}")
        return cls([(start_s, start), (start_s + duration_s, end)])

    @property
    def keyframes(self) -> tuple[tuple[float, Weather], ...]:
        return tuple(zip(self._times, self._weathers, strict=True))

    def at(self, time_s: float) -> Weather:
        """The weather at ``time_s`` (s)."""
        i = bisect.bisect_right(self._times, time_s) - 1
        if i < 0:
            return self._weathers[0]
        if i >= len(self._times) - 1:
            return self._weathers[-1]
        t0, t1 = self._times[i], self._times[i + 1]
        return interpolate(self._weathers[i], self._weathers[i + 1], (time_s - t0) / (t1 - t0))

    def trend(
        self, time_s: float, window_s: float = 5.0, cfg: WeatherEffectsConfig = DEFAULT_EFFECTS
    ) -> WeatherTrend:
        """WORSENING / IMPROVING when :func:`severity` rose / fell faster than
        ``trend_threshold_per_s`` over the past ``window_s`` (s), else STABLE."""
        if not window_s > 0.0:
            raise ValueError(f"window_s must be > 0, got {window_s}")
        rate = (
            severity(self.at(time_s), cfg) - severity(self.at(time_s - window_s), cfg)
        ) / window_s
        if rate > cfg.trend_threshold_per_s:
            return WeatherTrend.WORSENING
        if rate < -cfg.trend_threshold_per_s:
            return WeatherTrend.IMPROVING
        return WeatherTrend.STABLE

    def environment(self, time_s: float, window_s: float = 5.0) -> Environment:
        """``at(time_s).to_environment(trend(time_s, window_s))``."""
        return self.at(time_s).to_environment(self.trend(time_s, window_s))


WEATHER_FAMILIES = ("clear", "rain", "night")  # the benchmark's families: dry day, wet/rain, night


def weather_family(name: str) -> str:
    """``night`` below the horizon, else ``rain`` where it rains or the road is wet, else
    ``clear``."""
    w = preset(name)
    if w.is_night:
        return "night"
    return "rain" if w.precipitation > 0 or w.precipitation_deposits > 0 else "clear"
