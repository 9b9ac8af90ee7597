"""Messages round-trip through plain data; bad data names its path and the choices."""

from __future__ import annotations

import math

import pytest

from asildrive.bench.states import random_states
from asildrive.messages import PerceptionState, TrafficLightState, to_jsonable
from asildrive.serialization import DataError, from_data


def test_round_trip_of_varied_states() -> None:
    for state in random_states(50, seed=2):
        assert from_data(PerceptionState, to_jsonable(state)) == state


def test_partial_data_takes_defaults_and_nan_words() -> None:
    state = from_data(
        PerceptionState,
        {"ego_speed_kmh": 12, "front_distance_m": "nan", "traffic_light": {"state": "red"}},
    )
    assert state.ego_speed_kmh == 12.0 and math.isnan(state.front_distance_m)
    assert state.traffic_light.state is TrafficLightState.RED


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"speed": 3}, "unknown field 'speed'"),
        ({"traffic_light": {"state": "purple"}}, "choose from: none, red, yellow, green"),
        ({"ego_speed_kmh": "fast"}, "expected a number"),
        ({"objects": {"kind": "vehicle"}}, "expected a list"),
        ({"objects": [{"kind": "vehicle"}]}, "PerceptionState.objects[0]"),
        ([1, 2], "expected a mapping"),
    ],
)
def test_bad_data_is_named(data: object, message: str) -> None:
    with pytest.raises(DataError, match=None) as info:
        from_data(PerceptionState, data)
    assert message in str(info.value)
