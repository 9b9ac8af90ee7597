"""Input checks: every number of a PerceptionState is checked, on the fast path and the report."""

from __future__ import annotations

import dataclasses
import math

import pytest

from asildrive.messages import (
    DetectedObject,
    IntersectionInfo,
    JunctionExit,
    LaneRelation,
    ObjectClass,
    PerceptionState,
    Turn,
)
from asildrive.orchestrator.validation import (
    OBJECT_RANGES,
    OPTIONAL_OBJECT_RANGES,
    RANGES,
    _replace_path,
    problems_of,
)

CAR = DetectedObject(
    ObjectClass.VEHICLE, 0.9, 12.0, 1.0, 3.0, LaneRelation.EGO_LANE, heading_deg=-90.0
)
GOOD = PerceptionState(
    objects=(CAR,),
    intersection=IntersectionInfo(exits=(JunctionExit(Turn.LEFT, 40.0),)),
)


def _bad_values(lo: float, hi: float) -> list[object]:
    return [math.nan, math.inf, -math.inf, lo - 1.0, hi + 1.0, None, "1"]


def test_a_valid_state_has_no_problems() -> None:
    assert problems_of(GOOD) == []
    assert problems_of(PerceptionState()) == []


@pytest.mark.parametrize(("path", "lo", "hi", "worst"), RANGES)
def test_every_state_number_out_of_range_is_reported(
    path: str, lo: float, hi: float, worst: object
) -> None:
    for value in _bad_values(lo, hi):
        state = _replace_path(GOOD, path, value)
        assert [p.split("=")[0] for p in problems_of(state)] == [path], value


@pytest.mark.parametrize(("name", "lo", "hi", "worst"), OBJECT_RANGES)
def test_every_object_number_out_of_range_is_reported(
    name: str, lo: float, hi: float, worst: float
) -> None:
    for value in _bad_values(lo, hi):
        bad = dataclasses.replace(CAR, **{name: value})
        state = dataclasses.replace(GOOD, objects=(CAR, bad))
        assert [p.split("=")[0] for p in problems_of(state)] == [f"objects[1].{name}"], value


@pytest.mark.parametrize(("name", "lo", "hi"), OPTIONAL_OBJECT_RANGES)
def test_optional_object_numbers_may_be_unknown_but_not_bad(
    name: str, lo: float, hi: float
) -> None:
    unknown = dataclasses.replace(CAR, **{name: None})
    assert problems_of(dataclasses.replace(GOOD, objects=(unknown,))) == []
    for value in [math.nan, math.inf, lo - 1.0, hi + 1.0, "1"]:  # None means unknown
        bad = dataclasses.replace(CAR, **{name: value})
        state = dataclasses.replace(GOOD, objects=(bad,))
        assert [p.split("=")[0] for p in problems_of(state)] == [f"objects[0].{name}"], value


def test_a_bad_exit_length_is_reported() -> None:
    for value in (math.nan, -1.0, 1e8):
        exits = (JunctionExit(Turn.LEFT, 40.0), JunctionExit(Turn.RIGHT, value))
        state = dataclasses.replace(GOOD, intersection=IntersectionInfo(exits=exits))
        assert [p.split("=")[0] for p in problems_of(state)] == [
            "intersection.exits[1].free_length_m"
        ]
