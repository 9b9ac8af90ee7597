"""The shipped rule base (the only test module that reads it)."""

from __future__ import annotations

import pytest

from asildrive.knowledge.engine import RuleEngine
from asildrive.knowledge.rules import (
    Category,
    Rule,
    check_rule_files,
    default_engine,
    default_rule_files,
)
from asildrive.messages import (
    Environment,
    IntersectionInfo,
    JunctionControl,
    PerceptionState,
    TrafficLightInfo,
    TrafficLightState,
    Visibility,
)


@pytest.fixture(scope="module")
def base() -> tuple[list[Rule], list[str]]:
    rules, problems = check_rule_files(default_rule_files())
    return rules, [str(p) for p in problems]


@pytest.fixture(scope="module")
def engine(base: tuple[list[Rule], list[str]]) -> RuleEngine:
    rules, problems = base
    assert problems == []
    return RuleEngine(rules)


@pytest.fixture(scope="module")
def by_id(base: tuple[list[Rule], list[str]]) -> dict[int, Rule]:
    return {r.id: r for r in base[0]}


def test_shipped_base_has_no_problems(base: tuple[list[Rule], list[str]]) -> None:
    rules, problems = base
    assert problems == []
    assert len(rules) >= 100
    assert len({r.id for r in rules}) == len(rules)


def test_default_engine_loads(base: tuple[list[Rule], list[str]]) -> None:
    assert len(default_engine().rules) == len(base[0])


@pytest.mark.parametrize(
    ("rule_id", "category"),
    [
        (53, Category.WEATHER),
        (75, Category.INTERSECTIONS),
        (93, Category.WEATHER),
        (156, Category.FOLLOWING_DISTANCE),
    ],
)
def test_paper_rules_exist(by_id: dict[int, Rule], rule_id: int, category: Category) -> None:
    assert rule_id in by_id
    assert by_id[rule_id].category is category


def test_every_category_has_a_rule(base: tuple[list[Rule], list[str]]) -> None:
    covered = {r.category for r in base[0]}
    assert covered == set(Category)


def test_clear_day_cruise_is_quiet(engine: RuleEngine) -> None:
    ev = engine.evaluate(PerceptionState(ego_speed_kmh=28.0))
    assert ev.rule_ids == ()
    assert not ev.stop


def test_rule_53_heavy_rain_lowers_the_envelope(engine: RuleEngine) -> None:
    state = PerceptionState(
        ego_speed_kmh=28.0, environment=Environment(precipitation=90.0, wetness=100.0)
    )
    ev = engine.evaluate(state)
    assert 53 in ev.rule_ids
    assert ev.speed_envelope_kmh < state.road.speed_limit_kmh


def test_rule_75_occluded_junction(engine: RuleEngine) -> None:
    state = PerceptionState(
        ego_speed_kmh=28.0,
        intersection=IntersectionInfo(approaching=True, distance_m=20.0),
        visibility=Visibility(cross_traffic_observable=False),
    )
    assert 75 in engine.evaluate(state).rule_ids


def test_red_light_ahead_triggers_a_stop_rule(engine: RuleEngine, by_id: dict[int, Rule]) -> None:
    state = PerceptionState(
        ego_speed_kmh=28.0,
        traffic_light=TrafficLightInfo(TrafficLightState.RED, 10.0),
        intersection=IntersectionInfo(
            approaching=True, distance_m=10.0, control=JunctionControl.TRAFFIC_LIGHT
        ),
    )
    ev = engine.evaluate(state)
    assert any(by_id[i].is_stop for i in ev.rule_ids)
    assert ev.governing is not None
    assert by_id[ev.governing.rule_id].is_stop
