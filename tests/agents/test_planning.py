from __future__ import annotations

import dataclasses
import math
import random

import pytest
from hypothesis import given
from hypothesis import strategies as st

from asildrive.agents.planning import (
    JunctionPhase,
    PlanningAgent,
    PlanningConfig,
    best_turn,
    choose_turn,
    curve_ahead_speed_kmh,
    curve_speed_kmh,
    exit_score,
    lane_index,
    next_phase,
    path_curvatures,
    planning_confidence,
)
from asildrive.messages import (
    AgentName,
    Asil,
    DetectedObject,
    IntersectionInfo,
    JunctionExit,
    LaneGeometry,
    LaneRelation,
    ObjectClass,
    PerceptionState,
    RoadInfo,
    Turn,
)

CFG = PlanningConfig()
NO_EXPLORATION = PlanningConfig(exploration=0.0)
THREE_WAY = (
    JunctionExit(Turn.LEFT, 100.0),
    JunctionExit(Turn.STRAIGHT, 100.0),
    JunctionExit(Turn.RIGHT, 100.0),
)
CRUISE = PerceptionState()


def _junction(
    exits: tuple[JunctionExit, ...] = THREE_WAY, *, inside: bool = False, distance: float = 0.0
):
    info = IntersectionInfo(
        approaching=not inside, at_intersection=inside, distance_m=distance, exits=exits
    )
    return dataclasses.replace(PerceptionState(), intersection=info)


def _lead(distance_m: float, **kw: object) -> DetectedObject:
    args = {"kind": ObjectClass.VEHICLE, "lane": LaneRelation.EGO_LANE, "bearing_deg": 0.0, **kw}
    return DetectedObject(confidence=0.9, distance_m=distance_m, closing_speed_mps=0.0, **args)


def _drive_junctions(agent: PlanningAgent, n: int) -> list[Turn]:
    """Approach, cross and leave ``n`` identical three-way junctions; the turn of each."""
    turns = []
    for _ in range(n):
        turns.append(agent.recommend(_junction()).turn)
        agent.recommend(_junction(inside=True))
        agent.recommend(CRUISE)
    return turns


# --- formulas ------------------------------------------------------------------------------


def test_curve_speed_hand_computed() -> None:
    # sqrt(2 m/s^2 / 0.02 1/m) = sqrt(100) = 10 m/s = 36 km/h, either direction
    assert curve_speed_kmh(0.02, 2.0) == pytest.approx(36.0)
    assert curve_speed_kmh(-0.02, 2.0) == pytest.approx(36.0)
    # sqrt(2 / 0.5) = 2 m/s = 7.2 km/h
    assert curve_speed_kmh(0.5, 2.0) == pytest.approx(7.2)
    assert curve_speed_kmh(0.0, 2.0) == math.inf


@pytest.mark.parametrize(
    ("offset", "width", "index"),
    [(0.0, 3.5, 0), (1.7, 3.5, 0), (1.8, 3.5, 1), (-2.0, 3.5, -1), (7.0, 3.5, 2), (99.0, 3.5, 4)],
)
def test_lane_index(offset: float, width: float, index: int) -> None:
    assert lane_index(offset, width, 4) == index


@pytest.mark.parametrize(
    ("phase", "at", "approaching", "expected"),
    [
        (JunctionPhase.CRUISE, False, False, JunctionPhase.CRUISE),
        (JunctionPhase.CRUISE, False, True, JunctionPhase.APPROACHING),
        (JunctionPhase.CRUISE, True, False, JunctionPhase.IN_JUNCTION),
        (JunctionPhase.APPROACHING, True, True, JunctionPhase.IN_JUNCTION),
        (JunctionPhase.APPROACHING, False, False, JunctionPhase.CRUISE),
        (JunctionPhase.IN_JUNCTION, True, False, JunctionPhase.IN_JUNCTION),
        (JunctionPhase.IN_JUNCTION, False, True, JunctionPhase.CRUISE),
    ],
)
def test_junction_state_machine(
    phase: JunctionPhase, at: bool, approaching: bool, expected: JunctionPhase
) -> None:
    assert next_phase(phase, at, approaching) is expected


def test_exit_score_hand_computed() -> None:
    # 1.0 * min(50 / 100, 1) + 0.3 * 0.5 - 0.2 * 1 = 0.5 + 0.15 - 0.2
    assert exit_score(50.0, 0.5, 1, CFG) == pytest.approx(0.45)
    assert exit_score(250.0, 0.0, 0, CFG) == pytest.approx(1.0)  # length capped at the norm
    # unknown or negative length counts as 0 m: 0.3 * 1.0 - 0.2 * 2
    assert exit_score(math.nan, 1.0, 2, CFG) == pytest.approx(-0.1)
    assert exit_score(-10.0, 0.0, 0, CFG) == 0.0


def test_ties_follow_the_fixed_order() -> None:
    assert best_turn([(Turn.LEFT, 1.0), (Turn.STRAIGHT, 1.0)], CFG.tie_order) is Turn.STRAIGHT
    assert best_turn([(Turn.LEFT, 1.0), (Turn.RIGHT, 1.0)], CFG.tie_order) is Turn.RIGHT
    assert best_turn([(Turn.LEFT, 1.1), (Turn.RIGHT, 1.0)], CFG.tie_order) is Turn.LEFT
    assert best_turn([], CFG.tie_order) is Turn.LANE_FOLLOW


def test_choose_turn_prefers_the_longer_exit() -> None:
    exits = (JunctionExit(Turn.LEFT, 80.0), JunctionExit(Turn.RIGHT, 20.0))
    assert choose_turn(exits, [], random.Random(0), NO_EXPLORATION) is Turn.LEFT


def test_history_penalty_changes_the_choice() -> None:
    exits = (JunctionExit(Turn.LEFT, 100.0), JunctionExit(Turn.RIGHT, 100.0))
    rng = random.Random(0)
    assert choose_turn(exits, [], rng, NO_EXPLORATION) is Turn.RIGHT  # tie -> order
    # RIGHT taken once: 1.0 - 0.2 < 1.0
    assert choose_turn(exits, [Turn.RIGHT], rng, NO_EXPLORATION) is Turn.LEFT
    # a long exit beats a penalised one only while the penalty is small: 1.0 - 0.2*3 < 0.5
    exits = (JunctionExit(Turn.LEFT, 50.0), JunctionExit(Turn.RIGHT, 100.0))
    assert choose_turn(exits, [Turn.RIGHT] * 2, rng, NO_EXPLORATION) is Turn.RIGHT
    assert choose_turn(exits, [Turn.RIGHT] * 3, rng, NO_EXPLORATION) is Turn.LEFT


def test_no_exits_is_lane_follow() -> None:
    assert choose_turn((), [], random.Random(0), CFG) is Turn.LANE_FOLLOW
    assert PlanningAgent(seed=0).recommend(_junction(())).turn is Turn.LANE_FOLLOW


@pytest.mark.parametrize(
    ("lane", "expected"), [(1.0, 0.8), (0.5, 0.4), (0.2, 0.3), (math.nan, 0.3)]
)
def test_confidence(lane: float, expected: float) -> None:
    assert planning_confidence(lane, CFG) == pytest.approx(expected)


# --- the agent -----------------------------------------------------------------------------


def test_cruise_target_is_the_limit() -> None:
    rec = PlanningAgent(seed=0).recommend(CRUISE)
    assert rec.target_speed_kmh == pytest.approx(30.0)
    assert rec.metrics["binding"] == "limit"
    assert rec.turn is Turn.LANE_FOLLOW
    assert (rec.agent, rec.asil) == (AgentName.PLANNING, Asil.B)
    assert rec.confidence == pytest.approx(0.8)


def test_curve_caps_the_target() -> None:
    state = dataclasses.replace(
        CRUISE, lane=LaneGeometry(curvature_1pm=0.02), road=RoadInfo(speed_limit_kmh=50.0)
    )
    rec = PlanningAgent(seed=0).recommend(state)
    assert rec.target_speed_kmh == pytest.approx(36.0)
    assert rec.metrics["binding"] == "curve"


def test_unknown_curvature_is_read_as_a_tight_bend() -> None:
    state = dataclasses.replace(CRUISE, lane=LaneGeometry(curvature_1pm=math.nan))
    # sqrt(2 / 0.1) m/s = 4.472 m/s = 16.1 km/h
    assert PlanningAgent(seed=0).recommend(state).target_speed_kmh == pytest.approx(
        math.sqrt(20.0) * 3.6
    )


def test_following_uses_the_time_gap_law() -> None:
    state = dataclasses.replace(
        CRUISE,
        road=RoadInfo(speed_limit_kmh=50.0),
        objects=(
            _lead(24.0),
            _lead(10.0, lane=LaneRelation.LEFT_LANE),  # other lane
            _lead(8.0, bearing_deg=180.0),  # behind
            _lead(6.0, kind=ObjectClass.PEDESTRIAN),  # not followed
        ),
    )
    rec = PlanningAgent(seed=0).recommend(state)
    assert rec.target_speed_kmh == pytest.approx(36.0)  # (24 - 4) / 2 m/s
    assert rec.metrics["binding"] == "following"


def test_unknown_leader_distance_is_read_as_zero() -> None:
    state = dataclasses.replace(CRUISE, objects=(_lead(math.nan),))
    assert PlanningAgent(seed=0).recommend(state).target_speed_kmh == 0.0


def test_junction_speeds() -> None:
    straight = (JunctionExit(Turn.STRAIGHT, 100.0), JunctionExit(Turn.LEFT, 10.0))
    left = (JunctionExit(Turn.STRAIGHT, 10.0), JunctionExit(Turn.LEFT, 100.0))
    rec = PlanningAgent(NO_EXPLORATION, seed=0).recommend(_junction(straight))
    assert (rec.turn, rec.target_speed_kmh) == (Turn.STRAIGHT, 20.0)
    rec = PlanningAgent(NO_EXPLORATION, seed=0).recommend(_junction(left))
    assert (rec.turn, rec.target_speed_kmh) == (Turn.LEFT, 12.0)
    assert rec.metrics["binding"] == "junction"


def test_the_junction_speed_is_reached_at_the_entry_not_held_on_the_approach() -> None:
    left = (JunctionExit(Turn.STRAIGHT, 10.0), JunctionExit(Turn.LEFT, 100.0))
    agent = PlanningAgent(NO_EXPLORATION, seed=0)
    speeds = [agent.recommend(_junction(left, distance=d)).target_speed_kmh for d in (40, 10, 0)]
    # sqrt((12 / 3.6)^2 + 2 * 1.5 * 10) m/s = 6.4 m/s at 10 m; the limit (30) at 40 m
    assert speeds == pytest.approx([30.0, math.sqrt((12 / 3.6) ** 2 + 30.0) * 3.6, 12.0])
    inside = agent.recommend(_junction(left, inside=True, distance=0.0))
    assert inside.target_speed_kmh == pytest.approx(12.0)


def test_road_model_counts_junctions_and_keeps_the_turn_until_passed() -> None:
    agent = PlanningAgent(PlanningConfig(exploration=10.0), seed=3)
    first = agent.recommend(_junction()).turn
    assert agent.phase is JunctionPhase.APPROACHING
    for _ in range(5):  # more ticks on the same junction: no new draw, same turn
        assert agent.recommend(_junction()).turn is first
    assert agent.recommend(_junction(inside=True)).turn is first
    assert agent.phase is JunctionPhase.IN_JUNCTION
    rec = agent.recommend(CRUISE)
    assert agent.phase is JunctionPhase.CRUISE
    assert (agent.junctions_passed, rec.turn) == (1, Turn.LANE_FOLLOW)
    assert agent.turn_history == (first,)


def test_lane_index_in_the_road_model() -> None:
    agent = PlanningAgent(seed=0)
    state = dataclasses.replace(CRUISE, lane=LaneGeometry(center_offset_m=-3.6))
    assert agent.recommend(state).metrics["lane_index"] == -1
    unknown = dataclasses.replace(CRUISE, lane=LaneGeometry(center_offset_m=math.nan))
    assert agent.recommend(unknown).metrics["lane_index"] == -1  # kept


def test_same_seed_same_turns() -> None:
    a, b = PlanningAgent(seed=7), PlanningAgent(seed=7)
    assert _drive_junctions(a, 40) == _drive_junctions(b, 40)


def test_reset_replays_the_episode() -> None:
    agent = PlanningAgent(seed=7)
    first = _drive_junctions(agent, 20)
    agent.reset()
    assert agent.junctions_passed == 0
    assert _drive_junctions(agent, 20) == first


def test_different_seeds_different_turns() -> None:
    runs = [tuple(_drive_junctions(PlanningAgent(seed=s), 40)) for s in (1, 2, 3)]
    assert len(set(runs)) == 3
    assert all(len(set(run)) == 3 for run in runs)  # every exit gets used


def test_turn_policy_used_only_in_learning_mode() -> None:
    calls: list[int] = []

    def policy(state: PerceptionState, exits: tuple[JunctionExit, ...]) -> Turn:
        calls.append(len(exits))
        return Turn.LEFT

    exits = (JunctionExit(Turn.LEFT, 10.0), JunctionExit(Turn.STRAIGHT, 100.0))
    rules = PlanningAgent(NO_EXPLORATION, seed=0, turn_policy=policy)
    assert rules.recommend(_junction(exits)).turn is Turn.STRAIGHT
    assert calls == []
    learned_cfg = dataclasses.replace(NO_EXPLORATION, learning_mode=True)
    learned = PlanningAgent(learned_cfg, seed=0, turn_policy=policy)
    assert learned.recommend(_junction(exits)).turn is Turn.LEFT
    assert calls == [2]


@pytest.mark.parametrize("answer", [Turn.RIGHT, "left", ZeroDivisionError])
def test_invalid_learned_turn_falls_back_to_rules(answer: object) -> None:
    def policy(state: PerceptionState, exits: tuple[JunctionExit, ...]) -> Turn:
        if answer is ZeroDivisionError:
            raise ZeroDivisionError
        return answer  # type: ignore[return-value]

    cfg = dataclasses.replace(NO_EXPLORATION, learning_mode=True)
    exits = (JunctionExit(Turn.LEFT, 10.0), JunctionExit(Turn.STRAIGHT, 100.0))
    rec = PlanningAgent(cfg, seed=0, turn_policy=policy).recommend(_junction(exits))
    assert rec.turn is Turn.STRAIGHT
    assert any("rules used" in line for line in rec.reasoning)


@given(st.lists(st.from_type(PerceptionState), min_size=1, max_size=4), st.integers())
def test_any_state_gives_a_sane_recommendation(states: list[PerceptionState], seed: int) -> None:
    # st.from_type fills every float field with st.floats(): NaN and +-inf included
    agent = PlanningAgent(seed=seed)
    for state in states:
        rec = agent.recommend(state)
        assert math.isfinite(rec.target_speed_kmh) and rec.target_speed_kmh >= 0.0
        assert math.isfinite(rec.steering_offset_m)
        assert 0.0 <= rec.confidence <= 1.0
        assert isinstance(rec.turn, Turn)
        assert all(math.isfinite(v) for v in rec.metrics.values() if isinstance(v, float))


def test_the_free_space_ahead_binds_like_a_stopped_lead() -> None:
    """A car standing across the path inside a junction is in no lane of the ego's: the front
    distance (14 m) caps the speed by the time-gap law, over fusion (town_17 seed 0: the ego
    drove at 15 km/h up to it until the TTC check braked it 1.2 m short)."""
    crossing = _lead(14.0, lane=LaneRelation.CROSSING)
    state = dataclasses.replace(
        CRUISE, road=RoadInfo(speed_limit_kmh=50.0), objects=(crossing,), front_distance_m=14.0
    )
    rec = PlanningAgent(seed=0).recommend(state)
    assert rec.target_speed_kmh == pytest.approx(18.0)  # (14 - 4) / 2 m/s
    assert rec.metrics["binding"] == "free_space" and rec.speed_cap_kmh == pytest.approx(18.0)
    unknown = dataclasses.replace(state, front_distance_m=math.nan)
    assert PlanningAgent(seed=0).recommend(unknown).speed_cap_kmh == 0.0  # no free space known


def _bend_path(radius_m: float, straight_m: float) -> tuple[tuple[float, float], ...]:
    """Points every 2 m: ``straight_m`` straight ahead, then a right bend of ``radius_m``."""
    pts = [(2.0 * i, 0.0) for i in range(1, int(straight_m / 2.0) + 1)]
    for j in range(1, 15):
        a = 2.0 * j / radius_m
        pts.append((straight_m + radius_m * math.sin(a), -radius_m * (1.0 - math.cos(a))))
    return tuple(pts)


def test_path_curvatures_of_a_bend() -> None:
    bends = path_curvatures(_bend_path(8.0, 10.0), 4.0)
    assert [k for s, k in bends if s < 7.0] == [0.0, 0.0]  # at 4 m and 6 m
    assert all(k == pytest.approx(-1.0 / 8.0) for s, k in bends if s > 14.0)
    assert path_curvatures(((2.0, math.nan), (4.0, 0.0), (6.0, 0.0)), 4.0) is None
    unknown = curve_ahead_speed_kmh(((2.0, math.nan), (4.0, 0.0)), 2.0, 1.5, 4.0)
    assert unknown == pytest.approx(curve_speed_kmh(0.1, 2.0))  # read at its worst
    assert curve_ahead_speed_kmh([(2.0 * i, 0.0) for i in range(1, 20)], 2.0, 1.5, 4.0) == math.inf


def test_a_bend_ahead_is_approached_at_its_curve_speed_and_binds_over_fusion() -> None:
    """Town02 route 15 seed 2: the lane's own curvature (6 m ahead) was the only curve speed,
    and a fusion input; the ego entered an 8 m bend at 27 km/h (6 m/s2 across) and left its
    lane by 1.1 m. The bend ahead caps the speed: sqrt(v_curve^2 + 2 a s), a hard cap."""
    state = dataclasses.replace(
        CRUISE, road=RoadInfo(speed_limit_kmh=50.0), path=_bend_path(8.0, 20.0)
    )
    rec = PlanningAgent(seed=0).recommend(state)
    v_curve = math.sqrt(2.0 * 8.0)  # m/s at 2 m/s2 across
    first_full = 20.0 + 4.0  # the first point whose chords lie in the bend
    expected = math.sqrt(v_curve**2 + 2.0 * 1.5 * first_full) * 3.6
    assert rec.metrics["binding"] == "curve_ahead"
    assert rec.target_speed_kmh < expected + 1e-6
    assert rec.target_speed_kmh > math.sqrt(v_curve**2 + 2.0 * 1.5 * 20.0) * 3.6 - 5.0
    assert rec.speed_cap_kmh == pytest.approx(rec.target_speed_kmh)


@pytest.mark.parametrize("offset_m", [0.1, 0.3, 1.0, -1.75])
def test_a_straight_path_beside_the_bumper_has_no_bend(offset_m: float) -> None:
    """A car off its lane's centre sees the straight path ahead beside it: the step from the
    bumper to the path's first point is no bend (it capped a straight road at 32 km/h for a
    0.3 m offset, 12.5 km/h for a lane's half width, when the bumper was the path's first point)."""
    path = tuple((2.0 * i, offset_m) for i in range(1, 20))
    assert all(k == pytest.approx(0.0) for _, k in path_curvatures(path, 4.0))
    assert curve_ahead_speed_kmh(path, 2.0, 1.5, 4.0) == math.inf
