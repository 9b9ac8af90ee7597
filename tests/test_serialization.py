"""Messages round-trip through plain data; bad data names its path and the choices."""

from __future__ import annotations

import math

import pytest

from asildrive.bench.states import random_states
from asildrive.messages import PerceptionState, TrafficLightState, to_jsonable
from asildrive.serialization import (
    INT,
    NUMBER,
    OBJECT,
    STR,
    DataError,
    from_data,
    read_json,
    read_text,
    shape_problem,
)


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


# --- JSON artifacts: a damaged file is one line naming it and the line ------------------------


@pytest.mark.parametrize(
    ("data", "message"),
    [
        (b"", "{p}: empty file, not a thing"),
        (b"  \n", "{p}: empty file, not a thing"),
        (b'{\n  "a": 1,\n  "b": [1, 2', "{p}:3: not a thing: cut short (the JSON ends unfinished)"),
        (b'{"a": "\xff"}', "{p}:1: not a thing: not UTF-8 text (byte 7)"),
        (b'{\n"a": 1,,\n}', "{p}:2: not a thing: not valid JSON ("),
        (b"[1]", "{p}: not a thing (a list, expected an object)"),
        (b'{"a": "x"}', "{p}: not a thing ('a' is \"x\", expected an integer)"),
        (b'{"b": 1}', "{p}: not a thing (no 'a')"),
    ],
)
def test_read_json_names_the_file_and_line(tmp_path, data: bytes, message: str) -> None:
    path = tmp_path / "doc.json"
    path.write_bytes(data)
    with pytest.raises(DataError) as info:
        read_json(path, "a thing", shape={"a": INT})
    text = str(info.value)
    assert text.startswith(message.format(p=path)) and "\n" not in text
    assert path.read_bytes() == data


def test_read_json_of_a_good_file_and_a_missing_one(tmp_path) -> None:
    path = tmp_path / "doc.json"
    path.write_bytes(b'{"a": 3, "more": [1]}')
    assert read_json(path, "a thing", shape={"a": INT})["more"] == [1]
    with pytest.raises(DataError, match=r"cannot read .*nope\.json: No such file"):
        read_json(tmp_path / "nope.json", "a thing")


def test_shape_problem_names_the_path() -> None:
    shape = {"x": [{"k": STR, "n": (NUMBER, None)}], "o": OBJECT}
    assert shape_problem({"x": [{"k": "a", "n": None}], "o": {}}, shape) is None
    assert shape_problem({"x": [{"k": "a", "n": True}], "o": {}}, shape) == (
        "'x[0].n' is true, expected a number or null"
    )
    assert shape_problem({"x": {}, "o": {}}, shape) == "'x' is an object, expected a list"
    assert shape_problem({"x": []}, shape) == "no 'o'"


def test_read_text_names_the_first_byte_that_is_not_utf8(tmp_path) -> None:
    path = tmp_path / "f.yaml"
    path.write_bytes(b"a: 1\nb: \xff\n")
    with pytest.raises(DataError) as info:
        read_text(path)
    assert str(info.value) == f"{path}:2: not UTF-8 text (byte 8; a binary file?)"
