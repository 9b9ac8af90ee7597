from __future__ import annotations

import itertools
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from asildrive.messages import Environment, WeatherTrend
from asildrive.world import weather as wx
from asildrive.world.weather import (
    DEFAULT_EFFECTS,
    FIELD_RANGES,
    UnknownPresetError,
    Weather,
    WeatherSchedule,
    camera_range_m,
    detection_probability,
    lidar_dropout,
    lidar_range_m,
    perception_limitation,
    preset,
    preset_names,
    road_friction,
    visibility_range_m,
)

CARLA_NAMES = {
    *(f"{k}Noon" for k in ("Clear", "Cloudy", "Wet", "WetCloudy", "SoftRain", "MidRainy")),
    "HardRainNoon",
    *(f"{k}Sunset" for k in ("Clear", "Cloudy", "Wet", "WetCloudy", "SoftRain", "MidRain")),
    "HardRainSunset",
    *(f"{k}Night" for k in ("Clear", "Cloudy", "Wet", "WetCloudy", "SoftRain", "MidRainy")),
    "HardRainNight",
}


def test_every_carla_preset_loads_by_exact_name() -> None:
    assert set(preset_names()) == CARLA_NAMES
    assert len(preset_names()) == 21
    for name in preset_names():
        w = preset(name)
        assert w.name == name
        for field, (low, high) in FIELD_RANGES.items():
            assert low <= getattr(w, field) <= high


def test_preset_values_are_carlas() -> None:
    hard, clear = preset("HardRainNoon"), preset("ClearNoon")
    assert hard.precipitation >= 80
    assert hard.precipitation_deposits >= 80  # CARLA's own `wetness` is 0 here (camera shader)
    assert hard.to_environment().wetness >= 80  # road wetness seen by the stack
    assert preset("HardRainNight").wetness == 100
    assert clear.precipitation == 0 and clear.precipitation_deposits == 0
    assert (clear.cloudiness, clear.sun_altitude_angle, clear.fog_density) == (5, 45, 2)


@pytest.mark.parametrize("name", sorted(CARLA_NAMES))
def test_day_and_night(name: str) -> None:
    w = preset(name)
    if name.endswith("Night"):
        assert w.sun_altitude_angle < 0 and w.is_night
    else:
        assert w.sun_altitude_angle > 0 and not w.is_night


def test_unknown_preset_lists_the_names() -> None:
    with pytest.raises(UnknownPresetError) as info:
        preset("Foo")
    message = str(info.value)
    assert isinstance(info.value, ValueError)
    assert "\n" not in message
    assert message.startswith("unknown weather preset 'Foo' (choose from: ClearNoon, ")
    assert all(name in message for name in CARLA_NAMES)


def test_bad_preset_documents_are_rejected() -> None:
    good = {f: 0.0 for f in FIELD_RANGES}
    with pytest.raises(ValueError, match="fields"):
        wx._parse_presets({"presets": {"X": {**good, "extra": 1.0}}})
    with pytest.raises(ValueError, match="precipitation"):
        wx._parse_presets({"presets": {"X": {**good, "precipitation": 120.0}}})
    with pytest.raises(ValueError, match="number"):
        wx._parse_presets({"presets": {"X": {**good, "fog_density": "thick"}}})
    with pytest.raises(ValueError, match="presets"):
        wx._parse_presets({})


def test_to_environment() -> None:
    env = preset("SoftRainNight").to_environment(WeatherTrend.WORSENING)
    assert env == Environment(
        weather_preset="SoftRainNight",
        precipitation=30.0,
        fog_density=60.0,
        wetness=60.0,
        cloudiness=60.0,
        sun_altitude_deg=-90.0,
        is_night=True,
        trend=WeatherTrend.WORSENING,
        fog_distance_m=0.75,
    )


@pytest.mark.parametrize(
    ("name", "near"),
    [("ClearNight", 0.0), ("WetNight", 0.0), ("CloudyNight", 59.1), ("HardRainNight", 98.5)],
)
def test_the_fog_near_the_car(name: str, near: float) -> None:
    """CARLA's ClearNight and WetNight fog starts 75 m off: none within 50 m of the car."""
    env = preset(name).to_environment()
    assert env.fog_density_near == pytest.approx(near, abs=0.05)


@pytest.mark.parametrize(
    ("start", "near"), [(25.0, 30.0), (math.nan, 60.0), (math.inf, 60.0), (80.0, 0.0)]
)
def test_the_fog_near_the_car_is_the_share_of_50_m_inside_it(start: float, near: float) -> None:
    assert Environment(fog_density=60.0, fog_distance_m=start).fog_density_near == near


def test_schedule_interpolates_at_mid_time() -> None:
    storm = WeatherSchedule.storm(preset("ClearNoon"), preset("HardRainNoon"), 10.0, 40.0)
    mid = storm.at(30.0)
    assert mid.precipitation == pytest.approx(50.0)  # (0 + 100) / 2
    assert mid.cloudiness == pytest.approx(52.5)  # (5 + 100) / 2
    assert mid.precipitation_deposits == pytest.approx(45.0)  # (0 + 90) / 2
    assert mid.wind_intensity == pytest.approx(55.0)  # (10 + 100) / 2
    assert mid.fog_density == pytest.approx(4.5)  # (2 + 7) / 2
    assert mid.sun_altitude_angle == pytest.approx(45.0)
    assert mid.name == "ClearNoon"
    quarter = storm.at(20.0)
    assert quarter.precipitation == pytest.approx(25.0)
    assert storm.at(0.0) == preset("ClearNoon")
    assert storm.at(50.0) == preset("HardRainNoon")
    assert storm.at(1e6) == preset("HardRainNoon")


def test_schedule_sorts_and_rejects_duplicates() -> None:
    a, b = preset("ClearNoon"), preset("CloudyNoon")
    assert WeatherSchedule([(5.0, b), (0.0, a)]).at(0.0) == a
    with pytest.raises(ValueError):
        WeatherSchedule([(1.0, a), (1.0, b)])
    with pytest.raises(ValueError):
        WeatherSchedule([])
    with pytest.raises(ValueError):
        WeatherSchedule.storm(a, b, 0.0, 0.0)


def test_trend() -> None:
    storm = WeatherSchedule.storm(preset("ClearNoon"), preset("HardRainNoon"), 10.0, 60.0)
    assert storm.trend(5.0) is WeatherTrend.STABLE  # before the storm
    assert storm.trend(30.0) is WeatherTrend.WORSENING
    assert storm.environment(30.0).trend is WeatherTrend.WORSENING
    assert storm.trend(200.0) is WeatherTrend.STABLE  # it has arrived
    assert WeatherSchedule.constant(preset("HardRainNight")).trend(42.0) is WeatherTrend.STABLE
    clearing = WeatherSchedule.storm(preset("HardRainNoon"), preset("ClearNoon"), 0.0, 60.0)
    assert clearing.trend(30.0) is WeatherTrend.IMPROVING


def test_road_friction() -> None:
    clear, wet, hard = (road_friction(preset(n)) for n in ("ClearNoon", "WetNoon", "HardRainNoon"))
    assert clear > wet > hard
    assert clear == pytest.approx(0.9)
    assert 0.55 <= hard <= 0.62
    for name in preset_names():
        assert 0.5 <= road_friction(preset(name)) <= 1.0


def test_ranges_drop_in_rain_and_at_night() -> None:
    clear, hard, night = preset("ClearNoon"), preset("HardRainNoon"), preset("ClearNight")
    assert visibility_range_m(clear) == pytest.approx(DEFAULT_EFFECTS.visibility_max_m)
    for f in (visibility_range_m, camera_range_m):
        assert f(hard) < f(clear)
        assert f(night) < f(clear)
    assert visibility_range_m(night) <= DEFAULT_EFFECTS.headlight_range_m
    # the LiDAR suffers less (relatively) from rain than the camera, and not at all from darkness
    lidar_loss = 1 - lidar_range_m(hard) / lidar_range_m(clear)
    camera_loss = 1 - camera_range_m(hard) / camera_range_m(clear)
    assert 0 < lidar_loss < camera_loss
    assert lidar_range_m(night) == lidar_range_m(clear)
    assert lidar_dropout(hard) > lidar_dropout(clear)


def test_detection_probability() -> None:
    for name in ("ClearNoon", "HardRainNoon", "HardRainNight"):
        w = preset(name)
        ps = [detection_probability(w, d) for d in range(0, 301, 5)]
        assert all(0.0 <= p <= 1.0 for p in ps)
        assert all(a >= b for a, b in itertools.pairwise(ps))
        assert ps[0] > ps[-1]
    at_30 = [detection_probability(preset(n), 30.0) for n in ("ClearNoon", "HardRainNoon")]
    assert at_30[0] > at_30[1]
    assert detection_probability(preset("ClearNight"), 30.0) < at_30[0]


def test_perception_limitation_order() -> None:
    names = ("ClearNoon", "SoftRainNoon", "HardRainNoon", "HardRainNight")
    values = [perception_limitation(preset(n)) for n in names]
    assert values == sorted(values) and len(set(values)) == 4
    assert values[0] == 0.0
    assert values[-1] > 0.8
    assert all(0.0 <= v <= 1.0 for v in values)


def _field(name: str) -> st.SearchStrategy[float]:
    low, high = FIELD_RANGES[name]
    if name == "fog_distance":
        high = 1000.0
    return st.floats(low, high, allow_nan=False)


weathers = st.builds(Weather, **{name: _field(name) for name in FIELD_RANGES})


@given(weathers, st.floats(0.0, 1000.0), st.floats(0.0, 1.0))
def test_effects_are_finite_and_in_range(w: Weather, distance: float, base: float) -> None:
    cfg = DEFAULT_EFFECTS
    mu = road_friction(w)
    assert cfg.mu_wet - cfg.mu_puddle_drop - 1e-9 <= mu <= cfg.mu_dry
    assert 0.0 < visibility_range_m(w) <= cfg.visibility_max_m
    assert 0.0 < camera_range_m(w) <= cfg.camera_max_m
    assert 0.0 < lidar_range_m(w) <= cfg.lidar_max_m
    assert 0.0 <= lidar_dropout(w) <= cfg.dropout_max
    assert 0.0 <= detection_probability(w, distance, base) <= 1.0
    assert 0.0 <= perception_limitation(w) <= 1.0
    assert 0.0 <= wx.severity(w) <= 100.0
    values = (mu, visibility_range_m(w), camera_range_m(w), lidar_range_m(w))
    assert all(math.isfinite(v) for v in values)
    assert w.to_environment().is_night == w.is_night


@given(weathers, weathers, st.floats(-10.0, 70.0))
def test_schedule_stays_between_keyframes(a: Weather, b: Weather, t: float) -> None:
    schedule = WeatherSchedule.storm(a, b, 0.0, 60.0)
    w = schedule.at(t)
    for field in FIELD_RANGES:
        lo, hi = sorted((getattr(a, field), getattr(b, field)))
        assert lo <= getattr(w, field) <= hi
    assert schedule.trend(t) in WeatherTrend


@given(weathers, st.floats(0.0, 100.0), st.floats(0.0, 100.0))
def test_friction_is_monotone(w: Weather, more_wet: float, more_deposits: float) -> None:
    wetter = Weather(
        **{
            **{f: getattr(w, f) for f in FIELD_RANGES},
            "wetness": max(w.wetness, more_wet),
            "precipitation_deposits": max(w.precipitation_deposits, more_deposits),
        }
    )
    assert road_friction(wetter) <= road_friction(w) + 1e-12
