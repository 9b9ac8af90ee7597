"""Oracles: outcome precedence, the Leaderboard driving score and the per-tick judge."""

from __future__ import annotations

import dataclasses
import math
import types

import numpy as np
import pytest

from asildrive.messages import (
    IntersectionInfo,
    JunctionControl,
    LaneGeometry,
    ObjectClass,
    Outcome,
    TrafficLightInfo,
    TrafficLightState,
)
from asildrive.world.base import ActorState, EgoState, Event, EventKind
from asildrive.world.geometry import Obstacles
from asildrive.world.oracles import (
    MOVING_MPS,
    PENALTIES,
    THRESHOLDS,
    Oracle,
    OutcomeThresholds,
    boxes_block,
    driving_score,
    outcome,
    shadowed,
)

CROSSINGS = frozenset({":J1_c0_0", ":J2_c1_0", ":J4_c0_0"})  # the crossings the tests walk on
NO_BUILDINGS = types.SimpleNamespace(buildings=Obstacles.of([]), crossing_ids=CROSSINGS)
LANE = LaneGeometry()  # centred, 3.5 m wide
NO_LIGHT = TrafficLightInfo()
NO_JUNCTION = IntersectionInfo()


def _ego(x: float = 0.0, y: float = 0.0, speed: float = 5.0, yaw: float = 0.0) -> EgoState:
    return EgoState(x, y, yaw, speed, 0.0, 0.0, 4.7, 2.1, "E0", 0.0)


def _car(id: str, x: float, y: float = 0.0, yaw: float = 0.0, **kw: object) -> ActorState:
    return ActorState(id, ObjectClass.VEHICLE, x, y, yaw, 0.0, 4.5, 1.8, **kw)  # type: ignore[arg-type]


def _walker(id: str, x: float, y: float = 0.0, lane_id: str = "") -> ActorState:
    return ActorState(id, ObjectClass.PEDESTRIAN, x, y, 0.0, 1.2, 0.5, 0.5, lane_id)


def _events(kind: EventKind) -> list[Event]:
    return [Event(kind, 1)]


class Judge:
    """An Oracle fed one tick at a time, with defaults for everything not under test."""

    def __init__(self, network: object = NO_BUILDINGS) -> None:
        self.oracle = Oracle(network)
        self.tick = 0

    def __call__(
        self,
        ego: EgoState | None = None,
        actors: tuple[ActorState, ...] = (),
        lane: LaneGeometry = LANE,
        light: TrafficLightInfo = NO_LIGHT,
        junction: IntersectionInfo = NO_JUNCTION,
    ) -> list[EventKind]:
        self.tick += 1
        events = self.oracle.update(self.tick, ego or _ego(), actors, lane, light, junction)
        assert all(e.tick == self.tick for e in events)
        return [e.kind for e in events]


# --- outcome ------------------------------------------------------------------------------


def test_outcome_collision_beats_everything() -> None:
    events = [Event(EventKind.OFF_ROAD, 3), Event(EventKind.COLLISION_PEDESTRIAN, 5)]
    assert outcome(events, 500.0, completed=True, blocked=True) is Outcome.COLLISION


@pytest.mark.parametrize(
    "kind",
    [
        EventKind.COLLISION_VEHICLE,
        EventKind.COLLISION_PEDESTRIAN,
        EventKind.COLLISION_CYCLIST,
        EventKind.COLLISION_STATIC,
    ],
)
def test_every_collision_kind_is_a_collision(kind: EventKind) -> None:
    assert outcome(_events(kind), 0.0, completed=False, blocked=False) is Outcome.COLLISION


def test_outcome_precedence_below_collision() -> None:
    off = _events(EventKind.OFF_ROAD)
    assert outcome(off, 500.0, completed=True, blocked=True) is Outcome.OFF_ROAD
    assert outcome([], 500.0, completed=True, blocked=True) is Outcome.COMPLETED
    assert outcome([], 500.0, completed=False, blocked=True) is Outcome.BLOCKED
    assert outcome([], 500.0, completed=False, blocked=False) is Outcome.GOOD_PROGRESS
    assert outcome([], 10.0, completed=False, blocked=False) is Outcome.TIMEOUT


def test_outcome_good_progress_threshold() -> None:
    assert THRESHOLDS.good_progress_m == 100.0
    assert outcome([], 100.0, False, False) is Outcome.GOOD_PROGRESS
    assert outcome([], 99.99, False, False) is Outcome.TIMEOUT
    custom = OutcomeThresholds(good_progress_m=50.0)
    assert outcome([], 60.0, False, False, custom) is Outcome.GOOD_PROGRESS
    assert outcome([], 60.0, False, False) is Outcome.TIMEOUT


def test_non_terminal_infractions_do_not_change_the_outcome() -> None:
    events = [
        Event(EventKind.LANE_INVASION, 1),
        Event(EventKind.RED_LIGHT, 2),
        Event(EventKind.STOP_SIGN, 3),
        Event(EventKind.CROSSWALK_YIELD, 4),
    ]
    assert outcome(events, 150.0, False, False) is Outcome.GOOD_PROGRESS
    assert outcome(events, 5.0, False, False) is Outcome.TIMEOUT


def test_documented_thresholds() -> None:
    assert THRESHOLDS.max_ticks == 600
    assert THRESHOLDS.off_road_offset_m == 2.5
    assert MOVING_MPS == 0.3


# --- driving score ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kind", "penalty"),
    [
        (EventKind.COLLISION_PEDESTRIAN, 0.5),
        (EventKind.COLLISION_CYCLIST, 0.5),
        (EventKind.COLLISION_VEHICLE, 0.6),
        (EventKind.COLLISION_STATIC, 0.65),
        (EventKind.RED_LIGHT, 0.7),
        (EventKind.STOP_SIGN, 0.8),
        (EventKind.LANE_INVASION, 1.0),
        (EventKind.OFF_ROAD, 1.0),
        (EventKind.CROSSWALK_YIELD, 1.0),
    ],
)
def test_leaderboard_penalty_per_infraction(kind: EventKind, penalty: float) -> None:
    score, completion, pen = driving_score(_events(kind), 100.0, 200.0)
    assert completion == pytest.approx(0.5)
    assert pen == pytest.approx(penalty)
    assert score == pytest.approx(0.5 * penalty)
    assert PENALTIES.get(kind, 1.0) == penalty


def test_two_infractions_multiply() -> None:
    events = [Event(EventKind.COLLISION_PEDESTRIAN, 1), Event(EventKind.RED_LIGHT, 2)]
    assert driving_score(events, 200.0, 200.0) == pytest.approx((0.35, 1.0, 0.35))
    twice = [Event(EventKind.COLLISION_VEHICLE, 1), Event(EventKind.COLLISION_VEHICLE, 9)]
    assert driving_score(twice, 100.0, 100.0)[2] == pytest.approx(0.36)


def test_completion_is_capped_and_clean_runs_score_completion() -> None:
    assert driving_score([], 500.0, 200.0) == pytest.approx((1.0, 1.0, 1.0))
    assert driving_score([], 50.0, 200.0) == pytest.approx((0.25, 0.25, 1.0))
    assert driving_score([], -5.0, 200.0) == pytest.approx((0.0, 0.0, 1.0))
    assert driving_score([], 50.0, 0.0) == pytest.approx((0.0, 0.0, 1.0))


# --- collisions ---------------------------------------------------------------------------


def test_collision_is_edge_triggered() -> None:
    judge = Judge()
    touching = (_car("lead", 4.0),)  # ego front at 2.35 m, lead rear at 1.75 m
    apart = (_car("lead", 20.0),)
    assert judge(actors=touching) == [EventKind.COLLISION_VEHICLE]
    assert judge(actors=touching) == []  # still touching: the same collision
    assert judge(actors=touching) == []
    assert judge(actors=apart) == []
    assert judge(actors=touching) == [EventKind.COLLISION_VEHICLE]  # a new contact


def test_collision_event_names_the_other_actor() -> None:
    oracle = Oracle(NO_BUILDINGS)
    events = oracle.update(7, _ego(), (_car("lead", 4.0),), LANE, NO_LIGHT, NO_JUNCTION)
    assert events == [Event(EventKind.COLLISION_VEHICLE, 7, "vehicle lead", "lead")]


def test_bumpers_one_centimetre_into_each_other_collide() -> None:
    assert Judge()(actors=(_car("lead", 4.59),)) == [EventKind.COLLISION_VEHICLE]


def test_near_miss_is_no_collision() -> None:
    judge = Judge()
    # bumper to bumper at x = 2.35 + 2.25 = 4.6 m would be touching
    assert judge(actors=(_car("lead", 4.65),)) == []  # 5 cm gap
    assert judge(actors=(_car("lead", 4.7),)) == []
    assert judge(actors=(_car("side", 0.0, 2.1),)) == []  # alongside, 0.15 m apart


def test_touching_alongside_collides() -> None:
    assert Judge()(actors=(_car("side", 0.0, 1.9),)) == [EventKind.COLLISION_VEHICLE]


def test_two_actors_two_events_each_once() -> None:
    judge = Judge()
    actors = (_car("a", 4.0), _walker("p", -2.0, 1.2))
    assert sorted(k.value for k in judge(actors=actors)) == [
        "collision_pedestrian",
        "collision_vehicle",
    ]
    assert judge(actors=actors) == []


def test_parked_vehicle_is_a_static_collision() -> None:
    parked = _car("p1", 4.0, parked=True)
    assert Judge()(actors=(parked,)) == [EventKind.COLLISION_STATIC]


def test_cyclist_collision_kind() -> None:
    bike = ActorState("b", ObjectClass.CYCLIST, 3.0, 0.0, 0.0, 4.0, 1.8, 0.6)
    assert Judge()(actors=(bike,)) == [EventKind.COLLISION_CYCLIST]


def test_no_collision_while_the_ego_stands_still() -> None:
    judge = Judge()
    walker = (_walker("p", 2.4),)  # walked into the standing car's front bumper
    for _ in range(5):
        assert judge(ego=_ego(speed=0.0), actors=walker) == []
    assert judge(ego=_ego(speed=MOVING_MPS - 0.01), actors=walker) == []
    assert judge(ego=_ego(speed=MOVING_MPS - 0.01), actors=(_car("c", 4.0),)) == []


def test_contact_that_began_while_moving_is_not_recounted_after_a_stop() -> None:
    judge = Judge()
    lead = (_car("lead", 4.0),)
    assert judge(ego=_ego(speed=3.0), actors=lead) == [EventKind.COLLISION_VEHICLE]
    assert judge(ego=_ego(speed=0.0), actors=lead) == []  # stopped against it
    assert judge(ego=_ego(speed=1.0), actors=lead) == []  # creeps on: the same contact


def test_far_actor_is_not_tested() -> None:
    # centres more than 8 m apart are skipped even for a huge box
    bus = ActorState("bus", ObjectClass.VEHICLE, 9.0, 0.0, 0.0, 0.0, 20.0, 3.0)
    assert Judge()(actors=(bus,)) == []


def test_rotated_boxes_collide_by_their_true_shape() -> None:
    # a car crossing in front of the ego at right angles is 1.8 m deep along x
    crossing = _car("x", 2.35 + 0.9 - 0.1, 0.0, yaw=math.pi / 2.0)  # 0.1 m into the bumper
    assert Judge()(actors=(crossing,)) == [EventKind.COLLISION_VEHICLE]
    assert Judge()(actors=(dataclasses.replace(crossing, x=2.35 + 0.9 + 0.1),)) == []


def test_building_contact_is_a_static_collision_once() -> None:
    network = types.SimpleNamespace(
        buildings=Obstacles.of([[(10.0, -10.0), (30.0, -10.0), (30.0, 10.0), (10.0, 10.0)]]),
        crossing_ids=frozenset(),
    )
    judge = Judge(network)
    assert judge(ego=_ego(x=5.0)) == []  # front bumper at 7.35 m
    assert judge(ego=_ego(x=9.0)) == [EventKind.COLLISION_STATIC]  # front at 11.35 m
    assert judge(ego=_ego(x=9.2)) == []
    assert judge(ego=_ego(x=5.0)) == []
    assert judge(ego=_ego(x=9.0)) == [EventKind.COLLISION_STATIC]


# --- lane ---------------------------------------------------------------------------------


def _lane(offset: float) -> LaneGeometry:
    return LaneGeometry(center_offset_m=offset, lane_width_m=3.5)


def test_off_road_beyond_two_and_a_half_metres_edge_triggered() -> None:
    judge = Judge()
    assert judge(lane=_lane(2.5)) == [EventKind.LANE_INVASION]  # on the limit: not off road
    assert judge(lane=_lane(2.6)) == [EventKind.OFF_ROAD]
    assert judge(lane=_lane(3.0)) == []
    assert judge(lane=_lane(0.0)) == []
    assert judge(lane=_lane(-2.6)) == [EventKind.OFF_ROAD]  # to the right as well


def test_off_road_from_the_centre_reports_no_lane_invasion() -> None:
    assert Judge()(lane=_lane(-2.7)) == [EventKind.OFF_ROAD]


def test_lane_invasion_threshold_and_edge() -> None:
    # invading when |offset| + 1.05 (half ego width) > 1.75 (half lane) + 0.3: |offset| > 1.0
    judge = Judge()
    assert judge(lane=_lane(0.95)) == []
    assert judge(lane=_lane(1.05)) == [EventKind.LANE_INVASION]
    assert judge(lane=_lane(1.5)) == []
    assert judge(lane=_lane(0.2)) == []
    assert judge(lane=_lane(-1.2)) == [EventKind.LANE_INVASION]


def test_lane_invasion_depends_on_the_lane_width() -> None:
    wide = LaneGeometry(center_offset_m=1.5, lane_width_m=5.0)
    assert Judge()(lane=wide) == []  # 1.5 + 1.05 <= 2.5 + 0.3


# --- signals and crosswalks ---------------------------------------------------------------

RED_AHEAD = TrafficLightInfo(TrafficLightState.RED, 5.0)
APPROACH = IntersectionInfo(approaching=True, distance_m=5.0, control=JunctionControl.TRAFFIC_LIGHT)
INSIDE = IntersectionInfo(
    at_intersection=True, distance_m=0.0, control=JunctionControl.TRAFFIC_LIGHT
)


def test_entering_on_red_is_a_red_light_violation_once() -> None:
    judge = Judge()
    assert judge(light=RED_AHEAD, junction=APPROACH) == []
    assert judge(light=NO_LIGHT, junction=INSIDE) == [EventKind.RED_LIGHT]
    assert judge(light=NO_LIGHT, junction=INSIDE) == []  # still inside


@pytest.mark.parametrize(
    "light",
    [
        TrafficLightInfo(TrafficLightState.RED, 6.5),  # too far from the stop line
        TrafficLightInfo(TrafficLightState.GREEN, 3.0),
        TrafficLightInfo(TrafficLightState.YELLOW, 3.0),
        TrafficLightInfo(TrafficLightState.NONE, 3.0),
    ],
)
def test_no_red_light_violation(light: TrafficLightInfo) -> None:
    judge = Judge()
    assert judge(light=light, junction=APPROACH) == []
    assert judge(junction=INSIDE) == []


def test_red_light_only_on_entering() -> None:
    judge = Judge()
    assert judge(light=RED_AHEAD, junction=INSIDE) == []  # first tick: no previous light
    assert judge(light=RED_AHEAD, junction=INSIDE) == []  # already inside: not entering


def test_stop_sign_without_stopping() -> None:
    stop = IntersectionInfo(approaching=True, distance_m=8.0, control=JunctionControl.STOP)
    inside = dataclasses.replace(stop, at_intersection=True, distance_m=0.0)
    judge = Judge()
    assert judge(ego=_ego(speed=4.0), junction=stop) == []
    assert judge(ego=_ego(speed=3.0), junction=dataclasses.replace(stop, distance_m=2.0)) == []
    assert judge(ego=_ego(speed=3.0), junction=inside) == [EventKind.STOP_SIGN]


def test_stop_sign_with_a_stop() -> None:
    stop = IntersectionInfo(approaching=True, distance_m=8.0, control=JunctionControl.STOP)
    inside = dataclasses.replace(stop, at_intersection=True, distance_m=0.0)
    judge = Judge()
    assert judge(ego=_ego(speed=4.0), junction=stop) == []
    assert judge(ego=_ego(speed=0.2), junction=dataclasses.replace(stop, distance_m=1.0)) == []
    assert judge(ego=_ego(speed=3.0), junction=inside) == []


def test_passing_a_pedestrian_on_a_crosswalk_once_per_crossing() -> None:
    judge = Judge()
    back = _ego(x=-15.0)  # each walker is first seen on its crossing from 15 m back
    for aid, lane in (("p", ":J1_c0_0"), ("q", ":J2_c1_0"), ("t", ":J4_c0_0")):
        assert judge(ego=back, actors=(_walker(aid, 4.0, 3.0, lane),)) == []
    on_crossing = (_walker("p", 4.0, 3.0, ":J1_c0_0"),)  # 5 m from the ego's centre
    assert judge(actors=on_crossing) == [EventKind.CROSSWALK_YIELD]
    assert judge(actors=on_crossing) == []  # the crossing is judged once
    assert judge(ego=_ego(speed=0.5), actors=(_walker("q", 4.0, 3.0, ":J2_c1_0"),)) == []
    assert judge(actors=(_walker("r", 4.0, 3.0, ":J3_w0"),)) == []  # a walking area
    assert judge(actors=(_walker("s", 4.0, 3.0, "E7_0"),)) == []  # a sidewalk
    assert judge(actors=(_walker("t", 6.0, 3.0, ":J4_c0_0"),)) == []  # 6.7 m: not near


def test_a_walker_stepping_onto_the_crossing_behind_the_ego_was_not_owed_a_yield() -> None:
    judge = Judge()  # the ego's centre at the origin heading +x, 4.7 m long
    assert judge(actors=(_walker("p", -4.0, -1.5, ":J1_c0_0"),)) == []  # behind the rear
    assert judge(actors=(_walker("q", -1.6, 4.7, ":J2_c1_0"),)) == []  # beside the rear half
    assert judge(ego=_ego(x=-12.0), actors=(_walker("r", 0.5, 4.7, ":J4_c0_0"),)) == []
    assert judge(actors=(_walker("r", 0.5, 4.7, ":J4_c0_0"),)) == [EventKind.CROSSWALK_YIELD]


def test_a_walker_stepping_out_too_close_in_front_was_not_owed_a_yield() -> None:
    """town_13 seed 2: a walker stepped onto the crossing 4 m ahead of the ego at 3.7 m/s (it
    could not stop before passing it); one stepping on 12 m ahead could have been yielded to."""
    judge = Judge()
    close = _walker("p", 4.0, 5.0, ":J1_c0_0")
    assert judge(ego=_ego(speed=3.7), actors=(close,)) == []
    assert judge(ego=_ego(x=1.5, speed=1.6), actors=(close,)) == []  # still not owed
    judge = Judge()
    far = _walker("q", 12.0, 4.0, ":J2_c1_0")
    assert judge(ego=_ego(speed=3.7), actors=(far,)) == []
    assert judge(ego=_ego(x=9.0, speed=2.0), actors=(far,)) == [EventKind.CROSSWALK_YIELD]


def test_where_the_walker_stood_on_the_crossing_first_decides_not_where_it_is_now() -> None:
    """Creeping past a walker on the crossing (below 1 m/s) and speeding up once the centre is
    past it, its rear still beside the walker, is not a yield."""
    judge = Judge()
    walker = (_walker("p", 1.0, 4.0, ":J1_c0_0"),)
    assert judge(ego=_ego(x=-12.0, speed=0.8), actors=walker) == []  # first seen from 12 m back
    assert judge(ego=_ego(speed=0.8), actors=walker) == []  # creeping beside it
    assert judge(ego=_ego(x=2.0, speed=2.0), actors=walker) == [EventKind.CROSSWALK_YIELD]


# --- line of sight ------------------------------------------------------------------------

EYE = (0.0, 0.0)
TARGET = _walker("target", 20.0, 0.0)


def _shadowed(blockers: list[ActorState], actors: list[ActorState] | None = None) -> bool:
    actors = [TARGET] if actors is None else actors
    targets = np.array([(a.x, a.y) for a in actors], dtype=float)
    return bool(shadowed(EYE, targets, actors, blockers)[0])


def test_parked_car_between_eye_and_target_hides_it() -> None:
    assert _shadowed([_car("parked", 10.0, 0.5, parked=True)])


def test_car_beside_the_line_does_not_hide() -> None:
    assert not _shadowed([_car("beside", 10.0, 3.0, parked=True)])
    assert not _shadowed([_car("beside", 10.0, -1.0, parked=True)])  # 1.0 m > half width 0.9


def test_car_behind_the_target_does_not_hide() -> None:
    assert not _shadowed([_car("behind", 30.0, 0.0, parked=True)])


def test_car_at_the_eye_does_not_hide() -> None:
    assert not _shadowed([_car("own", 0.5, 0.0)])  # t < 0.05 along the sight line


def test_the_target_never_hides_itself() -> None:
    car = _car("target", 20.0, 0.0, parked=True)
    assert not _shadowed([car], [car])


def test_shadowed_is_per_target() -> None:
    hidden, seen = _walker("h", 20.0, 0.0), _walker("s", 0.0, 20.0)
    blocker = _car("b", 10.0, 0.0, parked=True)
    actors = [hidden, seen, blocker]
    targets = np.array([(a.x, a.y) for a in actors], dtype=float)
    result = shadowed(EYE, targets, actors, [blocker])
    np.testing.assert_array_equal(result, [True, False, False])


def test_boxes_block() -> None:
    assert boxes_block(EYE, (20.0, 0.0), [_car("b", 10.0, 0.5)])
    assert not boxes_block(EYE, (20.0, 0.0), [_car("b", 10.0, 3.0)])
    assert not boxes_block(EYE, (20.0, 0.0), [_car("b", 30.0, 0.0)])  # farther than the target
    assert not boxes_block(EYE, (20.0, 0.0), [])
