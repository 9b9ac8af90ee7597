"""Our weather (CARLA's preset fields) as an OpenSCENARIO ``Environment``, and back to a preset.

The standard describes the environment physically; CARLA's presets are in percent. The
mapping (our choice, one line each):

- ``Sun``: elevation = the sun's altitude, azimuth = CARLA's azimuth (degrees to radians,
  wrapped to [0, 2 pi)), illuminance = 100,000 lx x our daylight factor;
- ``FractionalCloudCover``: cloudiness in oktas (100 % = eight oktas);
- ``Precipitation``: rain when precipitation > 0, intensity precipitation / 10 mm/h (CARLA's
  100, "hard rain", is 10 mm/h, heavy rain by the AMS definition);
- ``Fog``: the visual range that fog alone leaves (Koschmieder, our fog extinction), capped at
  100 km;
- ``Wind``: speed = wind intensity / 100 x 20 m/s;
- ``RoadCondition``: friction scale = our road friction / the dry friction, wetness from the
  deposits (dry, moist, wetWithPuddles, lowFlooded);
- ``TimeOfDay``: noon, sunset or night from the sun's altitude (the Sun element is the truth).

Reading back, the preset whose environment is nearest (exactly equal for a file we wrote) is
the scenario's weather: our model names presets, not free weather.
"""

from __future__ import annotations

import math
from typing import Any

from asildrive.world.weather import (
    DEFAULT_EFFECTS,
    Weather,
    daylight,
    preset,
    preset_names,
    road_friction,
)

MAX_VISUAL_RANGE_M = 100_000.0
FULL_SUN_LUX = 100_000.0
FULL_WIND_MPS = 20.0
OKTAS = (
    "zeroOktas",
    "oneOktas",
    "twoOktas",
    "threeOktas",
    "fourOktas",
    "fiveOktas",
    "sixOktas",
    "sevenOktas",
    "eightOktas",
)


def environment_values(w: Weather) -> dict[str, Any]:
    """The standard's environment attributes for ``w`` (rounded as written)."""
    fog = DEFAULT_EFFECTS.contrast_ln / DEFAULT_EFFECTS.fog_visibility_full_m * w.fog_density / 100
    visual = (
        MAX_VISUAL_RANGE_M
        if fog <= 0
        else min(MAX_VISUAL_RANGE_M, w.fog_distance + (DEFAULT_EFFECTS.contrast_ln / fog))
    )
    deposits = w.precipitation_deposits
    wetness = (
        "dry"
        if deposits <= 0 and w.precipitation <= 0
        else "moist"
        if deposits < 30
        else "wetWithPuddles"
        if deposits < 80
        else "lowFlooded"
    )
    altitude = w.sun_altitude_angle
    return {
        "sun_elevation": round(math.radians(altitude), 6),
        "sun_azimuth": round(math.radians(w.sun_azimuth_angle) % (2 * math.pi), 6),
        "sun_illuminance": round(FULL_SUN_LUX * daylight(w), 1),
        "cloud_cover": OKTAS[round(w.cloudiness / 100 * 8)],
        "precipitation": "rain" if w.precipitation > 0 else "dry",
        "precipitation_mmh": round(w.precipitation / 10, 3),
        "fog_visual_range": round(visual, 1),
        "wind_speed": round(w.wind_intensity / 100 * FULL_WIND_MPS, 3),
        "friction_scale": round(road_friction(w) / DEFAULT_EFFECTS.mu_dry, 4),
        "wetness": wetness,
        "hour": 12 if altitude >= 30 else 19 if altitude > 0 else 23,
    }


def to_environment(w: Weather) -> Any:
    """``w`` as a ``scenariogeneration`` Environment named after its preset."""
    from scenariogeneration import xosc

    v = environment_values(w)
    weather = xosc.Weather(
        cloudstate=getattr(xosc.FractionalCloudCover, v["cloud_cover"]),
        sun=xosc.Sun(v["sun_illuminance"], v["sun_azimuth"], v["sun_elevation"]),
        fog=xosc.Fog(v["fog_visual_range"]),
        precipitation=xosc.Precipitation(
            getattr(xosc.PrecipitationType, v["precipitation"]), v["precipitation_mmh"]
        ),
        wind=xosc.Wind(0.0, v["wind_speed"]),
    )
    return xosc.Environment(
        w.name,
        xosc.TimeOfDay(False, 2026, 6, 21, v["hour"], 0, 0),
        weather,
        xosc.RoadCondition(v["friction_scale"], wetness=getattr(xosc.Wetness, v["wetness"])),
    )


# how far apart two environments are: each attribute over its scale (categories: 0 or 1)
_SCALES = {
    "sun_elevation": 0.2,
    "sun_illuminance": 20_000.0,
    "precipitation_mmh": 1.0,
    "fog_visual_range": 50.0,
    "wind_speed": 5.0,
    "friction_scale": 0.05,
}


def nearest_preset(values: dict[str, Any]) -> tuple[str, bool]:
    """The preset whose environment is nearest ``values`` (the attributes a file gave; missing
    ones are not compared) and whether it matches exactly."""

    def distance(name: str) -> float:
        ours = environment_values(preset(name))
        total = 0.0
        for key, theirs in values.items():
            if theirs is None or key not in ours:
                continue
            if key in _SCALES:
                a, b = ours[key], theirs
                if key == "fog_visual_range":  # far ranges all read as clear
                    a, b = min(a, 1000.0), min(b, 1000.0)
                total += ((a - b) / _SCALES[key]) ** 2
            elif key != "sun_azimuth" and key != "hour":
                total += float(ours[key] != theirs)
        return total

    scores = {name: distance(name) for name in preset_names()}
    best = min(scores, key=lambda n: (scores[n], n))
    return best, scores[best] < 1e-6
