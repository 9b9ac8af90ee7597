"""The fault catalogue: names, durations at tick resolution, the latency accounting, choices."""

from __future__ import annotations

import pytest

from asildrive.defaults import TICK_S
from asildrive.evaluation.faults.catalogue import (
    FAULTS,
    SCENARIOS,
    FaultSuiteError,
    choose,
    held_ticks,
)
from asildrive.evaluation.faults.inject import tick_window, with_sensor_faults
from asildrive.messages import SensorFault
from asildrive.world.scenario import load_scenario


def test_the_catalogue_holds_every_fault_of_the_issue() -> None:
    for group in ("camera", "lidar", "both"):
        for n in (1, 5, 20):
            assert FAULTS[f"{group}_dropout_{n}"].duration_ticks == n
    assert FAULTS["both_dropout_5"].sensors == (
        SensorFault.CAMERA_DROPOUT,
        SensorFault.LIDAR_DROPOUT,
    )
    assert {"camera_frozen", "lidar_frozen", "delayed_data"} <= set(FAULTS)
    assert FAULTS["latency_2x"].latency_s == pytest.approx(0.1)
    assert FAULTS["latency_10x"].duration_ticks == 10
    for agent in ("safety", "situation", "planning", "behavior"):
        assert {FAULTS[f"{agent}_{m}"].mode for m in ("raises", "nan", "hangs")} == {
            "raise",
            "nan",
            "hang",
        }
    assert FAULTS["safety_hangs"].duration_ticks == 200  # 10 s
    assert FAULTS["safety_hangs"].paced and not FAULTS["safety_raises"].paced
    assert FAULTS["checkpoint_nan"].strategy == "curve"


@pytest.mark.parametrize(("latency", "ticks"), [(0.1, 2), (0.5, 10), (0.051, 2), (0.05, 1)])
def test_held_ticks_is_the_ceiling_of_latency_over_a_tick(latency: float, ticks: int) -> None:
    assert held_ticks(latency) == ticks


@pytest.mark.parametrize("start", [0, 1, 5, 75, 165, 318, 999])
@pytest.mark.parametrize("n", [1, 5, 20, 200])
def test_a_window_covers_exactly_its_ticks(start: int, n: int) -> None:
    start_s, duration_s = tick_window(start, n)
    scenario = load_scenario("lead_vehicle_emergency_brake")
    window = with_sensor_faults(scenario, FAULTS["camera_dropout_1"], 0).faults[0]
    window = type(window)(window.fault, start_s, duration_s)
    active = [k for k in range(start + n + 50) if window.active(k * TICK_S)]  # the world's clock
    assert active == list(range(start, start + n))


def test_sensor_windows_are_added_to_the_scenarios_own() -> None:
    scenario = load_scenario("sensor_dropout")
    faulted = with_sensor_faults(scenario, FAULTS["both_dropout_20"], 100)
    assert faulted.faults[: len(scenario.faults)] == scenario.faults
    assert [w.fault for w in faulted.faults[len(scenario.faults) :]] == [
        SensorFault.CAMERA_DROPOUT,
        SensorFault.LIDAR_DROPOUT,
    ]


def test_every_suite_scenario_is_shipped() -> None:
    for name, s in SCENARIOS.items():
        assert load_scenario(name).name == name
        assert s.start_tick >= 0 and s.why


def test_choose_names_the_valid_choices() -> None:
    assert choose(None, FAULTS, "fault") == list(FAULTS)
    assert choose("none, latency_2x,none", FAULTS, "fault") == ["none", "latency_2x"]
    with pytest.raises(FaultSuiteError, match=r"unknown scenario 'nope' \(choose from: lead_"):
        choose("nope", SCENARIOS, "scenario")
    with pytest.raises(FaultSuiteError, match="unknown fault"):
        choose(",", FAULTS, "fault")
