"""The rule-condition language: tokenizer, typed parser, security, Kleene evaluation."""

from __future__ import annotations

import builtins
import math
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from asildrive.knowledge.expr import (
    ConditionError,
    Node,
    compile_node,
    parse_condition,
    tokenize,
)
from asildrive.knowledge.fields import BOOL, FIELDS, NUMBER
from asildrive.messages import TrafficLightState


def evaluate(condition: str, **values: Any) -> Any:
    """Parse, compile and evaluate ``condition`` over a hand-made facts vector."""
    node = parse_condition(condition)
    names = sorted(node.fields())
    index = {name: i for i, name in enumerate(names)}
    facts = [values[name] for name in names]
    return compile_node(node, index)(facts)


def error_of(condition: str) -> ConditionError:
    with pytest.raises(ConditionError) as info:
        parse_condition(condition)
    return info.value


# --- tokenizer ---------------------------------------------------------------------------------


def test_tokenize_kinds_and_columns() -> None:
    tokens = tokenize("ego_speed_kmh >= 2.5 and light_state == 'red'")
    assert [(t.kind, t.text, t.column) for t in tokens] == [
        ("name", "ego_speed_kmh", 1),
        ("op", ">=", 15),
        ("num", "2.5", 18),
        ("name", "and", 22),
        ("name", "light_state", 26),
        ("op", "==", 38),
        ("str", "'red'", 41),
        ("end", "", 46),
    ]


def test_tokenize_numbers_and_two_char_operators() -> None:
    texts = [t.text for t in tokenize("1 .5 3. <= != ( ) [ ] , + - * /")]
    assert texts == ["1", ".5", "3.", "<=", "!=", "(", ")", "[", "]", ",", "+", "-", "*", "/", ""]


def test_tokenize_trailing_whitespace_is_ignored() -> None:
    tokens = tokenize("is_night   ")
    assert [t.kind for t in tokens] == ["name", "end"]


@pytest.mark.parametrize(
    ("text", "column", "char"),
    [("is_night & is_curve", 10, "&"), ("ego_speed_kmh = 3", 15, "="), ("  ;", 3, ";")],
)
def test_tokenize_rejects_unknown_characters(text: str, column: int, char: str) -> None:
    with pytest.raises(ConditionError) as info:
        tokenize(text)
    assert info.value.column == column
    assert repr(char) in str(info.value)
    assert str(info.value).startswith(f"column {column}:")


# --- parser: precedence and structure ----------------------------------------------------------


def test_and_binds_tighter_than_or() -> None:
    node = parse_condition("is_night or is_curve and camera_fault")
    assert node.op == "or"
    assert [c.op for c in node.children] == ["field", "and"]
    # evaluation agrees: true or (false and false) is true; (true or false) and false would not be
    assert evaluate(
        "is_night or is_curve and camera_fault", is_night=True, is_curve=False, camera_fault=False
    )


def test_parentheses_override_precedence() -> None:
    node = parse_condition("(is_night or is_curve) and camera_fault")
    assert node.op == "and"
    assert node.children[0].op == "or"
    assert (
        evaluate(
            "(is_night or is_curve) and camera_fault",
            is_night=True,
            is_curve=False,
            camera_fault=False,
        )
        is False
    )


def test_not_binds_tighter_than_and() -> None:
    node = parse_condition("not is_night and is_curve")
    assert node.op == "and"
    assert node.children[0].op == "not"
    assert evaluate("not is_night and is_curve", is_night=True, is_curve=True) is False


def test_not_applies_to_a_whole_comparison() -> None:
    node = parse_condition("not ego_speed_kmh > 10")
    assert node.op == "not"
    assert node.children[0].op == ">"
    assert evaluate("not ego_speed_kmh > 10", ego_speed_kmh=5.0) is True


def test_double_not() -> None:
    assert evaluate("not not is_night", is_night=True) is True


def test_multiplication_binds_tighter_than_addition() -> None:
    node = parse_condition("ego_speed_kmh + 2 * 3 > 10")
    assert node.op == ">"
    total = node.children[0]
    assert total.op == "+"
    assert total.children[1].op == "*"
    assert evaluate("ego_speed_kmh + 2 * 3 == 11", ego_speed_kmh=5.0) is True
    assert evaluate("(ego_speed_kmh + 2) * 3 == 21", ego_speed_kmh=5.0) is True


def test_subtraction_and_division_are_left_associative() -> None:
    assert evaluate("ego_speed_kmh - 3 - 2 == 5", ego_speed_kmh=10.0) is True
    assert evaluate("ego_speed_kmh / 5 / 2 == 1", ego_speed_kmh=10.0) is True


def test_unary_minus_and_functions() -> None:
    assert evaluate("-center_offset_m > 0.5", center_offset_m=-1.0) is True
    assert evaluate("abs(center_offset_m) > 0.5", center_offset_m=-1.0) is True
    gaps = {"front_distance_m": 50.0, "lead_distance_m": 8.0}
    assert evaluate("min(front_distance_m, lead_distance_m) < 10", **gaps) is True
    assert evaluate("max(front_distance_m, lead_distance_m) < 10", **gaps) is False


def test_bool_literals_and_bool_equality() -> None:
    assert evaluate("is_night == true", is_night=True) is True
    assert evaluate("is_night != false", is_night=False) is False
    assert parse_condition("true").kind == BOOL


def test_node_fields_lists_every_field_read() -> None:
    node = parse_condition("abs(center_offset_m) > 1 and (is_night or light_state == 'red')")
    assert node.fields() == {"center_offset_m", "is_night", "light_state"}


# --- enum literals and in / not in --------------------------------------------------------------


def test_enum_literal_typed_against_its_field() -> None:
    node = parse_condition("light_state == 'red'")
    leaf = node.children[1]
    assert leaf.op == "enum"
    assert leaf.value is TrafficLightState.RED
    assert evaluate("light_state == 'red'", light_state=TrafficLightState.RED) is True
    assert evaluate("light_state == 'red'", light_state=TrafficLightState.GREEN) is False
    assert evaluate('"red" != light_state', light_state=TrafficLightState.RED) is False


def test_enum_literal_not_a_value_lists_valid_values() -> None:
    error = error_of("light_state == 'purple'")
    message = str(error)
    assert "'purple'" in message
    assert "TrafficLightState" in message
    for value in ("none", "red", "yellow", "green", "unknown"):
        assert value in message


def test_enum_ordering_is_rejected() -> None:
    assert "use == or !=" in str(error_of("light_state < 'red'"))


def test_enum_fields_of_different_types_are_not_comparable() -> None:
    error_of("light_state == road_type")


def test_two_string_literals_are_not_comparable() -> None:
    error_of("'red' == 'red'")


def test_in_list() -> None:
    node = parse_condition("light_state in ['red', 'yellow']")
    assert node.op == "in"
    assert node.value == (TrafficLightState.RED, TrafficLightState.YELLOW)
    cond = "light_state in ['red', 'yellow']"
    assert evaluate(cond, light_state=TrafficLightState.YELLOW) is True
    assert evaluate(cond, light_state=TrafficLightState.GREEN) is False


def test_not_in_list() -> None:
    node = parse_condition("light_state not in ['red', 'yellow']")
    assert node.op == "not"
    assert node.children[0].op == "in"
    cond = "light_state not in ['red', 'yellow']"
    assert evaluate(cond, light_state=TrafficLightState.GREEN) is True
    assert evaluate(cond, light_state=TrafficLightState.RED) is False
    assert evaluate(cond, light_state=None) is None


def test_in_list_with_an_invalid_value_lists_the_valid_ones() -> None:
    error = error_of("light_state in ['red', 'purple']")
    assert "'purple'" in str(error)
    assert "green" in str(error)
    assert error.column == 24  # the offending literal


def test_in_list_needs_quoted_values() -> None:
    assert "quoted" in str(error_of("light_state in [red]"))


def test_in_needs_an_enum_on_the_left() -> None:
    assert "Enum" in str(error_of("ego_speed_kmh in ['red']"))


@pytest.mark.parametrize("condition", ["light_state in [", "light_state in ['red',"])
def test_unterminated_in_list_is_a_condition_error(condition: str) -> None:
    with pytest.raises(ConditionError):
        parse_condition(condition)


def test_unclosed_in_list_after_a_value_is_a_condition_error() -> None:
    assert "']'" in str(error_of("light_state in ['red'"))


# --- type errors --------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "condition",
    [
        "precipitation and true",
        "true or precipitation",
        "not ego_speed_kmh",
        "ego_speed_kmh == 'red'",
        "is_night + 1",
        "-is_night",
        "is_night < true",
        "is_night == 1",
        "abs(is_night) > 1",
        "ego_speed_kmh",
        "ego_speed_kmh + 1",
        "light_state",
    ],
)
def test_type_errors(condition: str) -> None:
    error_of(condition)


def test_type_error_messages() -> None:
    assert "true/false" in str(error_of("precipitation and true"))
    assert "cannot compare" in str(error_of("ego_speed_kmh == 'red'"))
    assert "needs numbers" in str(error_of("is_night + 1"))
    assert "true/false" in str(error_of("ego_speed_kmh * 2"))


# --- names, functions, syntax -------------------------------------------------------------------


def test_unknown_field_with_did_you_mean() -> None:
    error = error_of("is_night and ego_sped_kmh > 3")
    assert "unknown field 'ego_sped_kmh'" in str(error)
    assert "did you mean 'ego_speed_kmh'" in str(error)
    assert error.column == 14


def test_unknown_field_without_close_match_has_no_suggestion() -> None:
    error = error_of("zzzzqqq > 3")
    assert "unknown field" in str(error)
    assert "did you mean" not in str(error)


def test_keyword_is_not_a_value() -> None:
    assert "expected a value" in str(error_of("ego_speed_kmh > and"))


@pytest.mark.parametrize("condition", ["sqrt(ego_speed_kmh) > 3", "round(ego_speed_kmh) > 3"])
def test_unknown_function(condition: str) -> None:
    error = error_of(condition)
    assert "unknown function" in str(error)
    assert "abs, max, min" in str(error)
    assert error.column == 1


@pytest.mark.parametrize(
    ("condition", "name"),
    [
        ("abs(ego_speed_kmh, 1) > 3", "abs"),
        ("min(ego_speed_kmh) > 3", "min"),
        ("max(ego_speed_kmh, 1, 2) > 3", "max"),
    ],
)
def test_wrong_arity(condition: str, name: str) -> None:
    assert f"{name}() takes" in str(error_of(condition))


@pytest.mark.parametrize("condition", ["", "   ", "\n\t"])
def test_empty_condition(condition: str) -> None:
    error = error_of(condition)
    assert "empty condition" in str(error)
    assert error.column == 1


def test_non_string_condition_is_rejected() -> None:
    with pytest.raises(ConditionError):
        parse_condition(None)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("condition", "column"),
    [
        ("is_night true", 10),
        ("is_night is_curve", 10),
        ("ego_speed_kmh > 10 )", 20),
        ("1 < 2 < 3", 7),
    ],
)
def test_trailing_garbage(condition: str, column: int) -> None:
    error = error_of(condition)
    assert "unexpected" in str(error)
    assert error.column == column


@pytest.mark.parametrize(
    ("condition", "column"),
    [
        ("(is_night", 10),
        ("is_night and", 13),
        ("ego_speed_kmh >", 16),
        ("abs(", 5),
        ("ego_speed_kmh > * 3", 17),
    ],
)
def test_incomplete_condition_columns(condition: str, column: int) -> None:
    error = error_of(condition)
    assert error.column == column
    assert str(error).startswith(f"column {column}: ")
    assert isinstance(error, ValueError)


# --- security: nothing is ever executed ---------------------------------------------------------


def _attacks(marker: Path) -> list[str]:
    return [
        f"__import__('os').system('touch {marker}')",
        f'__import__("os").system("touch {marker}") == 0',
        "().__class__",
        "().__class__.__bases__[0].__subclasses__()",
        "open('x')",
        f"open('{marker}', 'w')",
        "exec('1')",
        f"exec(\"import os; os.system('touch {marker}')\")",
        "eval('1+1') > 0",
        "ego_speed_kmh.__class__",
        "ego_speed_kmh.real > 0",
        "lambda: 1",
        "[x for x in ()]",
        "getattr(ego_speed_kmh, 'x')",
        "globals()",
        "ego_speed_kmh[0] > 1",
    ]


def test_attacks_raise_condition_error_and_execute_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    marker = tmp_path / "pwned_expr"
    calls: list[str] = []

    def spy(name: str) -> Any:
        def forbidden(*_args: Any, **_kwargs: Any) -> Any:
            calls.append(name)
            raise AssertionError(f"{name} called while parsing a condition")

        return forbidden

    errors: list[Any] = []
    with monkeypatch.context() as patch:
        for name in ("eval", "exec", "compile"):
            patch.setattr(builtins, name, spy(name))
        for condition in _attacks(marker):
            try:
                parse_condition(condition)
            except ConditionError as exc:
                errors.append(exc)
            except Exception as exc:  # anything else is recorded, not raised under the patch
                errors.append(("crash", condition, exc))
    assert all(isinstance(e, ConditionError) for e in errors), errors
    assert len(errors) == len(_attacks(marker))
    assert calls == []
    assert not marker.exists()


def test_attribute_access_message() -> None:
    error = error_of("ego_speed_kmh.__class__")
    assert "attribute access" in str(error)
    assert error.column == 14


ATOMS = ["ego_speed_kmh", "is_night", "light_state", "'red'", "10", "2.5", "true", "abs", "min"]
OPS = ["and", "or", "not", "in", "(", ")", ",", "<", "==", "+", "-", "*", "/", "[", "]", ".", "!"]


@settings(max_examples=300, deadline=None)
@given(st.lists(st.sampled_from(ATOMS + OPS), max_size=10))
def test_fuzz_only_condition_errors(words: list[str]) -> None:
    text = " ".join(words)
    try:
        node = parse_condition(text)
    except ConditionError as exc:
        assert exc.column >= 1
    else:
        assert isinstance(node, Node)
        assert node.kind == BOOL


# --- Kleene three-valued evaluation ------------------------------------------------------------


@pytest.mark.parametrize(
    ("a", "b", "conj", "disj"),
    [
        (None, False, False, None),
        (None, True, None, True),
        (None, None, None, None),
        (False, None, False, None),
        (True, None, None, True),
        (True, True, True, True),
        (True, False, False, True),
        (False, False, False, False),
    ],
)
def test_kleene_and_or(a: Any, b: Any, conj: Any, disj: Any) -> None:
    assert evaluate("is_night and is_curve", is_night=a, is_curve=b) is conj
    assert evaluate("is_night or is_curve", is_night=a, is_curve=b) is disj


def test_kleene_not() -> None:
    assert evaluate("not is_night", is_night=None) is None
    assert evaluate("not is_night", is_night=True) is False


def test_unknown_comparison_is_unknown() -> None:
    assert evaluate("ego_speed_kmh > 10", ego_speed_kmh=None) is None
    assert evaluate("light_state == 'red'", light_state=None) is None
    assert evaluate("light_state in ['red']", light_state=None) is None


def test_unknown_comparison_and_false_is_false() -> None:
    cond = "ego_speed_kmh > 10 and is_night"
    assert evaluate(cond, ego_speed_kmh=None, is_night=False) is False
    assert evaluate(cond, ego_speed_kmh=None, is_night=True) is None
    cond = "ego_speed_kmh > 10 or is_night"
    assert evaluate(cond, ego_speed_kmh=None, is_night=True) is True


@pytest.mark.parametrize(
    "condition",
    [
        "ego_speed_kmh + 1 > 0",
        "1 - ego_speed_kmh > 0",
        "ego_speed_kmh * 0 == 0",
        "ego_speed_kmh / 2 > 0",
        "-ego_speed_kmh < 0",
        "abs(ego_speed_kmh) >= 0",
        "min(ego_speed_kmh, 1) <= 1",
        "max(1, ego_speed_kmh) >= 1",
    ],
)
def test_arithmetic_with_unknown_is_unknown(condition: str) -> None:
    assert evaluate(condition, ego_speed_kmh=None) is None


def test_division_by_zero_is_unknown() -> None:
    cond = "ego_speed_kmh / front_distance_m > 1"
    assert evaluate(cond, ego_speed_kmh=30.0, front_distance_m=0.0) is None
    assert evaluate(cond, ego_speed_kmh=30.0, front_distance_m=10.0) is True


def test_comparison_with_inf() -> None:
    assert evaluate("lead_distance_m < 10", lead_distance_m=math.inf) is False
    assert evaluate("lead_distance_m > 10", lead_distance_m=math.inf) is True
    assert evaluate("lead_distance_m < 10", lead_distance_m=5.0) is True
    assert evaluate("ttc_s - 1 < 3", ttc_s=math.inf) is False


def test_inf_minus_inf_is_unknown() -> None:
    cond = "lead_distance_m - pedestrian_distance_m > 0"
    assert evaluate(cond, lead_distance_m=math.inf, pedestrian_distance_m=math.inf) is None


def test_compiled_condition_reads_its_own_slots() -> None:
    node = parse_condition("ego_speed_kmh > speed_limit_kmh")
    index = {"speed_limit_kmh": 3, "ego_speed_kmh": 1}
    f = compile_node(node, index)
    assert f([0.0, 40.0, 0.0, 30.0]) is True
    assert f([0.0, 20.0, 0.0, 30.0]) is False


# --- canonical form ------------------------------------------------------------------------------


def test_canonical_and_or_commute() -> None:
    a = "precipitation > 50"
    b = "light_state == 'red'"
    assert (
        parse_condition(f"{a} and {b}").canonical() == parse_condition(f"{b} and {a}").canonical()
    )
    assert parse_condition(f"{a} or {b}").canonical() == parse_condition(f"{b} or {a}").canonical()
    assert (
        parse_condition("is_night and is_curve and camera_fault").canonical()
        == parse_condition("camera_fault and is_night and is_curve").canonical()
    )


def test_canonical_ignores_spacing_and_parentheses() -> None:
    assert (
        parse_condition("(precipitation>50)").canonical()
        == parse_condition("precipitation  >  50").canonical()
    )


@pytest.mark.parametrize(
    ("first", "second"),
    [
        ("precipitation > 50", "precipitation > 60"),
        ("precipitation > 50", "precipitation >= 50"),
        ("precipitation > 50", "wetness > 50"),
        ("is_night and is_curve", "is_night or is_curve"),
        ("ego_speed_kmh - speed_limit_kmh > 0", "speed_limit_kmh - ego_speed_kmh > 0"),
        ("light_state == 'red'", "light_state == 'yellow'"),
        ("light_state in ['red']", "light_state not in ['red']"),
        ("is_night", "not is_night"),
    ],
)
def test_canonical_differs_for_different_conditions(first: str, second: str) -> None:
    assert parse_condition(first).canonical() != parse_condition(second).canonical()


def test_every_number_field_can_be_compared() -> None:
    for name, field in FIELDS.items():
        if field.kind == NUMBER:
            assert parse_condition(f"{name} > 0").fields() == {name}
