"""The rule engine over small tmp_path rule bases: criticality, envelope, unknowns, determinism."""

from __future__ import annotations

import math
import random
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from asildrive.knowledge.engine import RuleEngine, RuleEvaluation, fires_on_facts
from asildrive.knowledge.expr import compile_node
from asildrive.knowledge.fields import BOOL, ENUM, FIELDS
from asildrive.knowledge.rules import Rule, default_engine
from asildrive.messages import (
    DetectedObject,
    DrivingMode,
    Environment,
    LaneGeometry,
    LaneRelation,
    ObjectClass,
    PerceptionState,
    TrafficLightInfo,
    TrafficLightState,
)

MakeRules = Callable[..., list[Rule]]


def rule(
    rule_id: int,
    condition: str,
    action: Any,
    fires: dict[str, Any],
    quiet: dict[str, Any],
    severity: str = "medium",
) -> dict[str, Any]:
    return {
        "id": rule_id,
        "condition": condition,
        "action": action,
        "severity": severity,
        "examples": {"fires": [fires], "quiet": [quiet]},
    }


RAIN = "precipitation >= 60"
WET = "wetness >= 60"
CLOSE = "front_distance_m < 5"
RED = "light_state == 'red' and light_distance_m < 30"


def rain_rule(rule_id: int, action: Any, severity: str = "medium", condition: str = RAIN) -> dict:
    field = condition.split()[0]
    return rule(rule_id, condition, action, {field: 80}, {field: 10}, severity)


def close_rule(rule_id: int, action: Any, severity: str) -> dict:
    return rule(rule_id, CLOSE, action, {"front_distance_m": 3}, {"front_distance_m": 50}, severity)


def red_rule(rule_id: int, action: Any, severity: str) -> dict:
    return rule(
        rule_id,
        RED,
        action,
        {"light_state": "red", "light_distance_m": 20},
        {"light_state": "green", "light_distance_m": 20},
        severity,
    )


def state(**kw: Any) -> PerceptionState:
    env = {k: kw.pop(k) for k in ("precipitation", "wetness", "fog_density") if k in kw}
    light = kw.pop("light", None)
    if light is not None:
        kw["traffic_light"] = TrafficLightInfo(light[0], light[1])
    return PerceptionState(ego_speed_kmh=28.0, environment=Environment(**env), **kw)


def test_emergency_stop_governs_over_a_critical_stop(make_rules: MakeRules) -> None:
    engine = RuleEngine(
        make_rules(red_rule(10, "stop", "critical"), close_rule(20, "emergency_stop", "low"))
    )
    ev = engine.evaluate(state(front_distance_m=3.0, light=(TrafficLightState.RED, 20.0)))
    assert ev.rule_ids == (10, 20)
    assert ev.governing is not None
    assert ev.governing.rule_id == 20
    assert ev.emergency
    assert ev.stop
    assert ev.speed_envelope_kmh == 0.0
    assert ev.mode is DrivingMode.EMERGENCY


def test_stop_governs_over_a_critical_speed_rule(make_rules: MakeRules) -> None:
    engine = RuleEngine(
        make_rules(
            rain_rule(5, {"type": "speed_cap", "kmh": 5}, "critical"),
            red_rule(30, "stop", "low"),
        )
    )
    ev = engine.evaluate(state(precipitation=80.0, light=(TrafficLightState.RED, 20.0)))
    assert ev.rule_ids == (5, 30)
    assert ev.governing is not None
    assert ev.governing.rule_id == 30
    assert ev.stop
    assert not ev.emergency


def test_severity_governs_over_a_lower_target(make_rules: MakeRules) -> None:
    engine = RuleEngine(
        make_rules(
            rain_rule(40, {"type": "speed_cap", "kmh": 10}, "medium"),
            rain_rule(41, {"type": "speed_factor", "factor": 0.5}, "high"),
        )
    )
    ev = engine.evaluate(state(precipitation=80.0))
    assert ev.governing is not None
    assert ev.governing.rule_id == 41
    assert ev.governing.effect.target_speed_kmh == 15.0
    assert ev.speed_envelope_kmh == 10.0  # the tightest of all triggered rules
    assert not ev.stop
    assert ev.rule_ids == (40, 41)


def test_lower_target_governs_at_equal_severity(make_rules: MakeRules) -> None:
    engine = RuleEngine(
        make_rules(
            rain_rule(5, {"type": "speed_cap", "kmh": 20}),
            rain_rule(9, {"type": "speed_cap", "kmh": 10}),
        )
    )
    ev = engine.evaluate(state(precipitation=80.0))
    assert ev.governing is not None
    assert ev.governing.rule_id == 9
    assert ev.speed_envelope_kmh == 10.0


def test_lower_id_governs_at_equal_severity_and_target(make_rules: MakeRules) -> None:
    engine = RuleEngine(
        make_rules(
            rain_rule(7, {"type": "speed_cap", "kmh": 10}),
            rain_rule(3, {"type": "speed_cap", "kmh": 10}, condition=WET),
        )
    )
    ev = engine.evaluate(state(precipitation=80.0, wetness=80.0))
    assert ev.rule_ids == (7, 3)
    assert ev.governing is not None
    assert ev.governing.rule_id == 3


def test_only_triggered_rules_are_listed(make_rules: MakeRules) -> None:
    engine = RuleEngine(
        make_rules(
            rain_rule(1, {"type": "speed_cap", "kmh": 20}),
            rain_rule(2, {"type": "speed_cap", "kmh": 10}, condition=WET),
            red_rule(3, "stop", "high"),
        )
    )
    ev = engine.evaluate(state(wetness=80.0))
    assert ev.rule_ids == (2,)
    assert ev.speed_envelope_kmh == 10.0
    assert [t.rule_id for t in ev.triggered] == [2]


def test_quiet_state(make_rules: MakeRules) -> None:
    engine = RuleEngine(make_rules(rain_rule(1, {"type": "speed_cap", "kmh": 20})))
    ev = engine.evaluate(state(precipitation=10.0))
    assert ev.triggered == ()
    assert ev.governing is None
    assert ev.speed_envelope_kmh == math.inf
    assert not ev.stop
    assert ev.mode is DrivingMode.NORMAL
    assert ev.offset_m == 0.0


def test_offset_and_mode_summary(make_rules: MakeRules) -> None:
    engine = RuleEngine(
        make_rules(
            rain_rule(1, {"type": "lateral_offset", "offset_m": 0.5}),
            rain_rule(2, {"type": "lateral_offset", "offset_m": -0.8}, condition=WET),
            rain_rule(3, {"type": "speed_cap", "kmh": 25, "mode": "defensive"}),
        )
    )
    ev = engine.evaluate(state(precipitation=80.0, wetness=80.0))
    assert ev.offset_m == -0.8  # the largest magnitude
    assert ev.mode is DrivingMode.DEFENSIVE  # the most restrictive
    assert ev.speed_envelope_kmh == 25.0


def test_rationale_and_severity_are_carried(make_rules: MakeRules) -> None:
    engine = RuleEngine(make_rules(rain_rule(1, {"type": "speed_cap", "kmh": 20}, "high")))
    (triggered,) = engine.evaluate(state(precipitation=80.0)).triggered
    assert triggered.rationale == "A test rule."
    assert triggered.severity.value == "high"
    assert triggered.on_unknown is False


# --- unknown facts -------------------------------------------------------------------------------


def test_nan_read_by_a_stop_rule_fires_it(make_rules: MakeRules) -> None:
    engine = RuleEngine(make_rules(rain_rule(1, "stop", "high")))
    ev = engine.evaluate(state(precipitation=math.nan))
    assert ev.rule_ids == (1,)
    assert ev.governing is not None
    assert ev.governing.on_unknown is True
    assert ev.stop


def test_nan_read_by_a_speed_rule_does_not_fire_it(make_rules: MakeRules) -> None:
    engine = RuleEngine(make_rules(rain_rule(1, {"type": "speed_factor", "factor": 0.5})))
    ev = engine.evaluate(state(precipitation=math.nan))
    assert ev.triggered == ()


def test_nan_in_an_and_with_a_false_part_stays_quiet(make_rules: MakeRules) -> None:
    engine = RuleEngine(make_rules(red_rule(1, "stop", "high")))
    ev = engine.evaluate(state(light=(TrafficLightState.GREEN, math.nan)))
    assert ev.triggered == ()
    ev = engine.evaluate(state(light=(TrafficLightState.RED, math.nan)))
    assert ev.rule_ids == (1,)
    assert ev.triggered[0].on_unknown


def test_nan_in_an_or_with_a_true_part_fires_known(make_rules: MakeRules) -> None:
    cond = "precipitation >= 60 or fog_density >= 60"
    engine = RuleEngine(make_rules(rain_rule(1, {"type": "speed_cap", "kmh": 20}, condition=cond)))
    ev = engine.evaluate(state(precipitation=80.0, fog_density=math.nan))
    assert ev.rule_ids == (1,)
    assert ev.triggered[0].on_unknown is False


def test_nan_elsewhere_does_not_change_the_result(make_rules: MakeRules) -> None:
    engine = RuleEngine(
        make_rules(
            rain_rule(1, "stop", "high"),
            rain_rule(2, {"type": "speed_cap", "kmh": 9}, condition=WET),
        )
    )
    for base in (state(precipitation=80.0), state(precipitation=10.0, wetness=90.0), state()):
        nan_fog = PerceptionState(
            ego_speed_kmh=base.ego_speed_kmh,
            environment=Environment(
                precipitation=base.environment.precipitation,
                wetness=base.environment.wetness,
                fog_density=math.nan,
                cloudiness=math.nan,
            ),
            front_left_distance_m=math.nan,
        )
        assert engine.evaluate(nan_fog) == engine.evaluate(base)


def test_facts_turn_nan_into_unknown(make_rules: MakeRules) -> None:
    engine = RuleEngine(make_rules(rain_rule(1, "stop", "high")))
    facts = engine.facts(state(precipitation=math.nan))
    assert facts[engine.field_names.index("precipitation")] is None
    assert facts[engine.field_names.index("speed_limit_kmh")] == 30.0


# --- facts vectors -------------------------------------------------------------------------------


def test_field_names_are_what_the_rules_read(make_rules: MakeRules) -> None:
    engine = RuleEngine(
        make_rules(
            red_rule(1, "stop", "high"),
            rain_rule(2, {"type": "time_gap", "time_gap_s": 2}, condition="wetness > 50"),
        )
    )
    assert engine.field_names == (
        "lead_distance_m",
        "light_distance_m",
        "light_state",
        "speed_limit_kmh",
        "wetness",
    )


def test_facts_from_mapping_overrides_the_default_state(make_rules: MakeRules) -> None:
    engine = RuleEngine(make_rules(red_rule(1, "stop", "high")))
    facts = engine.facts_from_mapping({"light_distance_m": 12.0, "precipitation": 99.0})
    named = dict(zip(engine.field_names, facts, strict=True))
    assert named == {
        "light_distance_m": 12.0,
        "light_state": TrafficLightState.NONE,
        "speed_limit_kmh": 30.0,
    }
    assert engine.facts_from_mapping({}) == engine.facts(PerceptionState())


def test_facts_read_scene_fields(make_rules: MakeRules) -> None:
    lead = DetectedObject(ObjectClass.VEHICLE, 0.9, 18.0, 2.0, 0.0, LaneRelation.EGO_LANE)
    engine = RuleEngine(
        make_rules(
            rule(
                1, "lead_distance_m < 20", "stop", {"lead_distance_m": 10}, {"lead_distance_m": 50}
            )
        )
    )
    facts = engine.facts(PerceptionState(objects=(lead,)))
    assert facts[engine.field_names.index("lead_distance_m")] == 18.0
    ev = engine.evaluate(PerceptionState(ego_speed_kmh=20.0, objects=(lead,)))
    assert ev.rule_ids == (1,)


def test_fires_on_facts(make_rules: MakeRules) -> None:
    stop, speed = make_rules(
        rain_rule(1, "stop", "high"), rain_rule(2, {"type": "speed_cap", "kmh": 10})
    )
    assert fires_on_facts(stop, {"precipitation": 80.0})
    assert not fires_on_facts(stop, {"precipitation": 10.0})
    assert not fires_on_facts(stop, {})  # default state: dry
    assert fires_on_facts(stop, {"precipitation": None})  # unknown fires a stop rule
    assert not fires_on_facts(speed, {"precipitation": None})
    assert fires_on_facts(speed, {"precipitation": 60.0})


def test_evaluate_facts_matches_evaluate(make_rules: MakeRules) -> None:
    engine = RuleEngine(make_rules(rain_rule(1, {"type": "speed_cap", "kmh": 10})))
    s = state(precipitation=70.0)
    assert engine.evaluate_facts(engine.facts(s)) == engine.evaluate(s)


def test_empty_engine_is_quiet() -> None:
    engine = RuleEngine([])
    assert engine.field_names == ("speed_limit_kmh",)
    ev = engine.evaluate(state(precipitation=100.0))
    assert isinstance(ev, RuleEvaluation)
    assert ev.triggered == ()
    assert ev.speed_envelope_kmh == math.inf


# --- determinism ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "s",
    [
        state(precipitation=80.0, wetness=80.0, light=(TrafficLightState.RED, 20.0)),
        state(precipitation=math.nan, front_distance_m=3.0),
        state(),
    ],
)
def test_deterministic(make_rules: MakeRules, s: PerceptionState) -> None:
    specs = (
        rain_rule(1, {"type": "speed_cap", "kmh": 20}),
        rain_rule(2, {"type": "speed_cap", "kmh": 10}, condition=WET),
        red_rule(3, "stop", "high"),
        close_rule(4, "emergency_stop", "critical"),
    )
    engine = RuleEngine(make_rules(*specs))
    first = engine.evaluate(s)
    assert engine.evaluate(s) == first
    assert RuleEngine(make_rules(*specs)).evaluate(s) == first


def test_unknown_ego_speed_fires_a_time_gap_stop_rule(make_rules: MakeRules) -> None:
    engine = RuleEngine(
        make_rules(rule(1, "time_gap_s < 1", "stop", {"time_gap_s": 0.5}, {"time_gap_s": 3}))
    )
    lead = DetectedObject(ObjectClass.VEHICLE, 0.9, 5.0, 0.0, 0.0, LaneRelation.EGO_LANE)
    ev = engine.evaluate(PerceptionState(ego_speed_kmh=math.nan, objects=(lead,)))
    assert ev.rule_ids == (1,)


def _random_facts(engine: RuleEngine, rng: random.Random) -> list[Any]:
    """A facts vector of the right kinds per slot, with unknowns, zeros and infinities."""
    numbers = (0.0, 1.0, 2.5, 10.0, 30.0, 55.0, 120.0, -3.0, math.inf)
    values: list[Any] = []
    for name in engine.field_names:
        field = FIELDS[name]
        if rng.random() < 0.1:
            values.append(None)
        elif field.kind == BOOL:
            values.append(rng.random() < 0.5)
        elif field.kind == ENUM:
            values.append(rng.choice(list(field.enum)))
        else:
            values.append(rng.choice(numbers) if rng.random() < 0.5 else rng.uniform(-5, 150))
    return values


def test_compiled_rule_base_agrees_with_each_compiled_condition() -> None:
    """The one-function rule base fires exactly the rules whose own compiled condition is true,
    or unknown for a stop rule, on random facts of the shipped base."""
    engine = default_engine()
    index = {name: i for i, name in enumerate(engine.field_names)}
    conditions = [compile_node(r.tree, index) for r in engine.rules]
    rng = random.Random(3)
    fired_somewhere = set()
    for _ in range(400):
        facts = _random_facts(engine, rng)
        expected = []
        for rule, condition in zip(engine.rules, conditions, strict=True):
            v = condition(facts)
            if v is True or (v is None and rule.is_stop):
                expected.append((rule.id, v is None))
        got = [(t.rule_id, t.on_unknown) for t in engine.evaluate_facts(facts).triggered]
        assert got == expected
        fired_somewhere |= {rule_id for rule_id, _ in got}
    assert len(fired_somewhere) >= 30  # the draw reaches many rules, not only trivial ones


def test_numpy_facts_compare_like_python_numbers(make_rules: MakeRules) -> None:
    """A lane offset that arrives as a numpy scalar must not make ``offset > 0.5 and ...`` true
    (numpy comparisons give numpy bools, which are not ``False``)."""
    oncoming = DetectedObject(ObjectClass.VEHICLE, 0.9, 2.0, 5.0, 10.0, LaneRelation.ONCOMING)
    engine = RuleEngine(
        make_rules(
            rule(
                1,
                "center_offset_m > 0.5 and oncoming_vehicle_distance_m < 30",
                "stop",
                {"center_offset_m": 0.8, "oncoming_vehicle_distance_m": 10},
                {"center_offset_m": 0.1, "oncoming_vehicle_distance_m": 10},
            )
        )
    )
    for offset, fires in ((np.float64(-2e-16), False), (np.float64(0.8), True)):
        s = state(lane=LaneGeometry(center_offset_m=offset), objects=(oncoming,))
        assert all(type(v) is float for v in engine.facts(s) if isinstance(v, float))
        assert bool(engine.evaluate(s).triggered) is fires
