"""Scenarios as data: shipped templates, the ``random`` scenario, strict user files."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from asildrive.messages import ScenarioCategory, SensorFault
from asildrive.world.base import WorldError
from asildrive.world.scenario import (
    HAZARDS,
    KEYS,
    FaultWindow,
    Scenario,
    ScenarioError,
    Storm,
    Traffic,
    load_scenario,
    random_scenario,
    scenario_names,
)
from asildrive.world.weather import preset, preset_names

SHIPPED = [n for n in scenario_names() if n != "random"]


def _write(tmp_path: Path, text: str, name: str = "mine.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _error(path: Path | str) -> str:
    with pytest.raises(ScenarioError) as info:
        load_scenario(str(path))
    message = str(info.value)
    assert "\n" not in message  # one line
    return message


# --- shipped templates and random ---------------------------------------------------------


def test_scenario_names_lists_random_first_then_the_templates_sorted() -> None:
    names = scenario_names()
    assert names[0] == "random"
    assert names[1:] == sorted(names[1:])
    assert {"heavy_rain", "sensor_dropout", "pedestrian_crosswalk"} <= set(names)
    assert len(SHIPPED) >= 6


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_template_loads(name: str) -> None:
    s = load_scenario(name)
    assert isinstance(s, Scenario)
    assert s.name == name
    assert s.description
    assert s.weather == "random" or preset(s.weather).name == s.weather
    assert s.hazard in HAZARDS
    assert set(s.hazard_params) == set(HAZARDS[s.hazard])
    assert s.steps >= 1
    assert isinstance(s.category, ScenarioCategory)
    assert s.source.endswith(f"{name}.yaml")
    if s.storm is not None:
        assert preset(s.storm.to).name == s.storm.to


def test_shipped_heavy_rain_values() -> None:
    s = load_scenario("heavy_rain")
    assert s.weather == "HardRainNoon"
    assert s.traffic == Traffic(vehicles=20, pedestrians=20, cyclists=2, parked=4)
    assert s.ego_speed_kmh == 20.0
    assert s.category is ScenarioCategory.ADVERSE_WEATHER


def test_shipped_sensor_dropout_has_its_fault_windows() -> None:
    s = load_scenario("sensor_dropout")
    assert {f.fault for f in s.faults} == {
        SensorFault.CAMERA_DROPOUT,
        SensorFault.LIDAR_DROPOUT,
        SensorFault.DELAYED_DATA,
    }
    dropouts = [f for f in s.faults if f.fault is not SensorFault.DELAYED_DATA]
    assert all(f.active(4.0) and f.active(8.9) and not f.active(9.0) for f in dropouts)


def test_random_is_deterministic_per_seed() -> None:
    assert load_scenario("random", seed=7) == load_scenario("random", seed=7)
    assert random_scenario(123) == random_scenario(123)
    assert load_scenario("random", seed=7) == random_scenario(7)


def test_random_differs_across_seeds() -> None:
    drawn = [random_scenario(seed) for seed in range(10)]
    assert len({(s.weather, s.traffic, s.ego_speed_kmh, s.storm) for s in drawn}) >= 5
    assert drawn[0] != drawn[1]


def test_random_draws_are_valid() -> None:
    for seed in range(40):
        s = random_scenario(seed)
        assert s.weather in preset_names()
        assert 5 <= s.traffic.vehicles <= 45
        assert 5 <= s.traffic.pedestrians <= 60
        assert 0 <= s.traffic.cyclists <= 8
        assert 0 <= s.traffic.parked <= 10
        assert s.ego_speed_kmh in (0.0, 10.0, 20.0)
        assert s.description.endswith(str(seed))
        if s.storm is not None:
            assert s.storm.to in preset_names()


# --- user files ---------------------------------------------------------------------------


def test_a_minimal_user_file_gets_the_defaults(tmp_path: Path) -> None:
    s = load_scenario(str(_write(tmp_path, "name: quiet\n")))
    assert s.name == "quiet"
    assert s.weather == "ClearNoon"
    assert s.traffic == Traffic()
    assert s.hazard == "none" and s.hazard_params == {}
    assert s.steps == 600
    assert s.category is ScenarioCategory.NOMINAL
    assert s.storm is None
    assert s.faults == ()


def test_a_full_user_file(tmp_path: Path) -> None:
    text = (
        "name: full\n"
        "description: every key\n"
        "weather: HardRainNight\n"
        "storm: {to: HardRainSunset, start_s: 4, duration_s: 12}\n"
        "traffic: {vehicles: 3, pedestrians: 4}\n"
        "ego: {speed_kmh: 30, start_edge: E1, route: [E1, E2]}\n"
        "steps: 50\n"
        "hazard: {kind: lead_brake, gap_m: 15}\n"
        "faults: [{fault: lidar_frozen, start_s: 1, duration_s: 2}]\n"
        "category: emergency\n"
        "target_distance_m: 80\n"
    )
    s = load_scenario(str(_write(tmp_path, text)))
    assert s.storm == Storm("HardRainSunset", 4.0, 12.0)
    assert s.traffic == Traffic(vehicles=3, pedestrians=4, cyclists=3, parked=6)
    assert (s.ego_speed_kmh, s.start_edge, s.route) == (30.0, "E1", ("E1", "E2"))
    assert s.hazard == "lead_brake"
    assert s.hazard_params == {"gap_m": 15.0, "at_s": 8.0, "decel_mps2": 7.0}
    assert s.faults == (FaultWindow(SensorFault.LIDAR_FROZEN, 1.0, 2.0),)
    assert s.category is ScenarioCategory.EMERGENCY
    assert s.target_distance_m == 80.0
    assert s.steps == 50


def test_file_name_is_the_default_name(tmp_path: Path) -> None:
    assert load_scenario(str(_write(tmp_path, "steps: 10\n", "my_town.yaml"))).name == "my_town"


def test_unknown_key_names_the_file_and_lists_the_keys(tmp_path: Path) -> None:
    path = _write(tmp_path, "name: x\nweathr: ClearNoon\n")
    message = _error(path)
    assert str(path) in message
    assert "'weathr'" in message
    assert all(key in message for key in KEYS)


def test_unknown_traffic_key(tmp_path: Path) -> None:
    message = _error(_write(tmp_path, "traffic: {cars: 3}\n"))
    assert "'cars'" in message and "vehicles" in message and "parked" in message


def test_unknown_hazard_lists_the_hazards(tmp_path: Path) -> None:
    path = _write(tmp_path, "hazard: {kind: meteor}\n")
    message = _error(path)
    assert str(path) in message
    assert "'meteor'" in message
    assert all(kind in message for kind in HAZARDS)


def test_hazard_given_as_a_bare_string_is_unknown(tmp_path: Path) -> None:
    message = _error(_write(tmp_path, "hazard: lead_brake\n"))
    assert "unknown hazard 'lead_brake'" in message


def test_unknown_hazard_parameter(tmp_path: Path) -> None:
    message = _error(_write(tmp_path, "hazard: {kind: close_lead, gap: 3}\n"))
    assert "'gap'" in message and "gap_m" in message


def test_unknown_weather_preset_lists_the_presets(tmp_path: Path) -> None:
    path = _write(tmp_path, "weather: Sunny\n")
    message = _error(path)
    assert str(path) in message
    assert "'Sunny'" in message
    assert all(name in message for name in preset_names())


def test_weather_random_is_accepted(tmp_path: Path) -> None:
    assert load_scenario(str(_write(tmp_path, "weather: random\n"))).weather == "random"


def test_unknown_storm_preset(tmp_path: Path) -> None:
    message = _error(_write(tmp_path, "storm: {to: Hail, start_s: 1, duration_s: 2}\n"))
    assert "'Hail'" in message and "HardRainNoon" in message


@pytest.mark.parametrize(
    ("line", "key"),
    [
        ("steps: -5", "steps"),
        ("steps: many", "steps"),
        ("steps: true", "steps"),
        ("target_distance_m: -1", "target_distance_m"),
        ("ego: {speed_kmh: 200}", "speed_kmh"),
        ("traffic: {vehicles: 1000}", "vehicles"),
        ("hazard: {kind: lead_brake, gap_m: -1}", "gap_m"),
        # faster than the world's bicycle type: libsumo refused to insert it (a traceback)
        ("hazard: {kind: cyclist_ahead, speed_mps: 8}", "speed_mps"),
        ("faults: [{fault: camera_dropout, start_s: -1}]", "start_s"),
    ],
)
def test_bad_number_names_the_key_and_range(tmp_path: Path, line: str, key: str) -> None:
    path = _write(tmp_path, f"name: x\n{line}\n")
    message = _error(path)
    assert str(path) in message
    assert f"{key} must be a number in [" in message or f"{key} must be an integer in [" in message


@pytest.mark.parametrize("line", ["steps: 1.5", "traffic: {vehicles: 2.5}"])
def test_counts_must_be_integers(tmp_path: Path, line: str) -> None:
    assert "must be an integer in [" in _error(_write(tmp_path, f"name: x\n{line}\n"))


def test_unknown_fault_and_category_list_the_choices(tmp_path: Path) -> None:
    message = _error(_write(tmp_path, "faults: [{fault: radar_dropout}]\n"))
    assert "'radar_dropout'" in message
    assert all(f.value in message for f in SensorFault)
    message = _error(_write(tmp_path, "category: boring\n"))
    assert "'boring'" in message
    assert all(c.value in message for c in ScenarioCategory)


def test_malformed_yaml_names_file_and_line(tmp_path: Path) -> None:
    path = _write(tmp_path, "name: x\nsteps: 10\nweather: a: b\n")
    message = _error(path)
    assert message.startswith(f"{path}:3: malformed YAML")


def test_malformed_yaml_unclosed_bracket_names_a_line(tmp_path: Path) -> None:
    path = _write(tmp_path, "name: x\nsteps: [3\ntraffic: {vehicles: 3}\n")
    message = _error(path)
    assert message.startswith(f"{path}:")
    assert "malformed YAML" in message
    line = int(message[len(str(path)) + 1 :].split(":")[0])
    assert 2 <= line <= 3


def test_a_file_that_is_not_a_mapping(tmp_path: Path) -> None:
    message = _error(_write(tmp_path, "- 1\n- 2\n"))
    assert "must be a mapping" in message and "weather" in message


def test_missing_yaml_file(tmp_path: Path) -> None:
    message = _error(tmp_path / "nope.yaml")
    assert "no such scenario file" in message and "nope.yaml" in message


def test_unknown_scenario_name_lists_the_choices() -> None:
    message = _error("no_such_scenario")
    assert "'no_such_scenario'" in message
    assert all(name in message for name in scenario_names())


def test_scenario_error_is_a_world_error() -> None:
    assert issubclass(ScenarioError, WorldError)
    assert issubclass(ScenarioError, ValueError)


def test_unknown_ego_key_is_rejected(tmp_path: Path) -> None:
    message = _error(_write(tmp_path, "ego: {speed: 20}\n"))
    assert "'speed'" in message and "speed_kmh" in message


@pytest.mark.parametrize("line", ["ego: 5", "faults: 5"])
def test_wrongly_shaped_sections_raise_scenario_error(tmp_path: Path, line: str) -> None:
    message = _error(_write(tmp_path, f"{line}\n"))
    assert "mine.yaml" in message


# --- overrides and fault windows ----------------------------------------------------------


def test_with_overrides_validates_the_preset() -> None:
    base = load_scenario("heavy_rain")
    with pytest.raises(ScenarioError) as info:
        base.with_overrides(weather="Sunny")
    assert "--weather" in str(info.value) and "HardRainNight" in str(info.value)
    changed = base.with_overrides(weather="ClearNight", steps=20)
    assert (changed.weather, changed.steps) == ("ClearNight", 20)
    assert (base.weather, base.steps) == ("HardRainNoon", 600)  # the original is unchanged
    assert base.with_overrides() == base
    assert dataclasses.replace(changed, weather=base.weather, steps=base.steps) == base


def test_fault_window_active_is_half_open() -> None:
    window = FaultWindow(SensorFault.CAMERA_DROPOUT, start_s=3.0, duration_s=5.0)
    assert not window.active(2.999)
    assert window.active(3.0)
    assert window.active(7.999)
    assert not window.active(8.0)
    assert not FaultWindow(SensorFault.CAMERA_DROPOUT, 3.0, 0.0).active(3.0)  # empty window
