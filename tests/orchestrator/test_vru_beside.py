"""A walker standing beside the body does not hold the car when its sweep passes it (issue 16:
Town02 route 15 seed 2, a walker waiting beside the front corner of the car standing on the
crossing, each waiting for the other), and still does where the turn sweeps towards it."""

from __future__ import annotations

import math

import pytest

from asildrive.corridor import body_sweep_clearance_m
from asildrive.messages import (
    DetectedObject,
    LaneGeometry,
    LaneRelation,
    ObjectClass,
    PerceptionState,
)
from asildrive.orchestrator.arbiter import ArbiterConfig, emergency_checks
from asildrive.orchestrator.validation import sanitize

from .test_emergency_kind import _safety

STRAIGHT = tuple((float(x), 0.0) for x in range(1, 40, 2))


def _in_right_turn(radius_m: float) -> tuple[tuple[float, float], ...]:
    """The path of a car half-way through a right turn (bumper frame, y left): an arc from its
    rear axle, 3.8 m behind the bumper, tangent to its axis."""
    return tuple(
        (-3.8 + radius_m * math.sin(a), -radius_m * (1.0 - math.cos(a)))
        for a in (k * 0.1 for k in range(20))
    )


def _walker(distance: float, bearing: float, speed: float = 0.0, heading=None, kind=None):
    return DetectedObject(
        kind or ObjectClass.PEDESTRIAN,
        0.95,
        distance,
        0.0,
        bearing,
        lane=LaneRelation.SIDEWALK,
        speed_mps=speed,
        heading_deg=heading,
    )


def _holds(walker: DetectedObject, path=STRAIGHT, **fields) -> bool:
    """Whether the clearance holds the car, judged as the orchestrator does: on the state the
    input checks cleaned, with the perceived one beside it."""
    state = PerceptionState(objects=(walker,), path=path, **fields)
    clean, _ = sanitize(state, None)
    found = emergency_checks(clean, _safety(), ArbiterConfig(), raw=state)
    return any("from the front, inside the clearance" in e.reason for e in found)


def test_the_sweep_of_a_straight_path_keeps_the_flank_gap() -> None:
    # a point 1 m right of the flank, beside the front corner: 1 m all along a straight drive
    assert body_sweep_clearance_m(PerceptionState(path=STRAIGHT), -0.5, -2.05) == pytest.approx(
        1.0, abs=0.01
    )
    # a point ahead of the bumper on the axis is hit
    assert body_sweep_clearance_m(PerceptionState(path=STRAIGHT), 3.0, 0.0) == 0.0


def test_the_sweep_of_a_turn_cuts_towards_its_inner_side() -> None:
    turn = PerceptionState(path=_in_right_turn(5.0))
    straight = body_sweep_clearance_m(PerceptionState(path=STRAIGHT), -1.0, -1.95)
    assert body_sweep_clearance_m(turn, -1.0, -1.95) < straight - 0.5
    # the outer side is not cut
    assert body_sweep_clearance_m(turn, -1.0, 1.95) >= straight - 0.05


def test_unknown_points_paths_and_curvatures_are_hit() -> None:
    assert body_sweep_clearance_m(PerceptionState(path=STRAIGHT), math.nan, 1.0) == 0.0
    broken = PerceptionState(path=((1.0, 0.0), (math.nan, 0.0), (5.0, 0.0)))
    assert body_sweep_clearance_m(broken, -0.5, -2.05) == 0.0
    no_path = PerceptionState(lane=LaneGeometry(curvature_1pm=math.nan))
    assert body_sweep_clearance_m(no_path, -0.5, -2.05) == 0.0
    # without a path the lane's arc: a straight lane keeps the flank gap
    assert body_sweep_clearance_m(PerceptionState(), -0.5, -2.05) == pytest.approx(1.0, abs=0.01)


def test_a_path_that_turns_back_has_no_pursuit_point_and_is_hit() -> None:
    back = PerceptionState(path=((1.0, 0.0), (2.0, 0.0), (1.5, 0.0)))
    assert body_sweep_clearance_m(back, -0.5, -2.05) == 0.0


def test_an_unknown_path_holds_the_car() -> None:
    assert _holds(_walker(1.9, -102.0), ((1.0, 0.0), (math.inf, 0.0)))


def test_a_walker_waiting_beside_the_front_corner_lets_the_car_drive_on() -> None:
    # Town02 route 15 seed 2: 1.9 m from the bumper at -102 deg, standing on the sidewalk
    assert not _holds(_walker(1.9, -102.0))


@pytest.mark.parametrize(
    "walker",
    [
        _walker(1.9, -102.0, speed=1.2, heading=90.0),  # walking (towards the car)
        _walker(1.5, -60.0),  # ahead of the bumper line
        _walker(1.5, 95.0),  # beside, but only 0.44 m off the flank
        _walker(math.nan, -102.0),  # an unknown place
        _walker(1.9, -102.0, speed=math.nan),  # an unknown speed (the checks read it as 0)
        _walker(1.9, -102.0, kind=ObjectClass.CYCLIST),  # a cyclist: a vehicle about to move
    ],
)
def test_other_walkers_within_the_clearance_still_hold_the_car(walker) -> None:
    assert _holds(walker)


def test_a_walker_beside_the_inner_side_of_a_tight_turn_holds_the_car() -> None:
    walker = _walker(1.9, -120.0)  # 1.1 m behind the bumper line, 0.85 m off the right flank
    assert not _holds(walker)
    assert _holds(walker, _in_right_turn(5.0))
    assert not _holds(_walker(1.9, 120.0), _in_right_turn(5.0))  # on its outer side
